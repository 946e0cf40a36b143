"""The still-tank test (thesis section 5.2.2, Fig. 5-4): the experiment plug-in ``still_tank`` (``[analysis]
kind = "still_tank"``, :mod:`lmpsed.experiments`; the case files are ``cases/hydrostatic/``), and the SPH
pressure-noise, mass and energy measures also used for the dam break.

Everything is computed from the run's final per-particle snapshot (``final/x``, ``final/rho``, ``final/type``,
``final/mass``; fluid = type 1) and the time series:

- pressure of a particle from its density by the Tait EOS (4.17), :func:`lmpsed.physics.tait_pressure`;
- the pressure *field* at a point by kernel interpolation over the fluid particles with the Lucy kernel of
  the LAMMPS SPH package (support 2h = 3 ds), first-order corrected: the kernel-weighted least-squares fit of
  p = a + b . (r_j - r), weights V_j W(|r_j - r|), V_j = m_j / rho_j, returns a (a moving-least-squares
  estimate; it reproduces a linear field exactly, also next to the wall and the surface where the kernel is
  truncated, where the plain Shepard mean sum V p W / sum V W is biased by the hydrostatic gradient times the
  offset of the neighbours' centroid). Where fewer than d + 2 neighbours are found the Shepard mean is used;
- ``pressure_error_max_pct``: max |p(z) - rho0 g (H - z)| on the vertical line through the tank centre, from
  the first particle layer (z = ds/2) up to one smoothing length h below the nominal free surface H, in % of
  the bottom pressure rho0 g H (also the signed error at the bottom, ``pressure_error_bottom_pct``);
- ``free_surface_deviation_m``: max - min over columns of width 2 ds (2D: x bins, 3D: x-y bins) of the height of
  the highest fluid particle of the column; ``free_surface_mean_m`` their mean;
- ``particles_outside_walls``: fluid particles beyond the water region of the tank by more than ds/2 (the
  centre line of the first wall-particle layer) sideways, or below the bottom (particle bottom: z < -ds/2;
  force-law bottom: below the law's plane), plus fluid particles lost from the run;
- ``pressure_noise_pa``: std over the fluid particles of p_i - <p>(r_i), <p> the interpolated field above
  evaluated at the particle (its own value included); also in % of the bottom pressure.
"""
from __future__ import annotations

import math

import numpy as np

from .. import physics
from ..builder import FLUID

NAME = "still_tank"


def lucy_kernel(r, support, dim):
    """Lucy quartic kernel of the LAMMPS SPH package, W = C/H^d (1 + 3q)(1 - q)^3, q = r/H < 1 (H = support)."""
    q = np.asarray(r, dtype=float) / support
    c = 5.0 / math.pi if dim == 2 else 105.0 / (16.0 * math.pi)
    return np.where(q < 1.0, c / support ** dim * (1.0 + 3.0 * q) * (1.0 - q) ** 3, 0.0)


def interpolate(points, x, values, volume, support, dim, linear=True, chunk=256):
    """Kernel interpolation of ``values`` carried by particles at ``x`` (volumes ``volume``) at ``points``.

    ``linear``: first-order (moving least squares) corrected; otherwise the Shepard mean. Brute-force pair
    distances in chunks (fine for the 1e4 particles of the tank tests). Returns an array (nan where no
    particle lies within the support)."""
    pts = np.asarray(points, dtype=float)[:, :dim]
    xs = np.asarray(x, dtype=float)[:, :dim]
    out = np.full(len(pts), np.nan)
    for a in range(0, len(pts), chunk):
        p = pts[a:a + chunk]
        dx = xs[None, :, :] - p[:, None, :]                     # (q, n, d)
        r = np.sqrt(np.sum(dx * dx, axis=2))
        w = lucy_kernel(r, support, dim) * volume[None, :]
        sw = w.sum(axis=1)
        shep = np.where(sw > 0, (w * values[None, :]).sum(axis=1) / np.where(sw > 0, sw, 1.0), np.nan)
        if not linear:
            out[a:a + chunk] = shep
            continue
        basis = np.concatenate([np.ones(r.shape + (1,)), dx / support], axis=2)   # (q, n, d+1)
        A = np.einsum("qn,qni,qnj->qij", w, basis, basis)
        rhs = np.einsum("qn,qni,n->qi", w, basis, values)
        nnb = np.count_nonzero(w > 0, axis=1)
        res = shep.copy()
        ok = nnb >= dim + 2
        if np.any(ok):
            cond = np.linalg.cond(A[ok])
            good = np.where(ok)[0][cond < 1e8]
            if len(good):
                res[good] = np.linalg.solve(A[good], rhs[good][..., None])[:, 0, 0]
        out[a:a + chunk] = res
    return out


def _snapshot(series):
    if "final/x" not in series or len(series["final/x"]) == 0:
        raise ValueError("no final snapshot (final/x) in the time series")
    x = np.asarray(series["final/x"], dtype=float)
    typ = np.asarray(series["final/type"]).astype(int)
    rho = np.asarray(series["final/rho"], dtype=float)
    mass = np.asarray(series["final/mass"], dtype=float)
    return x, typ, rho, mass


def particle_pressure(rho, rho0, B):
    return np.asarray(physics.tait_pressure(rho, rho0, B), dtype=float)


def pressure_noise(x, p, volume, support, dim):
    """Std of particle pressure about its local interpolated mean (first-order kernel interpolation)."""
    mean = interpolate(x, x, p, volume, support, dim)
    dev = p - mean
    dev = dev[np.isfinite(dev)]
    return float(np.std(dev)) if len(dev) else float("nan")


def energy_metrics(series) -> dict:
    """Energy budget of the water from the time series: kinetic + gravitational potential (fluid) + elastic
    Tait energy (fluid and boundary particles) + wall-law energies. ``energy_max_increase_j`` is the largest
    rise between two samples (<= 0 for an energy that never grows), ``energy_change_j`` end minus start;
    ``..._after_start`` leave out the first interval (the start from the initial lattice, where LAMMPS' fix sph
    time stepping alone lets the energy rise by ~1e-7 of itself at alpha_s = 0.125, 50x less at half the step)."""
    need = ("fluid/kinetic_energy", "fluid/potential_energy", "sph/elastic_energy")
    if not all(k in series and len(series[k]) > 1 for k in need):
        return {}
    e = sum(np.asarray(series[k], dtype=float) for k in need)
    for k in series:
        if k.startswith("walls/") and k.endswith("_energy"):
            e = e + np.asarray(series[k], dtype=float)
    de = np.diff(e)
    return {"energy_start_j": float(e[0]), "energy_end_j": float(e[-1]), "energy_change_j": float(e[-1] - e[0]),
            "energy_max_increase_j": float(de.max()), "energy_increasing_samples": int(np.count_nonzero(de > 0)),
            "energy_first_interval_change_j": float(de[0]),
            "energy_max_increase_after_start_j": float(de[1:].max()) if len(de) > 1 else None,
            "energy_increasing_samples_after_start": int(np.count_nonzero(de[1:] > 0)),
            "kinetic_energy_end_j": float(series["fluid/kinetic_energy"][-1])}


def mass_metrics(series, system) -> dict:
    n0 = int(system.counts["fluid"])
    out = {"fluid_particles_initial": n0}
    if "fluid/count" in series and len(series["fluid/count"]):
        cnt = np.asarray(series["fluid/count"], dtype=float)
        out.update(fluid_particles_final=int(cnt[-1]), fluid_particles_min=int(cnt.min()),
                   mass_conserved_exactly=bool(np.all(cnt == n0)))
    return out


def noise_metrics(case, system, series) -> dict:
    """Pressure noise of the final snapshot (Pa and % of rho0 g H with H the water surface)."""
    x, typ, rho, mass = _snapshot(series)
    der = system.derived
    d = case.dimension
    f = typ == FLUID
    p = particle_pressure(rho[f], case.fluid.rest_density, der["tait_B"])
    noise = pressure_noise(x[f], p, mass[f] / rho[f], der["kernel_support"], d)
    g = float(np.linalg.norm(case.gravity_vector()))
    H = der.get("water_surface") or 0.0
    pb = case.fluid.rest_density * g * H
    return {"pressure_noise_pa": noise, "pressure_noise_pct": 100.0 * noise / pb if pb > 0 else float("nan")}


def check(case) -> None:
    if case.tank is None or case.fluid is None:
        raise ValueError("analysis.kind = 'still_tank' needs a [tank] with a [fluid]")


def metrics(case, system, series) -> tuple[dict, dict]:
    """Still-tank metrics (see module docstring) and the reference values they are measured against."""
    t, d, ds = case.tank, case.dimension, case.fluid.spacing
    der = system.derived
    rho0, B = case.fluid.rest_density, der["tait_B"]
    g = float(np.linalg.norm(case.gravity_vector()))
    h, support = der["smoothing_length"], der["kernel_support"]
    H = t.depth
    pb = rho0 * g * H
    x, typ, rho, mass = _snapshot(series)
    f = typ == FLUID
    xf, rf, mf = x[f], rho[f], mass[f]
    p = particle_pressure(rf, rho0, B)
    vol = mf / rf
    size = [t.length] + ([t.width] if d == 3 else [])
    up = d - 1

    # pressure on the vertical centre line
    z = np.arange(0.5 * ds, H - h + 1e-12, 0.25 * ds)
    line = np.zeros((len(z), 3))
    for i, s in enumerate(size):
        line[:, i] = 0.5 * s
    line[:, up] = z
    p_line = interpolate(line, xf, p, vol, support, d)
    p_ref = rho0 * g * (H - z)
    err = p_line - p_ref
    i_max = int(np.nanargmax(np.abs(err)))

    # free surface: highest particle per column of width 2 ds (in 3D a ds-wide column can hold no particle of the
    # top layer once the lattice has relaxed, which reads as a hole of several ds in a level surface)
    wcol = 2.0 * ds
    cols = np.floor(xf[:, :up] / wcol).astype(int)
    ncol = [max(1, int(round(s / wcol))) for s in size]
    inside = np.all((cols >= 0) & (cols < np.array(ncol)), axis=1)
    key = cols[inside] @ np.array([1, ncol[0]][:up]) if up > 0 else np.zeros(int(inside.sum()), int)
    top = np.full(int(np.prod(ncol)), -np.inf)
    np.maximum.at(top, key, xf[inside, up])
    top = top[np.isfinite(top)]

    # particles outside the walls
    tol = 0.5 * ds
    out = np.zeros(len(xf), bool)
    for i, s in enumerate(size):
        out |= (xf[:, i] < -tol) | (xf[:, i] > s + tol)
    z_bottom = -tol
    if t.bottom != "particles":
        z_bottom = min(w.region.point[up] for w in system.walls if w.region.style == "plane")
    out |= xf[:, up] < z_bottom
    mm = mass_metrics(series, system)
    lost = mm["fluid_particles_initial"] - int(np.count_nonzero(f))

    noise = pressure_noise(xf, p, vol, support, d)
    metrics = {
        "pressure_error_max_pct": float(100.0 * abs(err[i_max]) / pb),
        "pressure_error_max_at_z_m": float(z[i_max]),
        "pressure_error_bottom_pct": float(100.0 * err[0] / pb),
        "pressure_error_mean_pct": float(100.0 * np.nanmean(err) / pb),
        "pressure_line_z_m": z.tolist(),
        "pressure_line_pa": p_line.tolist(),
        "free_surface_deviation_m": float(top.max() - top.min()) if len(top) else float("nan"),
        "free_surface_mean_m": float(top.mean()) if len(top) else float("nan"),
        "particles_outside_walls": int(out.sum()) + max(lost, 0),
        "fluid_particles_lost": int(max(lost, 0)),
        "pressure_noise_pa": noise,
        "pressure_noise_pct": float(100.0 * noise / pb),
    }
    metrics.update(mm)
    metrics.update(energy_metrics(series))
    reference = {"bottom_pressure_pa": pb, "water_depth_m": H, "spacing_m": ds,
                 "pressure_error_limit_pct": 2.0, "free_surface_deviation_limit_m": ds,
                 "free_surface_nominal_m": H - 0.5 * ds,
                 "interpolation": "Lucy kernel (support 2h), first-order (MLS) corrected, fluid particles",
                 "line": f"vertical centre line, z = ds/2 .. H - h (h = {h:.4g} m)"}
    return metrics, reference


# -- report ------------------------------------------------------------------------------------------
COLUMNS = [("pressure_error_max_pct", "p err max %"), ("pressure_error_bottom_pct", "p err bottom %"),
           ("free_surface_deviation_m", "surface dev. m"), ("particles_outside_walls", "outside"),
           ("pressure_noise_pa", "noise Pa"), ("energy_max_increase_j", "max dE/sample J"),
           ("energy_increasing_samples", "rising samples"),
           ("energy_max_increase_after_start_j", "max dE/sample after 1st J"),
           ("energy_increasing_samples_after_start", "rising after 1st"), ("energy_change_j", "dE J")]


def fmt(v, spec=".3g") -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(v)
    if isinstance(v, float):
        return format(v, spec)
    return str(v)


def table(results: dict, names) -> str:
    """Markdown table of still-tank runs: run name -> its results.json (status, metrics)."""
    head = "| run | status | t (s) | " + " | ".join(c[1] for c in COLUMNS) + " | wall s |"
    lines = [head, "|" + " --- |" * (len(COLUMNS) + 4)]
    for n in names:
        r = results[n]
        m = r.get("metrics", {})
        lines.append(f"| {n} | {r.get('status')} | {fmt(r.get('simulated_time'), '.3f')} | "
                     + " | ".join(fmt(m.get(c[0])) for c in COLUMNS)
                     + f" | {fmt(m.get('wall_time_s', r.get('wall_time_s')), '.0f')} |")
    return "\n".join(lines)


def report(runs, out) -> list:
    """``lmpsed report still_tank``: every run folder under ``runs`` (any depth) whose results.json is a still-tank
    run, in one table against the criteria (pressure within 2 % of rho g H on the centre line, surface spread <= ds,
    no particle outside the walls) -> ``out/still_tank.md``."""
    import json
    from pathlib import Path

    from ..analysis import find_run_files, run_label

    results = {}
    for f in find_run_files(runs):
        r = json.loads(f.read_text())
        if r.get("experiment", r.get("parameters", {}).get("analysis", {}).get("kind")) == NAME:
            results[run_label(f.parent, runs)] = r
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    text = ["# Still tank (Vetsch 2012, section 5.2.2)", "",
            "Criteria: the pressure on the vertical centre line within 2 % of rho g H of rho g (H - z), up to h "
            "below the surface; the free surface's spread <= ds; no particle outside the walls. Metrics of "
            "lmpsed/experiments/still_tank.py.", "", table(results, list(results))]
    path = out / "still_tank.md"
    path.write_text("\n".join(text) + "\n")
    return [path]
