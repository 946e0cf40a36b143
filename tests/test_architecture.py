"""The core (case format, builder, deck, runner, analysis) knows no experiment: experiments are plug-ins of
lmpsed.experiments, registered by name; and the core stays a straight line of small functions."""
import ast
import re

import pytest

from conftest import ROOT
from lmpsed import experiments

CORE = [ROOT / "lmpsed" / f for f in ("scenario.py", "builder.py", "runner.py", "analysis.py", "checkpoint.py")] + sorted(
    (ROOT / "lmpsed" / "deck").glob("*.py"))
# the registered experiments and the ones the next issues bring (open channel, bed load, scour)
NAMES = sorted(set(experiments.names()) - {"trajectory"} | {"open_channel", "bed_load", "scour"})


def test_registry_holds_the_experiments_by_name():
    assert {"trajectory", "still_tank", "buoyancy", "settling"} <= set(experiments.names())
    for name in experiments.names():
        assert experiments.get(name).NAME == name
    with pytest.raises(ValueError, match="no experiment 'nope'; known: .*buoyancy"):
        experiments.get("nope")


@pytest.mark.parametrize("path", CORE, ids=lambda p: p.name if p.parent.name != "deck" else f"deck/{p.name}")
def test_core_names_no_experiment(path):
    text = path.read_text().lower()
    for name in NAMES:
        for spelling in {name, name.replace("_", " "), name.replace("_", "-")}:
            hits = [i + 1 for i, line in enumerate(text.splitlines()) if spelling in line]
            assert not hits, f"{path.relative_to(ROOT)} names the experiment {spelling!r} on lines {hits}"


@pytest.mark.parametrize("path", CORE, ids=lambda p: p.name if p.parent.name != "deck" else f"deck/{p.name}")
def test_core_functions_are_at_most_80_lines(path):
    tree = ast.parse(path.read_text())
    long = [(n.name, n.end_lineno - n.lineno + 1) for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > 80]
    assert not long, f"{path.relative_to(ROOT)}: functions longer than 80 lines: {long}"


def test_core_imports_no_experiment_module():
    for path in CORE:
        for m in re.findall(r"^\s*(?:from|import)\s+([\w.]+)", path.read_text(), re.M):
            assert "experiments." not in m, f"{path.name} imports {m}"


def test_plugins_only_define_known_hooks():
    hooks = {"NAME", "Options", "check", "build", "deck_part", "metrics", "report"}
    for name, mod in experiments.registry().items():
        assert any(hasattr(mod, h) for h in hooks - {"NAME"}) or name == "trajectory"
        for h in ("check", "build", "deck_part", "metrics", "report"):
            assert not hasattr(mod, h) or callable(getattr(mod, h)), f"{name}.{h} is not a function"


def test_hooks_survive_importing_the_plugins_submodules():
    # a plug-in package's submodule named like a hook (report.py) replaces the hook function on its first import:
    # `lmpsed report X` then works once per process; import every submodule, the hooks must still be functions
    import importlib
    import pkgutil

    for name, mod in experiments.registry().items():
        for sub in pkgutil.iter_modules(getattr(mod, "__path__", [])):
            importlib.import_module(f"{mod.__name__}.{sub.name}")
        for h in ("check", "build", "deck_part", "metrics", "report", "final_arrays"):
            assert not hasattr(mod, h) or callable(getattr(mod, h)), f"{name}.{h} is not a function"
