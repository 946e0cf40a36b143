"""fix flow/drive (src_plugins/fix_flow_drive.md): a uniform body acceleration a(t) along one axis, set every step
by a PI controller (time constant T) that holds the group's bulk velocity at a target U.

* point masses with linear drag (fix viscous): U_b follows the continuous closed loop, reaches U within 0.1 % by
  10 T and a settles at the analytic drag gamma U / m;
* a 2D periodic SPH channel (sph/taitwater/morris, fixed sph/stationary walls): U_b reaches U, the steady a obeys
  the viscous momentum balance of the profile (curvature -a/nu), and its Poiseuille relation a = 12 nu U / H^2
  with the nominal width H = the fluid's rows x ds (measured: 0.836 of it, the slip of the wall particles);
* a run resumed from a restart file continues the controller exactly (with fix restart/forces);
* 1 and 2 ranks give the same a(t).

Also a script for ``mpirun``: ``python test_flow_drive.py OUT.npz`` runs the channel on the ranks it runs on and
saves a(t) (rank 0).
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lmpsed.engine import Engine, LammpsError, is_root

HERE = Path(__file__).resolve()
MPIRUN = Path(sys.executable).parent / "mpirun"

# ---------------------------------------------------------------------------------------------------------
# point masses with linear drag: plant dU/dt = a - (gamma/m) U
# ---------------------------------------------------------------------------------------------------------
PM_T, PM_U, PM_GAMMA, PM_M, PM_DT = 0.1, 0.5, 0.5, 2.0, 1e-3


def points(extra=""):
    return f"""
units si
dimension 2
atom_style atomic
boundary p p p
region box block 0 1 0 1 -0.01 0.01
create_box 1 box
create_atoms 1 random 50 4 NULL
mass 1 {PM_M}
velocity all create 1.0 5 dist gaussian
timestep {PM_DT}
fix int all nve
fix drag all viscous {PM_GAMMA}
fix drive all flow/drive axis x target {PM_U} time {PM_T} {extra}
fix 2d all enforce2d
"""


def record(e, nsteps, every=1, fix="drive"):
    """[a, U_b, I, U] after every `every` steps."""
    out = []
    for _ in range(nsteps // every):
        e.command(f"run {every} pre no post no")
        out.append([e.lmp.extract_fix(fix, 0, 1, k) for k in range(4)])
    return np.array(out)


def closed_loop(t, k, T, U, a0=0.0):
    """U_b(t), a(t) of the continuous loop dU/dt = a - k U, a = 2 (U - U_b)/T + I, dI/dt = (U - U_b)/T^2, from
    U_b = 0, I = a0."""
    A = np.array([[-2.0 / T - k, 1.0], [-1.0 / T**2, 0.0]])
    b = np.array([2.0 * U / T, U / T**2])
    xs = -np.linalg.solve(A, b)                   # steady state (U, k U)
    w, V = np.linalg.eig(A)
    c = np.linalg.solve(V, np.array([0.0, a0]) - xs)
    x = (V[None, :, :] * (c[None, None, :] * np.exp(w[None, None, :] * t[:, None, None]))).sum(-1).real + xs
    ub, integral = x[:, 0], x[:, 1]
    return ub, 2.0 * (U - ub) / T + integral


def test_point_masses_reach_the_target_and_the_analytic_drag():
    with Engine() as e:
        e.commands(points())
        e.command("run 0")
        assert e.lmp.extract_fix("drive", 0, 0, 0) == 0.0          # a0 at the set-up, no controller step
        assert abs(e.lmp.extract_fix("drive", 0, 1, 1)) < 1e-12    # velocity create: no net momentum
        r = record(e, int(round(20 * PM_T / PM_DT)))
    t = (np.arange(len(r)) + 1) * PM_DT
    a, ub = r[:, 0], r[:, 1]
    k = PM_GAMMA / PM_M
    assert np.all(r[:, 3] == PM_U)
    # the discrete loop follows the continuous one one step late (the set-up applies a0 and U_b is measured from
    # the half-step velocities): O(dt/T) apart, measured 5.5e-3 of U, 5.0e-3 of max |a|
    ub_c, a_c = closed_loop(t - PM_DT, k, PM_T, PM_U)
    assert np.abs(ub - ub_c).max() < 1e-2 * PM_U
    assert np.abs(a - a_c).max() < 1e-2 * np.abs(a_c).max()
    # within 0.1 % of U from 10 T on (measured 5.0e-4), a = the drag per unit mass within 0.5 % at 20 T (4e-6)
    late = t >= 10 * PM_T
    assert np.abs(ub[late] / PM_U - 1).max() < 1e-3
    assert abs(a[-1] / (k * PM_U) - 1) < 5e-3
    assert abs(r[-1, 2] / (k * PM_U) - 1) < 5e-3                  # I carries the drag
    assert ub.max() > 1.05 * PM_U                                  # the proportional kick overshoots (12.7 % here)


def test_start_value_and_bad_input():
    with Engine() as e:
        e.commands(points("start 0.125"))
        e.command("run 0")
        assert e.lmp.extract_fix("drive", 0, 0, 0) == 0.125
        assert e.lmp.extract_fix("drive", 0, 1, 2) == 0.125       # I starts at a0
        r = record(e, 100)
    t = (np.arange(len(r)) + 1) * PM_DT
    ub_c, _ = closed_loop(t - PM_DT, PM_GAMMA / PM_M, PM_T, PM_U, a0=0.125)
    assert np.abs(r[:, 1] - ub_c).max() < 1e-2 * PM_U
    for bad, msg in [("axis q target 1", "axis must be"), ("axis z target 1", "axis z in a 2D"),
                     ("axis x", "Illegal"), ("axis x target 1 time 0", "must be > 0"),
                     ("axis x target 1 foo 2", "unknown keyword")]:
        with Engine() as e:
            e.commands(points().split("fix drive")[0])
            with pytest.raises(LammpsError, match=msg):
                e.command(f"fix drive all flow/drive {bad}")
    with Engine() as e:
        e.commands(points().replace("units si", "units lj").split("fix drive")[0])
        with pytest.raises(LammpsError, match="time T is required"):
            e.command("fix drive all flow/drive axis x target 1")


# ---------------------------------------------------------------------------------------------------------
# 2D periodic SPH channel: walls of 3 rows of fixed particles at y < 0 and y > H
# ---------------------------------------------------------------------------------------------------------
DS, RHO0, MU = 0.001, 1000.0, 1.0
NY, NX = 20, 10
H, L = NY * DS, NX * DS            # H: nominal width = fluid rows x ds (midway between fluid and wall rows)
NU = MU / RHO0
CH_U, CH_T, CH_DT = 0.02, 0.02, 5e-5
C0 = 10 * 1.5 * CH_U               # 10 x the centre-line velocity


def channel_box(procs=""):
    return f"""
units si
dimension 2
atom_style sph
atom_modify map array
comm_modify vel yes
boundary p f p
{procs}
region box block 0 {L} {-4 * DS} {H + 4 * DS} -0.0005 0.0005
create_box 2 box
lattice sq {DS} origin 0.5 0.5 0.0
region fluid block 0 {L} 0 {H} INF INF units box
region wlo block 0 {L} {-3 * DS} 0 INF INF units box
region whi block 0 {L} {H} {H + 3 * DS} INF INF units box
create_atoms 1 region fluid
create_atoms 2 region wlo
create_atoms 2 region whi
set group all sph/rho {RHO0}
"""


def channel_rest(drive="drive"):
    return f"""
group fluid type 1
group wall type 2
mass * {RHO0 * DS * DS}
pair_style sph/taitwater/morris
pair_coeff * * {RHO0} {C0} {MU} {3 * DS}
neighbor {0.3 * DS} bin
neigh_modify delay 0 every 1 check yes
timestep {CH_DT}
fix int fluid sph
fix wal wall sph/stationary
fix {drive} fluid flow/drive axis x target {CH_U} time {CH_T}
fix 2d all enforce2d
fix carry all restart/forces
"""


def test_sph_channel_reaches_the_target_and_the_viscous_balance():
    with Engine() as e:
        e.commands(channel_box() + channel_rest())
        e.command("run 0")
        r = record(e, int(round(0.4 / CH_DT)), every=100)
        n = e.lmp.extract_global("nlocal")
        x = np.array(e.lmp.numpy.extract_atom("x")[:n])
        v = np.array(e.lmp.numpy.extract_atom("v")[:n])
        fluid = np.array(e.lmp.numpy.extract_atom("type")[:n]) == 1
    t = (np.arange(len(r)) + 1) * 100 * CH_DT
    late = t >= 0.2
    ub, a = r[late, 1], r[late, 0]
    assert np.abs(ub / CH_U - 1).max() < 1e-2                     # measured 5.6e-4
    a_ss = a.mean()
    assert np.abs(a / a_ss - 1).max() < 5e-3                       # steady (measured 1.2e-3)
    # the profile: mean u of each row; a parabola whose curvature is -a/nu (momentum balance of the bulk;
    # measured nu_eff = 1.0070 nu)
    row = np.round(x[fluid, 1] / DS - 0.5).astype(int)
    prof = np.array([v[fluid][row == j, 0].mean() for j in range(NY)])
    y = (np.arange(NY) + 0.5) * DS
    c = np.polyfit(y, prof, 2)
    assert abs(-a_ss / (2 * c[0]) / NU - 1) < 0.02
    # Poiseuille a = 12 nu U / H^2 with the nominal H = NY ds: measured a = 0.836 of it (the zero-velocity wall
    # particles let the fluid slip: the parabola's zeros lie 0.66 ds outside the fluid, H_eff = sqrt(12 nu U/a)
    # = 21.9 ds); pinned here, not a target
    ratio = a_ss / (12 * NU * CH_U / H**2)
    assert 0.80 < ratio < 0.87, ratio
    zeros = np.sort(np.roots(c).real)
    assert abs(zeros[0] / DS + 0.66) < 0.1 and abs((zeros[1] - H) / DS - 0.66) < 0.1


# ---------------------------------------------------------------------------------------------------------
# restart: write_restart F noinit after N steps, N more steps, vs read_restart F + same deck + run 0 + N steps
# ---------------------------------------------------------------------------------------------------------
N_RESTART = 400


def state(e):
    n = e.lmp.extract_global("nlocal")
    ids = np.array(e.lmp.numpy.extract_atom("id")[:n])
    o = np.argsort(ids)
    return {k: np.array(e.lmp.numpy.extract_atom(k)[:n])[o] for k in ("x", "v", "rho")}


def test_resume_continues_the_controller(tmp_path):
    f = tmp_path / "drive.rst"
    with Engine() as e:
        e.commands(channel_box() + channel_rest())
        e.command("run 0")
        e.command(f"run {N_RESTART} pre no post no")
        mid = [e.lmp.extract_fix("drive", 0, 1, k) for k in range(4)]
        e.command(f"write_restart {f} noinit")
        a = record(e, N_RESTART)
        sa = state(e)
    resumed = {}
    for name in ("drive", "other"):                   # "other": the control, no restart data for the fix
        with Engine() as e:
            e.command(f"read_restart {f}")
            e.commands(channel_rest(drive=name))
            e.command("run 0")
            if name == "drive":                       # the set-up shows the saved state, unchanged
                assert [e.lmp.extract_fix(name, 0, 1, k) for k in range(4)] == mid
            resumed[name] = (record(e, N_RESTART, fix=name), state(e))
    b, sb = resumed["drive"]
    c, _ = resumed["other"]
    assert abs(mid[1] / CH_U - 1) > 0.1               # the checkpoint is in the transient
    rel = np.abs(b[:, :3] - a[:, :3]).max(0) / np.abs(a[:, :3]).max(0)
    assert rel.max() <= 1e-12, rel                    # measured: a 1.3e-15, U_b 5.3e-16, I 0
    for k in sa:
        assert np.abs(sb[k] - sa[k]).max() <= 1e-12 * np.abs(sa[k]).max()   # measured <= 2.5e-16
    assert np.abs(c[:, 0] - a[:, 0]).max() > 1e-2 * np.abs(a[:, 0]).max()   # without the saved a, I: 0.59


# ---------------------------------------------------------------------------------------------------------
# 1 vs 2 ranks
# ---------------------------------------------------------------------------------------------------------
N_MPI = 400


def mpi_main(out):
    with Engine() as e:
        e.commands(channel_box(procs="processors 2 1 1" if e.comm.Get_size() == 2 else "") + channel_rest())
        e.command("run 0")
        r = record(e, N_MPI)
        n = e.lmp.extract_global("nlocal")
        counts = e.comm.allgather(int(sum(np.array(e.lmp.numpy.extract_atom("type")[:n]) == 1)))
    if is_root():
        np.savez(out, r=r, counts=np.array(counts))


def run_mpi(np_, out):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [str(MPIRUN), "-np", str(np_), sys.executable, str(HERE), str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=HERE.parent)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return dict(np.load(out))


@pytest.mark.mpi
def test_one_and_two_ranks_give_the_same_drive(tmp_path):
    r1 = run_mpi(1, tmp_path / "np1.npz")
    r2 = run_mpi(2, tmp_path / "np2.npz")
    assert len(r2["counts"]) == 2 and r2["counts"].min() > 50     # both ranks own fluid
    a1, a2 = r1["r"][:, 0], r2["r"][:, 0]
    # measured: a 3.2e-15, U_b 4.0e-15 of their largest values
    assert np.abs(a2 - a1).max() <= 1e-10 * np.abs(a1).max(), np.abs(a2 - a1).max() / np.abs(a1).max()
    assert np.abs(r2["r"][:, 1] - r1["r"][:, 1]).max() <= 1e-10 * np.abs(r1["r"][:, 1]).max()


if __name__ == "__main__":
    mpi_main(sys.argv[1])
