"""Shared pieces of the tests of the MLJ plugin styles (pair mlj, fix wall/mlj): closed forms of the
thesis (Vetsch 2012, section 4.4 and appendix A.3), written here independently of the plugin and of
``lmpsed.physics``, and deck builders for minimal systems."""
from __future__ import annotations

import math

from lmpsed.engine import Engine


# ---------------------------------------------------------------------------------------------------------
# closed forms. Sign: F > 0 repulsive (pushes the fluid particle away from the wall / sphere).
# The thesis' U (4.119, 4.121, 8.22, 8.24) is int_0^x F, so dU/ddelta = +F; the potential energy that LAMMPS
# tallies is V = U(D_w) - U(delta) (zero at the cut-off, F = -dV/ddelta).
# ---------------------------------------------------------------------------------------------------------
def wall_force(d, k, d0, D):
    """(4.118); (4.120) when D == d0."""
    if d >= D:
        return 0.0
    if D == d0:
        return k / d0 ** 4 * (d0 - d) ** 4
    return k / (D ** 2 * (2 * D - d0) * d0) * ((D - d) ** 4 - (D - d0) ** 2 * (D - d) ** 2)


def wall_U(d, k, d0, D):
    """(4.119); (4.121) when D == d0."""
    if D == d0:
        return k / d0 ** 4 * (d ** 5 / 5 - d ** 4 * d0 + 2 * d ** 3 * d0 ** 2 - 2 * d ** 2 * d0 ** 3 + d * d0 ** 4)
    c = k / (D ** 2 * (2 * D - d0) * d0)
    return c * (d ** 5 / 5 - D * d ** 4 + D ** 2 * d * (2 * D - d0) * d0
                - D * d ** 2 * (D ** 2 + 2 * D * d0 - d0 ** 2) + d ** 3 / 3 * (5 * D ** 2 + 2 * D * d0 - d0 ** 2))


def wall_energy(d, k, d0, D):
    return 0.0 if d >= D else wall_U(D, k, d0, D) - wall_U(d, k, d0, D)


def sphere_force(d, k, d0, D, rs):
    """(8.21); (8.23) when D == d0. d: distance from the sphere surface."""
    if d >= D:
        return 0.0
    if D == d0:
        return k / (d0 + rs) ** 4 * (d0 - d) ** 4
    return k * (d - D) ** 2 * (d - d0) * (d - 2 * D + d0) / ((D + rs) ** 2 * (2 * D - d0 + rs) * (d0 + rs))


def sphere_U(d, k, d0, D, rs):
    """(8.22) -- with a plus sign before the cubic term (the printed minus contradicts (8.21) and the wall
    form (4.119)); (8.24) when D == d0."""
    x, X0, XR = d + rs, d0 + rs, D + rs
    if D == d0:
        return k / X0 ** 4 * (x ** 5 / 5 - x ** 4 * X0 + 2 * x ** 3 * X0 ** 2 - 2 * x ** 2 * X0 ** 3 + x * X0 ** 4)
    c = k / (XR ** 2 * (2 * D - d0 + rs) * X0)
    return c * (x ** 5 / 5 - x ** 4 * XR + x * XR ** 2 * (2 * D - d0 + rs) * X0
                - x ** 2 * XR * (XR ** 2 + 2 * XR * X0 - X0 ** 2) + x ** 3 / 3 * (5 * XR ** 2 + 2 * XR * X0 - X0 ** 2))


def sphere_energy(d, k, d0, D, rs):
    return 0.0 if d >= D else sphere_U(D, k, d0, D, rs) - sphere_U(d, k, d0, D, rs)


def kgrad_gamma(d, h, cs):
    """(4.131), q = delta/h, beta_k = 0.02 c_s^2 / delta."""
    q = d / h
    beta = 0.02 * cs ** 2 / d
    if q <= 2 / 3:
        return beta * 2 / 3
    if q <= 1:
        return beta * (2 * q - 1.5 * q * q)
    if q < 2:
        return beta * 0.5 * (2 - q) ** 2
    return 0.0


def kgrad_force(d, m_w, rho_f, rho_w, h, cs):
    """(4.130)."""
    a = rho_f / rho_w
    return a / (1 + a) * m_w * kgrad_gamma(d, h, cs)


def kgrad_energy(d, m_w, rho_f, rho_w, h, cs):
    """V = int_d^{2h} F by quadrature of (4.130) (no closed form needed)."""
    from scipy.integrate import quad

    pts = [p for p in (2 * h / 3, h) if d < p < 2 * h]
    val, _ = quad(lambda s: kgrad_force(s, m_w, rho_f, rho_w, h, cs), d, 2 * h, points=pts or None,
                  epsabs=0, epsrel=1e-12, limit=200)
    return val


# ---------------------------------------------------------------------------------------------------------
# decks
# ---------------------------------------------------------------------------------------------------------
def header(ntypes=2, box=(-1, 1, -1, 1, -1, 1), boundary="f f f", newton="on", processors=None, skin=0.01):
    lines = [
        "units si",
        "dimension 3",
        f"newton {newton}",
        f"boundary {boundary}",
        "atom_style hybrid sphere sph",
        "atom_modify map array",
        "comm_modify vel yes",
    ]
    if processors:
        lines.append(f"processors {processors}")
    lines += [
        "region box block " + " ".join(str(b) for b in box),
        f"create_box {ntypes} box",
        "mass * 1.0",
        f"neighbor {skin} bin",
        "neigh_modify delay 0 every 1 check yes",
    ]
    return "\n".join(lines) + "\n"


def engine() -> Engine:
    return Engine()


def atom_vec(e: Engine, name: str, n: int | None = None):
    """Copy of a per-atom array ordered by atom ID (single rank)."""
    import numpy as np

    ids = e.lmp.numpy.extract_atom("id")
    nloc = e.lmp.extract_global("nlocal")
    arr = np.array(e.lmp.numpy.extract_atom(name)[:nloc])
    order = np.argsort(ids[:nloc])
    return arr[order]


def fix_scalar(e: Engine, fid: str) -> float:
    return float(e.lmp.extract_fix(fid, 0, 0))


def fix_vector(e: Engine, fid: str, i: int) -> float:
    return float(e.lmp.extract_fix(fid, 0, 1, i))


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def fmt(x):
    return repr(float(x))


PI = math.pi
