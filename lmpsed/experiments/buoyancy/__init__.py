"""Buoyancy experiment of Vetsch (2012) section 5.2: the submerged weight of a sphere measured by a load cell.

The experiment plug-in ``buoyancy`` (``[analysis] kind = "buoyancy"``, :mod:`lmpsed.experiments`):

* its instrument, the load cell (``[analysis] load_cell``, :class:`LoadCell`): the spring's stiffness and anchor
  (:func:`build`), the spring in the deck, its force as a time series and no contact between the measured
  sphere and fixed supports (:func:`deck_part`),
* the configurations of Tab. 5-3 as case files (:func:`case_dict`, :func:`write_case_files`, one file per
  configuration in ``cases/buoyancy/<case><dim>d_rho<rho_s>_ds<ds>.toml``),
* the metrics of a finished run (:func:`metrics`),
* its report (:mod:`.report`, ``lmpsed report buoyancy``).

The MLJ equilibrium ratio psi_eq is calibrated with the generic :func:`lmpsed.calibration.calibrate` on the
metric ``error_pct`` (``lmpsed calibrate CASE --param coupling.psi_eq --target error_pct=0``).

Load cell (section 5.2.1). A linear spring (LAMMPS ``fix spring tether``) between a fixed anchor and the sphere,
acting on the sphere only; its stiffness is c_lc = F_g* / delta_lc0 with delta_lc0 = 1 mm. The measured force
F_lc is the spring force on the sphere projected on the upward direction: the force needed to hold the sphere,
so F_lc = F_g* = (rho_s - rho_f) g V_s (3.43) when buoyancy is exact (both negative for a floating sphere).

Averaging window. The run starts from rest with hydrostatic densities; the load cell, the sphere and the water
first oscillate (the tank's sloshing and the spring, period ~0.08 s), then the fluid particles creep into their
corona around the sphere in a few discrete rearrangement events (measured at ds = 0.01 m: steps of 5-8 % of
F_g* at t ~ 2 s and ~ 4.3 s, settled to within 0.3 % from 5 s on). The force is averaged over the *last second
of the free period* (at most its second half): [5, 6] s for case A (sphere free from t = 0; we run 6 s instead
of the thesis' 2 s: with a window before the last rearrangement the reading jumps by +-10 % between psi_eq
values 1e-4 apart, with it the reading is a smooth function of psi_eq), [3, 4] s for cases B and C (released
at t_r = 2 s, T = 4 s, as in the thesis); ``[analysis] window`` overrides it. The metrics also give the standard deviation in the
window and its drift (change of a straight-line fit across the window, in % of F_g*), the honest measure of
how settled the reading is.

Error (thesis convention of Tab. 5-4): error_pct = 100 (F_lc - F_g*) / |F_g*|; negative = lighter than the exact
submerged weight, positive = heavier, for rising and for sinking spheres alike.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ... import physics
from ...calibration import bracket_search, calibrate  # noqa: F401  (the search this experiment first used)
from ...data import read_table
from ...deck.parts import Part

NAME = "buoyancy"
ROOT = Path(__file__).resolve().parents[3]          # the repository (for the case generator)
CASE_DIR = ROOT / "cases" / "buoyancy"

RADIUS = 0.015
DEPTH = 0.1
RHO_F = 998.21
G = 9.81
SOUND_SPEED = 14.0
ALPHA = 0.5        # thesis convention; 0.01 (Tab. 5-1) is unstable with LAMMPS sph/taitwater (README)
PSI_DEFAULT = {(2, 0.01): 0.51, (2, 0.005): 0.38, (2, 0.0025): 0.365, (3, 0.01): 0.49, (3, 0.005): 0.405}


# -- the instrument: a load cell (section 5.2.1) -------------------------------------------------------
class LoadCell(BaseModel):
    """Linear spring between a fixed point and a sphere, acting on the sphere only (section 5.2.1), stiffness
    c_lc = F_lc0 / delta_lc0. Give either ``overlap`` delta_lc0 (m; default 0.001, then c_lc follows the
    initial force) or ``stiffness`` c_lc (N/m in 3D, N/m per m of cylinder in 2D; then delta_lc0 = F_lc0 / c_lc),
    e.g. one stiffness for all sphere densities, so that the fluid sees the same sphere motion in each.
    ``grain``: the 1-based number of the ``[[grains]]`` entry (a single sphere) it holds."""
    model_config = ConfigDict(extra="forbid")
    grain: int = Field(1, ge=1)
    initial_force: float | Literal["submerged_weight"] = "submerged_weight"
    overlap: float | None = Field(None, gt=0)
    stiffness: float | None = Field(None, gt=0)

    @model_validator(mode="after")
    def _check(self):
        if self.overlap is not None and self.stiffness is not None:
            raise ValueError("load_cell: give overlap or stiffness, not both")
        if self.overlap is None and self.stiffness is None:
            self.overlap = 0.001
        return self


class Options(BaseModel):
    """The buoyancy experiment's keys of ``[analysis]``."""
    model_config = ConfigDict(extra="forbid")
    load_cell: LoadCell


def check(case) -> None:
    lc = case.analysis.options["load_cell"]
    n = len(case.grains)
    if lc.grain > n:
        raise ValueError(f"analysis.load_cell.grain = {lc.grain}: the case has {n} grain entries (1 .. {n})")
    g = case.grains[lc.grain - 1]
    if g.kind != "sphere" or g.fixed:
        raise ValueError(f"analysis.load_cell.grain = {lc.grain}: the load cell holds a single free sphere "
                         f"(grains.{lc.grain - 1} is kind = '{g.kind}'{', fixed' if g.fixed else ''})")


def build(case, system) -> None:
    """The load cell's stiffness, initial force and anchor (the spring pulls towards its anchor: above the grain
    for a heavy one, below for a light one) and its time-step limit T/50 (T the spring-mass period)."""
    lc = case.analysis.options["load_cell"]
    gs = system.grains[lc.grain - 1]
    d = case.dimension
    rho_f = case.fluid.rest_density if case.fluid else 1000.0
    g_vec = np.array(case.gravity_vector())
    g = float(np.linalg.norm(g_vec))
    f0 = lc.initial_force
    if f0 == "submerged_weight":
        f0 = abs(physics.submerged_weight(gs.radius, gs.density, rho_f, dim=d, g=g))
    if lc.stiffness is not None:
        k_lc, overlap = lc.stiffness, f0 / lc.stiffness
    else:
        overlap = lc.overlap
        k_lc = f0 / overlap
    sign = 1.0 if gs.density > rho_f else -1.0
    up = -g_vec / g if g > 0 else np.eye(3)[d - 1]
    anchor = gs.centers[0] + sign * overlap * up
    system.instruments["load_cell"] = {"grain": gs.index, "stiffness": k_lc, "anchor": anchor.tolist(),
                                       "initial_force": f0, "overlap": overlap}
    period = 2.0 * math.pi * math.sqrt(gs.mass / k_lc)
    system.timestep_limits[f"load_cell grain{gs.index} (T/50)"] = period / 50.0


def deck_part(system) -> Part:
    """The spring (``fix spring tether``, on the sphere only), its force as ``grain<i>/load_cell_force_<axis>``
    and no contact between the sphere and fixed supports: the load cell measures the fluid force only (5.2.3)."""
    part = Part()
    lc = system.instruments.get("load_cell")
    if not lc:
        return part
    d, i = system.dimension, lc["grain"]
    gtype = system.grains[i - 1].type
    for s in system.grains:
        if s.fixed and s.type != gtype:
            part.neighbor.append(f"neigh_modify    exclude type {min(gtype, s.type)} {max(gtype, s.type)}")
    a = lc["anchor"]
    comps = [f"{a[k]:.10g}" if k < d else "NULL" for k in range(3)]
    part.fixes.append((60, f"fix             loadcell{i} grain{i} spring tether {lc['stiffness']:.10g} "
                           f"{' '.join(comps)} 0.0"))
    for k, ax in enumerate("xyz"[:d]):
        name = f"g{i}_lc_{ax}"
        part.outputs.append((20, f"variable        {name} equal f_loadcell{i}[{k + 1}]"))
        part.variables.append((20, f"grain{i}/load_cell_force_{ax}", name))
    return part


# -- configurations (Tab. 5-3) ----------------------------------------------------------------------
def configurations() -> list[dict]:
    """Every configuration of Tab. 5-3 at the resolutions of Tab. 5-2 (3D: ds = 0.01 and 0.005)."""
    out = []
    for rho in (500, 700, 900, 2800):
        for ds in (0.01, 0.005, 0.0025):
            out.append({"case": "A", "dim": 2, "rho_s": rho, "ds": ds})
    for ds in (0.01, 0.005):
        out.append({"case": "A", "dim": 3, "rho_s": 2800, "ds": ds})
    for ds in (0.01, 0.005, 0.0025):
        out.append({"case": "B", "dim": 2, "rho_s": 2800, "ds": ds})
    for ds in (0.01, 0.005):
        out.append({"case": "B", "dim": 3, "rho_s": 2800, "ds": ds})
    for ds in (0.01, 0.005, 0.0025):
        out.append({"case": "C", "dim": 2, "rho_s": 2800, "ds": ds})
    return out


def case_name(case: str, dim: int, rho_s: float, ds: float) -> str:
    return f"{case}{dim}d_rho{int(rho_s)}_ds{ds:g}"


def case_path(case: str, dim: int, rho_s: float, ds: float) -> Path:
    return CASE_DIR / f"{case_name(case, dim, rho_s, ds)}.toml"


def support_spheres(case: str, dim: int) -> tuple[list[dict], list[float]]:
    """Fixed support spheres (``[[grains]]`` tables) and the test sphere's centre for cases B and C.

    The figures of the setups (Fig. 5-2, 5-3) are not in the text; the geometry is our reading of "sits on top
    of fixed spheres arranged in a close packing" and of the results (B: no fluid below the sphere, heavier;
    C: fluid squeezes into the gaps, lighter):

    * 2D B: a row of six touching spheres on the bottom, the sphere in the hollow between the middle two
      (three mutually touching circles: the pocket below the sphere is closed, no fluid can reach it).
    * 2D C: the same row, the sphere straight on top of one of them (the gaps beside the single contact are
      open to the fluid).
    * 3D B: a square layer of 2 x 2 touching spheres (a (100) layer of the fcc close packing) on the bottom,
      the sphere in its pocket (the pocket is reachable only through the narrow cusps between the spheres).
    """
    r = RADIUS
    if dim == 2:
        row = {"kind": "lattice", "lo": [0.01, 0.0], "hi": [0.19, 2 * r], "spacing": 2 * r, "radius": r,
               "density": 2800.0, "fixed": True}
        if case == "B":
            center = [0.1, r + math.sqrt(3.0) * r]          # x = 0.1 between the spheres at 0.085 and 0.115
        else:
            center = [0.115, 3 * r]                         # on top of the sphere at x = 0.115
        return [row], center
    layer = {"kind": "lattice", "lo": [0.02, 0.02, 0.0], "hi": [0.08, 0.08, 2 * r], "spacing": 2 * r,
             "radius": r, "density": 2800.0, "fixed": True}
    return [layer], [0.05, 0.05, r + math.sqrt(2.0) * r]


def case_dict(case: str, dim: int, rho_s: float, ds: float, psi_eq: float | None = None) -> dict:
    """The case file of one configuration as a dictionary (the scenario format of lmpsed.scenario)."""
    if case not in ("A", "B", "C") or (case == "C" and dim == 3):
        raise ValueError(f"no buoyancy configuration {case} in {dim}D (Tab. 5-3)")
    length = 0.2 if dim == 2 else 0.1
    psi = psi_eq if psi_eq is not None else PSI_DEFAULT[(dim, ds)]
    supports, center = ([], [length / 2] * (dim - 1) + [DEPTH / 2]) if case == "A" else support_spheres(case, dim)
    t_end, hold = (6.0, 0.0) if case == "A" else (4.0, 2.0)
    pad = 0.05
    tank = {"length": length, "depth": DEPTH, "wall_height": DEPTH + 0.02, "bottom": "kgrad"}
    if dim == 3:
        tank["width"] = length
    grain = {"kind": "sphere", "center": center, "radius": RADIUS, "density": float(rho_s)}
    if hold > 0:
        grain["hold_until"] = hold
    where = {"A": "in the middle of the tank, z_s = h_f / 2", "B": "resting in the hollow of fixed close-packed "
             "spheres", "C": "resting on top of one fixed sphere of a close-packed row"}[case]
    return {
        "case": {"name": f"buoyancy_{case_name(case, dim, rho_s, ds)}",
                 "description": f"buoyancy case {case} ({dim}D): sphere rho_s = {rho_s:g} held by a load cell, "
                                f"{where}, ds = {ds:g} m",
                 "dimension": dim,
                 "reference": f"Vetsch (2012) section 5.2, Tab. 5-3; results Tab. "
                              f"{'5-4' if case == 'A' else '5-5'}"},
        "domain": {"lo": [-pad] * dim, "hi": [length + pad] * (dim - 1) + [DEPTH + pad]},
        "gravity": {"magnitude": G},
        "fluid": {"rest_density": RHO_F, "sound_speed": SOUND_SPEED, "spacing": ds, "smoothing_ratio": 1.5,
                  "alpha": ALPHA, "density_diffusion": 0.0, "density_diffusion_variant": "antuono"},
        "tank": tank,
        "grains": [grain] + supports,
        "material": {"name": "granite, softened (no grain contacts take place)", "penetration_ratio": 0.2, "impact_velocity": 0.1},
        "coupling": {"d_w0_over_h": 1.0, "psi_eq": psi, "reference_force": "hydrostatic"},
        "run": {"time": t_end, "cfl": 0.25, "output_interval": 0.005},
        "analysis": {"kind": "buoyancy", "load_cell": {"grain": 1, "initial_force": "submerged_weight",
                                                       "overlap": 0.001}},
    }


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v) if isinstance(v, int) else f"{v:.12g}" if "." in f"{v:.12g}" or "e" in f"{v:.12g}" \
            else f"{v:.12g}.0"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def to_toml(data: dict, header: str = "") -> str:
    lines = [f"# {ln}" if ln else "#" for ln in header.splitlines()]
    for table, body in data.items():
        items = body if isinstance(body, list) else [body]
        for item in items:
            lines += ["", f"[[{table}]]" if isinstance(body, list) else f"[{table}]"]
            lines += [f"{k} = {_toml_value(v)}" for k, v in item.items()]
    return "\n".join(lines) + "\n"


HEADER = """Buoyancy experiment, Vetsch (2012) section 5.2: configuration {name} of Tab. 5-3.
Generated by lmpsed.experiments.buoyancy.write_case_files(); edit the generator, not this file.
Tank {tank}, h_f = 0.1 m, sphere r_s = 0.015 m, c_s = 14 m/s, h = 1.5 ds, kernel-gradient bottom, 3 layers
of fixed particles at the sides (LAMMPS' support 2h = 3 ds needs 3, the thesis used 2). MLJ from (5.1) with
the reference force of section 5.2.1, F = (h_f - z_s) rho_f g ds^(dim-1). psi_eq: {psi_note}.
alpha = 0.5 instead of the thesis' 0.01: LAMMPS sph/taitwater blows up with 0.01 in a still tank (README);
viscosity does not change the static equilibrium force.
{timing}"""


def update_case_files(runs: Path, folder: Path = CASE_DIR, overrides: dict | None = None) -> dict:
    """Write the case files with the calibrated psi_eq of ``runs/calibrate/<name>`` (where |error| <= 1 %) and,
    for cases B and C, the transferred rule of their (dim, ds) (section 5.2.3: the case-A values are used)."""
    from .tables import transferred_rule

    psi, notes = {}, {}
    rule = transferred_rule(Path(runs))
    for c in configurations():
        name = case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        cal = Path(runs) / "calibrate" / name / "calibration.json"
        if c["case"] == "A" and cal.exists():
            d = json.loads(cal.read_text())
            if d.get("best_metric") is not None:
                psi[name] = d["calibrated_value"]
                ok = abs(d["best_metric"]) <= 1.0
                notes[name] = (f"calibrated by `lmpsed calibrate` ({d['n_trials']} trials, best error "
                               f"{d['best_metric']:+.2f} %{'' if ok else ', NOT within 1 %'}; see docs/buoyancy.md)")
        elif c["case"] != "A" and f"{c['dim']}d_ds{c['ds']:g}" in rule:
            psi[name] = rule[f"{c['dim']}d_ds{c['ds']:g}"]["psi_eq"]
            notes[name] = "the transferred case-A rule for this (dim, ds) (median of the calibrated values)"
    for name, (value, note) in (overrides or {}).items():
        psi[name], notes[name] = value, note
    write_case_files(psi, folder, notes)
    return psi


OVERRIDES = {"B3d_rho2800_ds0.01": (0.49, "the thesis' value (Tab. 5-4, 3D, ds = 0.01): with the case-A rule "
                                          "0.649 the support spheres' MLJ pushes fluid through the bottom "
                                          "at the start (measured: lost particles at step 19)")}


def write_case_files(psi: dict | None = None, folder: Path = CASE_DIR, notes: dict | None = None) -> list[Path]:
    """Write every configuration's case file; ``psi`` maps case names to calibrated psi_eq values."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for c in configurations():
        name = case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        value = (psi or {}).get(name)
        data = case_dict(c["case"], c["dim"], c["rho_s"], c["ds"], psi_eq=value)
        note = (notes or {}).get(name) or (
            "calibrated by `lmpsed calibrate` (see docs/buoyancy.md)" if value is not None else
            "the thesis' value for this resolution (Tab. 5-4, rho_s = 2800), not calibrated here")
        timing = ("Case A: sphere free from the start, 6 s (thesis: 2 s); load cell averaged over [5, 6] s." if c["case"] == "A"
                  else "Cases B/C: sphere held until 2 s, then released, 4 s; load cell averaged over [3, 4] s.\n"
                       "No contact between the sphere and the fixed spheres (excluded), as in the thesis.")
        text = to_toml(data, HEADER.format(name=name, tank="0.2 x 0.1 m" if c["dim"] == 2 else "0.1 x 0.1 x 0.1 m",
                                           psi_note=note, timing=timing))
        path = folder / f"{name}.toml"
        path.write_text(text)
        paths.append(path)
    return paths


# -- the resolved coupling (boundary particles), nothing calibrated --------------------------------------
RESOLVED_DIR = CASE_DIR / "resolved"
RESOLVED_HEADER = """Buoyancy experiment, Vetsch (2012) section 5.2, configuration {name} of Tab. 5-3, with the grain's surface
resolved by SPH boundary particles (coupling.method = "boundary_particles"): no force-law parameter, nothing
calibrated. Generated by lmpsed.experiments.buoyancy.write_resolved_case_files(); edit the generator, not this file.
As cases/buoyancy/{name}.toml (tank, sphere, load cell c_lc = F_g* / 1 mm, alpha = 0.5), except:
- the settled protocol: {timing}
- delta-SPH density diffusion, the hydrostatic-consistent variant (Fourtakas et al. 2019, delta = 0.1) with the
  global limiter: without density diffusion the light spheres' load cell rings at 57 Hz with a growing
  amplitude (rho_s 700, ds 0.005: std 0.15 -> 0.9 N/m over 20 s); Molteni's variant and Shepard resets let the
  still water sink (its potential energy -0.3..-0.5 J/m in 17 s), Fourtakas' without the limiter lets it rise
  (+0.03 J/m); with the limiter the still tank stays still (+0.005 J/m, kinetic energy 5e-8 J/m); docs/buoyancy.md.
The surface particles' mass makes their number times m / rho_0 the sphere's volume (builder.surface_volume)."""


def resolved_configurations() -> list[dict]:
    """Tab. 5-3 for the resolved coupling: case A at every density in 2D and in 3D (ds = 0.01, 0.005; the thesis
    ran rho_s = 2800 only in 3D), B and C as :func:`configurations`."""
    out = [c for c in configurations() if c["case"] == "A" and c["dim"] == 2]
    out += [{"case": "A", "dim": 3, "rho_s": rho, "ds": ds} for rho in (500, 700, 900, 2800) for ds in (0.01, 0.005)]
    return out + [c for c in configurations() if c["case"] != "A"]


def resolved_case_dict(case: str, dim: int, rho_s: float, ds: float) -> dict:
    """:func:`case_dict` with the boundary-particle coupling, the density diffusion and the settled protocol
    (case A 20 s, window [15, 20] s; B and C released at 2 s, 20 s, window [15, 20] s)."""
    data = case_dict(case, dim, rho_s, ds)
    data["case"]["name"] = f"buoyancy_resolved_{case_name(case, dim, rho_s, ds)}"
    data["case"]["description"] += ", surface of boundary particles (nothing calibrated)"
    data["fluid"].update(density_diffusion=0.1, density_diffusion_variant="fourtakas",
                         density_diffusion_limiter="global")
    data["coupling"] = {"method": "boundary_particles"}
    data["run"]["time"] = 20.0
    data["analysis"]["window"] = [15.0, 20.0]
    return data


def write_resolved_case_files(folder: Path = RESOLVED_DIR) -> list[Path]:
    """Write ``cases/buoyancy/resolved/<name>.toml`` for every :func:`resolved_configurations` entry."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for c in resolved_configurations():
        name = case_name(c["case"], c["dim"], c["rho_s"], c["ds"])
        timing = ("20 s simulated, load cell averaged over [15, 20] s (the corona settles for 10-15 s)."
                  if c["case"] == "A" else "sphere held until 2 s, then released; 20 s, averaged over [15, 20] s.")
        path = folder / f"{name}.toml"
        path.write_text(to_toml(resolved_case_dict(c["case"], c["dim"], c["rho_s"], c["ds"]),
                                RESOLVED_HEADER.format(name=name, timing=timing)))
        paths.append(path)
    return paths


# -- exact loads (section 3.4.1) ---------------------------------------------------------------------
def submerged_weight_exact(radius, rho_s, rho_f, dim, g=G) -> float:
    """F_g* = (rho_s - rho_f) g V_s (3.43) [N; 2D: N/m], downwards positive."""
    return float(physics.submerged_weight(radius, rho_s, rho_f, dim=dim, g=g))


def dry_below_load(radius, rho_s, rho_f, dim, z_center, surface, contact_angle, g=G) -> float:
    """Force needed to hold a sphere whose surface below its contact points is dry (no fluid under it).

    Generalises (3.40)/(3.41) to a sphere whose wetted surface is the cap above the polar angle
    ``contact_angle`` (measured from the downward vertical; the dry region is the cap below it, closed off by
    the supports): the load is the weight plus the vertical pressure force on the wetted surface,
    F = F_g + sum over the wetted surface of p n_z dA (downwards positive), p = rho_f g (surface - z).
    ``contact_angle = 0`` recovers the exact submerged weight (fully wetted); 90 degrees is the half sphere of
    Fig. 3-4a) lifted off the bottom. 2D: a cylinder per unit length.
    """
    th = np.linspace(contact_angle, math.pi, 20001)      # polar angle from the downward vertical
    z = z_center - radius * np.cos(th)                   # height of the surface point
    p = rho_f * g * np.clip(surface - z, 0.0, None)
    # outward normal's vertical component is -cos(th); pressure pushes along -n, i.e. +cos(th) upwards;
    # downward-positive force = -p * cos(th)... integrate p * (-n_z) upwards -> load = W - lift
    lift_density = p * np.cos(th)                        # upward force per unit area (n_z = -cos th, force -p n)
    if dim == 2:
        da = 2.0 * radius * np.ones_like(th)             # both sides of the circle, per unit length
    else:
        da = 2.0 * math.pi * radius ** 2 * np.sin(th)
    lift = float(np.trapezoid(lift_density * da, th)) if hasattr(np, "trapezoid") else float(
        np.trapz(lift_density * da, th))
    weight = rho_s * g * float(physics.body_volume(radius, dim))
    return weight - lift


def case_reference(case, system) -> dict:
    """Exact values for a buoyancy case: F_g* and, for spheres on supports, the dry-below bound."""
    d = case.dimension
    g = system.grains[0]
    rho_f = case.fluid.rest_density
    gmag = float(np.linalg.norm(case.gravity_vector()))
    ref = {"submerged_weight_exact": submerged_weight_exact(g.radius, g.density, rho_f, d, gmag),
           "submerged_weight_thesis": submerged_weight_exact(g.radius, g.density, 1000.0, d, 9.81)}
    surface, tait_b = system.derived.get("water_surface"), system.derived.get("tait_B")
    if surface is not None and tait_b:
        # the model's water is weakly compressible (Tait, 4.39): at the sphere's depth it is denser than rho_0 by
        # (1 + rho_0 g depth / B)^(1/7) - 1 ~ g depth / c_s^2 (0.25 % at 0.05 m, c_s = 14 m/s), and so is
        # Archimedes' force; this reference is the exact submerged weight in that fluid
        from ...builder import _hydrostatic
        rho_c = float(_hydrostatic(np.array([g.centers[0][d - 1]]), surface, rho_f, tait_b, gmag)[0])
        ref.update(fluid_density_at_sphere=rho_c,
                   submerged_weight_compressed=submerged_weight_exact(g.radius, g.density, rho_c, d, gmag))
    fixed = [s for s in system.grains if s.fixed]
    if fixed:
        c = g.centers[0][:d]
        # the lowest contact with a support sphere fixes the closed-off cap
        angles = []
        for s in fixed:
            for sc in s.centers:
                v = np.asarray(sc[:d]) - c
                if np.linalg.norm(v) <= g.radius + s.radius + 1e-9:
                    angles.append(math.acos(max(-1.0, min(1.0, -v[-1] / np.linalg.norm(v)))))
        if angles:
            ang = max(angles)
            surface = system.derived.get("water_surface")
            load = dry_below_load(g.radius, g.density, rho_f, d, float(c[-1]), surface, ang, gmag)
            eq = dry_below_load(g.radius, g.density, rho_f, d, float(c[-1]), surface, math.pi / 2, gmag)
            ref.update(contact_angle_deg=math.degrees(ang), load_dry_below=load,
                       ratio_dry_below=load / ref["submerged_weight_exact"],
                       ratio_dry_below_equator=eq / ref["submerged_weight_exact"])
    return ref


# -- metrics -----------------------------------------------------------------------------------------
def averaging_window(case) -> tuple[float, float]:
    """Second half of the free period (module docstring) unless ``[analysis] window`` is given."""
    if case.analysis.window:
        a, b = case.analysis.window
        return float(a), float(b)
    t_end = case.run.time
    t_free = case.grains[0].hold_until if case.grains else 0.0
    return t_end - min(1.0, 0.5 * (t_end - t_free)), t_end


def metrics(case, system, series) -> tuple[dict, dict]:
    """Load-cell metrics of grain 1 (the sphere with the load cell): see the module docstring."""
    d = case.dimension
    up_axis = "xyz"[d - 1]
    g = system.grains[0]
    if system.instruments.get("load_cell", {}).get("grain") != 1:
        raise ValueError("buoyancy analysis: the load cell must hold grain 1 (analysis.load_cell.grain = 1)")
    gvec = np.array(case.gravity_vector()[:d])
    up = -gvec[d - 1] / abs(gvec[d - 1])                  # +1: the up axis points against gravity
    t = np.asarray(series["time"])
    f = up * np.asarray(series[f"grain1/load_cell_force_{up_axis}"])
    z = np.asarray(series[f"grain1/position_{up_axis}"])
    ref = case_reference(case, system)
    ref.update(case.analysis.reference)
    fg = ref["submerged_weight_exact"]
    a, b = averaging_window(case)
    sel = (t >= a - 1e-9) & (t <= b + 1e-9)
    m: dict = {"submerged_weight_exact": fg, "averaging_window": [a, b], "psi_eq": case.coupling.psi_eq}
    if sel.sum() < 3:
        m.update(load_cell_force=float("nan"), error_pct=float("nan"), window_complete=False)
        return m, ref
    tt, ff = t[sel], f[sel]
    mean = float(np.mean(ff))
    slope = float(np.polyfit(tt, ff, 1)[0]) if len(tt) > 2 else 0.0
    m.update(load_cell_force=mean, load_cell_force_std=float(np.std(ff)),
             load_cell_drift_pct=100.0 * slope * (tt[-1] - tt[0]) / abs(fg),
             error_pct=100.0 * (mean - fg) / abs(fg), ratio=mean / fg, delta_F=mean - fg,
             window_complete=bool(t[-1] >= b - 1e-6),
             sphere_displacement=float(z[-1] - z[0]),
             sphere_displacement_after_release=float(z[-1] - z[np.searchsorted(t, g.hold_until)]))
    if "submerged_weight_compressed" in ref:
        fc = ref["submerged_weight_compressed"]
        m.update(submerged_weight_compressed=fc, error_pct_compressed=100.0 * (mean - fc) / abs(fc))
    if "fluid/potential_energy" in series and len(series["fluid/potential_energy"]) == len(t):
        pe = np.asarray(series["fluid/potential_energy"])[sel]
        # the still tank's own drift: a water level that creeps (density diffusion, Shepard resets) shows here
        m["fluid_potential_energy_drift"] = float(np.polyfit(tt, pe, 1)[0] * (tt[-1] - tt[0]))
    if "fluid/kinetic_energy" in series and len(series["fluid/kinetic_energy"]):
        ke = np.asarray(series["fluid/kinetic_energy"])
        m["fluid_kinetic_energy_window"] = float(np.mean(ke[sel]))
        m["fluid_kinetic_energy_max"] = float(np.max(ke))
    for k in ("ratio_dry_below", "ratio_dry_below_equator"):
        if k in ref:
            m[k] = ref[k]
    return m, ref


# -- thesis tables -----------------------------------------------------------------------------------
def thesis_table(name: str) -> list[dict]:
    """Rows of ``thesis_buoyancy_caseA.csv`` or ``thesis_buoyancy_caseBC.csv`` (package data, Tab. 5-4 and 5-5;
    numbers as floats)."""

    return [{k: (float(v) if v not in ("", None) and k != "case" else (v or None)) for k, v in row.items()}
            for row in read_table(f"thesis_buoyancy_{name}.csv")]


def report(runs, out) -> list:
    """``lmpsed report buoyancy`` (:mod:`.report`)."""
    from .tables import build as _build

    return _build(Path(runs), Path(out))
