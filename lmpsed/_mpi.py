"""Find and load the MPI library that the `lammps` wheel links against (MPICH ABI, ``libmpi.so.12``).

The wheel's ``liblammps.so`` needs ``libmpi.so.12`` but carries no RPATH to it; the PyPI ``mpich`` wheel puts
it into ``<prefix>/lib``. Loading it once with ``RTLD_GLOBAL`` before ``import lammps`` (or ``mpi4py``) makes
both find the same library, so nobody has to set ``LD_LIBRARY_PATH``.
"""
from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

_LOADED: str | None = None


def mpi_library_candidates() -> list[Path]:
    """Places to look for ``libmpi.so.12``, most specific first."""
    names = ("libmpi.so.12", "libmpi.so")
    dirs = []
    env = os.environ.get("LMPSED_MPI_LIBRARY")
    if env:
        return [Path(env)]
    for prefix in (sys.prefix, sys.base_prefix):
        dirs.append(Path(prefix) / "lib")
    dirs.append(Path(sys.executable).resolve().parent.parent / "lib")
    return [d / n for d in dirs for n in names]


def load_mpi() -> str:
    """Load the MPI shared library globally; return its path. Idempotent."""
    global _LOADED
    if _LOADED:
        return _LOADED
    for cand in mpi_library_candidates():
        if cand.exists():
            ctypes.CDLL(str(cand), mode=ctypes.RTLD_GLOBAL)
            _LOADED = str(cand)
            return _LOADED
    try:  # a system MPI on the loader path (e.g. a cluster module)
        ctypes.CDLL("libmpi.so.12", mode=ctypes.RTLD_GLOBAL)
        _LOADED = "libmpi.so.12"
        return _LOADED
    except OSError as exc:
        raise RuntimeError(
            "lmpsed: cannot find libmpi.so.12 (MPICH ABI) needed by the lammps wheel; "
            "install it with `pip install mpich` or set LMPSED_MPI_LIBRARY to its path"
        ) from exc


def mpi_bin(name: str) -> str:
    """Path of an MPI executable (``mpirun``, ``mpicxx``) from the same environment as Python."""
    for d in (Path(sys.prefix) / "bin", Path(sys.executable).parent):
        p = d / name
        if p.exists():
            return str(p)
    import shutil

    found = shutil.which(name)
    if not found:
        raise RuntimeError(f"lmpsed: `{name}` not found; install the `mpich` wheel into this environment")
    return found
