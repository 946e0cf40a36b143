"""Particle frames of a run: LAMMPS text dumps (``dump.lammpstrj``), the initial system and the final snapshot.

A :class:`Frame` is one instant: its step, time, box and the per-particle quantities under physical names
(``id``, ``type``, ``x`` (n, 3), ``velocity`` (n, 3), ``radius``, ``density``, ``pressure``, ...). The exporters
(:mod:`lmpsed.vtk`) and the pictures (:mod:`lmpsed.plots`) read frames, never the dump's columns.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .builder import BOUNDARY, FIRST_GRAIN, FLUID

DUMP = "dump.lammpstrj"
# the dump column of the SPH density (deck.outputs maps the dump quantity "rho" to it)
RHO_COLUMN = "c_dump_rho"


@dataclass
class Frame:
    step: int
    time: float
    box_lo: np.ndarray
    box_hi: np.ndarray
    data: dict = field(default_factory=dict)    # name -> (n,) or (n, 3) array

    @property
    def n(self) -> int:
        return len(self.data["type"])


def read_dump_frames(path, steps=None):
    """The frames of a LAMMPS text dump as ``(step, box_lo, box_hi, columns, array)``, in file order; ``steps``
    (a set) keeps only those steps (the others are skipped without parsing)."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(f.readline())
            f.readline()
            n = int(f.readline())
            f.readline()
            bounds = np.array([[float(v) for v in f.readline().split()[:2]] for _ in range(3)])
            cols = f.readline().split()[2:]
            rows = [f.readline() for _ in range(n)]
            if steps is not None and step not in steps:
                continue
            arr = np.array(" ".join(rows).split(), dtype=float).reshape(n, len(cols)) if n else \
                np.zeros((0, len(cols)))
            yield step, bounds[:, 0], bounds[:, 1], cols, arr


def dump_steps(path) -> list[int]:
    """The steps of the frames in a text dump."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM: TIMESTEP"):
                out.append(int(next(f)))
    return out


def read_dump_frame(path, step: int | None = None):
    """The LAMMPS text dump frame at ``step`` (None: the last one): column names and the array."""
    found = None
    for s, _, _, cols, arr in read_dump_frames(path, None if step is None else {step}):
        found = (cols, arr)
        if step is not None:
            break
    if found is None:
        raise ValueError(f"{path}: no frame at step {step}" if step is not None else f"{path}: no frame")
    return found


def type_names(system) -> dict[int, str]:
    """LAMMPS atom type -> what it is (fluid, boundary, grain<i>, grain_surface, inflow_buffer)."""
    names = {FLUID: "fluid", BOUNDARY: "boundary"}
    for g in system.grains:
        names[g.type] = f"grain{g.index}"
    if system.surface_type:
        names[system.surface_type] = "grain_surface"
    if system.inflow_type:
        names[system.inflow_type] = "inflow_buffer"
    return names


def tait_pressure(density, system) -> np.ndarray:
    """Tait's pressure p = B ((rho / rho_0)^7 - 1) of the SPH particles (eq. 4.39 with gamma = 7, B = rho_0 c_s^2 / 7)."""
    rho0, B = system.fluid.rest_density, system.derived["tait_B"]
    return B * ((np.asarray(density, float) / rho0) ** 7 - 1.0)


def _physical(cols: list[str], arr: np.ndarray, system) -> dict:
    """A dump frame's columns under physical names; the SPH pressure from the density where it was dumped."""
    c = {k: i for i, k in enumerate(cols)}
    out = {}
    if "id" in c:
        out["id"] = arr[:, c["id"]].astype(np.int64)
    out["type"] = arr[:, c["type"]].astype(np.int32) if "type" in c else np.ones(len(arr), np.int32)
    out["x"] = np.column_stack([arr[:, c[k]] if k in c else np.zeros(len(arr)) for k in ("x", "y", "z")])
    if {"vx", "vy", "vz"} & set(c):
        out["velocity"] = np.column_stack([arr[:, c[k]] if k in c else np.zeros(len(arr)) for k in ("vx", "vy", "vz")])
    if "diameter" in c:
        out["radius"] = 0.5 * arr[:, c["diameter"]]
    elif "radius" in c:
        out["radius"] = arr[:, c["radius"]]
    if RHO_COLUMN in c:
        out["density"] = arr[:, c[RHO_COLUMN]]
    taken = {"id", "type", "x", "y", "z", "vx", "vy", "vz", "diameter", "radius", RHO_COLUMN}
    for k, i in c.items():
        if k not in taken:
            out[k.replace("[", "_").replace("]", "")] = arr[:, i]
    _add_pressure(out, system)
    return out


def _add_pressure(data: dict, system) -> None:
    if "density" in data and system.fluid is not None:
        sph = np.isin(data["type"], [FLUID, BOUNDARY, system.inflow_type or FLUID])
        data["pressure"] = np.where(sph, tait_pressure(data["density"], system), 0.0)


def _dt(run_dir: Path) -> float:
    res = json.loads((run_dir / "results.json").read_text())
    return float(res.get("dt") or res["derived"]["dt"])


def frames(run_dir, every: int = 1, times=None, last: bool = False):
    """The particle frames of the run in ``run_dir``: every ``every``-th frame of its dump (or the frames closest to
    ``times``, in s; or only the last one); a run without a dump gives its initial system and, if it ended, its final
    snapshot (``last``: the final snapshot, or the initial system of a run that did not end)."""
    from .builder import load_system

    run_dir = Path(run_dir)
    system = load_system(run_dir)
    dt = _dt(run_dir)
    dump = run_dir / DUMP
    if dump.exists() and dump.stat().st_size > 0:
        steps = dump_steps(dump)
        if last:
            keep = steps[-1:]
        elif times is not None:
            keep = sorted({min(steps, key=lambda s: abs(s * dt - t)) for t in times})
        else:
            keep = steps[::max(1, int(every))]
        for step, lo, hi, cols, arr in read_dump_frames(dump, set(keep)):
            yield Frame(step, step * dt, lo, hi, _physical(cols, arr, system))
        return
    out = list(_system_frames(run_dir, system, dt, times))
    yield from (out[-1:] if last else out)


def _system_frames(run_dir: Path, system, dt: float, times):
    """The initial system and the final snapshot of a run without dumps."""
    from .runner import read_final

    lo, hi = _box3(system.box_lo), _box3(system.box_hi)
    v = np.zeros((len(system.x), 3)) if len(system.v) < len(system.x) else np.asarray(system.v, float)
    out = [Frame(0, 0.0, lo, hi, {"id": np.arange(1, len(system.x) + 1), "type": system.type.astype(np.int32),
                                  "x": np.asarray(system.x, float), "velocity": v,
                                  "radius": 0.5 * np.asarray(system.diameter, float),
                                  "density": np.asarray(system.rho, float)})]
    final = read_final(run_dir / "timeseries.h5") if (run_dir / "timeseries.h5").exists() else {}
    if "final/x" in final:
        res = json.loads((run_dir / "results.json").read_text())
        step = int(res.get("steps", 0))
        out.append(Frame(step, step * dt, lo, hi, {
            "id": final["final/id"].astype(np.int64), "type": final["final/type"].astype(np.int32),
            "x": final["final/x"], "velocity": final["final/v"], "radius": final["final/radius"],
            "density": final["final/rho"]}))
    for f in out:
        f.data["radius"] = np.where(np.isin(f.data["type"], [FLUID, BOUNDARY]), 0.0, f.data["radius"])
        _add_pressure(f.data, system)
    if times is not None:
        out = [min(out, key=lambda f: abs(f.time - t)) for t in times]
        out = list({f.step: f for f in out}.values())
    yield from out


def _box3(v) -> np.ndarray:
    v = list(v)
    return np.array(v + [0.0] * (3 - len(v)), float)


def is_grain(system, types) -> np.ndarray:
    """True for the DEM grains' atoms (not fluid, boundary, grain surface or inlet buffer)."""
    types = np.asarray(types)
    return (types >= FIRST_GRAIN) & (types != system.surface_type) & (types != system.inflow_type)
