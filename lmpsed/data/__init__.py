"""The project's copy of the thesis reference data.

Source of every file: D. Vetsch, Numerical Simulation of Sediment Transport with Meshfree Methods,
ETH Zurich, VAW-Mitteilungen 219, 2012. Each file's ``#`` header names its table and page. Page ranges are
those of the thesis' table of contents (from the section's first page to the first page of the next one);
the text states a page for Tab. 5-8 only.

``thesis_hertz_stiffness.csv``
    Tab. 4-1, sphere-triangle impact with Hertz' law; page not stated in the text (section 4.3.7.1,
    within section 4.3.7, pp. 97-100).
``thesis_buoyancy_caseA.csv``
    Tab. 5-4, buoyancy case A; page not stated in the text (section 5.2.3, pp. 117-123).
``thesis_buoyancy_caseBC.csv``
    Tab. 5-5, buoyancy cases B and C; page not stated in the text (section 5.2.3, pp. 117-123).
``thesis_particle_counts.csv``
    Tab. 5-2 (buoyancy; section 5.2.1, pp. 112-115) and Tab. 5-6 (settling; section 5.3.1, pp. 124-126),
    particle counts and mean time steps; pages not stated in the text.
``thesis_settling.csv``
    Tab. 5-8, terminal settling velocities, p. 134 (stated in section 5.3.3).
``thesis_cases.toml``
    setups of every experiment: appendix A.1.5 (pp. 186-187), Tab. 5-1 (section 5.1, pp. 111-112) with
    section 4.2 (pp. 54-72), sections 5.2 (pp. 112-123), 5.3 (pp. 123-136), 5.4 (pp. 136-142),
    6.2 (pp. 145-149) and 6.3 (pp. 149-153).
"""
from __future__ import annotations

import csv
import pathlib
from importlib.resources import files

__all__ = ["path", "read_table", "read_setups", "FILES"]

FILES = (
    "thesis_buoyancy_caseA.csv",
    "thesis_buoyancy_caseBC.csv",
    "thesis_hertz_stiffness.csv",
    "thesis_particle_counts.csv",
    "thesis_settling.csv",
    "thesis_cases.toml",
)


def path(name: str) -> pathlib.Path:
    """Path of the data file ``name`` (e.g. ``"thesis_settling.csv"``) in the installed package."""
    return pathlib.Path(str(files(__name__) / name))


def _existing(name: str) -> pathlib.Path:
    p = path(name)
    if not p.is_file():
        raise FileNotFoundError(f"reference data file {name!r} is not in the lmpsed.data package (looked for {p}); "
                                f"available: {', '.join(FILES)}")
    return p


def read_table(name: str) -> list[dict]:
    """Rows of the csv table ``name`` as dicts of strings; the ``#`` comment lines are skipped."""
    with _existing(name).open(newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def read_setups() -> dict:
    """The setups of ``thesis_cases.toml`` as a dict."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10: the tomli backport
        import tomli as tomllib  # type: ignore[no-redef]
    with _existing("thesis_cases.toml").open("rb") as fh:
        return tomllib.load(fh)
