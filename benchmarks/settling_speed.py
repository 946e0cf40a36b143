"""Speed benchmark of the settling experiment (issue 7): AA3D (3D, ds = 0.005 m) for the thesis' 4.5 s of simulated
time on 2 cores (thesis: 27,626 min on one Xeon X5680 core, Tab. 5-8), reported as steps/s and particle-steps/s.

The thesis' AA3D tank (0.15 x 0.15 x 0.3 m, 74,725 particles incl. boundary, Tab. 5-6) is used for the timing, not
the deeper tank of cases/settling/AA3D.toml, so that the particle count is comparable.

    .venv/bin/python benchmarks/settling_speed.py            # short piece (default 0.02 s) + extrapolation
    .venv/bin/python benchmarks/settling_speed.py --full     # the whole 4.5 s (only if the extrapolation fits)

The timed case is cases/settling/AA3D_fourtakas.toml (Fourtakas density diffusion, cfl 0.25); a piece of the
baseline case (default cases/settling/AA3D.toml: Antuono, cfl 0.125) is timed in the same command over the same
simulated time, and the ratio of their wall-clock rates per simulated second is reported.

Writes runs/benchmarks/settling_speed.json (and .md). Run it on an otherwise idle machine: the number is the
machine's, and another simulation on the same cores halves it.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "settling" / "AA3D_fourtakas.toml"
BASELINE = ROOT / "cases" / "settling" / "AA3D.toml"
THESIS = {"simulated_s": 4.5, "minutes": 27626, "particles": 74725, "cores": 1}
THESIS_TANK = ["tank.depth=0.3", "tank.wall_height=0.34", "grains.0.center=[0.075,0.075,0.315]", "domain.hi=[0.19,0.19,0.4]"]


def load_avg():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def run(sim_time: float, np_: int, out: Path, hold: float, coupling: str = "mlj", case: Path = CASE) -> dict:
    sets = THESIS_TANK + [f"run.time={sim_time}", f"grains.0.hold_until={hold}",
                          f"run.output_interval={min(0.01, sim_time / 2)}", f"coupling.method={coupling}"]
    cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(case), "--out", str(out), "--np", str(np_),
           "--quiet"] + sum((["--set", s] for s in sets), [])
    load0 = load_avg()
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    res = json.loads((out / "results.json").read_text())
    n = res["particles"]["total"]
    steps = res["steps"]
    # LAMMPS' own loop time (excludes start-up, plugin load and analysis)
    loop = sum(float(l.split()[3]) for l in (out / "log.lammps").read_text().splitlines()
               if l.startswith("Loop time of") and " for 0 steps" not in l)
    return {"case": str(Path(case).relative_to(ROOT)) if Path(case).is_relative_to(ROOT) else str(case),
            "simulated_s": res["simulated_time"], "steps": steps, "dt": res["dt"], "particles": n,
            "nprocs": res["nprocs"], "wall_s": wall, "lammps_loop_s": loop,
            "steps_per_s": steps / loop, "particle_steps_per_s": steps * n / loop,
            "load_average_before": load0, "load_average_after": load_avg()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--piece", type=float, default=0.02, help="simulated seconds of the short piece")
    p.add_argument("--full", action="store_true", help="also run the whole 4.5 s")
    p.add_argument("--out", default=str(ROOT / "runs" / "benchmarks"))
    p.add_argument("--case", default=str(CASE), help="the case timed (default %(default)s)")
    p.add_argument("--baseline", default=str(BASELINE),
                   help="case timed over the same piece in the same command, for the ratio ('' for none)")
    p.add_argument("--coupling", default="mlj", choices=["mlj", "boundary_particles", "both"],
                   help="fluid-grain coupling; 'both' times the two in the same command (ratio reported)")
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.coupling == "both":
        r = {c: run(a.piece, a.np, out / f"settling_speed_piece_{c}", hold=2.0, coupling=c)
             for c in ("mlj", "boundary_particles", "mlj")}
        ratio = r["boundary_particles"]["steps_per_s"] / r["mlj"]["steps_per_s"]
        (out / "settling_speed_coupling.json").write_text(json.dumps({"runs": r, "bp_over_mlj_steps_per_s": ratio},
                                                                      indent=2) + "\n")
        print(f"steps/s: mlj {r['mlj']['steps_per_s']:.2f}, boundary_particles "
              f"{r['boundary_particles']['steps_per_s']:.2f}, ratio {ratio:.2f}")
        return 0
    case = Path(a.case)
    piece = run(a.piece, a.np, out / "settling_speed_piece", hold=2.0, coupling=a.coupling, case=case)
    steps_full = round(THESIS["simulated_s"] / piece["dt"])
    est_min = steps_full / piece["steps_per_s"] / 60.0
    report = {"case": f"{case.stem} (thesis tank 0.15 x 0.15 x 0.3 m)", "piece": piece,
              "extrapolated_4.5s_minutes": est_min, "steps_4.5s": steps_full, "thesis": THESIS,
              "speedup_vs_thesis": THESIS["minutes"] / est_min, "limit_minutes": 60.0,
              "fits": est_min < 60.0}
    if a.baseline:
        base = run(a.piece, a.np, out / "settling_speed_piece_baseline", hold=2.0, coupling=a.coupling,
                   case=Path(a.baseline))
        # wall-clock seconds per simulated second of LAMMPS' loop, baseline over timed case
        per_sim = lambda r: r["lammps_loop_s"] / (r["steps"] * r["dt"])
        report["baseline"] = base
        report["speedup_vs_baseline"] = per_sim(base) / per_sim(piece)
        report["baseline_4.5s_minutes"] = round(THESIS["simulated_s"] / base["dt"]) / base["steps_per_s"] / 60.0
    if a.full:
        # the piece starts from the lattice, whose relaxation rebuilds the neighbour lists every ~40 steps: it
        # overstates the cost per step of the whole run, so the full run is made even when the estimate misses
        if not report["fits"]:
            print(f"extrapolation {est_min:.0f} min > 60 min (from the start-up piece); running the full 4.5 s anyway")
        full = run(THESIS["simulated_s"], a.np, out / "settling_speed_full", hold=2.0, case=case)
        report["full"] = full
        report["full_minutes"] = full["wall_s"] / 60.0
        report["fits"] = report["full_minutes"] < 60.0
    (out / "settling_speed.json").write_text(json.dumps(report, indent=2) + "\n")
    md = (f"# Settling speed benchmark ({case.stem}, {piece['particles']} particles, {piece['nprocs']} ranks)\n\n"
          f"| quantity | value |\n| --- | --- |\n"
          f"| time step | {piece['dt']:.3g} s |\n| steps for 4.5 s | {steps_full} |\n"
          f"| steps/s | {piece['steps_per_s']:.1f} |\n| particle-steps/s | {piece['particle_steps_per_s']:.3g} |\n"
          f"| 4.5 s extrapolated | {est_min:.1f} min (limit 60; thesis {THESIS['minutes']} min) |\n"
          f"| load average before/after | {piece['load_average_before']:.2f} / {piece['load_average_after']:.2f} |\n")
    if "baseline" in report:
        b = report["baseline"]
        md += (f"| baseline {Path(b['case']).stem}: time step, steps/s | {b['dt']:.3g} s, {b['steps_per_s']:.1f} |\n"
               f"| baseline 4.5 s extrapolated | {report['baseline_4.5s_minutes']:.1f} min |\n"
               f"| speed-up per simulated second vs baseline (same command) | {report['speedup_vs_baseline']:.2f} |\n")
    if "full" in report:
        f = report["full"]
        md += (f"| 4.5 s measured | {report['full_minutes']:.1f} min wall ({f['lammps_loop_s'] / 60:.1f} min LAMMPS "
               f"loop), {f['steps']} steps, {f['steps_per_s']:.1f} steps/s, {f['particle_steps_per_s']:.3g} "
               f"particle-steps/s |\n")
    (out / "settling_speed.md").write_text(md)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
