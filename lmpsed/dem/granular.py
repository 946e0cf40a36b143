"""Thesis grain material (Vetsch 2012, section 4.3 and appendix A.1) -> LAMMPS ``pair_style granular`` and
``fix wall/gran granular`` arguments, computed, never typed by hand.

Normal force: ``hertz/material E e nu`` is F = 4/3 E* sqrt(R* delta) delta with 1/E* = (1-nu_i^2)/E_i +
(1-nu_j^2)/E_j, which is the thesis' K delta^1.5 of Eqs. (4.63)-(4.65) with R* = r_i r_j / (r_i + r_j).

Walls (LAMMPS issue 4141): ``fix wall/gran granular hertz/material E ...`` does not mix the wall's modulus
with the particle's: it uses E*_wall = E / (2 (1 - nu^2)) of the numbers given, i.e. it treats the wall as a
body of the *same* material as the particle, with R* = r. The thesis' sphere-triangle contact (a mirrored
sphere, case B, Eq. 4.87 and 4.112) is exactly a rigid wall, E* = E / (1 - nu^2). :func:`wall_model_args`
therefore passes E_arg = 2 (1 - nu^2) E*_target, E*_target from :func:`effective_modulus` (rigid wall by
default, or the wall material if one is given); the tangential (Mindlin) shear modulus then follows the same
rule (G*_wall = E_arg / (4 (2-nu)(1+nu)) = the rigid-wall value for the same nu). Checked by
tests/test_dem_impact.py.

Damping: ``damping coeff_restitution`` with the requested restitution e; for Hertz it is the Tsuji-type
damping eta = sqrt(5) |ln e| / sqrt(pi^2 + ln^2 e) sqrt(m* F_n / delta), whose restitution is exactly e and
independent of the impact velocity (checked in tests). A thesis damping ratio gamma_d (Eq. 4.59) is turned
into e = exp(-pi gamma_d / sqrt(1 - gamma_d^2)), the restitution of the damped linear oscillator.
(``damping tsuji`` of this LAMMPS release lacks a factor sqrt(2); not used.)

Friction: ``tangential mindlin NULL x_gamma_t mu`` (tangential spring k_t = 8 G* a from E, nu; damping
x_gamma_t = sqrt(4 G*/E*) times the normal one, the Hertz-Mindlin convention LIGGGHTS uses; Coulomb limit
mu |F_n|). LAMMPS has one coefficient for sticking and sliding: mu = mu_s (the thesis uses
mu_s = mu_k throughout; a different mu_k is reported as a difference in docs/dem.md). The thesis' kinetic
friction is tanh-smoothed (Eq. 4.90); LAMMPS slides at exactly mu |F_n| once the spring is at the limit.

Rolling: the thesis' torque mu_r |F_n| tanh(eta |omega|) (Eq. 4.96, mu_r in metres) becomes ``rolling sds
k_roll gamma_roll mu_roll`` whose sliding torque is mu_roll |F_n| R*: mu_roll = mu_r / R* (R* = r/2 between
equal grains, r against a wall). Below that limit sds is a spring (it can hold a grain at rest), the thesis'
torque vanishes at omega = 0 (no static rolling resistance). The thesis' torque also acts on spin about the
contact normal; sds does not, so ``twisting marshall`` is added whenever rolling is (without it a grain
spinning about the vertical on the floor never stops). See :mod:`lmpsed.dem.reference`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..physics import dem as phys

__all__ = [
    "GrainMaterial", "GRANITE", "PIER_SCOUR_GRAVEL", "effective_modulus", "effective_shear_modulus",
    "lammps_wall_modulus", "restitution_from_damping_ratio", "rolling_coefficient", "pair_model_args",
    "pair_commands", "wall_model_args", "fix_wall_gran", "normal_stiffness_at",
]


@dataclass(frozen=True)
class GrainMaterial:
    """Grain material in thesis terms (SI units). ``mu_rolling`` is the thesis' mu_r in metres (Eq. 4.96).

    Damping: give ``restitution`` (0 < e <= 1) or ``damping_ratio`` (thesis gamma_d, Eq. 4.59); neither
    means no damping (e = 1).
    """

    density: float = 2800.0
    youngs_modulus: float = 60e9
    poisson: float = 0.25
    mu_static: float = 0.7
    mu_kinetic: float = 0.7
    mu_rolling: float = 0.001
    restitution: float | None = None
    damping_ratio: float | None = None
    tangential_damping: float | None = None  # LAMMPS x_gamma_t; None: sqrt(4 G*/E*) (Hertz-Mindlin, = LIGGGHTS)

    @property
    def e(self) -> float:
        """The restitution coefficient used for LAMMPS/LIGGGHTS."""
        if self.restitution is not None and self.damping_ratio is not None:
            raise ValueError("give restitution or damping_ratio, not both")
        if self.restitution is not None:
            if not 0.0 < self.restitution <= 1.0:
                raise ValueError(f"restitution must be in (0, 1], got {self.restitution}")
            return float(self.restitution)
        if self.damping_ratio is not None:
            return restitution_from_damping_ratio(self.damping_ratio)
        return 1.0

    @property
    def x_gamma_t(self) -> float:
        """Tangential / normal damping ratio: sqrt(k_t / k_n) = sqrt(4 G* / E*) unless set (the Hertz-Mindlin
        convention of LIGGGHTS and EDEM: gamma_t = 2 sqrt(5/6) |beta| sqrt(m* S_t))."""
        if self.tangential_damping is not None:
            return float(self.tangential_damping)
        return math.sqrt(4.0 * effective_shear_modulus(self.youngs_modulus, self.poisson)
                         / effective_modulus(self.youngs_modulus, self.poisson))

    def with_(self, **kw) -> "GrainMaterial":
        return replace(self, **kw)


#: Appendix A.1.5 (thesis_cases.toml [materials] granite): real granite, E = 60 GPa.
GRANITE = GrainMaterial()
#: Pier-scour sediment (section 6.3): softened E = 4e8 Pa (section 4.3.7), rho 2500, mu 0.45.
PIER_SCOUR_GRAVEL = GrainMaterial(density=2500.0, youngs_modulus=4e8, poisson=0.25, mu_static=0.45,
                                  mu_kinetic=0.45, mu_rolling=0.001)


def effective_modulus(E_i: float, nu_i: float, E_j: float | None = None, nu_j: float | None = None) -> float:
    """E* = 1 / ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j) [Pa] (Eqs. 4.64-4.65 without the 4/3 and the radius).

    E_j = math.inf is a rigid body (a wall); E_j None means the same material as i.
    """
    if E_j is None:
        E_j, nu_j = E_i, nu_i
    s_i = phys.hertz_material_compliance(E_i, nu_i)
    s_j = 0.0 if E_j == math.inf else phys.hertz_material_compliance(E_j, nu_j if nu_j is not None else nu_i)
    return 1.0 / (s_i + s_j)


def effective_shear_modulus(E_i, nu_i, E_j=None, nu_j=None) -> float:
    """G* = 1 / ((2-nu_i)/G_i + (2-nu_j)/G_j) [Pa], G = E / (2 (1+nu)) (Mindlin; what LAMMPS mixes)."""
    if E_j is None:
        E_j, nu_j = E_i, nu_i
    f_i = 2.0 * (2.0 - nu_i) * (1.0 + nu_i) / E_i
    f_j = 0.0 if E_j == math.inf else 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / E_j
    return 1.0 / (f_i + f_j)


def lammps_wall_modulus(E_eff: float, nu: float) -> float:
    """The E to give ``fix wall/gran granular hertz/material`` for an effective modulus E_eff [Pa].

    LAMMPS uses E_wall* = E / (2 (1 - nu^2)) of its arguments (mix_stiffnessE_wall; issue 4141), so
    E = 2 (1 - nu^2) E_eff.
    """
    return 2.0 * (1.0 - nu * nu) * E_eff


def restitution_from_damping_ratio(gamma_d: float) -> float:
    """e = exp(-pi gamma_d / sqrt(1 - gamma_d^2)) of a damped linear oscillator (Eq. 4.60), 0 <= gamma_d < 1."""
    if not 0.0 <= gamma_d < 1.0:
        raise ValueError(f"damping_ratio must be in [0, 1) for a bouncing contact, got {gamma_d}")
    return math.exp(-math.pi * gamma_d / math.sqrt(1.0 - gamma_d * gamma_d))


def rolling_coefficient(mu_r: float, r_eff: float) -> float:
    """Dimensionless LAMMPS ``rolling sds`` mu_roll (and LIGGGHTS cdt coefficient) = mu_r / R* for the
    thesis' rolling resistance length mu_r [m] (Eq. 4.96); the limiting torque is mu_roll |F_n| R*."""
    return mu_r / r_eff


def normal_stiffness_at(E_eff: float, r_eff: float, delta: float) -> float:
    """Tangent Hertz stiffness dF/d delta = 2 E* sqrt(R* delta) [N/m] at overlap delta."""
    return 2.0 * E_eff * math.sqrt(r_eff * delta)


def _rolling_args(mat: GrainMaterial, r_eff: float, E_eff: float, m_eff: float, delta_ref: float) -> str:
    if not mat.mu_rolling:
        return ""
    mu_roll = rolling_coefficient(mat.mu_rolling, r_eff)
    # rolling spring: the normal contact stiffness at the reference overlap; critically damped for m*.
    k_roll = normal_stiffness_at(E_eff, r_eff, delta_ref)
    gamma_roll = 2.0 * math.sqrt(m_eff * k_roll)
    # twisting: the thesis torque (4.96) acts on the whole relative omega, spin about the normal included;
    # sds rolling only resists rolling, so add Marshall's twisting (from the tangential spring and mu).
    return f" rolling sds {k_roll:.6g} {gamma_roll:.6g} {mu_roll:.6g} twisting marshall"


def _delta_ref(mat: GrainMaterial, radius: float) -> float:
    # overlap under the weight of ~5 grains on a rigid wall: the rest state the rolling spring works in
    m = phys.sphere_mass(radius, mat.density)
    E = effective_modulus(mat.youngs_modulus, mat.poisson, math.inf)
    return (5 * m * 9.81 / (4.0 / 3.0 * E * math.sqrt(radius))) ** (2.0 / 3.0)


def pair_model_args(mat: GrainMaterial, radius: float) -> str:
    """The model part of ``pair_coeff * * <args>`` for grains of (mean) radius [m] of one material."""
    E_eff = effective_modulus(mat.youngs_modulus, mat.poisson)
    m = phys.sphere_mass(radius, mat.density)
    args = (f"hertz/material {mat.youngs_modulus:.8g} {mat.e:.8g} {mat.poisson:.8g} damping coeff_restitution"
            f" tangential mindlin NULL {mat.x_gamma_t:.6g} {mat.mu_static:.8g}")
    return args + _rolling_args(mat, radius / 2.0, E_eff, m / 2.0, _delta_ref(mat, radius))


def pair_commands(mat: GrainMaterial, radius: float) -> list[str]:
    """``pair_style granular`` and ``pair_coeff * *`` for one grain material; needs ``comm_modify vel yes``."""
    return ["pair_style granular", f"pair_coeff * * {pair_model_args(mat, radius)}"]


def wall_model_args(mat: GrainMaterial, radius: float, wall: GrainMaterial | None = None,
                    friction: bool = True, rolling: bool = True) -> str:
    """The model part of ``fix wall/gran granular <args> <wallstyle> ...`` for a grain against a wall.

    wall=None: a rigid wall (the thesis' triangles, Eq. 4.112); else the wall's E, nu (and its mu_static,
    mu_rolling override the grain's when given as a wall material). The modulus passed is corrected for
    LAMMPS' wall rule (issue 4141) by :func:`lammps_wall_modulus`.
    """
    E_w, nu_w = (math.inf, mat.poisson) if wall is None else (wall.youngs_modulus, wall.poisson)
    E_eff = effective_modulus(mat.youngs_modulus, mat.poisson, E_w, nu_w)
    E_arg = lammps_wall_modulus(E_eff, mat.poisson)
    src = mat if wall is None else wall
    mu = src.mu_static if friction else 0.0
    args = (f"hertz/material {E_arg:.8g} {mat.e:.8g} {mat.poisson:.8g} damping coeff_restitution"
            f" tangential mindlin NULL {mat.x_gamma_t:.6g} {mu:.8g}")
    if rolling and src.mu_rolling:
        m = phys.sphere_mass(radius, mat.density)
        args += _rolling_args(src.with_(density=mat.density), radius, E_eff, m, _delta_ref(mat, radius))
    return args


def fix_wall_gran(fix_id: str, group: str, mat: GrainMaterial, radius: float, wallstyle: str,
                  wall: GrainMaterial | None = None, friction: bool = True, rolling: bool = True,
                  region: bool = False) -> str:
    """A complete ``fix <id> <group> wall/gran granular ... <wallstyle args>`` command.

    wallstyle e.g. ``"zplane 0.0 NULL"``; with region=True it is a region id and the fix is
    ``wall/gran/region``.
    """
    style = "wall/gran/region" if region else "wall/gran"
    model = wall_model_args(mat, radius, wall, friction, rolling)
    where = f"region {wallstyle}" if region else wallstyle
    return f"fix {fix_id} {group} {style} granular {model} {where}"
