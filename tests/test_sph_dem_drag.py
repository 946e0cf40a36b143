"""pair sph/dem/drag (unresolved SPH-DEM coupling): buoyancy of a grain in hydrostatic water on a lattice (3D
and 2D), Dallavalle drag in a uniform stream (Stokes-like and inertial Re), the per-atom forces of a random
system against a numpy transcription of the formulas, exact momentum conservation (newton on and off), the
style beside sph/taitwater and granular in hybrid/overlay, and 1-vs-2-rank agreement."""
import ctypes
import math

import numpy as np
import pytest

from test_sph_common import lucy_dwdr, lucy_w

from lmpsed.engine import Engine
from conftest import run_script_on_ranks

H = 0.03         # kernel support [m]
DS = 0.01        # lattice spacing [m]
RHO0 = 1000.0
C0 = 50.0
NU = 1.0e-6
G = 9.81
B = C0**2 * RHO0 / 7.0


def tait_p(rho):
    return B * ((np.asarray(rho) / RHO0) ** 7 - 1.0)


def tait_rho(p):
    return RHO0 * (np.asarray(p) / B + 1.0) ** (1.0 / 7.0)


def dallavalle_cd(re):
    return (0.63 + 4.8 / np.sqrt(re)) ** 2


# ---------------------------------------------------------------------------------------------------------
# system builder: fluid type 1 (radius 0, per-type mass), grains type 2 (radius, rmass)
# ---------------------------------------------------------------------------------------------------------
def build(e, sysd, newton="on", pair=None, processors=None, swap=False, gradient="plain", reaction="all",
          hindrance="none", lift=0.0, support=H, layer=0.0, fluctuations="", extra=""):
    """The system `sysd` in a LAMMPS instance, `pair` the pair commands (default: the style alone, its kernel
    support `support`), run 0. swap: the fluid is type 2 and the grains type 1."""
    dim = sysd["dim"]
    lo, hi = sysd["lo"], sysd["hi"]
    xf, xg = sysd["xf"], sysd["xg"]
    nf, ng = len(xf), len(xg)
    n = nf + ng
    pad = lambda a: np.column_stack([a, np.zeros(len(a))]) if a.shape[1] == 2 else a
    x = np.vstack([pad(xf), pad(xg)])
    v = np.vstack([pad(sysd["vf"]), pad(sysd["vg"])])
    zlo, zhi = (lo[2], hi[2]) if dim == 3 else (-0.5 * DS, 0.5 * DS)
    e.commands(f"""
units si
dimension {dim}
newton {newton}
boundary {sysd['boundary']}
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
{('processors ' + processors) if processors else ''}
region box block {lo[0]} {hi[0]} {lo[1]} {hi[1]} {zlo} {zhi}
create_box 2 box
mass {2 if swap else 1} {float(sysd['mf'])!r}
mass {1 if swap else 2} 1.0
neighbor 0.002 bin
""")
    tf, tg = (2, 1) if swap else (1, 2)
    e.lmp.create_atoms(n, list(range(1, n + 1)), [tf] * nf + [tg] * ng, x.ravel().tolist(), v.ravel().tolist())
    assert e.lmp.get_natoms() == n
    radius = np.concatenate([np.zeros(nf), sysd["rg"]])
    rho = np.concatenate([sysd["rhof"], np.full(ng, 2650.0)])
    rmass = np.concatenate([np.full(nf, sysd["mf"]), 2650.0 * 4 / 3 * np.pi * sysd["rg"] ** 3])
    for name, vals in (("radius", radius), ("rho", rho), ("rmass", rmass)):
        e.lmp.scatter_atoms(name, 1, 1, (ctypes.c_double * n)(*vals.tolist()))
    e.commands(pair or f"""
pair_style hybrid/overlay sph/dem/drag gradient {gradient} reaction {reaction} hindrance {hindrance} lift {lift} \
{f'layer {layer}' if layer else ''} {f'fluctuations {fluctuations}' if fluctuations else ''} {extra}
pair_coeff * * none
pair_coeff {'2 1' if swap else '1 2'} sph/dem/drag {support} {RHO0} {C0} {NU}
""")
    e.command("run 0")


def forces(e):
    n = e.lmp.get_natoms()
    return np.array(e.lmp.gather_atoms("f", 1, 3)[:3 * n]).reshape(n, 3)


def run_forces(sysd, **kw):
    e = Engine()
    try:
        build(e, sysd, **kw)
        return forces(e)
    finally:
        e.close()


def lattice(n, dim, lo=None):
    lo = np.zeros(dim) if lo is None else np.asarray(lo, float)
    axes = [(np.arange(k) + 0.5) * DS + lo[a] for a, k in enumerate(n)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, dim)


def min_image(d, sysd):
    """Minimum-image separations along the periodic directions of the box."""
    d = d.copy()
    per = sysd["boundary"].split()
    for a in range(sysd["dim"]):
        if per[a] == "p":
            L = sysd["hi"][a] - sysd["lo"][a]
            d[..., a] -= L * np.round(d[..., a] / L)
    return d


def difelice(eps, re):
    """Di Felice (1994): the drag among grains at fluid fraction eps over a single grain's, eps^-chi."""
    chi = 3.7 - 0.65 * np.exp(-0.5 * (1.5 - np.log10(re)) ** 2)
    return max(eps, 0.2) ** -chi if eps < 1 else 1.0


def fluid_fraction(phi, dim):
    """eps from the kernel's solid fraction: 1 - phi in 3D; in 2D the discs' area fraction mapped to the
    3D-equivalent (pair_sph_dem_drag.md)."""
    return 1 - phi if dim == 3 else 1 - 2 / np.sqrt(np.pi * np.sqrt(3)) * phi**1.5


def grain_volume(r, dim):
    return 4 / 3 * np.pi * r**3 if dim == 3 else np.pi * r**2


def layer_velocity(sysd, z, dz):
    """keyword layer: the water's velocity profile along the last axis over the whole box (bins of dz from its
    lower edge, volume-weighted means), linear between the centres of the bins that hold water, at height z."""
    dim, a = sysd["dim"], sysd["dim"] - 1
    lo, hi = sysd["lo"][a], sysd["hi"][a]
    nb = math.ceil((hi - lo) / dz)
    vol = sysd["mf"] / sysd["rhof"]
    b = np.clip(np.floor((sysd["xf"][:, a] - lo) / dz).astype(int), 0, nb - 1)
    V = np.bincount(b, vol, nb)
    Vu = np.array([np.bincount(b, vol * sysd["vf"][:, k], nb) for k in range(dim)])
    p = (z - lo) / dz - 0.5
    b0 = math.floor(p)
    f = p - b0
    b0, b1 = min(max(b0, 0), nb - 1), min(max(b0 + 1, 0), nb - 1)
    w0, w1 = (1 - f if V[b0] > 0 else 0.0), (f if V[b1] > 0 else 0.0)
    if w0 + w1 <= 0:
        return None
    return (w0 * Vu[:, b0] / (V[b0] or 1) + w1 * Vu[:, b1] / (V[b1] or 1)) / (w0 + w1)


def exposed_fraction(y, r, dim):
    """keyword exposure: the part of a grain's frontal area (3D: its cross-section disc, 2D: its diameter) above
    the zero plane, for a centre y above it."""
    c = min(max(y / r, -1.0), 1.0)
    return 0.5 * (1 + c) if dim == 2 else 0.5 + (c * math.sqrt(1 - c * c) + math.asin(c)) / math.pi


def reference(sysd, gradient="plain", hindrance=False, lift=0.0, layer=0.0, drag_factor=1.0, exposure=None):
    """The force of every atom from the formulas of pair_sph_dem_drag.md, written out in numpy. exposure: the
    zero plane's height (keyword exposure)."""
    dim = sysd["dim"]
    xf, xg, vf, vg, rg = sysd["xf"], sysd["xg"], sysd["vf"], sysd["vg"], sysd["rg"]
    vol = sysd["mf"] / sysd["rhof"]
    p = tait_p(sysd["rhof"])
    # the solid fraction at every fluid atom: sum over the grains of V_g W
    phif = sum(grain_volume(rg[g], dim) * lucy_w(np.linalg.norm(min_image(xg[g] - xf, sysd), axis=1), H, dim)
               for g in range(len(xg)))
    ff = np.zeros((len(xf), dim))
    fg = np.zeros((len(xg), dim))
    shep = np.zeros(len(xg))
    for g in range(len(xg)):
        d = min_image(xg[g] - xf, sysd)            # x_g - x_j
        r = np.linalg.norm(d, axis=1)
        w = vol * lucy_w(r, H, dim)
        s = w.sum()
        shep[g] = s
        if s < 1e-6:
            continue
        uf = (w[:, None] * vf).sum(0) / s
        pbar = (w * p).sum() / s
        with np.errstate(invalid="ignore", divide="ignore"):
            gw = np.where(r[:, None] > 0, lucy_dwdr(r, H, dim)[:, None] * d / r[:, None], 0.0)
        gradp = ((vol * (p - pbar))[:, None] * gw).sum(0)
        gradv = ((vol[:, None] * (vf - uf))[:, :, None] * gw[:, None, :]).sum(0)   # G_ab = dv_a / dx_b
        if gradient == "corrected":
            m = -(vol[:, None, None] * d[:, :, None] * gw[:, None, :]).sum(0)   # sum V (x_j - x_g) (x) grad W
            if np.linalg.det(m) >= (1e-3 if dim == 3 else 1e-2):
                gradp = np.linalg.solve(m, gradp)
                gradv = np.linalg.solve(m, gradv.T).T
        u_layer = layer_velocity(sysd, xg[g][dim - 1], layer) if layer else None   # keyword layer: the profile's
        ur = (uf if u_layer is None else u_layer) - vg[g]
        speed = np.linalg.norm(ur)
        vi = 4 / 3 * np.pi * rg[g] ** 3 if dim == 3 else np.pi * rg[g] ** 2
        ai = np.pi * rg[g] ** 2 if dim == 3 else 2 * rg[g]
        drag = 0.5 * RHO0 * dallavalle_cd(2 * rg[g] * speed / NU) * ai * speed * ur if speed > 0 else 0 * ur
        drag = drag_factor * drag                  # keyword drag_factor: the drag alone, not the lift
        if hindrance:
            phi = (w * phif).sum() / s
            drag = drag * difelice(fluid_fraction(phi, dim), 2 * rg[g] * speed / NU)
        if exposure is not None:
            # the exposed part's single-grain drag in the water above the plane, the rest's (hindered) drag in the
            # water below; each part's reaction on the water it used (an empty side: the other's)
            above = xf[:, dim - 1] > exposure
            sides = [above if w[above].sum() > 1e-6 else ~above, ~above if w[~above].sum() > 1e-6 else above]
            ex = exposed_fraction(xg[g][dim - 1] - exposure, rg[g], dim)
            parts = []
            for side, share, hind in ((sides[0], ex, False), (sides[1], 1 - ex, hindrance)):
                u_r = (w[side, None] * vf[side]).sum(0) / w[side].sum() - vg[g]
                sp = np.linalg.norm(u_r)
                d_part = share * drag_factor * 0.5 * RHO0 * dallavalle_cd(2 * rg[g] * sp / NU) * ai * sp * u_r
                if hind:
                    d_part = d_part * difelice(fluid_fraction((w * phif).sum() / s, dim), 2 * rg[g] * sp / NU)
                parts.append((side, d_part))
            drag = parts[0][1] + parts[1][1]
        if lift > 0 and speed > 0:   # 2 rho C_L A r (t - (t.e) e), t = G^T u_r: Wiberg & Smith's over the normals
            t, e = gradv.T @ ur, ur / speed
            drag = drag + 2 * RHO0 * lift * ai * rg[g] * (t - (t @ e) * e)
        fg[g] = min(s, 1.0) * (-vi * gradp + drag)
        if exposure is None:
            ff -= fg[g] * (w / s)[:, None]
        else:
            ff -= (fg[g] - min(s, 1.0) * (parts[0][1] + parts[1][1])) * (w / s)[:, None]
            for side, d_part in parts:
                ff[side] -= min(s, 1.0) * d_part * (w[side] / w[side].sum())[:, None]
    return ff, fg, shep


# ---------------------------------------------------------------------------------------------------------
# (a) buoyancy in hydrostatic water
# ---------------------------------------------------------------------------------------------------------
def hydrostatic_system(dim, grain):
    """Periodic lattice (8 x 8 columns in 3D, 8 in 2D) of 16 layers, surface zs = 16 ds, density from Tait
    with p = rho0 g (zs - z); one grain of radius 4 mm held still at `grain`."""
    n = (8, 8, 16) if dim == 3 else (8, 16)
    xf = lattice(n, dim)
    zs = n[-1] * DS
    rhof = tait_rho(RHO0 * G * (zs - xf[:, -1]))
    hi = [n[0] * DS, n[1] * DS, 0.25] if dim == 3 else [n[0] * DS, 0.25, 0.0]
    lo = [0.0, 0.0, -0.05] if dim == 3 else [0.0, -0.05, 0.0]
    return dict(dim=dim, lo=lo, hi=hi, boundary="p p f" if dim == 3 else "p f p", xf=xf, rhof=rhof,
                vf=np.zeros_like(xf), xg=np.array([grain], float), vg=np.zeros((1, dim)), rg=np.array([0.004]),
                mf=RHO0 * DS**dim, zs=zs)


# grain positions: on a lattice site, in a cell centre, and a generic point, all 8 ds deep (> H from surface
# and bottom)
GRAINS3 = [(0.04 - 0.005, 0.04 - 0.005, 0.08 - 0.005), (0.04, 0.04, 0.08), (0.0413, 0.0378, 0.0821)]
GRAINS2 = [(0.04 - 0.005, 0.08 - 0.005), (0.04, 0.08), (0.0413, 0.0821)]


@pytest.mark.parametrize("gradient", ["plain", "corrected"])
@pytest.mark.parametrize("dim,grain", [(3, g) for g in GRAINS3] + [(2, g) for g in GRAINS2])
def test_buoyancy_hydrostatic_lattice(dim, grain, gradient):
    sysd = hydrostatic_system(dim, grain)
    f = run_forces(sysd, gradient=gradient)
    fg = f[-1]
    r = sysd["rg"][0]
    vi = 4 / 3 * math.pi * r**3 if dim == 3 else math.pi * r**2
    want = RHO0 * G * vi                                  # Archimedes: rho0 g V, up
    up = dim - 1
    _, fg_ref, shep = reference(sysd, gradient)
    # Shepard sum on the lattice (H = 3 ds): 1 - 2.3e-3 <= S <= 1 + 2.6e-3 at these positions
    assert abs(shep[0] - 1.0) < 3e-3
    lateral = np.abs(fg[:up]).max()
    if gradient == "plain":
        # measured |F_up / (rho0 g V) - 1| = 6.1e-3, 1.34e-2, 3.9e-3 (3D), 4.9e-4, 1.08e-2, 3.5e-3 (2D) at the
        # three positions: the lattice quadrature of sum_j V_j (x_j - x_i) (x) grad W (-1 to 1.3e-2 at H = 3 ds);
        # lateral force up to 1.0e-3 (3D), 3.4e-3 (2D) of it at the generic position
        assert fg[up] == pytest.approx(want, rel=2e-2), (fg, want)
        assert lateral < 5e-3 * want, fg
    else:
        # renormalised: F_up = min(S, 1) rho0 g V to 1.2e-9 (symmetric positions) and 1.6e-6 (generic: the
        # Shepard residual (p_i - pbar) sum_j V_j grad W), lateral up to 2.4e-6 of it (measured)
        assert fg[up] == pytest.approx(min(shep[0], 1.0) * want, rel=1e-5), (fg, want)
        assert fg[up] == pytest.approx(want, rel=3e-3)
        assert lateral < 1e-5 * want, fg
    assert fg[up] > 0
    if dim == 2:
        assert fg[2] == 0.0
    # the fluid takes the reaction (Newton's third law summed over the fluid)
    np.testing.assert_allclose(f[:-1].sum(0), -fg, rtol=0, atol=1e-13 * want)
    # and the grain's force agrees with the numpy transcription of the formulas
    np.testing.assert_allclose(fg[:dim], fg_ref[0], rtol=0, atol=1e-10 * want)


def test_buoyancy_follows_the_pressure_gradient():
    """Control: with a uniform density (no pressure gradient) the same grain gets no buoyancy; with the
    gradient doubled it gets twice as much (the force is the pressure gradient, not a constant)."""
    sysd = hydrostatic_system(3, GRAINS3[2])
    want = RHO0 * G * 4 / 3 * math.pi * 0.004**3
    sysd["rhof"] = np.full(len(sysd["xf"]), 1.001 * RHO0)
    assert abs(run_forces(sysd, gradient="corrected")[-1]).max() < 1e-9 * want
    sysd["rhof"] = tait_rho(2 * RHO0 * G * (sysd["zs"] - sysd["xf"][:, 2]))
    _, _, shep = reference(sysd)
    assert run_forces(sysd, gradient="corrected")[-1][2] == pytest.approx(2 * min(shep[0], 1) * want, rel=1e-5)


# ---------------------------------------------------------------------------------------------------------
# (b) drag in a uniform stream
# ---------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", [3, 2])
@pytest.mark.parametrize("U", [1.0e-4, 0.5])        # Re = 2 r U / nu = 0.8 and 4000 (r = 4 mm)
def test_drag_uniform_stream(dim, U):
    n = (8, 8, 8) if dim == 3 else (8, 8)
    xf = lattice(n, dim)
    L = 8 * DS
    grain = np.array([0.0413, 0.0378, 0.0421][:dim])
    rhof = np.full(len(xf), 1.002 * RHO0)                 # uniform, p = 3.6 kPa (cancels in p_j - pbar)
    vf = np.zeros_like(xf)
    vf[:, 0] = U
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=[L, L, L], boundary="p p p", xf=xf, rhof=rhof, vf=vf,
                xg=grain[None, :], vg=np.zeros((1, dim)), rg=np.array([0.004]), mf=RHO0 * DS**dim)
    f = run_forces(sysd)
    r = 0.004
    re = 2 * r * U / NU
    area = math.pi * r**2 if dim == 3 else 2 * r
    _, _, shep = reference(sysd)
    assert abs(shep[0] - 1.0) < 4e-3                      # 1 - 2.4e-3 (3D), 1 - 3.0e-3 (2D)
    want = min(shep[0], 1.0) * 0.5 * RHO0 * dallavalle_cd(re) * area * U**2
    assert f[-1][0] == pytest.approx(want, rel=1e-10)
    # across the stream only the rounding of p_j - pbar at p = 3.6 kPa (measured 4e-10 (3D), 1.8e-9 (2D) of F_x at
    # U = 1e-4 m/s)
    assert abs(f[-1][1]) < 1e-8 * want and abs(f[-1][2]) < 1e-8 * want
    np.testing.assert_allclose(f[:-1].sum(0), -f[-1], rtol=0, atol=1e-12 * want)
    # the grain moving with the stream feels nothing; moving at 2U against the fluid at rest, the mirror force
    sysd["vg"] = np.array([[U] + [0.0] * (dim - 1)])
    assert abs(run_forces(sysd)[-1]).max() < 1e-8 * want     # rounding of p_j - pbar only
    sysd["vf"] = np.zeros_like(xf)
    f2 = run_forces(sysd)
    assert f2[-1][0] == pytest.approx(-want, rel=1e-10)


def test_drag_stokes_limit_at_rest_and_closed_form():
    """u_r -> 0: no NaN, F -> 0 like |u_r| (C_D |u_r| finite: 23.04 nu / 2r); the Dallavalle numbers."""
    assert dallavalle_cd(0.8) == pytest.approx((0.63 + 4.8 / math.sqrt(0.8)) ** 2)
    n = (6, 6, 6)
    xf = lattice(n, 3)
    L = 6 * DS
    for U in (0.0, 1e-12):
        vf = np.zeros_like(xf)
        vf[:, 0] = U
        sysd = dict(dim=3, lo=[0, 0, 0], hi=[L, L, L], boundary="p p p", xf=xf, rhof=np.full(len(xf), RHO0),
                    vf=vf, xg=np.array([[0.031, 0.029, 0.03]]), vg=np.zeros((1, 3)), rg=np.array([0.004]),
                    mf=RHO0 * DS**3)
        f = run_forces(sysd)
        assert np.isfinite(f).all()
        _, _, shep = reference(sysd)
        r = 0.004
        stokes = min(shep[0], 1) * 0.5 * RHO0 * math.pi * r**2 * (4.8 * math.sqrt(NU / (2 * r))) ** 2 * U
        assert f[-1][0] == pytest.approx(stokes, rel=3e-5, abs=1e-300)    # 0.63 sqrt(U) / (4.8 sqrt(nu/2r))
        if U > 0:
            re = 2 * r * U / NU                                              # 8e-9
            full = min(shep[0], 1) * 0.5 * RHO0 * dallavalle_cd(re) * math.pi * r**2 * U**2
            assert f[-1][0] == pytest.approx(full, rel=1e-10)


# ---------------------------------------------------------------------------------------------------------
# (c) random system: per-atom forces against numpy, momentum conservation, newton on = off
# ---------------------------------------------------------------------------------------------------------
def assert_forces_match(f, ff_ref, fg_ref, dim):
    """The per-atom forces f (fluid atoms first, then the grains) against numpy's ff_ref / fg_ref to 1e-10 of the
    largest grain force, and momentum: the forces of all atoms sum to zero (to 1e-12 of sum |f|)."""
    ng = len(fg_ref)
    scale = np.abs(fg_ref).max()
    np.testing.assert_allclose(f[-ng:, :dim], fg_ref, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(f[:-ng, :dim], ff_ref, rtol=0, atol=1e-10 * scale)
    tot = f.sum(0)
    assert np.abs(tot).max() < 1e-12 * np.abs(f).sum(0).max(), tot


def random_system(dim, seed=5, nf=None):
    rng = np.random.default_rng(seed)
    L = np.array([0.12, 0.1, 0.08][:dim])
    nf = nf or (1500 if dim == 3 else 500)
    xf = rng.uniform(0, 1, (nf, dim)) * L
    xf[:, -1] *= 0.75                                     # water below 3/4 of the height: a free surface
    # grains: inside, across the periodic boundary, across the middle x = L/2 (the rank boundary), at the surface
    xg = np.array([[0.03, 0.05, 0.03], [0.002, 0.098, 0.02], [0.0595, 0.04, 0.025], [0.061, 0.02, 0.05],
                   [0.09, 0.06, 0.058], [0.11, 0.01, 0.07]])[:, :dim]
    if dim == 2:
        xg[:, 1] = [0.03, 0.02, 0.025, 0.05, 0.073, 0.068]
    ng = len(xg)
    hi = list(L) + [0.0] * (3 - dim)
    hi[dim - 1] = 0.1                                     # room above the water (non-periodic direction)
    return dict(dim=dim, lo=[0, 0, 0], hi=hi, boundary="p p f" if dim == 3 else "p f p",
                xf=xf, rhof=RHO0 * (1 + rng.uniform(-0.01, 0.02, nf)), vf=rng.normal(0, 0.2, (nf, dim)),
                xg=xg, vg=rng.normal(0, 0.1, (ng, dim)), rg=rng.uniform(0.002, 0.008, ng),
                mf=RHO0 * 0.75 * np.prod(L) / nf)


@pytest.mark.parametrize("gradient", ["plain", "corrected"])
@pytest.mark.parametrize("dim", [3, 2])
def test_random_system_reference_and_momentum(dim, gradient):
    """Measured: per-atom forces = numpy to 1.1e-14 of the largest grain force; sum of all forces < 2.2e-16 of
    sum |f|; newton on = off to 2.3e-15."""
    sysd = random_system(dim)
    f_on = run_forces(sysd, newton="on", gradient=gradient)
    f_off = run_forces(sysd, newton="off", gradient=gradient)
    ff_ref, fg_ref, shep = reference(sysd, gradient)
    # the system covers all cases: grains with S < 1 (surface), S ~ 1
    assert shep.min() < 0.9 and shep.max() > 0.95, shep
    scale = np.abs(fg_ref).max()
    assert_forces_match(f_on, ff_ref, fg_ref, dim)
    assert np.abs(f_off.sum(0)).max() < 1e-12 * np.abs(f_off).sum(0).max()
    np.testing.assert_allclose(f_off, f_on, rtol=0, atol=1e-13 * scale)


def system_with_cluster(dim, seed):
    """The random system with a packed cluster of 3^dim grains added (spacing 9 mm, r = 4 mm, random velocities
    from `seed`) at a uniform density: no pressure gradient, the force is the drag (and the lift)."""
    sysd = random_system(dim)
    k = np.arange(3) * 0.009
    cluster = np.stack(np.meshgrid(*([k] * dim), indexing="ij"), -1).reshape(-1, dim) + [0.05, 0.03, 0.03][:dim]
    rng = np.random.default_rng(seed)
    sysd.update(xg=np.vstack([sysd["xg"], cluster]), vg=np.vstack([sysd["vg"], rng.normal(0, 0.1, cluster.shape)]),
                rg=np.concatenate([sysd["rg"], np.full(len(cluster), 0.004)]),
                rhof=np.full(len(sysd["xf"]), 1.002 * RHO0))
    return sysd


@pytest.mark.parametrize("dim", [3, 2])
def test_hindrance_reference_and_momentum(dim):
    """Di Felice's hindrance (pair_style ... hindrance difelice): the per-atom forces against numpy (the solid
    fraction at each fluid atom, its Shepard average at the grain, eps^-chi), momentum conserved, newton on = off.
    Besides the random system's six grains, a packed cluster (spacing 9 mm, r = 4 mm: solid fraction 0.37 in 3D,
    0.62 in 2D, smoothed over the 3 cm kernel) where the drag is up to 1.9 (3D), 2.0 (2D) times; a uniform
    density, so that the force is the drag alone."""
    sysd = system_with_cluster(dim, seed=2)
    f_on = run_forces(sysd, newton="on", hindrance="difelice")
    f_off = run_forces(sysd, newton="off", hindrance="difelice")
    ff_ref, fg_ref, _ = reference(sysd, hindrance=True)
    _, fg_single, _ = reference(sysd)
    ratio = np.linalg.norm(fg_ref - fg_single, axis=1) / np.linalg.norm(fg_single, axis=1)
    assert ratio.max() > 0.5, ratio                      # the cluster's drag: up to 1.9 (3D), 2.0 (2D) times
    scale = np.abs(fg_ref).max()
    assert_forces_match(f_on, ff_ref, fg_ref, dim)
    np.testing.assert_allclose(f_off, f_on, rtol=0, atol=1e-12 * scale)


# ---------------------------------------------------------------------------------------------------------
# (c') shear lift (pair_style ... lift C_L): Wiberg & Smith's 0.5 rho C_L A (u_top^2 - u_bottom^2)
# ---------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", [3, 2])
def test_lift_in_a_linear_shear(dim):
    """A grain at rest in u_x = gamma (z - z0) (uniform density, corrected gradient): the lift is
    0.5 rho C_L A ((u + r gamma)^2 - (u - r gamma)^2) with u the water's Shepard velocity at the grain, the
    velocity gradient exact for the linear field (measured 2e-7 (3D), 3e-6 (2D) off: the Shepard residual); the
    drag along the stream is the one without lift; a grain moving faster than the water is pushed down; the water
    takes the opposite."""
    n = (8, 8, 12) if dim == 3 else (8, 12)
    xf = lattice(n, dim)
    L, Lz = 8 * DS, 12 * DS
    gamma, z0, cl, r = 20.0, 0.02, 0.2, 0.004
    grain = np.array([0.0413, 0.0378, 0.0606][:dim])
    vf = np.zeros_like(xf)
    vf[:, 0] = gamma * (xf[:, -1] - z0)
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=[L, L, Lz], boundary="p p f" if dim == 3 else "p f p", xf=xf,
                rhof=np.full(len(xf), 1.002 * RHO0), vf=vf, xg=grain[None, :], vg=np.zeros((1, dim)),
                rg=np.array([r]), mf=RHO0 * DS**dim)
    if dim == 2:
        sysd["hi"] = [L, Lz, 0]
    f = run_forces(sysd, gradient="corrected", reaction="drag", lift=cl)
    f0 = run_forces(sysd, gradient="corrected", reaction="drag")
    ff_ref, fg_ref, shep = reference(sysd, gradient="corrected", lift=cl)
    u = reference_shepard_velocity(sysd)[0]
    assert u == pytest.approx(gamma * (grain[-1] - z0), rel=1e-2)
    area = math.pi * r**2 if dim == 3 else 2 * r
    want = min(shep[0], 1.0) * 0.5 * RHO0 * cl * area * ((u + r * gamma) ** 2 - (u - r * gamma) ** 2)
    # the corrected gradient is exact for the linear field up to the Shepard residual (ubar - u(x_g)) sum V grad W
    assert f[-1][dim - 1] == pytest.approx(want, rel=1e-5)
    assert f[-1][0] == pytest.approx(f0[-1][0], rel=1e-12) and f0[-1][dim - 1] == pytest.approx(0, abs=1e-9 * want)
    np.testing.assert_allclose(f[-1, :dim], fg_ref[0], rtol=0, atol=1e-10 * abs(f[-1]).max())
    np.testing.assert_allclose(f[:-1].sum(0), -f[-1], rtol=0, atol=1e-12 * abs(f[-1]).max())
    sysd["vg"] = np.array([[2 * u] + [0.0] * (dim - 1)])     # the grain overtakes the water: lift reversed
    f2 = run_forces(sysd, gradient="corrected", reaction="drag", lift=cl)
    assert f2[-1][dim - 1] == pytest.approx(-want, rel=1e-5)


def reference_shepard_velocity(sysd):
    """The water's Shepard velocity u_x at every grain (sum_j V_j W v_j / sum_j V_j W)."""
    vol = sysd["mf"] / sysd["rhof"]
    out = []
    for g in range(len(sysd["xg"])):
        w = vol * lucy_w(np.linalg.norm(min_image(sysd["xg"][g] - sysd["xf"], sysd), axis=1), H, sysd["dim"])
        out.append((w * sysd["vf"][:, 0]).sum() / w.sum())
    return np.array(out)


@pytest.mark.parametrize("dim", [3, 2])
@pytest.mark.parametrize("option", ["lift", "layer"])
def test_lift_and_layer_reference_and_momentum(dim, option):
    """The random system with lift and hindrance (and for "layer" the drag's velocity from the water's profile):
    per-atom forces against numpy, momentum conserved, newton on = off; a uniform density (no pressure gradient),
    so that the option is a measurable part of the force (the lift changes the grains' forces by up to 36 % (3D),
    15 % (2D); the profile's velocity by up to 98 % / 89 %)."""
    sysd = random_system(dim)
    sysd["rhof"] = np.full(len(sysd["xf"]), 1.002 * RHO0)
    layer = 0.01 if option == "layer" else 0.0
    kw = dict(gradient="corrected", hindrance="difelice", lift=0.2, layer=layer)
    f_on, f_off = run_forces(sysd, newton="on", **kw), run_forces(sysd, newton="off", **kw)
    ff_ref, fg_ref, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2, layer=layer)
    _, fg_without, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2 if layer else 0.0)
    assert (np.linalg.norm(fg_ref - fg_without, axis=1) / np.linalg.norm(fg_without, axis=1)).max() > 0.05
    scale = np.abs(fg_ref).max()
    assert_forces_match(f_on, ff_ref, fg_ref, dim)
    np.testing.assert_allclose(f_off, f_on, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("dim", [3, 2])
def test_drag_factor_scales_the_drag_alone(dim):
    """pair_style ... drag_factor F: the drag (hindered) times F, the pressure-gradient force and the lift as they
    were; the per-atom forces against numpy with F = 0.4 on the random system at a uniform density (no pressure
    gradient: the force is the drag and the lift, which F must leave alone), momentum conserved; F outside (0, 10]
    is refused by LAMMPS."""
    sysd = random_system(dim)
    sysd["rhof"] = np.full(len(sysd["xf"]), 1.002 * RHO0)
    kw = dict(gradient="corrected", hindrance="difelice", lift=0.2)
    f = run_forces(sysd, extra="drag_factor 0.4", **kw)
    ff_ref, fg_ref, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2, drag_factor=0.4)
    _, fg_one, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2)
    assert (np.linalg.norm(fg_ref - fg_one, axis=1) / np.linalg.norm(fg_one, axis=1)).max() > 0.3
    assert_forces_match(f, ff_ref, fg_ref, dim)
    for bad in ("0", "11"):
        with pytest.raises(Exception, match="drag_factor"):
            run_forces(sysd, extra=f"drag_factor {bad}", **kw)


@pytest.mark.parametrize("dim", [3, 2])
def test_exposure_splits_the_drag_at_the_zero_plane(dim):
    """pair_style ... exposure ZP (sheltering): the random system and a packed cluster (hindrance), the zero plane
    through the cluster, with lift, at a uniform density: per-atom forces against numpy (each drag part on the
    water it used), momentum conserved, newton on = off. The limits: a plane below every atom gives the single
    grain's drag without hindrance; one above every atom the hindered drag as without the keyword."""
    sysd = system_with_cluster(dim, seed=3)
    plane = 0.041                                        # through the cluster's middle layer (z 0.03-0.048)
    kw = dict(gradient="corrected", hindrance="difelice", lift=0.2)
    f_on = run_forces(sysd, newton="on", extra=f"exposure {plane}", **kw)
    f_off = run_forces(sysd, newton="off", extra=f"exposure {plane}", **kw)
    ff_ref, fg_ref, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2, exposure=plane)
    _, fg_hind, _ = reference(sysd, gradient="corrected", hindrance=True, lift=0.2)
    exposed = [exposed_fraction(z - plane, r, dim) for z, r in zip(sysd["xg"][:, dim - 1], sysd["rg"])]
    assert 0 < min(e for e in exposed if e > 0) and any(0.05 < e < 0.95 for e in exposed), exposed
    assert (np.linalg.norm(fg_ref - fg_hind, axis=1) / np.linalg.norm(fg_hind, axis=1)).max() > 0.3
    scale = np.abs(fg_ref).max()
    assert_forces_match(f_on, ff_ref, fg_ref, dim)
    np.testing.assert_allclose(f_off, f_on, rtol=0, atol=1e-12 * scale)
    # the limits against the forces without the keyword
    low = run_forces(sysd, extra="exposure -1", **kw)
    single = run_forces(sysd, gradient="corrected", hindrance="none", lift=0.2)
    np.testing.assert_allclose(low, single, rtol=0, atol=1e-12 * scale)
    high = run_forces(sysd, extra="exposure 1", **kw)
    np.testing.assert_allclose(high, run_forces(sysd, **kw), rtol=0, atol=1e-12 * scale)
    with pytest.raises(Exception, match="exposure and layer"):
        run_forces(sysd, layer=0.01, extra=f"exposure {plane}", **kw)


@pytest.mark.parametrize("dim", [3, 2])
def test_layer_sees_the_profile_not_the_wake(dim):
    """keyword layer: in a shear u_x = gamma z whose water within 1.5 ds of a grain at rest is held still (the
    wake that the grain's own drag reaction makes; uniform density), the grain sees the rows' mean velocity at its
    height (linear between the rows, each row's mean lowered only by its share of held water), the kernel's
    average mostly the held water (less than half of it here); the force is the drag law's at that velocity
    and the numpy reference's, and the water takes its opposite (momentum conserved)."""
    n = (8, 8, 12) if dim == 3 else (24, 12)      # 64 / 24 particles in a row, 9 / 3 of them in the wake
    xf = lattice(n, dim)
    gamma, r = 5.0, 0.004
    grain = np.array([0.0413, 0.0378, 0.0636][:dim] if dim == 3 else [0.0413, 0.0636])
    L, Lz = n[0] * DS, 12 * DS
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=[L, L, Lz] if dim == 3 else [L, Lz, 0], xf=xf,
                boundary="p p f" if dim == 3 else "p f p", rhof=np.full(len(xf), 1.002 * RHO0),
                vf=np.zeros_like(xf), xg=grain[None, :], vg=np.zeros((1, dim)), rg=np.array([r]), mf=RHO0 * DS**dim)
    wake = np.linalg.norm(min_image(grain - xf, sysd), axis=1) < 1.5 * DS
    sysd["vf"][:, 0] = np.where(wake, 0.0, gamma * xf[:, -1])
    rows = np.round(xf[:, -1] / DS - 0.5).astype(int)               # the lattice rows are the bins' centres
    row_mean = np.array([sysd["vf"][rows == k, 0].mean() for k in range(n[-1])])
    k0 = int(grain[-1] / DS - 0.5)
    f = grain[-1] / DS - 0.5 - k0
    u_layer = (1 - f) * row_mean[k0] + f * row_mean[k0 + 1]
    assert u_layer == pytest.approx(layer_velocity(sysd, grain[-1], DS)[0], rel=1e-12)
    assert 0.85 * gamma * grain[-1] < u_layer < gamma * grain[-1]
    u_kernel = reference_shepard_velocity(sysd)[0]
    assert u_kernel < 0.5 * u_layer
    f_layer = run_forces(sysd, gradient="corrected", reaction="drag", layer=DS)
    _, fg_ref, shep = reference(sysd, gradient="corrected", layer=DS)
    np.testing.assert_allclose(f_layer[-1, :dim], fg_ref[0], rtol=0, atol=1e-10 * abs(fg_ref).max())
    area = math.pi * r**2 if dim == 3 else 2 * r
    drag = min(shep[0], 1.0) * 0.5 * RHO0 * dallavalle_cd(2 * r * u_layer / NU) * area * u_layer**2
    assert f_layer[-1][0] == pytest.approx(drag, rel=1e-6)
    np.testing.assert_allclose(f_layer[:-1].sum(0), -f_layer[-1], rtol=0, atol=1e-12 * abs(f_layer[-1]).max())


def test_hindrance_factor_of_a_packed_bed():
    """The factor itself: at eps = 0.4 and Re = 1000 Di Felice's chi is 3.7 - 0.65 exp(-1.125) = 3.489, the drag
    24.5 times a single grain's; eps = 1 gives 1; below 0.2 it is held at 0.2."""
    assert difelice(0.4, 1000.0) == pytest.approx(0.4 ** -(3.7 - 0.65 * np.exp(-1.125)), rel=1e-12)
    assert difelice(0.4, 1000.0) == pytest.approx(24.46, abs=0.01)
    assert difelice(1.0, 10.0) == 1.0 and difelice(0.1, 10.0) == difelice(0.2, 10.0)


@pytest.mark.parametrize("dim", [3, 2])
def test_hindrance_sees_the_packing_when_the_kernel_spans_grains(dim):
    """The solid fraction that the hindrance sees is the packing's only where the kernel averages over several
    grains (coupling.coarse_graining_radius): a periodic cubic (square) packing of grains, spacing a = 10 mm, r =
    4.5 mm (solid fraction 0.382 in 3D, 0.636 in 2D), at rest in a uniform stream on a water lattice of ds = a/4.
    With the support 1.5 a every grain's drag is the single grain's times Di Felice's factor at the packing's eps
    (the kernel sum of the grains' volumes at a grain: the packing's fraction to 1.4e-4, measured); with the
    water's own support 3 ds = 0.75 a, less than a diameter, a grain's own volume crowds its centre (solid fraction
    0.77 (3D), 0.97 (2D): eps held at 0.2) and the drag is 28 (3D) / 33 (2D) times too large."""
    a, r, ds, U = 0.01, 0.0045, 0.0025, 0.05
    L = 4 * a
    xg = lattice((4,) * dim, dim) * (a / DS) + 0.0011
    xf = lattice((16,) * dim, dim) * (ds / DS)
    vf = np.zeros_like(xf)
    vf[:, 0] = U
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=[L, L, L], boundary="p p p", xf=xf, rhof=np.full(len(xf), RHO0),
                vf=vf, xg=xg, vg=np.zeros_like(xg), rg=np.full(len(xg), r), mf=RHO0 * ds**dim)
    re = 2 * r * U / NU
    area = math.pi * r**2 if dim == 3 else 2 * r
    single = 0.5 * RHO0 * dallavalle_cd(re) * area * U**2
    want = single * difelice(fluid_fraction(grain_volume(r, dim) / a**dim, dim), re)
    assert want / single > 3.0                                   # the hindrance matters: 5.0 (3D), 6.8 (2D)
    fx = run_forces(sysd, hindrance="difelice", support=1.5 * a)[len(xf):, 0]
    np.testing.assert_allclose(fx, want, rtol=1e-3)     # 1.4e-4 in phi: 2e-4 (3D), 5.4e-4 (2D) in the drag
    narrow = run_forces(sysd, hindrance="difelice", support=3 * ds)[len(xf):, 0]
    assert narrow.min() > 10 * want                              # 28 (3D), 33 (2D) times: eps held at 0.2


def test_hybrid_overlay_and_type_order():
    """Beside sph/taitwater and granular in hybrid/overlay, the grains get exactly this style's force plus the
    others' (checked by switching it off), and the fluid may be the higher type number; compute
    group/group runs (single() returns 0)."""
    sysd = random_system(3, seed=9, nf=800)
    tait = f"pair_coeff 1 1 sph/taitwater {RHO0} {C0} 0.1 {H}"
    gran = "pair_coeff 2 2 granular hertz/material 1e7 0.2 0.3 tangential linear_nohistory 1.0 0.5"

    def deck(with_drag):
        style = "pair_style hybrid/overlay sph/taitwater granular" + (" sph/dem/drag reaction all" if with_drag else "")
        return "\n".join([style,
                          tait, gran,
                          f"pair_coeff 1 2 sph/dem/drag {H} {RHO0} {C0} {NU}" if with_drag
                          else "pair_coeff 1 2 none", "group fluid type 1", "group grain type 2",
                          "compute gg grain group/group fluid", "thermo_style custom step c_gg[1]"])

    alone = run_forces(sysd)
    both = run_forces(sysd, pair=deck(True))
    none = run_forces(sysd, pair=deck(False))
    np.testing.assert_allclose(both - none, alone, rtol=0, atol=1e-9 * np.abs(alone).max())
    assert np.abs(alone).max() > 0
    # fluid as type 2, grains as type 1 (pair_coeff 2 1): the same forces
    np.testing.assert_array_equal(run_forces(sysd, swap=True), alone)


# ---------------------------------------------------------------------------------------------------------
# keyword fluctuations: the near-bed turbulent fluctuation added to the water's velocity at each grain
# ---------------------------------------------------------------------------------------------------------
D_U, D_V, D_W, KAPPA = 2.30, 1.63, 1.27, 0.41       # Nezu & Nakagawa (1993) intensities over u*


def fluctuation_samples(dim, ustar, bed, depth, r, heights, per_height, steps, every, time_factor=1.0, extra=""):
    """Grains at rest in still water of uniform density (no pressure gradient, no mean drag), ``per_height`` of
    them at each height (distinct tags: independent realisations); the fluctuation (fix pair) and the force on
    every grain each ``every`` steps over ``steps`` (4 samples per time scale ``time_factor`` kappa d / u*):
    arrays (samples, grains, 3). ``extra``: more pair_style keywords."""
    n = (6, 6, 8) if dim == 3 else (6, 8)
    xf = lattice(n, dim)
    L = [k * DS for k in n]
    xy = [0.5 * L[0] + 1e-3, 0.5 * L[1] + 1.3e-3][: dim - 1]
    xg = np.array([xy + [z] for z in heights for _ in range(per_height)])
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=L + [0.0] * (3 - dim), boundary="p p p", xf=xf,
                rhof=np.full(len(xf), 1.002 * RHO0), vf=np.zeros_like(xf), xg=xg, vg=np.zeros_like(xg),
                rg=np.full(len(xg), r), mf=RHO0 * DS**dim)
    T = time_factor * KAPPA * 2 * r / ustar
    e = Engine()
    try:
        build(e, sysd, gradient="corrected", fluctuations=f"{ustar} {bed} {depth} 7 {extra}")
        e.commands(f"timestep {T / every / 4}\nfix fp all pair 1 sph/dem/drag fluctuation 0 force 0\nrun 0")
        n_all = e.lmp.get_natoms()
        du, fw = [], []
        for _ in range(steps):
            e.command(f"run {every} pre no post no")
            a = np.array(e.lmp.gather("f_fp", 1, 6)[:6 * n_all]).reshape(n_all, 6)[len(xf):]
            du.append(a[:, :3])
            fw.append(a[:, 3:])
    finally:
        e.close()
    return np.array(du), np.array(fw)


@pytest.mark.parametrize("dim", [3, 2])
def test_fluctuations_have_the_stated_statistics_and_drag(dim):
    """The fluctuation at heights xi = y/H of 0.2 and 0.6 above the bed and one grain radius below it: variances
    (D u* exp(-xi))^2 (below the bed exp(y / 2r) of the bed's), -<u'w'> = u*^2 (1 - xi), autocorrelation at a lag
    T = kappa d / u* of exp(-1) (the truncated Cauchy spectrum's 0.370), zero mean; 2D has no lateral part; the
    force on each grain is the drag law's at the water's velocity plus the fluctuation (the water still)."""
    ustar, bed, depth, r = 0.05, 0.03, 0.05, 0.004
    ys = [0.2 * depth, 0.6 * depth, -r]
    heights = [bed + y for y in ys]
    du, fw = fluctuation_samples(dim, ustar, bed, depth, r, heights, per_height=150, steps=80, every=16)
    ax = dim - 1
    for k, y in enumerate(ys):
        g = slice(150 * k, 150 * (k + 1))
        u, w = du[:, g, 0].ravel(), du[:, g, ax].ravel()
        xi = max(y, 0) / depth
        amp = ustar * (math.exp(-xi) if y >= 0 else math.exp(y / (2 * r)))
        assert np.std(u) / (D_U * amp) == pytest.approx(1.0, abs=0.06), (y, np.std(u) / (D_U * amp))
        assert np.std(w) / (D_W * amp) == pytest.approx(1.0, abs=0.06), (y, np.std(w) / (D_W * amp))
        assert abs(u.mean()) < 0.06 * np.std(u)
        stress = -np.mean(u * w) / amp**2 * math.exp(-2 * xi)        # -<u'w'> / u*^2 above the bed
        assert stress == pytest.approx(1 - xi, abs=0.08), (y, stress)
        if dim == 3:
            assert np.std(du[:, g, 1]) / (D_V * amp) == pytest.approx(1.0, abs=0.06)
        else:
            assert not du[:, g, 2].any()                         # no lateral part (y is the bed normal)
        # autocorrelation at lag T (4 samples): exp(-1), 0.370 with the spectrum truncated at 100 / T
        a = du[:, g, 0] / (D_U * amp)
        assert np.mean(a[4:] * a[:-4]) == pytest.approx(0.370, abs=0.06)
    # the force: the drag of the fluctuation alone, 0.5 rho C_D A |u'| u' (Dallavalle, no pressure gradient)
    area = math.pi * r**2 if dim == 3 else 2 * r
    speed = np.linalg.norm(du, axis=2)
    cd_speed = (0.63 * np.sqrt(speed) + 4.8 * math.sqrt(NU / (2 * r))) ** 2
    want = 0.5 * RHO0 * area * cd_speed[..., None] * du
    frac = np.linalg.norm(fw, axis=2) / np.linalg.norm(want, axis=2)
    assert np.all(np.abs(frac - 1) < 4e-3)                       # min(S, 1): the lattice's Shepard sum, 1 - 3e-3
    # up to the rounding of p_j - pbar at p = 3.6 kPa (as in the uniform stream)
    np.testing.assert_allclose(fw, frac[..., None] * want, rtol=1e-9, atol=1e-8 * np.abs(fw).max())


def test_fluctuation_time_and_decay_factors():
    """time_factor 2.5 and decay_factor 0.5: the autocorrelation falls to exp(-1) (0.370) at a lag of 2.5 kappa d
    / u* (at half that lag exp(-0.5)), the amplitude one radius below the bed is exp(-r / (0.5 d)) of the bed's,
    and above the bed the amplitude does not change (2D)."""
    ustar, bed, depth, r = 0.05, 0.03, 0.05, 0.004
    ys = [0.2 * depth, -r]
    du, _ = fluctuation_samples(2, ustar, bed, depth, r, [bed + y for y in ys], per_height=150, steps=80,
                                every=16, time_factor=2.5, extra="time_factor 2.5 decay_factor 0.5")
    for k, (y, amp) in enumerate(zip(ys, [ustar * math.exp(-0.2), ustar * math.exp(-r / (0.5 * 2 * r))])):
        a = du[:, 150 * k:150 * (k + 1), 0] / (D_U * amp)
        assert np.std(a) == pytest.approx(1.0, abs=0.06), (y, np.std(a))
        assert np.mean(a[4:] * a[:-4]) == pytest.approx(0.370, abs=0.06)      # lag 4 samples = 2.5 kappa d / u*
        # lag 2 samples = 1.25 kappa d / u*: exp(-0.5) = 0.61 (with the factor ignored exp(-1.25) = 0.29)
        assert np.mean(a[2:] * a[:-2]) > 0.5


# ---------------------------------------------------------------------------------------------------------
# (d) 1 vs 2 ranks
# ---------------------------------------------------------------------------------------------------------
MPI_SCRIPT = r'''
import sys
sys.path.insert(0, {testdir!r})
import numpy as np
from lmpsed.engine import Engine, rank
import test_sph_dem_drag as t
out = sys.argv[1]
res = {{}}
for dim in (3, 2):
    sysd = t.random_system(dim)
    for newton, gradient, hind in (("on", "plain", "none"), ("off", "plain", "none"), ("on", "corrected", "none"),
                                   ("on", "plain", "difelice"), ("off", "plain", "difelice"),
                                   ("on", "corrected", "lift"), ("off", "corrected", "lift"),
                                   ("on", "corrected", "layer"), ("off", "corrected", "layer"),
                                   ("on", "corrected", "fluct")):
        e = Engine()
        t.build(e, sysd, newton=newton, processors="* 1 1", gradient=gradient,
                hindrance=hind if hind in ("none", "difelice") else "none", lift=0.2 if hind == "lift" else 0.0,
                layer=0.01 if hind == "layer" else 0.0, fluctuations="0.05 0.02 0.05 3" if hind == "fluct" else "")
        key = f"{{dim}}{{newton}}{{gradient}}" + ("" if hind == "none" else hind)
        res["f" + key] = t.forces(e)
        res["nlocal" + key] = np.array(e.comm.allgather(e.lmp.extract_global("nlocal")))
        e.close()
if rank() == 0:
    np.savez(out, **res)
'''


def run_ranks(tmp_path, nprocs):
    return run_script_on_ranks(tmp_path, MPI_SCRIPT, "drag", nprocs, timeout=300)


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    r1 = run_ranks(tmp_path, 1)
    r2 = run_ranks(tmp_path, 2)
    for dim in (3, 2):
        for key in ("onplain", "offplain", "oncorrected", "onplaindifelice", "offplaindifelice",
                    "oncorrectedlift", "offcorrectedlift", "oncorrectedlayer", "offcorrectedlayer", "oncorrectedfluct"):
            nl = r2[f"nlocal{dim}{key}"]
            assert len(nl) == 2 and nl.min() > 100, nl
            a1, a2 = r1[f"f{dim}{key}"], r2[f"f{dim}{key}"]
            scale = np.abs(a1).max()
            assert scale > 0
            print(dim, key, "max |f(2 ranks) - f(1 rank)| / max |f| =", np.abs(a2 - a1).max() / scale)
            np.testing.assert_allclose(a2, a1, rtol=0, atol=1e-10 * scale)


# (e) the water's share of the force: the drag alone (reaction drag, the style's default: the water already
# carries its whole weight through its own pressure when its lattice fills the grains' volume, Zhou et al. 2010's
# model B) or the whole force (reaction all)
@pytest.mark.parametrize("dim", [3, 2])
def test_reaction_drag_leaves_the_pressure_force_to_the_grain(dim):
    sysd = hydrostatic_system(dim, (GRAINS3 if dim == 3 else GRAINS2)[0])
    f_all = run_forces(sysd, gradient="corrected", reaction="all")
    f_drag = run_forces(sysd, gradient="corrected", reaction="drag")
    np.testing.assert_array_equal(f_drag[-1], f_all[-1])               # the grain: the same buoyancy
    assert np.abs(f_drag[:-1]).max() == 0.0                             # still water: no drag, nothing on the water
    assert np.abs(f_all[:-1].sum(0) + f_all[-1]).max() < 1e-12 * np.abs(f_all[-1]).max()


@pytest.mark.parametrize("dim", [3, 2])
def test_reaction_drag_in_a_uniform_stream_is_the_whole_reaction(dim):
    # uniform density: no pressure gradient, the whole force is drag, both modes give the same forces
    n = (8, 8, 8) if dim == 3 else (8, 8)
    xf = lattice(n, dim)
    L = 8 * DS
    vf = np.zeros_like(xf)
    vf[:, 0] = 0.3
    sysd = dict(dim=dim, lo=[0, 0, 0], hi=[L, L, L], boundary="p p p", xf=xf, rhof=np.full(len(xf), 1.002 * RHO0),
                vf=vf, xg=np.array([0.0413, 0.0378, 0.0421][:dim])[None, :], vg=np.zeros((1, dim)),
                rg=np.array([0.004]), mf=RHO0 * DS**dim)
    f_all = run_forces(sysd, reaction="all")
    f_drag = run_forces(sysd, reaction="drag")
    np.testing.assert_allclose(f_drag, f_all, rtol=0, atol=1e-9 * np.abs(f_all[-1]).max())
    np.testing.assert_allclose(f_drag[:-1].sum(0), -f_drag[-1], rtol=0, atol=1e-12 * np.abs(f_all[-1]).max())


def test_water_force_per_grain_for_fix_pair():
    """fix pair ... sph/dem/drag force: the water's force on each grain (here the only force: equal to f), zero
    for the fluid atoms; what the bed-load runs sum by height."""
    sysd = random_system(3)
    e = Engine()
    try:
        build(e, sysd, lift=0.2, hindrance="difelice", gradient="corrected")
        e.commands("fix fp all pair 1 sph/dem/drag force 0\nrun 0")
        n = e.lmp.get_natoms()
        fw = np.array(e.lmp.gather("f_fp", 1, 3)[:3 * n]).reshape(n, 3)
        f = forces(e)
    finally:
        e.close()
    ng = len(sysd["xg"])
    assert np.abs(fw[-ng:]).max() > 0
    np.testing.assert_array_equal(fw[-ng:], f[-ng:])
    assert not fw[:-ng].any()
