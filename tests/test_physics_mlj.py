"""Modified Lennard-Jones and kernel-gradient wall laws (section 4.4.1, appendix A.3/A.4)."""
import math

import numpy as np

import lmpsed.physics as ph


def numeric_derivative(f, x, eps=1e-9):
    return (f(x + eps) - f(x - eps)) / (2 * eps)


def test_k_is_16F_for_half_distance():
    for f in (0.1, 1.0, 9.81):
        d_w0 = 0.015
        k = ph.mlj_stiffness(f, d_w0, d_w0 / 2)
        assert math.isclose(k, 16 * f)                                            # (4.128)
        assert math.isclose(ph.mlj_force(d_w0 / 2, k, d_w0, d_w0), f)            # force balance at d_weq
        assert math.isclose(ph.mlj_equilibrium_distance(f, k, d_w0), d_w0 / 2)   # (4.123)
        u = ph.mlj_potential_thesis(d_w0 / 2, k, d_w0, d_w0)
        assert math.isclose(u, 31 / 160 * k * d_w0)                             # (4.129)
        assert math.isclose(u, 31 / 10 * f * d_w0)


def test_repulsive_law_4_120_to_4_124():
    k, d0 = 100.0, 0.01
    delta = np.linspace(0.0, d0, 11)
    assert np.allclose(ph.mlj_force(delta, k, d0, d0), k / d0 ** 4 * (d0 - delta) ** 4)        # (4.120)
    poly = k / d0 ** 4 * (delta ** 5 / 5 - delta ** 4 * d0 + 2 * delta ** 3 * d0 ** 2 - 2 * delta ** 2 * d0 ** 3
                          + delta * d0 ** 4)
    assert np.allclose(ph.mlj_potential_thesis(delta, k, d0, d0), poly)                        # (4.121)
    assert math.isclose(ph.mlj_potential_thesis(d0, k, d0, d0), k * d0 / 5)                    # (4.122)
    assert ph.mlj_potential_thesis(1.01 * d0, k, d0, d0) == 0.0                               # U = 0 beyond D_w
    assert math.isclose(ph.mlj_force(0.0, k, d0, d0), k)
    f = 3.0
    d_eq = ph.mlj_equilibrium_distance(f, k, d0)
    assert math.isclose(ph.mlj_potential_thesis(d_eq, k, d0, d0), d0 / 5 * (k - f * (f / k) ** 0.25))  # (4.124)


def test_general_law_force_is_derivative_of_potentials():
    k, d0, dw = 100.0, 0.002, 0.01  # Fig. 4-24: delta_w0 / D_w = 0.2
    for r_s in (0.0, 0.015):
        for delta in (-0.5 * r_s if r_s else 1e-4, 0.0005, 0.001, 0.002, 0.005, 0.009):
            f = ph.mlj_force(delta, k, d0, dw, r_s)
            du = numeric_derivative(lambda x: ph.mlj_potential_thesis(x, k, d0, dw, r_s), delta)
            dv = numeric_derivative(lambda x: ph.mlj_energy(x, k, d0, dw, r_s), delta)
            assert math.isclose(du, f, rel_tol=1e-5, abs_tol=1e-6)
            assert math.isclose(-dv, f, rel_tol=1e-5, abs_tol=1e-6)
        assert ph.mlj_force(d0, k, d0, dw, r_s) == 0.0 or abs(ph.mlj_force(d0, k, d0, dw, r_s)) < 1e-9
        assert ph.mlj_force(0.005, k, d0, dw, r_s) < 0.0                       # attractive beyond d_w0
        assert ph.mlj_force(dw, k, d0, dw, r_s) == 0.0
        assert ph.mlj_energy(dw, k, d0, dw, r_s) == 0.0
        assert ph.mlj_energy(dw * (1 - 1e-9), k, d0, dw, r_s) < 1e-9            # continuous at the cut-off
        assert math.isclose(ph.mlj_force(-r_s, k, d0, dw, r_s), k)            # k is the force at r_ij = 0


def test_wall_force_4_118_is_4_116_with_half_distances():
    k, d0, dw = 100.0, 0.002, 0.01
    r0, big_r = 2 * d0, 2 * dw                                                     # (4.117)
    for delta in (0.0, 0.001, 0.004, 0.008):
        r = 2 * delta
        f_4_116 = k / (big_r ** 2 * (2 * big_r - r0) * r0) * ((big_r - r) ** 4 - (big_r - r0) ** 2 * (big_r - r) ** 2)
        assert math.isclose(ph.mlj_force(delta, k, d0, dw), f_4_116, abs_tol=1e-12)


def test_sphere_law_8_21_and_8_23():
    k, d0, dw, r_s = 50.0, 0.0075, 0.012, 0.015
    for delta in (0.0, 0.003, 0.009):
        num = (delta - dw) ** 2 * (delta - d0) * (delta - 2 * dw + d0)
        den = (dw + r_s) ** 2 * (2 * dw - d0 + r_s) * (d0 + r_s)
        assert math.isclose(ph.mlj_force(delta, k, d0, dw, r_s), k * num / den, abs_tol=1e-12)   # (8.21)
        if delta <= d0:
            assert math.isclose(ph.mlj_force(delta, k, d0, d0, r_s), k / (d0 + r_s) ** 4 * (d0 - delta) ** 4)  # (8.23)
    assert math.isclose(ph.mlj_potential_thesis(d0, k, d0, d0, r_s), k * (d0 + r_s) / 5)       # (8.25)


def test_sphere_equilibrium_and_stiffness_8_26_to_8_30():
    f, d0, r_s = 0.5, 0.0075, 0.015
    k = ph.mlj_stiffness(f, d0, d0 / 2, r_s)
    assert math.isclose(k, 16 * f * ((d0 + r_s) / d0) ** 4)                                      # (8.30)
    assert math.isclose(ph.mlj_equilibrium_distance(f, k, d0, r_s), d0 / 2)                       # (8.26)
    assert math.isclose(ph.mlj_force(d0 / 2, k, d0, d0, r_s), f)
    u = ph.mlj_potential_thesis(d0 / 2, k, d0, d0, r_s)
    assert math.isclose(u, (d0 + r_s) / 5 * (k - f * (f / k) ** 0.25))                           # (8.27)


def test_buoyancy_stiffness_5_1():
    h, r_s, psi = 0.015, 0.015, 0.52
    f = (0.1 - 0.05) * 1000 * 9.81 * 0.01
    k = ph.mlj_stiffness_for_ratio(f, h, psi, r_s)
    assert math.isclose(k, f * ((h + r_s) / (h * (1 - psi))) ** 4)
    assert math.isclose(ph.mlj_equilibrium_distance(f, k, h, r_s), psi * h)


def test_min_stiffness_4_127_and_8_29():
    m, d0, u = 0.1, 0.0075, 0.5
    assert math.isclose(ph.mlj_min_stiffness(m, d0, u), 5 * m * (9.81 + u * u / (2 * d0)))
    for r_s in (0.0, 0.015):
        k = ph.mlj_min_stiffness(m, d0, u, r_s)
        # the energy of the approaching body equals the potential maximum U(d_w0) = k (d_w0 + r_s)/5
        assert math.isclose(ph.mlj_energy(-r_s, k, d0, d0, r_s) if r_s else ph.mlj_energy(0.0, k, d0, d0),
                            m * 9.81 * d0 + 0.5 * m * u * u)


def test_potential_approximation_8_41():
    k, d0 = 100.0, 0.01
    delta = np.linspace(0.0, d0, 21)
    exact = ph.mlj_potential_thesis(delta[:-1], k, d0, d0)
    assert np.max(np.abs(ph.mlj_potential_approx(delta[:-1], k, d0) - exact)) < 0.05 * k * d0 / 5


def test_kernel_gradient_wall_density_balances_force():
    # section 5.2 bottom: q = 1/2, m_w = fluid particle mass, F = h_f rho_f g ds
    ds, c_s, rho_f = 0.01, 14.0, 1000.0
    h = 1.5 * ds
    m_w = ph.particle_mass(ds, 2, rho_f)
    f = 0.1 * rho_f * 9.81 * ds
    rho_w = ph.kernel_gradient_wall_density(f, 0.5 * h, m_w, rho_f, h, c_s)
    assert rho_w > 0
    assert math.isclose(ph.kernel_gradient_wall_force(0.5 * h, m_w, rho_f, rho_w, h, c_s), f)


def test_kernel_gradient_function_4_131():
    h, c_s = 0.015, 14.0
    q = np.array([0.5, 0.8, 1.5, 2.5])
    gam = ph.kernel_gradient_function(q * h, h, c_s)
    beta = 0.02 * c_s ** 2 / (q * h)
    shape = np.array([2 / 3, 2 * 0.8 - 1.5 * 0.64, 0.5 * 0.25, 0.0])
    assert np.allclose(gam, beta * shape)


def test_printed_8_22_has_a_sign_typo():
    # (8.22) as printed has "- x^3/3 (...)"; only "+" (as in 4.119 and 8.34) integrates the force (8.21)
    k, d0, dw, r_s = 50.0, 0.0075, 0.012, 0.015

    def printed(delta):
        x, xr, x0 = delta + r_s, dw + r_s, d0 + r_s
        c = k / (xr ** 2 * (2 * xr - x0) * x0)
        return c * (x ** 5 / 5 - x ** 4 * xr + x * xr ** 2 * (2 * xr - x0) * x0
                    - x ** 2 * xr * (xr ** 2 + 2 * xr * x0 - x0 ** 2) - x ** 3 / 3 * (5 * xr ** 2 + 2 * xr * x0 - x0 ** 2))

    delta = 0.003
    f = ph.mlj_force(delta, k, d0, dw, r_s)
    assert not math.isclose(numeric_derivative(printed, delta), f, rel_tol=1e-3)
    assert math.isclose(numeric_derivative(lambda x: ph.mlj_potential_thesis(x, k, d0, dw, r_s), delta), f, rel_tol=1e-5)


def test_mlj_wall_law_in_particle_distance_is_4_116():
    k, r0, big_r = 100.0, 0.004, 0.02
    for r in (0.0, 0.002, 0.01):
        f = k / (big_r ** 2 * (2 * big_r - r0) * r0) * ((big_r - r) ** 4 - (big_r - r0) ** 2 * (big_r - r) ** 2)
        assert math.isclose(ph.mlj_force(r, k, r0, big_r), f, abs_tol=1e-12)
    # (8.37)-(8.39): r_eq = r0 / 2 for k = 16 F, U(r0) = k r0 / 5, U(r_eq) = 31/160 k r0
    assert math.isclose(ph.mlj_equilibrium_distance(1.0, 16.0, r0), r0 / 2)
    assert math.isclose(ph.mlj_potential_thesis(r0, 16.0, r0, r0), 16.0 * r0 / 5)


def test_lennard_jones_forms_4_74_4_76_8_31():
    eps, sigma = 0.5, 1.0
    assert math.isclose(ph.lennard_jones_potential(2 ** (1 / 6) * sigma, eps, sigma), -eps)  # depth eps at r0 (alpha = 4)
    r0 = 2 ** (1 / 6) * sigma                                                                  # (4.76)
    for r in (0.9, 1.1, 1.5, 2.5):
        num = -numeric_derivative(lambda x: ph.lennard_jones_potential(x, eps, sigma), r, 1e-7)
        assert math.isclose(ph.lennard_jones_force(r, eps, r0), num, rel_tol=1e-6)
    assert abs(ph.lennard_jones_force(r0, eps, r0)) < 1e-12


def test_monaghan_wall_law_8_32_8_33():
    k, r0 = 2.0, 0.01
    assert ph.monaghan_wall_force(0.5 * r0, r0, k) > 0 and abs(ph.monaghan_wall_force(r0, r0, k)) < 1e-12
    for r in (0.004, 0.008, 0.012):
        du = numeric_derivative(lambda x: ph.monaghan_wall_potential(x, r0, k), r, 1e-10)
        assert math.isclose(du, ph.monaghan_wall_force(r, r0, k), rel_tol=1e-5)
