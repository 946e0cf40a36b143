"""pair sph/mixing_length: Prandtl's mixing-length eddy viscosity with the free-surface damping of Nezu & Nakagawa
(1993), nu_t = (K y sqrt(1 - y/H))^2 |S|, in the Morris viscous form (pair_sph_mixing_length.md).

On small lattices: a uniform flow has no eddy viscosity and no force; a linear shear flow u_x = gamma y gives
|S| = gamma and the mixing-length nu_t at interior particles (to the lattice's kernel moment, or exactly with the
corrected gradient, also where the support is truncated); its force is the divergence of the eddy stress, exactly
as the lattice sums predict and to 2-3 % of the continuum d/dy(rho nu_t gamma) V; momentum and energy (f.v + de)
are conserved to round-off for a random field; type pairs without pair_coeff take no part; 1 and 2 MPI ranks
with newton on and off give the same forces, nu_t and trajectories.
"""
import ctypes
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lmpsed.engine import Engine

HERE = Path(__file__).resolve().parent
RHO0, C0, DS, KAPPA = 1000.0, 10.0, 0.01, 0.41
DEPTH, GAMMA = 0.2, 2.0
VOL = {2: DS**2, 3: DS**3}


def lucy_wfd(r, h, dim):
    """(1/r) dW/dr of the Lucy kernel with support h (LAMMPS' SPH package, sph_common.h)."""
    c = 5.0 / math.pi if dim == 2 else 105.0 / (16.0 * math.pi)
    r = np.asarray(r, dtype=float)
    return np.where(r < h, -12.0 * c * (h - r) ** 2 / h ** (dim + 4), 0.0)


def lattice_moments(h, dim):
    """c1 = -sum_j V wfd s_a^2 and m4 = sum_j V wfd s_a^4 over the neighbours j of a lattice site (s_a: the
    offset along one lattice axis). c1 is the plain SPH gradient of a linear field over the exact one, m4 the
    O(h^2) moment of the Morris sum; continuum: c1 = 1, m4 = -(45/168) h^2 (2D)."""
    n = int(h / DS) + 1
    axes = [np.arange(-n, n + 1) * DS] * dim
    s = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    r = np.linalg.norm(s, axis=1)
    s, r = s[r > 0], r[r > 0]
    w = lucy_wfd(r, h, dim) * VOL[dim]
    return -(w * s[:, -1] ** 2).sum(), (w * s[:, -1] ** 4).sum()


def lattice(dim, lx, lo, hi, jitter=0.0, seed=0):
    """Square/cubic lattice of spacing DS: x in [0, lx) (and y in [0, lx) in 3D), the bed-normal coordinate
    (y in 2D, z in 3D) in [lo, hi); optionally jittered by +-jitter DS."""
    nx, nn = int(round(lx / DS)), int(round((hi - lo) / DS))
    g = [(np.arange(nx) + 0.5) * DS] * (dim - 1) + [lo + (np.arange(nn) + 0.5) * DS]
    x = np.stack(np.meshgrid(*g, indexing="ij"), axis=-1).reshape(-1, dim)
    if jitter:
        x += np.random.default_rng(seed).uniform(-jitter * DS, jitter * DS, size=x.shape)
    if dim == 2:
        x = np.column_stack([x, np.zeros(len(x))])
    return x


def system(e, x, v, *, dim=2, lx, lo, hi, h, args="", pairs=("1 1",), types=None, ntypes=1, rho=None,
           base=True, newton="on", procs=None, mu=0.0, dt=1e-5, boundary=None, extra=""):
    """Atoms x (n, 3) with velocities v, ids 1..n, in a box periodic across the flow (x, and y in 3D) and
    bounded along the bed normal; pair sph/mixing_length (overlaid on sph/taitwater/morris with viscosity mu
    when base) between the type pairs `pairs`; fix sph, fix sph/vestsync and fix pair (nu_t, |S|); run 0."""
    n = len(x)
    axis = "y" if dim == 2 else "z"
    if dim == 2:
        box, bnd = f"0 {lx} {lo} {hi} {-DS / 2} {DS / 2}", "p f p"
    else:
        box, bnd = f"0 {lx} 0 {lx} {lo} {hi}", "p p f"
    bnd = boundary or bnd
    e.commands(f"""
dimension {dim}
units si
newton {newton}
atom_style sph
atom_modify map array
comm_modify vel yes
boundary {bnd}
{f'processors {procs}' if procs else ''}
region box block {box}
create_box {ntypes} box
mass * {RHO0 * VOL[dim]!r}
neighbor {0.1 * h!r} bin
""")
    types = [1] * n if types is None else list(types)
    e.lmp.create_atoms(n, list(range(1, n + 1)), types, np.asarray(x, float).ravel().tolist(),
                       np.asarray(v, float).ravel().tolist())
    if rho is None:
        e.command(f"set group all sph/rho {RHO0}")
    else:
        e.lmp.scatter_atoms("rho", 1, 1, (ctypes.c_double * n)(*np.asarray(rho, float)))
    ml = f"sph/mixing_length kappa {KAPPA} axis {axis} bed 0.0 depth {DEPTH} {args}"
    if base:
        e.commands(f"pair_style hybrid/overlay sph/taitwater/morris {ml}\n"
                   f"pair_coeff * * sph/taitwater/morris {RHO0} {C0} {mu} {h!r}")
        for p in pairs:
            e.command(f"pair_coeff {p} sph/mixing_length {h!r}")
    else:
        e.command(f"pair_style {ml}")
        for p in pairs:      # "I J" (support h) or "I J h"
            e.command(f"pair_coeff {p} {h!r}" if len(p.split()) == 2 else f"pair_coeff {p}")
    e.commands(f"""
fix sf all sph
fix vs all sph/vestsync
fix ml all pair 1 sph/mixing_length nu_t 0 strain 0
{extra}
timestep {dt}
run 0
""")


def state(e):
    """x, vest, f, desph, nu_t, |S| of the owned atoms sorted by id (one rank)."""
    n = e.lmp.extract_global("nlocal")
    o = np.argsort(e.lmp.numpy.extract_atom("id")[:n])
    get = lambda name: np.array(e.lmp.numpy.extract_atom(name)[:n])[o]
    a = np.array(e.lmp.numpy.extract_fix("ml", 1, 2, nrow=n, ncol=2))[o]
    return dict(x=get("x"), v=get("vest"), f=get("f"), de=get("desph"), nu=a[:, 0], s=a[:, 1])


def mixing_length_sq(y):
    y = np.asarray(y)
    return np.where((y > 0) & (y < DEPTH), (KAPPA * y) ** 2 * (1.0 - y / DEPTH), 0.0)


# -- (1) uniform flow --------------------------------------------------------------------------------------
def test_uniform_flow_has_no_eddy_viscosity_and_no_force():
    x = lattice(2, 0.1, -0.04, 0.24, jitter=0.2, seed=1)
    v = np.tile([0.3, -0.1, 0.0], (len(x), 1))
    with Engine() as e:
        system(e, x, v, lx=0.1, lo=-0.05, hi=0.25, h=3 * DS)
        s = state(e)
    assert np.all(s["s"] == 0.0) and np.all(s["nu"] == 0.0)
    assert np.all(s["f"] == 0.0) and np.all(s["de"] == 0.0)


# -- (2) linear shear: |S| and nu_t ------------------------------------------------------------------------
SLAB = dict(lx=0.2, lo=-0.06, hi=0.26)


def shear(dim, hfac, gradient, lx=None):
    lx = lx or (SLAB["lx"] if dim == 2 else 0.08)
    x = lattice(dim, lx, SLAB["lo"], SLAB["hi"])
    v = np.zeros_like(x)
    v[:, 0] = GAMMA * x[:, dim - 1]
    with Engine() as e:
        system(e, x, v, dim=dim, lx=lx, lo=SLAB["lo"], hi=SLAB["hi"], h=hfac * DS, args=f"gradient {gradient}")
        s = state(e)
        s["nu_max"] = e.lmp.extract_pair("nu_max")
        e.commands("compute numax all reduce max f_ml[1]\nthermo_style custom step c_numax\nrun 0")
        s["reduce_max"] = e.lmp.extract_compute("numax", 0, 0)
    s["y"] = s["x"][:, dim - 1]
    return s


@pytest.mark.parametrize("dim,hfac,gradient", [(2, 3.0, "plain"), (2, 3.0, "corrected"), (2, 1.5, "plain"),
                                               (2, 1.5, "corrected"), (3, 3.0, "plain"), (3, 3.0, "corrected")])
def test_shear_strain_rate_and_eddy_viscosity(dim, hfac, gradient):
    h = hfac * DS
    s = shear(dim, hfac, gradient)
    y = s["y"]
    interior = (y > SLAB["lo"] + h) & (y < SLAB["hi"] - h)     # full kernel support
    c1, _ = lattice_moments(h, dim)
    expect = c1 if gradient == "plain" else 1.0
    # interior: the SPH gradient of the linear field is the lattice's moment c1 times gamma (1 when corrected)
    np.testing.assert_allclose(s["s"][interior], expect * GAMMA, rtol=1e-12)
    if gradient == "corrected":
        # exact also in the truncated support of the slab's edge rows
        np.testing.assert_allclose(s["s"], GAMMA, rtol=1e-12)
    elif hfac == 3.0:
        assert abs(c1 - 1.0) < 1e-2                # |S| = gamma to 0.08 % (2D), 0.65 % (3D)
    else:
        assert 0.88 < c1 < 0.89                                       # h = 1.5 ds: the plain gradient is 11 % low
    # nu_t = (K y sqrt(1 - y/H))^2 |S|, zero outside the flow depth
    np.testing.assert_allclose(s["nu"], mixing_length_sq(y) * s["s"], rtol=1e-12, atol=0)
    assert np.all(s["nu"][(y <= 0) | (y >= DEPTH)] == 0.0)
    if gradient == "corrected" or hfac == 3.0:
        inside = interior & (y > 0) & (y < DEPTH)
        np.testing.assert_allclose(s["nu"][inside], mixing_length_sq(y[inside]) * GAMMA, rtol=1e-2)
    assert s["nu_max"] == pytest.approx(s["nu"].max(), rel=1e-14)         # extract_pair("nu_max")
    assert s["reduce_max"] == pytest.approx(s["nu"].max(), rel=1e-14)     # fix pair + compute reduce
    # the shear has no velocity along the bed normal: no eddy force along it
    assert np.abs(s["f"][:, 1:]).max() <= 1e-12 * np.abs(s["f"][:, 0]).max()


def test_velocity_gradient_tensor_of_a_linear_field():
    """v = D x with a full matrix D in a closed box: G = D exactly everywhere with the corrected gradient (also at
    the faces, edges and corners of the box), G = c1 D at interior particles with the plain one; |S| from S of D."""
    rng = np.random.default_rng(4)
    for dim in (2, 3):
        L = 0.1 if dim == 2 else 0.08
        h = 3 * DS
        x = lattice(dim, L, 0.0, L)
        d = rng.normal(size=(3, 3))
        if dim == 2:
            d[2, :] = 0.0
            d[:, 2] = 0.0
        v = x @ d.T
        smag = math.sqrt(2.0 * (((d + d.T) / 2) ** 2).sum())
        c1, _ = lattice_moments(h, dim)
        for gradient, expect in (("corrected", 1.0), ("plain", c1)):
            with Engine() as e:
                system(e, x, v, dim=dim, lx=L, lo=0.0, hi=L, h=h, args=f"gradient {gradient}",
                       boundary="f f p" if dim == 2 else "f f f",
                       extra="fix vg all pair 1 sph/mixing_length velgrad 0 strain 0")
                n = e.lmp.extract_global("nlocal")
                o = np.argsort(e.lmp.numpy.extract_atom("id")[:n])
                g = np.array(e.lmp.numpy.extract_fix("vg", 1, 2, nrow=n, ncol=10))[o]
            inner = np.all((x[:, :dim] > h) & (x[:, :dim] < L - h), axis=1)
            sel = np.ones(len(x), bool) if gradient == "corrected" else inner
            assert sel.sum() >= 4
            np.testing.assert_allclose(g[sel, :9], np.tile(expect * d.ravel(), (sel.sum(), 1)), rtol=0,
                                       atol=1e-12 * np.abs(d).max())
            np.testing.assert_allclose(g[sel, 9], expect * smag, rtol=1e-12)


# -- (3) linear shear: the force is the divergence of the eddy stress ----------------------------------------
@pytest.mark.parametrize("dim,gradient", [(2, "plain"), (2, "corrected"), (3, "plain"), (3, "corrected")])
def test_shear_force_is_divergence_of_eddy_stress(dim, gradient):
    """f_x = V d/dy(rho nu_t gamma) = V rho gamma^2 K^2 (2 y - 3 y^2/H) where the particle and all its
    neighbours' supports lie inside 0 < y < H. The Morris sum of a cubic nu_t on a lattice is exactly
    V rho gamma^2 K^2 c [c1 (2 y - 3 y^2/H) + m4/H] (c = |S|/gamma: c1 plain, 1 corrected; odd moments vanish),
    i.e. the continuum value times c c1 plus an O(h^2/H) offset, m4 = -(45/168) h^2 in the continuum."""
    h = 3 * DS
    s = shear(dim, 3.0, gradient)
    y, fx = s["y"], s["f"][:, 0]
    sel = (y > h) & (y < DEPTH - h)
    c1, m4 = lattice_moments(h, dim)
    c = c1 if gradient == "plain" else 1.0
    pref = VOL[dim] * RHO0 * GAMMA**2 * KAPPA**2
    lattice_pred = pref * c * (c1 * (2 * y - 3 * y**2 / DEPTH) + m4 / DEPTH)
    np.testing.assert_allclose(fx[sel], lattice_pred[sel], rtol=0, atol=1e-11 * np.abs(lattice_pred[sel]).max())
    # against the continuum divergence: the offset m4/H is -1.8 % (2D; -1.7 % in 3D) of the largest force
    # (h = 3 ds, H = 20 ds: it scales as (h/H)^2), and the factor c c1 is 1.0008 (2D plain) to 1.013 (3D plain):
    # within 4 % of the largest force everywhere (found 1.6-1.7 % in 2D, 2.1-2.8 % in 3D) and 5 % of the local
    # force where that is at least half the largest (found 2.5-3.6 %); the relative error grows where the force
    # changes sign (y = 2H/3, the maximum of nu_t)
    analytic = pref * (2 * y - 3 * y**2 / DEPTH)
    scale = np.abs(analytic[sel]).max()
    err = np.abs(fx - analytic)[sel]
    assert err.max() <= 0.04 * scale
    big = sel & (np.abs(analytic) >= 0.5 * scale)
    assert np.all(np.abs(fx - analytic)[big] <= 0.05 * np.abs(analytic[big]))
    if dim == 2:
        assert m4 == pytest.approx(-45.0 / 168.0 * h**2, rel=0.02)


# -- (4) conservation for a random field --------------------------------------------------------------------
@pytest.mark.parametrize("newton,gradient", [("on", "plain"), ("off", "corrected")])
def test_momentum_and_energy_conserved_for_random_field(newton, gradient):
    rng = np.random.default_rng(7)
    x = lattice(2, 0.1, 0.0, 0.2, jitter=0.25, seed=3)
    v = np.column_stack([rng.normal(scale=0.1, size=(len(x), 2)), np.zeros(len(x))])
    rho = RHO0 + rng.uniform(-5.0, 5.0, len(x))
    with Engine() as e:
        system(e, x, v, lx=0.1, lo=-0.01, hi=0.21, h=3 * DS, rho=rho, base=False, newton=newton,
               args=f"gradient {gradient}")
        s = state(e)
    f = s["f"]
    assert np.abs(f).max() > 0 and s["nu"].max() > 0
    np.testing.assert_allclose(f.sum(axis=0), 0.0, atol=1e-13 * np.abs(f).sum())
    # the work of the viscous forces goes into internal energy: sum f.v + sum de/dt = 0, and de >= 0 pairwise
    power = (f * s["v"]).sum()
    assert power < 0
    assert abs(power + s["de"].sum()) <= 1e-12 * abs(power)
    assert np.all(s["de"] >= 0)


# -- type pairs without pair_coeff ---------------------------------------------------------------------------
def test_pairs_without_coeff_take_no_part():
    """Type-2 atoms (random velocities) among the fluid: with pair_coeff 1 1 only (hybrid/overlay, or the style
    alone with pair_coeff 2 2 0) they get no nu_t and no force, and the fluid's forces are those without them;
    with 1 2 also set they matter. (The base style's forces are zero here: uniform rho0, viscosity 0.)"""
    rng = np.random.default_rng(11)
    xf = lattice(2, 0.1, 0.0, 0.2)
    vf = np.column_stack([GAMMA * xf[:, 1], np.zeros((len(xf), 2))])
    x2 = np.column_stack([rng.uniform(0, 0.1, 40), rng.uniform(0.02, 0.18, 40), np.zeros(40)])
    v2 = np.column_stack([rng.normal(scale=0.5, size=(40, 2)), np.zeros(40)])
    x, v = np.vstack([xf, x2]), np.vstack([vf, v2])
    types = [1] * len(xf) + [2] * len(x2)
    nf = len(xf)
    kw = dict(lx=0.1, lo=-0.01, hi=0.21, h=3 * DS, ntypes=2)
    with Engine() as e:
        system(e, xf, vf, pairs=("1 1",), **kw)
        alone = state(e)
    runs = {}
    for name, base, pairs in [("hybrid", True, ("1 1",)), ("alone", False, ("1 1", "2 2 0.0"))]:
        with Engine() as e:
            system(e, x, v, types=types, pairs=pairs, base=base, **kw)
            runs[name] = state(e)
    with Engine() as e:
        system(e, x, v, types=types, pairs=("1 1", "1 2"), **kw)
        mixed = state(e)
    scale = np.abs(alone["f"]).max()
    assert scale > 0
    for both in runs.values():
        assert np.all(both["f"][nf:] == 0.0) and np.all(both["nu"][nf:] == 0.0) and np.all(both["s"][nf:] == 0.0)
        np.testing.assert_allclose(both["f"][:nf], alone["f"], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(both["nu"][:nf], alone["nu"], rtol=1e-12)
    assert np.abs(mixed["f"][:nf] - alone["f"]).max() > 1e-3 * scale
    assert np.abs(mixed["f"][nf:]).max() > 0


def test_bad_arguments_are_errors():
    for args, match in [("kappa 0.41 axis z bed 0 depth 0.1", "axis z"), ("kappa 0.41 bed 0", "required"),
                        ("bed 0 depth -1", "depth"), ("bed 0 depth 0.1 gradient foo", "gradient")]:
        with Engine() as e:
            e.commands("""
dimension 2
units si
atom_style sph
boundary p f p
region box block 0 0.1 0 0.1 -0.005 0.005
create_box 1 box
""")
            with pytest.raises(Exception, match=match):
                e.command(f"pair_style sph/mixing_length {args}")


# -- (5) 1 vs 2 MPI ranks ----------------------------------------------------------------------------------
MPI_SCRIPT = r'''
import sys
sys.path.insert(0, {testdir!r})
import numpy as np
from lmpsed.engine import Engine, is_root
from test_sph_mixing_length import DS, lattice, system

out = sys.argv[1]
res = {{}}
rng = np.random.default_rng(5)
x = lattice(2, 0.2, -0.04, 0.24, jitter=0.2, seed=9)
v = np.column_stack([1.5 * x[:, 1] + rng.normal(scale=0.05, size=len(x)), rng.normal(scale=0.05, size=len(x)),
                     np.zeros(len(x))])
n = len(x)
for newton in ("on", "off"):
    for gradient in ("plain", "corrected"):
        e = Engine()
        system(e, x, v, lx=0.2, lo=-0.05, hi=0.25, h=3 * DS, newton=newton, procs="* 1 1", mu=1e-3, dt=1e-4,
               args=f"gradient {{gradient}}")
        key = f"{{newton}}_{{gradient}}"
        res[key + "_nlocal"] = np.array(e.comm.allgather(e.lmp.extract_global("nlocal")))
        res[key + "_f0"] = np.array(e.lmp.gather_atoms("f", 1, 3)).reshape(n, 3)
        res[key + "_de0"] = np.array(e.lmp.gather_atoms("desph", 1, 1))
        res[key + "_ml0"] = np.array(e.lmp.gather("f_ml", 1, 2)).reshape(n, 2)
        res[key + "_numax"] = np.array(e.lmp.extract_pair("nu_max"))
        e.command("run 100")
        res[key + "_x1"] = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(n, 3)
        res[key + "_ml1"] = np.array(e.lmp.gather("f_ml", 1, 2)).reshape(n, 2)
        e.close()
if is_root():
    np.savez(out, **res)
'''


def run_ranks(tmp_path, nprocs):
    script = tmp_path / "ml_mpi.py"
    script.write_text(MPI_SCRIPT.format(testdir=str(HERE)))
    out = tmp_path / f"ml{nprocs}.npz"
    cmd = [str(Path(sys.executable).parent / "mpirun"), "-np", str(nprocs), sys.executable, str(script), str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return dict(np.load(out))


@pytest.mark.mpi
def test_same_forces_on_1_and_2_ranks_newton_on_off(tmp_path):
    r1, r2 = run_ranks(tmp_path, 1), run_ranks(tmp_path, 2)
    ref = r1["on_plain_f0"]
    scale = np.abs(ref).max()
    assert scale > 0
    for grad in ("plain", "corrected"):
        key0 = f"on_{grad}"
        assert r1[key0 + "_ml0"][:, 0].max() > 0
        assert len(r2[key0 + "_nlocal"]) == 2 and r2[key0 + "_nlocal"].min() > 100
        for r in (r1, r2):
            for newton in ("on", "off"):
                k = f"{newton}_{grad}"
                np.testing.assert_allclose(r[k + "_f0"], r1[key0 + "_f0"], rtol=0, atol=1e-12 * scale)
                np.testing.assert_allclose(r[k + "_de0"], r1[key0 + "_de0"], rtol=0,
                                           atol=1e-12 * np.abs(r1[key0 + "_de0"]).max())
                np.testing.assert_allclose(r[k + "_ml0"], r1[key0 + "_ml0"], rtol=1e-12, atol=0)
                assert r[k + "_numax"] == pytest.approx(float(r1[key0 + "_numax"]), rel=1e-12)
                # 100 steps later (atoms crossing the processor and periodic boundaries)
                np.testing.assert_allclose(r[k + "_x1"], r1[key0 + "_x1"], rtol=0, atol=1e-11)
                np.testing.assert_allclose(r[k + "_ml1"], r1[key0 + "_ml1"], rtol=1e-8,
                                           atol=1e-10 * np.abs(r1[key0 + "_ml1"]).max())
