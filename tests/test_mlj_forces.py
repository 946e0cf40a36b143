"""Force and energy of pair mlj and fix wall/mlj against the closed forms of the thesis (4.116-4.131,
8.21-8.24) at several distances, and F = -dV/ddelta by central finite differences of LAMMPS' energies."""
import math

import numpy as np
import pytest

from _mlj_common import (atom_vec, engine, fix_scalar, fix_vector, fmt, header, kgrad_energy, kgrad_force,
                         rel, sphere_energy, sphere_force, wall_energy, wall_force)

RS = 0.05          # grain radius [m]
K = 2.0            # [N]
D0 = 0.015         # d_w0 [m]
DW = 0.045         # D_w [m]
DIR = np.array([0.48, -0.6, 0.64])   # unit vector: fluid particle relative to the grain centre


# ---------------------------------------------------------------------------------------------------------
# pair mlj: fluid point (radius 0) at distance delta from the surface of a grain
# ---------------------------------------------------------------------------------------------------------
def pair_system(k, d0, D, extra=""):
    e = engine()
    e.commands(header() + f"""
create_atoms 2 single 0 0 0
create_atoms 1 single 0.5 0 0
set atom 1 diameter {2 * RS}
set atom 2 diameter 0
set atom 1 mass 2.0
set atom 2 mass 1e-3
pair_style mlj
pair_coeff * * {k} {d0} {D} {extra}
compute pl all pair/local dist eng force
thermo_style custom step pe
""")
    return e


def place(e, delta):
    p = (RS + delta) * DIR
    e.command(f"set atom 2 x {fmt(p[0])} y {fmt(p[1])} z {fmt(p[2])}")
    e.command("run 0")
    f = atom_vec(e, "f")
    return e.thermo("pe"), f


@pytest.mark.parametrize("D", [DW, D0], ids=["general", "repulsive"])
def test_pair_force_energy_closed_form(D):
    e = pair_system(K, D0, D)
    for delta in [-0.02, 0.0, 0.004, 0.01, D0 - 1e-9, D0, 0.02, 0.03, 0.04, D - 1e-4, D, D + 0.01]:
        pe, f = place(e, delta)
        fref = sphere_force(delta, K, D0, D, RS)
        eref = sphere_energy(delta, K, D0, D, RS)
        # force on the fluid particle along DIR, grain gets the opposite (Newton's 3rd law)
        assert np.allclose(f[1], fref * DIR, rtol=1e-12, atol=1e-14 * K), (delta, f[1], fref)
        assert np.allclose(f[0], -f[1], rtol=0, atol=1e-16 * K)
        assert abs(pe - eref) <= 1e-12 * K * (D + RS) + 1e-12 * abs(eref), (delta, pe, eref)
    e.close()


def test_pair_thesis_checkpoints():
    """k is the force at r_ij = 0 (4.116); repulsive-only maximum of the potential (8.25)."""
    e = pair_system(K, D0, D0)
    pe, f = place(e, -RS + 1e-12)    # fluid particle at the grain centre: F = k
    assert rel(np.linalg.norm(f[1]), K) < 1e-9
    pe, f = place(e, 0.0)
    assert rel(pe, sphere_energy(0.0, K, D0, D0, RS)) < 1e-9
    # energy from the sphere centre to d_w0 is k (d_w0 + r_s) / 5 (8.25)
    pe_c, _ = place(e, -RS + 1e-12)
    assert rel(pe_c, K * (D0 + RS) / 5) < 1e-9
    e.close()


@pytest.mark.parametrize("D", [DW, D0], ids=["general", "repulsive"])
def test_pair_force_is_minus_energy_gradient(D):
    e = pair_system(K, D0, D)
    h = 1e-6
    for delta in [0.002, 0.008, 0.013, 0.017, 0.025, 0.04]:
        if delta + h >= D:
            continue
        _, f = place(e, delta)
        ep, _ = place(e, delta + h)
        em, _ = place(e, delta - h)
        fd = -(ep - em) / (2 * h)
        fn = float(f[1] @ DIR)
        assert abs(fd - fn) <= 1e-6 * K, (delta, fd, fn)
    e.close()


def test_pair_single_matches_compute():
    """compute pair/local (pair single()) gives the same energy and force as compute()."""
    e = pair_system(K, D0, DW)
    for delta in [0.005, 0.02]:
        pe, f = place(e, delta)
        arr = e.lmp.numpy.extract_compute("pl", 2, 2)
        dist, eng, fpair = arr[0]
        assert rel(dist, RS + delta) < 1e-12
        assert rel(eng, pe) < 1e-12
        assert rel(fpair, float(f[1] @ DIR)) < 1e-12    # pair/local "force" is |F| = fforce * r
    e.close()


def test_pair_only_named_types():
    """pair_coeff between fluid (1) and grain (2) only (hybrid/overlay with zero for the others)."""
    e = engine()
    e.commands(header(ntypes=2) + f"""
create_atoms 2 single 0 0 0
create_atoms 1 single {RS + 0.01} 0 0
create_atoms 1 single {RS + 0.015} 0 0
set atom 1 diameter {2 * RS}
set type 1 diameter 0
pair_style hybrid/overlay zero 0.1 mlj
pair_coeff * * zero
pair_coeff 1 2 mlj {K} {D0} {DW}
run 0
""")
    f = atom_vec(e, "f")
    f2 = sphere_force(0.01, K, D0, DW, RS)
    f3 = sphere_force(0.015, K, D0, DW, RS)
    assert np.allclose(f[1], [f2, 0, 0], rtol=1e-12, atol=0)
    assert np.allclose(f[2], [f3, 0, 0], rtol=1e-12, atol=0)
    assert np.allclose(f[0], [-f2 - f3, 0, 0], rtol=1e-12, atol=0)
    e.close()


# ---------------------------------------------------------------------------------------------------------
# fix wall/mlj on a plane: fluid particle at height delta above z = 0
# ---------------------------------------------------------------------------------------------------------
def wall_system(law):
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0.1 0.2 0.5
set atom 1 diameter 0
set atom 1 mass 1e-3
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law {law}
fix_modify w energy yes
thermo_style custom step pe f_w
""")
    return e


def wall_at(e, delta):
    e.command(f"set atom 1 z {fmt(delta)}")
    e.command("run 0")
    return fix_scalar(e, "w"), atom_vec(e, "f")[0]


@pytest.mark.parametrize("D", [DW, D0], ids=["general", "repulsive"])
def test_wall_mlj_force_energy_closed_form(D):
    e = wall_system(f"mlj {K} {D0} {D}")
    for delta in [1e-9, 0.003, 0.01, D0, 0.02, 0.035, D - 1e-5, D, D + 0.01]:
        ew, f = wall_at(e, delta)
        fref = wall_force(delta, K, D0, D)
        eref = wall_energy(delta, K, D0, D)
        assert np.allclose(f, [0, 0, fref], rtol=1e-12, atol=1e-14 * K), (delta, f, fref)
        assert abs(ew - eref) <= 1e-13 * K * D + 1e-12 * abs(eref), (delta, ew, eref)
        assert abs(e.thermo("pe") - ew) <= 1e-15 * K * D + 1e-12 * abs(ew)   # fix_modify energy yes
        # global vector: force on the wall, contacts
        assert abs(fix_vector(e, "w", 2) + fref) <= 1e-14 * K
        assert fix_vector(e, "w", 6) == (1.0 if delta < D else 0.0)
    e.close()


def test_wall_mlj_thesis_checkpoints():
    """k at the wall (4.118); maximum of the repulsive potential k d_w0 / 5 (4.122); at the equilibrium
    distance of (4.123) the force is F, with energy (4.124)."""
    e = wall_system(f"mlj {K} {D0} {D0}")
    ew, f = wall_at(e, 1e-15)
    assert rel(f[2], K) < 1e-12
    assert rel(ew, K * D0 / 5) < 1e-12
    F = 0.3 * K
    deq = D0 * (1 - (F / K) ** 0.25)
    ew, f = wall_at(e, deq)
    assert rel(f[2], F) < 1e-12
    # (4.124) is U(delta_eq) measured from the wall: V(0) - V(delta_eq)
    assert rel(K * D0 / 5 - ew, D0 / 5 * (K - F * (F / K) ** 0.25)) < 1e-12
    e.close()


@pytest.mark.parametrize("law", [f"mlj {K} {D0} {DW}", f"mlj {K} {D0} {D0}", "kgrad 1e-3 1000 1100 0.02 20"],
                         ids=["general", "repulsive", "kgrad"])
def test_wall_force_is_minus_energy_gradient(law):
    e = wall_system(law)
    h = 1e-7
    for delta in [0.002, 0.008, 0.0125, 0.014, 0.017, 0.025, 0.031, 0.037]:
        ew, f = wall_at(e, delta)
        if f[2] == 0.0:
            continue
        ep, _ = wall_at(e, delta + h)
        em, _ = wall_at(e, delta - h)
        fd = -(ep - em) / (2 * h)
        assert abs(fd - f[2]) <= 2e-6 * abs(f[2]) + 1e-9, (delta, fd, f[2])
    e.close()


def test_wall_kgrad_force_energy_closed_form():
    m_w, rho_f, rho_w, h, cs = 1e-3, 1005.0, 1200.0, 0.02, 20.0
    e = wall_system(f"kgrad {m_w} {rho_f} {rho_w} {h} {cs}")
    # all branches of (4.131): q <= 2/3, 2/3 < q <= 1, 1 < q < 2, q >= 2
    for q in [0.05, 0.3, 2 / 3, 0.8, 1.0, 1.3, 1.9, 2.0, 2.5]:
        delta = q * h
        ew, f = wall_at(e, delta)
        fref = kgrad_force(delta, m_w, rho_f, rho_w, h, cs)
        eref = kgrad_energy(delta, m_w, rho_f, rho_w, h, cs) if q < 2 else 0.0
        assert np.allclose(f, [0, 0, fref], rtol=1e-12, atol=0), (q, f, fref)
        assert abs(ew - eref) <= 1e-10 * abs(eref) + 1e-18, (q, ew, eref)
    e.close()


# ---------------------------------------------------------------------------------------------------------
# regions: the fix uses the region's own distance and normal
# ---------------------------------------------------------------------------------------------------------
def region_force(region_cmds, pos, law=f"mlj {K} {D0} {DW}"):
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single {pos[0]} {pos[1]} {pos[2]}
set atom 1 diameter 0
{region_cmds}
fix w all wall/mlj wall law {law}
run 0
""")
    f = atom_vec(e, "f")[0]
    n = fix_vector(e, "w", 6)
    e.close()
    return f, n


def test_wall_regions():
    fw = lambda d: wall_force(d, K, D0, DW)
    # inside a cylinder of radius 0.3 around z: 0.01 from the mantle, force towards the axis
    f, n = region_force("region wall cylinder z 0 0 0.3 -1 1", (0.29 * 0.6, 0.29 * 0.8, 0.0))
    assert np.allclose(f, [-0.6 * fw(0.01), -0.8 * fw(0.01), 0.0], rtol=1e-10, atol=1e-14) and n == 1
    # corner of a box: two walls, two contacts
    f, n = region_force("region wall block -0.5 0.5 -0.5 0.5 -0.5 0.5", (-0.49, 0.0, 0.48))
    assert np.allclose(f, [fw(0.01), 0.0, -fw(0.02)], rtol=1e-12, atol=1e-14) and n == 2
    # square pier (fluid outside a block, side out): 0.005 in front of its upstream face
    f, n = region_force("region wall block -0.1 0.1 -0.1 0.1 -1 1 side out", (-0.105, 0.0, 0.0))
    assert np.allclose(f, [-fw(0.005), 0.0, 0.0], rtol=1e-12, atol=1e-14) and n == 1
    # inclined plane (ramp) with normal (-sin a, 0, cos a)
    a = math.radians(20)
    f, n = region_force(f"region wall plane 0 0 0 {-math.sin(a)} 0 {math.cos(a)}",
                        (-0.012 * math.sin(a), 0.0, 0.012 * math.cos(a)))
    assert np.allclose(f, fw(0.012) * np.array([-math.sin(a), 0, math.cos(a)]), rtol=1e-10, atol=1e-14)
    # a bed with a weir: union of a plane and a block standing on it, fluid above the bed upstream
    f, n = region_force("region b1 plane 0 0 0 0 0 1 side in\nregion b2 block 0.2 0.3 -1 1 -1 0.1 side out\n"
                        "region wall intersect 2 b1 b2", (0.19, 0.0, 0.03))
    assert np.allclose(f, [-fw(0.01), 0.0, fw(0.03)], rtol=1e-12, atol=1e-14) and n == 2
    # prism (a wedge): fluid above its sloped face
    f, n = region_force("region wall prism -1 1 -1 1 -1 0 1 0 0 side out", (0.0, 0.0, 0.01))
    assert f[2] > 0 and n >= 1


def test_wall_outside_region_is_an_error():
    from lmpsed.engine import LammpsError

    e = engine()
    e.commands(header(ntypes=1) + """
create_atoms 1 single 0 0 -0.01
set atom 1 diameter 0
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj 1 0.01 0.01
""")
    with pytest.raises(LammpsError, match="outside"):
        e.command("run 0")
    e.close()
    e = engine()
    e.commands(header(ntypes=1) + """
create_atoms 1 single 0 0 -0.01
set atom 1 diameter 0
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj 1 0.01 0.01 outside ignore
run 0
""")
    assert fix_vector(e, "w", 7) == 1.0 and np.all(atom_vec(e, "f") == 0.0)
    e.close()


# ---------------------------------------------------------------------------------------------------------
# virial
# ---------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("newton", ["on", "off"])
def test_pair_virial(newton):
    """Pressure tensor of the pair = sum of del_a F_b / V (F incl. friction and damping), both through
    F dot r (newton on) and pairwise tallies (newton off)."""
    e = engine()
    p = (RS + 0.01) * DIR
    e.commands(header(newton=newton) + f"""
create_atoms 2 single 0 0 0
create_atoms 1 single {p[0]} {p[1]} {p[2]}
set atom 1 diameter {2 * RS}
set atom 2 diameter 0
set atom 1 omega 3 -1 2
set atom 2 vx 0.2 vy 0.1 vz -0.3
pair_style mlj
pair_coeff * * {K} {D0} {DW} friction 0.5 10 damping 0.2
compute pv all pressure NULL pair
thermo_style custom step c_pv[*]
run 0
""")
    pv = np.array(e.lmp.numpy.extract_compute("pv", 0, 1))
    f = atom_vec(e, "f")[1]
    e.close()
    V = 8.0
    ref = np.array([p[0] * f[0], p[1] * f[1], p[2] * f[2], p[0] * f[1], p[0] * f[2], p[1] * f[2]]) / V
    assert np.allclose(pv, ref, rtol=1e-12, atol=1e-16)


def test_wall_virial():
    e = engine()
    e.commands(header(ntypes=1) + f"""
create_atoms 1 single 0.1 0.2 0.01
set atom 1 diameter 0
set atom 1 vx 0.3
region bed plane 0 0 0 0 0 1
fix w all wall/mlj bed law mlj {K} {D0} {DW} friction 0.5 10
fix_modify w virial yes
compute pv all pressure NULL fix
thermo_style custom step c_pv[*]
run 0
""")
    pv = np.array(e.lmp.numpy.extract_compute("pv", 0, 1))
    f = atom_vec(e, "f")[0]
    e.close()
    d = np.array([0.0, 0.0, 0.01])            # from the wall point to the particle
    ref = np.array([d[0] * f[0], d[1] * f[1], d[2] * f[2], d[0] * f[1], d[0] * f[2], d[1] * f[2]]) / 8.0
    assert f[0] < 0 and np.allclose(pv, ref, rtol=1e-12, atol=1e-16)


def test_wall_acts_on_its_group_only():
    e = engine()
    e.commands(header(ntypes=2) + f"""
create_atoms 1 single 0 0 0.01
create_atoms 2 single 0.5 0 0.01
set atom 1 diameter 0
set atom 2 diameter 0
group fluid type 1
region bed plane 0 0 0 0 0 1
fix w fluid wall/mlj bed law mlj {K} {D0} {DW}
run 0
""")
    f = atom_vec(e, "f")
    e.close()
    assert np.allclose(f[0], [0, 0, wall_force(0.01, K, D0, DW)], rtol=1e-12, atol=0)
    assert np.all(f[1] == 0.0)
