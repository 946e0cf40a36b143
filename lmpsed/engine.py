"""The LAMMPS engine: one LAMMPS instance with the MPI library found, the lmpsed plugin loaded and LAMMPS
errors raised as :class:`LammpsError` carrying LAMMPS' own message.

Works alone and under ``mpirun -np N python ...`` (mpi4py's COMM_WORLD is used when it has more than one
rank). Only rank 0 writes files and prints: use :func:`is_root` and :func:`root_print`.
"""
from __future__ import annotations

import os
from pathlib import Path

from ._mpi import load_mpi


class LammpsError(RuntimeError):
    """A LAMMPS command failed; ``str(err)`` is LAMMPS' message, ``err.command`` the failing input line."""

    def __init__(self, message: str, command: str | None = None):
        super().__init__(message)
        self.command = command


def world():
    """mpi4py's COMM_WORLD (MPI is loaded first)."""
    load_mpi()
    from mpi4py import MPI

    return MPI.COMM_WORLD


def rank() -> int:
    return world().Get_rank()


def nprocs() -> int:
    return world().Get_size()


def is_root() -> bool:
    return rank() == 0


def root_print(*args, **kwargs) -> None:
    if is_root():
        print(*args, **kwargs, flush=True)


class Engine:
    """A LAMMPS instance.

    ``Engine(log="run/log.lammps")`` opens LAMMPS on all ranks of COMM_WORLD, writes its log to ``log``
    (rank 0), keeps the screen quiet unless ``screen=True``, and loads the lmpsed plugin unless
    ``plugin=False``. ``command``/``commands`` run input lines; a failure raises :class:`LammpsError`.
    """

    def __init__(self, log: str | os.PathLike | None = None, screen: bool = False, plugin: bool = True,
                 cmdargs: list[str] | None = None, comm=None):
        load_mpi()
        import lammps

        self.comm = comm if comm is not None else world()
        args = ["-nocite", "-log", str(log) if log else "none"]
        if not screen:
            args += ["-screen", "none"]
        args += list(cmdargs or [])
        self.lmp = lammps.lammps(comm=self.comm, cmdargs=args)
        self.plugin_path: str | None = None
        if plugin:
            self.load_plugin()

    # -- commands ---------------------------------------------------------------------------------
    def command(self, line: str) -> None:
        try:
            self.lmp.command(line)
        except Exception as exc:  # LAMMPS raises a bare Exception with its message
            raise LammpsError(_clean(str(exc)), line) from None

    def commands(self, text: str | list[str]) -> None:
        lines = text.splitlines() if isinstance(text, str) else list(text)
        for line in lines:
            if line.strip() and not line.lstrip().startswith("#"):
                self.command(line)

    def file(self, path: str | os.PathLike) -> None:
        self.commands(Path(path).read_text())

    def load_plugin(self) -> str:
        from .plugin import build

        if self.comm.Get_rank() == 0:
            path = str(build())
        else:
            path = None
        path = self.comm.bcast(path, root=0)
        self.command(f"plugin load {path}")
        self.plugin_path = path
        return path

    # -- queries ----------------------------------------------------------------------------------
    @property
    def version(self) -> int:
        return self.lmp.version()

    @property
    def installed_packages(self) -> list[str]:
        return list(self.lmp.installed_packages)

    def plugin_styles(self) -> list[str]:
        """``"kind name"`` for every style loaded from a plugin."""
        return [f"{kind} {name}" for kind, name in self.lmp.available_plugins()]

    def thermo(self, name: str) -> float:
        return float(self.lmp.get_thermo(name))

    def variable(self, name: str) -> float:
        return float(self.lmp.extract_variable(name, None, 0))

    def global_array(self, compute_id: str):
        """A compute's global array (rows x columns) as a numpy copy; LAMMPS evaluates it if it is not current."""
        import numpy as np
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY

        a = self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY)
        return np.array(a, dtype=float, copy=True)

    def natoms(self) -> int:
        return int(self.lmp.get_natoms())

    def close(self) -> None:
        if self.lmp is not None:
            self.lmp.close()
            self.lmp = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _clean(msg: str) -> str:
    return msg.strip()
