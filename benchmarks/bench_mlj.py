"""Speed of the MLJ fluid-grain coupling (issue 3): a 3D tank of ~75,000 SPH particles (sph/taitwater,
fix sph) with one sphere, fluid walls by fix wall/mlj; time per step of the same run without and with
``pair mlj`` between the fluid and the sphere, and their ratio.

    .venv/bin/python benchmarks/bench_mlj.py            # ~75,000 particles (42^3 lattice minus the sphere)
    .venv/bin/python benchmarks/bench_mlj.py --n 20     # 20^3, for development

Both runs use ``pair_style hybrid`` / ``hybrid/overlay`` so that they differ only by the mlj sub-style, and
both start from the same random velocity field (a fluid at rest makes sph/taitwater skip its artificial
viscosity for nearly every pair, so the run without the sphere's force would be artificially cheap).
The two systems live side by side and their timed chunks alternate; the best chunk of each is reported,
as wall time and as this process' CPU time (less sensitive to other load on a shared machine).

The mlj cut-off (D_w + grain radius) is much longer than the SPH support. With ``neighbor ... bin`` every
particle's stencil is sized by that longest cut-off (``--neighbor bin``: the neighbour build becomes several
times slower, even with the bins pinned to half the SPH cut-off); ``neighbor ... multi`` (default here)
gives each type pair its own stencil. The neighbour lists are rebuilt every 10 steps in both runs
(``--every 0``: LAMMPS' distance check instead).
"""
from __future__ import annotations

import argparse
import time

from lmpsed.engine import Engine, root_print


def deck(n: int, with_mlj: bool, binsize: bool, nstyle: str = "multi", sort: bool = True) -> str:
    ds = 0.01                      # particle spacing [m]
    L = n * ds
    h = 3 * ds                     # LAMMPS' support radius (thesis h = 1.5 ds with cut-off 2h)
    rho0, c0 = 1000.0, 20.0
    m = rho0 * ds ** 3
    rs = 0.05                      # sphere radius [m]
    skin = 0.3 * ds
    F = m * 9.81
    k_wall = 16 * F
    d0, Dw = 0.5 * ds, 1.0 * ds
    # fluid-sphere law as in the thesis' section 5 (5.1): repulsive only, d_w0 = D_w = h_thesis = 1.5 ds,
    # equilibrium at delta_eq = psi_eq h_thesis = ds / 2 for the reference force F
    h_th, psi_eq = 1.5 * ds, 1.0 / 3.0
    k_grain = F * ((h_th + rs) / (h_th * (1 - psi_eq))) ** 4
    lines = f"""
units si
dimension 3
boundary f f f
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
region box block {-ds} {L + ds} {-ds} {L + ds} {-ds} {L + 3 * ds}
create_box 2 box
lattice sc {ds} origin 0.5 0.5 0.5
region water block 0 {L} 0 {L} 0 {L} units box
create_atoms 1 region water
region grain sphere {L / 2} {L / 2} {L / 2} {rs + 0.5 * ds} units box
delete_atoms region grain
create_atoms 2 single {L / 2} {L / 2} {L / 2} units box
group fluid type 1
group grain type 2
set group fluid diameter 0
set group fluid mass {m}
set group fluid sph/rho {rho0}
set group grain diameter {2 * rs}
set group grain density 2650
# a random velocity field (about 1 cm/s) so that the fluid is in motion in both runs: in a fluid at rest the
# artificial viscosity of sph/taitwater is skipped for almost every pair, and any disturbance (the sphere's
# MLJ force, a wave) would make the SPH pair itself slower and be mistaken for the cost of the coupling
velocity fluid create {m * 1e-4 / 1.380649e-23:.6g} 4928459 loop geom
mass 1 {m}
mass 2 1.0
neighbor {skin} {nstyle}
neigh_modify delay 0 every 1 check yes one 10000 page 200000 {f'binsize {0.5 * (h + skin)}' if binsize and nstyle == 'bin' else ''}
{f'atom_modify sort 1000 {0.5 * (h + skin)}' if sort else ''}
"""
    if with_mlj:
        lines += f"""
pair_style hybrid/overlay sph/taitwater mlj
pair_coeff 1 1 sph/taitwater {rho0} {c0} 0.1 {h}
pair_coeff 1 2 mlj {k_grain} {h_th} {h_th} friction 0.5 10
pair_coeff 2 2 none
"""
    else:
        lines += f"""
pair_style hybrid sph/taitwater
pair_coeff 1 1 sph/taitwater {rho0} {c0} 0.1 {h}
pair_coeff * 2 none
"""
    lines += f"""
region tank block 0 {L} 0 {L} 0 {L + 2 * ds} side in units box
fix walls fluid wall/mlj tank law mlj {k_wall} {d0} {Dw} outside ignore
fix g fluid gravity 9.81 vector 0 0 -1
fix integ fluid sph
fix ig grain nve/sphere
timestep {0.1 * h / c0}
thermo 100
"""
    return lines


def setup(n: int, with_mlj: bool, binsize: bool, nstyle: str, every: int) -> Engine:
    e = Engine()
    e.commands(deck(n, with_mlj, binsize, nstyle))
    if every:
        e.command(f"neigh_modify delay 0 every {every} check no")
    e.command("run 20")                                    # set-up and warm-up
    return e


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=42, help="lattice sites per edge (42 -> ~75,000 particles)")
    ap.add_argument("--steps", type=int, default=50, help="steps per timed chunk")
    ap.add_argument("--repeats", type=int, default=4, help="timed chunks per run, interleaved")
    ap.add_argument("--neighbor", default="multi", choices=["multi", "bin"],
                    help="neighbour style of both runs (bin: one stencil sized by the longest cut-off)")
    ap.add_argument("--no-binsize", action="store_true", help="with --neighbor bin: LAMMPS default bins")
    ap.add_argument("--every", type=int, default=10,
                    help="rebuild the neighbour lists every N steps in both runs (0: LAMMPS' check yes)")
    args = ap.parse_args()
    binsize = not args.no_binsize
    # both systems live side by side; their timed chunks alternate so that load from other processes on
    # the machine hits both alike; the best chunk of each is reported
    runs = {False: setup(args.n, False, binsize, args.neighbor, args.every),
            True: setup(args.n, True, binsize, args.neighbor, args.every)}
    wall = {False: [], True: []}
    cpu = {False: [], True: []}
    for _ in range(args.repeats):
        for with_mlj, e in runs.items():
            t0, c0 = time.perf_counter(), time.process_time()
            e.command(f"run {args.steps} pre no post no")
            wall[with_mlj].append((time.perf_counter() - t0) / args.steps)
            cpu[with_mlj].append((time.process_time() - c0) / args.steps)
    natoms = runs[False].natoms()
    for e in runs.values():
        e.close()
    root_print(f"atoms {natoms}, {args.repeats} x {args.steps} steps, neighbor {args.neighbor}, "
               f"rebuild {'every %d' % args.every if args.every else 'on check'}")
    # the CPU time of this process is less sensitive than wall time to other load on a shared machine
    for name, t in (("wall", wall), ("cpu", cpu)):
        root_print(f"{name} without mlj: " + " ".join(f"{x:.4f}" for x in t[False]) + f"  best {min(t[False]):.4f} s/step")
        root_print(f"{name} with mlj:    " + " ".join(f"{x:.4f}" for x in t[True]) + f"  best {min(t[True]):.4f} s/step")
        root_print(f"{name} ratio with/without (best): {min(t[True]) / min(t[False]):.3f}")


if __name__ == "__main__":
    main()
