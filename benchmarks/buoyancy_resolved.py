"""The resolved coupling's buoyancy (issue 26): every configuration of ``cases/buoyancy/resolved/`` (the sphere's
surface of SPH boundary particles, nothing calibrated, 20 s, window [15, 20] s), then the report.

    .venv/bin/python benchmarks/buoyancy_resolved.py [--only A2d] [--ds 0.01 0.005] [--jobs 2] [--np 1]
                                                     [--runs runs/buoyancy] [--rerun]

Runs go to RUNS/resolved/<name>/ (a finished run is kept unless --rerun), ``--jobs`` at a time with ``--np`` ranks
each; afterwards ``lmpsed report buoyancy --runs RUNS`` has the section "Resolved coupling". Wall times on the
2-core machine (one rank, two runs at a time): 2D 20 s per run at ds = 0.01, 2.5-3 min at 0.005, about 20 min at
0.0025; 3D about 8 min at ds = 0.01 and 2.4 h (one rank) at 0.005.
"""
import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from lmpsed.experiments import buoyancy as B  # noqa: E402

LMPSED = str(Path(sys.executable).parent / "lmpsed")


def run(name, runs, np_, rerun):
    out = runs / "resolved" / name
    res = out / "results.json"
    if res.exists() and not rerun and json.loads(res.read_text()).get("status") == "ok":
        return name, "kept"
    cmd = [LMPSED, "run", str(B.RESOLVED_DIR / f"{name}.toml"), "--out", str(out), "--quiet", "--np", str(np_)]
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    m = json.loads(res.read_text()).get("metrics", {}) if res.exists() else {}
    return name, f"rc {rc} error {m.get('error_pct')} % drift {m.get('load_cell_drift_pct')} % " \
                 f"({m.get('wall_time_s')} s)"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", default="runs/buoyancy")
    p.add_argument("--only", default="", help="name prefix, e.g. A2d")
    p.add_argument("--ds", type=float, nargs="*", default=None)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--rerun", action="store_true")
    a = p.parse_args()
    runs = Path(a.runs)
    names = [B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"]) for c in B.resolved_configurations()
             if B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"]).startswith(a.only)
             and (a.ds is None or any(abs(c["ds"] - d) < 1e-12 for d in a.ds))]
    with ThreadPoolExecutor(a.jobs) as pool:
        for name, line in pool.map(lambda n: run(n, runs, a.np, a.rerun), names):
            print(f"{name}: {line}", flush=True)
    return subprocess.call([LMPSED, "report", "buoyancy", "--runs", str(runs)])


if __name__ == "__main__":
    sys.exit(main())
