"""Buoyancy case A (and B/C) with the pressure-following MLJ (pair mlj/pressure, thesis section 5.5), one psi_eq,
no calibration. Runs one simulation at a time and writes runs/buoyancy_pressure/summary.json and .md.

Variants: `tait`   - reference force from each fluid particle's own Tait pressure (coupling.reference_force =
                     "pressure"), undamped;
          `tait+d` - the same with normal damping d = 1000 ds (2D, N s/m^2) / 1000 ds^2 (3D, N s/m), about 0.3 of
                     critical damping of the MLJ oscillation of one fluid particle;
          `hydro`  - reference force from the hydrostatic pressure at the fluid particle's position
                     ("pressure_hydrostatic").

usage: .venv/bin/python benchmarks/buoyancy_pressure.py [--psi 0.5] [--variants tait tait+d hydro] [--quick]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LMPSED = str(Path(sys.executable).parent / "lmpsed")
CASES = ([f"A2d_rho{r}_ds{ds}" for ds in ("0.01", "0.005") for r in (500, 700, 900, 2800)]
         + ["A2d_rho2800_ds0.0025", "A3d_rho2800_ds0.01"]
         + [f"{c}2d_rho2800_ds{ds}" for c in "BC" for ds in ("0.01", "0.005")])


def variant_sets(name, case):
    ds = float(case.split("_ds")[1])
    dim = 3 if "3d" in case else 2
    if name == "tait":
        return ["coupling.reference_force=pressure"]
    if name == "tait+d":
        return ["coupling.reference_force=pressure", f"coupling.damping={1000 * ds ** (dim - 1):.6g}"]
    if name == "hydro":
        return ["coupling.reference_force=pressure_hydrostatic"]
    raise ValueError(name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--psi", type=float, default=0.5)
    ap.add_argument("--variants", nargs="+", default=["tait", "tait+d", "hydro"])
    ap.add_argument("--cases", nargs="+", default=CASES)
    ap.add_argument("--out", default=str(ROOT / "runs" / "buoyancy_pressure"))
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    summ_path = out / "summary.json"
    rows = json.loads(summ_path.read_text()) if summ_path.exists() else {}
    for case in a.cases:
        for v in a.variants:
            key = f"{case}/{v}/psi{a.psi:g}"
            d = out / key.replace("/", "_")
            sets = variant_sets(v, case) + [f"coupling.psi_eq={a.psi!r}"]
            cmd = [LMPSED, "run", str(ROOT / "cases" / "buoyancy" / f"{case}.toml"), "--out", str(d)]
            for s in sets:
                cmd += ["--set", s]
            t0 = time.time()
            proc = subprocess.run(cmd, capture_output=True, text=True)
            res = json.loads((d / "results.json").read_text()) if (d / "results.json").exists() else {}
            m = res.get("metrics", {})
            row = {"case": case, "variant": v, "psi_eq": a.psi, "status": res.get("status", f"rc {proc.returncode}"),
                   "wall_s": round(time.time() - t0, 1)}
            for k in ("error_pct", "ratio", "load_cell_force", "submerged_weight_exact", "load_cell_force_std",
                      "load_cell_drift_pct", "fluid_kinetic_energy_window"):
                if k in m:
                    row[k] = m[k]
            rows[key] = row
            print(json.dumps(row), flush=True)
            summ_path.write_text(json.dumps(rows, indent=1))
    lines = ["| case | variant | psi_eq | error % | ratio | F_lc [N/m or N] | std | drift % | fluid KE window [J] | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows.values():
        f = lambda k, fmt: (fmt.format(r[k]) if r.get(k) is not None else "–")   # noqa: E731
        lines.append(f"| {r['case']} | {r['variant']} | {r['psi_eq']:g} | {f('error_pct', '{:+.2f}')} | "
                     f"{f('ratio', '{:.3f}')} | {f('load_cell_force', '{:.4g}')} | {f('load_cell_force_std', '{:.3g}')} | "
                     f"{f('load_cell_drift_pct', '{:+.1f}')} | {f('fluid_kinetic_energy_window', '{:.2g}')} | {r['wall_s']} |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
