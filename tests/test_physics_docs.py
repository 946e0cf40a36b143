"""The reference page docs/physics.md lists every relation with its equation and is up to date."""
import importlib.util
import inspect
from pathlib import Path

import lmpsed.physics as ph

ROOT = Path(__file__).resolve().parents[1]


def load_generator():
    spec = importlib.util.spec_from_file_location("gen_physics_ref", ROOT / "docs" / "gen_physics_ref.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_reference_page_is_up_to_date():
    gen = load_generator()
    assert (ROOT / "docs" / "physics.md").read_text() == gen.render(), "run: python docs/gen_physics_ref.py"


def test_every_function_is_documented_with_its_thesis_reference():
    gen = load_generator()
    text = (ROOT / "docs" / "physics.md").read_text()
    for name in ph.__all__:
        doc = inspect.getdoc(getattr(ph, name))
        assert doc and gen.thesis_reference(doc) != "-", name
        assert f"### {name}\n" in text, name
        assert "[" in doc, f"{name}: docstring should state SI units in brackets"
