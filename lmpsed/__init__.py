"""lmpsed: grain-scale simulation of sediment transport, SPH water and DEM grains on LAMMPS.

Roles, one module each: ``engine`` (LAMMPS instance, plugin, errors), ``plugin`` (C++ build), ``physics``
(the thesis' relations), ``scenario`` (case files), ``deck`` (LAMMPS input generation), ``runner`` (runs and
result files), ``analysis`` (metrics), ``cli`` (the ``lmpsed`` command).
"""
__version__ = "0.1.0"

# the public API, imported on first use (``import lmpsed`` stays light): see examples/
_API = {"load_case": "scenario", "case_from_dict": "scenario", "CaseError": "scenario", "run_case": "runner",
        "resume_case": "runner", "read_series": "runner", "read_final": "runner", "RunFailed": "runner",
        "load_system": "builder", "frames": "dumps"}


def __getattr__(name):
    if name in _API:
        import importlib

        return getattr(importlib.import_module(f".{_API[name]}", __name__), name)
    raise AttributeError(f"module 'lmpsed' has no attribute {name!r}")
