"""How far can one settling run be trusted? The same case released at N positions across one particle spacing.

    .venv/bin/python benchmarks/settling_ensemble.py cases/settling/AA.toml [--members 4] [--jobs 2]
        [--set key=value ...] [--out DIR]

A single run's terminal velocity depends on the particle arrangement the body meets on its way down (the path is
chaotic: the same AA file gave 0.504, 0.523 and 0.546 m/s on three days after round-off changes, more than each
run's steady-window uncertainty). This runs the case ``--members`` times with the release point shifted sideways
by k ds / N (k = 0 .. N-1; at most one spacing, 2-17 % of the wall gap, so the wall factor is unchanged to
< 0.1 %), each with ``lmpsed run`` and its own analysis, and reports the members' terminal velocities, their
mean, sample standard deviation, the standard error of the mean and a 95 % Student-t interval, against the
target. Extra ``--set`` overrides go to every member. Writes DIR/ensemble.json and DIR/ensemble.md
(DIR default runs/benchmarks/settling_ensemble/<case name>).

The runs are the points of a sweep over the release point (``lmpsed.sweep.run_point``: a member that finished is
not run again, an interrupted one is resumed), the same as
``lmpsed sweep CASE --grid "grains.0.center=[x0, y0],[x0 + ds/N, y0],..."`` plus the ensemble statistics.
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lmpsed.scenario import load_case  # noqa: E402
from lmpsed.experiments.settling import ensemble_offsets, ensemble_summary  # noqa: E402
from lmpsed.sweep import run_point  # noqa: E402

def member_row(out: Path, offset: float, action: dict) -> dict:
    res = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() else {}
    m = res.get("metrics", {})
    return {"offset": offset, "dir": str(out), "status": res.get("status", action["status"]),
            "terminal_velocity": m.get("terminal_velocity"), "uncertainty": m.get("terminal_velocity_uncertainty"),
            "steady": m.get("steady"), "steady_window": m.get("steady_window"),
            "target": m.get("terminal_velocity_target"), "wall_time_s": res.get("wall_time_s"),
            "action": action["action"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path)
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    if args.members < 2:
        ap.error("--members must be >= 2 (a spread needs two runs)")
    case = load_case(args.case)
    if case.analysis.kind != "settling" or len(case.grains) != 1:
        ap.error(f"{args.case}: needs a settling case with one grain")
    out = args.out or ROOT / "runs/benchmarks/settling_ensemble" / case.case.name
    out.mkdir(parents=True, exist_ok=True)
    offsets = ensemble_offsets(case.fluid.spacing, args.members)
    center = case.grains[0].center
    points = [{"grains.0.center": [center[0] + o] + list(center[1:])} for o in offsets]

    def member(k):   # one point of a sweep over the release point (a finished member is not run again)
        folder = out / f"member{k:02d}"
        return member_row(folder, offsets[k], run_point(args.case, folder, points[k], args.sets))
    with ThreadPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(member, range(len(offsets))))
    ok = [r for r in rows if r["terminal_velocity"] is not None and r["steady"]]
    target = next((r["target"] for r in rows if r["target"]), None)
    summ = ensemble_summary([r["terminal_velocity"] for r in ok], target) if len(ok) >= 2 and target else None
    (out / "ensemble.json").write_text(json.dumps({"case": str(args.case), "sets": args.sets, "members": rows,
                                                   "summary": summ}, indent=1))
    f = lambda x, fmt: "–" if x is None else format(x, fmt)
    lines = [f"Ensemble of `{args.case}` ({args.members} release points across ds = {case.fluid.spacing:g} m"
             + (f"; {' '.join(args.sets)}" if args.sets else "") + ")", "",
             "| member | offset [m] | w_s [m/s] | ± | steady | steady window [s] | wall time [s] |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for i, r in enumerate(rows):
        win = r["steady_window"]
        lines.append(f"| {i} | {r['offset']:.5f} | {f(r['terminal_velocity'], '.3f')} | {f(r['uncertainty'], '.3f')} "
                     f"| {r['steady']} | {'–' if not win else f'[{win[0]:.2f}, {win[1]:.2f}]'} | "
                     f"{f(r['wall_time_s'], '.0f')} |")
    if summ:
        lines += ["", f"Steady members: {summ['n']} of {len(rows)}. Mean {summ['mean']:.4f} m/s, sample std "
                      f"{summ['std']:.4f}, standard error {summ['standard_error']:.4f}, 95 % interval "
                      f"[{summ['ci95'][0]:.4f}, {summ['ci95'][1]:.4f}] m/s; target {target:.4f} m/s: error of the mean "
                      f"{100 * summ['relative_error_of_mean']:+.1f} % (95 %: {100 * summ['relative_error_ci95'][0]:+.1f} "
                      f"to {100 * summ['relative_error_ci95'][1]:+.1f} %)."]
    else:
        lines += ["", f"Fewer than two steady members ({len(ok)} of {len(rows)}): no ensemble statistics."]
    (out / "ensemble.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if summ else 1


if __name__ == "__main__":
    sys.exit(main())
