"""Pre-flight check of a case (``lmpsed check``): what a run will cost and what limits it, before anything runs.

* :func:`summary` (case, System) -> dict, without LAMMPS: the time step and every limit of it with its value and
  equation (4.46 CFL h/c_s, viscous h^2/nu, force sqrt(h/g); the MLJ oscillation of a fluid particle at a grain;
  the experiment's instruments, e.g. the load cell; the Hertz contact time t_c/20 of 4.99) and which one sets it;
  the particle counts by kind; the number of steps; a memory estimate; and warnings for settings measured to be
  unstable, each naming where it was measured.
* :func:`probe` (case, steps) -> dict: ``steps`` time steps of the case in this process (the deck of
  :func:`lmpsed.runner.prepare` in a temporary folder, :class:`lmpsed.engine.Engine`), timed: steps/s and the
  estimated wall time of the whole run on one rank.
* :func:`format_summary` (dict) -> str: the text ``lmpsed check`` prints (and a runner can print at a run's start).

Memory estimate (:func:`memory_estimate`), one rank: LAMMPS' per-atom arrays of ``atom_style hybrid sphere sph``
(tag, type, mask, image as 4-byte integers, x, v, f; radius, rmass, omega, torque; rho, drho, esph, desph, cv, vest:
216 bytes), the atom map (``atom_modify map array``, 4), the neighbour-list heads (16), the deck's per-atom outputs
(compute sph/rho/atom, the Tait energy variable: 16) and the plugin's per-atom arrays where the deck uses them (pair
sph/delta as its own pass 120, fix sph/shift 56, fix sph/xsph 24, fix sph/shepard 8), for the atom count rounded up
to LAMMPS' allocation step of 16384; plus 4 bytes per neighbour pair of the half list (newton on): for each SPH
particle half the lattice points of spacing ds within the neighbour cut-off (kernel support 2h + skin 0.3 ds, the
deck's), pi r^2 / ds^2 - 1 in 2D and 4/3 pi r^3 / ds^3 - 1 in 3D (boundary-boundary pairs, which LAMMPS excludes,
are counted), and the fluid within each grain's MLJ reach; twice where the deck combines pair styles with
``hybrid/overlay`` (the master list and the sub-styles' skip lists). Not counted: ghost atoms (other ranks,
periodic images), neighbour bins and page slack, communication buffers, the forces kept for a resume, the Python
process; the probe reports LAMMPS' own count and the process's peak beside it (measured, estimate vs LAMMPS: the
a/40 dam break 4.5 vs 7.6 MB, the demo 6.2 vs 26.5 MB, where bins, pages and per-type tables dominate; buoyancy
B3d ds 0.005 12.5 vs 28.6 MB; AA3D_fourtakas, 197,569 atoms, 172 vs 230 MB).
"""
from __future__ import annotations

import copy
import math
import re
import resource
import tempfile
import time
from pathlib import Path

from . import physics

# LAMMPS per-atom storage of atom_style hybrid sphere sph (LAMMPS_SMALLBIG: tagint and imageint are 4 bytes)
ATOM_BYTES = {"tag, type, mask, image": 16, "x, v, f": 72, "radius, rmass": 16, "omega, torque": 48,
              "rho, drho, esph, desph, cv": 40, "vest": 24}
MAP_BYTES = 4            # atom_modify map array
LIST_HEAD_BYTES = 16     # ilist, numneigh (4 each) and the firstneigh pointer (8)
OUTPUT_BYTES = 16        # compute sph/rho/atom, variable e_tait (lmpsed/deck/outputs.py)
PAIR_BYTES = 4           # one neighbour index
SKIN_OVER_DS = 0.3       # lmpsed/deck neighbor_lines: skin = 0.3 ds
ATOM_DELTA = 16384       # LAMMPS AtomVec grows nmax in steps of DELTA = 16384

LIMITS = (   # the time-step limits every summary lists (key = the start of lmpsed.builder's name, label), in order
    ("sph_cfl", "sph_cfl h/c_s (4.46)"),
    ("sph_viscous", "sph_viscous h^2/nu (4.46)"),
    ("sph_acceleration", "sph_acceleration sqrt(h/g) (4.46)"),
    ("mlj_oscillation", "mlj_oscillation (T/20)"),
    ("load_cell", "load_cell (T/50)"),
    ("dem_contact_time", "dem_contact_time t_c/20 (4.99)"),
)


# -- time step --------------------------------------------------------------------------------------
def _auto_candidates(case, system) -> dict:
    """The time-step candidates of :func:`lmpsed.builder.time_step` (run.dt = "auto"), also for a case that gives
    run.dt; the system is not changed."""
    from .builder import time_step

    if case.run.dt == "auto":
        return dict(system.derived["timestep"].get("candidates", {}))
    auto = case.model_copy(deep=True)
    auto.run.dt = "auto"
    sys_copy = copy.copy(system)
    sys_copy.derived = dict(system.derived)
    try:
        return dict(time_step(auto, sys_copy)["candidates"])
    except ValueError:
        return {}


def _contact_time(case, system) -> float | None:
    """Hertz contact time t_c (4.99) of the smallest grain at material.impact_velocity, or None without grains."""
    if not system.grains:
        return None
    gs = min(system.grains, key=lambda s: s.radius)
    E = system.derived.get("youngs_modulus") or case.material.effective_youngs_modulus(gs.radius, gs.density)
    return float(physics.hertz_contact_time(gs.radius, gs.density, case.material.impact_velocity, E,
                                            case.material.poisson, mass=gs.mass))    # 2D: the disc's mass


def _not_candidate(key: str, case, system) -> str:
    """Why a limit of :data:`LIMITS` is not a candidate of this case."""
    if case.fluid is None and key.startswith("sph"):
        return "no fluid"
    if key == "sph_viscous":
        return f"fluid.viscosity = '{case.fluid.viscosity}': the artificial viscosity has no nu in (4.46)"
    if key == "sph_acceleration":
        return "no gravity"
    if key == "mlj_oscillation":
        return "no grain coupled by the MLJ law" if system.grains else "no grains"
    if key == "load_cell":
        return "no load cell (an experiment's instrument, e.g. [analysis] load_cell)"
    if key == "dem_contact_time":
        if not system.grains:
            return "no grains"
        if all(g.fixed for g in system.grains):
            return "no grain contact possible (every grain is fixed)"
        return "no grain contact possible (one grain, no wall that acts on grains)"
    return "not applicable"


def timestep_summary(case, system) -> dict:
    """The time step, every limit of :data:`LIMITS` (value or the reason it does not apply) and the limiting one."""
    ts = system.derived["timestep"]
    cands = _auto_candidates(case, system)
    rows = []
    for key, label in LIMITS:
        names = [n for n in cands if n.startswith(key)]
        for n in names:
            rows.append({"key": key, "name": n, "label": label, "value": cands[n], "applies": True})
        if not names:
            row = {"key": key, "name": None, "label": label, "value": None, "applies": False,
                   "note": _not_candidate(key, case, system)}
            if key == "dem_contact_time" and system.grains:
                tc = _contact_time(case, system)
                row["value_if_contact"] = tc / 20.0
                row["note"] += f"; t_c = {tc:.4g} s would give {tc / 20.0:.4g} s"
            rows.append(row)
    known = {r["name"] for r in rows}
    for n, v in cands.items():     # an instrument's own limit (an experiment's build hook)
        if n not in known:
            rows.append({"key": "instrument", "name": n, "label": n, "value": v, "applies": True})
    given = case.run.dt != "auto"
    limit = ts["limit"] if not given else (min(cands, key=cands.get) if cands else None)
    for r in rows:
        r["limiting"] = not given and r["name"] is not None and r["name"] == limit
    out = {"dt": float(ts["dt"]), "given": given, "limit": ts["limit"], "smallest_limit": limit,
           "cfl": case.run.cfl, "limits": rows}
    if case.fluid is not None:
        out["h"] = system.derived["smoothing_length"]
        out["sound_speed"] = case.fluid.sound_speed
        # the step as a fraction of h/c_s: run.cfl where the CFL limit sets it, less where another limit does
        out["alpha_s_effective"] = out["dt"] * case.fluid.sound_speed / out["h"]
    if system.grains:
        out["contact_time"] = _contact_time(case, system)
    return out


# -- memory -----------------------------------------------------------------------------------------
def _plugin_bytes(system) -> dict:
    """Per-atom arrays of the plugin styles the deck uses (src_plugins: pair sph/delta, fix sph/shift, ...)."""
    from .deck.fluid import fused_fluid_loop

    f = system.fluid
    out = {}
    if f is None:
        return out
    if f.density_diffusion > 0 and not fused_fluid_loop(system):
        out["pair sph/delta (vol, renorm 3x3, grad, dpos, dneg)"] = 120
    if f.shifting > 0:
        out["fix sph/shift (dr, lambda, gradc)"] = 56
    if f.xsph_epsilon > 0:
        out["fix sph/xsph (dv)"] = 24
    if f.shepard_every > 0:
        out["fix sph/shepard (rhonew)"] = 8
    return out


def neighbours_per_particle(system) -> float:
    """Lattice points of spacing ds within the neighbour cut-off (support 2h + skin) of an SPH particle, itself
    excluded: the full-list neighbour count; the half list (newton on) stores half of it."""
    der = system.derived
    if system.fluid is None:
        return 0.0
    ds = der["spacing"]
    rc = (der["kernel_support"] + SKIN_OVER_DS * ds) / ds
    n = math.pi * rc ** 2 if system.dimension == 2 else 4.0 / 3.0 * math.pi * rc ** 3
    return n - 1.0


def pair_substyles(system) -> list[str]:
    """The pair styles the deck combines (lmpsed.deck's fluid, coupling and grain parts): more than one is
    ``hybrid/overlay``, whose sub-styles keep their pairs in skip lists of their own besides the master list."""
    from .deck.coupling import coupling_part
    from .deck.fluid import fluid_part
    from .deck.grains import grains_part

    dt = system.derived["timestep"]["dt"]
    parts = (fluid_part(system), coupling_part(system), grains_part(system, dt))
    return [style.split()[0] for part in parts for _, style in part.pair_styles]


def memory_estimate(system) -> dict:
    """Bytes of one rank's LAMMPS state for the case (module docstring: how)."""
    counts = system.counts
    n = counts["total"]
    n_alloc = max(1, math.ceil(n / ATOM_DELTA)) * ATOM_DELTA      # LAMMPS grows its per-atom arrays by 16384
    per_atom = sum(ATOM_BYTES.values()) + MAP_BYTES + LIST_HEAD_BYTES + OUTPUT_BYTES
    plugin = _plugin_bytes(system)
    per_atom_total = per_atom + sum(plugin.values())
    n_sph = counts["fluid"] + counts["boundary"] + counts.get("grain_surface", 0)
    full = neighbours_per_particle(system)
    sph_pairs = 0.5 * full * n_sph
    ds = system.derived.get("spacing")
    grain_pairs = 0.0
    for gs in system.grains:      # fluid particles within a grain's MLJ cut-off (or its contact range)
        reach = gs.radius + (gs.mlj.get("D_w", 0.0) if gs.mlj else 0.0) + (SKIN_OVER_DS * ds if ds else 0.0)
        if ds:
            area = math.pi * reach ** 2 if system.dimension == 2 else 4.0 / 3.0 * math.pi * reach ** 3
            grain_pairs += len(gs.centers) * area / ds ** system.dimension
    styles = pair_substyles(system)
    copies = 2 if len(styles) > 1 else 1      # hybrid/overlay: the master list and the sub-styles' skip lists
    pairs = copies * (sph_pairs + grain_pairs)
    atoms_b = n_alloc * per_atom_total
    pairs_b = pairs * PAIR_BYTES
    return {"atoms": n, "atoms_allocated": n_alloc, "bytes_per_atom": per_atom_total, "atom_fields": dict(ATOM_BYTES),
            "map_list_output_bytes": MAP_BYTES + LIST_HEAD_BYTES + OUTPUT_BYTES, "plugin_per_atom": plugin,
            "pair_styles": styles, "list_copies": copies,
            "neighbours_full_per_particle": full, "neighbour_pairs": int(round(sph_pairs + grain_pairs)),
            "bytes_atoms": int(atoms_b), "bytes_pairs": int(pairs_b), "bytes_total": int(atoms_b + pairs_b),
            "method": "LAMMPS per-atom arrays of atom_style hybrid sphere sph (216 B) + map, list heads, outputs "
                      "(36 B) + the plugin's per-atom arrays, for the atoms rounded up to LAMMPS' allocation step "
                      "16384; 4 B per half-list neighbour pair, pairs = 1/2 x lattice points within support + skin "
                      "per SPH particle (boundary-boundary pairs are excluded by LAMMPS but counted) plus the fluid "
                      "within each grain's MLJ reach, twice with hybrid/overlay (master and skip lists); one rank, "
                      "no ghosts, without neighbour bins and pages, communication buffers and the Python process"}


# -- warnings ---------------------------------------------------------------------------------------
DAMBREAK_MEASURED = "cases/dambreak/dambreak_2d_defaults_a20.toml (header: the measured dam breaks)"


def _force_law_bottom(case) -> bool:
    return (case.tank is not None and case.tank.bottom in ("mlj", "kgrad")) or any(
        w.kind in ("mlj", "kgrad") for w in case.walls)


def _collapsing_water(case) -> bool:
    """Water given as fluid.blocks without a [tank]: a column that collapses (the dam breaks), not water at rest."""
    return case.tank is None and bool(case.fluid.blocks)


def measured_warnings(case, system) -> list[dict]:
    """Settings measured to be unstable (or given steps beyond a limit), each with where it was measured."""
    out = []
    f = case.fluid
    ts = timestep_summary(case, system)
    if case.run.dt != "auto" and ts["smallest_limit"] is not None:
        lim = next(r for r in ts["limits"] if r["name"] == ts["smallest_limit"])
        if ts["dt"] > lim["value"] * (1 + 1e-9):
            out.append({"id": "dt_above_limit", "source": "eq. 4.46 / 4.99 (lmpsed.builder.time_step)",
                        "message": f"run.dt = {ts['dt']:.4g} s is longer than the {lim['name']} limit "
                                   f"{lim['value']:.4g} s ('auto' would take it)"})
    if f is None or f.viscosity != "artificial":
        return out
    # the measured limits are in alpha_s = dt c_s / h, the step actually taken (run.cfl unless another limit is
    # shorter or run.dt is given)
    cfl = round(ts["alpha_s_effective"], 6)
    ds, a, dd, var = f.spacing, f.alpha, f.density_diffusion, f.density_diffusion_variant

    def add(wid, message, source):
        out.append({"id": wid, "message": message, "source": source})

    if dd == 0 and a < 0.2:
        add("no_density_diffusion",
            f"fluid.alpha = {a:g} without density diffusion (fluid.density_diffusion = 0): plain sph/taitwater at "
            "alpha = 0.01 blows up a still 2D tank within 0.3 s, settling A at 0.17 s, the 2D dam break at "
            "0.06-0.07 s; the lowest alpha measured to hold without it is 0.2",
            "README.md 'Known limits' (first item); docs/sph.md 'Pressure noise, mass and energy'; "
            f"docs/settling.md (A no density diffusion); {DAMBREAK_MEASURED}")
        return out
    if dd == 0 or a > 0.01:
        return out
    if var == "antuono" and cfl > 0.125:
        add("antuono_cfl",
            f"alpha_s = {cfl:.3g} with the Antuono density diffusion at alpha = {a:g}: measured unstable above 0.125 "
            "(2D still tank, ds = 0.005 m, particle bottom: KE 7 J at 1 s at cfl 0.25; settling A tank: blows up "
            "within 0.3 s at cfl 0.2; the 2D dam break at ds = 0.005 m: lost atoms at 0.14 s at cfl 0.25)",
            f"docs/sph.md 'Time step: alpha_s = 0.25 vs 0.125'; docs/settling.md 'Time step'; {DAMBREAK_MEASURED}")
    if var == "antuono" and ds <= 0.0025 * (1 + 1e-9) and cfl > 0.0625:
        add("antuono_fine_cfl",
            f"alpha_s = {cfl:.3g} at ds = {ds:g} m with the Antuono density diffusion: settling AAA (ds = 0.0025 m) "
            "blows up within 0.15 s at cfl 0.125 (fluid KE 10 J); 0.0625 ran",
            "docs/settling.md 'Time step'")
    if var == "fourtakas" and ds <= 0.0025 * (1 + 1e-9) and cfl > 0.125:
        add("fourtakas_fine_cfl",
            f"alpha_s = {cfl:.3g} at ds = {ds:g} m with the Fourtakas density diffusion: settling AAA_fourtakas "
            "(ds = 0.0025 m) loses atoms at 0.31 s at cfl 0.25",
            "docs/sph.md 'Time step: alpha_s = 0.25 vs 0.125'; docs/settling.md (speed table); README.md 'Speed'")
    if var == "antuono" and _force_law_bottom(case) and ds <= 0.005 * (1 + 1e-9):
        add("antuono_force_law_bottom",
            f"the Antuono density diffusion next to a force-law bottom (mlj/kgrad) at ds = {ds:g} m: the 2D still "
            "tank (ds = 0.005 m, kgrad) blows up at cfl 0.25 (KE 30 J after 0.3 s) and at cfl 0.125 keeps a wrong "
            "density along the bottom (pressure error 243 % at 2 s); 'fourtakas' holds with every bottom",
            "docs/sph.md 'Density diffusion variant next to force-law walls'; README.md 'Known limits'")
    if _collapsing_water(case):
        _dambreak_warnings(cfl, ds, var, add)
    return out


def _dambreak_warnings(cfl, ds, var, add) -> None:
    """The 2D dam breaks measured for the defaults (column a x 2a, c_s = 20 m/s, alpha = 0.01, particle walls)."""
    if cfl > 0.125:
        add("dambreak_cfl",
            f"alpha_s = {cfl:.3g} for collapsing water (fluid.blocks, no [tank]) at alpha = 0.01: the 2D dam break "
            "(ds = a/20 = 0.005 m) lost atoms at cfl 0.25 with every density diffusion (Antuono 0.14 s, Fourtakas "
            "0.19 s, Fourtakas with the pair limiter 0.21-0.24 s)", DAMBREAK_MEASURED)
    elif ds <= 0.0025 * (1 + 1e-9) and cfl > 0.0625:
        add("dambreak_fine_cfl",
            f"alpha_s = {cfl:.3g} for collapsing water at ds = {ds:g} m, alpha = 0.01: the 2D dam break at "
            "ds = a/40 = 0.0025 m lost atoms at cfl 0.125 (Fourtakas 0.31 s, with the pair limiter 0.36 s) and "
            "at cfl 0.1 (0.37 s); cfl 0.0625 ran through", DAMBREAK_MEASURED)
    if var == "antuono" and (cfl > 0.0625 or ds <= 0.0025 * (1 + 1e-9)):
        add("dambreak_antuono",
            f"the Antuono density diffusion for collapsing water (alpha_s = {cfl:.3g}, ds = {ds:g} m): the 2D dam "
            "break lost atoms at ds = 0.005 m, cfl 0.125 (0.58 s) and at ds = 0.0025 m, cfl 0.0625 (0.54 s); "
            "the Fourtakas variant ran through at cfl 0.0625", DAMBREAK_MEASURED)


# -- summary, probe, text ---------------------------------------------------------------------------
def total_steps(system) -> int:
    """Steps of the whole run, as the deck cuts them (lmpsed.deck.stages: ceil(run.time / dt))."""
    return int(math.ceil(system.run.time / system.derived["timestep"]["dt"] - 1e-9))


def summary(case, system) -> dict:
    """Everything :func:`format_summary` prints, without running LAMMPS (module docstring)."""
    counts = dict(system.counts)
    counts.setdefault("grain_surface", 0)
    return {"case": case.case.name, "dimension": case.dimension, "experiment": case.analysis.kind,
            "timestep": timestep_summary(case, system), "counts": counts, "run_time": case.run.time,
            "steps": total_steps(system), "memory": memory_estimate(system),
            "neighbour_settings": neighbour_settings(system), "warnings": measured_warnings(case, system)}


def neighbour_settings(system) -> list[str]:
    """The deck's neighbour-list and load-balance lines (lmpsed.deck.neighbor_lines: skin, bin or multi,
    rebuild checks, exclusions, the static and the dynamic balance), as the deck writes them."""
    from .deck import make_deck

    setup = make_deck(system, None, data=False).setup.splitlines()
    keys = ("neighbor ", "neigh_modify ", "balance ", "fix             balance ")
    return [" ".join(ln.split()) for ln in setup if ln.startswith(keys)]


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0    # Linux: kB


def probe(case, steps: int = 20) -> dict:
    """Run ``steps`` time steps of ``case`` in this process and time them (one rank): the set-up (read_data,
    ``run 0``), the steps, steps/s and the estimated wall time of the whole run (steps / rate + set-up). A LAMMPS
    error is reported in ``"error"``, not raised."""
    from .engine import Engine, LammpsError
    from .runner import prepare

    out = {"steps": int(steps)}
    with tempfile.TemporaryDirectory(prefix="lmpsed-check-") as tmp:
        folder = Path(tmp)
        t0 = time.perf_counter()
        system, deck = prepare(case, folder, source="lmpsed check")
        out["build_s"] = time.perf_counter() - t0
        total = sum(s.steps for s in deck.stages)
        out["total_steps"] = total
        eng = None
        try:
            t1 = time.perf_counter()
            eng = Engine(log=folder / "log.lammps", plugin=False)
            eng.commands(deck.setup_in(folder))
            eng.command("run 0")
            first = deck.stages[0] if deck.stages else None
            if first is not None and first.commands:
                eng.commands(deck.stage_commands_in(first, folder))
                eng.command("run 0 post no")
            out["setup_s"] = time.perf_counter() - t1
            t2 = time.perf_counter()
            if steps > 0:
                eng.command(f"run {int(steps)} pre no post no")
            out["run_s"] = time.perf_counter() - t2
            out["atoms_after"] = eng.natoms()
        except LammpsError as exc:
            out["error"] = str(exc)
        finally:
            if eng is not None:
                eng.close()
        log = (folder / "log.lammps").read_text() if (folder / "log.lammps").exists() else ""
        mem = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+) \| \S+ Mbytes", log)
        if mem:
            out["lammps_memory_mb"] = float(mem[-1])     # LAMMPS' own count (atoms, lists with their pages, styles)
    if "error" not in out and steps > 0 and out["run_s"] > 0:
        rate = steps / out["run_s"]
        out["steps_per_s"] = rate
        out["estimated_wall_s"] = total / rate + out["setup_s"]
    out["peak_rss_mb"] = _rss_mb()
    return out


def _fmt_bytes(b: float) -> str:
    for unit, f in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if b >= f:
            return f"{b / f:.3g} {unit}"
    return f"{b:.0f} B"


def _fmt_time(s: float) -> str:
    if s < 120:
        return f"{s:.3g} s"
    if s < 7200:
        return f"{s / 60:.3g} min"
    return f"{s / 3600:.3g} h"


def format_summary(d: dict) -> str:
    """The text of a :func:`summary` dict (with its ``"probe"`` where :func:`probe` ran)."""
    ts, c, m = d["timestep"], d["counts"], d["memory"]
    lines = [f"case       {d['case']} ({d['dimension']}D, experiment '{d['experiment']}')"]
    how = "given (run.dt)" if ts["given"] else f"set by {ts['limit']}"
    lines.append(f"time step  dt = {ts['dt']:.4g} s, {how}; run.cfl = {ts['cfl']:g}"
                 + (f", h = {ts['h']:.4g} m, c_s = {ts['sound_speed']:g} m/s: alpha_s = dt c_s / h = "
                    f"{ts['alpha_s_effective']:.4g}" if "h" in ts else ""))
    for r in ts["limits"]:
        mark = "*" if r["limiting"] else " "
        name = r["name"] or r["label"]
        if r["applies"]:
            lines.append(f"  {mark} {name:44s} {r['value']:.4g} s")
        else:
            lines.append(f"    {name:44s} -          ({r['note']})")
    if ts["given"] and ts["smallest_limit"]:
        lines.append(f"    (the smallest limit, which 'auto' would take: {ts['smallest_limit']})")
    lines.append(f"particles  fluid {c['fluid']:,}, boundary {c['boundary']:,}, grains {c['grains']:,}, "
                 f"grain surface {c['grain_surface']:,}; total {c['total']:,}"
                 + (f"; inlet buffers {c['inflow_buffer']:,} (water enters through them: the counts grow, the "
                    "memory and wall-time estimates are for the start)" if c.get("inflow_buffer") else ""))
    lines.append(f"run        {d['run_time']:g} s = {d['steps']:,} steps")
    lines.append(f"memory     ~{_fmt_bytes(m['bytes_total'])}: {m['atoms_allocated']:,} atom slots x "
                 f"{m['bytes_per_atom']} B + {m['neighbour_pairs']:,} neighbour pairs x {PAIR_BYTES} B"
                 + (f" x {m['list_copies']} lists (hybrid/overlay)" if m["list_copies"] > 1 else "")
                 + f" ({m['neighbours_full_per_particle']:.0f} neighbours per SPH particle); one rank, without "
                 "the Python process")
    for k, ln in enumerate(d.get("neighbour_settings", [])):
        lines.append(f"{'neighbours' if k == 0 else '':10s} {ln}")
    p = d.get("probe")
    if p:
        if "error" in p:
            lines.append(f"probe      FAILED after set-up: {p['error']}")
        elif p.get("steps_per_s"):
            lines.append(f"probe      {p['steps']} steps in {p['run_s']:.3g} s: {p['steps_per_s']:,.0f} steps/s "
                         f"(1 rank, set-up {p['setup_s']:.2g} s) -> about {_fmt_time(p['estimated_wall_s'])} "
                         f"for {p['total_steps']:,} steps; memory: LAMMPS' own count "
                         f"{p.get('lammps_memory_mb', float('nan')):.3g} MB, peak of this process "
                         f"{p['peak_rss_mb']:.0f} MB")
    if d["warnings"]:
        lines.append("warnings")
        for w in d["warnings"]:
            lines.append(f"  ! {w['message']}\n    (measured: {w['source']})")
    else:
        lines.append("warnings   none")
    return "\n".join(lines)
