"""Open-channel flow (thesis section 5.4): the experiment plug-in ``channel`` (``[analysis] kind = "channel"``,
:mod:`lmpsed.experiments`; the case files are ``cases/channel/``).

The run provides (deck parts of the core, :mod:`lmpsed.deck.openbc` and :mod:`lmpsed.deck.outputs`): a probe line
``profiles/<profile>`` (Shepard interpolation, ``compute sph/probe``, every output interval), the cross-section
``sections/<section>/depth`` and ``/discharge`` and, with open boundaries, the inlet's released and the sinks'
deleted particle counts and masses. From them, over the averaging window ``[analysis] window`` (default [20, 30] s,
as the thesis; for a shorter run its last third):

- ``profile_rms_error_pct``: RMS over the probe points from ``d_weq + ds/2`` above the bed to ``ds/2`` below the
  mean surface (the thesis' offsets, section 5.4.3) of (u - u_ref) / u_m in %, u the time-averaged interpolated
  velocity along x, u_ref Bezzola's law (5.8) for ``law = "bezzola"`` with u_m from (5.9) (or ``mean_velocity``);
  ``profile_max_error_pct``: the largest |u - u_ref| / u_max in %, for ``law = "poiseuille"`` the plane
  Poiseuille parabola u = a/(2 nu) z (H - z) between walls at ``bed_level`` and ``bed_level + flow_depth``, a the
  along-flow body acceleration (gravity's x component plus the drive's mean), nu = mu / rho0; for ``law =
  "uniform"`` u_ref = ``mean_velocity`` everywhere (a stream through an open box);
- ``flow_depth``: the height above the bed level where the time-averaged kernel sum on the probe line falls to half
  its value in the water (:func:`surface_depth`); ``mean_velocity`` = the section's discharge / ``flow_depth``;
  ``discharge_in``, ``discharge_out`` (the inlet's released and the sinks' deleted mass per rho0 and time over the
  window, m^2/s in 2D);
- signed errors for ``lmpsed calibrate`` (a root search): ``profile_mean_error_pct`` (the mean of (u - u_ref) /
  u_m), ``profile_lower_error_pct`` (the same over the lower half of the range: the bed friction's share, Fig.
  5-19), ``flow_depth_error_pct`` ((h - h_f) / h_f: the weir's);
- ``mass_balance_error`` = |N_in - N_out - (N(t_end) - N(0))| / N_in over the whole run (exact counting: 0);
- ``steady``: the means of the section's depth and discharge over the window's second half within 2 % of those over
  its first half, and the discharge out within 2 % of the discharge in (``*_half_change_pct``,
  ``throughflow_imbalance_pct``; the deviation of five block means, ``*_block_deviation_pct``, is reported beside:
  the station's oscillations); ``drive_error_pct`` (periodic flume): the bulk velocity's mean over the window against the target.
"""
from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ... import physics
from ...deck.outputs import PROFILE_COLUMNS     # the columns of compute sph/probe's array

NAME = "channel"
STEADY_BLOCKS, STEADY_TOL = 5, 0.02


class Options(BaseModel):
    """The channel's reference and where it is measured."""
    model_config = ConfigDict(extra="forbid")
    law: Literal["bezzola", "poiseuille", "uniform"] = "bezzola"   # uniform: u = mean_velocity everywhere
    profile: str = "station"            # output.profiles name of the probe line
    section: str = "station"            # output.sections name for depth and discharge
    flow_depth: float = Field(gt=0)     # m: h_f of (5.8)/(5.9), or the Poiseuille channel width H
    grain_diameter: float | None = Field(default=None, gt=0)   # m: d_s (bezzola: y_R = d_s)
    mean_velocity: float | None = Field(default=None, gt=0)    # m/s: u_m (default: (5.9))
    bed_level: float = 0.0              # m: height of the bed (z = 0 of the law)
    near_bed_offset: float | None = Field(default=None, ge=0)  # m: lowest point used (default d_weq + ds/2)


def check(case) -> None:
    opts = case.analysis.options
    names = [p.name for p in case.output.profiles]
    if opts["profile"] not in names:
        raise ValueError(f"analysis.profile = {opts['profile']!r}: no such output.profiles entry (have {names})")
    if opts["law"] == "bezzola" and opts["grain_diameter"] is None:
        raise ValueError("analysis.grain_diameter: required for law = 'bezzola' (y_R = d_s in (5.8))")
    if opts["law"] == "uniform" and opts["mean_velocity"] is None:
        raise ValueError("analysis.mean_velocity: required for law = 'uniform'")
    if opts["law"] == "poiseuille" and (case.fluid is None or case.fluid.viscosity != "morris"):
        raise ValueError("analysis.law = 'poiseuille' needs fluid.viscosity = 'morris' (a physical viscosity)")


def window(case, series) -> tuple[float, float]:
    t = np.asarray(series["time"])
    if case.analysis.window:
        return tuple(case.analysis.window)
    end = float(t[-1]) if len(t) else 0.0
    return (20.0, 30.0) if end >= 30.0 else (2.0 * end / 3.0, end)


def _in_window(series, w):
    t = np.asarray(series["time"])
    return (t >= w[0] - 1e-12) & (t <= w[1] + 1e-12)


def slope(case) -> float:
    """S_b: the tangent of the flume's tilt (gravity.slope), or of the gravity's x share."""
    g = case.gravity_vector()
    up = case.dimension - 1
    return abs(g[0]) / abs(g[up]) if g[up] else 0.0


def reference_profile(case, system, z, opts, drive_acceleration=0.0):
    """u_ref(z) and the velocity that normalises the errors (u_m for bezzola, u_max for poiseuille)."""
    if opts["law"] == "bezzola":
        s, h, d = slope(case), opts["flow_depth"], opts["grain_diameter"]
        g = float(np.linalg.norm(case.gravity_vector()))
        u = physics.bezzola_velocity(np.maximum(z, 1e-9), h, s, d, g=g)
        um = opts["mean_velocity"] or physics.bezzola_mean_velocity(h, s, d, g=g)
        return np.asarray(u, float), float(um)
    if opts["law"] == "uniform":
        um = opts["mean_velocity"]
        return np.full(len(z), float(um)), float(um)
    f = case.fluid
    nu = f.dynamic_viscosity / f.rest_density
    a = case.gravity_vector()[0] + drive_acceleration
    H = opts["flow_depth"]
    u = a / (2.0 * nu) * z * (H - z)
    return np.asarray(u, float), float(abs(a) * H * H / (8.0 * nu))


def near_bed_offset(case, system, opts) -> float:
    """d_weq of the bed wall (the wall whose region is a plane facing up through the bed) + ds/2 (section 5.4.3)."""
    if opts["near_bed_offset"] is not None:
        return opts["near_bed_offset"]
    ds = case.fluid.spacing
    d_eq = max((w.params.get("d_weq", 0.0) for w in system.walls if w.region.style == "plane"), default=0.0)
    return d_eq + 0.5 * ds


def profile_metrics(case, system, series, w, opts) -> tuple[dict, dict]:
    key = f"profiles/{opts['profile']}"
    arr = np.asarray(series[key])[_in_window(series, w)]              # samples x points x columns
    if not len(arr):
        raise ValueError(f"no profile sample in the window {w} s")
    col = {c: i for i, c in enumerate(PROFILE_COLUMNS)}
    up = col["xyz"[case.dimension - 1]]
    z = arr[0, :, up] - opts["bed_level"]
    filled = arr[:, :, col["kernel_sum"]] > 0
    u = np.where(filled.sum(0) > 0, (arr[:, :, col["vx"]] * filled).sum(0) / np.maximum(filled.sum(0), 1), np.nan)
    depth = _depth(case, series, w, opts, arr, z)
    ds = case.fluid.spacing
    if opts["law"] == "bezzola":
        lo, hi = near_bed_offset(case, system, opts), depth - 0.5 * ds
    else:
        lo, hi = 0.5 * ds, opts["flow_depth"] - 0.5 * ds
    drive = _mean(series, "drive/acceleration", w)
    u_ref, scale = reference_profile(case, system, z, opts, drive or 0.0)
    use = (z >= lo - 1e-12) & (z <= hi + 1e-12) & np.isfinite(u)
    if not np.any(use):
        raise ValueError(f"no probe point between {lo:.4g} and {hi:.4g} m above the bed with water")
    err = (u[use] - u_ref[use]) / scale
    lower = z[use] <= 0.5 * (lo + hi)
    m = {"profile_rms_error_pct": float(100.0 * math.sqrt(np.mean(err ** 2))),
         "profile_max_error_pct": float(100.0 * np.max(np.abs(err))),
         # signed, for a root search (lmpsed calibrate): the mean error, and that of the lower half of the range
         "profile_mean_error_pct": float(100.0 * np.mean(err)),
         "profile_lower_error_pct": float(100.0 * np.mean(err[lower])) if np.any(lower) else None,
         "profile_points_used": int(use.sum()), "profile_range_m": [float(lo), float(hi)],
         "profile_z": z.tolist(), "profile_u": [None if not math.isfinite(v) else float(v) for v in u],
         "profile_u_reference": u_ref.tolist(), "profile_samples": int(len(arr)), "profile_depth": depth}
    ref = {"profile_law": opts["law"], "profile_scale_velocity": scale}
    return m, ref


def surface_depth(arr, z) -> float:
    """The flow depth at the probe line: where the time-averaged kernel sum S(z) (column ``kernel_sum``, ~1 in the
    water) falls to half of its median over the water below, linearly interpolated between the probe points, above
    the bed level (z = 0). The kernel sum of a free surface falls from full to empty over the kernel support, its half
    at the surface itself (the top particle's centre + ds/2 on a lattice)."""
    s = np.mean(arr[:, :, PROFILE_COLUMNS.index("kernel_sum")], axis=0)
    inside = s[z > 0]
    if not len(inside) or not np.any(inside > 0):
        return float("nan")
    half = 0.5 * float(np.median(inside[inside > 0.5 * inside.max()]))
    top = int(np.flatnonzero(s > half).max())
    if top + 1 >= len(s):
        return float("nan")       # no surface below the line's top (e.g. water periodic across the flow)
    z0, z1, s0, s1 = z[top], z[top + 1], s[top], s[top + 1]
    return float(z0 + (s0 - half) / (s0 - s1) * (z1 - z0))


def _depth(case, series, w, opts, arr, z) -> float:
    """The surface's height on the probe line; where the line finds no surface, the section's water depth."""
    d = surface_depth(arr, z)
    if math.isfinite(d):
        return d
    d = _mean(series, f"sections/{opts['section']}/depth", w)
    return d if d is not None else float("nan")


def _mean(series, key, w):
    if key not in series or not len(series[key]):
        return None
    v = np.asarray(series[key], float)[_in_window(series, w)]
    return float(np.mean(v)) if len(v) else None


def _rate(series, keys, w, rho0) -> float | None:
    """d(mass)/dt / rho0 over the window, summed over the series ``keys`` (cumulative masses)."""
    sel = _in_window(series, w)
    t = np.asarray(series["time"])[sel]
    if not keys or len(t) < 2:
        return None
    total = sum(np.asarray(series[k], float)[sel] for k in keys)
    return float((total[-1] - total[0]) / (t[-1] - t[0]) / rho0)


def balance_metrics(case, series, w) -> dict:
    """Discharges of the open boundaries and the exact particle balance."""
    rho0 = case.fluid.rest_density
    ins = [k for k in series if k.startswith("inflow/") and k.endswith("/released_mass")]
    outs = [k for k in series if k.startswith("outflow/") and k.endswith("/deleted_mass")]
    m = {"discharge_in": _rate(series, ins, w, rho0), "discharge_out": _rate(series, outs, w, rho0)}
    n_in = sum(float(series[k][-1]) for k in series if k.startswith("inflow/") and k.endswith("/released"))
    n_out = sum(float(series[k][-1]) for k in series if k.startswith("outflow/") and k.endswith("/deleted"))
    count = np.asarray(series["fluid/count"], float)
    m["particles_in"], m["particles_out"] = int(n_in), int(n_out)
    m["mean_fluid_particles"] = float(np.mean(count))     # for particle-steps per second
    m["fluid_particles_change"] = int(count[-1] - count[0])
    m["mass_balance_error"] = (abs(n_in - n_out - (count[-1] - count[0])) / n_in) if n_in > 0 else None
    if not ins and not outs:     # a closed (periodic) run: the count itself must not change
        m["mass_balance_error"] = float(abs(count[-1] - count[0]) / count[0])
    return m


def steady_metrics(series, w, opts, balance=None) -> dict:
    """Steady over the window: the means of the section's depth and discharge over the window's second half differ
    from those over its first half by at most 2 %, and with open boundaries the discharge out is within 2 % of the
    discharge in. Also reported: the largest deviation of five block means from the window mean (the station's
    oscillations: +-1-2.5 % at ds = 0.01 m; a least-squares drift over the window follows them, by up to 6 %)."""
    out = {}
    ok = True
    sel = _in_window(series, w)
    t = np.asarray(series["time"], float)[sel]
    for q in ("depth", "discharge"):
        key = f"sections/{opts['section']}/{q}"
        if key not in series:
            continue
        v = np.asarray(series[key], float)[sel]
        if len(v) < STEADY_BLOCKS or not v.mean():
            ok = False
            continue
        blocks = np.array([b.mean() for b in np.array_split(v, STEADY_BLOCKS)])
        out[f"{q}_block_deviation_pct"] = 100.0 * float(np.max(np.abs(blocks / v.mean() - 1.0)))
        half = t >= 0.5 * (t[0] + t[-1])
        change = float(v[half].mean() / v[~half].mean() - 1.0)
        out[f"{q}_half_change_pct"] = 100.0 * change
        ok = ok and abs(change) <= STEADY_TOL
    if balance and balance.get("discharge_in") and balance.get("discharge_out") is not None:
        imb = balance["discharge_out"] / balance["discharge_in"] - 1.0
        out["throughflow_imbalance_pct"] = 100.0 * imb
        ok = ok and abs(imb) <= STEADY_TOL
    out["steady"] = bool(ok and out)
    return out


def metrics(case, system, series) -> tuple[dict, dict]:
    opts = case.analysis.options
    w = window(case, series)
    m, ref = profile_metrics(case, system, series, w, opts)
    m["window"] = list(w)
    section_depth, q = (_mean(series, f"sections/{opts['section']}/{k}", w) for k in ("depth", "discharge"))
    depth = m["profile_depth"]
    m["flow_depth"], m["section_water_depth"], m["discharge"] = depth, section_depth, q
    # the mean velocity above the bed level: the section's discharge over the depth there (the water below the bed
    # level of a grain bed, in its pores, is counted in the discharge; it moves slowly)
    m["mean_velocity"] = q / depth if depth and q is not None else None
    m["flow_depth_error_pct"] = 100.0 * (depth / opts["flow_depth"] - 1.0) if depth and math.isfinite(depth) else None
    bal = balance_metrics(case, series, w)
    m.update(bal)
    m.update(steady_metrics(series, w, opts, bal))
    if system.drive is not None:
        u = _mean(series, "drive/bulk_velocity", w)
        target = system.drive["bulk_velocity"]
        m["drive_bulk_velocity"] = u
        m["drive_error_pct"] = 100.0 * (u - target) / target if u is not None else None
        m["drive_acceleration"] = _mean(series, "drive/acceleration", w)
        ref["drive_target"] = target
    ref.update({"flow_depth": opts["flow_depth"], "slope": slope(case)})
    if opts["law"] == "bezzola":
        ref["mean_velocity"] = ref["profile_scale_velocity"]
    return m, ref


def final_arrays(case, system, series) -> dict:
    """Every probe profile's time average over the window, ``final/profiles/<name>/mean`` (points x columns of
    PROFILE_COLUMNS), with the window and the number of samples as attributes."""
    w = window(case, series)
    sel = _in_window(series, w)
    out = {}
    for p in case.output.profiles:
        key = f"profiles/{p.name}"
        if key in series and np.any(sel):
            arr = np.asarray(series[key])[sel]
            out[f"final/{key}/mean"] = (arr.mean(axis=0), {"window": list(w), "samples": int(len(arr)),
                                                           "columns": ",".join(PROFILE_COLUMNS)})
    return out


def report(runs, out) -> list:
    """``lmpsed report channel``: every channel run under ``runs`` (results.json with experiment = channel) in one
    table, and its time-averaged profile against the reference (channel_report.md, channel_report.png)."""
    from .tables import write_report

    return write_report(runs, out)
