"""SPH relations of Vetsch (2012), section 4.2: kernel, equation of state, initial state, time step."""
import math

import numpy as np

from ._check import check, check_dim, result

__all__ = [
    "gaussian_kernel", "gaussian_kernel_derivative", "neighbour_count", "tait_coefficient", "tait_pressure",
    "sound_speed", "dam_break_reference_velocity", "shallow_water_reference_velocity", "particle_mass",
    "hydrostatic_density", "sph_time_step", "artificial_kinematic_viscosity",
]


def gaussian_kernel(r, h, dim=3):
    """Gaussian kernel W(r, h) = alpha_sigma exp(-r^2/h^2) [1/m^dim], Eq. (4.9).

    alpha_sigma = 1/(h sqrt(pi)), 1/(h^2 pi), 1/(h^3 pi^1.5) in 1, 2, 3 dimensions. r >= 0 is the particle
    distance [m], h > 0 the smoothing length [m]. No cut-off is applied here (the thesis cuts at r = 2h).
    """
    dim = check_dim(dim, (1, 2, 3))
    r = check("r", r, ge=0.0)
    h = check("h", h, gt=0.0)
    return result(np.exp(-(np.asarray(r) / h) ** 2) / (h * math.sqrt(math.pi)) ** dim)


def gaussian_kernel_derivative(r, h, dim=3):
    """Radial derivative dW/dr = -2 r / h^2 W(r, h) [1/m^(dim+1)] of the Gaussian kernel, Eq. (4.10)."""
    return result(-2.0 * np.asarray(check("r", r, ge=0.0)) / check("h", h, gt=0.0) ** 2 * gaussian_kernel(r, h, dim))


def neighbour_count(h_over_ds=1.5, cutoff_over_h=2.0, dim=3, include_self=True):
    """Number of particles [-] of a regular lattice inside the kernel support (section 5.1).

    Definition: the points of a square (2D) or cubic (3D) lattice of spacing ds whose distance from a lattice
    point is at most the cut-off radius ``cutoff_over_h * h_over_ds * ds`` (closed disc/ball, boundary points
    included), counting the particle itself when ``include_self``. For the thesis' Gaussian kernel with
    h = 1.5 ds and cut-off 2h (radius 3 ds) this gives 29 in 2D and 123 in 3D, the figures of section 5.1.
    """
    dim = check_dim(dim, (1, 2, 3))
    radius = check("h_over_ds", h_over_ds, gt=0.0) * check("cutoff_over_h", cutoff_over_h, gt=0.0)
    n = int(math.floor(radius + 1e-9))
    axis = np.arange(-n, n + 1)
    grid = np.meshgrid(*([axis] * dim), indexing="ij")
    r2 = sum(g.astype(float) ** 2 for g in grid)
    count = int(np.count_nonzero(r2 <= radius ** 2 * (1 + 1e-12)))
    return count if include_self else count - 1


def tait_coefficient(c_s, rho0=1000.0, gamma=7.0):
    """Pressure constant B = c_s^2 rho0 / gamma [Pa] of the Tait equation of state, Eq. (4.18).

    c_s > 0 sound speed [m/s], rho0 > 0 reference density [kg/m^3], gamma >= 1 exponent [-] (thesis: 7).
    """
    return check("c_s", c_s, gt=0.0) ** 2 * check("rho0", rho0, gt=0.0) / check("gamma", gamma, ge=1.0)


def tait_pressure(rho, rho0, B, gamma=7.0):
    """Tait equation of state p = B ((rho/rho0)^gamma - 1) [Pa], Eq. (4.17).

    rho > 0 particle density, rho0 > 0 reference density [kg/m^3]; B > 0 [Pa] from Eq. (4.18); gamma >= 1.
    """
    rho = check("rho", rho, gt=0.0)
    ratio = np.asarray(rho) / check("rho0", rho0, gt=0.0)
    return result(check("B", B, gt=0.0) * (ratio ** check("gamma", gamma, ge=1.0) - 1.0))


def sound_speed(u_ref, mach=0.1):
    """Numerical sound speed c_s = u_ref / Ma [m/s], Eq. (4.19): c_s = 10 u_ref for Ma = 0.1.

    u_ref > 0 reference velocity [m/s] (see :func:`dam_break_reference_velocity`); 0 < mach < 1.
    """
    return check("u_ref", u_ref, gt=0.0) / check("mach", mach, gt=0.0, lt=1.0)


def dam_break_reference_velocity(depth, g=9.81):
    """Reference velocity u_ref = sqrt(2 g H0) [m/s] for a dam break of depth H0 (section 4.2.3.2).

    The thesis' cases use it as the conservative estimate c_s = 10 sqrt(2 g h_f) (sections 5.2-5.4).
    """
    return math.sqrt(2.0 * check("g", g, gt=0.0) * check("depth", depth, gt=0.0))


def shallow_water_reference_velocity(depth, g=9.81):
    """Reference velocity u_ref = sqrt(g h_f) [m/s], the shallow-water wave speed (section 4.2.3.2)."""
    return math.sqrt(check("g", g, gt=0.0) * check("depth", depth, gt=0.0))


def particle_mass(ds, dim, rho0=1000.0):
    """Fluid particle mass m_a = rho0 ds^dim [kg, kg/m in 2D], Eq. (4.37).

    ds > 0 initial particle spacing [m]; rho0 > 0 [kg/m^3] (pass the hydrostatic density of Eq. (4.39)
    for a pressurised start, as the thesis does).
    """
    dim = check_dim(dim, (1, 2, 3))
    return result(check("rho0", rho0, gt=0.0) * check("ds", ds, gt=0.0) ** dim)


def hydrostatic_density(z, depth, rho0, B, gamma=7.0, g=9.81):
    """Initial density rho_a0 = rho0 (1 + rho0 g (H0 - z) / B)^(1/gamma) [kg/m^3], Eq. (4.39).

    Combines the hydrostatic pressure (4.38) with the equation of state (4.17). z [m] height above the
    bottom with 0 <= z <= H0 = depth [m]; B > 0 [Pa] from Eq. (4.18).
    """
    depth = check("depth", depth, gt=0.0)
    z = check("z", z, ge=0.0, le=depth, hint="[0, depth]")
    rho0 = check("rho0", rho0, gt=0.0)
    p = rho0 * check("g", g, gt=0.0) * (depth - np.asarray(z))
    return result(rho0 * (1.0 + p / check("B", B, gt=0.0)) ** (1.0 / check("gamma", gamma, ge=1.0)))


def sph_time_step(h, c_s, u_max=0.0, nu=None, a_max=None, alpha_s=0.25):
    """SPH time step dt = alpha_s min(h/u_ref, h^2/nu, sqrt(h/a_max)) [s], Eq. (4.46).

    u_ref = max(u_max, c_s) as in section 4.2.7.2; the viscous (nu [m^2/s]) and acceleration (a_max [m/s^2])
    limits are applied only when given. alpha_s in (0, 1]; the thesis quotes 0.125 to 0.5 and prefers 0.25.
    """
    h = check("h", h, gt=0.0)
    u_ref = max(check("u_max", u_max, ge=0.0), check("c_s", c_s, gt=0.0))
    limits = [h / u_ref]
    if nu is not None:
        limits.append(h * h / check("nu", nu, gt=0.0))
    if a_max is not None:
        limits.append(math.sqrt(h / check("a_max", a_max, gt=0.0)))
    return check("alpha_s", alpha_s, gt=0.0, le=1.0) * min(limits)


def artificial_kinematic_viscosity(alpha, h, c_s, dim=2, approaching_only=True):
    """Shear viscosity nu [m^2/s] of the artificial viscosity (4.25) with beta = 0: alpha h c_s / (2 (dim + 2))
    when it acts on every pair (Monaghan 2005, the continuum limit of the pair sum), half of it,
    alpha h c_s / (4 (dim + 2)), with (4.25)'s switch (only approaching pairs, (u_a - u_b).(r_a - r_b) < 0, as in
    the thesis and LAMMPS' sph/taitwater): in a shear flow half of the neighbour pairs approach.

    alpha >= 0 [-]; h > 0 [m] the smoothing length of mu_ab in (4.25) (lmpsed passes LAMMPS alpha/2 with its
    support 2h, the same product); c_s > 0 [m/s]. Measured in plane Poiseuille flow (tests/test_sph_viscosity.py):
    0.963 (2D) and 0.956 (3D) of the half. Section 5.3 (alpha = 0.01, h = 1.5 ds, c_s = 24 m/s, 2D): 2.25e-4 m^2/s
    at ds = 0.01, 2.8e-5 (28 times water's) at ds = 0.00125.
    """
    dim = check_dim(dim)
    nu = check("alpha", alpha, ge=0.0) * check("h", h, gt=0.0) * check("c_s", c_s, gt=0.0) / (2.0 * (dim + 2))
    return 0.5 * nu if approaching_only else nu
