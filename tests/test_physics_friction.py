"""Fluid-wall friction (section 4.4.2) and the open-channel estimates of section 5.4."""
import math

import numpy as np
import pytest

import lmpsed.physics as ph

H_F, S_B, D_S = 0.09, 0.0035, 0.03  # section 5.4


def test_fig_4_27_friction_coefficient():
    # F_t = 5 N, F_n = 50 N, eta v_end = 0.1 -> mu_v ~ 1.0033
    for v_end in (0.1, 1.0, 10.0):
        mu = ph.friction_coefficient_for_velocity(5.0, 50.0, 0.1 / v_end, v_end)
        assert abs(mu - 1.0033) < 5e-5
        # and the terminal velocity (4.137) with that coefficient gives v_end back
        assert math.isclose(ph.friction_terminal_velocity(5.0, 50.0, mu, 0.1 / v_end), v_end)


def test_min_friction_coefficient_is_the_limit():
    assert ph.min_friction_coefficient(5.0, 50.0) == 0.1
    assert ph.friction_coefficient_for_velocity(5.0, 50.0, 1.0, 100.0) == pytest.approx(0.1)


def test_tanh_friction_force_saturates():
    f = ph.tanh_friction_force(50.0, 0.7, 10.0, np.array([0.0, 0.01, 1.0]))
    assert f[0] == 0.0 and f[1] < f[2] and math.isclose(f[2], 35.0, rel_tol=1e-6)


def test_terminal_velocity_refuses_unbounded_acceleration():
    with pytest.raises(ValueError, match="psi_R"):
        ph.friction_terminal_velocity(6.0, 50.0, 0.1, 1.0)


@pytest.mark.parametrize("ds, u_w, mu_v", [(0.01, 0.23, 0.154), (0.005, 0.15, 0.235)])
def test_open_channel_near_wall_velocity_and_friction(ds, u_w, mu_v):
    h = 1.5 * ds
    d_weq = 0.5 * h                                                      # d_w0 = h, d_weq = h/2
    u = ph.bezzola_velocity(d_weq, H_F, S_B, D_S)                        # (5.8) at z = d_weq
    assert abs(u - u_w) < 0.005
    f_n = ph.wall_normal_force(H_F, ds, dim=2)                           # (4.142): F = rho_f h_f g ds
    f_t = ph.wall_tangential_force(H_F, S_B, ds, dim=2)                  # (4.141)
    assert math.isclose(f_t, ph.bed_shear_stress(H_F, S_B) * ds)
    mu = ph.friction_coefficient_for_velocity(f_t, f_n, 0.1, u)          # (4.138) with eta = 0.1
    assert abs(mu - mu_v) < 0.001
    # the MLJ stiffness of the bottom for that force: k = 16 F (4.128)
    assert math.isclose(ph.mlj_stiffness(f_n, h, d_weq), 16 * f_n)


def test_open_channel_mean_velocity_and_weir():
    c_r = ph.bezzola_roughness_coefficient(H_F, D_S)
    assert abs(c_r - 0.82) < 0.005
    u_m = ph.bezzola_mean_velocity(H_F, S_B, D_S)
    assert abs(u_m - 0.4) < 0.005
    c_w = 2 / 3 * 0.84 * math.sqrt(2 * 9.81)
    assert abs(c_w - 2.48) < 0.005
    assert abs(ph.poleni_weir_height(H_F, 0.4 * H_F) - 0.03) < 0.001       # q = u_m h_f = 0.036 m^2/s
    assert abs(ph.poleni_weir_height(H_F, u_m * H_F) - 0.03) < 0.001


def test_near_wall_velocity_4_140_is_log_law_3_50():
    u_star = ph.shear_velocity(1.0, 0.003)
    # 2.5 ln 29.7 = 8.477 ~ 8.48: the two printed forms of (3.50) agree to 0.1 %
    assert math.isclose(ph.near_wall_velocity(0.01, u_star, 0.03), ph.log_law_velocity(0.01, u_star, 0.03), rel_tol=1e-3)
