"""Does the coupling converge with resolution at a fixed viscosity? The 2D settling cylinder with a physical
(Morris) shear viscosity and the no-slip surface, against what a resolved flow at that viscosity should settle at.

    .venv/bin/python benchmarks/settling_viscous.py [--labels A AA AAA] [--mu 0.4492] [--jobs 2] [--out DIR]

Runs `cases/settling/<label>_split_noslip.toml` (boundary particles, hydrostatic split with 1000 Pa background,
no-slip in the viscous term) with `fluid.viscosity = "morris"` and the given dynamic viscosity mu [Pa s] for
every label, and compares each terminal velocity with `lmpsed.physics.viscous_terminal_velocity` at nu = mu / rho
(White's Re-dependent cylinder drag, the target's wall factor: the `terminal_velocity_at_run_viscosity` metric).
Default mu = 0.4492 Pa s (nu = 4.5e-4 m^2/s, Re ~ 40): the boundary layer, ~ D / sqrt(Re) = 4.7 mm, is resolved
from ds = 0.005 m on. Writes DIR/viscous.json and DIR/viscous.md (DIR default runs/benchmarks/settling_viscous).
Wall time on one core each: A 15 s, AA 2-7 min, AAA about 30 min.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_one(lmpsed: Path, label: str, mu: float, out: Path) -> dict:
    d = out / label
    cmd = [str(lmpsed), "run", str(ROOT / f"cases/settling/{label}_split_noslip.toml"), "--out", str(d), "--quiet",
           "--set", "fluid.viscosity=morris", "--set", f"fluid.dynamic_viscosity={mu!r}"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    res = json.loads((d / "results.json").read_text()) if (d / "results.json").exists() else {}
    m = res.get("metrics", {})
    return {"label": label, "ds": res.get("parameters", {}).get("fluid", {}).get("spacing"),
            "status": res.get("status", f"failed (exit {proc.returncode})"),
            "terminal_velocity": m.get("terminal_velocity"), "uncertainty": m.get("terminal_velocity_uncertainty"),
            "steady": m.get("steady"), "steady_window": m.get("steady_window"),
            "resolved_flow_velocity": m.get("terminal_velocity_at_run_viscosity"),
            "reynolds_number": m.get("reynolds_number"), "wall_time_s": res.get("wall_time_s"), "dir": str(d)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--labels", nargs="+", default=["A", "AA", "AAA"])
    ap.add_argument("--mu", type=float, default=0.4492)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "runs/benchmarks/settling_viscous")
    args = ap.parse_args(argv)
    lmpsed = Path(sys.executable).parent / "lmpsed"
    args.out.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(lambda lab: run_one(lmpsed, lab, args.mu, args.out), args.labels))
    (args.out / "viscous.json").write_text(json.dumps({"dynamic_viscosity": args.mu, "runs": rows}, indent=1))
    f = lambda x, fmt: "–" if x is None else format(x, fmt)
    lines = [f"Morris viscosity mu = {args.mu:g} Pa s, no-slip split (`<label>_split_noslip.toml`)", "",
             "| case | ds [m] | w_s [m/s] | ± | steady | Re | resolved flow at this viscosity [m/s] | w_s / resolved | "
             "wall time [s] |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        w, ref = r["terminal_velocity"], r["resolved_flow_velocity"]
        ratio = w / ref if w is not None and ref else None
        lines.append(f"| {r['label']} | {f(r['ds'], 'g')} | {f(w, '.3f')} | {f(r['uncertainty'], '.3f')} | "
                     f"{r['steady']} | {f(r['reynolds_number'], '.0f')} | {f(ref, '.3f')} | {f(ratio, '.3f')} | "
                     f"{f(r['wall_time_s'], '.0f')} |")
    (args.out / "viscous.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
