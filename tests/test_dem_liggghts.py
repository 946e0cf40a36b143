"""The LIGGGHTS path runs and agrees with LAMMPS on a small impact (issue 8)."""
import math
import os

import numpy as np
import pytest

from lmpsed.dem.granular import PIER_SCOUR_GRAVEL, effective_modulus
from lmpsed.dem.liggghts import DemCase, liggghts_available, run_lammps, run_liggghts
from lmpsed.dem.timestep import hertz_contact_duration, hertz_max_overlap
from lmpsed.physics import dem as phys

R, V = 0.005, 0.5
CI = os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


@pytest.fixture(autouse=True)
def _liggghts():
    """Skip without LIGGGHTS on a developer machine; in CI (CI=true) its absence is a failure, since
    `make test` installs it (Makefile target `liggghts`)."""
    if not liggghts_available():
        if CI:
            pytest.fail("CI=true but liggghts is not installed: `make liggghts` (apt-get install liggghts) must run")
        pytest.skip("liggghts not installed (make liggghts, or apt-get install liggghts)")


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


def test_grain_settles_on_fixed_grains_the_same_on_both_engines():
    # a grain dropped into the pocket of three fixed grains (type 2, same material as the moving one), with
    # rolling resistance (LAMMPS sds, LIGGGHTS epsd): both runs stop at the same rest threshold, same seat
    mat = PIER_SCOUR_GRAVEL.with_(restitution=0.5)
    m = phys.sphere_mass(R, mat.density)
    a = 2 * R / math.sqrt(3)                                  # triangle of touching grains
    base = [[a * math.cos(t), a * math.sin(t), R] for t in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]
    z_seat = R + math.sqrt((2 * R) ** 2 - a * a)
    tc = hertz_contact_duration(effective_modulus(mat.youngs_modulus, mat.poisson), R / 2, m / 2, 0.3)
    dt = tc / 50
    case = DemCase(positions=base + [[0.0005, 0.0, z_seat + 0.002]], radii=R, material=mat, types=[2, 2, 2, 1],
                   box_lo=(-0.03, -0.03, -0.01), box_hi=(0.03, 0.03, 0.05), dt=dt, steps=int(0.5 / dt),
                   rest_ke=1e-9 * m * 9.81 * 2 * R, check_every=int(0.01 / dt))
    out = {}
    for run in (run_lammps, run_liggghts):
        res = run(case)
        assert res.at_rest and res.ke_per_grain < case.rest_ke, res.engine
        assert res.steps[-1] < case.steps                      # stopped by the rest test, not the step limit
        out[res.engine] = res.final["x"]
    for x in out.values():
        assert np.allclose(x[:3], base, atol=1e-12)           # fixed grains stay
        assert abs(x[3, 2] - z_seat) < 0.02 * R               # seated (small Hertz overlap)
        assert np.hypot(x[3, 0], x[3, 1]) < 0.02 * R          # centred in the pocket
    assert abs(out["lammps"][3, 2] - out["liggghts"][3, 2]) < 1e-3 * R
