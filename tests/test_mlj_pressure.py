"""pair mlj/pressure (thesis section 5.5): the MLJ fluid-grain law whose reference force follows the fluid
particle's pressure. Closed form on two particles, Newton's third law, 1 vs 2 ranks, and case A (2D, ds = 0.01)."""
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from _mlj_common import atom_vec, engine, header, sphere_force

ROOT = Path(__file__).resolve().parent.parent
MPIRUN = Path(sys.executable).parent / "mpirun"
RS, D0, DS, RHO0, C0 = 0.015, 0.015, 0.01, 998.21, 14.0
B = C0 ** 2 * RHO0 / 7


def two_particles(rho, delta, coeff_extra="", D=D0, psi=0.5, ex=1):
    e = engine()
    e.commands(header(ntypes=2, box=(-1, 1, -1, 1, -1, 1)))
    e.lmp.create_atoms(2, [1, 2], [2, 1], [0.0, 0.0, 0.0, RS + delta, 0.0, 0.0], None)
    e.commands(f"""
set type 2 diameter {2 * RS}
set type 1 diameter 0
set type 1 mass 0.1
set atom 2 sph/rho {rho!r}
pair_style mlj/pressure
pair_coeff * * {psi} {D0} {D} {DS} {ex} {RHO0} {C0} {coeff_extra}
fix n all nve
run 0
""")
    f = atom_vec(e, "f")
    e.close()
    return f


def expected(rho, delta, psi=0.5, D=D0, fmin=0.0, ex=1):
    p = B * ((rho / RHO0) ** 7 - 1)
    F = max(p * DS ** ex, fmin)
    return F * sphere_force(delta, 1.0, D0, D, RS) / sphere_force(psi * D0, 1.0, D0, D, RS)


@pytest.mark.parametrize("rho,delta,D", [(1001.0, 0.006, D0), (1003.5, 0.0025, D0), (1001.0, 0.006, 0.03),
                                         (1002.0, 0.0075, D0)])
def test_force_follows_tait_pressure(rho, delta, D):
    f = two_particles(rho, delta, D=D)
    ref = expected(rho, delta, D=D)
    assert ref > 0
    assert f[1][0] == pytest.approx(ref, rel=1e-10)        # fluid pushed away from the grain (+x)
    assert np.allclose(f[0], -f[1], rtol=0, atol=1e-14 * abs(ref))   # Newton's third law
    assert abs(f[1][1]) + abs(f[1][2]) == 0.0


def test_equilibrium_gap_gives_pressure_force():
    """At delta = psi_eq d_w0 the law transmits exactly p ds^(dim-1), at any pressure (any depth)."""
    for rho in (1000.5, 1002.0, 1010.0):
        p = B * ((rho / RHO0) ** 7 - 1)
        f = two_particles(rho, 0.5 * D0)
        assert f[1][0] == pytest.approx(p * DS, rel=1e-10)
    f = two_particles(1002.0, 0.4 * D0, psi=0.4, ex=2)     # 3D area ds^2
    assert f[1][0] == pytest.approx(B * ((1002.0 / RHO0) ** 7 - 1) * DS ** 2, rel=1e-10)


def test_floor_and_tension():
    # rho < rho0: negative pressure; the floor keeps a repulsion
    f = two_particles(995.0, 0.004, "floor 0.3")
    assert f[1][0] == pytest.approx(expected(995.0, 0.004, fmin=0.3), rel=1e-10)
    f = two_particles(995.0, 0.004)
    assert f[1][0] == 0.0


def test_hydrostatic_source():
    """source hydrostatic: p = rho0 g (level - x[axis]) at the fluid particle, independent of its rho."""
    e = engine()
    e.commands(header(ntypes=2, box=(-1, 1, -1, 1, -1, 1)))
    e.lmp.create_atoms(2, [1, 2], [2, 1], [0.0, 0.0, 0.0, 0.0, 0.0, -(RS + 0.005)], None)
    e.commands(f"""
set type 2 diameter {2 * RS}
set type 1 diameter 0
set atom 2 sph/rho 1200
pair_style mlj/pressure
pair_coeff * * 0.5 {D0} {D0} {DS} 1 {RHO0} {C0} source hydrostatic z 0.1 9.81
run 0
""")
    f = atom_vec(e, "f")
    e.close()
    p = RHO0 * 9.81 * (0.1 + RS + 0.005)
    ref = p * DS * sphere_force(0.005, 1, D0, D0, RS) / sphere_force(0.5 * D0, 1, D0, D0, RS)
    assert f[1][2] == pytest.approx(-ref, rel=1e-10)
    assert f[0][2] == pytest.approx(ref, rel=1e-10)


MPI_SCRIPT = textwrap.dedent('''
    import sys
    import numpy as np
    from lmpsed.engine import Engine, is_root
    RS, D0 = 0.05, 0.03
    rng = np.random.default_rng(7)
    grains = np.array([[0.0, 0.0, 0.1], [0.02, 0.11, 0.22], [0.49, 0.0, 0.15]])
    pts = []
    for c in grains:
        d = rng.normal(size=(100, 3)); d /= np.linalg.norm(d, axis=1)[:, None]
        pts.append(c + d * (RS + rng.uniform(0.002, D0, size=(100, 1))))
    fl = np.vstack(pts); fl[:, 0] = (fl[:, 0] + 0.5) % 1.0 - 0.5
    x = np.vstack([grains, fl]); n = len(x)
    rho = 998.21 * (1 + rng.uniform(0.0, 0.002, n))
    res = {}
    for newton in ("on", "off"):
        e = Engine()
        e.commands(f"""
    units si
    dimension 3
    newton {newton}
    boundary p p f
    atom_style hybrid sphere sph
    atom_modify map array
    comm_modify vel yes
    processors * 1 1
    region box block -0.5 0.5 -0.25 0.25 0 0.5
    create_box 2 box
    mass * 1.0
    neighbor 0.01 bin
    """)
        e.lmp.create_atoms(n, list(range(1, n + 1)), [2] * 3 + [1] * (n - 3), x.ravel().tolist(), None)
        e.commands("set type 2 diameter 0.1\\nset type 2 density 2650\\nset type 1 diameter 0\\nset type 1 mass 1e-3")
        for i in range(n):
            e.command(f"set atom {i + 1} sph/rho {float(rho[i])!r}")
        e.commands("""
    pair_style mlj/pressure
    pair_coeff * * 0.5 0.03 0.03 0.01 2 998.21 14 friction 0.4 20 damping 0.05 floor 0.01
    group grain type 2
    group fluid type 1
    fix ig grain nve/sphere
    fix if fluid nve
    timestep 1e-4
    thermo_style custom step pe
    run 0
    """)
        res[newton + "_nlocal"] = np.array(e.comm.allgather(e.lmp.extract_global("nlocal")))
        res[newton + "_f0"] = np.array(e.lmp.gather_atoms("f", 1, 3)).reshape(n, 3)
        res[newton + "_pe0"] = e.thermo("pe")
        e.command("run 200")
        res[newton + "_x1"] = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(n, 3)
        res[newton + "_f1"] = np.array(e.lmp.gather_atoms("f", 1, 3)).reshape(n, 3)
        e.close()
    if is_root():
        np.savez(sys.argv[1], **res)
''')


def run_mpi(np_, tmp_path):
    script = tmp_path / "mlj_pressure_mpi.py"
    script.write_text(MPI_SCRIPT)
    out = tmp_path / f"np{np_}.npz"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run([str(MPIRUN), "-np", str(np_), sys.executable, str(script), str(out)],
                          capture_output=True, text=True, timeout=120, env=env, cwd=Path(__file__).parent)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return dict(np.load(out))


@pytest.mark.mpi
def test_1_and_2_ranks_newton_on_off(tmp_path):
    r1, r2 = run_mpi(1, tmp_path), run_mpi(2, tmp_path)
    assert r2["on_nlocal"].min() > 50
    ref = r1["on_f0"]
    scale = np.abs(ref).max()
    assert scale > 0
    assert np.abs(ref.sum(axis=0)).max() < 1e-12 * scale * len(ref)      # Newton's third law: no net force
    for r in (r1, r2):
        for nw in ("on", "off"):
            assert np.allclose(r[f"{nw}_f0"], ref, rtol=0, atol=1e-12 * scale)
            assert abs(r[f"{nw}_pe0"] - r1["on_pe0"]) <= 1e-12 * abs(r1["on_pe0"])
            assert np.allclose(r[f"{nw}_x1"], r1["on_x1"], rtol=0, atol=1e-11)
            assert np.allclose(r[f"{nw}_f1"], r1["on_f1"], rtol=0, atol=1e-9 * scale)


def test_case_a_2d_ds001_pressure_hydrostatic(tmp_path):
    """Case A 2D, rho_s = 2800, ds = 0.01, psi_eq = 0.5, no calibration (measured: +10.6 %, std 0.016 N/m)."""
    case = ROOT / "cases" / "buoyancy" / "A2d_rho2800_ds0.01.toml"
    cmd = [str(Path(sys.executable).parent / "lmpsed"), "run", str(case), "--out", str(tmp_path / "run"),
           "--set", "coupling.reference_force=pressure_hydrostatic", "--set", "coupling.psi_eq=0.5"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    res = json.loads((tmp_path / "run" / "results.json").read_text())
    assert "mlj/pressure" in (tmp_path / "run" / "in.lmpsed").read_text()
    m = res["metrics"]
    assert abs(m["error_pct"]) <= 12.0
    assert m["load_cell_force_std"] < 0.01 * abs(m["submerged_weight_exact"])   # a still tank
