"""fix sph/moving (boundary particles moved by another fix) and the boundary-particle grain coupling built on
it: the pressure extrapolation of Adami et al. (2012) on a few particles by hand, vest = v, the continuity mode
equal to fix sph/stationary bit for bit, and a rigid boundary-particle grain: buoyancy in a still tank (no
calibrated parameter) and the same trajectory on 1 and 2 ranks."""
import json
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import RHO0, by_id, lucy_w, run_tank_state, tait_p, tank_2d

H, C0, M = 0.03, 10.0, 0.1
G = (0.0, -9.81, 0.0)
FLUID_POS = [(0.0, 0.012), (0.01, 0.01), (-0.008, 0.015), (0.0, 0.04)]   # the last one beyond H
FLUID_RHO = [1001.0, 1003.0, 999.0, 1010.0]
WALL_POS = (0.001, 0.0)


def _few(e, wall_vel=(0.0, 0.0)):
    e.commands("""
dimension 2
units si
atom_style sph
atom_modify map array
boundary f f p
region box block -1 1 -1 1 -0.01 0.01
create_box 2 box
mass * 0.1
""")
    for p, r in zip(FLUID_POS, FLUID_RHO):
        e.command(f"create_atoms 1 single {p[0]!r} {p[1]!r} 0.0")
    e.command(f"create_atoms 2 single {WALL_POS[0]!r} {WALL_POS[1]!r} 0.0")
    for k, r in enumerate(FLUID_RHO + [1000.0]):
        e.command(f"set atom {k + 1} sph/rho {r!r}")
    e.commands(f"""
group fluid type 1
group wall type 2
velocity wall set {wall_vel[0]!r} {wall_vel[1]!r} 0.0
pair_style sph/taitwater
pair_coeff * * {RHO0} {C0} 0.0 {H}
neigh_modify exclude type 1 1
fix mv wall move linear {wall_vel[0]!r} {wall_vel[1]!r} 0.0
fix b wall sph/moving extrapolate fluid {RHO0} {C0} {H} {G[0]} {G[1]} {G[2]}
timestep 1e-5
""")


def _adami(pos_f, rho_f, pos_b):
    """p_b = (sum p_f W + g . sum rho_f (r_b - r_f) W) / sum W (Adami, Hu & Adams 2012, eq. 27), rho_b by Tait."""
    pf, rf, xb = np.array(pos_f), np.array(rho_f), np.array(pos_b)
    w = lucy_w(np.linalg.norm(pf - xb, axis=1), H)
    p = (np.sum(tait_p(rf, C0) * w) + np.sum(rf * ((xb - pf) @ np.array(G[:2])) * w)) / np.sum(w)
    b = C0 ** 2 * RHO0 / 7.0
    return RHO0 * (max(p, 0.0) / b + 1.0) ** (1.0 / 7.0), p


def test_extrapolated_density_by_hand():
    rho_b, p_b = _adami(FLUID_POS, FLUID_RHO, WALL_POS)
    # the hydrostatic term: the wall particle lies 0.010 .. 0.015 m below the three fluid particles within H,
    # so p_b exceeds their kernel-weighted mean pressure by rho g times that depth
    pf = np.array(FLUID_POS[:3])
    w = lucy_w(np.linalg.norm(pf - np.array(WALL_POS), axis=1), H)
    mean = np.sum(tait_p(FLUID_RHO[:3], C0) * w) / np.sum(w)
    assert 1000 * 9.81 * 0.010 < p_b - mean < 1010 * 9.81 * 0.015
    with Engine() as e:
        _few(e)
        e.command("run 0")
        assert by_id(e, "rho")[4] == pytest.approx(rho_b, rel=1e-13)
        assert np.array_equal(by_id(e, "rho")[:4], FLUID_RHO)     # fluid densities untouched


def test_no_fluid_and_tension_give_rest_density():
    with Engine() as e:
        _few(e)
        e.command("set atom 5 x 0.5 y 0.5")                        # no fluid within H
        e.command("run 0")
        assert by_id(e, "rho")[4] == RHO0
    with Engine() as e:                                              # fluid in tension: p_b clipped at 0
        _few(e)
        for k in range(1, 5):
            e.command(f"set atom {k} sph/rho 990.0")
        e.command("run 0")
        assert by_id(e, "rho")[4] == pytest.approx(RHO0, rel=1e-15)


def test_velocity_estimate_follows_the_motion():
    with Engine() as e:
        _few(e, wall_vel=(0.3, -0.2))
        e.command("run 3")
        vest = by_id(e, "vest")[4]
        np.testing.assert_allclose(vest[:2], [0.3, -0.2], rtol=1e-14)
        # and the pair style sees it: the continuity equation of the fluid particles now has a term from the
        # wall's velocity (drho != 0 for the nearest fluid particle)
        assert abs(by_id(e, "drho")[0]) > 0


def test_noslip_mirrors_the_fluid_velocity():
    """noslip: the surface particle's velocity estimate is 2 v_b - sum v_f W / sum W (Adami et al. 2012)."""
    vf = [(0.1, 0.0), (0.2, 0.05), (-0.1, 0.02), (5.0, 5.0)]          # the last one lies beyond H
    vb = (0.3, -0.2)
    with Engine() as e:
        _few(e, wall_vel=vb)
        e.command("unfix b")
        for k, v in enumerate(vf):
            e.command(f"group f{k} id {k + 1}")
            e.command(f"velocity f{k} set {v[0]!r} {v[1]!r} 0.0")
        e.command("fix sf fluid sph")                                  # sets the fluid's vest = v at set-up
        e.command(f"fix b wall sph/moving extrapolate fluid {RHO0} {C0} {H} {G[0]} {G[1]} {G[2]} noslip")
        e.command("run 0")
        pf = np.array(FLUID_POS)
        w = lucy_w(np.linalg.norm(pf - np.array(WALL_POS), axis=1), H)
        mean = (np.array(vf) * w[:, None]).sum(axis=0) / w.sum()
        np.testing.assert_allclose(by_id(e, "vest")[4][:2], 2 * np.array(vb) - mean, rtol=1e-12)
        assert by_id(e, "rho")[4] == pytest.approx(_adami(FLUID_POS, FLUID_RHO, WALL_POS)[0], rel=1e-13)


def test_continuity_mode_is_sph_stationary_bitwise():
    plain = run_tank_state()
    with Engine() as e:
        tank_2d(e, hydrostatic=False, dt=1.0e-4)
        e.command("unfix wal")
        e.command("fix wal wall sph/moving")
        e.command("run 200")
        moving = by_id(e, "x").copy(), by_id(e, "v").copy(), by_id(e, "rho").copy()
    for a, b in zip(plain, moving):
        assert np.array_equal(a, b)


# -- the boundary-particle grain coupling (coupling.method = "boundary_particles") ----------------------------
ROOT = Path(__file__).resolve().parent.parent
BUOY = ROOT / "cases/buoyancy/A2d_rho2800_ds0.005.toml"
SETTLE = ROOT / "cases/settling/A.toml"


def _lmpsed(*args, np_=1):
    import sys
    py = Path(sys.executable)
    cmd = [str(py.parent / "lmpsed"), *map(str, args)]
    if np_ > 1:
        cmd += ["--np", str(np_)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=600)


def test_boundary_particle_grain_feels_its_submerged_weight(tmp_path):
    """Buoyancy case A (2D, ds = 0.005 m, rho_s = 2800): load cell within 1.5% of the submerged weight with
    no calibrated parameter (measured +0.23 %, +0.60 % before the surface particles' volume was made exact; the MLJ law needs psi_eq
    calibrated per density and ds). The water around the grain is body-fitted: 3 rings at r_s + (k + 1/2) ds
    with one particle per ds^2 of their annulus, pi (0.03^2 - 0.015^2) / ds^2 = 84.8 -> 22 + 28 + 35."""
    _lmpsed("run", BUOY, "--out", tmp_path, "--set", "coupling.method=boundary_particles")
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["derived"]["surface_particles_per_grain"] == [28]    # 16 + 9 + 3 on r_s - (k + 1/2) ds
    assert res["derived"]["fluid_body_fitted"]["added"] == 85
    assert abs(res["metrics"]["error_pct"]) < 1.5
    assert res["metrics"]["load_cell_force_std"] < 0.02 * abs(res["metrics"]["submerged_weight_exact"])


@pytest.mark.mpi
@pytest.mark.parametrize("no_slip", [None, "viscous", "full"])
def test_boundary_particle_grain_one_vs_two_ranks(tmp_path, no_slip):
    """Case A settling, released at 0.3 s, 0.15 s of fall: same trajectory on 1 and 2 ranks (rigid body,
    half-list pressure extrapolation with reverse communication; with noslip the mirrored velocity is sent
    to the ghosts, in vest ("full") or in the fix's own array for pair sph/noslip ("viscous"))."""
    runs = {}
    slip = ["--set", "coupling.no_slip=false"] if no_slip is None else [
        "--set", "coupling.no_slip=true", "--set", f"coupling.no_slip_mode={no_slip}"]
    for n in (1, 2):
        d = tmp_path / f"np{n}"
        _lmpsed("run", SETTLE, "--out", d, "--set", "coupling.method=boundary_particles", *slip,
                "--set", "grains.0.hold_until=0.3", "--set", "run.time=0.45", np_=n)
        runs[n] = d
    with h5py.File(runs[1] / "timeseries.h5") as a, h5py.File(runs[2] / "timeseries.h5") as b:
        assert a["grain1/position_y"][-1] < 0.515 - 0.02                 # it fell
        for ax in "xy":
            np.testing.assert_allclose(b[f"grain1/position_{ax}"][:], a[f"grain1/position_{ax}"][:], rtol=0,
                                       atol=1e-8)
            np.testing.assert_allclose(b[f"grain1/velocity_{ax}"][:], a[f"grain1/velocity_{ax}"][:], rtol=0,
                                       atol=1e-6)
