"""A parameter sweep from Python: the demo case at two grain densities, one table of the metrics.

    python examples/sweep_in_python.py [OUT_DIR]

The same as ``lmpsed sweep cases/demo/settling_2d.toml --grid grains.0.density=2000,2800 ...``; run it twice and
the second call finds both points finished and runs nothing.
"""
import sys
from pathlib import Path

from lmpsed.sweep import parse_grid, run_sweep

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples/sweep")
case_file = Path(__file__).resolve().parents[1] / "cases/demo/settling_2d.toml"
summary = run_sweep(case_file, parse_grid(["grains.0.density=2000,2800"]), out,
                    metrics=["max_settling_velocity"], extra_sets=["run.time=0.3", "grains.0.hold_until=0.05"])
for p in summary["points"]:
    print(p["name"], p["status"], p["metrics"].get("max_settling_velocity"))
print((out / "sweep.md").read_text())
speeds = [p["metrics"]["max_settling_velocity"] for p in summary["points"]]
assert speeds[1] > speeds[0], "the heavier grain falls faster"
