"""compute sph/probe (Shepard interpolation of SPH particles onto probe points): a linear velocity field on a
periodic 2D and 3D lattice, rho and Tait p, the kernel sum S_p, points outside the water, periodic images,
random particles against a brute-force NumPy sum (line, grid, file; groups and per-type masses), the grid's
row order, fix ave/time, bad input, and 1-vs-2-rank agreement."""
import ctypes

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY

from lmpsed.engine import Engine, LammpsError
from test_sph_common import RHO0, lucy_w, tait_p
from conftest import run_script_on_ranks

C0 = 20.0
DS = 0.01
H = 3.0 * DS
A, B = 0.3, 2.0          # vx = A + B * (height)


def probe_array(e, cid="pr"):
    return np.array(e.lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY), dtype=float)


def periodic_lattice(e, dim, L, rho, height="y"):
    """Square (2D) / simple cubic (3D) lattice of spacing DS filling a periodic box [0, L]^dim, atoms at
    (i + 1/2) DS, mass rho0 DS^dim, density rho, velocity (A + B * height, 0.1, 0[, 0.05])."""
    zhi = L if dim == 3 else DS / 2
    zlo = 0.0 if dim == 3 else -DS / 2
    lat = "sc" if dim == 3 else "sq"
    org = "0.5 0.5 0.5" if dim == 3 else "0.5 0.5 0.0"
    vz = "0.05" if dim == 3 else "0.0"
    e.commands(f"""
dimension {dim}
units si
atom_style sph
atom_modify map array
boundary p p p
region box block 0 {L} 0 {L} {zlo} {zhi}
create_box 1 box
lattice {lat} {DS} origin {org}
create_atoms 1 box
mass 1 {RHO0 * DS**dim}
set group all sph/rho {rho}
variable vx atom {A}+{B}*{height}
velocity all set v_vx 0.1 {vz} units box
""")


def reference(x, vol, f, pts, h, box, dim):
    """Brute-force Shepard sums with the minimum image in the periodic directions (box[d] = period or None).
    Returns the array columns 4-10: vx vy vz rho p S count."""
    out = np.zeros((len(pts), 7))
    for p, xp in enumerate(pts):
        d = xp[None, :dim] - x[:, :dim]
        for k in range(dim):
            if box[k]:
                d[:, k] -= box[k] * np.round(d[:, k] / box[k])
        r = np.sqrt((d**2).sum(axis=1))
        inside = r < h
        vw = vol * lucy_w(r, h, dim) * inside
        s = vw.sum()
        out[p, 5] = s
        out[p, 6] = inside.sum()
        if s > 0:
            out[p, :5] = (vw[:, None] * f).sum(axis=0) / s
    return out


# -- the linear field on a periodic lattice ------------------------------------------------------------
def test_linear_field_2d_periodic_lattice():
    L, rho1 = 0.2, 1003.0
    xl = 0.0123                    # the line's x: anywhere, the field does not depend on x
    with Engine() as e:
        periodic_lattice(e, 2, L, rho1)
        e.command(f"compute pr all sph/probe {H} {RHO0} {C0} points line {xl} 0 0 {xl} {L} 0 81")
        e.command("run 0")
        a = probe_array(e)
    assert a.shape == (81, 10)
    y = a[:, 1]
    np.testing.assert_allclose(y, np.linspace(0, L, 81), rtol=0, atol=1e-15)
    assert np.all(a[:, 0] == xl) and np.all(a[:, 2] == 0.0)
    # constants are exact (Shepard): rho, p, vy
    np.testing.assert_allclose(a[:, 6], rho1, rtol=1e-14)
    np.testing.assert_allclose(a[:, 7], tait_p(rho1, C0), rtol=1e-12)
    np.testing.assert_allclose(a[:, 4], 0.1, rtol=1e-14)
    assert np.all(a[:, 5] == 0.0)
    # the linear vx: exact (round-off) where the lattice is symmetric about y_p, i.e. y_p on a lattice row or
    # midway between two (every 2nd point, spacing DS/2), at least H from the periodic jump of the field
    sym = (np.arange(81) % 2 == 0) & (y >= H - 1e-12) & (y <= L - H + 1e-12)
    assert sym.sum() == 29
    np.testing.assert_allclose(a[sym, 3], A + B * y[sym], rtol=0, atol=1e-13)
    # elsewhere (quarter offsets) the discrete first moment of the kernel does not vanish: a small error
    # but is tiny: the profile is that of a point displaced by 1.84e-4 ds towards the nearest row (measured);
    # the whole column agrees with a brute-force sum to round-off below
    asym = ~sym & (y > H) & (y < L - H)
    err = np.abs(a[asym, 3] - (A + B * y[asym])) / B
    assert 1e-4 * DS < err.max() < 2e-4 * DS and np.ptp(err) < 1e-12
    # on the periodic boundary the field jumps from A + B L to A: symmetric pairs of rows average to A + B L/2
    np.testing.assert_allclose(a[[0, -1], 3], A + B * L / 2, rtol=0, atol=1e-13)
    # S_p is the kernel sum of the lattice, (rho0/rho1) sum_j ds^2 W: the same on every lattice row and
    # every mid-row, slightly different between them and at quarter offsets
    xs = (np.arange(20) + 0.5) * DS
    X, Y = np.meshgrid(xs, xs)
    lat = np.column_stack([X.ravel(), Y.ravel()])
    f = np.zeros((len(lat), 5))
    ref = reference(lat, RHO0 * DS**2 / rho1, f, a[:, :3], H, (L, L), 2)
    np.testing.assert_allclose(a[:, 8], ref[:, 5], rtol=1e-13)
    np.testing.assert_array_equal(a[:, 9], ref[:, 6])
    s = a[:, 8] * rho1 / RHO0
    SROW, SMID = 1.0010425, 0.9986716      # measured, x = 0.0123, y on a row / midway between two rows
    rows = np.arange(81) % 4 == 2
    mids = np.arange(81) % 4 == 0
    np.testing.assert_allclose(s[rows], SROW, rtol=1e-7)
    np.testing.assert_allclose(s[mids], SMID, rtol=1e-7)
    assert np.all(np.abs(s - 1.0) < 2e-3)
    # the vx of the whole line against the brute force (the field as LAMMPS holds it)
    vx = A + B * lat[:, 1]
    f[:, 0] = vx
    ref = reference(lat, RHO0 * DS**2 / rho1, f, a[:, :3], H, (L, L), 2)
    np.testing.assert_allclose(a[:, 3], ref[:, 0], rtol=0, atol=1e-13)
    assert a[:, 9].min() >= 24 and a[:, 9].max() <= 30


def test_linear_field_3d_periodic_lattice():
    L, rho1 = 0.1, 998.0
    with Engine() as e:
        periodic_lattice(e, 3, L, rho1, height="z")
        e.command(f"compute pr all sph/probe {H} {RHO0} {C0} points line 0.0313 0.0471 0 0.0313 0.0471 {L} 21")
        e.command("run 0")
        a = probe_array(e)
    z = a[:, 2]
    np.testing.assert_allclose(a[:, 6], rho1, rtol=1e-14)
    np.testing.assert_allclose(a[:, 7], tait_p(rho1, C0), rtol=1e-12)
    np.testing.assert_allclose(a[:, 4], 0.1, rtol=1e-14)
    np.testing.assert_allclose(a[:, 5], 0.05, rtol=1e-14)
    sym = (np.arange(21) % 1 == 0) & (z >= H - 1e-12) & (z <= L - H + 1e-12)   # spacing ds/2: all symmetric
    np.testing.assert_allclose(a[sym, 3], A + B * z[sym], rtol=0, atol=1e-13)
    np.testing.assert_allclose(a[[0, -1], 3], A + B * L / 2, rtol=0, atol=1e-13)
    # kernel sum of the simple cubic lattice at a generic (x, y) off the lattice sites
    s = a[:, 8] * rho1 / RHO0
    assert np.all(np.abs(s - 1.0) < 5e-3)
    xs = (np.arange(10) + 0.5) * DS
    lat = np.stack(np.meshgrid(xs, xs, xs, indexing="ij"), axis=-1).reshape(-1, 3)
    ref = reference(lat, RHO0 * DS**3 / rho1, np.zeros((len(lat), 5)), a[:, :3], H, (L, L, L), 3)
    np.testing.assert_allclose(a[:, 8], ref[:, 5], rtol=1e-13)
    np.testing.assert_array_equal(a[:, 9], ref[:, 6])


def water_below_surface(e, velocity, computes):
    """2D water lattice y < 0.1 (DS) in a box open at the top (0.3 m high), the given velocity and probe lines."""
    e.commands(f"""
dimension 2
units si
atom_style sph
atom_modify map array
boundary p f p
region box block 0 0.2 0 0.3 {-DS / 2} {DS / 2}
create_box 1 box
lattice sq {DS} origin 0.5 0.5 0.0
region water block 0 0.2 0 0.1 INF INF units box
create_atoms 1 region water
mass 1 {RHO0 * DS**2}
set group all sph/rho {RHO0}
{velocity}
{computes}
run 0
""")


def test_outside_and_surface():
    """Water y < 0.1 in a box open at the top: S_p ~ 1/2 at the surface, 0 (count 0, columns 4-8 = 0) more
    than H above it."""
    with Engine() as e:
        water_below_surface(e, "velocity all set 0.5 0 0 units box",
                            f"compute pr all sph/probe {H} {RHO0} {C0} points line 0.1 0.05 0 0.1 0.2 0 16")
        a = probe_array(e)
    y = a[:, 1]
    np.testing.assert_allclose(y, np.linspace(0.05, 0.2, 16), atol=1e-15)
    assert abs(a[0, 8] - 0.9980326) < 1e-7 and a[0, 9] == 32        # measured, (0.1, 0.05): between 4 sites
    S = a[:, 8]
    print("S_p at y = 0.05 .. 0.2:", np.round(S, 5).tolist())
    inside = S > 0
    np.testing.assert_allclose(a[inside, 3], 0.5, rtol=1e-14)      # a constant: exact wherever S > 0
    np.testing.assert_allclose(a[inside, 6], RHO0, rtol=1e-14)
    assert 0.45 < S[5] < 0.55                                       # y = 0.1: the surface (top row 0.095)
    assert np.all(np.diff(S[3:8]) < 0) and 0 < S[7] < 0.01          # fades out to H above the top row
    for k in range(8, 16):                                          # more than H above the water
        assert S[k] == 0.0 and a[k, 9] == 0.0
        assert np.all(a[k, 3:8] == 0.0)


def test_linear_correction_exact_at_a_free_surface():
    """``correct linear``: vx = A + B y in water below a free surface (y < 0.1, open top) is reproduced to
    round-off at every point with enough particles (d + 2 and a regular moment matrix), up to the surface and
    beyond it while particles are within H, where Shepard's mean is biased towards the water below (one-sided
    kernel); constants stay exact."""
    with Engine() as e:
        water_below_surface(e, f"variable vx atom {A}+{B}*y\nvelocity all set v_vx 0.1 0 units box",
                            f"compute lin all sph/probe {H} {RHO0} {C0} points line 0.1 0.05 0 0.1 0.2 0 16 "
                            "correct linear\n"
                            f"compute shep all sph/probe {H} {RHO0} {C0} points line 0.1 0.05 0 0.1 0.2 0 16")
        lin, shep = probe_array(e, "lin"), probe_array(e, "shep")
    y = lin[:, 1]
    exact = A + B * y
    # fitted: from y = 0.05 through the surface at 0.1 to 0.11 (two rows within H); at 0.12 only the top row is
    # within H (the moment matrix is singular): Shepard's value is kept there
    fitted = y <= 0.11 + 1e-12
    np.testing.assert_allclose(lin[fitted, 3], exact[fitted], rtol=1e-12)
    np.testing.assert_allclose(lin[fitted, 4], 0.1, rtol=1e-12)
    np.testing.assert_array_equal(lin[~fitted, 3:8], shep[~fitted, 3:8])
    # Shepard at the surface: biased low by the one-sided kernel
    assert abs(shep[5, 3] - exact[5]) > 1e-3
    np.testing.assert_array_equal(lin[:, 8], shep[:, 8])        # the same kernel sum and count columns
    np.testing.assert_array_equal(lin[:, 9], shep[:, 9])


# -- random particles against the brute force ---------------------------------------------------------
def random_system(e, dim, n, seed, L=(0.2, 0.15, 0.12), boundary="p p p"):
    rng = np.random.default_rng(seed)
    lo = np.zeros(3)
    hi = np.array(L if dim == 3 else (L[0], L[1], 0.0))
    x = rng.uniform(lo, hi, size=(n, 3))
    if dim == 2:
        x[:, 2] = 0.0
    v = rng.normal(size=(n, 3))
    if dim == 2:
        v[:, 2] = 0.0
    rho = rng.uniform(980.0, 1020.0, n)
    types = rng.integers(1, 4, n)
    zlo, zhi = (0.0, L[2]) if dim == 3 else (-0.005, 0.005)
    e.commands(f"""
dimension {dim}
units si
atom_style sph
atom_modify map array
boundary {boundary}
region box block 0 {L[0]} 0 {L[1]} {zlo} {zhi}
create_box 3 box
mass 1 0.12
mass 2 0.08
mass 3 5.0
""")
    e.lmp.create_atoms(n, list(range(1, n + 1)), types.tolist(), x.ravel().tolist(), v.ravel().tolist())
    e.lmp.scatter_atoms("rho", 1, 1, (ctypes.c_double * n)(*rho))
    e.command("group fluid type 1 2")        # type 3 (heavy) is left out of the probe
    masses = np.array([0.0, 0.12, 0.08, 5.0])
    keep = types < 3
    f = np.column_stack([v, rho, tait_p(rho, C0)])
    return x[keep], (masses[types] / rho)[keep], f[keep]


def check_against_reference(dim, spec, npts_expected, boundary="p p p", n=600, seed=7):
    L = (0.2, 0.15, 0.12)
    with Engine() as e:
        x, vol, f = random_system(e, dim, n, seed, L=L, boundary=boundary)
        e.command(f"compute pr fluid sph/probe {H} {RHO0} {C0} points {spec}")
        e.command("run 0")
        a = probe_array(e)
    assert a.shape == (npts_expected, 10)
    per = [L[k] if boundary.split()[k] == "p" else None for k in range(3)]
    ref = reference(x, vol, f, a[:, :3], H, per, dim)
    assert ref[:, 6].max() > 5 and (ref[:, 5] > 0).sum() > npts_expected // 2
    np.testing.assert_allclose(a[:, 8], ref[:, 5], rtol=1e-12, atol=1e-14)
    np.testing.assert_array_equal(a[:, 9], ref[:, 6])
    scale = np.abs(ref[:, :5]).max(axis=0)
    np.testing.assert_allclose(a[:, 3:8], ref[:, :5], rtol=0, atol=1e-12 * scale.max())
    return a, ref


def test_random_2d_line_grid_file(tmp_path):
    # an oblique line crossing both periodic boundaries and leaving the box
    check_against_reference(2, "line -0.02 -0.01 0 0.23 0.16 0 57", 57)
    # a grid over the whole box and beyond its edges (periodic images on all sides)
    check_against_reference(2, "grid -0.01 -0.005 0 0.205 0.152 0 23 17 1", 23 * 17)
    # the same with non-periodic y
    check_against_reference(2, "grid -0.01 -0.005 0 0.205 0.152 0 23 17 1", 23 * 17, boundary="p f p")
    # points from a file (comments and blank lines allowed)
    rng = np.random.default_rng(3)
    pts = rng.uniform([-0.01, -0.01, 0], [0.21, 0.16, 0], size=(200, 3))
    path = tmp_path / "pts.txt"
    path.write_text("# x y z\n\n" + "\n".join(f"{float(p[0])!r} {float(p[1])!r} 0.0  # point" for p in pts) + "\n")
    a, _ = check_against_reference(2, f"file {path}", 200)
    np.testing.assert_array_equal(a[:, :2], pts[:, :2])


def test_random_3d_line_grid_file(tmp_path):
    check_against_reference(3, "line -0.01 0.02 -0.01 0.21 0.13 0.125 41", 41)
    check_against_reference(3, "grid -0.01 -0.01 0.0 0.2 0.15 0.12 9 7 6", 9 * 7 * 6)
    check_against_reference(3, "grid 0.0 0.0 -0.01 0.2 0.15 0.125 9 7 6", 9 * 7 * 6, boundary="p p f")
    rng = np.random.default_rng(4)
    pts = rng.uniform([-0.01, -0.01, -0.01], [0.21, 0.16, 0.13], size=(150, 3))
    path = tmp_path / "pts3.txt"
    path.write_text("\n".join(" ".join(repr(float(c)) for c in p) for p in pts) + "\n")
    a, _ = check_against_reference(3, f"file {path}", 150)
    np.testing.assert_array_equal(a[:, :3], pts)


def test_grid_row_order():
    """Rows in the order x fastest, then y, then z; grid points include both corners."""
    with Engine() as e:
        random_system(e, 3, 50, 1)
        e.command(f"compute pr all sph/probe {H} {RHO0} {C0} points grid 0.01 0.02 0.03 0.04 0.08 0.05 4 3 2")
        e.command("run 0")
        a = probe_array(e)
    assert a.shape == (24, 10)
    xs, ys, zs = np.linspace(0.01, 0.04, 4), np.linspace(0.02, 0.08, 3), np.linspace(0.03, 0.05, 2)
    for row in range(24):
        i, j, k = row % 4, (row // 4) % 3, row // 12
        np.testing.assert_allclose(a[row, :3], [xs[i], ys[j], zs[k]], rtol=0, atol=1e-15)


def test_ave_time_profile(tmp_path):
    """fix ave/time N n M c_ID[*] mode vector: one block of rows per output, equal to the compute for a
    still lattice."""
    out = tmp_path / "profile.dat"
    with Engine() as e:
        periodic_lattice(e, 2, 0.2, RHO0)
        e.commands(f"""
pair_style sph/taitwater
pair_coeff * * {RHO0} {C0} 0.1 {H}
fix int all sph
timestep 1e-5
compute pr all sph/probe {H} {RHO0} {C0} points line 0.05 0.0 0 0.05 0.2 0 21
fix prof all ave/time 5 4 20 c_pr[*] mode vector file {out}
run 40
""")
        a = probe_array(e)
    lines = [ln.split() for ln in out.read_text().splitlines() if not ln.startswith("#")]
    heads = [ln for ln in lines if len(ln) == 2]
    rows = np.array([ln for ln in lines if len(ln) == 11], dtype=float)
    assert [int(h[0]) for h in heads] == [20, 40] and all(int(h[1]) == 21 for h in heads)
    assert rows.shape == (42, 11)
    last = rows[21:, 1:]
    np.testing.assert_allclose(last[:, :3], a[:, :3], rtol=0, atol=1e-15)
    # the lattice in uniform shear flow drifts little in 40 steps: the averages are near the final values
    np.testing.assert_allclose(last[:, 3], a[:, 3], rtol=0, atol=1e-3)
    np.testing.assert_allclose(last[:, 8], a[:, 8], rtol=1e-3)


def test_bad_input():
    with Engine() as e:
        assert "compute sph/probe" in e.plugin_styles()
        periodic_lattice(e, 2, 0.2, RHO0)
        for bad in ("sph/probe 0.03 1000 20 points line 0 0 0 1 1 0",
                    "sph/probe 0.03 1000 20 points grid 0 0 0 1 1 0 2 2",
                    "sph/probe -0.03 1000 20 points line 0 0 0 1 1 0 5",
                    "sph/probe 0.03 1000 20 points file /nonexistent/pts.txt",
                    "sph/probe 0.03 1000 20 line 0 0 0 1 1 0 5",
                    "sph/probe 0.03 1000 20 points grid 0 0 0 1 1 0 2 2 2"):      # nz = 2 in 2D
            with pytest.raises(LammpsError):
                e.command(f"compute bad all {bad}")
        with pytest.raises(LammpsError, match="cannot open points file"):
            e.command("compute bad all sph/probe 0.03 1000 20 points file /nonexistent/pts.txt")


# -- 1 vs 2 ranks -----------------------------------------------------------------------------------------
MPI_SCRIPT = r'''
import sys
sys.path.insert(0, {testdir!r})
import numpy as np
from lmpsed.engine import Engine, rank
import test_sph_probe as t
out = sys.argv[1]
res = {{}}
for dim in (2, 3):
    e = Engine()
    e.command("processors * 1 1")
    t.random_system(e, dim, 800, 11)
    e.command(f"compute pl fluid sph/probe {{t.H}} {{t.RHO0}} {{t.C0}} points line -0.01 0.0 0.0 0.21 0.15 0.06 61")
    e.command(f"compute pg fluid sph/probe {{t.H}} {{t.RHO0}} {{t.C0}} points grid -0.01 -0.01 0 0.21 0.16 "
              + ("0 25 18 1" if dim == 2 else "0.12 12 9 7"))
    pts = np.random.default_rng(5).uniform(-0.01, 0.16, size=(80, 3))
    path = out + f".pts{{dim}}.txt"
    if rank() == 0:
        np.savetxt(path, pts, fmt="%.17g")
    e.comm.Barrier()
    e.command(f"compute pf fluid sph/probe {{t.H}} {{t.RHO0}} {{t.C0}} points file {{path}}")
    e.command("run 0")
    res[f"file{{dim}}"] = t.probe_array(e, "pf")
    res[f"line{{dim}}"] = t.probe_array(e, "pl")
    res[f"grid{{dim}}"] = t.probe_array(e, "pg")
    res[f"nlocal{{dim}}"] = np.array(e.comm.allgather(e.lmp.extract_global("nlocal")))
    e.close()
if rank() == 0:
    np.savez(out, **res)
'''


def run_ranks(tmp_path, nprocs):
    return run_script_on_ranks(tmp_path, MPI_SCRIPT, "probe", nprocs, timeout=120)


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    r1 = run_ranks(tmp_path, 1)
    r2 = run_ranks(tmp_path, 2)
    for dim in (2, 3):
        assert len(r2[f"nlocal{dim}"]) == 2 and r2[f"nlocal{dim}"].min() > 200
        for key in (f"line{dim}", f"grid{dim}", f"file{dim}"):
            a1, a2 = r1[key], r2[key]
            assert a1.shape == a2.shape and (a1[:, 8] > 0).sum() > len(a1) // 2
            np.testing.assert_array_equal(a2[:, :3], a1[:, :3])
            np.testing.assert_array_equal(a2[:, 9], a1[:, 9])
            for c in range(3, 9):                   # each column to 1e-12 of its largest value
                scale = np.abs(a1[:, c]).max()
                np.testing.assert_allclose(a2[:, c], a1[:, c], rtol=0, atol=1e-12 * scale)
