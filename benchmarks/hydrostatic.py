"""Hydrostatic tank and dam-break acceptance runs of issue 5; writes runs/reports/hydrostatic.md.

    .venv/bin/python benchmarks/hydrostatic.py [--groups tank2d,tank3d,noise,dambreak,tuning] [--time3d 0.2]

Runs, one after another (never in parallel), ``lmpsed run`` for

- tank2d:   cases/hydrostatic/tank_2d.toml, bottom = particles | mlj | kgrad, density diffusion on (the case:
            Fourtakas, delta = 0.1, "global" energy limiter), with the limiter "none" (as published) and "pair",
            and off (plain sph/taitwater), 2 s; the force-law bottoms with the case's bottom_support = "kernel"
            and, as "_law", with the thesis' law alone (bottom_support = "law");
- tank3d:   cases/hydrostatic/tank_3d.toml, the same matrix over ``--time3d`` seconds (a 2 s 3D run takes
            about 25 min on one shared core: 16,652 particles, ~20 steps/s);
- noise:    2D tank with particle bottom at alpha = 0.2, where plain LAMMPS survives: pressure noise with and
            without density diffusion (and with it unlimited);
- dambreak: cases/dambreak/dambreak_2d.toml (Fourtakas with the "pair" limiter, alpha_s = 0.05) with and without
            density diffusion (alpha = 0.01 and 0.2), with the limiters "none" and "global", at alpha_s = 0.125
            and 0.0625 (the time-stepping part of the energy balance) and with the Antuono variant;
- tuning:   alternatives tried for the thesis' force-law bottoms (bottom_support = "law": Molteni variant, XSPH,
            Antuono) and alpha_s = 0.25;
- tank3d_long (not default): the 3D kgrad tank to 0.6 s.

and tabulates results.json metrics (lmpsed/experiments/still_tank.py) plus, for the dam break, the same noise, mass and
energy measures computed from its timeseries.h5.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lmpsed.experiments.still_tank import fmt, table  # noqa: E402  (the plug-in's report table)
LMPSED = str(Path(sys.executable).parent / "lmpsed")
OUT = ROOT / "runs" / "hydrostatic"
REPORT = ROOT / "runs" / "reports" / "hydrostatic.md"
T2D = "cases/hydrostatic/tank_2d.toml"
T3D = "cases/hydrostatic/tank_3d.toml"
DAM = "cases/dambreak/dambreak_2d.toml"
BOTTOMS = ("particles", "mlj", "kgrad")
NODIFF = ["fluid.density_diffusion=0"]


def plan(groups, time3d):
    runs = []
    if "tank2d" in groups:
        for b in BOTTOMS:
            runs.append((f"tank2d_{b}_delta", T2D, [f"tank.bottom={b}"]))
            runs.append((f"tank2d_{b}_plain", T2D, [f"tank.bottom={b}"] + NODIFF))
            for lim in ("none", "pair"):   # the case's limiter is "global"
                runs.append((f"tank2d_{b}_limiter_{lim}", T2D, [f"tank.bottom={b}",
                                                               f"fluid.density_diffusion_limiter={lim}"]))
            if b != "particles":
                runs.append((f"tank2d_{b}_law_delta", T2D, [f"tank.bottom={b}", "tank.bottom_support=law"]))
    if "tank3d" in groups:
        for b in BOTTOMS:
            runs.append((f"tank3d_{b}_delta", T3D, [f"tank.bottom={b}", f"run.time={time3d}"]))
            runs.append((f"tank3d_{b}_plain", T3D, [f"tank.bottom={b}", f"run.time={time3d}"] + NODIFF))
    if "noise" in groups:
        runs.append(("noise2d_particles_a0.2_delta", T2D, ["tank.bottom=particles", "fluid.alpha=0.2"]))
        runs.append(("noise2d_particles_a0.2_limiter_none", T2D, ["tank.bottom=particles", "fluid.alpha=0.2",
                                                                 "fluid.density_diffusion_limiter=none"]))
        runs.append(("noise2d_particles_a0.2_plain", T2D, ["tank.bottom=particles", "fluid.alpha=0.2"] + NODIFF))
    if "dambreak" in groups:   # the case: Fourtakas with the "pair" limiter, alpha_s = 0.05
        for a in ("0.01", "0.2"):
            runs.append((f"dambreak_a{a}_delta", DAM, [f"fluid.alpha={a}"]))
            runs.append((f"dambreak_a{a}_plain", DAM, [f"fluid.alpha={a}"] + NODIFF))
        for lim in ("none", "global"):
            runs.append((f"dambreak_a0.01_limiter_{lim}", DAM, [f"fluid.density_diffusion_limiter={lim}"]))
        for cfl in ("0.125", "0.0625"):    # the time-stepping part of the energy balance
            runs.append((f"dambreak_a0.01_cfl{cfl}", DAM, [f"run.cfl={cfl}"]))
        runs.append(("dambreak_a0.01_antuono", DAM, ["fluid.density_diffusion_variant=antuono",
                                                     "fluid.density_diffusion_limiter=none"]))
    if "tuning" in groups:
        for b in ("mlj", "kgrad"):
            law = [f"tank.bottom={b}", "tank.bottom_support=law"]
            runs.append((f"tank2d_{b}_molteni", T2D, law + ["fluid.density_diffusion_variant=molteni"]))
            runs.append((f"tank2d_{b}_fourtakas_xsph0.5", T2D, law + ["fluid.xsph_epsilon=0.5"]))
        runs.append(("tank2d_kgrad_antuono", T2D, ["tank.bottom=kgrad", "tank.bottom_support=law",
                                                   "fluid.density_diffusion_variant=antuono",
                                                   "fluid.density_diffusion_limiter=none"]))
        runs.append(("tank2d_particles_cfl0.25", T2D, ["tank.bottom=particles", "run.cfl=0.25"]))
    if "tank3d_long" in groups:   # not in the default set: ~12 min on one core
        runs.append(("tank3d_kgrad_delta_t0.6", T3D, ["tank.bottom=kgrad", "tank.bottom_support=law", "run.time=0.6"]))
    return runs


def run_one(name, case, sets):
    out = OUT / name
    cmd = [LMPSED, "run", case, "--out", str(out)] + [a for s in sets for a in ("--set", s)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    (OUT / f"{name}.log").write_text(proc.stdout + proc.stderr)
    try:
        res = json.loads((out / "results.json").read_text())
    except FileNotFoundError:
        res = {"status": "failed", "error": proc.stderr[-500:], "metrics": {}}
    res["_wall"] = time.perf_counter() - t0
    if case == DAM:
        res["metrics"].update(dambreak_metrics(case, sets, out))
    return res


def dambreak_metrics(case_path, sets, out):
    from lmpsed.builder import build_system
    from lmpsed.experiments.still_tank import energy_metrics, mass_metrics, noise_metrics
    from lmpsed.scenario import load_case

    case = load_case(ROOT / case_path, sets)
    system = build_system(case)
    with h5py.File(out / "timeseries.h5") as f:
        series = {k: f[k][:] for k in _keys(f)}
    m = {}
    m.update(mass_metrics(series, system))
    m.update(energy_metrics(series))
    try:
        m.update(noise_metrics(case, system, series))
    except ValueError:
        pass
    return m


def _keys(f):
    out = []
    f.visit(lambda k: out.append(k) if isinstance(f[k], h5py.Dataset) else None)
    return out



def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--groups", default="tank2d,noise,dambreak,tuning,tank3d")
    ap.add_argument("--time3d", type=float, default=0.2)
    ap.add_argument("--report-only", action="store_true", help="tabulate existing runs")
    args = ap.parse_args(argv)
    groups = args.groups.split(",")
    OUT.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, case, sets in plan(groups, args.time3d):
        if args.report_only:
            try:
                results[name] = json.loads((OUT / name / "results.json").read_text())
                if case == DAM:
                    results[name]["metrics"].update(dambreak_metrics(case, sets, OUT / name))
            except (FileNotFoundError, OSError):
                continue
        else:
            print(f"run {name}: {case} {' '.join(sets)}", flush=True)
            results[name] = run_one(name, case, sets)
            m = results[name]["metrics"]
            print(f"  {results[name]['status']}  t = {results[name].get('simulated_time')}  "
                  f"p_err = {m.get('pressure_error_max_pct')}  dev = {m.get('free_surface_deviation_m')}  "
                  f"out = {m.get('particles_outside_walls')}  noise = {m.get('pressure_noise_pa')}  "
                  f"wall = {m.get('wall_time_s')}", flush=True)
    text = ["# Hydrostatic tank and dam break (issue 5)", "",
            "Criteria (2D 0.2 x 0.1 m, 3D 0.1 m cube; ds = 0.005 m, c_s = 14 m/s): pressure on the vertical centre "
            "line within 2% of rho g H of rho g (H - z) (up to h below the surface), surface spread <= ds = 0.005 m, "
            "no particle outside the walls. `plain` = no density diffusion (LAMMPS sph/taitwater alone); "
            "`delta` = the case's density diffusion (Fourtakas, 0.1). Metrics from lmpsed/experiments/still_tank.py.", ""]
    text.append(table(results, list(results)))
    pairs = [(n, n.replace("_delta", "_plain")) for n in results if n.endswith("_delta")
             and n.replace("_delta", "_plain") in results]
    text += ["", "## Pressure-noise reduction by density diffusion (plain / delta, final snapshot)", "",
             "| pair | noise plain Pa | noise delta Pa | factor |", "| --- | --- | --- | --- |"]
    for a, b in pairs:
        na, nb = results[b]["metrics"].get("pressure_noise_pa"), results[a]["metrics"].get("pressure_noise_pa")
        ok = results[b].get("status") == "ok" and na and nb
        text.append(f"| {a.replace('_delta', '')} | {fmt(na)} | {fmt(nb)} | "
                    f"{fmt(na / nb, '.2f') if ok else 'plain run failed'} |")
    text += ["", "## Mass and energy (dam break)", "",
             "| run | particles initial / final / min | exact | E start J | E end J | max rise per sample J | "
             "rising samples |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for n, r in results.items():
        if not n.startswith("dambreak"):
            continue
        m = r["metrics"]
        text.append(f"| {n} | {m.get('fluid_particles_initial')} / {m.get('fluid_particles_final')} / "
                    f"{m.get('fluid_particles_min')} | {fmt(m.get('mass_conserved_exactly'))} | "
                    f"{fmt(m.get('energy_start_j'), '.5g')} | {fmt(m.get('energy_end_j'), '.5g')} | "
                    f"{fmt(m.get('energy_max_increase_j'))} | {fmt(m.get('energy_increasing_samples'))} |")
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text("\n".join(text) + "\n")
    print("\n".join(text))
    print(f"\nreport: {REPORT}")


if __name__ == "__main__":
    main()
