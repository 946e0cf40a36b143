"""The open-channel runs of docs/channel.md: cases A, AA (the thesis' calibrated parameters), A_estimated,
AA_estimated (its a-priori estimates), A_recalibrated, AA_developed (lmpsed's), periodic_A,
each 30 s (periodic_A 10 s) from an empty channel, then the report (channel_report.md / .png with steps/s and
particle-steps/s per run).

    python benchmarks/channel_runs.py [--out runs/channel] [--np N] [--only A,AA,...]

The runs are a sweep over the case files (``lmpsed.sweep``): a run that exists with status "ok" is skipped, an
interrupted one is resumed from its checkpoint, so the script can be started again after a stop. The calibration of case A's weir height on the signed mean profile
error (docs/channel.md):

    lmpsed calibrate cases/channel/A.toml --param walls.2.region.hi.1 --target profile_mean_error_pct=0 \\
        --bracket 0.0275 0.0325 --tol 0.5 --max-trials 5 --out runs/channel/calibrate_A_weir
"""
from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from lmpsed.sweep import run_sweep  # noqa: E402

CASES = ["A", "AA", "A_estimated", "AA_estimated", "A_recalibrated", "AA_developed", "periodic_A"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="runs/channel")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--only", default=",".join(CASES))
    args = ap.parse_args()
    out = Path(args.out)
    # the same as: lmpsed sweep cases/channel/{A,AA,...}.toml --out runs/channel (one folder per case file)
    files = [ROOT / "cases" / "channel" / f"{name}.toml" for name in args.only.split(",")]
    run_sweep(files, [], out, jobs=args.jobs, np_=args.np,
              metrics=["profile_rms_error_pct", "flow_depth", "mean_velocity", "steady", "mass_balance_error"])
    subprocess.run([str(Path(sys.executable).parent / "lmpsed"), "report", "channel", "--runs", str(out)],
                   check=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
