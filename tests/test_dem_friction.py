"""Friction and rolling resistance of one grain on LAMMPS GRANULAR vs the analytic solutions, and the
measured effect of the thesis' tanh laws (Eqs. 4.90, 4.96) that LAMMPS does not have (issue 8)."""
import math

import numpy as np
import pytest

from lmpsed.dem.cases import incline, roll
from lmpsed.dem.granular import PIER_SCOUR_GRAVEL
from lmpsed.dem.reference import (incline_acceleration, rolling_deceleration, rolling_stop_distance,
                                  rolling_stop_time, thesis_incline_creep_omega, thesis_kinetic_slide,
                                  thesis_rolling_stop_distance)

R = 0.005
MAT = PIER_SCOUR_GRAVEL.with_(mu_rolling=0.0, mu_static=0.2, mu_kinetic=0.2, restitution=0.5)


def _fit(t, y, t0):
    sel = t > t0
    return np.polyfit(t[sel], y[sel], 1)[0]


@pytest.mark.parametrize("theta, mu, regime", [(20, 0.2, "rolling"), (45, 0.7, "rolling"),
                                               (45, 0.2, "sliding"), (60, 0.3, "sliding")])
def test_incline_rolls_below_and_slides_above_friction_limit(theta, mu, regime):
    a_ref, kind = incline_acceleration(theta, mu)
    assert kind == regime
    t, v, wr = incline(MAT.with_(mu_static=mu, mu_kinetic=mu), R, theta, t_end=0.15)
    a, a_roll = _fit(t, v, 0.03), _fit(t, wr, 0.03)
    assert abs(a / a_ref - 1) < 0.02
    if regime == "rolling":   # no slip: r omega follows v
        assert abs(a_roll / a - 1) < 0.02
        assert abs(a / (5 / 7 * 9.81 * math.sin(math.radians(theta))) - 1) < 0.02
    else:                     # slip grows: the friction torque spins it up at 5/2 mu g cos(theta)
        assert abs(a_roll / (2.5 * mu * 9.81 * math.cos(math.radians(theta))) - 1) < 0.02


def test_rolling_resistance_decelerates_as_constant_torque_and_holds():
    mat = PIER_SCOUR_GRAVEL.with_(restitution=0.5)   # thesis mu_r = 0.001 m
    v0 = 0.2
    t, v, wr = roll(mat, R, v0, t_end=0.2)
    t_stop = rolling_stop_time(v0, mat.mu_rolling, R)
    moving = t < 0.8 * t_stop
    a = np.polyfit(t[moving], v[moving], 1)[0]
    assert abs(-a / rolling_deceleration(mat.mu_rolling, R) - 1) < 0.02
    stopped = np.nonzero(v < 1e-3 * v0)[0][0]
    assert abs(t[stopped] / t_stop - 1) < 0.02
    assert np.all(np.abs(v[t > 1.05 * t_stop]) < 1e-4 * v0)      # sds spring holds it at rest
    late = moving & (t > 0.1 * t_stop)
    assert np.allclose(v[late], wr[late], rtol=1e-3)               # it rolls, no slip
    x = np.trapezoid(v, t) if hasattr(np, "trapezoid") else np.trapz(v, t)
    assert abs(x / rolling_stop_distance(v0, mat.mu_rolling, R) - 1) < 0.02
    # the thesis' tanh torque (eta = 10) stops it over the same distance (its tail adds < 0.1 %)
    assert abs(thesis_rolling_stop_distance(v0, mat.mu_rolling, R, eta=10.0) / x - 1) < 0.02


def test_static_rolling_resistance_differs_from_thesis_on_gentle_slope():
    # r tan(theta) < mu_r: LAMMPS' sds spring keeps the grain at rest; the thesis torque (4.96) vanishes
    # at omega = 0, so there the grain creeps down at r * atanh(r tan(theta) / mu_r) / eta.
    mat = PIER_SCOUR_GRAVEL.with_(restitution=0.5)
    t, v, wr = incline(mat, R, 5.0, t_end=0.1, rolling=True)
    assert np.all(np.abs(v[t > 0.02]) < 2e-5)
    creep = R * thesis_incline_creep_omega(5.0, mat.mu_rolling, R, eta=10.0)
    assert 1e-4 < creep < 1e-3        # 0.23 mm/s in the thesis model


def test_thesis_tanh_kinetic_friction_effect_on_sliding():
    # Eq. 4.90 with eta = 10 s/m: friction builds up only as the slip speed grows, so the grain is ahead of
    # the Coulomb (LAMMPS) solution by a fixed offset; its late acceleration is the same g (sin - mu cos).
    theta, mu = 45.0, 0.2
    a_ref, _ = incline_acceleration(theta, mu)
    v1, _ = thesis_kinetic_slide(theta, mu, R, 10.0, 0.4, dt=1e-4)
    v2, _ = thesis_kinetic_slide(theta, mu, R, 10.0, 0.5, dt=1e-4)
    assert abs((v2 - v1) / 0.1 / a_ref - 1) < 0.01
    assert 0.005 < v2 / (a_ref * 0.5) - 1 < 0.05
