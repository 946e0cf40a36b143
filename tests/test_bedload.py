"""Bed-load transport (lmpsed.experiments.bedload, compute grain/profile, lmpsed.dem.bed's periodic pour): the slice
volumes of the solid-fraction profile, the transport measurement on a synthetic grain field moving at a known
velocity (flux, grains in motion, entrainment events, in LAMMPS through the deck), the bed level and surface
definitions, the metrics on synthetic series against the momentum balance, and the case files."""
import math
from pathlib import Path

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY

from conftest import ROOT, assert_generated_case_files
from lmpsed.builder import build_system
from lmpsed.deck import make_deck
from lmpsed.dem.bed import load_bed
from lmpsed.engine import Engine
from lmpsed.experiments import bedload
from lmpsed.experiments.bedload import cases
from lmpsed.plugin import build as build_plugin
from lmpsed.scenario import load_case

CASES = ROOT / "cases" / "bedload"


def profile(e, cid="gp"):
    return np.array(e.lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY), dtype=float)


def grain_box(e, dim, L, H, grains, v=(0.0, 0.0, 0.0)):
    """Grains (x, y, z, r) in a box periodic along x (and y in 3D), all moving at v."""
    zlo, zhi = (-0.05, 0.05) if dim == 2 else (0.0, H)
    yhi = H if dim == 2 else L
    e.commands(f"""
units si
dimension {dim}
atom_style sphere
boundary p {'f p' if dim == 2 else 'p f'}
region box block 0 {L} 0 {yhi} {zlo} {zhi}
create_box 1 box
""")
    for x, y, z, r in grains:
        e.command(f"create_atoms 1 single {x} {y} {z} units box")
    for i, (*_, r) in enumerate(grains, 1):
        e.command(f"set atom {i} diameter {2 * r} density 2500")
    e.command(f"velocity all set {v[0]} {v[1]} {v[2]} units box")
    e.command(f"plugin load {build_plugin()}")


@pytest.mark.parametrize("dim", [2, 3])
def test_slice_volumes_sum_to_the_grains(dim):
    # grains cut by many slabs: the slabs' solid volumes add up to pi r^2 (disc) / 4/3 pi r^3 (sphere) per grain, and
    # the solid fraction is that volume over the slab (L dz, or L^2 dz)
    L, r = 0.1, 0.0123
    grains = [(0.03, 0.031, 0.0 if dim == 2 else 0.05, r), (0.07, 0.0517, 0.0 if dim == 2 else 0.02, 0.7 * r)]
    with Engine(plugin=False) as e:
        grain_box(e, dim, L, 0.1, grains)
        up = "y" if dim == 2 else "z"
        e.commands([f"compute gp all grain/profile {up} 0.0 0.1 37", "run 0"])
        a = profile(e)
    vol = [math.pi * g[3] ** 2 if dim == 2 else 4 / 3 * math.pi * g[3] ** 3 for g in grains]
    assert a[:, 5].sum() == pytest.approx(sum(vol), rel=1e-12)
    dz = 0.1 / 37
    area = L if dim == 2 else L * L
    assert np.allclose(a[:, 1], a[:, 5] / (area * dz), rtol=1e-12)
    assert a[:, 4].sum() == 2
    assert np.allclose(a[:, 0], (np.arange(37) + 0.5) * dz)


def test_slice_of_a_sphere_is_exact():
    # one slab [c - r/2, c + r/2] of a sphere: pi (r^2 r - (r^3/8 + r^3/8)/3) = 11/12 pi r^3; of a disc: r^2 (sqrt(3)/2
    # + pi/3)
    r, L = 0.01, 0.05
    with Engine(plugin=False) as e:
        grain_box(e, 3, L, 0.05, [(0.025, 0.025, 0.025, r)])
        e.commands(["compute gp all grain/profile z 0.02 0.03 1", "run 0"])
        assert profile(e)[0, 5] == pytest.approx(11 / 12 * math.pi * r ** 3, rel=1e-12)
    with Engine(plugin=False) as e:
        grain_box(e, 2, L, 0.05, [(0.025, 0.025, 0.0, r)])
        e.commands(["compute gp all grain/profile y 0.02 0.03 1", "run 0"])
        assert profile(e)[0, 5] == pytest.approx(r * r * (math.sqrt(3) / 2 + math.pi / 3), rel=1e-12)


def test_row_of_touching_discs_and_its_bed_level():
    # a row of touching discs (d, period L = n d): solid fraction pi/4 averaged over the row's height, 1 at the centre
    # line; the bed level (half the bulk) lies where 2 sqrt(r^2 - u^2) / d = 1/2 above the centres, u = r sqrt(3)/2
    d, n = 0.01, 10
    grains = [((k + 0.5) * d, 0.02, 0.0, d / 2) for k in range(n)]
    with Engine(plugin=False) as e:
        grain_box(e, 2, n * d, 0.05, grains, v=(0.3, 0.0, 0.0))
        e.commands(["compute gp all grain/profile y 0.0 0.05 1000", "run 0"])
        a = profile(e)
    inrow = (a[:, 0] > 0.015) & (a[:, 0] < 0.025)
    assert a[inrow, 1].mean() == pytest.approx(math.pi / 4, rel=2e-3)
    assert a[:, 1].max() == pytest.approx(1.0, abs=1e-3)
    assert np.allclose(a[a[:, 5] > 0, 2], 0.3, rtol=1e-12)     # the solid velocity of a uniformly moving row
    half = bedload.half_level(a[:, 0], a[:, 1])
    # bulk = median over phi > max/2; for a single row that is the median of 2 sqrt(1 - (u/r)^2) above 1/2
    s = a[:, 1]
    bulk = np.median(s[s > 0.5 * s.max()])
    u = (d / 2) * math.sqrt(1 - (bulk / 2) ** 2)
    assert half == pytest.approx(0.02 + u, abs=5e-5)




def written_deck(name, folder, sets=()):
    """The committed case file ``name`` (with --set overrides), its system and its deck written to ``folder``."""
    case = load_case(CASES / name, list(sets))
    system = build_system(case)
    deck = make_deck(system, str(build_plugin()))
    deck.write(folder)
    return case, system, deck


def grain_volume(diameter, dim):
    """pi r^2 per unit length in 2D (LAMMPS' disc), 4/3 pi r^3 in 3D."""
    r = np.asarray(diameter) / 2
    return float(np.sum(math.pi * r ** 2 if dim == 2 else 4.0 / 3.0 * math.pi * r ** 3))


@pytest.mark.parametrize("name", ["2d_theta0.12.toml", "3d_unresolved_theta0.12.toml"])
def test_transport_measurement_on_grains_moving_at_known_velocity(tmp_path, name):
    # the bed's mobile grains all moving at u = 0.2 m/s: the flux q_s = sum m u / (rho_s L W) = V u / (L W) exactly
    # per unit width (2D: W = 1, V of the discs per unit length), all of them in motion; half of them stopped: q_s
    # falls by their volume's share and as many are counted still
    case, system, deck = written_deck(name, tmp_path)
    bl = system.instruments["bedload"]
    bed = system.grains[1]
    dim = case.dimension
    n = len(bed.centers)
    L = (case.domain.hi[0] - case.domain.lo[0]) * ((case.domain.hi[1] - case.domain.lo[1]) if dim == 3 else 1.0)
    vol = grain_volume(system.diameter[system.type == bed.type], dim)
    u = 0.2
    with Engine() as e:
        e.commands(deck.setup_in(tmp_path))
        e.commands(["run 0", f"velocity bedgrains set {u} 0 0 units box", "run 0"])
        assert e.variable("bl_flux") == pytest.approx(vol * u / L, rel=1e-12)
        assert e.variable("bl_moving_n") == n == bl["grains"]
        # stop the grains of ids below the median and count again one sample later (no force acts in 0 steps)
        ids = np.sort(np.flatnonzero(system.type == bed.type) + 1)
        half = ids[: n // 2]
        e.command(f"group slow id {' '.join(str(i) for i in half)}")
        e.commands(["velocity slow set 0 0 0 units box", "run 0"])
        slow_vol = grain_volume(system.diameter[half - 1], dim)
        assert e.variable("bl_flux") == pytest.approx((vol - slow_vol) * u / L, rel=1e-12)
        assert e.variable("bl_moving_n") == n - n // 2


def synthetic_series(case, system, nt=50, zb=0.06, zs=0.108, q=2.0e-5):
    """Series of a steady bed: a given solid profile (a block of phi = 0.6 up to z_b), the water's kernel sum up
    to z_s, a constant flux q."""
    bl = system.instruments["bedload"]
    t = np.linspace(0.0, 2.0, nt)
    z = (np.arange(200) + 0.5) * (0.2 / 200)
    phi = np.where(z < zb, 0.6, 0.0)
    solid = np.zeros((nt, 200, 6))
    solid[:, :, 0], solid[:, :, 1] = z, phi
    opts = case.analysis.options
    pr = next(p for p in case.output.profiles if p.name == opts["profile"])
    nx, nz = pr.grid
    zz = np.linspace(pr.start[1], pr.end[1], nz)
    grid = np.zeros((nt, nx * nz, 10))
    grid[:, :, 1] = np.repeat(zz, nx)
    grid[:, :, 8] = np.where(grid[:, :, 1] < zs, 1.0, 0.0)
    # a kernel sum that falls linearly over one ds across the surface, as a lattice's does
    ds = case.fluid.spacing
    grid[:, :, 8] = np.clip((zs - grid[:, :, 1]) / ds + 0.5, 0.0, 1.0)
    series = {"time": t, "bedload/solid_profile": solid, f"profiles/{opts['profile']}": grid,
              "bedload/flux": np.full(nt, q), "bedload/moving": np.full(nt, 3.0),
              "bedload/grain_count": np.full(nt, bl["grains"]), "bedload/fluid_count": np.full(nt, 500.0),
              "bedload/grain_top": np.full(nt, zb), "bedload/fluid_velocity": np.full(nt, 0.8),
              "bedload/entrained": np.ones(nt), "bedload/deposited": np.zeros(nt)}
    return series


def test_metrics_of_synthetic_series_follow_the_momentum_balance():
    # the synthetic steady bed: bed level z_b, depth z_s - z_b, tau = rho g sin(a) h, theta, q* = q / sqrt((s-1) g d^3)
    case = load_case(CASES / "2d_theta0.12.toml")
    system = build_system(case)
    bl = system.instruments["bedload"]
    nt, zb, zs, q = 50, 0.06, 0.108, 2.0e-5
    series = synthetic_series(case, system, nt, zb, zs, q)
    t = series["time"]
    ds = case.fluid.spacing
    m, ref = bedload.metrics(case, system, series)
    assert m["bed_level"] == pytest.approx(zb, abs=0.2 / 200)
    assert m["water_surface"] == pytest.approx(zs, abs=0.1 * ds)
    h = m["water_surface"] - m["bed_level"]
    g = case.gravity_vector()
    assert m["bed_shear_stress"] == pytest.approx(1000.0 * g[0] * h, rel=1e-12)
    d, s1 = bl["diameter"], bl["density"] / 1000.0 - 1.0
    assert m["shields_number"] == pytest.approx(m["bed_shear_stress"] / (1500.0 * 9.81 * d), rel=1e-12)
    assert m["transport_rate"] == pytest.approx(q) and m["transport_rate_uncertainty"] == pytest.approx(0.0, abs=1e-15)
    assert m["transport_rate_dimensionless"] == pytest.approx(q / math.sqrt(s1 * 9.81 * d ** 3), rel=1e-12)
    assert m["grains_in_motion_fraction"] == pytest.approx(3.0 / bl["grains"])
    assert m["steady"] and m["grain_count_change"] == 0 and m["grains_below_surface"]
    w = m["window"]
    inw = (t >= w[0]) & (t <= w[1])
    assert m["entrainment_rate"] == pytest.approx((inw.sum() - 1) / (t[inw][-1] - t[inw][0]) / bl["area"])
    # the laws at the measured theta
    th = m["shields_number"]
    assert ref["wong_parker_3_2"] == pytest.approx(3.97 * max(th - 0.0495, 0) ** 1.5, rel=1e-9)
    assert ref["meyer_peter_mueller"] == pytest.approx(8 * max(th - 0.047, 0) ** 1.5, rel=1e-9)


def test_top_layer_stress_fraction():
    # the water's force along the flow by height: tau_b A on the slab of the top grains' centres reads 1; the same
    # force half of it a diameter and a half below the bed level reads 1/2
    case = load_case(CASES / "2d_theta0.12.toml")
    system = build_system(case)
    bl = system.instruments["bedload"]
    series = synthetic_series(case, system)
    tau = bedload.metrics(case, system, series)[0]["bed_shear_stress"]
    dz = bl["profile_top"] / bl["profile_bins"]
    z = (np.arange(bl["profile_bins"]) + 0.5) * dz
    prof = np.zeros((len(series["time"]), bl["profile_bins"], 2))
    d = bl["diameter"]
    top, deep = np.argmin(abs(z - (0.06 - d / 2))), np.argmin(abs(z - (0.06 - 1.5 * d)))
    prof[:, top, 0] = tau * bl["area"]
    series["bedload/fluid_force_profile"] = prof
    assert bedload.metrics(case, system, series)[0]["top_layer_stress_fraction"] == pytest.approx(1.0, rel=1e-9)
    prof[:, top, 0] /= 2
    prof[:, deep, 0] = tau * bl["area"] / 2
    assert bedload.metrics(case, system, series)[0]["top_layer_stress_fraction"] == pytest.approx(0.5, rel=1e-9)


def test_block_stats():
    v = np.concatenate([np.full(10, 1.0), np.full(10, 3.0)] * 1)
    mean, err = bedload.block_stats(v, blocks=2)
    assert mean == 2.0 and err == pytest.approx(np.std([1.0, 3.0], ddof=1) / math.sqrt(2))


def test_log_law_start():
    # the 3D unresolved files start the water at u = (u_* / kappa) ln(30 y / k_s) above the bed's top (k_s = 2.5 d,
    # u_* = sqrt(g H S)), at rest below; the lattice rows of the built water against the formula (between the
    # profile's points the interpolation is linear in y, the log law concave: at most the chord's error)
    case = load_case(CASES / "3d_unresolved_theta0.17.toml")
    system = build_system(case)
    fluid = system.type == 1
    z, u = system.x[fluid, 2], system.v[fluid]
    top, S = case.fluid.turbulence_bed, math.tan(case.gravity.slope)
    ustar = math.sqrt(9.81 * cases.DEPTH * S)
    assert np.all(u[z <= top + 2.5 * cases.DIAMETER / 30.0] == 0.0) and np.all(u[:, 1:] == 0.0)
    above = z > top + 0.002
    law = ustar / 0.41 * np.log(30.0 * (z[above] - top) / (2.5 * cases.DIAMETER))
    assert np.allclose(u[above, 0], law, rtol=0.03)
    assert u[above, 0].min() < law.min() * 1.03 and np.all(u[above, 0] <= law * (1 + 1e-9))   # chords lie below
    assert u[z > top, 0].mean() == pytest.approx(cases.log_law_mean_velocity(S), rel=0.1)


def test_case_files_are_the_generators(tmp_path):
    assert_generated_case_files(CASES, cases.write_case_files, tmp_path)


@pytest.mark.parametrize("dim", [2, 3])
def test_the_poured_beds(dim):
    # the committed beds: the spec's grain count, at rest, every grain above the base's top and inside the period
    bed = load_bed(CASES / "beds" / f"bed_{dim}d.npz")
    spec = cases.bed_spec(dim)
    assert len(bed.radii) == spec.count
    assert bed.info["at_rest"]
    up = dim - 1
    base = spec.base()
    assert np.all(bed.positions[:, up] > 0.5 * spec.diameter)
    for x in bed.positions:       # no grain inside a base grain (nested in its hollows at most by the contact overlap)
        dx = np.abs(base[:, :dim] - x[:dim])
        dx[:, 0] = np.minimum(dx[:, 0], spec.length - dx[:, 0])
        if dim == 3:
            dx[:, 1] = np.minimum(dx[:, 1], spec.width - dx[:, 1])
        assert np.min(np.linalg.norm(dx, axis=1)) > 0.95 * spec.diameter
    assert np.all((bed.positions[:, 0] >= 0) & (bed.positions[:, 0] < spec.length))
    # the mobile layer is 5 layers thick: mean top between 4 and 6 d above the base's top
    assert 4.0 * spec.diameter < bed.height - spec.diameter < 6.0 * spec.diameter


def test_shields_slope_design():
    # S = theta (s - 1) d / H, and the log-law velocity scale u_* 2.5 ln(11 H / k_s)
    assert cases.slope_for(0.1) == pytest.approx(0.1 * 1.5 * 0.01 / 0.05)
    u_star = math.sqrt(9.81 * 0.05 * 0.03)
    assert cases.log_law_mean_velocity(0.03) == pytest.approx(u_star * 2.5 * math.log(11 * 0.05 / 0.025))


def test_critical_shields_by_extrapolation():
    # q* = 4 (theta - 0.05)^1.5 exactly: the root of the q*^(2/3) line is 0.05, whatever the points (above the
    # threshold; the points at rest are left out)
    from lmpsed.experiments.bedload.tables import critical_shields

    th = np.array([0.02, 0.04, 0.08, 0.12, 0.2, 0.3])
    q = 4.0 * np.maximum(th - 0.05, 0.0) ** 1.5
    c = critical_shields(th, q)
    assert c["critical_shields"] == pytest.approx(0.05, abs=1e-12) and c["points"] == 4
    assert c["coefficient_3_2"] == pytest.approx(4.0, rel=1e-9)
    assert critical_shields([0.1], [0.01])["critical_shields"] is None


def test_report_from_results(tmp_path):
    import json
    from lmpsed.experiments.bedload.tables import write_report

    for k, th in enumerate((0.02, 0.1, 0.2)):
        d = tmp_path / f"p{k}"
        d.mkdir()
        q = 3.97 * max(th - 0.0495, 0) ** 1.5
        (d / "results.json").write_text(json.dumps({
            "experiment": "bedload", "parameters": {"case": {"dimension": 2}, "coupling": {"method": "mlj"}},
            "wall_time_s": 100.0 * (k + 1), "simulated_time": 10.0, "nprocs": 1,
            "metrics": {"shields_number": th, "transport_rate_dimensionless": q, "window": [5, 10],
                        "transport_rate_dimensionless_uncertainty": 0.0, "steady": th > 0.15},
            "reference": bedload.laws(th, 0.01, 2500.0, 1000.0, 9.81)}))
    md, png = write_report(tmp_path, tmp_path / "report")
    text = md.read_text()
    assert "0.0495 (2 points: no uncertainty)" in text and "all at rest (q* < 0.001): yes" in text
    assert "(within a factor 2: 2 of 2; steady windows: 1 of 2)" in text
    assert "- cost: 3 runs, 600 s wall in all (0.17 h), 30 s simulated, 1 rank(s) per run\n" in text
    assert png.exists()
    import shutil
    shutil.rmtree(tmp_path / "p0")                         # no point below theta = 0.03: nothing to call at rest
    text = write_report(tmp_path, tmp_path / "report")[0].read_text()
    assert "points below theta = 0.03: none\n" in text and "all at rest" not in text


@pytest.mark.parametrize("clearance", ["radius", "equilibrium"])
def test_initial_water_clears_the_grains(clearance):
    # the builder removes the water inside the grains ("radius": the pores stay full) or also within the MLJ law's
    # equilibrium distance d_weq of their surface ("equilibrium"); the grains across the periodic boundary are in
    # the box, and the settled bed's contacts (overlapping by its weight) are accepted
    from lmpsed.builder import FLUID, smoothing_length

    case = load_case(CASES / "2d_theta0.12.toml")
    case = case.model_copy(update={"coupling": case.coupling.model_copy(update={"fluid_clearance": clearance})})
    system = build_system(case)
    gap = 0.0 if clearance == "radius" else case.coupling.psi_eq * case.coupling.d_w0_over_h * smoothing_length(case)
    fluid = system.x[system.type == FLUID, :2]
    grains = np.concatenate([g.centers[:, :2] for g in system.grains])
    L = case.domain.hi[0]
    dx = np.abs(fluid[:, None, 0] - grains[None, :, 0])
    dx = np.minimum(dx, L - dx)                       # periodic along x
    dist = np.hypot(dx, fluid[:, None, 1] - grains[None, :, 1])
    assert dist.min() >= 0.5 * cases.DIAMETER + gap - 1e-12
    if clearance == "equilibrium":    # and only those: some water lies just beyond that distance
        assert dist.min() < 0.5 * cases.DIAMETER + gap + case.fluid.spacing
    assert system.derived["fluid_removed_inside_grains"] > 0


MPI_SCRIPT = """
import sys
import numpy as np
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY
from lmpsed.builder import build_system
from lmpsed.deck import make_deck
from lmpsed.engine import Engine, is_root
from lmpsed.plugin import build
from lmpsed.scenario import load_case

case = load_case(sys.argv[1])
system = build_system(case)
deck = make_deck(system, str(build()))
from pathlib import Path
out = Path(sys.argv[2])
if is_root():
    deck.write(out)
from mpi4py import MPI
MPI.COMM_WORLD.Barrier()
with Engine() as e:
    e.commands(deck.setup_in(out))
    # the grains moving at velocities that depend on their position only (the same on any number of ranks)
    e.commands(["variable ux atom 0.05*sin(200*x)+0.02", "variable uy atom 0.03*cos(300*y)",
                "velocity bedgrains set v_ux v_uy 0 units box", "run 0"])
    a = np.array(e.lmp.numpy.extract_compute("bl_solid", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY), dtype=float)
    vals = np.array([e.variable("bl_flux"), e.variable("bl_moving_n"), e.variable("bl_count")])
    if is_root():
        np.savez(out / "values.npz", profile=a, values=vals, nprocs=MPI.COMM_WORLD.Get_size())
"""


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    # the flux, the count in motion and the solid-fraction profile of the committed 2D bed: the same on 1 and 2 ranks
    import os
    import subprocess
    import sys

    script = tmp_path / "bedload_mpi.py"
    script.write_text(MPI_SCRIPT)
    res = {}
    for n in (1, 2):
        out = tmp_path / f"r{n}"
        out.mkdir()
        cmd = [sys.executable, str(script), str(CASES / "2d_theta0.12.toml"), str(out)]
        if n > 1:
            cmd = [str(Path(sys.executable).parent / "mpirun"), "-np", str(n)] + cmd
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=dict(os.environ, OMP_NUM_THREADS="1"))
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        res[n] = dict(np.load(out / "values.npz"))
    assert int(res[2]["nprocs"]) == 2
    v1, v2 = res[1]["values"], res[2]["values"]
    assert v1[1] > 10 and v1[2] == 150                   # grains in motion; all counted
    np.testing.assert_allclose(v2, v1, rtol=1e-12, atol=1e-15)
    p1, p2 = res[1]["profile"], res[2]["profile"]
    assert p1[:, 1].max() > 0.5
    np.testing.assert_allclose(p2, p1, rtol=1e-10, atol=1e-13)


def test_hindrance_in_the_deck_and_a_run_saved_before_the_field(tmp_path):
    # coupling.hindrance = "di_felice" puts "hindrance difelice" on pair sph/dem/drag; a system saved before the
    # field existed (a run started with an older lmpsed, resumed) builds its deck without it
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    case = load_case(CASES / "2d_unresolved_theta0.12.toml", ["coupling.hindrance=di_felice",
                                                              "coupling.lift_coefficient=0",
                                                              "coupling.turbulent_fluctuations=false"])
    system = build_system(case)
    styles = [s for _, s in coupling_part(system).pair_styles]
    assert styles == ["sph/dem/drag gradient corrected hindrance difelice"]
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["coupling"]["hindrance"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert [s for _, s in coupling_part(load_system(tmp_path)).pair_styles] == ["sph/dem/drag gradient corrected"]


@pytest.mark.parametrize("held", [False, True])
def test_fixed_base_in_the_drag(held):
    # coupling.fixed_grains_drag puts the fixed base's type in pair sph/dem/drag (its drag holds the water in the
    # base's pores), otherwise only the mobile grains' type; a system saved before the field builds without it
    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    case = load_case(CASES / "3d_unresolved_theta0.17.toml", [f"coupling.fixed_grains_drag={str(held).lower()}"])
    system = build_system(case)
    fixed = {g.type for g in system.grains if g.fixed}
    mobile = {g.type for g in system.grains if not g.fixed}
    coupled = {int(c.split()[1]) for _, c in coupling_part(system).pair_coeffs if "sph/dem/drag" in c}
    assert coupled == (fixed | mobile if held else mobile) and fixed and mobile
    assert load_case(CASES / "3d_unresolved_theta0.17.toml").coupling.fixed_grains_drag   # the 3D sweep's choice


def test_drag_factor_in_the_deck(tmp_path):
    # coupling.drag_factor != 1 adds "drag_factor F" to pair sph/dem/drag (1: nothing, as before; a system saved
    # before the field builds without it); outside (0, 10] refused, the field named
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    case = load_case(CASES / "2d_unresolved_theta0.12.toml", ["coupling.drag_factor=0.5"])
    system = build_system(case)
    assert " drag_factor 0.5 " in [s for _, s in coupling_part(system).pair_styles][0]
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["coupling"]["drag_factor"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert "drag_factor" not in [s for _, s in coupling_part(load_system(tmp_path)).pair_styles][0]
    assert "drag_factor" not in [s for _, s in coupling_part(build_system(
        load_case(CASES / "2d_unresolved_theta0.12.toml"))).pair_styles][0]
    for bad in ("0", "11"):
        with pytest.raises(Exception, match="drag_factor"):
            load_case(CASES / "2d_unresolved_theta0.12.toml", [f"coupling.drag_factor={bad}"])


def test_sheltering_exposure_in_the_deck(tmp_path):
    # coupling.sheltering = "exposure": pair sph/dem/drag's "exposure ZP" with the zero plane zero_plane_depth
    # diameters below fluid.turbulence_bed (the 2D file: 0.056 - 0.25 x 0.01 = 0.0535 m; depth 0.5: 0.051 m); off
    # by default and in a system saved before the field; refused with another coupling method, with the layer
    # velocity, without the mixing length's bed, in a domain not periodic along the bed, the field named
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    def style(case):
        return next(s for _, s in coupling_part(case).pair_styles if s.startswith("sph/dem/drag"))

    base = CASES / "2d_unresolved_theta0.12.toml"
    assert "exposure" not in style(build_system(load_case(base)))
    system = build_system(load_case(base, ["coupling.sheltering=exposure"]))
    assert " exposure 0.0535 " in style(system)
    assert " exposure 0.051 " in style(build_system(load_case(base, ["coupling.sheltering=exposure",
                                                                    "coupling.zero_plane_depth=0.5"])))
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["coupling"]["exposure_plane"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert "exposure" not in style(load_system(tmp_path))
    with pytest.raises(Exception, match="sheltering = 'exposure': only with coupling.method = 'unresolved'"):
        load_case(CASES / "2d_theta0.12.toml", ["coupling.sheltering=exposure"])
    with pytest.raises(Exception, match="sheltering = 'exposure': only with .* velocity_averaging = 'kernel'"):
        load_case(base, ["coupling.sheltering=exposure", "coupling.velocity_averaging=layer"])
    with pytest.raises(Exception, match="zero_plane_depth"):
        load_case(base, ["coupling.sheltering=exposure", "coupling.zero_plane_depth=3"])
    with pytest.raises(ValueError, match="sheltering = 'exposure' needs fluid.turbulence = 'mixing_length'"):
        build_system(load_case(base, ["coupling.sheltering=exposure", "fluid.turbulence=none",
                                      "coupling.turbulent_fluctuations=false"]))
    with pytest.raises(ValueError, match=r"sheltering = 'exposure' needs a domain periodic along the bed"):
        build_system(load_case(CASES.parent / "settling" / "A.toml",
                               ["coupling.method=unresolved", "coupling.sheltering=exposure"]))


def test_lift_in_the_deck(tmp_path):
    # coupling.lift_coefficient > 0 adds "lift C_L" to pair sph/dem/drag (0: none, as before; a system saved before
    # the field builds without it); a negative value is refused, the field named
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    case = load_case(CASES / "3d_unresolved_theta0.17.toml", ["coupling.lift_coefficient=0.2",
                                                              "coupling.turbulent_fluctuations=false"])
    system = build_system(case)
    assert [s for _, s in coupling_part(system).pair_styles] == [
        "sph/dem/drag gradient corrected hindrance difelice lift 0.2"]
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["coupling"]["lift_coefficient"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert [s for _, s in coupling_part(load_system(tmp_path)).pair_styles] == [
        "sph/dem/drag gradient corrected hindrance difelice"]
    with pytest.raises(Exception, match="lift_coefficient"):
        load_case(CASES / "3d_unresolved_theta0.17.toml", ["coupling.lift_coefficient=-0.1"])


def test_coarse_graining_radius_in_the_deck(tmp_path):
    # coupling.coarse_graining_radius is the support of pair sph/dem/drag's coefficients, by default max(2h, 1.5 d):
    # the files' 2h = 1.5 d at ds = d/2, 1.5 d at d/4 (2h = 0.75 d); a system saved before the field builds with 2h;
    # below 2h, or with another coupling method, refused, the field named
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    def supports(system):
        return {float(c.split()[3]) for _, c in coupling_part(system).pair_coeffs if "sph/dem/drag" in c}

    fine = ["fluid.spacing=0.0025"]
    assert supports(build_system(load_case(CASES / "2d_unresolved_theta0.12.toml"))) == {0.015}
    assert supports(build_system(load_case(CASES / "2d_unresolved_theta0.12.toml", fine))) == {0.015}
    assert supports(build_system(load_case(CASES / "3d_unresolved_theta0.12.toml"))) == {0.015}
    system = build_system(load_case(CASES / "2d_unresolved_theta0.12.toml",
                                    fine + ["coupling.coarse_graining_radius=0.02"]))
    assert supports(system) == {0.02}
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["derived"]["coupling_support"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert supports(load_system(tmp_path)) == {0.0075}
    with pytest.raises(ValueError, match=r"coupling.coarse_graining_radius = 0.01 m: must be >= .* 2h = 0.015"):
        build_system(load_case(CASES / "2d_unresolved_theta0.12.toml", ["coupling.coarse_graining_radius=0.01"]))
    with pytest.raises(Exception, match="coarse_graining_radius.*only with coupling.method = 'unresolved'"):
        load_case(CASES / "2d_theta0.12.toml", ["coupling.coarse_graining_radius=0.02"])


def test_velocity_averaging_layer_in_the_deck():
    # coupling.velocity_averaging = "layer": pair sph/dem/drag's "layer ds" (bins of the water's spacing: 0.005 m at
    # the files' ds = d/2, 0.0025 m at d/4), off by default; with another coupling method, or in a domain not
    # periodic along the bed, refused with the field named
    from lmpsed.deck.coupling import coupling_part

    def style(overrides=()):
        system = build_system(load_case(CASES / "2d_unresolved_theta0.12.toml", list(overrides)))
        return next(s for _, s in coupling_part(system).pair_styles if s.startswith("sph/dem/drag"))

    assert "layer" not in style()
    assert " layer 0.005 " in style(["coupling.velocity_averaging=layer"])
    assert " layer 0.0025 " in style(["coupling.velocity_averaging=layer", "fluid.spacing=0.0025"])
    with pytest.raises(Exception, match="velocity_averaging = 'layer': only with coupling.method = 'unresolved'"):
        load_case(CASES / "2d_theta0.12.toml", ["coupling.velocity_averaging=layer"])
    with pytest.raises(ValueError, match=r"velocity_averaging = 'layer' needs a domain periodic along the bed.*"
                                         r"domain.periodic = \[False, False\]"):
        build_system(load_case(CASES.parent / "settling" / "A.toml",
                               ["coupling.method=unresolved", "coupling.velocity_averaging=layer"]))


def test_turbulent_fluctuations_in_the_deck(tmp_path):
    # coupling.turbulent_fluctuations (on in the unresolved files): pair sph/dem/drag's "fluctuations u* bed H seed"
    # with u* = sqrt(g H sin(slope)) of the file (theta 0.12: slope 0.036, H 0.05 m -> u* = sqrt(theta (s - 1) g d)
    # = 0.1329 m/s), the mixing length's bed and depth, the seed, the factors on the time scale and the decay; a
    # system saved before the field builds without it; refused without the unresolved coupling, without the mixing
    # length, without a slope, the field named
    import json

    from lmpsed.builder import load_system
    from lmpsed.deck.coupling import coupling_part

    def style(overrides=()):
        system = build_system(load_case(CASES / "2d_unresolved_theta0.12.toml", list(overrides)))
        return next(s for _, s in coupling_part(system).pair_styles if s.startswith("sph/dem/drag")), system

    case = load_case(CASES / "2d_unresolved_theta0.12.toml")
    assert case.coupling.turbulent_fluctuations and load_case(CASES / "3d_unresolved_theta0.08.toml").coupling.\
        turbulent_fluctuations
    assert "fluctuations" not in style(["coupling.turbulent_fluctuations=false"])[0]
    line, system = style(["coupling.fluctuation_seed=5"])
    words = line.split()
    ustar, bed, depth, seed = words[words.index("fluctuations") + 1:]
    assert float(ustar) == pytest.approx(math.sqrt(0.12 * 1.5 * 9.81 * 0.01), rel=2e-3)
    assert (float(bed), float(depth), seed) == (case.fluid.turbulence_bed, 0.05, "5")
    # the model's two choices as factors: written only where they differ from 1, refused without the fluctuations
    words = style(["coupling.fluctuation_time_factor=2.5", "coupling.fluctuation_decay_factor=0.5"])[0].split()
    assert words[words.index("fluctuations") + 5:] == ["time_factor", "2.5", "decay_factor", "0.5"]
    with pytest.raises(Exception, match="fluctuation_time_factor = 2.0: only with coupling.turbulent_fluctuations"):
        load_case(CASES / "2d_unresolved_theta0.12.toml",
                  ["coupling.turbulent_fluctuations=false", "coupling.fluctuation_time_factor=2"])
    system.save(tmp_path)
    saved = json.loads((tmp_path / "system.json").read_text())
    del saved["coupling"]["fluctuations"]
    (tmp_path / "system.json").write_text(json.dumps(saved))
    assert "fluctuations" not in next(s for _, s in coupling_part(load_system(tmp_path)).pair_styles)
    with pytest.raises(Exception, match="turbulent_fluctuations = true: only with coupling.method = 'unresolved'"):
        load_case(CASES / "2d_theta0.12.toml", ["coupling.turbulent_fluctuations=true"])
    with pytest.raises(ValueError, match="turbulent_fluctuations = true needs fluid.turbulence = 'mixing_length'"):
        style(["fluid.turbulence=none"])
    with pytest.raises(ValueError, match=r"turbulent_fluctuations = true needs gravity.slope > 0"):
        style(["gravity.slope=0"])


def test_water_force_on_the_bed_at_rest_is_its_buoyancy(tmp_path):
    # unresolved coupling: the water's force on the mobile grains (pair sph/dem/drag through fix pair), in total and
    # by the height of the grains' centres; the 2D file's water at rest and hydrostatic: the vertical force is the
    # grains' buoyancy rho_f g V (measured -0.41 %: the Shepard sum min(S, 1) near the lattice), none along the flow,
    # and the slabs add up to the totals (the turbulent fluctuations off: with them still water drags the grains;
    # the water's block without the file's log-law start)
    still = ["coupling.turbulent_fluctuations=false", "fluid.blocks=[{lo=[0.0,0.0],hi=[0.3,0.105],surface=0.105}]"]
    case, system, deck = written_deck("2d_unresolved_theta0.12.toml", tmp_path, still)
    bl = system.instruments["bedload"]
    buoyancy = case.fluid.rest_density * np.linalg.norm(case.gravity_vector()) * bl["volume"]
    with Engine() as e:
        e.commands(deck.setup_in(tmp_path))
        e.command("run 0")
        fx, fv, prof = e.variable("bl_ffx"), e.variable("bl_ffv"), e.global_array("bl_fwp")
    assert fv == pytest.approx(buoyancy, rel=1e-2)
    assert abs(fx) < 1e-5 * fv
    assert prof.shape == (bl["profile_bins"], 2)
    np.testing.assert_allclose(prof.sum(axis=0), [fx, fv], rtol=1e-10, atol=1e-12 * fv)


def test_spinup_turns_the_tilt(tmp_path):
    # gravity.spinup: the tilt at the spin-up's slope until `until`, then linearly to gravity.slope over `ramp`; the
    # deck's fix gravity follows Gravity.slope_at at every time (LAMMPS' clock set by reset_timestep); the default
    # averaging window starts after the ramp; a spin-up past the run's end or inside the window is refused
    sets = ["gravity.spinup.slope=0.075", "gravity.spinup.until=2", "gravity.spinup.ramp=0.5"]
    case, system, deck = written_deck("2d_unresolved_theta0.12.toml", tmp_path, sets)
    g = case.gravity
    assert "gravity 9.81 vector v_g_along v_g_up 0" in deck.setup_in(tmp_path)
    lines = [ln for ln in deck.setup_in(tmp_path).splitlines() if ln.split()[:2] in (
        ["variable", "g_slope"], ["variable", "g_along"], ["variable", "g_up"], ["fix", "gravity"])]
    assert len(lines) == 4
    with Engine(plugin=False) as e:    # the deck's gravity on one free disc of 1 kg
        grain_box(e, 2, 0.1, 0.1, [(0.05, 0.05, 0.0, 0.01)])
        e.commands(["set atom 1 mass 1.0", "group mobile id 1", *lines, "fix plane all enforce2d"])
        for t in (0.0, 1.0, 2.0, 2.1, 2.25, 2.5, 3.0, 9.0):
            e.commands([f"reset_timestep 0 time {t}", "run 0"])
            f = e.lmp.numpy.extract_atom("f")[0]
            np.testing.assert_allclose(f[:2], 9.81 * np.array([math.sin(g.slope_at(t)), -math.cos(g.slope_at(t))]),
                                       rtol=1e-12)
    assert g.slope_at(1.0) == 0.075 and g.slope_at(2.25) == pytest.approx(0.5 * (0.075 + g.slope))
    assert g.slope_at(2.5) == g.slope_at(9.0) == g.slope
    assert bedload.window(case, {"time": np.linspace(0, 4, 5)}) == (2.5, 4.0)
    with pytest.raises(Exception, match="run.time"):
        load_case(CASES / "2d_unresolved_theta0.12.toml", sets + ["run.time=2.4"])
    with pytest.raises(Exception, match="analysis.window"):
        load_case(CASES / "2d_unresolved_theta0.12.toml", sets + ["analysis.window=[2,10]"])
