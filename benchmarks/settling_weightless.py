"""Settling in weightless water: is the 3D sphere's deceleration with depth set by the hydrostatic pressure?

    .venv/bin/python benchmarks/settling_weightless.py [--case cases/settling/A3D_bp.toml] [--out DIR] [--time 1.3]

Builds the case's deck and changes four things: gravity acts on the grains only; fluid and wall particles start
at the rest density (no hydrostatic compression); the fluid's bottom law is dropped (there is no weight to
carry); the hydrostatic term of fix sph/moving's pressure extrapolation is off. Everything else (particles, time
step, coupling, calming) is the case's. Runs it on the ranks it is started with and writes trajectory.csv
(t, z, w of grain 1) and summary.json into DIR (default runs/benchmarks/weightless_<case>). Compare with the same
case run normally (docs/settling.md: A3D_bp, 0.69 m/s at best, then 0.29 m/s at 0.5 m of fall).
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lmpsed.builder import BOUNDARY, FLUID, build_system  # noqa: E402
from lmpsed.deck import make_deck  # noqa: E402
from lmpsed.engine import Engine, is_root  # noqa: E402
from lmpsed.plugin import build  # noqa: E402
from lmpsed.runner import run_chunks  # noqa: E402
from lmpsed.scenario import load_case  # noqa: E402


def weightless_setup(text: str) -> str:
    lines = []
    for line in text.splitlines():
        if re.match(r"fix\s+\S+\s+fluid wall/mlj", line) or line.startswith("fix_modify      fluidwall") \
                or "f_fluidwall" in line:
            continue                                           # no bottom law for weightless water
        line = re.sub(r"^(fix\s+gravity\s+)mobile", r"\1grains", line)
        line = re.sub(r"(sph/moving extrapolate fluid \S+ \S+ \S+) \S+ \S+ \S+", r"\1 0 0 0", line)
        lines.append(line)
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default=str(ROOT / "cases/settling/A3D_bp.toml"))
    p.add_argument("--out", default=None)
    p.add_argument("--time", type=float, default=None, help="simulated time (default: the case's)")
    a = p.parse_args(argv)
    case = load_case(a.case, [f"run.time={a.time}"] if a.time else None)
    out = Path(a.out or ROOT / "runs/benchmarks" / f"weightless_{Path(a.case).stem}")
    out.mkdir(parents=True, exist_ok=True)
    system = build_system(case)
    water = (system.type == FLUID) | (system.type == BOUNDARY)
    system.rho[water] = case.fluid.rest_density
    deck = make_deck(system, str(build()))
    deck.setup = weightless_setup(deck.setup)
    if is_root():
        deck.write(out)
    up = "xyz"[case.dimension - 1]
    zvar, wvar = deck.variables[f"grain1/position_{up}"], deck.variables[f"grain1/velocity_{up}"]
    rows = []
    with Engine(log=out / "log.lammps", plugin=False) as e:
        for step, _ in run_chunks(e, deck, out):
            if step:
                rows.append((step * deck.dt, e.variable(zvar), e.variable(wvar)))
    if is_root():
        (out / "trajectory.csv").write_text("t,z,w\n" + "".join(f"{t:.6g},{z:.8g},{w:.8g}\n" for t, z, w in rows))
        w = [abs(r[2]) for r in rows]
        summary = {"case": a.case, "max_settling_velocity": max(w),
                   "final_velocity": w[-1], "final_position": rows[-1][1], "simulated_time": rows[-1][0]}
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
