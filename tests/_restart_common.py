"""Shared pieces of tests/test_restart_styles.py: small 2D systems written as two parts, the lines that create
the box and the atoms (replaced by ``read_restart`` on a resume, as lmpsed's checkpoints do) and the rest of the
deck (masses, groups, pair styles, fixes: issued again on a resume), and the runs that compare an uninterrupted
run with one resumed from a restart file.

Also a script for ``mpirun``: ``python _restart_common.py CASE RESTART OUT.npz [control|-] [steps] [before] [after]``
resumes CASE from RESTART on the ranks it runs on and saves the gathered state at the end.
"""
from __future__ import annotations

import sys

import numpy as np

from lmpsed.engine import Engine, is_root

DS, C0, RHO0 = 0.01, 14.0, 1000.0
H = 3 * DS
MASS = RHO0 * DS * DS
G = 9.81
GRAN = ("hertz/material 1e6 0.5 0.25 damping coeff_restitution tangential mindlin NULL 0.92582 0.7 "
        "rolling sds 500 5 0.13 twisting marshall")

GRAN_SLIDE = GRAN.split(" rolling")[0]    # without rolling (its history transfer: src_plugins/fix_restart_forces.md)

# the fix whose state a case checks: the control renames it in the resumed deck, so that LAMMPS finds no restart
# data for it (as if it had no restart hooks); the others keep theirs
STATEFUL = {"sph": ["carry"], "xsph": ["xs"], "shift": ["sh"], "both": ["xs", "sh"], "dem": ["carry"],
            "slide": ["carry"], "mlj": ["carry"], "moving": ["carry"]}


# ---------------------------------------------------------------------------------------------------------
# the systems
# ---------------------------------------------------------------------------------------------------------
def sph_box(style="sph", width=0.12):
    """A water block (type 1, ds = 0.01 m, 12 x 12) collapsing on 3 rows of fixed wall particles (type 2), periodic
    in x: 228 atoms."""
    return f"""
units si
dimension 2
atom_style {style}
atom_modify map array
comm_modify vel yes
boundary p f p
region box block -0.04 0.24 -0.04 0.2 -0.005 0.005
create_box {3 if style != 'sph' else 2} box
lattice sq {DS} origin 0.5 0.5 0.0
region fluid block 0 {width} 0 0.12 INF INF units box
region wallr block INF INF -0.03 0 INF INF units box
create_atoms 1 region fluid
create_atoms 2 region wallr
set group all sph/rho {RHO0}
"""


def sph_rest(extra=""):
    return f"""
group fluid type 1
group wall type 2
mass * {MASS}
pair_style sph/taitwater
pair_coeff * * {RHO0} {C0} 0.1 {H}
neighbor {0.3 * DS} bin
neigh_modify delay 0 every 1 check yes
timestep 1e-4
fix int fluid sph
fix wal wall sph/stationary
fix grav fluid gravity {G} vector 0 -1 0
{extra}
fix carry all restart/forces
"""


DISC_BOX = """
units si
dimension 2
boundary p f p
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
newton on
region box block 0 {length} 0 {height} -0.005 0.005
create_box 1 box
"""


def dem_box():
    """266 discs (d = 1 cm) in a loose lattice with random-like velocities, falling on a granular floor."""
    return DISC_BOX.format(length=0.2, height=0.3) + """\
lattice sq 0.0105 origin 0.5 0.5 0
region pile block 0.0 0.2 0.0 0.15 INF INF units box
create_atoms 1 region pile
set group all diameter 0.01
set group all density 2650
variable vx atom 0.3*sin(x*61)
variable vy atom 0.3*cos(y*37)
velocity all set v_vx v_vy 0
"""


def dem_rest(model=GRAN, gravity="0 -1 0"):
    return f"""
group grains type 1
pair_style granular
pair_coeff * * {model}
neighbor 0.002 bin
neigh_modify every 1 delay 0 check yes
timestep 2e-5
region floor plane 0 0 0 0 1 0 side in units box
fix floor grains wall/gran/region granular {model} region floor
fix grav grains gravity {G} vector {gravity}
fix plane all enforce2d
fix carry all restart/forces
fix int grains nve/sphere disc
"""


def slide_box():
    """A periodic row of 20 discs (d = 1 cm, 0.1 mm overlap) on a granular floor inclined by 75 degrees (gravity
    tilted): steeper than a disc can roll down without slipping (tan 75 > 3 mu), so every contact with the floor
    and with the neighbours slides at the Coulomb limit, its slip growing."""
    row = "".join(f"create_atoms 1 single {0.00999 * (k + 0.5):.6f} 0.00499 0 units box\n" for k in range(20))
    return DISC_BOX.format(length=0.1998, height=0.05) + row + """\
set group all diameter 0.01
set group all density 2650
"""


def slide_rest():
    return dem_rest(GRAN_SLIDE, "0.96592583 -0.25881905 0")    # 75 degrees


def mlj_box():
    """The water block over a law-kpress floor (no wall particles) with three discs (r = 1 cm, type 2) in it,
    atom_style hybrid sphere sph: 144 - 12 fluid particles and 3 grains."""
    return f"""
units si
dimension 2
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
boundary p f p
region box block -0.04 0.24 -0.001 0.2 -0.005 0.005
create_box 2 box
lattice sq {DS} origin 0.5 0.5 0.0
region fluid block 0 0.12 0 0.12 INF INF units box
create_atoms 1 region fluid
region hole1 sphere 0.03 0.05 0 0.012 units box
region hole2 sphere 0.07 0.08 0 0.012 units box
region hole3 sphere 0.1 0.0185 0 0.012 units box
delete_atoms region hole1
delete_atoms region hole2
delete_atoms region hole3
create_atoms 2 single 0.03 0.05 0 units box
create_atoms 2 single 0.07 0.08 0 units box
create_atoms 2 single 0.1 0.0185 0 units box
set type 1 diameter 0
set type 1 mass {MASS}
set type 1 sph/rho {RHO0}
set type 2 diameter 0.02
set type 2 density 2650
set type 2 sph/rho {RHO0}
"""


def mlj_rest():
    return f"""
group fluid type 1
group grains type 2
mass 1 {MASS}
mass 2 0.8325
pair_style hybrid/overlay sph/taitwater sph/delta fourtakas 0 -{G} 0 {RHO0} dissipative global mlj/pressure granular
pair_coeff * * none
pair_coeff 1 1 sph/taitwater {RHO0} {C0} 0.1 {H}
pair_coeff 1 1 sph/delta 0.1 {H} {C0}
pair_coeff 1 2 mlj/pressure 0.5 0.005 0.005 {DS} 1 {RHO0} {C0} friction 1.0 1.56 damping 0.01 floor 0.05
pair_coeff 2 2 granular {GRAN}
neighbor {0.3 * DS} bin
neigh_modify delay 0 every 1 check yes
timestep 1e-4
region floor plane 0 0 0 0 1 0 side in units box
fix int fluid sph
fix grains grains nve/sphere disc
fix bed fluid wall/mlj floor law kpress {RHO0} {C0} {H} {DS} {MASS} 3 0 -{G} 0 0.12 friction 0.5 1.0 outside ignore
fix gbed grains wall/gran/region granular {GRAN} region floor
fix shep fluid sph/shepard 20 {H}
fix grav all gravity {G} vector 0 -1 0
fix plane all enforce2d
fix carry all restart/forces
"""


def moving_box():
    """A water layer (20 x 12) on wall particles with a disc of two rings of surface particles (type 3) in it, which
    fix move turns about its centre: 240 - 32 fluid, 84 wall, 25 surface particles."""
    lines = [sph_box("sph", width=0.2).replace("create_box 2 box", "create_box 3 box")]
    lines.append("region disc sphere 0.1 0.06 0 0.031 units box\ndelete_atoms region disc")
    for r, n in ((0.025, 16), (0.015, 9)):
        for k in range(n):
            a = 2 * np.pi * k / n
            x, y = float(0.1 + r * np.cos(a)), float(0.06 + r * np.sin(a))
            lines.append(f"create_atoms 3 single {x!r} {y!r} 0 units box")
    # hydrostatic densities below the level 0.12 m (the column that sph/split takes out of the pairs)
    a = 6.0 / 7.0 * RHO0 * G / (C0 * C0 * RHO0 / 7.0)
    lines.append(f"variable rhoh atom {RHO0}*(1+{a!r}*(0.12-y)*(y<0.12))^(1/6)")
    lines.append("set group all sph/rho v_rhoh")
    return "\n".join(lines) + "\n"


def moving_rest():
    zs = 0.12
    hyd = f"{zs} {RHO0} {C0} 0 -{G} 0"
    return f"""
group fluid type 1
group wall type 2
group surface type 3
mass * {MASS}
pair_style hybrid/overlay sph/taitwater sph/split {hyd} sph/noslip mv artificial
pair_coeff * * sph/taitwater {RHO0} {C0} 0.1 {H}
pair_coeff * * sph/split {H}
pair_coeff 1 3 sph/noslip 0.1 {C0} {H}
neighbor {0.3 * DS} bin
neigh_modify delay 0 every 1 check yes
neigh_modify exclude type 3 3
timestep 1e-4
fix int fluid sph
fix wal wall sph/stationary
fix turn surface move rotate 0.1 0.06 0 0 0 1 0.4 units box
fix mv surface sph/moving extrapolate fluid {RHO0} {C0} {H} 0 -{G} 0 noslip viscous hydro {zs}
fix vsync all sph/vestsync
fix hydro fluid sph/hydrostatic {hyd}
fix grav fluid gravity {G} vector 0 -1 0
fix carry all restart/forces
"""


def case(name):
    """(box lines, rest of the deck) of a case."""
    if name == "sph":
        return sph_box(), sph_rest()
    if name == "xsph":
        return sph_box(), sph_rest(f"fix xs fluid sph/xsph 0.5 {H}")
    if name == "shift":
        return sph_box(), sph_rest(f"fix sh fluid sph/shift 2.0 {H} {DS} all")
    if name == "both":
        return sph_box(), sph_rest(f"fix xs fluid sph/xsph 0.5 {H}\nfix sh fluid sph/shift 2.0 {H} {DS} all")
    if name == "dem":
        return dem_box(), dem_rest()
    if name == "slide":
        return slide_box(), slide_rest()
    if name == "mlj":
        return mlj_box(), mlj_rest()
    if name == "moving":
        return moving_box(), moving_rest()
    raise ValueError(name)


def control(name, rest):
    """The deck with the case's stateful fixes renamed: on a resume they get nothing from the restart file."""
    out = []
    for ln in rest.splitlines():
        w = ln.split()
        if len(w) > 1 and w[0] == "fix" and w[1] in STATEFUL[name]:
            ln = " ".join(["fix", w[1] + "_new"] + w[2:])
        out.append(ln)
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------------------------------------
# runs
# ---------------------------------------------------------------------------------------------------------
KEYS = ("x", "v", "rho", "omega")


def gather(e):
    """x, v (and rho, omega where the style has them) of all atoms, ordered by atom ID (collective)."""
    n = e.natoms()
    ids = np.array(e.lmp.gather_atoms("id", 0, 1))
    order = np.argsort(ids)
    out = {}
    for k in KEYS:
        if e.lmp.numpy.extract_atom(k) is None:
            continue
        c = 1 if k == "rho" else 3
        out[k] = np.array(e.lmp.gather_atoms(k, 1, c)).reshape(n, c)[order]
    return out


def uninterrupted(name, steps, restart=None, rest=None, write="noinit", setup_at_checkpoint=False):
    """run 0, `run steps pre no post no`, [write_restart RESTART WRITE], `run steps pre no post no` (as lmpsed's
    runner runs chunks): the state at the checkpoint and at the end. `setup_at_checkpoint`: a `run 0 post no`
    after the write (the set-up that a resume does)."""
    box, rest0 = case(name)
    with Engine() as e:
        e.commands(box)
        e.commands(rest0 if rest is None else rest)
        e.command("run 0")
        e.command(f"run {steps} pre no post no")
        mid = gather(e)
        if restart:
            e.command(f"write_restart {restart} {write}")
        if setup_at_checkpoint:
            e.command("run 0 post no")
        e.command(f"run {steps} pre no post no")
        return mid, gather(e)


def resumed(name, restart, steps, ctrl=False, setup_scalar=False, before="", after="", rest=None):
    """A fresh instance: read_restart, the same deck (the control: the case's stateful fix renamed; `before`
    inserted before the first fix, `after` appended), run 0, `run steps pre no post no`; the state at the end
    (and the restart/forces scalar after the set-up: 1 if it put saved forces back)."""
    if rest is None:
        _, rest = case(name)
    if ctrl:
        rest = control(name, rest)
    with Engine() as e:
        e.command(f"read_restart {restart}")
        if before:    # commands between the pair styles and the first fix (where lmpsed's decks balance)
            lines = rest.splitlines()
            k = next(i for i, ln in enumerate(lines) if ln.startswith("fix "))
            rest = "\n".join(lines[:k] + before.splitlines() + lines[k:])
        e.commands(rest)
        e.commands(after)
        e.command("run 0")
        used = None
        for fid in ("carry", "carry_new"):
            if e.lmp.has_id("fix", fid):
                used = e.lmp.extract_fix(fid, 0, 0)
        e.command(f"run {steps} pre no post no")
        out = gather(e)
    return (out, used) if setup_scalar else out


def rel_diff(a, b):
    """Largest difference of each quantity, relative to its largest magnitude in `a`."""
    out = {}
    for k in a:
        scale = float(np.abs(a[k]).max())
        out[k] = float(np.abs(a[k] - b[k]).max()) / scale if scale > 0 else float(np.abs(b[k]).max())
    return out


if __name__ == "__main__":
    # mpirun -np N python _restart_common.py CASE RESTART OUT.npz [control|-] [steps] [before] [after]
    name, restart, out = sys.argv[1], sys.argv[2], sys.argv[3]
    ctrl = len(sys.argv) > 4 and sys.argv[4] == "control"
    steps = int(sys.argv[5]) if len(sys.argv) > 5 else 200
    before = sys.argv[6].replace(";", "\n") if len(sys.argv) > 6 else ""
    after = sys.argv[7].replace(";", "\n") if len(sys.argv) > 7 else ""
    state = resumed(name, restart, steps, ctrl, before=before, after=after)
    if is_root():
        np.savez(out, **state)
