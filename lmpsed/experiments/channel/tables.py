"""``lmpsed report channel``: every channel run under a folder (its ``results.json`` with ``experiment =
"channel"``) in one Markdown table with its parameters, and the time-averaged velocity profiles against the
reference law, as the thesis' Fig. 5-20 (``channel_report.md``, ``channel_report.png``)."""
from __future__ import annotations

import json
from pathlib import Path

from ...analysis import find_run_files, run_label


def collect(runs, experiment: str = "channel", with_metrics: bool = False) -> list[dict]:
    """Every ``results.json`` under ``runs`` of ``experiment`` (also the other experiments' reports use it), with
    its folder (``_dir``) and its path below ``runs`` (``_label``); ``with_metrics``: only runs that have metrics (a
    run still going has none)."""
    out = []
    runs = Path(runs)
    for f in find_run_files(runs):
        try:
            r = json.loads(f.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        if r.get("experiment") == experiment and (r.get("metrics") or not with_metrics):
            r["_dir"] = str(f.parent)
            r["_label"] = run_label(f.parent, runs)
            out.append(r)
    return out


def parameters(r: dict) -> dict:
    """The parameters the thesis calibrated: the weir crest height, the bed's mu_v and eta, alpha, ds."""
    p = r["parameters"]
    walls = p.get("walls", [])
    bed = next((w for w in walls if w["region"]["style"] == "plane"), {})
    weirs = [w for w in walls if w["region"]["style"] == "prism" and not w.get("friction")]
    fluid = p["fluid"]
    # alpha where the artificial viscosity is the fluid's; otherwise the viscosity model (and closure) in its place
    viscosity = fluid.get("viscosity", "artificial")
    alpha = fluid["alpha"] if viscosity == "artificial" else (
        viscosity + (" + mixing length" if fluid.get("turbulence", "none") != "none" else ""))
    return {"ds": fluid["spacing"], "alpha": alpha,
            "weir_height": max((w["region"]["hi"][-1] for w in weirs), default=None),
            "mu_v": bed.get("friction"), "eta": bed.get("friction_slope")}


def fmt(v, spec=".3g") -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return format(v, spec) if isinstance(v, (int, float)) else str(v)


def table(rows: list[dict]) -> str:
    head = ["run", "ds (m)", "h_w (m)", "mu_v", "alpha (or viscosity)", "t (s)", "status", "profile RMS (%)",
            "profile max (%)", "h (m)", "u_m (m/s)", "q_in (m^2/s)", "q_out (m^2/s)", "mass balance", "steady",
            "wall (s)", "particle-steps/s"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        m, p = r.get("metrics", {}), parameters(r)
        n = m.get("mean_fluid_particles") or (r.get("particles") or r.get("derived", {}).get("counts") or {}).get("total")
        sps = r.get("steps_per_second")
        cells = [r["_label"], fmt(p["ds"]), fmt(p["weir_height"]), fmt(p["mu_v"]), fmt(p["alpha"]),
                 fmt(r.get("simulated_time"), ".4g"), r.get("status", "-"), fmt(m.get("profile_rms_error_pct")),
                 fmt(m.get("profile_max_error_pct")), fmt(m.get("flow_depth")), fmt(m.get("mean_velocity")),
                 fmt(m.get("discharge_in")), fmt(m.get("discharge_out")), fmt(m.get("mass_balance_error")),
                 fmt(m.get("steady")), fmt(m.get("wall_time_s"), ".0f"),
                 fmt(sps * n if sps and n else None, ".3g")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figure(rows: list[dict], path: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in rows if r.get("metrics", {}).get("profile_z")]
    if not rows:
        return None
    fig, axes = plt.subplots(1, len(rows), figsize=(3.2 * len(rows), 4), squeeze=False, sharey=True)
    for ax, r in zip(axes[0], rows):
        m = r["metrics"]
        z, u, ref = m["profile_z"], m["profile_u"], m["profile_u_reference"]
        lo, hi = m["profile_range_m"]
        used = [(zz, uu) for zz, uu in zip(z, u) if uu is not None and lo <= zz <= hi]
        other = [(zz, uu) for zz, uu in zip(z, u) if uu is not None and not lo <= zz <= hi]
        ax.plot(ref, z, "k-", lw=1, label="reference (5.8)" if m.get("profile_law", "bezzola") else "reference")
        if used:
            ax.plot(*zip(*[(b, a) for a, b in used]), "o", mfc="none", label="lmpsed (used)")
        if other:
            ax.plot(*zip(*[(b, a) for a, b in other]), "x", color="0.6", label="not used")
        ax.set_title(f"{r['_label']}\nRMS {fmt(m.get('profile_rms_error_pct'))} %", fontsize=9)
        ax.set_xlabel("u (m/s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("z above the bed (m)")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_report(runs, out) -> list:
    rows = collect(runs)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    md = out / "channel_report.md"
    text = ["# Open-channel flow (thesis section 5.4)", "",
            "Time-averaged Shepard profiles at the station against Bezzola's law (5.8) (Poiseuille: the parabola); "
            "the thesis' Fig. 5-20 shows its cases A and AA against the same law. Thesis parameters: A h_w = "
            "0.0275 m, mu_v = 0.16, alpha = 0.005; AA h_w = 0.025 m, mu_v = 0.21, alpha = 0.03 (calibrated); "
            "a-priori h_w = 0.03 m, mu_v = 0.154 / 0.235. Thesis computing time: 360 min (A), 2,370 min (AA) "
            "per 30 s.", "", table(rows), ""]
    paths = [md]
    png = figure(rows, out / "channel_report.png")
    if png:
        text += [f"![profiles]({png.name})", ""]
        paths.append(png)
    md.write_text("\n".join(text))
    return paths
