"""DEM contact relations of Vetsch (2012), section 4.3: Hertz and linear laws, impacts, damping, time step.

Collision cases (section 4.3.3): case A, a sphere hitting a fixed sphere (one moving mass, Eq. 4.82); case B,
a sphere hitting a triangle, modelled as two mirrored spheres with opposite velocity (Eq. 4.87). Case B is
the decisive one for stability and the one of Tab. 4-1.
"""
import math

from ._check import check

__all__ = [
    "sphere_mass", "reduced_mass", "hertz_material_compliance", "hertz_stiffness", "hertz_force",
    "equivalent_linear_stiffness_energy", "equivalent_linear_stiffness_frequency", "maximum_penetration",
    "hertz_maximum_penetration", "stiffness_for_penetration", "hertz_stiffness_for_penetration",
    "youngs_modulus_from_hertz_stiffness", "youngs_modulus_for_penetration", "oscillation_period",
    "contact_time", "hertz_contact_time", "dem_min_stiffness", "dem_min_stiffness_density",
    "damping_coefficient", "hysteresis_damping_factor", "dem_time_step",
]


def sphere_mass(radius, density):
    """Mass m = 4/3 pi r^3 rho [kg] of a solid sphere, as in Eq. (4.114); radius > 0 [m], density > 0 [kg/m^3]."""
    return 4.0 / 3.0 * math.pi * check("radius", radius, gt=0.0) ** 3 * check("density", density, gt=0.0)


def reduced_mass(m_i, m_j):
    """Reduced (effective) mass mu_m = m_i m_j / (m_i + m_j) [kg], Eq. (4.51); pass math.inf for a fixed body."""
    m_i = check("m_i", m_i, gt=0.0) if m_i != math.inf else m_i
    m_j = check("m_j", m_j, gt=0.0) if m_j != math.inf else m_j
    if m_i == math.inf and m_j == math.inf:
        raise ValueError("m_i and m_j must not both be infinite")
    if m_i == math.inf or m_j == math.inf:
        return min(m_i, m_j)
    return m_i * m_j / (m_i + m_j)


def hertz_material_compliance(youngs_modulus, poisson):
    """Material parameter sigma = (1 - nu^2) / E [1/Pa], Eq. (4.65); E > 0 [Pa], -1 < nu < 0.5."""
    nu = check("poisson", poisson, gt=-1.0, lt=0.5)
    return (1.0 - nu * nu) / check("youngs_modulus", youngs_modulus, gt=0.0)


def hertz_stiffness(r_i, r_j, youngs_modulus, poisson, youngs_modulus_j=None, poisson_j=None):
    """Generalised Hertz stiffness K = 4 / (3 (sigma_i + sigma_j)) sqrt(r_i r_j / (r_i + r_j)) [N/m^1.5], Eq. (4.64).

    sigma from Eq. (4.65); the second body takes the first one's material unless youngs_modulus_j / poisson_j
    are given. Radii r_i, r_j > 0 [m]. The thesis models a sphere-triangle contact with a mirrored sphere,
    i.e. r_j = r_i (Eq. 4.112).
    """
    s_i = hertz_material_compliance(youngs_modulus, poisson)
    s_j = hertz_material_compliance(youngs_modulus if youngs_modulus_j is None else youngs_modulus_j,
                                    poisson if poisson_j is None else poisson_j)
    r_i, r_j = check("r_i", r_i, gt=0.0), check("r_j", r_j, gt=0.0)
    return 4.0 / (3.0 * (s_i + s_j)) * math.sqrt(r_i * r_j / (r_i + r_j))


def hertz_force(delta, stiffness, exponent=1.5):
    """Hertz penalty force F = K delta^n [N] for penetration delta >= 0 [m], Eq. (4.63) (n = 1.5)."""
    return check("stiffness", stiffness, gt=0.0) * check("delta", delta, ge=0.0) ** check("exponent", exponent, gt=0.0)


def equivalent_linear_stiffness_energy(hertz_k, delta_max):
    """Linear stiffness c1 = 4/5 K sqrt(delta_max) [N/m] storing the same energy at delta_max, Eq. (4.68)."""
    return 0.8 * check("hertz_k", hertz_k, gt=0.0) * math.sqrt(check("delta_max", delta_max, gt=0.0))


def equivalent_linear_stiffness_frequency(hertz_k, delta_max):
    """Linear stiffness c2 = K sqrt(delta_max) [N/m] of about the same contact frequency, Eq. (4.70)."""
    return check("hertz_k", hertz_k, gt=0.0) * math.sqrt(check("delta_max", delta_max, gt=0.0))


def maximum_penetration(mass, stiffness, impact_velocity, two_body=True, g=9.81):
    """Maximum penetration delta_max [m] of a linear contact from the energy balance, Eqs. (4.82), (4.87).

    Positive root of delta^2 - 2 m g / c delta - f m v_c^2 / c = 0 with f = 2 for the sphere-triangle case B
    (two_body=True, Eq. 4.87) and f = 1 for the sphere hitting a fixed sphere, case A (Eq. 4.82).
    mass > 0 [kg] of the sphere, stiffness c > 0 [N/m], impact_velocity v_c >= 0 [m/s], g >= 0.
    """
    m, c = check("mass", mass, gt=0.0), check("stiffness", stiffness, gt=0.0)
    v, g = check("impact_velocity", impact_velocity, ge=0.0), check("g", g, ge=0.0)
    b = m * g / c
    return b + math.sqrt(b * b + (2.0 if two_body else 1.0) * m * v * v / c)


def hertz_maximum_penetration(radius, density, impact_velocity, youngs_modulus, poisson, g=9.81, mass=None):
    """Maximum penetration [m] of the sphere-triangle impact (case B) with Hertz law, Eqs. (4.87), (4.67).

    Solves the energy balance of Eq. (4.86) with the Hertz potential (4.66), 2/5 K delta^2.5 = m g delta +
    m v_c^2, with K of two identical spheres (Eqs. 4.64-4.65), by bisection. Inverse of
    :func:`youngs_modulus_for_penetration` (times the radius). ``mass`` [kg]: the grain's mass where it is not the
    sphere's (a 2D disc in LAMMPS: a cylinder of unit length, pi r^2 rho, on the Hertz law of spheres).
    """
    m = sphere_mass(radius, density) if mass is None else check("mass", mass, gt=0.0)
    k = hertz_stiffness(radius, radius, youngs_modulus, poisson)
    v, g = check("impact_velocity", impact_velocity, ge=0.0), check("g", g, ge=0.0)
    f = lambda d: 0.4 * k * d ** 2.5 - m * g * d - m * v * v  # noqa: E731 - monotone beyond its minimum
    lo, hi = 0.0, 1e-12
    while f(hi) < 0.0:
        lo, hi = hi, hi * 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def stiffness_for_penetration(mass, delta_max, impact_velocity, g=9.81):
    """Linear stiffness c = 2 m (g delta_max + v_c^2) / delta_max^2 [N/m] giving delta_max, Eqs. (4.110), (4.87).

    Note: the thesis prints Eq. (4.110) as c = 2 m / delta_max (g delta_max + v_c^2), which lacks one factor
    1/delta_max (it is not a stiffness dimensionally); Tab. 4-1 follows the form implemented here, which is
    Eq. (4.87) solved for c.
    """
    m, d = check("mass", mass, gt=0.0), check("delta_max", delta_max, gt=0.0)
    v, g = check("impact_velocity", impact_velocity, ge=0.0), check("g", g, ge=0.0)
    return 2.0 * m * (g * d + v * v) / (d * d)


def hertz_stiffness_for_penetration(linear_stiffness, delta_max):
    """Hertz stiffness K = 5/4 c / sqrt(delta_max) [N/m^1.5], Eq. (4.111) (Eq. 4.68 solved for K)."""
    return 1.25 * check("linear_stiffness", linear_stiffness, gt=0.0) / math.sqrt(check("delta_max", delta_max, gt=0.0))


def youngs_modulus_from_hertz_stiffness(hertz_k, radius, poisson):
    """Young's modulus E = 3 K (1 - nu^2) / sqrt(2 r_s) [Pa] for two identical spheres, Eq. (4.112).

    Eqs. (4.64)-(4.65) with r_i = r_j = r_s and one material.
    """
    nu = check("poisson", poisson, gt=-1.0, lt=0.5)
    return 3.0 * check("hertz_k", hertz_k, gt=0.0) * (1.0 - nu * nu) / math.sqrt(2.0 * check("radius", radius, gt=0.0))


def youngs_modulus_for_penetration(radius, density, impact_velocity, ratio, poisson, g=9.81):
    """Young's modulus E [Pa] giving a penetration ratio a = delta_max / r_s, Eqs. (4.109)-(4.112).

    Sphere-triangle impact (case B, Eq. 4.87) of a sphere of radius > 0 [m] and density > 0 [kg/m^3] at
    impact_velocity >= 0 [m/s]; ratio a in (0, 1) as a fraction (Tab. 4-1 lists it in percent: 1 % -> 0.01).
    Chain: delta_max = a r_s (4.109); c from the energy balance (4.87) (see :func:`stiffness_for_penetration`
    for the misprint in Eq. 4.110); K = 5/4 c / sqrt(delta_max) (4.111); E = 3 K (1 - nu^2)/sqrt(2 r_s) (4.112).
    This reproduces the Young's moduli of Tab. 4-1 within 1 %.
    """
    delta = check("ratio", ratio, gt=0.0, lt=1.0) * check("radius", radius, gt=0.0)
    c = stiffness_for_penetration(sphere_mass(radius, density), delta, impact_velocity, g)
    return youngs_modulus_from_hertz_stiffness(hertz_stiffness_for_penetration(c, delta), radius, poisson)


def oscillation_period(mass, stiffness):
    """Period T_o = 2 pi sqrt(mu_m / c) [s] of an undamped linear oscillator, Eq. (4.61)."""
    return 2.0 * math.pi * math.sqrt(check("mass", mass, gt=0.0) / check("stiffness", stiffness, gt=0.0))


def contact_time(mass, stiffness, impact_velocity, g=9.81):
    """Contact time t_c = T_o (1 - theta/pi) [s] of a linear contact under gravity, Eqs. (4.104)-(4.108).

    Equivalent harmonic oscillator of mass mu_m (the moving mass for case A, the reduced mass (4.51) for
    the sphere-triangle case B) and stiffness c: omega_0 = sqrt(c / mu_m), tan(theta) = v_c omega_0 / g
    (4.107), t_c = T_o (1 - theta/pi) (4.108). With g = 0, theta = pi/2 and t_c = T_o/2.
    """
    w0 = 2.0 * math.pi / oscillation_period(mass, stiffness)
    v, g = check("impact_velocity", impact_velocity, ge=0.0), check("g", g, ge=0.0)
    if v == 0.0 and g == 0.0:
        raise ValueError("impact_velocity and g must not both be 0 (no contact)")
    theta = math.atan2(v * w0, g)
    return 2.0 * math.pi / w0 * (1.0 - theta / math.pi)


def hertz_contact_time(radius, density, impact_velocity, youngs_modulus, poisson, g=9.81, mass=None):
    """Contact time [s] of the sphere-triangle Hertz impact (case B) of Tab. 4-1, Eqs. (4.51), (4.70), (4.107)-(4.108).

    Oscillator used: reduced mass mu_m = m_s / 2 of the sphere and its mirrored counterpart (Eq. 4.51, two
    equal masses, as section 4.3.6.1 prescribes for sphere-triangle contacts) with the frequency-equivalent
    stiffness c2 = K sqrt(delta_max) (Eq. 4.70), delta_max from :func:`hertz_maximum_penetration`; then
    Eqs. (4.107)-(4.108). This estimate lies about 4.5 % below the contact times printed in Tab. 4-1 (the
    thesis does not state its oscillator; mass m_s with c2 would be 35 % above, m_s / 2 with c1 7 % above).
    ``mass``: the grain's mass where it is not the sphere's (a 2D disc: pi r^2 rho per unit length, whose contact
    on the Hertz law of spheres lasts (m_disc / m_sphere)^(2/5) longer).
    """
    m = sphere_mass(radius, density) if mass is None else check("mass", mass, gt=0.0)
    delta = hertz_maximum_penetration(radius, density, impact_velocity, youngs_modulus, poisson, g, mass=m)
    c2 = equivalent_linear_stiffness_frequency(hertz_stiffness(radius, radius, youngs_modulus, poisson), delta)
    return contact_time(reduced_mass(m, m), c2, impact_velocity, g)


def dem_min_stiffness(mass, r_max, v_max, g=9.81):
    """Minimum linear stiffness c_min = m_max (v_max^2 + 2 g r_max) / (2 r_max^2) [N/m], Eq. (4.113).

    Stiffness below which two spheres of radius r_max > 0 [m], heavier mass m_max > 0 [kg], colliding at
    v_max >= 0 [m/s], would interpenetrate completely (delta = 2 r_max in Eq. 4.87).
    """
    r = check("r_max", r_max, gt=0.0)
    return check("mass", mass, gt=0.0) * (check("v_max", v_max, ge=0.0) ** 2 + 2.0 * check("g", g, ge=0.0) * r) / (2.0 * r * r)


def dem_min_stiffness_density(density, r_max, v_max, g=9.81):
    """Minimum linear stiffness c_min = 2/3 pi rho r_max (v_max^2 + 2 g r_max) [N/m], Eq. (4.114)."""
    r = check("r_max", r_max, gt=0.0)
    return 2.0 / 3.0 * math.pi * check("density", density, gt=0.0) * r * (
        check("v_max", v_max, ge=0.0) ** 2 + 2.0 * check("g", g, ge=0.0) * r)


def damping_coefficient(damping_ratio, mass, stiffness):
    """Viscous damping d = 2 gamma_d sqrt(m c) [N s/m] for a damping ratio gamma_d >= 0, Eqs. (4.59), (4.94).

    mass: the reduced mass mu_m for the normal spring (4.59) or the heavier body's mass for the tangential
    spring (4.94) [kg]; stiffness c > 0 [N/m]. gamma_d = 1 is critical damping.
    """
    gamma = check("damping_ratio", damping_ratio, ge=0.0)
    return 2.0 * gamma * math.sqrt(check("mass", mass, gt=0.0) * check("stiffness", stiffness, gt=0.0))


def hysteresis_damping_factor(hertz_k, restitution, impact_velocity):
    """Hysteresis factor chi = 3 K (1 - e_r^2) / (4 v_c) [N s/m^2.5], Eq. (4.72), with d = chi delta^n (4.71).

    hertz_k > 0 [N/m^1.5], restitution e_r in [0, 1] (4.73), impact_velocity v_c > 0 [m/s].
    """
    e = check("restitution", restitution, ge=0.0, le=1.0)
    return 3.0 * check("hertz_k", hertz_k, gt=0.0) * (1.0 - e * e) / (4.0 * check("impact_velocity", impact_velocity, gt=0.0))


def dem_time_step(r_min, u_ref, a_max=None, alpha_s=0.25):
    """DEM time step dt = alpha_s min(r_min / u_ref, sqrt(r_min / a_max)) [s], Eq. (4.99).

    r_min > 0 smallest radius [m], u_ref > 0 largest velocity [m/s], a_max > 0 [m/s^2] (optional),
    alpha_s in (0, 1].
    """
    r = check("r_min", r_min, gt=0.0)
    limits = [r / check("u_ref", u_ref, gt=0.0)]
    if a_max is not None:
        limits.append(math.sqrt(r / check("a_max", a_max, gt=0.0)))
    return check("alpha_s", alpha_s, gt=0.0, le=1.0) * min(limits)
