"""Cost of the open boundaries (fix sph/inflow + fix sph/outflow) per step: the same 1,920 particles of a 2D stream
(30 rows, ds = 0.01 m) with an inlet buffer and a sink, against the same particles in a box periodic along the flow
without either fix, in one process, best of three interleaved CPU-time measurements (tests/_open_boundaries_script.py).

    python benchmarks/bench_open_boundaries.py [--steps N] [--json]

Prints the steps/s of both and the ratio periodic/open - 1 (the overhead; issue goal <= 5 %)."""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    import _open_boundaries_script as ob

    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        r = ob.bench("bench.data", args.steps)
    r["overhead"] = r["periodic"] / r["open"] - 1.0
    if args.json:
        print(json.dumps(r, indent=1))
    else:
        print(f"open boundaries {r['open']:.0f} steps/s, periodic without them {r['periodic']:.0f} steps/s: "
              f"overhead {100 * r['overhead']:+.1f} % (released {r['released']:.0f}, deleted {r['deleted']:.0f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
