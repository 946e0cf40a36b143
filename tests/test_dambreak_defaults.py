"""The case format's defaults keep a plain 2D dam break running: a column a = 0.1 m wide and 2a high at the left of a
4a wide tank with walls of fixed particles, alpha = 0.01 (the default), c_s = 20 m/s, ds = a/20 and a/40
(cases/dambreak/dambreak_2d_defaults_a20.toml, _a40.toml, which set nothing numerical), for 0.6 s = 6 sqrt(a/g):
the surge reaches the far wall at 0.22 s and runs up it to 0.5-0.6 m at 0.5-0.6 s. No atom may be lost.

The runs that chose the defaults (density_diffusion 0.1, variant "fourtakas", run.cfl 0.0625; the old 0.0,
"antuono", 0.25 lose atoms at 0.06-0.15 s) are tabulated in the header of dambreak_2d_defaults_a20.toml; the case
files that relied on the old defaults carry them explicitly (their decks are byte-identical to before).
"""
import json
import subprocess

import h5py
import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd
from lmpsed.scenario import Fluid, Run, load_case

CASES = ROOT / "cases" / "dambreak"


def _frames(path):
    """(time step, fluid x, fluid y) of every frame of a dump of id type x y."""
    out = []
    for block in path.read_text().split("ITEM: TIMESTEP\n")[1:]:
        lines = block.splitlines()
        n = int(lines[2])
        a = np.array([ln.split() for ln in lines[8:8 + n]], float)
        f = a[a[:, 1] == 1]
        out.append((int(lines[0]), f[:, 2], f[:, 3]))
    return out


def _run(name, tmp_path):
    path = CASES / f"{name}.toml"
    case = load_case(path)
    # nothing numerical in the file: alpha, diffusion, variant, limiter and alpha_s are the format's defaults
    for key in ("alpha", "density_diffusion", "density_diffusion_variant", "density_diffusion_limiter"):
        assert getattr(case.fluid, key) == Fluid.model_fields[key].default
    assert case.run.cfl == Run.model_fields["cfl"].default and case.run.dt == "auto"
    assert all(w.kind == "particles" for w in case.walls)
    out = tmp_path / name
    proc = subprocess.run(lmpsed_cmd("run", path, "--out", out, "--quiet", "--set", "run.dump_interval=0.05",
                                     "--set", 'output.dump_quantities=["id", "type", "x", "y"]'),
                          capture_output=True, text=True, timeout=900)
    res = json.loads((out / "results.json").read_text())
    assert proc.returncode == 0 and res["status"] == "ok", (proc.stdout[-2000:], proc.stderr[-2000:])
    n_fluid = round(0.1 / case.fluid.spacing) * round(0.2 / case.fluid.spacing)
    with h5py.File(out / "timeseries.h5") as h5:
        t, count = h5["time"][:], h5["fluid/count"][:]
    assert t[-1] == pytest.approx(case.run.time, abs=2 * res["dt"])
    assert np.all(count == n_fluid)                     # no fluid particle lost (and LAMMPS' lost-atoms check)
    frames = _frames(out / "dump.lammpstrj")
    times = np.array([s for s, _, _ in frames]) * res["dt"]
    front = np.array([x.max() for _, x, _ in frames])
    runup = np.array([y[x > 0.35].max() if np.any(x > 0.35) else 0.0 for _, x, y in frames])
    assert front[times < 0.26].max() > 0.39           # the surge has reached the far wall (x = 0.4) by 0.25 s
    assert runup.max() > 0.25                            # and runs up it beyond the column's half height
    assert all(len(x) == n_fluid and np.all((x > -0.01) & (x < 0.41)) for _, x, _ in frames)   # in the tank
    return res


def test_dambreak_defaults_a20(tmp_path):
    res = _run("dambreak_2d_defaults_a20", tmp_path)    # measured: 12 s
    assert res["derived"]["timestep"]["limit"] == "sph_cfl h/c_s (4.46)"


@pytest.mark.slow
def test_dambreak_defaults_a40(tmp_path):
    _run("dambreak_2d_defaults_a40", tmp_path)          # measured: 95 s
