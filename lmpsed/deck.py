"""LAMMPS deck generation: a :class:`~lmpsed.builder.System` as an input deck, a data file and run stages.

The deck is filled from the template ``lammps_inputs/coupled.lmp``; ``Deck.text()`` is the complete input a
user can run with the ``lmp`` binary under ``mpirun`` on a cluster, and the runner executes exactly the same
lines (setup, then each stage's commands and its ``run``), in chunks so that time series can be taken.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from string import Template

import numpy as np

from .builder import BOUNDARY, FIRST_GRAIN, FLUID, System
from .scenario import Case, Region

TEMPLATES = Path(__file__).resolve().parent.parent / "lammps_inputs"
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
    data: str                    # contents of the data file
    variables: dict[str, str]    # time-series name -> LAMMPS equal-style variable name
    files: dict[str, str] = field(default_factory=dict)   # further input files (name -> contents)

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
    rows = [f"{i + 1} {t} {x[0]:.12g} {x[1]:.12g} {x[2]:.12g} {dia:.10g} {de:.12g} {r:.12g} 0 1"
            for i, (t, x, dia, de, r) in enumerate(zip(system.type, system.x, system.diameter, dens, system.rho))]
    return "\n".join(lines + rows) + "\n"


def _volume(r, d):
    # LAMMPS computes the mass of a finite-size sphere as density * 4/3 pi r^3 (also in 2D),
    # so the density column is set such that the mass comes out as the builder's mass
    return 4.0 / 3.0 * math.pi * r ** 3


def region_command(rid: str, reg: Region, dim: int) -> list[str]:
    """LAMMPS ``region`` command(s) for a physical region description (2D: z is the thin periodic axis)."""
    big = "INF"

    def pad3(v, fill=0.0):
        return (list(v) + [fill, fill])[:3]

    if reg.style == "block":
        lo, hi = pad3(reg.lo, -big if False else 0.0), pad3(reg.hi)
        if dim == 2:
            return [f"region {rid} block {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} INF INF side {reg.side} units box"]
        return [f"region {rid} block {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} {lo[2]:.10g} {hi[2]:.10g} side {reg.side} units box"]
    if reg.style == "plane":
        p, nrm = pad3(reg.point), pad3(reg.normal)
        return [f"region {rid} plane {p[0]:.10g} {p[1]:.10g} {p[2]:.10g} {nrm[0]:.10g} {nrm[1]:.10g} {nrm[2]:.10g} side {reg.side} units box"]
    if reg.style == "cylinder":
        axis = "z" if dim == 2 else reg.axis
        c = reg.center
        return [f"region {rid} cylinder {axis} {c[0]:.10g} {c[1]:.10g} {reg.radius:.10g} INF INF side {reg.side} units box"]
    if reg.style == "sphere":
        c = pad3(reg.center)
        return [f"region {rid} sphere {c[0]:.10g} {c[1]:.10g} {c[2]:.10g} {reg.radius:.10g} side {reg.side} units box"]
    if reg.style == "prism":
        lo, hi, t = pad3(reg.lo), pad3(reg.hi), pad3(reg.tilt)
        zlo, zhi = ("-0.5", "0.5") if dim == 2 else (f"{lo[2]:.10g}", f"{hi[2]:.10g}")
        return [f"region {rid} prism {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} {zlo} {zhi} "
                f"{t[0]:.10g} {t[1]:.10g} {t[2]:.10g} side {reg.side} units box"]
    lines, names = [], []
    for i, sub in enumerate(reg.regions):
        name = f"{rid}_{i + 1}"
        lines += region_command(name, sub, dim)
        names.append(name)
    return lines + [f"region {rid} union {len(names)} {' '.join(names)} side {reg.side}"]


def grain_material(case: Case, system: System, density: float):
    """The case's grain material as :class:`lmpsed.dem.granular.GrainMaterial` (E softened if asked)."""
    from .dem.granular import GrainMaterial

    m = case.material
    return GrainMaterial(density=density, youngs_modulus=system.derived["youngs_modulus"], poisson=m.poisson,
                         mu_static=m.friction, mu_kinetic=m.friction, mu_rolling=m.rolling_friction,
                         restitution=m.restitution)


def granular_model(case: Case, system: System, wall: bool = False) -> str:
    """``granular`` model arguments (Hertz, Mindlin tangential with the Coulomb limit, SDS rolling resistance,
    restitution damping; lmpsed.dem.granular), for grain pairs or, with ``wall``, against a rigid wall (the
    modulus corrected for LAMMPS' wall mixing rule, lammps issue 4141)."""
    from .dem.granular import pair_model_args, wall_model_args

    g = min(system.grains, key=lambda s: s.radius)
    mat = grain_material(case, system, g.density)
    return wall_model_args(mat, g.radius) if wall else pair_model_args(mat, g.radius)


def diffusion_variant(case: Case, der: dict) -> str:
    """The density-diffusion variant's pair_style arguments (sph/delta, sph/taitwater/delta)."""
    f = case.fluid
    variant = f.density_diffusion_variant
    if variant == "fourtakas":
        g = der["gravity_vector"]
        variant += f" {g[0]:.10g} {g[1]:.10g} {g[2]:.10g} {f.rest_density:.10g}"
    return variant


def single_pass_diffusion(case: Case) -> bool:
    """True where pair sph/taitwater/delta replaces sph/taitwater + sph/delta: artificial viscosity, and a
    density diffusion without limiter in a variant of one pass (molteni, fourtakas)."""
    f = case.fluid
    return (f.viscosity == "artificial" and f.density_diffusion > 0 and f.density_diffusion_limiter == "none"
            and f.density_diffusion_variant in ("molteni", "fourtakas"))


def make_deck(case: Case, system: System, plugin_path: str | None, source: str = "<case>",
              version: str = "") -> Deck:
    d = system.dimension
    der = system.derived
    dt = der["timestep"]["dt"]
    has_fluid = case.fluid is not None
    ntypes = system.ntypes
    grains = system.grains

    # groups
    groups = [f"group fluid type {FLUID}", f"group boundary type {BOUNDARY}"]
    S = system.surface_type
    if grains:
        groups.append(f"group grains type {FIRST_GRAIN}:{FIRST_GRAIN + len(grains) - 1}")
        for g in grains:
            groups.append(f"group grain{g.index} type {g.type}")
        if S:   # boundary-particle coupling: each grain + its surface particles are one rigid body
            groups.append(f"group grain_surface type {S}")
            for g in grains:
                groups.append(f"group grain{g.index}_surface id {g.surface[0]}:{g.surface[1]}")
                groups.append(f"group grain{g.index}_body union grain{g.index} grain{g.index}_surface")
    else:
        groups.append("group grains empty")
    groups.append("group mobile union fluid grains")
    if has_fluid and case.fluid.shifting > 0:   # what fills the kernel for the particle shifting
        groups.append("group sph_support union fluid boundary" + (" grain_surface" if S else ""))

    masses = []
    fluid_mass = der["particle_mass"] if has_fluid else 1.0    # without water the fluid types hold no atoms
    masses.append(f"mass {FLUID} {fluid_mass:.12g}")
    masses.append(f"mass {BOUNDARY} {fluid_mass:.12g}")
    for g in grains:
        masses.append(f"mass {g.type} {g.mass:.12g}")   # per-type mass is required by hybrid; per-atom rmass is used
    if S:
        masses.append(f"mass {S} {fluid_mass:.12g}")    # the SPH sums read the per-type mass

    # pair styles
    substyles, coeffs = [], []
    fused_diffusion = has_fluid and single_pass_diffusion(case)
    if has_fluid:
        f = case.fluid
        support = der["kernel_support"]
        # the viscous term's model and coefficients (also those of the no-slip overlay sph/noslip below)
        if fused_diffusion:
            # sph/taitwater and the single-pass density diffusion in one neighbour loop (1.37x faster in AA3D)
            visc_model, visc_coef = "artificial", f"{der['lammps_alpha']:.10g} {f.sound_speed:.10g}"
            substyles.append(f"sph/taitwater/delta {diffusion_variant(case, der)}")
            tait = f"{f.rest_density:.10g} {f.sound_speed:.10g} {der['lammps_alpha']:.10g} {support:.10g}"
            sph_args = f"sph/taitwater/delta {tait} 0"
        elif f.viscosity == "artificial":
            visc_model, visc_coef = "artificial", f"{der['lammps_alpha']:.10g} {f.sound_speed:.10g}"
            substyles.append("sph/taitwater")
            sph_args = (f"sph/taitwater {f.rest_density:.10g} {f.sound_speed:.10g} {der['lammps_alpha']:.10g} "
                        f"{support:.10g}")
        else:
            visc_model, visc_coef = "morris", f"{f.dynamic_viscosity:.10g}"
            substyles.append("sph/taitwater/morris")
            sph_args = (f"sph/taitwater/morris {f.rest_density:.10g} {f.sound_speed:.10g} "
                        f"{f.dynamic_viscosity:.10g} {support:.10g}")
        # the SPH type pairs: fluid and wall particles, and the grain surface particles with both (S S sets the
        # type's rho0, c and B, which sph/taitwater stores per I type; S-S pairs are excluded)
        sph_pairs = [f"{FLUID}*{BOUNDARY} {FLUID}*{BOUNDARY}"] + (
            [f"{FLUID}*{BOUNDARY} {S}", f"{S} {S}"] if S else [])
        coeffs += [f"pair_coeff {tp} {sph_args}" for tp in sph_pairs]
        if fused_diffusion:   # the diffusion between fluid particles only, as sph/delta below
            coeffs.append(f"pair_coeff {FLUID} {FLUID} sph/taitwater/delta {tait} {f.density_diffusion:.10g}")
    split, background = None, ""
    if has_fluid and case.fluid.hydrostatic_split:   # the pairs without the hydrostatic pressure (pair sph/split)
        gv = der["gravity_vector"]
        pb = case.fluid.hydrostatic_split_background
        background = f" background {pb:.10g}" if pb > 0 else ""   # kept in the pairs (sph_common.h ramp)
        split = (f"{case.tank.depth:.10g} {case.fluid.rest_density:.10g} {case.fluid.sound_speed:.10g} "
                 f"{gv[0]:.10g} {gv[1]:.10g} {gv[2]:.10g}{background}")
        substyles.append(f"sph/split {split}")
        coeffs += [f"pair_coeff {tp} sph/split {der['kernel_support']:.10g}" for tp in sph_pairs]   # the same pairs
    if has_fluid and S and case.coupling.no_slip and case.coupling.no_slip_mode == "viscous":
        # no-slip grain surface in the viscous term only: the mirrored velocity of fix sph/moving (pair sph/noslip)
        substyles.append(f"sph/noslip integrate_surface {visc_model}")
        coeffs.append(f"pair_coeff {FLUID} {S} sph/noslip {visc_coef} {der['kernel_support']:.10g}")
    if has_fluid and case.fluid.density_diffusion > 0 and not fused_diffusion:
        f = case.fluid
        variant = diffusion_variant(case, der)
        if f.density_diffusion_limiter != "none":
            variant += f" dissipative {f.density_diffusion_limiter}"
        substyles.append(f"sph/delta {variant}")
        coeffs.append(f"pair_coeff {FLUID} {FLUID} sph/delta {f.density_diffusion:.10g} "
                      f"{der['kernel_support']:.10g} {f.sound_speed:.10g}")
    if has_fluid and case.fluid.artificial_stress > 0:
        f = case.fluid
        substyles.append("sph/artstress")
        coeffs.append(f"pair_coeff {FLUID} {FLUID} sph/artstress {f.rest_density:.10g} {f.sound_speed:.10g} "
                      f"{f.artificial_stress:.10g} {f.artificial_stress_exponent:.10g} "
                      f"{der['kernel_support']:.10g} {f.spacing:.10g}")
    if has_fluid and grains:
        pressure = [g for g in grains if g.mlj.get("pressure")]
        plain = [g for g in grains if g.mlj and not g.mlj.get("pressure")]
        substyles += (["mlj"] if plain else []) + (["mlj/pressure"] if pressure else [])
        for g in grains:
            p = g.mlj
            if not p:
                continue
            extra = ""
            if p["friction"] > 0:
                extra += f" friction {p['friction']:.10g} {p['friction_slope']:.10g}"
            if p["damping"] > 0:
                extra += f" damping {p['damping']:.10g}"
            if p.get("pressure"):   # section 5.5: reference force from the fluid particle's pressure
                q = p["pressure"]
                coeffs.append(f"pair_coeff {FLUID}*{BOUNDARY} {g.type} mlj/pressure {p['psi_eq']:.10g} "
                              f"{p['d_w0']:.10g} {p['D_w']:.10g} {q['ds']:.10g} {q['dim_exponent']} "
                              f"{q['rho0']:.10g} {q['c0']:.10g}{extra} floor {q['floor']:.10g} source {q['source']}")
                continue
            coeffs.append(f"pair_coeff {FLUID}*{BOUNDARY} {g.type} mlj {p['k']:.10g} {p['d_w0']:.10g} "
                          f"{p['D_w']:.10g}{extra}")
    if grains:
        substyles.append("granular")
        last = FIRST_GRAIN + len(grains) - 1
        grain_types = f"{FIRST_GRAIN}*{last}" if has_fluid else "*"   # dry: all (empty fluid types too)
        coeffs.append(f"pair_coeff {grain_types} {grain_types} granular {granular_model(case, system)}")
    if not substyles:
        raise ValueError("the case has neither fluid nor grains: nothing to simulate")
    coeffs.insert(0, "pair_coeff * * none") if len(substyles) > 1 else None
    pair_style = substyles[0] if len(substyles) == 1 else "hybrid/overlay " + " ".join(substyles)
    if len(substyles) == 1:
        coeffs = [c.replace(f" {substyles[0].split()[0]} ", " ", 1) for c in coeffs]
    skin = 0.3 * der.get("spacing", min((g.radius for g in grains), default=0.01))
    # binned lists sized by the longest cut-off; when a grain's cut-off (fluid-grain D_w + r_s, or the granular
    # contact 2 r_s) is much longer than the SPH support, per-type-pair stencils ("multi") keep the fluid-fluid
    # search small (AA3D, r_s = 3 ds: a list build 3.5-4.5x cheaper on the benchmarks/settling_speed.py case)
    sph_cut = der.get("kernel_support", 0.0)
    mlj_cut = max((g.mlj.get("D_w", 0.0) + g.radius for g in grains if g.mlj), default=0.0)
    contact_cut = 2.0 * max((g.radius for g in grains), default=0.0)
    style = "multi" if sph_cut and max(mlj_cut, contact_cut) > 1.5 * sph_cut else "bin"
    neighbor = [f"neighbor        {skin:.6g} {style}", "neigh_modify    every 1 delay 0 check yes"]
    if has_fluid:
        neighbor.append(f"neigh_modify    exclude type {BOUNDARY} {BOUNDARY}")
    if S:   # surface particles: no pairs within a body, none with the grain centres (granular only)
        neighbor.append(f"neigh_modify    exclude type {S} {S}")
        for g in grains:
            neighbor.append(f"neigh_modify    exclude type {g.type} {S}")
    for g in grains:   # a load cell measures the fluid force only: no contact with fixed supports (5.2.3)
        if g.load_cell:
            for s in grains:
                if s.fixed and s.type != g.type:
                    neighbor.append(f"neigh_modify    exclude type {min(g.type, s.type)} {max(g.type, s.type)}")
    # domain decomposition: the default even grid splits the box, not the particles (AA3D on 2 ranks: the z cut
    # leaves 46656 / 34273 atoms, and sph/delta's two communications inside the pair step make the light rank wait);
    # one static shift balance by atom count before the first run gives the same results up to round-off and
    # 5-22% (median 17%) more steps/s there (benchmarks/settling_speed.py case, 200 steps). A no-op on one rank.
    neighbor.append(f"balance         1.0 shift {'xyz' if d == 3 else 'xy'} 20 1.01")

    # fixes
    g_vec = der["gravity_vector"]
    gmag = math.sqrt(sum(c * c for c in g_vec))
    fixes = []
    if has_fluid:
        fixes.append("fix             integrate_fluid fluid sph")
        fixes.append("fix             integrate_boundary boundary sph/stationary")
        if S:   # surface particles: density from the surrounding fluid's pressure (Adami et al. 2012),
            # velocity (vest) from the rigid motion
            gv = der["gravity_vector"]
            fixes.append(f"fix             integrate_surface grain_surface sph/moving extrapolate fluid "
                         f"{case.fluid.rest_density:.10g} {case.fluid.sound_speed:.10g} "
                         f"{der['kernel_support']:.10g} {gv[0]:.10g} {gv[1]:.10g} {gv[2]:.10g}"
                         + ((" noslip" + (" viscous" if case.coupling.no_slip_mode == "viscous" else ""))
                            if case.coupling.no_slip else "")
                         + (f" hydro {case.tank.depth:.10g}{background}" if split else ""))
        fixes.append("fix             vestsync all sph/vestsync")
        if split:   # the hydrostatic pressure the pairs leave out: -grad p_H / rho, and the grains' buoyancy
            fixes.append(f"fix             hydrostatic_fluid fluid sph/hydrostatic {split}")
            if grains:
                fixes.append(f"fix             hydrostatic_grains grains sph/hydrostatic {split} grain")
    if has_fluid and case.fluid.xsph_epsilon > 0:
        fixes.append(f"fix             xsph fluid sph/xsph {case.fluid.xsph_epsilon:.10g} {der['kernel_support']:.10g}")
    if has_fluid and case.fluid.shifting > 0:   # particle shifting (Lind et al. 2012), fix_sph_shift.md
        fixes.append(f"fix             shift fluid sph/shift {case.fluid.shifting:.10g} {der['kernel_support']:.10g} "
                     f"{case.fluid.spacing:.10g} sph_support")
    if has_fluid and case.fluid.shepard_every > 0:
        fixes.append(f"fix             shepard fluid sph/shepard {case.fluid.shepard_every} {der['kernel_support']:.10g}")
    if gmag > 0:
        fixes.append(f"fix             gravity mobile gravity {gmag:.10g} vector "
                     f"{g_vec[0] / gmag:.10g} {g_vec[1] / gmag:.10g} {g_vec[2] / gmag:.10g}")
    for w in system.walls:
        fixes += region_command(f"wall{w.index}", w.region, d)
        p = w.params
        if has_fluid and w.kind != "solid":
            rows = None
            if p.get("support") == "kernel":   # the missing boundary-particle rows (builder._kernel_wall_params)
                gw = p["gravity"]
                rows = (f"law kpress {p['rho0']:.10g} {p['c_s']:.10g} {p['kernel_support']:.10g} "
                        f"{p['spacing']:.10g} {p['m_w']:.10g} {p['rows']} {gw[0]:.10g} {gw[1]:.10g} {gw[2]:.10g} "
                        f"{p['surface']:.10g}")
            # kernel support: the kind's law is the barrier below the first layer, the rows a second fix
            if w.kind == "mlj":
                law = f"law mlj {p['k']:.10g} {p['d_w0']:.10g} {p['D_w']:.10g}"
            else:
                law = (f"law kgrad {p['m_w']:.10g} {p['rho_f']:.10g} {p['rho_w']:.10g} {p['h']:.10g} "
                       f"{p['c_s']:.10g}")
            fixes.append(f"fix             fluidwall{w.index} fluid wall/mlj wall{w.index} {law}")
            fixes.append(f"fix_modify      fluidwall{w.index} energy yes")
            if rows:
                fixes.append(f"fix             fluidwall{w.index}rows fluid wall/mlj wall{w.index} {rows}")
                fixes.append(f"fix_modify      fluidwall{w.index}rows energy yes")
        if w.grains and grains:
            fixes.append(f"fix             grainwall{w.index} grains wall/gran/region granular "
                         f"{granular_model(case, system, wall=True)} region wall{w.index}")
    stages_at: dict[float, list[str]] = {0.0: []}
    files: dict[str, str] = {}
    disc = " disc" if d == 2 else ""
    for g in grains:
        if g.load_cell:
            a = g.load_cell["anchor"]
            comps = [f"{a[i]:.10g}" if i < d else "NULL" for i in range(3)]
            fixes.append(f"fix             loadcell{g.index} grain{g.index} spring tether "
                         f"{g.load_cell['stiffness']:.10g} {' '.join(comps)} 0.0")
        if g.fixed or g.hold_until >= case.run.time:
            continue
        t = round(g.hold_until / dt) * dt
        cmds = stages_at.setdefault(t, [])
        if S:
            # one rigid body (grain centre + surface particles) with the grain's exact mass and inertia
            # (the surface particles' masses are SPH weights, not inertia): fix rigid infile
            fname = f"rigid_grain{g.index}.txt"
            c = g.centers[0]
            inertia = (0.5 if d == 2 else 0.4) * g.mass * g.radius ** 2
            files[fname] = ("# lmpsed: grain rigid body, ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz "
                            "vxcm vycm vzcm lx ly lz ix iy iz\n1\n"
                            f"1 {g.mass:.12g} {c[0]:.12g} {c[1]:.12g} {c[2]:.12g} {inertia:.12g} "
                            f"{inertia:.12g} {inertia:.12g} 0 0 0 {g.velocity[0]:.12g} {g.velocity[1]:.12g} "
                            f"{g.velocity[2]:.12g} 0 0 0 0 0 0\n")
            cmds.append(f"fix             integrate_grain{g.index} grain{g.index}_body rigid single "
                        f"infile {fname}")
        else:
            cmds.append(f"fix             integrate_grain{g.index} grain{g.index} nve/sphere{disc}")
        if any(abs(v) > 0 for v in g.velocity) and not S:   # (rigid body: its vcm in the infile)
            cmds.append(f"velocity        grain{g.index} set {g.velocity[0]:.10g} {g.velocity[1]:.10g} "
                        f"{g.velocity[2]:.10g}")
    if d == 2:
        fixes.append("fix             plane all enforce2d")

    # output: per-step thermo and the time-series variables
    variables, outputs = {}, []
    axes = "xyz"[:d]
    for g in grains:
        if len(g.centers) != 1:
            continue
        for quant, fn in (("position", "xcm"), ("velocity", "vcm"), ("force_total", "fcm")):
            # the force on a boundary-particle grain acts on its surface particles: sum over the whole body
            grp = f"grain{g.index}_body" if (S and fn == "fcm") else f"grain{g.index}"
            for ax in axes:
                name = f"g{g.index}_{fn}_{ax}"
                outputs.append(f"variable        {name} equal {fn}({grp},{ax})")
                variables[f"grain{g.index}/{quant}_{ax}"] = name
        if g.load_cell:
            for i, ax in enumerate(axes):
                name = f"g{g.index}_lc_{ax}"
                outputs.append(f"variable        {name} equal f_loadcell{g.index}[{i + 1}]")
                variables[f"grain{g.index}/load_cell_force_{ax}"] = name
    if has_fluid:
        outputs.append("compute         ke_fluid fluid ke")
        outputs.append("variable        ke_fluid equal c_ke_fluid")
        variables["fluid/kinetic_energy"] = "ke_fluid"
        outputs.append("variable        n_fluid equal count(fluid)")
        variables["fluid/count"] = "n_fluid"
        # energy budget of the water: gravitational potential energy of the fluid, -m g.x, and the elastic
        # (compression) energy of the Tait EOS, sum m e(rho) with e = int_rho0^rho p/rho'^2 drho' =
        # B/rho0 (x^6/6 + 1/x - 7/6), x = rho/rho0 (fluid and boundary particles); wall-law energies below
        gx, gy, gz = (f"{c:.10g}" for c in g_vec)
        outputs.append(f"variable        pe_fluid equal -mass(fluid)*(({gx})*xcm(fluid,x)+({gy})*xcm(fluid,y)"
                       f"+({gz})*xcm(fluid,z))")
        variables["fluid/potential_energy"] = "pe_fluid"
        rho0, B = case.fluid.rest_density, der["tait_B"]
        outputs.append("compute         rho_sph all sph/rho/atom")
        outputs.append(f"variable        e_tait atom mass*{B / rho0:.12g}*((c_rho_sph/{rho0:.10g})^6/6"
                       f"+{rho0:.10g}/c_rho_sph-7/6)")
        outputs.append("compute         e_tait all reduce sum v_e_tait")
        outputs.append("variable        e_tait_sum equal c_e_tait")
        variables["sph/elastic_energy"] = "e_tait_sum"
        for w in system.walls:
            rows = f"+f_fluidwall{w.index}rows" if w.params.get("support") == "kernel" else ""
            outputs.append(f"variable        e_wall{w.index} equal f_fluidwall{w.index}{rows}")
            variables[f"walls/wall{w.index}_energy"] = f"e_wall{w.index}"
    thermo_every = max(1, int(round(case.run.thermo_interval / dt)))
    outputs.append(f"thermo          {thermo_every}")
    cols = ["step", "time", "atoms", "ke", "pe"] + [f"v_{v}" for v in list(variables.values())[:6]]
    outputs.append(f"thermo_style    custom {' '.join(cols)}")
    for i, (name, expr) in enumerate(case.output.timeseries.items(), start=1):
        outputs.append(f"variable        user{i} equal {expr}")
        variables[name] = f"user{i}"
    every = case.output.dump_every
    if case.run.dump_interval > 0:
        every = max(1, int(round(case.run.dump_interval / dt)))
    if every > 0:
        outputs.append(f"dump            particles all custom {every} dump.lammpstrj "
                       f"{' '.join(case.output.dump_quantities)}")
        outputs.append("dump_modify     particles sort id")

    steps_total = int(math.ceil(case.run.time / dt - 1e-9))
    times = sorted(stages_at)
    stages = []
    for i, t0 in enumerate(times):
        t1 = times[i + 1] if i + 1 < len(times) else steps_total * dt
        n = int(round((t1 - t0) / dt))
        if n <= 0 and i + 1 < len(times):
            continue
        name = "start" if i == 0 else f"release at t = {t0:.6g} s"
        stages.append(Stage(name, max(n, 0), stages_at[t0]))

    derived_comment = "\n".join(f"#   {k} = {v}" for k, v in der.items() if not isinstance(v, dict))
    tmpl = Template((TEMPLATES / "coupled.lmp").read_text())
    setup = tmpl.substitute(
        title=f"{case.case.name}: {case.case.description}".strip().rstrip(":"),
        version=version, source=source, deck_name="in.lmpsed", derived_comment=derived_comment,
        dimension=d,
        boundary=" ".join("p" if p else "f" for p in system.periodic) + (" p" if d == 2 else ""),
        plugin_line=f"plugin load     {plugin_path}" if plugin_path else "# (no plugin styles needed)",
        data_file=DATA_FILE, masses="\n".join(masses), groups="\n".join(groups),
        pair_style=pair_style, pair_coeffs="\n".join(coeffs), neighbor="\n".join(neighbor),
        dt=f"{dt:.10g}", fixes="\n".join(fixes), output="\n".join(outputs),
    )
    return Deck(setup, stages, dt, data_file(system), variables, files)
