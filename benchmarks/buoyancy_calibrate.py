"""Calibrate psi_eq for buoyancy configurations (Vetsch 2012 section 5.2) one after the other.

    .venv/bin/python benchmarks/buoyancy_calibrate.py [--runs runs/buoyancy] [--only A2d] [--bracket 0.3 0.6]
        [--ds 0.0025] [--tol 0.5] [--max-trials 10] [--scan N --jobs J]

For every selected case-A configuration: ``lmpsed.calibration.calibrate`` (bracketing root search of
coupling.psi_eq for error_pct = 0, every trial recorded) into RUNS/calibrate/<name>/; a configuration already
calibrated there (converged calibration.json) is skipped, so the script can be resumed.
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from lmpsed.experiments import buoyancy as B  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", default="runs/buoyancy")
    p.add_argument("--only", default="A", help="name prefix, e.g. A2d or A3d_rho2800_ds0.01")
    p.add_argument("--ds", type=float, nargs="*", help="only these resolutions")
    p.add_argument("--bracket", type=float, nargs=2, default=[0.3, 0.6])
    p.add_argument("--tol", type=float, default=0.5)
    p.add_argument("--max-trials", type=int, default=10)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--scan", type=int, default=0, help="scan N values across the bracket first (lmpsed calibrate --scan)")
    p.add_argument("--jobs", type=int, default=1, help="scan trials at the same time")
    a = p.parse_args()
    for c in B.configurations():
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        if c["case"] != "A" or not name.startswith(a.only) or (a.ds and c["ds"] not in a.ds):
            continue
        out = Path(a.runs) / "calibrate" / name
        cal = out / "calibration.json"
        if cal.exists() and json.loads(cal.read_text()).get("converged"):
            print(f"{name}: already calibrated", flush=True)
            continue
        print(f"{name}:", flush=True)
        s = B.calibrate(B.case_path(**{k: c[k] for k in ("case", "dim", "rho_s", "ds")}), out,
                        bracket=tuple(a.bracket), tol=a.tol, max_trials=a.max_trials, np_=a.np,
                        scan=a.scan, jobs=a.jobs,
                        log=lambda m: print(m, flush=True))
        print(f"{name}: psi_eq = {s['calibrated_value']} error = {s['best_metric']} converged = {s['converged']} "
              f"({s['n_trials']} trials, {s['total_wall_time_s']:.0f} s)", flush=True)


if __name__ == "__main__":
    main()
