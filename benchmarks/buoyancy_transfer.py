"""One psi_eq per (ds, dimension), calibrated on one density, applied to all (issue 6's transferred rule), with the
protocol that makes the load-cell reading a property of the coupling and not of the sphere:

    .venv/bin/python benchmarks/buoyancy_transfer.py --ds 0.01 [--bracket 0.40 0.60 --scan 41] [--time 20]
        [--calibrate-on 900] [--jobs 1] [--out runs/buoyancy/transfer]

* one load cell for every density: c_lc = F_g*(rho_s = 2800) / 1 mm (the thesis' c_lc = F_g* / 1 mm makes the
  light spheres' springs 4-18 times softer, so they move with the start-up transient and the corona settles
  differently for each density, docs/buoyancy.md);
* the water around the sphere laid out body-fitted in the law's equilibrium gap (coupling.body_fitted_fluid);
* ``--time`` s simulated (default 20) and the force averaged over the last quarter (default [15, 20] s): with
  the thesis' 2 s, or our earlier 6 s with the window [5, 6] s, the reading is still drifting (measured, ds 0.01:
  the rho_s = 900 reading calibrated to -0.5 % in [5, 6] s reads +63 % at 20 s; with this protocol the
  rho_s = 2800 reading moves by < 0.01 N/m after 14 s).

psi_eq is calibrated (``lmpsed.calibration.calibrate``, with a scan) on ``--calibrate-on`` (default 900, the
smallest |F_g*| and so the tightest bound: 1 % = 0.007 N/m in 2D), then every density of Tab. 5-3 is run with
it. Writes OUT/<dim>d_ds<ds>/calibrate/ (the trials), OUT/<dim>d_ds<ds>/rho<rho_s>/ (the runs) and
OUT/<dim>d_ds<ds>/transfer.{json,md}.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lmpsed.experiments import buoyancy as B  # noqa: E402

R_S = 0.015    # the sphere of Tab. 5-3


def one_load_cell_stiffness(dim: int) -> float:
    """c_lc = F_g*(rho_s = 2800) / 1 mm [N/m; 2D: N/m per m]: the thesis' rho_s = 2800 spring for every density."""
    return B.submerged_weight_exact(R_S, 2800.0, B.RHO_F, dim) / 1e-3


def protocol_sets(dim: int, time: float) -> list[str]:
    return [f'analysis.load_cell={{grain=1, initial_force="submerged_weight", stiffness={one_load_cell_stiffness(dim)!r}}}',
            "coupling.body_fitted_fluid=true", f"run.time={time!r}",
            f"analysis.window=[{0.75 * time!r}, {time!r}]"]


def run_density(case_file: Path, psi: float, sets: list[str], out: Path) -> dict:
    cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(case_file), "--out", str(out), "--quiet",
           "--set", f"coupling.psi_eq={psi!r}"] + sum((["--set", s] for s in sets), [])
    proc = subprocess.run(cmd, capture_output=True, text=True)
    res = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() else {}
    m = res.get("metrics", {})
    return {"case_file": str(case_file), "status": res.get("status", f"failed (exit {proc.returncode})"),
            **{k: m.get(k) for k in ("submerged_weight_exact", "load_cell_force", "delta_F", "error_pct",
                                     "load_cell_drift_pct", "load_cell_force_std", "averaging_window")},
            "wall_time_s": res.get("wall_time_s")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ds", type=float, required=True)
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--bracket", type=float, nargs=2, default=[0.40, 0.60])
    ap.add_argument("--scan", type=int, default=41)
    ap.add_argument("--max-trials", type=int, default=0, help="default: scan + 6")
    ap.add_argument("--tol", type=float, default=0.5, help="calibration tolerance on error_pct (default 0.5)")
    ap.add_argument("--time", type=float, default=20.0)
    ap.add_argument("--calibrate-on", type=float, default=900.0)
    ap.add_argument("--psi", type=float, help="skip the calibration, apply this psi_eq")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=ROOT / "runs/buoyancy/transfer")
    a = ap.parse_args(argv)
    confs = [c for c in B.configurations() if c["case"] == "A" and c["dim"] == a.dim and c["ds"] == a.ds]
    if not confs:
        ap.error(f"no case-A configuration with dim {a.dim} and ds {a.ds}")
    out = a.out / f"{a.dim}d_ds{a.ds:g}"
    sets = protocol_sets(a.dim, a.time)
    path = lambda rho: B.case_path("A", a.dim, rho, a.ds)   # noqa: E731
    cal = None
    if a.psi is None:
        ref = next((c for c in confs if c["rho_s"] == a.calibrate_on), None)
        if ref is None:
            ap.error(f"--calibrate-on {a.calibrate_on}: no such density at dim {a.dim}, ds {a.ds}")
        cal = B.calibrate(path(ref["rho_s"]), out / "calibrate", bracket=tuple(a.bracket), tol=a.tol,
                          max_trials=a.max_trials or a.scan + 6, extra_sets=sets, scan=a.scan, jobs=a.jobs,
                          log=lambda m: print(m, flush=True))
        psi = cal["calibrated_value"]
        print(f"calibrated on rho_s = {ref['rho_s']:g}: psi_eq = {psi} -> {cal['best_metric']:+.3f} % "
              f"({'converged' if cal['converged'] else 'NOT converged'})", flush=True)
    else:
        psi = a.psi
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: {"rho_s": c["rho_s"], **run_density(path(c["rho_s"]), psi, sets,
                                                                           out / f"rho{c['rho_s']:g}")}, confs))
    summary = {"dim": a.dim, "ds": a.ds, "psi_eq": psi, "protocol": sets, "calibrated_on": a.calibrate_on,
               "calibration": None if cal is None else {k: cal[k] for k in ("calibrated_value", "best_metric",
                                                                          "converged", "n_trials")},
               "runs": rows,
               "within_1pct": sum(1 for r in rows if r["error_pct"] is not None and abs(r["error_pct"]) <= 1.0),
               "within_2pct": sum(1 for r in rows if r["error_pct"] is not None and abs(r["error_pct"]) <= 2.0)}
    (out / "transfer.json").write_text(json.dumps(summary, indent=1))
    f = lambda x, fmt: "–" if x is None else format(x, fmt)   # noqa: E731
    lines = [f"psi_eq = {psi} ({a.dim}D, ds = {a.ds:g} m), calibrated on rho_s = {a.calibrate_on:g}; one load cell "
             f"c_lc = {one_load_cell_stiffness(a.dim):.1f}, body-fitted water, {a.time:g} s, window "
             f"[{0.75 * a.time:g}, {a.time:g}] s", "",
             "| rho_s | F_g* | F_lc - F_g* | error % | drift % | wall time [s] |", "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['rho_s']:g} | {f(r['submerged_weight_exact'], '.4f')} | {f(r['delta_F'], '+.4f')} | "
                     f"{f(r['error_pct'], '+.2f')} | {f(r['load_cell_drift_pct'], '+.2f')} | "
                     f"{f(r['wall_time_s'], '.0f')} |")
    lines += ["", f"within 1 %: {summary['within_1pct']} of {len(rows)}; within 2 %: {summary['within_2pct']} of "
                  f"{len(rows)}"]
    (out / "transfer.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
