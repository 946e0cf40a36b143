"""Experiments as plug-ins: one module (or package) per experiment in this folder, registered by its ``NAME``.

The core (scenario, builder, deck, runner) knows no experiment: it asks this registry for the plug-in named by
the case's ``[analysis] kind`` and calls whichever of these module-level hooks the plug-in defines:

``NAME``                  the ``[analysis] kind`` it answers to (required)
``Options``               pydantic model of its own keys in ``[analysis]`` (besides kind, reference, window)
``check(case)``           consistency checks before anything is built (raise ValueError naming the field)
``build(case, system)``   instruments' data into ``system.instruments`` and time-step limits into
                          ``system.timestep_limits``, after the particles are built
``deck_part(system)``     its instruments in the deck: a :class:`lmpsed.deck.parts.Part` (fixes, outputs,
                          neighbour exclusions)
``metrics(case, system, series)`` -> (metrics, reference): its metrics of a finished run (the generic
                          trajectory metrics are always computed as well)
``final_arrays(case, system, series)`` -> {name: (array, attrs)}: arrays the run's timeseries.h5 keeps under
                          ``name`` (e.g. time-averaged profiles with their averaging window as attributes)
``report(runs, out)``     ``lmpsed report NAME``: a Markdown table and pictures from its runs -> list of paths

Adding an experiment is one module here plus one case file (docs/experiments.md). Plug-ins outside lmpsed register
through the entry-point group ``lmpsed.experiments`` (``name = "package.module"``).
"""
from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache
from types import ModuleType


@lru_cache(maxsize=1)
def registry() -> dict[str, ModuleType]:
    """Every experiment plug-in by NAME: the modules of this package and the ``lmpsed.experiments`` entry points."""
    mods = [importlib.import_module(f"{__name__}.{m.name}") for m in pkgutil.iter_modules(__path__)
            if not m.name.startswith("_")]
    try:
        from importlib.metadata import entry_points

        mods += [ep.load() for ep in entry_points(group="lmpsed.experiments")]
    except Exception:   # a broken third-party plug-in must not take the built-in ones down
        pass
    out = {}
    for mod in mods:
        name = getattr(mod, "NAME", None)
        if not name:
            raise ValueError(f"experiment plug-in {mod.__name__} defines no NAME")
        if name in out:
            raise ValueError(f"two experiment plug-ins are named {name!r}: {out[name].__name__}, {mod.__name__}")
        out[name] = mod
    return out


def names() -> list[str]:
    return sorted(registry())


def get(name: str) -> ModuleType:
    """The plug-in named ``name``; ValueError listing the known ones if there is none."""
    try:
        return registry()[name]
    except KeyError:
        raise ValueError(f"no experiment {name!r}; known: {', '.join(names())}") from None


def hook(name: str, what: str, *args, default=None):
    """Call the plug-in's hook ``what`` if it defines one, else return ``default``."""
    fn = getattr(get(name), what, None)
    return fn(*args) if fn is not None else default
