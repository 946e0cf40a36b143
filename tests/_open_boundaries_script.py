"""Shared pieces of tests/test_open_boundaries.py (fix sph/inflow, fix sph/outflow): a 2D channel, periodic in y,
open in x: an inlet buffer of 4 layers (type 2, x in [-0.04, 0)) on the left, a water block (type 1) in the
middle, a sink region at the right end; sph/taitwater (rho0 1000, c0 10, alpha 0.1, support 3 ds), ds = 0.01,
u = 0.5 m/s along x, no gravity. The deck is written as two parts as in tests/_restart_common.py: the box and the
atoms (replaced by read_restart on a resume) and the rest (issued again on a resume).

Also a script for ``mpirun``: ``python _open_boundaries_script.py OUT.npz [steps]`` runs the perturbed stream
(the water block at 0.45 m/s) on the ranks it runs on, once with ``processors * 1 1`` and once with
``processors 1 * 1``, and saves the counters and the gathered state (by atom ID) of each;
``python _open_boundaries_script.py bench [steps]`` prints the steps/s of the open channel and of the same
particles in a periodic box.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from lmpsed.engine import Engine, is_root

DS, RHO0, C0, U = 0.01, 1000.0, 10.0, 0.5
H = 3 * DS
MASS = RHO0 * DS * DS
LAYERS = 4
L = LAYERS * DS
DT = 2e-4


def write_data(path, rows=10, xf=0.30, xhi=0.34, periodic=False):
    """Data file: buffer atoms (type 2) at x = -0.035 ... -0.005, fluid (type 1) at x = 0.005 ... xf - 0.005,
    `rows` rows at y = 0.005 ... (rows - 0.5) ds; IDs in that order (the same on any number of ranks); diameter 0,
    so that the density column is the mass; rho = rho0. periodic: all of type 1, box length L + xf in x."""
    nb, nf = LAYERS, int(round(xf / DS))
    lines = []
    k = 0
    for col in range(-nb, nf):
        for j in range(rows):
            k += 1
            t = 2 if (col < 0 and not periodic) else 1
            lines.append(f"{k} {t} {(col + 0.5) * DS!r} {(j + 0.5) * DS!r} 0.0 0.0 {MASS!r} {RHO0!r} 0.0 1.0")
    if is_root():
        with open(path, "w") as fh:
            fh.write(f"open channel\n\n{k} atoms\n2 atom types\n\n{-L!r} {xf if periodic else xhi!r} xlo xhi\n"
                     f"0.0 {rows * DS!r} ylo yhi\n-0.005 0.005 zlo zhi\n\nMasses\n\n1 {MASS!r}\n2 {MASS!r}\n\n"
                     "Atoms # hybrid\n\n" + "\n".join(lines) + "\n")
    from mpi4py import MPI

    MPI.COMM_WORLD.Barrier()


def box(data, rows=10, xf=0.30, xhi=0.34, vfluid=U, periodic=False, procs=""):
    """The lines that create the box and the atoms (see write_data); buffer at u, fluid at vfluid along x."""
    write_data(data, rows, xf, xhi, periodic)
    return f"""
units si
dimension 2
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
boundary {'p' if periodic else 'f'} p p
{procs}
read_data {data}
region fl block 0 {xf} INF INF INF INF units box
velocity all set {U} 0 0 units box
group fl0 region fl
velocity fl0 set {vfluid} 0 0 units box
group fl0 delete
"""


def rest(open_=True, extra="", xsink=0.30, sink_ylo=None):
    """The rest of the deck (regions are not in a restart file: the sink is defined here); the sink region is
    x >= xsink (and y >= sink_ylo)."""
    sink_y = "INF" if sink_ylo is None else sink_ylo
    fixes = f"""
region sink block {xsink} INF {sink_y} INF INF INF units box
fix in buffer sph/inflow 1 axis x plane 0 length {L} velocity {U} 0 0 release 1 fluid
fix out fluid sph/outflow region sink
""" if open_ else ""
    return f"""
group fluid type 1
group buffer type 2
mass * {MASS}
pair_style sph/taitwater
pair_coeff * * {RHO0} {C0} 0.1 {H}
neighbor {0.3 * DS} bin
neigh_modify delay 0 every 1 check yes
timestep {DT}
fix int fluid sph
fix vsync all sph/vestsync
{fixes}
{extra}
fix carry all restart/forces
variable nfluid equal count(fluid)
variable nbuf equal count(buffer)
thermo 10
thermo_modify lost error
"""


def counters(e):
    """released, released mass, buffer count, deleted, deleted mass, natoms, fluid count, buffer count"""
    ex = e.lmp.extract_fix
    vals = [ex("in", 0, 1, k) for k in range(3)] + [ex("out", 0, 1, k) for k in range(2)]
    vals += [e.lmp.get_natoms(), e.lmp.extract_variable("nfluid"), e.lmp.extract_variable("nbuf")]
    return np.array(vals, dtype=float)


def state(e):
    """(id, type, x, v, rho) of all atoms, gathered on every rank and sorted by ID."""
    from mpi4py import MPI

    n = e.lmp.extract_global("nlocal")
    loc = np.column_stack([np.array(e.lmp.numpy.extract_atom("id")[:n], dtype=float),
                           np.array(e.lmp.numpy.extract_atom("type")[:n], dtype=float),
                           np.array(e.lmp.numpy.extract_atom("x")[:n])[:, :2],
                           np.array(e.lmp.numpy.extract_atom("v")[:n])[:, :2],
                           np.array(e.lmp.numpy.extract_atom("rho")[:n])])
    parts = MPI.COMM_WORLD.allgather(loc)
    a = np.vstack(parts)
    return a[np.argsort(a[:, 0])]


def min_distance(x, width):
    """Smallest pair distance of the points x (N x 2), periodic in y with period `width`."""
    d = x[:, None, :] - x[None, :, :]
    d[..., 1] -= width * np.round(d[..., 1] / width)
    r2 = (d**2).sum(-1)
    np.fill_diagonal(r2, np.inf)
    return float(np.sqrt(r2.min()))


def run_mpi(out, steps=600):
    from mpi4py import MPI

    res = {}
    for name, procs in (("px", "processors * 1 1"), ("py", "processors 1 * 1")):
        with Engine() as e:
            e.commands(box(out + '.data', vfluid=0.45, procs=procs) + rest())
            e.command("run 0")
            e.command(f"run {steps} pre no post no")
            res[f"{name}_c"] = counters(e)
            res[f"{name}_s"] = state(e)
            res[f"{name}_nlocal"] = np.array(MPI.COMM_WORLD.allgather(e.lmp.extract_global("nlocal")))
    if is_root():
        np.savez(out, **res)


def bench(data, steps=2000, rows=30, xf=0.60, repeat=3):
    """CPU steps/s (best of `repeat`) of the open channel (fixes sph/inflow and sph/outflow; 1920 atoms) and of the
    same particles, all of type 1 and integrated by fix sph, in a box periodic along the flow without the fixes."""
    out = {"open": 0.0, "periodic": 0.0}
    for _ in range(repeat):
        for name in ("open", "periodic"):
            open_ = name == "open"
            with Engine() as e:
                e.commands(box(data, rows=rows, xf=xf, xhi=xf + 0.04, periodic=not open_) + rest(open_, xsink=xf))
                e.command(f"thermo {steps}")
                e.command("run 0")
                e.command("run 20 pre no post no")
                t0 = time.process_time()
                e.command(f"run {steps} pre no post no")
                out[name] = max(out[name], steps / (time.process_time() - t0))
                if open_:
                    out["released"] = e.lmp.extract_fix("in", 0, 1, 0)
                    out["deleted"] = e.lmp.extract_fix("out", 0, 1, 0)
    return out


if __name__ == "__main__":
    if sys.argv[1] == "bench":
        r = bench("bench.data", int(sys.argv[2]) if len(sys.argv) > 2 else 2000)
        if is_root():
            print(r, "overhead", r["periodic"] / r["open"] - 1.0)
    else:
        run_mpi(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 600)
