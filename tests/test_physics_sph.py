"""SPH relations of section 4.2 and the set-ups of chapter 5."""
import math

import numpy as np
import pytest

import lmpsed.physics as ph
from lmpsed.data import read_table



def test_neighbour_counts_section_5_1():
    assert ph.neighbour_count(1.5, 2.0, dim=2) == 29
    assert ph.neighbour_count(1.5, 2.0, dim=3) == 123
    assert ph.neighbour_count(1.5, 2.0, dim=2, include_self=False) == 28
    assert ph.neighbour_count(1.5, 2.0, dim=1) == 7


def test_tait_eos_4_17_4_18():
    b = ph.tait_coefficient(14.0, 1000.0)
    assert math.isclose(b, 14.0 ** 2 * 1000 / 7)
    assert ph.tait_pressure(1000.0, 1000.0, b) == 0.0
    eps = 1e-3
    dp = (ph.tait_pressure(1000 + eps, 1000.0, b) - ph.tait_pressure(1000 - eps, 1000.0, b)) / (2 * eps)
    assert math.isclose(dp, 14.0 ** 2, rel_tol=1e-6)                      # c_s^2 = dp/drho at rho0


@pytest.mark.parametrize("depth, c_s", [(0.1, 14.0), (0.3, 24.0), (0.09, 13.0)])
def test_sound_speed_rule_sections_5_2_to_5_4(depth, c_s):
    c = ph.sound_speed(ph.dam_break_reference_velocity(depth))            # c_s = 10 sqrt(2 g h_f)
    assert abs(c - c_s) < 0.5
    assert math.isclose(ph.sound_speed(2.0), 20.0)
    assert math.isclose(ph.shallow_water_reference_velocity(depth), math.sqrt(9.81 * depth))


def test_particle_mass_and_hydrostatic_density_4_37_4_39():
    assert math.isclose(ph.particle_mass(0.01, 2), 0.1)
    assert math.isclose(ph.particle_mass(0.01, 3), 1e-3)
    b = ph.tait_coefficient(14.0)
    z = np.linspace(0.0, 0.1, 5)
    rho = ph.hydrostatic_density(z, 0.1, 1000.0, b)
    assert np.allclose(ph.tait_pressure(rho, 1000.0, b), 1000.0 * 9.81 * (0.1 - z))  # (4.38)
    assert rho[-1] == 1000.0


def test_time_step_4_46():
    assert math.isclose(ph.sph_time_step(0.015, 14.0), 0.25 * 0.015 / 14.0)
    assert math.isclose(ph.sph_time_step(0.015, 14.0, u_max=30.0), 0.25 * 0.015 / 30.0)
    assert math.isclose(ph.sph_time_step(0.015, 14.0, nu=1.0), 0.25 * 0.015 ** 2)
    assert math.isclose(ph.sph_time_step(0.015, 14.0, a_max=1e5), 0.25 * math.sqrt(0.015 / 1e5))


def test_mean_time_steps_of_tab_5_2_and_5_6_lie_within_the_alpha_range():
    rows = read_table("thesis_particle_counts.csv")
    assert rows
    for row in rows:
        c_s = 14.0 if row["experiment"] == "buoyancy" else 24.0
        h = 1.5 * float(row["ds"])
        dt = float(row["mean_dt_s"])
        assert ph.sph_time_step(h, c_s, alpha_s=0.125) <= dt <= ph.sph_time_step(h, c_s, alpha_s=0.25), row


def test_gaussian_kernel_4_9_4_10():
    h, ds = 0.015, 0.01
    n = np.arange(-3, 4)
    x, y = np.meshgrid(n * ds, n * ds)
    r = np.hypot(x, y)
    r = r[r <= 2 * h + 1e-12]
    assert len(r) == 29
    assert abs(np.sum(ds * ds * ph.gaussian_kernel(r, h, dim=2)) - 1.0) < 0.03  # partition of unity (cut-off 2h)
    eps = 1e-8
    for rr in (0.001, 0.01, 0.02):
        num = (ph.gaussian_kernel(rr + eps, h, 3) - ph.gaussian_kernel(rr - eps, h, 3)) / (2 * eps)
        assert math.isclose(ph.gaussian_kernel_derivative(rr, h, 3), num, rel_tol=1e-5)
