"""The case files of ``cases/bedload/``, written by :func:`write_case_files` (the beds by :func:`write_beds`).

A sweep over the Shields number theta = h S / ((s - 1) d) at a fixed water depth h above the bed, by the slope S.
The choices, with their reasons:

- grains: d = 0.01 m, rho_s = 2500 kg/m^3, Hertz E = 4e8 Pa, nu = 0.25, mu = 0.45 (the thesis' pier-scour gravel,
  section 6.3), restitution 0.5; five layers poured by :func:`lmpsed.dem.bed.prepare_periodic_bed` on a base of
  fixed touching grains (one row in 2D, a square layer in 3D) that gives the bed its roughness and keeps it from
  sliding as a block;
- flume: periodic along x over 30 d (2D; 3D 12 d x 6 d, periodic across too), gravity tilted by S
  (gravity.slope = atan S), no drive: the bed shear stress is the water column's weight along the slope;
- water: ds = d/2 (the thesis' low-resolution force model, section 6.1), h = 1.5 ds, depth H = 0.05 m (5 d, 10 ds)
  above the bed's top; water's viscosity (Morris) and the mixing-length eddy viscosity (l = kappa y sqrt(1 - y/H), y
  above the bed's top), density diffusion 0.1; sound speed 12 x the log-law mean velocity (at least 15 m/s);
  starts at rest (the ``*_unresolved_*`` files: at the log law, below), the bed held for the first HOLD s;
- coupling: the thesis' low-resolution MLJ law, d_w0 = h - r_s, d_weq = d_w0 / 2, mu_v = eta = 0.1 (section 6.1),
  with the hydrostatic reference force at the bed's top, F = rho_f g H ds^(dim-1) (nothing calibrated); the water
  fills the pores (lattice points outside the grains): with the pores laid out dry instead
  (``coupling.fluid_clearance = "equilibrium"``) the water column's weight rests on the grains, nothing buoys them,
  and the bed did not move up to theta = 0.19 (docs/bedload.md);
- ``*_unresolved_*``: the same with ``coupling.method = "unresolved"`` (pair sph/dem/drag: the grains immersed in
  the water's lattice, each with the pressure-gradient force -V grad p and Dallavalle's drag of the water's
  Shepard velocity, the water the opposite force; nothing calibrated);
- the 3D ``*_unresolved_*`` files (the 3D sweep, December 24): Di Felice's hindrance (``coupling.hindrance``; the
  2D sweep with it moved 7 times more grains at theta = 0.26 than without), the water started at the log law of
  the momentum balance's u_* over the bed (:func:`log_law_start`; from rest the 3D water had reached 0.54 m/s of
  the log law's 1.48 m/s after 2.3 s at theta = 0.25, still rising), cfl 0.125 (the settling cases' value), and
  the fixed base in the drag (``coupling.fixed_grains_drag``: without it the water in the base's pores slid over
  the frictionless floor, accelerating at 0.35 m/s^2 to 0.41 m/s in 1.1 s at theta = 0.25; with it 0.04 m/s);
  and the shear lift of Wiberg & Smith (1985) with their C_L = 0.2 (``coupling.lift_coefficient``: the unresolved
  model had no lift; with it the 3-s probes moved 2.1 times more at theta 0.24, and the bed at 0.17, at rest
  without it, moved: q* 0.048; docs/bedload.md);
- every ``*_unresolved_*`` file, 2D and 3D (December 24, night): Di Felice's hindrance, the shear lift, and the
  near-bed turbulent fluctuations of the water's velocity at each grain (``coupling.turbulent_fluctuations``:
  Nezu & Nakagawa's (1993) intensities from the slope's u*, time scale kappa d / u*; the mixing-length water
  carries the mean flow only, and without them the 2D threshold read 0.12 over three beds, two velocity
  averagings and three flume lengths, the 3D one 0.118; docs/bedload.md); the 2D ones start at the log law too
  (December 25: from rest the water was still speeding up by 2.4-11 % over the window [5, 10] s, no window steady);
- the 3D points: theta 0.08, 0.1, 0.12, 0.17, 0.25 (0.1 added December 25: the 0.08 file's measured theta is
  0.079-0.080, below the issue's interval [0.08, 0.25], which then held three points, not four);
- outputs: the probe grid ``column`` (7 verticals over the period, ds/2 apart) for the surface and the water's
  profile; averaging window the second half of the run.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

DIAMETER, DENSITY, LAYERS = 0.01, 2500.0, 5
DEPTH = 0.05                                 # m of water above the bed's top
LENGTH = {2: 0.3, 3: 0.12}
WIDTH = {2: 0.0, 3: 0.06}
HOLD = 0.5                                   # s: the bed held while the water settles into it
LIFT = 0.2                                   # C_L of Wiberg & Smith (1985), the 3D unresolved sweep's shear lift
TIME, OUTPUT = 10.0, 0.02
RHO_F, G = 1000.0, 9.81
MATERIAL = {"name": "pier-scour gravel (thesis 6.3)", "youngs_modulus": 4.0e8, "poisson": 0.25, "friction": 0.45,
            "restitution": 0.5}
SHIELDS = {2: (0.02, 0.03, 0.05, 0.08, 0.12, 0.17, 0.25), 3: (0.08, 0.1, 0.12, 0.17, 0.25)}
# the thesis' low-resolution MLJ law, and the unresolved coupling (pair sph/dem/drag: buoyancy and drag)
COUPLINGS = {2: ("mlj", "unresolved"), 3: ("mlj", "unresolved")}


def bed_spec(dim: int):
    from ...dem.bed import PeriodicBedSpec
    from ...dem.granular import PIER_SCOUR_GRAVEL

    return PeriodicBedSpec(dimension=dim, layers=LAYERS, diameter=DIAMETER, length=LENGTH[dim], width=WIDTH[dim],
                           material=PIER_SCOUR_GRAVEL.with_(density=DENSITY, restitution=0.5))


def write_beds(folder: str | Path, dims=(2, 3)) -> list[Path]:
    """Pour the beds (:func:`lmpsed.dem.bed.prepare_periodic_bed`) into ``folder/beds/bed_<dim>d.npz``."""
    from ...dem.bed import prepare_periodic_bed, save_bed

    out = []
    for dim in dims:
        path = Path(folder) / "beds" / f"bed_{dim}d.npz"
        path.parent.mkdir(parents=True, exist_ok=True)
        save_bed(prepare_periodic_bed(bed_spec(dim)), path)
        out.append(path)
    return out


def slope_for(theta: float) -> float:
    """S = theta (s - 1) d / H."""
    return theta * (DENSITY / RHO_F - 1.0) * DIAMETER / DEPTH


def log_law_mean_velocity(slope: float) -> float:
    """u_m = u_* 2.5 ln(11 H / k_s), k_s = 2.5 d (Keulegan), u_* = sqrt(g H S): the velocity scale."""
    return math.sqrt(G * DEPTH * slope) * 2.5 * math.log(11.0 * DEPTH / (2.5 * DIAMETER))


def log_law_start(slope: float, bed_top: float, points: int = 12) -> tuple[list, list]:
    """The water's initial velocity: u(y) = (u_* / kappa) ln(30 y / k_s) above the bed's top (y = z - bed_top,
    k_s = 2.5 d, u_* = sqrt(g H S), kappa = 0.41; its depth average is :func:`log_law_mean_velocity`), at rest
    below y = k_s / 30, as a block's ``velocity`` (u_* along x) and ``profile`` ([height, u / u_*] at ``points``
    heights spaced geometrically from k_s / 30 to H)."""
    ks, kappa = 2.5 * DIAMETER, 0.41
    ustar = math.sqrt(G * DEPTH * slope)
    y0 = ks / 30.0
    ys = np.geomspace(y0, DEPTH, points)
    prof = [[round(bed_top, 6), 0.0]] + [[round(bed_top + y, 6), round(math.log(y / y0) / kappa, 6)] for y in ys]
    return [round(ustar, 6), 0.0, 0.0], prof


def case_dict(dim: int, theta: float, bed_top: float, coupling: str = "mlj") -> dict:
    ds = 0.5 * DIAMETER
    L, W = LENGTH[dim], WIDTH[dim]
    S = slope_for(theta)
    surface = round((bed_top + DEPTH) / ds) * ds
    c = max(15.0, round(12.0 * log_law_mean_velocity(S), 1))
    top = surface + 0.1
    lo = [0.0, -0.02] if dim == 2 else [0.0, 0.0, -0.02]
    hi = [L, top] if dim == 2 else [L, W, top]
    vec = (lambda *v: list(v)) if dim == 3 else (lambda x, y, z: [x, z])
    n_up = int(round((surface + 0.02) / (0.5 * ds)))
    name = f"bedload_{dim}d{'' if coupling == 'mlj' else '_' + coupling}_theta{theta:g}"
    h = 1.5 * ds
    sweep3d = dim == 3 and coupling == "unresolved"     # the 3D unresolved sweep's choices (module docstring)
    velocity, profile = log_law_start(S, bed_top)
    start = {"velocity": vec(*velocity), "profile": profile} if coupling == "unresolved" else {}
    unresolved = {"method": coupling, "hindrance": "di_felice", **({"fixed_grains_drag": True} if sweep3d else {}),
                  "lift_coefficient": LIFT, "turbulent_fluctuations": True}
    return {
        "case": {"name": name, "dimension": dim,
                 "description": f"bed-load flume, {dim}D, Shields number {theta:g} (slope {S:.4g}, depth {DEPTH} m)",
                 "reference": "transport rate against Meyer-Peter & Mueller (1948) and Wong & Parker (2006); "
                              "low-resolution force model of Vetsch (2012) section 6.1"},
        "domain": {"lo": lo, "hi": hi, "periodic": [True, False] if dim == 2 else [True, True, False]},
        "gravity": {"magnitude": G, "slope": math.atan(S)},
        "fluid": {"rest_density": RHO_F, "sound_speed": c, "spacing": ds, "smoothing_ratio": 1.5,
                  "viscosity": "morris", "dynamic_viscosity": 1.0e-3,
                  "density_diffusion": 0.1, "density_diffusion_variant": "fourtakas",
                  "turbulence": "mixing_length", "turbulence_bed": bed_top, "turbulence_depth": DEPTH,
                  "blocks": [{"lo": vec(0.0, 0.0, 0.0), "hi": vec(L, W, surface), "surface": surface, **start}]},
        "walls": [{"kind": "mlj", "grains": False, "psi_eq": 0.5, "water_column": surface,
                   "region": {"style": "plane", "point": vec(0.0, 0.0, 0.0), "normal": vec(0.0, 0.0, 1.0)}}],
        "grains": [{"kind": "lattice", "lo": vec(0.0, 0.0, 0.0), "hi": vec(L, W, DIAMETER), "spacing": DIAMETER,
                    "radius": 0.5 * DIAMETER, "density": DENSITY, "fixed": True},
                   {"kind": "bed", "file": f"beds/bed_{dim}d.npz", "hold_until": HOLD}],
        "material": MATERIAL,
        "coupling": ({"method": "mlj", "d_w0_over_h": (h - 0.5 * DIAMETER) / h, "psi_eq": 0.5,
                      "reference_force": RHO_F * G * DEPTH * ds ** (dim - 1), "friction": 0.1, "friction_slope": 0.1}
                     if coupling == "mlj" else unresolved),
        # 3D: the spheres' contact time (t_c/20 = 9.8e-6 s) would set the step; sub-stepped, the water's CFL does
        "run": {"time": TIME, "cfl": 0.125 if sweep3d else 0.0625, "output_interval": OUTPUT, "thermo_interval": 0.5,
                **({"grain_substeps": "auto"} if dim == 3 else {})},
        "output": {"profiles": [{"name": "column", "start": vec(L / 14.0, W / 2.0, 0.25 * ds),
                                 "end": vec(L * 13.0 / 14.0, W / 2.0, (n_up - 0.5) * 0.5 * ds),
                                 "grid": [7, n_up] if dim == 2 else [7, 1, n_up]}]},
        "analysis": {"kind": "bedload", "profile": "column",
                     "reference": {"shields_number": theta, "slope": S, "flow_depth": DEPTH}},
    }


HEADER = """Generated by lmpsed.experiments.bedload.cases.write_case_files() (edit there, not here).
{description}; {reference}.
The choices and their reasons: the module's docstring (thesis' pier-scour gravel, 5 poured layers on a fixed base,
ds = d/2 with the thesis' low-resolution MLJ law, hydrostatic reference force, tilted gravity, no drive)."""


def bed_top(path) -> float:
    """The bed's mean top (lmpsed.dem.bed.periodic_bed_statistics)."""
    from ...dem.bed import load_bed

    return round(float(load_bed(path).height), 4)


def write_case_files(folder: str | Path) -> list[Path]:
    """One case file per (dimension, Shields number) of SHIELDS; the beds must exist (:func:`write_beds`)."""
    from ..buoyancy import to_toml

    folder = Path(folder)
    out = []
    for dim, thetas in SHIELDS.items():
        bed = folder / "beds" / f"bed_{dim}d.npz"
        if not bed.exists():
            raise FileNotFoundError(f"{bed}: pour the beds first (write_beds)")
        top = bed_top(bed)
        for coupling in COUPLINGS[dim]:
            for theta in thetas:
                data = case_dict(dim, theta, top, coupling)
                tag = "" if coupling == "mlj" else f"{coupling}_"
                path = folder / f"{dim}d_{tag}theta{theta:g}.toml"
                path.write_text(to_toml(data, HEADER.format(**data["case"])))
                out.append(path)
    return out
