"""Hertz impacts on LAMMPS GRANULAR against the closed form, and restitution (issue 8 acceptance)."""
import math

import pytest

from lmpsed.data import read_table
from lmpsed.dem.cases import impact
from lmpsed.dem.granular import (GRANITE, PIER_SCOUR_GRAVEL, effective_modulus, lammps_wall_modulus,
                                 restitution_from_damping_ratio, wall_model_args)
from lmpsed.dem.timestep import (contact_report, hertz_contact_duration, hertz_max_overlap,
                                 hertz_max_overlap_gravity, softened_modulus)
from lmpsed.physics import dem as phys

R = 0.005
NODAMP = PIER_SCOUR_GRAVEL.with_(mu_rolling=0.0)


def _analytic(mat, target, v, wall=None):
    m = phys.sphere_mass(R, mat.density)
    if target == "wall":
        E_w, nu_w = (math.inf, None) if wall is None else (wall.youngs_modulus, wall.poisson)
        E_eff, r_eff = effective_modulus(mat.youngs_modulus, mat.poisson, E_w, nu_w), R
    else:  # fixed grain: m* = m, R* = r/2, thesis case A
        E_eff, r_eff = effective_modulus(mat.youngs_modulus, mat.poisson), R / 2
    return hertz_contact_duration(E_eff, r_eff, m, v), hertz_max_overlap(E_eff, r_eff, m, v)


@pytest.mark.parametrize("mat", [NODAMP, GRANITE.with_(mu_rolling=0.0)], ids=["E4e8", "granite"])
@pytest.mark.parametrize("target", ["wall", "sphere"])
@pytest.mark.parametrize("v", [0.1, 1.0])
def test_undamped_hertz_impact_matches_closed_form(mat, target, v):
    res = impact(mat, R, v, target)
    tc, dmax = _analytic(mat, target, v)
    assert abs(res.contact_time / tc - 1) < 0.02
    assert abs(res.max_overlap / dmax - 1) < 0.02
    assert abs(res.restitution - 1) < 0.005  # elastic: the rebound speed is the impact speed


def test_wall_modulus_follows_issue_4141_rule():
    # A wall of the grain's own material: E* = E / (2 (1 - nu^2)), i.e. half the rigid-wall modulus.
    res = impact(NODAMP, R, 0.5, "wall", wall=NODAMP)
    tc, dmax = _analytic(NODAMP, "wall", 0.5, wall=NODAMP)
    assert abs(res.max_overlap / dmax - 1) < 0.02
    rigid_tc, _ = _analytic(NODAMP, "wall", 0.5)
    assert abs(res.contact_time / rigid_tc - 2 ** 0.4) < 0.03  # softer wall: t_c ~ E*^(-2/5)
    # and the argument passed to LAMMPS for a rigid wall is 2 (1 - nu^2) E / (1 - nu^2) = 2 E
    E = NODAMP.youngs_modulus
    assert lammps_wall_modulus(effective_modulus(E, 0.25, math.inf), 0.25) == pytest.approx(2 * E)
    assert wall_model_args(NODAMP, R).split()[1] == f"{2 * E:.8g}"


@pytest.mark.parametrize("e", [0.3, 0.7, 0.9])
@pytest.mark.parametrize("target", ["wall", "sphere"])
def test_restitution_matches_request_over_impact_speeds(e, target):
    mat = NODAMP.with_(restitution=e)
    for v in (0.1, 0.3, 1.0):
        res = impact(mat, R, v, target, steps_per_contact=200)
        assert abs(res.restitution / e - 1) < 0.02


def test_damping_ratio_gives_oscillator_restitution():
    gamma = 0.1  # thesis damping ratio gamma_d, Eq. 4.59
    e = restitution_from_damping_ratio(gamma)
    assert e == pytest.approx(math.exp(-math.pi * gamma / math.sqrt(1 - gamma ** 2)))
    res = impact(NODAMP.with_(damping_ratio=gamma), R, 0.3, "wall", steps_per_contact=200)
    assert abs(res.restitution / e - 1) < 0.02


def _tab41():
    return read_table("thesis_hertz_stiffness.csv")


def test_softened_modulus_reproduces_table_4_1():
    r, rho, v = 0.015, 2800.0, 0.16
    m = phys.sphere_mass(r, rho)
    for row in _tab41():
        E = float(row["E_Pa"])
        assert abs(softened_modulus(r, rho, v, float(row["a_pct"]) / 100, 0.25) / E - 1) < 0.01
        E_wall = effective_modulus(E, 0.25, math.inf)  # the thesis' sphere-triangle = rigid wall
        # thesis delta_max is the overlap of the mirrored pair = 2 x the penetration into the wall
        assert abs(2 * hertz_max_overlap_gravity(E_wall, r, m, v) / float(row["delta_max_m"]) - 1) < 0.01
        assert abs(hertz_contact_duration(E_wall, r, m, v) / float(row["t_c_s"]) - 1) < 0.05
        rep = contact_report(GRANITE.with_(youngs_modulus=E), r, v)
        assert rep.dt < rep.contact_time / 2  # the thesis' hard limit dt < t_c / 2 (section 4.3.6.2)


@pytest.mark.parametrize("target", ["wall", "sphere"])
def test_2d_disc_impact_matches_closed_form_with_disc_mass(target):
    # 2D: a disc (fix nve/sphere disc, set density/disc, m = pi r^2 rho); same Hertz law, disc mass
    from lmpsed.dem.cases import disc_mass
    v = 0.5
    res = impact(NODAMP, R, v, target, dimension=2)
    m = disc_mass(R, NODAMP.density)
    E_eff = effective_modulus(NODAMP.youngs_modulus, NODAMP.poisson, math.inf if target == "wall" else None)
    r_eff = R if target == "wall" else R / 2
    assert abs(res.contact_time / hertz_contact_duration(E_eff, r_eff, m, v) - 1) < 0.02
    assert abs(res.max_overlap / hertz_max_overlap(E_eff, r_eff, m, v) - 1) < 0.02
    assert abs(res.restitution - 1) < 0.005
    damped = impact(NODAMP.with_(restitution=0.5), R, v, target, dimension=2)
    assert abs(damped.restitution - 0.5) < 0.01
