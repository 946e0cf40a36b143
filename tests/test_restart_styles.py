"""Checkpoint and resume (write_restart, then read_restart and the same deck in a fresh LAMMPS instance): what
LAMMPS' restart file keeps, and that a run resumed from it continues the uninterrupted run to round-off with the
restart hooks of the lmpsed plugin (fix restart/forces, fix sph/xsph, fix sph/shift; src_plugins/*.md "Restart"),
where without them it differs by the set-up's re-evaluation.

Each case (tests/_restart_common.py) is a small 2D system run as lmpsed's runner runs chunks: `run 0`, then
`run N pre no post no`, `write_restart F noinit`, `run N pre no post no` (the uninterrupted run), against
read_restart F + the same deck + `run 0` + `run N pre no post no` (the resumed run). The control resumes with the
stateful fix of the case renamed, so that LAMMPS hands it nothing from the restart file: what happens without its
restart hooks. Measured (largest difference of x, v, rho, omega relative to its largest magnitude, 22 Jul 2025
wheel, one rank; 2N steps):

    case     with hooks   control (v)   what the control lacks
    sph      1.5e-14      6.7e-6        f, drho, desph of the last step (fix restart/forces)
    xsph     2.6e-16      1.7e-8        Delta u of the last step (fix sph/xsph)
    shift    1.3e-14      1.4e-7        dr of the last step (fix sph/shift)
    dem      0 (bitwise)  7.2e-6        f, torque (fix restart/forces); contact history: LAMMPS' own
    slide    0 (bitwise)  4.9e-8        f, torque; every pair and wall contact sliding at the Coulomb limit
    mlj      2e-17        3.2e-2        f, torque, drho (MLJ friction/damping, kpress wall, delta-SPH, Shepard)
    moving   1.8e-14      8.3e-6        f, drho (fix move + sph/moving noslip viscous + sph/noslip + sph/split)

Without a restart the hooks change nothing (bitwise, below and in the styles' own tests).
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import _restart_common as rc
from lmpsed.engine import Engine, LammpsError

HERE = Path(__file__).resolve().parent
STEPS = {"dem": 500}          # 2 x 500 steps: the pile has settled into contacts (omega != 0)
TOL = 1e-12                   # resumed vs uninterrupted, relative: round-off (measured <= 1.5e-14)
CONTROL_MIN = 1e-9            # control vs uninterrupted, v relative: the smallest measured is 1.7e-8 (xsph)
MLJ_TOL = 1e-7                # the grain case after a reordering of the atoms (measured <= 1.5e-9, omega)


def steps(name):
    return STEPS.get(name, 200)


def worst(d):
    return max(d.values())


def test_restart_file_keeps_the_state_but_not_the_last_forces(tmp_path):
    # atom_style hybrid sphere sph: x, v, rho, esph, cv, vest, omega, radius, rmass come back bitwise; f, torque,
    # drho and desph are not in the file (a file written after changing them is the same file, byte for byte)
    kept = ["x", "v", "rho", "esph", "cv", "vest", "omega", "radius", "rmass"]
    lost = ["f", "torque", "drho", "desph"]
    rng = np.random.default_rng(7)
    ref = {}
    with Engine() as e:
        e.commands("""
units si
dimension 2
atom_style hybrid sphere sph
atom_modify map array
boundary f f p
region box block 0 1 0 1 -0.1 0.1
create_box 1 box
create_atoms 1 random 20 7 NULL
mass 1 1.0
""")
        n = e.lmp.extract_global("nlocal")

        def fill(names):
            for k in names:
                a = e.lmp.numpy.extract_atom(k)
                vals = rng.uniform(0.1, 0.9, size=np.shape(a[:n]))
                if k == "x":
                    vals[:, 2] = 0.0
                a[:n] = vals
                ref[k] = vals

        fill(kept + lost)
        e.command(f"write_restart {tmp_path / 'a.rst'} noinit")
        fill(lost)
        e.command(f"write_restart {tmp_path / 'b.rst'} noinit")
        in_b = {k: ref[k].copy() for k in kept}
        fill(["rho"])
        e.command(f"write_restart {tmp_path / 'c.rst'} noinit")
    read = lambda name: (tmp_path / name).read_bytes()  # noqa: E731
    assert read("a.rst") == read("b.rst") and read("b.rst") != read("c.rst")
    with Engine() as e:
        e.command(f"read_restart {tmp_path / 'b.rst'}")
        n = e.lmp.extract_global("nlocal")
        back = {k for k in kept if np.array_equal(np.array(e.lmp.numpy.extract_atom(k)[:n]), in_b[k])}
    assert back == set(kept)


def test_plain_lammps_resume_is_the_uninterrupted_run_with_a_set_up_at_the_checkpoint(tmp_path):
    f = tmp_path / "r.rst"
    mid, a = rc.uninterrupted("sph", 200, f)
    # fix restart/forces changes nothing in a run without a restart (its per-step pre_force is empty)
    _, rest = rc.case("sph")
    _, plain = rc.uninterrupted("sph", 200, rest=rest.replace("fix carry all restart/forces", ""))
    assert all(np.array_equal(a[k], plain[k]) for k in a)
    # LAMMPS restores what it stores exactly: without fix restart/forces the resume is, bitwise, the uninterrupted
    # run with one more set-up (`run 0 post no`) at the checkpoint, which re-evaluates the forces with fix sph's
    # vest = v instead of the last step's extrapolated velocity ...
    b = rc.resumed("sph", f, 200, ctrl=True)
    _, s = rc.uninterrupted("sph", 200, tmp_path / "s.rst", setup_at_checkpoint=True)
    assert all(np.array_equal(b[k], s[k]) for k in b)
    # ... which is not the uninterrupted run
    assert rc.rel_diff(a, b)["v"] > 1e-6
    assert rc.rel_diff(a, mid)["x"] > 1e-2          # (the water block has collapsed in between)


@pytest.mark.parametrize("name", ["sph", "xsph", "shift", "dem", "slide", "mlj", "moving"])
def test_resume_continues_the_uninterrupted_run(name, tmp_path):
    f = tmp_path / f"{name}.rst"
    n = steps(name)
    mid, a = rc.uninterrupted(name, n, f)
    b, used = rc.resumed(name, f, n, setup_scalar=True)
    c = rc.resumed(name, f, n, ctrl=True)
    assert used == 1.0                              # fix restart/forces put the saved forces back
    with_hooks, control = rc.rel_diff(a, b), rc.rel_diff(a, c)
    assert worst(with_hooks) <= TOL, (with_hooks, control)
    assert control["v"] >= CONTROL_MIN, (with_hooks, control)
    assert control["v"] >= 1e4 * worst(with_hooks)
    assert rc.rel_diff(a, mid)["v"] > 1e-2          # the system moves between the checkpoint and the end


def test_restart_forces_order_is_checked(tmp_path):
    # a force fix defined after fix restart/forces would add its set-up force on top of the restored one: refused
    # on a resume, a warning otherwise
    f = tmp_path / "r.rst"
    _, rest = rc.case("sph")
    grav = f"fix grav fluid gravity {rc.G} vector 0 -1 0\n"
    bad = rest.replace(grav, "").replace("fix carry all restart/forces", "fix carry all restart/forces\n" + grav)
    rc.uninterrupted("sph", 20, f, rest=bad)
    with pytest.raises(LammpsError, match="grav.*adds forces at set-up"):
        rc.resumed("sph", f, 20, rest=bad)


def test_restart_written_after_an_init_is_not_used(tmp_path):
    # write_restart without noinit runs init() and migrates atoms before writing, so that the last step's values
    # no longer belong to the atoms they would be packed with: the fixes mark them invalid and the resume
    # re-evaluates (the control's result)
    f = tmp_path / "r.rst"
    rc.uninterrupted("both", 100, f, write="")
    b, used = rc.resumed("both", f, 100, setup_scalar=True)
    c, used_c = rc.resumed("both", f, 100, ctrl=True, setup_scalar=True)
    assert used == 0.0 and used_c == 0.0
    assert all(np.array_equal(b[k], c[k]) for k in b)


def test_balance_before_the_fixes_drops_their_restart_data(tmp_path):
    # balance (as lmpsed's decks issue it, between the pair styles and the fixes) runs an init, at which LAMMPS
    # discards the restart data of every fix not yet defined: LAMMPS' own (here the wall contact history of fix
    # wall/gran/region) as the plugin's. Issued after the fixes it is harmless.
    f = tmp_path / "r.rst"
    _, a = rc.uninterrupted("mlj", 200, f)
    bal = "balance 1.0 shift x 20 1.01"
    _, rest = rc.case("mlj")
    lines = rest.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("fix "))
    log = tmp_path / "log.lammps"
    with Engine(log=log) as e:
        e.command(f"read_restart {f}")
        e.commands(lines[:k] + [bal] + lines[k:])
        e.command("run 0")
        assert e.lmp.extract_fix("carry", 0, 0) == 0.0
    text = log.read_text()
    unused = text[text.index("Unused restart file peratom fix info"):]
    assert "fix ID: gbed" in unused and "fix ID: carry" in unused
    # (the balance reorders the atoms, and the grains' friction and contacts amplify the changed summation order:
    # 1.5e-9 for omega, 6e-11 for v, as on two ranks)
    b, used = rc.resumed("mlj", f, 200, setup_scalar=True, after=bal)
    assert used == 1.0 and worst(rc.rel_diff(a, b)) <= MLJ_TOL


def run_resume_mpi(name, restart, out, ctrl, n, after=""):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    mpirun = Path(sys.executable).parent / "mpirun"
    cmd = [str(mpirun), "-np", "2", sys.executable, str(HERE / "_restart_common.py"), name, str(restart), str(out),
           "control" if ctrl else "-", str(n), "", after]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=HERE)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return dict(np.load(out))


@pytest.mark.mpi
@pytest.mark.parametrize("name, tol, control_min", [("both", TOL, CONTROL_MIN), ("mlj", MLJ_TOL, 1e-3)])
def test_resume_on_two_ranks(name, tol, control_min, tmp_path):
    # written on one rank, resumed on two (with a balance after the fixes, which migrates atoms and their saved
    # values): the uninterrupted one-rank run to round-off. Measured: both (xsph + shift) 3e-16 / 2.7e-14 /
    # 1.1e-15 (x / v / rho), control 1.4e-7 (v); mlj: 4.9e-12 / 5.2e-11 / 3.2e-13 / 1.2e-9 (omega: the grains'
    # friction and contacts amplify the partition's round-off), control 3.2e-2 (v)
    f = tmp_path / f"{name}.rst"
    n = steps(name)
    _, a = rc.uninterrupted(name, n, f)
    bal = "balance 1.0 shift x 20 1.01"
    b = run_resume_mpi(name, f, tmp_path / "b.npz", False, n, bal)
    c = run_resume_mpi(name, f, tmp_path / "c.npz", True, n, bal)
    with_hooks, control = rc.rel_diff(a, b), rc.rel_diff(a, c)
    assert worst(with_hooks) <= tol, (with_hooks, control)
    assert control["v"] >= control_min, (with_hooks, control)
