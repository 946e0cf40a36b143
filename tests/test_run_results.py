"""results.json is there from the start of a run ("running", brought up to date after every chunk), so a killed
run leaves one; an exception in the analysis gives status "analysis_failed" with the message; the system a run
saved (system.json, system.npz) is the one the builder made, and post-processing reads it instead of
rebuilding."""
import json
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed import experiments
from lmpsed.builder import build_system, load_system
from lmpsed.scenario import load_case

DEMO = ROOT / "cases" / "demo" / "settling_2d.toml"


def test_killed_run_leaves_results_json_with_status_running(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(lmpsed_cmd("run", DEMO, "--out", out, "--quiet", "--set", "run.time=30"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        res, t0 = None, time.time()
        while time.time() - t0 < 60:
            f = out / "results.json"
            if f.exists():
                res = json.loads(f.read_text())
                if res.get("steps", 0) > 0:
                    break
            time.sleep(0.2)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert res is not None and res["status"] == "running" and res["steps"] > 0
    first = res["steps"]
    time.sleep(0.1)
    res = json.loads((out / "results.json").read_text())       # still a whole, valid file after the kill
    assert res["status"] == "running" and res["steps"] >= first
    assert res["simulated_time"] == pytest.approx(res["steps"] * res["dt"])
    assert (out / "in.lmpsed").exists() and (out / "system.json").exists()


def test_saved_system_is_the_built_one(tmp_path):
    case = load_case(ROOT / "cases" / "buoyancy" / "B2d_rho2800_ds0.01.toml")
    s = build_system(case)
    s.save(tmp_path)
    r = load_system(tmp_path)
    for k in ("x", "type", "diameter", "mass", "rho"):
        assert np.array_equal(getattr(r, k), getattr(s, k)), k
    assert r.to_dict() == s.to_dict()
    assert r.grains[1].centers.shape == (6, 3) and r.walls[0].region.style == "plane"
    from lmpsed.deck import make_deck
    assert make_deck(r, None).text() == make_deck(s, None).text()


def test_analysis_exception_gives_analysis_failed(tmp_path, monkeypatch):
    def metrics(case, system, series):
        raise RuntimeError("no steady window in this test")

    fake = types.SimpleNamespace(NAME="failing", metrics=metrics)
    reg = dict(experiments.registry(), failing=fake)
    monkeypatch.setattr(experiments, "registry", lambda: reg)
    from lmpsed.runner import run_case

    case = load_case(DEMO, ["analysis.kind=failing", "run.time=0.01"])
    res = run_case(case, tmp_path, progress=False)
    assert res["status"] == "analysis_failed"
    assert res["analysis_error"] == "RuntimeError: no steady window in this test"
    on_disk = json.loads((tmp_path / "results.json").read_text())
    assert on_disk["status"] == "analysis_failed" and on_disk["steps"] == res["steps"] > 0


def test_reanalyse_recomputes_the_metrics_from_the_runs_files(tmp_path, monkeypatch):
    # a run whose analysis failed gets its metrics afterwards from its own files, the same as a run whose analysis
    # worked the first time; the run's own record (steps, wall time, files) is kept
    from lmpsed.runner import reanalyse, run_case

    ok = run_case(load_case(DEMO, ["run.time=0.02"]), tmp_path / "ok", progress=False)

    def metrics(case, system, series):
        raise RuntimeError("broken analysis")

    real = experiments.get("settling")
    monkeypatch.setitem(experiments.registry(), "settling", types.SimpleNamespace(NAME="settling", metrics=metrics))
    bad = run_case(load_case(DEMO, ["run.time=0.02"]), tmp_path / "bad", progress=False)
    assert bad["status"] == "analysis_failed"
    monkeypatch.setitem(experiments.registry(), "settling", real)
    again = reanalyse(tmp_path / "bad")
    assert again["status"] == "ok" and "analysis_error" not in again
    assert again["steps"] == bad["steps"] and again["reanalysed"][0]["version"]
    drop = {"wall_time_s", "steps_per_second_mean"}
    assert ({k: v for k, v in again["metrics"].items() if k not in drop}
            == pytest.approx({k: v for k, v in ok["metrics"].items() if k not in drop}, nan_ok=True))
    assert json.loads((tmp_path / "bad" / "results.json").read_text())["status"] == "ok"
    from lmpsed.runner import read_final            # the run's final particle snapshot is still there
    assert read_final(tmp_path / "bad" / "timeseries.h5")["final/x"].shape == (len(load_system(tmp_path / "bad").x), 3)


def test_reports_follow_linked_run_folders(tmp_path):
    # a set of runs gathered by symlinks is found like one of copies; a link back to a parent is not a loop
    import json
    import os

    from lmpsed.analysis import find_run_files
    from lmpsed.experiments.channel.tables import collect

    runs, gathered = tmp_path / "runs", tmp_path / "set"
    for name in ("a", "b", "c"):
        (runs / name).mkdir(parents=True)
        (runs / name / "results.json").write_text(json.dumps({"experiment": "bedload", "metrics": {"x": 1}}))
    gathered.mkdir()
    os.symlink(runs / "a", gathered / "a")
    os.symlink(runs / "c", gathered / "c")
    os.symlink(gathered, gathered / "c" / "back")          # a cycle through the link
    assert [f.parent.name for f in find_run_files(gathered)] == ["a", "c"]
    assert sorted(r["_label"] for r in collect(gathered, "bedload")) == ["a", "c"]
    assert len(find_run_files(runs)) == 3
