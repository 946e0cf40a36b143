"""DEM time step from the contact time (Vetsch 2012, Eqs. 4.104-4.108, 4.99) and the softened Young's
modulus of section 4.3.7 (Eqs. 4.109-4.112), reported per case.

Hertz closed form (no gravity), for effective modulus E*, radius R*, mass m* and approach speed v:
delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  t_c = C delta_max / v,  C = 4/5 sqrt(pi) Gamma(2/5) /
Gamma(9/10) = 2.9432.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..physics import dem as phys
from .granular import GrainMaterial, effective_modulus

__all__ = ["HERTZ_TC_FACTOR", "hertz_max_overlap", "hertz_contact_duration", "hertz_max_overlap_gravity",
           "softened_modulus", "ContactReport", "contact_report"]

HERTZ_TC_FACTOR = 0.8 * math.sqrt(math.pi) * math.gamma(0.4) / math.gamma(0.9)


def hertz_max_overlap(E_eff: float, r_eff: float, m_eff: float, v: float) -> float:
    """Maximum overlap [m] of an undamped Hertz contact hit at speed v [m/s], no gravity."""
    return (15.0 * m_eff * v * v / (16.0 * E_eff * math.sqrt(r_eff))) ** 0.4


def hertz_contact_duration(E_eff: float, r_eff: float, m_eff: float, v: float) -> float:
    """Contact time [s] of an undamped Hertz contact hit at speed v, no gravity: 2.9432 delta_max / v."""
    return HERTZ_TC_FACTOR * hertz_max_overlap(E_eff, r_eff, m_eff, v) / v


def hertz_max_overlap_gravity(E_eff: float, r_eff: float, m: float, v: float, g: float = 9.81) -> float:
    """Maximum overlap [m] of a sphere (mass m) falling onto a rigid support at speed v under gravity:
    the Hertz form of the energy balance (4.81)/(4.82): 8/15 E* sqrt(R*) d^2.5 = m g d + m v^2 / 2."""
    k = 4.0 / 3.0 * E_eff * math.sqrt(r_eff)
    f = lambda d: 0.4 * k * d ** 2.5 - m * g * d - 0.5 * m * v * v  # noqa: E731
    lo, hi = 0.0, 1e-12
    while f(hi) < 0.0:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def softened_modulus(radius: float, density: float, impact_velocity: float, ratio: float,
                     poisson: float = 0.25, g: float = 9.81) -> float:
    """Young's modulus [Pa] for a penetration ratio a = delta_max / r_s of the sphere-triangle impact,
    section 4.3.7, Eqs. (4.109)-(4.112) (ratio as a fraction: 1 % -> 0.01). Reproduces Tab. 4-1."""
    return phys.youngs_modulus_for_penetration(radius, density, impact_velocity, ratio, poisson, g)


@dataclass
class ContactReport:
    """What the time step of a case rests on (worst case: sphere against a rigid wall at v_ref)."""

    youngs_modulus: float
    radius: float
    v_ref: float
    wall_overlap: float          # m, Hertz closed form, grain on rigid wall
    penetration_ratio: float     # thesis a = delta_max / r_s, thesis convention (mirrored pair = 2 x wall overlap)
    contact_time: float          # s, Hertz closed form, grain on rigid wall (= thesis S-T case)
    contact_time_thesis: float   # s, Eqs. 4.104-4.108 with c2 (4.70), S-T case, with gravity
    steps_per_contact: int
    dt: float                    # s
    dt_eq_4_99: float            # s, Eq. 4.99 with alpha_s = 0.25 (r_min / u_ref)

    def as_dict(self) -> dict:
        return asdict(self)

    def __str__(self) -> str:
        return (f"E = {self.youngs_modulus:.3g} Pa, r = {self.radius:g} m, v_ref = {self.v_ref:g} m/s: "
                f"delta_max = {self.wall_overlap:.3g} m (a = {100 * self.penetration_ratio:.3g} %), "
                f"t_c = {self.contact_time:.3g} s (thesis 4.108: {self.contact_time_thesis:.3g} s), "
                f"dt = t_c/{self.steps_per_contact} = {self.dt:.3g} s (Eq. 4.99: {self.dt_eq_4_99:.3g} s)")


def contact_report(mat: GrainMaterial, radius: float, v_ref: float = 0.5, steps_per_contact: int = 50,
                   g: float = 9.81) -> ContactReport:
    """Time step dt = t_c / steps_per_contact from the shortest contact, a grain of ``radius`` hitting a
    rigid wall (the thesis' decisive sphere-triangle case) at v_ref [m/s]."""
    E_eff = effective_modulus(mat.youngs_modulus, mat.poisson, math.inf)
    m = phys.sphere_mass(radius, mat.density)
    d = hertz_max_overlap(E_eff, radius, m, v_ref)
    tc = hertz_contact_duration(E_eff, radius, m, v_ref)
    tc_th = phys.hertz_contact_time(radius, mat.density, v_ref, mat.youngs_modulus, mat.poisson, g)
    return ContactReport(mat.youngs_modulus, radius, v_ref, d, 2.0 * d / radius, tc, tc_th, steps_per_contact,
                         tc / steps_per_contact, phys.dem_time_step(radius, v_ref))
