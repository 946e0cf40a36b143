"""The case files of ``cases/channel/`` (thesis section 5.4), written by :func:`write_case_files`.

Geometry (the thesis gives the channel length, the 45 degree weir, the inflow ramp and the sink, Fig. 5-18, but no
drawing dimensions; these are lmpsed's, with their reasons):

- x along the flow, y up; the bed y = 0 (MLJ law, d_w0 = h, d_weq = h/2, F = rho_f g h_f ds, tanh friction
  (4.133) with mu_v and eta = 0.1 s/m) from the inflow plane x = 0 to the weir; the slope S_b = 0.0035 is a
  tilted gravity (gravity.slope = atan S_b), so the bed is the box's x axis;
- inlet: a buffer (fix sph/inflow) of ceil(support / ds) + 1 columns over the full depth h_f = 0.09 m at the
  uniform u_m = 0.4 m/s (q = u_m h_f = 0.036 m^2/s, (5.9)), on top of a ramp RAMP_HEIGHT = 0.02 m high that falls
  to the bed at 1:5 over 0.1 m (Fig. 5-18 left: the flow accelerates away from the inlet, which keeps the
  particles there from being squeezed);
- weir: a parallelogram whose upstream face rises at 45 degrees from the bed to the crest height h_w, crest
  0.02 m long, ending at x = 1.5 m (the channel length); it acts on the fluid only, without friction (a pressure
  boundary, section 5.4.2);
- sink: everything at x >= 1.5 m (fix sph/outflow), the box ends 0.12 m further, so a particle is deleted long
  before it could reach the box's end; a particle that leaves anywhere else stops the run;
- profile: Shepard interpolation (compute sph/probe) on the vertical line x = 1.2 m (the thesis' station), every
  ds/2 from ds/4 to 0.1225 m; depth and discharge through the slab |x - 1.2| < ds there;
- 30 s from an empty channel, averaged over 20-30 s (section 5.4.1).
"""
from __future__ import annotations

import math
from pathlib import Path

from ... import physics

FLOW_DEPTH, SLOPE, GRAIN, MEAN_VELOCITY, LENGTH, SOUND_SPEED = 0.09, 0.0035, 0.03, 0.4, 1.5, 13.0
RAMP_HEIGHT, RAMP_RUN, CREST, STATION = 0.02, 0.1, 0.02, 1.2
ETA = 0.1
WEIR_DEPTH = 10.0
# section 5.4: (h_w, mu_v, alpha) calibrated by the thesis and its a-priori estimates
THESIS = {("A", "calibrated"): (0.0275, 0.16, 0.005), ("AA", "calibrated"): (0.025, 0.21, 0.03),
          ("A", "estimated"): (0.03, 0.154, 0.01), ("AA", "estimated"): (0.03, 0.235, 0.01)}
# lmpsed's own calibration (docs/channel.md): case A's weir crest by `lmpsed calibrate` on profile_mean_error_pct = 0
# from the thesis' values (4 trials: 0.0275 -> +5.2 %, 0.0325 -> -2.3 %, 0.03098 -> -0.7 %, 0.03059 -> -0.4 %),
# rounded to 0.031 m; the bed friction left at the thesis' mu_v (0.16 -> 0.22 moved the lower profile by 0.06 %,
# less than the run-to-run scatter)
RECALIBRATED = {("A", "recalibrated"): (0.031, 0.16, 0.005),
                # AA: the weir raised to 0.0315 m (0.025 -> 0.030 -> 0.0315 m on the depth, docs/channel.md), the
                # thesis' mu_v, and instead of its alpha (a laminar film or a plug at the station) water's viscosity
                # with the mixing-length closure (alpha None below), fed with the developed profile (5.8) at the
                # inlet (developed_inflow_profile; with the uniform inlet the closure leaves a plug, 10.4 %)
                ("AA", "developed"): (0.0315, 0.21, None)}
SPACING = {"A": 0.01, "AA": 0.005}
# the turbulence closure in place of the artificial viscosity (as periodic_A): water's viscosity (Morris) and
# Prandtl's mixing length l = kappa y sqrt(1 - y/h_f) above the bed y = 0 (pair sph/mixing_length)
CLOSURE = {"viscosity": "morris", "dynamic_viscosity": 1.0e-3, "turbulence": "mixing_length", "turbulence_bed": 0.0,
           "turbulence_depth": FLOW_DEPTH}


def estimated_friction(ds: float) -> float:
    """mu_v from (4.138) as section 5.4.2: the wall's friction at the near-bed velocity u_w = u(d_weq) of (5.8)
    carries the bed shear of the column over one particle, mu_v F tanh(eta u_w) = rho g h_f S_b ds^(d-1), with
    F = rho g h_f ds^(d-1): mu_v = S_b / tanh(eta u_w)."""
    d_weq = 0.5 * 1.5 * ds
    u_w = float(physics.bezzola_velocity(d_weq, FLOW_DEPTH, SLOPE, GRAIN))
    return SLOPE / math.tanh(ETA * u_w)


def _walls(ds: float, weir: float, mu_v: float) -> list[dict]:
    law = {"kind": "mlj", "grains": False, "psi_eq": 0.5, "water_column": FLOW_DEPTH}
    bottom = {**law, "friction": mu_v, "friction_slope": ETA}
    lo_y = -0.1                              # the parallelograms reach below the bed (the bed plane is in front)
    ramp_tilt = -RAMP_RUN / RAMP_HEIGHT * (RAMP_HEIGHT - lo_y)     # 1:5 face through (0, h_r) and (RAMP_RUN, 0)
    ramp_hi_x = RAMP_RUN - ramp_tilt * (0.0 - lo_y) / (RAMP_HEIGHT - lo_y)
    foot = LENGTH - CREST - weir             # the 45 degree face from (foot, 0) to (foot + h_w, h_w)
    # the weir's parallelogram reaches WEIR_DEPTH below the bed, so that its crest height alone (walls.2.region.hi.1,
    # e.g. for lmpsed calibrate) moves the crest up or down with the face still at 45 degrees to 1e-3 and the crest's
    # downstream end at x = 1.5 m
    weir_lo_y = -WEIR_DEPTH
    weir_tilt = weir - weir_lo_y
    return [
        {**bottom, "region": {"style": "plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
        {**bottom, "region": {"style": "prism", "lo": [ramp_hi_x - 0.5, lo_y], "hi": [ramp_hi_x, RAMP_HEIGHT],
                              "tilt": [ramp_tilt, 0.0, 0.0], "side": "out"}},
        {**law, "region": {"style": "prism", "lo": [foot + weir_lo_y, weir_lo_y],
                           "hi": [foot + weir_lo_y + CREST, weir], "tilt": [weir_tilt, 0.0, 0.0], "side": "out"}},
    ]


def developed_inflow_profile(ds: float) -> list[list[float]]:
    """The inlet's [[height, factor], ...] for a developed flow: Bezzola's u(z) of (5.8) (0 where it would be
    negative) at every lattice row z = (k + 1/2) ds above the ramp over u_m's row mean, so that the inlet
    releases the same discharge u_m h_f as the uniform one; linear between the rows, 0 at the ramp."""
    rows = [(k + 0.5) * ds for k in range(int(round(FLOW_DEPTH / ds)))]
    u = [max(float(physics.bezzola_velocity(z, FLOW_DEPTH, SLOPE, GRAIN)), 0.0) for z in rows]
    mean = sum(u) / len(u)
    return ([[RAMP_HEIGHT, 0.0]] + [[RAMP_HEIGHT + z, v / mean] for z, v in zip(rows, u)]
            + [[RAMP_HEIGHT + FLOW_DEPTH, u[-1] / mean]])


def case_dict(resolution: str, variant: str) -> dict:
    """Case A or AA (``resolution``) with the thesis' ``variant`` = "calibrated" or "estimated" parameters, or
    lmpsed's: A "recalibrated", AA "developed" (with :func:`developed_inflow_profile` at the inlet)."""
    ds = SPACING[resolution]
    weir, mu_v, alpha = {**THESIS, **RECALIBRATED}[(resolution, variant)]
    support = 3.0 * ds
    columns = int(math.ceil(support / ds - 1e-9)) + 1
    name = f"{resolution}" if variant == "calibrated" else f"{resolution}_{variant}"
    by = " (thesis)" if variant in ("calibrated", "estimated") else " by lmpsed"
    mu_est = estimated_friction(ds)
    return {
        "case": {"name": f"channel_{name}", "dimension": 2,
                 "description": f"open-channel flow, thesis 5.4 case {resolution} ({variant} parameters)",
                 "reference": f"Vetsch (2012) section 5.4; {variant}"
                              f"{by}: h_w = {weir} m, "
                              f"mu_v = {mu_v}, "
                              + (f"alpha = {alpha}" if alpha is not None else
                                 "water's viscosity and the mixing-length closure instead of alpha")
                              + f" (a-priori mu_v from (4.138): {mu_est:.3f})"
                              + ("; inlet: the developed profile (5.8)" if variant == "developed" else "")},
        "domain": {"lo": [-columns * ds - 0.02, -0.05], "hi": [LENGTH + 0.12, 0.25]},
        "gravity": {"magnitude": 9.81, "slope": math.atan(SLOPE)},
        "fluid": {"rest_density": 998.21, "sound_speed": SOUND_SPEED, "spacing": ds, "smoothing_ratio": 1.5,
                  **({"alpha": alpha} if alpha is not None else CLOSURE),
                  "density_diffusion": 0.1, "density_diffusion_variant": "fourtakas"},
        "inflow": [{"lo": [-columns * ds, RAMP_HEIGHT], "hi": [0.0, RAMP_HEIGHT + FLOW_DEPTH],
                    "velocity": MEAN_VELOCITY, "surface": RAMP_HEIGHT + FLOW_DEPTH,
                    **({"profile": developed_inflow_profile(ds)} if variant == "developed" else {})}],
        "outflow": [{"region": {"style": "block", "lo": [LENGTH, -0.05], "hi": [LENGTH + 0.12, 0.25]}}],
        "walls": _walls(ds, weir, mu_v),
        "run": {"time": 30.0, "cfl": 0.0625, "output_interval": 0.05, "thermo_interval": 0.5},
        "output": {"profiles": [{"name": "station", "start": [STATION, 0.25 * ds], "end": [STATION, 0.1225],
                                 "points": int(round((0.1225 - 0.25 * ds) / (0.5 * ds))) + 1}],
                   "sections": [{"name": "station", "x": STATION, "width": 2.0 * ds}]},
        "analysis": {"kind": "channel", "law": "bezzola", "flow_depth": FLOW_DEPTH, "grain_diameter": GRAIN,
                     "mean_velocity": MEAN_VELOCITY, "window": [20.0, 30.0],
                     "reference": {"mean_velocity": MEAN_VELOCITY, "flow_depth": FLOW_DEPTH}},
    }


HEADER = """Generated by lmpsed.experiments.channel.cases.write_case_files() (edit there, not here).
{description}; {reference}.
Geometry and its reasons: the module's docstring (inlet buffer on a 0.02 m ramp falling 1:5, bed MLJ law with
the tanh friction, 45 degree weir acting on the water only, sink past the crest at x = 1.5 m, profile at 1.2 m)."""


def write_case_files(folder: str | Path) -> list[Path]:
    from ..buoyancy import to_toml

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for (res, variant) in {**THESIS, **RECALIBRATED}:
        data = case_dict(res, variant)
        path = folder / f"{data['case']['name'].removeprefix('channel_')}.toml"
        path.write_text(to_toml(data, HEADER.format(**data["case"])))
        out.append(path)
    for coupling, name in (("boundary_particles", "periodic_A"), ("mlj", "periodic_A_mlj")):
        path = folder / f"{name}.toml"
        path.write_text(to_toml(periodic_case_dict(coupling),
                                "Generated by lmpsed.experiments.channel.cases.write_case_files() (edit there).\n"
                                + periodic_case_dict.__doc__.strip().replace("\n    ", "\n")))
        out.append(path)
    return out


def periodic_case_dict(coupling: str = "boundary_particles") -> dict:
    """periodic_A: the flume of case A made periodic over 0.6 m (20 grain diameters, 60 ds), its only roughness a
    row of fixed discs d_s = 0.03 m resting on a frictionless MLJ plane; gravity tilted by S_b, and the drive
    holding the discharge q = u_m h_f = 0.036 m^2/s. The bed level z = 0 of (5.8) is the discs' top (a stated
    choice: Bezzola's y_R = d_s sublayer then lies above it); the water reaches h_f = 0.09 m above it. Starts at the
    mean velocity u_m everywhere, 10 s, averaged over [5, 10] s.
    Water and discs (``coupling``): "boundary_particles" (periodic_A.toml) resolves each disc's surface by SPH
    boundary particles without slip conditions (coupling.no_slip = false): the bed's resistance is then the
    pressure (form) drag on the discs alone, which is what a fully rough bed has (k_s+ = u_* d_s / nu ~ 1,700, far
    above 70: skin friction negligible); the water fills the pores between the discs, so the initial water is
    h_f L plus the pores' area L d_s (1 - pi/4) (one partial lattice row on top). "mlj" (periodic_A_mlj.toml,
    the first version): the thesis' MLJ law with the hydrostatic reference force (5.1, section 5.2.1; psi_eq =
    1/2, d_w0 = h), which keeps the water d_weq = 7.5 mm off the discs and out of the pores. Nothing calibrated in
    either.
    Turbulence: water's viscosity (Morris, 1e-3 Pa s) and Prandtl's mixing-length eddy viscosity with the free-surface
    damping of Nezu & Nakagawa, l = kappa y sqrt(1 - y/h_f), kappa = 0.41, y above the discs' top, h_f the depth
    that the water's volume gives (pair sph/mixing_length); without it the artificial viscosity made the profile
    laminar (40.7 % RMS, docs/channel.md)."""
    ds, d_s, length = 0.01, GRAIN, 0.6
    crest = d_s
    top = crest + FLOW_DEPTH
    blocks = [{"lo": [0.0, 0.0], "hi": [length, top], "velocity": [MEAN_VELOCITY, 0.0], "surface": top}]
    if coupling == "boundary_particles":
        # the pores under the crests (touching discs on a plane: d_s^2 (1 - pi/4) per disc) fill with water; the
        # lattice leaves them empty at the start, so their water is laid on top as a partial row
        pores = length * d_s * (1.0 - math.pi / 4.0)
        extra = int(round(pores / ds ** 2))
        level = top + pores / length
        blocks = [{**blocks[0], "surface": level},
                  {"lo": [0.0, top], "hi": [extra * ds, top + ds], "velocity": [MEAN_VELOCITY, 0.0],
                   "surface": level}]
        law = {"method": "boundary_particles"}
    else:
        law = {"method": "mlj", "d_w0_over_h": 1.0, "psi_eq": 0.5, "reference_force": "hydrostatic"}
    return {
        "case": {"name": "channel_periodic_A" + ("" if coupling == "boundary_particles" else "_mlj"), "dimension": 2,
                 "description": "periodic open-channel flume over a row of fixed discs, driven to q = 0.036 m^2/s",
                 "reference": "Vetsch (2012) section 5.4 (its case A, made periodic: section 5.5 called it too "
                              "challenging); profile against Bezzola (2002), eq. (5.8)"},
        "domain": {"lo": [0.0, -0.02], "hi": [length, 0.3], "periodic": [True, False]},
        "gravity": {"magnitude": 9.81, "slope": math.atan(SLOPE)},
        "fluid": {"rest_density": 998.21, "sound_speed": SOUND_SPEED, "spacing": ds, "smoothing_ratio": 1.5,
                  "viscosity": "morris", "dynamic_viscosity": 1.0e-3,
                  "density_diffusion": 0.1, "density_diffusion_variant": "fourtakas",
                  "turbulence": "mixing_length", "turbulence_bed": crest, "turbulence_depth": FLOW_DEPTH,
                  "blocks": blocks},
        "walls": [{"kind": "mlj", "grains": False, "psi_eq": 0.5, "water_column": crest + FLOW_DEPTH,
                   "region": {"style": "plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}}],
        "grains": [{"kind": "lattice", "lo": [0.0, 0.0], "hi": [length, d_s], "spacing": d_s, "radius": 0.5 * d_s,
                    "density": 2650.0, "fixed": True}],
        "coupling": law,
        "drive": {"discharge": MEAN_VELOCITY * FLOW_DEPTH, "time_constant": 0.1},
        "run": {"time": 10.0, "cfl": 0.0625, "output_interval": 0.05, "thermo_interval": 0.5},
        "output": {"profiles": [{"name": "station", "start": [0.5 * length + 0.5 * d_s, crest + 0.25 * ds],
                                 "end": [0.5 * length + 0.5 * d_s, crest + 0.1225],
                                 "points": int(round((0.1225 - 0.25 * ds) / (0.5 * ds))) + 1}],
                   "sections": [{"name": "station", "x": 0.5 * length + 0.5 * d_s, "width": 2.0 * ds}]},
        "analysis": {"kind": "channel", "law": "bezzola", "flow_depth": FLOW_DEPTH, "grain_diameter": GRAIN,
                     "mean_velocity": MEAN_VELOCITY, "bed_level": crest, "window": [5.0, 10.0],
                     "reference": {"mean_velocity": MEAN_VELOCITY, "flow_depth": FLOW_DEPTH}},
    }
