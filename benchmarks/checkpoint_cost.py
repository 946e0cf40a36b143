"""Cost of the checkpoints (lmpsed.checkpoint) on the AA3D settling case: the wall time one checkpoint takes
(LAMMPS write_restart of every atom, the state, the HDF5 append, the atomic rename) against the wall time of the
run between two of them at the default interval (run.checkpoint_interval = 600 s).

    .venv/bin/python benchmarks/checkpoint_cost.py [--case CASE] [--np 2] [--time 0.004] [--every 20]

Runs a piece of the case (``--time`` s simulated, the grain held: the cost does not depend on the motion) twice in
this one command, on the same machine: once with a checkpoint every ``--every`` s of wall time and once with none
but the stages' own (``run.checkpoint_interval = 0``), and reports the measured checkpoints' mean cost, the
fraction of the run's wall time they took at ``--every``, their fraction at the default 600 s interval, the
difference of the two runs' wall times and the restart file's size. Writes runs/benchmarks/checkpoint_cost.json.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "settling" / "AA3D_fourtakas.toml"
DEFAULT_INTERVAL = 600.0


def run(case, out, np_, sets):
    cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(case), "--out", str(out), "--quiet",
           "--np", str(np_)] + sum((["--set", s] for s in sets), [])
    subprocess.run(cmd, check=True, capture_output=True)
    return json.loads((out / "results.json").read_text())


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default=str(CASE))
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--time", type=float, default=0.004, help="simulated seconds of the piece")
    p.add_argument("--every", type=float, default=20.0, help="wall seconds between checkpoints in the timed run")
    p.add_argument("--out", default=str(ROOT / "runs" / "benchmarks" / "checkpoint_cost"))
    a = p.parse_args(argv)
    out = Path(a.out)
    piece = [f"run.time={a.time!r}", "grains.0.hold_until=10.0", "run.output_interval=0.0005"]
    base = run(a.case, out / "none", a.np, piece + ["run.checkpoint_interval=0"])
    timed = run(a.case, out / "every", a.np, piece + [f"run.checkpoint_interval={a.every!r}"])
    ck = timed.get("checkpoints") or {"count": 0, "wall_time_s": 0.0}
    per = ck["wall_time_s"] / ck["count"] if ck["count"] else float("nan")
    size = (out / "every" / "checkpoint" / "restart.lmp").stat().st_size if ck["count"] else 0
    summary = {
        "case": a.case, "ranks": a.np, "particles": timed["particles"]["total"], "steps": timed["steps"],
        "wall_time_without_s": base["wall_time_s"], "wall_time_with_s": timed["wall_time_s"],
        "checkpoints": ck["count"], "seconds_per_checkpoint": per, "restart_file_mb": size / 1e6,
        "fraction_of_wall_time_measured": ck["wall_time_s"] / timed["wall_time_s"],
        "fraction_at_default_interval": per / (DEFAULT_INTERVAL + per),
        "wall_time_difference_of_the_two_runs": timed["wall_time_s"] / base["wall_time_s"] - 1.0,
        "limit": 0.03,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out.parent / "checkpoint_cost.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    return 0 if summary["fraction_at_default_interval"] <= summary["limit"] else 1


if __name__ == "__main__":
    sys.exit(main())
