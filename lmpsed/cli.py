"""The ``lmpsed`` command: ``info``, ``build-plugin``, ``deck``, ``run``, ``resume``, ``check``, ``calibrate``,
``analyse``, ``report``, ``sweep``, ``batch``, ``export``, ``plot``, ``movie``.

``lmpsed run CASE.toml [--out DIR] [--np N] [--set key=value ...]`` validates the case (before LAMMPS
starts), writes the deck, runs it (in this process, or under ``mpirun -np N``) and writes the result files.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path


def _cmd_info(args) -> int:
    from .engine import Engine
    from .plugin import declared_styles

    info: dict = {}
    try:
        with Engine(plugin=True) as eng:
            info["lammps_version"] = eng.version
            info["lammps_packages"] = eng.installed_packages
            info["plugin_path"] = eng.plugin_path
            info["plugin_styles"] = eng.plugin_styles()
    except Exception as exc:  # report, don't hide, a broken installation
        info["error"] = str(exc)
    from mpi4py import MPI

    info["mpi"] = {"library": MPI.Get_library_version().splitlines()[0].strip(),
                   "mpirun": shutil.which("mpirun", path=str(Path(sys.executable).parent)) or shutil.which("mpirun"),
                   "ranks": MPI.COMM_WORLD.Get_size()}
    info["plugin_sources"] = [f"{k} {s}" for k, s, _, _ in declared_styles()]
    lig = shutil.which("liggghts")
    info["liggghts"] = {"path": lig, "available": lig is not None}
    from .runner import versions

    info["versions"] = versions()
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print(f"LAMMPS {info.get('lammps_version')}  ({len(info.get('lammps_packages', []))} packages: "
              f"SPH {'yes' if 'SPH' in info.get('lammps_packages', []) else 'NO'}, "
              f"GRANULAR {'yes' if 'GRANULAR' in info.get('lammps_packages', []) else 'NO'})")
        print(f"MPI     {info['mpi']['library']}  (mpirun: {info['mpi']['mpirun']})")
        print(f"plugin  {info.get('plugin_path')}")
        print(f"styles  {', '.join(info.get('plugin_styles', []))}")
        print(f"LIGGGHTS {lig or 'not installed (apt-get install liggghts)'}")
        if "error" in info:
            print(f"ERROR   {info['error']}")
    return 1 if "error" in info else 0


def _cmd_build_plugin(args) -> int:
    from .plugin import build

    print(build(force=args.force, verbose=args.verbose))
    return 0


def _load(args):
    from .scenario import CaseError, load_case

    try:
        return load_case(args.case, args.set)
    except CaseError as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        raise SystemExit(2)


def _cmd_deck(args) -> int:
    from .runner import prepare

    case = _load(args)
    out = Path(args.out or f"runs/{case.case.name}")
    try:
        _, deck = prepare(case, out, source=str(args.case))
    except ValueError as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {out / 'in.lmpsed'} and {out / 'particles.data'} "
          f"(dt = {deck.dt:.4g} s, {sum(s.steps for s in deck.stages)} steps)")
    return 0


def _under_mpirun(np_: int, argv: list[str]) -> int:
    """Run ``lmpsed ARGV`` under ``mpirun -np N``; SIGTERM / SIGINT are passed on to it (the run then writes a
    checkpoint and stops, exit 143 / 130)."""
    import signal

    from ._mpi import mpi_bin

    cmd = [mpi_bin("mpirun"), "-np", str(np_), sys.executable, "-m", "lmpsed", *argv]
    proc = subprocess.Popen(cmd, env=dict(os.environ, LMPSED_INNER="1"))

    def forward(signum, frame):
        proc.send_signal(signum)

    old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        return proc.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _outcome(call, out: Path) -> int:
    """Run ``call()`` (run_case or resume_case) and print its outcome; the exit code."""
    from .engine import root_print
    from .runner import RunFailed, RunInterrupted

    try:
        res = call()
    except RunFailed as exc:
        root_print(f"lmpsed: run FAILED: {exc}\n  files written so far are in {out}")
        return 1
    except RunInterrupted as exc:
        root_print(f"lmpsed: run interrupted: {exc}")
        return 128 + int(exc.signum or 15)
    except ValueError as exc:
        root_print(f"lmpsed: {exc}")
        return 2
    root_print(f"lmpsed: done: {res['steps']} steps, {res['simulated_time']:.4g} s simulated in "
               f"{res['wall_time_s']:.1f} s wall ({res['nprocs']} rank(s)); results in {out / 'results.json'}")
    for k, v in res["metrics"].items():
        root_print(f"  {k:40s} {v}")
    return 0


def _cmd_run(args) -> int:
    if args.resume:
        return _cmd_resume(argparse.Namespace(dir=args.resume, np=args.np, quiet=args.quiet, until=None, window=None))
    if not args.case:
        print("lmpsed: run needs a CASE file (or --resume DIR)", file=sys.stderr)
        return 2
    case = _load(args)   # validate before anything starts, also before mpirun
    out = Path(args.out or f"runs/{case.case.name}")
    if args.np and args.np > 1 and os.environ.get("LMPSED_INNER") != "1":
        from .builder import build_system

        try:   # the geometry checks too, before mpirun starts
            build_system(case)
        except ValueError as exc:
            print(f"lmpsed: {exc}", file=sys.stderr)
            return 2
        return _under_mpirun(args.np, ["run", str(args.case), "--out", str(out)]
                             + sum((["--set", s] for s in args.set), []) + (["--quiet"] if args.quiet else []))
    from .engine import root_print
    from .runner import run_case

    root_print(f"lmpsed: running {args.case} -> {out}")
    return _outcome(lambda: run_case(case, out, source=str(args.case), progress=not args.quiet), out)


def _cmd_resume(args) -> int:
    from . import checkpoint

    out = Path(args.dir)
    if checkpoint.latest(out) is None or not (out / "results.json").exists():
        print(f"lmpsed: {out}: no run with a checkpoint to resume (needs results.json and checkpoint/)",
              file=sys.stderr)
        return 2
    if (args.until is not None or args.window is not None) and os.environ.get("LMPSED_INNER") != "1":
        try:        # one process, before mpirun: the run's files get the new end / window
            rec = checkpoint.extend(out, args.until, args.window)
        except ValueError as exc:
            print(f"lmpsed: {out}: {exc}", file=sys.stderr)
            return 2
        print(f"lmpsed: {out}: run.time {rec['run_time_before']:g} -> {rec['run_time']:g} s, "
              f"analysis.window {rec['window']}")
    if args.np and args.np > 1 and os.environ.get("LMPSED_INNER") != "1":
        return _under_mpirun(args.np, ["resume", str(out)] + (["--quiet"] if args.quiet else []))
    from .engine import root_print
    from .runner import resume_case

    root_print(f"lmpsed: resuming {out} from step {checkpoint.read_state(checkpoint.latest(out))['step']}")
    return _outcome(lambda: resume_case(out, progress=not args.quiet), out)


def _cmd_check(args) -> int:
    """Pre-flight check (lmpsed.preflight): time step and its limits, counts, memory, a timed probe, warnings."""
    from .builder import _jsonable, build_system
    from .preflight import format_summary, probe, summary

    case = _load(args)
    try:
        system = build_system(case)
    except ValueError as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    d = summary(case, system)
    if args.probe_steps > 0:
        d["probe"] = probe(case, args.probe_steps)
    print(json.dumps(_jsonable(d), indent=2) if args.json else format_summary(d))
    return 1 if "error" in d.get("probe", {}) else 0


def _cmd_calibrate(args) -> int:
    from .calibration import calibrate

    _load(args)   # validate the case before any run
    if "=" not in args.target:
        print("lmpsed: --target must be METRIC=VALUE, e.g. error_pct=0", file=sys.stderr)
        return 2
    metric, value = args.target.split("=", 1)
    if args.scan and not 2 <= args.scan <= args.max_trials:
        print(f"lmpsed: --scan must be 0 (no scan) or between 2 and --max-trials ({args.max_trials}), got {args.scan}",
              file=sys.stderr)
        return 2
    if args.max_drift is not None and args.max_drift <= 0:
        print(f"lmpsed: --max-drift must be > 0, got {args.max_drift}", file=sys.stderr)
        return 2
    if args.jobs < 1:
        print(f"lmpsed: --jobs must be >= 1, got {args.jobs}", file=sys.stderr)
        return 2
    param = args.param if "." in args.param else f"coupling.{args.param}"
    out = Path(args.out or f"runs/calibrate/{Path(args.case).stem}")
    print(f"lmpsed: calibrating {param} of {args.case} for {metric} = {value} (tol {args.tol}) -> {out}")
    s = calibrate(args.case, out, param=param, metric=metric.strip(), target=float(value),
                  bracket=tuple(args.bracket), tol=args.tol, max_trials=args.max_trials, extra_sets=args.set,
                  np_=args.np, scan=args.scan, jobs=args.jobs, max_drift=args.max_drift,
                  drift_metric=args.drift_metric if args.max_drift is not None else None)
    print(f"lmpsed: {param} = {s['calibrated_value']} -> {metric} = {s['best_metric']} "
          f"({'converged' if s['converged'] else 'NOT converged'}, {s['n_trials']} trials, "
          f"{s['total_wall_time_s']:.0f} s); trials in {out / 'calibration.json'}, best run in {out / 'best'}")
    return 0 if s["converged"] else 1


def _cmd_analyse(args) -> int:
    from .runner import reanalyse

    for run in args.runs:
        try:
            r = reanalyse(run, window=args.window)
        except ValueError as exc:
            print(f"lmpsed: {run}: {exc}", file=sys.stderr)
            return 2
        print(f"{run}: {r['status']}" + (f" ({r['analysis_error']})" if r.get("analysis_error") else ""))
    return 0


def _cmd_report(args) -> int:
    from . import experiments

    runs = Path(args.runs or f"runs/{args.experiment}")
    paths = experiments.get(args.experiment).report(runs, Path(args.out) if args.out else runs)
    for p in paths:
        print(f"wrote {p}")
    return 0


def _run_dir(path) -> Path:
    d = Path(path)
    if not (d / "system.json").exists():
        print(f"lmpsed: {d}: not a run folder (no system.json; run the case with lmpsed run first)", file=sys.stderr)
        raise SystemExit(2)
    return d


def _parse_times(text):
    if text is None:
        return None
    try:
        return [float(t) for t in text]
    except ValueError:
        print(f"lmpsed: --time {' '.join(text)}: expected times in s, e.g. --time 0 0.5 1.0", file=sys.stderr)
        raise SystemExit(2)


def _cmd_export(args) -> int:
    from .export import write_vtk

    d = _run_dir(args.run)
    if not args.vtk:
        print("lmpsed: export needs a format: --vtk", file=sys.stderr)
        return 2
    if args.every < 1:
        print(f"lmpsed: --every must be >= 1, got {args.every}", file=sys.stderr)
        return 2
    paths = write_vtk(d, args.out, every=args.every, times=_parse_times(args.time))
    print(f"wrote {len(paths) - 2} particle frames, {paths[0]} (open it in ParaView) and {paths[1]}")
    return 0


def _cmd_plot(args) -> int:
    from . import plots

    d = _run_dir(args.run)
    try:
        paths = [] if args.series_only else plots.snapshot(d, _parse_times(args.time), args.color, args.out)
        if not args.no_series:
            paths.append(plots.series(d, args.out))
    except ValueError as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    for p in paths:
        print(f"wrote {p}")
    return 0


def _cmd_movie(args) -> int:
    from . import plots

    d = _run_dir(args.run)
    if args.fps < 1 or args.every < 1:
        print(f"lmpsed: --fps and --every must be >= 1 (got {args.fps}, {args.every})", file=sys.stderr)
        return 2
    try:
        p = plots.movie(d, args.out, args.color, args.fps, args.every, args.format)
    except ValueError as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {p}")
    return 0


def _cmd_sweep(args) -> int:
    from .scenario import CaseError
    from .sweep import parse_grid, run_sweep

    if args.jobs < 1:
        print(f"lmpsed: --jobs must be >= 1, got {args.jobs}", file=sys.stderr)
        return 2
    try:
        grid = parse_grid(args.grid)
        if not grid and len(args.case) < 2:
            raise ValueError("a sweep needs at least one --grid key=v1,v2,... (or several case files)")
        out = Path(args.out or f"runs/sweep/{Path(args.case[0]).stem}")
        s = run_sweep(args.case if len(args.case) > 1 else args.case[0], grid, out, jobs=args.jobs,
                      metrics=args.metric, extra_sets=args.set, np_=args.np, rerun=args.rerun)
    except (CaseError, ValueError) as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    bad = [p["name"] for p in s["points"] if p["status"] != "ok"]
    print(f"lmpsed: sweep table {out / 'sweep.md'} ({len(s['points'])} points"
          + (f"; not finished: {', '.join(bad)}" if bad else "") + ")")
    return 1 if bad else 0


def _cmd_batch(args) -> int:
    from .batch import write_job
    from .scenario import CaseError

    out = Path(args.out or f"runs/{Path(args.case).stem}")
    try:
        script, deck = write_job(args.case, out, args.np, args.scheduler, args.time, args.resume, args.set,
                                 job_name=args.job_name, partition=args.partition, account=args.account,
                                 launcher=args.launcher)
    except (CaseError, ValueError) as exc:
        print(f"lmpsed: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {script} (submit with {'sbatch' if args.scheduler == 'slurm' else 'qsub'} {script}) and its deck "
          f"{deck}")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="lmpsed", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("info", help="what is installed and working")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_info)
    s = sub.add_parser("build-plugin", help="build (or find in the cache) the lmpsed LAMMPS plugin")
    s.add_argument("--force", action="store_true")
    s.add_argument("--verbose", action="store_true")
    s.set_defaults(func=_cmd_build_plugin)
    for name, func, hlp in (("deck", _cmd_deck, "write the LAMMPS deck and data file only"),
                            ("run", _cmd_run, "run a case and write results.json, timeseries.h5, log")):
        s = sub.add_parser(name, help=hlp)
        s.add_argument("case", nargs="?" if name == "run" else None, help="case file (TOML)")
        s.add_argument("--out", help="output folder (default runs/<case name>)")
        s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a case value, e.g. --set fluid.alpha=0.005 (repeatable)")
        if name == "run":
            s.add_argument("--np", type=int, default=1, help="MPI ranks (runs under mpirun -np N)")
            s.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its last checkpoint")
            s.add_argument("--quiet", action="store_true", help="no progress lines")
        s.set_defaults(func=func)
    s = sub.add_parser("resume", help="continue a run from its last checkpoint (any number of ranks)")
    s.add_argument("dir", help="the run folder (with results.json and checkpoint/)")
    s.add_argument("--np", type=int, default=1, help="MPI ranks (runs under mpirun -np N)")
    s.add_argument("--quiet", action="store_true", help="no progress lines")
    s.add_argument("--until", type=float, metavar="T",
                   help="go on to run.time = T s (a finished run too: from its last checkpoint)")
    s.add_argument("--window", type=float, nargs=2, metavar=("T0", "T1"), help="analysis.window for the end")
    s.set_defaults(func=_cmd_resume)
    s = sub.add_parser("check", help="pre-flight: time step and its limits, particle counts, memory, wall time, "
                                     "warnings for settings measured to be unstable")
    s.add_argument("case", help="case file (TOML)")
    s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case value, e.g. --set run.cfl=0.125 (repeatable)")
    s.add_argument("--json", action="store_true", help="the summary as JSON")
    s.add_argument("--probe-steps", type=int, default=20, metavar="N",
                   help="time N steps in this process for the wall-time estimate (default 20; 0 = no probe)")
    s.set_defaults(func=_cmd_check)
    s = sub.add_parser("calibrate", help="bracketing root search of one case parameter on short runs")
    s.add_argument("case", help="case file (TOML)")
    s.add_argument("--param", default="coupling.psi_eq", help="dotted case key (default coupling.psi_eq)")
    s.add_argument("--target", default="error_pct=0", help="METRIC=VALUE of results.json metrics")
    s.add_argument("--bracket", type=float, nargs=2, default=[0.3, 0.6], metavar=("LO", "HI"))
    s.add_argument("--tol", type=float, default=0.5, help="stop when |metric - value| <= tol (default 0.5)")
    s.add_argument("--max-trials", type=int, default=10)
    s.add_argument("--out", help="folder for the trials (default runs/calibrate/<case>)")
    s.add_argument("--np", type=int, default=1, help="MPI ranks per trial")
    s.add_argument("--scan", type=int, default=0, metavar="N",
                   help="first evaluate N equally spaced values across the bracket (they count as trials), then "
                        "refine in the sign-changing interval closest to the target: for a response with jumps")
    s.add_argument("--jobs", type=int, default=1, help="trials of the scan run at the same time (default 1)")
    s.add_argument("--max-drift", type=float, default=None, metavar="X",
                   help="a trial whose drift metric exceeds X in magnitude is no reading (still drifting)")
    s.add_argument("--drift-metric", default="load_cell_drift_pct",
                   help="the metric --max-drift applies to (default load_cell_drift_pct, %% of F_g*)")
    s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="extra overrides")
    s.set_defaults(func=_cmd_calibrate)
    s = sub.add_parser("analyse", help="compute a finished run's metrics again from its files (no rerun)")
    s.add_argument("runs", nargs="+", help="run folders")
    s.add_argument("--window", type=float, nargs=2, metavar=("T0", "T1"),
                   help="set analysis.window first (saved in results.json)")
    s.set_defaults(func=_cmd_analyse)
    s = sub.add_parser("report", help="build an experiment's report (Markdown table and PNG) from its runs")
    from . import experiments

    s.add_argument("experiment", choices=[n for n, m in experiments.registry().items() if hasattr(m, "report")])
    s.add_argument("--runs", help="folder of the runs (default runs/<experiment>)")
    s.add_argument("--out", help="report folder (default: the runs folder)")
    s.set_defaults(func=_cmd_report)
    _workflow_commands(sub)
    args = p.parse_args(argv)
    return args.func(args)


def _workflow_commands(sub) -> None:
    """``sweep``, ``batch``, ``export``, ``plot``, ``movie``."""
    from .plots import COLORS

    s = sub.add_parser("sweep", help="run the product of a grid of case values and tabulate their metrics")
    s.add_argument("case", nargs="+", help="case file(s) (TOML); several are one more axis of the product")
    s.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="a case key and its values (repeatable: the points are the product)")
    s.add_argument("--rerun", action="store_true", help="run every point again (timing); default: skip finished")
    s.add_argument("--jobs", type=int, default=1, help="points run at the same time (default 1)")
    s.add_argument("--np", type=int, default=1, help="MPI ranks per point")
    s.add_argument("--out", help="sweep folder (default runs/sweep/<case>)")
    s.add_argument("--metric", action="append", default=None, metavar="NAME",
                   help="a results.json metric for the table (repeatable; default every numeric metric)")
    s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="overrides for every point")
    s.set_defaults(func=_cmd_sweep)
    s = sub.add_parser("batch", help="write a Slurm or PBS job script (and the deck) that runs or resumes a case")
    s.add_argument("case", help="case file (TOML)")
    s.add_argument("--np", type=int, required=True, help="MPI ranks")
    s.add_argument("--scheduler", choices=["slurm", "pbs"], required=True)
    s.add_argument("--time", required=True, metavar="HH:MM:SS", help="wall-time limit of the job")
    s.add_argument("--resume", action="store_true",
                   help="the job goes on from the run folder's last checkpoint when there is one")
    s.add_argument("--out", help="run folder (default runs/<case file name>)")
    s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="case overrides")
    s.add_argument("--job-name")
    s.add_argument("--partition", help="Slurm partition / PBS queue")
    s.add_argument("--account")
    s.add_argument("--launcher", choices=["mpirun", "srun"], default="mpirun",
                   help="mpirun of the mpich wheel (default) or Slurm's srun")
    s.set_defaults(func=_cmd_batch)
    s = sub.add_parser("export", help="write a run's particles and boundaries for ParaView (VTK .vtp + .pvd)")
    s.add_argument("run", help="run folder")
    s.add_argument("--vtk", action="store_true", help="VTK XML PolyData per frame and a .pvd collection")
    s.add_argument("--out", help="output folder (default RUN/vtk)")
    s.add_argument("--every", type=int, default=1, help="every N-th dump frame (default 1)")
    s.add_argument("--time", nargs="+", metavar="T", help="only the frames closest to these times (s)")
    s.set_defaults(func=_cmd_export)
    s = sub.add_parser("plot", help="PNG pictures of a run's particles and time series")
    s.add_argument("run", help="run folder")
    s.add_argument("--time", nargs="+", metavar="T", help="times (s) of the snapshots (default: the last frame)")
    s.add_argument("--color", choices=COLORS, default="velocity")
    s.add_argument("--out", help="output folder (default RUN/plots)")
    s.add_argument("--no-series", action="store_true", help="no time-series plot")
    s.add_argument("--series-only", action="store_true", help="only the time-series plot")
    s.set_defaults(func=_cmd_plot)
    s = sub.add_parser("movie", help="an animation (GIF or MP4) of a run's particle dumps")
    s.add_argument("run", help="run folder")
    s.add_argument("--color", choices=COLORS, default="velocity")
    s.add_argument("--format", choices=["gif", "mp4"], default="gif")
    s.add_argument("--fps", type=int, default=10)
    s.add_argument("--every", type=int, default=1, help="every N-th dump frame")
    s.add_argument("--out", help="output folder (default RUN/plots)")
    s.set_defaults(func=_cmd_movie)


if __name__ == "__main__":
    sys.exit(main())
