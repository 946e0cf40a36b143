"""Statics: a fluid particle under gravity on an MLJ wall settles at the equilibrium distance (4.123); a fluid
particle pressed onto a fixed sphere by a constant force settles at (8.26). Normal damping (4.49) settles them."""
import math

import pytest

from _mlj_common import atom_vec, engine, header, sphere_force, wall_force

G = 9.81
M = 1e-3          # fluid particle mass [kg] (1 cm^3 of water)
D0 = 0.015        # d_w0 [m]


def damping_for(m, stiffness, ratio=0.7):
    """d = 2 gamma_d sqrt(m c) (4.59)."""
    return 2 * ratio * math.sqrt(m * stiffness)


@pytest.mark.parametrize("k_over_F", [16.0, 200.0])
def test_wall_equilibrium_distance(k_over_F):
    F = M * G
    k = k_over_F * F
    deq = D0 * (1 - (F / k) ** 0.25)                        # (4.123)
    c = 4 * k / D0 ** 4 * (D0 - deq) ** 3                   # dF/ddelta at equilibrium
    d = damping_for(M, c)
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0 0 {0.8 * D0}
set atom 1 diameter 0
set atom 1 mass {M}
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj {k} {D0} {D0} damping {d}
fix g all gravity {G} vector 0 0 -1
fix i all nve
timestep 1e-4
run 20000
""")
    z = atom_vec(e, "x")[0][2]
    e.close()
    assert abs(z - deq) / deq < 0.01
    assert abs(z - deq) / deq < 1e-6       # in fact settled to round-off


def test_wall_equilibrium_general_law():
    """With attraction (D_w > d_w0) the particle settles where (4.118) balances the weight."""
    from scipy.optimize import brentq

    F = M * G
    k, D = 16 * F, 3 * D0
    deq = brentq(lambda x: wall_force(x, k, D0, D) - F, 1e-9, D0)
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0 0 {0.9 * D0}
set atom 1 diameter 0
set atom 1 mass {M}
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj {k} {D0} {D} damping 0.1
fix g all gravity {G} vector 0 0 -1
fix i all nve
timestep 1e-4
run 20000
""")
    z = atom_vec(e, "x")[0][2]
    e.close()
    assert abs(z - deq) / deq < 1e-6


def test_wall_equilibrium_kernel_gradient():
    """Kernel-gradient wall (4.130): rho_w from (4.132) balancing the weight at delta_eq = h/2."""
    F = M * G
    h, cs, rho_f, m_w = 0.02, 20.0, 1005.0, M
    deq = 0.5 * h
    gamma = 0.02 * cs ** 2 / deq * (2 / 3)
    rho_w = rho_f * (m_w * gamma - F) / F          # inverts (4.130) at delta_eq (see lmpsed.physics.mlj)
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0 0 {1.2 * deq}
set atom 1 diameter 0
set atom 1 mass {M}
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law kgrad {m_w} {rho_f} {rho_w} {h} {cs} damping 0.1
fix g all gravity {G} vector 0 0 -1
fix i all nve
timestep 1e-4
run 20000
""")
    z = atom_vec(e, "x")[0][2]
    e.close()
    assert abs(z - deq) / deq < 1e-6


@pytest.mark.parametrize("rs", [0.05, 0.01])
def test_sphere_equilibrium_distance(rs):
    F = 1e-2
    deq_target = D0 / 2
    k = F * ((D0 + rs) / (D0 - deq_target)) ** 4            # (8.28)
    deq = D0 - (D0 + rs) * (F / k) ** 0.25                  # (8.26)
    assert abs(sphere_force(deq, k, D0, D0, rs) - F) < 1e-12 * F
    c = 4 * k / (D0 + rs) ** 4 * (D0 - deq) ** 3
    d = damping_for(M, c)
    # on the x axis: a constant force of fixed direction on a sphere is an unstable (tangentially) equilibrium,
    # so the particle sits exactly on the force's line through the centre
    ux, uy, uz = 1.0, 0.0, 0.0
    p = (rs + 0.8 * D0)
    e = engine()
    e.commands(header() + f"""
create_atoms 2 single 0 0 0
create_atoms 1 single {p * ux} {p * uy} {p * uz}
set atom 1 diameter {2 * rs}
set atom 2 diameter 0
set atom 2 mass {M}
group fluid type 1
pair_style mlj
pair_coeff * * {k} {D0} {D0} damping {d}
fix push fluid addforce {-F * ux} {-F * uy} {-F * uz}
fix i fluid nve
timestep 1e-4
run 20000
""")
    x = atom_vec(e, "x")
    e.close()
    delta = math.dist(x[1], x[0]) - rs
    assert abs(delta - deq) / deq < 0.01
    assert abs(delta - deq) / deq < 1e-6
