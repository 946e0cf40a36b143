"""Benchmark (issue 8): angle of repose from a granular column collapse on a rough floor, mu = 0.7 and
0.45, the same grains on LAMMPS and on LIGGGHTS. Writes runs/dem_repose/report.md with repose.png and
prints the numbers.

Grains d = 0.01 m, rho 2500, E softened to 1e7 Pa (the angle does not depend on E; section 4.3.7), nu 0.25,
e = 0.5, mu_r = 0.001 m (thesis). A column of radius 0.06 m is released on a floor of fixed grains (hexagonal
monolayer, rough), it collapses into a pile; the angle is the slope of the pile surface (highest grain top
per radial bin of width d), fitted between 20 % and 80 % of the pile height.

    .venv/bin/python benchmarks/dem_repose.py [--quick]
"""
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lmpsed.dem.granular import GrainMaterial, effective_modulus  # noqa: E402
from lmpsed.dem.liggghts import DemCase, run_lammps, run_liggghts  # noqa: E402
from lmpsed.dem.timestep import hertz_contact_duration  # noqa: E402
from lmpsed.physics import dem as phys  # noqa: E402

D, R = 0.01, 0.005
QUICK = "--quick" in sys.argv
RC, LAYERS, T_END = (0.04, 6, 0.6) if QUICK else (0.06, 9, 1.2)
RF = RC + 0.14


def grains(rng):
    s = 1.1 * D
    mob = []
    for k in range(LAYERS):
        off = 0.25 * s * (k % 2)
        for i in np.arange(-RC, RC + 1e-9, s):
            for j in np.arange(-RC, RC + 1e-9, s):
                x, y = i + off, j + off
                if x * x + y * y <= (RC - R) ** 2:
                    mob.append((x + rng.uniform(-0.05, 0.05) * D, y + rng.uniform(-0.05, 0.05) * D,
                                2 * R + 0.1 * D + (k + 0.5) * s))
    flo = []
    for jy, y in enumerate(np.arange(-RF, RF + 1e-9, D * math.sqrt(3) / 2)):
        for x in np.arange(-RF, RF + 1e-9, D) + 0.5 * D * (jy % 2):
            if x * x + y * y <= RF ** 2:
                flo.append((x, y, R))
    pos = np.array(flo + mob)
    types = np.array([2] * len(flo) + [1] * len(mob))
    return pos, types


def angle(frame):
    x, r = frame["x"][frame["type"] == 1], frame["radius"][frame["type"] == 1]
    keep = x[:, 2] > 0
    x, r = x[keep], r[keep]
    rho = np.hypot(x[:, 0], x[:, 1])
    top = x[:, 2] + r
    edges = np.arange(0, rho.max() + D, D)
    idx = np.digitize(rho, edges) - 1
    rb, hb = [], []
    for b in range(len(edges) - 1):
        sel = idx == b
        if np.count_nonzero(sel):
            rb.append(0.5 * (edges[b] + edges[b + 1]))
            hb.append(top[sel].max())
    rb, hb = np.array(rb), np.array(hb) - 2 * R   # height above the floor grains
    hmax = hb.max()
    fit = (hb > 0.2 * hmax) & (hb < 0.8 * hmax) & (rb > rb[np.argmax(hb)])
    slope = np.polyfit(rb[fit], hb[fit], 1)[0]
    return math.degrees(math.atan(-slope)), rb, hb


def main():
    out = Path("runs/dem_repose")
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(3)
    pos, types = grains(rng)
    results = {}
    for mu in (0.7, 0.45):
        mat = GrainMaterial(density=2500.0, youngs_modulus=1e7, poisson=0.25, mu_static=mu, mu_kinetic=mu,
                            mu_rolling=0.001, restitution=0.5)
        m = phys.sphere_mass(R, mat.density)
        tc = hertz_contact_duration(effective_modulus(mat.youngs_modulus, mat.poisson, math.inf), R, m, 1.0)
        dt = tc / 40
        steps = int(T_END / dt)
        case = DemCase(positions=pos, radii=R, material=mat, types=types, box_lo=(-RF - 0.02, -RF - 0.02, -0.01),
                       box_hi=(RF + 0.02, RF + 0.02, pos[:, 2].max() + 0.05), zwall=0.0, dt=dt, steps=steps,
                       dump_every=steps)
        for run in (run_lammps, run_liggghts):
            t0 = time.perf_counter()
            res = run(case, workdir=str(out / f"{res_name(run)}_mu{mu}"))
            a, rb, hb = angle(res.final)
            v = res.final["v"][res.final["type"] == 1]
            results[(res.engine, mu)] = (a, rb, hb, time.perf_counter() - t0, float(np.abs(v).max()))
            print(f"mu = {mu}: {res.engine:8s} angle of repose {a:5.1f} deg  ({time.perf_counter() - t0:.0f} s, "
                  f"{np.count_nonzero(types == 1)} grains, max |v| at end {np.abs(v).max():.3g} m/s)", flush=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for (eng, mu), (a, rb, hb, _, _) in results.items():
        ax.plot(rb, hb, "-" if eng == "lammps" else "--", label=f"{eng}, mu={mu}: {a:.1f} deg")
    ax.set_xlabel("radius [m]"); ax.set_ylabel("pile surface height [m]"); ax.set_aspect("equal"); ax.legend()
    fig.tight_layout(); fig.savefig(out / "repose.png", dpi=120)
    lines = ["# Angle of repose: column collapse, LAMMPS vs LIGGGHTS", "",
             f"{np.count_nonzero(types == 1)} mobile grains d = {D} m on {np.count_nonzero(types == 2)} fixed floor grains; "
             f"E = 1e7 Pa, nu 0.25, e 0.5, mu_r 0.001 m (LAMMPS rolling sds + twisting marshall, LIGGGHTS "
             f"rolling_friction cdt); {T_END} s simulated.", "",
             "| mu | LAMMPS angle [deg] | LIGGGHTS angle [deg] | LAMMPS wall [s] | LIGGGHTS wall [s] |", "|---|---|---|---|---|"]
    for mu in (0.7, 0.45):
        l, g = results[("lammps", mu)], results[("liggghts", mu)]
        lines.append(f"| {mu} | {l[0]:.1f} | {g[0]:.1f} | {l[3]:.0f} | {g[3]:.0f} |")
    lines += ["", "![profiles](repose.png)", ""]
    (out / "report.md").write_text("\n".join(lines))
    print((out / "report.md").resolve())


def res_name(run):
    return run.__name__.replace("run_", "")


if __name__ == "__main__":
    main()
