"""``lmpsed check`` (lmpsed.preflight): the time step and every limit of it against lmpsed.physics (CFL h/c_s,
force sqrt(h/g), viscous h^2/nu of (4.46), the MLJ oscillation, the load cell, the Hertz contact time t_c/20 of
(4.99)), the particle counts against the lattices, the memory estimate's arithmetic, the warnings for settings
measured to be unstable, the printed and the JSON numbers, exit 0 on every case file (no probe) and 2 on bad
input, and one timed probe on the demo case."""
import json
import math
import re
import subprocess
import tomllib

import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed import physics
from lmpsed.builder import build_system
from lmpsed.cli import main
from lmpsed.preflight import format_summary, probe, summary
from lmpsed.scenario import case_from_dict, load_case

CASES = ROOT / "cases"
DEMO = CASES / "demo" / "settling_2d.toml"
DAM = CASES / "dambreak" / "dambreak_2d.toml"
CASE_FILES = sorted(CASES.rglob("*.toml"))


def _summary(path, sets=()):
    case = load_case(path, list(sets))
    system = build_system(case)
    return case, system, summary(case, system)


def _row(d, key):
    rows = [r for r in d["timestep"]["limits"] if r["key"] == key]
    assert len(rows) == 1, rows
    return rows[0]


def _g(case):
    return math.sqrt(sum(c * c for c in case.gravity_vector()))


def test_sph_limits_and_counts_of_the_dam_break():
    case, system, d = _summary(DAM)
    f = case.fluid
    h = f.smoothing_ratio * f.spacing
    assert _row(d, "sph_cfl")["value"] == pytest.approx(case.run.cfl * h / f.sound_speed, rel=1e-12)
    assert _row(d, "sph_acceleration")["value"] == pytest.approx(case.run.cfl * math.sqrt(h / _g(case)), rel=1e-12)
    assert not _row(d, "sph_viscous")["applies"]            # artificial viscosity: no nu
    assert not _row(d, "dem_contact_time")["applies"] and not _row(d, "mlj_oscillation")["applies"]
    assert d["timestep"]["dt"] == pytest.approx(case.run.cfl * h / f.sound_speed, rel=1e-12)
    assert _row(d, "sph_cfl")["limiting"] and d["timestep"]["alpha_s_effective"] == pytest.approx(case.run.cfl)
    # the lattices: the column 0.1 x 0.2 m and three walls of 3 ds, at ds = 0.005 m
    n = lambda a, b: round(a / f.spacing) * round(b / f.spacing)                     # noqa: E731
    assert d["counts"]["fluid"] == n(0.1, 0.2) == 800
    assert d["counts"]["boundary"] == n(0.43, 0.015) + 2 * n(0.015, 0.3)
    assert d["counts"]["grains"] == 0 and d["counts"]["grain_surface"] == 0
    assert d["counts"] == {**system.counts, "grain_surface": 0}
    assert d["steps"] == math.ceil(case.run.time / d["timestep"]["dt"] - 1e-9)


def test_viscous_limit_with_water_viscosity():
    case, _, d = _summary(CASES / "settling" / "A_morris.toml")
    f = case.fluid
    h = f.smoothing_ratio * f.spacing
    nu = f.dynamic_viscosity / f.rest_density
    assert _row(d, "sph_viscous")["value"] == pytest.approx(case.run.cfl * h * h / nu, rel=1e-12)


def test_contact_time_mlj_oscillation_and_load_cell():
    # buoyancy B: a sphere on a fixed row of spheres (contacts possible), MLJ coupling, the load cell
    case, system, d = _summary(CASES / "buoyancy" / "B2d_rho2800_ds0.01.toml")
    gs = min(system.grains, key=lambda s: s.radius)
    m = case.material
    E = physics.youngs_modulus_for_penetration(gs.radius, gs.density, m.impact_velocity, m.penetration_ratio,
                                               m.poisson)
    # a 2D disc: the cylinder of unit length on the Hertz law of spheres, its mass pi r^2 rho
    assert gs.mass == pytest.approx(math.pi * gs.radius ** 2 * gs.density, rel=1e-12)
    tc = physics.hertz_contact_time(gs.radius, gs.density, m.impact_velocity, E, m.poisson, mass=gs.mass)
    tc_sphere = physics.hertz_contact_time(gs.radius, gs.density, m.impact_velocity, E, m.poisson)
    assert tc > tc_sphere          # the heavier disc on the same spring: a longer contact
    assert _row(d, "dem_contact_time")["value"] == pytest.approx(tc / 20.0, rel=1e-12)
    assert d["timestep"]["contact_time"] == pytest.approx(tc, rel=1e-12)
    lc = _row(d, "load_cell")
    assert lc["applies"] and lc["value"] == pytest.approx(system.timestep_limits[lc["name"]])
    # MLJ: k from (5.1) with the hydrostatic reference force (5.2.1), the oscillator's stiffness at equilibrium
    g1 = system.grains[0]
    f, h = case.fluid, case.fluid.smoothing_ratio * case.fluid.spacing
    force = (system.derived["water_surface"] - g1.centers[0][1]) * f.rest_density * _g(case) * f.spacing
    k = physics.mlj_stiffness(force, h, case.coupling.psi_eq * h, g1.radius)
    k_eff = 4.0 * k ** 0.25 * force ** 0.75 / (h + g1.radius)
    period = 2 * math.pi * math.sqrt(physics.particle_mass(f.spacing, 2, f.rest_density) / k_eff)
    mlj = [r for r in d["timestep"]["limits"] if r["key"] == "mlj_oscillation" and r["name"].endswith("grain1 (T/20)")]
    assert mlj[0]["value"] == pytest.approx(period / 20.0, rel=1e-9)
    assert d["counts"]["grains"] == 1 + 6            # the sphere and the fixed row
    cands = {r["name"]: r["value"] for r in d["timestep"]["limits"] if r["applies"]}
    assert d["timestep"]["dt"] == pytest.approx(min(cands.values()))


def test_contact_time_shown_where_no_contact_is_possible():
    # one grain in the dam break's column: the particle walls do not act on grains, so no contact can happen
    data = tomllib.loads(DAM.read_text())
    data["grains"] = [{"kind": "sphere", "center": [0.05, 0.1], "radius": 0.01, "density": 2800.0}]
    case = case_from_dict(data)
    system = build_system(case)
    d = summary(case, system)
    row = _row(d, "dem_contact_time")
    assert not row["applies"] and "no grain contact" in row["note"]
    m = case.material
    tc = physics.hertz_contact_time(0.01, 2800.0, m.impact_velocity, 60e9, m.poisson,   # granite, A.1.5
                                    mass=math.pi * 0.01 ** 2 * 2800.0)                # a 2D disc
    assert row["value_if_contact"] == pytest.approx(tc / 20.0, rel=1e-12)
    assert _row(d, "mlj_oscillation")["applies"] and d["counts"]["grains"] == 1


def test_memory_estimate_arithmetic():
    _, system, d = _summary(DAM)
    mem = d["memory"]
    assert mem["atoms"] == d["counts"]["total"] and mem["atoms_allocated"] == 16384      # LAMMPS' DELTA
    assert mem["pair_styles"] == ["sph/taitwater", "sph/delta"] and mem["list_copies"] == 2   # the pair limiter
    assert mem["bytes_total"] == pytest.approx(
        mem["atoms_allocated"] * mem["bytes_per_atom"] + 4 * 2 * mem["neighbour_pairs"], abs=4)
    rc = system.derived["kernel_support"] / system.derived["spacing"] + 0.3     # support + skin, in ds
    assert mem["neighbours_full_per_particle"] == pytest.approx(math.pi * rc * rc - 1)
    assert mem["neighbour_pairs"] == round(0.5 * mem["neighbours_full_per_particle"] * mem["atoms"])
    # the pair limiter runs pair sph/delta as its own pass: its per-atom arrays are counted
    assert any("sph/delta" in k for k in mem["plugin_per_atom"])
    assert mem["bytes_per_atom"] == 216 + 36 + 120
    # the defaults' dam break: one fused pair style (sph/taitwater/delta), one list
    m2 = _summary(CASES / "dambreak" / "dambreak_2d_defaults_a20.toml")[2]["memory"]
    assert m2["pair_styles"] == ["sph/taitwater/delta"] and m2["list_copies"] == 1 and m2["bytes_per_atom"] == 252


@pytest.mark.parametrize("sets, expected", [
    ([], set()),                                                           # the case: measured to run through
    (["fluid.density_diffusion=0"], {"no_density_diffusion"}),
    (["run.cfl=0.25"], {"dambreak_cfl"}),
    (["fluid.density_diffusion_variant=antuono", "fluid.density_diffusion_limiter=none", "run.cfl=0.125"],
     {"dambreak_antuono"}),
    (["fluid.spacing=0.0025", "run.cfl=0.125"], {"dambreak_fine_cfl"}),
])
def test_warnings_of_the_measured_dam_breaks(sets, expected):
    d = _summary(DAM, sets)[2]
    assert {w["id"] for w in d["warnings"]} == expected
    for w in d["warnings"]:
        assert "dambreak" in w["source"] or "README" in w["source"]


@pytest.mark.parametrize("n", [20, 40])
def test_the_defaults_dam_breaks_warn_only_with_the_old_defaults(n):
    path = CASES / "dambreak" / f"dambreak_2d_defaults_a{n}.toml"
    assert _summary(path)[2]["warnings"] == []
    old = ["fluid.density_diffusion=0.0", "fluid.density_diffusion_variant=antuono", "run.cfl=0.25"]
    assert {w["id"] for w in _summary(path, old)[2]["warnings"]} == {"no_density_diffusion"}
    ids = {w["id"] for w in _summary(path, ["fluid.density_diffusion_variant=antuono", "run.cfl=0.25"])[2]["warnings"]}
    assert ids == {"antuono_cfl", "dambreak_cfl", "dambreak_antuono"} | ({"antuono_fine_cfl"} if n == 40 else set())
    ids = {w["id"] for w in _summary(path, ["run.cfl=0.125"])[2]["warnings"]}
    assert ids == (set() if n == 20 else {"dambreak_fine_cfl"})


def test_warnings_of_the_measured_tanks():
    ids = lambda p, s=(): {w["id"] for w in _summary(p, s)[2]["warnings"]}       # noqa: E731
    assert ids(CASES / "hydrostatic" / "tank_2d.toml") == set()
    assert "antuono_force_law_bottom" in ids(CASES / "hydrostatic" / "tank_2d.toml",
                                             ["fluid.density_diffusion_variant=antuono",
                                              "fluid.density_diffusion_limiter=none"])
    assert "fourtakas_fine_cfl" in ids(CASES / "settling" / "AAA_fourtakas.toml", ["run.cfl=0.25"])
    assert ids(CASES / "settling" / "AAA_fourtakas.toml") == set()           # cfl 0.125: measured to run
    # the step actually taken counts: the demo's dt = 0.1675 h/c_s (its cfl)
    d = _summary(DEMO)[2]
    assert d["timestep"]["limit"].startswith("sph_cfl")
    assert d["timestep"]["alpha_s_effective"] == pytest.approx(0.1675, abs=1e-4)
    assert d["timestep"]["alpha_s_effective"] == pytest.approx(d["timestep"]["dt"] * 24.0 / 0.015)


def test_given_dt_lists_the_limits_and_warns_above_them():
    case, _, d = _summary(DAM, ["run.dt=1e-3"])
    ts = d["timestep"]
    assert ts["given"] and ts["dt"] == 1e-3 and ts["smallest_limit"].startswith("sph_cfl")
    assert _row(d, "sph_cfl")["value"] == pytest.approx(case.run.cfl * 0.0075 / 20.0)
    assert "dt_above_limit" in {w["id"] for w in d["warnings"]}


def test_printed_and_json_numbers(capsys):
    case, system, d = _summary(DAM)
    assert main(["check", str(DAM), "--probe-steps", "0", "--json"]) == 0
    j = json.loads(capsys.readouterr().out)
    assert j["timestep"]["dt"] == pytest.approx(d["timestep"]["dt"], rel=1e-12)
    assert j["counts"] == d["counts"] and j["steps"] == d["steps"]
    assert main(["check", str(DAM), "--probe-steps", "0"]) == 0
    text = capsys.readouterr().out
    assert text == format_summary(d) + "\n"
    cfl_line = next(ln for ln in text.splitlines() if ln.startswith("  ") and "sph_cfl h/c_s (4.46)" in ln)
    assert cfl_line.lstrip().startswith("*")                      # the limiting one is marked
    assert float(re.findall(r"([0-9.e+-]+) s$", cfl_line)[0]) == pytest.approx(0.05 * 0.0075 / 20.0, rel=1e-3)
    for label in ("sph_viscous", "sph_acceleration", "mlj_oscillation", "load_cell", "dem_contact_time"):
        assert label in text
    assert "fluid 800," in text and f"total {system.counts['total']:,}" in text
    assert f"= {d['steps']:,} steps" in text and "memory" in text and "warnings   none" in text


@pytest.mark.parametrize("path", CASE_FILES, ids=lambda p: str(p.relative_to(CASES)))
def test_check_exits_0_on_every_case_file(path, capsys):
    assert main(["check", str(path), "--probe-steps", "0"]) == 0
    assert "time step" in capsys.readouterr().out


def test_bad_input_exits_2():
    p = subprocess.run(lmpsed_cmd("check", DEMO, "--set", "run.cfl=0.9", "--probe-steps", "0"),
                       capture_output=True, text=True)
    assert p.returncode == 2 and "run.cfl" in p.stderr and "Traceback" not in p.stderr


def test_probe_on_the_demo_case():
    case = load_case(DEMO)
    d = summary(case, build_system(case))
    p = probe(case, 20)
    assert "error" not in p and p["steps"] == 20 and p["total_steps"] == d["steps"]
    assert p["steps_per_s"] > 0 and p["steps_per_s"] == pytest.approx(20 / p["run_s"])
    assert p["estimated_wall_s"] == pytest.approx(d["steps"] / p["steps_per_s"] + p["setup_s"])
    assert p["atoms_after"] == d["counts"]["total"]
    d["probe"] = p
    assert re.search(r"probe +20 steps in .* steps/s .* for 14,325 steps", format_summary(d))
