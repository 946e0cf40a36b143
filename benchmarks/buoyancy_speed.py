"""Speed benchmark (issue 6): all twelve case-A 2D buoyancy runs (4 densities x 3 resolutions, 6 s simulated
each, psi_eq of the case files) together must finish in under 10 minutes on 2 cores.

    .venv/bin/python benchmarks/buoyancy_speed.py [--jobs 2] [--runs runs/buoyancy/speed] [--set key=value ...]

``--set run.time=20 --set 'analysis.window=[15, 20]'`` times the settled protocol (docs/buoyancy.md, "Is the
reading settled?") instead of the case files' 6 s.

``--jobs 2`` runs two cases at a time (one rank each: sph/taitwater scales better over independent runs than
over a domain split of a few thousand particles). Writes RUNS/speed.json with every run's wall time, the total
elapsed time and the errors; exit status 1 if the total exceeds 600 s.
"""
import argparse
import json
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from lmpsed.experiments import buoyancy as B  # noqa: E402

LMPSED = str(Path(sys.executable).parent / "lmpsed")


def one(c, runs, sets=()):
    name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
    out = runs / name
    t0 = time.perf_counter()
    rc = subprocess.call([LMPSED, "run", str(B.case_path(**c)), "--out", str(out), "--quiet"]
                         + sum((["--set", s] for s in sets), []), stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    m = json.loads((out / "results.json").read_text()).get("metrics", {}) if (out / "results.json").exists() else {}
    print(f"{name}: rc {rc}, {wall:.1f} s, error {m.get('error_pct')}", flush=True)
    return name, {"rc": rc, "wall_time_s": wall, "error_pct": m.get("error_pct"), "psi_eq": m.get("psi_eq")}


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
    t0 = time.perf_counter()
    with ThreadPoolExecutor(a.jobs) as pool:
        res = dict(pool.map(lambda c: one(c, runs, a.sets), cfgs))
    total = time.perf_counter() - t0
    out = {"elapsed_s": total, "limit_s": 600, "jobs": a.jobs, "sets": a.sets, "runs": res,
           "sum_of_run_wall_times_s": sum(r["wall_time_s"] for r in res.values())}
    runs.mkdir(parents=True, exist_ok=True)
    (runs / "speed.json").write_text(json.dumps(out, indent=2) + "\n")
    print(f"all case-A 2D runs: {total:.0f} s elapsed with {a.jobs} jobs (limit 600 s)")
    return 0 if total < 600 else 1


if __name__ == "__main__":
    sys.exit(main())
