"""The fluid model's part of the deck: SPH pair styles (Tait EOS with artificial or Morris viscosity, density
diffusion, artificial stress, the hydrostatic split), the SPH integrators and the fluid's own fixes (XSPH,
shifting, Shepard)."""
from __future__ import annotations

from ..builder import BOUNDARY, FLUID, System
from .parts import SHIFT, XSPH, Part


def diffusion_variant(system: System) -> str:
    """The density-diffusion variant's pair_style arguments (sph/delta, sph/taitwater/delta). Fourtakas' hydrostatic
    correction takes gravity's vertical component only: the water is hydrostatic along the vertical, and along a
    tilted flume's bed (or a body force along a periodic axis) its pressure does not grow."""
    f = system.fluid
    variant = f.density_diffusion_variant
    if variant == "fourtakas":
        g = [0.0, 0.0, 0.0]
        up = system.dimension - 1
        g[up] = system.derived["gravity_vector"][up]
        variant += f" {g[0]:.10g} {g[1]:.10g} {g[2]:.10g} {f.rest_density:.10g}"
    return variant


def fused_fluid_loop(system: System) -> bool:
    """True where pair sph/taitwater/delta replaces sph/taitwater (or sph/taitwater/morris) + sph/delta (+ sph/split,
    + the mixing length's forces): a density diffusion without limiter (molteni, fourtakas, or antuono with its
    gradient pass first) or fourtakas with the global limiter, with artificial or Morris' viscosity."""
    f = system.fluid
    return (f is not None and f.viscosity in ("artificial", "morris") and f.density_diffusion > 0
            and f.density_diffusion_variant in ("molteni", "fourtakas", "antuono")
            and (f.density_diffusion_limiter == "none"
                 or (f.density_diffusion_limiter == "global" and f.density_diffusion_variant == "fourtakas")))


def _mixing_length(system: System) -> bool:
    return getattr(system.fluid, "turbulence", "none") == "mixing_length"


def sph_pairs(system: System) -> list[str]:
    """The SPH type pairs: fluid and wall particles, the grain surface particles with both (S S sets the type's
    rho0, c and B, which sph/taitwater stores per I type; S-S pairs are excluded) and the inlet buffers' type."""
    S, T = system.surface_type, system.inflow_type
    pairs = [f"{FLUID}*{BOUNDARY} {FLUID}*{BOUNDARY}"] + ([f"{FLUID}*{BOUNDARY} {S}", f"{S} {S}"] if S else [])
    if T:   # the inlet buffers' particles: the fluid's coefficients (T T sets the type's rho0, c, B; T-T excluded)
        pairs += [f"{FLUID}*{BOUNDARY} {T}"] + ([f"{S} {T}"] if S else []) + [f"{T} {T}"]
    return pairs


def viscous_model(system: System) -> tuple[str, str]:
    """The viscous term's model and coefficients (also those of the no-slip overlay sph/noslip)."""
    f, der = system.fluid, system.derived
    if f.viscosity == "artificial":
        return "artificial", f"{der['lammps_alpha']:.10g} {f.sound_speed:.10g}"
    return "morris", f"{f.dynamic_viscosity:.10g}"


def split_args(system: System) -> str | None:
    """Arguments of pair sph/split and fix sph/hydrostatic (water level, rho0, c, gravity, background), or None."""
    f = system.fluid
    if f is None or not f.hydrostatic_split:
        return None
    gv = system.derived["gravity_vector"]
    pb = f.hydrostatic_split_background
    background = f" background {pb:.10g}" if pb > 0 else ""   # kept in the pairs (sph_common.h ramp)
    return (f"{f.water_level:.10g} {f.rest_density:.10g} {f.sound_speed:.10g} "
            f"{gv[0]:.10g} {gv[1]:.10g} {gv[2]:.10g}{background}")


def fluid_part(system: System) -> Part:
    part = Part()
    part.groups += [(10, f"group fluid type {FLUID}"), (10, f"group boundary type {BOUNDARY}")]
    if system.fluid is None:
        return part
    part.neighbor.append(f"neigh_modify    exclude type {BOUNDARY} {BOUNDARY}")
    _pairs(system, part)
    _fixes(system, part)
    return part


def _pairs(system: System, part: Part) -> None:
    f, der = system.fluid, system.derived
    support = f"{der['kernel_support']:.10g}"
    pairs = sph_pairs(system)
    fused, split = fused_fluid_loop(system), split_args(system)
    if fused:
        # sph/taitwater (or /morris) and the single-pass density diffusion in one neighbour loop (1.37x faster
        # in AA3D; Morris' viscosity: pair_sph_taitwater_delta.md)
        morris = f.viscosity == "morris"
        visc = f.dynamic_viscosity if morris else der["lammps_alpha"]
        tait = f"{f.rest_density:.10g} {f.sound_speed:.10g} {visc:.10g} {support}"
        words = (" dissipative global" if f.density_diffusion_limiter == "global" else "") + \
            (" morris" if morris else "") + (" eddy" if _mixing_length(system) else "")
        if split:      # the pairs with p - p_R, in the same loop (as pair sph/split)
            words += f" split {split}"
        part.pair_styles.append((10, f"sph/taitwater/delta {diffusion_variant(system)}{words}"))
        part.pair_coeffs += [(10, f"{tp} sph/taitwater/delta {tait} 0") for tp in pairs]
        # the diffusion between fluid particles only, as sph/delta
        part.pair_coeffs.append((10, f"{FLUID} {FLUID} sph/taitwater/delta {tait} {f.density_diffusion:.10g}"))
    else:
        if f.viscosity == "artificial":
            style = "sph/taitwater"
            args = f"sph/taitwater {f.rest_density:.10g} {f.sound_speed:.10g} {der['lammps_alpha']:.10g} {support}"
        else:
            style = "sph/taitwater/morris"
            args = (f"sph/taitwater/morris {f.rest_density:.10g} {f.sound_speed:.10g} "
                    f"{f.dynamic_viscosity:.10g} {support}")
        part.pair_styles.append((10, style))
        part.pair_coeffs += [(10, f"{tp} {args}") for tp in pairs]
        if f.density_diffusion > 0:
            variant = diffusion_variant(system)
            if f.density_diffusion_limiter != "none":
                variant += f" dissipative {f.density_diffusion_limiter}"
            part.pair_styles.append((40, f"sph/delta {variant}"))
            part.pair_coeffs.append((40, f"{FLUID} {FLUID} sph/delta {f.density_diffusion:.10g} {support} "
                                         f"{f.sound_speed:.10g}"))
    if getattr(f, "wall_model", "continuity") == "no_slip":    # the walls' mirrored velocity in the viscous term
        model, coef = viscous_model(system)
        part.pair_styles.append((30, f"sph/noslip integrate_boundary {model}"))
        part.pair_coeffs.append((30, f"{FLUID} {BOUNDARY} sph/noslip {coef} {support}"))
    if _mixing_length(system):   # the eddy viscosity between fluid particles
        axis = "y" if system.dimension == 2 else "z"
        # fused: its gradient pass first (nu_t), its forces in the fused loop (sph/taitwater/delta ... eddy), one
        # pass fewer (pair_sph_taitwater_delta.md)
        order = 5 if fused else 35
        part.pair_styles.append((order, f"sph/mixing_length kappa {f.turbulence_kappa:.10g} axis {axis} "
                                        f"bed {f.turbulence_bed:.10g} depth {f.turbulence_depth:.10g}"
                                        + (" forces no" if fused else "")))
        part.pair_coeffs.append((order, f"{FLUID} {FLUID} sph/mixing_length {support}"))
    if split and not fused:   # the pairs without the hydrostatic pressure (pair sph/split)
        part.pair_styles.append((20, f"sph/split {split}"))
        part.pair_coeffs += [(20, f"{tp} sph/split {support}") for tp in pairs]   # the same pairs
    if f.artificial_stress > 0:
        part.pair_styles.append((50, "sph/artstress"))
        part.pair_coeffs.append((50, f"{FLUID} {FLUID} sph/artstress {f.rest_density:.10g} {f.sound_speed:.10g} "
                                     f"{f.artificial_stress:.10g} {f.artificial_stress_exponent:.10g} "
                                     f"{support} {f.spacing:.10g}"))


def _boundary_fix(system: System) -> str:
    """The walls of fixed particles (fluid.wall_model): continuity density, or the pressure extrapolated from the
    water (Adami et al. 2012) with or without the mirrored no-slip velocity (pair sph/noslip, :func:`_pairs`)."""
    f, der = system.fluid, system.derived
    model = getattr(f, "wall_model", "continuity")
    if model == "continuity":
        return "fix             integrate_boundary boundary sph/stationary"
    g = der["gravity_vector"]
    return (f"fix             integrate_boundary boundary sph/moving extrapolate fluid {f.rest_density:.10g} "
            f"{f.sound_speed:.10g} {der['kernel_support']:.10g} {g[0]:.10g} {g[1]:.10g} {g[2]:.10g}"
            + (" noslip viscous" if model == "no_slip" else ""))


def _fixes(system: System, part: Part) -> None:
    f, der = system.fluid, system.derived
    support = f"{der['kernel_support']:.10g}"
    part.fixes += [(10, "fix             integrate_fluid fluid sph"), (10, _boundary_fix(system)),
                   (20, "fix             vestsync all sph/vestsync")]
    split = split_args(system)
    if split:   # the hydrostatic pressure the pairs leave out: -grad p_H / rho, and the grains' share of it
        part.fixes.append((25, f"fix             hydrostatic_fluid fluid sph/hydrostatic {split}"))
        if system.grains:
            part.fixes.append((25, f"fix             hydrostatic_grains grains sph/hydrostatic {split} grain"))
    if f.xsph_epsilon > 0:
        part.fixes.append((30, f"fix             {XSPH} fluid sph/xsph {f.xsph_epsilon:.10g} {support}"))
    if f.shifting > 0:   # particle shifting (Lind et al. 2012), fix_sph_shift.md
        part.groups.append((45, "group sph_support union fluid boundary" + (" grain_surface" if system.surface_type
                                                                             else "")))
        # with the fused loop its first pass's sums come from that loop (sums pair; checked at each set-up)
        sums = " sums pair" if fused_fluid_loop(system) else ""
        part.fixes.append((30, f"fix             {SHIFT} fluid sph/shift {f.shifting:.10g} {support} "
                               f"{f.spacing:.10g} sph_support{sums}"))
    if f.shepard_every > 0:
        part.fixes.append((30, f"fix             shepard fluid sph/shepard {f.shepard_every} {support}"))
