"""Buoyancy runs after calibration (Vetsch 2012 section 5.2) and the case-A speed benchmark.

    .venv/bin/python benchmarks/buoyancy_runs.py [--runs runs/buoyancy] [--what rule bc] [--np 1]

* ``rule``: every case-A configuration with the transferred rule psi_eq(ds, dim) (median of the calibrated
  values over the densities, ``lmpsed.experiments.buoyancy.tables.transferred_rule``) into RUNS/rule/<name>; writes
  RUNS/rule.json and RUNS/speed_caseA_2d.json with the total wall time of all case-A 2D runs (issue 6: < 10 min
  on 2 cores).
* ``bc``: cases B and C with the rule's psi_eq for their (ds, dim) (section 5.2.3: the case-A values are used)
  into RUNS/plain/<name>.
* ``boundary``: every configuration (A, B, C) with ``coupling.method = "boundary_particles"`` (no force-law
  parameter, nothing calibrated) into RUNS/boundary/<name>.
Then ``lmpsed report buoyancy --runs RUNS``.
"""
import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from lmpsed.experiments import buoyancy as B  # noqa: E402
from lmpsed.experiments.buoyancy.report import transferred_rule  # noqa: E402

LMPSED = str(Path(sys.executable).parent / "lmpsed")


def run(case_file, out, psi, np_, extra=()):
    cmd = [LMPSED, "run", str(case_file), "--out", str(out), "--quiet", "--np", str(np_), *extra]
    if psi is not None:
        cmd += ["--set", f"coupling.psi_eq={psi!r}"]
    t0 = time.perf_counter()
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    return rc, time.perf_counter() - t0


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", default="runs/buoyancy")
    p.add_argument("--what", nargs="*", default=["rule", "bc"])
    p.add_argument("--only", default="", help="name prefix")
    p.add_argument("--np", type=int, default=1)
    a = p.parse_args()
    runs = Path(a.runs)
    rule = transferred_rule(runs)
    (runs / "rule.json").write_text(json.dumps(rule, indent=2) + "\n")
    print("rule:", {k: v["psi_eq"] for k, v in rule.items()}, flush=True)
    total2d, times = 0.0, {}
    for c in B.configurations():
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        key = f"{c['dim']}d_ds{c['ds']:g}"
        psi = rule.get(key, {}).get("psi_eq")
        if not name.startswith(a.only):
            continue
        if "boundary" in a.what:
            out = runs / "boundary" / name
            rc, wall = run(B.case_path(c["case"], c["dim"], c["rho_s"], c["ds"]), out, None, a.np,
                           ["--set", "coupling.method=boundary_particles"])
            res = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() else {}
            m = res.get("metrics", {})
            print(f"{name}: boundary particles rc = {rc} error = {m.get('error_pct')} ratio = {m.get('ratio')} "
                  f"({wall:.1f} s)", flush=True)
        if c["case"] == "A" and "rule" in a.what and psi is not None:
            out = runs / "rule" / name
        elif c["case"] != "A" and "bc" in a.what:
            out = runs / "plain" / name
        else:
            continue
        rc, wall = run(B.case_path(c["case"], c["dim"], c["rho_s"], c["ds"]), out, psi, a.np)
        m = json.loads((out / "results.json").read_text()).get("metrics", {}) if (out / "results.json").exists() else {}
        print(f"{name}: psi_eq = {psi} rc = {rc} error = {m.get('error_pct')} ratio = {m.get('ratio')} "
              f"({wall:.1f} s)", flush=True)
        times[name] = wall
        if c["case"] == "A" and c["dim"] == 2:
            total2d += wall
    if "rule" in a.what and not a.only:
        (runs / "speed_caseA_2d.json").write_text(json.dumps(
            {"total_wall_time_s": total2d, "limit_s": 600, "np": a.np, "runs": times}, indent=2) + "\n")
        print(f"all case-A 2D runs: {total2d:.0f} s (limit 600 s)", flush=True)


if __name__ == "__main__":
    main()
