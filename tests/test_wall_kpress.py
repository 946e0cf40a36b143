"""fix wall/mlj law kpress (the SPH pressure force of the boundary-particle rows missing behind a wall, the rows at
the hydrostatic pressure of their depth, against the particle's own pressure): the closed-form force, energy and
continuity term against a numerical integration of the Lucy kernel over the rows, F = -dV/ddelta of the rows' part,
and the reason it exists: on the still tank's hydrostatic lattice it leaves every fluid
layer next to the bottom at rest, where the thesis' MLJ bottom (acting on the first layer only) leaves the second
layer falling at about 4.5 g (docs/sph.md)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from _mlj_common import atom_vec, engine, fmt, header
from conftest import ROOT

RHO0, C0, H, DS, MW, ROWS = 1000.0, 20.0, 0.03, 0.01, 1e-3, 3
G = np.array([0.0, 0.0, -9.81])
ZS = 0.1           # water surface level (m): the rows' hydrostatic pressure
B = C0 * C0 * RHO0 / 7


def lucy(r, dim):
    q = r / H
    c = 5 / math.pi if dim == 2 else 105 / (16 * math.pi)
    return c / H ** dim * (1 + 3 * q) * (1 - q) ** 3 if q < 1 else 0.0


def omega(s, dim):
    """integral of W over a plane (3D) / line (2D) at distance s."""
    if s >= H:
        return 0.0
    if dim == 3:
        return 2 * math.pi * quad(lambda r: lucy(r, 3) * r, s, H, epsabs=0, epsrel=1e-12)[0]
    a = math.sqrt(H * H - s * s)
    return 2 * quad(lambda x: lucy(math.hypot(x, s), 2), 0, a, epsabs=0, epsrel=1e-12)[0]


def domega(s, dim, e=1e-7):
    return (omega(s + e, dim) - omega(s - e, dim)) / (2 * e)


def reference(delta, rho, vz, mass, dim=3):
    """force, energy and drho/dt of a particle at delta above the plane z = 0 (rows at z = -(k + 1/2) ds)."""
    p = B * ((rho / RHO0) ** 7 - 1)
    K = MW / DS ** (dim - 1)
    f = en = dr = 0.0
    for k in range(ROWS):
        s = delta + (k + 0.5) * DS
        if s >= H:
            break
        w = -domega(s, dim)
        pk = RHO0 * 9.81 * (ZS + (k + 0.5) * DS)
        rk = RHO0 * (1 + pk / B) ** (1 / 7)
        f += mass * K * (p / rho ** 2 + pk / rk ** 2) * w
        en += mass * K * pk / rk ** 2 * omega(s, dim)
        dr += -K * w * vz
    return f, en, dr


def one_particle_over_kpress_wall():
    """One SPH particle (mass 2e-3) integrated by fix sph above a law-kpress wall on the plane z = 0 (fix w)."""
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0.1 0.2 0.5
set atom 1 diameter 0
mass 1 2e-3
region bed plane 0 0 0 0 0 1
fix integ all sph
fix w all wall/mlj bed law kpress {RHO0} {C0} {H} {DS} {MW} {ROWS} {G[0]} {G[1]} {G[2]} {ZS}
""")
    return e


def test_kpress_force_and_continuity_closed_form():
    e = one_particle_over_kpress_wall()
    e.command("fix_modify w energy yes")
    for delta, rho, vz in [(1e-4, 1001.0, -0.3), (0.005, 1000.5, 0.2), (0.012, 1002.0, 0.0), (0.021, 999.5, -1.0),
                           (0.0249, 1000.0, 0.1), (0.026, 1001.0, -0.1)]:
        e.command(f"set atom 1 z {fmt(delta)} vx 0.7 vy 0 vz {fmt(vz)} sph/rho {fmt(rho)}")
        e.command("run 0")
        f = atom_vec(e, "f")[0]
        fref, eref, dref = reference(delta, rho, vz, 2e-3)
        assert abs(f[2] - fref) <= 1e-6 * abs(fref) + 1e-15, (delta, f, fref)
        assert f[0] == 0 and f[1] == 0
        ew = float(e.lmp.extract_fix("w", 0, 0))
        assert abs(ew - eref) <= 1e-5 * abs(eref) + 1e-13, (delta, ew, eref)   # table near the cut-off
        # drho of the force computation of run 0 (fix sph sets vest = v in its setup)
        assert abs(atom_vec(e, "drho")[0] - dref) <= 1e-6 * abs(dref) + 1e-12, (delta, dref)
    e.close()


def test_kpress_rows_part_is_conservative():
    """At p_i = 0 (rho = rho0) the force is the rows' part alone: F = -dV/ddelta of the fix's energy."""
    e = one_particle_over_kpress_wall()
    hstep = 1e-6
    pairs = []
    for delta in [0.002, 0.006, 0.011, 0.018, 0.023]:
        vals = []
        for d in (delta - hstep, delta, delta + hstep):
            e.command(f"set atom 1 z {fmt(d)} vx 0 vy 0 vz 0 sph/rho {RHO0}")
            e.command("run 0")
            vals.append((float(e.lmp.extract_fix("w", 0, 0)), atom_vec(e, "f")[0][2]))
        pairs.append((-(vals[2][0] - vals[0][0]) / (2 * hstep), vals[1][1]))
    e.close()
    scale = max(abs(f) for _, f in pairs)
    for fd, f in pairs:     # omega is tabulated (4000 intervals over the support): 1e-3 of the largest force
        assert f > 0 and abs(fd - f) <= 1e-3 * scale, (fd, f)


def _initial_accelerations(bottom, support):
    """z acceleration (SPH + wall + gravity, LAMMPS run 0) of the centre fluid particles of layers 1-4 of the 2D
    still tank (ds = 0.01 m) in its initial hydrostatic lattice."""
    from lmpsed.engine import Engine
    from lmpsed.runner import prepare
    from lmpsed.scenario import load_case

    case = load_case(ROOT / "cases" / "hydrostatic" / "tank_2d.toml",
                     [f"tank.bottom={bottom}", f"tank.bottom_support={support}", "fluid.spacing=0.01"])
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as tmp:
        system, deck = prepare(case, Path(tmp))
        e = Engine(plugin=False)
        e.commands(deck.setup.replace("read_data       particles.data", f"read_data       {tmp}/particles.data"))
        e.command("run 0")
        x, f, t = atom_vec(e, "x"), atom_vec(e, "f"), atom_vec(e, "type")
        e.close()
    m = system.derived["particle_mass"]
    ds = 0.01
    out = []
    for layer in range(4):
        sel = (t == 1) & (np.abs(x[:, 1] - (layer + 0.5) * ds) < 1e-9) & (np.abs(x[:, 0] - 0.1) < 0.05)
        out.append(float(np.mean(f[sel, 1]) / m))
    return np.array(out)


@pytest.mark.parametrize("bottom", ["kgrad", "mlj"])
def test_kernel_bottom_holds_the_hydrostatic_lattice(bottom):
    a = _initial_accelerations(bottom, "kernel")
    print(bottom, "kernel support: a_z / g per layer", np.round(a / 9.81, 4).tolist())
    assert np.all(np.abs(a) < 0.05 * 9.81)


def test_thesis_mlj_bottom_leaves_the_second_layer_unsupported():
    a = _initial_accelerations("mlj", "law")
    print("mlj law: a_z / g per layer", np.round(a / 9.81, 3).tolist())
    assert a[0] > 2 * 9.81          # the first layer carries the whole column and is pushed up
    assert a[1] < -2 * 9.81         # the second lies beyond D_w = h and falls: it lacks the rows below it


@pytest.mark.mpi
@pytest.mark.parametrize("bottom", ["mlj", "kgrad"])
def test_kernel_bottom_one_vs_two_ranks(tmp_path, bottom):
    """The 2D tank (ds = 0.01 m) with a kernel-supported force-law bottom (law kpress rows + the kind's barrier)
    on 1 and 2 ranks: the same particle positions and densities after 0.2 s (the wall laws act on owned atoms;
    the rows add to the continuity equation of each fluid particle)."""
    import subprocess
    import h5py
    from conftest import ROOT, lmpsed_cmd

    snaps = []
    for n in (1, 2):
        out = tmp_path / f"np{n}"
        subprocess.run(lmpsed_cmd("run", ROOT / "cases/hydrostatic/tank_2d.toml", "--out", out, "--np", n,
                                  "--set", f"tank.bottom={bottom}", "--set", "fluid.spacing=0.01",
                                  "--set", "run.time=0.2", "--quiet"), check=True, capture_output=True, timeout=300)
        with h5py.File(out / "timeseries.h5") as f:
            snaps.append((f["final/x"][:], f["final/rho"][:]))
    (x1, r1), (x2, r2) = snaps
    assert np.max(np.abs(x1 - x1[0])) > 0                       # a real tank, not an empty snapshot
    np.testing.assert_allclose(x2, x1, rtol=0, atol=1e-10)
    np.testing.assert_allclose(r2, r1, rtol=1e-10)
