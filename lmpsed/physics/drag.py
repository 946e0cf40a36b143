"""Drag and settling of Vetsch (2012), sections 3.4.2 and 5.3: drag laws, terminal velocity, wall effect."""
import math

import numpy as np

from ._check import check, check_dim, result

__all__ = [
    "archimedes_number", "karamanev_drag_coefficient", "reynolds_number", "stokes_drag_coefficient",
    "stokes_drag_force", "newton_drag_coefficient", "cylinder_drag_coefficient", "drag_force",
    "terminal_velocity", "wall_correction", "no_void_background_pressure",
    "cylinder_drag_coefficient_white", "sphere_drag_coefficient_schiller_naumann", "viscous_terminal_velocity",
]


def archimedes_number(d, rho_s, rho_f, mu, g=9.81):
    """Archimedes number Ar = d^3 g |rho_s - rho_f| rho_f / mu^2 [-] of a solid sphere, Eq. (3.48).

    d > 0 [m] diameter; rho_s >= 0, rho_f > 0 [kg/m^3]; mu > 0 [Pa s] dynamic viscosity.
    """
    drho = abs(check("rho_s", rho_s, ge=0.0) - check("rho_f", rho_f, gt=0.0))
    return check("d", d, gt=0.0) ** 3 * check("g", g, gt=0.0) * drho * rho_f / check("mu", mu, gt=0.0) ** 2


def karamanev_drag_coefficient(archimedes):
    """Sphere drag coefficient [-] of Karamanev (1996) after Turton and Levenspiel (1986), Eq. (3.47).

    C_D = 432/Ar (1 + 0.047 Ar^(2/3)) + 0.517 / (1 + 154 Ar^(-1/3)); archimedes Ar > 0 from
    :func:`archimedes_number`. Section 5.3: r = 0.015 m, rho_s = 2800 in water -> C_D = 0.458.
    """
    ar = np.asarray(check("archimedes", archimedes, gt=0.0))
    return result(432.0 / ar * (1.0 + 0.047 * ar ** (2.0 / 3.0)) + 0.517 / (1.0 + 154.0 * ar ** (-1.0 / 3.0)))


def reynolds_number(velocity, d, nu=1.0e-6):
    """Particle Reynolds number Re = |w| d / nu [-] of the settling body (section 5.3).

    d > 0 [m] diameter, nu > 0 [m^2/s] kinematic viscosity.
    """
    return result(np.abs(check("velocity", velocity)) * check("d", d, gt=0.0) / check("nu", nu, gt=0.0))


def stokes_drag_coefficient(reynolds):
    """Stokes drag coefficient C_D = 24 / Re [-] of a sphere, valid for 0 < Re < 0.2 (section 3.4.2.1)."""
    return result(24.0 / np.asarray(check("reynolds", reynolds, gt=0.0, lt=0.2)))


def stokes_drag_force(radius, velocity, mu):
    """Stokes drag F = 6 pi mu r_s u_f [N] on a sphere in creeping flow (Re < 0.2), section 3.4.2.1.

    radius > 0 [m]; velocity [m/s] free-stream velocity (signed); mu > 0 [Pa s].
    """
    return result(6.0 * math.pi * check("mu", mu, gt=0.0) * check("radius", radius, gt=0.0) * np.asarray(check("velocity", velocity)))


def newton_drag_coefficient(reynolds):
    """Constant sphere drag coefficient C_D = 0.44 [-] of the Newton regime 500 < Re < 1e5 (section 3.4.2.1)."""
    check("reynolds", reynolds, gt=500.0, lt=1.0e5)
    return 0.44


def cylinder_drag_coefficient(reynolds):
    """Constant cylinder drag coefficient C_D = 1.2 [-] for 2e4 < Re < 1e5 after Roshko (1961), section 5.3."""
    check("reynolds", reynolds, gt=2.0e4, lt=1.0e5)
    return 1.2


def drag_force(velocity, area, rho_f, drag_coefficient):
    """Drag force F_dr = C_D A_perp rho_f |u_f| u_f / 2 [N] (signed along u_f), Eq. (3.46).

    area A_perp > 0 [m^2] projected area (r_s^2 pi for a sphere, d_c per unit length for a cylinder);
    rho_f > 0 [kg/m^3]; drag_coefficient > 0 [-].
    """
    u = np.asarray(check("velocity", velocity))
    return result(check("drag_coefficient", drag_coefficient, gt=0.0) * check("area", area, gt=0.0)
                  * check("rho_f", rho_f, gt=0.0) * 0.5 * np.abs(u) * u)


def terminal_velocity(radius, rho_s, rho_f, drag_coefficient, dim=3, g=9.81):
    """Terminal settling velocity w_s [m/s] of a sphere (dim=3) or cylinder (dim=2), Eqs. (5.2)-(5.5).

    Drag (3.46) balances the submerged weight (3.43): sphere w_s = sqrt(8 r |rho_s - rho_f| g / (3 rho_f C_D))
    (5.3); cylinder w_s = sqrt(pi r |rho_s - rho_f| g / (rho_f C_D)) (5.5). radius > 0 [m]; rho_s >= 0,
    rho_f > 0 [kg/m^3]; drag_coefficient > 0 [-]. The magnitude is returned (rising for rho_s < rho_f).
    Section 5.3: r = 0.015 m, rho_s = 2800: 1.27 m/s (sphere, C_D = 0.44), 0.83 m/s (cylinder, C_D = 1.2).
    """
    dim = check_dim(dim)
    r, cd = check("radius", radius, gt=0.0), check("drag_coefficient", drag_coefficient, gt=0.0)
    rho_f = check("rho_f", rho_f, gt=0.0)
    drho = abs(check("rho_s", rho_s, ge=0.0) - rho_f)
    factor = 8.0 / 3.0 if dim == 3 else math.pi
    return math.sqrt(factor * r * drho * check("g", g, gt=0.0) / (rho_f * cd))


def wall_correction(diameter_to_width):
    """Wall factor gamma_w = w_hat / w = 1 - lambda^1.5 [-] after Di Felice (1996), Eq. (5.6).

    diameter_to_width lambda_w = 2 r / l_f in [0, 1). Section 5.3: lambda = 0.2 -> 0.91, giving 0.76 m/s
    (cylinder) and 1.16 m/s (sphere).
    """
    return result(1.0 - np.asarray(check("diameter_to_width", diameter_to_width, ge=0.0, lt=1.0)) ** 1.5)


def no_void_background_pressure(velocity, rho_f=1000.0, dim=3):
    """Background pressure p_b = |C_p,min| rho_f w^2 / 2 [Pa] that keeps the pressure around a body moving at w
    positive in potential flow, for the settling runs of section 5.3 with the hydrostatic split.

    C_p = 1 - 4 sin^2(theta) around a cylinder (dim=2, min -3), 1 - (9/4) sin^2(theta) around a sphere (dim=3,
    min -5/4). Not a thesis relation: with the hydrostatic pressure split off the SPH pairs
    (``fluid.hydrostatic_split``), the water around a moving body has p' ~ 0, nothing pushes it back onto the
    body and a void opens behind it (measured, docs/settling.md); a background pressure above the largest
    suction keeps it closed. velocity w > 0 [m/s] (e.g. the unhindered terminal velocity, 5.3/5.5);
    rho_f > 0 [kg/m^3]. Section 5.3 (unhindered w_s): 0.834 m/s (2D) -> 1041 Pa, 1.269 m/s (3D) -> 1004 Pa (rho_f = 998.21).
    """
    dim = check_dim(dim)
    w = check("velocity", velocity, gt=0.0)
    cp_min = 3.0 if dim == 2 else 1.25
    return result(cp_min * 0.5 * check("rho_f", rho_f, gt=0.0) * np.asarray(w) ** 2)


def cylinder_drag_coefficient_white(reynolds):
    """Cylinder drag coefficient C_D = 1 + 10 Re^(-2/3) [-] for 1 <= Re <= 2e5, the curve fit of White (2006),
    Viscous Fluid Flow, to the measured C_D(Re) of a circular cylinder in cross flow (within about 10-15 %). Not a
    thesis relation (section 5.3 uses Roshko's constant 1.2 for 2e4 < Re < 1e5): it gives the drag a resolved
    viscous flow should have at its Reynolds number, e.g. Re = 100 -> 1.46, 1e4 -> 1.02. reynolds Re = w d / nu."""
    re = np.asarray(check("reynolds", reynolds, ge=1.0, le=2.0e5))
    return result(1.0 + 10.0 * re ** (-2.0 / 3.0))


def sphere_drag_coefficient_schiller_naumann(reynolds):
    """Sphere drag coefficient C_D = 24/Re (1 + 0.15 Re^0.687) [-] for 0 < Re <= 1000, Schiller and Naumann
    (1933); above 1000 the Newton value 0.44 (section 3.4.2.1). Not a thesis relation (the thesis uses
    Karamanev's (3.47)); it gives the drag of a resolved sphere flow at a given Re, e.g. Re = 100 -> 1.09."""
    re = np.asarray(check("reynolds", reynolds, gt=0.0, le=2.0e5))
    return result(np.where(re <= 1000.0, 24.0 / re * (1.0 + 0.15 * re ** 0.687), 0.44))


def viscous_terminal_velocity(radius, rho_s, rho_f, nu, dim=3, diameter_to_width=0.0, g=9.81):
    """Terminal velocity w_s [m/s] of a sphere (dim=3) or cylinder (dim=2) in a fluid of kinematic viscosity
    nu, with the Re-dependent drag (:func:`sphere_drag_coefficient_schiller_naumann`,
    :func:`cylinder_drag_coefficient_white`) in (5.3)/(5.5), solved for w_s = w(C_D(w d / nu)) by fixed-point
    iteration, times the wall factor (5.6) of diameter_to_width. With water (nu = 1e-6) and lambda_w = 0.2 this
    is about the thesis' target; with a larger (numerical) viscosity it is what a resolved flow at that
    viscosity should give. Re is held inside the fits' range [1, 2e5]. radius > 0 [m]; rho_s, rho_f [kg/m^3];
    nu > 0 [m^2/s]."""
    dim = check_dim(dim)
    r, nu = check("radius", radius, gt=0.0), check("nu", nu, gt=0.0)
    cd_of = cylinder_drag_coefficient_white if dim == 2 else sphere_drag_coefficient_schiller_naumann
    w = terminal_velocity(r, rho_s, rho_f, 1.0, dim=dim, g=g)
    for _ in range(200):
        re = max(w * 2.0 * r / nu, 1.0)
        w_new = terminal_velocity(r, rho_s, rho_f, float(cd_of(min(re, 2.0e5))), dim=dim, g=g)
        if abs(w_new - w) < 1e-12 * w_new:
            break
        w = 0.5 * (w + w_new)
    return float(w_new * wall_correction(diameter_to_width))
