"""Hydrostatic forces on a bed sphere of Vetsch (2012), section 3.4.1, Eqs. (3.40)-(3.45)."""
import math

from ._check import check, check_differ, check_dim

__all__ = ["body_volume", "buoyancy_force", "submerged_weight", "hydrostatic_bed_force",
           "hydrostatic_force_difference", "hydrostatic_force_ratio"]


def body_volume(radius, dim=3):
    """Volume V_s of Eqs. (3.42)-(3.43): sphere 4/3 pi r^3 [m^3] (dim=3), cylinder pi r^2 [m^2 per m] (dim=2)."""
    dim = check_dim(dim)
    r = check("radius", radius, gt=0.0)
    return 4.0 / 3.0 * math.pi * r ** 3 if dim == 3 else math.pi * r * r


def buoyancy_force(volume, rho_f=1000.0, g=9.81):
    """Buoyancy F_b = rho_f g V_s [N] (Archimedes), upwards, Eq. (3.42); volume > 0 [m^3]."""
    return check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0) * check("volume", volume, gt=0.0)


def submerged_weight(radius, rho_s, rho_f=1000.0, dim=3, g=9.81):
    """Submerged weight F_g* = (rho_s - rho_f) g V_s [N, N/m in 2D], downwards when positive, Eq. (3.43).

    Sphere (dim=3) or cylinder per unit length (dim=2) of radius > 0 [m]; rho_s >= 0, rho_f > 0 [kg/m^3].
    Negative for bodies lighter than the fluid. Tab. 5-4: r = 0.015 m, rho_s = 2800: 12.482 N/m (2D), 0.250 N (3D).
    """
    v = body_volume(radius, dim)
    return (check("rho_s", rho_s, ge=0.0) - check("rho_f", rho_f, gt=0.0)) * check("g", g, gt=0.0) * v


def hydrostatic_bed_force(diameter, depth, rho_f=1000.0, g=9.81):
    """Hydrostatic force F_h = rho_f g pi d^2 / 4 (h_f - d/3) [N] on a sphere sealed onto the bed, Eq. (3.40).

    The weight of the water above a hemisphere of diameter d > 0 [m] set onto the bottom (Fig. 3-4a),
    downwards; depth h_f >= d / 2 [m] (the sphere is submerged).
    """
    d = check("diameter", diameter, gt=0.0)
    h = check("depth", depth, ge=0.5 * d, hint="[diameter/2, inf)")
    return check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0) * math.pi * d * d / 4.0 * (h - d / 3.0)


def hydrostatic_force_difference(diameter, depth, rho_f=1000.0, g=9.81):
    """Difference |F_gh - F_g*| = |F_h - F_b| = rho_f g pi d^2 (d + 3 h_f) / 12 [N], Eq. (3.44)."""
    d = check("diameter", diameter, gt=0.0)
    h = check("depth", depth, ge=0.5 * d, hint="[diameter/2, inf)")
    return check("rho_f", rho_f, gt=0.0) * check("g", g, gt=0.0) * math.pi * d * d * (d + 3.0 * h) / 12.0


def hydrostatic_force_ratio(diameter, depth, rho_s, rho_f=1000.0):
    """Ratio F_gh / F_g* = (3 rho_f h_f + d (2 rho_s - rho_f)) / (2 d (rho_s - rho_f)) [-], Eq. (3.45).

    Force on a sphere sealed onto the bed (weight + hydrostatic load, 3.41) over its submerged weight
    (3.43, V_s = pi d^3 / 6). rho_s > rho_f > 0 [kg/m^3]; depth >= d/2 [m]. Section 3.4.1: d = 0.03 m,
    h_f = 0.5 m, rho_s = 2800 -> about 15.
    """
    d = check("diameter", diameter, gt=0.0)
    h = check("depth", depth, ge=0.5 * d, hint="[diameter/2, inf)")
    rho_f = check("rho_f", rho_f, gt=0.0)
    rho_s = check("rho_s", rho_s, gt=0.0)
    check_differ("rho_s", rho_s, "rho_f", rho_f)
    rho_s = check("rho_s", rho_s, gt=rho_f, hint="(rho_f, inf)")
    return (3.0 * rho_f * h + d * (2.0 * rho_s - rho_f)) / (2.0 * d * (rho_s - rho_f))
