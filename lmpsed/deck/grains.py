"""The grains' part of the deck: groups, per-type masses, Hertz contacts (pair granular), integration with the
release schedule (a grain held until ``hold_until`` starts to move in a stage of its own) and each single
grain's time series (``grain<i>/position_<axis>``, ``velocity_``, ``force_total_``)."""
from __future__ import annotations

from ..builder import FIRST_GRAIN, System
from .parts import GRAIN_SUBSTEP, Part


def grain_material(system: System, density: float):
    """The case's grain material as :class:`lmpsed.dem.granular.GrainMaterial` (E softened if asked)."""
    from ..dem.granular import GrainMaterial

    m = system.material
    return GrainMaterial(density=density, youngs_modulus=m["youngs_modulus"], poisson=m["poisson"],
                         mu_static=m["friction"], mu_kinetic=m["friction"], mu_rolling=m["rolling_friction"],
                         restitution=m["restitution"])


def granular_model(system: System, wall: bool = False) -> str:
    """``granular`` model arguments (Hertz, Mindlin tangential with the Coulomb limit, SDS rolling resistance,
    restitution damping; lmpsed.dem.granular), for grain pairs or, with ``wall``, against a rigid wall (the
    modulus corrected for LAMMPS' wall mixing rule, lammps issue 4141)."""
    from ..dem.granular import pair_model_args, wall_model_args

    g = min(system.grains, key=lambda s: s.radius)
    mat = grain_material(system, g.density)
    return wall_model_args(mat, g.radius) if wall else pair_model_args(mat, g.radius)


def contacts_between_grains(system: System) -> bool:
    """Whether the deck needs ``pair granular``: two grains or more (with one there is no pair to compute, and
    the size-weighted neighbour list that granular requests would double the cost of every list build: 0.65 s
    against 0.30 s for AA3D_shift's 201,568 particles, with binned lists), or a dry case, whose only pair style
    it is. A grain's contacts with the walls are fixes (``wall/gran/region``) and need no pair style."""
    atoms = sum(len(g.centers) for g in system.grains)
    return atoms >= 2 or (atoms == 1 and system.fluid is None)


def grains_part(system: System, dt: float) -> Part:
    part = Part()
    grains = system.grains
    if grains:
        part.groups.append((20, f"group grains type {FIRST_GRAIN}:{FIRST_GRAIN + len(grains) - 1}"))
        part.groups += [(20, f"group grain{g.index} type {g.type}") for g in grains]
    else:
        part.groups.append((20, "group grains empty"))
    part.groups.append((40, "group mobile union fluid grains"))
    # the per-type mass is required by hybrid; the per-atom rmass is used
    part.masses += [f"mass {g.type} {g.mass:.12g}" for g in grains]
    if contacts_between_grains(system):
        last = FIRST_GRAIN + len(grains) - 1
        types = f"{FIRST_GRAIN}*{last}" if system.fluid is not None else "*"   # dry: all (empty fluid types too)
        part.pair_styles.append((70, "granular"))
        part.pair_coeffs.append((70, f"{types} {types} granular {granular_model(system)}"))
    elif grains:
        part.untyped_pairs = True       # the grain's type in no sub-style
    _integration(system, dt, part)
    _series(system, part)
    return part


def _integration(system: System, dt: float, part: Part) -> None:
    """Each free grain's integrator, in the stage that starts at its release time (rounded to a step)."""
    d, S = system.dimension, system.surface_type
    disc = " disc" if d == 2 else ""
    part.stages[0.0] = []
    nsub = system.derived.get("grain_substeps", 1)
    free = [g for g in system.grains if not g.fixed and g.hold_until < system.run.time]
    if nsub > 1 and free:
        # one integrator for all free grains (builder._check_substeps: one release time): the contacts (pair
        # granular, the walls' wall/gran/region) evaluated nsub times per step, src_plugins/fix_grain_substep.md
        part.groups.append((30, "group substep_grains union " + " ".join(f"grain{g.index}" for g in free)))
        walls = [f"grainwall{w.index}" for w in system.walls if w.grains]
        cmds = part.stages.setdefault(round(free[0].hold_until / dt) * dt, [])
        cmds.append(f"fix             {GRAIN_SUBSTEP} substep_grains grain/substep {nsub}{disc}"
                    + (f" walls {' '.join(walls)}" if walls else ""))
    for g in free:
        cmds = part.stages.setdefault(round(g.hold_until / dt) * dt, [])
        if nsub > 1:
            pass                       # integrated by the one grain/substep fix above
        elif S:
            # one rigid body (grain centre + surface particles) with the grain's exact mass and inertia
            # (the surface particles' masses are SPH weights, not inertia): fix rigid infile
            fname = f"rigid_grain{g.index}.txt"
            c = g.centers[0]
            inertia = (0.5 if d == 2 else 0.4) * g.mass * g.radius ** 2
            part.files[fname] = ("# lmpsed: grain rigid body, ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz "
                                 "vxcm vycm vzcm lx ly lz ix iy iz\n1\n"
                                 f"1 {g.mass:.12g} {c[0]:.12g} {c[1]:.12g} {c[2]:.12g} {inertia:.12g} "
                                 f"{inertia:.12g} {inertia:.12g} 0 0 0 {g.velocity[0]:.12g} {g.velocity[1]:.12g} "
                                 f"{g.velocity[2]:.12g} 0 0 0 0 0 0\n")
            cmds.append(f"fix             integrate_grain{g.index} grain{g.index}_body rigid single "
                        f"infile {fname}")
        else:
            cmds.append(f"fix             integrate_grain{g.index} grain{g.index} nve/sphere{disc}")
        if any(abs(v) > 0 for v in g.velocity) and not S:   # (rigid body: its vcm in the infile)
            cmds.append(f"velocity        grain{g.index} set {g.velocity[0]:.10g} {g.velocity[1]:.10g} "
                        f"{g.velocity[2]:.10g}")


def _series(system: System, part: Part) -> None:
    """Position, velocity and total force of every single grain (not of lattices or beds)."""
    S = system.surface_type
    for g in system.grains:
        if len(g.centers) != 1:
            continue
        for quant, fn in (("position", "xcm"), ("velocity", "vcm"), ("force_total", "fcm")):
            # the force on a boundary-particle grain acts on its surface particles: sum over the whole body
            grp = f"grain{g.index}_body" if (S and fn == "fcm") else f"grain{g.index}"
            for ax in "xyz"[:system.dimension]:
                name = f"g{g.index}_{fn}_{ax}"
                part.outputs.append((10, f"variable        {name} equal {fn}({grp},{ax})"))
                part.variables.append((10, f"grain{g.index}/{quant}_{ax}", name))
