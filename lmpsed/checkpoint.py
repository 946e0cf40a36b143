"""Checkpoints of a run and its resume.

A checkpoint is a folder ``RUN/checkpoint/`` with

- ``restart.lmp``: LAMMPS' binary restart file (``write_restart``: atoms with every per-atom quantity of the atom
  style, the box, the step and the simulated time, the granular contact history, and the state of every fix
  that writes restart information, the plugin's included, src_plugins/*.md "Restart"),
- ``state.json``: the step, the number of time-series samples written to ``timeseries.h5`` up to it, the stage
  it falls in, the wall time so far, and the state of each rigid grain body (LAMMPS' ``fix rigid`` writes none:
  centre of mass, its velocity and the angular momentum, measured from the body's atoms).

It is written atomically: into ``checkpoint.new/``, then ``checkpoint/`` becomes ``checkpoint.old/``,
``checkpoint.new/`` becomes ``checkpoint/``, and ``checkpoint.old/`` is removed; a run killed in between still
has one complete checkpoint (:func:`latest` looks for ``checkpoint/``, then ``checkpoint.old/``).

Resume (:func:`resume_setup`, :func:`resumed_commands`) executes the deck of the run as it was written, with
``read_restart`` in place of the lines that create the box (units, dimension, boundary, atom_style, atom_modify,
read_data), the log and the particle dump appended to, the commands of the stages already begun re-issued
without their ``velocity`` lines (the atoms have their velocities), each rigid body's ``infile`` holding its
state at the checkpoint, and the ``balance`` after all of them (its init drops the restart data of fixes defined
later). The restart file is written with ``noinit``, and the deck's ``fix restart/forces`` carries the last
step's forces and density rates through it (src_plugins/fix_restart_forces.md; fix sph/xsph and sph/shift carry
their own step-to-step state): the resumed run continues the uninterrupted one to round-off. A checkpoint at a
stage's end is followed in the uninterrupted run by the next stage's set-up, which evaluates the forces afresh:
there the carried state is dropped (:func:`fresh_setup`) and the resume sets up the same way. LAMMPS reads a
restart file on any number of ranks.
"""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np

from .deck.parts import CARRIED_STATE_FIXES
from .engine import is_root, world

NAME, NEW, OLD = "checkpoint", "checkpoint.new", "checkpoint.old"
RESTART, STATE = "restart.lmp", "state.json"
BOX_LINES = ("units", "dimension", "boundary", "atom_style", "atom_modify", "read_data")


def latest(out) -> Path | None:
    """The newest complete checkpoint folder of run folder ``out``, or None."""
    for name in (NAME, OLD):
        p = Path(out) / name
        if (p / STATE).exists() and (p / RESTART).exists():
            return p
    return None


def read_state(ckpt) -> dict:
    return json.loads((Path(ckpt) / STATE).read_text())


def write(eng, system, out, state: dict) -> Path:
    """Write a checkpoint of the engine's current state into ``out`` (collective: call on every rank)."""
    out = Path(out).resolve()
    comm = world()
    new = out / NEW
    if is_root():
        shutil.rmtree(new, ignore_errors=True)
        new.mkdir(parents=True)
    comm.Barrier()
    # noinit: no init and no migration of atoms before writing, so that the last step's forces that fix
    # restart/forces writes belong to their atoms, and the run goes on exactly as without the checkpoint
    eng.command(f"write_restart {new / RESTART} noinit")
    state = dict(state, rigid_bodies=rigid_bodies(eng, system))
    if is_root():
        (new / STATE).write_text(json.dumps(state, indent=1) + "\n")
        cur, old = out / NAME, out / OLD
        shutil.rmtree(old, ignore_errors=True)
        if cur.exists():
            cur.rename(old)
        new.rename(cur)
        shutil.rmtree(old, ignore_errors=True)
    comm.Barrier()
    return out / NAME


def rigid_bodies(eng, system) -> dict:
    """Centre of mass, its velocity and the angular momentum of every rigid grain body (boundary-particle
    coupling) whose integrator exists; the angular velocity is the least-squares rigid rotation of the body's
    atoms about the centre, omega = (sum |r|^2 1 - r r^T)^-1 sum r x (v - v_cm), the momentum I omega with the
    grain's own moment of inertia (deck: (2/5) m r^2 for a sphere, (1/2) m r^2 for a disc). Collective."""
    if not system.surface_type:
        return {}
    lmp = eng.lmp
    n = eng.natoms()
    ids = np.ctypeslib.as_array(lmp.gather_atoms_concat("id", 0, 1)).copy()
    x = np.ctypeslib.as_array(lmp.gather_atoms_concat("x", 1, 3)).reshape(n, 3).copy()
    v = np.ctypeslib.as_array(lmp.gather_atoms_concat("v", 1, 3)).reshape(n, 3).copy()
    out = {}
    for g in system.grains:
        fix = f"integrate_grain{g.index}"
        if not lmp.has_id("fix", fix):
            continue
        xcm = np.array([lmp.numpy.extract_fix(fix, 0, 2, 0, k) for k in range(3)], float)
        vcm = np.array([lmp.numpy.extract_fix(fix, 0, 2, 0, 3 + k) for k in range(3)], float)
        image = [int(round(lmp.numpy.extract_fix(fix, 0, 2, 0, 12 + k))) for k in range(3)]
        sel = (ids >= g.surface[0]) & (ids <= g.surface[1])
        r = x[sel] - xcm
        u = v[sel] - vcm
        if system.dimension == 2:
            omega = np.array([0.0, 0.0, float(np.sum(r[:, 0] * u[:, 1] - r[:, 1] * u[:, 0]) /
                                             np.sum(r[:, 0] ** 2 + r[:, 1] ** 2))])
        else:
            A = np.sum(np.einsum("ij,ij->i", r, r)) * np.eye(3) - r.T @ r
            omega = np.linalg.solve(A, np.cross(r, u).sum(axis=0))
        inertia = (0.5 if system.dimension == 2 else 0.4) * g.mass * g.radius ** 2
        out[str(g.index)] = {"xcm": xcm.tolist(), "vcm": vcm.tolist(), "angmom": (inertia * omega).tolist(),
                             "image": image, "inertia": inertia, "mass": g.mass}
    return out


def resume_setup(setup: str, ckpt, out) -> tuple[str, list[str]]:
    """The deck's set-up lines (already with absolute paths) for a resume from ``ckpt``: ``read_restart`` instead
    of the box lines, the log appended to ``out/log.lammps``, the dump appended to; and, apart, the ``balance``
    lines, to be issued after every fix is defined (its init would otherwise drop the restart data of the fixes
    defined after it)."""
    lines = [f"log             {Path(out).resolve() / 'log.lammps'} append"]
    later = []
    for ln in setup.splitlines():
        word = ln.split()[0] if ln.split() else ""
        if word in BOX_LINES:
            if word == "read_data":
                lines.append(f"read_restart    {Path(ckpt).resolve() / RESTART}")
            continue
        if word == "balance":
            later.append(ln)
            continue
        lines.append(ln)
        if word == "dump":
            lines.append(f"dump_modify     {ln.split()[1]} append yes")
    return "\n".join(lines), later


def resumed_commands(commands: list[str], state: dict, out) -> list[str]:
    """A begun stage's commands for the resume: no ``velocity`` lines, and each rigid body's infile rewritten with
    its state at the checkpoint (``rigid_grain<i>_resume.txt`` in ``out``)."""
    cmds = []
    for c in commands:
        if c.startswith("velocity"):
            continue
        if " rigid single infile " in c:
            index = c.split()[1].removeprefix("integrate_grain")
            path = Path(out).resolve() / f"rigid_grain{index}_resume.txt"
            if is_root():
                path.write_text(_rigid_infile(state["rigid_bodies"][index]))
            world().Barrier()
            c = c.split(" infile ")[0] + f" infile {path}"
        cmds.append(c)
    return cmds


def fresh_setup(eng) -> list[str]:
    """For a checkpoint at a stage's end, where the uninterrupted run sets up afresh as the next stage begins (a
    grain released, a force removed): the carried state is dropped (``fix_modify ID restore no``,
    src_plugins/fix_restart_forces.md), so that the resume's set-up evaluates the forces as that set-up does."""
    return [f"fix_modify      {fid} restore no" for fid in CARRIED_STATE_FIXES if eng.lmp.has_id("fix", fid)]


def _rigid_infile(b: dict) -> str:
    """fix rigid infile: ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ix iy iz."""
    vals = [b["mass"], *b["xcm"], b["inertia"], b["inertia"], b["inertia"], 0.0, 0.0, 0.0, *b["vcm"], *b["angmom"]]
    return ("# lmpsed: grain rigid body at the checkpoint\n1\n1 " + " ".join(f"{v:.17g}" for v in vals)
            + " " + " ".join(str(i) for i in b["image"]) + "\n")


def truncate_dump(path, step: int) -> None:
    """Cut a LAMMPS text dump before its first frame at ``step`` or later (those frames come again)."""
    path = Path(path)
    if not path.exists() or not is_root():
        return
    with open(path, "rb+") as f:
        cut = None
        while True:
            pos = f.tell()
            line = f.readline()
            if not line:
                break
            if line.startswith(b"ITEM: TIMESTEP") and int(f.readline()) >= step:
                cut = pos
                break
        if cut is not None:
            f.truncate(cut)


def due(last_wall: float, now: float, interval: float) -> bool:
    return math.isfinite(interval) and now - last_wall >= interval


def extend(out, until: float | None = None, window: list[float] | None = None) -> dict:
    """Prepare the resume of the run in ``out`` to a later end (``lmpsed resume DIR --until T``) and/or with
    another averaging window: ``run.time`` (results.json's parameters and system.json) and ``analysis.window``
    are set, after the checks that make the extended run the one a case with that ``run.time`` would have run:
    ``T`` lies beyond the checkpoint, the case is valid with it, and the deck differs only in its last stage's
    length (nothing else, e.g. a grain held past the old end and released before ``T``, depends on run.time).
    Raises ValueError naming the option and the allowed range; on success returns the record appended to
    results.json's ``extended``. One process (run it before ``mpirun``)."""
    from .builder import load_system
    from .deck import make_deck
    from .scenario import case_from_dict

    out = Path(out)
    state = read_state(latest(out))
    results = json.loads((out / "results.json").read_text())
    params = json.loads(json.dumps(results["parameters"]))
    old = float(params["run"]["time"])
    if until is not None:
        if not math.isfinite(until) or until <= state["time"]:
            raise ValueError(f"--until {until:g} s: must lie beyond the checkpoint, at t = {state['time']:.6g} s "
                             f"(allowed: T > {state['time']:.6g})")
        params["run"]["time"] = float(until)
    if window is not None:
        params["analysis"]["window"] = checked_window(window, params["run"]["time"], "run.time")
    case_from_dict(params, source=str(out / "results.json"))       # the case's own checks, with the new values
    if until is not None:
        system = load_system(out)
        before = make_deck(system, None, data=False)
        system.run.time = float(until)
        after = make_deck(system, None, data=False)
        _same_but_the_last_stage(before, after, until)
        state = _drop_an_off_grid_end_sample(latest(out), state, after)
        sj = json.loads((out / "system.json").read_text())
        sj["run"]["time"] = float(until)
        write_json_atomic(out / "system.json", sj)
    record = {"from_step": state["step"], "samples_kept": state["samples"], "run_time_before": old,
              "run_time": params["run"]["time"], "window": params["analysis"].get("window")}
    results["parameters"] = params
    results.setdefault("extended", []).append(record)
    write_json_atomic(out / "results.json", results)
    return record


def write_json_atomic(path: Path, obj) -> None:
    """``obj`` as JSON in ``path``, atomically (a reader never sees half a file)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2) + "\n")
    tmp.replace(path)


def _same_but_the_last_stage(before, after, until: float) -> None:
    """The extended deck (``after``) is the run's own with a longer last stage, or ValueError."""
    a, b = before.stages, after.stages
    same = (before.setup == after.setup and len(a) == len(b)
            and all((s.name, s.steps, s.commands) == (t.name, t.steps, t.commands) for s, t in zip(a[:-1], b[:-1]))
            and (a[-1].name, a[-1].commands) == (b[-1].name, b[-1].commands))
    if not same:
        names = [s.name for s in b]
        raise ValueError(f"--until {until:g} s: the deck would change beyond its last stage's length (stages then: "
                         f"{', '.join(names)}); a run can be extended only where nothing but the end depends on "
                         "run.time (e.g. no grain held past the old end)")


def checked_window(window, end: float, what: str) -> list[float]:
    """``--window T0 T1`` as analysis.window, or ValueError unless 0 <= T0 < T1 <= end (``what``: end's name)."""
    t0, t1 = (float(w) for w in window)
    if not (0.0 <= t0 < t1 <= end + 1e-9):
        raise ValueError(f"--window {t0:g} {t1:g}: must satisfy 0 <= T0 < T1 <= {what} = {end:.6g} s")
    return [t0, t1]


def _drop_an_off_grid_end_sample(ckpt, state: dict, deck) -> dict:
    """A checkpoint at the old end, whose last chunk was cut short to land on run.time: its last sample is off the
    extended run's grid of output intervals (the chunks continue on the stage's grid, lmpsed.runner.run_chunks),
    so it is left out (the checkpoint's sample count one less) and the series is the uninterrupted run's."""
    chunk = deck.chunk_steps
    start = 0
    for stage in deck.stages:
        if start <= state["step"] < start + stage.steps:
            break
        start += stage.steps
    if (state["step"] - start) % chunk and not state.get("end_sample_dropped"):    # (once: a second --until)
        state = {**state, "samples": state["samples"] - 1, "end_sample_dropped": True}
        write_json_atomic(Path(ckpt) / STATE, state)
    return state
