"""Fluid-wall friction of Vetsch (2012), section 4.4.2: tanh friction law, terminal velocity, wall forces."""
import math

import numpy as np

from ._check import check, check_dim, result

__all__ = [
    "tanh_friction_force", "friction_terminal_velocity", "friction_coefficient_for_velocity",
    "min_friction_coefficient", "near_wall_velocity", "wall_tangential_force", "wall_normal_force",
]


def tanh_friction_force(normal_force, mu, eta, v_t):
    """Smoothed kinetic / viscous friction |F_R| = mu |F_n| tanh(eta |v_t|) [N], Eqs. (4.90), (4.133).

    normal_force >= 0 [N]; mu >= 0 [-] friction coefficient (mu_k or mu_v); eta > 0 [s/m] friction slope;
    v_t [m/s] relative tangential velocity (its magnitude is used). Vectorised over v_t.
    """
    f = check("normal_force", normal_force, ge=0.0) * check("mu", mu, ge=0.0)
    return result(f * np.tanh(check("eta", eta, gt=0.0) * np.abs(check("v_t", v_t))))


def friction_terminal_velocity(tangential_force, normal_force, mu_v, eta):
    """Terminal velocity v_end = atanh(psi_R) / eta [m/s] under the tanh friction law, Eq. (4.137).

    psi_R = F_t / (mu_v |F_n|) (4.135) must lie in [0, 1): for psi_R >= 1 the particle accelerates without
    bound. tangential_force >= 0, normal_force > 0 [N]; mu_v > 0 [-]; eta > 0 [s/m].
    """
    f_max = check("mu_v", mu_v, gt=0.0) * check("normal_force", normal_force, gt=0.0)
    psi = check("tangential_force", tangential_force, ge=0.0) / f_max
    check("psi_R = tangential_force / (mu_v normal_force)", psi, ge=0.0, lt=1.0)
    return math.atanh(psi) / check("eta", eta, gt=0.0)


def friction_coefficient_for_velocity(tangential_force, normal_force, eta, v_end):
    """Friction coefficient mu_v = F_t / (|F_n| tanh(eta v_end)) [-] for a wanted terminal velocity, Eq. (4.138).

    tangential_force >= 0, normal_force > 0 [N]; eta > 0 [s/m]; v_end > 0 [m/s]. The result is at least
    mu_v,min = F_t / F_n (4.139). Example of Fig. 4-27: F_t = 5 N, F_n = 50 N, eta v_end = 0.1 -> 1.0033.
    """
    arg = check("eta", eta, gt=0.0) * check("v_end", v_end, gt=0.0)
    return check("tangential_force", tangential_force, ge=0.0) / (check("normal_force", normal_force, gt=0.0) * math.tanh(arg))


def min_friction_coefficient(tangential_force, normal_force):
    """Minimum friction coefficient mu_v,min = |F_t| / |F_n| [-] for a finite terminal velocity, Eq. (4.139)."""
    return check("tangential_force", tangential_force, ge=0.0) / check("normal_force", normal_force, gt=0.0)


def near_wall_velocity(distance, shear_velocity, k_s):
    """Log-law velocity v_t = 2.5 ln(29.7 d_w0 / k_s) u_* [m/s] at a distance d_w0 from a rough wall, Eq. (4.140).

    Eq. (3.50) with kappa = 0.4. distance > k_s / 29.7 [m] (above the zero-velocity level z_0); shear_velocity
    u_* >= 0 [m/s]; k_s > 0 [m] sand roughness. Section 5.4 uses Bezzola's law (5.8) instead
    (:func:`lmpsed.physics.bezzola_velocity`).
    """
    k_s = check("k_s", k_s, gt=0.0)
    z = check("distance", distance, gt=k_s / 29.7, hint="(k_s/29.7, inf)")
    return result(2.5 * np.log(29.7 * np.asarray(z) / k_s) * check("shear_velocity", shear_velocity, ge=0.0))


def wall_tangential_force(depth, slope, ds, dim, rho_f=1000.0, g=9.81):
    """Bottom shear force on one near-wall particle F_t = tau_b A = h_f rho_f g S_b ds^(dim-1) [N], Eq. (4.141).

    depth h_f > 0 [m], slope S_b >= 0 [-], ds > 0 [m] particle spacing, dim 2 or 3 (2D: force per unit width).
    """
    dim = check_dim(dim)
    return (check("depth", depth, gt=0.0) * check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0)
            * check("slope", slope, ge=0.0) * check("ds", ds, gt=0.0) ** (dim - 1))


def wall_normal_force(depth, ds, dim, rho_f=1000.0, g=9.81):
    """Normal force on one near-wall particle F_n = m g = h_f rho_f g ds^(dim-1) [N], Eq. (4.142).

    The weight of the water column above the particle. The thesis writes m = h rho_f ds^(n-1); h is read as
    the flow depth h_f, as section 5.4 does (F = rho_f h_f g ds), which reproduces mu_v = 0.154 and 0.235 there.
    """
    dim = check_dim(dim)
    return (check("depth", depth, gt=0.0) * check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0)
            * check("ds", ds, gt=0.0) ** (dim - 1))
