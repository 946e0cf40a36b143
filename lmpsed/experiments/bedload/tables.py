"""``lmpsed report bedload``: every bed-load run under a folder (``results.json`` with ``experiment = "bedload"``) in
one table with its averaging window and uncertainties, the critical Shields number by extrapolation to zero
transport, and q*(theta) on a log plot against Meyer-Peter & Mueller and both Wong-Parker forms
(``bedload_report.md``, ``bedload_report.png``)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..channel.tables import collect as _collect, fmt

MOVING = 1e-3          # q* above which a point counts as transporting (the "bed at rest": q* < 1e-3)


def collect(runs) -> list[dict]:
    out = []
    for r in _collect(runs, "bedload"):
        if r.get("metrics", {}).get("shields_number") is not None:
            r["_dim"] = r.get("parameters", {}).get("case", {}).get("dimension")
            r["_coupling"] = r.get("parameters", {}).get("coupling", {}).get("method", "mlj")
            out.append(r)
    return out


def critical_shields(theta, qstar, moving=MOVING) -> dict:
    """theta_c by extrapolation to zero transport: a straight line through q*^(2/3) against theta over the points
    with q* > ``moving`` (the 3/2 power of the excess Shields number that MPM and Wong-Parker share), theta_c its
    root; with the standard error of the root from the fit's covariance. Needs 2 transporting points."""
    theta, qstar = np.asarray(theta, float), np.asarray(qstar, float)
    use = np.isfinite(theta) & np.isfinite(qstar) & (qstar > moving)
    if use.sum() < 2:
        return {"critical_shields": None, "points": int(use.sum())}
    x, y = theta[use], qstar[use] ** (2.0 / 3.0)
    if use.sum() > 2:
        (a, b), cov = np.polyfit(x, y, 1, cov=True)
    else:
        a, b = np.polyfit(x, y, 1)
        cov = np.zeros((2, 2))
    tc = -b / a
    # d tc = -db/a + b da / a^2
    jac = np.array([b / a ** 2, -1.0 / a])
    err = float(math.sqrt(max(jac @ cov @ jac, 0.0)))
    return {"critical_shields": float(tc), "critical_shields_uncertainty": err, "slope": float(a),
            "points": int(use.sum()), "coefficient_3_2": float(a ** 1.5) if a > 0 else None}


def table(rows: list[dict]) -> str:
    head = ["run", "dim", "coupling", "theta (target)", "theta", "h (m)", "q_s (m^2/s)", "q*", "+- q*", "MPM", "WP 3/2",
            "WP 1.6", "q* / WP 3/2", "moving", "entrain (1/s m)", "top layer / tau_b A", "steady", "window (s)",
            "grains / fluid change", "wall (s)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        m, ref = r["metrics"], r.get("reference", {})
        wp = ref.get("wong_parker_3_2")
        q = m.get("transport_rate_dimensionless")
        cells = [r["_label"], fmt(r["_dim"]), r["_coupling"], fmt(ref.get("shields_number")), fmt(m.get("shields_number")),
                 fmt(m.get("flow_depth")), fmt(m.get("transport_rate")), fmt(q),
                 fmt(m.get("transport_rate_dimensionless_uncertainty"), ".2g"), fmt(ref.get("meyer_peter_mueller")),
                 fmt(wp), fmt(ref.get("wong_parker_1_6")), fmt(q / wp if wp else None),
                 fmt(m.get("grains_in_motion_fraction")), fmt(m.get("entrainment_rate")),
                 fmt(m.get("top_layer_stress_fraction")), fmt(m.get("steady")),
                 "-".join(fmt(x, ".3g") for x in m.get("window", [])),
                 f"{m.get('grain_count_change')} / {m.get('fluid_count_change')}", fmt(m.get("wall_time_s"), ".0f")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_report(runs, out) -> list:
    rows = sorted(collect(runs), key=lambda r: (r["_dim"] or 0, r["_coupling"], r["metrics"]["shields_number"]))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    md = ["# Bed-load transport: q* against the Shields number", "",
          "theta = rho_f g_x h / ((rho_s - rho_f) g d) with h the water depth above the bed level (half the bed's "
          "solid fraction) and g_x gravity's component along the slope; q* = q_s / sqrt((s - 1) g d^3), q_s the "
          "mobile grains' volume flux per unit width over the averaging window, its uncertainty the standard error "
          "of 5 block means. MPM: 8 (theta - 0.047)^1.5; WP: Wong & Parker (2006) 3.97 (theta - 0.0495)^1.5 and "
          "4.93 (theta - 0.047)^1.6.", "", table(rows), ""]
    for dim, coupling in sorted({(r["_dim"], r["_coupling"]) for r in rows}):
        sub = [r for r in rows if r["_dim"] == dim and r["_coupling"] == coupling]
        th = [r["metrics"]["shields_number"] for r in sub]
        qs = [r["metrics"]["transport_rate_dimensionless"] for r in sub]
        c = critical_shields(th, qs)
        at_rest = [r["_label"] for r in sub if r["metrics"]["shields_number"] < 0.03]
        rest_ok = all(r["metrics"]["transport_rate_dimensionless"] < MOVING for r in sub
                      if r["metrics"]["shields_number"] < 0.03)
        band = [r for r in sub
                if 0.08 <= r["metrics"]["shields_number"] <= 0.25 and r["reference"].get("wong_parker_3_2")]
        wp = [r["metrics"]["transport_rate_dimensionless"] / r["reference"]["wong_parker_3_2"] for r in band]
        steady = sum(bool(r["metrics"].get("steady")) for r in band)
        md += [f"## {dim}D, coupling {coupling}", "",
               f"- q* / Wong-Parker 3/2 at theta in [0.08, 0.25]: " + (", ".join(f"{x:.3g}" for x in wp) or "no point")
               + (f" (within a factor 2: {sum(0.5 <= x <= 2.0 for x in wp)} of {len(wp)}; steady windows: {steady} of "
                  f"{len(wp)})" if wp else ""),
               f"- critical Shields number (q*^(2/3) linear in theta over the {c['points']} points with q* > {MOVING}, "
               f"extrapolated to q* = 0): " + _critical_text(c),
               f"- points below theta = 0.03: " + (f"{', '.join(at_rest)}; all at rest (q* < {MOVING}): "
                                                   f"{'yes' if rest_ok else 'no'}" if at_rest else "none"),
               "- " + _cost_text(sub), ""]
    (out / "bedload_report.md").write_text("\n".join(md))
    paths = [out / "bedload_report.md"]
    if rows:
        paths.append(_plot(rows, out / "bedload_report.png"))
    return paths


def _cost_text(rows: list[dict]) -> str:
    """The sweep's cost: its runs' wall times added up (a resumed run's pieces together), with the time they
    simulated and the ranks they ran on (results.json's ``wall_time_s``, ``simulated_time``, ``nprocs``)."""
    walls = [r.get("wall_time_s", r["metrics"].get("wall_time_s")) for r in rows]
    known = [float(w) for w in walls if w is not None]
    sim = sum(float(r.get("simulated_time") or 0.0) for r in rows)
    ranks = sorted({int(r.get("nprocs") or 1) for r in rows})
    missing = f"; {len(walls) - len(known)} without a wall time" if len(known) < len(walls) else ""
    return (f"cost: {len(rows)} runs, {sum(known):,.0f} s wall in all ({sum(known) / 3600:.2f} h{missing}), "
            f"{sim:g} s simulated, {'/'.join(map(str, ranks))} rank(s) per run")


def _critical_text(c: dict) -> str:
    if c["critical_shields"] is None:
        return "not enough points"
    err = f" +- {c['critical_shields_uncertainty']:.4f}" if c["points"] > 2 else " (2 points: no uncertainty)"
    warn = "" if c["critical_shields"] > 0 else "; not a threshold: q* grows more slowly than the 3/2 power"
    return f"{c['critical_shields']:.4f}{err}{warn}"


def _plot(rows, path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    th = np.linspace(0.01, 0.4, 400)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot(th, 8.0 * np.maximum(th - 0.047, 0) ** 1.5, "k-", label="Meyer-Peter & Mueller")
    ax.plot(th, 3.97 * np.maximum(th - 0.0495, 0) ** 1.5, "k--", label="Wong & Parker 3/2")
    ax.plot(th, 4.93 * np.maximum(th - 0.047, 0) ** 1.6, "k:", label="Wong & Parker 1.6")
    ax.fill_between(th, 0.5 * 3.97 * np.maximum(th - 0.0495, 0) ** 1.5, 2 * 3.97 * np.maximum(th - 0.0495, 0) ** 1.5,
                    color="0.9", label="factor 2 of WP 3/2")
    for (dim, coupling), mk in (((2, "mlj"), "o"), ((2, "unresolved"), "^"), ((3, "mlj"), "s"),
                                ((3, "unresolved"), "D")):
        sub = [r for r in rows if r["_dim"] == dim and r["_coupling"] == coupling]
        if not sub:
            continue
        x = [r["metrics"]["shields_number"] for r in sub]
        y = [max(r["metrics"]["transport_rate_dimensionless"], 1e-5) for r in sub]
        e = [r["metrics"].get("transport_rate_dimensionless_uncertainty") or 0 for r in sub]
        ax.errorbar(x, y, yerr=e, fmt=mk, capsize=3, label=f"lmpsed {dim}D {coupling}")
    ax.set_yscale("log")
    ax.set_ylim(1e-5, 3.0)
    ax.set_xlabel("Shields number theta")
    ax.set_ylabel("q* = q_s / sqrt((s-1) g d^3)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
