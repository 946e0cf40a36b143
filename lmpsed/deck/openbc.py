"""The open boundaries' part of the deck: inlet buffers (``fix sph/inflow``), particle sinks (``fix sph/outflow``)
and the periodic flume's drive (``fix flow/drive``).

The buffers' particles are a LAMMPS type of their own (the last; the fluid's mass and SPH coefficients, see
:func:`lmpsed.deck.fluid.sph_pairs`), in no integrating group: the inflow fix moves them, and a particle released
into the fluid gets the fluid's type and the fluid's groups (``release``), so that a resume's group commands
(by type) find the same atoms."""
from __future__ import annotations

from ..builder import FLUID, System
from ..scenario import Region
from .parts import Part, rebalanced_by_neighbours
from .walls import region_command


def release_groups(system: System) -> list[str]:
    """The deck's groups that hold every fluid particle (a released buffer particle joins them)."""
    groups = ["fluid", "mobile"]
    if system.fluid is not None and system.fluid.shifting > 0:
        groups.append("sph_support")
    return groups


def openbc_part(system: System) -> Part:
    part = Part()
    T = system.inflow_type
    if T:
        part.groups.append((12, f"group inflow type {T}"))
        part.neighbor.append(f"neigh_modify    exclude type {T} {T}")
        if system.surface_type:
            part.neighbor.append(f"neigh_modify    exclude type {system.surface_type} {T}")
    d = system.dimension
    for q in system.inflows:
        i = q["index"]
        box = Region(style="block", lo=q["lo"], hi=q["hi"])
        part.groups += [(13, line) for line in region_command(f"inflowbox{i}", box, d)]
        part.groups.append((13, f"group inflow{i} intersect inflow inflowbox{i}" if len(system.inflows) > 1
                            else f"group inflow{i} union inflow"))
        profile = ""
        if q["profile"]:
            pts = " ".join(f"{z:.10g} {f:.10g}" for z, f in q["profile"])
            profile = f" profile {'xyz'[d - 1]} {len(q['profile'])} {pts}"
        groups = release_groups(system)
        part.fixes.append((12, f"fix             inflow{i} inflow{i} sph/inflow {FLUID} axis x "
                               f"plane {q['plane']:.10g} length {q['length']:.10g} velocity {q['velocity']:.10g} 0 0"
                               f"{profile} release {len(groups)} {' '.join(groups)}"))
        part.outputs += [(36, f"variable        inflow{i}_n equal f_inflow{i}[1]"),
                         (36, f"variable        inflow{i}_m equal f_inflow{i}[2]")]
        part.variables += [(36, f"inflow/inflow{i}/released", f"inflow{i}_n"),
                           (36, f"inflow/inflow{i}/released_mass", f"inflow{i}_m")]
    for o in system.outflows:
        i = o["index"]
        part.fixes += [(55, line) for line in region_command(f"sink{i}", Region.model_validate(o["region"]), d)]
        part.fixes.append((55, f"fix             outflow{i} fluid sph/outflow region sink{i}"))
        part.outputs += [(36, f"variable        outflow{i}_n equal f_outflow{i}[1]"),
                         (36, f"variable        outflow{i}_m equal f_outflow{i}[2]")]
        part.variables += [(36, f"outflow/outflow{i}/deleted", f"outflow{i}_n"),
                           (36, f"outflow/outflow{i}/deleted_mass", f"outflow{i}_m")]
    if (system.inflows or system.outflows) and not rebalanced_by_neighbours(system):
        # the water enters and leaves: re-balance the ranks along the flow as the water fills the flume (a no-op on one
        # rank); every 1000 steps when the largest rank holds 10 % more than the mean. Only where the deck's own
        # re-balancing by neighbour weight is off: two fix balance re-cut the same domains by different weights
        part.fixes.append((80, "fix             balance_flow all balance 1000 1.1 shift x 10 1.05"))
    if system.drive is not None:
        dr = system.drive
        part.fixes.append((45, f"fix             drive fluid flow/drive axis x target {dr['bulk_velocity']:.10g} "
                               f"time {dr['time_constant']:.10g}"))
        part.outputs += [(36, "variable        drive_a equal f_drive[1]"),
                         (36, "variable        drive_u equal f_drive[2]")]
        part.variables += [(36, "drive/acceleration", "drive_a"), (36, "drive/bulk_velocity", "drive_u")]
    return part
