"""Still 2D tank (cases/hydrostatic/tank_2d.toml, coarsened to ds = 0.01 m; c_s = 14 m/s, alpha = 0.01,
Fourtakas density diffusion 0.1 with the global energy limiter, alpha_s = 0.125), 2 s: the hydrostatic criteria of issue 5 computed by
lmpsed/experiments/still_tank.py from ``lmpsed run``'s results.json, for the particle bottom, the force-law bottoms with the
missing boundary rows (``tank.bottom_support = "kernel"``) and the thesis' kernel-gradient law alone (``"law"``).

The full-size runs (ds = 0.005 m, 2D and 3D, all bottoms, with and without density diffusion) are in
benchmarks/hydrostatic.py; their table is in docs/sph.md.
"""
import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd

DS = 0.01
CASE = ROOT / "cases" / "hydrostatic" / "tank_2d.toml"


def run(tmp_path_factory, bottom, *sets):
    out = tmp_path_factory.mktemp(f"tank_{bottom}")
    args = ["run", CASE, "--out", out, "--set", f"tank.bottom={bottom}", "--set", f"fluid.spacing={DS}"]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.run(lmpsed_cmd(*args), capture_output=True, text=True, timeout=300)
    res = json.loads((out / "results.json").read_text())
    assert proc.returncode == 0 and res["status"] == "ok", proc.stdout + proc.stderr
    return res


@pytest.fixture(scope="module")
def particles(tmp_path_factory):
    return run(tmp_path_factory, "particles")


@pytest.fixture(scope="module")
def kgrad(tmp_path_factory):
    """the thesis' kernel-gradient law alone (tank.bottom_support = "law")"""
    return run(tmp_path_factory, "kgrad", "tank.bottom_support=law")


@pytest.fixture(scope="module", params=["kgrad", "mlj"])
def kernel_bottom(tmp_path_factory, request):
    """force-law bottom with the missing boundary-particle rows (tank.bottom_support = "kernel", the case's)"""
    return run(tmp_path_factory, request.param, "tank.bottom_support=kernel")


def check_common(res, energy=True):
    m = res["metrics"]
    print({k: v for k, v in m.items() if not k.startswith("pressure_line")})
    assert res["simulated_time"] == pytest.approx(2.0, abs=1e-3)
    assert res["derived"]["timestep"]["limit"] == "sph_cfl h/c_s (4.46)"
    assert m["particles_outside_walls"] == 0                       # no particle crosses a wall
    assert m["mass_conserved_exactly"] and m["fluid_particles_final"] == 200
    assert m["free_surface_deviation_m"] <= DS                      # surface level within ds
    assert abs(m["free_surface_mean_m"] - (0.1 - DS / 2)) <= DS
    # total energy (kinetic + potential + Tait elastic + wall law) falls and never rises between two samples
    # after the first (the case's density diffusion has the "global" limiter, so it cannot raise the energy);
    # in the first 0.01 s, the start from the initial lattice, the time stepping alone may raise it by < 1e-6
    # of itself (measured 9.5e-7 J of 9.8 J with the particle bottom; 1.9e-8 J at half the step)
    if energy:
        assert m["energy_change_j"] < 0
        assert m["energy_increasing_samples_after_start"] == 0 and m["energy_max_increase_after_start_j"] < 0
        assert m["energy_first_interval_change_j"] < 1e-6 * abs(m["energy_start_j"])
    assert m["kinetic_energy_end_j"] < 1e-3 * m["energy_start_j"]   # still water


def test_particle_bottom_hydrostatic(particles):
    check_common(particles)
    assert particles["metrics"]["pressure_error_max_pct"] <= 2.0


def test_kernel_bottom_hydrostatic(kernel_bottom):
    """mlj and kgrad bottoms with the rows' pressure force (law kpress, conservative: the rows' potential is in the
    wall energy): the 2% criterion and the energy criterion met."""
    check_common(kernel_bottom)
    assert kernel_bottom["metrics"]["pressure_error_max_pct"] <= 2.0


def test_kgrad_bottom_stable_and_level(kgrad):
    check_common(kgrad)


@pytest.mark.xfail(strict=True, reason="the thesis' kernel-gradient law alone does not meet the 2% criterion: the "
                   "pressure rises next to the force-law bottom (thesis Fig. 5-4 remarks); measured 7.0% here "
                   "(ds = 0.01 m) and 4.9% at ds = 0.005 m after 2 s, see docs/sph.md")
def test_kgrad_bottom_pressure(kgrad):
    """The 2% pressure criterion for the kernel-gradient bottom (known to fail: strict xfail, so that a fix
    shows up as XPASS)."""
    m = kgrad["metrics"]
    z = np.array(m["pressure_line_z_m"])
    p = np.array(m["pressure_line_pa"])
    pb = kgrad["reference"]["bottom_pressure_pa"]
    err = 100 * (p - 998.21 * 9.81 * (0.1 - z)) / pb
    print("kgrad pressure error % along the line:", np.round(err, 2).tolist())
    assert m["pressure_error_max_pct"] <= 2.0


def test_kgrad_bottom_pressure_bounded(kgrad):
    """What the kernel-gradient bottom does meet: the error is a rise (positive) that stays below 10% of
    rho g H, is largest at the bottom (the thesis' rise next to force-law bottoms), and the profile is within
    2% at mid depth (0.03 < z < 0.07 m; measured at ds = 0.01: 7.0% at the bottom, 0.9-1.6% at mid depth)."""
    m = kgrad["metrics"]
    z = np.array(m["pressure_line_z_m"])
    err = 100 * (np.array(m["pressure_line_pa"]) - 998.21 * 9.81 * (0.1 - z)) / kgrad["reference"]["bottom_pressure_pa"]
    assert m["pressure_error_max_pct"] < 10.0
    assert m["pressure_error_bottom_pct"] > 0
    assert np.argmax(err) == 0
    assert np.all(np.abs(err[(z > 0.03) & (z < 0.07)]) < 2.0)


def test_report_tabulates_the_still_tank_runs(tmp_path):
    """``lmpsed report still_tank``: every still-tank run under the folder in one table, with its metrics as
    results.json has them; runs of other experiments are left out."""
    import json
    import subprocess

    from conftest import lmpsed_cmd

    runs = tmp_path / "runs"
    subprocess.run(lmpsed_cmd("run", ROOT / "cases" / "hydrostatic" / "tank_2d.toml", "--out", runs / "tank",
                              "--quiet", "--set", "run.time=0.02"), check=True, capture_output=True)
    (runs / "other").mkdir()
    (runs / "other" / "results.json").write_text(json.dumps({"experiment": "settling", "status": "ok"}))
    p = subprocess.run(lmpsed_cmd("report", "still_tank", "--runs", runs), capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    text = (runs / "still_tank.md").read_text()
    m = json.loads((runs / "tank" / "results.json").read_text())["metrics"]
    row = next(line for line in text.splitlines() if line.startswith("| tank |"))
    assert "| ok |" in row and f"{m['pressure_error_max_pct']:.3g}" in row and "other" not in text
