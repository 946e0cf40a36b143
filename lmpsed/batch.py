"""Cluster job scripts (``lmpsed batch``): a Slurm or PBS script that runs a case on N MPI ranks, or resumes it.

``lmpsed batch CASE --np N --scheduler slurm|pbs --time HH:MM:SS [--resume] [--out DIR]`` validates the case,
writes its deck into ``DIR`` (``in.lmpsed``, ``particles.data``: what the job will run, to read before
submitting; the run writes the same files again) and the job script ``DIR/job.slurm`` or ``DIR/job.pbs``.
The script runs ``python -m lmpsed run CASE --out DIR`` on every rank under the MPI launcher (the ``mpirun`` of
the ``mpich`` wheel that the ``lammps`` wheel is linked against, which knows both schedulers' allocations; or
``srun``); with ``--resume`` it goes on from ``DIR``'s last checkpoint when there is one (so the same script is
submitted again until the run is done). Slurm is asked to send SIGTERM five minutes before the time limit: every
rank then writes a checkpoint and stops (status ``interrupted``); PBS sends SIGTERM at the limit itself.
"""
from __future__ import annotations

import re
import shlex
import sys
from pathlib import Path

SCHEDULERS = ("slurm", "pbs")
LAUNCHERS = ("mpirun", "srun")


def check_walltime(value: str) -> str:
    if not re.fullmatch(r"\d{1,4}:[0-5]\d:[0-5]\d", value):
        raise ValueError(f"--time {value!r}: expected HH:MM:SS (hours 0-9999, minutes and seconds 00-59), "
                         "e.g. 12:00:00")
    return value


def job_script(case_file, out, np_: int, scheduler: str, walltime: str, resume: bool = False,
               sets=(), job_name: str | None = None, partition: str | None = None, account: str | None = None,
               launcher: str = "mpirun", python: str | None = None) -> str:
    """The text of the job script (see the module)."""
    if scheduler not in SCHEDULERS:
        raise ValueError(f"--scheduler {scheduler!r}: allowed {', '.join(SCHEDULERS)}")
    if launcher not in LAUNCHERS:
        raise ValueError(f"--launcher {launcher!r}: allowed {', '.join(LAUNCHERS)}")
    if not 1 <= int(np_) <= 100000:
        raise ValueError(f"--np {np_}: must be between 1 and 100000")
    check_walltime(walltime)
    case_file, out = Path(case_file).resolve(), Path(out).resolve()
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", job_name or f"lmpsed_{case_file.stem}")[:64]
    py = python or sys.executable
    q = shlex.quote
    if scheduler == "slurm":
        head = [f"#SBATCH --job-name={name}", f"#SBATCH --ntasks={np_}", f"#SBATCH --time={walltime}",
                f"#SBATCH --output={out}/job-%j.log",
                "#SBATCH --signal=TERM@300          # 5 min before the limit: checkpoint and stop"]
        head += [f"#SBATCH --partition={partition}"] if partition else []
        head += [f"#SBATCH --account={account}"] if account else []
    else:
        h, m, s = walltime.split(":")
        head = [f"#PBS -N {name}", f"#PBS -l select={np_}:ncpus=1:mpiprocs=1",
                f"#PBS -l walltime={int(h):02d}:{m}:{s}", f"#PBS -o {out}/job.log", "#PBS -j oe"]
        head += [f"#PBS -q {partition}"] if partition else []
        head += [f"#PBS -A {account}"] if account else []
    launch = (f'"$(dirname "$LMPSED_PYTHON")/mpirun" -np {np_}' if launcher == "mpirun" else f"srun -n {np_}")
    run = " ".join([launch, '"$LMPSED_PYTHON"', "-m lmpsed run", q(str(case_file)), '--out "$RUN_DIR"', "--quiet",
                    *[f"--set {q(s)}" for s in sets]])
    resume_cmd = " ".join([launch, '"$LMPSED_PYTHON"', '-m lmpsed resume "$RUN_DIR"', "--quiet"])
    body = [
        "set -euo pipefail",
        f"# the Python where lmpsed is installed (pip install lmpsed / pip install -e .): override with LMPSED_PYTHON",
        f"LMPSED_PYTHON=${{LMPSED_PYTHON:-{q(py)}}}",
        f"RUN_DIR={q(str(out))}",
        'DECK="$RUN_DIR/in.lmpsed"',
        'test -f "$DECK" || { echo "lmpsed job: no deck $DECK (write it with lmpsed batch)" >&2; exit 2; }',
        "export LMPSED_INNER=1 OMP_NUM_THREADS=1   # every rank runs lmpsed itself; one thread per rank",
        'cd "$RUN_DIR"',
    ]
    if resume:
        body += ['if [ -d "$RUN_DIR/checkpoint" ] && [ -f "$RUN_DIR/results.json" ]; then',
                 f"  {resume_cmd}", "else", f"  {run}", "fi"]
    else:
        body += [run]
    body += ['echo "lmpsed job: done, results in $RUN_DIR/results.json"']
    comment = [f"# lmpsed {('resumable ' if resume else '')}job: case {case_file}, {np_} ranks, deck {out}/in.lmpsed",
               "# submit: " + ("sbatch" if scheduler == "slurm" else "qsub") + f" {out}/job.{scheduler}"]
    return "\n".join(["#!/bin/bash", *head, *comment, *body]) + "\n"


def write_job(case_file, out, np_: int, scheduler: str, walltime: str, resume: bool = False, sets=(),
              **kw) -> tuple[Path, Path]:
    """Validate the case, write its deck into ``out`` and the job script; (script path, deck path)."""
    from .runner import prepare
    from .scenario import load_case

    script = job_script(case_file, out, np_, scheduler, walltime, resume, sets, **kw)   # checks the options first
    case = load_case(case_file, list(sets))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    prepare(case, out, source=str(case_file))
    path = out / f"job.{scheduler}"
    path.write_text(script)
    path.chmod(0o755)
    return path, out / "in.lmpsed"
