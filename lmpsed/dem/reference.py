"""Analytic single-grain references, and the thesis' own friction and rolling laws where LAMMPS differs.

LAMMPS (what :mod:`lmpsed.dem.granular` maps to):
- rolling: ``rolling sds``, a spring-dashpot capped at the torque mu_roll |F_n| R* = mu_r |F_n|; a rolling
  grain feels the constant cap, so a = -(5/7) mu_r g / r on a plane and it stops at t = v0 / |a|, then the
  spring holds it (static rolling resistance up to tan(theta) = mu_r / r on an incline);
- friction: tangential spring capped at mu |F_n|: sticking (no creep) below the cap, sliding at exactly
  mu |F_n| above it.

Thesis (Vetsch 2012):
- rolling (Eq. 4.96): M = mu_r |F_n| tanh(eta |omega|), no spring: the same constant torque while
  eta |omega| >> 1, a smooth exponential tail to rest, and no static part: on an incline below the limit
  a grain keeps rolling at omega = atanh(r tan(theta) / mu_r) / eta instead of resting;
- kinetic friction (Eq. 4.90): F = mu_k |F_n| tanh(eta v_cs) with v_cs the slip (creep) speed (4.91): full
  friction only once v_cs >> 1/eta; with eta = 10 s/m that is ~0.2 m/s, so a grain starting to slide feels
  less friction than the Coulomb value for a while.

Functions here integrate those laws for one sphere (moment of inertia 2/5 m r^2) so that tests and the docs
can state the measured difference.
"""
from __future__ import annotations

import math

__all__ = ["incline_acceleration", "rolling_deceleration", "rolling_stop_time", "rolling_stop_distance",
           "thesis_rolling_omega", "thesis_rolling_stop_distance", "thesis_incline_creep_omega",
           "thesis_kinetic_slide"]

G = 9.81


def incline_acceleration(theta_deg: float, mu: float, g: float = G) -> tuple[float, str]:
    """Acceleration along the slope of a solid sphere released on an incline with Coulomb friction mu:
    (5/7) g sin(theta) rolling while tan(theta) <= 7/2 mu, else g (sin(theta) - mu cos(theta)) sliding."""
    th = math.radians(theta_deg)
    if math.tan(th) <= 3.5 * mu:
        return 5.0 / 7.0 * g * math.sin(th), "rolling"
    return g * (math.sin(th) - mu * math.cos(th)), "sliding"


def rolling_deceleration(mu_r: float, radius: float, g: float = G) -> float:
    """|a| = (5/7) mu_r g / r of a sphere rolling on a plane against the constant torque mu_r m g."""
    return 5.0 / 7.0 * mu_r * g / radius


def rolling_stop_time(v0, mu_r, radius, g=G):
    return v0 / rolling_deceleration(mu_r, radius, g)


def rolling_stop_distance(v0, mu_r, radius, g=G):
    return v0 * v0 / (2.0 * rolling_deceleration(mu_r, radius, g))


def thesis_rolling_omega(t, omega0, mu_r, radius, eta, g=G):
    """omega(t) under the thesis torque (4.96) for a sphere rolling without slip on a plane:
    (7/5) m r^2 domega/dt = -mu_r m g tanh(eta omega)  =>  sinh(eta omega) = sinh(eta omega0) exp(-A eta t),
    A = 5 mu_r g / (7 r^2)."""
    A = 5.0 * mu_r * g / (7.0 * radius * radius)
    x, y = eta * omega0, A * eta * t
    if x < 30.0:
        return math.asinh(math.sinh(x) * math.exp(-y)) / eta
    z = x - y - math.log(2.0)  # sinh(x) = e^x / 2 to double precision
    return (z + math.log(2.0) if z > 30.0 else math.asinh(math.exp(z))) / eta


def thesis_rolling_stop_distance(v0, mu_r, radius, eta, g=G, n=20000):
    """Distance rolled to (practical) rest, omega < 1e-6 omega0, under the thesis torque (4.96)."""
    w0 = v0 / radius
    A = 5.0 * mu_r * g / (7.0 * radius * radius)
    t_end = w0 / A + math.log(1e6 * max(1.0, eta * w0)) / (A * eta)
    dt = t_end / n
    s = 0.0
    for i in range(n):  # midpoint rule
        s += thesis_rolling_omega((i + 0.5) * dt, w0, mu_r, radius, eta, g) * dt
    return s * radius


def thesis_incline_creep_omega(theta_deg, mu_r, radius, eta, g=G):
    """Steady rolling speed omega [rad/s] of a sphere on an incline under the thesis torque (4.96) where
    LAMMPS' sds spring holds it at rest (r tan(theta) < mu_r): mu_r tanh(eta omega) = r tan(theta)."""
    x = radius * math.tan(math.radians(theta_deg)) / mu_r
    if x >= 1.0:
        return math.inf  # beyond the rolling limit: accelerates in both models
    return math.atanh(x) / eta


def thesis_kinetic_slide(theta_deg, mu, radius, eta, t_end, g=G, dt=1e-5):
    """A sphere released at rest on an incline with the thesis' tanh kinetic friction (4.90) and no
    sticking spring: returns (v, r omega) at t_end. m dv/dt = m g sin - F, (2/5) m r domega/dt = F,
    F = mu m g cos tanh(eta (v - r omega))."""
    th = math.radians(theta_deg)
    v = wr = 0.0
    for _ in range(int(round(t_end / dt))):
        def rhs(v, wr):
            f = mu * g * math.cos(th) * math.tanh(eta * (v - wr))
            return g * math.sin(th) - f, 2.5 * f
        a1, b1 = rhs(v, wr)
        a2, b2 = rhs(v + 0.5 * dt * a1, wr + 0.5 * dt * b1)
        a3, b3 = rhs(v + 0.5 * dt * a2, wr + 0.5 * dt * b2)
        a4, b4 = rhs(v + dt * a3, wr + dt * b3)
        v += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        wr += dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
    return v, wr
