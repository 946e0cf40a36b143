"""Is the load-cell reading settled? Case A run as its case file says (its calibrated psi_eq, the thesis' load
cell) for longer than the 6 s of the protocol, the force averaged over every second.

    .venv/bin/python benchmarks/buoyancy_settle.py [--only A2d] [--ds 0.01 0.005] [--time 20] [--jobs 1]
        [--set key=value ...] [--out runs/buoyancy/settle]

For each configuration: the error in the protocol's window [5, 6] s (what the calibration saw), in the last
quarter of the long run, and the error of every 1 s window, so that one sees whether a calibrated reading is a
stationary value or the crossing of a drifting one. Writes OUT/settle.{json,md}.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lmpsed.experiments import buoyancy as B  # noqa: E402


def window_errors(run_dir: Path, time: float) -> dict:
    import h5py

    res = json.loads((run_dir / "results.json").read_text())
    m = res["metrics"]
    fg = m["submerged_weight_exact"]
    dim = res["parameters"]["case"]["dimension"]
    with h5py.File(run_dir / "timeseries.h5") as f:
        t = f["time"][:]
        force = f[f"grain1/load_cell_force_{'xyz'[dim - 1]}"][:]
    err = lambda a, b: float(100.0 * (force[(t >= a) & (t <= b)].mean() - fg) / abs(fg))  # noqa: E731
    return {"F_gstar": fg, "psi_eq": m["psi_eq"], "error_5_6": err(5.0, 6.0),
            "error_last_quarter": err(0.75 * time, time), "drift_last_quarter": m["load_cell_drift_pct"],
            "error_per_second": [err(a, a + 1.0) for a in range(int(time))], "wall_time_s": res["wall_time_s"],
            "status": res["status"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="A")
    ap.add_argument("--ds", type=float, nargs="*")
    ap.add_argument("--time", type=float, default=20.0)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--out", type=Path, default=ROOT / "runs/buoyancy/settle")
    a = ap.parse_args(argv)
    confs = [c for c in B.configurations() if c["case"] == "A"
             and B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"]).startswith(a.only)
             and (not a.ds or c["ds"] in a.ds)]

    def one(c):
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        d = a.out / name
        cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(B.case_path("A", c["dim"], c["rho_s"], c["ds"])),
               "--out", str(d), "--quiet", "--set", f"run.time={a.time!r}",
               "--set", f"analysis.window=[{0.75 * a.time!r}, {a.time!r}]"] + sum((["--set", s] for s in a.sets), [])
        if a.np > 1:
            cmd += ["--np", str(a.np)]
        subprocess.run(cmd, capture_output=True, text=True)
        try:
            return {"name": name, **c, **window_errors(d, a.time)}
        except Exception as exc:   # a failed run is listed, not hidden
            return {"name": name, **c, "status": f"failed: {exc!r}"}

    a.out.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(one, confs))
    (a.out / "settle.json").write_text(json.dumps({"time": a.time, "sets": a.sets, "runs": rows}, indent=1))
    lines = [f"Case A with the case files' psi_eq, {a.time:g} s simulated" + (f" ({' '.join(a.sets)})" if a.sets else ""),
             "", "| configuration | psi_eq | error % in [5, 6] s | error % in the last quarter | its drift % | "
                 "error % per second (from 0 s) |", "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if "error_5_6" not in r:
            lines.append(f"| {r['name']} | – | {r['status']} | | | |")
            continue
        per = " ".join(f"{x:+.1f}" for x in r["error_per_second"])
        lines.append(f"| {r['name']} | {r['psi_eq']:.4f} | {r['error_5_6']:+.2f} | {r['error_last_quarter']:+.2f} | "
                     f"{r['drift_last_quarter']:+.1f} | {per} |")
    (a.out / "settle.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if all("error_5_6" in r for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
