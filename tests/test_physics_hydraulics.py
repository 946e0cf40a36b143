"""Hydraulic and bed-load relations of chapter 2, section 3.4.2.3 and section 5.4."""
import math

import numpy as np
import pytest

import lmpsed.physics as ph


def test_shear_stress_and_velocity_2_3():
    tau = ph.bed_shear_stress(0.09, 0.0035)
    u = ph.shear_velocity(0.09, 0.0035)
    assert math.isclose(tau, 1000 * u * u)
    assert math.isclose(ph.shear_velocity_from_stress(tau), u)


def test_shields_and_d_star_identity_2_1_2_5_2_8():
    d, rho_s, nu = 0.01, 2650.0, 1.0e-6
    tau_b = 5.0
    theta = ph.shields_parameter(tau_b, d, rho_s)
    re = ph.grain_reynolds_number(ph.shear_velocity_from_stress(tau_b), d, nu)
    d_star = ph.dimensionless_grain_diameter(d, rho_s, nu=nu)
    assert math.isclose(d_star, (re ** 2 / theta) ** (1 / 3))          # (2.8): D* = (Re*^2 / tau*)^(1/3)


def test_shields_approximation_2_2():
    assert math.isclose(ph.shields_critical_approx(1.0), 0.1)
    assert math.isclose(ph.shields_critical_approx(10.0), 0.03)
    assert ph.shields_critical_approx(1000.0) == 0.056
    assert math.isclose(ph.shields_critical_approx(2.0), 0.05)


def test_van_rijn_2_7():
    assert ph.van_rijn_critical_shields(200.0) == 0.055
    assert math.isclose(ph.van_rijn_critical_shields(1.0), 0.115)
    for edge in (4.0, 10.0, 20.0, 150.0):                               # nearly continuous at the joints
        lo, hi = ph.van_rijn_critical_shields(np.array([edge * (1 - 1e-9), edge * (1 + 1e-9)]))
        assert abs(lo / hi - 1) < 0.05


def test_yalin_da_silva_and_paphitis_limits():
    assert abs(ph.yalin_da_silva_critical_shields(1000.0) - 0.045) < 1e-4
    assert abs(ph.paphitis_critical_shields(1e5) - 0.0475) < 1e-4
    assert abs(ph.paphitis_critical_shields(1e5, "lower") - 0.03) < 1e-4
    assert abs(ph.paphitis_critical_shields(1e5, "upper") - 0.075) < 1e-4
    re = np.logspace(-2, 5, 30)
    lower, mean, upper = (ph.paphitis_critical_shields(re, c) for c in ("lower", "mean", "upper"))
    assert np.all(lower < mean) and np.all(mean < upper)


def test_einstein_pickup_probability_2_13():
    for tau_star in (0.02, 0.05, 0.2):
        psi = 1 / tau_star
        a, b = -psi / 7 - 2.0, psi / 7 - 2.0
        t = np.linspace(a, b, 200001)
        y = np.exp(-t * t)
        integral = float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2)
        assert math.isclose(ph.einstein_pickup_probability(tau_star), 1 - integral / math.sqrt(math.pi), rel_tol=1e-6)
    p = ph.einstein_pickup_probability(np.array([0.02, 0.05, 0.2, 2.0]))
    assert np.all(np.diff(p) > 0) and 0 < p[0] and p[-1] < 1


def test_meyer_peter_mueller_2_14():
    d, rho_s = 0.01, 2650.0
    assert ph.meyer_peter_mueller(0.04, d, rho_s) == 0.0
    q = ph.meyer_peter_mueller(0.1, d, rho_s)
    assert math.isclose(q, 8 * 0.053 ** 1.5 * math.sqrt(1.65 * 9.81 * d ** 3))
    assert ph.meyer_peter_mueller(0.1, d, rho_s, strickler_ratio=0.8) < q


def test_wong_parker_plane_bed():
    d, rho_s = 0.01, 2650.0
    assert ph.wong_parker(0.049, d, rho_s) == 0.0
    assert math.isclose(ph.wong_parker(0.1, d, rho_s), 3.97 * 0.0505 ** 1.5 * math.sqrt(1.65 * 9.81 * d ** 3))
    assert math.isclose(ph.wong_parker(0.1, d, rho_s, form="1.6"), 4.93 * 0.053 ** 1.6 * math.sqrt(1.65 * 9.81 * d ** 3))
    assert ph.wong_parker(0.1, d, rho_s) < ph.meyer_peter_mueller(0.1, d, rho_s)


def test_log_law_3_50_and_depth_mean_2_4():
    u_star, k_s, h = 0.05, 0.03, 1.0
    assert math.isclose(ph.log_law_velocity(k_s / 29.7, u_star, k_s), 0.0, abs_tol=2e-4)  # zero at z_0
    z = np.linspace(k_s / 29.7, h, 200001)
    u = ph.log_law_velocity(z, u_star, k_s)
    mean = float(np.sum((u[1:] + u[:-1]) * np.diff(z)) / 2) / h
    assert math.isclose(mean, ph.log_law_velocity(h / math.e, u_star, k_s), rel_tol=0.01)   # z_m = h_f / e


def test_laminar_profile_2_6():
    h, u_star, nu = 0.01, 0.002, 1e-6
    z = np.linspace(0, h, 100001)
    u = ph.laminar_velocity(z, h, u_star, nu)
    mean = float(np.sum((u[1:] + u[:-1]) * np.diff(z)) / 2) / h
    assert math.isclose(mean, ph.laminar_velocity((1 - math.sqrt(3) / 3) * h, h, u_star, nu), rel_tol=1e-6)
    # parabola of laminar film flow: u(h) = g S h^2 / (2 nu) with u_*^2 = g h S
    assert math.isclose(ph.laminar_velocity(h, h, u_star, nu), u_star ** 2 * h / (2 * nu))


def test_shear_stress_profile_3_51():
    assert ph.shear_stress_profile(0.0, 0.1, 2.0) == 2.0
    assert ph.shear_stress_profile(0.1, 0.1, 2.0) == 0.0


def test_bezzola_mean_is_depth_average_of_profile_5_8_5_9():
    h, s, d = 0.09, 0.0035, 0.03
    z = np.linspace(1e-9, h, 400001)
    u = ph.bezzola_velocity(z, h, s, d)
    mean = float(np.sum((u[1:] + u[:-1]) * np.diff(z)) / 2) / h
    assert math.isclose(mean, ph.bezzola_mean_velocity(h, s, d), rel_tol=2e-3)  # 10.9 ~ exp(2.392) = 10.94


def test_bezzola_needs_relative_depth_above_2():
    with pytest.raises(ValueError, match="depth"):
        ph.bezzola_mean_velocity(0.05, 0.0035, 0.03)


def test_poleni_inverse():
    h, q = 0.09, 0.036
    hw = ph.poleni_weir_height(h, q)
    c_w = 2 / 3 * 0.84 * math.sqrt(2 * 9.81)
    assert math.isclose(c_w * (h - hw) ** 1.5, q)
