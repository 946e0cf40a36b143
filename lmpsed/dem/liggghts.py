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
- rolling: LAMMPS ``sds`` (spring-dashpot-slider, cap mu_roll |F_n| R*, plus ``twisting marshall``);
  LIGGGHTS ``rolling_friction epsd`` (default: elastic-plastic spring-dashpot, torque stiffness
  2.25 k_n mu_roll^2 R*^2, critically damped (coefficientRollingViscousDamping 1, as LAMMPS' gamma_roll), the same
  cap mu_roll |F_n| R*, no dashpot while at the cap: the same structure as sds), ``epsd2`` (spring k_t R*^2 and
  cap, no dashpot at all) or ``cdt`` (constant directional torque mu_roll |F_n| R* omega_rel/|omega_rel|,
  the thesis' Eq. 4.96 with eta -> infinity: no static part, it chatters about omega = 0, so piles take
  longer to reach a KE threshold and keep single grains moving at mm/s); mu_roll = mu_r / R* in both, R* = r/2 grain-grain (moving or fixed grain), r grain-wall;
- types: 1 moving grains, 2 fixed grains (same material, same contact law as moving ones), 3 (LIGGGHTS only,
  no atoms) the rigid walls. LAMMPS walls via :func:`lmpsed.dem.granular.fix_wall_gran` (issue 4141 modulus
  rule); LIGGGHTS mixes particle and wall type moduli itself, the wall type gets E_wall = 1e6 E (E* within
  1e-6 of rigid). (Before 2026-12 the LIGGGHTS fixed grains shared the wall type: rigid, and half the rolling
  coefficient of a grain-grain contact.)
- rest: with ``rest_ke`` set, both decks run in chunks of ``check_every`` steps until the mean kinetic energy
  (translational + rotational, or translational only with ``rest_rotation=False``) per moving grain is below
  ``rest_ke`` [J] or ``steps`` are done; the result's frame is then the stop state (``DemResult.at_rest``,
  ``DemResult.ke_per_grain``). LIGGGHTS 3.8 has no twisting model: a lone grain on the floor spinning about
  the vertical keeps its rotational energy for ever there (LAMMPS: ``twisting marshall`` stops it).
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
    liggghts_rolling: str = "epsd"        # "epsd" (spring-dashpot-slider, like sds), "epsd2" or "cdt"
    rest_ke: float | None = None          # J per moving grain: stop when KE (trans + rot) falls below
    check_every: int = 1000               # steps between rest checks
    rest_rotation: bool = True            # False: the rest test uses translational KE only
    periodic: tuple = (False, False, False)
    twisting: bool = True                 # LAMMPS: twisting marshall with rolling (False: none, as LIGGGHTS 3.8)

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
    ke_per_grain: float | None = None              # at the stop, when run with rest_ke
    at_rest: bool | None = None

    @property
    def final(self) -> dict:
        return self.frames[-1]


def write_data(case: DemCase, path: str | os.PathLike) -> None:
    """A data file both codes read (LAMMPS ``atom_style sphere`` = LIGGGHTS ``atom_style granular``:
    ``id type diameter density x y z``), with velocities."""
    lo, hi = case.box_lo, case.box_hi
    n = len(case.positions)
    lines = ["lmpsed DEM case", "", f"{n} atoms", "3 atom types", "",
             f"{lo[0]:.10g} {hi[0]:.10g} xlo xhi", f"{lo[1]:.10g} {hi[1]:.10g} ylo yhi",
             f"{lo[2]:.10g} {hi[2]:.10g} zlo zhi", "", "Atoms", ""]
    rho = case.material.density
    for i, (p, r, t) in enumerate(zip(case.positions, case.radii, case.types), 1):
        lines.append(f"{i} {int(t)} {2 * r:.10g} {rho:.10g} {p[0]:.10g} {p[1]:.10g} {p[2]:.10g}")
    lines += ["", "Velocities", ""]
    for i, v in enumerate(case.velocities, 1):
        lines.append(f"{i} {v[0]:.10g} {v[1]:.10g} {v[2]:.10g} 0 0 0")
    Path(path).write_text("\n".join(lines) + "\n")


def _boundary(case):
    return " ".join("p" if p else "f" for p in case.periodic)


def _skin(case):
    return case.skin if case.skin is not None else 0.2 * case.mean_radius


def _run_and_dump(case: DemCase, dump: str, extra_dump: str = "") -> list[str]:
    """The run part of both decks: a plain run with a dump every ``dump_every``, or (rest_ke) chunks until
    rest, then one dump of the stop state. The same commands in LAMMPS and LIGGGHTS."""
    cols = "id type x y z vx vy vz radius"
    if case.rest_ke is None:
        return [f"dump d all custom {case.dump_every} {dump} {cols}", f"dump_modify d sort id{extra_dump}",
                f"run {case.steps}"]
    nchunk = max(1, -(-case.steps // case.check_every))
    return ["compute kt mobile ke", "compute kr mobile erotate/sphere",
            f"variable kepg equal ({'c_kt+c_kr' if case.rest_rotation else 'c_kt'})/count(mobile)",
            "thermo_style custom step atoms c_kt c_kr v_kepg", "thermo_modify lost ignore norm no",
            f"thermo {case.check_every}",
            f"variable chunk loop {nchunk}", "label chunks", f"run {case.check_every}",
            f'if "${{kepg}} < {case.rest_ke:.10g}" then "jump SELF rest"', "next chunk", "jump SELF chunks",
            "label rest", 'print "LMPSED_KE ${kepg}"',
            f"dump d all custom 1 {dump} {cols}", f"dump_modify d sort id{extra_dump}", "run 0"]


def _ke_from_log(text: str) -> float | None:
    vals = [ln.split()[1] for ln in text.splitlines() if ln.startswith("LMPSED_KE ")]
    return float(vals[-1]) if vals else None


def lammps_deck(case: DemCase, data: str, dump: str) -> list[str]:
    mat = case.material if case.rolling else case.material.with_(mu_rolling=0.0)
    r = case.mean_radius
    lines = ["units si", "atom_style sphere", "atom_modify map array", f"boundary {_boundary(case)}", "newton off",
             "comm_modify vel yes", f"read_data {data}", f"neighbor {_skin(case):.6g} bin",
             "neigh_modify delay 0", "thermo_modify lost ignore"]
    model = pair_commands(mat, r)
    if case.zwall is not None:
        model.append(fix_wall_gran("wz", "all", mat, r, f"zplane {case.zwall:.10g} NULL"))
    if case.side_walls:
        lo, hi = case.box_lo, case.box_hi
        model.append(fix_wall_gran("wx", "all", mat, r, f"xplane {lo[0]:.10g} {hi[0]:.10g}"))
        model.append(fix_wall_gran("wy", "all", mat, r, f"yplane {lo[1]:.10g} {hi[1]:.10g}"))
    lines += model if case.twisting else [ln.replace(" twisting marshall", "") for ln in model]
    lines += ["group mobile type 1", "fix nve mobile nve/sphere"]
    if case.gravity:
        lines.append(f"fix grav mobile gravity {case.gravity:.10g} vector 0 0 -1")
    lines += [f"timestep {case.dt:.10g}"] + _run_and_dump(case, dump, " format float %.12g")
    return lines


def liggghts_deck(case: DemCase, data: str, dump: str) -> list[str]:
    mat = case.material
    r = case.mean_radius
    E, nu, e, mu = mat.youngs_modulus, mat.poisson, mat.e, mat.mu_static
    rr_pp = rolling_coefficient(mat.mu_rolling, r / 2) if case.rolling else 0.0
    rr_pw = rolling_coefficient(mat.mu_rolling, r) if case.rolling else 0.0
    if case.liggghts_rolling not in ("epsd", "epsd2", "cdt"):
        raise ValueError(f"liggghts_rolling must be 'epsd', 'epsd2' or 'cdt', got {case.liggghts_rolling!r}")
    rolling = case.rolling and bool(mat.mu_rolling)
    model = "model hertz tangential history" + (f" rolling_friction {case.liggghts_rolling}" if rolling else "")

    def pairs(pp, pw):   # 3 x 3 per-type-pair matrix, types 1, 2 grains, 3 wall
        m = [[pp, pp, pw], [pp, pp, pw], [pw, pw, pw]]
        return "3 " + " ".join(f"{v:.10g}" for row in m for v in row)
    lo, hi = case.box_lo, case.box_hi
    lines = ["atom_style granular", "atom_modify map array", f"boundary {_boundary(case)}", "newton off",
             "communicate single vel yes", "units si", "hard_particles yes", f"read_data {data}",
             f"neighbor {_skin(case):.6g} bin", "neigh_modify delay 0", "thermo_modify lost ignore norm no",
             f"fix m1 all property/global youngsModulus peratomtype {E:.10g} {E:.10g} {WALL_STIFF * E:.10g}",
             f"fix m2 all property/global poissonsRatio peratomtype {nu:.10g} {nu:.10g} {nu:.10g}",
             f"fix m3 all property/global coefficientRestitution peratomtypepair {pairs(e, e)}",
             f"fix m4 all property/global coefficientFriction peratomtypepair {pairs(mu, mu)}"]
    if rolling:
        lines.append(f"fix m5 all property/global coefficientRollingFriction peratomtypepair {pairs(rr_pp, rr_pw)}")
        if case.liggghts_rolling == "epsd":   # critical rolling dashpot
            lines.append(f"fix m6 all property/global coefficientRollingViscousDamping peratomtypepair {pairs(1, 1)}")
    lines += [f"pair_style gran {model}", "pair_coeff * *", f"timestep {case.dt:.10g}"]
    if case.zwall is not None:
        lines.append(f"fix wz all wall/gran {model} primitive type 3 zplane {case.zwall:.10g}")
    if case.side_walls:
        for k, ax in enumerate("xy"):
            lines.append(f"fix w{ax}lo all wall/gran {model} primitive type 3 {ax}plane {lo[k]:.10g}")
            lines.append(f"fix w{ax}hi all wall/gran {model} primitive type 3 {ax}plane {hi[k]:.10g}")
    lines += ["group mobile type 1", "fix integr mobile nve/sphere"]
    if case.gravity:
        lines.append(f"fix grav mobile gravity {case.gravity:.10g} vector 0 0 -1")
    lines += ["thermo_modify norm no"] + _run_and_dump(case, dump)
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
            try:                              # lmp.file: the rest loop needs label/jump SELF
                e.lmp.file(str(wd / "in.lammps"))
            except Exception as exc:
                raise RuntimeError(f"lammps failed: {str(exc).strip()}") from None
        res = DemResult("lammps", wall_time=time.perf_counter() - t0)
        res.steps, res.frames = _read_dump(str(wd / "lammps.dump"))
        _rest(case, res, (wd / "log.lammps").read_text(errors="replace"))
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
        _rest(case, res, log)
    return res


def _rest(case: DemCase, res: DemResult, log: str) -> None:
    if case.rest_ke is not None:
        res.ke_per_grain = _ke_from_log(log)
        res.at_rest = res.ke_per_grain is not None and res.ke_per_grain < case.rest_ke


def kinetic_energy(frame: dict, density: float) -> np.ndarray:
    """Translational kinetic energy [J] per grain of a frame."""
    m = 4.0 / 3.0 * math.pi * frame["radius"] ** 3 * density
    return 0.5 * m * np.sum(frame["v"] ** 2, axis=1)
