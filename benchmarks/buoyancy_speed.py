"""Speed benchmark (issue 6): all twelve case-A 2D buoyancy runs (4 densities x 3 resolutions, 6 s simulated
each, psi_eq of the case files) together must finish in under 10 minutes on 2 cores. The runs are a sweep over
the twelve case files (``lmpsed.sweep``, every point run again: a timing).

    .venv/bin/python benchmarks/buoyancy_speed.py [--jobs 2] [--runs runs/buoyancy/speed] [--set key=value ...]

``--set run.time=20 --set 'analysis.window=[15, 20]'`` times the settled protocol (docs/buoyancy.md, "Is the
reading settled?") instead of the case files' 6 s.

``--jobs 2`` runs two cases at a time (one rank each: sph/taitwater scales better over independent runs than
over a domain split of a few thousand particles). Writes RUNS/speed.json with every run's wall time, the total
elapsed time and the errors; exit status 1 if the total exceeds 600 s.
"""
import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from lmpsed.experiments import buoyancy as B  # noqa: E402
from lmpsed.sweep import run_sweep  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--runs", default="runs/buoyancy/speed")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    a = p.parse_args()
    runs = Path(a.runs)
    cfgs = [{k: c[k] for k in ("case", "dim", "rho_s", "ds")} for c in B.configurations()
            if c["case"] == "A" and c["dim"] == 2]
    cfgs.sort(key=lambda c: c["ds"])          # the long ds = 0.0025 runs first, for a balanced pool
    # the same as: lmpsed sweep cases/buoyancy/A2d_*.toml --jobs 2 --metric error_pct --rerun --out RUNS
    t0 = time.perf_counter()
    s = run_sweep([B.case_path(**c) for c in cfgs], [], runs, jobs=a.jobs, metrics=["error_pct", "psi_eq"],
                  extra_sets=a.sets, rerun=True)
    total = time.perf_counter() - t0
    res = {r["name"]: {"status": r["status"], "wall_time_s": r["run_wall_time_s"],
                       "error_pct": r["metrics"].get("error_pct"), "psi_eq": r["metrics"].get("psi_eq")}
           for r in s["points"]}
    out = {"elapsed_s": total, "limit_s": 600, "jobs": a.jobs, "sets": a.sets, "runs": res,
           "sum_of_run_wall_times_s": sum(r["wall_time_s"] for r in res.values())}
    (runs / "speed.json").write_text(json.dumps(out, indent=2) + "\n")
    print(f"all case-A 2D runs: {total:.0f} s elapsed with {a.jobs} jobs (limit 600 s); table {runs / 'sweep.md'}")
    return 0 if total < 600 and all(r["status"] == "ok" for r in res.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
