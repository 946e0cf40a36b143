"""Settling-velocity experiment of Vetsch (2012), section 5.3: terminal velocity, steady window, fluid force.

The experiment plug-in ``settling`` (``[analysis] kind = "settling"``, :mod:`lmpsed.experiments`): its metrics
(:func:`metrics`), the derived fluid-force series, release-point ensembles and its report (``lmpsed report
settling``: our table beside Tab. 5-8 and a picture). It needs no instrument: the release is the grain's own
``hold_until`` and the sphere's series are the core's ``grain1/...``.

Steady-window criterion (stated once, used everywhere):

* only samples after the release (``t > hold_until``) with the sphere fully submerged (centre at least one
  radius below the initial water surface) and its lowest point still more than ``bottom_gap`` = 2 radii above
  the tank bottom (so neither the plunge nor the bottom's squeeze film enters the average) are candidates;
* a window [t_a, t_b] of at least ``min_duration`` (0.1 s, and 20 samples) is *steady* when a linear fit of the
  settling velocity over it changes by less than ``rel_tol`` = 5% of the window mean across the window
  (|slope| (t_b - t_a) <= 0.05 |mean|) — no trend, whatever the noise;
* the velocity must stay there: after the window, its running mean (over min_duration/4) must not leave the
  window mean by more than 2 rel_tol (10%) up to the end of the candidates (a plateau followed by further
  acceleration is not terminal);
* of all steady windows (starts and ends on a grid of ~ 1/4 of ``min_duration``), the longest is taken; ties
  go to the later one. None: ``steady = False`` and the terminal velocity reported is the mean over the last
  ``min_duration`` before the bottom limit (as the thesis' AA3D, "no constant settling velocity reached").

The terminal velocity is the thesis' own estimate w_s = Delta h / Delta t over the window (5.3.3); its
uncertainty is the standard error of 5 block means combined in quadrature with the rms deviation of the
fitted trend across the window (|slope| T / sqrt(12)).

The fluid force on the sphere is derived from the total force the run records (``grain1/force_total_*``,
fluid + gravity + contacts): F_fluid = F_total - m g, set to NaN while the sphere touches the bottom (gap below
its radius x 1e-3, where a contact force enters). In the steady window it balances the weight (terminal
state); its fluctuation spectrum (dominant frequency, amplitude) is the measurement of the momentum exchange with
the discrete fluid particles (section 5.3.3).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ... import physics
from ...data import read_table

NAME = "settling"
MIN_DURATION = 0.1     # s
MIN_SAMPLES = 20
REL_TOL = 0.05
BOTTOM_GAP_RADII = 2.0


def _linfit_stats(t, v):
    """Prefix sums for O(1) least-squares slope and mean of any window."""
    c = lambda a: np.concatenate([[0.0], np.cumsum(a)])
    return c(np.ones_like(t)), c(t), c(v), c(t * t), c(t * v)


def _window(stats, a, b):
    n, st, sv, stt, stv = (s[b] - s[a] for s in stats)
    mean_t, mean_v = st / n, sv / n
    var_t = stt / n - mean_t ** 2
    slope = (stv / n - mean_t * mean_v) / var_t if var_t > 0 else 0.0
    return mean_v, slope


def steady_window(t, v, min_duration=MIN_DURATION, rel_tol=REL_TOL, min_samples=MIN_SAMPLES):
    """Longest window ``(a, b)`` (slice indices) in which the linear trend of ``v`` changes by at most
    ``rel_tol`` of its mean across the window; None when no window of ``min_duration`` qualifies."""
    t, v = np.asarray(t, float), np.asarray(v, float)
    n = len(t)
    if n < min_samples or t[-1] - t[0] < min_duration:
        return None
    dt = float(np.median(np.diff(t)))
    step = max(1, int(round(0.25 * min_duration / dt)))
    stats = _linfit_stats(t, v)
    starts = list(range(0, n, step))
    ends = sorted(set(list(range(n, 0, -step)) + [n]))
    # running mean over ~min_duration/4 for the "it stays there" check after the window
    k = max(1, int(round(0.25 * min_duration / dt)))
    smooth = np.convolve(v, np.ones(k) / k, mode="same")
    best, best_len = None, -1.0
    for a in starts:
        for b in ends:
            if b - a < min_samples:
                continue
            dur = t[b - 1] - t[a]
            if dur < min_duration or dur < best_len - 1e-12:
                continue
            mean, slope = _window(stats, a, b)
            if mean <= 0:
                continue
            if abs(slope) * dur > rel_tol * mean:
                continue
            tail = smooth[b:max(b, n - k // 2)]
            if len(tail) and np.max(np.abs(tail - mean)) > 2.0 * rel_tol * mean:
                continue     # the velocity leaves the window's level afterwards: not terminal
            if dur > best_len + 1e-12 or b > best[1]:
                best, best_len = (a, b), dur
    return best


def fluid_force(case, system, series) -> dict:
    """Derived series ``grain1/force_fluid_<axis>`` (N; 2D: N/m): total force minus gravity m g, NaN while the
    sphere touches the bottom plane (contact force) — see the module docstring."""
    g = system.grains[0]
    d = case.dimension
    gv = np.array(case.gravity_vector())
    up = "xyz"[d - 1]
    z = np.asarray(series[f"grain1/position_{up}"], float)
    touching = z - g.radius <= _bottom(system) + 1e-3 * g.radius
    out = {}
    for i, ax in enumerate("xyz"[:d]):
        key = f"grain1/force_total_{ax}"
        if key in series:
            f = np.asarray(series[key], float) - g.mass * gv[i]
            out[f"grain1/force_fluid_{ax}"] = np.where(touching, np.nan, f)
    return out


def _bottom(system) -> float:
    """Height of the tank bottom the grain collides with (the bottom force-law plane), 0 if none."""
    for w in system.walls:
        if w.region.style == "plane" and w.region.normal and abs(w.region.normal[-1]) > 0.99:
            return float(w.region.point[-1])
    return 0.0


def tank_width(case) -> float:
    """Width l_f [m] of the settling tank (5.6): the tank's length, else the domain's extent along x."""
    return case.tank.length if case.tank else case.domain.hi[0] - case.domain.lo[0]


def target_velocity(case, system) -> tuple[float, dict]:
    """Wall-corrected target (5.3.1): unhindered w_s from (5.3) (sphere, C_D = 0.44) or (5.5) (cylinder,
    C_D = 1.2), times gamma_w = 1 - lambda^1.5 (5.6), lambda = 2 r / l_f."""
    g = system.grains[0]
    d = case.dimension
    rho_f = case.fluid.rest_density
    gmag = float(np.linalg.norm(case.gravity_vector()))
    cd = 0.44 if d == 3 else 1.2
    w_free = float(physics.terminal_velocity(g.radius, g.density, rho_f, cd, dim=d, g=gmag))
    gamma = float(physics.wall_correction(2.0 * g.radius / tank_width(case)))
    ref = {"terminal_velocity_unhindered": w_free, "drag_coefficient": cd, "wall_correction_factor": gamma,
           "terminal_velocity_target": w_free * gamma}
    ref.update(case.analysis.reference)
    return float(ref["terminal_velocity_target"]), ref


def spectrum(t, f):
    """Dominant frequency (Hz) and rms amplitude of the fluctuation of ``f`` about its linear trend."""
    ok = np.isfinite(f)
    t, f = t[ok], f[ok]
    if len(t) < 16:
        return float("nan"), float("nan")
    f = f - np.polyval(np.polyfit(t, f, 1), t)
    dt = float(np.median(np.diff(t)))
    amp = np.abs(np.fft.rfft(f * np.hanning(len(f))))
    freq = np.fft.rfftfreq(len(f), dt)
    k = 1 + int(np.argmax(amp[1:]))
    return float(freq[k]), float(np.std(f))


def metrics(case, system, series) -> tuple[dict, dict]:
    """Metrics of a settling run: terminal_velocity (+ uncertainty, steady window), terminal_velocity_target,
    relative_error, steady, reynolds_number (water's viscosity) and the numerical one of the artificial
    viscosity, the fluid force over the window (mean / weight, fluctuation frequency and rms), and the
    grain-to-fluid-particle mass ratio."""
    g = system.grains[0]
    d = case.dimension
    up = "xyz"[d - 1]
    target, reference = target_velocity(case, system)
    t = np.asarray(series["time"], float)
    z = np.asarray(series[f"grain1/position_{up}"], float)
    v = -np.asarray(series[f"grain1/velocity_{up}"], float)
    surface = system.derived.get("water_surface") or float("inf")
    bottom = _bottom(system)
    sel = (t > g.hold_until + 1e-12) & (z < surface - g.radius) & (z - g.radius > bottom + BOTTOM_GAP_RADII * g.radius)
    idx = np.flatnonzero(sel)
    if len(idx):   # one contiguous stretch: from the first submerged sample to the bottom limit
        idx = idx[: 1 + int(np.argmax(np.diff(np.r_[idx, idx[-1] + 2]) > 1))]
    ts, zs, vs = t[idx], z[idx], v[idx]
    m: dict = {"terminal_velocity_target": target}
    win = steady_window(ts, vs) if len(ts) else None
    if win is None:
        tail = ts > (ts[-1] - MIN_DURATION) if len(ts) else np.zeros(0, bool)
        m.update(steady=False, terminal_velocity=float(np.mean(vs[tail])) if tail.any() else float("nan"),
                 terminal_velocity_uncertainty=float("nan"), steady_window=None,
                 max_settling_velocity=float(np.max(vs)) if len(vs) else float("nan"))
        a, b = (int(np.argmax(tail)), len(ts)) if tail.any() else (0, 0)
    else:
        a, b = win
        T = ts[b - 1] - ts[a]
        w = (zs[a] - zs[b - 1]) / T                                   # Delta h / Delta t (5.3.3)
        stats = _linfit_stats(ts, vs)
        _, slope = _window(stats, a, b)
        blocks = [np.mean(x) for x in np.array_split(vs[a:b], 5)]
        se = float(np.std(blocks, ddof=1) / math.sqrt(len(blocks)))
        m.update(steady=True, terminal_velocity=float(w),
                 terminal_velocity_uncertainty=float(math.hypot(se, abs(slope) * T / math.sqrt(12.0))),
                 steady_window=[float(ts[a]), float(ts[b - 1])], steady_window_fall=float(zs[a] - zs[b - 1]),
                 mean_velocity_in_window=float(np.mean(vs[a:b])),
                 max_settling_velocity=float(np.max(vs)))
    w = m["terminal_velocity"]
    m["relative_error"] = float((w - target) / target) if math.isfinite(w) else float("nan")
    rho_f = case.fluid.rest_density
    nu = case.fluid.dynamic_viscosity / rho_f
    m["reynolds_number"] = float(abs(w) * 2.0 * g.radius / nu) if math.isfinite(w) else float("nan")
    # the artificial viscosity's shear viscosity, alpha h c_s / (4 (dim + 2)): half Monaghan's all-pairs value,
    # (4.25) acting on approaching pairs only (measured in Poiseuille flow, tests/test_sph_viscosity.py)
    h = system.derived["smoothing_length"]
    if case.fluid.viscosity == "artificial" and case.fluid.alpha > 0:
        nu_art = physics.artificial_kinematic_viscosity(case.fluid.alpha, h, case.fluid.sound_speed, dim=d)
        m["artificial_kinematic_viscosity"] = nu_art
        m["reynolds_number_artificial"] = float(abs(w) * 2.0 * g.radius / nu_art) if math.isfinite(w) else None
    # what a resolved viscous flow at the run's own viscosity (artificial: its equivalent nu; morris: mu / rho)
    # should settle at: Re-dependent drag (White / Schiller-Naumann) and the same wall factor as the target
    nu_run = m.get("artificial_kinematic_viscosity", nu if case.fluid.viscosity == "morris" else None)
    if nu_run:
        m["run_kinematic_viscosity"] = float(nu_run)
        m["terminal_velocity_at_run_viscosity"] = physics.viscous_terminal_velocity(
            g.radius, g.density, rho_f, nu_run, dim=d, diameter_to_width=2.0 * g.radius / tank_width(case))
    mp = system.derived["particle_mass"]
    m["grain_to_fluid_particle_mass"] = g.mass / mp
    if g.mlj:
        m["mlj_stiffness"] = g.mlj["k"]
    m["coupling_method"] = case.coupling.method
    # fluid force on the sphere over the window (section 5.3.3: its spectrum)
    ff = fluid_force(case, system, series)
    key = f"grain1/force_fluid_{up}"
    if key in ff and b - a > 16:
        fz = ff[key][idx][a:b]
        weight = g.mass * float(np.linalg.norm(case.gravity_vector()))
        freq, rms = spectrum(ts[a:b], fz)
        m.update(fluid_force_mean=float(np.nanmean(fz)), fluid_force_over_weight=float(np.nanmean(fz) / weight),
                 fluid_force_rms_fluctuation=rms, fluid_force_fluctuation_over_weight=rms / weight,
                 fluid_force_dominant_frequency=freq,
                 particle_passing_frequency=float(abs(w) / case.fluid.spacing) if math.isfinite(w) else None)
    return m, reference


def derived_series(case, system, series) -> dict:
    """The derived time series a settling analysis adds (the fluid force on the sphere)."""
    return fluid_force(case, system, series)


def _run_case_and_system(run_dir):
    """(case, system, results.json) of a run folder: the case re-validated from results.json, the system read
    from the run's ``system.json``/``system.npz`` (built again only for runs older than those files)."""
    import json
    from pathlib import Path

    from ...builder import build_system, load_system
    from ...scenario import case_from_dict

    run_dir = Path(run_dir)
    res = json.loads((run_dir / "results.json").read_text())
    case = case_from_dict(res["parameters"])
    system = load_system(run_dir) if (run_dir / "system.json").exists() else build_system(case)
    return case, system, res


def add_derived_to_h5(run_dir) -> list[str]:
    """Write the fluid force on the sphere into ``run_dir/timeseries.h5`` as ``grain1/force_fluid_<axis>``
    (the case from results.json, the system the run saved); returns the names written."""
    import h5py

    case, system, _ = _run_case_and_system(run_dir)
    with h5py.File(Path(run_dir) / "timeseries.h5", "a") as f:
        series = {k: f[k][()] for k in ("time",) + tuple(
            f"grain1/{q}_{ax}" for q in ("position", "force_total") for ax in "xyz"[:case.dimension])}
        out = fluid_force(case, system, series)
        for k, arr in out.items():
            if k in f:
                del f[k]
            f.create_dataset(k, data=arr)
    return sorted(out)


def analyse_run(run_dir) -> tuple[dict, dict, dict]:
    """(metrics, reference, results.json) of a finished run folder, recomputed from its timeseries.h5 with this
    module's criterion (so a report never depends on the analysis version that wrote results.json)."""
    import h5py

    case, system, res = _run_case_and_system(run_dir)
    with h5py.File(Path(run_dir) / "timeseries.h5", "r") as f:
        series = {k: f[k][()] for k in ("time", "step") + tuple(
            f"grain1/{q}_{ax}" for q in ("position", "velocity", "force_total") for ax in "xyz"[:case.dimension])}
    m, ref = metrics(case, system, series)
    m["wall_time_s"] = res.get("wall_time_s")
    return m, ref, res


# -- report ------------------------------------------------------------------------------------------
THESIS_CSV = "thesis_settling.csv"


# -- ensembles: the same case released at N points across one particle spacing -------------------------
# two-sided 95 % Student-t quantiles for n - 1 degrees of freedom
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       11: 2.201, 12: 2.179, 15: 2.131, 20: 2.086}


WAKE_RINGS = [(1.0, 1.667), (1.667, 2.333), (2.333, 3.333)]   # in radii: [r_s, r_s + ds), ... at ds = 0.01 m


def wake_rings(cols, a, radius, grain_type=3, fluid_type=1, rings=WAKE_RINGS) -> dict:
    """Fluid particles in rings around a 2D body (radii in units of ``radius``), ahead of (below) and behind
    (above) its centre, from one dump frame; with the body's centre and vertical velocity."""
    c = {k: i for i, k in enumerate(cols)}
    g = a[a[:, c["type"]] == grain_type][0]
    fl = a[a[:, c["type"]] == fluid_type]
    dx, dy = fl[:, c["x"]] - g[c["x"]], fl[:, c["y"]] - g[c["y"]]
    r = np.hypot(dx, dy) / radius
    out = []
    for lo, hi in rings:
        m = (r >= lo) & (r < hi)
        out.append({"ring_radii": [lo, hi], "ahead": int((m & (dy < 0)).sum()), "behind": int((m & (dy > 0)).sum())})
    return {"centre_y": float(g[c["y"]]), "velocity_y": float(g[c["vy"]]), "rings": out}


def ensemble_offsets(spacing: float, members: int) -> list[float]:
    """Sideways release offsets k ds / N, k = 0 .. N-1 [m]: the phases of the particle lattice the body meets."""
    return [k * spacing / members for k in range(members)]


def ensemble_summary(values, target: float) -> dict:
    """Mean, sample standard deviation, standard error and 95 % Student-t interval of the members' terminal
    velocities, and the mean's relative error against ``target`` (with its 95 % interval)."""
    v = [float(x) for x in values]
    n = len(v)
    if n < 2:
        raise ValueError(f"an ensemble needs at least 2 steady members, got {n}")
    mean = float(np.mean(v))
    sd = float(np.std(v, ddof=1))
    se = sd / math.sqrt(n)
    t = T95.get(n - 1) or T95[max(k for k in T95 if k <= n - 1)]
    half = t * se
    return {"n": n, "mean": mean, "std": sd, "standard_error": se, "ci95": [mean - half, mean + half],
            "target": target, "relative_error_of_mean": mean / target - 1.0,
            "relative_error_ci95": [(mean - half) / target - 1.0, (mean + half) / target - 1.0]}


def thesis_table(path=None) -> list[dict]:
    """Tab. 5-8 rows (study, case, dim, ds, alpha, d_w0_over_h, w_s, comp_time_min, note): the package data
    ``lmpsed/data/thesis_settling.csv``, or the CSV file at ``path``."""
    import csv
    from pathlib import Path

    if path is None:
        return read_table(THESIS_CSV)
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    return list(csv.DictReader(lines))


def _label_variant(case_name: str) -> tuple[str, str]:
    name = case_name.removeprefix("settling_")
    label, _, variant = name.partition("_")
    return label, variant


def _thesis_match(rows, label, variant):
    """The Tab. 5-8 row of our case label and variant, or None."""
    study, alpha, dw0 = "resolution", "0.01", "1.0"
    if variant == "alpha0":
        study, alpha = "viscosity", "0.0"
    elif variant.startswith("dw0_"):
        study, dw0 = "force_law", f"{float(variant[4:-1]):.1f}"
    elif variant:
        return None
    for r in rows:
        if r["case"] == label and r["study"] == study and float(r["alpha"]) == float(alpha) \
                and float(r["d_w0_over_h"]) == float(dw0):
            return r
    return None


def _flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, x in enumerate(v):
                out.update(_flat(x, f"{key}.{i}."))
        else:
            out[key] = v
    return out


# overrides the report shows otherwise (calming) or that do not change the physics
_NOT_SHOWN = ("run.time", "grains.0.hold_until", "grains.0.center", "output.", "case.")


def overrides(res) -> list[str]:
    """The ``--set`` overrides of a run: its parameters against those of the case file it was made from
    (``results.json["source"]``), as ``key=value``, without the calming, run time, release point and output;
    [] when the case file is not found."""
    from pathlib import Path

    from ...scenario import load_case

    src = Path(res.get("source", ""))
    if not src.is_file():
        return []
    try:
        base = _flat(load_case(src).model_dump(mode="json"))
    except Exception:
        return []
    run = _flat(res.get("parameters", {}))
    return [f"{k}={run[k]}" for k in sorted(run) if k in base and run[k] != base[k]
            and not any(k == n or (n.endswith(".") and k.startswith(n)) for n in _NOT_SHOWN)]


def collect(run_dirs) -> list[dict]:
    """One row per settling run folder (results.json + timeseries.h5), recomputed with :func:`analyse_run`."""
    from pathlib import Path

    rows = []
    for d in run_dirs:
        d = Path(d)
        if not (d / "results.json").exists() or not (d / "timeseries.h5").exists():
            continue
        try:
            m, ref, res = analyse_run(d)
        except Exception as exc:   # a broken run is listed, not hidden
            rows.append({"dir": str(d), "case": d.name, "error": repr(exc)})
            continue
        if res.get("parameters", {}).get("analysis", {}).get("kind") != "settling":
            continue
        p = res["parameters"]
        label, variant = _label_variant(res["case"])
        rows.append({"dir": str(d), "case": res["case"], "label": label, "variant": variant,
                     "dim": p["case"]["dimension"], "ds": p["fluid"]["spacing"], "status": res["status"],
                     "particles": res.get("particles", {}).get("total"), "steps": res.get("steps"),
                     "simulated_time": res.get("simulated_time"), "nprocs": res.get("nprocs"),
                     "hold_until": p["grains"][0]["hold_until"],
                     "depth": (p.get("tank") or {}).get("depth"), "overrides": overrides(res), **m})
    return rows


def collect_ensembles(ensemble_files) -> list[dict]:
    """One row per ``ensemble.json`` (benchmarks/settling_ensemble.py): its members re-analysed with
    :func:`collect`, the steady ones summarised by :func:`ensemble_summary`."""
    import json
    from pathlib import Path

    out = []
    for f in ensemble_files:
        f = Path(f)
        meta = json.loads(f.read_text())
        members = collect(sorted(p for p in f.parent.iterdir() if (p / "results.json").exists()))
        ok = [r for r in members if "error" not in r and r["steady"]]
        row = {"dir": str(f.parent), "sets": meta.get("sets", []), "members": len(members), "steady_members": len(ok)}
        if members and "error" not in members[0]:
            r0 = members[0]
            row.update({k: r0[k] for k in ("case", "label", "variant", "dim", "ds", "terminal_velocity_target")})
            row["wall_time_s"] = [r["wall_time_s"] for r in members if "error" not in r]
        if len(ok) >= 2:
            row["summary"] = ensemble_summary([r["terminal_velocity"] for r in ok], row["terminal_velocity_target"])
        out.append(row)
    return out


def ensemble_table(ens) -> str:
    out = ["| case | variant | dim | ds [m] | steady members | mean w_s [m/s] | std | 95 % interval [m/s] | target | "
           "error of the mean (95 %) | overrides | wall time per member [min] |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for e in sorted(ens, key=lambda e: (e.get("dim", 9), -(e.get("ds") or 0), e.get("variant", ""))):
        sm = e.get("summary")
        if not sm:
            out.append(f"| {e.get('label', e['dir'])} | {e.get('variant') or 'standard'} | {e.get('dim', '–')} | "
                       f"{e.get('ds', '–')} | {e['steady_members']} of {e['members']} | – | – | – | – | – | "
                       f"{' '.join(e['sets'])} | – |")
            continue
        lo, hi = sm["relative_error_ci95"]
        wt = e.get("wall_time_s") or []
        out.append(f"| {e['label']} | {e['variant'] or 'standard'} | {e['dim']} | {e['ds']:g} | "
                   f"{e['steady_members']} of {e['members']} | {sm['mean']:.3f} | {sm['std']:.3f} | "
                   f"[{sm['ci95'][0]:.3f}, {sm['ci95'][1]:.3f}] | {sm['target']:.2f} | "
                   f"{100 * sm['relative_error_of_mean']:+.1f} % ({100 * lo:+.1f} to {100 * hi:+.1f} %) | "
                   f"{' '.join(e['sets']) or '–'} | "
                   f"{(sum(wt) / len(wt) / 60.0) if wt else float('nan'):.1f} |")
    return "\n".join(out) + "\n"


def markdown_table(rows, thesis=None) -> str:
    thesis = thesis if thesis is not None else thesis_table()
    out = ["| case | variant | dim | ds [m] | h_f [m] | particles | w_s [m/s] | ± | steady | target | error | "
           "resolved flow at the run's viscosity [m/s] | thesis w_s (Tab. 5-8) | wall time [min] (ranks) | "
           "thesis time [min] |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    order = {"A": 0, "AA": 1, "AAA": 2, "AAAA": 3, "A3D": 4, "AA3D": 5}
    for r in sorted(rows, key=lambda r: (order.get(r.get("label"), 9), r.get("variant", ""), r.get("dir"))):
        if "error" in r:
            out.append(f"| {r['case']} | analysis failed: {r['error']} |" + " |" * 13)
            continue
        th = _thesis_match(thesis, r["label"], r["variant"])
        w, u = r["terminal_velocity"], r["terminal_velocity_uncertainty"]
        f = lambda x, fmt: "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)
        status = "" if r["status"] == "ok" else f" ({r['status']})"
        if abs(r["hold_until"] - 2.0) > 1e-9:
            status += f" (calming {r['hold_until']:g} s)"
        if r.get("overrides"):
            status += " (" + ", ".join(r["overrides"]) + ")"
        out.append(
            f"| {r['label']} | {r['variant'] or 'standard'}{status} | {r['dim']} | {r['ds']:g} | {r['depth']} | {r['particles']} | "
            f"{f(w, '.3f')} | {f(u, '.3f')} | {'yes' if r['steady'] else 'no'} | {r['terminal_velocity_target']:.2f} | "
            f"{f(100 * r['relative_error'], '+.1f')}% | {f(r.get('terminal_velocity_at_run_viscosity'), '.3f')} | "
            f"{th['w_s_m_per_s'] + (th['note'] or '') if th else '–'} | "
            f"{f(r['wall_time_s'] / 60.0, '.1f')} ({r['nprocs']}) | "
            f"{(th['comp_time_min'] or '–') if th else '–'} |")
    return "\n".join(out) + "\n"


def plot(rows, path, thesis=None, ensembles=()) -> None:
    """Terminal velocity against ds for the standard cases (MLJ) and the variants _bp and _split, 2D and 3D,
    with the targets and Tab. 5-8; ensemble means with their 95 % intervals where given."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    thesis = thesis if thesis is not None else thesis_table()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    for ax, dim, target in ((axes[0], 2, 0.76), (axes[1], 3, 1.16)):
        for variant, name, fmt in (("", "lmpsed, MLJ (thesis' law)", "o-"), ("bp", "boundary particles", "^-"),
                                   ("split", "boundary particles + hydrostatic split", "D-"),
                                   ("split_noslip", "the same, no-slip surface", "v-")):
            std = sorted((r for r in rows if "error" not in r and r["dim"] == dim and r["variant"] == variant),
                         key=lambda r: r["ds"])
            if not std:
                continue
            ax.errorbar([r["ds"] for r in std], [r["terminal_velocity"] for r in std],
                        yerr=[r["terminal_velocity_uncertainty"] if math.isfinite(r["terminal_velocity_uncertainty"])
                              else 0.0 for r in std], fmt=fmt, label=name, capsize=3)
            for r in std:
                if not r["steady"]:
                    ax.annotate("not steady", (r["ds"], r["terminal_velocity"]), fontsize=7)
        for variant in sorted({e.get("variant", "") for e in ensembles if e.get("summary") and e["dim"] == dim}):
            ee = sorted((e for e in ensembles if e.get("summary") and e["dim"] == dim and e["variant"] == variant),
                        key=lambda e: e["ds"])
            sm = [e["summary"] for e in ee]
            ax.errorbar([e["ds"] * 1.04 for e in ee], [m["mean"] for m in sm],
                        yerr=[[m["mean"] - m["ci95"][0] for m in sm], [m["ci95"][1] - m["mean"] for m in sm]],
                        fmt="*:", ms=9, capsize=4,
                        label=f"ensemble mean, 95 % ({variant or 'standard'}, N = {'/'.join(str(m['n']) for m in sm)})")
        th = sorted((r for r in thesis if int(r["dim"]) == dim and r["study"] == "resolution"),
                    key=lambda r: float(r["ds"]))
        if th:
            ax.plot([float(r["ds"]) for r in th], [float(r["w_s_m_per_s"]) for r in th], "s--", color="grey",
                    label="Vetsch (2012) Tab. 5-8")
        ax.axhline(target, color="k", lw=1)
        ax.axhspan(target * (0.95 if dim == 2 else 0.9), target * (1.05 if dim == 2 else 1.1), color="g", alpha=0.15,
                   label=f"target {target} m/s ±{5 if dim == 2 else 10}%")
        ax.set_xscale("log")
        ticks = [0.01, 0.005, 0.0025, 0.00125] if dim == 2 else [0.01, 0.005]
        ax.set_xticks(ticks, [f"{x:g}" for x in ticks])
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("ds [m]")
        ax.set_ylabel("terminal velocity [m/s]")
        ax.set_title(f"{dim}D {'cylinder' if dim == 2 else 'sphere'}")
        ax.set_ylim(0, target * 1.25)
        ax.invert_xaxis()
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_report(run_dirs, out_dir, ensemble_files=()) -> tuple:
    """Write ``settling.md`` (our table beside Tab. 5-8, and the ensembles' table) and ``settling_velocity.png``
    into ``out_dir``; also add the fluid-force series to each run's timeseries.h5. Returns (markdown path, png
    path, rows)."""
    from pathlib import Path

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for d in run_dirs:
        try:
            add_derived_to_h5(d)
        except Exception:
            pass
    rows = collect(run_dirs)
    ens = collect_ensembles(ensemble_files)
    md = out_dir / "settling.md"
    png = out_dir / "settling_velocity.png"
    ens_md = ("\n## Ensembles (the case released at N points across one spacing, "
              "benchmarks/settling_ensemble.py)\n\n" + ensemble_table(ens)) if ens else ""
    md.write_text("# Settling velocity (Vetsch 2012, section 5.3): lmpsed beside Tab. 5-8\n\n"
                  "Terminal velocity w_s = Delta h / Delta t over the longest steady window (lmpsed/settling.py); "
                  "targets with wall correction: 2D 0.76 m/s, 3D 1.16 m/s.\n\n" + markdown_table(rows) + ens_md +
                  f"\n![terminal velocity vs ds]({png.name})\n")
    plot(rows, png, ensembles=ens)
    return md, png, rows


def report(runs, out) -> list:
    """``lmpsed report settling`` (:func:`build_report`)."""
    return build_report(runs, out)


def build_report(runs, out) -> list:
    """``lmpsed report settling``: every run folder under ``runs`` (any depth) whose results.json is a
    settling run -> ``out/settling.md`` and ``out/settling_velocity.png``; a folder with an ``ensemble.json``
    is one ensemble row (its members are not listed one by one)."""
    from ...analysis import find_run_files

    ens_files = find_run_files(runs, "ensemble.json")
    ens_dirs = {f.parent for f in ens_files}
    dirs = sorted(d for d in {p.parent for p in find_run_files(runs)} if d.parent not in ens_dirs)
    md, png, _ = write_report(dirs, out, ensemble_files=ens_files)
    return [md, png]
