"""fix sph/inflow and fix sph/outflow (open boundaries of weakly compressible SPH): a 2D channel periodic in y,
an inlet buffer of 4 layers at the left (ds = 0.01 m, u = 0.5 m/s along x), a water block, a sink at the right
end (tests/_open_boundaries_script.py). Checked: the particle balance N_fluid(t) = N_fluid(0) + released -
deleted, total = fluid + buffer; the released count against the analytic inflow u t / ds per row (uniform and with
a velocity profile); the smallest pair distance; 1 vs 2 ranks (two decompositions); an atom lost elsewhere still
stops the run with LAMMPS' "Lost atoms" error; a run resumed from a restart file continues the uninterrupted one.

Measured (22 Jul 2025 wheel): uniform stream bitwise uniform (v, rho exact, smallest distance ds to 1e-15),
released = 10 rows x 10 crossings after 0.2 s; 1 vs 2 ranks after 600 steps (both decompositions): same counts and
IDs, x 4e-16 m, v 2e-14 m/s, rho 3e-12 kg/m^3; resumed vs uninterrupted (2 x 150 and 2 x 151 steps, with fix
restart/forces): same counts, x, rho bitwise, v 6e-18 m/s.
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import _open_boundaries_script as ob
from lmpsed.engine import Engine, LammpsError

HERE = Path(__file__).resolve().parent
MPIRUN = Path(sys.executable).parent / "mpirun"
ROWS = 10
W = ROWS * ob.DS
N0_FLUID, N_BUF = 300, 40


def crossings(t, u=ob.U):
    """rows' buffer atoms past the plane x = 0 at time t (first atom of a row at x = -0.005, spacing ds)."""
    s = u * t - 0.5 * ob.DS
    return np.where(s >= 0, np.floor(s / ob.DS + 1e-9) + 1, 0)


def check_balance(c):
    released, mrel, nbuf, deleted, mdel, natoms, nfluid, nbuf_grp = c
    assert nfluid == N0_FLUID + released - deleted                          # (a) exact particle balance
    assert natoms == nfluid + nbuf and nbuf == nbuf_grp == N_BUF            # total = fluid + buffer
    assert mrel == pytest.approx(released * ob.MASS, rel=1e-12)             # mass = per-type mass x count
    assert mdel == pytest.approx(deleted * ob.MASS, rel=1e-12)


def run_stream(tmp_path, vfluid, steps, chunk):
    hist = []
    with Engine() as e:
        e.commands(ob.box(tmp_path / "c.data", vfluid=vfluid) + ob.rest())
        e.command("run 0")
        check_balance(ob.counters(e))
        for k in range(steps // chunk):
            e.command(f"run {chunk} pre no post no")
            c, s = ob.counters(e), ob.state(e)
            check_balance(c)
            hist.append((e.lmp.extract_global("ntimestep"), c, ob.min_distance(s[:, 2:4], W), s))
    return hist


def test_uniform_stream(tmp_path):
    # a uniform stream at rho0 has no pressure and no viscous force: it must stay exactly uniform, the buffer a
    # lattice, the released count the analytic inflow
    hist = run_stream(tmp_path, ob.U, 1000, 50)
    for step, c, dmin, s in hist:
        t = step * ob.DT
        # (b) one row-crossing: a crossing at step n is released at step n + 1
        assert ROWS * crossings(t - ob.DT) <= c[0] <= ROWS * crossings(t)
        assert dmin == pytest.approx(ob.DS, abs=1e-12)                      # (c) no atom on another
        np.testing.assert_array_equal(s[:, 4], ob.U)                        # v and rho untouched
        np.testing.assert_array_equal(s[:, 5], 0.0)
        np.testing.assert_array_equal(s[:, 6], ob.RHO0)
        buf = s[s[:, 1] == 2]
        # in the slab, or at most one step past the plane (released at the next step)
        assert len(buf) == N_BUF and buf[:, 2].min() >= -ob.L and buf[:, 2].max() < ob.U * ob.DT
        # the buffer stays a lattice of spacing ds: 4 distinct x (one per layer), 10 distinct y
        assert len(np.unique(np.round(buf[:, 2], 9))) == ob.LAYERS
        assert len(np.unique(np.round(buf[:, 3], 9))) == ROWS
    assert hist[-1][1][0] == 100 and hist[-1][1][3] == 100                  # 0.2 s: 10 rows x 10 crossings


def test_compressed_stream(tmp_path):
    # the water block at 0.45 m/s, fed at 0.5 m/s: a compression wave, atoms move relative to each other
    hist = run_stream(tmp_path, 0.45, 1000, 25)
    dmins = [h[2] for h in hist]
    assert min(dmins) >= 0.5 * ob.DS                                        # (c)
    s = hist[-1][3]
    assert np.abs(s[s[:, 1] == 1, 4] - ob.U).max() > 1e-3                   # the fluid is not a rigid stream
    assert np.abs(s[:, 6] - ob.RHO0).max() > 0.5
    for step, c, _, _ in hist:
        t = step * ob.DT
        assert ROWS * crossings(t - ob.DT) <= c[0] <= ROWS * crossings(t)
    assert hist[-1][1][3] > 0


def test_velocity_profile(tmp_path):
    # u = (0.5, 0, 0) s(y), s linear from 0.5 at y = 0 to 1.5 at y = 0.1: the rows cross at their own rates
    prof = "profile y 2 0.0 0.5 0.1 1.5"
    s_of = lambda y: 0.5 + 10.0 * y                                          # noqa: E731
    deck_rest = ob.rest().replace("release 1 fluid", f"{prof} release 1 fluid")
    with Engine() as e:
        e.commands(ob.box(tmp_path / "p.data") + deck_rest)
        e.command("run 0")
        for _ in range(6):
            e.command("run 50 pre no post no")
            st = ob.state(e)
            buf = st[st[:, 1] == 2]
            np.testing.assert_allclose(buf[:, 4], ob.U * s_of(buf[:, 3]), rtol=1e-12)
            t = e.lmp.extract_global("ntimestep") * ob.DT
            ys = (np.arange(ROWS) + 0.5) * ob.DS
            lo = crossings(t - ob.DT, ob.U * s_of(ys)).sum()
            hi = crossings(t, ob.U * s_of(ys)).sum()
            c = ob.counters(e)
            assert lo <= c[0] <= hi
            assert ob.min_distance(st[:, 2:4], W) >= 0.5 * ob.DS
            assert len(buf) == N_BUF
        assert c[0] > 20


def test_bad_input(tmp_path):
    with Engine() as e:
        e.commands(ob.box(tmp_path / "b.data"))
        e.commands("group fluid type 1\ngroup buffer type 2")
        for bad, msg in [("fix in buffer sph/inflow 1 axis x plane 0 length 0.04 velocity 0.5 0 0", "required"),
                         ("fix in buffer sph/inflow 1 axis x plane 0 length 0.04 velocity 0.5 0 0 "
                          "profile x 1 0 1 release 1 fluid", "transverse"),
                         ("fix in buffer sph/inflow 1 axis x plane 0 length 0.04 velocity -0.5 0 0 release 1 fluid",
                          "direction"),
                         ("fix in all sph/inflow 1 axis x plane 0 length 0.04 velocity 0.5 0 0 release 1 fluid",
                          "buffer"),
                         ("fix out fluid sph/outflow region nowhere", "does not exist")]:
            with pytest.raises(LammpsError, match=msg):
                e.command(bad)


def test_atom_lost_elsewhere_still_errors(tmp_path):
    # the sink covers only the upper half of the outlet: the lower half leaks out of the non-periodic box at
    # x = 0.31. LAMMPS' own lost-atom check (thermo_modify lost error) must still stop the run.
    def deck(sink_ylo):
        return ob.box(tmp_path / "l.data", xhi=0.31) + ob.rest(sink_ylo=sink_ylo)
    with Engine() as e:
        e.commands(deck(0.05))
        e.command("run 0")
        with pytest.raises(LammpsError, match="Lost atoms"):
            e.command("run 400 pre no post no")
    with Engine() as e:                                                     # control: the full sink, no loss
        e.commands(deck(None))
        e.command("run 0")
        e.command("run 400 pre no post no")
        check_balance(ob.counters(e))
        assert ob.counters(e)[3] > 0


@pytest.mark.parametrize("n", [150, 151])
def test_restart_continues_the_uninterrupted_run(tmp_path, n):
    # one of n = 150, 151 writes the restart file on the step a buffer atom crossed (its release pending)
    f = tmp_path / "r.rst"
    with Engine() as e:
        e.commands(ob.box(tmp_path / "r.data", vfluid=0.45) + ob.rest())
        e.command("run 0")
        e.command(f"run {n} pre no post no")
        mid, st = ob.counters(e), ob.state(e)
        # n = 151: a buffer atom is past the plane at the checkpoint, its release is pending (measured)
        assert (st[st[:, 1] == 2, 2].max() >= 0.0) == (n == 151)
        e.command(f"write_restart {f} noinit")
        e.command(f"run {n} pre no post no")
        a_c, a_s = ob.counters(e), ob.state(e)
    with Engine() as e:
        e.command(f"read_restart {f}")
        e.commands(ob.rest())
        e.command("run 0")
        assert np.array_equal(ob.counters(e), mid)                          # the counters come back
        e.command(f"run {n} pre no post no")
        b_c, b_s = ob.counters(e), ob.state(e)
    assert mid[0] > 0 and a_c[0] > mid[0] and a_c[3] > mid[3]
    np.testing.assert_array_equal(a_c, b_c)                                 # same released, deleted counts
    assert np.array_equal(a_s[:, :2], b_s[:, :2])                           # same IDs, same types
    for k, scale in ((2, 1.0), (3, 1.0), (4, ob.U), (5, ob.U), (6, ob.RHO0)):
        assert np.abs(a_s[:, k] - b_s[:, k]).max() <= 1e-12 * scale, k


def run_script(np_, out):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [str(MPIRUN), "-np", str(np_), sys.executable, str(HERE / "_open_boundaries_script.py"), str(out), "600"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=HERE)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return dict(np.load(out))


@pytest.mark.mpi
def test_one_and_two_ranks_agree(tmp_path):
    r1 = run_script(1, tmp_path / "np1.npz")
    r2 = run_script(2, tmp_path / "np2.npz")
    for lay in ("px", "py"):                     # processors 2 1 1 (buffer and sink on different ranks), 1 2 1
        assert r2[f"{lay}_nlocal"].min() > 100                              # both ranks own many atoms
        c1, c2 = r1[f"{lay}_c"], r2[f"{lay}_c"]
        assert c1[0] > 0 and c1[3] > 0
        np.testing.assert_array_equal(c1, c2)                               # same released, deleted counts
        s1, s2 = r1[f"{lay}_s"], r2[f"{lay}_s"]
        assert np.array_equal(s1[:, :2], s2[:, :2])                         # the same IDs for the new atoms
        assert np.abs(s1[:, 2:4] - s2[:, 2:4]).max() <= 1e-12
        assert np.abs(s1[:, 4:6] - s2[:, 4:6]).max() <= 1e-10
        assert np.abs(s1[:, 6] - s2[:, 6]).max() <= 1e-12 * ob.RHO0
