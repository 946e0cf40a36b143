"""Case files: the scenario format of ``cases/*.toml``, validated before anything runs.

A case is plain TOML with these tables (all quantities SI; derived LAMMPS coefficients are never written by
hand, the deck generator computes them from these physical parameters):

``[case]``       name, description, dimension (2 or 3), reference (free text: where the setup comes from)
``[domain]``     lo, hi (m) of the simulation box; periodic (one bool per axis)
``[gravity]``    magnitude (m/s^2) and direction (unit vector, normalised here) or slope (tilt about the
                 out-of-plane axis, so a flume's slope is a tilted gravity: direction = (sin a, -cos a))
``[fluid]``      SPH water: rest_density, sound_speed, spacing (ds), smoothing_ratio (h/ds), alpha
                 (artificial viscosity), viscosity ("artificial" or "morris" with dynamic_viscosity), and
                 ``[[fluid.blocks]]`` of water (lo, hi, hydrostatic, surface, velocity, profile)
``[tank]``       shorthand for a rectangular tank: water block + side walls of fixed particles + a bottom of
                 the chosen kind (particles, mlj or kgrad); expands into fluid blocks and walls
``[[walls]]``    walls: ``kind = "particles"`` (layers of fixed fluid particles filling ``region``),
                 ``kind = "mlj"``/``"kgrad"`` (a force law on a LAMMPS region: plane, block, cylinder, prism,
                 union) with ``grains = true`` to let grains collide with it too, or ``kind = "solid"`` (grains only)
``[[inflow]]``   inlet buffers (lo, hi, velocity along +x, profile, surface); ``[[outflow]]`` sinks (a block region)
``[drive]``      periodic flume: a body force holding the bulk velocity (bulk_velocity, time_constant)
``[[grains]]``   DEM spheres: kind = "sphere" (center, radius) or "lattice" (region lo/hi, spacing, radius);
                 density, velocity, hold_until (s: fixed in place until then)
``[material]``   grain material (E, nu, friction, restitution); ``name = "granite"`` takes appendix A.1.5
``[coupling]``   fluid-grain MLJ law: d_w0_over_h, cutoff_over_h, psi_eq, reference_force (or stiffness), friction
``[run]``        time (s), dt ("auto" = eq. 4.46), cfl, output_interval (s), dump_interval (s), grain_substeps
                 (the grains' contacts evaluated N times per step)
``[output]``     extra named time series (LAMMPS expressions), dump_every (steps), dump_quantities, profiles (Shepard
                 lines), sections (flow depth and discharge)
``[analysis]``   the experiment (kind: a plug-in of :mod:`lmpsed.experiments`), reference values, averaging
                 window, and the experiment's own keys (its ``Options``, e.g. its instruments)

Unknown keys, wrong types and out-of-range values are refused with the field's dotted name and the allowed
range (:class:`CaseError`).
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, field_validator, model_validator

Pos = Annotated[float, Field(gt=0)]
NonNeg = Annotated[float, Field(ge=0)]
Vec = list[float]


class CaseError(ValueError):
    """A case file is malformed; the message names the field and the allowed values."""


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class CaseInfo(Strict):
    name: str
    description: str = ""
    dimension: Literal[2, 3]
    reference: str = ""


class Domain(Strict):
    lo: Vec
    hi: Vec
    periodic: list[bool] | None = None

    @model_validator(mode="after")
    def _check(self):
        if len(self.lo) != len(self.hi):
            raise ValueError("lo and hi must have the same length (the dimension)")
        for i, (a, b) in enumerate(zip(self.lo, self.hi)):
            if not b > a:
                raise ValueError(f"hi[{i}] = {b} must be greater than lo[{i}] = {a} (positive size)")
        return self


class Spinup(Strict):
    """A steeper tilt at the start: gravity at ``slope`` until ``until``, then turned linearly to the case's
    gravity.slope over ``ramp`` s (a bed set moving before the flow is eased to the slope measured: the transport
    of a bed in motion, which a bed at rest need not reach)."""
    slope: Annotated[float, Field(ge=-0.5, le=0.5)]     # rad
    until: Pos                                           # s
    ramp: NonNeg = 0.5                                   # s


class Gravity(Strict):
    magnitude: NonNeg = 9.81
    direction: Vec | None = None
    slope: Annotated[float, Field(ge=-0.5, le=0.5)] | None = None  # rad (tan ~ angle for small slopes)
    spinup: Spinup | None = None

    def slope_at(self, t: float) -> float:
        """The tilt (rad) at time t: the spin-up's, turned linearly to ``slope`` over its ramp."""
        a = self.slope or 0.0
        if self.spinup is None:
            return a
        sp = self.spinup
        frac = 1.0 if t >= sp.until + sp.ramp else 0.0 if t <= sp.until else (t - sp.until) / sp.ramp
        return sp.slope + (a - sp.slope) * frac


class Region(Strict):
    """A LAMMPS region described physically (m)."""
    style: Literal["block", "plane", "cylinder", "sphere", "prism", "union"]
    lo: Vec | None = None           # block, prism
    hi: Vec | None = None
    point: Vec | None = None        # plane: a point on it
    normal: Vec | None = None       # plane: normal pointing into the fluid side
    center: Vec | None = None       # cylinder (2 in-plane coords of its axis), sphere
    radius: Pos | None = None
    axis: Literal["x", "y", "z"] = "z"
    tilt: Vec | None = None         # prism xy xz yz
    regions: list["Region"] | None = None   # union members
    side: Literal["in", "out"] = "in"

    @model_validator(mode="after")
    def _check(self):
        need = {"block": ("lo", "hi"), "prism": ("lo", "hi", "tilt"), "plane": ("point", "normal"),
                "cylinder": ("center", "radius"), "sphere": ("center", "radius"), "union": ("regions",)}
        for f in need[self.style]:
            if getattr(self, f) is None:
                raise ValueError(f"region style '{self.style}' needs '{f}'")
        return self


def _check_profile(profile) -> None:
    """A [[height, factor], ...] profile (fluid blocks, inlets): at least two points, heights increasing."""
    z = [p[0] for p in profile]
    if len(z) < 2 or any(b <= a for a, b in zip(z, z[1:])):
        raise ValueError("profile: at least 2 [height, factor] pairs with increasing heights")


class FluidBlock(Strict):
    lo: Vec
    hi: Vec
    hydrostatic: bool = True
    surface: float | None = None   # free-surface height for the hydrostatic density (default: block top)
    velocity: Vec | None = None    # m/s, the block's initial velocity (default at rest)
    # [[height, factor], ...]: the velocity times a piecewise-linear factor of the height (constant beyond the
    # ends), e.g. a log-law start of a flume; as [[inflow]]'s profile
    profile: list[Annotated[list[float], Field(min_length=2, max_length=2)]] | None = None

    @model_validator(mode="after")
    def _check(self):
        for i, (a, b) in enumerate(zip(self.lo, self.hi)):
            if not b > a:
                raise ValueError(f"hi[{i}] = {b} must be greater than lo[{i}] = {a} (positive size)")
        if self.profile is not None:
            _check_profile(self.profile)
            if self.velocity is None:
                raise ValueError("profile: needs the block's velocity (the profile's factors multiply it)")
        return self


class Fluid(Strict):
    rest_density: Annotated[float, Field(gt=100, lt=20000)] = 998.21
    sound_speed: Pos
    spacing: Pos
    smoothing_ratio: Annotated[float, Field(ge=1.0, le=3.0)] = 1.5   # h / ds (thesis: 1.5)
    alpha: Annotated[float, Field(ge=0, le=1)] = 0.01                # artificial viscosity (4.25)
    viscosity: Literal["artificial", "morris"] = "artificial"
    dynamic_viscosity: Annotated[float, Field(ge=0)] = 1.0e-3          # Pa s, for "morris"
    # enhancements of section 4.2.4 and the cure for pressure noise (plugin styles; 0 = off = plain LAMMPS; the density
    # diffusion is on by default: with run.cfl = 0.0625 the defaults that keep a plain 2D dam break running)
    xsph_epsilon: Annotated[float, Field(ge=0, le=1)] = 0.0             # XSPH (4.32), thesis: 0.5
    artificial_stress: Annotated[float, Field(ge=0, le=1)] = 0.0        # epsilon of (4.27-4.31), thesis: 0
    artificial_stress_exponent: Annotated[float, Field(gt=0, le=12)] = 4.0
    density_diffusion: Annotated[float, Field(ge=0, le=1)] = 0.1        # delta-SPH coefficient, usual 0.1
    density_diffusion_variant: Literal["antuono", "molteni", "fourtakas"] = "fourtakas"
    # keep the density diffusion from raising the Tait elastic energy (pair sph/delta keyword dissipative):
    # "pair": each pair's flux only from the denser to the lighter particle; "global" (fourtakas): the pairs
    # that raise the energy are scaled by one factor <= 1 so that their sum never does; "none": as published
    density_diffusion_limiter: Literal["none", "pair", "global"] = "none"
    # true: the SPH pairs act with p - p_H only, p_H the Tait-consistent hydrostatic pressure below the tank's
    # water level; -grad p_H / rho is added as a body force and the grains get Archimedes' upthrust of their
    # submerged volume (pair sph/split, fix sph/hydrostatic). Tanks with a particle bottom only.
    hydrostatic_split: bool = False
    # Pa, with the split: the pressure the pairs keep where p_H exceeds 3/2 of it (near the surface they keep the
    # whole pressure, in between a smooth ramp; sph_common.h). Without it the water around a moving body sits at
    # p' ~ 0 and nothing pushes it back onto the body: a void opens behind it (measured behind a falling sphere).
    # 0 = the whole column split off.
    hydrostatic_split_background: Annotated[float, Field(ge=0)] = 0.0
    # particle shifting (Lind et al. 2012, fix sph/shift): coefficient A of D = A h U dt (h = smoothing_ratio ds,
    # half the kernel support), usual 1-6; 0 = off.
    # Moves the water down the gradient of the particle concentration, towards a uniform arrangement (free surface:
    # along it only); not in the thesis
    shifting: Annotated[float, Field(ge=0, le=10)] = 0.0
    shepard_every: Annotated[int, Field(ge=0)] = 0                      # steps between Shepard resets, 0 = off
    # walls of fixed particles: "continuity" (their density from the continuity equation, fix sph/stationary),
    # "extrapolate" (their pressure from the water's, Adami, Hu & Adams 2012, eq. 27: fix sph/moving extrapolate),
    # "no_slip" (that, and the mirrored velocity 2 v_w - <v_f> in the viscous term, Adami et al. eq. 23: pair
    # sph/noslip; without it a plain wall at rest lets the water slip, measured 0.66 ds in a 2D Poiseuille flow)
    wall_model: Literal["continuity", "extrapolate", "no_slip"] = "continuity"
    # turbulence closure of a free-surface flow over a bed (pair sph/mixing_length): Prandtl's mixing-length eddy
    # viscosity with the free-surface damping of Nezu & Nakagawa (1993), nu_t = l^2 |S|, l = kappa y sqrt(1 - y / H),
    # y the height above turbulence_bed (m, e.g. the crests of a bed of grains), H = turbulence_depth (m, the flow
    # depth; in a periodic flume fixed by the water's volume), |S| the SPH strain rate; added to the viscous term
    # between fluid particles (Morris form). "none": the viscosity of the model alone
    turbulence: Literal["none", "mixing_length"] = "none"
    turbulence_kappa: Annotated[float, Field(gt=0.1, le=1.0)] = 0.41     # von Karman's constant
    turbulence_bed: float | None = None
    turbulence_depth: Pos | None = None
    blocks: list[FluidBlock] = []

    @model_validator(mode="after")
    def _turbulence(self):
        if self.turbulence == "mixing_length" and (self.turbulence_bed is None or self.turbulence_depth is None):
            raise ValueError("turbulence = 'mixing_length' needs turbulence_bed (m, the bed level) and "
                             "turbulence_depth (m, the flow depth H > 0)")
        return self


class Tank(Strict):
    """A rectangular tank: water of ``length`` x (``width``) x ``depth`` from the origin, walls outside it."""
    length: Pos
    depth: Pos
    width: Pos | None = None
    wall_height: Pos | None = None       # side walls up to this height (default: depth)
    wall_layers: Annotated[int, Field(ge=1, le=6)] = 3      # >= kernel support 2h = 3 ds
    bottom: Literal["particles", "mlj", "kgrad"] = "kgrad"
    bottom_layers: Annotated[int, Field(ge=1, le=6)] = 3
    # force-law bottom (mlj, kgrad): "law" = the thesis' law alone carries the column (section 5.2.2); "kernel" =
    # the bottom gives each fluid particle within the kernel support the SPH pressure force of the boundary-particle
    # rows missing below it (fix wall/mlj law kpress, the particle's own pressure), see Wall.support
    bottom_support: Literal["law", "kernel"] = "law"


class Wall(Strict):
    kind: Literal["particles", "mlj", "kgrad", "solid"]   # solid: acts on grains only
    region: Region          # kind "particles": a block, filled with fixed particles on the fluid lattice
    grains: bool = True                    # grains collide with it too (fix wall/gran/region)
    psi_eq: Annotated[float, Field(gt=0, lt=1)] = 0.5    # d_weq / d_w0 (section 5.2.2: 1/2)
    reference_force: Pos | Literal["water_column"] = "water_column"
    water_column: Pos | None = None        # m of water above the wall (default: the tank depth)
    # mlj/kgrad: "law" = the force law alone carries the water (thesis); "kernel" = the wall also supplies the SPH
    # pressure force of the boundary-particle rows missing behind it (law kpress: rows at ds/2, 3ds/2, ... behind
    # the plane at the hydrostatic pressure of their depth, against the particle's own Tait pressure), plus the
    # kind's own law (mlj or kgrad) as a barrier below the first layer, zero from the first layer (ds/2) up
    support: Literal["law", "kernel"] = "law"
    d_w0_over_h: Annotated[float, Field(gt=0, le=5)] = 1.0   # mlj: zero-force distance d_w0 / h (section 5.4.2: 1)
    # the wall's friction on the fluid (4.133): F_Rv = -mu_v |F_n| tanh(eta v_t) e_t, and a normal damping (4.49)
    friction: Annotated[float, Field(ge=0, le=10)] = 0.0     # mu_v (-)
    friction_slope: Annotated[float, Field(ge=0, le=1000)] = 0.0   # eta (s/m)
    damping: NonNeg = 0.0                  # N s/m


class Inflow(Strict):
    """An inlet (``fix sph/inflow``): the box ``lo``..``hi`` is a buffer of water particles on the fluid lattice that
    moves at ``velocity`` along +x (the flow axis), at the hydrostatic density of ``surface``; a buffer particle that
    leaves the box downstream becomes fluid, and a new one enters at its upstream face in the same row (section
    4.2.6.1, the buffer layers of DualSPHysics). The box must be at least the kernel support long."""
    lo: Vec
    hi: Vec
    velocity: Pos                          # m/s along +x
    # [[height, factor], ...]: the velocity times a piecewise-linear factor of the height (default uniform)
    profile: list[Annotated[list[float], Field(min_length=2, max_length=2)]] | None = None
    surface: float | None = None           # m, water level for the hydrostatic density (default: hi's height)

    @model_validator(mode="after")
    def _check(self):
        for i, (a, b) in enumerate(zip(self.lo, self.hi)):
            if not b > a:
                raise ValueError(f"hi[{i}] = {b} must be greater than lo[{i}] = {a} (positive size)")
        if self.profile is not None:
            _check_profile(self.profile)
        return self


class Outflow(Strict):
    """A particle sink (``fix sph/outflow``): fluid particles that enter ``region`` (a block) are deleted and
    counted (section 4.2.6.2). It must lie inside the domain: a particle lost anywhere else stops the run."""
    region: Region

    @model_validator(mode="after")
    def _check(self):
        if self.region.style != "block" or self.region.side != "in":
            raise ValueError("outflow.region: a block with side = 'in'")
        return self


class Drive(Strict):
    """A body force along +x that holds the water's bulk velocity (``fix flow/drive``, a PI controller with one time
    constant) in a periodic flume; with gravity.slope the drive adds to the slope's share of gravity."""
    bulk_velocity: Pos | None = None       # m/s, target of sum m v_x / sum m over the fluid
    discharge: Pos | None = None           # m^2/s (2D; 3D m^3/s): the target is discharge * L / water volume
    time_constant: Pos = 0.1               # s

    @model_validator(mode="after")
    def _check(self):
        if (self.bulk_velocity is None) == (self.discharge is None):
            raise ValueError("give either bulk_velocity or discharge")
        return self


class Profile(Strict):
    """Probe points (``compute sph/probe``): Shepard interpolation of velocity, density and pressure of the water at
    ``points`` points on the line from ``start`` to ``end``, or on the grid of ``grid`` = [nx, ny(, nz)] points with
    the corners ``start`` and ``end`` (x fastest), sampled every run.output_interval into timeseries.h5
    (``profiles/<name>``: samples x points x columns)."""
    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_]+$")]
    start: Vec
    end: Vec
    points: Annotated[int, Field(ge=2, le=10000)] | None = None
    grid: list[Annotated[int, Field(ge=1, le=10000)]] | None = None

    @model_validator(mode="after")
    def _check(self):
        if (self.points is None) == (self.grid is None):
            raise ValueError("give either points (a line) or grid (a grid of points)")
        return self
    # "shepard": sum f V W / sum V W (the thesis, section 5.4.3); "linear": the first-order (moving least squares)
    # fit, exact for a linear field also where the kernel is cut by a wall or the surface
    interpolation: Literal["shepard", "linear"] = "shepard"


class Section(Strict):
    """A cross-section x = ``x`` of the flow: flow depth (water volume in the slab |x' - x| < width/2 per slab width,
    per unit width in 3D) and discharge (sum of V_i u_i over the slab per slab width) as time series
    ``sections/<name>/depth`` and ``sections/<name>/discharge`` (m, m^2/s)."""
    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_]+$")]
    x: float
    width: Pos | None = None               # m (default: 2 fluid.spacing)


class Grain(Strict):
    """A grain (sphere), a lattice of grains, or a packed bed read from a file (``kind = "bed"``, ``file`` = an
    ``.npz`` of :func:`lmpsed.dem.bed.save_bed`, relative to the case file or absolute; its positions are
    shifted by ``offset``; radius and density come from the file unless given). All grains of one entry are
    one LAMMPS type; ``fixed``, ``hold_until`` and ``velocity`` apply to all of them."""
    kind: Literal["sphere", "lattice", "bed"] = "sphere"
    center: Vec | None = None
    radius: Pos | None = None         # bed: the file's (per-grain) radii
    density: Annotated[float, Field(gt=0, lt=30000)] | None = None   # bed: the file's density
    file: str | None = None           # bed: .npz path
    offset: Vec | None = None         # bed: translation of the file's positions [m]
    velocity: Vec | None = None
    hold_until: NonNeg = 0.0          # s: held fixed (still acting on the fluid) until then
    fixed: bool = False               # never moves (e.g. a close-packed support)
    lo: Vec | None = None             # lattice
    hi: Vec | None = None
    spacing: Pos | None = None

    @model_validator(mode="after")
    def _check(self):
        if self.kind == "sphere" and self.center is None:
            raise ValueError("a grain of kind 'sphere' needs 'center'")
        if self.kind == "lattice" and (self.lo is None or self.hi is None):
            raise ValueError("a grain of kind 'lattice' needs 'lo' and 'hi'")
        if self.kind == "bed" and not self.file:
            raise ValueError("a grain of kind 'bed' needs 'file' (an .npz from lmpsed.dem.bed.save_bed)")
        if self.kind != "bed" and (self.radius is None or self.density is None):
            raise ValueError(f"a grain of kind '{self.kind}' needs 'radius' and 'density'")
        if self.kind != "bed" and (self.file is not None or self.offset is not None):
            raise ValueError("'file' and 'offset' are for grains of kind 'bed' only")
        return self


class Material(Strict):
    """Grain material (appendix A.1). Give ``youngs_modulus`` directly, or ``penetration_ratio`` (delta_max / r)
    and ``impact_velocity`` to soften it for the time step (section 4.3.7, eqs. 4.109-4.112)."""
    name: str = "custom"
    youngs_modulus: Pos | None = None          # default 60e9 (granite, A.1.5)
    penetration_ratio: Annotated[float, Field(gt=0, le=0.2)] | None = None
    impact_velocity: Pos = 1.0                 # m/s: design impact speed for the contact time and softening
    poisson: Annotated[float, Field(gt=-1, lt=0.5)] = 0.25
    friction: Annotated[float, Field(ge=0, le=10)] = 0.7
    restitution: Annotated[float, Field(gt=0, le=1)] = 0.5
    rolling_friction: Annotated[float, Field(ge=0, le=1)] = 0.001

    @model_validator(mode="after")
    def _check(self):
        if self.youngs_modulus is not None and self.penetration_ratio is not None:
            raise ValueError("give either youngs_modulus or penetration_ratio, not both")
        return self

    def effective_youngs_modulus(self, radius: float, density: float) -> float:
        if self.penetration_ratio is None:
            return self.youngs_modulus or 60e9
        from . import physics
        return float(physics.youngs_modulus_for_penetration(radius, density, self.impact_velocity,
                                                            self.penetration_ratio, self.poisson))


class Coupling(Strict):
    """Fluid-grain coupling. ``method = "mlj"`` (default, the thesis): the MLJ force law between fluid particles
    and the grain centre (section 4.4.1, eq. 5.1), parameterised by the fields below. ``method =
    "boundary_particles"``: the grain surface is resolved by SPH boundary particles (shells at r_s - ds/2,
    r_s - 3ds/2, ...) that move with the grain as one rigid body (LAMMPS ``fix rigid``) and take part in the SPH
    momentum and continuity equations like the tank's wall particles; the fluid force on the grain is then the
    SPH pressure and viscous force on them, with no force-law parameter (the MLJ fields are ignored). ``method =
    "unresolved"``: grains smaller than or like the SPH particles (a packed bed at ds ~ d/2) immersed in the water,
    which flows through them: each grain feels the pressure-gradient force -V grad p (in still water its upthrust, rho g V)
    and the drag 0.5 rho C_D A |u_r| u_r of the water's Shepard-interpolated velocity (Dallavalle's C_D(Re)), the
    water the opposite force (pair sph/dem/drag; no force-law parameter, the MLJ fields are ignored)."""
    method: Literal["mlj", "boundary_particles", "unresolved"] = "mlj"
    # unresolved: the drag of a grain among others, "di_felice" (Di Felice 1994: times eps^-chi of the local
    # fluid fraction, from the grains' solid fraction around it; src_plugins/pair_sph_dem_drag.md) or "none"
    # (a single grain's)
    hindrance: Literal["none", "di_felice"] = "none"
    fixed_grains_drag: bool = False   # unresolved: fixed grains (a rough base) hold the water in their pores by drag
    # unresolved: C_L of the shear lift 0.5 rho C_L A (u_top^2 - u_bottom^2) on each grain (Wiberg & Smith 1985,
    # Water Resour. Res. 21: C_L = 0.2), from the water's velocity gradient at the grain; 0 = no lift
    lift_coefficient: Annotated[float, Field(ge=0, le=2)] = 0.0
    # unresolved: the drag (with its fluctuations; not the lift, not the pressure-gradient force) times this factor
    # (pair sph/dem/drag drag_factor): for measuring how the flow near a bed of grains depends on the drag closure
    # (a bed's exposed grains are sheltered by their neighbours, which a single grain's drag lacks); 1 = the closure
    # as written, (0, 10]
    drag_factor: Annotated[float, Field(gt=0, le=10)] = 1.0
    # unresolved: "exposure" = a bed's grains sheltered below the zero plane (pair sph/dem/drag exposure): the
    # part of a grain's frontal area above the plane takes the single grain's drag in the water above it, the
    # rest the (hindered) drag of the water below (Wiberg & Smith 1987's exposed area); the plane lies
    # zero_plane_depth grain diameters below fluid.turbulence_bed (the bed's mean crest; Jackson 1981, J. Fluid
    # Mech. 111: the zero-plane displacement of a rough bed 0.2-0.3 d below the crests). A flume periodic along
    # the bed with fluid.turbulence = "mixing_length"; "none" = every grain's drag as written
    sheltering: Literal["none", "exposure"] = "none"
    zero_plane_depth: Annotated[float, Field(ge=0, le=2)] = 0.25
    # unresolved: support radius [m] of the kernel over which a grain takes the water's velocity, pressure gradient
    # and solid fraction (the averaging volume of CFD-DEM's locally averaged equations, Anderson & Jackson 1967);
    # None = the larger of the water's kernel support 2h and 1.5 grain diameters. Fixed, it makes the coupling the
    # same model at every ds (a support below a grain's diameter puts a grain's own volume at its centre: solid
    # fraction > 1); >= 2h, <= 0.5 m
    coarse_graining_radius: Annotated[float, Field(gt=0, le=0.5)] | None = None
    # unresolved: the water's velocity that a grain's drag and lift see: "kernel" (the Shepard average over the
    # support above) or "layer" (the whole domain's water velocity profile across the bed, bins of fluid.spacing,
    # at the grain's height: the horizontally averaged velocity of DEM-RANS transport models, without the water
    # that the grain's own drag slows; a domain periodic along the bed only)
    velocity_averaging: Literal["kernel", "layer"] = "kernel"
    # unresolved: the near-bed turbulent fluctuation of the water's velocity at each grain, which the mixing-length
    # water does not resolve (Nezu & Nakagawa 1993 intensities from u* = sqrt(g H sin(slope)), H and the bed level
    # of fluid.turbulence_*; time scale kappa d / u*; src_plugins/pair_sph_dem_drag.md): needs gravity.slope > 0
    # and fluid.turbulence = "mixing_length"; fluctuation_seed picks the realisation; the two model choices made
    # there as factors, for measuring what they do: fluctuation_time_factor multiplies the time scale kappa d / u*,
    # fluctuation_decay_factor the amplitudes' decay length d into the bed
    turbulent_fluctuations: bool = False
    fluctuation_seed: Annotated[int, Field(ge=1, le=2**31 - 1)] = 1
    fluctuation_time_factor: Annotated[float, Field(gt=0, le=100)] = 1.0
    fluctuation_decay_factor: Annotated[float, Field(gt=0, le=100)] = 1.0
    no_slip: bool = False     # boundary_particles: surface velocity seen by the fluid 2 v_b - <v_f> (Adami et al. 2012)
    # where the no-slip velocity enters: "viscous" (the viscous term only, as Adami et al. 2012; pair sph/noslip),
    # "full" (vest itself: the viscous term and the continuity equation, lmpsed's first version)
    no_slip_mode: Literal["viscous", "full"] = "viscous"
    # water around a submerged grain laid out in shells at r_s + gap + k ds (k < kernel support / ds; gap ds/2 for
    # boundary particles, psi_eq d_w0 for mlj) instead of the plain lattice, so that the hole it leaves is the
    # grain's volume; None = on for boundary_particles, off for mlj
    body_fitted_fluid: bool | None = None
    # the initial water: removed inside the grains ("radius"), or also within the law's equilibrium distance of their
    # surface ("equilibrium", mlj: a packed bed whose pores are smaller than the law's reach)
    fluid_clearance: Literal["radius", "equilibrium"] = "radius"
    d_w0_over_h: Annotated[float, Field(gt=0, le=5)] = 1.0
    cutoff_over_h: Annotated[float, Field(gt=0, le=5)] | None = None   # D_w/h; default = d_w0 (repulsive only)
    psi_eq: Annotated[float, Field(gt=0, lt=1)] = 0.5                  # d_weq / h
    reference_force: Pos | Literal["hydrostatic", "dynamic", "pressure", "pressure_hydrostatic"] = "dynamic"   # pressure*: mlj/pressure (5.5)
    reference_velocity: Pos | None = None     # m/s for "dynamic" (default: the grain's unhindered terminal velocity)
    # k [N] of the law given directly instead of a reference force (the thesis' low-resolution runs, section 6.2: 600 N in
    # 2D, 6.3: 3 N in 3D); the reference force is then k ((d_w0 - d_weq) / (d_w0 + r_s))^4 of each grain (8.28)
    stiffness: Pos | None = None
    friction: NonNeg = 0.0                    # mu_v (4.133)
    friction_slope: NonNeg = 0.0              # eta (s/m)
    damping: NonNeg = 0.0                     # N s/m normal damping coefficient

    @model_validator(mode="after")
    def _check(self):
        if self.cutoff_over_h is not None and self.cutoff_over_h < self.d_w0_over_h:
            raise ValueError(f"cutoff_over_h = {self.cutoff_over_h} must be >= d_w0_over_h = {self.d_w0_over_h}")
        if self.coarse_graining_radius is not None and self.method != "unresolved":
            raise ValueError(f"coupling.coarse_graining_radius = {self.coarse_graining_radius}: only with "
                             f"coupling.method = 'unresolved' (here {self.method!r})")
        if self.velocity_averaging != "kernel" and self.method != "unresolved":
            raise ValueError(f"coupling.velocity_averaging = {self.velocity_averaging!r}: only with "
                             f"coupling.method = 'unresolved' (here {self.method!r}); allowed: 'kernel', 'layer'")
        if self.sheltering != "none" and (self.method != "unresolved" or self.velocity_averaging != "kernel"):
            raise ValueError(f"coupling.sheltering = {self.sheltering!r}: only with coupling.method = 'unresolved' "
                             f"and velocity_averaging = 'kernel' (here {self.method!r}, "
                             f"{self.velocity_averaging!r}); allowed: 'none', 'exposure'")
        if self.turbulent_fluctuations and self.method != "unresolved":
            raise ValueError(f"coupling.turbulent_fluctuations = true: only with coupling.method = 'unresolved' "
                             f"(here {self.method!r})")
        for name in ("fluctuation_time_factor", "fluctuation_decay_factor"):
            if getattr(self, name) != 1.0 and not self.turbulent_fluctuations:
                raise ValueError(f"coupling.{name} = {getattr(self, name)}: only with "
                                 f"coupling.turbulent_fluctuations = true")
        if self.stiffness is not None and self.reference_force != "dynamic":      # (a saved case has the default)
            raise ValueError("coupling.stiffness and coupling.reference_force: give one of them (the law's k, or "
                             "the force from which k follows)")
        return self


class Run(Strict):
    time: Pos
    dt: Pos | Literal["auto"] = "auto"
    cfl: Annotated[float, Field(ge=0.05, le=0.5)] = 0.0625   # alpha_s of eq. 4.46 (thesis 0.125 .. 0.5)
    output_interval: Pos = 0.01                                # s between time-series samples
    dump_interval: NonNeg = 0.0                                # s between particle dumps (0 = none)
    thermo_interval: Pos = 0.1                                 # s between LAMMPS log lines
    # grain contacts evaluated N times per step (fix grain/substep): the step is the water's, the contacts see
    # dt/N <= t_c/20 (4.99); "auto" = the smallest N that lets the water's limit (4.46) set dt; 1 = nve/sphere
    grain_substeps: Annotated[int, Field(ge=1, le=50)] | Literal["auto"] = 1
    # wall-clock seconds between checkpoints (lmpsed.checkpoint; also one at the end of each stage); 0 = only those
    checkpoint_interval: NonNeg = 600.0


class Output(Strict):
    """Extra outputs: named time series (LAMMPS equal-style expressions, sampled every run.output_interval and
    stored in timeseries.h5 under their name) and particle dumps every N steps (LAMMPS dump, readable by
    MDAnalysis and OVITO)."""
    timeseries: dict[str, str] = {}       # e.g. {"fluid/max_height" = "bound(fluid,ymax)"}
    dump_every: Annotated[int, Field(ge=0)] = 0                # steps between dumps (0 = none)
    # LAMMPS dump custom attributes, and "rho" = the SPH density (compute sph/rho/atom; the pressure follows from it)
    dump_quantities: list[str] = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "diameter", "rho"]
    vtk: bool = False    # also write the dumps as ParaView files (vtk/particles.pvd, lmpsed.export) when the run ends
    profiles: list[Profile] = []
    sections: list[Section] = []

    @field_validator("timeseries")
    @classmethod
    def _names(cls, v):
        import re
        for name in v:
            if not re.fullmatch(r"[A-Za-z0-9_]+(/[A-Za-z0-9_]+)*", name):
                raise ValueError(f"time-series name {name!r}: letters, digits, _ and / only")
        return v


class Analysis(BaseModel):
    """``kind`` names an experiment plug-in (:mod:`lmpsed.experiments`); any further key belongs to that
    experiment and is validated by its ``Options`` model (e.g. its instruments)."""
    model_config = ConfigDict(extra="allow", validate_assignment=True)
    kind: str = "trajectory"
    reference: dict[str, float] = {}
    window: list[float] | None = None     # s, averaging window (default chosen by the analysis)
    _options: dict = PrivateAttr(default_factory=dict)

    @model_validator(mode="after")
    def _experiment(self):
        from . import experiments

        plugin = experiments.get(self.kind)     # ValueError naming the known kinds
        extra = dict(self.model_extra or {})
        schema = getattr(plugin, "Options", None)
        if schema is None:
            if extra:
                raise ValueError(f"unknown key(s) {sorted(extra)} for kind = '{self.kind}' (it takes none)")
            return self
        try:
            opts = schema.model_validate(extra)
        except ValidationError as exc:
            raise ValueError("; ".join(f"analysis.{'.'.join(str(p) for p in e['loc'])}: "
                                       f"{e['msg'].removeprefix('Value error, ')}" for e in exc.errors())) from None
        self._options = {k: getattr(opts, k) for k in type(opts).model_fields}
        return self

    @property
    def options(self) -> dict:
        """The experiment's own keys, validated (pydantic models of its ``Options``)."""
        return self._options


class Case(Strict):
    case: CaseInfo
    domain: Domain
    gravity: Gravity = Gravity()
    fluid: Fluid | None = None
    tank: Tank | None = None
    walls: list[Wall] = []
    inflow: list[Inflow] = []
    outflow: list[Outflow] = []
    drive: Drive | None = None
    grains: list[Grain] = []
    material: Material = Material()
    coupling: Coupling = Coupling()
    run: Run
    output: Output = Output()
    analysis: Analysis = Field(default_factory=Analysis)

    @model_validator(mode="after")
    def _dims(self):
        d = self.case.dimension
        _dim_check("domain.lo", self.domain.lo, d)
        _dim_check("domain.hi", self.domain.hi, d)
        if self.domain.periodic is not None:
            _dim_check("domain.periodic", self.domain.periodic, d)
        if self.gravity.direction is not None:
            _dim_check("gravity.direction", self.gravity.direction, d)
            if math.hypot(*self.gravity.direction) == 0:
                raise ValueError("gravity.direction must not be the zero vector")
        if self.gravity.direction is not None and self.gravity.slope is not None:
            raise ValueError("gravity: give either direction or slope, not both")
        _check_spinup(self)
        if self.tank is not None:
            if self.fluid is None:
                raise ValueError("tank needs a [fluid] table (sound_speed, spacing)")
            if (d == 3) != (self.tank.width is not None):
                raise ValueError("tank.width is required in 3D and not allowed in 2D")
        for i, b in enumerate(self.fluid.blocks if self.fluid else []):
            _dim_check(f"fluid.blocks.{i}.lo", b.lo, d)
            _dim_check(f"fluid.blocks.{i}.hi", b.hi, d)
            if b.velocity is not None:
                _dim_check(f"fluid.blocks.{i}.velocity", b.velocity, d)
        _check_open_boundaries(self)
        for i, w in enumerate(self.walls):
            if w.kind == "particles" and w.region.style != "block":
                raise ValueError(f"walls.{i}: kind = 'particles' needs region.style = 'block' "
                                 f"(got '{w.region.style}')")
        _check_water_disjoint(self)
        for i, g in enumerate(self.grains):
            for name in ("center", "velocity", "lo", "hi", "offset"):
                if getattr(g, name) is not None:
                    _dim_check(f"grains.{i}.{name}", getattr(g, name), d)
        if self.coupling.method == "boundary_particles":
            if self.fluid is None:
                raise ValueError("coupling.method = 'boundary_particles' needs a [fluid] table")
            for i, g in enumerate(self.grains):
                if g.kind == "bed" or (g.kind != "sphere" and not g.fixed):
                    raise ValueError(f"grains.{i}.kind = '{g.kind}': coupling.method = 'boundary_particles' "
                                     "moves grains of kind 'sphere' only (one rigid body each) and resolves fixed "
                                     "lattices (fixed = true); beds are not supported yet")
                if g.radius is not None and g.radius < self.fluid.spacing:
                    raise ValueError(f"grains.{i}.radius = {g.radius} must be >= fluid.spacing = "
                                     f"{self.fluid.spacing} for coupling.method = 'boundary_particles'")
        if self.fluid is not None and self.fluid.wall_model != "continuity":
            if self.fluid.hydrostatic_split:
                raise ValueError(f"fluid.wall_model = '{self.fluid.wall_model}' is not combined with "
                                 "fluid.hydrostatic_split = true; use wall_model = 'continuity'")
            if self.fluid.wall_model == "no_slip" and self.coupling.method == "boundary_particles" \
                    and self.coupling.no_slip:
                raise ValueError("fluid.wall_model = 'no_slip' and coupling.no_slip = true cannot be combined yet "
                                 "(one no-slip overlay per run); set one of them")
        if (self.fluid is not None and self.fluid.density_diffusion_limiter == "global"
                and self.fluid.density_diffusion_variant != "fourtakas"):
            raise ValueError("fluid.density_diffusion_limiter = 'global' needs fluid.density_diffusion_variant = "
                             f"'fourtakas' (got '{self.fluid.density_diffusion_variant}')")
        if self.fluid is not None and self.fluid.hydrostatic_split:
            if self.tank is None:
                raise ValueError("fluid.hydrostatic_split = true needs a [tank] (its depth is the water level)")
            if self.tank.bottom != "particles":
                raise ValueError(f"fluid.hydrostatic_split = true needs tank.bottom = 'particles' (got "
                                 f"'{self.tank.bottom}': a force-law bottom carries the column weight itself)")
            if self.gravity.magnitude <= 0 or self.gravity.slope or (
                    self.gravity.direction is not None and any(self.gravity.direction[:-1])):
                raise ValueError("fluid.hydrostatic_split = true needs gravity.magnitude > 0 along the vertical "
                                 "axis (no gravity.slope, no tilted gravity.direction)")
            if self.grains and self.coupling.method != "boundary_particles":
                raise ValueError("fluid.hydrostatic_split = true needs coupling.method = 'boundary_particles' "
                                 "(the MLJ law transfers the hydrostatic pressure itself)")
            p_bottom = self.split_bottom_pressure()
            if 1.5 * self.fluid.hydrostatic_split_background >= p_bottom:
                raise ValueError(f"fluid.hydrostatic_split_background = {self.fluid.hydrostatic_split_background} Pa: "
                                 f"its ramp (to 3/2 of it) would reach deeper than tank.depth = {self.tank.depth}; "
                                 f"allowed 0 <= value < {p_bottom / 1.5:.6g} Pa (2/3 of the column's bottom pressure)")
        elif self.fluid is not None and self.fluid.hydrostatic_split_background > 0:
            raise ValueError("fluid.hydrostatic_split_background > 0 needs fluid.hydrostatic_split = true")
        from . import experiments

        experiments.hook(self.analysis.kind, "check", self)
        return self

    # -- derived ------------------------------------------------------------------------------------
    def split_bottom_pressure(self) -> float:
        """Hydrostatic pressure p_H [Pa] of the Tait column at the tank bottom (src_plugins/sph_common.h):
        p_H(d) = B [(1 + a d)^(7/6) - 1], a = (6/7) rho0 g / B, B = c0^2 rho0 / 7, d = tank.depth."""
        from .physics import tait_coefficient
        f = self.fluid
        B = tait_coefficient(f.sound_speed, f.rest_density)
        a = 6.0 / 7.0 * f.rest_density * self.gravity.magnitude / B
        return B * ((1.0 + a * self.tank.depth) ** (7.0 / 6.0) - 1.0)

    @property
    def dimension(self) -> int:
        return self.case.dimension

    def gravity_vector(self) -> list[float]:
        """Gravity acceleration vector (m/s^2), 3 components."""
        g = self.gravity
        d = self.dimension
        if g.direction is not None:
            n = math.sqrt(sum(c * c for c in g.direction))
            vec = [g.magnitude * c / n for c in g.direction]
        else:
            a = g.slope or 0.0
            up = d - 1
            vec = [0.0] * d
            vec[0] = g.magnitude * math.sin(a)
            vec[up] = -g.magnitude * math.cos(a)
        return (vec + [0.0, 0.0, 0.0])[:3]


def _check_open_boundaries(case: "Case") -> None:
    """Inflow, outflow, drive, profiles and sections: dimensions, a fluid, and a flow axis that fits them; a periodic
    axis with water must hold a whole number of particle spacings (the seam)."""
    d = case.dimension
    if (case.inflow or case.outflow or case.drive or case.output.profiles or case.output.sections) and case.fluid is None:
        raise ValueError("inflow, outflow, drive, output.profiles and output.sections need a [fluid] table")
    periodic = case.domain.periodic or [False] * d
    for i, q in enumerate(case.inflow):
        _dim_check(f"inflow.{i}.lo", q.lo, d)
        _dim_check(f"inflow.{i}.hi", q.hi, d)
        support = 2.0 * case.fluid.smoothing_ratio * case.fluid.spacing
        if q.hi[0] - q.lo[0] < support - 1e-12:
            raise ValueError(f"inflow.{i}: the buffer is {q.hi[0] - q.lo[0]:g} m long; allowed >= the kernel support "
                             f"2 h = {support:g} m (the water downstream must not see its upstream face)")
        if periodic[0]:
            raise ValueError(f"inflow.{i}: the flow axis x is periodic (domain.periodic[0] = true); an inlet needs an "
                             "open x axis")
    for i, o in enumerate(case.outflow):
        for name in ("lo", "hi"):
            _dim_check(f"outflow.{i}.region.{name}", getattr(o.region, name), d)
        if periodic[0]:
            raise ValueError(f"outflow.{i}: the flow axis x is periodic (domain.periodic[0] = true); a sink needs an "
                             "open x axis")
    if case.drive is not None and not periodic[0]:
        raise ValueError("drive: needs a periodic flow axis (domain.periodic[0] = true)")
    for i, p in enumerate(case.output.profiles):
        _dim_check(f"output.profiles.{i}.start", p.start, d)
        _dim_check(f"output.profiles.{i}.end", p.end, d)
        if p.grid is not None:
            _dim_check(f"output.profiles.{i}.grid", p.grid, d)
    if case.fluid is not None:
        ds = case.fluid.spacing
        for k, per in enumerate(periodic):
            n = (case.domain.hi[k] - case.domain.lo[k]) / ds
            if per and abs(n - round(n)) > 1e-6:
                raise ValueError(f"domain: the periodic axis {'xyz'[k]} is {case.domain.hi[k] - case.domain.lo[k]:g} m "
                                 f"= {n:.6g} fluid.spacing; allowed: a whole number of fluid.spacing = {ds:g} m (the "
                                 "lattice must continue across the seam)")


def _check_spinup(case) -> None:
    sp = case.gravity.spinup
    if sp is None:
        return
    if case.gravity.slope is None:
        raise ValueError("gravity.spinup needs gravity.slope (the tilt it is turned to)")
    if not sp.until + sp.ramp < case.run.time:
        raise ValueError(f"gravity.spinup: until + ramp = {sp.until + sp.ramp:g} s must be below run.time = "
                         f"{case.run.time:g} s")
    if case.analysis.window and case.analysis.window[0] < sp.until + sp.ramp:
        raise ValueError(f"analysis.window starts at {case.analysis.window[0]:g} s, inside gravity.spinup "
                         f"(until + ramp = {sp.until + sp.ramp:g} s): it must start after")


def _check_water_disjoint(case: "Case") -> None:
    """Refuse water boxes that overlap (coincident particles): the fluid blocks and inlet buffers among themselves,
    with the tank's water and with the walls of fixed particles."""
    d = case.dimension
    boxes = [(f"fluid.blocks.{i}", b.lo, b.hi) for i, b in enumerate(case.fluid.blocks if case.fluid else [])]
    boxes += [(f"inflow.{i}", q.lo, q.hi) for i, q in enumerate(case.inflow)]
    if case.tank is not None:
        size = [case.tank.length] + ([case.tank.width] if d == 3 else []) + [case.tank.depth]
        boxes.append(("tank (its water)", [0.0] * d, size))
    walls = [(f"walls.{i}", w.region.lo, w.region.hi) for i, w in enumerate(case.walls)
             if w.kind == "particles" and w.region.style == "block"]
    for i, (na, la, ha) in enumerate(boxes):
        for nb, lb, hb in boxes[i + 1:] + walls:
            overlap = [min(ha[k], hb[k]) - max(la[k], lb[k]) for k in range(d)]
            if all(o > 1e-12 for o in overlap):
                raise ValueError(f"{na} [{la}, {ha}] overlaps {nb} [{lb}, {hb}]: the particles would coincide; "
                                 "make the boxes touch, not overlap")


def _dim_check(name, vec, d):
    if len(vec) != d:
        raise ValueError(f"{name} must have {d} components (case.dimension = {d}), got {len(vec)}")


# -- loading ----------------------------------------------------------------------------------------
def parse_override(item: str) -> tuple[list[str], object]:
    """``"fluid.alpha=0"`` -> (["fluid", "alpha"], 0); values are TOML (strings may be bare)."""
    if "=" not in item:
        raise CaseError(f"--set {item!r}: expected key=value, e.g. fluid.alpha=0.005")
    key, raw = item.split("=", 1)
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key.strip().split("."), value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Set each ``key=value`` of ``overrides`` in the raw case data; a path that runs through a missing list
    entry or a value that is not a table is refused (:class:`CaseError` naming it). A new key in a table is
    set, and then judged by the schema like any key of the file."""
    for item in overrides:
        path, value = parse_override(item)
        node = data
        for i, part in enumerate(path):
            where = ".".join(path[:i + 1])
            last = i == len(path) - 1
            if isinstance(node, list):
                if not part.lstrip("-").isdigit() or not -len(node) <= int(part) < len(node):
                    raise CaseError(f"--set {item}: field `{where}`: no entry {part!r} in "
                                    f"`{'.'.join(path[:i])}` (it has {len(node)}: indices 0 .. {len(node) - 1})")
                if last:
                    node[int(part)] = value
                else:
                    node = node[int(part)]
            elif isinstance(node, dict):
                if last:
                    node[part] = value
                else:
                    node = node.setdefault(part, {})
            else:
                raise CaseError(f"--set {item}: field `{'.'.join(path[:i])}` is a value ({node!r}), not a table: "
                                f"it has no key {part!r}")
    return data


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read, override (``--set``) and validate a case file; raise :class:`CaseError` naming the field."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise CaseError(f"case file {path} not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{path}: not valid TOML: {exc}") from None
    data = apply_overrides(data, overrides or [])
    for g in data.get("grains", []) if isinstance(data.get("grains"), list) else []:
        # a bed file is relative to the case file
        if isinstance(g, dict) and g.get("kind") == "bed" and isinstance(g.get("file"), str) \
                and not Path(g["file"]).is_absolute():
            g["file"] = str((path.parent / g["file"]).resolve())
    return case_from_dict(data, source=str(path))


def case_from_dict(data: dict, source: str = "<case>") -> Case:
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        raise CaseError(format_errors(exc, source)) from None


def format_errors(exc: ValidationError, source: str) -> str:
    lines = [f"{source}: invalid case file"]
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"] if not str(p).startswith("function-after"))
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key (not part of the scenario format)"
        elif err["type"] == "missing":
            msg = "missing required field"
        got = err.get("input")
        tail = "" if err["type"] in ("missing", "extra_forbidden") or isinstance(got, dict) else f" (got {got!r})"
        lines.append(f"  field `{loc}`: {msg}{tail}" if loc else f"  {msg}{tail}")
    return "\n".join(lines)
