"""Open-channel flow (thesis section 5.4; lmpsed.experiments.channel): the a-priori estimates of the thesis, the flow
depth's definition, and short runs against exact solutions: plane Poiseuille flow between no-slip particle walls,
a uniform stream through an open box (inlet buffer + particle sink: exact balance, velocity at mid-length, 1 vs 2
ranks), and the periodic flume (constant particle count, the drive at its target)."""
import json
import math
import subprocess

import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.experiments import channel
from lmpsed.experiments.channel import cases
from lmpsed.experiments.still_tank import lucy_kernel
from lmpsed.runner import run_case
from lmpsed.scenario import load_case

CASES = ROOT / "cases" / "channel"


def test_thesis_a_priori_friction_coefficients():
    # section 5.4.2: mu_v from (4.138) with u_w = u(d_weq) of (5.8), eta = 0.1: 0.154 (A) and 0.235 (AA)
    assert cases.estimated_friction(0.01) == pytest.approx(0.154, abs=5e-4)
    assert cases.estimated_friction(0.005) == pytest.approx(0.235, abs=5e-4)


def test_developed_inlet_profile_keeps_the_discharge():
    # AA_developed's inlet: Bezzola's (5.8) over u_m at the lattice rows, so the rows (one particle per ds each,
    # moving at u_m times their factor) release u_m h_f as the uniform inlet; zero at the ramp, rising with height
    from lmpsed import physics

    ds = 0.005
    prof = cases.developed_inflow_profile(ds)
    z, f = np.array(prof).T
    rows = np.arange(18) * ds + 0.5 * ds + cases.RAMP_HEIGHT
    factors = np.interp(rows, z, f)
    assert factors.sum() * ds == pytest.approx(cases.FLOW_DEPTH, rel=1e-12)      # q = u_m sum(f) ds = u_m h_f
    assert f[0] == 0.0 and np.all(np.diff(f[1:-1]) > 0)
    u = np.array([physics.bezzola_velocity(r - cases.RAMP_HEIGHT, cases.FLOW_DEPTH, cases.SLOPE, cases.GRAIN)
                  for r in rows])
    np.testing.assert_allclose(factors, np.maximum(u, 0.0) / np.maximum(u, 0.0).mean(), rtol=1e-12)
    case = load_case(CASES / "AA_developed.toml")         # the file's numbers: 12 significant digits
    np.testing.assert_allclose(case.inflow[0].profile, prof, rtol=1e-11)


def test_case_files_are_the_generators():
    # the committed case files are what write_case_files() writes (edit the generator, not the files)
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        for path in cases.write_case_files(tmp):
            assert (CASES / path.name).read_text() == path.read_text(), path.name


def test_weir_and_ramp_geometry():
    # the weir's upstream face rises at 45 degrees from (foot, 0) to the crest h_w, its crest ends at 1.5 m; the
    # ramp's face falls 1:5 from the inflow plane at the ramp height to the bed at 0.1 m
    data = cases.case_dict("A", "calibrated")
    ramp, weir = data["walls"][1]["region"], data["walls"][2]["region"]

    def left_x(r, y):    # x of a prism's left and right faces at height y
        f = (y - r["lo"][1]) / (r["hi"][1] - r["lo"][1])
        return r["lo"][0] + r["tilt"][0] * f, r["hi"][0] + r["tilt"][0] * f

    h_w = 0.0275
    foot, _ = left_x(weir, 0.0)
    crest_lo, crest_hi = left_x(weir, h_w)
    assert crest_lo - foot == pytest.approx(h_w) and crest_hi == pytest.approx(1.5)
    assert left_x(ramp, 0.02)[1] == pytest.approx(0.0) and left_x(ramp, 0.0)[1] == pytest.approx(0.1)


def test_surface_depth_of_a_lattice():
    # the kernel sum of a 2D lattice of water (ds, H = 3 ds) below a free surface at z_s: its half is at z_s to
    # within ds/4 (the top particle at z_s - ds/2)
    ds, H, zs = 0.01, 0.03, 0.0905
    xs, zz = np.meshgrid(np.arange(-0.2, 0.2, ds) + ds / 2, np.arange(0.0, zs - 1e-9, ds)[:9] + ds / 2)
    zs = zz.max() + ds / 2
    pts = np.stack([xs.ravel(), zz.ravel()], 1)
    z = np.arange(0.0025, 0.1225, 0.005)
    s = [np.sum(ds * ds * lucy_kernel(np.hypot(pts[:, 0], pts[:, 1] - q), H, 2)) for q in z]
    arr = np.zeros((1, len(z), len(channel.PROFILE_COLUMNS)))
    arr[0, :, channel.PROFILE_COLUMNS.index("kernel_sum")] = s
    assert channel.surface_depth(arr, z) == pytest.approx(zs, abs=ds / 4)


def _run(name, tmp_path, sets=(), np_=None):
    out = tmp_path / name
    if np_:
        cmd = lmpsed_cmd("run", CASES / f"{name}.toml", "--out", out, "--np", np_, *sum((["--set", s] for s in sets), []))
        subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=600)
        return json.loads((out / "results.json").read_text())
    case = load_case(CASES / f"{name}.toml", list(sets))
    return run_case(case, out, source=name, progress=False)


def test_poiseuille_profile_within_one_percent(tmp_path):
    # exact: u = a y (H - y) / (2 nu); 20 particles across, no-slip particle walls (Adami et al. 2012), Morris
    # viscosity; the time-averaged probe profile over [0.4, 0.6] s, points from ds/2 to H - ds/2
    r = _run("poiseuille_2d", tmp_path)
    m = r["metrics"]
    assert r["status"] == "ok", r.get("analysis_error")
    assert m["profile_points_used"] >= 20
    assert m["profile_max_error_pct"] <= 1.0, m["profile_max_error_pct"]
    assert m["mass_balance_error"] == 0.0
    q_exact = 0.2 * 0.02 ** 3 / (12 * 1e-3)     # a H^3 / (12 nu)
    assert m["discharge"] == pytest.approx(q_exact, rel=0.02)
    # lmpsed report channel: the run's row and its profile figure
    from lmpsed.experiments.channel.tables import write_report

    md, png = write_report(tmp_path, tmp_path / "report")
    assert "| poiseuille_2d | 0.001 |" in md.read_text() and png.stat().st_size > 0


def test_uniform_stream_balance_and_velocity(tmp_path):
    r = _run("stream_2d", tmp_path)
    m = r["metrics"]
    assert r["status"] == "ok", r.get("analysis_error")
    # exact counting: every particle that entered and every one deleted is accounted for
    assert m["particles_in"] > 0 and m["particles_out"] > 0
    assert m["mass_balance_error"] == 0.0
    # the inflow count: u t / ds columns of 10 rows (within one column)
    assert abs(m["particles_in"] - 0.5 * 1.2 / 0.01 * 10) <= 10
    # uniform: the velocity at mid-length within 1 % of the inflow's
    assert m["mean_velocity"] == pytest.approx(0.5, rel=0.01)
    assert m["profile_max_error_pct"] <= 1.0
    assert m["discharge_in"] == pytest.approx(0.05, rel=0.01)
    assert m["discharge_out"] == pytest.approx(0.05, rel=0.01)


@pytest.mark.mpi
def test_stream_one_vs_two_ranks(tmp_path):
    sets = ["run.time=0.3", "analysis.window=[0.1,0.3]"]
    one = _run("stream_2d", tmp_path / "np1", sets, np_=1)["metrics"]
    two = _run("stream_2d", tmp_path / "np2", sets, np_=2)["metrics"]
    for k in ("particles_in", "particles_out", "fluid_particles_change"):
        assert one[k] == two[k], k
    for k in ("mean_velocity", "discharge", "flow_depth"):
        assert two[k] == pytest.approx(one[k], rel=1e-6), k


def test_periodic_flume_conserves_and_drives(tmp_path):
    # a short piece of periodic_A: the particle count never changes, the drive holds the bulk velocity
    r = _run("periodic_A", tmp_path, ["run.time=0.6", "analysis.window=[0.3,0.6]"])
    m = r["metrics"]
    assert r["status"] == "ok", r.get("analysis_error")
    assert m["mass_balance_error"] == 0.0
    assert abs(m["drive_error_pct"]) <= 2.0, m["drive_error_pct"]


def test_grid_profile_of_a_stream(tmp_path):
    # a 5 x 4 grid of probe points (x fastest) over the stream: one array per sample in timeseries.h5, the uniform
    # velocity within 1 % at every point
    import h5py

    grid = "output.profiles=[{name='g', start=[0.1, 0.0125], end=[0.3, 0.0875], grid=[5, 4]}]"
    r = _run("stream_2d", tmp_path, [grid, "analysis.profile=g", "run.time=0.4", "analysis.window=[0.2,0.4]"])
    assert r["status"] == "ok", r.get("analysis_error")
    with h5py.File(tmp_path / "stream_2d" / "timeseries.h5") as f:
        a = f["profiles/g"][()]
        t = f["time"][()]
        mean = f["final/profiles/g/mean"]           # the time average over the window, with the window
        np.testing.assert_allclose(mean.attrs["window"], [0.2, 0.4])
        sel = (t >= 0.2 - 1e-12) & (t <= 0.4 + 1e-12)
        assert mean.attrs["samples"] == sel.sum()
        np.testing.assert_allclose(mean[()], a[sel].mean(axis=0), rtol=1e-12)
    assert a.shape == (len(t), 20, len(channel.PROFILE_COLUMNS))
    np.testing.assert_allclose(a[0, :5, 0], np.linspace(0.1, 0.3, 5))       # x fastest
    np.testing.assert_allclose(a[0, ::5, 1], np.linspace(0.0125, 0.0875, 4))
    np.testing.assert_allclose(a[t > 0.2, :, 3], 0.5, rtol=0.01)


def test_tilted_flume_hydrostatic_density_uses_the_normal_gravity():
    # periodic_A: gravity tilted by atan(S_b); the water's initial density is Tait-hydrostatic under g cos(slope)
    # (the along-bed component drives the flow and does not compress the water): distinguishable from |g| since
    # the two differ by 6e-6, the density by ~3e-8 relative
    from lmpsed.builder import build_system

    case = load_case(CASES / "periodic_A.toml")
    system = build_system(case)
    water = system.type == 1
    z, rho = system.x[water, 1], system.rho[water]
    rho0, B = 998.21, 13.0 ** 2 * 998.21 / 7.0
    surface = case.fluid.blocks[0].surface       # every block's: the level once the pores have filled
    assert all(b.surface == surface for b in case.fluid.blocks)
    for g, close in ((9.81 * math.cos(math.atan(0.0035)), True), (9.81, False)):
        expect = rho0 * (1.0 + rho0 * g * (surface - z) / B) ** (1.0 / 7.0)
        assert np.allclose(rho, expect, rtol=1e-12, atol=0) == close
