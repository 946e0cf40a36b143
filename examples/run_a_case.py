"""Load a case file, change it in Python, run it and read its results.

    python examples/run_a_case.py [OUT_DIR]

The demo case (a 2D cylinder settling in still water, thesis section 5.3) with a lighter grain and a shorter run;
prints the grain's measured settling velocity beside the one its drag law predicts.
"""
import sys
from pathlib import Path

import lmpsed

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples/run_a_case")
case_file = Path(__file__).resolve().parents[1] / "cases/demo/settling_2d.toml"

case = lmpsed.load_case(case_file)                  # validated: a bad value raises lmpsed.CaseError naming it
case.grains[0].density = 2000.0                      # the case is a pydantic model: change it like any object
case.grains[0].hold_until = 0.05
case.run.time = 0.4
case = lmpsed.case_from_dict(case.model_dump())      # validate the changed case again before running it

results = lmpsed.run_case(case, out, progress=False)
m = results["metrics"]
print(f"status {results['status']}: {results['steps']} steps in {results['wall_time_s']:.1f} s")
print(f"fastest settling velocity {m['max_settling_velocity']:.3f} m/s "
      f"(terminal velocity of the drag law at the run's viscosity: {m['terminal_velocity_at_run_viscosity']:.3f} m/s)")
assert results["status"] == "ok"
