"""Conservation: a fluid particle hits a free grain in zero gravity. Without friction and damping total
momentum is conserved to round-off and total energy to the order of the integrator (velocity Verlet: error
~ dt^2); with friction the grain's angular momentum equals the impulse of the torque R_g n x F_g."""
import numpy as np
import pytest

from _mlj_common import atom_vec, engine, header

RS, MG, MF = 0.05, 5e-3, 1e-3        # grain radius, grain mass, fluid mass
K, D0, DW = 1.0, 0.015, 0.045


def collision(dt, b, friction="", nsteps=None):
    e = engine()
    e.commands(header() + f"""
create_atoms 2 single 0 0 0
create_atoms 1 single -0.12 {b} 0
set atom 1 diameter {2 * RS}
set atom 1 mass {MG}
set atom 2 diameter 0
set atom 2 mass {MF}
velocity all set 0 0 0
set atom 2 vx 1.0 vy 0.0 vz 0.0
group grain type 2
group fluid type 1
pair_style mlj
pair_coeff * * {K} {D0} {DW} {friction}
fix g grain nve/sphere
fix f fluid nve
timestep {dt}
thermo_style custom step pe
run 0
""")
    return e


def state(e):
    m = atom_vec(e, "rmass")
    v = atom_vec(e, "v")
    w = atom_vec(e, "omega")
    r = atom_vec(e, "radius")
    p = (m[:, None] * v).sum(axis=0)
    ke = 0.5 * (m * (v ** 2).sum(axis=1)).sum() + 0.5 * (0.4 * m * r ** 2 * (w ** 2).sum(axis=1)).sum()
    return p, ke + e.thermo("pe")


def energy_error(dt):
    """Largest deviation of the total energy during the collision and the momentum change."""
    e = collision(dt, 0.02)
    p0, e0 = state(e)
    dev = 0.0
    for _ in range(int(round(0.3 / dt))):
        e.command("run 1 pre no post no")
        dev = max(dev, abs(state(e)[1] - e0))
    p1, e1 = state(e)
    x = atom_vec(e, "x")
    e.close()
    assert np.linalg.norm(x[1] - x[0]) > RS + DW      # separated again: no potential energy left
    return p0, p1, e0, dev


def test_momentum_and_energy_without_friction():
    p0, p1, e0, dev1 = energy_error(2e-4)
    assert np.allclose(p1, p0, rtol=0, atol=1e-13 * MF)
    _, _, _, dev2 = energy_error(1e-4)
    assert dev1 / e0 < 1e-3
    assert 3.5 < dev1 / dev2 < 4.5, (dev1, dev2)       # velocity Verlet: second order


def test_angular_momentum_equals_torque_impulse():
    dt = 2e-4
    e = collision(dt, 0.03, friction="friction 0.5 20")
    impulse = np.zeros(3)
    p0, _ = state(e)

    def torque_expected():
        x, f = atom_vec(e, "x"), atom_vec(e, "f")
        d = x[1] - x[0]
        n = d / np.linalg.norm(d)
        return RS * np.cross(n, f[0]), atom_vec(e, "torque")[0]

    prev, tq = torque_expected()
    assert np.allclose(tq, prev, rtol=0, atol=1e-15)
    for _ in range(int(0.3 / dt)):
        e.command("run 1 pre no post no")
        cur, tq = torque_expected()
        assert np.allclose(tq, cur, rtol=0, atol=1e-15 + 1e-12 * np.abs(cur).max())
        impulse += 0.5 * dt * (prev + cur)
        prev = cur
    w = atom_vec(e, "omega")[0]
    p1, _ = state(e)
    e.close()
    L = 0.4 * MG * RS ** 2 * w
    assert np.abs(impulse).max() > 1e-6                 # friction did spin the grain up (about z)
    assert abs(L[2]) > 0.9 * np.abs(L).max()
    assert np.allclose(L, impulse, rtol=1e-10, atol=1e-15)
    assert np.allclose(p1, p0, rtol=0, atol=1e-13 * MF)  # friction conserves linear momentum too
