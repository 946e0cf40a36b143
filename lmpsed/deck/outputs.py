"""The outputs' part of the deck: the water's energy budget and particle count, the user's time series
(``[output] timeseries``) and particle dumps."""
from __future__ import annotations

from ..builder import System
from .parts import Part


def outputs_part(system: System, dt: float) -> Part:
    part = Part()
    if system.fluid is not None:
        _fluid_series(system, part)
    for i, (name, expr) in enumerate(system.timeseries.items(), start=1):
        part.outputs.append((50, f"variable        user{i} equal {expr}"))
        part.variables.append((50, name, f"user{i}"))
    run = system.run
    every = run.dump_every
    if run.dump_interval > 0:
        every = max(1, int(round(run.dump_interval / dt)))
    if every > 0:
        part.outputs.append((60, f"dump            particles all custom {every} dump.lammpstrj "
                                 f"{' '.join(run.dump_quantities)}"))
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
