"""Issue 2: the plugin builds and loads, the coupled default case runs, 1 vs 2 MPI ranks agree, malformed case
files are refused before LAMMPS starts, and a failing run keeps its files and LAMMPS' message."""
import json
import subprocess

import h5py
import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.engine import Engine, LammpsError
from lmpsed.scenario import CaseError, case_from_dict, load_case

DEMO = ROOT / "cases" / "demo" / "settling_2d.toml"
SHORT = ["--set", "run.time=0.45", "--set", "grains.0.hold_until=0.2", "--quiet"]


def test_plugin_builds_and_loads():
    with Engine() as eng:
        styles = eng.plugin_styles()
        assert "pair mlj" in styles and "fix wall/mlj" in styles
        eng.commands("units si\natom_style hybrid sphere sph\nregion b block 0 1 0 1 0 1\ncreate_box 2 b\n"
                     "pair_style mlj\npair_coeff 1 2 10.0 0.01 0.01")


def test_lammps_error_carries_message():
    with Engine(plugin=False) as eng:
        with pytest.raises(LammpsError, match="Unknown command: nonsense_command"):
            eng.command("nonsense_command 1 2")


def test_info_json_lists_packages_and_plugin_styles():
    out = subprocess.run(lmpsed_cmd("info", "--json"), capture_output=True, text=True, check=True).stdout
    info = json.loads(out)
    for key in ("lammps_version", "lammps_packages", "mpi", "plugin_path", "plugin_styles", "liggghts"):
        assert key in info
    assert {"SPH", "GRANULAR", "PLUGIN"} <= set(info["lammps_packages"])
    assert "pair mlj" in info["plugin_styles"]


@pytest.fixture(scope="module")
def demo_runs(tmp_path_factory):
    """The default case, shortened (release at 0.2 s, 0.25 s of sinking), on 1 and on 2 ranks."""
    out = {}
    for n in (1, 2):
        d = tmp_path_factory.mktemp(f"demo_np{n}")
        subprocess.run(lmpsed_cmd("run", DEMO, "--out", d, "--np", n, *SHORT), check=True, capture_output=True)
        out[n] = d
    return out


def test_default_case_writes_results_and_sphere_sinks(demo_runs):
    d = demo_runs[1]
    res = json.loads((d / "results.json").read_text())
    assert res["status"] == "ok" and "error" not in res
    m = res["metrics"]
    assert m["simulated_time"] == pytest.approx(0.45, abs=2e-4)
    assert res["steps"] == m["steps"] > 0 and m["wall_time_s"] > 0
    # released at the surface (0.315 m), it sinks: lower and moving down
    assert m["grain1_initial_vertical_position"] == pytest.approx(0.315)
    assert m["grain1_final_vertical_position"] < 0.315 - 0.02
    assert m["grain1_final_vertical_velocity"] < 0.0
    for f in ("in.lmpsed", "particles.data", "log.lammps", "timeseries.h5"):
        assert (d / f).exists()
    assert "versions" in res and res["versions"]["lammps"] and res["parameters"]["fluid"]["spacing"] == 0.01
    with h5py.File(d / "timeseries.h5") as h5:
        t = h5["time"][:]
        assert len(t) == len(h5["grain1/position_y"]) > 50
        assert np.all(np.diff(t) > 0)


def test_one_and_two_ranks_give_the_same_trajectory(demo_runs):
    """Same sphere trajectory on 1 and 2 ranks to within accumulated round-off: 1e-8 m, 1e-7 m/s (measured:
    ~1e-10 m after 0.25 s of sinking; later the flow around the falling sphere amplifies round-off chaotically, to ~1e-5 m after 0.4 s; a real decomposition bug gives differences of ~ds)."""
    r2 = json.loads((demo_runs[2] / "results.json").read_text())
    assert r2["nprocs"] == 2
    with h5py.File(demo_runs[1] / "timeseries.h5") as a, h5py.File(demo_runs[2] / "timeseries.h5") as b:
        for ax in "xy":
            assert np.max(np.abs(a[f"grain1/position_{ax}"][:] - b[f"grain1/position_{ax}"][:])) < 1e-8
            assert np.max(np.abs(a[f"grain1/velocity_{ax}"][:] - b[f"grain1/velocity_{ax}"][:])) < 1e-7
        assert a["grain1/position_y"][-1] < 0.3     # it did move


def _demo_dict():
    import tomllib
    return tomllib.loads(DEMO.read_text())


@pytest.mark.parametrize("edit, field, words", [
    (lambda d: d["fluid"].update(viscosty=0.1), "fluid.viscosty", "unknown key"),
    (lambda d: d["tank"].update(length=-0.15), "tank.length", "greater than 0"),
    (lambda d: d["run"].pop("time"), "run.time", "missing"),
    (lambda d: d["grains"][0].update(radius=0.0), "grains.0.radius", "greater than 0"),
    (lambda d: d["run"].update(cfl=0.9), "run.cfl", "less than or equal to 0.5"),
    (lambda d: d["case"].update(dimension=4), "case.dimension", "2 or 3"),
    (lambda d: d["grains"][0].update(center=[0.1, 0.2, 0.3]), "grains.0.center", "2 components"),
    (lambda d: d["fluid"].update(density_diffusion_limiter="global"), "fluid.density_diffusion_limiter",
     "'fourtakas'"),
    (lambda d: d["fluid"].update(hydrostatic_split=True), "tank.bottom", "'particles'"),
    (lambda d: (d["fluid"].update(hydrostatic_split=True), d["tank"].update(bottom="particles")),
     "coupling.method", "'boundary_particles'"),
    (lambda d: d["fluid"].update(hydrostatic_split_background=500.0), "fluid.hydrostatic_split_background",
     "needs fluid.hydrostatic_split = true"),
    (lambda d: (d["fluid"].update(hydrostatic_split=True, hydrostatic_split_background=1e5),
                d["tank"].update(bottom="particles"), d["coupling"].update(method="boundary_particles")),
     "fluid.hydrostatic_split_background", "deeper than tank.depth"),
    (lambda d: d["fluid"].update(hydrostatic_split_background=-1.0), "fluid.hydrostatic_split_background",
     "greater than or equal to 0"),
    (lambda d: d["coupling"].update(no_slip_mode="half"), "coupling.no_slip_mode", "'viscous' or 'full'"),
])
def test_malformed_case_is_refused_naming_the_field(edit, field, words):
    data = _demo_dict()
    edit(data)
    with pytest.raises(CaseError) as err:
        case_from_dict(data)
    msg = str(err.value)
    assert f"`{field}`" in msg or field in msg
    assert words in msg


def test_cli_refuses_bad_case_before_lammps_starts(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(DEMO.read_text().replace("spacing = 0.01", "spacing = -0.01"))
    out = tmp_path / "out"
    proc = subprocess.run(lmpsed_cmd("run", bad, "--out", out), capture_output=True, text=True)
    assert proc.returncode == 2
    assert "fluid.spacing" in proc.stderr and "greater than 0" in proc.stderr
    assert not out.exists()          # nothing was started


def test_set_override_is_validated():
    case = load_case(DEMO, ["fluid.alpha=0.2", "tank.bottom=mlj"])
    assert case.fluid.alpha == 0.2 and case.tank.bottom == "mlj"
    with pytest.raises(CaseError, match="tank.bottom"):
        load_case(DEMO, ["tank.bottom=sand"])


def test_failing_run_keeps_files_and_lammps_message(tmp_path):
    """A time step 60x too large blows the tank up: the run stops with LAMMPS' message, and the deck, log,
    time series and a results.json with status 'failed' stay. (Without the grain: with it, a time step longer
    than t_c/10 of its contacts is refused before the run, tests/test_bad_input.py.)"""
    out = tmp_path / "fail"
    proc = subprocess.run(lmpsed_cmd("run", DEMO, "--out", out, "--set", "run.dt=0.01", "--set", "grains=[]",
                                     "--set", "analysis.kind=trajectory", "--quiet"),
                          capture_output=True, text=True)
    assert proc.returncode == 1
    res = json.loads((out / "results.json").read_text())
    assert res["status"] == "failed"
    assert "ERROR" in res["error"] or "NaN" in res["error"]
    for f in ("in.lmpsed", "log.lammps", "timeseries.h5"):
        assert (out / f).exists()


@pytest.mark.filterwarnings("ignore:Guessed all Masses:UserWarning", "ignore:Reader has no dt:UserWarning")
def test_named_timeseries_and_dumps(tmp_path):
    """[output]: a user's LAMMPS expression becomes an HDF5 series; dumps every N steps are written and read
    back with MDAnalysis (the fluid's top stays near the initial water depth)."""
    import MDAnalysis as mda

    out = tmp_path / "out"
    subprocess.run(lmpsed_cmd("run", DEMO, "--out", out, "--quiet", "--set", "run.time=0.1",
                              "--set", 'output.timeseries={"fluid/top" = "bound(fluid,ymax)"}',
                              "--set", "output.dump_every=200"), check=True, capture_output=True)
    with h5py.File(out / "timeseries.h5") as h5:
        top = h5["fluid/top"][:]
    assert abs(top[0] - 0.295) < 1e-9 and np.all(np.abs(top - 0.295) < 0.01)
    u = mda.Universe(str(out / "dump.lammpstrj"), format="LAMMPSDUMP")
    assert len(u.trajectory) >= 4 and u.atoms.n_atoms == json.loads((out / "results.json").read_text())["particles"]["total"]


def test_dry_grain_case_rests_on_a_solid_wall(tmp_path):
    """A case with grains and no water (kind = "solid" wall): a sphere dropped on a plane comes to rest at
    z = r minus the Hertz overlap under its weight, (m g / (4/3 E* sqrt(r)))^(2/3) with E* = E/(1 - nu^2)."""
    case = tmp_path / "dry.toml"
    case.write_text("""
[case]
name = "dry_drop"
dimension = 3
[domain]
lo = [-0.05, -0.05, 0.0]
hi = [0.05, 0.05, 0.1]
[[grains]]
center = [0.0, 0.0, 0.05]
radius = 0.005
density = 2650.0
[[walls]]
kind = "solid"
region = { style = "plane", point = [0.0, 0.0, 0.0], normal = [0.0, 0.0, 1.0] }
[material]
youngs_modulus = 1e7
restitution = 0.5
[run]
time = 0.4
dt = 1e-5
""")
    out = tmp_path / "out"
    subprocess.run(lmpsed_cmd("run", case, "--out", out, "--quiet"), check=True, capture_output=True)
    m = json.loads((out / "results.json").read_text())["metrics"]
    r, E, nu = 0.005, 1e7, 0.25
    mass = 2650.0 * 4.0 / 3.0 * np.pi * r ** 3
    overlap = (mass * 9.81 / (4.0 / 3.0 * E / (1 - nu ** 2) * np.sqrt(r))) ** (2.0 / 3.0)
    assert m["grain1_final_vertical_position"] == pytest.approx(r - overlap, abs=0.05 * overlap)
    assert abs(m["grain1_final_vertical_velocity"]) < 1e-3
