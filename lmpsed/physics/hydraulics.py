"""Open-channel hydraulics and bed-load relations quoted by Vetsch (2012), chapters 2, 3.4 and 5.4.

Defaults: water rho_f = 1000 kg/m^3, g = 9.81 m/s^2, von Karman kappa = 0.4. Shields-type relations need
rho_s > rho_f (sediment heavier than the fluid).
"""
import math

import numpy as np

from ._check import check, check_differ, result

__all__ = [
    "bed_shear_stress", "shear_velocity", "shear_velocity_from_stress", "shields_parameter",
    "grain_reynolds_number", "shields_critical_approx", "dimensionless_grain_diameter", "van_rijn_critical_shields",
    "yalin_da_silva_critical_shields", "paphitis_critical_shields", "einstein_pickup_probability",
    "meyer_peter_mueller", "wong_parker", "log_law_velocity", "laminar_velocity", "shear_stress_profile",
    "bezzola_roughness_coefficient", "bezzola_velocity", "bezzola_mean_velocity", "poleni_weir_height",
]


def _densities(rho_s, rho_f):
    rho_f = check("rho_f", rho_f, gt=0.0)
    rho_s = check("rho_s", rho_s, gt=0.0)
    check_differ("rho_s", rho_s, "rho_f", rho_f)
    return check("rho_s", rho_s, gt=rho_f, hint="(rho_f, inf)"), rho_f


def bed_shear_stress(depth, slope, rho_f=1000.0, g=9.81):
    """Bed shear stress tau_b = rho_f g h_f S_e [Pa] of uniform flow in a wide channel, Eq. (2.3).

    depth h_f > 0 [m]; slope S_e >= 0 [-] energy slope (= bed slope S_b for uniform flow).
    """
    return check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0) * check("depth", depth, gt=0.0) * check("slope", slope, ge=0.0)


def shear_velocity(depth, slope, g=9.81):
    """Shear velocity u_* = sqrt(g h_f S_e) [m/s], Eq. (2.3) (tau_b = rho_f u_*^2)."""
    return math.sqrt(check("g", g, gt=0.0) * check("depth", depth, gt=0.0) * check("slope", slope, ge=0.0))


def shear_velocity_from_stress(tau_b, rho_f=1000.0):
    """Shear velocity u_* = sqrt(tau_b / rho_f) [m/s], Eq. (2.3); tau_b >= 0 [Pa]."""
    return result(np.sqrt(check("tau_b", tau_b, ge=0.0) / check("rho_f", rho_f, gt=0.0)))


def shields_parameter(tau_b, grain_diameter, rho_s, rho_f=1000.0, g=9.81):
    """Shields parameter tau* = tau_b / ((rho_s - rho_f) g d_s) [-], Eqs. (2.1), (2.15).

    tau_b >= 0 [Pa]; grain_diameter d_s > 0 [m]; rho_s > rho_f > 0 [kg/m^3].
    """
    rho_s, rho_f = _densities(rho_s, rho_f)
    return result(check("tau_b", tau_b, ge=0.0) / ((rho_s - rho_f) * check("g", g, gt=0.0)
                                                   * check("grain_diameter", grain_diameter, gt=0.0)))


def grain_reynolds_number(shear_velocity, grain_diameter, nu=1.0e-6):
    """Grain (roughness) Reynolds number Re* = u_* d_s / nu [-], Eqs. (2.1), (2.5); nu > 0 [m^2/s]."""
    return result(check("shear_velocity", shear_velocity, ge=0.0) * check("grain_diameter", grain_diameter, gt=0.0)
                  / check("nu", nu, gt=0.0))


def shields_critical_approx(re_star):
    """Critical Shields parameter from Shields' simplified curve, Eq. (2.2).

    Re* <= 2: 0.1 / Re*; Re* = 10: 0.03; Re* >= 500: 0.056. Between the printed points (2, 0.05), (10, 0.03)
    and (500, 0.056) this function interpolates linearly in log(Re*)-log(tau*) (an addition, not in the
    thesis). re_star > 0 [-].
    """
    re = np.asarray(check("re_star", re_star, gt=0.0))
    lr = np.log(np.clip(re, 2.0, 500.0))
    mid = np.exp(np.interp(lr, np.log([2.0, 10.0, 500.0]), np.log([0.05, 0.03, 0.056])))
    return result(np.where(re <= 2.0, 0.1 / re, np.where(re >= 500.0, 0.056, mid)))


def dimensionless_grain_diameter(grain_diameter, rho_s, rho_f=1000.0, nu=1.0e-6, g=9.81):
    """Dimensionless grain diameter D* = d_s ((rho_s - rho_f) g / (rho_f nu^2))^(1/3) [-], Eq. (2.8).

    Equal to Yalin's parameter Xi. grain_diameter > 0 [m], rho_s > rho_f > 0 [kg/m^3], nu > 0 [m^2/s].
    """
    rho_s, rho_f = _densities(rho_s, rho_f)
    return result(check("grain_diameter", grain_diameter, gt=0.0)
                  * ((rho_s - rho_f) * check("g", g, gt=0.0) / (rho_f * check("nu", nu, gt=0.0) ** 2)) ** (1.0 / 3.0))


def van_rijn_critical_shields(d_star):
    """Critical Shields parameter [-] of van Rijn (1984, 2007) as a function of D* > 0, Eq. (2.7).

    0.115 D*^-0.5 (D* < 4), 0.14 D*^-0.64 (4 <= D* < 10), 0.04 D*^-0.1 (10 <= D* < 20),
    0.013 D*^0.29 (20 <= D* <= 150), 0.055 (D* > 150).
    """
    d = np.asarray(check("d_star", d_star, gt=0.0))
    out = np.select([d < 4.0, d < 10.0, d < 20.0, d <= 150.0],
                    [0.115 * d ** -0.5, 0.14 * d ** -0.64, 0.04 * d ** -0.1, 0.013 * d ** 0.29], 0.055)
    return result(out)


def yalin_da_silva_critical_shields(xi):
    """Critical Shields parameter [-] of Yalin and da Silva (2001), Eq. (2.9), Xi = D* > 0 (2.8).

    Y_cr = 0.13 Xi^-0.392 exp(-0.015 Xi^2) + 0.045 (1 - exp(-0.068 Xi)).
    """
    x = np.asarray(check("xi", xi, gt=0.0))
    return result(0.13 * x ** -0.392 * np.exp(-0.015 * x * x) + 0.045 * (1.0 - np.exp(-0.068 * x)))


_PAPHITIS = {"mean": (0.188, 1.0, 0.0475), "lower": (0.075, 0.5, 0.03), "upper": (0.28, 1.2, 0.075)}


def paphitis_critical_shields(re_star, curve="mean"):
    """Critical Shields parameter [-] of Paphitis (2001) vs Re* (0.01 < Re* < 1e5), Eqs. (2.10)-(2.12).

    tau*_c = a / (b + Re*) + c (1 - 0.699 exp(-0.015 Re*)) with (a, b, c) = (0.188, 1, 0.0475) for the mean
    curve (2.10), (0.075, 0.5, 0.03) for the lower (2.11) and (0.28, 1.2, 0.075) for the upper limit (2.12).
    """
    if curve not in _PAPHITIS:
        raise ValueError(f"curve must be one of {tuple(_PAPHITIS)}, got {curve!r}")
    a, b, c = _PAPHITIS[curve]
    re = np.asarray(check("re_star", re_star, gt=0.0))
    return result(a / (b + re) + c * (1.0 - 0.699 * np.exp(-0.015 * re)))


def einstein_pickup_probability(tau_star, b_star=1.0 / 7.0, eta_0=0.5):
    """Einstein's (1950) pickup probability p_e [-], Eq. (2.13).

    p_e = 1 - 1/sqrt(pi) int_{-B* Psi* - 1/eta_0}^{B* Psi* - 1/eta_0} exp(-t^2) dt
        = 1 - (erf(B* Psi* - 1/eta_0) + erf(B* Psi* + 1/eta_0)) / 2,
    Psi* = 1 / tau* the flow intensity; tau_star > 0 [-], b_star = 1/7 > 0, eta_0 = 0.5 > 0.
    For tau* = 0.05 this gives 11 %; the thesis quotes "approximately 13 %" for Einstein's theory with
    C_L = 0.178 after Cheng and Chiew (1998), a lift-based evaluation not reproduced by (2.13) as printed.
    """
    psi = 1.0 / np.asarray(check("tau_star", tau_star, gt=0.0))
    b, e = check("b_star", b_star, gt=0.0), 1.0 / check("eta_0", eta_0, gt=0.0)
    erf = np.vectorize(math.erf)
    return result(1.0 - 0.5 * (erf(b * psi - e) + erf(b * psi + e)))


def meyer_peter_mueller(tau_star, grain_diameter, rho_s, rho_f=1000.0, g=9.81, discharge_ratio=1.0,
                        strickler_ratio=1.0, critical=0.047):
    """Meyer-Peter-Mueller bed load q_b [m^2/s] per unit width, Eqs. (2.14)-(2.15).

    q_b = 8 [(q'_w/q_w) (k_b/k_r)^(3/2) tau* - 0.047]^(3/2) sqrt((s - 1) g d_m^3), s = rho_s / rho_f, and 0
    below the threshold. tau_star >= 0 from :func:`shields_parameter` (2.15); grain_diameter d_m > 0 [m];
    discharge_ratio q'_w/q_w in (0, 1] (sidewall correction, 1 for wide channels); strickler_ratio
    k_b/k_r in (0, 1] (bed-form correction, 1 for plane beds); critical tau*_c > 0 (0.047 in MPM).
    """
    rho_s, rho_f = _densities(rho_s, rho_f)
    eff = (check("discharge_ratio", discharge_ratio, gt=0.0, le=1.0)
           * check("strickler_ratio", strickler_ratio, gt=0.0, le=1.0) ** 1.5 * np.asarray(check("tau_star", tau_star, ge=0.0)))
    excess = np.maximum(eff - check("critical", critical, gt=0.0), 0.0)
    d = check("grain_diameter", grain_diameter, gt=0.0)
    return result(8.0 * excess ** 1.5 * math.sqrt((rho_s / rho_f - 1.0) * check("g", g, gt=0.0) * d ** 3))


def wong_parker(tau_star, grain_diameter, rho_s, rho_f=1000.0, g=9.81, form="3/2"):
    """Plane-bed MPM correction of Wong and Parker (2006) [m^2/s], cited with Eq. (2.14).

    q* = 3.97 (tau* - 0.0495)^(3/2) (form "3/2") or q* = 4.93 (tau* - 0.047)^1.6 (form "1.6") and
    q_b = q* sqrt((s - 1) g d^3); 0 below the threshold. The thesis names the correction without printing it;
    the coefficients are those of Wong and Parker (2006), J. Hydraul. Eng. 132(11).
    """
    coef = {"3/2": (3.97, 0.0495, 1.5), "1.6": (4.93, 0.047, 1.6)}
    if form not in coef:
        raise ValueError(f"form must be one of {tuple(coef)}, got {form!r}")
    a, tc, n = coef[form]
    rho_s, rho_f = _densities(rho_s, rho_f)
    excess = np.maximum(np.asarray(check("tau_star", tau_star, ge=0.0)) - tc, 0.0)
    d = check("grain_diameter", grain_diameter, gt=0.0)
    return result(a * excess ** n * math.sqrt((rho_s / rho_f - 1.0) * check("g", g, gt=0.0) * d ** 3))


def log_law_velocity(z, shear_velocity, k_s, c2=8.48, kappa=0.4):
    """Log law u(z) = u_* (ln(z / k_s) / kappa + C_2) [m/s], Eq. (2.4); C_2 = 8.48 gives Eq. (3.50).

    With C_2 = 8.48 and kappa = 0.4: u / u_* = 2.5 ln(29.7 z / k_s), zero at z_0 = k_s / 29.7. z > 0 [m]
    distance from the wall; shear_velocity >= 0 [m/s]; k_s > 0 [m]. Depth mean at z_m = h_f / e.
    """
    ratio = np.asarray(check("z", z, gt=0.0)) / check("k_s", k_s, gt=0.0)
    return result(check("shear_velocity", shear_velocity, ge=0.0) * (np.log(ratio) / check("kappa", kappa, gt=0.0) + c2))


def laminar_velocity(z, depth, shear_velocity, nu=1.0e-6):
    """Laminar free-surface profile u(z) = u_* Re [z/h_f (1 - z/(2 h_f))] [m/s], Eq. (2.6).

    Re = u_* h_f / nu: the parabola of laminar film flow needs the flow-depth Reynolds number here (the
    thesis writes Re*, which Eq. (2.5) defines with d_s). Depth mean at z_m = (1 - sqrt(3)/3) h_f.
    0 <= z <= depth [m]; shear_velocity >= 0 [m/s]; nu > 0 [m^2/s].
    """
    h = check("depth", depth, gt=0.0)
    eta = np.asarray(check("z", z, ge=0.0, le=h, hint="[0, depth]")) / h
    u = check("shear_velocity", shear_velocity, ge=0.0)
    return result(u * (u * h / check("nu", nu, gt=0.0)) * eta * (1.0 - 0.5 * eta))


def shear_stress_profile(z, depth, tau_b):
    """Linear shear stress profile tau(z) = tau_b (1 - z / h_f) [Pa], Eq. (3.51); 0 <= z <= depth [m]."""
    h = check("depth", depth, gt=0.0)
    return result(check("tau_b", tau_b, ge=0.0) * (1.0 - np.asarray(check("z", z, ge=0.0, le=h, hint="[0, depth]")) / h))


def bezzola_roughness_coefficient(depth, y_r):
    """Bezzola's coefficient c_R = sqrt(1 - y_R / h_f) [-] for h_f / y_R > 2, section 5.4 (Eqs. 5.8-5.9).

    y_r > 0 [m] roughness-sublayer height (about 1.0 d_s on a plane bed of uniform grains); depth > 2 y_r [m].
    """
    y_r = check("y_r", y_r, gt=0.0)
    return math.sqrt(1.0 - y_r / check("depth", depth, gt=2.0 * y_r, hint="(2 y_r, inf)"))


def bezzola_velocity(z, depth, slope, grain_diameter, g=9.81, kappa=0.4, y_r_over_d=1.0):
    """Bezzola's (2002) rough-bed log law u(z) = c_R u_* (ln(z / y_R) / kappa + 8.48) [m/s], Eq. (5.8).

    u_* = sqrt(g h_f S_b) (2.3), y_R = y_r_over_d * d_s (1.0 for uniform grains), c_R from
    :func:`bezzola_roughness_coefficient`. z > 0 [m] above the bed; depth > 2 y_R [m]; slope >= 0.
    Section 5.4: u_w(z = d_weq) = 0.23 m/s (ds = 0.01 m) and 0.15 m/s (ds = 0.005 m).
    """
    y_r = check("y_r_over_d", y_r_over_d, gt=0.0) * check("grain_diameter", grain_diameter, gt=0.0)
    c_r = bezzola_roughness_coefficient(depth, y_r)
    ratio = np.asarray(check("z", z, gt=0.0)) / y_r
    return result(c_r * shear_velocity(depth, slope, g) * (np.log(ratio) / check("kappa", kappa, gt=0.0) + 8.48))


def bezzola_mean_velocity(depth, slope, grain_diameter, g=9.81):
    """Bezzola's mean velocity u_m = c_R 2.5 ln(10.9 h_f / y_R) sqrt(g h_f S_b) [m/s], Eq. (5.9).

    y_R = 1.0 d_s (uniform grains); depth > 2 y_R [m]; slope S_b >= 0 [-]; grain_diameter d_s > 0 [m].
    Section 5.4: h_f = 0.09 m, S_b = 0.0035, d_s = 0.03 m -> c_R = 0.82, u_m = 0.4 m/s.
    """
    y_r = check("grain_diameter", grain_diameter, gt=0.0)
    c_r = bezzola_roughness_coefficient(depth, y_r)
    return c_r * 2.5 * math.log(10.9 * depth / y_r) * shear_velocity(depth, slope, g)


def poleni_weir_height(depth, specific_discharge, mu_w=0.84, g=9.81):
    """Weir height h_w = h_f - (q / C_w)^(2/3) [m] from Poleni's formula, C_w = 2/3 mu_w sqrt(2 g), Eq. (5.10).

    depth h_f > 0 [m]; specific_discharge q > 0 [m^2/s]; mu_w in (0, 1] discharge coefficient (0.84 for a
    sharp-crested weir inclined at 45 degrees). Refuses a discharge whose overflow head exceeds the depth.
    """
    h = check("depth", depth, gt=0.0)
    c_w = 2.0 / 3.0 * check("mu_w", mu_w, gt=0.0, le=1.0) * math.sqrt(2.0 * check("g", g, gt=0.0))
    head = (check("specific_discharge", specific_discharge, gt=0.0) / c_w) ** (2.0 / 3.0)
    if head >= h:
        raise ValueError(f"specific_discharge must be in (0, C_w depth^1.5) = (0, {c_w * h ** 1.5:g}), "
                         f"got {specific_discharge:g} (overflow head {head:g} m >= depth)")
    return h - head
