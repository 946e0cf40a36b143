"""Shared set-up for the tests of the lmpsed SPH styles (sph/delta, sph/artstress, sph/xsph, sph/shepard).

No tests here: small builders of LAMMPS inputs and the hand formulas of the Lucy kernel used by the
LAMMPS SPH package (support radius h, W = 0 for r >= h).
"""
from __future__ import annotations

import math

import numpy as np

RHO0 = 1000.0
G = 9.81


def lucy_w(r, h, dim=2):
    """Lucy kernel W(r) with support h: C/h^dim (1 + 3q)(1 - q)^3, C = 5/pi (2D), 105/(16 pi) (3D)."""
    q = np.asarray(r, dtype=float) / h
    c = 5.0 / math.pi if dim == 2 else 105.0 / (16.0 * math.pi)
    return np.where(q < 1.0, c / h**dim * (1 + 3 * q) * (1 - q) ** 3, 0.0)


def lucy_dwdr(r, h, dim=2):
    """dW/dr = -12 C r (h - r)^2 / h^(dim+4)."""
    r = np.asarray(r, dtype=float)
    c = 5.0 / math.pi if dim == 2 else 105.0 / (16.0 * math.pi)
    return np.where(r < h, -12.0 * c * r * (h - r) ** 2 / h ** (dim + 4), 0.0)


def tait_p(rho, c0, rho0=RHO0):
    return c0**2 * rho0 / 7.0 * ((np.asarray(rho) / rho0) ** 7 - 1.0)


def tait_energy(rho, c0, rho0=RHO0):
    """Specific elastic energy e(rho) = int_rho0^rho p/rho'^2 drho' of the Tait EOS (gamma 7) [J/kg]."""
    rho = np.asarray(rho, dtype=float)
    b = c0**2 * rho0 / 7.0
    return b * (rho**6 / (6.0 * rho0**7) + 1.0 / rho - 7.0 / (6.0 * rho0))


def few_particles(e, pos, rho, vel=None, box=1.0, dim=2, mass=0.1):
    """atom_style sph with the given particles (all type 1, ids 1..n in order)."""
    zlo, zhi = (-0.01, 0.01) if dim == 2 else (-box, box)
    e.commands(f"""
dimension {dim}
units si
atom_style sph
atom_modify map array
boundary f f {'p' if dim == 2 else 'f'}
region box block {-box} {box} {-box} {box} {zlo} {zhi}
create_box 1 box
mass 1 {mass}
""")
    for k, p in enumerate(pos):
        z = float(p[2]) if len(p) > 2 else 0.0
        e.command(f"create_atoms 1 single {float(p[0])!r} {float(p[1])!r} {z!r}")
        e.command(f"set atom {k + 1} sph/rho {float(rho[k])!r}")
    if vel is not None:
        for k, v in enumerate(vel):
            vz = float(v[2]) if len(v) > 2 else 0.0
            e.command(f"group g{k} id {k + 1}")
            e.command(f"velocity g{k} set {float(v[0])!r} {float(v[1])!r} {vz!r}")
            e.command(f"group g{k} delete")


def by_id(e, name):
    """Per-atom array of the owned atoms sorted by atom id (one rank)."""
    ids = e.lmp.numpy.extract_atom("id")
    n = e.lmp.extract_global("nlocal")
    a = np.array(e.lmp.numpy.extract_atom(name)[:n])
    return a[np.argsort(ids[:n])]


def tank_2d(e, *, ds=0.01, width=0.2, depth=0.1, c0=14.0, alpha=0.1, hfac=3.0, layers=3,
            hydrostatic=True, overlay="", extra="", dt=None):
    """Still 2D tank: fluid (type 1, group fluid) on a square lattice of spacing ds, walls (type 2, group
    wall) of `layers` rows of fixed particles at the bottom and sides; sph/taitwater with support h =
    hfac*ds; `overlay` = extra pair sub-style names, `extra` = lines after the pair_coeff of sph/taitwater.
    Returns (h, dt)."""
    h = hfac * ds
    dt = dt or 0.25 * (h / 2.0) / c0
    b = c0**2 * RHO0 / 7.0
    w = layers * ds
    e.commands(f"""
dimension 2
units si
atom_style sph
atom_modify map array
boundary f f p
region box block {-w - ds} {width + w + ds} {-w - ds} {2 * depth} {-ds / 2} {ds / 2}
create_box 2 box
lattice sq {ds} origin 0.5 0.5 0.0
region fluid block 0 {width} 0 {depth} INF INF units box
region inner block 0 {width} 0 INF INF INF units box
region outer block {-w} {width + w} {-w} {1.5 * depth} INF INF units box
region wallr intersect 2 outer inner side out
create_atoms 1 region fluid
create_atoms 2 region wallr
group fluid type 1
group wall type 2
mass * {RHO0 * ds * ds}
""")
    if hydrostatic:
        e.command(f"variable rhoh atom {RHO0}*(1+{RHO0 * G}*({depth}-y)/{b})^(1/7)")
        e.command(f"variable rhow atom {RHO0}*(1+{RHO0 * G}*({depth}-y)*(y<{depth})/{b})^(1/7)")
        e.command("set group fluid sph/rho v_rhoh")
        e.command("set group wall sph/rho v_rhow")
    else:
        e.command(f"set group all sph/rho {RHO0}")
    style = "sph/taitwater" if not overlay else f"hybrid/overlay sph/taitwater {overlay}"
    sub = "" if not overlay else "sph/taitwater"
    e.commands(f"""
pair_style {style}
pair_coeff * * {sub} {RHO0} {c0} {alpha} {h}
{extra}
fix grav fluid gravity {G} vector 0 -1 0
fix int fluid sph
fix wal wall sph/stationary
timestep {dt}
""")
    return h, dt


def pressure_noise(y, p, ds):
    """Std of particle pressure about its local hydrostatic mean: the mean of the particles of the same
    lattice row (bins of height ds in y)."""
    k = np.floor(np.asarray(y) / ds).astype(int)
    k -= k.min()
    sums = np.bincount(k, weights=p)
    cnt = np.bincount(k)
    mean = sums[k] / cnt[k]
    return float(np.std(p - mean))


# -- 1-vs-2-rank runs --------------------------------------------------------------------------------
MPI_SCRIPT = r'''
import sys
sys.path.insert(0, {testdir!r})
import numpy as np
from lmpsed.engine import Engine, rank
from test_sph_common import tank_2d
overlay, extra, out = sys.argv[1], sys.argv[2].replace(";", "\n"), sys.argv[3]
e = Engine()
tank_2d(e, overlay=overlay, extra=extra, hydrostatic=False, dt=1.0e-4)
# atom ids from create_atoms depend on the number of ranks: match atoms by their initial position
x0 = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
e.command("run 300")
x = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
rho = np.array(e.lmp.gather_atoms("rho", 1, 1))
if rank() == 0:
    order = np.lexsort((np.round(x0[:, 1], 9), np.round(x0[:, 0], 9)))
    np.savez(out, x=x[order], rho=rho[order])
e.close()
'''


def run_ranks(tmp_path, nprocs, overlay, extra):
    """Run the 2D tank with the given overlay on `nprocs` ranks; return its (x, rho) sorted by id."""
    from conftest import run_script_on_ranks

    d = run_script_on_ranks(tmp_path, MPI_SCRIPT, "tank", nprocs, overlay, extra, timeout=120)
    return d["x"], d["rho"]


def assert_rank_agreement(tmp_path, overlay, extra):
    x1, r1 = run_ranks(tmp_path, 1, overlay, extra)
    x2, r2 = run_ranks(tmp_path, 2, overlay, extra)
    assert x1.shape == x2.shape
    np.testing.assert_allclose(x2, x1, rtol=0, atol=1e-10)
    np.testing.assert_allclose(r2, r1, rtol=1e-10)


def run_tank_state(overlay="", extra="", steps=200):
    """x, v, rho (sorted by id) of the 2D tank after `steps` steps, started from uniform density
    (so that it moves); used for the 'off is plain LAMMPS bit-for-bit' checks."""
    from lmpsed.engine import Engine

    with Engine() as e:
        tank_2d(e, overlay=overlay, extra=extra, hydrostatic=False, dt=1.0e-4)
        e.command(f"run {steps}")
        return by_id(e, "x").copy(), by_id(e, "v").copy(), by_id(e, "rho").copy()
