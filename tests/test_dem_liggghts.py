"""The LIGGGHTS path runs and agrees with LAMMPS on a small impact (issue 8)."""
import math

import numpy as np
import pytest

from lmpsed.dem.granular import PIER_SCOUR_GRAVEL, effective_modulus
from lmpsed.dem.liggghts import DemCase, liggghts_available, run_lammps, run_liggghts
from lmpsed.dem.timestep import hertz_contact_duration, hertz_max_overlap
from lmpsed.physics import dem as phys

R, V = 0.005, 0.5
pytestmark = pytest.mark.skipif(not liggghts_available(), reason="liggghts not installed (apt-get install liggghts)")


def _case(vx, rolling, e=0.5, every=1):
    mat = PIER_SCOUR_GRAVEL.with_(restitution=e)
    m = phys.sphere_mass(R, mat.density)
    tc = hertz_contact_duration(effective_modulus(mat.youngs_modulus, mat.poisson, math.inf), R, m, V)
    dt = tc / 200
    return DemCase(positions=[[0, 0, 1.02 * R]], radii=R, material=mat, box_lo=(-0.02, -0.02, -0.01),
                   box_hi=(0.02, 0.02, 0.03), velocities=[[vx, 0, -V]], gravity=0.0, dt=dt,
                   steps=int(1.5 * tc / dt + 0.04 * R / V / dt), dump_every=every, rolling=rolling)


def test_normal_impact_agrees_between_lammps_and_liggghts():
    case = _case(0.0, rolling=False, e=1.0)
    out = {}
    for run in (run_lammps, run_liggghts):
        res = run(case)
        z = np.array([f["x"][0, 2] for f in res.frames])
        out[res.engine] = (res.final["v"][0, 2], R - z.min(), np.count_nonzero(z < R) * case.dt)
    mat = case.material
    m = phys.sphere_mass(R, mat.density)
    E = effective_modulus(mat.youngs_modulus, mat.poisson, math.inf)
    for vz, dmax, tc in out.values():   # both: rigid-wall Hertz, elastic
        assert abs(vz / V - 1) < 0.002
        assert abs(dmax / hertz_max_overlap(E, R, m, V) - 1) < 0.01
        assert abs(tc / hertz_contact_duration(E, R, m, V) - 1) < 0.02
    (vl, dl, tl), (vg, dg, tg) = out["lammps"], out["liggghts"]
    assert abs(dl / dg - 1) < 0.005 and abs(tl / tg - 1) < 0.01


def test_damped_oblique_impact_agrees_between_lammps_and_liggghts():
    # restitution (same Tsuji-type damping in both) and the friction-limited tangential rebound
    res = {r.engine: r.final["v"][0] for r in (run_lammps(_case(0.5, False, every=100)),
                                                 run_liggghts(_case(0.5, False, every=100)))}
    l, g = res["lammps"], res["liggghts"]
    assert abs(l[2] / V - 0.5) < 0.005 and abs(g[2] / V - 0.5) < 0.005
    # sliding ends when the contact point sticks: v_x' = v_x - 2/7 v_x = 0.357 m/s (no rolling resistance)
    assert abs(g[0] / (5 / 7 * 0.5) - 1) < 0.01
    assert abs(l[0] / g[0] - 1) < 0.05
