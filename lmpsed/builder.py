"""Case builder: expand a validated :class:`~lmpsed.scenario.Case` into particles and derived parameters.

``build_system(case)`` returns a :class:`System`, the complete intermediate representation of a run: per-particle
arrays (positions, LAMMPS types, diameters, masses, SPH densities), the grains, the force-law walls, the resolved
model settings the deck needs (``fluid``, ``coupling``, ``material``, ``run``, ``timeseries``), the experiment's
instruments and every derived number (mass, B, h, support, stiffnesses, time step with the limit that set it),
each computed by :mod:`lmpsed.physics`. The deck (:mod:`lmpsed.deck`) reads the System only, never the case;
:meth:`System.save` writes it beside a run (``system.json``, ``system.npz``) and :func:`load_system` reads it
back, so that post-processing never rebuilds the particles.

The case's experiment (``[analysis] kind``, :mod:`lmpsed.experiments`) may add instruments in its ``build``
hook: ``system.instruments[name]`` (data for its deck part) and ``system.timestep_limits`` (extra time-step
candidates).

LAMMPS types: 1 = fluid, 2 = fixed boundary particles (fix sph/stationary), 3.. = one type per grain
(so each grain's MLJ stiffness, which depends on its radius (5.1), has its own pair coefficients); with
``coupling.method = "boundary_particles"`` one more type after the grains for the grains' surface particles.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from . import physics
from .scenario import Case, Region, Wall

FLUID, BOUNDARY, FIRST_GRAIN = 1, 2, 3


@dataclass
class GrainSpec:
    index: int                 # 1-based grain number (group grain<i>)
    type: int
    centers: np.ndarray        # (n, 3)
    radius: float
    density: float
    mass: float                # of one grain (2D: per unit depth, a disc)
    hold_until: float
    fixed: bool
    velocity: list
    mlj: dict                  # k, d_w0, D_w, friction, friction_slope, damping, reference_force
    surface: tuple | None = None   # boundary_particles coupling: (first, last) atom ID of its surface particles


@dataclass
class WallSpec:
    index: int
    kind: str                  # mlj | kgrad
    region: Region
    grains: bool
    params: dict               # law parameters (physical, SI)


@dataclass
class System:
    dimension: int
    box_lo: list
    box_hi: list
    periodic: list
    x: np.ndarray              # (n, 3)
    type: np.ndarray           # (n,)
    diameter: np.ndarray       # 0 for SPH particles
    mass: np.ndarray           # per particle (kg; 2D: kg per m of depth)
    rho: np.ndarray            # SPH density (grains: rest density, unused)
    v: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # initial velocity (m/s); short = at rest
    grains: list = field(default_factory=list)
    walls: list = field(default_factory=list)
    derived: dict = field(default_factory=dict)
    surface_type: int = 0      # LAMMPS type of the grains' surface particles (0: MLJ coupling, none)
    inflow_type: int = 0       # LAMMPS type of the inlet buffers' particles (0: no inflow), the last type
    inflows: list = field(default_factory=list)    # inlet buffers: {index, plane, length, velocity, profile, ...}
    outflows: list = field(default_factory=list)   # sinks: {index, region}
    drive: dict | None = None                      # periodic flume's bulk-velocity controller
    profiles: list = field(default_factory=list)   # probe lines: {name, start, end, points}
    sections: list = field(default_factory=list)   # cross-sections: {name, x, width}
    # the resolved model settings (the deck reads these, never the case)
    name: str = ""
    description: str = ""
    experiment: str = "trajectory"   # [analysis] kind: the plug-in whose deck part (instruments) is added
    fluid: SimpleNamespace | None = None      # fluid model: every [fluid] setting but the blocks
    coupling: SimpleNamespace | None = None   # method, no_slip, no_slip_mode
    material: dict = field(default_factory=dict)   # grain material: youngs_modulus (effective), poisson, ...
    run: SimpleNamespace | None = None        # time, thermo_interval, dump_every, dump_quantities, output_interval
    timeseries: dict = field(default_factory=dict)  # user time series: name -> LAMMPS equal-style expression
    instruments: dict = field(default_factory=dict)  # the experiment's instruments (its deck part reads them)
    timestep_limits: dict = field(default_factory=dict)  # extra time-step candidates (name -> s)
    particle_walls: list = field(default_factory=list)   # boxes of fixed particles: {"name", "lo", "hi"}
    frozen_counts: dict | None = None   # counts of a system without its particle arrays (without_arrays)

    @property
    def ntypes(self) -> int:
        return max(self.surface_type, self.inflow_type, FIRST_GRAIN - 1 + len(self.grains), BOUNDARY)

    @property
    def counts(self) -> dict:
        if self.frozen_counts is not None:
            return dict(self.frozen_counts)
        grains = (self.type >= FIRST_GRAIN) & (self.type != self.surface_type) & (self.type != self.inflow_type)
        out = {"fluid": int(np.sum(self.type == FLUID)), "boundary": int(np.sum(self.type == BOUNDARY)),
               "grains": int(np.sum(grains)), "total": int(len(self.type))}
        if self.surface_type:
            out["grain_surface"] = int(np.sum(self.type == self.surface_type))
        if self.inflow_type:
            out["inflow_buffer"] = int(np.sum(self.type == self.inflow_type))
        return out

    ARRAYS = ("x", "type", "diameter", "mass", "rho", "v")

    def without_arrays(self) -> "System":
        """A copy without the per-particle arrays (empty, ``counts`` kept): what the ranks other than the one that
        built the system receive, since LAMMPS reads the particles from the data file itself."""
        empty = {"x": np.zeros((0, 3)), "type": np.zeros(0, int), "diameter": np.zeros(0), "mass": np.zeros(0),
                 "rho": np.zeros(0), "v": np.zeros((0, 3))}
        return replace(self, **empty, frozen_counts=self.counts)

    def to_dict(self) -> dict:
        """Everything but the per-particle arrays, as JSON-ready data (:meth:`save`)."""
        out = {k: getattr(self, k) for k in ("dimension", "box_lo", "box_hi", "periodic", "derived", "surface_type",
                                             "name", "description", "experiment", "material", "timeseries",
                                             "instruments", "timestep_limits", "particle_walls", "inflow_type",
                                             "inflows", "outflows", "drive", "profiles", "sections")}
        for k in ("fluid", "coupling", "run"):
            v = getattr(self, k)
            out[k] = vars(v) if v is not None else None
        out["grains"] = [{**asdict(g), "centers": np.asarray(g.centers).tolist()} for g in self.grains]
        out["walls"] = [{**asdict(w), "region": w.region.model_dump(mode="json")} for w in self.walls]
        return _jsonable(out)

    def save(self, folder) -> None:
        """``system.json`` (all but the particle arrays) and ``system.npz`` (the arrays) in ``folder``."""
        folder = Path(folder)
        (folder / "system.json").write_text(json.dumps(self.to_dict(), indent=1) + "\n")
        np.savez_compressed(folder / "system.npz", **{k: getattr(self, k) for k in self.ARRAYS})


# system.coupling's fields added since systems were first saved
SAVED_COUPLING_DEFAULTS = {"hindrance": "none", "fixed_grains_drag": False, "lift_coefficient": 0.0,
                           "velocity_averaging": "kernel", "fluctuations": None, "drag_factor": 1.0,
                           "exposure_plane": None}


def load_system(folder) -> System:
    """The :class:`System` a run saved in ``folder`` (:meth:`System.save`), without rebuilding anything."""
    folder = Path(folder)
    d = json.loads((folder / "system.json").read_text())
    with np.load(folder / "system.npz") as f:
        arrays = {k: f[k] for k in System.ARRAYS if k in f}
    grains = [GrainSpec(**{**g, "centers": np.asarray(g["centers"], float),
                           "surface": tuple(g["surface"]) if g.get("surface") else None}) for g in d.pop("grains")]
    walls = [WallSpec(**{**w, "region": Region.model_validate(w["region"])}) for w in d.pop("walls")]
    if d.get("coupling") is not None:      # fields a system saved by an older lmpsed lacks: their defaults
        d["coupling"] = {**SAVED_COUPLING_DEFAULTS, **d["coupling"]}
    ns = {k: SimpleNamespace(**d.pop(k)) if d.get(k) is not None else d.pop(k) for k in ("fluid", "coupling", "run")}
    return System(**d, **ns, **arrays, grains=grains, walls=walls)


def _pad_velocity(system: System) -> None:
    """The velocity array as long as the particle arrays (particles added after the water start at rest)."""
    n, v = len(system.x), np.asarray(system.v, float).reshape(-1, 3)
    if len(v) < n:
        v = np.vstack([v, np.zeros((n - len(v), 3))])
    system.v = v


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def lattice(lo, hi, ds) -> np.ndarray:
    """Cell-centred lattice points of spacing ds filling the box [lo, hi] (any dimension), shape (n, 3)."""
    axes = []
    for a, b in zip(lo, hi):
        n = int(round((b - a) / ds))
        axes.append(a + (np.arange(max(n, 0)) + 0.5) * ds)
    grid = np.meshgrid(*axes, indexing="ij")
    pts = np.stack([g.ravel() for g in grid], axis=1)
    if pts.shape[1] < 3:
        pts = np.hstack([pts, np.zeros((len(pts), 3 - pts.shape[1]))])
    return pts


def smoothing_length(case: Case) -> float:
    """Thesis smoothing length h = (h/ds) ds; the Gaussian kernel is cut at 2h (section 4.2.2.2)."""
    return case.fluid.smoothing_ratio * case.fluid.spacing


def expand_tank(case: Case) -> tuple[list, list, list]:
    """The ``[tank]`` shorthand as (fluid blocks, particle-wall boxes, force-law walls).

    Water fills [0, L] x [0, W] x [0, H] (the last axis is up); side walls are ``wall_layers`` layers of fixed
    particles outside it up to ``wall_height``; the bottom is either ``bottom_layers`` layers of particles or a
    force-law plane placed so that the first fluid layer (ds/2 above z = 0) sits at the law's equilibrium
    distance d_weq = h/2 (section 5.2.2: MLJ with d_weq = d_w0/2, d_w0 = h; kernel gradient with q = 1/2).
    """
    t, d, ds = case.tank, case.dimension, case.fluid.spacing
    n, nb = t.wall_layers, t.bottom_layers
    top = t.wall_height or t.depth
    size = [t.length] + ([t.width] if d == 3 else [])
    water_hi = size + [t.depth]
    blocks = [{"lo": [0.0] * d, "hi": water_hi, "surface": t.depth}]
    walls = []
    # walls normal to x (and y in 3D), each spanning the ones before so that corners are filled
    for axis in range(d - 1):
        for side in (0, 1):
            lo = [0.0] * d        # the particle bottom (if any) spans the corners below z = 0
            hi = list(size) + [top]
            for other in range(axis):
                lo[other], hi[other] = -n * ds, size[other] + n * ds
            if side == 0:
                lo[axis], hi[axis] = -n * ds, 0.0
            else:
                lo[axis], hi[axis] = size[axis], size[axis] + n * ds
            walls.append({"lo": lo, "hi": hi})
    laws = []
    if t.bottom == "particles":
        walls.append({"lo": [-n * ds] * (d - 1) + [-nb * ds], "hi": [s + n * ds for s in size] + [0.0]})
    else:
        h = smoothing_length(case)
        # "law": the plane ds/2 - h/2 below z = 0, so that the first layer sits at d_weq = h/2; "kernel": the plane at
        # z = 0, the edge of the water, where the particle bottom's first boundary row (at -ds/2) would begin
        z0 = 0.5 * ds - 0.5 * h if t.bottom_support == "law" else 0.0
        point = [0.0] * (d - 1) + [z0]
        normal = [0.0] * (d - 1) + [1.0]
        laws.append(Wall(kind=t.bottom, region=Region(style="plane", point=point, normal=normal),
                         psi_eq=0.5, water_column=t.depth - z0, support=t.bottom_support))
    return blocks, walls, laws


def build_system(case: Case) -> System:
    """The :class:`System` of ``case`` (module docstring); raises ValueError naming the field on geometry that
    cannot run (particles outside the domain, grains overlapping each other or a wall)."""
    from . import experiments

    d = case.dimension
    derived: dict = {"gravity_vector": case.gravity_vector()}
    if case.gravity.spinup is not None:      # the tilt at the start (Gravity.slope_at): the deck turns it
        sp = case.gravity.spinup
        derived["gravity_spinup"] = {"slope": sp.slope, "until": sp.until, "ramp": sp.ramp,
                                     "final_slope": case.gravity.slope}
    system = System(d, list(case.domain.lo), list(case.domain.hi), list(case.domain.periodic or [False] * d),
                    np.zeros((0, 3)), np.zeros(0, int), np.zeros(0), np.zeros(0), np.zeros(0), derived=derived)
    _settings(case, system)
    laws = [w for w in case.walls if w.kind != "particles"]
    blocks = []
    if case.fluid is not None:
        blocks, tank_laws = _add_fluid(case, system)
        laws += tank_laws
    _add_grains(case, system)
    body_fitted = case.coupling.body_fitted_fluid
    if body_fitted is None:
        body_fitted = case.coupling.method == "boundary_particles"
    if body_fitted and system.grains and case.fluid is not None:
        _body_fitted_fluid(case, system, blocks)
    if case.coupling.method != "unresolved":      # unresolved: the grains are immersed in the water's lattice
        _remove_fluid_inside_grains(system, _fluid_clearance(case, system))
    elif case.fluid is not None:
        diameter = 2.0 * max((g.radius for g in system.grains), default=0.0)
        derived["coupling_support"] = _coupling_support(case, derived["kernel_support"], diameter)
        system.coupling.exposure_plane = derived["exposure_plane"] = _exposure_plane(case, system)
    if case.coupling.method == "boundary_particles" and system.grains:
        _add_grain_surfaces(case, system)
    if system.grains:
        gs = min(system.grains, key=lambda s: s.radius)
        derived["youngs_modulus"] = case.material.effective_youngs_modulus(gs.radius, gs.density)
        system.material["youngs_modulus"] = derived["youngs_modulus"]
    for i, w in enumerate(laws, start=1):
        system.walls.append(WallSpec(i, w.kind, w.region, w.grains, _wall_params(case, system, w)))
    _open_boundaries(case, system)
    _check_inside(case, system)
    _check_grain_overlaps(system, beds={i for i, g in enumerate(case.grains, 1) if g.kind == "bed"})
    _check_grains_in_walls(case, system)
    experiments.hook(case.analysis.kind, "build", case, system)
    derived["timestep"] = time_step(case, system)
    derived["counts"] = system.counts
    _pad_velocity(system)
    return system


def _settings(case: Case, system: System) -> None:
    """The resolved model settings the deck reads (System docstring)."""
    system.name, system.description = case.case.name, case.case.description
    system.experiment = case.analysis.kind
    if case.fluid is not None:
        system.fluid = SimpleNamespace(**case.fluid.model_dump(exclude={"blocks"}))
        system.fluid.water_level = None     # set by _add_fluid
    c = case.coupling
    periodic = case.domain.periodic or [False] * case.dimension
    if c.velocity_averaging == "layer" and not all(periodic[:case.dimension - 1]):
        raise ValueError(f"coupling.velocity_averaging = 'layer' needs a domain periodic along the bed (the profile "
                         f"is the whole domain's): domain.periodic = {periodic}, allowed "
                         f"{[True] * (case.dimension - 1) + [False]} (or velocity_averaging = 'kernel')")
    system.coupling = SimpleNamespace(method=c.method, no_slip=c.no_slip, no_slip_mode=c.no_slip_mode,
                                      hindrance=c.hindrance, fixed_grains_drag=c.fixed_grains_drag,
                                      lift_coefficient=c.lift_coefficient, drag_factor=c.drag_factor,
                                      velocity_averaging=c.velocity_averaging,
                                      fluctuations=_fluctuations(case), exposure_plane=None)
    m = case.material
    system.material = {"poisson": m.poisson, "friction": m.friction, "rolling_friction": m.rolling_friction,
                       "restitution": m.restitution, "impact_velocity": m.impact_velocity}
    r, o = case.run, case.output
    system.run = SimpleNamespace(time=r.time, thermo_interval=r.thermo_interval, output_interval=r.output_interval,
                                 dump_interval=r.dump_interval, dump_every=o.dump_every,
                                 dump_quantities=list(o.dump_quantities), vtk=o.vtk)
    system.timeseries = dict(o.timeseries)


def _fluctuations(case: Case) -> dict | None:
    """``coupling.turbulent_fluctuations``: the friction velocity u* = sqrt(g H sin(slope)) of the water column's
    weight along the slope (H = fluid.turbulence_depth), the bed level and H of the mixing length, the seed, the
    factors on the time scale and the decay length into the bed."""
    c, f, g = case.coupling, case.fluid, case.gravity
    if not c.turbulent_fluctuations:
        return None
    if f is None or f.turbulence != "mixing_length":
        raise ValueError("coupling.turbulent_fluctuations = true needs fluid.turbulence = 'mixing_length' (its "
                         f"turbulence_bed and turbulence_depth place the fluctuations; here "
                         f"{getattr(f, 'turbulence', None)!r})")
    if not g.slope or g.slope <= 0.0:
        raise ValueError(f"coupling.turbulent_fluctuations = true needs gravity.slope > 0 (rad, 0 < slope <= 0.5; "
                         f"here {g.slope}): u* = sqrt(g H sin(slope)) is the water column's weight along the slope")
    ustar = math.sqrt(g.magnitude * f.turbulence_depth * math.sin(g.slope))
    return {"friction_velocity": ustar, "bed": f.turbulence_bed, "depth": f.turbulence_depth,
            "seed": c.fluctuation_seed, "time_factor": c.fluctuation_time_factor,
            "decay_factor": c.fluctuation_decay_factor}


def _exposure_plane(case: Case, system: System) -> float | None:
    """``coupling.sheltering = "exposure"``: the zero plane's height, ``coupling.zero_plane_depth`` diameters of the
    largest mobile grain below ``fluid.turbulence_bed`` (the bed's mean crest); None without sheltering."""
    c, f = case.coupling, case.fluid
    if c.sheltering == "none":
        return None
    periodic = case.domain.periodic or [False] * case.dimension
    if not all(periodic[:case.dimension - 1]):
        raise ValueError(f"coupling.sheltering = {c.sheltering!r} needs a domain periodic along the bed (one zero "
                         f"plane for the whole bed): domain.periodic = {periodic}, allowed "
                         f"{[True] * (case.dimension - 1) + [False]}")
    if f.turbulence != "mixing_length":
        raise ValueError(f"coupling.sheltering = {c.sheltering!r} needs fluid.turbulence = 'mixing_length' (its "
                         f"turbulence_bed, the bed's mean crest, places the zero plane; here {f.turbulence!r})")
    mobile = [g.radius for g in system.grains if not g.fixed]
    if not mobile:
        raise ValueError(f"coupling.sheltering = {c.sheltering!r}: the case has no mobile grains")
    return f.turbulence_bed - c.zero_plane_depth * 2.0 * max(mobile)


def _coupling_support(case: Case, kernel_support: float, diameter: float) -> float:
    """The unresolved coupling's averaging radius: ``coupling.coarse_graining_radius``, not below the water's kernel
    support (a smaller one would sample fewer water particles than the SPH sums do); by default the larger of that
    support and 1.5 grain diameters (the largest grain's), the radius over which the kernel sum of a packing's grain
    volumes is its solid fraction (to 1.4e-4 on a cubic packing, tests/test_sph_dem_drag.py): a support below a
    diameter puts a grain's own volume at its centre (solid fraction 1.19 in the 2D bed at ds = d/4, 2h = 0.75 d)."""
    radius = case.coupling.coarse_graining_radius
    if radius is None:
        return max(kernel_support, 1.5 * diameter)
    if radius < kernel_support * (1.0 - 1e-12):
        raise ValueError(f"coupling.coarse_graining_radius = {radius:g} m: must be >= the water's kernel support "
                         f"2h = {kernel_support:g} m (fluid.spacing {case.fluid.spacing:g} m) and <= 0.5 m")
    return float(radius)


def _add_fluid(case: Case, system: System) -> tuple[list, list]:
    """Water blocks and walls of fixed particles (the ``[tank]`` expanded); returns (blocks, force-law walls of
    the tank)."""
    d, up, fluid, derived = case.dimension, case.dimension - 1, case.fluid, system.derived
    g = vertical_gravity(case)
    ds, rho0 = fluid.spacing, fluid.rest_density
    B = physics.tait_coefficient(fluid.sound_speed, rho0)
    h = smoothing_length(case)
    m = physics.particle_mass(ds, d, rho0)
    derived.update(spacing=ds, smoothing_length=h, kernel_support=2.0 * h, particle_mass=m, tait_B=B,
                   rest_density=rho0, sound_speed=fluid.sound_speed, lammps_alpha=fluid.alpha * h / (2.0 * h))
    blocks = [b.model_dump() for b in fluid.blocks]
    wall_boxes = [{"lo": w.region.lo, "hi": w.region.hi, "name": f"walls.{i}"} for i, w in enumerate(case.walls)
                  if w.kind == "particles"]
    laws = []
    if case.tank is not None:
        tb, tw, laws = expand_tank(case)
        blocks += tb
        wall_boxes += [{**w, "name": f"tank wall {k + 1}"} for k, w in enumerate(tw)]
    system.particle_walls = [dict(w) for w in wall_boxes]
    xs, types, rhos, vs = [], [], [], []
    surface_of_water = None
    for b in blocks:
        pts = lattice(b["lo"], b["hi"], ds)
        surf = b.get("surface") if b.get("surface") is not None else b["hi"][up]
        surface_of_water = surf if surface_of_water is None else max(surface_of_water, surf)
        rho = _hydrostatic(pts[:, up], surf, rho0, B, g) if b.get("hydrostatic", True) else np.full(len(pts), rho0)
        xs.append(pts), types.append(np.full(len(pts), FLUID)), rhos.append(rho)
        vel = np.tile((list(b.get("velocity") or []) + [0.0] * 3)[:3], (len(pts), 1))
        if b.get("profile"):
            vel *= profile_factor(b["profile"], pts[:, up])[:, None]
        vs.append(vel)
    for i, q in enumerate(case.inflow, start=1):
        pts, rho, vel, spec = _inflow_buffer(case, q, i, B, g)
        surface_of_water = max(surface_of_water if surface_of_water is not None else -math.inf, spec["surface"])
        xs.append(pts), types.append(np.full(len(pts), -1)), rhos.append(rho), vs.append(vel)
        system.inflows.append(spec)
    for wbox in wall_boxes:
        pts = lattice(wbox["lo"], wbox["hi"], ds)
        surf = surface_of_water if surface_of_water is not None else wbox["hi"][up]
        xs.append(pts), types.append(np.full(len(pts), BOUNDARY))
        rhos.append(_hydrostatic(pts[:, up], surf, rho0, B, g)), vs.append(np.zeros((len(pts), 3)))
    if not any(np.count_nonzero((t == FLUID) | (t == -1)) for t in types):    # (-1: an inlet buffer's particles)
        raise ValueError("fluid: the case makes no water particle (no fluid.blocks, no [tank], or blocks thinner than "
                         f"fluid.spacing = {ds:g} m); give water or remove the [fluid] table")
    derived["water_surface"] = surface_of_water
    system.fluid.water_level = surface_of_water
    system.x = np.concatenate(xs) if xs else np.zeros((0, 3))
    system.type = np.concatenate(types).astype(int) if types else np.zeros(0, int)
    system.rho = np.concatenate(rhos) if rhos else np.zeros(0)
    system.diameter = np.zeros(len(system.x))
    system.mass = np.full(len(system.x), m)
    system.v = np.concatenate(vs) if vs else np.zeros((0, 3))
    return blocks, laws


def profile_factor(profile, heights) -> np.ndarray:
    """A [[height, factor], ...] profile (fluid blocks, inlets) at ``heights``: piecewise linear, constant beyond
    its ends."""
    zs, fs = zip(*profile)
    return np.interp(heights, zs, fs)


def vertical_gravity(case: Case) -> float:
    """The gravity component along -up (m/s^2): g cos(slope) in a tilted flume, which sets the hydrostatic density
    (4.39); the along-flow component drives the flow and does not compress the water."""
    return max(0.0, -case.gravity_vector()[case.dimension - 1])


def _inflow_buffer(case: Case, q, index: int, B: float, g: float):
    """The particles of an inlet buffer (fix sph/inflow): the fluid lattice filling [lo, hi], at the hydrostatic
    density of ``surface`` and moving at the inflow velocity (times the profile's factor at their height); the
    buffer's length along x is its whole number of lattice columns, so that a particle entering at the upstream
    face takes exactly the place the released one left."""
    d, up, ds, rho0 = case.dimension, case.dimension - 1, case.fluid.spacing, case.fluid.rest_density
    pts = lattice(q.lo, q.hi, ds)
    ncol = int(round((q.hi[0] - q.lo[0]) / ds))
    surf = q.surface if q.surface is not None else q.hi[up]
    rho = _hydrostatic(pts[:, up], surf, rho0, B, g)
    factor = profile_factor(q.profile, pts[:, up]) if q.profile else np.ones(len(pts))
    vel = np.zeros((len(pts), 3))
    vel[:, 0] = q.velocity * factor
    spec = {"index": index, "lo": list(q.lo), "hi": list(q.hi), "plane": q.lo[0] + ncol * ds, "length": ncol * ds,
            "velocity": q.velocity, "profile": [list(p) for p in q.profile] if q.profile else None, "surface": surf,
            "rows": int(len(pts) // max(ncol, 1)), "count": int(len(pts))}
    return pts, rho, vel, spec


def _open_boundaries(case: Case, system: System) -> None:
    """The inlet buffers' type (the last one: same mass and SPH coefficients as the fluid), the sinks, the drive,
    the probe lines and the sections, as the deck needs them."""
    if system.inflows:
        system.inflow_type = system.ntypes + 1
        system.type[system.type == -1] = system.inflow_type
    system.outflows = [{"index": i, "region": o.region.model_dump(mode="json")}
                       for i, o in enumerate(case.outflow, start=1)]
    if case.drive is not None:
        system.drive = case.drive.model_dump()
        if case.drive.discharge is not None:
            # a periodic flume's discharge Q = U_b V / L (V the water's volume, at rest density: N ds^d)
            d = case.dimension
            volume = float(np.count_nonzero(system.type == FLUID)) * case.fluid.spacing ** d
            length = case.domain.hi[0] - case.domain.lo[0]
            system.drive["bulk_velocity"] = case.drive.discharge * length / volume
    system.profiles = [p.model_dump() for p in case.output.profiles]
    ds = case.fluid.spacing if case.fluid is not None else 0.0
    system.sections = [{**s.model_dump(), "width": s.width or 2.0 * ds} for s in case.output.sections]


BED_OVERLAP = 0.1      # of the smaller radius: the contacts of a settled bed carry its weight (20 layers of
#                         2D discs on the Hertz law of spheres: 5 % at the bottom)


def _check_grain_overlaps(system: System, rel_tol: float = 1e-6, beds=frozenset()) -> None:
    """Refuse grains that overlap each other by more than ``rel_tol`` of the smaller radius (touching is
    allowed): a Hertz contact that starts compressed explodes on the first step. A pair with a grain of a settled
    bed (the entries ``beds``, kind "bed") may overlap by up to BED_OVERLAP: its contacts are at rest under the
    bed's weight (a 2D disc is a cylinder of unit length on the Hertz law of spheres, so it overlaps more)."""
    d = system.dimension
    c = [(gs.index, k, np.asarray(x[:d], float), float(r)) for gs in system.grains
         for k, (x, r) in enumerate(zip(gs.centers, _radii(system, gs)))]
    if len(c) < 2:
        return
    pts = np.array([x for _, _, x, _ in c])
    rad = np.array([r for *_, r in c])
    from scipy.spatial import cKDTree    # the candidate pairs within 2 r_max: O(n log n), not all pairs

    pairs = np.array(sorted(cKDTree(pts).query_pairs(2.0 * rad.max())), dtype=int).reshape(-1, 2)
    if not len(pairs):
        return
    i, j = pairs[:, 0], pairs[:, 1]
    gap = np.linalg.norm(pts[i] - pts[j], axis=1) - (rad[i] + rad[j])
    in_bed = np.array([e in beds for e, *_ in c])
    tol = np.where(in_bed[i] | in_bed[j], BED_OVERLAP, rel_tol)
    bad = np.flatnonzero(gap < -tol * np.minimum(rad[i], rad[j]))
    if len(bad):
        i, j, g = int(i[bad[0]]), int(j[bad[0]]), float(gap[bad[0]])
        raise ValueError(f"grains.{c[i][0] - 1}: grain {c[i][1]} at {pts[i].tolist()} overlaps grain {c[j][1]} "
                         f"of grains.{c[j][0] - 1} at {pts[j].tolist()} by {-g:.4g} m (centre distance "
                         f"must be >= the sum of the radii)")


def _radii(system: System, gs: GrainSpec) -> np.ndarray:
    """Per-grain radii of a grain entry (a bed has its own per grain)."""
    sel = np.flatnonzero(system.type == gs.type)[:len(gs.centers)]
    if len(sel) == len(gs.centers):
        return system.diameter[sel] / 2.0
    return np.full(len(gs.centers), gs.radius)


def _check_grains_in_walls(case: Case, system: System) -> None:
    """Refuse a grain whose sphere reaches into a wall of fixed particles or through a force-law plane it
    collides with (``grains = true``); a settled bed's grains may press into a plane by BED_OVERLAP of their radius
    (the contacts that carry its weight)."""
    d = system.dimension
    for gs in system.grains:
        tol = BED_OVERLAP if case.grains[gs.index - 1].kind == "bed" else 1e-6
        for x, r in zip(gs.centers, _radii(system, gs)):
            x = np.asarray(x[:d], float)
            for box in system.particle_walls:
                lo, hi = np.asarray(box["lo"], float), np.asarray(box["hi"], float)
                nearest = np.clip(x, lo, hi)
                if np.linalg.norm(x - nearest) < r * (1.0 - 1e-6):
                    raise ValueError(f"grains.{gs.index - 1}: the grain at {x.tolist()} (radius {r:g} m) reaches "
                                     f"into the particle wall {box['name']} [{box['lo']}, {box['hi']}]")
            for w in system.walls:
                reg = w.region
                if w.grains and reg.style == "plane" and reg.side == "in":
                    n = np.asarray(reg.normal[:d], float)
                    dist = float(np.dot(x - np.asarray(reg.point[:d], float), n / np.linalg.norm(n)))
                    if dist < r * (1.0 - tol):
                        raise ValueError(f"grains.{gs.index - 1}: the grain at {x.tolist()} (radius {r:g} m) lies "
                                         f"{dist:.4g} m from the wall plane through {reg.point} (wall {w.index}); it "
                                         f"must be at least its radius away on the water side")


def _hydrostatic(z, surface, rho0, B, g):
    depth = np.clip(surface - z, 0.0, None)
    if g == 0.0:
        return np.full(len(z), rho0)
    return rho0 * (1.0 + rho0 * g * depth / B) ** (1.0 / 7.0)    # (4.39); clipped above the surface


def grain_mass(radius: float, density: float, dim: int) -> float:
    """Sphere mass 4/3 pi r^3 rho (3D); in 2D a disc (cylinder per unit length) pi r^2 rho."""
    return density * (math.pi * radius ** 2 if dim == 2 else 4.0 / 3.0 * math.pi * radius ** 3)


def _add_grains(case: Case, system: System) -> None:
    d = case.dimension
    rho_f = case.fluid.rest_density if case.fluid else 1000.0
    g_vec = np.array(case.gravity_vector())
    g = float(np.linalg.norm(g_vec))
    for i, gr in enumerate(case.grains, start=1):
        radii = None
        if gr.kind == "sphere":
            centers = np.array([(list(gr.center) + [0.0])[:3]])
        elif gr.kind == "bed":
            centers, radii, rho_bed = _bed_file(gr, d)
            gr = gr.model_copy(update={"radius": gr.radius or float(radii.mean()),
                                       "density": gr.density or rho_bed})
            if gr.radius != float(radii.mean()):   # a given radius replaces the file's
                radii = np.full(len(centers), gr.radius)
        else:
            spacing = gr.spacing or 2.0 * gr.radius
            centers = lattice(gr.lo, gr.hi, spacing)
        m = grain_mass(gr.radius, gr.density, d)
        mlj = _grain_mlj(case, system, gr, centers)
        spec = GrainSpec(i, FIRST_GRAIN + i - 1, centers, gr.radius, gr.density, m, gr.hold_until, gr.fixed,
                         (list(gr.velocity or [0.0] * d) + [0.0])[:3], mlj)
        system.grains.append(spec)
        n = len(centers)
        system.x = np.vstack([system.x, centers])
        system.type = np.concatenate([system.type, np.full(n, spec.type)])
        if radii is None:
            system.diameter = np.concatenate([system.diameter, np.full(n, 2.0 * gr.radius)])
            system.mass = np.concatenate([system.mass, np.full(n, m)])
        else:       # a bed: per-grain diameters and masses, one type (mass of the mean grain per type)
            system.diameter = np.concatenate([system.diameter, 2.0 * radii])
            system.mass = np.concatenate([system.mass, [grain_mass(r, gr.density, d) for r in radii]])
        system.rho = np.concatenate([system.rho, np.full(n, rho_f)])


def _bed_file(gr, d: int):
    """Centres (n, 3), radii (n,) and density of a packed bed file (lmpsed.dem.bed.save_bed), shifted by
    ``offset``."""
    from .dem.bed import load_bed
    path = Path(gr.file)
    if not path.exists():
        raise ValueError(f"grains: bed file {path} not found")
    bed = load_bed(path)
    x = np.array(bed.positions, float).reshape(-1, 3)
    if d == 2 and np.any(np.abs(x[:, 2]) > 1e-12):
        raise ValueError(f"grains: bed file {path} is 3D (z != 0); a 2D case needs a bed in the xy plane")
    if gr.offset is not None:
        x[:, :d] += np.asarray(gr.offset, float)[:d]
    return x, np.asarray(bed.radii, float), float(bed.density)


def _fluid_clearance(case: Case, system: System) -> float:
    """How far beyond a grain's surface the initial water is removed: 0 (inside the grain only), or for
    ``coupling.fluid_clearance = "equilibrium"`` the MLJ law's equilibrium distance d_weq = psi_eq d_w0 (a packed
    bed: the pore water the law would expel at once is not laid out)."""
    if case.fluid is None or case.coupling.fluid_clearance != "equilibrium" or case.coupling.method != "mlj":
        return 0.0
    return case.coupling.psi_eq * case.coupling.d_w0_over_h * smoothing_length(case)


def _periodic_lengths(system: System) -> np.ndarray:
    """The box length along each periodic axis, 0 along the others (shape (dimension,))."""
    d = system.dimension
    return np.array([(hi - lo) if p else 0.0 for lo, hi, p in
                     zip(system.box_lo[:d], system.box_hi[:d], list(system.periodic)[:d])])


def _within(system: System, candidates: np.ndarray, centers, radii, periodic: bool = True) -> np.ndarray:
    """Mask over the particles: among ``candidates`` (indices), those closer than ``radii[k]`` (strictly) to some
    ``centers[k]``, the distance taken to the nearest periodic image (``periodic``). A k-d tree over the candidates answers each
    centre with the particles near it (O((n + m) log n), not every particle for every centre); the distance of
    each answer is then computed as ``x - c`` wrapped to the nearest image, so that the set is the one of the
    all-pairs comparison to the last bit."""
    from scipy.spatial import cKDTree

    d = system.dimension
    out = np.zeros(len(system.x), bool)
    centers = np.asarray(centers, float).reshape(-1, 3)[:, :d]
    radii = np.broadcast_to(np.asarray(radii, float), (len(centers),))
    if not len(candidates) or not len(centers):
        return out
    period = _periodic_lengths(system) if periodic else np.zeros(d)
    lo = np.asarray(system.box_lo[:d], float)
    per = period > 0
    safe = np.where(per, period, 1.0)

    def wrap(p):    # into [0, L) along the periodic axes (the tree's box); mod's round-up to L itself -> 0
        w = np.where(per, np.mod(p - lo, safe), p)
        return np.where(per & (w >= period), 0.0, w)

    tree = cKDTree(wrap(system.x[candidates, :d]), boxsize=period if np.any(per) else None)
    # a little more than r: the exact test below decides the particles on the sphere
    near = tree.query_ball_point(wrap(centers), radii * (1.0 + 1e-9) + 1e-12)
    for c, r, idx in zip(centers, radii, near):
        if not idx:
            continue
        idx = candidates[np.asarray(idx, int)]
        dx = system.x[idx, :d] - c
        dx -= period * np.round(dx / safe)    # the nearest periodic image
        out[idx[np.sum(dx ** 2, axis=1) < r * r]] = True
    return out


def _remove_fluid_inside_grains(system: System, clearance: float = 0.0) -> None:
    """Drop the SPH fluid particles whose centres lie inside a grain (or within ``clearance`` of its surface): the
    grain displaces that water (without this, a grain placed in the water starts with fluid particles inside it,
    which the MLJ law expels violently and which add their mass to the water). Boundary particles are kept."""
    if not system.grains or not np.any(system.type == FLUID):
        return
    fluid = np.flatnonzero(system.type == FLUID)
    centers = np.concatenate([np.asarray(g.centers, float).reshape(-1, 3) for g in system.grains])
    radii = np.concatenate([np.full(len(g.centers), g.radius + clearance) for g in system.grains])
    inside = _within(system, fluid, centers, radii)
    n = int(inside.sum())
    if n:
        keep = ~inside
        _pad_velocity(system)
        for name in System.ARRAYS:
            setattr(system, name, getattr(system, name)[keep])
    system.derived["fluid_removed_inside_grains"] = n


def _shell(r: float, ds: float, dim: int, k: int) -> np.ndarray:
    """Points on a circle (2D, equal angles) or sphere (3D, Fibonacci lattice) of radius r about the origin,
    round(area / ds^(dim-1)) of them, turned by the shell number k against the neighbouring shells."""
    if dim == 2:
        n = max(3, int(round(2.0 * math.pi * r / ds)))
        a = 2.0 * math.pi * (np.arange(n) + 0.5 * (k % 2)) / n
        return np.stack([r * np.cos(a), r * np.sin(a), np.zeros(n)], axis=1)
    n = max(4, int(round(4.0 * math.pi * r * r / (ds * ds))))
    i = np.arange(n)
    z = 1.0 - (2.0 * i + 1.0) / n
    rho = np.sqrt(1.0 - z * z)
    phi = math.pi * (3.0 - math.sqrt(5.0)) * i + k * 1.0
    return r * np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)


def _surface_shells(radius: float, ds: float, depth: float) -> tuple[list[float], float | None]:
    """The shells of a boundary-particle body: radii r_k = radius - (k + 1/2) ds while (k + 1/2) ds < ``depth``,
    and the radius of the disc or ball left inside the last one when it gets one centre point (None: no centre
    point; the body is hollow below the last shell, or filled by it)."""
    radii, k = [], 0
    while (k + 0.5) * ds < depth:
        r = radius - (k + 0.5) * ds
        if r < 0.5 * ds * (1.0 - 1e-9):        # (r = ds/2 exactly: a disc/ball of radius ds is left, a shell)
            return radii, (radius - k * ds if r > -0.5 * ds else None)
        radii.append(r)
        k += 1
    return radii, None


def surface_points(radius: float, ds: float, dim: int, depth: float) -> np.ndarray:
    """Boundary particles resolving a sphere (3D) or disc (2D) of ``radius`` centred at the origin: shells at
    r_k = radius - (k + 1/2) ds, k = 0, 1, ..., as long as (k + 1/2) ds < ``depth`` (the kernel support: deeper
    particles have no fluid neighbour), each with round(area / ds^(dim-1)) points (:func:`_shell`), and one
    point at the centre where the innermost shell would have a radius below ds/2. Each particle then stands
    for a volume ~ ds^dim, as a fluid particle does. Shape (n, 3)."""
    radii, centre = _surface_shells(radius, ds, depth)
    pts = [_shell(r, ds, dim, k) for k, r in enumerate(radii)] + ([np.zeros((1, 3))] if centre is not None else [])
    return np.concatenate(pts) if pts else np.zeros((0, 3))


def surface_volume(radius: float, ds: float, dim: int, depth: float) -> float:
    """The volume [m^dim] that the particles of :func:`surface_points` stand for: shell k the exact annulus
    r_k +- ds/2, the centre point the disc or ball left inside the last shell; a body whose shells stop at the
    kernel support (hollow) stands for the ball minus its hollow core, which no fluid particle reaches."""
    ball = (lambda r: math.pi * r * r) if dim == 2 else (lambda r: 4.0 / 3.0 * math.pi * r ** 3)
    radii, centre = _surface_shells(radius, ds, depth)
    core = 0.0 if centre is not None else max(radius - len(radii) * ds, 0.0)
    return ball(radius) - ball(core)


def body_fitted_gap(case: Case) -> float:
    """Distance [m] of the first body-fitted fluid shell from a grain's surface: ds/2 for boundary particles (the
    water's half spacing meets the surface particles' half spacing), the MLJ law's equilibrium gap
    d_weq = psi_eq d_w0 (section 4.4.1) for ``coupling.method = "mlj"``, so that the water starts in the law's
    equilibrium (the two agree for psi_eq = 1/3, d_w0 = h = 1.5 ds, the thesis' limit of section 5.2.3)."""
    ds = case.fluid.spacing
    if case.coupling.method == "boundary_particles":
        return 0.5 * ds
    h = case.fluid.smoothing_ratio * ds
    return case.coupling.psi_eq * case.coupling.d_w0_over_h * h


def _body_fitted_fluid(case: Case, system: System, blocks: list) -> None:
    """coupling.body_fitted_fluid (default for coupling.method = "boundary_particles"): replace the lattice fluid
    near each grain centre (n ds >= the kernel support) by n shells of fluid particles at r_s + gap + k ds
    (gap: :func:`body_fitted_gap`, ds/2 for boundary particles; the lattice is removed within
    r_s + gap + (n - 1/2) ds), laid out as the grain's
    surface shells (:func:`surface_points`), where they fall inside a fluid block. On the lattice, the number
    of fluid particles removed from a grain's place is whatever lattice points lie inside r_s (4 or 32 where
    pi r^2 / ds^2 = 7.07 or 28.3, by the lattice's offset), and the water at rest keeps that hole: the
    upthrust came out as rho g (removed particles) ds^dim, 14% low or 13% high (measured, 2D). Body-fitted
    shells hold one particle per ds^dim of their annulus, so the hole the water leaves is the grain's
    volume to within the shells' rounding; the lattice's mismatch is moved beyond the kernel's reach. Only for
    grains whose ball of radius r_s + n ds lies inside one fluid block (a grain held above the surface or
    near a wall keeps the plain lattice)."""
    d, ds = case.dimension, case.fluid.spacing
    der = system.derived
    support = der["kernel_support"]
    n = int(math.ceil(support / ds - 1e-9))
    gap = body_fitted_gap(case)
    g = vertical_gravity(case)
    up = d - 1
    balls, new = [], []
    for gs, c in [(gs, c) for gs in system.grains for c in gs.centers]:
        outer = gs.radius + gap + (n - 0.5) * ds
        block = next((b for b in blocks if np.all(c[:d] - outer >= np.asarray(b["lo"], float))
                      and np.all(c[:d] + outer <= np.asarray(b["hi"], float))), None)
        if block is None:
            continue        # not surrounded by water (e.g. held above the surface): the lattice is left as it is
        balls.append((c, outer))
        # the shells lie inside the ball of radius `outer`, hence inside `block`
        pts = np.concatenate([_shell(gs.radius + gap + k * ds, ds, d, k) + c for k in range(n)])
        surf = block.get("surface") if block.get("surface") is not None else block["hi"][up]
        rho = (_hydrostatic(pts[:, up], surf, case.fluid.rest_density, der["tait_B"], g)
               if block.get("hydrostatic", True) else np.full(len(pts), case.fluid.rest_density))
        new.append((pts, rho))
    remove = _within(system, np.flatnonzero(system.type == FLUID), [c for c, _ in balls], [r for _, r in balls],
                     periodic=False)
    keep = ~remove
    _pad_velocity(system)
    for name in System.ARRAYS:
        setattr(system, name, getattr(system, name)[keep])
    if new:
        xs = np.concatenate([p for p, _ in new])
        system.x = np.vstack([system.x, xs])
        system.type = np.concatenate([system.type, np.full(len(xs), FLUID)])
        system.diameter = np.concatenate([system.diameter, np.zeros(len(xs))])
        system.mass = np.concatenate([system.mass, np.full(len(xs), der["particle_mass"])])
        system.rho = np.concatenate([system.rho, np.concatenate([r for _, r in new])])
    der["fluid_body_fitted"] = {"removed": int(remove.sum()), "added": int(sum(len(p) for p, _ in new)),
                                "shells": n}


def _add_grain_surfaces(case: Case, system: System) -> None:
    """coupling.method = "boundary_particles": append each grain's surface particles (one extra LAMMPS type,
    hydrostatic density at their depth) and record their atom IDs. Their mass (one per type: the SPH pair styles
    read it) is rho_0 V_rep / N, the volume the shells stand for (:func:`surface_volume`) over their number, not the
    fluid particles' rho_0 ds^dim: in hydrostatic water at the start the pressure on a body of boundary
    particles adds up to rho_f g times the sum of their volumes m / rho (measured, 2D, r_s = 3 ds: 28 particles for pi r_s^2 = 28.27
    ds^2 gave an upthrust 0.074 N/m low, rho_f g times the missing 0.27 ds^2 is 0.076), and the shells' rounding
    round(2 pi r_k / ds) leaves their count 1-3 % off the body's volume. With several grain sizes the mass is the
    one that makes their total volume exact; each size's remaining volume error is in
    ``derived["surface_volume_error"]``."""
    d, ds = case.dimension, case.fluid.spacing
    der = system.derived
    system.surface_type = FIRST_GRAIN + len(system.grains)
    g = vertical_gravity(case)
    surface = der.get("water_surface")
    shells = [surface_points(gs.radius, ds, d, der["kernel_support"]) for gs in system.grains]
    volumes = [surface_volume(gs.radius, ds, d, der["kernel_support"]) for gs in system.grains]
    count = sum(len(sh) * len(gs.centers) for sh, gs in zip(shells, system.grains))
    volume = sum(v * len(gs.centers) for v, gs in zip(volumes, system.grains))
    mass = case.fluid.rest_density * volume / count if count else der["particle_mass"]
    der["surface_particle_mass"] = mass
    der["surface_volume_error"] = [len(sh) * mass / case.fluid.rest_density / v - 1.0 if len(sh) else 0.0
                                   for sh, v in zip(shells, volumes)]
    for gs, shell in zip(system.grains, shells):
        pts = np.concatenate([shell + c for c in gs.centers])     # (several centres: a fixed lattice or bed)
        first = len(system.x) + 1
        system.x = np.vstack([system.x, pts])
        system.type = np.concatenate([system.type, np.full(len(pts), system.surface_type)])
        system.diameter = np.concatenate([system.diameter, np.zeros(len(pts))])
        system.mass = np.concatenate([system.mass, np.full(len(pts), mass)])
        z = pts[:, d - 1]
        rho = (_hydrostatic(z, surface, case.fluid.rest_density, der["tait_B"], g) if surface is not None
               else np.full(len(pts), case.fluid.rest_density))
        system.rho = np.concatenate([system.rho, rho])
        gs.surface = (first, len(system.x))
    der["surface_particles_per_grain"] = [(g.surface[1] - g.surface[0] + 1) // len(g.centers) for g in system.grains]


def _grain_mlj(case: Case, system: System, gr, centers) -> dict:
    """MLJ parameters of the fluid-grain law, eq. (5.1): k = F ((h + r) / (h (1 - psi_eq)))^4."""
    if case.fluid is None or case.coupling.method != "mlj":
        return {}
    c, d = case.coupling, case.dimension
    ds, rho_f = case.fluid.spacing, case.fluid.rest_density
    h = smoothing_length(case)
    g = math.sqrt(sum(v * v for v in case.gravity_vector()))
    d_w0 = c.d_w0_over_h * h
    if c.stiffness is not None:
        force = physics.mlj_stiffness(1.0, d_w0, c.psi_eq * d_w0, gr.radius)
        force = c.stiffness / force                        # (8.28) solved for F
        basis = f"given stiffness k = {c.stiffness:g} N"
    elif c.reference_force in ("pressure", "pressure_hydrostatic"):
        # section 5.5: k follows each fluid particle's own pressure (pair mlj/pressure); this k (hydrostatic at the
        # grain's lowest point, the largest static value) is for the time step estimate and the report only
        surface = system.derived["water_surface"]
        depth = max(surface - float(centers[0][d - 1]) + gr.radius, ds)
        force = depth * rho_f * g * ds ** (d - 1)
        basis = "pressure: F = max(p_f, F_min / ds^(dim-1)) ds^(dim-1) per fluid particle (mlj/pressure)"
    elif c.reference_force == "hydrostatic":
        surface = system.derived["water_surface"]
        depth = max(surface - float(centers[0][d - 1]), ds)
        force = depth * rho_f * g * ds ** (d - 1)          # section 5.2.1
        basis = f"hydrostatic: (h_f - z_s) rho_f g ds^(dim-1), h_f - z_s = {depth:.4g} m"
    elif c.reference_force == "dynamic":
        w = c.reference_velocity or unhindered_terminal_velocity(gr.radius, gr.density, rho_f, d, g)
        force = 0.5 * rho_f * w ** 2 * ds ** (d - 1)       # section 5.3.1
        basis = f"dynamic: 0.5 rho_f w_s^2 ds^(dim-1), w_s = {w:.4g} m/s"
    else:
        force = float(c.reference_force)
        basis = "given"
    D_w = (c.cutoff_over_h or c.d_w0_over_h) * h
    k = physics.mlj_stiffness(force, d_w0, c.psi_eq * d_w0, gr.radius)   # (8.28); (5.1) for d_w0 = h
    return {"k": float(k), "d_w0": d_w0, "D_w": D_w, "psi_eq": c.psi_eq, "reference_force": force,
            "reference_force_basis": basis, "friction": c.friction, "friction_slope": c.friction_slope,
            "damping": c.damping,
            **({"pressure": {"rho0": rho_f, "c0": case.fluid.sound_speed, "ds": ds, "dim_exponent": d - 1,
                             "floor": 0.5 * ds * rho_f * g * ds ** (d - 1),
                             "source": (f"hydrostatic {'xyz'[d - 1]} {surface:.10g} {g:.10g}"
                                        if c.reference_force == "pressure_hydrostatic" else "tait")}}
               if c.reference_force in ("pressure", "pressure_hydrostatic") else {})}


def unhindered_terminal_velocity(radius, rho_s, rho_f, dim, g=9.81) -> float:
    """The grain's unhindered terminal velocity, the velocity scale of the dynamic MLJ reference force (section
    5.3.1): sphere with C_D = 0.44 (5.3) or cylinder with C_D = 1.2 (5.5)."""
    cd = 0.44 if dim == 3 else 1.2
    return float(physics.terminal_velocity(radius, rho_s, rho_f, cd, dim=dim, g=g))


def _wall_params(case: Case, system: System, w: Wall) -> dict:
    """Force-law wall parameters (section 5.2.2): the force to balance is the weight of the water column on a
    boundary particle, F = h_f rho_f g ds^(dim-1); MLJ: d_w0 = h, k from (4.125); kernel gradient: q = 1/2,
    m_w = fluid particle mass, rho_w from (4.132)."""
    if case.fluid is None or w.kind == "solid":
        return {}                         # a wall for the grains only (fix wall/gran/region)
    d, ds, rho_f = case.dimension, case.fluid.spacing, case.fluid.rest_density
    h = smoothing_length(case)
    g = vertical_gravity(case) or math.sqrt(sum(v * v for v in case.gravity_vector()))
    column = w.water_column or system.derived.get("water_surface") or h
    force = w.reference_force if w.reference_force != "water_column" else column * rho_f * g * ds ** (d - 1)
    friction = {"friction": w.friction, "friction_slope": w.friction_slope, "damping": w.damping}
    if w.support == "kernel":
        return {**_kernel_wall_params(case, system, w, force), **friction}
    if w.kind == "mlj":
        d_w0 = w.d_w0_over_h * h
        d_eq = w.psi_eq * d_w0
        k = physics.mlj_stiffness(force, d_w0, d_eq)
        return {"k": float(k), "d_w0": d_w0, "D_w": d_w0, "reference_force": force, "d_weq": d_eq, **friction}
    d_eq = w.psi_eq * h
    m_w = system.derived["particle_mass"]
    rho_w = physics.kernel_gradient_wall_density(force, d_eq, m_w, rho_f, h, case.fluid.sound_speed)
    return {"m_w": m_w, "rho_f": rho_f, "rho_w": float(rho_w), "h": h, "c_s": case.fluid.sound_speed,
            "reference_force": force, "d_weq": d_eq, **friction}


def _kernel_wall_params(case: Case, system: System, w: Wall, force: float) -> dict:
    """``support = "kernel"``: the wall supplies what the boundary particles of a particle wall would, the SPH
    pressure force (and continuity term) of the rows of boundary particles missing behind the plane, at ds/2, 3ds/2,
    ... (as many rows as reach into the kernel support 2h), each of the fluid particle mass, at rest at the
    hydrostatic pressure of their depth below the water surface (as the particle bottom's boundary particles start),
    against the fluid particle's own Tait pressure (``fix wall/mlj law kpress``). In water at rest this
    is, layer by layer, the force that the fluid particles within 2h of the wall lack (measured on the 2D tank's
    hydrostatic lattice, ds = 0.005 m: the first layer 77 %, the second 23 % of the column weight), which no law
    acting on the first layer alone can supply. Each kind adds its own law as a barrier below the first layer, zero
    from the first layer's height ds/2 up (the rows carry the load there; the rows' pressure is fixed, so they do not
    push back harder on a layer that sinks as a whole, as a real row of boundary particles would), the column weight
    at psi_eq ds/2: mlj the repulsive MLJ law, d_w0 = D_w = ds/2, k from (4.125); kgrad the kernel-gradient law
    (4.130-4.131) with support 2h_b = ds/2 (h_b = ds/4, q = 2 psi_eq at the equilibrium), m_w = the fluid particle
    mass, rho_w from (4.132) (its 1/delta growth makes the plane impenetrable)."""
    d, ds, rho_f = case.dimension, case.fluid.spacing, case.fluid.rest_density
    support = system.derived["kernel_support"]
    out = {"support": "kernel", "rho0": rho_f, "c_s": case.fluid.sound_speed, "kernel_support": support,
           "spacing": ds, "m_w": system.derived["particle_mass"],
           "rows": int(math.ceil(support / ds - 0.5 - 1e-9)), "gravity": list(case.gravity_vector()),
           "surface": float(system.derived.get("water_surface") or 0.0),
           "reference_force": force}
    d_w0 = 0.5 * ds              # the first layer's height above the plane: the barrier is zero from there up
    if w.kind == "mlj":
        out.update(k=float(physics.mlj_stiffness(force, d_w0, w.psi_eq * d_w0)), d_w0=d_w0, D_w=d_w0,
                   d_weq=w.psi_eq * d_w0)
    else:
        h_b, m_w = 0.5 * d_w0, system.derived["particle_mass"]
        rho_w = physics.kernel_gradient_wall_density(force, w.psi_eq * d_w0, m_w, rho_f, h_b, case.fluid.sound_speed)
        out.update(rho_f=rho_f, rho_w=float(rho_w), h=h_b, d_weq=w.psi_eq * d_w0)
    return out


def _check_inside(case: Case, system: System) -> None:
    lo = np.array(system.box_lo)
    hi = np.array(system.box_hi)
    d = system.dimension
    pts = system.x[:, :d]
    pad = np.zeros(len(pts))
    is_grain = system.type >= FIRST_GRAIN
    pad[is_grain] = system.diameter[is_grain] / 2
    # a grain may reach across a periodic boundary (its centre inside the box)
    per = np.array([bool(p) for p in list(system.periodic)[:d]])
    pad2 = np.where(per[None, :], 0.0, pad[:, None])
    bad = np.any((pts - pad2 < lo) | (pts + pad2 > hi) | (pts < lo) | (pts >= hi), axis=1)
    if np.any(bad):
        first = pts[np.argmax(bad)]
        raise ValueError(f"domain: {int(bad.sum())} particles lie outside [domain.lo, domain.hi] = "
                         f"[{system.box_lo}, {system.box_hi}], e.g. at {first.tolist()}; enlarge the domain")


def _contacts_possible(system: System) -> bool:
    """A grain that moves can touch a wall or another grain (fixed grains never collide with each other)."""
    moving = [g for g in system.grains if not g.fixed]
    if not moving:
        return False
    return any(w.grains for w in system.walls) or sum(len(g.centers) for g in system.grains) > 1


def time_step(case: Case, system: System) -> dict:
    """Time step (4.46) for the fluid combined with the grain contact limit; returns value and limiting term.
    A given ``run.dt`` is refused when it resolves a Hertz contact (4.99) with fewer than 10 steps."""
    nsub = case.run.grain_substeps
    if nsub != 1:
        _check_substeps(case, system)
    if case.run.dt != "auto":
        dt = float(case.run.dt)
        n = 1 if nsub == "auto" else nsub
        system.derived["grain_substeps"] = n
        if _contacts_possible(system):
            gs = min(system.grains, key=lambda s: s.radius)
            tc = float(physics.hertz_contact_time(gs.radius, gs.density, case.material.impact_velocity,
                                                  system.derived["youngs_modulus"], case.material.poisson,
                                                  mass=gs.mass))
            if dt / n > tc / 10.0:
                what = ("run.dt" if n == 1 else "run.dt / run.grain_substeps")
                raise ValueError(f"run.dt = {dt:.4g} s{'' if n == 1 else f' with run.grain_substeps = {n}'}: a grain "
                                 f"contact lasts t_c = {tc:.4g} s (4.99, grains.{gs.index - 1} at "
                                 f"material.impact_velocity); allowed 0 < {what} <= t_c/10 = {tc / 10.0:.4g} s "
                                 f"('auto' takes t_c/20)")
        return {"dt": dt, "limit": "given in the case file"}
    cands = {}
    if case.fluid is not None:
        h = system.derived["smoothing_length"]
        nu = case.fluid.dynamic_viscosity / case.fluid.rest_density if case.fluid.viscosity == "morris" else None
        g = math.sqrt(sum(v * v for v in case.gravity_vector())) or None
        cands["sph_cfl h/c_s (4.46)"] = case.run.cfl * h / case.fluid.sound_speed
        if nu:
            cands["sph_viscous h^2/nu (4.46)"] = case.run.cfl * h * h / nu
        if g:
            cands["sph_acceleration sqrt(h/g) (4.46)"] = case.run.cfl * math.sqrt(h / g)
    for gs in system.grains:
        # MLJ oscillator of a fluid particle at its equilibrium: k_eff = dF/dx = 4 k^(1/4) F^(3/4) / (d_w0 + r)
        mlj = gs.mlj
        if mlj and case.fluid is not None:
            k_eff = 4.0 * mlj["k"] ** 0.25 * mlj["reference_force"] ** 0.75 / (mlj["d_w0"] + gs.radius)
            period = 2.0 * math.pi * math.sqrt(system.derived["particle_mass"] / k_eff)
            cands[f"mlj_oscillation grain{gs.index} (T/20)"] = period / 20.0
    cands.update(system.timestep_limits)     # the experiment's instruments (e.g. a spring's period)
    if _contacts_possible(system):
        gs = min(system.grains, key=lambda s: s.radius)
        mat = case.material
        E = system.derived["youngs_modulus"]
        tc = float(physics.hertz_contact_time(gs.radius, gs.density, mat.impact_velocity, E, mat.poisson,
                                             mass=gs.mass))   # 2D: the disc's (unit length)
        system.derived["contact_time"] = tc
        if nsub == 1:
            cands["dem_contact_time t_c/20 (4.99)"] = tc / 20.0
        else:
            others = [v for v in cands.values()]
            n = nsub if nsub != "auto" else (max(1, math.ceil(min(others) / (tc / 20.0) * (1 - 1e-12)))
                                             if others else 1)
            system.derived["grain_substeps"] = n
            label = "dem_contact_time t_c/20 (4.99)" if n == 1 else f"dem_contact_time t_c/20 x {n} sub-steps (4.99)"
            cands[label] = n * tc / 20.0
    else:
        system.derived["grain_substeps"] = 1
    if not cands:
        raise ValueError("run.dt = 'auto': nothing limits the time step here (no fluid, no grain contact, no "
                         "instrument); give run.dt in seconds")
    name = min(cands, key=cands.get)
    return {"dt": cands[name], "limit": name, "candidates": cands}


def _check_substeps(case: Case, system: System) -> None:
    """``run.grain_substeps`` other than 1 needs grains that touch, integrated as spheres (fix grain/substep:
    one fix for all free grains, released together)."""
    n = case.run.grain_substeps
    if not _contacts_possible(system):
        raise ValueError(f"run.grain_substeps = {n!r}: no grain contact is possible in this case (nothing to "
                         "sub-step); allowed: 1")
    if system.surface_type:
        raise ValueError(f"run.grain_substeps = {n!r}: the grains are rigid bodies of boundary particles (fix "
                         "rigid), not DEM spheres; allowed: 1")
    free = [g for g in system.grains if not g.fixed and g.hold_until < case.run.time]
    if len({round(g.hold_until, 12) for g in free}) > 1:
        raise ValueError(f"run.grain_substeps = {n!r}: the free grains are released at different times "
                         f"(grains.*.hold_until = {sorted({g.hold_until for g in free})}); one sub-stepping "
                         "integrator takes them all: allowed with one release time, else 1")
