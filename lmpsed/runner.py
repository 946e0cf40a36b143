"""Run a case: validate, build, write the deck, run it through LAMMPS in chunks, write the result files.

Everything a run writes lands in its output folder:

- ``in.lmpsed`` and ``particles.data``: the generated deck (runs as it is with ``lmp`` under ``mpirun``)
- ``log.lammps``: LAMMPS' own log
- ``timeseries.h5``: every time series (``/time`` and one dataset per quantity, e.g.
  ``/grain1/position_y``), appended to every 20 samples and at every checkpoint, so that a failed run keeps what
  it had
- ``system.json``, ``system.npz``: the built system (the deck's intermediate representation), so that
  post-processing never rebuilds particles (:func:`lmpsed.builder.load_system`)
- ``results.json``: status, metrics, reference values, parameters (the case and every derived number),
  versions, wall time, steps; written when the run starts (``"status": "running"``) and brought up to date
  after the chunks (at most once a second of wall time) and at every checkpoint, so that a killed run leaves one

A failing run (LAMMPS error, lost atoms, NaN) stops with LAMMPS' message in ``results.json["error"]``
(``"status": "failed"``) and raises :class:`RunFailed`; the files written so far stay. An exception in the
analysis gives ``"status": "analysis_failed"`` with its message in ``analysis_error``.
"""
from __future__ import annotations

import json
import math
import platform
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import numpy as np

from . import __version__
from .builder import _jsonable, build_system
from .deck import make_deck
from . import checkpoint
from .engine import Engine, LammpsError, is_root, root_print, world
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
    """Build the system and its deck on rank 0; write the deck, the data file and the system (``system.json``,
    ``system.npz``) into ``out``. The other ranks receive the deck without its data file and the system without
    its particle arrays (:meth:`~lmpsed.builder.System.without_arrays`): LAMMPS reads the particles from the file
    and spreads them over the ranks itself, so no rank but the first ever holds them all. An error of the build
    (a ValueError naming the field) is raised on every rank."""
    from .plugin import build

    comm = world()
    system = deck = error = None
    if is_root():
        try:
            system = build_system(case)
            plugin_path = str(build()) if plugin else None
            deck = make_deck(system, plugin_path, source=source, version=__version__)
            deck.write(out)
            system.save(out)
        except Exception as exc:        # noqa: BLE001  (re-raised on every rank below)
            error = exc
    error = comm.bcast(error, root=0)
    if error is not None:
        raise error
    return _from_root(comm, system, deck)


def _from_root(comm, system, deck):
    """Rank 0's system and deck on every rank: the others get the system without its particle arrays and the deck
    without its data file (LAMMPS reads the particles itself)."""
    if comm.Get_size() == 1:
        return system, deck
    light = comm.bcast((system.without_arrays(), replace(deck, data=None)) if is_root() else None, root=0)
    return (system, deck) if is_root() else light


class RunInterrupted(RuntimeError):
    """SIGTERM or SIGINT: the run wrote a checkpoint and ``"status": "interrupted"``; ``lmpsed resume DIR`` goes on."""

    def __init__(self, message, results=None, signum=None):
        super().__init__(message)
        self.results, self.signum = results, signum


def run_case(case: Case, out: str | Path, source: str = "<case>", progress: bool = True) -> dict:
    """Run ``case`` with output in ``out``; return the results dictionary (also written to results.json, with
    ``"status": "running"`` from the start and brought up to date after the chunks, at most once a second).
    Checkpoints every ``run.checkpoint_interval`` s of wall time and at the end of each stage
    (:mod:`lmpsed.checkpoint`)."""
    out = Path(out)
    if is_root():
        out.mkdir(parents=True, exist_ok=True)
    t_wall0 = time.perf_counter()
    system, deck = prepare(case, out, source)
    results = _initial_results(case, system, source)
    _preflight(case, system, results)
    series = {"time": [], "step": []}
    series.update({name: [] for name in deck.variables})
    h5 = SeriesFile(out / "timeseries.h5", keep=0)
    return _execute(case, system, deck, out, results, series, h5, t_wall0, progress, None)


def resume_case(out: str | Path, progress: bool = True) -> dict:
    """Continue the run in ``out`` from its last checkpoint (on any number of ranks): the time series are cut to
    the checkpoint's samples and appended to, the dump and the log appended to; the end is the same results.json
    as an uninterrupted run's (plus the record of the resumes)."""
    from .builder import load_system
    from .plugin import build
    from .scenario import case_from_dict

    out = Path(out)
    ckpt = checkpoint.latest(out)
    if ckpt is None:
        raise ValueError(f"{out}: no checkpoint to resume from (no {checkpoint.NAME}/ with a restart file)")
    state = checkpoint.read_state(ckpt)
    results = json.loads((out / "results.json").read_text())
    case = case_from_dict(results["parameters"], source=str(out / "results.json"))
    comm = world()
    system = deck = None
    if is_root():       # the particle arrays on rank 0 only (prepare)
        system = load_system(out)
        deck = make_deck(system, str(build()), source=results.get("source", "<case>"), version=__version__,
                         data=False)
    system, deck = _from_root(comm, system, deck)
    h5 = SeriesFile(out / "timeseries.h5", keep=state["samples"])
    series = world().bcast(h5.load() if is_root() else None, root=0)
    checkpoint.truncate_dump(out / "dump.lammpstrj", state["step"])
    # the interruption belongs to the piece before: kept in its "resumed" entry, not left on the finished run
    piece = {"from_step": state["step"], "nprocs": _nprocs(), "wall_time_before_s": state["wall_time_s"]}
    if "interrupted_by" in results:
        piece["interrupted_by"] = results.pop("interrupted_by")
    results.pop("resume_command", None)
    results.pop("error", None)
    results.update(status="running", nprocs=_nprocs())
    results.setdefault("resumed", []).append(piece)
    t_wall0 = time.perf_counter() - state["wall_time_s"]
    return _execute(case, system, deck, out, results, series, h5, t_wall0, progress, dict(state, path=str(ckpt)))


def reanalyse(out: str | Path, window: list[float] | None = None) -> dict:
    """The analysis of a finished run again, from its own files (results.json's parameters, system.json/.npz,
    timeseries.h5), with the installed lmpsed's instruments (the experiment's ``build`` hook on the saved
    particles) and metrics: results.json's ``metrics`` and ``reference`` and the
    experiment's arrays in timeseries.h5 are replaced, everything else is kept (``reanalysed`` records when and
    with which version). Nothing is rebuilt or rerun. ``window``: analysis.window set to it first (within the
    simulated time; recorded in ``reanalysed``)."""
    from .builder import load_system
    from .scenario import case_from_dict

    out = Path(out)
    results = json.loads((out / "results.json").read_text())
    if window is not None:
        end = float(results.get("simulated_time") or 0.0)
        results["parameters"]["analysis"]["window"] = checkpoint.checked_window(window, end, "the simulated time")
    case = case_from_dict(results["parameters"], source=str(out / "results.json"))
    system = load_system(out)
    from . import experiments

    experiments.hook(case.analysis.kind, "build", case, system)   # the instruments' numbers of this version
    series = {**read_series(out / "timeseries.h5"), **read_final(out / "timeseries.h5")}
    status, error = results.get("status"), results.get("error")
    arrays = _analyse(case, system, series, results, float(results.get("wall_time_s") or 0.0))
    write_arrays(out / "timeseries.h5", arrays)      # (not through SeriesFile: opening one drops final/)
    if status == "failed":          # the run's own outcome stays what it was
        results["status"], results["error"] = status, error
    results.setdefault("reanalysed", []).append({"version": __version__, "time": time.strftime("%Y-%m-%dT%H:%M:%S"),
                                                 "window": results["parameters"]["analysis"].get("window")})
    _write_json(out, results)
    return results


def _execute(case, system, deck, out, results, series, h5, t_wall0, progress, resume) -> dict:
    """Run (or resume) the deck, then the analysis and the result files; see :func:`run_case`."""
    _write_json(out, results)
    error, step, eng = None, (resume or {}).get("step", 0), None
    with _signals() as stop:
        try:
            eng = Engine(log=None if resume else out / "log.lammps", plugin=False)
            run = _Chunks(eng, system, deck, out, series, results, h5, t_wall0, progress,
                          case.run.checkpoint_interval, stop)
            step = run.go(resume)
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
    h5.append(series)
    h5.write_final(series)
    _progress_fields(results, step, deck.dt, wall, system)
    h5.write_arrays(_analyse(case, system, series, results, wall))
    if error:
        results["status"], results["error"] = "failed", error
    _export_vtk(system, out, results)
    _write_json(out, results)
    if error:
        raise RunFailed(error, results)
    return results


def _export_vtk(system, out: Path, results: dict) -> None:
    """``[output] vtk = true``: the dumps (or the initial and final state) as ParaView files in ``out/vtk``."""
    if not getattr(system.run, "vtk", False) or not is_root():
        return
    from .export import write_vtk

    try:
        paths = write_vtk(out)
        results["files"]["vtk"] = str(paths[0].relative_to(out))
    except Exception as exc:   # the pictures must not hide the run's outcome
        results["vtk_error"] = f"{type(exc).__name__}: {exc}"


def _preflight(case: Case, system, results: dict) -> None:
    """The summary ``lmpsed check`` prints (time step and its limits, counts, memory, measured warnings), printed at
    the run's start and kept in results.json (``preflight``); never stops a run."""
    from . import preflight

    try:
        pre = preflight.summary(case, system)
    except Exception as exc:   # a summary must not keep a valid case from running
        results["preflight"] = {"error": f"{type(exc).__name__}: {exc}"}
        return
    results["preflight"] = _jsonable(pre)
    root_print(preflight.format_summary(pre))


@contextmanager
def _signals():
    """SIGTERM and SIGINT set a flag that the run reads after each chunk (it then checkpoints and stops)."""
    flag = {"signal": None}
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def handler(signum, frame):
        flag["signal"] = signum

    old = {s: signal.signal(s, handler) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield flag
    finally:
        for s, h in old.items():
            signal.signal(s, h)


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
                                          "timeseries": "timeseries.h5", "system": "system.json",
                                          "checkpoint": checkpoint.NAME},
    }


def run_chunks(eng, deck, out: Path, resume: dict | None = None):
    """Run the deck's set-up and stages in ``eng`` in chunks of one output interval; yield ``(step, stage_done)``
    after the set-up (step 0, fresh runs only) and after every chunk (a generator: the caller samples and checks
    in between). With ``resume`` (a checkpoint's state and ``path``) the set-up reads the restart file, the stages
    begun before it are set up again (:func:`lmpsed.checkpoint.resumed_commands`) and the run goes on from its step
    with the same chunks as an uninterrupted run."""
    out = Path(out)
    chunk = deck.chunk_steps
    step, pending, later = 0, False, []
    if resume is None:
        eng.commands(deck.setup_in(out))
        eng.command("run 0")
        yield 0, False
    else:
        setup, later = checkpoint.resume_setup(deck.setup_in(out), resume["path"], out)
        eng.commands(setup)
        step, pending = resume["step"], True
    start = 0
    for stage in deck.stages:
        end = start + stage.steps
        cmds = deck.stage_commands_in(stage, out)
        if resume is not None and start < resume["step"]:
            cmds = checkpoint.resumed_commands(cmds, resume, out)
        eng.commands(cmds)
        pending = pending or bool(cmds)
        if end > step and pending:
            if resume is not None and start == step == resume["step"] and cmds:
                eng.commands(checkpoint.fresh_setup(eng))     # the stage begins at the checkpoint
            eng.commands(later)        # a resume's balance, after every fix (checkpoint.resume_setup)
            later = []
            eng.command("run 0 post no")
            pending = False
        while step < end:
            n = min(chunk - (step - start) % chunk, end - step)    # on the stage's grid (a resume at an old end)
            eng.command(f"run {n} pre no post no")
            step += n
            yield step, step == end
        start = end


def _progress_bar(total: int, initial: int, dt: float):
    """A tqdm bar of the steps with its ETA on a terminal (rank 0); None elsewhere (a log, CI: the plain progress
    line every 2 s instead)."""
    import sys

    if not is_root() or not sys.stderr.isatty():
        return None
    import shutil

    from tqdm import tqdm

    width, rows = shutil.get_terminal_size((100, 24))
    if rows < 2:      # a terminal of no size (a pty nobody sized): tqdm would draw nothing
        return None
    return tqdm(total=total, initial=initial, unit="step", ncols=width if width >= 60 else 100, mininterval=0.5,
                desc=f"{total * dt:.4g} s simulated", file=sys.stderr)


JSON_EVERY_S = 1.0    # s of wall time: results.json brought up to date after a chunk at most this often


class _Chunks:
    """The chunk loop of a run: a sample of every series after each chunk, results.json updated (at most once a
    second, and at every checkpoint), the HDF5 file
    appended to every 20 samples, a progress line every 2 s, checkpoints when due (wall-time interval, end of a
    stage) and on SIGTERM / SIGINT (then :class:`RunInterrupted`)."""

    def __init__(self, eng, system, deck, out, series, results, h5, t_wall0, progress, interval, stop):
        self.__dict__.update(eng=eng, system=system, deck=deck, out=Path(out), series=series, results=results,
                             h5=h5, t_wall0=t_wall0, progress=progress, stop=stop,
                             interval=interval if interval > 0 else math.inf)

    def go(self, resume) -> int:
        total = sum(s.steps for s in self.deck.stages)
        step, t_run0 = (resume or {}).get("step", 0), time.perf_counter()
        step0, last_print, last_json = step, t_run0, -math.inf
        last_ckpt = t_run0
        bar = _progress_bar(total, step0, self.deck.dt) if self.progress else None
        try:
            return self._loop(resume, total, step, step0, t_run0, last_print, last_json, last_ckpt, bar)
        finally:
            if bar is not None:
                bar.close()

    def _loop(self, resume, total, step, step0, t_run0, last_print, last_json, last_ckpt, bar) -> int:
        for step, stage_done in run_chunks(self.eng, self.deck, self.out, resume):
            _sample(self.eng, self.deck, self.series, step)
            if step == 0:
                continue
            bad = [k for k, v in self.series.items() if len(v) and not np.all(np.isfinite(v[-1]))]
            if bad:
                raise LammpsError(f"NaN or infinite value in {', '.join(bad)} at step {step}")
            now = time.perf_counter()
            _progress_fields(self.results, step, self.deck.dt, now - self.t_wall0)
            if now - last_json >= JSON_EVERY_S:     # a write costs ~2 ms: short chunks of fast runs add up
                _write_json(self.out, self.results)
                last_json = now
            if bar is not None:
                bar.update(step - bar.n)
                bar.set_postfix_str(f"t = {step * self.deck.dt:.4f} s", refresh=False)
            elif self.progress and now - last_print > 2.0:
                rate = (step - step0) / (now - t_run0)
                eta = (total - step) / rate if rate > 0 else float("nan")
                root_print(f"  t = {step * self.deck.dt:8.4f} / {total * self.deck.dt:.4f} s  step {step:8d}  "
                           f"{rate:8.0f} steps/s  ETA {eta:6.0f} s")
                last_print = now
            if len(self.series["time"]) % 20 == 0:    # every 20 samples (also across stage changes)
                self.h5.append(self.series)
            due = (stage_done and step < total) or checkpoint.due(last_ckpt, now, self.interval)
            code = world().allreduce(int(due) | (2 if self.stop["signal"] is not None else 0), op=_bor())
            if code:
                self.checkpoint(step, now)
                last_ckpt = time.perf_counter()
            if code & 2:
                self.interrupt(step)
        return step

    def checkpoint(self, step: int, now: float) -> None:
        t0 = time.perf_counter()
        self.h5.append(self.series)
        state = {"step": step, "samples": len(self.series["time"]), "time": step * self.deck.dt,
                 "wall_time_s": now - self.t_wall0, "nprocs": _nprocs(), "lmpsed": __version__}
        checkpoint.write(self.eng, self.system, self.out, state)
        cost = time.perf_counter() - t0
        info = self.results.setdefault("checkpoints", {"count": 0, "wall_time_s": 0.0})
        info.update(count=info["count"] + 1, wall_time_s=info["wall_time_s"] + cost, last_step=step)
        _write_json(self.out, self.results)

    def interrupt(self, step: int) -> None:
        signum = world().bcast(self.stop["signal"], root=0) or signal.SIGTERM
        name = signal.Signals(signum).name
        self.results.update(status="interrupted", interrupted_by=name,
                            resume_command=f"lmpsed resume {self.out.resolve()}")
        _write_json(self.out, self.results)
        raise RunInterrupted(f"{name} at step {step}: checkpoint written; continue with "
                             f"`lmpsed resume {self.out.resolve()}`", self.results, signum)


def _progress_fields(results: dict, step: int, dt: float, wall: float, system=None) -> None:
    results.update({"steps": step, "simulated_time": step * dt, "dt": dt, "wall_time_s": wall,
                    "steps_per_second": step / wall if wall > 0 else None})
    if system is not None:
        results["particles"] = system.counts


def _analyse(case: Case, system, series: dict, results: dict, wall: float) -> dict:
    """The metrics of the run; an exception in the analysis gives ``status = "analysis_failed"`` with its message
    (the run's own files stay as they are). Returns the experiment's arrays for timeseries.h5 (its
    ``final_arrays`` hook, e.g. time-averaged profiles with their window)."""
    from . import experiments
    from .analysis import analyse_case

    arrays = {k: np.asarray(v) for k, v in series.items()}   # time series and the "final/..." snapshot
    extra = {}
    try:
        metrics, reference = analyse_case(case, system, arrays)
        extra = experiments.hook(case.analysis.kind, "final_arrays", case, system, arrays, default={})
        results["status"] = "ok"
        results.pop("analysis_error", None)
    except Exception as exc:  # the analysis must never hide the run's own outcome
        metrics, reference = {}, {}
        results["status"] = "analysis_failed"
        results["analysis_error"] = f"{type(exc).__name__}: {exc}"
    results["metrics"] = metrics
    results["metrics"]["wall_time_s"] = wall
    results["reference"] = reference
    return extra


def _write_json(out: Path, results: dict) -> None:
    """results.json, atomically (a reader never sees half a file)."""
    if not is_root():
        return
    checkpoint.write_json_atomic(out / "results.json", _jsonable(results))


def _bor():
    from mpi4py import MPI

    return MPI.BOR


def _nprocs():
    from .engine import nprocs

    return nprocs()


def snapshot(eng: Engine, name: str) -> dict:
    """Per-particle state (ordered by atom ID) gathered from all ranks: ``name/x``, ``/v``, ``/rho``,
    ``/type``, ``/mass``, ``/radius`` (collective: call on every rank)."""
    lmp = eng.lmp
    n = eng.natoms()
    out = {}
    # concatenated (atom IDs need not be consecutive: open boundaries create and delete atoms), sorted by ID here
    ids = np.ctypeslib.as_array(lmp.gather_atoms_concat("id", 0, 1)).copy()
    order = np.argsort(ids, kind="stable")
    for field, kind, count in (("x", 1, 3), ("v", 1, 3), ("rho", 1, 1), ("type", 0, 1), ("rmass", 1, 1),
                               ("radius", 1, 1)):
        data = lmp.gather_atoms_concat(field, kind, count)
        arr = np.ctypeslib.as_array(data).reshape(n, count) if count > 1 else np.ctypeslib.as_array(data).copy()
        out[f"{name}/{'mass' if field == 'rmass' else field}"] = np.array(arr, dtype=float)[order]
    out[f"{name}/id"] = ids[order].astype(float)
    return out


def _sample(eng: Engine, deck, series: dict, step: int) -> None:
    series["time"].append(step * deck.dt)
    series["step"].append(step)
    for name, var in deck.variables.items():
        series[name].append(eng.variable(var))
    for name, cid in deck.arrays.items():      # a global array per sample (e.g. a probe line: points x columns)
        series.setdefault(name, []).append(eng.global_array(cid))


def read_series(path) -> dict:
    """Every time series of a run's ``timeseries.h5`` (read only): name -> list of samples (floats, or arrays for
    array series such as probe profiles); the ``final/...`` snapshot is not included."""
    import h5py

    with h5py.File(path, "r") as f:
        return {k: [float(x) for x in f[k][()]] if f[k].ndim == 1 else list(f[k][()])
                for k in SeriesFile._names(f)}


def read_final(path) -> dict:
    """The ``final/...`` per-particle snapshot of a run's ``timeseries.h5`` (empty if the run did not end)."""
    import h5py

    out = {}
    with h5py.File(path, "r") as f:
        if "final" in f:
            f["final"].visititems(lambda k, v: out.__setitem__(f"final/{k}", v[()]) if hasattr(v, "shape") else None)
    return out


def write_arrays(path, arrays: dict) -> None:
    """Arrays into a run's ``timeseries.h5`` under their names (replaced if present), each given as ``(array,
    attrs)``; everything else in the file is left as it is. Rank 0 only."""
    if not is_root() or not arrays:
        return
    import h5py

    with h5py.File(path, "a") as f:
        for name, (values, attrs) in arrays.items():
            if name in f:
                del f[name]
            ds = f.create_dataset(name, data=np.asarray(values, dtype=float))
            for k, v in attrs.items():
                ds.attrs[k] = v


class SeriesFile:
    """``timeseries.h5``, appended to (never rewritten): one resizable dataset per time series, the ``final/...``
    snapshot at the end. ``keep``: the samples to keep from an existing file (a resume cuts what came after its
    checkpoint); 0 starts a new file. Writes on rank 0 only."""

    def __init__(self, path: Path, keep: int = 0):
        self.path, self.written = Path(path), keep
        if not is_root():
            return
        import h5py

        if keep == 0 or not self.path.exists():
            with h5py.File(self.path, "w") as f:
                f.attrs["lmpsed_version"] = __version__
            self.written = 0
            return
        with h5py.File(self.path, "a") as f:
            if "final" in f:
                del f["final"]
            for name in self._names(f):
                f[name].resize(keep, axis=0)

    @staticmethod
    def _names(f) -> list[str]:
        out = []
        f.visititems(lambda k, v: out.append(k) if hasattr(v, "shape") and len(v.shape) >= 1
                     and v.maxshape[0] is None and not k.startswith("final/") else None)
        return out

    def load(self) -> dict:
        return read_series(self.path)

    def append(self, series: dict) -> None:
        n = len(series["time"])
        if not is_root() or n <= self.written:
            return
        import h5py

        with h5py.File(self.path, "a") as f:
            for name, values in series.items():
                if name.startswith("final/"):
                    continue
                new = np.asarray(values[self.written:n], dtype=float)
                if name not in f:
                    f.create_dataset(name, data=new, maxshape=(None,) + new.shape[1:], chunks=True)
                else:
                    f[name].resize(n, axis=0)
                    f[name][self.written:n] = new
        self.written = n

    def write_arrays(self, arrays: dict) -> None:
        write_arrays(self.path, arrays)

    def write_final(self, series: dict) -> None:
        if not is_root():
            return
        import h5py

        with h5py.File(self.path, "a") as f:
            for name, values in series.items():
                if name.startswith("final/"):
                    if name in f:
                        del f[name]
                    f.create_dataset(name, data=np.asarray(values, dtype=float))
