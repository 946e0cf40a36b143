"""Reports of the thesis experiments built from finished runs (Markdown tables beside the thesis and a PNG)."""
from __future__ import annotations

from pathlib import Path


def build_report(experiment: str, runs: Path, out: Path | None = None) -> list[Path]:
    if experiment == "buoyancy":
        from .buoyancy import build

        return build(Path(runs), Path(out) if out else Path(runs))
    if experiment == "settling":
        from ..settling import build_report as build

        return build(Path(runs), Path(out) if out else Path(runs))
    raise ValueError(f"no report for experiment {experiment!r}")
