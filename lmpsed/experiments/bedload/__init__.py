"""Bed-load transport in a periodic flume: the experiment plug-in ``bedload`` (``[analysis] kind = "bedload"``;
case files ``cases/bedload/``, written by :mod:`.cases`; ``lmpsed report bedload``; docs/bedload.md).

A bed of mobile grains (``[[grains]] kind = "bed"``, poured by :func:`lmpsed.dem.bed.prepare_periodic_bed`) on a
base of fixed grains, water over it down a flume periodic along x (and across it in 3D), driven by the tilted
gravity (``[gravity] slope``) and, optionally, ``[drive]``.

In the run (deck part; time series in timeseries.h5 every output interval):

- ``bedload/grain_count``, ``bedload/fluid_count``: the conservation checks;
- ``bedload/flux``: q_s = sum_i m_i v_x,i / (rho_s A), A = L (2D, per unit width) or L W (3D), over the mobile
  grains: the grains' volume flux per unit width through any cross-section of the period, averaged over the period;
- ``bedload/moving``: the number of mobile grains faster than ``motion_threshold`` (default 0.1 sqrt((s-1) g d),
  a tenth of the settling-velocity scale);
- ``bedload/grain_top``: the highest mobile grain's top;
- ``bedload/fluid_velocity``: the water's mean velocity along x (sum m v_x / sum m);
- ``bedload/fluid_force_x``, ``bedload/fluid_force_vertical``: the water's central MLJ force on the mobile grains
  (``compute group/group``, the pair law's single(): the tangential friction is not in it), against the grains'
  buoyancy rho_f g V in the metrics (``fluid_force_vertical_over_buoyancy``: 1 when the pore water's pressure
  carries them as a continuum's would); with the unresolved coupling the whole force of pair sph/dem/drag on the
  mobile grains (pressure gradient, drag, lift: its per-atom ``force`` through ``fix pair``);
- ``bedload/fluid_force_profile`` (array series, unresolved coupling): that force summed by the height of the
  grains' centres on the solid profile's slabs (columns F_x, F_vertical);
- ``bedload/solid_profile`` (array series): ``compute grain/profile`` over all grains (base included) on
  ``profile_bins`` slabs of the vertical from 0 to ``profile_top``: solid fraction and solid velocity by the exact
  slice volume of every grain (src_plugins/compute_grain_profile.md).

After the run, over the window ``[analysis] window`` (default: the second half of the run):

- ``bed_level``: the height where the time-averaged solid fraction falls to half of the bed's (the median of the
  solid fraction where it exceeds half its largest value), linearly interpolated between slab centres; also per
  sample (``bedload/bed_level`` in timeseries.h5);
- ``water_surface``: where the time-averaged SPH kernel sum on the probe ``profile`` (a grid over the period,
  averaged along x) falls to half its median in the water above the bed; ``flow_depth`` = water_surface -
  bed_level;
- ``bed_shear_stress`` = rho_f (g_x + a_drive) h: the momentum balance of the water column above the bed surface in
  steady uniform flow (g_x = g sin(slope), h = flow_depth); ``shields_number`` = tau_b / ((rho_s - rho_f) g d);
- ``transport_rate`` (q_s, the window's mean flux), ``transport_rate_uncertainty`` (the standard error of the means
  of ``BLOCKS`` blocks of the window: the flux's correlation time is far below a block), ``transport_rate_dimensionless``
  q* = q_s / sqrt((s-1) g d^3) and its uncertainty;
- ``grains_in_motion_fraction``: the window's mean of moving / N;
- ``steady``: the flux's two half-window means agree within twice their combined standard error (or within 1e-4 in
  q*), the bed level's within d/10 and the water's mean velocity's within 2 %;
- conservation: ``grain_count_change``, ``fluid_count_change`` (0: nothing created or deleted), ``grains_below_surface``
  (no grain ever rose above the water's surface: a grain leaves the bed region only through the periodic boundary);
- ``entrainment_rate`` and ``deposition_rate``: events per second and m^2 of bed (per m in 2D), an event a mobile
  grain whose speed crossed ``motion_threshold`` upward / downward between two consecutive samples (in the run:
  ``bedload/entrained``, ``bedload/deposited`` per output interval);
- ``top_layer_stress_fraction`` (unresolved coupling): the window's mean water force along x on the mobile grains
  whose centres lie above bed_level - d, over tau_b times the bed's area (1 where the top layer takes the bed
  shear stress and the water in the bed only its own weight's share).
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ... import physics
from ...deck.outputs import PROFILE_COLUMNS
from ...deck.parts import Part

NAME = "bedload"
BLOCKS = 5
SOLID_COLUMNS = ("z", "solid_fraction", "solid_vx", "solid_vz", "centres", "solid_volume")


class Options(BaseModel):
    model_config = ConfigDict(extra="forbid")
    profile: str = "column"              # output.profiles name: the water's probe grid (surface, velocity profile)
    motion_threshold: float | None = Field(default=None, gt=0)   # m/s (default 0.1 sqrt((s-1) g d))
    profile_top: float | None = Field(default=None, gt=0)        # m: top of the solid-fraction slabs (default: box top)
    profile_bins: int | None = Field(default=None, ge=4, le=100000)   # default: slabs of d/10
    drive_in_shear_stress: bool = True   # add the drive's mean acceleration to g_x in tau_b


def mobile(case) -> list[int]:
    """1-based indices of the mobile grain entries (not fixed)."""
    return [i for i, g in enumerate(case.grains, 1) if not g.fixed]


def check(case) -> None:
    if case.fluid is None:
        raise ValueError("analysis.kind = 'bedload' needs [fluid]")
    if not case.grains or not mobile(case):
        raise ValueError("analysis.kind = 'bedload' needs at least one [[grains]] entry with fixed = false")
    if not case.domain.periodic or not case.domain.periodic[0]:
        raise ValueError("analysis.kind = 'bedload': domain.periodic[0] must be true (a flume periodic along x)")
    names = [p.name for p in case.output.profiles]
    if case.analysis.options["profile"] not in names:
        raise ValueError(f"analysis.profile = {case.analysis.options['profile']!r}: no such output.profiles entry "
                         f"(have {names})")


def build(case, system) -> None:
    """The instrument's numbers: grain diameter and density, flume area A, the threshold, the slabs."""
    opts = case.analysis.options
    d = case.dimension
    gs = [system.grains[i - 1] for i in mobile(case)]
    rho_s = gs[0].density
    diam = 2.0 * float(np.mean(np.concatenate([np.full(len(g.centers), g.radius) for g in gs])))
    lo, hi = case.domain.lo, case.domain.hi
    area = (hi[0] - lo[0]) * ((hi[1] - lo[1]) if d == 3 else 1.0)
    g = float(np.linalg.norm(case.gravity_vector()))
    rho_f = case.fluid.rest_density
    thr = opts["motion_threshold"] or 0.1 * math.sqrt((rho_s / rho_f - 1.0) * g * diam)
    top = opts["profile_top"] or hi[d - 1]
    bins = opts["profile_bins"] or max(4, int(round(top / (0.1 * diam))))
    vol = float(sum(np.sum(system.mass[system.type == g.type]) for g in gs)) / rho_s     # the grains' volume
    system.instruments["bedload"] = {"types": [g.type for g in gs], "density": rho_s, "diameter": diam, "volume": vol,
                                     "area": area, "motion_threshold": thr, "profile_top": top,
                                     "profile_bins": bins, "grains": int(sum(len(g.centers) for g in gs))}


def deck_part(system) -> Part:
    part = Part()
    bl = system.instruments.get("bedload")
    if not bl:
        return part
    d = system.dimension
    up = "xyz"[d - 1]
    types = " ".join(str(t) for t in bl["types"])
    part.groups.append((40, f"group bedgrains type {types}"))
    speed = "sqrt(vx*vx+vy*vy+vz*vz)"
    o = part.outputs
    o += [(20, f"variable        bl_mvx atom mass*vx/{bl['density'] * bl['area']:.12g}"),
          (20, f"variable        bl_moving atom {speed}>{bl['motion_threshold']:.10g}"),
          (20, "compute         bl_flux bedgrains reduce sum v_bl_mvx v_bl_moving"),
          (20, "variable        bl_flux equal c_bl_flux[1]"),
          (20, "variable        bl_moving_n equal c_bl_flux[2]"),
          (20, "variable        bl_count equal count(bedgrains)"),
          (20, "variable        bl_fluid equal count(fluid)"),
          (20, f"compute         bl_top bedgrains reduce max v_bl_toph"),
          (20, "variable        bl_top equal c_bl_top"),
          (20, "variable        bl_uf equal vcm(fluid,x)"),

          (20, f"compute         bl_solid grains grain/profile {up} 0.0 {bl['profile_top']:.10g} "
               f"{bl['profile_bins']}")]
    o.insert(0, (20, f"variable        bl_toph atom {up}+radius"))
    # entrainment / deposition between two samples: the moving flag now against the one stored a sample ago
    # (fix store/state); fix ave/time evaluates the counts before store/state overwrites the flag (fixes act at the
    # end of a step in the order defined)
    n = max(1, int(round(system.run.output_interval / system.derived["timestep"]["dt"])))
    o += [(20, "variable        bl_ent atom v_bl_moving*(1-f_bl_prev)"),
          (20, "variable        bl_dep atom (1-v_bl_moving)*f_bl_prev"),
          (20, "compute         bl_events bedgrains reduce sum v_bl_ent v_bl_dep"),
          (20, f"fix             bl_events bedgrains ave/time {n} 1 {n} c_bl_events[1] c_bl_events[2]"),
          (20, f"fix             bl_prev bedgrains store/state {n} v_bl_moving"),
          (20, "variable        bl_entrained equal f_bl_events[1]"),
          (20, "variable        bl_deposited equal f_bl_events[2]")]
    # (order >= 40: not in the thermo line, which prints between the samples)
    part.variables += [(45, "bedload/entrained", "bl_entrained"), (45, "bedload/deposited", "bl_deposited")]
    part.variables += [(20, "bedload/flux", "bl_flux"), (20, "bedload/moving", "bl_moving_n"),
                       (20, "bedload/grain_count", "bl_count"), (20, "bedload/fluid_count", "bl_fluid"),
                       (20, "bedload/grain_top", "bl_top"), (20, "bedload/fluid_velocity", "bl_uf")]
    if system.coupling.method == "mlj":
        # the central MLJ force of the water on the mobile grains (pair single(): without the tangential friction)
        o += [(20, "compute         bl_ff bedgrains group/group fluid pair yes"),
              (20, "variable        bl_ffx equal c_bl_ff[1]"),
              (20, f"variable        bl_ffv equal c_bl_ff[{d}]")]
    elif system.coupling.method == "unresolved":
        # the water's whole force on each mobile grain (pair sph/dem/drag's per-atom output, copied every step so
        # that any sample may read it), summed and by the height of the grains' centres (the solid profile's slabs)
        dz = slab_height(bl)
        o += [(20, "fix             bl_fw bedgrains pair 1 sph/dem/drag force 0"),
              (20, f"compute         bl_fwr bedgrains reduce sum f_bl_fw[1] f_bl_fw[{d}]"),
              (20, "variable        bl_ffx equal c_bl_fwr[1]"),
              (20, "variable        bl_ffv equal c_bl_fwr[2]"),
              (20, f"compute         bl_fwc bedgrains chunk/atom bin/1d {up} 0.0 {dz:.12g} units box "
                   f"bound {up} 0.0 {bl['profile_top']:.12g} discard yes"),
              (20, f"compute         bl_fwp bedgrains reduce/chunk bl_fwc sum f_bl_fw[1] f_bl_fw[{d}]")]
        part.arrays.append(("bedload/fluid_force_profile", "bl_fwp"))
    if system.coupling.method in ("mlj", "unresolved"):
        part.variables += [(45, "bedload/fluid_force_x", "bl_ffx"), (45, "bedload/fluid_force_vertical", "bl_ffv")]
    part.arrays.append(("bedload/solid_profile", "bl_solid"))
    return part


# -- analysis --------------------------------------------------------------------------------------------------------
def half_level(z, s, above=None) -> float:
    """The highest height where the profile s(z) falls to half of its bulk value (the median of s where s exceeds
    half its largest value), linearly interpolated between the points; ``above``: only z > above is searched.
    NaN where s never falls below the half (no surface below the profile's top)."""
    z, s = np.asarray(z, float), np.asarray(s, float)
    sel = z > above if above is not None else np.ones(len(z), bool)
    if not np.any(s[sel] > 0):
        return float("nan")
    inside = s[sel]
    half = 0.5 * float(np.median(inside[inside > 0.5 * inside.max()]))
    idx = np.flatnonzero(sel & (s > half))
    top = int(idx.max())
    if top + 1 >= len(s):
        return float("nan")
    z0, z1, s0, s1 = z[top], z[top + 1], s[top], s[top + 1]
    return float(z0 + (s0 - half) / (s0 - s1) * (z1 - z0))


def window(case, series) -> tuple[float, float]:
    if case.analysis.window:
        return tuple(case.analysis.window)
    t = np.asarray(series["time"])
    end = float(t[-1]) if len(t) else 0.0
    sp = case.gravity.spinup           # not before the tilt has reached the slope measured
    return (max(0.5 * end, sp.until + sp.ramp if sp else 0.0), end)


def _sel(series, w):
    t = np.asarray(series["time"])
    return (t >= w[0] - 1e-12) & (t <= w[1] + 1e-12)


def block_stats(v, blocks=BLOCKS) -> tuple[float, float]:
    """Mean and the standard error of the mean from ``blocks`` consecutive block means."""
    v = np.asarray(v, float)
    if len(v) < blocks:
        return float(np.mean(v)) if len(v) else float("nan"), float("nan")
    means = np.array([b.mean() for b in np.array_split(v, blocks)])
    return float(v.mean()), float(means.std(ddof=1) / math.sqrt(blocks))


def bed_levels(series) -> np.ndarray:
    """The bed level of every sample (half the bulk solid fraction, :func:`half_level`)."""
    arr = np.asarray(series["bedload/solid_profile"])
    return np.array([half_level(a[:, 0], a[:, 1]) for a in arr])


def water_surface(case, series, w, name, bed) -> float:
    """Where the time-averaged, x-averaged kernel sum of the probe grid falls to half (above the bed level)."""
    arr = np.asarray(series[f"profiles/{name}"])[_sel(series, w)]
    if not len(arr):
        return float("nan")
    up = PROFILE_COLUMNS.index("xyz"[case.dimension - 1])
    mean = arr.mean(axis=0)
    z = mean[:, up]
    levels = np.unique(np.round(z, 10))
    s = np.array([mean[np.isclose(z, lv), PROFILE_COLUMNS.index("kernel_sum")].mean() for lv in levels])
    return half_level(levels, s, above=bed)


def fluid_profile(case, series, w, name) -> np.ndarray:
    """The water's time- and x-averaged velocity profile: rows (z, vx, kernel_sum)."""
    arr = np.asarray(series[f"profiles/{name}"])[_sel(series, w)]
    up = PROFILE_COLUMNS.index("xyz"[case.dimension - 1])
    vx, ks = PROFILE_COLUMNS.index("vx"), PROFILE_COLUMNS.index("kernel_sum")
    z = arr[0, :, up]
    levels = np.unique(np.round(z, 10))
    rows = []
    for lv in levels:
        at = np.isclose(z, lv)
        s = arr[:, at, ks]
        filled = s > 0
        u = (arr[:, at, vx] * filled).sum() / max(filled.sum(), 1)
        rows.append((lv, u if filled.any() else np.nan, s.mean()))
    return np.array(rows)


def metrics(case, system, series) -> tuple[dict, dict]:
    opts, bl = case.analysis.options, system.instruments["bedload"]
    w = window(case, series)
    sel = _sel(series, w)
    if not np.any(sel):
        raise ValueError(f"no sample in the window {w} s")
    rho_f, rho_s, d = case.fluid.rest_density, bl["density"], bl["diameter"]
    g_vec = np.asarray(case.gravity_vector(), float)
    g = float(np.linalg.norm(g_vec))
    s1 = rho_s / rho_f - 1.0
    levels = bed_levels(series)
    solid = np.asarray(series["bedload/solid_profile"])[sel].mean(axis=0)
    bed = half_level(solid[:, 0], solid[:, 1])
    surface = water_surface(case, series, w, opts["profile"], bed)
    h = surface - bed
    a_drive = 0.0
    if opts["drive_in_shear_stress"] and "drive/acceleration" in series:
        a_drive = float(np.mean(np.asarray(series["drive/acceleration"], float)[sel]))
    tau = rho_f * (g_vec[0] + a_drive) * h
    theta = tau / ((rho_s - rho_f) * g * d)
    flux = np.asarray(series["bedload/flux"], float)
    q, dq = block_stats(flux[sel])
    scale = math.sqrt(s1 * g * d ** 3)
    moving = np.asarray(series["bedload/moving"], float)[sel]
    count = np.asarray(series["bedload/grain_count"], float)
    fluid = np.asarray(series["bedload/fluid_count"], float)
    top = np.asarray(series["bedload/grain_top"], float)
    fh, sh = np.array_split(flux[sel], 2)
    (m1, e1), (m2, e2) = block_stats(fh, 3), block_stats(sh, 3)
    flux_steady = abs(m1 - m2) <= max(2.0 * math.hypot(e1, e2), 1e-4 * scale)
    lh = np.array_split(levels[sel], 2)
    level_steady = abs(np.nanmean(lh[0]) - np.nanmean(lh[1])) <= 0.1 * d
    uf = np.asarray(series["bedload/fluid_velocity"], float)[sel]
    uh = np.array_split(uf, 2)
    u_steady = abs(uh[0].mean() - uh[1].mean()) <= 0.02 * max(abs(uf.mean()), 1e-12)
    m = {"window": list(w), "bed_level": bed, "water_surface": surface, "flow_depth": h,
         "bed_shear_stress": tau, "shields_number": theta,
         "transport_rate": q, "transport_rate_uncertainty": dq,
         "transport_rate_dimensionless": q / scale, "transport_rate_dimensionless_uncertainty": dq / scale,
         "grains_in_motion_fraction": float(moving.mean() / bl["grains"]),
         "fluid_mean_velocity": float(uf.mean()), "drive_acceleration": a_drive,
         "steady": bool(flux_steady and level_steady and u_steady),
         "steady_flux_halves": [m1, m2], "steady_bed_level_halves": [float(np.nanmean(x)) for x in lh],
         "steady_fluid_velocity_halves": [float(x.mean()) for x in uh],
         "grain_count_change": int(count.max() - count.min()), "fluid_count_change": int(fluid.max() - fluid.min()),
         "grains_below_surface": bool(np.all(top < surface)) if math.isfinite(surface) else None,
         "grain_top_max": float(top.max()), "motion_threshold": bl["motion_threshold"]}
    t = np.asarray(series["time"], float)[sel]
    span = float(t[-1] - t[0]) if len(t) > 1 else float("nan")
    for key, name in (("bedload/entrained", "entrainment_rate"), ("bedload/deposited", "deposition_rate")):
        ev = np.asarray(series[key], float)[sel][1:]      # each sample counts the events since the one before
        m[name] = float(ev.sum() / span / bl["area"]) if span > 0 else None
    if "bedload/fluid_force_vertical" in series:
        # the water's central force on the mobile grains against their buoyancy rho_f g V (pores full, hydrostatic)
        # and against the weight of the water column above the bed resting on them (-rho_f g h A)
        fv = float(np.mean(np.asarray(series["bedload/fluid_force_vertical"], float)[sel]))
        m["fluid_force_vertical"] = fv
        m["fluid_force_x"] = float(np.mean(np.asarray(series["bedload/fluid_force_x"], float)[sel]))
        m["buoyancy"] = rho_f * g * bl["volume"]
        m["fluid_force_vertical_over_buoyancy"] = fv / m["buoyancy"]
        m["water_column_weight"] = rho_f * g * h * bl["area"]
    if "bedload/fluid_force_profile" in series:
        # where the water's force along the flow is taken: the grains whose centres lie above bed_level - d (the
        # top layer) against the bed shear stress times the bed's area
        z, fx, _ = force_profile(series, sel, bl).T
        m["fluid_force_x_top_layer"] = float(fx[z >= bed - d].sum())
        m["top_layer_stress_fraction"] = m["fluid_force_x_top_layer"] / (tau * bl["area"])
    ref = {"density_ratio_minus_1": s1, "grain_diameter": d, "transport_scale": scale}
    ref.update(laws(theta, d, rho_s, rho_f, g))
    return m, ref


def force_profile(series, sel, bl) -> np.ndarray:
    """The window's mean of the water's force on the mobile grains by the height of their centres: rows (z of the
    slab's centre, sum F_x, sum F_vertical) [m, N, N]."""
    f = np.asarray(series["bedload/fluid_force_profile"], float)[sel].mean(axis=0).reshape(-1, 2)
    return np.column_stack([(np.arange(len(f)) + 0.5) * slab_height(bl), f])


def slab_height(bl) -> float:
    """The height of the profiles' slabs (solid fraction, water force by height), m."""
    return bl["profile_top"] / bl["profile_bins"]


def laws(theta, d, rho_s, rho_f, g) -> dict:
    """q* of Meyer-Peter & Mueller (critical 0.047) and both Wong-Parker forms at theta (lmpsed.physics)."""
    if not math.isfinite(theta) or theta < 0:
        return {"meyer_peter_mueller": None, "wong_parker_3_2": None, "wong_parker_1_6": None}
    scale = math.sqrt((rho_s / rho_f - 1.0) * g * d ** 3)
    args = (theta, d, rho_s, rho_f, g)
    return {"meyer_peter_mueller": float(physics.meyer_peter_mueller(*args)) / scale,
            "wong_parker_3_2": float(physics.wong_parker(*args, form="3/2")) / scale,
            "wong_parker_1_6": float(physics.wong_parker(*args, form="1.6")) / scale}


def final_arrays(case, system, series) -> dict:
    w = window(case, series)
    sel = _sel(series, w)
    out = {"bedload/bed_level": (bed_levels(series), {"definition": "half the bulk solid fraction"})}
    if np.any(sel):
        solid = np.asarray(series["bedload/solid_profile"])[sel].mean(axis=0)
        out["final/bedload/solid_profile/mean"] = (solid, {"window": list(w), "samples": int(sel.sum()),
                                                           "columns": ",".join(SOLID_COLUMNS)})
        name = case.analysis.options["profile"]
        out["final/bedload/fluid_profile/mean"] = (fluid_profile(case, series, w, name),
                                                   {"window": list(w), "columns": "z,vx,kernel_sum"})
        if "bedload/fluid_force_profile" in series:
            out["final/bedload/fluid_force_profile/mean"] = (
                force_profile(series, sel, system.instruments["bedload"]),
                {"window": list(w), "columns": "z,force_x,force_vertical", "definition": "sum over the mobile "
                 "grains whose centres lie in the slab of the water's force (pair sph/dem/drag)"})
    return out


def report(runs, out) -> list:
    from .tables import write_report

    return write_report(runs, out)
