"""Jet scour (lmpsed.experiments.scour, lmpsed.physics.scour): the plunge-pool formulas against hand arithmetic,
the bed-profile, scour-depth and seepage measurement on a synthetic grain field in LAMMPS through the deck, the
profile measures on a synthetic profile, the formula spread, the MLJ law's given stiffness, the pool's poured bed
and the case files."""
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, assert_generated_case_files
from lmpsed import physics
from lmpsed.builder import build_system
from lmpsed.deck import make_deck
from lmpsed.dem.bed import load_bed, save_bed, Bed
from lmpsed.engine import Engine
from lmpsed.experiments import scour
from lmpsed.experiments.scour import cases
from lmpsed.plugin import build as build_plugin
from lmpsed.scenario import load_case

CASES = ROOT / "cases" / "scour"


def test_formulas_by_hand():
    # the thesis' pool: q = 0.04 m^2/s, H = 0.16 m, tail water h = 0.1 m, d = 0.01 m
    q, H, h, d = 0.04, 0.16, 0.1, 0.01
    # 4.75 with d in mm: 4.75 / 1000^0.32 = 0.5208
    assert (physics.schoklitsch_scour(q, H, d)
            == pytest.approx(4.75 * q ** 0.57 * H ** 0.2 / (d * 1000) ** 0.32, rel=1e-3))
    assert physics.veronese_scour(q, H, d) == pytest.approx(0.1627, abs=5e-4)       # 0.202 * 0.1758 * 0.662 * 6.92
    assert physics.veronese_limiting_scour(q, H) == pytest.approx(1.90 * 0.17585 * 0.66214, rel=1e-3)
    assert physics.jaeger_scour(q, H, h, d) == pytest.approx(0.6 * 0.2 * 0.63246 * 10 ** (1 / 3), rel=1e-4)
    K = 6.42 - 3.10 * 0.16 ** 0.1
    assert physics.mason_arumugam_scour(q, H, h, d) == pytest.approx(
        K * q ** (0.6 - 0.16 / 300) * H ** (0.15 + 0.16 / 200) * h ** 0.15 / (9.81 ** 0.3 * d ** 0.1))
    assert physics.mason_arumugam_scour(q, H, h, d) == pytest.approx(0.239, abs=1e-3)
    # the exponents: doubling q multiplies Veronese's depth by 2^0.54, Jaeger's by sqrt(2)
    assert physics.veronese_scour(2 * q, H, d) / physics.veronese_scour(q, H, d) == pytest.approx(2 ** 0.54)
    assert physics.jaeger_scour(2 * q, H, h, d) / physics.jaeger_scour(q, H, h, d) == pytest.approx(math.sqrt(2))
    f = physics.jet_scour_formulas(q, H, h, d)
    assert set(f) == {"schoklitsch_1932", "veronese_1937", "veronese_1937_limiting", "jaeger_1939",
                      "mason_arumugam_1985"}
    assert 0.16 < min(f.values()) and max(f.values()) < 0.26


def test_formulas_refuse_bad_input():
    with pytest.raises(ValueError, match="q must be in"):
        physics.veronese_scour(-0.04, 0.16, 0.01)
    with pytest.raises(ValueError, match="h must be in"):
        physics.jaeger_scour(0.04, 0.16, 0.0, 0.01)


def test_profile_measures_of_a_synthetic_hole_and_mound():
    # flat bed at 0.2 m, columns 0.02 m wide; a V-shaped hole 0.05 m deep over 5 columns, a mound of 0.01 m over 3
    x = np.arange(40) * 0.02
    original = np.full(40, 0.2)
    now = original.copy()
    now[10:15] -= np.array([0.02, 0.04, 0.05, 0.04, 0.02])
    now[20:23] += 0.01
    pm = scour.profile_measures(np.vstack([original, now]), original, 0.02)
    assert pm["max_depth"][0] == 0.0 and pm["max_depth"][1] == pytest.approx(0.05)
    assert x[pm["max_depth_column"][1]] == pytest.approx(0.24)
    assert pm["hole_volume"][1] == pytest.approx(0.17 * 0.02)
    assert pm["mound_volume"][1] == pytest.approx(0.03 * 0.02)


def test_lowering_of_an_uneven_bed_is_against_each_columns_own_start():
    # a bed sloping from 0.06 to 0.045 m with a column at a pier's footprint that starts 0.012 m low: nothing
    # moves, so no column is lowered, while the depth below the mean level reads the relief; then one column at
    # the footprint's edge loses 4 mm
    centres = np.column_stack([np.arange(10) * 0.02 + 0.01, np.full(10, 0.05)])
    original = np.linspace(0.06, 0.045, 10)
    original[4] -= 0.012
    z0 = original.mean()
    later = original.copy()
    later[4] -= 0.004
    prof = np.vstack([original, original, later])
    areas = {"side": [0.07, 0.11, 0.0, 0.1]}
    low = scour.lowerings(prof, original, centres, areas)
    assert low[None][1] == 0.0 and low["side"][1] == 0.0
    assert low[None][2] == pytest.approx(0.004) and low["side"][2] == pytest.approx(0.004)
    assert scour.area_depths(prof, z0, centres, areas)["side"][1] == pytest.approx(z0 - original[4])   # > 0.01


def test_formula_spread():
    f = {"a": 0.16, "b": 0.20, "c": 0.25}
    s = scour.formula_spread(0.18, f)
    assert s["in_formula_spread"] and s["formulas_below"] == ["a"] and s["formulas_above"] == ["b", "c"]
    assert not scour.formula_spread(0.3, f)["in_formula_spread"]


def _hex_bed(tmp, rows=4, n=20, d=0.01, squeeze=0.999):
    """A close-packed bed of discs (rows of n, alternate rows shifted by d/2), centre distance squeeze * d (the
    contacts slightly compressed, as a settled bed's), saved as a bed file; returns (file, positions)."""
    s = squeeze * d
    pos = []
    for k in range(rows):
        for i in range(n - (k % 2)):
            pos.append([(i + 0.5 + 0.5 * (k % 2)) * s, d + 0.5 * d + k * s * math.sqrt(3) / 2, 0.0])
    pos = np.array(pos)
    path = Path(tmp) / "hex.npz"
    save_bed(Bed(pos, np.full(len(pos), d / 2), 2800.0, (0, 0, -d / 2), (0.3, 0.2, d / 2), 0.1, float("nan"),
                 float(pos[:, 1].max() + d / 2), 0.0, 1.0, 0.0, 0.0, 1e-6, {}), path)
    return path, pos


def test_bed_profile_and_seepage_on_a_synthetic_bed(tmp_path):
    # a hex-packed bed of 4 rows under still water: every column's bed surface is the top row's top (all grains have
    # >= 2 contacts); lift one top grain clear of the bed and its column reads the row below's top; the fluid
    # particles below the surface of their column are counted one by one (the system's own positions)
    bed, pos = _hex_bed(tmp_path)
    d, L = 0.01, 0.2
    top = float(pos[:, 1].max() + d / 2)
    text = f"""
[case]
name = "synthetic_scour"
dimension = 2
[domain]
lo = [-0.01, -0.01]
hi = [{L + 0.01}, 0.12]
[fluid]
sound_speed = 10.0
spacing = 0.005
blocks = [{{ lo = [0.0, 0.0], hi = [{L}, 0.08] }}]
[[walls]]
kind = "mlj"
water_column = 0.08
region = {{ style = "plane", point = [0.0, 0.0], normal = [0.0, 1.0] }}
[[grains]]
kind = "lattice"
lo = [0.0, 0.0]
hi = [{L}, {d}]
spacing = {d}
radius = {d / 2}
density = 2800.0
fixed = true
[[grains]]
kind = "bed"
file = "{bed.name}"
[coupling]
reference_force = "hydrostatic"
d_w0_over_h = 0.3333333333
[run]
time = 0.001
[output]
profiles = [{{ name = "tailwater", start = [0.1, 0.05], end = [0.1, 0.1], points = 11 }}]
[analysis]
kind = "scour"
bed = [0.0, 0.2]
column_width = 0.02
"""
    (tmp_path / "synthetic.toml").write_text(text)
    case = load_case(tmp_path / "synthetic.toml")
    system = build_system(case)
    sc = system.instruments["scour"]
    assert sc["columns"] == 10 and sc["floor"] == pytest.approx(d)
    deck = make_deck(system, str(build_plugin()))
    deck.write(tmp_path)
    fluid = system.type == 1
    xf, yf = system.x[fluid, 0], system.x[fluid, 1]
    with Engine() as e:
        e.commands(deck.setup_in(tmp_path))
        e.command("run 0")
        prof = e.global_array("sc_bed")
        # the top row's tops in every column (the top row is a full row of 20 or 19 grains: 2 per column)
        assert prof[:, 0] == pytest.approx(np.full(10, top), abs=1e-12)
        col = np.clip((xf / 0.02).astype(int), 0, 9)
        expected = int(np.sum(yf < prof[col, 0]))
        assert e.variable("sc_seep") == expected > 0
        assert e.variable("sc_count") == len(pos)
        # lift the top row's grain nearest x = 0.05 out of the bed: its column's surface drops to the next grain's top
        # there (the other top grain of the column, or the row below)
        ids = np.flatnonzero(system.type == system.grains[1].type) + 1
        k = int(np.argmin(np.abs(pos[:, 0] - 0.05) + 10 * (pos[:, 1] < pos[:, 1].max() - 1e-9)))
        e.command(f"set atom {ids[k]} y 0.11")
        e.command("run 0")
        prof2 = e.global_array("sc_bed")
        c = int(pos[k, 0] / 0.02)
        others = [j for j in range(len(pos)) if j != k and int(pos[j, 0] / 0.02) == c]
        assert prof2[c, 0] == pytest.approx(max(pos[j, 1] for j in others) + d / 2, abs=1e-12)
        assert prof2[c, 1] == pytest.approx(0.11 + d / 2)          # any grain: the lifted one
        assert np.delete(prof2[:, 0], c) == pytest.approx(np.delete(prof[:, 0], c))


def test_mlj_stiffness_given_directly(tmp_path):
    base = (CASES / "jet_2d.toml").read_text()
    case = load_case(CASES / "jet_2d.toml")
    system = build_system(case)
    bed = system.grains[1]
    assert bed.mlj["k"] == pytest.approx(600.0)
    h, r = 0.0075, 0.005
    d_w0 = h - r
    assert bed.mlj["d_w0"] == pytest.approx(d_w0)
    assert bed.mlj["reference_force"] == pytest.approx(600.0 * (0.5 * d_w0 / (d_w0 + r)) ** 4)
    with pytest.raises(ValueError, match="coupling.stiffness and coupling.reference_force"):
        (tmp_path / "x.toml").write_text(base.replace("stiffness = 600.0", "stiffness = 600.0\nreference_force = 1.0"))
        (tmp_path / "beds").mkdir()
        (tmp_path / cases.BED_FILE).write_bytes((CASES / cases.BED_FILE).read_bytes())
        load_case(tmp_path / "x.toml")


def test_case_files_are_the_generators(tmp_path):
    assert_generated_case_files(CASES, cases.write_case_files, tmp_path)


def test_the_pool_bed():
    # the committed bed: the spec's count, at rest, between the pool's walls, on the base, ~20 layers
    bed = load_bed(CASES / cases.BED_FILE)
    spec = cases.bed_spec()
    assert len(bed.radii) == spec.count and bed.info["at_rest"] and bed.info["side_walls"]
    r = bed.radii
    assert np.all(bed.positions[:, 0] - r > -0.05 * r) and np.all(bed.positions[:, 0] + r < spec.length + 0.05 * r)
    assert np.all(bed.positions[:, 1] > spec.diameter)
    assert 18 * spec.diameter < bed.height - spec.diameter < 22 * spec.diameter
    # deeper than the deepest formula's scour below the bed (D_s - h_t) for the design tail water
    f = physics.jet_scour_formulas(cases.DISCHARGE, cases.HEAD_DROP, cases.TAIL_DEPTH, cases.DIAMETER)
    assert bed.height - spec.diameter > max(f.values()) - cases.TAIL_DEPTH


def test_metrics_of_synthetic_series(tmp_path):
    # a bed that erodes linearly to 0.05 m and stays, tail water level from a probe line: the metrics read them back
    case = load_case(CASES / "jet_2d.toml")
    system = build_system(case)
    sc = system.instruments["scour"]
    n = sc["columns"]
    t = np.arange(0, 15.01, 0.05)
    z0 = 0.2
    depth = np.minimum(t / 5.0, 1.0) * 0.05
    prof = np.full((len(t), n, 2), z0)
    prof[:, 12, 0] = z0 - depth
    from lmpsed.deck.outputs import PROFILE_COLUMNS
    pr = case.output.profiles[0]
    ys = np.linspace(pr.start[1], pr.end[1], pr.points)
    probe = np.zeros((len(t), len(ys), len(PROFILE_COLUMNS)))
    probe[:, :, PROFILE_COLUMNS.index("y")] = ys
    level = 0.31
    probe[:, :, PROFILE_COLUMNS.index("kernel_sum")] = np.clip((level - ys) / 0.0075 + 0.5, 0, 1)
    series = {"time": t, "scour/bed_profile": prof, f"profiles/{pr.name}": probe,
              "scour/fluid_in_bed": np.full(len(t), 100.0), "scour/grain_count": np.full(len(t), 1600.0),
              "scour/grains_past_weir": np.zeros(len(t)), "fluid/count": np.full(len(t), 5000.0),
              "inflow/inflow1/released_mass": t * 0.04 * 1000.0, "inflow/inflow1/released": t * 8000.0,
              "outflow/outflow1/deleted_mass": t * 0.04 * 1000.0, "outflow/outflow1/deleted": t * 8000.0}
    m, ref = scour.metrics(case, system, series)
    assert m["scour_depth_equilibrium"] == pytest.approx(0.05) and m["levels_off"]
    assert m["scour_position"] == pytest.approx([12.5 * sc["column_width"]])
    assert m["water_level"] == pytest.approx(level, abs=1e-3)
    assert m["scour_depth_below_tail_water"] == pytest.approx(level - (z0 - 0.05), abs=1e-3)
    assert m["discharge_in"] == pytest.approx(0.04) and m["mass_balance_error"] == 0
    assert m["head_drop"] == pytest.approx(case.analysis.options["upstream_level"] - level, abs=1e-3)
    assert set(ref) == {f"D_s_{k}" for k in physics.jet_scour_formulas(0.04, 0.16, 0.1, 0.01)}
    assert m["in_formula_spread"] == (m["formula_min"] <= m["scour_depth_below_tail_water"] <= m["formula_max"])
    assert "scour_deepest_area" not in m                            # no named areas in the jet case
    system.instruments["scour"]["areas"] = {"up": [0.0, 0.2], "hole": [0.2, 0.3]}
    m, _ = scour.metrics(case, system, series)
    assert m["scour_deepest_area"] == "hole" and m["scour_depth_hole"] == pytest.approx(0.05)


def test_the_pier_bed_is_poured_around_the_pier():
    # BedSpec.obstacles: the committed pier bed has the thesis' 2,484 grains in about five layers, at rest, none
    # reaching into the pier's footprint or through the channel's walls (beyond the settled contacts' overlap)
    bed = load_bed(CASES / cases.PIER_BED_FILE)
    spec = cases.pier_bed_spec()
    assert len(bed.radii) == cases.PIER["count"] == 2484 and bed.info["at_rest"]
    p, r = bed.positions, bed.radii
    (x0, y0), (x1, y1) = spec.obstacles[0]
    gap = np.hypot(np.maximum(np.maximum(x0 - p[:, 0], p[:, 0] - x1), 0.0),
                   np.maximum(np.maximum(y0 - p[:, 1], p[:, 1] - y1), 0.0))
    assert np.all(gap > 0.99 * r)
    assert np.all(p[:, 0] - r > -0.01 * r) and np.all(p[:, 0] + r < spec.length + 0.01 * r)
    assert np.all(p[:, 1] - r > -0.01 * r) and np.all(p[:, 1] + r < spec.width + 0.01 * r)
    assert np.all(p[:, 2] - r > -0.01 * r)
    assert 4.5 * spec.diameter < bed.height < 6.0 * spec.diameter
    # the pier's case puts the bed between the fixed sections and the pier inside it
    case = load_case(CASES / "pier_3d.toml")
    system = build_system(case)
    sc = system.instruments["scour"]
    assert sc["columns"] == 15 and sc["rows"] == 8
    assert case.grains[0].offset == [0.15, 0.0, 0.0]


@pytest.mark.parametrize("name", ["jet_2d", "pier_3d"])
def test_the_bed_map_has_the_instruments_columns(name, tmp_path):
    # LAMMPS' bins are the instrument's columns (0.29 m / 0.01 m is 29.000000000000004 in floating point: the bin
    # width is set a hair wider so that LAMMPS does not add a 30th), and every column starts with bed in it except
    # those inside the pier's footprint
    case = load_case(CASES / f"{name}.toml")
    system = build_system(case)
    sc = system.instruments["scour"]
    deck = make_deck(system, str(build_plugin()))
    deck.write(tmp_path)
    with Engine() as e:
        e.commands(deck.setup_in(tmp_path))
        e.command("run 0")
        prof = e.global_array("sc_bed")
    assert prof.shape == (sc["columns"] * sc["rows"], 2)
    empty = prof[:, 0] < scour.EMPTY
    c = scour.column_centres(sc)
    if name == "pier_3d":       # the pier: x 0.25-0.30, y 0-0.05; a column fully inside it is empty, no other is
        hx, hy = sc["column_width"] / 2, sc["row_width"] / 2
        inside = (c[:, 0] - hx >= 0.25) & (c[:, 0] + hx <= 0.30) & (c[:, 1] + hy <= 0.05)
        centre_in = (c[:, 0] > 0.25) & (c[:, 0] < 0.30) & (c[:, 1] < 0.05)
        assert inside.sum() >= 2 and np.all(empty[inside]) and not np.any(empty & ~centre_in)
    else:
        assert not np.any(empty)


def test_report_from_results(tmp_path):
    # a finished run's results.json and its arrays in timeseries.h5 give the table row and the picture; a run still
    # going (no metrics) is left out
    import json

    import h5py

    from lmpsed.experiments.scour.tables import write_report

    run = tmp_path / "jet"
    run.mkdir()
    m = {"simulated_time": 15.0, "window": [10.0, 15.0], "scour_depth_equilibrium": 0.0436, "levels_off": True,
         "scour_position": [0.33], "water_level": 0.302, "water_depth": 0.095, "head_drop": 0.163,
         "scour_depth_below_tail_water": 0.137, "formula_min": 0.162, "formula_max": 0.253, "in_formula_spread": False,
         "formulas_below": [], "formulas_above": ["jaeger_1939"], "discharge_in": 0.04, "discharge_out": 0.039}
    (run / "results.json").write_text(json.dumps({"experiment": "scour", "metrics": m,
                                                  "reference": {"D_s_jaeger_1939": 0.162}}))
    t = np.linspace(0, 15, 31)
    with h5py.File(run / "timeseries.h5", "w") as f:
        f["time"] = t
        f["scour/max_depth"] = np.minimum(t, 1.0) * 0.04
        ds = f.create_dataset("scour/bed_level", data=np.full((31, 4), 0.2))
        ds.attrs["x"], ds.attrs["y"] = np.arange(4) * 0.02, np.zeros(4)
    run3 = tmp_path / "pier"                 # a 3D run: its bed map in plan beside the profiles
    run3.mkdir()
    (run3 / "results.json").write_text(json.dumps({"experiment": "scour", "metrics": {"simulated_time": 1.0}}))
    with h5py.File(run3 / "timeseries.h5", "w") as f:
        f["time"] = np.linspace(0, 1, 3)
        f["scour/max_depth"] = np.zeros(3)
        gx, gy = np.meshgrid(np.arange(5) * 0.02, np.arange(3) * 0.02, indexing="ij")
        ds = f.create_dataset("scour/bed_level", data=np.full((3, 15), 0.05))
        ds.attrs["x"], ds.attrs["y"], ds.attrs["columns"], ds.attrs["rows"] = gx.ravel(), gy.ravel(), 5, 3
    (tmp_path / "going").mkdir()
    (tmp_path / "going" / "results.json").write_text(json.dumps({"experiment": "scour", "status": "running"}))
    paths = write_report(tmp_path, tmp_path / "report")
    text = paths[0].read_text()
    assert "2 run(s)" in text and "| jet | 15 |" in text and "0.137" in text and "- .. jaeger_1939" in text
    assert paths[1].name == "scour_report.png" and paths[1].stat().st_size > 10000


def test_pier_formulas_by_hand():
    # the thesis' pier: b = 0.05 m square, y = 0.1 m, V = 0.4 m/s, d50 = 0.01 m
    u_c = 0.0305 * 10 ** 0.5 - 0.0065 / 10                        # Melville's fit, d50 = 10 mm
    V_c = physics.melville_critical_velocity(0.01, 0.1)
    assert V_c == pytest.approx(u_c * 5.75 * math.log10(55.3))
    assert V_c == pytest.approx(0.960, abs=1e-3)
    # b/y = 0.5 < 0.7: K_yb = 2.4 b; K_d = 0.57 log10(2.24 * 5); square nose 1.1
    d_se = physics.melville_pier_scour(0.05, 0.1, 0.4, V_c, 0.01)
    assert d_se == pytest.approx(2.4 * 0.05 * (0.4 / V_c) * 0.57 * math.log10(11.2) * 1.1)
    assert (physics.melville_pier_scour(0.05, 0.1, 2.0, V_c, 0.01)                 # above V_c: K_I = 1
            == pytest.approx(2.4 * 0.05 * 0.57 * math.log10(11.2) * 1.1))
    t_e = physics.melville_chiew_time_scale(0.05, 0.1, 0.4, V_c)
    assert t_e == pytest.approx(30.89 * 0.05 / 0.4 * (0.4 / V_c - 0.4) * 2 ** 0.25 * 86400)
    d = physics.melville_chiew_scour(np.array([10.0, t_e, 2 * t_e]), d_se, t_e, 0.4, V_c)
    assert d[0] == pytest.approx(d_se * math.exp(-0.03 * abs(V_c / 0.4 * math.log(10.0 / t_e)) ** 1.6))
    assert d[1] == pytest.approx(d_se) and d[2] == pytest.approx(d_se)
    assert d[0] < 0.1 * d_se                                        # 10 s of an hours-long development
    fr = 0.4 / math.sqrt(9.81 * 0.1)
    assert (physics.hec18_pier_scour(0.05, 0.1, 0.4)
            == pytest.approx(2.0 * 1.1 * 1.1 * 0.05 ** 0.65 * 0.1 ** 0.35 * fr ** 0.43))
    with pytest.raises(ValueError, match="V / V_c"):
        physics.melville_chiew_time_scale(0.05, 0.1, 0.3, V_c)     # below 0.4 V_c: no clear-water scour


def test_pier_references_and_bad_pier_input(tmp_path):
    # the pier case's references at the end of a 10 s run: Melville & Chiew predict under a tenth of the equilibrium
    ref = scour.pier_references({"width": 0.05, "depth": 0.1, "velocity": 0.4}, 0.01, 10.0)
    assert ref["velocity_ratio"] == pytest.approx(0.4 / physics.melville_critical_velocity(0.01, 0.1))
    assert ref["depth_at_end_melville_chiew_1999"] < 0.1 * ref["equilibrium_depth_melville_1997"]
    text = (CASES / "pier_3d.toml").read_text()
    (tmp_path / "beds").mkdir()
    (tmp_path / cases.PIER_BED_FILE).write_bytes((CASES / cases.PIER_BED_FILE).read_bytes())
    (tmp_path / "bad.toml").write_text(text.replace("velocity = 0.4 }", "speed = 0.4 }", 1))
    with pytest.raises(ValueError, match="analysis.pier"):
        load_case(tmp_path / "bad.toml")


def test_jet_case_conserves_particles_and_grains(tmp_path):
    # 0.5 s of the jet case (the sheet falls into the empty pool onto the dry bed, released at 0.1 s): every fluid
    # particle that entered is in the box or in the sink's count (exact), no grain is created or lost, the bed sits
    # where it was poured before the jet arrives, and the water of the impact enters the dry pores (the MLJ law
    # with d_w0 = h - r_s lets it pass between the grains: the thesis' Fig. 6-2)
    from lmpsed.runner import run_case

    case = load_case(CASES / "jet_2d.toml", ["run.time=0.5", "run.dump_interval=0", "analysis.window=[0.4,0.5]"])
    res = run_case(case, tmp_path, progress=False)
    m = res["metrics"]
    assert res["status"] == "ok"
    assert m["mass_balance_error"] == 0 and m["particles_in"] > 0
    assert m["grain_count_change"] == 0 and m["grains_past_weir"] == 0
    assert abs(m["original_bed_level"] - cases.bed_top(CASES / cases.BED_FILE)) < 0.5 * cases.DIAMETER
    assert m["fluid_in_bed_initial"] == 0 and m["fluid_in_bed_final"] > 50


def test_jet_counter_example_keeps_the_water_out_of_the_bed(tmp_path):
    # the thesis' counter-example (d_w0 = h + r_s: the law repels water from 0.0175 m of a grain's centre, more than
    # a pore's size): the same 0.5 s of impact on the dry bed leaves the pores dry (Fig. 6-2, right), where the
    # thesis' law lets 50 and more particles in (about 200 measured; this law about 5, in the surface's hollows)
    from lmpsed.runner import run_case

    case = load_case(CASES / "jet_2d_dw0_h_plus_rs.toml",
                     ["run.time=0.5", "run.dump_interval=0", "analysis.window=[0.4,0.5]"])
    m = run_case(case, tmp_path, progress=False)["metrics"]
    assert m["mass_balance_error"] == 0 and m["grain_count_change"] == 0
    assert m["fluid_in_bed_initial"] == 0 and m["fluid_in_bed_final"] < 20


def test_jet_pool_start():
    # the case files start with the pool empty (only the nozzle's sheet: the thesis' start); pool="full" adds the
    # pool's water up to the design tail level (and lays the counter-example's pores out dry); other values refused
    top = cases.bed_top(CASES / cases.BED_FILE)
    tail = cases.geometry(top)["tail"]
    empty, full = cases.case_dict(top), cases.case_dict(top, pool="full")
    assert len(empty["fluid"]["blocks"]) == 1 and empty["fluid"]["blocks"][0] == full["fluid"]["blocks"][1]
    assert empty["fluid"]["blocks"][0]["hi"][0] == 0.0          # the sheet ends at the brink: no water in the pool
    assert full["fluid"]["blocks"][0] == {"lo": [0.0, 0.0], "hi": [cases.POOL_LENGTH, tail], "surface": tail}
    assert "fluid_clearance" not in cases.case_dict(top, "dw0_h_plus_rs")["coupling"]
    assert cases.case_dict(top, "dw0_h_plus_rs", pool="full")["coupling"]["fluid_clearance"] == "equilibrium"
    with pytest.raises(ValueError, match="pool = 'half'"):
        cases.case_dict(top, pool="half")
