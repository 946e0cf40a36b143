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
        from .settling import settling_metrics

        m, r = settling_metrics(case, system, series)
        metrics.update(m), reference.update(r)
    elif kind == "buoyancy":
        from .buoyancy import buoyancy_metrics

        m, r = buoyancy_metrics(case, system, series)
        metrics.update(m), reference.update(r)
    elif kind == "hydrostatic":
        from .hydrostatic import hydrostatic_metrics

        m, r = hydrostatic_metrics(case, system, series)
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
