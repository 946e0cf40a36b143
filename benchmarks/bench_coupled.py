"""The project's coupled configurations against plain ``sph/taitwater`` on the same particles, and the 2-rank
parallel efficiency of a free-surface case, in one command.

    python benchmarks/bench_coupled.py [--repeat 5] [--parallel-repeat 2] [--only WORD ...] [--set KEY=VALUE ...]
                                       [--steps N] [--chunks K] [--json]

Each configuration is a case (a case file of the project, or the bed of ``bench_builder``'s kind): its deck is
written by lmpsed, run through every stage's set-up (a grain held at first is released), and ``steps`` time
steps are timed (``run N pre no post no`` after a short run-in). The baseline reads the same data file and runs
plain ``sph/taitwater`` on every pair (one ``pair_coeff * *``, the case's density, sound speed and support;
wall-wall pairs included, as LAMMPS' examples do, where the configurations exclude them), ``fix sph`` on the
water, ``fix sph/stationary`` on the boundary particles and on a resolved grain's surface particles, the DEM
grains out of its pair loop and not integrated (they are no SPH particles), gravity, the same time step, skin
and start-up balance. A second, stricter baseline adds the configuration's own pair exclusions to it (the
wall-wall pairs: ``ratio_to_plain_excluded``). All run side by side in one process (three LAMMPS instances
started from the data file in each of ``--repeat`` rounds), their ``steps`` steps one after the other (the order
reverses from round to round; the set-up that every ``run`` computes is timed apart and taken off; with
``--chunks K`` the steps run in K pieces, the three taking turns piece by piece; see ``time_side_by_side``), so
that a shared machine's load falls on all alike: ratio = the median over the rounds of (configuration's time per
step / the baseline's in the same round); ``s_per_step`` and ``plain_s_per_step`` are the fastest rounds. One
rank. ``--set`` changes the chosen configurations' case fields as ``lmpsed run --set`` does (e.g. ``fluid.spacing=0.01``: AA3D_shift's
model on fewer particles), ``--steps`` their timed steps.

Parallel efficiency: the 2D dam break (``cases/dambreak/dambreak_2d.toml`` at ``fluid.spacing`` = 0.001 m,
35,000 particles), a 3D dam break (the same fluid model, column 0.1 x 0.1 x 0.2 m in a 0.4 x 0.1 m tank,
ds = 4 mm) and the 3D settling tank of AA3D_shift (201,568 particles, a free surface at the top), each
run with the deck as it is on 1 and on 2 ranks (``mpirun``, this script's ``--worker`` mode), timed after the
deck's dynamic balance has cut once (where it has one): E_2 = t_1 / (2 t_2) per step.

JSON (``--json``): ``{"configurations": {name: {"particles", "steps", "s_per_step", "plain_s_per_step",
"ratio_to_plain", "ratio_to_plain_excluded"}}, "ratio_to_plain": {name: ratio}, "parallel": {case: {"particles",
"s_per_step_1", "s_per_step_2", "efficiency"}}, "parallel_efficiency_2": {case: E_2}, "cpu": ..., "cores": ...}``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _bed_case() -> dict:
    """A bed of 2,000 grains (a fixed base and a mobile layer, d = 0.01 m) under 0.1 m of water, MLJ coupling,
    the fluid model of the bed-load cases (Morris viscosity, Fourtakas density diffusion), ds = d/2."""
    from bench_builder import case_data

    c = case_data(0.005)
    L, W = 0.4, 0.25
    c["case"]["name"] = "bench_bed_2000"
    c["domain"] = {"lo": [0.0, 0.0, -0.01], "hi": [L, W, 0.16], "periodic": [True, True, False]}
    c["fluid"].update(viscosity="morris", dynamic_viscosity=1e-3, density_diffusion=0.1,
                      density_diffusion_variant="fourtakas",
                      blocks=[{"lo": [0.0, 0.0, 0.0], "hi": [L, W, 0.1], "surface": 0.1}])
    c["walls"][0]["water_column"] = 0.1
    for g, (z0, z1) in zip(c["grains"], [(0.0, 0.01), (0.01, 0.02)]):
        g.update(lo=[0.0, 0.0, z0], hi=[L, W, z1])
    c["coupling"].update(d_w0_over_h=1.0 / 3.0, friction=0.1, friction_slope=0.1)
    c["run"] = {"time": 1.0, "cfl": 0.0625}
    return c


def _dambreak_3d() -> dict:
    """A 3D dam break: a water column 0.1 x 0.1 x 0.2 m in the corner of a tank 0.4 x 0.1 m (walls: 3 layers of
    fixed particles), ds = 4 mm, the fluid model of ``cases/dambreak/dambreak_2d.toml``."""
    import tomllib

    c = tomllib.loads((ROOT / "cases/dambreak/dambreak_2d.toml").read_text())
    ds, w = 0.004, 0.012
    c["case"].update(name="bench_dambreak_3d", dimension=3, description="3D dam break (benchmark)")
    c["domain"] = {"lo": [-0.02, -0.02, -0.02], "hi": [0.42, 0.12, 0.32]}
    c["fluid"]["spacing"] = ds
    c["fluid"]["blocks"] = [{"lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.1, 0.2], "hydrostatic": True}]
    boxes = [([-w, -w, -w], [0.4 + w, 0.1 + w, 0.0]),            # bottom, spanning the corners
             ([-w, -w, 0.0], [0.0, 0.1 + w, 0.3]), ([0.4, -w, 0.0], [0.4 + w, 0.1 + w, 0.3]),   # x walls
             ([0.0, -w, 0.0], [0.4, 0.0, 0.3]), ([0.0, 0.1, 0.0], [0.4, 0.1 + w, 0.3])]          # y walls
    c["walls"] = [{"kind": "particles", "region": {"style": "block", "lo": lo, "hi": hi}} for lo, hi in boxes]
    return c


CONFIGS = {
    "AA3D_shift: fluid model + moving boundary-particle sphere": ("cases/settling/AA3D_shift.toml", [], 12),
    "MLJ bed of 2,000 grains under water": (_bed_case, [], 20),
    # the open-channel model at 4x the files' resolution (at ds = 0.01 m, 560 particles, per-step overheads rule)
    "periodic_A at ds/4: periodic flume, drive, fixed-sphere bed": ("cases/channel/periodic_A_mlj.toml",
                                                                     ["fluid.spacing=0.0025"], 200),
    "stream_2d at ds/4: inlet buffer and sink": ("cases/channel/stream_2d.toml", ["fluid.spacing=0.0025"], 200),
}
PARALLEL = {
    "dam break 2D": ("cases/dambreak/dambreak_2d.toml", ["fluid.spacing=0.001"], 300),
    "dam break 3D": (_dambreak_3d, [], 40),
    "AA3D_shift 3D tank": ("cases/settling/AA3D_shift.toml", [], 12),
}


def _case(spec, overrides):
    from lmpsed.scenario import case_from_dict, load_case

    if callable(spec):
        from lmpsed.scenario import apply_overrides
        return case_from_dict(apply_overrides(spec(), overrides))
    return load_case(ROOT / spec, overrides)


def _write(spec, overrides, folder: Path):
    from lmpsed.runner import prepare

    case = _case(spec, overrides)
    system, deck = prepare(case, folder, source=str(spec) if not callable(spec) else "bench_coupled")
    return case, system, deck


def _timed(e, steps: int) -> float:
    e.command("run 3")
    t0 = time.perf_counter()
    e.command(f"run {steps} pre no post no")
    return (time.perf_counter() - t0) / steps


def start_model(e, folder: Path, deck, plugin: str | None = None) -> None:
    """The configuration's deck in engine ``e``, every stage's set-up (a held grain released) a step each;
    ``plugin``: the path of another build of the plugin to load instead of the deck's."""
    setup = deck.setup_in(folder)
    if plugin:
        setup = re.sub(r"plugin load\s+\S+", f"plugin load {Path(plugin).resolve()}", setup)
    e.commands(setup)
    for st in deck.stages:
        e.commands(deck.stage_commands_in(st, folder))
        e.command("run 1")


def time_model(folder: Path, deck, steps: int, balanced: bool = False) -> float:
    """Time per step of the deck in ``folder``; ``balanced``: after the dynamic balance's first re-cut (the
    deck's ``fix balance``, if it has one, acts every BALANCE_EVERY steps)."""
    from lmpsed.deck import BALANCE_EVERY
    from lmpsed.engine import Engine

    with Engine(plugin=False) as e:
        start_model(e, folder, deck)
        if balanced and "fix             balance" in deck.setup:
            e.command(f"run {BALANCE_EVERY + 10}")
        return _timed(e, steps)


def plain_deck(folder: Path, deck, system) -> str:
    """Plain sph/taitwater on the particles of ``folder``'s data file (module docstring)."""
    der = system.derived
    keep = [ln for ln in deck.setup.splitlines()
            if re.match(r"(units|dimension|boundary|atom_style|atom_modify|comm_modify|newton|mass|balance) ", ln)]
    g = der["gravity_vector"]
    gm = sum(c * c for c in g) ** 0.5
    lines = [ln for ln in keep if not ln.startswith("balance")]
    lines.insert(len([ln for ln in keep if not ln.startswith(("mass", "balance"))]),
                 f"read_data {folder.resolve() / 'particles.data'}")
    # DEM grains are no SPH particles: out of plain's pair loop and not integrated; a resolved grain's surface
    # particles held like the walls (moving as SPH fluid they would feel the grain atom's mass and blow up)
    groups = {ln.split()[1]: ln for ln in deck.setup.splitlines()
              if ln.startswith(("group grains ", "group grain_surface "))}
    lines += ["group boundary type 2", *groups.values()]
    held = "boundary"
    if "grain_surface" in groups:
        held = "held"
        lines.append("group held union boundary grain_surface")
    lines.append(f"group moving subtract all {held}" + (" grains" if "grains" in groups else ""))
    lines += ["pair_style sph/taitwater",
              f"pair_coeff * * {der['rest_density']:.10g} {der['sound_speed']:.10g} {der['lammps_alpha']:.10g} "
              f"{der['kernel_support']:.10g}",
              f"neighbor {0.3 * der['spacing']:.6g} bin", "neigh_modify every 1 delay 0 check yes"]
    lines += [ln for ln in keep if ln.startswith("balance")]
    if "grains" in groups:
        lines.append("neigh_modify exclude group grains all")
    lines += [f"timestep {deck.dt:.10g}", "fix integrate moving sph",
              f"fix wall {held} sph/stationary"]
    if gm > 0:
        lines.append(f"fix gravity moving gravity {gm:.10g} vector {g[0] / gm:.10g} {g[1] / gm:.10g} {g[2] / gm:.10g}")
    lines += ["thermo 1000000", "thermo_modify lost ignore"]
    if system.dimension == 2:
        lines.append("fix plane all enforce2d")
    return "\n".join(lines)


def time_side_by_side(folder: Path, deck, system, steps: int, rounds: int, chunks: int = 1) -> dict:
    """The configuration and its two plain baselines in one process (module docstring). Each round starts all from
    the data file (plain ``sph/taitwater`` is not the same fluid: its water disorders and slows down as it runs,
    so it is timed over the first steps only) and times, for each, ``run 0`` and ``run steps`` (both ``pre no
    post no``): every ``run`` computes the forces once more in its set-up, where the configuration's fixes also
    check their sums, so the time per step is (t(run steps) - t(run 0)) / steps. ``chunks`` > 1: the steps in
    that many pieces, the three taking turns piece by piece (a machine whose speed changes within seconds then
    slows all three alike). Per round the time per step of each, and the median over the rounds of their ratio."""
    import statistics

    from lmpsed.engine import Engine

    def seconds(e, n: int) -> float:
        t0 = time.perf_counter()
        e.command("run 0 pre no post no")
        t1 = time.perf_counter()
        e.command(f"run {n} pre no post no")
        t2 = time.perf_counter()
        return (t2 - t1) - (t1 - t0)

    pieces = [steps // chunks + (1 if k < steps % chunks else 0) for k in range(chunks)]

    # the stricter baseline: plain with the configuration's own pair exclusions (wall-wall pairs, which plain
    # computes for nothing)
    exclusions = [ln for ln in deck.setup.splitlines() if re.match(r"neigh_modify\s+exclude ", ln)]
    tm, tp, tx = [], [], []
    for r in range(rounds):
        # the baselines need no plugin style; one instance loads it (LAMMPS keeps one list of loaded plugins)
        with Engine(plugin=False) as model, Engine(plugin=False) as plain, Engine(plugin=False) as strict:
            start_model(model, folder, deck)
            plain.commands(plain_deck(folder, deck, system))
            strict.commands("\n".join([plain_deck(folder, deck, system)] + exclusions))
            for e in (model, plain, strict):
                e.command("run 3")
            order = [(model, tm), (plain, tp), (strict, tx)]
            total = {id(e): 0.0 for e, _ in order}
            for k, n in enumerate(pieces):
                for e, _ in (order if (r + k) % 2 == 0 else order[::-1]):     # which goes first alternates
                    total[id(e)] += seconds(e, n)
            for e, times in order:
                times.append(total[id(e)] / steps)
    ratios = [a / b for a, b in zip(tm, tp)]
    strict_ratios = [a / b for a, b in zip(tm, tx)]
    return {"s_per_step": min(tm), "plain_s_per_step": min(tp), "ratio_to_plain": statistics.median(ratios),
            "round_ratios": [round(x, 4) for x in ratios],
            "plain_excluded_s_per_step": min(tx), "ratio_to_plain_excluded": statistics.median(strict_ratios)}


def worker(name: str, steps: int, out: str) -> None:
    """Under mpirun: time PARALLEL[name]'s deck on this many ranks (rank 0 writes ``out``)."""
    from lmpsed.engine import is_root, world

    spec, overrides, _ = PARALLEL[name]
    tmp = world().bcast(tempfile.mkdtemp(prefix="bench_coupled_") if is_root() else None, root=0)
    case, system, deck = _write(spec, overrides, Path(tmp))
    t = time_model(Path(tmp), deck, steps, balanced=True)
    if is_root():
        Path(out).write_text(json.dumps({"s_per_step": t, "particles": system.counts["total"],
                                         "ranks": world().Get_size()}))


def parallel(name: str, repeat: int) -> dict:
    from lmpsed._mpi import mpi_bin

    _, _, steps = PARALLEL[name]
    best = {}
    for _ in range(repeat):
        for np_ in (1, 2):
            with tempfile.NamedTemporaryFile(suffix=".json") as f:
                subprocess.run([mpi_bin("mpirun"), "-np", str(np_), sys.executable, __file__, "--worker", name,
                                "--steps", str(steps), "--out", f.name], check=True, cwd=ROOT)
                r = json.loads(Path(f.name).read_text())
            best[np_] = min(best.get(np_, float("inf")), r["s_per_step"])
            n = r["particles"]
    return {"particles": n, "steps": steps, "s_per_step_1": best[1], "s_per_step_2": best[2],
            "efficiency": best[1] / (2.0 * best[2])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="rounds of configuration and baseline side by side")
    ap.add_argument("--only", nargs="+", default=None, help="configurations whose name contains one of these words")
    ap.add_argument("--no-parallel", action="store_true", help="skip the 2-rank efficiency")
    ap.add_argument("--parallel-repeat", type=int, default=2, help="runs of each rank count (the fastest counts)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE", help="case fields of the configurations")
    ap.add_argument("--steps", type=int, help="timed steps per configuration (default: each one's own)")
    ap.add_argument("--chunks", type=int, default=1,
                    help="the timed steps in this many pieces, configuration and baselines taking turns")
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.chunks < 1:
        ap.error(f"--chunks {args.chunks}: must be >= 1")
    if args.worker:
        worker(args.worker, args.steps, args.out)
        return
    configs = {k: v for k, v in CONFIGS.items() if not args.only or any(w in k for w in args.only)}
    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        prepared = {}
        for i, (name, (spec, ov, steps)) in enumerate(configs.items()):
            folder = Path(tmp) / f"c{i}"
            _, system, deck = _write(spec, [*ov, *args.set], folder)
            steps = args.steps or steps
            if args.chunks > steps:
                ap.error(f"--chunks {args.chunks} is more than the {steps} timed steps of {name!r}")
            prepared[name] = (folder, system, deck, steps)
            res[name] = {"particles": system.counts["total"], "steps": steps,
                         **time_side_by_side(folder, deck, system, steps, args.repeat, args.chunks)}
    par = {} if args.no_parallel else {name: parallel(name, args.parallel_repeat) for name in PARALLEL}
    out = {"configurations": res, "ratio_to_plain": {k: round(v["ratio_to_plain"], 3) for k, v in res.items()},
           "parallel": par, "parallel_efficiency_2": {k: round(v["efficiency"], 3) for k, v in par.items()},
           "cpu": platform.processor() or platform.machine(), "cores": os.cpu_count()}
    if args.json:
        print(json.dumps(out, indent=1))
        return
    print(f"{'configuration':58s} {'particles':>9s} {'s/step':>9s} {'plain':>9s} {'ratio':>6s} {'excl.':>6s}")
    for name, r in res.items():
        print(f"{name:58s} {r['particles']:9d} {r['s_per_step']:9.4f} {r['plain_s_per_step']:9.4f} "
              f"{r['ratio_to_plain']:6.2f} {r['ratio_to_plain_excluded']:6.2f}")
    for name, r in par.items():
        print(f"2-rank efficiency, {name} ({r['particles']} particles): 1 rank {r['s_per_step_1']:.4f} s/step, "
              f"2 ranks {r['s_per_step_2']:.4f} s/step, E_2 = {r['efficiency']:.2f}")


if __name__ == "__main__":
    main()
