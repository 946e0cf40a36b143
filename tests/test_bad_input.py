"""Bad input is refused before LAMMPS starts, with the field named: a corpus of malformed variations of the demo
case (case format, --set paths, geometry the builder cannot run), and the command's exit 2 without a traceback."""
import copy
import subprocess
import tomllib

import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.builder import build_system
from lmpsed.scenario import CaseError, apply_overrides, case_from_dict

DEMO = ROOT / "cases" / "demo" / "settling_2d.toml"
BASE = tomllib.loads(DEMO.read_text())
SECOND = {"kind": "sphere", "center": [0.075, 0.1], "radius": 0.015, "density": 2800.0}


def _set(path, value):
    def f(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return f


def _add_grain(g):
    return lambda d: d["grains"].append(dict(g))


def _add_block(lo, hi):
    return lambda d: d["fluid"].setdefault("blocks", []).append({"lo": lo, "hi": hi})


# (id, change of the case data, text the message must contain)
SCHEMA = [
    ("unknown top-level table", _set(["flume"], {"length": 1.0}), "`flume`: unknown key"),
    ("unknown fluid key", _set(["fluid", "viscosty"], "morris"), "`fluid.viscosty`: unknown key"),
    ("wrong type", _set(["fluid", "spacing"], "fine"), "`fluid.spacing`"),
    ("negative spacing", _set(["fluid", "spacing"], -0.01), "`fluid.spacing`: Input should be greater than 0"),
    ("alpha out of range", _set(["fluid", "alpha"], 2.0), "`fluid.alpha`: Input should be less than or equal to 1"),
    ("cfl out of range", _set(["run", "cfl"], 0.9), "`run.cfl`"),
    ("missing run time", lambda d: d["run"].pop("time"), "`run.time`: missing required field"),
    ("dimension 4", _set(["case", "dimension"], 4), "`case.dimension`"),
    ("domain hi below lo", _set(["domain", "hi"], [0.19, -0.1]), "hi[1] = -0.1 must be greater than lo[1]"),
    ("3D centre in 2D", _set(["grains", 0, "center"], [0.1, 0.2, 0.0]), "grains.0.center must have 2 components"),
    ("unknown experiment", _set(["analysis", "kind"], "flume"), "no experiment 'flume'; known:"),
    ("key of another experiment", _set(["analysis", "load_cell"], {"grain": 1}), "unknown key(s) ['load_cell']"),
    ("load cell on a missing grain", lambda d: d["analysis"].update(kind="buoyancy", load_cell={"grain": 4}),
     "analysis.load_cell.grain = 4: the case has 1 grain entries"),
    ("load cell without its table", _set(["analysis", "kind"], "buoyancy"), "analysis.load_cell: Field required"),
    ("fluid block velocity of the wrong dimension", _add_block([0.0, 0.31], [0.05, 0.33]) , None),
    ("wall layers (not implemented)", lambda d: d.setdefault("walls", []).append(
        {"kind": "particles", "layers": 2, "region": {"style": "block", "lo": [0.2, 0.0], "hi": [0.22, 0.3]}}),
     "`walls.0.layers`: unknown key"),
    ("particle wall on a plane", lambda d: d.setdefault("walls", []).append(
        {"kind": "particles", "region": {"style": "plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}}),
     "walls.0: kind = 'particles' needs region.style = 'block'"),
    ("fluid block inside the tank's water", _add_block([0.0, 0.0], [0.05, 0.05]),
     "fluid.blocks.0 [[0.0, 0.0], [0.05, 0.05]] overlaps tank (its water)"),
    ("two overlapping fluid blocks", lambda d: (d.pop("tank"), d["fluid"].update(
        blocks=[{"lo": [0.0, 0.0], "hi": [0.1, 0.1]}, {"lo": [0.05, 0.05], "hi": [0.15, 0.15]}])),
     "fluid.blocks.0 [[0.0, 0.0], [0.1, 0.1]] overlaps fluid.blocks.1"),
    ("split without a particle bottom", _set(["fluid", "hydrostatic_split"], True),
     "needs tank.bottom = 'particles'"),
    ("global limiter with antuono", _set(["fluid", "density_diffusion_limiter"], "global"),
     "needs fluid.density_diffusion_variant = 'fourtakas'"),
    ("both modulus and penetration", _set(["material", "youngs_modulus"], 1e9),
     "give either youngs_modulus or penetration_ratio"),
    ("cutoff below d_w0", _set(["coupling", "cutoff_over_h"], 0.5), "cutoff_over_h = 0.5 must be >= d_w0_over_h"),
    ("grain without radius", lambda d: d["grains"][0].pop("radius"), "needs 'radius' and 'density'"),
    ("bed without file", _add_grain({"kind": "bed"}), "a grain of kind 'bed' needs 'file'"),
    ("tilted and sloped gravity", lambda d: d["gravity"].update(direction=[0.0, -1.0], slope=0.01),
     "give either direction or slope"),
]
SCHEMA[14] = ("fluid block velocity of the wrong dimension", lambda d: (d.pop("tank"), d["fluid"].update(
    blocks=[{"lo": [0.0, 0.0], "hi": [0.1, 0.1], "velocity": [0.4]}])), "fluid.blocks.0.velocity must have 2 components")
SCHEMA.append(("fluid block profile without velocity", lambda d: (d.pop("tank"), d["fluid"].update(
    blocks=[{"lo": [0.0, 0.0], "hi": [0.1, 0.1], "profile": [[0.0, 0.0], [0.1, 1.0]]}])),
    "profile: needs the block's velocity"))
SCHEMA.append(("fluid block profile with falling heights", lambda d: (d.pop("tank"), d["fluid"].update(
    blocks=[{"lo": [0.0, 0.0], "hi": [0.1, 0.1], "velocity": [0.4, 0.0], "profile": [[0.1, 0.0], [0.0, 1.0]]}])),
    "profile: at least 2 [height, factor] pairs with increasing heights"))

# geometry the schema accepts but the builder refuses
GEOMETRY = [
    ("grain outside the domain", _set(["grains", 0, "center"], [0.075, 0.39]), "particles lie outside [domain.lo"),
    ("two grains overlapping", _add_grain({**SECOND, "center": [0.075, 0.31]}), "grains.0: grain 0 at"),
    ("grain in the side wall", _set(["grains", 0, "center"], [-0.005, 0.2]), "reaches into the particle wall"),
    ("grain through the bottom", _set(["grains", 0, "center"], [0.075, -0.004]), "from the wall plane"),
    ("no water", lambda d: d.pop("tank"), "fluid: the case makes no water particle"),
    ("water block thinner than ds", lambda d: (d.pop("tank"), d["fluid"].update(
        blocks=[{"lo": [0.0, 0.0], "hi": [0.1, 0.004]}])), "fluid: the case makes no water particle"),
    ("time step longer than a contact", lambda d: d["run"].update(dt=0.05), "allowed 0 < run.dt <= t_c/10"),
    ("lattice grains overlapping", _add_grain({"kind": "lattice", "lo": [0.02, 0.05], "hi": [0.13, 0.08],
                                               "spacing": 0.02, "radius": 0.015, "density": 2800.0,
                                               "fixed": True}), "overlaps grain 1 of grains.1"),
]


# open boundaries, drive and profiles, on the channel case A
CHANNEL = tomllib.loads((ROOT / "cases" / "channel" / "A.toml").read_text())
CHANNEL_BAD = [
    ("inflow buffer shorter than the kernel support", _set(["inflow", 0, "lo"], [-0.02, 0.02]),
     "inflow.0: the buffer is 0.02 m long; allowed >= the kernel support 2 h = 0.03 m"),
    ("inflow buffer overlapping a water block", _set(["fluid", "blocks"], [{"lo": [-0.01, 0.02], "hi": [0.3, 0.11]}]),
     "fluid.blocks.0 [[-0.01, 0.02], [0.3, 0.11]] overlaps inflow.0"),
    ("inflow without a velocity", lambda d: d["inflow"][0].pop("velocity"), "`inflow.0.velocity`: missing required"),
    ("inflow velocity negative", _set(["inflow", 0, "velocity"], -0.4), "`inflow.0.velocity`: Input should be greater"),
    ("inflow profile not increasing", _set(["inflow", 0, "profile"], [[0.05, 1.0], [0.03, 1.0]]),
     "profile: at least 2 [height, factor] pairs with increasing heights"),
    ("inflow on a periodic axis", _set(["domain", "periodic"], [True, False]), "inflow.0: the flow axis x is periodic"),
    ("outflow not a block", _set(["outflow", 0, "region"], {"style": "plane", "point": [1.5, 0.0],
                                                            "normal": [1.0, 0.0]}), "outflow.region: a block"),
    ("drive without a periodic axis", _set(["drive"], {"bulk_velocity": 0.4}), "drive: needs a periodic flow axis"),
    ("drive with both targets", lambda d: (d.pop("inflow"), d.pop("outflow"), d["domain"].update(
        periodic=[True, False], lo=[0.0, -0.05], hi=[1.5, 0.25]), d.update(drive={"bulk_velocity": 0.4,
                                                                                 "discharge": 0.036})),
     "give either bulk_velocity or discharge"),
    ("periodic length not a whole number of ds", lambda d: (d.pop("inflow"), d.pop("outflow"), d["domain"].update(
        periodic=[True, False], lo=[0.0, -0.05], hi=[1.505, 0.25])),
     "allowed: a whole number of fluid.spacing = 0.01 m"),
    ("profile of the wrong dimension", _set(["output", "profiles", 0, "start"], [1.2]),
     "output.profiles.0.start must have 2 components"),
    ("profile with one point", _set(["output", "profiles", 0, "points"], 1), "`output.profiles.0.points`"),
    ("channel analysis without its profile", _set(["analysis", "profile"], "elsewhere"),
     "analysis.profile = 'elsewhere': no such output.profiles entry"),
    ("wall friction negative", _set(["walls", 0, "friction"], -0.1), "`walls.0.friction`"),
    ("wall model unknown", _set(["fluid", "wall_model"], "sticky"), "`fluid.wall_model`"),
    ("mixing length without its bed and depth", _set(["fluid", "turbulence"], "mixing_length"),
     "turbulence = 'mixing_length' needs turbulence_bed"),
    ("von Karman constant out of range", _set(["fluid", "turbulence_kappa"], 0.0), "`fluid.turbulence_kappa`"),
]


@pytest.mark.parametrize("change, expect", [c[1:] for c in CHANNEL_BAD], ids=[c[0] for c in CHANNEL_BAD])
def test_open_boundaries_refused_naming_the_field(change, expect):
    data = copy.deepcopy(CHANNEL)
    change(data)
    with pytest.raises(CaseError) as exc:
        case_from_dict(data, source="channel")
    assert expect in str(exc.value), str(exc.value)


@pytest.mark.parametrize("change, expect", [c[1:] for c in SCHEMA], ids=[c[0] for c in SCHEMA])
def test_schema_refuses_naming_the_field(change, expect):
    data = copy.deepcopy(BASE)
    change(data)
    with pytest.raises(CaseError) as exc:
        case_from_dict(data, source="demo")
    assert expect in str(exc.value), str(exc.value)


@pytest.mark.parametrize("change, expect", [c[1:] for c in GEOMETRY], ids=[c[0] for c in GEOMETRY])
def test_builder_refuses_geometry_that_cannot_run(change, expect):
    data = copy.deepcopy(BASE)
    change(data)
    case = case_from_dict(data, source="demo")
    with pytest.raises(ValueError) as exc:
        build_system(case)
    assert expect in str(exc.value), str(exc.value)


def test_touching_grains_are_allowed():
    data = copy.deepcopy(BASE)
    data["grains"].append({**SECOND, "center": [0.075, 0.285]})    # centre distance 0.03 = 2 r_s
    assert len(build_system(case_from_dict(data)).grains) == 2


@pytest.mark.parametrize("item, expect", [
    ("grains.5.radius=0.1", "field `grains.5`: no entry '5' in `grains` (it has 1: indices 0 .. 0)"),
    ("grains.x.radius=0.1", "field `grains.x`: no entry 'x'"),
    ("run.time.max=3", "field `run.time` is a value (1.5), not a table"),
    ("fluid.alpha", "expected key=value"),
])
def test_set_paths_that_do_not_exist(item, expect):
    with pytest.raises(CaseError, match=expect.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        apply_overrides(copy.deepcopy(BASE), [item])


@pytest.mark.parametrize("sets, expect", [
    (["grains.5.radius=0.1"], "no entry '5' in `grains`"),
    (["fluid.alpha=-1"], "`fluid.alpha`"),
    (["grains.0.center=[0.075, 0.31]", "grains.1={kind='sphere', center=[0.075, 0.31], radius=0.015, "
                                       "density=2800.0}"], None),
    (["grains.0.center=[-0.005, 0.2]"], "reaches into the particle wall"),
])
def test_command_exits_2_naming_the_field_without_traceback(sets, expect, tmp_path):
    args = sum((["--set", s] for s in sets), [])
    for sub in (["deck"], ["run", "--np", "2"]):
        p = subprocess.run(lmpsed_cmd(sub[0], DEMO, "--out", tmp_path / "x", *sub[1:], *args),
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2, (sub, p.stdout, p.stderr)
        assert "Traceback" not in p.stderr + p.stdout
        if expect:
            assert expect in p.stderr + p.stdout, p.stderr
    assert not (tmp_path / "x" / "log.lammps").exists()      # LAMMPS never started
