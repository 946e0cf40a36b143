"""Issue 6: the buoyancy experiment of thesis section 5.2 (case files, load cell, exact loads, metrics) and the
default-suite run of case A, 2D, rho_s = 2800, ds = 0.01 m with its calibrated psi_eq (6 s simulated, about 3 s wall)."""
import json
import math
import subprocess
import tomllib

import h5py
import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.experiments import buoyancy as B
from lmpsed import physics
from lmpsed.builder import FLUID, build_system
from lmpsed.deck import make_deck
from lmpsed.scenario import CaseError, case_from_dict, load_case

CASES = ROOT / "cases" / "buoyancy"


def test_every_configuration_of_tab_5_3_has_a_valid_case_file():
    names = sorted(p.stem for p in CASES.glob("*.toml"))
    want = sorted(B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"]) for c in B.configurations())
    assert names == want and len(want) == 22
    for p in CASES.glob("*.toml"):
        case = load_case(p)
        assert case.analysis.kind == "buoyancy" and case.analysis.options["load_cell"].grain == 1
        assert case.coupling.reference_force == "hydrostatic" and case.fluid.sound_speed == 14.0
        if p.stem.startswith(("B", "C")):
            assert case.grains[0].hold_until == 2.0 and case.run.time == 4.0
            assert all(g.fixed for g in case.grains[1:]) and len(case.grains) == 2


def test_submerged_weights_of_tab_5_4():
    # Tab. 5-4 uses rho_f = 1000: 12.482 N/m (2D) and 0.250 N (3D) for rho_s = 2800; 0.693, 2.080, 3.467 2D
    for rho, f in ((2800, 12.482), (900, -0.693), (700, -2.080), (500, -3.467)):
        assert B.submerged_weight_exact(0.015, rho, 1000.0, 2) == pytest.approx(f, abs=1e-3)
    assert B.submerged_weight_exact(0.015, 2800, 1000.0, 3) == pytest.approx(0.250, abs=1e-3)


@pytest.mark.parametrize("dim", [2, 3])
def test_dry_below_load_limits(dim):
    r, rs, rf, h = 0.015, 2800.0, 998.21, 0.1
    # fully wetted: exactly the submerged weight (3.43)
    assert B.dry_below_load(r, rs, rf, dim, 0.05, h, 0.0) == pytest.approx(
        B.submerged_weight_exact(r, rs, rf, dim), rel=1e-6)
    if dim == 3:
        # wetted upper hemisphere of a sphere whose equator lies on the bed: weight + F_h of (3.40)
        load = B.dry_below_load(r, rs, rf, 3, 0.0, h, math.pi / 2)
        weight = rs * 9.81 * physics.body_volume(r, 3)
        assert load - weight == pytest.approx(rf * 9.81 * math.pi * (2 * r) ** 2 / 4 * (h - 2 * r / 3), rel=1e-6)


def test_builder_removes_fluid_inside_the_sphere_and_counts_match_tab_5_2():
    # Tab. 5-2: 266, 920, 3376 particles incl. boundary (2D, 2 side layers there, 3 here)
    for ds, thesis in ((0.01, 266), (0.005, 920), (0.0025, 3376)):
        s = build_system(load_case(CASES / f"A2d_rho2800_ds{ds:g}.toml"))
        c = np.array([0.1, 0.05])
        fl = s.x[s.type == FLUID][:, :2]
        assert np.min(np.linalg.norm(fl - c, axis=1)) >= 0.015
        assert s.derived["fluid_removed_inside_grains"] > 0
        assert abs(s.counts["total"] - thesis) / thesis < 0.02


def _case_data(name):
    return tomllib.loads((CASES / name).read_text())


def test_load_cell_stiffness_gives_the_overlap_and_excludes_it():
    """c_lc = F_g* / delta_lc0 (section 5.2.1): with ``stiffness`` given, delta_lc0 = F_g* / c_lc, and the anchor
    sits delta_lc0 above a heavy sphere's centre (below a light one's); giving both is refused, naming them."""
    for rho, sign in ((2800.0, 1.0), (900.0, -1.0)):
        data = _case_data(f"A2d_rho{rho:g}_ds0.01.toml")
        data["analysis"]["load_cell"] = {"grain": 1, "initial_force": "submerged_weight", "stiffness": 12494.0}
        s = build_system(case_from_dict(data))
        lc = s.instruments["load_cell"]
        fg = abs(physics.submerged_weight(0.015, rho, 998.21, dim=2))
        assert lc["stiffness"] == 12494.0 and lc["initial_force"] == pytest.approx(fg, rel=1e-12)
        assert lc["overlap"] == pytest.approx(fg / 12494.0, rel=1e-12)
        assert lc["anchor"][1] - 0.05 == pytest.approx(sign * fg / 12494.0, rel=1e-9)
    data = _case_data("A2d_rho900_ds0.01.toml")
    data["analysis"]["load_cell"]["stiffness"] = 1.0e4
    with pytest.raises(CaseError, match="load_cell.*overlap or stiffness"):
        case_from_dict(data)
    data["analysis"]["load_cell"] = {"grain": 3}
    with pytest.raises(CaseError, match=r"analysis.load_cell.grain = 3: the case has 1 grain entries"):
        case_from_dict(data)


@pytest.mark.parametrize("psi_eq", [1.0 / 3.0, 0.45])
def test_mlj_body_fitted_water_starts_at_the_equilibrium_gap(psi_eq):
    """coupling.body_fitted_fluid with MLJ: three fluid rings at r_s + psi_eq d_w0 + k ds, round(2 pi r / ds)
    particles each, the lattice cleared up to r_s + psi_eq d_w0 + 2.5 ds; off by default for MLJ."""
    data = _case_data("A2d_rho2800_ds0.01.toml")
    assert "fluid_body_fitted" not in build_system(case_from_dict(data)).derived
    data["coupling"].update(body_fitted_fluid=True, psi_eq=psi_eq)
    s = build_system(case_from_dict(data))
    gap = psi_eq * 0.015
    r = np.linalg.norm(s.x[s.type == FLUID][:, :2] - [0.1, 0.05], axis=1)
    rings = [0.015 + gap + k * 0.01 for k in range(3)]
    for rk in rings:
        assert np.sum(np.abs(r - rk) < 1e-9) == round(2 * math.pi * rk / 0.01)
    others = r[np.all(np.abs(r[:, None] - np.array(rings)[None, :]) > 1e-9, axis=1)]
    assert others.min() >= 0.015 + gap + 2.5 * 0.01 - 1e-12
    assert s.derived["fluid_body_fitted"]["added"] == sum(round(2 * math.pi * rk / 0.01) for rk in rings)


def test_case_b_load_cell_only_on_the_sphere_and_no_contact_with_supports():
    case = load_case(CASES / "B2d_rho2800_ds0.01.toml")
    s = build_system(case)
    assert s.instruments["load_cell"]["grain"] == 1
    assert len(s.grains[1].centers) == 6 and s.grains[1].fixed
    deck = make_deck(s, None)
    assert "neigh_modify    exclude type 3 4" in deck.setup
    assert deck.setup.count("spring tether") == 1 and "integrate_grain2" not in deck.text()
    ref = B.case_reference(case, s)
    # contacts 30 deg from the bottom; no fluid in the closed pocket between them: 1.86 F_g*; no fluid
    # anywhere below the equator (the wedges beside the contacts dry too): 2.67 F_g* (thesis: 2.47-2.63)
    assert ref["contact_angle_deg"] == pytest.approx(30.0, abs=1e-6)
    assert ref["ratio_dry_below"] == pytest.approx(1.863, abs=2e-3)
    assert ref["ratio_dry_below_equator"] == pytest.approx(2.67, abs=0.01)


def test_averaging_window_is_the_last_second_of_the_free_period():
    assert B.averaging_window(load_case(CASES / "A2d_rho2800_ds0.01.toml")) == (5.0, 6.0)
    assert B.averaging_window(load_case(CASES / "C2d_rho2800_ds0.01.toml")) == (3.0, 4.0)


def test_regression_guard_case_a_2d_ds001_calibrated_reading(tmp_path):
    """REGRESSION GUARD, not a validation: the case file's psi_eq was calibrated (lmpsed calibrate) on this very
    run's reading, so |error| <= 1 % only says that the run still gives what it gave when it was calibrated.
    The physics checked here is the metric's definition (the exact submerged weight 12.494 N/m of (3.43) and
    error = (F_lc - F_g*) / F_g*) and the load-cell series. Default-suite run, about 3 s wall."""
    out = tmp_path / "A2d"
    subprocess.run(lmpsed_cmd("run", CASES / "A2d_rho2800_ds0.01.toml", "--out", out, "--quiet"), check=True,
                   capture_output=True)
    res = json.loads((out / "results.json").read_text())
    m = res["metrics"]
    assert res["status"] == "ok"
    for k in ("submerged_weight_exact", "load_cell_force", "error_pct", "psi_eq", "wall_time_s"):
        assert k in m
    assert m["submerged_weight_exact"] == pytest.approx(12.494, abs=1e-3)
    assert m["error_pct"] == pytest.approx(100 * (m["load_cell_force"] - 12.494) / 12.494, abs=0.01)
    assert abs(m["error_pct"]) <= 1.0, m
    with h5py.File(out / "timeseries.h5") as h5:
        assert len(h5["grain1/load_cell_force_y"]) == len(h5["time"]) > 500


def test_case_a_2d_ds001_heavy_sphere_reading_is_settled(tmp_path):
    """The same configuration run for 20 s, the force averaged over [15, 20] s (about 8 s wall): a reading 14 s
    after the one psi_eq was calibrated on (so not calibrated on itself); the calibrated
    heavy-sphere reading holds once the corona has settled (measured -0.67 %, drift -0.6 % of F_g* across the
    window), unlike the light spheres' (docs/buoyancy.md, "Is the reading settled?")."""
    out = tmp_path / "A2d20"
    subprocess.run(lmpsed_cmd("run", CASES / "A2d_rho2800_ds0.01.toml", "--out", out, "--quiet",
                              "--set", "run.time=20.0", "--set", "analysis.window=[15.0, 20.0]"),
                   check=True, capture_output=True)
    m = json.loads((out / "results.json").read_text())["metrics"]
    assert m["averaging_window"] == [15.0, 20.0]
    assert abs(m["error_pct"]) <= 1.0, m
    assert abs(m["load_cell_drift_pct"]) <= 2.0, m


# -- the resolved coupling (issue 26): boundary particles, nothing calibrated ------------------------------------
def test_resolved_case_files_are_the_generators(tmp_path):
    """cases/buoyancy/resolved/ is what write_resolved_case_files() writes: every case-A density in 2D (3
    resolutions) and 3D (2), B and C; boundary particles, no MLJ field, the settled protocol."""
    paths = B.write_resolved_case_files(tmp_path)
    assert len(paths) == 12 + 8 + 8
    for p in paths:
        assert (CASES / "resolved" / p.name).read_text() == p.read_text(), p.name
        case = load_case(p)
        assert case.coupling.method == "boundary_particles" and case.run.time == 20.0
        assert tuple(case.analysis.window) == (15.0, 20.0)
        assert case.fluid.density_diffusion_variant == "fourtakas" and case.fluid.density_diffusion_limiter == "global"


def test_compressed_water_reference_is_archimedes_in_tait_water():
    """The model's water is weakly compressible: at the sphere's depth (0.05 m, c_s = 14 m/s) Tait (4.39) gives
    rho = rho_0 (1 + rho_0 g 0.05 / B)^(1/7), B = c_s^2 rho_0 / 7, i.e. 0.25 % denser, and the exact submerged
    weight in that fluid is (rho_s - rho) g pi r_s^2: 2.5 % of F_g* for rho_s = 900."""
    case = load_case(CASES / "resolved" / "A2d_rho900_ds0.01.toml")
    ref = B.case_reference(case, build_system(case))
    b = 14.0 ** 2 * B.RHO_F / 7.0
    rho = B.RHO_F * (1.0 + B.RHO_F * 9.81 * 0.05 / b) ** (1.0 / 7.0)
    assert ref["fluid_density_at_sphere"] == pytest.approx(rho, rel=1e-9)
    assert rho / B.RHO_F - 1.0 == pytest.approx(9.81 * 0.05 / 14.0 ** 2, rel=1e-2)   # to first order in g depth / c_s^2
    assert ref["submerged_weight_compressed"] == pytest.approx((900.0 - rho) * 9.81 * math.pi * 0.015 ** 2, rel=1e-9)
    assert ref["submerged_weight_compressed"] / ref["submerged_weight_exact"] - 1.0 == pytest.approx(0.0255, abs=1e-3)


def test_resolved_coupling_light_sphere_buoyancy(tmp_path):
    """Default-suite run (about 20-40 s wall): a light sphere (rho_s = 500) at the coarse resolution ds = 0.01 m
    (D/ds = 3), its surface of boundary particles, nothing calibrated, the settled protocol (20 s, window
    [15, 20] s). Band from the resolution, not from a run: the upthrust is resolved to half a fluid particle's
    weight, |F_lc - F_g*| <= rho_f g ds^2 / 2 = 0.49 N/m (14 % of F_g* = -3.45 N/m; a sphere whose surface does not
    couple reads +6.9 N/m off, one surface shell less about 3 N/m). Settled: the force's standard deviation in
    the window below 1 % of rho_f g V (the light spheres' load cell rang at 57 Hz with a growing amplitude
    without density diffusion) and its drift below 5 % of F_g*. Measured: +0.12 N/m (+3.5 %), std 0.007 N/m."""
    out = tmp_path / "res"
    subprocess.run(lmpsed_cmd("run", CASES / "resolved" / "A2d_rho500_ds0.01.toml", "--out", out, "--quiet"),
                   check=True, capture_output=True)
    m = json.loads((out / "results.json").read_text())["metrics"]
    buoyancy = B.RHO_F * 9.81 * math.pi * 0.015 ** 2
    assert m["submerged_weight_exact"] == pytest.approx(-3.4547, abs=1e-3)
    assert abs(m["delta_F"]) <= 0.5 * B.RHO_F * 9.81 * 0.01 ** 2, m
    assert m["load_cell_force"] < 0.0                       # it is held down: it would rise
    assert m["load_cell_force_std"] <= 0.01 * buoyancy, m
    assert abs(m["load_cell_drift_pct"]) <= 5.0, m
