"""DEM relations (section 4.3) against Tab. 4-1 and the worked examples of the thesis."""
import math

import pytest

import lmpsed.physics as ph
from lmpsed.data import read_table

R_S, RHO_S, V_C, NU = 0.015, 2800.0, 0.16, 0.25  # Tab. 4-1: d_s = 0.03 m granite sphere, v_c = 0.16 m/s


def tab_4_1():
    rows = [{k: float(v) for k, v in row.items()} for row in read_table("thesis_hertz_stiffness.csv")]
    assert len(rows) == 6
    return rows


def test_tab_4_1_youngs_modulus_within_1pct():
    for row in tab_4_1():
        e = ph.youngs_modulus_for_penetration(R_S, RHO_S, V_C, row["a_pct"] / 100.0, NU)
        assert abs(e / row["E_Pa"] - 1.0) < 0.01, row


def test_tab_4_1_penetration_from_youngs_modulus():
    # forward direction: Hertz energy balance of case B (4.86 with 4.66) gives the printed delta_max
    for row in tab_4_1():
        d = ph.hertz_maximum_penetration(R_S, RHO_S, V_C, row["E_Pa"], NU)
        assert abs(d / row["delta_max_m"] - 1.0) < 0.01, row
        assert abs(d / R_S - row["a_pct"] / 100.0) / (row["a_pct"] / 100.0) < 0.01


def test_tab_4_1_contact_time_within_6pct():
    for row in tab_4_1():
        t = ph.hertz_contact_time(R_S, RHO_S, V_C, row["E_Pa"], NU)
        assert abs(t / row["t_c_s"] - 1.0) < 0.06, row


def test_penetration_chain_is_the_energy_balance_4_87():
    # every printed step (4.109)-(4.112) must be consistent with (4.87) and (4.64)-(4.68)
    m = ph.sphere_mass(R_S, RHO_S)
    a = 0.01
    delta = a * R_S                                            # (4.109)
    c = ph.stiffness_for_penetration(m, delta, V_C)            # (4.87) solved for c; (4.110) as corrected
    assert math.isclose(ph.maximum_penetration(m, c, V_C, two_body=True), delta)
    k = ph.hertz_stiffness_for_penetration(c, delta)           # (4.111)
    assert math.isclose(ph.equivalent_linear_stiffness_energy(k, delta), c)  # (4.68)
    e = ph.youngs_modulus_from_hertz_stiffness(k, R_S, NU)     # (4.112)
    assert math.isclose(ph.hertz_stiffness(R_S, R_S, e, NU), k)  # (4.64)-(4.65)
    # Hertz potential (4.66) at delta_max equals the energy m g delta + m v^2 of (4.86)
    assert math.isclose(0.4 * k * delta ** 2.5, m * 9.81 * delta + m * V_C ** 2)
    # the printed (4.110) c = 2 m / delta (g delta + v^2) is off by a factor delta (dimension N, not N/m)
    printed = 2 * m / delta * (9.81 * delta + V_C ** 2)
    assert math.isclose(printed / delta, c)


def test_maximum_penetration_cases_a_and_b():
    m, c, v = 1.0, 1000.0, 0.5
    for two_body, f in ((False, 1.0), (True, 2.0)):
        d = ph.maximum_penetration(m, c, v, two_body=two_body)
        assert math.isclose(d * d - 2 * m * 9.81 / c * d - f * m * v * v / c, 0.0, abs_tol=1e-12)
    assert ph.maximum_penetration(m, c, v, True) > ph.maximum_penetration(m, c, v, False)


def test_contact_time_limits():
    m, c = 2.0, 5.0e4
    t_o = ph.oscillation_period(m, c)
    assert math.isclose(t_o, 2 * math.pi * math.sqrt(m / c))
    assert math.isclose(ph.contact_time(m, c, 1.0, g=0.0), t_o / 2)     # no gravity: half a period
    assert ph.contact_time(m, c, 1e-6) > 0.99 * t_o                     # resting contact: almost a period
    w0 = 2 * math.pi / t_o
    theta = math.atan(1.0 * w0 / 9.81)                                  # (4.107)
    assert math.isclose(ph.contact_time(m, c, 1.0), t_o * (1 - theta / math.pi))  # (4.108)


def test_equivalent_linear_stiffnesses():
    k, d = 1.0e7, 1.0e-4
    assert math.isclose(ph.equivalent_linear_stiffness_energy(k, d), 0.8 * k * 1e-2)
    assert math.isclose(ph.equivalent_linear_stiffness_frequency(k, d), k * 1e-2)
    assert math.isclose(ph.hertz_force(d, k), k * d ** 1.5)


def test_damping_example_fig_4_9():
    # r = 0.05 m, rho = 2800: mu ~ 1.5 kg, c = 36 mu pi^2 ~ 521 N/m, f_0 = 3 Hz
    mu = ph.sphere_mass(0.05, 2800.0)
    c = 36 * mu * math.pi ** 2
    assert abs(c - 521) < 5
    assert math.isclose(1 / ph.oscillation_period(mu, c), 3.0)
    assert abs(ph.damping_coefficient(0.025, mu, c) - 1.4) < 0.05
    assert abs(ph.damping_coefficient(1.0, mu, c) - 55.3) < 0.5
    assert abs(ph.damping_coefficient(5.0, mu, c) - 276.4) < 2.0


def test_reduced_mass():
    assert ph.reduced_mass(2.0, 2.0) == 1.0
    assert ph.reduced_mass(3.0, math.inf) == 3.0


def test_min_stiffness_4_113_equals_4_114_and_4_87():
    r, v, rho = 0.015, 1.0, 2800.0
    m = ph.sphere_mass(r, rho)
    c = ph.dem_min_stiffness(m, r, v)
    assert math.isclose(c, ph.dem_min_stiffness_density(rho, r, v))
    assert math.isclose(ph.maximum_penetration(m, c, v, two_body=True), 2 * r)


def test_hysteresis_damping_factor():
    assert ph.hysteresis_damping_factor(1e7, 1.0, 0.5) == 0.0
    assert math.isclose(ph.hysteresis_damping_factor(1e7, 0.0, 0.5), 3 * 1e7 / 2.0)


def test_dem_time_step():
    assert math.isclose(ph.dem_time_step(0.01, 2.0, alpha_s=0.5), 0.5 * 0.005)
    assert math.isclose(ph.dem_time_step(0.01, 2.0, a_max=1e4, alpha_s=0.5), 0.5 * 1e-3)


def test_contact_time_of_a_heavier_grain_on_the_same_spring():
    # without gravity the Hertz impact's duration scales with m^(2/5) at a given stiffness and speed (4.107-4.108
    # with delta_max from the energy balance 2/5 K delta^2.5 = m v^2): a 2D disc (pi r^2 rho per unit length)
    # against the sphere of the same radius
    from lmpsed.physics import hertz_contact_time, sphere_mass
    r, rho, v, E, nu = 0.005, 2500.0, 1.0, 4e8, 0.25
    m_disc = math.pi * r * r * rho
    t_s = hertz_contact_time(r, rho, v, E, nu, g=0.0)
    t_d = hertz_contact_time(r, rho, v, E, nu, g=0.0, mass=m_disc)
    assert t_d / t_s == pytest.approx((m_disc / sphere_mass(r, rho)) ** 0.4, rel=1e-9)
