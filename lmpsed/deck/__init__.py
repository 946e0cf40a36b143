"""LAMMPS deck generation: a :class:`~lmpsed.builder.System` as an input deck, a data file and run stages.

The deck is assembled from parts, one per concern, each a :class:`~lmpsed.deck.parts.Part` (groups, pair terms,
fixes, outputs, stage commands): the fluid model (:mod:`.fluid`), the grains (:mod:`.grains`), the fluid-grain
coupling (:mod:`.coupling`), the walls (:mod:`.walls`), the experiment's instruments (its plug-in's
``deck_part``, :mod:`lmpsed.experiments`) and the outputs (:mod:`.outputs`). :func:`make_deck` combines them:
the pair terms into one style or ``hybrid/overlay``, the neighbour settings from the longest cut-offs, the
stages from the release times, and fills the template ``lammps_inputs/coupled.lmp``. It reads the System only,
never the case file.

``Deck.text()`` is the complete input a user can run with the ``lmp`` binary under ``mpirun`` on a cluster, and
the runner executes exactly the same lines (setup, then each stage's commands and its ``run``), in chunks so
that time series can be taken.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from string import Template

import numpy as np

from ..builder import BOUNDARY, FLUID, System
from .coupling import coupling_part
from .fluid import fluid_part
from .grains import contacts_between_grains, grains_part
from .openbc import openbc_part
from .outputs import outputs_part
from .parts import RESTART_FORCES, Part, combine, pair_style_lines, rebalanced_by_neighbours
from .walls import walls_part

TEMPLATES = Path(__file__).resolve().parent.parent.parent / "lammps_inputs"
DATA_FILE = "particles.data"


@dataclass
class Stage:
    """A stretch of the run: ``commands`` executed first, then ``steps`` time steps."""
    name: str
    steps: int
    commands: list[str] = field(default_factory=list)


@dataclass
class Deck:
    setup: str
    stages: list[Stage]
    dt: float
    data: str | None             # contents of the data file (None: a deck made without it, make_deck(data=False))
    variables: dict[str, str]    # time-series name -> LAMMPS equal-style variable name
    files: dict[str, str] = field(default_factory=dict)   # further input files (name -> contents)
    arrays: dict[str, str] = field(default_factory=dict)  # array series name -> compute ID (a global array)
    output_interval: float = 0.01   # s between time-series samples (the runner's chunk)

    @property
    def chunk_steps(self) -> int:
        """Steps per output interval: the runner's chunk, on each stage's grid (lmpsed.runner.run_chunks)."""
        return max(1, int(round(self.output_interval / self.dt)))

    def text(self) -> str:
        out = [self.setup]
        for st in self.stages:
            out.append(f"\n# ---- stage: {st.name} ({st.steps} steps, {st.steps * self.dt:.6g} s) ----")
            out += st.commands
            out.append(f"run             {st.steps}")
        return "\n".join(out) + "\n"

    def setup_in(self, folder: Path) -> str:
        """The set-up lines with the deck's own files (data file, dump) named by absolute paths in ``folder``,
        for running in-process from another working directory."""
        folder = Path(folder).resolve()
        return (self.setup.replace(f"read_data       {DATA_FILE}", f"read_data       {folder / DATA_FILE}")
                .replace(" dump.lammpstrj", f" {folder / 'dump.lammpstrj'}"))

    def stage_commands_in(self, stage: Stage, folder: Path) -> list[str]:
        """A stage's commands with the further input files (fix rigid infiles) named by absolute paths."""
        folder = Path(folder).resolve()
        cmds = list(stage.commands)
        for fname in self.files:
            cmds = [c.replace(f" infile {fname}", f" infile {folder / fname}") for c in cmds]
        return cmds

    def write(self, folder: Path, name: str = "in.lmpsed") -> Path:
        if self.data is None:
            raise ValueError("this deck was made without its data file (make_deck(..., data=False)); it cannot be written")
        folder.mkdir(parents=True, exist_ok=True)
        (folder / DATA_FILE).write_text(self.data)
        for fname, text in self.files.items():
            (folder / fname).write_text(text)
        path = folder / name
        path.write_text(self.text())
        return path


def data_file(system: System) -> str:
    """LAMMPS data file for ``atom_style hybrid sphere sph``: id type x y z diameter density rho esph cv.

    SPH particles are points (diameter 0), for which the density column holds the mass.
    """
    d = system.dimension
    lo = list(system.box_lo) + [-0.5, -0.5][: 3 - d]
    hi = list(system.box_hi) + [0.5, 0.5][: 3 - d]
    if d == 2:
        ds = system.derived.get("spacing", 0.01)
        lo[2], hi[2] = -0.5 * ds, 0.5 * ds
    n = len(system.x)
    lines = ["lmpsed particles", "", f"{n} atoms", f"{system.ntypes} atom types", ""]
    for a, b, ax in zip(lo, hi, "xyz"):
        lines.append(f"{a:.10g} {b:.10g} {ax}lo {ax}hi")
    lines += ["", "Atoms # hybrid", ""]
    vol = np.where(system.diameter > 0, _volume(system.diameter / 2, d), 1.0)
    dens = system.mass / vol
    # %-formatting of Python numbers (columns as lists): the same text as f"{x:.12g}", twice as fast
    ids = range(1, n + 1)
    x = np.asarray(system.x, float)
    cols = [ids, np.asarray(system.type).tolist(), x[:, 0].tolist(), x[:, 1].tolist(), x[:, 2].tolist(),
            np.asarray(system.diameter, float).tolist(), np.asarray(dens, float).tolist(),
            np.asarray(system.rho, float).tolist()]
    rows = ["%d %d %.12g %.12g %.12g %.10g %.12g %.12g 0 1" % row for row in zip(*cols)]
    v = np.asarray(system.v, float).reshape(-1, 3)
    if len(v) and np.any(v):    # hybrid sphere sph: id vx vy vz wx wy wz (fix sph sets vest = v at set-up)
        rows += ["", "Velocities", ""] + ["%d %.12g %.12g %.12g 0 0 0" % row
                                          for row in zip(range(1, len(v) + 1), *(v[:, k].tolist() for k in range(3)))]
    return "\n".join(lines + rows) + "\n"


def _volume(r, d):
    # LAMMPS computes the mass of a finite-size sphere as density * 4/3 pi r^3 (also in 2D),
    # so the density column is set such that the mass comes out as the builder's mass
    return 4.0 / 3.0 * math.pi * r ** 3


def make_deck(system: System, plugin_path: str | None = None, source: str = "<case>", version: str = "",
              data: bool = True) -> Deck:
    """The deck of ``system`` (module docstring); ``plugin_path`` names the lmpsed plugin for ``plugin load``;
    ``data = False``: without the data file's text (a resume reads the particles from its restart file)."""
    from .. import experiments

    dt = system.derived["timestep"]["dt"]
    instruments = experiments.hook(system.experiment, "deck_part", system, default=Part())
    part = combine([_base_part(system), fluid_part(system), grains_part(system, dt), coupling_part(system),
                    walls_part(system), openbc_part(system), instruments, outputs_part(system, dt)])
    pair_style, coeffs = pair_style_lines(part)
    variables = {name: var for _, name, var in part.variables}
    thermo_every = max(1, int(round(system.run.thermo_interval / dt)))
    # the log shows the first six series defined before the thermo line (not the user's, defined after it)
    early = [var for order, _, var in part.variables if order < 40]
    cols = ["step", "time", "atoms", "ke", "pe"] + [f"v_{v}" for v in early[:6]]
    thermo = [f"thermo          {thermo_every}", f"thermo_style    custom {' '.join(cols)}"]
    outputs = [o for k, o in part.outputs if k < 40] + thermo + [o for k, o in part.outputs if k >= 40]
    der = system.derived
    d = system.dimension
    tmpl = Template((TEMPLATES / "coupled.lmp").read_text())
    setup = tmpl.substitute(
        title=f"{system.name}: {system.description}".strip().rstrip(":"),
        version=version, source=source, deck_name="in.lmpsed",
        derived_comment="\n".join(f"#   {k} = {v}" for k, v in der.items() if not isinstance(v, dict)),
        dimension=d,
        boundary=" ".join("p" if p else "f" for p in system.periodic) + (" p" if d == 2 else ""),
        plugin_line=f"plugin load     {plugin_path}" if plugin_path else "# (no plugin styles needed)",
        data_file=DATA_FILE, masses="\n".join(part.masses), groups="\n".join(g for _, g in part.groups),
        pair_style=pair_style, pair_coeffs="\n".join(coeffs), neighbor="\n".join(neighbor_lines(system, part)),
        dt=f"{dt:.10g}", fixes="\n".join(f for _, f in part.fixes), output="\n".join(outputs),
    )
    return Deck(setup, stages(system, part.stages, dt), dt, data_file(system) if data else None, variables, part.files,
                dict(part.arrays), system.run.output_interval)


def _base_part(system: System) -> Part:
    """Per-type masses of the SPH types, gravity on everything that moves, the forces kept for a resume, the 2D
    constraint."""
    part = Part()
    fluid_mass = system.derived["particle_mass"] if system.fluid is not None else 1.0   # (no water: empty types)
    part.masses += [f"mass {FLUID} {fluid_mass:.12g}", f"mass {BOUNDARY} {fluid_mass:.12g}"]
    if system.inflow_type:      # the inlet buffers' particles: the fluid's mass
        part.masses.append(f"mass {system.inflow_type} {fluid_mass:.12g}")
    g_vec = system.derived["gravity_vector"]
    gmag = math.sqrt(sum(c * c for c in g_vec))
    sp = system.derived.get("gravity_spinup")
    if gmag > 0 and sp is not None:     # the tilt turned from the spin-up's to the slope's (Gravity.slope_at)
        a0, a, up = sp["slope"], sp["final_slope"], system.dimension - 1
        t0, t1 = sp["until"], sp["until"] + sp["ramp"]
        frac = f"ternary(time<={t0:.12g},0,ternary(time>={t1:.12g},1,(time-{t0:.12g})/{max(t1 - t0, 1e-12):.12g}))"
        part.fixes += [(39, f"variable        g_slope equal {a0:.12g}+({a - a0:.12g})*{frac}"),
                       (39, "variable        g_along equal sin(v_g_slope)"),
                       (39, "variable        g_up equal -cos(v_g_slope)")]
        comp = ["v_g_along", "0", "0"]
        comp[up] = "v_g_up"
        part.fixes.append((40, f"fix             gravity mobile gravity {gmag:.10g} vector {' '.join(comp)}"))
    elif gmag > 0:
        part.fixes.append((40, f"fix             gravity mobile gravity {gmag:.10g} vector "
                               f"{g_vec[0] / gmag:.10g} {g_vec[1] / gmag:.10g} {g_vec[2] / gmag:.10g}"))
    # the last step's forces and density rates into restart files, back at a resume's set-up (after every force
    # fix, before fix rigid of a stage): a resumed run continues the uninterrupted one to round-off
    # (src_plugins/fix_restart_forces.md; nothing during a run, bitwise)
    part.fixes.append((85, f"fix             {RESTART_FORCES} all restart/forces"))
    if system.dimension == 2:
        part.fixes.append((90, "fix             plane all enforce2d"))
    return part


BALANCE_EVERY = 100     # steps between the dynamic balance's checks (fix balance)
BALANCE_THRESHOLD = 1.05   # it rebalances when the most loaded rank has 5% more than the mean
BALANCE_NEIGH_FACTOR = 0.8   # weight neigh f: the most loaded rank's weight scaled by f (a speed setting)


def neighbor_lines(system: System, part: Part) -> list[str]:
    """Skin and binning from the cut-offs, the parts' exclusions, one static load balance and, where the water
    moves, a dynamic one.

    Binned lists are sized by the longest cut-off; when a grain's cut-off (fluid-grain D_w + r_s, the granular
    contact 2 r_s, or the unresolved coupling's averaging radius) is much longer than the SPH support,
    per-type-pair stencils ("multi") keep the fluid-fluid search small (AA3D, r_s = 3 ds: a list build 3.5-4.5x
    cheaper in the AA3D speed benchmark).
    Domain decomposition: the default even grid splits the box, not the particles (AA3D on 2 ranks: the z cut
    leaves 46656 / 34273 atoms, and sph/delta's two communications inside the pair step make the light rank wait);
    one static shift balance by atom count before the first run gives the same results up to round-off and
    5-22% (median 17%) more steps/s there (the AA3D speed benchmark, 200 steps). With water (a free surface
    that moves: a dam break, a flume, a bed under water), ``fix balance`` every BALANCE_EVERY steps re-cuts the
    domains by ``weight neigh f`` (LAMMPS' imbalance_neigh: every particle of a rank weighs that rank's half-list
    pairs per particle, and the highest of these weights is scaled to f times itself, so f < 1 narrows the spread
    between the ranks; the neighbour count is the pair work and deterministic, not the clock), since a count
    balance gives the walls' particles (fluid neighbours only) the weight of a fluid particle; before the first
    neighbour list LAMMPS warns once "Balance weight neigh skipped" and cuts by count. f = BALANCE_NEIGH_FACTOR; 2 ranks (benchmarks/bench_coupled.py, docs/speed.md): 2D dam break,
    35,450 particles, E_2 = 0.79 by count, 0.89-0.94 by neighbours; 3D dam break, 100,058 particles (69 % wall
    particles), 0.54 by count, 0.82 with f = 1, 0.88 with f = 0.8. Not with a rigid grain (fix rigid must come
    before a box-changing fix and is defined at its release): there the static balance only. A no-op on one
    rank."""
    der, grains = system.derived, system.grains
    skin = 0.3 * der.get("spacing", min((g.radius for g in grains), default=0.01))
    sph_cut = der.get("kernel_support", 0.0)
    coupling_cut = der.get("coupling_support", 0.0)     # unresolved coupling: its averaging radius
    mlj_cut = max((g.mlj.get("D_w", 0.0) + g.radius for g in grains if g.mlj), default=0.0)
    contact_cut = 2.0 * max((g.radius for g in grains), default=0.0) if contacts_between_grains(system) else 0.0
    style = "multi" if sph_cut and max(mlj_cut, contact_cut, coupling_cut) > 1.5 * sph_cut else "bin"
    dims = "xyz" if system.dimension == 3 else "xy"
    lines = ([f"neighbor        {skin:.6g} {style}", "neigh_modify    every 1 delay 0 check yes"] + part.neighbor
             + [f"balance         1.0 shift {dims} 20 1.01"])
    if rebalanced_by_neighbours(system):
        lines.append(f"fix             balance all balance {BALANCE_EVERY} {BALANCE_THRESHOLD} shift {dims} 20 1.01 "
                     f"weight neigh {BALANCE_NEIGH_FACTOR}")
    return lines


def stages(system: System, at: dict[float, list[str]], dt: float) -> list[Stage]:
    """The run cut at the release times: stage i runs from its time to the next one's (the last to run.time)."""
    steps_total = int(math.ceil(system.run.time / dt - 1e-9))
    times = sorted(at)
    out = []
    for i, t0 in enumerate(times):
        t1 = times[i + 1] if i + 1 < len(times) else steps_total * dt
        n = int(round((t1 - t0) / dt))
        if n <= 0 and i + 1 < len(times):
            continue
        out.append(Stage("start" if i == 0 else f"release at t = {t0:.6g} s", max(n, 0), at[t0]))
    return out
