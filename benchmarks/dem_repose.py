"""Benchmark (issue 8): angle of repose from a granular column collapse on a rough floor, mu = 0.7 and
0.45, the same grains on LAMMPS and on LIGGGHTS (rolling epsd and cdt). Writes runs/dem_repose/report.md,
results.json and repose.png, prints the numbers.

Grains d = 0.01 m, rho 2500, E softened to 1e7 Pa (section 4.3.7; dt = t_c/40 at 1 m/s), nu 0.25, e = 0.5,
mu_r = 0.001 m (thesis), identical in both decks (see lmpsed/dem/liggghts.py): Hertz, Tsuji-type damping from
e, Mindlin/history tangential spring with Coulomb limit mu, rolling cap mu_r |F_n| (LAMMPS sds + twisting
marshall; LIGGGHTS epsd = spring-dashpot-slider like sds, or cdt). Geometry: quasi-2D, periodic in y over
W = 5 d; a column 0.16 m wide and 0.16 m high (aspect ratio 1 per side; loose jittered lattice, ~950 grains,
one random jitter per seed) on a hexagonal monolayer of fixed floor grains (same material) collapses to both
sides. Each run stops at rest: mean translational KE per moving grain < REST_RATIO m g d (= 1.28e-10 J, an rms
speed of 0.44 mm/s; rotation is left out because LIGGGHTS 3.8 has no twisting resistance and a lone grain on
the floor spins about the vertical for ever), or at T_MAX = 3 s.
Angle: surface columns d x d (highest grain top); a straight line through the flank columns between 20 % and
80 % of the pile height (95th percentile of the column heights), both flanks together (|x|); the spread within
a pile is the same fit per flank and per row of width d (10 profiles). The table gives the mean +- standard
deviation over the seeds.

    .venv/bin/python benchmarks/dem_repose.py [--quick] [--seeds 5] [--engines lammps,epsd,cdt,lammps_notwist] [--norolling]
(the numbers in docs/dem.md: --seeds 5 --norolling, 44 runs, ~20 min serial on the shared machine).
Each run is cached in runs/dem_repose/<engine>_mu<mu>_s<seed>/result.json (delete to rerun).
"""
import argparse
import json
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
W = 5 * D          # periodic depth in y
XF = 0.35          # floor half-length
REST_RATIO = 1e-6


def grains(rng, half_width, height):
    """A quasi-2D column (periodic in y, W = 5 d deep): |x| < half_width, loose jittered lattice (1.1 d) up to
    ``height``, on a hexagonal monolayer of fixed floor grains (rows along y, spacing d) for |x| < XF."""
    s = 1.1 * D
    mob = []
    nz = int(height / s)
    for k in range(nz):
        off = 0.25 * s * (k % 2)
        for x in np.arange(-half_width + R, half_width - R + 1e-9, s):
            for y in (np.arange(5) + 0.5) * (W / 5):
                mob.append((x + off + rng.uniform(-0.05, 0.05) * D, y + rng.uniform(-0.05, 0.05) * D,
                            2 * R + 0.1 * D + (k + 0.5) * s))
    flo = []
    dx = D * math.sqrt(3) / 2
    for kx, x in enumerate(np.arange(-XF, XF + 1e-9, dx)):
        for y in (np.arange(5) + 0.25 + 0.5 * (kx % 2)) * D:
            flo.append((x, y, R))
    pos = np.array(flo + mob)
    types = np.array([2] * len(flo) + [1] * len(mob))
    return pos, types


def profile(x, r):
    """Surface profile h(x) (for the figure): highest grain top above the floor grains per x bin of width d,
    averaged over the 5 rows of width d in y."""
    top = x[:, 2] + r - 2 * R
    ix = np.floor(x[:, 0] / D).astype(int)
    iy = np.clip(np.floor(np.mod(x[:, 1], W) / D).astype(int), 0, 4)
    cols = {}
    for key, h in zip(zip(ix, iy), top):
        cols[key] = max(cols.get(key, 0.0), h)
    xs = np.arange(ix.min(), ix.max() + 1)
    hs = np.array([np.mean([cols.get((i, j), 0.0) for j in range(5)]) for i in xs])
    return (xs + 0.5) * D, hs


def surface(x, r):
    """Surface columns: centre x and highest grain top above the floor grains in each d x d column."""
    top = x[:, 2] + r - 2 * R
    ix = np.floor(x[:, 0] / D).astype(int)
    iy = np.clip(np.floor(np.mod(x[:, 1], W) / D).astype(int), 0, 4)
    cols = {}
    for key, h in zip(zip(ix, iy), top):
        cols[key] = max(cols.get(key, -1.0), h)
    c = np.array([[(i + 0.5) * D, j, h] for (i, j), h in cols.items()])
    return c[:, 0], c[:, 1].astype(int), c[:, 2]


def line_fit(xc, hc, hmax):
    """Angle [deg] of a straight line h = h0 - tan(theta) |x| through the flank columns with 20 % < h <
    80 % of the pile height hmax, outside the highest columns."""
    x_top = np.median(xc[hc >= 0.95 * hmax]) if np.any(hc >= 0.95 * hmax) else 0.0
    sel = (hc > 0.2 * hmax) & (hc < 0.8 * hmax) & (xc > x_top)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return math.degrees(math.atan(-np.polyfit(xc[sel], hc[sel], 1)[0]))


def angles(frame):
    """(angles of the 2 flanks x 5 rows, angle of the fit through all columns of both flanks, profile x,
    profile h) of a final frame. Pile height: 95th percentile of the column heights (robust to one grain)."""
    mob = (frame["type"] == 1) & (frame["x"][:, 2] > 0)
    x, r = frame["x"][mob], frame["radius"][mob]
    xc, row, hc = surface(x, r)
    hmax = np.percentile(hc, 95)
    per = []
    for side in (1, -1):
        for j in range(5):
            sel = (row == j) & (side * xc > 0)
            per.append(line_fit(side * xc[sel], hc[sel], hmax))
    both = line_fit(np.abs(xc), hc, hmax)
    xb, hb = profile(x, r)
    return per, both, xb, hb


def reanalyse(rec, wd):
    """Recompute the angles of a (cached) run from its final dump frame."""
    from lmpsed.dem.liggghts import _read_dump
    dump = wd / ("lammps.dump" if rec["engine"].startswith("lammps") else "liggghts.dump")
    if dump.exists():
        frame = _read_dump(str(dump))[1][-1]
        per, whole, rb, hb = angles(frame)
        rec.update(sector_angles=per, angle=whole, angle_row_mean=float(np.nanmean(per)),
                   profile_r=rb.tolist(), profile_h=hb.tolist())
    return rec


def run_one(engine, mu, seed, a, out, mu_r):
    tag = f"{engine}_mu{mu}_s{seed}" + ("" if mu_r else "_noroll")
    wd = out / tag
    cache = wd / "result.json"
    if cache.exists():
        return reanalyse(json.loads(cache.read_text()), wd)
    rng = np.random.default_rng(seed)
    pos, types = grains(rng, a.half_width, a.height)
    mat = GrainMaterial(density=2500.0, youngs_modulus=1e7, poisson=0.25, mu_static=mu, mu_kinetic=mu,
                        mu_rolling=mu_r, restitution=0.5)
    m = phys.sphere_mass(R, mat.density)
    tc = hertz_contact_duration(effective_modulus(mat.youngs_modulus, mat.poisson, math.inf), R, m, 1.0)
    dt = tc / 40
    case = DemCase(positions=pos, radii=R, material=mat, types=types, box_lo=(-XF - 0.02, 0.0, -0.01),
                   box_hi=(XF + 0.02, W, pos[:, 2].max() + 0.05), zwall=0.0, dt=dt, periodic=(False, True, False),
                   steps=int(a.tmax / dt), rest_ke=REST_RATIO * m * 9.81 * D, check_every=int(0.05 / dt),
                   rest_rotation=False, twisting=engine != "lammps_notwist",
                   liggghts_rolling=engine if not engine.startswith("lammps") else "epsd")
    t0 = time.perf_counter()
    res = (run_lammps if engine.startswith("lammps") else run_liggghts)(case, workdir=str(wd))
    wall = time.perf_counter() - t0
    per, whole, rb, hb = angles(res.final)
    v = res.final["v"][res.final["type"] == 1]
    rec = {"engine": engine, "mu": mu, "seed": seed, "mu_rolling": mu_r, "grains": int(np.count_nonzero(types == 1)),
           "floor_grains": int(np.count_nonzero(types == 2)), "sector_angles": per,
           "angle": whole, "t_stop": res.steps[-1] * dt,
           "at_rest": bool(res.at_rest), "ke_per_grain": res.ke_per_grain, "rest_ke": case.rest_ke,
           "max_speed_end": float(np.linalg.norm(v, axis=1).max()), "wall_s": wall, "dt": dt,
           "profile_r": rb.tolist(), "profile_h": hb.tolist()}
    cache.write_text(json.dumps(rec, indent=1))
    reanalyse(rec, wd)
    print(f"{tag:22s} angle {rec['angle']:5.1f} deg (rows {np.nanmin(rec['sector_angles']):.1f}-"
          f"{np.nanmax(rec['sector_angles']):.1f})  stop {rec['t_stop']:.2f} s at_rest={rec['at_rest']} KE/grain {res.ke_per_grain:.2e} "
          f"max|v| {rec['max_speed_end']:.2e} m/s  {wall:.0f} s", flush=True)
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--engines", default="lammps,epsd,cdt,lammps_notwist")
    ap.add_argument("--norolling", action="store_true", help="also mu_r = 0 on lammps and LIGGGHTS (seed 1)")
    a = ap.parse_args()
    a.half_width, a.height, a.tmax = (0.05, 0.1, 1.5) if a.quick else (0.08, 0.16, 3.0)
    out = Path("runs/dem_repose" + ("_quick" if a.quick else ""))
    out.mkdir(parents=True, exist_ok=True)
    engines = a.engines.split(",")
    recs = []
    for seed in range(1, a.seeds + 1):
        for mu in (0.7, 0.45):
            for eng in engines:
                recs.append(run_one(eng, mu, seed, a, out, 0.001))
    if a.norolling:
        for mu in (0.7, 0.45):
            for eng in ("lammps", "epsd"):
                recs.append(run_one(eng, mu, 1, a, out, 0.0))
    (out / "results.json").write_text(json.dumps(recs, indent=1))
    report(recs, engines, out, a)


NAMES = {"lammps": "LAMMPS (sds)", "lammps_notwist": "LAMMPS (sds, no twisting)", "epsd": "LIGGGHTS (epsd)", "epsd2": "LIGGGHTS (epsd2)", "cdt": "LIGGGHTS (cdt)"}


def stats(recs):
    a = np.array([r["angle"] for r in recs])
    sec = np.array([x for r in recs for x in r["sector_angles"]], float)
    return a.mean(), (a.std(ddof=1) if len(a) > 1 else float("nan")), np.nanstd(sec), len(a)


def report(recs, engines, out, a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.2), sharey=True)
    styles = {"lammps_notwist": "C4", "lammps": "C0", "epsd": "C1", "cdt": "C2", "epsd2": "C3"}
    for ax, mu in zip(axes, (0.7, 0.45)):
        for eng in engines:
            sel = [r for r in recs if r["engine"] == eng and r["mu"] == mu and r["mu_rolling"]]
            for k, r in enumerate(sel):
                ax.plot(r["profile_r"], r["profile_h"], color=styles[eng], lw=0.8,
                        label=f"{NAMES[eng]}: {stats(sel)[0]:.1f} deg" if k == 0 else None)
        ax.set_title(f"mu = {mu}"); ax.set_xlabel("x [m]"); ax.set_aspect("equal"); ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("surface h [m]\n(mean of 5 rows)")
    fig.tight_layout(); fig.savefig(out / "repose.png", dpi=120)
    r0 = recs[0]
    lines = ["# Angle of repose: column collapse, LAMMPS vs LIGGGHTS", "",
             f"Quasi-2D column collapse (periodic y, 5 d deep): {r0['grains']} moving grains d = {D} m on "
             f"{r0['floor_grains']} fixed floor grains (same material); "
             f"E = 1e7 Pa, nu 0.25, e 0.5, rho 2500, mu_r 0.001 m, dt {r0['dt']:.3g} s; each run until the mean "
             f"translational KE per grain < {r0['rest_ke']:.3g} J (= {REST_RATIO:g} m g d) or {a.tmax} s. Angle: line fit through the "
             "flank surface columns (highest grain top per d x d column) between 20 % and 80 % of the pile height; "
             "+- is the standard deviation over seeds (piles); row sd the spread of the same fit per flank and "
             "row of width d within the piles.", "",
             "| mu | engine | angle [deg] | piles | row sd [deg] | at rest | stop time [s] | wall [s] |",
             "|---|---|---|---|---|---|---|---|"]
    for mu in (0.7, 0.45):
        for eng in engines:
            sel = [r for r in recs if r["engine"] == eng and r["mu"] == mu and r["mu_rolling"]]
            if not sel:
                continue
            m, s, ss, n = stats(sel)
            lines.append(f"| {mu} | {NAMES[eng]} | {m:.1f} ± {s:.1f} | {n} | {ss:.1f} | "
                         f"{sum(r['at_rest'] for r in sel)}/{n} | "
                         f"{np.mean([r['t_stop'] for r in sel]):.2f} | {np.mean([r['wall_s'] for r in sel]):.0f} |")
    def sel(eng, mu):
        return [r["angle"] for r in recs if r["engine"] == eng and r["mu"] == mu and r["mu_rolling"]]

    def diff(a, b):   # difference of means +- its standard error
        if len(a) < 2 or len(b) < 2:
            return "n/a"
        d = np.mean(a) - np.mean(b)
        se = math.sqrt(np.var(a, ddof=1) / len(a) + np.var(b, ddof=1) / len(b))
        return f"{d:+.1f} ± {se:.1f}"
    lines += ["", "Differences of the mean angles (± standard error of the difference) [deg]:", "",
              "| | " + " | ".join(NAMES[e] for e in engines) + " |", "|---" * (len(engines) + 1) + "|",
              "| mu 0.7 − mu 0.45 | " + " | ".join(diff(sel(e, 0.7), sel(e, 0.45)) for e in engines) + " |"]
    for mu in (0.7, 0.45):
        lines.append(f"| mu {mu}: engine − LAMMPS (sds) | "
                     + " | ".join(diff(sel(e, mu), sel("lammps", mu)) for e in engines) + " |")
    nr = [r for r in recs if not r["mu_rolling"]]
    if nr:
        lines += ["", "Without rolling resistance (mu_r = 0, seed 1): Hertz-Mindlin only, same model in both codes:", "",
                  "| mu | engine | angle [deg] | row sd | at rest |", "|---|---|---|---|---|"]
        for r in nr:
            lines.append(f"| {r['mu']} | {'LAMMPS' if r['engine'] == 'lammps' else 'LIGGGHTS'} | {r['angle']:.1f} | "
                         f"{np.nanstd(r['sector_angles']):.1f} | {r['at_rest']} |")
    lines += ["", "![profiles](repose.png)", ""]
    (out / "report.md").write_text("\n".join(lines))
    print("\n".join(lines))
    print((out / "report.md").resolve())


if __name__ == "__main__":
    main()
