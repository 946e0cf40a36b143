"""Calibration of any case parameter on any metric: a bracketing root search over short runs.

``calibrate(case_file, out, param, metric, target)`` runs ``lmpsed run CASE --set param=value`` for the values
that :func:`bracket_search` asks for, records every trial in ``out/calibration.json`` and copies the best run to
``out/best``. Nothing here knows an experiment: the metric is any key of the runs' ``results.json["metrics"]``
(e.g. the buoyancy experiment's ``error_pct``, calibrated on ``coupling.psi_eq``), and an optional drift metric
rejects readings that have not settled.
"""
from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
import time
from pathlib import Path


def _trial(case_file, out: Path, param: str, value: float, extra_sets, np_: int, metric: str,
           drift_metric: str | None = None) -> dict:
    """One ``lmpsed run`` with ``param = value``; the metric (and the drift metric) it gave, or a failure."""
    cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(case_file), "--out", str(out), "--quiet",
           "--set", f"{param}={value!r}"] + sum((["--set", s] for s in extra_sets), [])
    if np_ > 1:
        cmd += ["--np", str(np_)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    res_file = out / "results.json"
    res = json.loads(res_file.read_text()) if res_file.exists() else {}
    m = res.get("metrics", {})
    val = m.get(metric)
    ok = proc.returncode == 0 and val is not None and math.isfinite(val)
    return {"value": value, metric: val if ok else None, **({drift_metric: m.get(drift_metric)} if drift_metric else {}),
            "status": "ok" if ok else "failed",
            "error": None if ok else (res.get("error") or proc.stderr[-500:]), "wall_time_s": wall,
            "out": str(out)}


def bracket_search(f, bracket: tuple[float, float], tol: float, max_trials: int,
                   limits: tuple[float, float] = (0.05, 0.95), scan: int = 0, f_many=None) -> None:
    """Search x with |f(x)| <= tol; ``f`` returns the residual (metric - target) or None for a failed run.

    Without ``scan``: the bracket is evaluated first and, without a sign change, widened outwards (within
    ``limits``); then the Illinois variant of regula falsi (a secant step that keeps the root bracketed;
    bisection when a step would leave the bracket) until |f| <= tol or ``max_trials`` evaluations.
    With ``scan = n >= 2``: n equally spaced values across the bracket are evaluated first (through
    ``f_many(xs)`` if given, e.g. in parallel), and regula falsi continues in the sign-changing neighbour
    interval with the smallest |f_a| + |f_b|: for a response that is not a smooth function of x (the corona's
    discrete arrangements, docs/buoyancy.md) the plain search converges on a jump, not on a root. Without a
    sign change on the grid, the remaining trials halve the interval between the closest value and its closer
    neighbour (and switch to regula falsi as soon as a sign change appears).
    The caller records the evaluations; this function only decides where to evaluate.
    """
    n = [0]

    def g(x):
        n[0] += 1
        return f(x)

    a, b = sorted(bracket)
    if scan >= 2:
        xs = [a + (b - a) * k / (scan - 1) for k in range(scan)]
        ys = list(f_many(xs)) if f_many else [f(x) for x in xs]
        n[0] += len(xs)
        if any(y is not None and abs(y) <= tol for y in ys):
            return
        pts = dict(zip(xs, ys))
        while True:
            xs = sorted(x for x in pts if pts[x] is not None)
            ys = [pts[x] for x in xs]
            pairs = [(abs(ys[k]) + abs(ys[k + 1]), k) for k in range(len(xs) - 1) if ys[k] * ys[k + 1] <= 0]
            if pairs or n[0] >= max_trials or not xs:
                break
            # no sign change: refine next to the closest value, towards its closer neighbour
            k = min(range(len(xs)), key=lambda i: abs(ys[i]))
            nb = [i for i in (k - 1, k + 1) if 0 <= i < len(xs)]
            if not nb:
                return
            j = min(nb, key=lambda i: abs(ys[i]))
            x = 0.5 * (xs[k] + xs[j])
            if abs(x - xs[k]) < 1e-4:
                return
            pts[x] = g(x)
            if pts[x] is not None and abs(pts[x]) <= tol:
                return
        if not pairs:
            return
        k = min(pairs)[1]
        a, fa, b, fb = xs[k], ys[k], xs[k + 1], ys[k + 1]
    else:
        fa, fb = g(a), g(b)
        # a failed run (too stiff a law for the time step, lost particles) moves that end towards the other
        while (fa is None) != (fb is None) and n[0] < max_trials and abs(b - a) > 1e-3:
            if fa is None:
                a = 0.5 * (a + b)
                fa = g(a)
            else:
                b = 0.5 * (a + b)
                fb = g(b)
        step = b - a
        seen = [a, b]

        def was_seen(x):
            return any(abs(x - y) <= 1e-9 * max(1.0, abs(y)) for y in seen)
        while fa is not None and fb is not None and fa * fb > 0 and n[0] < max_trials:
            if abs(fa) <= tol or abs(fb) <= tol:
                break
            # widen towards the side where the metric gets closer to the target; stop when that side was
            # evaluated already (the closest value lies between evaluated ones: no sign change to follow)
            if abs(fa) < abs(fb) and a > limits[0]:
                x = max(limits[0], a - step)
                if was_seen(x):
                    break
                a, b, fb = x, a, fa
                fa = g(a)
            elif b < limits[1]:
                x = min(limits[1], b + step)
                if was_seen(x):
                    break
                a, fa, b = b, fb, x
                fb = g(b)
            else:
                break
            seen.append(x)
    side = 0
    while (fa is not None and fb is not None and fa * fb <= 0 and n[0] < max_trials
           and min(abs(fa), abs(fb)) > tol):
        x = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
        if not (min(a, b) < x < max(a, b)) or abs(b - a) < 1e-4:
            x = 0.5 * (a + b)
        fx = g(x)
        if fx is None:
            break
        if fx * fb < 0:
            a, fa = b, fb
            side = 0
        else:
            fa = fa / 2 if side == -1 else fa     # Illinois: halve the stale end's value
            side = -1
        b, fb = x, fx


def calibrate(case_file, out, param: str = "coupling.psi_eq", metric: str = "error_pct", target: float = 0.0,
              bracket: tuple[float, float] = (0.3, 0.6), tol: float = 0.5, max_trials: int = 10,
              limits: tuple[float, float] = (0.05, 0.95), extra_sets=(), np_: int = 1, scan: int = 0,
              jobs: int = 1, max_drift: float | None = None, drift_metric: str | None = None, log=print) -> dict:
    """Find ``param`` with ``metric`` = ``target`` (within ``tol``) by a bracketing root search on short runs.

    The search is :func:`bracket_search` (optionally after a scan of ``scan`` values, run ``jobs`` at a time).
    Every trial (value, metric, force, wall time, run folder) is recorded in ``calibration.json``; the best
    trial's run is copied to ``out/best`` and its results.json gets a ``calibration`` entry with the calibrated
    value. With ``max_drift`` a trial whose ``drift_metric`` (a metric of the run that says how much its reading
    still changes across its window, e.g. the load cell's ``load_cell_drift_pct``) exceeds it in magnitude is
    recorded as ``"drifting"`` and counts as no reading: the search does not follow it and it cannot be the
    calibrated value (a drifting reading that crosses the target in the window is not a calibration,
    docs/buoyancy.md).
    """
    from concurrent.futures import ThreadPoolExecutor

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    trials: list[dict] = []

    if max_drift is not None and not drift_metric:
        raise ValueError("calibrate: max_drift needs drift_metric (the metric that measures the drift)")

    def settled(tr):
        d = tr.get(drift_metric) if drift_metric else None
        return max_drift is None or (d is not None and abs(d) <= max_drift)

    def record(tr, x):
        if tr[metric] is not None and not settled(tr):
            tr["status"] = "drifting"
        trials.append(tr)
        y = tr[metric] if tr["status"] == "ok" else None
        shown = 'FAILED' if tr[metric] is None else f"{tr[metric]:+.3f}"
        if tr["status"] == "drifting":
            shown += f" (drifting: {drift_metric} = {tr[drift_metric]:+.3g}, no reading)"
        log(f"  trial {len(trials):2d}: {param} = {x:.5f} -> {metric} = {shown}  ({tr['wall_time_s']:.1f} s)")
        _save(out, case_file, param, metric, target, trials, None, max_drift=max_drift, drift_metric=drift_metric)
        return None if y is None else y - target

    def run(x, k):
        return _trial(case_file, out / f"trial{k:02d}", param, round(float(x), 6), extra_sets, np_, metric,
                      drift_metric)

    def f(x):
        return record(run(x, len(trials) + 1), x)

    def f_many(xs):
        k0 = len(trials) + 1
        with ThreadPoolExecutor(max(1, jobs)) as pool:
            done = list(pool.map(lambda kx: run(kx[1], k0 + kx[0]), enumerate(xs)))
        return [record(tr, x) for tr, x in zip(done, xs)]

    bracket_search(f, bracket, tol, max_trials, limits, scan=scan, f_many=f_many)
    ok = [t for t in trials if t["status"] == "ok"]
    best = min(ok, key=lambda t: abs(t[metric] - target)) if ok else None
    summary = _save(out, case_file, param, metric, target, trials, best, tol, max_drift, drift_metric)
    if best is not None:
        dest = out / "best"
        if dest.exists():
            shutil.rmtree(dest)
        shutil.copytree(best["out"], dest)
        res = json.loads((dest / "results.json").read_text())
        res["calibration"] = {k: v for k, v in summary.items() if k != "trials"} | {"trials": trials}
        res["metrics"]["calibrated_" + param.split(".")[-1]] = best["value"]
        (dest / "results.json").write_text(json.dumps(res, indent=2) + "\n")
    return summary


def _save(out, case_file, param, metric, target, trials, best, tol=None, max_drift=None, drift_metric=None) -> dict:
    s = {"case_file": str(case_file), "param": param, "metric": metric, "target": target, "tol": tol,
         "max_drift": max_drift, "drift_metric": drift_metric,
         "calibrated_value": best["value"] if best else None, "best_metric": best[metric] if best else None,
         "converged": bool(best and tol is not None and abs(best[metric] - target) <= tol),
         "n_trials": len(trials), "total_wall_time_s": sum(t["wall_time_s"] for t in trials), "trials": trials}
    (Path(out) / "calibration.json").write_text(json.dumps(s, indent=2) + "\n")
    return s
