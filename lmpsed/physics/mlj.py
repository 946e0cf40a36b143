"""Fluid-structure normal forces of Vetsch (2012), section 4.4.1 and appendix A.3/A.4.

Modified Lennard-Jones (MLJ) law of Mueller et al. (2004), Eq. (4.116), written in the wall distance delta:

* fluid-triangle (wall), r_s = 0: delta_w = r_ij/2, delta_w0 = r_0/2, D_w = R/2 (4.117) -> Eqs. (4.118)-(4.129);
* fluid-sphere, r_s > 0: delta_w = r_ij - r_s (distance from the sphere surface), delta_w0 = r_0 - r_s,
  D_w = R - r_s (8.20) -> Eqs. (8.21)-(8.30).

Both cases are one formula in x = delta + r_s, X0 = d_w0 + r_s, XR = D_w + r_s:
F = k ((XR - x)^4 - (XR - X0)^2 (XR - x)^2) / (XR^2 (2 XR - X0) X0), repulsive (> 0) for delta < d_w0,
attractive between d_w0 and the cut-off D_w, zero beyond. D_w = d_w0 is the repulsive-only law
(4.120, 8.23). Force signs: positive pushes the fluid particle away from the wall or sphere.

Potentials: the thesis' U (4.119, 8.22, 8.34) is the integral of F from x = 0, so dU/d(delta) = +F and U is
set to 0 beyond D_w (a jump unless U(D_w) = 0). :func:`mlj_energy` is the potential energy consistent with
the force, V = U(D_w) - U(delta), zero at and beyond the cut-off, F = -dV/d(delta); the LAMMPS plugin uses V.
"""
import numpy as np

from ._check import check, result

__all__ = [
    "mlj_force", "mlj_potential_thesis", "mlj_energy", "mlj_potential_approx", "mlj_equilibrium_distance",
    "mlj_stiffness", "mlj_stiffness_for_ratio", "mlj_min_stiffness", "kernel_gradient_function",
    "kernel_gradient_wall_force", "kernel_gradient_wall_density", "lennard_jones_potential", "lennard_jones_force",
    "monaghan_wall_force", "monaghan_wall_potential",
]


def _mlj_args(delta, k, d_w0, D_w, r_s):
    r_s = check("r_s", r_s, ge=0.0)
    d_w0 = check("d_w0", d_w0, gt=0.0)
    D_w = check("D_w", D_w, ge=d_w0, hint="[d_w0, inf)")
    delta = check("delta", delta, ge=-r_s, hint="[-r_s, inf)")
    return np.asarray(delta), check("k", k, gt=0.0), d_w0 + r_s, D_w + r_s, r_s


def mlj_force(delta, k, d_w0, D_w, r_s=0.0):
    """MLJ normal force F(delta) [N], Eqs. (4.118), (4.120) for a wall (r_s = 0) and (8.21), (8.23) for a sphere.

    delta [m]: distance of the fluid particle from the wall (r_s = 0) or from the surface of a sphere of radius
    r_s [m], delta >= -r_s; k > 0 [N] force at r_ij = 0 (at delta = 0 for the wall); d_w0 > 0 [m] distance of
    zero force; D_w >= d_w0 [m] cut-off (D_w = d_w0: repulsive only). Vectorised over delta.
    With r_s = 0 and (delta, d_w0, D_w) = (r_ij, r_0, R) the same expression is Mueller's law in the particle
    distance itself, Eqs. (4.116), (8.35).
    """
    delta, k, x0, xr, r_s = _mlj_args(delta, k, d_w0, D_w, r_s)
    u = xr - (delta + r_s)
    f = k * (u ** 4 - (xr - x0) ** 2 * u ** 2) / (xr ** 2 * (2.0 * xr - x0) * x0)
    return result(np.where(u > 0.0, f, 0.0))


def _u_poly(x, k, x0, xr):
    """Thesis potential (8.34) in x = r_ij-like coordinate: integral of the force from x = 0."""
    c = k / (xr ** 2 * (2.0 * xr - x0) * x0)
    return c * (x ** 5 / 5.0 - x ** 4 * xr + x * xr ** 2 * (2.0 * xr - x0) * x0
                - x ** 2 * xr * (xr ** 2 + 2.0 * xr * x0 - x0 ** 2) + x ** 3 / 3.0 * (5.0 * xr ** 2 + 2.0 * xr * x0 - x0 ** 2))


def mlj_potential_thesis(delta, k, d_w0, D_w, r_s=0.0):
    """MLJ potential U(delta) [J, J/m in 2D] as printed, Eqs. (4.119), (4.121) (wall) and (8.22), (8.24) (sphere).

    U is the integral of :func:`mlj_force` from r_ij = 0 (delta = -r_s; delta = 0 for the wall), so
    dU/d(delta) = +F, and U = 0 for delta > D_w as the thesis states (a jump at the cut-off; at delta = D_w
    the polynomial value is kept, so that U(d_w0) = k (d_w0 + r_s)/5 for the repulsive law, Eqs. 4.122, 8.25). Note: Eq. (8.22) is printed with a minus
    sign before its cubic term; the integral of (8.21) and the wall form (4.119, 8.34) have a plus sign,
    which is implemented here. Arguments as for :func:`mlj_force`.
    """
    delta, k, x0, xr, r_s = _mlj_args(delta, k, d_w0, D_w, r_s)
    x = delta + r_s
    return result(np.where(x <= xr, _u_poly(x, k, x0, xr), 0.0))


def mlj_energy(delta, k, d_w0, D_w, r_s=0.0):
    """MLJ potential energy V(delta) = U(D_w) - U(delta) [J, J/m in 2D] with U of Eqs. (4.119), (8.22), zero beyond D_w.

    Consistent with the force: F = -dV/d(delta) (:func:`mlj_force`); U from Eqs. (4.119) / (8.22) (see
    :func:`mlj_potential_thesis`). For the repulsive law (D_w = d_w0) V(0) = k d_w0 / 5 at the wall (4.122).
    This is the form the LAMMPS plugin uses. Arguments as for :func:`mlj_force`.
    """
    delta, k, x0, xr, r_s = _mlj_args(delta, k, d_w0, D_w, r_s)
    x = delta + r_s
    return result(np.where(x < xr, _u_poly(xr, k, x0, xr) - _u_poly(x, k, x0, xr), 0.0))


def mlj_potential_approx(delta, k, d_w0):
    """Approximation U(d_w) ~ tanh(4.1 d_w / d_w0) U(d_w0) [J] of the repulsive wall potential (4.121), Eq. (8.41).

    U(d_w0) = k d_w0 / 5 (4.122); valid for 0 <= delta <= d_w0.
    """
    d_w0 = check("d_w0", d_w0, gt=0.0)
    delta = check("delta", delta, ge=0.0, le=d_w0, hint="[0, d_w0]")
    return result(np.tanh(4.1 * np.asarray(delta) / d_w0) * check("k", k, gt=0.0) * d_w0 / 5.0)


def mlj_equilibrium_distance(force, k, d_w0, r_s=0.0):
    """Equilibrium distance d_weq = d_w0 - (d_w0 + r_s) (F/k)^(1/4) [m] of the repulsive MLJ law, Eqs. (4.123), (8.26).

    force F in [0, k] [N] static load balanced by the wall (r_s = 0, Eq. 4.123) or sphere (8.26); k > 0 [N];
    d_w0 > 0 [m]; r_s >= 0 [m]. For a sphere the result is negative when F exceeds the force at its surface.
    """
    k = check("k", k, gt=0.0)
    f = check("force", force, ge=0.0, le=k, hint="[0, k]")
    d_w0, r_s = check("d_w0", d_w0, gt=0.0), check("r_s", r_s, ge=0.0)
    return result(d_w0 - (d_w0 + r_s) * (np.asarray(f) / k) ** 0.25)


def mlj_stiffness(force, d_w0, d_weq, r_s=0.0):
    """Repulsive MLJ stiffness k = F ((d_w0 + r_s) / (d_w0 - d_weq))^4 [N] for a wanted d_weq, Eqs. (4.125), (8.28).

    force F > 0 [N]; d_w0 > 0 [m]; d_weq in [-r_s, d_w0) [m]; r_s >= 0 (0: wall, Eq. 4.125; sphere: 8.28).
    For d_weq = d_w0 / 2 at a wall k = 16 F (4.128), at a sphere k = 16 F ((d_w0 + r_s)/d_w0)^4 (8.30).
    """
    f = check("force", force, gt=0.0)
    d_w0, r_s = check("d_w0", d_w0, gt=0.0), check("r_s", r_s, ge=0.0)
    d_weq = check("d_weq", d_weq, ge=-r_s, lt=d_w0, hint="[-r_s, d_w0)")
    return result(f * ((d_w0 + r_s) / (d_w0 - np.asarray(d_weq))) ** 4)


def mlj_stiffness_for_ratio(force, h, psi_eq, r_s=0.0):
    """MLJ stiffness k = F ((h + r) / (h (1 - psi_eq)))^4 [N] of the buoyancy and settling cases, Eq. (5.1).

    Eq. (8.28) with d_w0 = h (smoothing length [m]) and d_weq = psi_eq h; psi_eq in [0, 1); sphere radius
    r_s >= 0 [m]; force F > 0 [N] (section 5.2: F = (h_f - z_s) rho_f g ds^(dim-1)).
    """
    h = check("h", h, gt=0.0)
    return mlj_stiffness(force, h, check("psi_eq", psi_eq, ge=0.0, lt=1.0) * h, r_s)


def mlj_min_stiffness(mass, d_w0, u_w, r_s=0.0, g=9.81):
    """Minimum MLJ stiffness k_min = 5 m (g d_w0 + u_w^2/2) / (d_w0 + r_s) [N], Eqs. (4.127), (8.29).

    Balances the energy m g d_w0 + m u_w^2 / 2 (4.126) of a body of mass > 0 [kg] approaching at u_w >= 0
    [m/s] with the repulsive potential maximum k (d_w0 + r_s)/5 (4.122, 8.25). r_s = 0 gives (4.127):
    k_min = 5 m (g + u_w^2 / (2 d_w0)).
    """
    d_w0, r_s = check("d_w0", d_w0, gt=0.0), check("r_s", r_s, ge=0.0)
    return 5.0 * check("mass", mass, gt=0.0) * (check("g", g, ge=0.0) * d_w0 + 0.5 * check("u_w", u_w, ge=0.0) ** 2) / (d_w0 + r_s)


def kernel_gradient_function(delta, h, c_s):
    """Cubic-spline-gradient shaped function Gamma_g(delta) [m/s^2], Eq. (4.131), of Monaghan et al. (2003).

    q = delta / h; Gamma = beta (2/3 for q <= 2/3; 2q - 1.5 q^2 for q <= 1; 0.5 (2 - q)^2 for q < 2; else 0)
    with beta = 0.02 c_s^2 / delta. delta > 0 [m] distance to the wall, h > 0 [m], c_s > 0 [m/s].
    """
    delta, h = np.asarray(check("delta", delta, gt=0.0)), check("h", h, gt=0.0)
    q = delta / h
    shape = np.where(q <= 2.0 / 3.0, 2.0 / 3.0,
                     np.where(q <= 1.0, 2.0 * q - 1.5 * q * q, np.where(q < 2.0, 0.5 * (2.0 - q) ** 2, 0.0)))
    return result(0.02 * check("c_s", c_s, gt=0.0) ** 2 / delta * shape)


def kernel_gradient_wall_force(delta, m_w, rho_f, rho_w, h, c_s):
    """Kernel-gradient wall force F = alpha_g / (1 + alpha_g) m_w Gamma_g(delta) [N], Eq. (4.130).

    alpha_g = rho_f / rho_w; m_w > 0 [kg] boundary particle mass, rho_f, rho_w > 0 [kg/m^3]; Gamma_g from
    Eq. (4.131) (:func:`kernel_gradient_function`). Vectorised over delta.
    """
    alpha = check("rho_f", rho_f, gt=0.0) / check("rho_w", rho_w, gt=0.0)
    return result(alpha / (1.0 + alpha) * check("m_w", m_w, gt=0.0) * kernel_gradient_function(delta, h, c_s))


def kernel_gradient_wall_density(force, delta_eq, m_w, rho_f, h, c_s):
    """Boundary-particle density rho_w [kg/m^3] that balances a static force F at delta_eq, Eq. (4.132).

    Inverse of :func:`kernel_gradient_wall_force`: rho_w = rho_f (m_w Gamma_g - F) / F, which requires
    0 < F < m_w Gamma_g(delta_eq). Note: the thesis prints (4.132) as rho_w = -F rho_f / (F - m_w Gamma_g),
    i.e. rho_f F / (m_w Gamma_g - F), which inverts (4.130) only if alpha_g were rho_w / rho_f; the form here
    is the one consistent with (4.130) as printed (section 5.2 uses q = delta_eq / h = 1/2, m_w = fluid mass).
    """
    gamma = check("m_w", m_w, gt=0.0) * kernel_gradient_function(check("delta_eq", delta_eq, gt=0.0), h, c_s)
    f = check("force", force, gt=0.0, lt=gamma, hint="(0, m_w Gamma_g(delta_eq))")
    return check("rho_f", rho_f, gt=0.0) * (gamma - f) / f


def lennard_jones_potential(r, epsilon, sigma, n=12, m=6):
    """Lennard-Jones potential U = alpha eps ((sigma/r)^n - (sigma/r)^m) [J], Eq. (4.74).

    alpha = (n^n / m^m)^(1/(n-m)) / (n - m) (4 for n = 12, m = 6); r > 0 [m]; epsilon > 0 [J] depth;
    sigma > 0 [m]; n > m > 0.
    """
    m = check("m", m, gt=0.0)
    n = check("n", n, gt=m, hint="(m, inf)")
    alpha = (n ** n / m ** m) ** (1.0 / (n - m)) / (n - m)
    x = check("sigma", sigma, gt=0.0) / np.asarray(check("r", r, gt=0.0))
    return result(alpha * check("epsilon", epsilon, gt=0.0) * (x ** n - x ** m))


def lennard_jones_force(r, epsilon, r0):
    """12-6 Lennard-Jones force in terms of its zero r0 = 2^(1/6) sigma [N], Eqs. (4.75), (4.76), (8.31).

    Returned as the radial force -dU/dr = 12 eps / r ((r0/r)^12 - (r0/r)^6), positive for repulsion
    (r < r0); the thesis prints the same magnitude as a vector along e_ij. r > 0 [m], epsilon > 0 [J], r0 > 0 [m].
    """
    x = check("r0", r0, gt=0.0) / np.asarray(check("r", r, gt=0.0))
    return result(12.0 * check("epsilon", epsilon, gt=0.0) / np.asarray(r) * (x ** 12 - x ** 6))


def monaghan_wall_force(r, r0, k, p1=4, p2=2):
    """Monaghan's (1994) Lennard-Jones wall force F = k / r ((r0/r)^p1 - (r0/r)^p2) [N], Eq. (8.32).

    Positive (repulsive) for r < r0 when p1 > p2 (4 and 2 in most of Monaghan's runs; 12 and 6 similar).
    Monaghan applies it for r < r0 only; the formula is returned for every r > 0 [m]. r0 > 0 [m], k > 0 [N m].
    """
    p2 = check("p2", p2, gt=0.0)
    p1 = check("p1", p1, gt=p2, hint="(p2, inf)")
    x = check("r0", r0, gt=0.0) / np.asarray(check("r", r, gt=0.0))
    return result(check("k", k, gt=0.0) / np.asarray(r) * (x ** p1 - x ** p2))


def monaghan_wall_potential(r, r0, k, p1=4, p2=2):
    """Potential U = k ((r0/r)^p2 / p2 - (r0/r)^p1 / p1) [J] of Monaghan's wall force, Eq. (8.33).

    Thesis convention as for the MLJ potential: dU/dr = +F of :func:`monaghan_wall_force`.
    """
    p2 = check("p2", p2, gt=0.0)
    p1 = check("p1", p1, gt=p2, hint="(p2, inf)")
    x = check("r0", r0, gt=0.0) / np.asarray(check("r", r, gt=0.0))
    return result(check("k", k, gt=0.0) * (x ** p2 / p2 - x ** p1 / p1))
