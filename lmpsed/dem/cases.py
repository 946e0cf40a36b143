"""Small DEM experiments on LAMMPS: a single grain hitting a rigid wall or a fixed grain, sliding/rolling
down an incline, rolling to rest on a plane. Each returns measured numbers for the analytic checks in
tests/test_dem_*.py. All in SI units, 3D (impact also 2D discs), one grain (plus a fixed one), serial.
"""
from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass

import numpy as np

from ..engine import Engine
from ..physics import dem as phys
from .granular import GrainMaterial, effective_modulus, fix_wall_gran, pair_commands
from .timestep import hertz_contact_duration

__all__ = ["ImpactResult", "impact", "incline", "roll", "setup_box", "disc_mass"]


def setup_box(e: Engine, lo, hi, ntypes: int = 1, dimension: int = 3) -> None:
    e.commands(f"""
units si
dimension {dimension}
atom_style sphere
atom_modify map array
boundary f f {'f' if dimension == 3 else 'p'}
newton off
comm_modify vel yes
region box block {lo[0]} {hi[0]} {lo[1]} {hi[1]} {lo[2]} {hi[2]}
create_box {ntypes} box
neighbor 0.001 bin
neigh_modify delay 0
""")


def _sample(e: Engine, every: int, names: list[str], nsteps: int) -> np.ndarray:
    """Run nsteps, writing the equal-style variables ``names`` every ``every`` steps; return the rows."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "series.txt")
        cols = " ".join(f"${{{n}}}" for n in names)
        e.commands([f'fix smp all print {every} "{cols}" file {path} screen no', f"run {nsteps}", "unfix smp"])
        return np.loadtxt(path, ndmin=2)


@dataclass
class ImpactResult:
    v_in: float
    v_out: float
    contact_time: float
    max_overlap: float
    dt: float

    @property
    def restitution(self) -> float:
        return self.v_out / self.v_in


def impact(mat: GrainMaterial, radius: float, v: float, target: str = "wall", steps_per_contact: int = 400,
           wall: GrainMaterial | None = None, engine: Engine | None = None, dimension: int = 3) -> ImpactResult:
    """A grain flying at speed v [m/s] (no gravity) onto a rigid wall (``target="wall"``) or onto a fixed
    grain of the same size and material (``"sphere"``, LAMMPS ``fix freeze``, so m* = m); ``wall`` is the
    wall material (None: rigid).

    dimension=2: a disc in the xy plane moving along -y (``set density/disc``: m = pi r^2 rho per unit
    thickness, ``fix nve/sphere disc``, ``fix enforce2d``); the contact law is the same (3D Hertz between
    the rims), so the closed form holds with the disc's mass (:func:`disc_mass`).

    Contact time and maximum overlap are measured from the position sampled every step (the crossing
    times interpolated linearly); v_out is the rebound speed after separation.
    """
    if dimension not in (2, 3):
        raise ValueError(f"dimension must be 2 or 3, got {dimension}")
    two_d = dimension == 2
    m = disc_mass(radius, mat.density) if two_d else phys.sphere_mass(radius, mat.density)
    if target == "wall":
        E_w, nu_w = (math.inf, mat.poisson) if wall is None else (wall.youngs_modulus, wall.poisson)
        E_eff, r_eff = effective_modulus(mat.youngs_modulus, mat.poisson, E_w, nu_w), radius
    elif target == "sphere":
        E_eff, r_eff = effective_modulus(mat.youngs_modulus, mat.poisson), radius / 2.0
    else:
        raise ValueError(f"target must be 'wall' or 'sphere', got {target!r}")
    tc = hertz_contact_duration(E_eff, r_eff, m, v)
    dt = tc / steps_per_contact
    gap = 0.05 * radius
    nsteps = int(round((2 * gap / v + 1.5 * tc) / dt))
    e = engine or Engine(plugin=False)
    L = 4 * radius
    up, dens = ("y", "density/disc") if two_d else ("z", "density")
    def at(h):   # a point at height h along the impact axis
        return f"0 {h} 0" if two_d else f"0 0 {h}"
    if two_d:
        setup_box(e, (-L, -L, -0.5 * radius), (L, L + 4 * radius, 0.5 * radius), dimension=2)
    else:
        setup_box(e, (-L, -L, -L), (L, L, L + 4 * radius))
    z0 = radius + gap
    e.commands([f"create_atoms 1 single {at(z0)} units box",
                f"set atom 1 diameter {2 * radius} {dens} {mat.density}",
                f"velocity all set {at(-v)} units box"])
    e.commands(pair_commands(mat, radius))
    if target == "wall":
        e.command(fix_wall_gran("w", "all", mat, radius, f"{up}plane 0.0 NULL", wall=wall))
        e.command(f"variable d equal {radius}-{up}[1]")
    else:
        e.commands([f"create_atoms 1 single {at(-radius)} units box",
                    f"set atom 2 diameter {2 * radius} {dens} {mat.density}",
                    "group fixed id 2", "group mobile id 1", "fix frz fixed freeze"])
        e.command(f"variable d equal {2 * radius}-({up}[1]-{up}[2])")
    grp = "mobile" if target == "sphere" else "all"
    e.commands([f"fix nve {grp} nve/sphere" + (" disc" if two_d else ""), f"timestep {dt}",
                f"variable vz equal v{up}[1]"])
    if two_d:
        e.command("fix e2d all enforce2d")
    s = _sample(e, 1, ["d", "vz"], nsteps)[1:]
    if engine is None:
        e.close()
    d, vz = s[:, 0], s[:, 1]
    t = dt * np.arange(1, len(d) + 1)
    inside = np.nonzero(d > 0)[0]
    if len(inside) == 0 or inside[-1] == len(d) - 1:
        raise RuntimeError("impact did not complete")
    i0, i1 = inside[0], inside[-1]
    t_in = t[i0 - 1] + dt * (-d[i0 - 1]) / (d[i0] - d[i0 - 1])
    t_out = t[i1] + dt * d[i1] / (d[i1] - d[i1 + 1])
    return ImpactResult(v, float(vz[-1]), float(t_out - t_in), float(d.max()), dt)


def disc_mass(radius: float, density: float) -> float:
    """Mass of a 2D disc per unit thickness, pi r^2 rho (LAMMPS ``set density/disc``)."""
    return math.pi * radius * radius * density


def incline(mat: GrainMaterial, radius: float, theta_deg: float, t_end: float = 0.3, dt: float | None = None,
            rolling: bool = False, omega0: float = 0.0, v0: float = 0.0, engine: Engine | None = None):
    """A grain released on a rigid plane tilted by theta (gravity tilted instead of the wall).

    Returns (t, v, omega_r): velocity of the centre along the slope and r * omega (the rolling speed),
    sampled every 10 steps. The grain starts resting at its static overlap, so there is no bounce.
    """
    m = phys.sphere_mass(radius, mat.density)
    E_eff = effective_modulus(mat.youngs_modulus, mat.poisson, math.inf)
    th = math.radians(theta_deg)
    fn = m * 9.81 * math.cos(th)
    d0 = (fn / (4.0 / 3.0 * E_eff * math.sqrt(radius))) ** (2.0 / 3.0)
    if dt is None:
        dt = hertz_contact_duration(E_eff, radius, m, 0.05) / 50
    e = engine or Engine(plugin=False)
    L = 20.0
    setup_box(e, (-0.5, -0.1, -0.1), (L, 0.1, 0.2))
    e.commands([f"create_atoms 1 single 0 0 {radius - d0} units box",
                f"set atom 1 diameter {2 * radius} density {mat.density}",
                f"velocity all set {v0} 0 0 units box"])
    e.commands(pair_commands(mat, radius))
    if omega0:
        e.command(f"set atom 1 omega 0 {omega0} 0")
    e.command(fix_wall_gran("w", "all", mat, radius, "zplane 0.0 NULL", rolling=rolling))
    e.commands([f"fix g all gravity 9.81 vector {math.sin(th):.15g} 0 {-math.cos(th):.15g}",
                "fix nve all nve/sphere", f"timestep {dt}",
                "variable vx equal vx[1]", "compute om all property/atom omegay",
                "compute oms all reduce sum c_om", f"variable wr equal c_oms*{radius}",
                ])
    s = _sample(e, 10, ["vx", "wr"], int(round(t_end / dt)))
    if engine is None:
        e.close()
    t = 10 * dt * np.arange(len(s))
    return t, s[:, 0], s[:, 1]


def roll(mat: GrainMaterial, radius: float, v0: float, t_end: float, dt: float | None = None,
         engine: Engine | None = None):
    """A grain rolling without slip (omega = v0 / r) on a flat rigid wall with rolling resistance.
    Returns (t, v, omega_r) as :func:`incline`."""
    return incline(mat, radius, 0.0, t_end, dt, rolling=True, omega0=v0 / radius, v0=v0, engine=engine)
