"""The recipe of docs/experiments.md works as written: its example plug-in (the code block, executed as a module)
registered beside the built-in ones, one case, one run; and its metric is physics: a grain thrown up without
water rises v0^2 / (2 g)."""
import re
import types

import pytest

from conftest import ROOT
from lmpsed import experiments
from lmpsed.scenario import case_from_dict

CASE = {
    "case": {"name": "throw_2d", "dimension": 2},
    "domain": {"lo": [-0.1, -0.1], "hi": [0.1, 0.5]},
    "gravity": {"magnitude": 9.81},
    "grains": [{"kind": "sphere", "center": [0.0, 0.0], "radius": 0.01, "density": 2650.0,
                "velocity": [0.0, 2.0]}],
    "run": {"time": 0.3, "dt": 1e-5, "output_interval": 0.001},
    "analysis": {"kind": "throw"},
}


@pytest.fixture
def throw(monkeypatch):
    doc = (ROOT / "docs" / "experiments.md").read_text()
    code = re.search(r"```python\n(.*?)```", doc, re.S).group(1)
    mod = types.ModuleType("throw")
    exec(compile("\n".join(line[3:] for line in code.splitlines()), "docs/experiments.md", "exec"), mod.__dict__)
    reg = dict(experiments.registry(), throw=mod)
    monkeypatch.setattr(experiments, "registry", lambda: reg)
    return mod


def test_recipe_plugin_runs_and_its_metric_is_the_ballistic_rise(throw, tmp_path):
    from lmpsed.runner import run_case

    res = run_case(case_from_dict(CASE), tmp_path, progress=False)
    assert res["status"] == "ok" and res["experiment"] == "throw"
    rise, ballistic = res["metrics"]["rise"], res["reference"]["ballistic_rise"]
    assert ballistic == pytest.approx(2.0 ** 2 / (2 * 9.81))
    assert rise == pytest.approx(ballistic, abs=2.0 * 0.001 * 9.81 * 0.001 + 1e-6)   # sampling at 1 ms


def test_recipe_plugin_check_names_the_field(throw):
    data = {**CASE, "grains": [{k: v for k, v in CASE["grains"][0].items() if k != "velocity"}]}
    with pytest.raises(ValueError, match="needs grains.0.velocity"):
        case_from_dict(data)


def test_auto_time_step_without_any_limit_is_refused_naming_the_field():
    from lmpsed.builder import build_system

    data = {**CASE, "run": {"time": 0.3}, "analysis": {}}
    with pytest.raises(ValueError, match="run.dt = 'auto': nothing limits the time step"):
        build_system(case_from_dict(data))
