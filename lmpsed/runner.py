"""Run a case: validate, build, write the deck, run it through LAMMPS in chunks, write the result files.

Everything a run writes lands in its output folder:

- ``in.lmpsed`` and ``particles.data``: the generated deck (runs as it is with ``lmp`` under ``mpirun``)
- ``log.lammps``: LAMMPS' own log
- ``timeseries.h5``: every time series (``/time`` and one dataset per quantity, e.g.
  ``/grain1/position_y``), written after every chunk so that a failed run keeps what it had
- ``system.json``, ``system.npz``: the built system (the deck's intermediate representation), so that
  post-processing never rebuilds particles (:func:`lmpsed.builder.load_system`)
- ``results.json``: status, metrics, reference values, parameters (the case and every derived number),
  versions, wall time, steps; written when the run starts (``"status": "running"``) and brought up to date
  after every chunk, so that a killed run leaves one

A failing run (LAMMPS error, lost atoms, NaN) stops with LAMMPS' message in ``results.json["error"]``
(``"status": "failed"``) and raises :class:`RunFailed`; the files written so far stay. An exception in the
analysis gives ``"status": "analysis_failed"`` with its message in ``analysis_error``.
"""
from __future__ import annotations

import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

from . import __version__
from .builder import _jsonable, build_system
from .deck import make_deck
from .engine import Engine, LammpsError, is_root, root_print
from .scenario import Case


class RunFailed(RuntimeError):
    """The simulation stopped: LAMMPS error, lost atoms or NaN. ``.results`` holds what was measured."""

    def __init__(self, message, results=None):
        super().__init__(message)
        self.results = results


def versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {"lmpsed": __version__, "python": platform.python_version(), "platform": platform.platform()}
    for pkg in ("lammps", "mpich", "mpi4py", "numpy", "h5py"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


def prepare(case: Case, out: Path, source: str = "<case>", plugin: bool = True):
    """Build the system and its deck; write the deck, the data file and the system (``system.json``,
    ``system.npz``) into ``out`` (rank 0)."""
    from .plugin import build

    system = build_system(case)
    plugin_path = str(build()) if (plugin and is_root()) else None
    if plugin:
        from .engine import world
        plugin_path = world().bcast(plugin_path, root=0)
    deck = make_deck(system, plugin_path, source=source, version=__version__)
    if is_root():
        deck.write(out)
        system.save(out)
    return system, deck


def run_case(case: Case, out: str | Path, source: str = "<case>", progress: bool = True) -> dict:
    """Run ``case`` with output in ``out``; return the results dictionary (also written to results.json, with
    ``"status": "running"`` from the start and brought up to date after every chunk)."""
    out = Path(out)
    if is_root():
        out.mkdir(parents=True, exist_ok=True)
    t_wall0 = time.perf_counter()
    system, deck = prepare(case, out, source)
    results = _initial_results(case, system, source)
    series = {"time": [], "step": []}
    series.update({name: [] for name in deck.variables})
    _write_json(out, results)
    error, step = None, 0
    eng = None
    try:
        eng = Engine(log=out / "log.lammps", plugin=False)
        step = _run_stages(eng, deck, out, series, results, t_wall0, progress)
        series.update(snapshot(eng, "final"))
    except LammpsError as exc:
        error = str(exc)
        try:
            series.update(snapshot(eng, "final"))
        except Exception:
            pass
    finally:
        if eng is not None:
            eng.close()
    wall = time.perf_counter() - t_wall0
    _write_h5(out / "timeseries.h5", series)
    _progress_fields(results, step, deck.dt, wall, system)
    _analyse(case, system, series, results, wall)
    if error:
        results["status"], results["error"] = "failed", error
    _write_json(out, results)
    if error:
        raise RunFailed(error, results)
    return results


def _initial_results(case: Case, system, source: str) -> dict:
    return {
        "status": "running", "case": case.case.name, "source": source, "nprocs": _nprocs(),
        "experiment": case.analysis.kind,
        "parameters": case.model_dump(mode="json"), "derived": _jsonable(system.derived),
        "grains": [{"index": g.index, "radius": g.radius, "density": g.density, "mass": g.mass,
                    "mlj": g.mlj} for g in system.grains],
        "walls": [{"index": w.index, "kind": w.kind, "params": w.params} for w in system.walls],
        "instruments": _jsonable(system.instruments),
        "versions": versions(), "files": {"deck": "in.lmpsed", "data": "particles.data", "log": "log.lammps",
                                          "timeseries": "timeseries.h5", "system": "system.json"},
    }


def run_chunks(eng, deck, out: Path):
    """Run the deck's set-up and stages in ``eng`` in chunks of one output interval; yield the step count after
    the set-up (0) and after every chunk (a generator: the caller samples and checks in between)."""
    # the deck names its files relative to its folder; in-process they are made absolute
    eng.commands(deck.setup_in(out))
    eng.command("run 0")
    yield 0
    chunk = max(1, int(round(deck.output_interval / deck.dt)))
    step = 0
    for stage in deck.stages:
        eng.commands(deck.stage_commands_in(stage, out))
        if stage.commands:
            eng.command("run 0 post no")
        left = stage.steps
        while left > 0:
            n = min(chunk, left)
            eng.command(f"run {n} pre no post no")
            left -= n
            step += n
            yield step


def _run_stages(eng, deck, out: Path, series: dict, results: dict, t_wall0: float, progress: bool) -> int:
    """:func:`run_chunks` with a sample of every series after each chunk, results.json updated after each, the
    HDF5 file every 20 samples and a progress line every 2 s. Returns the steps run."""
    total_steps = sum(s.steps for s in deck.stages)
    step = 0
    t_run0 = last_print = time.perf_counter()
    for step in run_chunks(eng, deck, out):
        _sample(eng, deck, series, step)
        if step == 0:
            continue
        bad = [k for k, v in series.items() if v and not math.isfinite(v[-1])]
        if bad:
            raise LammpsError(f"NaN or infinite value in {', '.join(bad)} at step {step}")
        now = time.perf_counter()
        _progress_fields(results, step, deck.dt, now - t_wall0)
        _write_json(out, results)
        if progress and now - last_print > 2.0:
            rate = step / (now - t_run0)
            eta = (total_steps - step) / rate if rate > 0 else float("nan")
            root_print(f"  t = {step * deck.dt:8.4f} / {total_steps * deck.dt:.4f} s  step {step:8d}  "
                       f"{rate:8.0f} steps/s  ETA {eta:6.0f} s")
            last_print = now
        if len(series["time"]) % 20 == 0:    # every 20 samples (also across stage changes)
            _write_h5(out / "timeseries.h5", series)
    return step


def _progress_fields(results: dict, step: int, dt: float, wall: float, system=None) -> None:
    results.update({"steps": step, "simulated_time": step * dt, "dt": dt, "wall_time_s": wall,
                    "steps_per_second": step / wall if wall > 0 else None})
    if system is not None:
        results["particles"] = system.counts


def _analyse(case: Case, system, series: dict, results: dict, wall: float) -> None:
    """The metrics of the run; an exception in the analysis gives ``status = "analysis_failed"`` with its message
    (the run's own files stay as they are)."""
    from .analysis import analyse_case

    arrays = {k: np.asarray(v) for k, v in series.items()}   # time series and the "final/..." snapshot
    try:
        metrics, reference = analyse_case(case, system, arrays)
        results["status"] = "ok"
    except Exception as exc:  # the analysis must never hide the run's own outcome
        metrics, reference = {}, {}
        results["status"] = "analysis_failed"
        results["analysis_error"] = f"{type(exc).__name__}: {exc}"
    results["metrics"] = metrics
    results["metrics"]["wall_time_s"] = wall
    results["reference"] = reference


def _write_json(out: Path, results: dict) -> None:
    """results.json, atomically (a reader never sees half a file)."""
    if not is_root():
        return
    tmp = out / "results.json.tmp"
    tmp.write_text(json.dumps(_jsonable(results), indent=2) + "\n")
    tmp.replace(out / "results.json")


def _nprocs():
    from .engine import nprocs

    return nprocs()


def snapshot(eng: Engine, name: str) -> dict:
    """Per-particle state (ordered by atom ID) gathered from all ranks: ``name/x``, ``/v``, ``/rho``,
    ``/type``, ``/mass``, ``/radius`` (collective: call on every rank)."""
    lmp = eng.lmp
    n = eng.natoms()
    out = {}
    for field, kind, count in (("x", 1, 3), ("v", 1, 3), ("rho", 1, 1), ("type", 0, 1), ("rmass", 1, 1),
                               ("radius", 1, 1)):
        data = lmp.gather_atoms(field, kind, count)
        arr = np.ctypeslib.as_array(data).reshape(n, count) if count > 1 else np.ctypeslib.as_array(data).copy()
        out[f"{name}/{'mass' if field == 'rmass' else field}"] = np.array(arr, dtype=float)
    return out


def _sample(eng: Engine, deck, series: dict, step: int) -> None:
    series["time"].append(step * deck.dt)
    series["step"].append(step)
    for name, var in deck.variables.items():
        series[name].append(eng.variable(var))


def _write_h5(path: Path, series: dict) -> None:
    if not is_root():
        return
    import h5py

    tmp = path.with_suffix(".h5.tmp")
    with h5py.File(tmp, "w") as f:
        f.attrs["lmpsed_version"] = __version__
        for name, values in series.items():
            f.create_dataset(name, data=np.asarray(values, dtype=float))
    tmp.replace(path)
