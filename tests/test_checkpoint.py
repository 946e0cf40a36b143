"""Checkpoints and resume (lmpsed.checkpoint): a run killed with SIGKILL after a checkpoint and resumed ends with
the same results as the uninterrupted run, with a time series without gap or duplicate; also on another number of
ranks and for a case with a grain released mid-run (a rigid body of boundary particles), particle shifting and the
global density-diffusion limiter; SIGTERM writes a checkpoint and "status": "interrupted" within seconds.

Tolerances. Continuing from a checkpoint is exact up to round-off: the first sample after it agrees with the
uninterrupted run to 1e-9 relative (a lost piece of state, e.g. the SPH velocity estimate, shows at 1e-5 there).
Later, round-off differences grow in these flows (free surface, a body entering the water) as they do between 1
and 2 ranks; the end metrics are compared against that scatter, measured in the same test (the 1-rank and the
2-rank uninterrupted runs), not against a band copied from one run."""
import json
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed import checkpoint

DEMO = ROOT / "cases" / "demo" / "settling_2d.toml"
BP = ROOT / "cases" / "settling" / "A_bp.toml"
DEMO_SETS = ["run.time=0.45", "grains.0.hold_until=0.2"]
STREAM = ROOT / "cases" / "channel" / "stream_2d.toml"
STREAM_SETS = ["run.time=0.6", "analysis.window=[0.3,0.6]"]
BED = ROOT / "cases" / "bedload" / "2d_theta0.12.toml"
# without rolling resistance: LAMMPS 2025.7.22 negates the SDS rolling history when a contact changes sides in the
# neighbour list (a symmetric quantity; fixed upstream), which a resume's fresh list does for some contacts
# (src_plugins/fix_restart_forces.md, "Contact history")
BED_SETS = ["run.time=0.08", "grains.1.hold_until=0.02", "run.output_interval=0.001", "material.rolling_friction=0"]
UNRESOLVED = ROOT / "cases" / "bedload" / "2d_unresolved_theta0.12.toml"
UNRESOLVED_SETS = ["run.time=0.08", "grains.1.hold_until=0.02", "run.output_interval=0.001",
                   "coupling.hindrance=di_felice", "coupling.lift_coefficient=0.2"]
BP_SETS = ["run.time=0.2", "grains.0.hold_until=0.05", "fluid.shifting=2", "fluid.density_diffusion=0.1",
           "fluid.density_diffusion_variant=fourtakas", "fluid.density_diffusion_limiter=global", "run.cfl=0.125"]


def _sets(sets):
    return sum((["--set", s] for s in sets), [])


def _run(case, out, sets, np_=1, check=True):
    p = subprocess.run(lmpsed_cmd("run", case, "--out", out, "--quiet", "--np", np_, *_sets(sets)),
                       capture_output=True, text=True, timeout=600)
    assert not check or p.returncode == 0, p.stdout + p.stderr
    return p


def _killed_after_checkpoint(case, out, sets, min_step=1):
    """Start the run with frequent checkpoints, SIGKILL it once a checkpoint past ``min_step`` exists."""
    proc = subprocess.Popen(lmpsed_cmd("run", case, "--out", out, "--quiet",
                                       *_sets(sets + ["run.checkpoint_interval=0.1"])),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.time()
        while time.time() - t0 < 300 and proc.poll() is None:
            ck = checkpoint.latest(out)
            try:    # the running writer may rotate the folder between latest() and the read: look again
                if ck is not None and checkpoint.read_state(ck)["step"] >= min_step:
                    break
            except FileNotFoundError:
                pass
            time.sleep(0.01)
        assert proc.poll() is None, "the run ended before it could be killed"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    res = json.loads((out / "results.json").read_text())
    assert res["status"] == "running"          # killed: no end written
    return checkpoint.read_state(checkpoint.latest(out))


def _resume(out, np_=1):
    p = subprocess.run(lmpsed_cmd("resume", out, "--quiet", "--np", np_), capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return json.loads((out / "results.json").read_text())


def _series(out):
    with h5py.File(out / "timeseries.h5") as f:
        d = {}
        f.visititems(lambda k, v: d.__setitem__(k, v[()]) if hasattr(v, "shape") and not k.startswith("final")
                     else None)
    return d


def _compare(full, full2, cut, state, keys):
    """The resumed run against the uninterrupted one: same samples, exact continuation, end within scatter."""
    a, b, c = _series(full), _series(full2), _series(cut)
    assert np.array_equal(a["step"], c["step"]) and np.all(np.diff(c["step"]) > 0)   # no gap, no duplicate
    k = state["samples"]
    for name in a:
        # the scale of a vector component is that of the vector (a horizontal force that is round-off by symmetry
        # is compared against the vertical one)
        family = [n for n in a if n.rsplit("_", 1)[0] == name.rsplit("_", 1)[0]]
        scale = max(float(np.max(np.abs(a[n]))) for n in family) or 1.0
        assert np.array_equal(a[name][:k], c[name][:k]), name                       # before: the same samples
        diff = float(np.max(np.abs(a[name][k] - c[name][k])))                       # (array series: the largest)
        assert diff <= 1e-9 * scale, (name, a[name][k], c[name][k])                 # exact restart
    ra, rb, rc = (json.loads((d / "results.json").read_text()) for d in (full, full2, cut))
    assert rc["status"] == "ok" and rc["steps"] == ra["steps"] and rc["resumed"][0]["from_step"] == state["step"]
    for m in keys:
        scatter = abs(ra["metrics"][m] - rb["metrics"][m])
        assert abs(rc["metrics"][m] - ra["metrics"][m]) <= 3.0 * scatter + 1e-9 * abs(ra["metrics"][m]), \
            (m, ra["metrics"][m], rb["metrics"][m], rc["metrics"][m])


@pytest.mark.mpi
def test_killed_run_resumes_to_the_uninterrupted_result(tmp_path):
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(DEMO, full, DEMO_SETS)
    _run(DEMO, full2, DEMO_SETS, np_=2)
    state = _killed_after_checkpoint(DEMO, cut, DEMO_SETS, min_step=2000)      # past the release at 0.2 s
    res = json.loads((cut / "results.json").read_text())        # as a SIGTERM would have left it
    res.update(status="interrupted", interrupted_by="SIGTERM", resume_command=f"lmpsed resume {cut}")
    (cut / "results.json").write_text(json.dumps(res))
    _resume(cut)
    _compare(full, full2, cut, state, ["grain1_final_vertical_position", "fluid_force_mean"])
    rc = json.loads((cut / "results.json").read_text())         # the finished run: no stale interruption
    assert "interrupted_by" not in rc and "resume_command" not in rc and rc["resumed"][0]["interrupted_by"] == "SIGTERM"


@pytest.mark.mpi
def test_open_boundary_run_resumes(tmp_path):
    # inlet buffer and sink (fix sph/inflow, sph/outflow: their counters through the restart file, the buffer's
    # atoms by type), a probe line (array series cut and appended to)
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(STREAM, full, STREAM_SETS)
    _run(STREAM, full2, STREAM_SETS, np_=2)
    state = _killed_after_checkpoint(STREAM, cut, STREAM_SETS, min_step=800)
    _resume(cut)
    _compare(full, full2, cut, state, ["mean_velocity", "particles_in", "particles_out", "profile_rms_error_pct"])


@pytest.mark.mpi
def test_substepped_grain_resumes(tmp_path):
    # the demo's grain integrated by fix grain/substep (released at 0.2 s): its last contact forces through the
    # restart file, the water's forces on it through fix restart/forces
    sets = DEMO_SETS + ["run.grain_substeps=2"]
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(DEMO, full, sets)
    assert "grain/substep 2" in (full / "in.lmpsed").read_text()
    _run(DEMO, full2, sets, np_=2)
    state = _killed_after_checkpoint(DEMO, cut, sets, min_step=2000)      # past the release at 0.2 s
    _resume(cut)
    _compare(full, full2, cut, state, ["grain1_final_vertical_position", "fluid_force_mean"])


@pytest.mark.mpi
def test_periodic_bed_resumes(tmp_path):
    # a bed of discs poured on fixed discs in a periodic flume under water (MLJ law with its tanh friction,
    # Fourtakas density diffusion across the periodic seam, tilted gravity), killed after the bed's release; its
    # contacts slip and stick: the history fix restart/forces puts back after the set-up's Coulomb limit (before,
    # 2 checkpoints in 12 differed by 3-5e-8 at the first sample, and more with rolling resistance)
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(BED, full, BED_SETS)
    _run(BED, full2, BED_SETS, np_=2)
    state = _killed_after_checkpoint(BED, cut, BED_SETS, min_step=1000)         # released at step 640
    _resume(cut)
    _compare(full, full2, cut, state, ["transport_rate", "bed_level"])


@pytest.mark.mpi
def test_unresolved_bed_resumes(tmp_path):
    # the unresolved coupling (pair sph/dem/drag with hindrance, lift and the file's turbulent fluctuations, which are
    # a function of the simulation time that the restart file carries) and the water's force on the grains read
    # through fix pair at every step (its post_force copies, it adds nothing: fix restart/forces lets it follow)
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(UNRESOLVED, full, UNRESOLVED_SETS)
    assert "sph/dem/drag force 0" in (full / "in.lmpsed").read_text()
    assert " fluctuations " in (full / "in.lmpsed").read_text()
    _run(UNRESOLVED, full2, UNRESOLVED_SETS, np_=2)
    state = _killed_after_checkpoint(UNRESOLVED, cut, UNRESOLVED_SETS, min_step=1000)      # released at step 640
    _resume(cut)
    _compare(full, full2, cut, state, ["transport_rate", "bed_level"])


@pytest.mark.mpi
def test_resume_on_two_ranks_with_rigid_grain_shifting_and_global_limiter(tmp_path):
    full, full2, cut = tmp_path / "full", tmp_path / "full2", tmp_path / "cut"
    _run(BP, full, BP_SETS)
    _run(BP, full2, BP_SETS, np_=2)
    state = _killed_after_checkpoint(BP, cut, BP_SETS, min_step=1000)          # the grain released at step 640
    assert state["rigid_bodies"]["1"]["vcm"][1] < 0                            # falling
    _resume(cut, np_=2)
    _compare(full, full2, cut, state, ["grain1_final_vertical_position", "max_settling_velocity"])


@pytest.mark.mpi
def test_sigterm_writes_a_checkpoint_and_status_interrupted(tmp_path):
    out = tmp_path / "term"
    proc = subprocess.Popen(lmpsed_cmd("run", DEMO, "--out", out, "--quiet", "--np", 2, "--set", "run.time=30"),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    t0 = time.time()
    while not (out / "results.json").exists() or json.loads((out / "results.json").read_text()).get("steps", 0) < 100:
        assert time.time() - t0 < 120 and proc.poll() is None
        time.sleep(0.1)
    t_sig = time.time()
    proc.send_signal(signal.SIGTERM)
    text, _ = proc.communicate(timeout=60)
    waited = time.time() - t_sig
    res = json.loads((out / "results.json").read_text())
    assert proc.returncode == 128 + signal.SIGTERM, text
    assert res["status"] == "interrupted" and res["interrupted_by"] == "SIGTERM" and waited < 30.0
    assert res["resume_command"] == f"lmpsed resume {out.resolve()}" and "lmpsed resume" in text
    state = checkpoint.read_state(checkpoint.latest(out))
    assert state["step"] == res["steps"] and len(_series(out)["time"]) == state["samples"]


def test_latest_checkpoint_survives_a_crash_between_the_renames(tmp_path):
    for name in (checkpoint.OLD, checkpoint.NEW):        # killed after checkpoint -> checkpoint.old
        (tmp_path / name).mkdir()
        (tmp_path / name / checkpoint.STATE).write_text('{"step": 1}')
    assert checkpoint.latest(tmp_path) is None            # no restart file: not complete
    (tmp_path / checkpoint.OLD / checkpoint.RESTART).write_bytes(b"x")
    (tmp_path / checkpoint.NEW / checkpoint.RESTART).write_bytes(b"x")
    assert checkpoint.latest(tmp_path) == tmp_path / checkpoint.OLD       # the new one may be half written
    (tmp_path / checkpoint.OLD).rename(tmp_path / checkpoint.NAME)
    assert checkpoint.latest(tmp_path) == tmp_path / checkpoint.NAME


def test_resume_without_a_checkpoint_is_refused(tmp_path):
    p = subprocess.run(lmpsed_cmd("resume", tmp_path), capture_output=True, text=True)
    assert p.returncode == 2 and "no run with a checkpoint to resume" in p.stderr and "Traceback" not in p.stderr


@pytest.fixture(scope="module")
def demo_full(tmp_path_factory):
    """The demo's grain held to 0.2 s, then released, to 0.45 s: the uninterrupted run."""
    full = tmp_path_factory.mktemp("demo") / "full"
    _run(DEMO, full, DEMO_SETS)
    return full


def test_finished_run_extended_to_a_later_end(tmp_path, demo_full):
    """``lmpsed resume DIR --until T`` on a finished run: it goes on from its last checkpoint (one inside its last
    stage, after the grain's release at 0.2 s) to T, and is then the run of the case with run.time = T: the same
    steps and samples, the same series before the checkpoint, the exact continuation after it; the extension is
    recorded and run.time is T in both results.json and system.json."""
    full, cut = demo_full, tmp_path / "cut"
    _run(DEMO, cut, ["run.time=0.3", "grains.0.hold_until=0.2", "run.checkpoint_interval=0.05"])
    state = checkpoint.read_state(checkpoint.latest(cut))
    assert 0.201 < state["time"] < 0.301, state           # past the release, at most the end
    at_end = state["step"] == json.loads((cut / "results.json").read_text())["steps"]
    p = subprocess.run(lmpsed_cmd("resume", cut, "--quiet", "--until", 0.45), capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    rc = json.loads((cut / "results.json").read_text())
    # a checkpoint at the old end: its sample, off the grid of output intervals (the last chunk was cut short to
    # land on 0.3 s), is left out
    kept = state["samples"] - 1 if at_end else state["samples"]
    assert rc["extended"][0]["samples_kept"] == kept
    _compare(full, full, cut, dict(state, samples=kept), [])
    assert rc["parameters"]["run"]["time"] == 0.45 and rc["extended"][0]["run_time_before"] == 0.3
    assert json.loads((cut / "system.json").read_text())["run"]["time"] == 0.45


@pytest.mark.mpi
def test_checkpoint_at_a_stage_end_resumes_exactly(tmp_path, demo_full):
    """The checkpoint that a run writes when a stage ends (here the grain's release at 0.2 s, the only one with the
    default wall-time interval): the uninterrupted run sets up afresh as the next stage begins, and so does the
    resume (the carried forces dropped, lmpsed.checkpoint.fresh_setup), here on 2 ranks. The first sample after
    it agrees to 1e-9 of each series' scale (measured: 3e-15); before the fix, the fluid's kinetic energy there
    differed by 2e-4."""
    cut = tmp_path / "cut"
    _run(DEMO, cut, ["run.time=0.3", "grains.0.hold_until=0.2"])
    state = checkpoint.read_state(checkpoint.latest(cut))
    assert abs(state["time"] - 0.2) < 1e-3, state         # the stage's end, not a wall-time checkpoint
    p = subprocess.run(lmpsed_cmd("resume", cut, "--quiet", "--until", 0.45, "--np", 2), capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    _compare(demo_full, demo_full, cut, state, [])


def test_extension_refused_before_it_runs(tmp_path):
    """An end before the checkpoint, a window outside the run, and an end past a grain's release that the run
    never reached (the deck would gain a stage) are refused with the option's name, nothing changed."""
    out = tmp_path / "held"
    _run(DEMO, out, ["run.time=0.15", "grains.0.hold_until=0.2", "run.checkpoint_interval=0.1"])
    before = (out / "results.json").read_text(), (out / "system.json").read_text()
    t_ck = checkpoint.read_state(checkpoint.latest(out))["time"]
    for args, words in ((["--until", 0.5 * t_ck], "must lie beyond the checkpoint"),
                        (["--window", 0.1, 0.2], "T1 <= run.time"),
                        (["--until", 0.45], "the deck would change beyond its last stage")):
        p = subprocess.run(lmpsed_cmd("resume", out, "--quiet", *args), capture_output=True, text=True, timeout=120)
        assert p.returncode == 2 and words in p.stderr and "Traceback" not in p.stderr, p.stderr
        assert ((out / "results.json").read_text(), (out / "system.json").read_text()) == before


def test_analyse_with_another_window(tmp_path):
    """``lmpsed analyse DIR --window T0 T1``: the metrics over that window (recorded in results.json); a window
    past the simulated time is refused."""
    out = tmp_path / "bed"
    _run(BED, out, BED_SETS)
    p = subprocess.run(lmpsed_cmd("analyse", out, "--window", 0.06, 0.08), capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    r = json.loads((out / "results.json").read_text())
    assert r["metrics"]["window"] == [0.06, 0.08] and r["reanalysed"][-1]["window"] == [0.06, 0.08]
    p = subprocess.run(lmpsed_cmd("analyse", out, "--window", 0.06, 0.5), capture_output=True, text=True)
    assert p.returncode == 2 and "the simulated time" in p.stderr


def test_off_grid_end_sample_dropped_once(tmp_path):
    """A checkpoint at an old end whose last chunk was cut short (step 2865 = 1910 + 19 chunks of 48 + 43): its
    sample is left out once (a second --until before the resumed run's own checkpoint drops no other), and a
    checkpoint on the grid of output intervals keeps every sample."""
    from types import SimpleNamespace

    deck = SimpleNamespace(chunk_steps=48,
                           stages=[SimpleNamespace(steps=1910), SimpleNamespace(steps=3000)])
    state = checkpoint._drop_an_off_grid_end_sample(tmp_path, {"step": 2865, "samples": 61}, deck)
    assert state["samples"] == 60
    again = checkpoint._drop_an_off_grid_end_sample(tmp_path, checkpoint.read_state(tmp_path), deck)
    assert again["samples"] == 60
    assert checkpoint._drop_an_off_grid_end_sample(tmp_path, {"step": 1910 + 96, "samples": 50}, deck)["samples"] == 50
