"""Buoyancy report (thesis section 5.2): our load-cell errors, calibrated psi_eq and wall times beside Tab. 5-4
and Tab. 5-5, as Markdown (``buoyancy_report.md``) and a figure (``buoyancy_report.png``).

Layout of the runs folder (written by ``benchmarks/buoyancy_calibrate.py`` and ``benchmarks/buoyancy_runs.py``):

* ``calibrate/<name>/calibration.json`` and ``calibrate/<name>/best/results.json``: per-configuration calibration
* ``rule/<name>/results.json``: case A with the transferred rule psi_eq(ds, dim) (``rule.json``)
* ``plain/<name>/results.json``: cases B and C (psi_eq of the rule, else the case file's value)
* ``boundary/<name>/results.json``: any case with ``coupling.method = "boundary_particles"`` (nothing calibrated)
* ``transfer/<dim>d_ds<ds>/transfer.json``: one psi_eq per (dim, ds) applied to every density with one load cell
  and body-fitted water, 20 s (``benchmarks/buoyancy_transfer.py``)
* ``settle*/settle.json``: the case files run for 20 s, the error in [5, 6] s against the last quarter
  (``benchmarks/buoyancy_settle.py``): is the calibrated reading settled?
* ``calibrate20/<name>/calibration.json``: calibrations on settled readings (20 s, window [15, 20] s,
  ``lmpsed calibrate --max-drift``)
* ``resolved/<name>/results.json``: ``cases/buoyancy/resolved/<name>.toml``, the boundary-particle coupling with
  nothing calibrated in the settled protocol (``benchmarks/buoyancy_resolved.py``)
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from .. import buoyancy as B


def _load(path: Path):
    return json.loads(path.read_text()) if path.exists() else None


def transferred_rule(runs: Path) -> dict:
    """psi_eq(ds, dim): the median of the calibrated values over the densities of each (dim, ds)."""
    import statistics

    vals: dict = {}
    for c in B.configurations():
        if c["case"] != "A":
            continue
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        cal = _load(runs / "calibrate" / name / "calibration.json")
        if cal and cal.get("calibrated_value") is not None and abs(cal.get("best_metric") or 99) <= 1.0:
            vals.setdefault(f"{c['dim']}d_ds{c['ds']:g}", []).append(cal["calibrated_value"])
    return {k: {"psi_eq": statistics.median(v), "from": v} for k, v in sorted(vals.items())}


def transfer_runs(runs: Path) -> dict:
    """{(dim, ds): transfer.json} of ``benchmarks/buoyancy_transfer.py`` (one load cell, body-fitted water)."""
    out = {}
    for f in sorted((runs / "transfer").glob("*/transfer.json")):
        t = json.loads(f.read_text())
        out[(int(t["dim"]), float(t["ds"]))] = t
    return out


def settle_runs(runs: Path) -> dict:
    """{configuration name: row of settle.json} (``benchmarks/buoyancy_settle.py``), any ``settle*`` folder."""
    out = {}
    for f in sorted(runs.glob("settle*/settle.json")):
        t = json.loads(f.read_text())
        for r in t["runs"]:
            if "error_last_quarter" in r:
                out[r["name"]] = {**r, "time": t["time"]}
    return out


SETTLED_DRIFT_PCT = 5.0     # |drift| across the window below which a reading counts as settled in the report


def _fmt(v, f="{:.3f}"):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f.format(v)


def collect(runs: Path) -> dict:
    thesis_a = {(int(r["dim"]), int(r["rho_s"]), r["ds"]): r for r in B.thesis_table("caseA")}
    thesis_bc = {(r["case"], int(r["dim"]), r["ds"]): r for r in B.thesis_table("caseBC")}
    rows_a, rows_bc = [], []
    transfer = transfer_runs(runs)
    settle = settle_runs(runs)
    for c in B.configurations():
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        bp = (_load(runs / "boundary" / name / "results.json") or {}).get("metrics", {})
        if c["case"] == "A":
            t = thesis_a.get((c["dim"], c["rho_s"], c["ds"]), {})
            cal = _load(runs / "calibrate" / name / "calibration.json") or {}
            best = _load(runs / "calibrate" / name / "best" / "results.json") or {}
            rule = _load(runs / "rule" / name / "results.json") or {}
            speed = _load(runs / "speed" / name / "results.json") or {}
            bm, rm, sm = best.get("metrics", {}), rule.get("metrics", {}), speed.get("metrics", {})
            rows_a.append({"name": name, **c, "thesis_psi": t.get("psi_eq"), "thesis_error": t.get("error_pct"),
                           "thesis_min": t.get("comp_time_min"), "psi": cal.get("calibrated_value"),
                           "error": bm.get("error_pct"), "drift": bm.get("load_cell_drift_pct"),
                           "F_gstar": bm.get("submerged_weight_exact"), "F_lc": bm.get("load_cell_force"),
                           "wall_s": sm.get("wall_time_s", bm.get("wall_time_s")), "trials": cal.get("n_trials"),
                           "case_psi": sm.get("psi_eq"), "case_error": sm.get("error_pct"),
                           "cal_wall_s": cal.get("total_wall_time_s"), "rule_psi": rm.get("psi_eq"),
                           "rule_error": rm.get("error_pct"), "rule_wall_s": rm.get("wall_time_s"),
                           "particles": (best.get("particles") or rule.get("particles") or {}).get("total"),
                           "bp_error": bp.get("error_pct"), "bp_wall_s": bp.get("wall_time_s")})
            tr = transfer.get((c["dim"], float(c["ds"])))
            tm = next((x for x in (tr or {}).get("runs", []) if float(x["rho_s"]) == float(c["rho_s"])), {})
            c20 = _load(runs / "calibrate20" / name / "calibration.json") or {}
            st = settle.get(name, {})
            rows_a[-1].update(settled_cal_psi=c20.get("calibrated_value"), settled_cal_error=c20.get("best_metric"),
                              settled_cal_trials=c20.get("n_trials"), settled_cal_max_drift=c20.get("max_drift"),
                              settle_psi=st.get("psi_eq"), settle_error=st.get("error_last_quarter"),
                              settle_drift=st.get("drift_last_quarter"),
                              one_cell_psi=(tr or {}).get("psi_eq"), one_cell_error=tm.get("error_pct"),
                              one_cell_drift=tm.get("load_cell_drift_pct"), one_cell_wall_s=tm.get("wall_time_s"))
        else:
            t = thesis_bc.get((c["case"], c["dim"], c["ds"]), {})
            res = _load(runs / "plain" / name / "results.json") or {}
            m = res.get("metrics", {})
            rows_bc.append({"name": name, **c, "thesis_ratio": t.get("ratio"), "thesis_min": t.get("comp_time_min"),
                            "ratio": m.get("ratio"), "dry": m.get("ratio_dry_below"),
                            "dry_eq": m.get("ratio_dry_below_equator"), "psi": m.get("psi_eq"),
                            "F_lc": m.get("load_cell_force"), "drift": m.get("load_cell_drift_pct"),
                            "disp": m.get("sphere_displacement_after_release"), "wall_s": m.get("wall_time_s"),
                            "status": res.get("status"), "bp_ratio": bp.get("ratio"),
                            "bp_wall_s": bp.get("wall_time_s")})
    trials = {}
    for r in rows_a:
        cal = _load(runs / "calibrate" / r["name"] / "calibration.json")
        if cal:
            trials[r["name"]] = cal["trials"]
    resolved = []
    for c in B.resolved_configurations():
        name = B.case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        res = _load(runs / "resolved" / name / "results.json") or {}
        m = res.get("metrics") or {}
        if m:
            resolved.append({"name": name, **c, "status": res.get("status"), "nprocs": res.get("nprocs"),
                             "particles": (res.get("particles") or {}).get("total"),
                             **{k: m.get(k) for k in RESOLVED_METRICS}})
    return {"A": rows_a, "BC": rows_bc, "resolved": resolved, "rule": transferred_rule(runs), "trials": trials,
            "transfer": [t for _, t in sorted(transfer.items())],
            "speed": _load(runs / "speed" / "speed.json")}


RESOLVED_METRICS = ("submerged_weight_exact", "load_cell_force", "error_pct", "error_pct_compressed", "delta_F",
                    "ratio", "ratio_dry_below", "load_cell_force_std", "load_cell_drift_pct",
                    "fluid_potential_energy_drift", "wall_time_s", "averaging_window")


def _exact_ratio(r: dict) -> float:
    """F_lc / F_g* when buoyancy is exact: 1 with fluid all around (case C, 3D B: its pocket is open through the
    cusps); 2D B's pocket between three touching circles is closed, so no fluid below the contacts."""
    return r["ratio_dry_below"] if r["case"] == "B" and r["dim"] == 2 and r.get("ratio_dry_below") else 1.0


def resolved_markdown(rows: list) -> list[str]:
    """The resolved coupling's section: every run of ``resolved/``, and how many meet the bounds of issue 26
    (case A within 1 % at ds <= 0.005 in 2D, within 2 % in 3D at ds = 0.005; B and C: ratio within 2 % of 1)."""
    if not rows:
        return []
    L = ["", "## Resolved coupling: boundary particles, nothing calibrated, settled (cases/buoyancy/resolved/)", "",
         "The sphere's surface of SPH boundary particles moving with it as one rigid body (no force-law parameter), "
         "delta-SPH (Fourtakas, delta = 0.1, global limiter), 20 s simulated, load cell averaged over [15, 20] s. "
         "error: against F_g* = (rho_s - rho_f) g V with rho_f = 998.21; 'compressed': against the exact submerged "
         "weight in the model's weakly compressible water (Tait density at the sphere's depth, 0.25 % above rho_f "
         "at c_s = 14 m/s). dF = F_lc - F_g* [N/m in 2D, N in 3D]; std and drift in the window (drift in % of "
         "F_g*); dPE: the still water's potential energy change across the window [J/m, J] (a creeping level).", "",
         "| case | dim | rho_s | ds [m] | D/ds | particles | F_g* | F_lc | error % | error % compressed | dF | "
         "std | drift % | dPE | ratio | dry-below ratio | ranks | wall [s] |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append(f"| {r['case']} | {r['dim']} | {r['rho_s']} | {r['ds']:g} | {0.03 / r['ds']:.0f} | "
                 f"{_fmt(r['particles'], '{}')} | {_fmt(r['submerged_weight_exact'], '{:+.4f}')} | "
                 f"{_fmt(r['load_cell_force'], '{:+.4f}')} | {_fmt(r['error_pct'], '{:+.2f}')} | "
                 f"{_fmt(r['error_pct_compressed'], '{:+.2f}')} | {_fmt(r['delta_F'], '{:+.4f}')} | "
                 f"{_fmt(r['load_cell_force_std'], '{:.4f}')} | {_fmt(r['load_cell_drift_pct'], '{:+.2f}')} | "
                 f"{_fmt(r['fluid_potential_energy_drift'], '{:+.4f}')} | {_fmt(r['ratio'], '{:.3f}')} | "
                 f"{_fmt(r['ratio_dry_below'], '{:.3f}')} | {_fmt(r['nprocs'], '{}')} | "
                 f"{_fmt(r['wall_time_s'], '{:.0f}')} |")
    a2 = [r for r in rows if r["case"] == "A" and r["dim"] == 2 and r["ds"] <= 0.005 and r["error_pct"] is not None]
    a3 = [r for r in rows if r["case"] == "A" and r["dim"] == 3 and r["ds"] == 0.005 and r["error_pct"] is not None]
    bc = [r for r in rows if r["case"] != "A" and r["ratio"] is not None]
    L += ["", f"Case A 2D at ds <= 0.005: {sum(abs(r['error_pct']) <= 1 for r in a2)} of {len(a2)} run within 1 % "
              f"(bound of issue 26), {sum(abs(r['error_pct']) <= 2 for r in a2)} within 2 %; against the compressed "
              f"water's weight {sum(abs(r['error_pct_compressed']) <= 1 for r in a2)} within 1 %. "
              f"3D at ds = 0.005: {sum(abs(r['error_pct']) <= 2 for r in a3)} of {len(a3)} run within 2 %. "
              f"B and C: {sum(abs(r['ratio'] / _exact_ratio(r) - 1) <= 0.02 for r in bc)} of {len(bc)} run within "
              "2 % of their exact ratio (C and 3D B: 1, fluid all around; 2D B: the closed pocket below the "
              "contacts dry, 'dry-below ratio')."]
    return L


def markdown(data: dict) -> str:
    L = ["# Buoyancy (Vetsch 2012, section 5.2): lmpsed beside Tab. 5-4 and Tab. 5-5", "",
         "error = 100 (F_lc - F_g*) / |F_g*| (negative = lighter than). Ours: load cell averaged over the last "
         "second of the free period (case A: [5, 6] s; B/C: [3, 4] s); drift = change of a linear fit across "
         "that window in % of F_g*. Thesis times: single core Xeon X5680 (PASIMODO), 2 s (A) / 4 s (B, C) "
         "simulated; ours: one run, 1 rank of a shared 2-core machine, 6 s (A) / 4 s (B, C) simulated.", "",
         "## Case A (Tab. 5-4)", "",
         "| dim | rho_s | ds [m] | particles | thesis psi_eq | thesis error % | ours psi_eq (calibrated) | ours error % "
         "| drift % | trials | rule psi_eq | error % with rule | case-file psi_eq | error % (speed run) "
         "| thesis time [min] | our time per run [s] | boundary particles error % | its time [s] "
         "| one-cell rule psi_eq | error % with it (20 s) | its drift % "
         "| psi_eq run 20 s | error % in [15, 20] s | its drift % "
         "| psi_eq calibrated on settled readings (20 s) | its error % | its trials |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in data["A"]:
        L.append(f"| {r['dim']} | {r['rho_s']} | {r['ds']:g} | {_fmt(r['particles'], '{}')} | "
                 f"{_fmt(r['thesis_psi'])} | {_fmt(r['thesis_error'], '{:+.2f}')} | {_fmt(r['psi'], '{:.4f}')} | "
                 f"{_fmt(r['error'], '{:+.2f}')} | {_fmt(r['drift'], '{:+.1f}')} | {_fmt(r['trials'], '{}')} | "
                 f"{_fmt(r['rule_psi'], '{:.4f}')} | {_fmt(r['rule_error'], '{:+.2f}')} | "
                 f"{_fmt(r['case_psi'], '{:.4f}')} | {_fmt(r['case_error'], '{:+.2f}')} | "
                 f"{_fmt(r['thesis_min'], '{:g}')} | {_fmt(r['wall_s'], '{:.1f}')} | "
                 f"{_fmt(r['bp_error'], '{:+.2f}')} | {_fmt(r['bp_wall_s'], '{:.1f}')} | "
                 f"{_fmt(r.get('one_cell_psi'), '{:.4f}')} | {_fmt(r.get('one_cell_error'), '{:+.2f}')} | "
                 f"{_fmt(r.get('one_cell_drift'), '{:+.1f}')} | {_fmt(r.get('settle_psi'), '{:.4f}')} | "
                 f"{_fmt(r.get('settle_error'), '{:+.2f}')} | {_fmt(r.get('settle_drift'), '{:+.1f}')} | "
                 f"{_fmt(r.get('settled_cal_psi'), '{:.4f}')} | {_fmt(r.get('settled_cal_error'), '{:+.2f}')} | "
                 f"{_fmt(r.get('settled_cal_trials'), '{}')} |")
    ok1 = [r for r in data["A"] if r["error"] is not None]
    ok2 = [r for r in data["A"] if r["rule_error"] is not None]
    spd = data.get("speed") or {}
    if spd:
        L += ["", f"Speed benchmark (benchmarks/buoyancy_speed.py): all 12 case-A 2D runs (6 s simulated each) in "
                  f"{spd['elapsed_s']:.0f} s elapsed with {spd['jobs']} parallel jobs (limit 600 s); sum of the run "
                  f"wall times {spd['sum_of_run_wall_times_s']:.0f} s. The 'our time per run' column comes from "
                  f"these runs where present."]
    okb = [r for r in data["A"] if r["bp_error"] is not None]
    L += ["", f"Calibrated: {sum(abs(r['error']) <= 1 for r in ok1)} of {len(data['A'])} configurations within 1 %. "
              f"Transferred rule: {sum(abs(r['rule_error']) <= 2 for r in ok2)} of {len(data['A'])} within 2 %. "
              f"Boundary particles (coupling.method = \"boundary_particles\", nothing calibrated): "
              f"{sum(abs(r['bp_error']) <= 1 for r in okb)} within 1 %, {sum(abs(r['bp_error']) <= 2 for r in okb)} "
              f"within 2 % of {len(okb)} run.",
          "", "Transferred rule psi_eq(ds, dim) = median of the calibrated values over the densities:", ""]
    for k, v in data["rule"].items():
        L.append(f"- {k}: psi_eq = {v['psi_eq']:.4f} (from {', '.join(f'{x:.4f}' for x in v['from'])})")
    okt = [r for r in data["A"] if r.get("one_cell_error") is not None]
    if okt:
        L += ["", "One-cell rule (benchmarks/buoyancy_transfer.py): one psi_eq per (dim, ds), calibrated on one "
                  "density and applied to all, with one load cell for every density (c_lc = F_g*(2800) / 1 mm), "
                  "the water laid out body-fitted in the law's equilibrium gap, 20 s simulated and the force "
                  "averaged over [15, 20] s: "
                  f"{sum(abs(r['one_cell_error']) <= 1 for r in okt)} of {len(okt)} run within 1 %, "
                  f"{sum(abs(r['one_cell_error']) <= 2 for r in okt)} within 2 %; settled (|drift| <= "
                  f"{SETTLED_DRIFT_PCT:g} % of F_g* across the window) and within 2 %: "
                  f"{sum(abs(r['one_cell_error']) <= 2 and abs(r['one_cell_drift'] or 99) <= SETTLED_DRIFT_PCT for r in okt)}."]
        for t in data.get("transfer", []):
            cal = t.get("calibration") or {}
            L.append(f"- {t['dim']}d_ds{t['ds']:g}: psi_eq = {t['psi_eq']} (calibrated on rho_s = "
                     f"{t['calibrated_on']:g}: {_fmt(cal.get('best_metric'), '{:+.2f}')} %, {cal.get('n_trials')} "
                     f"trials)")
    oks = [r for r in data["A"] if r.get("settle_error") is not None]
    if oks:
        L += ["", "Settled? (benchmarks/buoyancy_settle.py: the case files' psi_eq run for 20 s instead of 6 s, the "
                  "force averaged over [15, 20] s): "
                  f"{sum(abs(r['settle_error']) <= 1 for r in oks)} of {len(oks)} run within 1 %, "
                  f"{sum(abs(r['settle_error']) <= 2 for r in oks)} within 2 % (against "
                  f"{sum(abs(r['error']) <= 1 for r in oks if r['error'] is not None)} within 1 % in the 6 s "
                  "protocol's window [5, 6] s for the same configurations)."]
    okc = [r for r in data["A"] if r.get("settled_cal_error") is not None]
    if okc:
        drifts = sorted({r["settled_cal_max_drift"] for r in okc if r.get("settled_cal_max_drift") is not None})
        L += ["", "Calibrated on settled readings (20 s, window [15, 20] s, trials still drifting by more than "
                  f"{'/'.join(f'{d:g}' for d in drifts) or '?'} % of F_g* rejected): "
                  f"{sum(abs(r['settled_cal_error']) <= 1 for r in okc)} of {len(okc)} within 1 %."]
    L += resolved_markdown(data.get("resolved", []))
    L += ["", "## Cases B and C (Tab. 5-5)", "",
          "Ratio F_lc / F_g*; 'dry below contacts' is the exact load when no fluid reaches the sphere below its "
          "contacts with the supports (weight plus the hydrostatic pressure on the wetted cap only, the "
          "generalisation of eqs. 3.40-3.45); 'dry below equator': no fluid on the lower half (3.40 applied to "
          "the sphere); 1 is the exact value with fluid all around.", "",
          "| case | dim | ds [m] | psi_eq | thesis ratio | ours ratio | dry below contacts | dry below equator | drift % | displacement "
          "after release [mm] | thesis time [min] | our time [s] | boundary particles ratio |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in data["BC"]:
        L.append(f"| {r['case']} | {r['dim']} | {r['ds']:g} | {_fmt(r['psi'], '{:.4f}')} | "
                 f"{_fmt(r['thesis_ratio'], '{:.2f}')} | {_fmt(r['ratio'], '{:.3f}')} | {_fmt(r['dry'], '{:.3f}')} | {_fmt(r['dry_eq'], '{:.3f}')} | "
                 f"{_fmt(r['drift'], '{:+.1f}')} | "
                 f"{_fmt(None if r['disp'] is None else 1e3 * r['disp'], '{:+.3f}')} | "
                 f"{_fmt(r['thesis_min'], '{:g}')} | {_fmt(r['wall_s'], '{:.1f}')} | "
                 f"{_fmt(r['bp_ratio'], '{:.3f}')} |")
    return "\n".join(L) + "\n"


def plot(data: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 5, figsize=(25, 4.5))
    marks = {500: "o", 700: "s", 900: "^", 2800: "D"}
    for dim, col in ((2, "C0"), (3, "C3")):
        for rho, mk in marks.items():
            rs = [r for r in data["A"] if r["dim"] == dim and r["rho_s"] == rho]
            if not rs:
                continue
            ax[0].plot([r["ds"] for r in rs if r["psi"]], [r["psi"] for r in rs if r["psi"]], mk + "-", color=col,
                       label=f"ours {dim}D rho {rho}")
            ax[0].plot([r["ds"] for r in rs], [r["thesis_psi"] for r in rs], mk + ":", color=col, mfc="none",
                       alpha=0.6, label=f"thesis {dim}D rho {rho}")
    ax[0].axhline(1 / 3, color="k", lw=0.8, ls="--", label="expectation 1/3")
    ax[0].set(xscale="log", xlabel="ds [m]", ylabel="psi_eq", title="calibrated psi_eq vs resolution")
    ax[0].legend(fontsize=6, ncol=2)
    labels = [f"{r['dim']}D {r['rho_s']}\n{r['ds']:g}" for r in data["A"]]
    x = range(len(labels))
    w = 0.2
    ax[1].bar([i - 1.5 * w for i in x], [r["thesis_error"] or 0 for r in data["A"]], w, label="thesis (calibrated)")
    ax[1].bar([i - 0.5 * w for i in x], [r["error"] if r["error"] is not None else 0 for r in data["A"]], w,
              label="ours calibrated")
    ax[1].bar([i + 0.5 * w for i in x], [r["rule_error"] if r["rule_error"] is not None else 0 for r in data["A"]],
              w, label="ours transferred rule")
    ax[1].bar([i + 1.5 * w for i in x], [r["bp_error"] if r["bp_error"] is not None else 0 for r in data["A"]], w,
              label="ours boundary particles (not calibrated)")
    for y in (-1, 1):
        ax[1].axhline(y, color="k", lw=0.6, ls=":")
    for y in (-2, 2):
        ax[1].axhline(y, color="k", lw=0.6, ls="--")
    ax[1].set_xticks(list(x), labels, fontsize=6)
    ax[1].set(ylabel="error [%] (negative = lighter)", title="case A: load-cell error")
    ax[1].legend(fontsize=7)
    bl = [f"{r['case']}{r['dim']}D\n{r['ds']:g}" for r in data["BC"]]
    xb = range(len(bl))
    ax[2].bar([i - w for i in xb], [r["thesis_ratio"] or 0 for r in data["BC"]], w, label="thesis")
    ax[2].bar(list(xb), [r["ratio"] or 0 for r in data["BC"]], w, label="ours")
    ax[2].bar([i + w for i in xb], [r["dry"] or 0 for r in data["BC"]], w, label="exact, dry below contacts")
    ax[2].bar([i + 2 * w for i in xb], [r["bp_ratio"] or 0 for r in data["BC"]], w, label="ours boundary particles")
    ax[2].axhline(1, color="k", lw=0.8, ls="--")
    ax[2].set_xticks(list(xb), bl, fontsize=7)
    ax[2].set(ylabel="F_lc / F_g*", title="cases B and C")
    ax[2].legend(fontsize=7)
    for i, (name, trials) in enumerate(sorted(data.get("trials", {}).items())):
        pts = sorted((t["value"], t["error_pct"]) for t in trials if t.get("error_pct") is not None)
        if pts:
            ax[3].plot(*zip(*pts), ".-", lw=0.6, ms=4, label=name, color=f"C{i % 10}")
    ax[3].axhspan(-1, 1, color="0.85")
    ax[3].set(xlabel="psi_eq", ylabel="error [%]", title="every calibration trial (case A)", ylim=(-40, 40))
    ax[3].legend(fontsize=5, ncol=2)
    res = [r for r in data.get("resolved", []) if r["case"] == "A" and r["error_pct"] is not None]
    for dim, ls in ((2, "-"), (3, "--")):
        for rho, mk in marks.items():
            rs = sorted((r for r in res if r["dim"] == dim and r["rho_s"] == rho), key=lambda r: -r["ds"])
            if rs:
                ax[4].plot([2 * B.RADIUS / r["ds"] for r in rs], [r["error_pct"] for r in rs], mk + ls,
                           label=f"{dim}D rho {rho}")
    ax[4].axhspan(-1, 1, color="0.85")
    ax[4].axhline(0, color="k", lw=0.6)
    ax[4].set(xscale="log", xlabel="D / ds", ylabel="error [%]", title="resolved coupling, settled (nothing calibrated)")
    if res:
        ax[4].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def build(runs: Path, out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    data = collect(runs)
    md = out / "buoyancy_report.md"
    md.write_text(markdown(data))
    png = out / "buoyancy_report.png"
    plot(data, png)
    js = out / "buoyancy_report.json"
    js.write_text(json.dumps(data, indent=2) + "\n")
    return [md, png, js]
