"""The same DEM-only case on LAMMPS and on LIGGGHTS (Debian ``liggghts`` 3.8.0, run as a subprocess).

A :class:`DemCase` holds grains (positions, radii, type 1 = moving, type 2 = fixed), one grain material,
flat rigid walls, gravity and the run length. :func:`run_lammps` and :func:`run_liggghts` write their deck
from it, run, and return a :class:`DemResult` (frames of id, x, v, radius sampled every ``dump_every``).

Model correspondence (both codes):
- normal: Hertz with E* from E, nu; LAMMPS ``hertz/material``, LIGGGHTS ``model hertz``; damping from the
  restitution coefficient with the same Tsuji-type formula (LIGGGHTS gamma_n = -2 sqrt(5/6) beta
  sqrt(S_n m*), LAMMPS ``coeff_restitution``: identical for Hertz);
- tangential: LAMMPS Mindlin spring (``mindlin NULL``, k_t = 8 G* a), LIGGGHTS ``tangential history``
  (k_t = 8 G* a as well), Coulomb limit mu;
- rolling: LAMMPS ``sds`` (spring-dashpot-slider, cap mu_roll |F_n| R*), LIGGGHTS ``rolling_friction cdt``
  (constant directional torque mu_roll |F_n| R* omega_rel / |omega_rel|, i.e. the thesis' Eq. 4.96 with
  eta -> infinity); mu_roll = mu_r / R* in both, R* = r/2 grain-grain, r grain-wall;
- walls: rigid. LAMMPS via :func:`lmpsed.dem.granular.fix_wall_gran` (issue 4141 modulus rule); LIGGGHTS
  mixes particle and wall type moduli itself, the wall type gets E_wall = 1e6 E (E* within 1e-6 of rigid).
"""
from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .granular import GrainMaterial, fix_wall_gran, pair_commands, rolling_coefficient

__all__ = ["DemCase", "DemResult", "write_data", "lammps_deck", "liggghts_deck", "run_lammps", "run_liggghts",
           "liggghts_available", "LIGGGHTS"]

LIGGGHTS = shutil.which("liggghts") or "/usr/bin/liggghts"
WALL_STIFF = 1e6


def liggghts_available() -> bool:
    return os.path.exists(LIGGGHTS) and os.access(LIGGGHTS, os.X_OK)


@dataclass
class DemCase:
    positions: np.ndarray                 # (N, 3) m
    radii: np.ndarray                     # (N,) m
    material: GrainMaterial
    box_lo: tuple
    box_hi: tuple
    types: np.ndarray | None = None       # 1 moving, 2 fixed; default all 1
    velocities: np.ndarray | None = None  # (N, 3) m/s
    zwall: float | None = 0.0             # rigid floor at z = zwall (None: no floor)
    side_walls: bool = False              # rigid planes at the box x, y faces
    gravity: float = 9.81
    dt: float = 1e-5
    steps: int = 1000
    dump_every: int = 100
    rolling: bool = True
    skin: float | None = None

    def __post_init__(self):
        self.positions = np.asarray(self.positions, float).reshape(-1, 3)
        self.radii = np.broadcast_to(np.asarray(self.radii, float), (len(self.positions),)).copy()
        if self.types is None:
            self.types = np.ones(len(self.positions), int)
        if self.velocities is None:
            self.velocities = np.zeros_like(self.positions)

    @property
    def mean_radius(self) -> float:
        return float(np.mean(self.radii))


@dataclass
class DemResult:
    engine: str
    steps: list = field(default_factory=list)
    frames: list = field(default_factory=list)   # dicts id, x (N,3), v (N,3), radius (N,)
    wall_time: float = 0.0

    @property
    def final(self) -> dict:
        return self.frames[-1]


def write_data(case: DemCase, path: str | os.PathLike) -> None:
    """A data file both codes read (LAMMPS ``atom_style sphere`` = LIGGGHTS ``atom_style granular``:
    ``id type diameter density x y z``), with velocities."""
    lo, hi = case.box_lo, case.box_hi
    n = len(case.positions)
    lines = ["lmpsed DEM case", "", f"{n} atoms", "2 atom types", "",
             f"{lo[0]:.10g} {hi[0]:.10g} xlo xhi", f"{lo[1]:.10g} {hi[1]:.10g} ylo yhi",
             f"{lo[2]:.10g} {hi[2]:.10g} zlo zhi", "", "Atoms", ""]
    rho = case.material.density
    for i, (p, r, t) in enumerate(zip(case.positions, case.radii, case.types), 1):
        lines.append(f"{i} {int(t)} {2 * r:.10g} {rho:.10g} {p[0]:.10g} {p[1]:.10g} {p[2]:.10g}")
    lines += ["", "Velocities", ""]
    for i, v in enumerate(case.velocities, 1):
        lines.append(f"{i} {v[0]:.10g} {v[1]:.10g} {v[2]:.10g} 0 0 0")
    Path(path).write_text("\n".join(lines) + "\n")


def _skin(case):
    return case.skin if case.skin is not None else 0.2 * case.mean_radius


def lammps_deck(case: DemCase, data: str, dump: str) -> list[str]:
    mat = case.material if case.rolling else case.material.with_(mu_rolling=0.0)
    r = case.mean_radius
    lines = ["units si", "atom_style sphere", "atom_modify map array", "boundary f f f", "newton off",
             "comm_modify vel yes", f"read_data {data}", f"neighbor {_skin(case):.6g} bin",
             "neigh_modify delay 0", "thermo_modify lost ignore"]
    lines += pair_commands(mat, r)
    if case.zwall is not None:
        lines.append(fix_wall_gran("wz", "all", mat, r, f"zplane {case.zwall:.10g} NULL"))
    if case.side_walls:
        lo, hi = case.box_lo, case.box_hi
        lines.append(fix_wall_gran("wx", "all", mat, r, f"xplane {lo[0]:.10g} {hi[0]:.10g}"))
        lines.append(fix_wall_gran("wy", "all", mat, r, f"yplane {lo[1]:.10g} {hi[1]:.10g}"))
    lines += ["group mobile type 1", "fix nve mobile nve/sphere"]
    if case.gravity:
        lines.append(f"fix grav mobile gravity {case.gravity:.10g} vector 0 0 -1")
    lines += [f"timestep {case.dt:.10g}",
              f"dump d all custom {case.dump_every} {dump} id type x y z vx vy vz radius",
              "dump_modify d sort id format float %.12g", f"run {case.steps}"]
    return lines


def liggghts_deck(case: DemCase, data: str, dump: str) -> list[str]:
    mat = case.material
    r = case.mean_radius
    E, nu, e, mu = mat.youngs_modulus, mat.poisson, mat.e, mat.mu_static
    rr_pp = rolling_coefficient(mat.mu_rolling, r / 2) if case.rolling else 0.0
    rr_pw = rolling_coefficient(mat.mu_rolling, r) if case.rolling else 0.0
    model = "model hertz tangential history" + (" rolling_friction cdt" if case.rolling and mat.mu_rolling else "")
    lo, hi = case.box_lo, case.box_hi
    lines = ["atom_style granular", "atom_modify map array", "boundary f f f", "newton off",
             "communicate single vel yes", "units si", "hard_particles yes", f"read_data {data}",
             f"neighbor {_skin(case):.6g} bin", "neigh_modify delay 0", "thermo_modify lost ignore norm no",
             f"fix m1 all property/global youngsModulus peratomtype {E:.10g} {WALL_STIFF * E:.10g}",
             f"fix m2 all property/global poissonsRatio peratomtype {nu:.10g} {nu:.10g}",
             f"fix m3 all property/global coefficientRestitution peratomtypepair 2 {e:.10g} {e:.10g} {e:.10g} {e:.10g}",
             f"fix m4 all property/global coefficientFriction peratomtypepair 2 {mu:.10g} {mu:.10g} {mu:.10g} {mu:.10g}"]
    if "rolling" in model:
        lines.append(f"fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {rr_pp:.10g} "
                     f"{rr_pw:.10g} {rr_pw:.10g} {rr_pw:.10g}")
    lines += [f"pair_style gran {model}", "pair_coeff * *", f"timestep {case.dt:.10g}"]
    if case.zwall is not None:
        lines.append(f"fix wz all wall/gran {model} primitive type 2 zplane {case.zwall:.10g}")
    if case.side_walls:
        for k, ax in enumerate("xy"):
            lines.append(f"fix w{ax}lo all wall/gran {model} primitive type 2 {ax}plane {lo[k]:.10g}")
            lines.append(f"fix w{ax}hi all wall/gran {model} primitive type 2 {ax}plane {hi[k]:.10g}")
    lines += ["group mobile type 1", "fix integr mobile nve/sphere"]
    if case.gravity:
        lines.append(f"fix grav mobile gravity {case.gravity:.10g} vector 0 0 -1")
    lines += [f"dump d all custom {case.dump_every} {dump} id type x y z vx vy vz radius",
              "dump_modify d sort id", f"run {case.steps}"]
    return lines


def _read_dump(path: str) -> tuple[list, list]:
    steps, frames = [], []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            steps.append(int(lines[i + 1]))
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            arr = np.array([row.split() for row in lines[i + 9:i + 9 + n]], float).reshape(n, len(cols))
            c = {name: arr[:, k] for k, name in enumerate(cols)}
            order = np.argsort(c["id"])
            frames.append({"id": c["id"][order].astype(int), "type": c["type"][order].astype(int),
                           "x": np.column_stack([c["x"], c["y"], c["z"]])[order],
                           "v": np.column_stack([c["vx"], c["vy"], c["vz"]])[order],
                           "radius": c["radius"][order]})
            i += 9 + n
        else:
            i += 1
    return steps, frames


def run_lammps(case: DemCase, workdir: str | None = None) -> DemResult:
    from ..engine import Engine

    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(workdir or tmp)
        wd.mkdir(parents=True, exist_ok=True)
        write_data(case, wd / "case.data")
        deck = lammps_deck(case, str(wd / "case.data"), str(wd / "lammps.dump"))
        (wd / "in.lammps").write_text("\n".join(deck) + "\n")
        t0 = time.perf_counter()
        with Engine(plugin=False, log=str(wd / "log.lammps")) as e:
            e.commands(deck)
        res = DemResult("lammps", wall_time=time.perf_counter() - t0)
        res.steps, res.frames = _read_dump(str(wd / "lammps.dump"))
    return res


def run_liggghts(case: DemCase, workdir: str | None = None, timeout: float = 3600) -> DemResult:
    if not liggghts_available():
        raise FileNotFoundError(f"LIGGGHTS executable not found ({LIGGGHTS}); apt-get install liggghts")
    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(workdir or tmp)
        wd.mkdir(parents=True, exist_ok=True)
        write_data(case, wd / "case.data")
        deck = liggghts_deck(case, "case.data", "liggghts.dump")
        (wd / "in.liggghts").write_text("\n".join(deck) + "\n")
        t0 = time.perf_counter()
        proc = subprocess.run([LIGGGHTS, "-in", "in.liggghts", "-echo", "none", "-screen", "none",
                               "-log", "log.liggghts"], cwd=wd, capture_output=True, text=True, timeout=timeout)
        wall = time.perf_counter() - t0
        log = (wd / "log.liggghts").read_text(errors="replace") if (wd / "log.liggghts").exists() else ""
        if proc.returncode != 0 or "ERROR" in log:
            err = [ln for ln in (log + proc.stdout + proc.stderr).splitlines() if "ERROR" in ln]
            raise RuntimeError(f"liggghts failed (rc {proc.returncode}): {' | '.join(err) or proc.stderr[-500:]}")
        res = DemResult("liggghts", wall_time=wall)
        res.steps, res.frames = _read_dump(str(wd / "liggghts.dump"))
    return res


def kinetic_energy(frame: dict, density: float) -> np.ndarray:
    """Translational kinetic energy [J] per grain of a frame."""
    m = 4.0 / 3.0 * math.pi * frame["radius"] ** 3 * density
    return 0.5 * m * np.sum(frame["v"] ** 2, axis=1)
