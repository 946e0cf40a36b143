"""Time per step of the 3D still tank (0.1 m cube of water, ds = 0.005 m, c_s = 14 m/s, three layers of
fixed wall particles with fix sph/stationary, support h = 3 ds) with each lmpsed SPH option, as a ratio to
plain sph/taitwater with the same commands.

    .venv/bin/python benchmarks/bench_sph.py [--steps 40] [--repeat 3] [--only NAME ...]
"""
from __future__ import annotations

import argparse
import time

from lmpsed.engine import Engine, root_print

DS, L, C0, RHO0, G, ALPHA = 0.005, 0.1, 14.0, 1000.0, 9.81, 0.1
H = 3 * DS

OPTIONS = {
    "plain sph/taitwater": ("", ""),
    "sph/delta (antuono)": ("sph/delta", f"pair_coeff 1 1 sph/delta 0.1 {H} {C0}"),
    "sph/delta molteni": ("sph/delta molteni", f"pair_coeff 1 1 sph/delta 0.1 {H} {C0}"),
    "sph/delta fourtakas": (f"sph/delta fourtakas 0 0 -{G} {RHO0}", f"pair_coeff 1 1 sph/delta 0.1 {H} {C0}"),
    "sph/delta fourtakas dissipative pair": (f"sph/delta fourtakas 0 0 -{G} {RHO0} dissipative pair",
                                             f"pair_coeff 1 1 sph/delta 0.1 {H} {C0}"),
    "sph/delta fourtakas dissipative global": (f"sph/delta fourtakas 0 0 -{G} {RHO0} dissipative global",
                                               f"pair_coeff 1 1 sph/delta 0.1 {H} {C0}"),
    "sph/taitwater/delta fourtakas (one loop)": ("", f"pair_style sph/taitwater/delta fourtakas 0 0 -{G} {RHO0}\n"
                                                    f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0\n"
                                                    f"pair_coeff 1 1 {RHO0} {C0} {ALPHA} {H} 0.1"),
    "sph/taitwater/delta molteni (one loop)": ("", f"pair_style sph/taitwater/delta molteni\n"
                                                  f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0\n"
                                                  f"pair_coeff 1 1 {RHO0} {C0} {ALPHA} {H} 0.1"),
    "sph/split + fix sph/hydrostatic": (f"sph/split {L} {RHO0} {C0} 0 0 -{G}",
                                        f"pair_coeff * * sph/split {H}\n"
                                        f"fix hs fluid sph/hydrostatic {L} {RHO0} {C0} 0 0 -{G}"),
    "sph/artstress": ("sph/artstress", f"pair_coeff * * sph/artstress {RHO0} {C0} 0.2 4 {H} {DS}"),
    "fix sph/xsph": ("", f"fix xs fluid sph/xsph 0.5 {H}"),
    "fix sph/shepard N=20": ("", f"fix sh fluid sph/shepard 20 {H}"),
    "fix sph/shift A=2": ("", f"fix sf fluid sph/shift 2 {H} {DS} all"),
}


def tank_3d(e: Engine, overlay: str, extra: str) -> int:
    w = 3 * DS
    b = C0**2 * RHO0 / 7.0
    style = "sph/taitwater" if not overlay else f"hybrid/overlay sph/taitwater {overlay}"
    sub = "" if not overlay else "sph/taitwater"
    e.commands(f"""
units si
atom_style sph
atom_modify map array
boundary f f f
region box block {-w - DS} {L + w + DS} {-w - DS} {L + w + DS} {-w - DS} {2 * L}
create_box 2 box
lattice sc {DS} origin 0.5 0.5 0.5
region fluid block 0 {L} 0 {L} 0 {L} units box
region inner block 0 {L} 0 {L} 0 INF units box
region outer block {-w} {L + w} {-w} {L + w} {-w} {1.2 * L} units box
region wallr intersect 2 outer inner side out
create_atoms 1 region fluid
create_atoms 2 region wallr
group fluid type 1
group wall type 2
mass * {RHO0 * DS**3}
variable rhoh atom {RHO0}*(1+{RHO0 * G}*({L}-z)*(z<{L})/{b})^(1/7)
set group all sph/rho v_rhoh
pair_style {style}
pair_coeff * * {sub} {RHO0} {C0} {ALPHA} {H}
{extra}
fix grav fluid gravity {G} vector 0 0 -1
fix int fluid sph
fix wal wall sph/stationary
timestep {0.25 * (H / 2) / C0}
neighbor {0.3 * DS} bin
""")
    return e.natoms()


def time_per_step(overlay: str, extra: str, steps: int) -> tuple[float, int]:
    with Engine() as e:
        n = tank_3d(e, overlay, extra)
        e.command("run 5")
        t0 = time.perf_counter()
        e.command(f"run {steps} pre no post no")
        return (time.perf_counter() - t0) / steps, n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3, help="take the fastest of this many runs per option")
    ap.add_argument("--only", nargs="+", default=None,
                    help="time only the options whose name contains one of these words (and the plain baseline)")
    args = ap.parse_args()
    options = {k: v for k, v in OPTIONS.items()
               if k == "plain sph/taitwater" or not args.only or any(w in k for w in args.only)}
    # round robin over the options, fastest of `repeat` runs each (the machine may be shared)
    times = {name: float("inf") for name in options}
    natoms = 0
    for _ in range(args.repeat):
        for name, (ov, ex) in options.items():
            t, natoms = time_per_step(ov, ex, args.steps)
            times[name] = min(times[name], t)
    base = times["plain sph/taitwater"]
    root_print(f"3D tank: {natoms} particles, {args.steps} steps per option")
    root_print(f"{'option':40s} {'s/step':>10s} {'ratio':>7s}")
    for name, t in times.items():
        root_print(f"{name:40s} {t:10.4f} {t / base:7.2f}")


if __name__ == "__main__":
    main()
