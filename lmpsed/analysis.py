"""Metrics of a finished run, from its time series (one function per kind of case)."""
from __future__ import annotations

import math

import numpy as np

from . import physics


def analyse_case(case, system, series: dict) -> tuple[dict, dict]:
    """``(metrics, reference)`` for the case's ``[analysis] kind``."""
    kind = case.analysis.kind
    metrics = trajectory_metrics(case, system, series)
    reference = dict(case.analysis.reference)
    if kind == "settling":
        m, r = settling_metrics(case, system, series)
        metrics.update(m), reference.update(r)
    elif kind == "buoyancy":
        from .buoyancy import buoyancy_metrics

        m, r = buoyancy_metrics(case, system, series)
        metrics.update(m), reference.update(r)
    return metrics, reference


def trajectory_metrics(case, system, series) -> dict:
    """Final position and velocity of every single grain, simulated time and step count."""
    out = {"simulated_time": float(series["time"][-1]) if len(series["time"]) else 0.0,
           "steps": int(series["step"][-1]) if len(series["step"]) else 0}
    up = "xyz"[case.dimension - 1]
    for g in system.grains:
        key = f"grain{g.index}/position_{up}"
        if key in series and len(series[key]):
            out[f"grain{g.index}_final_{'vertical'}_position"] = float(series[key][-1])
            out[f"grain{g.index}_initial_vertical_position"] = float(series[key][0])
            out[f"grain{g.index}_final_vertical_velocity"] = float(series[f"grain{g.index}/velocity_{up}"][-1])
    return out


def steady_window(t: np.ndarray, v: np.ndarray, min_duration: float, rel_tol: float = 0.05):
    """Longest trailing window of at least ``min_duration`` in which the velocity is steady.

    Criterion: a linear fit over the window changes by less than ``rel_tol`` of the window mean across the
    window (no trend), found by growing the window backwards from the end. Returns (start index, end index)
    or None when no window of ``min_duration`` qualifies.
    """
    n = len(t)
    if n < 5 or t[-1] - t[0] < min_duration:
        return None
    best = None
    end = n
    for start in range(n - 3, -1, -1):
        if t[end - 1] - t[start] < min_duration:
            continue
        tt, vv = t[start:end], v[start:end]
        mean = np.mean(vv)
        if mean == 0:
            break
        slope = np.polyfit(tt, vv, 1)[0]
        if abs(slope * (tt[-1] - tt[0])) <= rel_tol * abs(mean):
            best = (start, end)
        else:
            break
    return best


def settling_metrics(case, system, series) -> tuple[dict, dict]:
    """Terminal velocity of grain 1 after its release (section 5.3.3): the mean velocity over the steady
    window, its uncertainty (standard error of 10 block means) and whether a steady state was reached;
    only the part of the fall before the grain comes within 2 radii of the bottom is used."""
    g = system.grains[0]
    d = case.dimension
    up = "xyz"[d - 1]
    t = np.asarray(series["time"])
    z = np.asarray(series[f"grain1/position_{up}"])
    v = -np.asarray(series[f"grain1/velocity_{up}"])
    rho_f = case.fluid.rest_density
    gmag = float(np.linalg.norm(case.gravity_vector()))
    sel = (t > g.hold_until) & (z > 2.0 * g.radius)
    metrics: dict = {}
    cd = 0.44 if d == 3 else 1.2
    w_free = float(physics.terminal_velocity(g.radius, g.density, rho_f, cd, dim=d, g=gmag))
    width = case.tank.length if case.tank else case.domain.hi[0] - case.domain.lo[0]
    target = w_free * float(physics.wall_correction(2.0 * g.radius / width))
    reference = {"terminal_velocity_unhindered": w_free, "drag_coefficient": cd,
                 "terminal_velocity_target": target,
                 "wall_correction_factor": float(physics.wall_correction(2.0 * g.radius / width))}
    reference.update(case.analysis.reference)
    target = reference.get("terminal_velocity_target", target)
    metrics["terminal_velocity_target"] = target
    ts, vs = t[sel], v[sel]
    win = steady_window(ts, vs, min_duration=max(0.1, 10 * case.run.output_interval)) if len(ts) > 5 else None
    if win is None:
        metrics.update(terminal_velocity=float(np.max(vs)) if len(vs) else float("nan"), steady=False,
                       terminal_velocity_uncertainty=float("nan"))
    else:
        a, b = win
        vv = vs[a:b]
        blocks = np.array_split(vv, min(10, len(vv)))
        means = np.array([np.mean(bl) for bl in blocks])
        metrics.update(terminal_velocity=float(np.mean(vv)), steady=True,
                       terminal_velocity_uncertainty=float(np.std(means, ddof=1) / math.sqrt(len(means)))
                       if len(means) > 1 else 0.0,
                       steady_window=[float(ts[a]), float(ts[b - 1])])
    w = metrics["terminal_velocity"]
    metrics["relative_error"] = (w - target) / target
    nu = case.fluid.dynamic_viscosity / rho_f
    metrics["reynolds_number"] = abs(w) * 2.0 * g.radius / nu
    return metrics, reference
