"""The walls' part of the deck: each force-law wall as a LAMMPS region with the fluid's wall law
(``fix wall/mlj``: MLJ, kernel gradient, and the kernel-support rows) and, with ``grains = true``, the grains'
contact with it (``fix wall/gran/region``). Walls of fixed particles are particles (builder), not fixes."""
from __future__ import annotations

from ..builder import System
from ..scenario import Region
from .grains import granular_model
from .parts import Part


def region_command(rid: str, reg: Region, dim: int) -> list[str]:
    """LAMMPS ``region`` command(s) for a physical region description (2D: z is the thin periodic axis)."""

    def pad3(v, fill=0.0):
        return (list(v) + [fill, fill])[:3]

    if reg.style == "block":
        lo, hi = pad3(reg.lo), pad3(reg.hi)
        if dim == 2:
            return [f"region {rid} block {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} INF INF side {reg.side} units box"]
        return [f"region {rid} block {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} {lo[2]:.10g} {hi[2]:.10g} side {reg.side} units box"]
    if reg.style == "plane":
        p, nrm = pad3(reg.point), pad3(reg.normal)
        return [f"region {rid} plane {p[0]:.10g} {p[1]:.10g} {p[2]:.10g} {nrm[0]:.10g} {nrm[1]:.10g} {nrm[2]:.10g} side {reg.side} units box"]
    if reg.style == "cylinder":
        axis = "z" if dim == 2 else reg.axis
        c = reg.center
        return [f"region {rid} cylinder {axis} {c[0]:.10g} {c[1]:.10g} {reg.radius:.10g} INF INF side {reg.side} units box"]
    if reg.style == "sphere":
        c = pad3(reg.center)
        return [f"region {rid} sphere {c[0]:.10g} {c[1]:.10g} {c[2]:.10g} {reg.radius:.10g} side {reg.side} units box"]
    if reg.style == "prism":
        lo, hi, t = pad3(reg.lo), pad3(reg.hi), pad3(reg.tilt)
        zlo, zhi = ("-0.5", "0.5") if dim == 2 else (f"{lo[2]:.10g}", f"{hi[2]:.10g}")
        return [f"region {rid} prism {lo[0]:.10g} {hi[0]:.10g} {lo[1]:.10g} {hi[1]:.10g} {zlo} {zhi} "
                f"{t[0]:.10g} {t[1]:.10g} {t[2]:.10g} side {reg.side} units box"]
    lines, names = [], []
    for i, sub in enumerate(reg.regions):
        name = f"{rid}_{i + 1}"
        lines += region_command(name, sub, dim)
        names.append(name)
    return lines + [f"region {rid} union {len(names)} {' '.join(names)} side {reg.side}"]


def walls_part(system: System) -> Part:
    part = Part()
    for w in system.walls:
        fixes = region_command(f"wall{w.index}", w.region, system.dimension)
        p = w.params
        if system.fluid is not None and w.kind != "solid":
            fixes += _fluid_wall(w.index, w.kind, p)
        if w.grains and system.grains:
            fixes.append(f"fix             grainwall{w.index} grains wall/gran/region granular "
                         f"{granular_model(system, wall=True)} region wall{w.index}")
        part.fixes += [(50, f) for f in fixes]
        if system.fluid is not None:
            rows = f"+f_fluidwall{w.index}rows" if p.get("support") == "kernel" else ""
            part.outputs.append((35, f"variable        e_wall{w.index} equal f_fluidwall{w.index}{rows}"))
            part.variables.append((35, f"walls/wall{w.index}_energy", f"e_wall{w.index}"))
    return part


def _fluid_wall(index: int, kind: str, p: dict) -> list[str]:
    """``fix wall/mlj`` with the kind's law; with kernel support the missing boundary-particle rows as a second fix
    (builder._kernel_wall_params), the kind's law then the barrier below the first layer."""
    rows = None
    if p.get("support") == "kernel":
        gw = p["gravity"]
        rows = (f"law kpress {p['rho0']:.10g} {p['c_s']:.10g} {p['kernel_support']:.10g} "
                f"{p['spacing']:.10g} {p['m_w']:.10g} {p['rows']} {gw[0]:.10g} {gw[1]:.10g} {gw[2]:.10g} "
                f"{p['surface']:.10g}")
    if kind == "mlj":
        law = f"law mlj {p['k']:.10g} {p['d_w0']:.10g} {p['D_w']:.10g}"
    else:
        law = f"law kgrad {p['m_w']:.10g} {p['rho_f']:.10g} {p['rho_w']:.10g} {p['h']:.10g} {p['c_s']:.10g}"
    extra = ""      # friction (4.133) on the normal force of the law that carries the water, and a damping (4.49)
    if p.get("friction", 0.0) > 0:
        extra += f" friction {p['friction']:.10g} {p['friction_slope']:.10g}"
    if p.get("damping", 0.0) > 0:
        extra += f" damping {p['damping']:.10g}"
    if rows:
        rows += extra
    else:
        law += extra
    out = [f"fix             fluidwall{index} fluid wall/mlj wall{index} {law}",
           f"fix_modify      fluidwall{index} energy yes"]
    if rows:
        out += [f"fix             fluidwall{index}rows fluid wall/mlj wall{index} {rows}",
                f"fix_modify      fluidwall{index}rows energy yes"]
    return out
