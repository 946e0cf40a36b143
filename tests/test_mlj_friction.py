"""Viscous wall friction (4.133): terminal velocity (4.137) for psi_R < 1, constant acceleration
(F_t - F_Rmax)/m for psi_R > 1 (4.134-4.135). The particle rests on a repulsive MLJ wall under gravity, so
|F_n| = m g."""
import math

import pytest

from _mlj_common import atom_vec, engine, header

G, M, D0 = 9.81, 1e-3, 0.015
MU, ETA = 1.0, 10.0


def sliding(psi, steps, dt=1e-4, law_extra=""):
    F = M * G
    k = 16 * F
    deq = D0 / 2
    c = k / (2 * D0)
    d = 2 * 0.7 * math.sqrt(M * c)
    ft = psi * MU * F
    e = engine()
    e.commands(header(ntypes=1, box=(-100, 100, -1, 1, -1, 1)) + f"""
create_atoms 1 single -90 0 {deq}
set atom 1 diameter 0
set atom 1 mass {M}
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj {k} {D0} {D0} friction {MU} {ETA} damping {d} {law_extra}
fix g all gravity {G} vector 0 0 -1
fix t all addforce {ft} 0 0
fix i all nve
timestep {dt}
""")
    return e, ft


@pytest.mark.parametrize("psi", [0.3, 0.8])
def test_terminal_velocity(psi):
    e, ft = sliding(psi, 0)
    tau = 1 / (MU * G * ETA * (1 - psi ** 2))     # relaxation time near the terminal velocity
    e.command(f"run {int(25 * tau / 1e-4)}")
    v = atom_vec(e, "v")[0]
    # tangential friction on the wall is reported in the fix vector (force on the wall)
    from _mlj_common import fix_vector
    fwall_t = fix_vector(e, "w", 3)
    e.close()
    vend = math.atanh(psi) / ETA                   # (4.137)
    assert abs(v[0] - vend) / vend < 0.01
    assert abs(v[0] - vend) / vend < 1e-6
    assert abs(v[2]) < 1e-9
    assert abs(fwall_t - ft) / ft < 1e-6           # the wall feels the friction the particle feels


def test_acceleration_beyond_maximum_friction():
    psi = 2.0
    e, ft = sliding(psi, 0)
    e.command("run 3000")                          # v ~ 3 m/s: tanh(eta v) = 1 to round-off
    v1 = atom_vec(e, "v")[0][0]
    e.command("run 2000")
    v2 = atom_vec(e, "v")[0][0]
    e.close()
    a = (v2 - v1) / (2000 * 1e-4)
    aref = (ft - MU * M * G) / M                   # (F_t - F_Rmax)/m, F_Rmax = mu_v |F_n| (4.134)
    assert abs(a - aref) / aref < 0.01
    assert abs(a - aref) / aref < 1e-6
