"""Metrics of a finished run, from its time series: the generic trajectory metrics of every run and those of
the case's experiment plug-in (:mod:`lmpsed.experiments`, its ``metrics`` hook)."""
from __future__ import annotations


def find_run_files(root, name: str = "results.json") -> list:
    """Every file ``name`` under ``root``, at any depth, sorted; symlinked folders are followed (a set of runs
    gathered by links is reported like one of copies), each real folder once (no loop through a link to a parent)."""
    import os
    from pathlib import Path

    found, seen = [], set()
    for folder, dirs, files in os.walk(root, followlinks=True):
        real = os.path.realpath(folder)
        if real in seen:
            dirs[:] = []
            continue
        seen.add(real)
        dirs.sort()                                   # the same walk, and the same label for a linked copy, each time
        if name in files:
            found.append(Path(folder) / name)
    return sorted(found)


def run_label(folder, root) -> str:
    """A run's name in a report: its folder's path below ``root``, or the folder's name when it is ``root``."""
    from pathlib import Path

    folder, root = Path(folder), Path(root)
    return str(folder.relative_to(root)) if folder != root else folder.name


def analyse_case(case, system, series) -> tuple[dict, dict]:
    """``(metrics, reference)`` for the case's ``[analysis] kind``."""
    from . import experiments

    metrics = trajectory_metrics(case, system, series)
    reference = dict(case.analysis.reference)
    m, r = experiments.hook(case.analysis.kind, "metrics", case, system, series, default=({}, {}))
    metrics.update(m)
    reference.update(r)
    return metrics, reference


def trajectory_metrics(case, system, series) -> dict:
    """Final position and velocity of every single grain, simulated time and step count."""
    out = {"simulated_time": float(series["time"][-1]) if len(series["time"]) else 0.0,
           "steps": int(series["step"][-1]) if len(series["step"]) else 0}
    up = "xyz"[case.dimension - 1]
    for g in system.grains:
        key = f"grain{g.index}/position_{up}"
        if key in series and len(series[key]):
            out[f"grain{g.index}_final_vertical_position"] = float(series[key][-1])
            out[f"grain{g.index}_initial_vertical_position"] = float(series[key][0])
            out[f"grain{g.index}_final_vertical_velocity"] = float(series[f"grain{g.index}/velocity_{up}"][-1])
    return out


def reanalyse(run_dir, write: bool = False) -> tuple[dict, dict]:
    """The metrics of a finished run computed again from its files (results.json's parameters, the saved system,
    timeseries.h5), e.g. after its experiment's analysis changed; with ``write`` results.json gets them (and a
    ``reanalysed`` note). Nothing is rebuilt or run."""
    import json
    from pathlib import Path

    import numpy as np

    from .builder import _jsonable, load_system
    from .runner import read_final, read_series
    from .scenario import case_from_dict

    run_dir = Path(run_dir)
    res = json.loads((run_dir / "results.json").read_text())
    case = case_from_dict(res["parameters"], source=str(run_dir / "results.json"))
    series = {k: np.asarray(v) for k, v in read_series(run_dir / "timeseries.h5").items()}
    series.update(read_final(run_dir / "timeseries.h5"))
    metrics, reference = analyse_case(case, load_system(run_dir), series)
    if write:
        metrics["wall_time_s"] = res.get("metrics", {}).get("wall_time_s", res.get("wall_time_s"))
        res.update(metrics=metrics, reference=reference, reanalysed=True)
        (run_dir / "results.json").write_text(json.dumps(_jsonable(res), indent=2) + "\n")
    return metrics, reference
