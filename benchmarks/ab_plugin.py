"""Two builds of the lmpsed plugin (or one against plain ``sph/taitwater``) on the same case, timed at the same time.

    python benchmarks/ab_plugin.py A.so B.so [--case cases/settling/AA3D_shift.toml] [--set KEY=VALUE ...]
                                   [--rounds 4] [--steps 30]

For changes of a few per cent on a shared 2-core machine whose speed moves by more than that from one minute to
the next: in each round A and B run as two processes at the same time, one per core (``taskset``, the cores
swapped from round to round), each writes the case's deck, runs its set-up (every stage, as
``bench_coupled.py``), waits for the other, and then both time ``--steps`` steps (``run N pre no post no``) side
by side, so that a load on the machine falls on both alike. Printed: each round's seconds per step and B/A, then
the median, mean and spread of B/A. ``plain`` in place of a build runs ``bench_coupled.py``'s plain
``sph/taitwater`` deck on the same particles. A build is a ``lmpsedplugin.so`` copied from the cache
(``python -c "from lmpsed import plugin; print(plugin.build())"`` gives the current one's path). Both processes
share the memory bus, so the ratio of two loops that differ in their memory traffic is that of a loaded machine.
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def one(so: str, case: str, overrides: list[str], steps: int, folder: Path, mine: Path, other: Path) -> float:
    """Time per step of build ``so`` (or ``plain``) on the case, after waiting for the other process."""
    sys.path.insert(0, str(HERE))
    import bench_coupled as bc
    from lmpsed.engine import Engine

    _, system, deck = bc._write(case, overrides, folder)
    with Engine(plugin=(so == "plain")) as e:
        if so == "plain":
            e.commands(bc.plain_deck(folder, deck, system))
        else:
            bc.start_model(e, folder, deck, plugin=so)
        e.command("run 3")
        mine.touch()
        while not other.exists():
            time.sleep(0.01)
        t0 = time.perf_counter()
        e.command(f"run {steps} pre no post no")
        return (time.perf_counter() - t0) / steps


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", help="first build (.so) or 'plain'")
    ap.add_argument("b", help="second build (.so) or 'plain'")
    ap.add_argument("--case", default="cases/settling/AA3D_shift.toml")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--worker", nargs=5, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    for so in (args.a, args.b):
        if so != "plain" and not Path(so).is_file():
            ap.error(f"{so}: no such plugin build (a .so file or 'plain')")
    if args.rounds < 1 or args.steps < 1:
        ap.error("--rounds and --steps must be >= 1")
    if args.worker:
        so, folder, mine, other, out = args.worker
        t = one(so, args.case, args.set, args.steps, Path(folder), Path(mine), Path(other))
        Path(out).write_text(repr(t))
        return 0

    pin = shutil.which("taskset") and (os.cpu_count() or 1) >= 2
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    ratios = []
    with tempfile.TemporaryDirectory(prefix="ab_plugin_") as tmp:
        tmp = Path(tmp)
        for r in range(args.rounds):
            flags = [tmp / f"ready_{r}_{k}" for k in range(2)]
            outs = [tmp / f"time_{r}_{k}" for k in range(2)]
            procs = []
            for k, so in enumerate((args.a, args.b)):
                core = str((k + r) % 2)
                cmd = [sys.executable, __file__, args.a, args.b, "--case", args.case, "--steps", str(args.steps),
                       *[f"--set={s}" for s in args.set],
                       "--worker", so, str(tmp / f"deck_{k}"), str(flags[k]), str(flags[1 - k]), str(outs[k])]
                procs.append(subprocess.Popen((["taskset", "-c", core] if pin else []) + cmd, cwd=ROOT, env=env,
                                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
            logs = [p.communicate()[0] for p in procs]
            if any(p.returncode for p in procs):
                for log in logs:
                    print(log[-3000:], file=sys.stderr)
                return 1
            t = [float(o.read_text()) for o in outs]
            ratios.append(t[1] / t[0])
            print(f"round {r}: A {t[0]:.4f} s/step  B {t[1]:.4f} s/step  B/A {t[1] / t[0]:.4f}", flush=True)
    print(f"B/A median {statistics.median(ratios):.4f}  mean {statistics.mean(ratios):.4f}  "
          f"sd {statistics.pstdev(ratios):.4f}  ({args.rounds} rounds of {args.steps} steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
