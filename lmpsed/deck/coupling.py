"""The fluid-grain coupling's part of the deck: the MLJ law of the thesis (pair mlj, mlj/pressure) or the grains'
surfaces of SPH boundary particles (groups, the surface integrator fix sph/moving, the no-slip overlay)."""
from __future__ import annotations

from ..builder import BOUNDARY, FLUID, System
from .fluid import split_args, viscous_model
from .parts import Part


def coupling_part(system: System) -> Part:
    part = Part()
    if system.surface_type:
        _surface_particles(system, part)
    if system.fluid is not None and system.grains:
        if system.coupling.method == "unresolved":
            _unresolved(system, part)
        else:
            _mlj(system, part)
    return part


def _unresolved(system: System, part: Part) -> None:
    """Immersed grains (pair sph/dem/drag): pressure-gradient force and drag from the water around each grain, the
    drag's reaction on the water (reaction drag, the style's default); nu for the grain Reynolds number is the
    water's (Morris viscosity) or 1e-6 m^2/s. Fixed grains take no part unless ``coupling.fixed_grains_drag`` (a
    base under the water's floor: with them in it, a 2D periodic flume over a base lost a particle through its floor
    within 0.2 s, without them it ran; in the 3D flume they hold the water in the base's pores, which otherwise
    slides over the frictionless floor). ``coupling.lift_coefficient`` > 0 adds the shear lift (``lift C_L``); the
    pairs' support is the builder's ``coupling_support`` (``coupling.coarse_graining_radius``, default max(2h, 1.5 d);
    a system saved before it: 2h); ``coupling.velocity_averaging = "layer"``: the drag's water velocity from the
    domain's profile across the bed in bins of the water's spacing (``layer ds``); ``coupling.turbulent_fluctuations``:
    the near-bed turbulent fluctuations of the water's velocity (``fluctuations u* bed H seed``, with
    ``time_factor`` / ``decay_factor`` where the case's factors differ from 1); ``coupling.drag_factor`` != 1: the
    drag times that factor (``drag_factor F``); ``coupling.sheltering = "exposure"``: the drag split at the zero
    plane (``exposure ZP``, the builder's ``exposure_plane``)."""
    f, der = system.fluid, system.derived
    nu = f.dynamic_viscosity / f.rest_density if f.viscosity == "morris" else 1.0e-6
    c = system.coupling
    options = (" hindrance difelice" if c.hindrance == "di_felice" else "") + \
        (f" lift {c.lift_coefficient:.10g}" if c.lift_coefficient > 0 else "") + \
        (f" layer {f.spacing:.10g}" if c.velocity_averaging == "layer" else "") + \
        (f" drag_factor {c.drag_factor:.10g}" if c.drag_factor != 1.0 else "") + \
        (f" exposure {c.exposure_plane:.10g}" if getattr(c, "exposure_plane", None) is not None else "")
    fl = c.fluctuations
    if fl:
        options += f" fluctuations {fl['friction_velocity']:.10g} {fl['bed']:.10g} {fl['depth']:.10g} {fl['seed']}"
        for key in ("time_factor", "decay_factor"):       # (a system saved before them: 1)
            if fl.get(key, 1.0) != 1.0:
                options += f" {key} {fl[key]:.10g}"
    support = der.get("coupling_support", der["kernel_support"])
    part.pair_styles.append((60, "sph/dem/drag gradient corrected" + options))   # exact for a linear pressure field
    for g in (g for g in system.grains if not g.fixed or system.coupling.fixed_grains_drag):
        part.pair_coeffs.append((60, f"{FLUID} {g.type} sph/dem/drag {support:.10g} "
                                     f"{f.rest_density:.10g} {f.sound_speed:.10g} {nu:.10g}"))


def _surface_particles(system: System, part: Part) -> None:
    """Boundary-particle coupling: each grain + its surface particles are one rigid body."""
    S, der, f, c = system.surface_type, system.derived, system.fluid, system.coupling
    part.groups.append((30, f"group grain_surface type {S}"))
    for g in system.grains:
        part.groups.append((30, f"group grain{g.index}_surface id {g.surface[0]}:{g.surface[1]}"))
        part.groups.append((30, f"group grain{g.index}_body union grain{g.index} grain{g.index}_surface"))
    # the SPH sums read the per-type mass: the volume the shells stand for, over their number (builder)
    part.masses.append(f"mass {S} {der.get('surface_particle_mass', der['particle_mass']):.12g}")
    # surface particles: no pairs within a body, none with the grain centres (granular only)
    part.neighbor.append(f"neigh_modify    exclude type {S} {S}")
    for g in system.grains:
        part.neighbor.append(f"neigh_modify    exclude type {g.type} {S}")
    if c.no_slip and c.no_slip_mode == "viscous":
        # no-slip grain surface in the viscous term only: the mirrored velocity of fix sph/moving (pair sph/noslip)
        model, coef = viscous_model(system)
        part.pair_styles.append((30, f"sph/noslip integrate_surface {model}"))
        part.pair_coeffs.append((30, f"{FLUID} {S} sph/noslip {coef} {der['kernel_support']:.10g}"))
    # surface particles: density from the surrounding fluid's pressure (Adami et al. 2012), velocity (vest) from the
    # rigid motion
    gv = der["gravity_vector"]
    split = split_args(system)
    background = f" background {f.hydrostatic_split_background:.10g}" if split and \
        f.hydrostatic_split_background > 0 else ""
    part.fixes.append((15, f"fix             integrate_surface grain_surface sph/moving extrapolate fluid "
                           f"{f.rest_density:.10g} {f.sound_speed:.10g} "
                           f"{der['kernel_support']:.10g} {gv[0]:.10g} {gv[1]:.10g} {gv[2]:.10g}"
                           + ((" noslip" + (" viscous" if c.no_slip_mode == "viscous" else "")) if c.no_slip else "")
                           + (f" hydro {f.water_level:.10g}{background}" if split else "")))


def _mlj(system: System, part: Part) -> None:
    """The thesis' fluid-grain law (section 4.4.1): pair mlj, or mlj/pressure (section 5.5) per grain type."""
    grains = system.grains
    if any(g.mlj and not g.mlj.get("pressure") for g in grains):
        part.pair_styles.append((60, "mlj"))
    if any(g.mlj.get("pressure") for g in grains):
        part.pair_styles.append((60, "mlj/pressure"))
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
            part.pair_coeffs.append((60, f"{FLUID}*{BOUNDARY} {g.type} mlj/pressure {p['psi_eq']:.10g} "
                                         f"{p['d_w0']:.10g} {p['D_w']:.10g} {q['ds']:.10g} {q['dim_exponent']} "
                                         f"{q['rho0']:.10g} {q['c0']:.10g}{extra} floor {q['floor']:.10g} "
                                         f"source {q['source']}"))
            continue
        part.pair_coeffs.append((60, f"{FLUID}*{BOUNDARY} {g.type} mlj {p['k']:.10g} {p['d_w0']:.10g} "
                                     f"{p['D_w']:.10g}{extra}"))
