"""Issue 7: settling velocity (thesis section 5.3), case A (2D, ds = 0.01 m) in the default suite.

Shortened calming (release at 0.5 s instead of 2 s: with density diffusion the still tank's kinetic energy has
dropped below 0.04 J by then, measured) and 0.9 s of fall; about 10-20 s on one core.

Band: the coarse case A is far from the 0.76 m/s target (thesis 0.262 m/s; lmpsed 0.34 m/s with the full 2 s
of calming, docs/settling.md). The test asserts that a steady window is found, that the terminal velocity lies in
0.25 .. 0.50 m/s (between the thesis' value and 2/3 of the target: a regression of the coupling or of the SPH
either stops the sphere or lets it fall freely, both outside the band), that the fluid force balances the weight
in the steady window within 15% (the definition of terminal velocity), and that the analysis' steady-window
criterion works on synthetic data.
"""
import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.dumps import read_dump_frames
from lmpsed.experiments.settling import steady_window, wake_rings

CASE = ROOT / "cases" / "settling" / "A.toml"
SHORT = ["--set", "grains.0.hold_until=0.5", "--set", "run.time=1.4", "--quiet"]


@pytest.fixture(scope="module")
def run_a(tmp_path_factory):
    d = tmp_path_factory.mktemp("settling_A")
    subprocess.run(lmpsed_cmd("run", CASE, "--out", d, *SHORT), check=True, capture_output=True)
    return d, json.loads((d / "results.json").read_text())


def test_case_a_reaches_steady_velocity_in_band(run_a):
    _, res = run_a
    assert res["status"] == "ok"
    m = res["metrics"]
    for key in ("terminal_velocity", "terminal_velocity_target", "relative_error", "steady", "reynolds_number",
                "wall_time_s"):
        assert key in m
    assert m["steady"] is True
    assert 0.25 <= m["terminal_velocity"] <= 0.50
    assert m["terminal_velocity_uncertainty"] < 0.05
    assert m["terminal_velocity_target"] == pytest.approx(0.76, abs=0.005)
    assert m["relative_error"] == pytest.approx(m["terminal_velocity"] / m["terminal_velocity_target"] - 1)
    assert m["fluid_force_over_weight"] == pytest.approx(1.0, abs=0.15)
    # the resolved-flow expectation at the artificial viscosity's nu = alpha h c / 16 (2D; Re ~ 90 here)
    import lmpsed.physics as ph
    nu = 0.01 * 0.015 * 24.0 / 16.0
    assert m["run_kinematic_viscosity"] == pytest.approx(nu, rel=1e-12)
    assert m["terminal_velocity_at_run_viscosity"] == pytest.approx(
        ph.viscous_terminal_velocity(0.015, 2800.0, 998.21, nu, dim=2, diameter_to_width=0.2), rel=1e-12)


def test_report_writes_table_and_plot(run_a, tmp_path):
    d, _ = run_a
    out = subprocess.run(lmpsed_cmd("report", "settling", "--runs", d, "--out", tmp_path),
                         check=True, capture_output=True, text=True).stdout
    md = (tmp_path / "settling.md").read_text()
    assert "| A | standard (calming 0.5 s) | 2 | 0.01 |" in md and "0.262" in md       # our row beside Tab. 5-8
    assert (tmp_path / "settling_velocity.png").stat().st_size > 1000
    import h5py

    with h5py.File(d / "timeseries.h5") as f:
        assert "grain1/force_fluid_y" in f
    assert "settling.md" in out


def test_steady_window_criterion():
    t = np.linspace(0.0, 1.0, 501)
    v = np.where(t < 0.3, 0.8 * t / 0.3, 0.8) + 0.01 * np.sin(200 * t)   # ramp, then steady with noise
    a, b = steady_window(t, v)
    assert t[a] >= 0.2 and t[b - 1] == pytest.approx(1.0)
    assert np.mean(v[a:b]) == pytest.approx(0.8, rel=0.03)
    assert steady_window(t, 0.1 + 2.0 * t) is None                     # accelerating all the way: none


def test_boundary_particle_coupling_case_a(tmp_path):
    """cases/settling/A_bp.toml (the sphere resolved by boundary particles, coupling.method =
    "boundary_particles"; calming 0.5 s): measured 0.550 +- 0.048 m/s (-28 %; the MLJ law of the thesis gives
    0.34 here; at finer ds the boundary-particle cylinder accelerates through the tank, docs/settling.md).
    Band 0.50 .. 0.70 m/s: surface particles whose density is integrated by
    continuity instead of extrapolated from the water (plain dynamic boundary particles) gave 0.07 m/s, and a
    body without fluid force falls through the tank at > 1 m/s, both far outside."""
    subprocess.run(lmpsed_cmd("run", ROOT / "cases" / "settling" / "A_bp.toml", "--out", tmp_path, "--quiet"),
                   check=True, capture_output=True)
    m = json.loads((tmp_path / "results.json").read_text())["metrics"]
    assert m["coupling_method"] == "boundary_particles"
    assert m["steady"] is True
    assert 0.50 <= m["terminal_velocity"] <= 0.70
    assert m["fluid_force_over_weight"] == pytest.approx(1.0, abs=0.15)


def test_ensemble_summary_statistics():
    """Mean, sample std, standard error and the Student-t 95 % interval (t = 2.776 for 4 degrees of freedom)."""
    from lmpsed.experiments.settling import ensemble_offsets, ensemble_summary

    v = [0.70, 0.72, 0.68, 0.71, 0.69]
    s = ensemble_summary(v, target=0.76)
    sd = np.std(v, ddof=1)
    assert s["mean"] == pytest.approx(0.70) and s["std"] == pytest.approx(sd)
    assert s["standard_error"] == pytest.approx(sd / np.sqrt(5))
    assert s["ci95"] == pytest.approx([0.70 - 2.776 * sd / np.sqrt(5), 0.70 + 2.776 * sd / np.sqrt(5)])
    assert s["relative_error_of_mean"] == pytest.approx(0.70 / 0.76 - 1)
    assert ensemble_offsets(0.01, 4) == pytest.approx([0.0, 0.0025, 0.005, 0.0075])
    with pytest.raises(ValueError, match="at least 2"):
        ensemble_summary([0.7], 0.76)


def test_report_lists_an_ensemble_as_one_row(run_a, tmp_path):
    """A folder with ensemble.json is one row (mean, interval), its members are not listed one by one."""
    import shutil

    d, _ = run_a
    ens = tmp_path / "runs" / "ens_A"
    for k in range(2):
        shutil.copytree(d, ens / f"member{k:02d}")
    (ens / "ensemble.json").write_text(json.dumps({"case": str(CASE), "sets": SHORT[:4], "members": []}))
    subprocess.run(lmpsed_cmd("report", "settling", "--runs", tmp_path / "runs", "--out", tmp_path / "rep"),
                   check=True, capture_output=True)
    md = (tmp_path / "rep" / "settling.md").read_text()
    assert "## Ensembles" in md and "| A | standard | 2 | 0.01 | 2 of 2 |" in md
    assert "| A | standard (calming 0.5 s) |" not in md          # the members are not rows of the run table


@pytest.mark.parametrize("shifting", [0, 2])
def test_particle_shifting_closes_the_void_behind_the_body(tmp_path, shifting):
    """Case A with the hydrostatic split and no background pressure (cases/settling/A_split.toml with
    fluid.hydrostatic_split_background = 0): 0.3-0.4 s after release the first ring of water behind the cylinder,
    [r_s, r_s + ds), is empty and the cylinder falls at 0.46 m/s with the void on its back; with particle
    shifting (fluid.shifting = 2, fix sph/shift) the ring holds about as many particles as ahead of the body and
    the cylinder is at 0.66 m/s, its terminal velocity (measured, benchmarks/settling_wake.py, docs/settling.md).
    The ring's count in one frame scatters (2-7 in the shifted run from frame to frame, 0-2 in the other; a
    round-off change of the shift moved one frame's 4 to 3), so the test takes its mean over the frames of
    [0.8, 0.9] s (6 frames, 0.02 s apart): measured 4.2 and 0.3. Bounds: mean behind <= 1 and w < 0.55 m/s at
    0.9 s without, mean >= 3 (half the 6 ahead of the body) and w > 0.6 m/s with."""
    sets = ["fluid.hydrostatic_split_background=0", f"fluid.shifting={shifting}", "run.time=0.9",
            "output.dump_every=256"]
    cmd = lmpsed_cmd("run", ROOT / "cases" / "settling" / "A_split.toml", "--out", tmp_path, "--quiet",
                     *[a for s in sets for a in ("--set", s)])
    subprocess.run(cmd, check=True, capture_output=True)
    dt = json.loads((tmp_path / "results.json").read_text())["derived"]["timestep"]["dt"]
    frames = [wake_rings(cols, a, radius=0.015)
              for step, _, _, cols, a in read_dump_frames(tmp_path / "dump.lammpstrj") if step * dt >= 0.8 - 1e-9]
    assert len(frames) >= 5
    behind = float(np.mean([f["rings"][0]["behind"] for f in frames]))     # [r_s, r_s + ds)
    w = -frames[-1]["velocity_y"]
    if shifting:
        assert behind >= 3 and w > 0.6
    else:
        assert behind <= 1 and w < 0.55


def test_report_names_the_overrides_of_a_run():
    """A run made with --set is listed with its overrides (parameters against its case file), so that two rows of
    the same case file can be told apart; calming, run time and output are not listed."""
    from lmpsed.scenario import load_case
    from lmpsed.experiments.settling import overrides

    src = ROOT / "cases" / "settling" / "A_split.toml"
    p = load_case(src, ["fluid.shifting=2", "grains.0.hold_until=0.3", "run.time=1.0"]).model_dump(mode="json")
    assert overrides({"source": str(src), "parameters": p}) == ["fluid.shifting=2.0"]
    assert overrides({"source": str(src), "parameters": load_case(src).model_dump(mode="json")}) == []
    assert overrides({"source": "no/such/file.toml", "parameters": p}) == []
