"""The water next to a falling cylinder: is it on the body, or has a void opened behind it?

    .venv/bin/python benchmarks/settling_wake.py [--time 0.9] [--out DIR]

Runs 2D case A five ways with particle dumps: boundary particles (`cases/settling/A_bp.toml`, the whole
pressure in the SPH pairs), the hydrostatic split without background pressure (`A_split.toml` with
`fluid.hydrostatic_split_background = 0`) and with it (`A_split.toml` as committed, 1000 Pa), the last two with
particle shifting (`fluid.shifting = 2`, fix sph/shift), and counts the fluid
particles in rings around the cylinder at the given time, ahead of (below) and behind (above) its centre.
Writes DIR/wake.json and prints a table (DIR default runs/benchmarks/settling_wake). About 2 minutes.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lmpsed.dumps import read_dump_frame  # noqa: E402
from lmpsed.experiments.settling import wake_rings  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", type=float, default=0.9)
    ap.add_argument("--out", type=Path, default=ROOT / "runs/benchmarks/settling_wake")
    args = ap.parse_args(argv)
    lmpsed = Path(sys.executable).parent / "lmpsed"
    runs = {"whole pressure in the pairs (A_bp)": ("A_bp", []),
            "split, no background (A_split, 0 Pa)": ("A_split", ["fluid.hydrostatic_split_background=0"]),
            "split, background 1000 Pa (A_split)": ("A_split", []),
            "split, no background, shifting A = 2": ("A_split", ["fluid.hydrostatic_split_background=0",
                                                                 "fluid.shifting=2"]),
            "split, background 1000 Pa, shifting A = 2": ("A_split", ["fluid.shifting=2"])}
    result = {}
    for label, (case, sets) in runs.items():
        d = args.out / (case + "".join("_" + x.split(".")[-1].replace("=", "") for x in sets))
        cmd = [str(lmpsed), "run", str(ROOT / f"cases/settling/{case}.toml"), "--out", str(d), "--quiet",
               "--set", "output.dump_every=256"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, capture_output=True)
        res = json.loads((d / "results.json").read_text())
        dt = res["derived"]["timestep"]["dt"]
        step = int(round(args.time / dt / 256)) * 256
        cols, a = read_dump_frame(d / "dump.lammpstrj", step)
        result[label] = wake_rings(cols, a, radius=0.015) | {"time": step * dt,
                                                        "terminal_velocity": res["metrics"]["terminal_velocity"]}
    (args.out / "wake.json").write_text(json.dumps(result, indent=1))
    print(f"fluid particles around the cylinder at t = {args.time} s (ahead / behind), rings in radii")
    for label, r in result.items():
        cells = "  ".join(f"[{x['ring_radii'][0]:.2f},{x['ring_radii'][1]:.2f}): {x['ahead']:2d} / {x['behind']:2d}"
                          for x in r["rings"])
        print(f"{label:40s} w = {r['velocity_y']:+.3f} m/s  {cells}")


if __name__ == "__main__":
    main()
