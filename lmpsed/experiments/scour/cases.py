"""The case files of ``cases/scour/``, written by :func:`write_case_files` (the pool's bed by :func:`write_beds`).

Jet scour (thesis section 6.2, ``jet_2d.toml``): the thesis gives the specific discharge q = 0.04 m^2/s, the head
drop H = 0.16 m, the grains (discs d_s = 0.01 m, rho_s = 2800 kg/m^3, Hertz E = 4e8 Pa, nu = 0.25, mu = 0.7), the
water (ds = d_s / 2, c_s ~ 14 m/s, reference depth 0.1 m), the fluid-grain law (MLJ, d_w0 = h - r_s, d_weq =
d_w0 / 2, k = 600 N, mu_v = eta = 0.1) and 15 s, but no drawing. lmpsed's geometry, with its reasons (x along the
flow, y up, 2D):

- a drop structure: a solid block x <= 0 up to the nozzle floor y_n; on it the inlet buffer (fix sph/inflow) feeds
  a sheet of NOZZLE_DEPTH = 0.04 m at u_0 = q / 0.04 = 1.0 m/s (supercritical, Froude 1.6: the sheet leaves the
  brink x = 0 as a free jet; 8 particles across it), NOZZLE_RUN = 0.15 m upstream of the brink so that the sheet is
  regular when it leaves;
- the head drop is the water levels' difference, upstream surface y_n + 0.04 minus the tail-water level: the
  nozzle floor is put at y_n = tail level + H - 0.04 for the design tail level (the measured level enters the
  formulas, not the design one);
- the plunge pool: a bed of POOL_LENGTH = 0.8 m (x = 0 .. 0.8 m, between the structure's face and the weir) of
  LAYERS = 20 layers of discs poured (lmpsed.dem.bed.prepare_periodic_bed with side walls) on a row of fixed discs:
  ~0.2 m of sediment, deeper than the formulas' scour depth below the bed (0.06-0.15 m for this pool, module
  lmpsed.physics.scour) so that the hole does not reach the floor; the jet meets the bed ~0.3 m from the brink
  (measured), so the hole and its mound lie well inside the pool;
- tail water: TAIL_DEPTH = 0.1 m over the bed (the thesis' reference depth), set by a vertical-faced weir at
  x = 0.8 m, 0.02 m thick, that retains the bed and the water (it acts on both); its crest lies OVERFLOW_HEAD =
  0.048 m below the design level: the overflow head at q = 0.04 m^2/s measured in a 2 s trial (the level 0.05 m
  upstream of the weir 0.057 m above a crest at 0.076 m below the design level, with 0.051 m^2/s flowing out, scaled
  to 0.04 m^2/s by Poleni's h ~ q^(2/3)). Poleni (5.10) with a sharp-crested weir's mu_w = 0.64 would give 0.076 m:
  the jet drives the tail water towards the weir, and its velocity head adds to the level's. A design value only:
  the formulas take the measured level;
- the sink: every fluid particle past x = 0.84 m is deleted (fix sph/outflow); a grain carried over the weir
  falls onto the floor behind it (counted as transported out of the pool, never lost);
- the water: the pool empty and the bed dry at t = 0, the thesis' start ("at the beginning of the simulation, the
  sediment erosion advances quickly due to the unimpeded impact of the water jet on the sediment surface ... the
  water depth at the impact location increases", section 6.2): the jet fills the pool and the pores (Fig. 6-2)
  in about 3 s. Only the nozzle sheet exists at t = 0, already at u_0. A pool filled to the design tail level at
  t = 0 (``case_dict(..., pool="full")``, the files before 2026-12-25) cushions the first impact and leaves a
  hole 0.03 m shallower (docs/scour.md): the equilibrium depends on the start, so the start is the thesis';
- artificial viscosity alpha = 0.01 (the thesis' a-priori value of its channel, 5.4), delta-SPH density diffusion
  0.1; c_s = 14 m/s (Mach 0.14 at the ~2 m/s of the jet's impact);
- the bed held for the first HOLD = 0.1 s while the jet falls towards it;
- outputs: the bed profile and the seepage in the run (the experiment ``scour``), a vertical probe line in the
  tail water at x = 0.7 m (upstream of the weir's drawdown) for its level, particle dumps every 0.5 s (ParaView /
  OVITO: ``lmpsed export``).

The thesis' counter-example (``jet_2d_dw0_h_plus_rs.toml``): d_w0 = h + r_s with the same k and rho_s = 1800
kg/m^3; its law repels the water from 0.0175 m of a grain's centre, so the pores cannot hold water (with a full
pool at the start they are laid out dry: ``coupling.fluid_clearance = "equilibrium"``, no water within d_weq of a
grain).
"""
from __future__ import annotations

import math
from pathlib import Path

from ... import physics


DIAMETER, DENSITY, DS, SOUND_SPEED = 0.01, 2800.0, 0.005, 14.0
DISCHARGE, HEAD_DROP, TAIL_DEPTH = 0.04, 0.16, 0.1
NOZZLE_DEPTH, NOZZLE_RUN = 0.04, 0.15
POOL_LENGTH, LAYERS = 0.8, 20
WEIR_THICKNESS, SINK_GAP, SINK_LENGTH = 0.02, 0.02, 0.15
OVERFLOW_HEAD = 0.048
HOLD, TIME = 0.1, 15.0
STIFFNESS = 600.0
MATERIAL = {"name": "jet-scour gravel (thesis 6.2)", "youngs_modulus": 4.0e8, "poisson": 0.25, "friction": 0.7,
            "restitution": 0.5}
BED_FILE = "beds/pool_2d.npz"


def bed_spec():
    from ...dem.bed import PeriodicBedSpec
    from ...dem.granular import PIER_SCOUR_GRAVEL

    mat = PIER_SCOUR_GRAVEL.with_(density=DENSITY, mu_static=0.7, mu_kinetic=0.7, restitution=0.5)
    return PeriodicBedSpec(dimension=2, layers=LAYERS, diameter=DIAMETER, length=POOL_LENGTH, side_walls=True,
                           material=mat)


def write_beds(folder: str | Path) -> list[Path]:
    """Pour the pool's bed (about a minute on one core) into ``folder/beds/pool_2d.npz``."""
    from ...dem.bed import prepare_periodic_bed, save_bed

    path = Path(folder) / BED_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    save_bed(prepare_periodic_bed(bed_spec()), path)
    return [path]


def bed_top(path) -> float:
    from ...dem.bed import load_bed

    return round(float(load_bed(path).height), 4)


def geometry(bed: float) -> dict:
    """The heights of the design (m): bed top, tail level, nozzle floor, weir crest."""
    tail = round((bed + TAIL_DEPTH) / DS) * DS
    nozzle = tail + HEAD_DROP - NOZZLE_DEPTH
    crest = bed + TAIL_DEPTH - OVERFLOW_HEAD
    return {"bed": bed, "tail": tail, "nozzle": nozzle, "crest": round(crest, 4)}


def case_dict(bed: float, variant: str = "thesis", pool: str = "empty") -> dict:
    """The jet-scour case on a bed whose mean top is ``bed`` [m]; ``variant`` "thesis" (d_w0 = h - r_s) or
    "dw0_h_plus_rs" (the counter-example); ``pool`` "empty" (the thesis' start, the case files) or "full" (the
    pool and the pores filled to the design tail level at t = 0)."""
    if pool not in ("empty", "full"):
        raise ValueError(f"pool = {pool!r}: allowed 'empty' (the thesis' start) or 'full'")
    geo = geometry(bed)
    h = 1.5 * DS
    r = 0.5 * DIAMETER
    u0 = DISCHARGE / NOZZLE_DEPTH
    columns = 4                                     # the inlet buffer: ceil(support / ds) + 1
    x_in = -NOZZLE_RUN - columns * DS
    top = geo["nozzle"] + NOZZLE_DEPTH + 0.1
    x_sink = POOL_LENGTH + WEIR_THICKNESS + SINK_GAP
    x_hi = x_sink + SINK_LENGTH
    counter = variant == "dw0_h_plus_rs"
    density = 1800.0 if counter else DENSITY
    law = {"kind": "mlj", "psi_eq": 0.5, "water_column": geo["tail"]}
    name = "scour_jet_2d" + ("_dw0_h_plus_rs" if counter else "")
    pool_water = ([{"lo": [0.0, 0.0], "hi": [POOL_LENGTH, geo["tail"]], "surface": geo["tail"]}]
                  if pool == "full" else [])
    return {
        "case": {"name": name, "dimension": 2,
                 "description": ("jet scour, thesis 6.2" + (": counter-example d_w0 = h + r_s, rho_s = 1800"
                                                             if counter else "")),
                 "reference": "Vetsch (2012) section 6.2; equilibrium depth against Schoklitsch (1932), Veronese "
                              "(1937), Jaeger (1939), Mason & Arumugam (1985)"},
        "domain": {"lo": [x_in - 0.01, -0.02], "hi": [x_hi, round(top, 4)]},
        "gravity": {"magnitude": 9.81},
        "fluid": {"rest_density": 1000.0, "sound_speed": SOUND_SPEED, "spacing": DS, "smoothing_ratio": 1.5,
                  "alpha": 0.01, "density_diffusion": 0.1, "density_diffusion_variant": "fourtakas",
                  "blocks": pool_water + [{"lo": [x_in + columns * DS, geo["nozzle"]],
                                           "hi": [0.0, geo["nozzle"] + NOZZLE_DEPTH],
                                           "surface": geo["nozzle"] + NOZZLE_DEPTH, "velocity": [u0, 0.0]}]},
        "inflow": [{"lo": [x_in, geo["nozzle"]], "hi": [x_in + columns * DS, geo["nozzle"] + NOZZLE_DEPTH],
                    "velocity": u0, "surface": geo["nozzle"] + NOZZLE_DEPTH}],
        "outflow": [{"region": {"style": "block", "lo": [x_sink, -0.02], "hi": [x_hi, round(top, 4)]}}],
        "walls": [{**law, "region": {"style": "plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
                  {**law, "region": {"style": "block", "lo": [x_in - 1.0, -1.0], "hi": [0.0, geo["nozzle"]],
                                     "side": "out"}},
                  {**law, "region": {"style": "block", "lo": [POOL_LENGTH, -1.0],
                                     "hi": [POOL_LENGTH + WEIR_THICKNESS, geo["crest"]], "side": "out"}}],
        "grains": [{"kind": "lattice", "lo": [0.0, 0.0], "hi": [POOL_LENGTH, DIAMETER], "spacing": DIAMETER,
                    "radius": r, "density": density, "fixed": True},
                   {"kind": "bed", "file": BED_FILE, "density": density, "hold_until": HOLD}],
        "material": MATERIAL,
        "coupling": {"method": "mlj", "d_w0_over_h": ((h + r) if counter else (h - r)) / h, "psi_eq": 0.5,
                     "stiffness": STIFFNESS, "friction": 0.1, "friction_slope": 0.1,
                     **({"fluid_clearance": "equilibrium"} if counter and pool == "full" else {})},
        "run": {"time": TIME, "cfl": 0.0625, "output_interval": 0.05, "thermo_interval": 0.5, "dump_interval": 0.5},
        "output": {"profiles": [{"name": "tailwater", "start": [POOL_LENGTH - 0.1, bed],
                                 "end": [POOL_LENGTH - 0.1, round(geo["tail"] + 0.1, 4)],
                                 "points": int(round((geo["tail"] + 0.1 - bed) / (0.5 * DS))) + 1}]},
        "analysis": {"kind": "scour", "bed": [0.0, POOL_LENGTH], "column_width": 2.0 * DIAMETER,
                     "profile": "tailwater", "upstream_level": geo["nozzle"] + NOZZLE_DEPTH,
                     "weir": POOL_LENGTH, "window": [10.0, 15.0],
                     "reference": {"specific_discharge": DISCHARGE, "head_drop": HEAD_DROP,
                                   "tail_water_depth": TAIL_DEPTH}},
    }


# -- the bridge pier (thesis 6.3) ----------------------------------------------------------------------------------
PIER = {"length": 0.7, "width": 0.15, "slope": 0.0035, "side": 0.05, "at": 0.25, "fixed_inflow": 0.15,
        "count": 2484, "diameter": 0.01, "density": 2500.0, "depth": 0.1, "velocity": 0.4, "stiffness": 3.0}
PIER_BED_LENGTH = 0.29          # m: 2,484 grains in five layers (lmpsed.dem.bed.BedSpec's reasons)
# impact_velocity: the contact time (and the time step t_c / 20) at 0.5 m/s, above the approach flow's 0.4 m/s
# that carries the grains (the default 1 m/s would take 13 % more steps)
PIER_MATERIAL = {"name": "pier-scour gravel (thesis 6.3)", "youngs_modulus": 4.0e8, "poisson": 0.25,
                 "friction": 0.45, "restitution": 0.5, "impact_velocity": 0.5}
PIER_BED_FILE = "beds/pier_3d.npz"
PIER_SOUND_SPEED = 12.0
PIER_WEIR_MU = 0.64


def pier_bed_spec():
    """The pier's bed: BedSpec's 2,484 grains in five layers over 0.29 m x 0.15 m, poured around the pier (an
    obstacle at the pier's place, relative to the bed's upstream end at x = 0.15 m)."""
    from ...dem.bed import BedSpec

    x0 = PIER["at"] - PIER["fixed_inflow"]
    return BedSpec(count=PIER["count"], diameter=PIER["diameter"], length=PIER_BED_LENGTH, width=PIER["width"],
                   obstacles=(((x0, 0.0), (x0 + PIER["side"], PIER["side"])),))


def write_pier_bed(folder: str | Path) -> list[Path]:
    """Pour the pier's bed (several minutes on one core) into ``folder/beds/pier_3d.npz``."""
    from ...dem.bed import prepare_bed, save_bed

    path = Path(folder) / PIER_BED_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    save_bed(prepare_bed(pier_bed_spec()), path)
    return [path]


def pier_case_dict(bed: float) -> dict:
    """The pier-scour case (thesis 6.3) on the poured bed whose mean top is ``bed`` [m] above the pit's floor z = 0.

    Geometry (x along the flow from the inflow plane, y across from the side wall the pier stands at, z up; the
    thesis' Fig. 6-3 is not reproduced in its text, so these are lmpsed's with their reasons): the channel 0.7 m x
    0.15 m with the slope as a tilted gravity; the fixed inflow section x < 0.15 m and the channel downstream of the
    bed solid blocks whose top is the bed's mean top (the bed lies in a pit between them, x = 0.15-0.44 m: the
    thesis' 2,484 grains make five layers over 0.29 m only, so the bed ends 0.14 m downstream of the pier and the
    channel continues on a fixed bottom); the square pier of 0.05 m at x = 0.25-0.30 m against the side wall y = 0,
    the grains poured around it; the inlet buffer over the full width and the inflow depth 0.1 m at 0.4 m/s
    (Q = 0.006 m^3/s; the thesis' "0.04 m^3/s" is its specific discharge q in m^2/s), into a dry channel (the
    thesis' start); side walls MLJ without friction, pier and bottoms MLJ with mu_v = eta = 0.1, the grains' MLJ law
    d_w0 = h - r_s, d_weq = d_w0 / 2, k = 3 N, mu_v = eta = 0.1 (section 6.3); a weir at the end, x = 0.68-0.70 m,
    acting on the water only, whose crest follows from Poleni (5.10) for the inflow depth (mu_w = 0.64 of a
    sharp-crested weir); every fluid particle past x = 0.72 m deleted; the bottom continues to the box's end for the
    grains carried over the weir. Water: ds = d_s / 2 = 0.005 m, c_s = 12 m/s (30 x the inflow velocity),
    artificial viscosity alpha = 0.01, delta-SPH 0.1. Outputs: the bed map on columns of about 2 d x 2 d (a
    column d wide can hold no grain centre in five random layers), the scour
    depth at the pier's nose (the columns within 3 cm upstream of its face, y < 0.06 m) and at its free side (x
    over its length, 0.05 < y < 0.08 m), the approach flow's depth on a vertical probe line at x = 0.1 m, y =
    0.1 m; 10 s, dumps every 0.5 s. The grains' contacts are sub-stepped inside the water's step
    (``run.grain_substeps = "auto"``, fix grain/substep): the water's CFL limit (4.46) sets the step, 3.5 times
    the Hertz contact's t_c/20 (4.99), which the contacts still see."""
    P = PIER
    ds, r = 0.5 * P["diameter"], 0.5 * P["diameter"]
    h = 1.5 * ds
    x_bed0, x_bed1 = P["fixed_inflow"], P["fixed_inflow"] + PIER_BED_LENGTH
    surface = bed + P["depth"]
    top = round(surface + 0.1, 4)
    crest = round(bed + physics.poleni_weir_height(P["depth"], P["depth"] * P["velocity"], mu_w=PIER_WEIR_MU), 4)
    x_weir, x_sink, x_hi = P["length"] - 0.02, P["length"] + 0.02, P["length"] + 0.1
    W = P["width"]
    law = {"kind": "mlj", "psi_eq": 0.5, "water_column": P["depth"]}
    rough = {**law, "friction": 0.1, "friction_slope": 0.1}
    columns = 4
    pier = [P["at"], P["at"] + P["side"]]
    return {
        "case": {"name": "scour_pier_3d", "dimension": 3,
                 "description": "clear-water scour at a square bridge pier, thesis 6.3",
                 "reference": "Vetsch (2012) section 6.3; scour development against Melville & Chiew (1999)"},
        "domain": {"lo": [-columns * ds - 0.01, -0.01, -0.01], "hi": [x_hi, W + 0.01, top]},
        "gravity": {"magnitude": 9.81, "slope": math.atan(P["slope"])},
        "fluid": {"rest_density": 1000.0, "sound_speed": PIER_SOUND_SPEED, "spacing": ds, "smoothing_ratio": 1.5,
                  "alpha": 0.01, "density_diffusion": 0.1, "density_diffusion_variant": "fourtakas"},
        "inflow": [{"lo": [-columns * ds, 0.0, bed], "hi": [0.0, W, surface], "velocity": P["velocity"],
                    "surface": surface}],
        "outflow": [{"region": {"style": "block", "lo": [x_sink, -0.01, -0.01], "hi": [x_hi, W + 0.01, top]}}],
        "walls": [{**law, "region": {"style": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 1.0, 0.0]}},
                  {**law, "region": {"style": "plane", "point": [0.0, W, 0.0], "normal": [0.0, -1.0, 0.0]}},
                  {**rough, "region": {"style": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]}},
                  {**rough, "region": {"style": "block", "lo": [-1.0, -1.0, -1.0], "hi": [x_bed0, 1.0, bed],
                                       "side": "out"}},
                  {**rough, "region": {"style": "block", "lo": [x_bed1, -1.0, -1.0], "hi": [2.0, 1.0, bed],
                                       "side": "out"}},
                  {**rough, "region": {"style": "block", "lo": [pier[0], -1.0, -1.0], "hi": [pier[1], P["side"], 1.0],
                                       "side": "out"}},
                  {**law, "grains": False, "region": {"style": "block", "lo": [x_weir, -1.0, -1.0],
                                                      "hi": [P["length"], 1.0, crest], "side": "out"}}],
        "grains": [{"kind": "bed", "file": PIER_BED_FILE, "offset": [x_bed0, 0.0, 0.0], "density": P["density"]}],
        "material": PIER_MATERIAL,
        "coupling": {"method": "mlj", "d_w0_over_h": (h - r) / h, "psi_eq": 0.5, "stiffness": P["stiffness"],
                     "friction": 0.1, "friction_slope": 0.1},
        "run": {"time": 10.0, "cfl": 0.0625, "output_interval": 0.05, "thermo_interval": 0.1, "dump_interval": 0.5,
                "grain_substeps": "auto"},
        "output": {"profiles": [{"name": "approach", "start": [0.1, 0.1, bed], "end": [0.1, 0.1, top - 0.01],
                                 "points": int(round((top - 0.01 - bed) / (0.5 * ds))) + 1}]},
        "analysis": {"kind": "scour", "bed": [x_bed0, x_bed1], "bed_y": [0.0, W], "column_width": 2 * P["diameter"],
                     "profile": "approach", "weir": x_bed1,
                     "areas": {"nose": [pier[0] - 0.03, pier[0], 0.0, 0.06],
                               "side": [pier[0], pier[1], P["side"], P["side"] + 0.03]},
                     "pier": {"width": P["side"], "depth": P["depth"], "velocity": P["velocity"]},
                     "reference": {"approach_depth": P["depth"], "approach_velocity": P["velocity"]}},
    }


HEADER = """Generated by lmpsed.experiments.scour.cases.write_case_files() (edit there, not here).
{description}; {reference}.
The geometry and its reasons: the module's docstring (drop structure with a 0.04 m nozzle sheet at 1 m/s, head drop
0.16 m between the water levels, a 0.8 m pool of 20 poured layers of discs, a weir for 0.1 m of tail water, a sink;
the pool empty at the start, as the thesis')."""


def write_case_files(folder: str | Path) -> list[Path]:
    """jet_2d.toml and jet_2d_dw0_h_plus_rs.toml; the bed must exist (:func:`write_beds`)."""
    from ..buoyancy import to_toml

    folder = Path(folder)
    bed = folder / BED_FILE
    if not bed.exists():
        raise FileNotFoundError(f"{bed}: pour the bed first (write_beds)")
    top = bed_top(bed)
    out = []
    for variant, fname in (("thesis", "jet_2d.toml"), ("dw0_h_plus_rs", "jet_2d_dw0_h_plus_rs.toml")):
        data = case_dict(top, variant)
        path = folder / fname
        path.write_text(to_toml(data, HEADER.format(**data["case"])))
        out.append(path)
    pier = folder / PIER_BED_FILE
    if pier.exists():
        data = pier_case_dict(bed_top(pier))
        path = folder / "pier_3d.toml"
        path.write_text(to_toml(data, "Generated by lmpsed.experiments.scour.cases.write_case_files() (edit there).\n"
                                + pier_case_dict.__doc__.strip().replace("\n    ", "\n")))
        out.append(path)
    return out
