"""Parameter sweeps: the product of a grid of case values, one ``lmpsed run`` per point, one table.

``lmpsed sweep CASE [CASE ...] --grid key=v1,v2 [--grid key2=...] [--jobs J] [--out DIR] [--metric NAME ...]``
runs every point of the product (J at a time, each its own process; several case files are one more axis of it)
into ``DIR/<point>/``, and writes ``DIR/sweep.csv``,
``DIR/sweep.md`` (the grid values and the chosen metrics of each point, with its status and wall time),
``DIR/sweep.png`` (the first metric against the first grid key, a line per value of the others) and
``DIR/sweep.json`` (the grid and the points). A point whose ``results.json`` says ``"ok"`` is not run again, so a
sweep that was killed goes on where it stopped when started again; a point that was interrupted with a checkpoint
is resumed from it, any other unfinished point is run anew.
"""
from __future__ import annotations

import csv
import itertools
import json
import math
import re
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path


def parse_grid(items: list[str]) -> list[tuple[str, list]]:
    """``["fluid.alpha=0.01,0.02", ...]`` -> [("fluid.alpha", [0.01, 0.02]), ...] (values as TOML, as ``--set``;
    a list value is written in brackets and not split: ``grains.0.center=[0.07,0.3],[0.08,0.3]``)."""
    from .scenario import CaseError, parse_override

    grid = []
    for item in items:
        if "=" not in item:
            raise CaseError(f"--grid {item!r}: expected key=v1,v2,..., e.g. fluid.alpha=0.01,0.02")
        key, raw = item.split("=", 1)
        parts = _split_top(raw)
        if not parts or any(not p.strip() for p in parts):
            raise CaseError(f"--grid {item!r}: empty value in the list")
        values = [parse_override(f"{key}={p.strip()}")[1] for p in parts]
        if key.strip() in dict(grid):
            raise CaseError(f"--grid {key.strip()}: given twice")
        grid.append((key.strip(), values))
    return grid


def _split_top(raw: str) -> list[str]:
    """Split at commas outside brackets and quotes."""
    out, depth, cur, quote = [], 0, "", None
    for ch in raw:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append(cur)
            cur = ""
            continue
        cur += ch
    out.append(cur)
    return out


def points(grid) -> list[dict]:
    """The product of the grid: one {key: value} per point, the last key varying fastest."""
    keys = [k for k, _ in grid]
    return [dict(zip(keys, combo)) for combo in itertools.product(*[v for _, v in grid])]


def point_name(point: dict) -> str:
    """A folder name for a point: ``alpha-0.01_spacing-0.005`` (last part of each key; the full key where two
    last parts are equal)."""
    tails = [k.split(".")[-1] for k in point]
    names = [k.replace(".", "-") if tails.count(k.split(".")[-1]) > 1 else k.split(".")[-1] for k in point]
    txt = "_".join(f"{n}-{_fmt(v)}" for n, v in zip(names, point.values()))
    return re.sub(r"[^A-Za-z0-9._+-]", "", txt)


def _fmt(v) -> str:
    if isinstance(v, list):
        return "x".join(_fmt(c) for c in v)
    return f"{v:g}" if isinstance(v, float) else str(v)


def _sets(point: dict) -> list[str]:
    return [f"{k}={json.dumps(v) if not isinstance(v, str) else v}" for k, v in point.items()]


def status_of(folder: Path) -> str:
    """``ok`` / ``failed`` / ``interrupted`` / ``running`` / ... from the point's results.json, or ``missing``."""
    try:
        return json.loads((Path(folder) / "results.json").read_text()).get("status", "unknown")
    except (FileNotFoundError, json.JSONDecodeError):
        return "missing"


_RUNNING: dict = {}     # the points' processes now running (pid -> Popen), for the signal forwarding
_STOP = {"signal": None}


def run_point(case_file, folder: Path, point: dict, extra_sets=(), np_: int = 1) -> dict:
    """Run (or resume, or skip if finished) one point; what it did and how long it took."""
    from . import checkpoint

    folder = Path(folder)
    st = status_of(folder)
    if st == "ok":
        return {"action": "skipped", "status": "ok", "wall_time_s": 0.0}
    lmpsed = [sys.executable, "-m", "lmpsed"]
    if st == "interrupted" and checkpoint.latest(folder) is not None:
        cmd, action = lmpsed + ["resume", str(folder), "--quiet"], "resumed"
    else:
        cmd, action = lmpsed + ["run", str(case_file), "--out", str(folder), "--quiet"] + \
            sum((["--set", s] for s in [*extra_sets, *_sets(point)]), []), "ran"
    if np_ > 1:
        cmd += ["--np", str(np_)]
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if _STOP["signal"] is not None:
        return {"action": "not started", "status": st, "wall_time_s": 0.0}
    with open(folder / "sweep_point.log", "a") as log:
        log.write(f"$ {' '.join(cmd)}\n")
        log.flush()
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        _RUNNING[proc.pid] = proc
        try:
            proc.wait()
        finally:
            _RUNNING.pop(proc.pid, None)
    return {"action": action, "status": status_of(folder) if proc.returncode == 0 else
            f"{status_of(folder)} (exit {proc.returncode})", "wall_time_s": time.perf_counter() - t0}


def run_sweep(case_file, grid, out, jobs: int = 1, metrics=None, extra_sets=(), np_: int = 1,
              log=print, rerun: bool = False) -> dict:
    """Run every point of ``grid`` (from :func:`parse_grid`) for ``case_file`` (one path, or a list of paths: the
    case files are then one more axis of the product, the points named by their stems) into ``out``; write the table, the
    plot and ``sweep.json``; return the summary (``points``: case, grid values, status, action, metrics).
    ``rerun``: run every point again (a timing benchmark), else finished points are skipped."""
    from .scenario import load_case

    multi = isinstance(case_file, (list, tuple))    # a list of case files: one more axis, named by their stems
    cases = [Path(c) for c in (case_file if multi else [case_file])]
    if len({c.stem for c in cases}) != len(cases):
        raise ValueError("two case files of the sweep have the same name; a point's folder is named after it")
    if not grid and not multi:
        raise ValueError("a sweep needs a --grid key=v1,v2,... or a list of case files")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    pts = [(c, p) for c in cases for p in points(grid)]
    for c, p in pts:     # every point validated before any run starts (a bad value names its field)
        load_case(c, [*extra_sets, *_sets(p)])
    names = [("_".join(x for x in (c.stem, point_name(p)) if x) if multi else point_name(p)) for c, p in pts]
    if len(set(names)) != len(names):
        raise ValueError("two grid points share a folder name; use values that differ in their text")
    head = {"cases": [str(c) for c in cases], "grid": grid, "extra_sets": list(extra_sets)}
    (out / "sweep.json").write_text(json.dumps({**head, "points": [{"name": n, "case": str(c), "values": p}
                                                                   for n, (c, p) in zip(names, pts)]},
                                               indent=2) + "\n")
    if rerun:
        for n in names:
            if (out / n / "results.json").exists():
                (out / n / "results.json").unlink()
    todo = [i for i, n in enumerate(names) if status_of(out / n) != "ok"]
    log(f"lmpsed: sweep of {', '.join(map(str, cases))}: {len(pts)} points, {len(pts) - len(todo)} finished "
        f"before, {len(todo)} to run ({jobs} at a time) -> {out}")
    done = {i: {"action": "skipped", "status": "ok", "wall_time_s": 0.0} for i in range(len(pts)) if i not in todo}

    def one(i):
        r = run_point(pts[i][0], out / names[i], pts[i][1], extra_sets, np_)
        log(f"  [{names[i]}] {r['action']}: {r['status']} in {r['wall_time_s']:.1f} s")
        return i, r

    with _forward_signals(), ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for i, r in pool.map(one, todo):
            done[i] = r
    rows = []
    for i, (n, (c, p)) in enumerate(zip(names, pts)):
        res = _results(out / n)
        rows.append({"name": n, "case": str(c), "values": ({"case": c.stem} if multi else {}) | p,
                     "status": res.get("status", "missing"), "action": done[i]["action"],
                     "run_wall_time_s": done[i]["wall_time_s"], "wall_time_s": res.get("wall_time_s"),
                     "metrics": res.get("metrics", {})})
    chosen = list(metrics) if metrics else _numeric_keys(rows)
    if _STOP["signal"] is not None:
        log(f"lmpsed: sweep stopped by signal {_STOP['signal']}: start it again to finish the missing points")
    table_grid = ([("case", [c.stem for c in cases])] if multi else []) + list(grid)
    summary = {**head, "metrics": chosen, "points": rows, "files": write_table(out, table_grid, rows, chosen)}
    (out / "sweep.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return summary


@contextmanager
def _forward_signals():
    """SIGTERM / SIGINT: passed on to the running points (each writes a checkpoint and stops as "interrupted",
    resumed by the next start of the sweep); no new point starts."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _STOP["signal"] = None

    def handler(signum, frame):
        _STOP["signal"] = signum
        for proc in list(_RUNNING.values()):
            proc.send_signal(signum)

    old = {s: signal.signal(s, handler) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _results(folder: Path) -> dict:
    try:
        return json.loads((folder / "results.json").read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return {}


def _numeric_keys(rows) -> list[str]:
    keys = []
    for r in rows:
        for k, v in r["metrics"].items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and k not in keys and k != "wall_time_s":
                keys.append(k)
    return keys


def _cell(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "[" + ", ".join(_cell(c) for c in v) + "]"
    return "" if v is None else str(v)


def write_table(out: Path, grid, rows, metrics) -> list[str]:
    """``sweep.csv``, ``sweep.md`` and ``sweep.png`` of the points; the file names."""
    keys = [k for k, _ in grid]
    head = ["point", *keys, "status", "wall_time_s", *metrics]
    def table(cell):
        return [[r["name"], *[cell(r["values"][k]) for k in keys], r["status"], cell(r["wall_time_s"]),
                 *[cell(r["metrics"].get(m)) for m in metrics]] for r in rows]
    with open(out / "sweep.csv", "w", newline="") as f:    # full precision here, 6 digits in the Markdown
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(table(lambda v: json.dumps(v) if isinstance(v, list) else ("" if v is None else str(v))))
    table = table(_cell)
    md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    md += ["| " + " | ".join(row) + " |" for row in table]
    (out / "sweep.md").write_text("\n".join(md) + "\n")
    files = ["sweep.csv", "sweep.md"]
    if metrics and _plot(out / "sweep.png", grid, rows, metrics[0]):
        files.append("sweep.png")
    return files


def _plot(path: Path, grid, rows, metric: str) -> bool:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key, others = grid[0][0], [k for k, _ in grid[1:]]
    xs = grid[0][1]
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in xs):
        xs_pos = {json.dumps(x): i for i, x in enumerate(xs)}
    else:
        xs_pos = None
    lines: dict = {}
    for r in rows:
        v = r["metrics"].get(metric)
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            continue
        label = ", ".join(f"{k.split('.')[-1]} = {_cell(r['values'][k])}" for k in others) or metric
        x = r["values"][key]
        lines.setdefault(label, []).append((xs_pos[json.dumps(x)] if xs_pos else x, v))
    if not lines:
        return False
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, pts in lines.items():
        pts.sort()
        ax.plot(*zip(*pts), "o-", label=label)
    if xs_pos:
        ax.set_xticks(range(len(xs)), [_cell(x) for x in xs])
    ax.set_xlabel(key)
    ax.set_ylabel(metric)
    ax.grid(alpha=0.3)
    if others:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
