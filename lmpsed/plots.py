"""Pictures of a run (``lmpsed plot``, ``lmpsed movie``), drawn with matplotlib from the run's files.

- :func:`snapshot` a PNG of the particles at a time: SPH particles as discs of the particle spacing coloured by
  speed, pressure or kind, grains at their radius in one colour on top, the walls and open boundaries; 3D runs are
  seen from the side (x, z), every particle projected;
- :func:`series` a PNG of the run's scalar time series (``timeseries.h5``), one panel each;
- :func:`movie` an animated GIF (Pillow) or MP4 (ffmpeg, where installed) of the dump's frames.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

COLORS = ("velocity", "pressure", "type")


def _mpl():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _axes_of(system) -> tuple[int, int]:
    """The two coordinates drawn: (x, y) in 2D, (x, z) in 3D (z up)."""
    return (0, 1) if system.dimension == 2 else (0, 2)


def _color_values(frame, system, color: str):
    from .export import particle_kind

    if color == "velocity":
        v = frame.data.get("velocity")
        if v is None:
            raise ValueError("color = 'velocity': the dump has no vx vy vz (output.dump_quantities)")
        return np.linalg.norm(v, axis=1), "speed [m/s]", "viridis"
    if color == "pressure":
        if "pressure" not in frame.data:
            raise ValueError("color = 'pressure': the dump has no density (add \"rho\" to output.dump_quantities)")
        return frame.data["pressure"], "pressure [Pa]", "coolwarm"
    if color == "type":
        return (particle_kind(system, frame.data["type"]).astype(float),
                "kind (0 fluid, 1 boundary, 3 grain surface, 4 inlet buffer)", "tab10")
    raise ValueError(f"color = {color!r}: allowed {', '.join(COLORS)}")


class _Scene:
    """One figure that draws frames (reused by the movie)."""

    def __init__(self, system, color: str, limits=None, width_in: float = 7.0):
        plt = _mpl()
        from matplotlib.collections import EllipseCollection

        self.system, self.color = system, color
        self.ia, self.ib = _axes_of(system)
        lo, hi = np.asarray(system.box_lo, float), np.asarray(system.box_hi, float)
        (xa, xb), (ya, yb) = limits or ((lo[self.ia], hi[self.ia]), (lo[self.ib], hi[self.ib]))
        aspect = (yb - ya) / max(xb - xa, 1e-12)
        self.fig, self.ax = plt.subplots(figsize=(width_in, min(max(width_in * aspect, 2.5), 10.0) + 0.8))
        self.ax.set_xlim(xa, xb)
        self.ax.set_ylim(ya, yb)
        self.ax.set_aspect("equal")
        self.ax.set_xlabel(f"{'xyz'[self.ia]} [m]")
        self.ax.set_ylabel(f"{'xyz'[self.ib]} [m]")
        self._walls()
        self.coll = EllipseCollection([], [], [], units="xy", offsets=np.zeros((0, 2)),
                                      offset_transform=self.ax.transData, cmap=None, linewidths=0)
        self.ax.add_collection(self.coll)
        self.grains = EllipseCollection([], [], [], units="xy", offsets=np.zeros((0, 2)),
                                        offset_transform=self.ax.transData, facecolors="sienna",
                                        edgecolors="0.15", linewidths=0.6)
        self.ax.add_collection(self.grains)     # the grains in one colour, on top: the colour scale is the water's
        self.bar = None
        self.title = self.ax.set_title("")

    def _walls(self):
        from .export import region_surface

        for w in self.system.walls if self.system.dimension == 2 else []:   # 3D: the particles only
            try:
                pts, cells = region_surface(w.region, self.system.box_lo, self.system.box_hi, 2)
            except ValueError:
                continue
            for cell in cells:
                p = np.asarray([pts[i] for i in cell])
                if len(p):
                    self.ax.plot(p[:, 0], p[:, 1], color="0.3", lw=1.2)
        for f in self.system.inflows:
            self.ax.add_patch(_rect(f["lo"], f["hi"], self.ia, self.ib, "tab:blue"))
        for f in self.system.outflows:
            r = f["region"]
            r = r if isinstance(r, dict) else r.model_dump()
            if r.get("style") == "block":
                self.ax.add_patch(_rect(r["lo"], r["hi"], self.ia, self.ib, "tab:red"))

    def draw(self, frame):
        from .dumps import is_grain

        x = frame.data["x"]
        sizes = self._sizes(frame)
        values, label, cmap = _color_values(frame, self.system, self.color)
        grain = is_grain(self.system, frame.data["type"])
        for coll, sel in ((self.coll, ~grain), (self.grains, grain)):
            coll.set_offsets(np.column_stack([x[sel, self.ia], x[sel, self.ib]]))
            coll.set_widths(sizes[sel])
            coll.set_heights(sizes[sel])
            coll.set_angles(np.zeros(int(sel.sum())))
        values = values[~grain]
        self.coll.set_array(values)
        self.coll.set_cmap(cmap)
        if self.color == "type":
            self.coll.set_clim(-0.5, 9.5)
        elif self.bar is None:
            lo, hi = np.nanpercentile(values, [1, 99]) if len(values) else (0, 1)
            self.coll.set_clim(lo, hi if hi > lo else lo + 1e-9)
        if self.bar is None:
            self.bar = self.fig.colorbar(self.coll, ax=self.ax, label=label, shrink=0.8)
        self.title.set_text(f"{self.system.name}   t = {frame.time:.3f} s")
        return (self.coll, self.grains, self.title)

    def _sizes(self, frame):
        """Diameters drawn: grains at 2 r, SPH particles at the spacing."""
        from .dumps import is_grain

        ds = float(getattr(self.system.fluid, "spacing", 0.0) or 0.0)
        r = frame.data.get("radius", np.zeros(frame.n))
        grain = is_grain(self.system, frame.data["type"])
        return np.where(grain & (r > 0), 2 * r, ds if ds > 0 else 2 * np.maximum(r, 1e-3))


def _rect(lo, hi, ia, ib, color):
    from matplotlib.patches import Rectangle

    return Rectangle((lo[ia], lo[ib]), hi[ia] - lo[ia], hi[ib] - lo[ib], fill=False, ec=color, lw=1.0, ls="--")


def snapshot(run_dir, times=None, color: str = "velocity", out=None) -> list[Path]:
    """PNG pictures of the particles at ``times`` (s; default: the last frame), ``snapshot_<t>s_<color>.png``
    in ``out`` (default ``RUN/plots``)."""
    from .builder import load_system
    from .dumps import frames

    plt = _mpl()
    if color not in COLORS:
        raise ValueError(f"color = {color!r}: allowed {', '.join(COLORS)}")
    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    system = load_system(run_dir)
    picked = list(frames(run_dir, times=times)) if times else list(frames(run_dir, last=True))
    paths = []
    for fr in picked:
        scene = _Scene(system, color)
        scene.draw(fr)
        p = out / f"snapshot_{fr.time:.3f}s_{color}.png"
        scene.fig.savefig(p, dpi=130, bbox_inches="tight")
        plt.close(scene.fig)
        paths.append(p)
    return paths


def series(run_dir, out=None, names=None) -> Path:
    """One PNG of the run's scalar time series (all of them, or ``names``), a panel each against time."""
    from .runner import read_series

    plt = _mpl()
    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    s = read_series(run_dir / "timeseries.h5")
    t = np.asarray(s.pop("time"))
    s.pop("step", None)
    keys = [k for k in (names or sorted(s)) if k in s and np.ndim(s[k][0] if len(s[k]) else 0) == 0]
    if names and len(keys) < len(names):
        missing = sorted(set(names) - set(keys))
        raise ValueError(f"no scalar time series {', '.join(missing)} in {run_dir / 'timeseries.h5'} "
                         f"(it has: {', '.join(sorted(s))})")
    ncol = 3 if len(keys) > 4 else max(1, len(keys))
    nrow = max(1, -(-len(keys) // ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 2.6 * nrow), squeeze=False, sharex=True)
    for ax, k in zip(axes.flat, keys):
        ax.plot(t[:len(s[k])], s[k], lw=1.0)
        ax.set_title(k, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    p = out / "series.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def _ffmpeg() -> str | None:
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:
        return shutil.which("ffmpeg")


def movie(run_dir, out=None, color: str = "velocity", fps: int = 10, every: int = 1, fmt: str = "gif") -> Path:
    """An animation of the dump's frames (every ``every``-th): ``movie_<color>.gif`` (Pillow) or ``.mp4``
    (ffmpeg: imageio-ffmpeg's or one on the PATH) in ``out`` (default ``RUN/plots``)."""
    from matplotlib import animation

    from .builder import load_system
    from .dumps import DUMP, frames

    plt = _mpl()
    if fmt not in ("gif", "mp4"):
        raise ValueError(f"format = {fmt!r}: allowed gif, mp4")
    if color not in COLORS:
        raise ValueError(f"color = {color!r}: allowed {', '.join(COLORS)}")
    run_dir = Path(run_dir)
    if not (run_dir / DUMP).exists():
        raise ValueError(f"{run_dir}: no {DUMP} to animate (set run.dump_interval in the case)")
    out = Path(out) if out else run_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    system = load_system(run_dir)
    fr = list(frames(run_dir, every=every))
    scene = _Scene(system, color, width_in=6.0)
    scene.draw(fr[0])
    anim = animation.FuncAnimation(scene.fig, lambda i: scene.draw(fr[i]), frames=len(fr), blit=False)
    p = out / f"movie_{color}.{fmt}"
    if fmt == "gif":
        writer = animation.PillowWriter(fps=fps)
    else:
        exe = _ffmpeg()
        if exe is None:
            raise ValueError("format = 'mp4' needs ffmpeg (pip install imageio-ffmpeg, or one on the PATH); "
                             "use --format gif")
        plt.rcParams["animation.ffmpeg_path"] = exe
        writer = animation.FFMpegWriter(fps=fps)
    anim.save(p, writer=writer, dpi=100)
    plt.close(scene.fig)
    return p
