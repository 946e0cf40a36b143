"""Every committed case file loads (schema and ranges checked), builds its particles, gives a LAMMPS deck that
LAMMPS sets up and runs for 0 steps (every stage's commands included, no atom lost, finite forces; about 90 s for
all files, most of it the 200,000-particle AA3D decks), and the settling files follow the issue's naming:
cases/settling/<label>[_<variant>].toml with the thesis' labels and a case name that says the same."""
from pathlib import Path

import pytest

from conftest import ROOT
from lmpsed.builder import build_system
from lmpsed.deck import make_deck
from lmpsed.scenario import load_case

CASE_FILES = sorted((ROOT / "cases").rglob("*.toml"))
LABELS = {"A": 2, "AA": 2, "AAA": 2, "AAAA": 2, "A3D": 3, "AA3D": 3}
SPACING = {"A": 0.01, "AA": 0.005, "AAA": 0.0025, "AAAA": 0.00125, "A3D": 0.01, "AA3D": 0.005}


@pytest.mark.parametrize("path", CASE_FILES, ids=lambda p: str(p.relative_to(ROOT / "cases")))
def test_case_file_builds_a_deck(path: Path):
    case = load_case(path)
    system = build_system(case)
    deck = make_deck(system, None).text()
    assert "run" in deck and "pair_style" in deck
    # one re-balancer at most: two fix balance would re-cut the same domains by different weights
    assert sum(line.split()[3:4] == ["balance"] for line in deck.splitlines() if line.startswith("fix ")) <= 1
    assert len(system.x) > 0 and len(system.type) == len(system.x)


@pytest.mark.parametrize("path", CASE_FILES, ids=lambda p: str(p.relative_to(ROOT / "cases")))
def test_case_file_deck_runs_zero_steps_in_lammps(path: Path, tmp_path):
    import numpy as np

    from lmpsed.engine import Engine
    from lmpsed.runner import prepare

    case = load_case(path)
    system, deck = prepare(case, tmp_path, source=str(path))
    with Engine(log=tmp_path / "log.lammps", plugin=False) as eng:
        eng.commands(deck.setup_in(tmp_path))
        eng.command("run 0")
        for stage in deck.stages:      # every stage's fixes (release, rigid bodies) set up
            eng.commands(deck.stage_commands_in(stage, tmp_path))
        eng.command("run 0 post no")
        assert eng.natoms() == len(system.x)
        f = np.ctypeslib.as_array(eng.lmp.gather_atoms("f", 1, 3)).reshape(-1, 3)
        assert np.all(np.isfinite(f))
        for name in deck.variables.values():
            assert np.isfinite(eng.variable(name)), name


@pytest.mark.parametrize("path", sorted((ROOT / "cases" / "settling").glob("*.toml")), ids=lambda p: p.stem)
def test_settling_file_names_follow_the_thesis_labels(path: Path):
    label, _, variant = path.stem.partition("_")
    assert label in LABELS, f"{path.name}: label {label!r} not one of {sorted(LABELS)}"
    case = load_case(path)
    assert case.case.name == f"settling_{path.stem}"
    assert case.dimension == LABELS[label]
    assert case.fluid.spacing == pytest.approx(SPACING[label])
    if variant == "fourtakas":
        assert case.fluid.density_diffusion_variant == "fourtakas"
        assert "sph/taitwater/delta" in make_deck(build_system(case), None).text()
