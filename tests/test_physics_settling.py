"""Settling (section 5.3, Tab. 5-4 F_g*) and hydrostatic forces (section 3.4.1) from lmpsed.physics."""
import math

import pytest

import lmpsed.physics as ph
from lmpsed.data import read_table

R_S, RHO_S, RHO_F, MU = 0.015, 2800.0, 1000.0, 1.0e-3


def test_karamanev_estimate_and_regime():
    ar = ph.archimedes_number(2 * R_S, RHO_S, RHO_F, MU)
    cd = ph.karamanev_drag_coefficient(ar)
    assert abs(cd - 0.458) < 0.001
    w = ph.terminal_velocity(R_S, RHO_S, RHO_F, cd)
    assert abs(w - 1.24) < 0.01
    re = ph.reynolds_number(w, 2 * R_S, MU / RHO_F)
    assert abs(re - 3.7e4) / 3.7e4 < 0.02
    assert ph.newton_drag_coefficient(re) == 0.44  # Newton regime, as the thesis concludes


def test_re_dependent_drag_and_viscous_terminal_velocity():
    # White's cylinder fit and Schiller-Naumann at Re = 100 by hand; Newton's 0.44 above Re = 1000
    assert ph.cylinder_drag_coefficient_white(100.0) == pytest.approx(1.0 + 10.0 / 100.0 ** (2 / 3), rel=1e-12)
    assert ph.cylinder_drag_coefficient_white(100.0) == pytest.approx(1.464, abs=1e-3)
    assert ph.sphere_drag_coefficient_schiller_naumann(100.0) == pytest.approx(0.24 * (1 + 0.15 * 100 ** 0.687), rel=1e-12)
    assert ph.sphere_drag_coefficient_schiller_naumann(5000.0) == 0.44
    # water, sphere: Re ~ 3.8e4 -> C_D = 0.44 -> (5.3) times the wall factor (5.6): the thesis' 1.16 m/s
    w3 = ph.viscous_terminal_velocity(R_S, RHO_S, RHO_F, 1e-6, dim=3, diameter_to_width=0.2)
    assert w3 == pytest.approx(ph.terminal_velocity(R_S, RHO_S, RHO_F, 0.44) * ph.wall_correction(0.2), rel=1e-9)
    assert w3 == pytest.approx(1.16, abs=0.01)
    # a viscous cylinder: the fixed point w = w(C_D(w d / nu)) holds, and a larger viscosity is slower
    for nu in (1e-5, 1e-4, 1e-3):
        w = ph.viscous_terminal_velocity(R_S, RHO_S, RHO_F, nu, dim=2)
        cd = ph.cylinder_drag_coefficient_white(w * 2 * R_S / nu)
        assert w == pytest.approx(ph.terminal_velocity(R_S, RHO_S, RHO_F, cd, dim=2), rel=1e-9)
    ws = [ph.viscous_terminal_velocity(R_S, RHO_S, RHO_F, nu, dim=2) for nu in (1e-5, 1e-4, 1e-3)]
    assert ws[0] > ws[1] > ws[2]


def test_terminal_velocities_sphere_and_cylinder():
    w_sphere = ph.terminal_velocity(R_S, RHO_S, RHO_F, 0.44, dim=3)
    w_cyl = ph.terminal_velocity(R_S, RHO_S, RHO_F, 1.2, dim=2)
    assert abs(w_sphere - 1.27) < 0.005
    assert abs(w_cyl - 0.83) < 0.005
    re_cyl = ph.reynolds_number(w_cyl, 2 * R_S, MU / RHO_F)
    assert abs(re_cyl - 2.5e4) / 2.5e4 < 0.01
    assert ph.cylinder_drag_coefficient(re_cyl) == 1.2


def test_force_balance_of_terminal_velocity():
    # (5.2) and (5.4): drag at w_s equals the submerged weight
    w = ph.terminal_velocity(R_S, RHO_S, RHO_F, 0.44, dim=3)
    assert math.isclose(ph.drag_force(w, math.pi * R_S ** 2, RHO_F, 0.44), ph.submerged_weight(R_S, RHO_S, RHO_F, 3))
    w = ph.terminal_velocity(R_S, RHO_S, RHO_F, 1.2, dim=2)
    assert math.isclose(ph.drag_force(w, 2 * R_S, RHO_F, 1.2), ph.submerged_weight(R_S, RHO_S, RHO_F, 2))


def test_wall_corrected_targets():
    lam = 2 * R_S / 0.15
    gamma = ph.wall_correction(lam)
    assert abs(gamma - 0.91) < 0.001
    assert abs(gamma * ph.terminal_velocity(R_S, RHO_S, RHO_F, 1.2, dim=2) - 0.76) / 0.76 < 0.01
    assert abs(gamma * ph.terminal_velocity(R_S, RHO_S, RHO_F, 0.44, dim=3) - 1.16) / 1.16 < 0.01
    # tank lengths 0.2 and 0.3 m of the preliminary tests: gamma_w = 0.94 and 0.97
    assert abs(ph.wall_correction(2 * R_S / 0.2) - 0.94) < 0.005
    assert abs(ph.wall_correction(2 * R_S / 0.3) - 0.97) < 0.005


def test_stokes_regime():
    assert ph.stokes_drag_coefficient(0.1) == 240.0
    # F = 6 pi mu r u equals C_D A rho u^2 / 2 with C_D = 24 / Re
    r, u, nu = 1e-5, 1e-3, 1e-6
    re = ph.reynolds_number(u, 2 * r, nu)
    f = ph.drag_force(u, math.pi * r * r, RHO_F, ph.stokes_drag_coefficient(re))
    assert math.isclose(f, ph.stokes_drag_force(r, u, MU))


def test_submerged_weight_matches_tab_5_4():
    rows = read_table("thesis_buoyancy_caseA.csv")
    assert rows
    for row in rows:
        f = ph.submerged_weight(R_S, float(row["rho_s"]), RHO_F, dim=int(row["dim"]))
        assert abs(abs(f) - float(row["F_gstar_N"])) <= 0.0015, row


def test_submerged_weight_sign():
    assert ph.submerged_weight(R_S, 500.0, RHO_F) < 0.0 < ph.submerged_weight(R_S, 2800.0, RHO_F)


def test_hydrostatic_ratio_example():
    ratio = ph.hydrostatic_force_ratio(0.03, 0.5, RHO_S, RHO_F)
    assert abs(ratio - 15.0) < 0.25
    # (3.45) follows from (3.40)-(3.44)
    d, h = 0.03, 0.5
    v = math.pi * d ** 3 / 6
    f_g = RHO_S * 9.81 * v
    f_gh = f_g + ph.hydrostatic_bed_force(d, h, RHO_F)
    f_gstar = f_g - ph.buoyancy_force(v, RHO_F)
    assert math.isclose(f_gh / f_gstar, ratio)
    assert math.isclose(f_gstar, ph.submerged_weight(d / 2, RHO_S, RHO_F))
    assert math.isclose(f_gh - f_gstar, ph.hydrostatic_force_difference(d, h, RHO_F))


@pytest.mark.parametrize("dim", [2, 3])
def test_no_void_background_pressure_is_the_largest_potential_flow_suction(dim):
    """|C_p,min| from the potential of uniform flow U past a cylinder, phi = U (r + R^2/r) cos(theta), or a
    sphere, phi = U (r + R^3/(2 r^2)) cos(theta): surface speed by finite differences of phi along theta,
    C_p = 1 - (u/U)^2 (Bernoulli), minimum over the surface."""
    import numpy as np
    U, R = 1.3, 0.015
    theta = np.linspace(0.0, math.pi, 2001)
    k = 1.0 if dim == 2 else 0.5
    phi = U * (R + k * R ** (dim) / R ** (dim - 1)) * np.cos(theta)
    u = np.gradient(phi, theta) / R
    cp_min = (1.0 - (u / U) ** 2).min()
    q = 0.5 * RHO_F * U ** 2
    assert ph.no_void_background_pressure(U, RHO_F, dim) == pytest.approx(-cp_min * q, rel=1e-5)
    assert ph.no_void_background_pressure(U, RHO_F, 2) > ph.no_void_background_pressure(U, RHO_F, 3)
    with pytest.raises(ValueError, match="velocity"):
        ph.no_void_background_pressure(0.0, RHO_F, dim)
