"""The outputs' part of the deck: the water's energy budget and particle count, the user's time series
(``[output] timeseries``) and particle dumps."""
from __future__ import annotations

from ..builder import System
from .parts import Part


def outputs_part(system: System, dt: float) -> Part:
    part = Part()
    if system.fluid is not None:
        _fluid_series(system, part)
        _sections(system, part)
        _profiles(system, part)
    for i, (name, expr) in enumerate(system.timeseries.items(), start=1):
        part.outputs.append((50, f"variable        user{i} equal {expr}"))
        part.variables.append((50, name, f"user{i}"))
    run = system.run
    every = run.dump_every
    if run.dump_interval > 0:
        every = max(1, int(round(run.dump_interval / dt)))
    if every > 0:
        quantities = list(run.dump_quantities)
        if "rho" in quantities:   # the SPH density is no dump attribute: a per-atom compute (lmpsed.dumps reads it)
            if system.fluid is None:
                quantities.remove("rho")
            else:
                part.outputs.append((60, "compute         dump_rho all sph/rho/atom"))
                quantities[quantities.index("rho")] = "c_dump_rho"
        part.outputs.append((60, f"dump            particles all custom {every} dump.lammpstrj "
                                 f"{' '.join(quantities)}"))
        part.outputs.append((60, "dump_modify     particles sort id"))
    return part


def _fluid_series(system: System, part: Part) -> None:
    """Kinetic energy and count of the fluid; the energy budget of the water: gravitational potential energy of the
    fluid, -m g.x, and the elastic (compression) energy of the Tait EOS, sum m e(rho) with e = int_rho0^rho
    p/rho'^2 drho' = B/rho0 (x^6/6 + 1/x - 7/6), x = rho/rho0 (fluid and boundary particles); the wall-law
    energies come with the walls."""
    g_vec = system.derived["gravity_vector"]
    gx, gy, gz = (f"{c:.10g}" for c in g_vec)
    rho0, B = system.fluid.rest_density, system.derived["tait_B"]
    lines = [("compute         ke_fluid fluid ke", None),
             ("variable        ke_fluid equal c_ke_fluid", ("fluid/kinetic_energy", "ke_fluid")),
             ("variable        n_fluid equal count(fluid)", ("fluid/count", "n_fluid")),
             (f"variable        pe_fluid equal -mass(fluid)*(({gx})*xcm(fluid,x)+({gy})*xcm(fluid,y)"
              f"+({gz})*xcm(fluid,z))", ("fluid/potential_energy", "pe_fluid")),
             ("compute         rho_sph all sph/rho/atom", None),
             (f"variable        e_tait atom mass*{B / rho0:.12g}*((c_rho_sph/{rho0:.10g})^6/6"
              f"+{rho0:.10g}/c_rho_sph-7/6)", None),
             ("compute         e_tait all reduce sum v_e_tait", None),
             ("variable        e_tait_sum equal c_e_tait", ("sph/elastic_energy", "e_tait_sum"))]
    for line, var in lines:
        part.outputs.append((30, line))
        if var:
            part.variables.append((30, *var))


def _sections(system: System, part: Part) -> None:
    """Flow depth and discharge through each cross-section x = x_s: over the fluid in the slab |x - x_s| < w/2,
    depth = sum V_i / (w W) and discharge = sum V_i u_i / (w W), V_i = m_i / rho_i the particle's volume, W the
    transverse box width (3D; 2D: per unit width, W = 1)."""
    if not system.sections:
        return
    d = system.dimension
    width = 1.0 if d == 2 else system.box_hi[1] - system.box_lo[1]
    part.outputs += [(36, "variable        vol_atom atom mass/c_rho_sph"),
                     (36, "variable        qx_atom atom mass/c_rho_sph*vx")]
    for k, sec in enumerate(system.sections, start=1):
        lo, hi = sec["x"] - 0.5 * sec["width"], sec["x"] + 0.5 * sec["width"]
        scale = 1.0 / (sec["width"] * width)
        part.outputs += [
            (36, f"region          section{k} block {lo:.10g} {hi:.10g} INF INF INF INF units box"),
            (36, f"compute         section{k} fluid reduce/region section{k} sum v_vol_atom v_qx_atom"),
            (36, f"variable        section{k}_depth equal c_section{k}[1]*{scale:.10g}"),
            (36, f"variable        section{k}_q equal c_section{k}[2]*{scale:.10g}")]
        part.variables += [(36, f"sections/{sec['name']}/depth", f"section{k}_depth"),
                           (36, f"sections/{sec['name']}/discharge", f"section{k}_q")]


def _profiles(system: System, part: Part) -> None:
    """Probe lines and grids (``compute sph/probe``, Shepard or linear interpolation): one global array each, sampled
    by the runner every output interval into ``profiles/<name>`` (columns: x y z vx vy vz rho p kernel_sum count)."""
    der, f = system.derived, system.fluid
    for k, pr in enumerate(system.profiles, start=1):
        a = (list(pr["start"]) + [0.0])[:3]
        b = (list(pr["end"]) + [0.0])[:3]
        if pr.get("grid"):
            spec = "grid " + " ".join(str(n) for n in (list(pr["grid"]) + [1])[:3])
        else:
            spec = f"line {pr['points']}"
        kind, count = spec.split(" ", 1)
        part.outputs.append((36, f"compute         profile{k} fluid sph/probe {der['kernel_support']:.10g} "
                                 f"{f.rest_density:.10g} {f.sound_speed:.10g} points {kind} "
                                 f"{' '.join(f'{c:.10g}' for c in a)} {' '.join(f'{c:.10g}' for c in b)} "
                                 f"{count}" + (" correct linear" if pr.get("interpolation") == "linear" else "")))
        part.arrays.append((f"profiles/{pr['name']}", f"profile{k}"))


# the columns of compute sph/probe's global array (src_plugins/compute_sph_probe.md)
PROFILE_COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "rho", "p", "kernel_sum", "count")
