"""The calibration's root search (lmpsed.calibration.bracket_search) on analytic responses: it must find the root
of a smooth function within the trial budget, widen a bracket without a sign change without re-running a value,
and, with a scan, find a zero crossing of a response with jumps that the plain search converges past."""
import math

import pytest

from lmpsed.calibration import bracket_search


def recorder(fun):
    calls = []

    def f(x):
        calls.append(x)
        return fun(x)
    return f, calls


def test_smooth_root_found_within_tolerance():
    def smooth(x):
        return 40.0 * (x - 0.4137) + 3.0 * math.sin(7 * x)
    f, calls = recorder(smooth)
    bracket_search(f, (0.3, 0.6), tol=0.05, max_trials=12)
    assert min(abs(smooth(x)) for x in calls) <= 0.05
    assert len(calls) <= 12


def test_widening_finds_a_root_outside_the_bracket():
    f, calls = recorder(lambda x: x - 0.72)
    bracket_search(f, (0.3, 0.5), tol=1e-3, max_trials=10)
    assert min(abs(x - 0.72) for x in calls) <= 1e-3


def test_widening_stops_when_the_closest_value_is_inside():
    """A response whose |f| is smallest between the bracket ends, with no sign change anywhere (all readings
    of one sign, as A2d rho 500 ds 0.0025): the search must not evaluate the same value twice."""
    f, calls = recorder(lambda x: -5.0 - 100.0 * (x - 0.37) ** 2)
    bracket_search(f, (0.38, 0.44), tol=1.0, max_trials=8)
    rounded = [round(x, 9) for x in calls]
    assert len(rounded) == len(set(rounded)), calls
    assert len(calls) == 3          # the two ends, one widening to the left, then stop


def test_scan_finds_the_crossing_the_jumps_hide():
    """A staircase whose big jump crosses zero (the plain regula falsi converges onto it, never below tol)
    plus a small sign change elsewhere: the scan picks the small crossing."""
    def stair(x):
        if x < 0.45:
            return 8.0 - 60.0 * (x - 0.3)          # 8 .. -1 across [0.3, 0.45): crosses 0 at 0.4333
        return 6.0 if x < 0.5 else -6.0             # jumps
    f, calls = recorder(stair)
    bracket_search(f, (0.3, 0.6), tol=0.2, max_trials=12, scan=7)
    assert min(abs(stair(x)) for x in calls) <= 0.2
    assert len(calls) <= 12
    assert all(abs(a - b) < 1e-12 for a, b in zip(calls[:7], [0.3 + 0.05 * k for k in range(7)]))


def test_scan_uses_f_many_for_the_grid():
    seen = []

    def f_many(xs):
        seen.append(list(xs))
        return [x - 0.5 for x in xs]
    f, calls = recorder(lambda x: x - 0.5)
    bracket_search(f, (0.0, 1.0), tol=1e-9, max_trials=5, scan=5, f_many=f_many)
    assert seen == [[0.0, 0.25, 0.5, 0.75, 1.0]] and calls == []     # 0.5 is on the grid: nothing more


def test_scan_without_sign_change_refines_next_to_the_closest_value():
    """All readings of one sign on the grid (A2d rho 500 ds 0.0025: -5.0 .. -11 %, closest -1.08 % at 0.39):
    the rest of the budget goes between the closest value and its closer neighbour, where a narrow dip crosses."""
    def dip(x):
        return -5.0 + 6.0 * math.exp(-((x - 0.383) / 0.006) ** 2)      # crosses zero only within +-0.0026 of 0.383
    f, calls = recorder(dip)
    bracket_search(f, (0.30, 0.45), tol=0.2, max_trials=12, scan=6)
    assert len(calls) <= 12
    assert min(abs(dip(x)) for x in calls) <= 0.2, [(round(x, 4), round(dip(x), 2)) for x in calls]


def test_calibrate_does_not_accept_a_drifting_reading(tmp_path, monkeypatch):
    """lmpsed.calibration.calibrate with max_drift on a drift metric (here the load cell's): a trial that hits the target while its reading still drifts
    (what the 6 s protocol did for the light spheres, docs/buoyancy.md) is recorded as "drifting" and is not
    the calibrated value; the settled trial closest to the target is."""
    import json

    import lmpsed.calibration as B

    def fake_trial(case_file, out, param, value, extra_sets, np_, metric, drift_metric=None):
        out.mkdir(parents=True)
        err, drift = (0.1, 30.0) if abs(value - 0.45) < 1e-9 else (10.0 * (value - 0.45) / 0.05 + 2.0, 0.5)
        (out / "results.json").write_text(json.dumps({"metrics": {metric: err}}))
        return {"value": value, metric: err, "load_cell_force": None, "load_cell_drift_pct": drift,
                "status": "ok", "error": None, "wall_time_s": 1.0, "out": str(out)}

    monkeypatch.setattr(B, "_trial", fake_trial)
    s = B.calibrate("case.toml", tmp_path / "a", bracket=(0.4, 0.5), tol=0.5, max_trials=5, scan=3,
                    max_drift=5.0, drift_metric="load_cell_drift_pct", log=lambda m: None)
    statuses = {t["value"]: t["status"] for t in s["trials"]}
    assert statuses[0.45] == "drifting"
    # the settled ends 0.40 (-8 %) and 0.50 (+12 %) bracket the root 0.44 of the settled response
    assert s["calibrated_value"] == pytest.approx(0.44, abs=1e-6) and s["converged"]
    # without the criterion the drifting crossing is taken
    s0 = B.calibrate("case.toml", tmp_path / "b", bracket=(0.4, 0.5), tol=0.5, max_trials=5, scan=3,
                     log=lambda m: None)
    assert s0["calibrated_value"] == 0.45 and s0["converged"]
