"""pair sph/noslip with fix sph/moving ... noslip viscous: the no-slip velocity of a moving wall in the viscous
term only (Adami, Hu & Adams 2012). On a few particles: the forces equal those of the mirrored velocity put into
vest itself (mode "full"), the continuity equation equals that of the free-slip wall, the overlay's force by
the Monaghan and the Morris formulas by hand, and momentum is exchanged pairwise."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import RHO0, by_id, lucy_dwdr, lucy_w

H, C0, ALPHA, MU = 0.03, 10.0, 0.2, 0.05
G = (0.0, -9.81, 0.0)
FLUID_POS = [(0.0, 0.012), (0.01, 0.01), (-0.008, 0.015), (0.003, 0.021)]
FLUID_RHO = [1001.0, 1003.0, 999.0, 1002.0]
FLUID_VEL = [(0.1, 0.0), (0.2, 0.05), (-0.1, 0.02), (0.05, -0.3)]
WALL_POS = [(0.001, 0.0), (0.011, -0.002)]
WALL_VEL = (0.3, -0.2)


def _few(e, mode, viscosity="artificial"):
    """mode: None (free slip), "full" (mirrored velocity in vest) or "viscous" (pair sph/noslip)."""
    e.commands("""
dimension 2
units si
atom_style sph
atom_modify map array
boundary f f p
region box block -1 1 -1 1 -0.01 0.01
create_box 2 box
mass * 0.1
comm_modify vel yes
""")
    for p in FLUID_POS:
        e.command(f"create_atoms 1 single {p[0]!r} {p[1]!r} 0.0")
    for p in WALL_POS:
        e.command(f"create_atoms 2 single {p[0]!r} {p[1]!r} 0.0")
    for k, r in enumerate(FLUID_RHO + [1000.0] * len(WALL_POS)):
        e.command(f"set atom {k + 1} sph/rho {r!r}")
    for k, v in enumerate(FLUID_VEL):
        e.command(f"set atom {k + 1} vx {v[0]!r} vy {v[1]!r}")
    base = (f"sph/taitwater {RHO0} {C0} {ALPHA} {H}" if viscosity == "artificial"
            else f"sph/taitwater/morris {RHO0} {C0} {MU} {H}")
    if mode == "viscous":
        coef = f"{ALPHA} {C0} {H}" if viscosity == "artificial" else f"{MU} {H}"
        e.commands(f"""
pair_style hybrid/overlay {base.split()[0]} sph/noslip b {viscosity}
pair_coeff * * {base}
pair_coeff 1 2 sph/noslip {coef}
""")
    else:
        e.commands(f"""
pair_style {base.split()[0]}
pair_coeff * * {' '.join(base.split()[1:])}
""")
    keyword = {None: "", "full": " noslip", "viscous": " noslip viscous"}[mode]
    e.commands(f"""
group fluid type 1
group wall type 2
velocity wall set {WALL_VEL[0]!r} {WALL_VEL[1]!r} 0.0
neigh_modify exclude type 2 2
fix mv wall move linear {WALL_VEL[0]!r} {WALL_VEL[1]!r} 0.0
fix sf fluid sph
fix b wall sph/moving extrapolate fluid {RHO0} {C0} {H} {G[0]} {G[1]} {G[2]}{keyword}
timestep 1e-5
run 0
""")
    return by_id(e, "f")[:, :2].copy(), by_id(e, "drho").copy(), by_id(e, "vest")[:, :2].copy()


def _mirrored(k):
    """2 v_w - sum v_f W / sum W over the fluid within H of wall particle k (fix sph/moving)."""
    pf = np.array(FLUID_POS)
    w = lucy_w(np.linalg.norm(pf - np.array(WALL_POS[k]), axis=1), H)
    return 2 * np.array(WALL_VEL) - (np.array(FLUID_VEL) * w[:, None]).sum(axis=0) / w.sum()


@pytest.mark.parametrize("viscosity", ["artificial", "morris"])
def test_viscous_noslip_is_full_noslip_in_forces_and_free_slip_in_continuity(viscosity):
    results = {}
    for mode in (None, "full", "viscous"):
        with Engine() as e:
            results[mode] = _few(e, mode, viscosity)
    f_free, drho_free, vest_free = results[None]
    f_full, drho_full, vest_full = results["full"]
    f_visc, drho_visc, vest_visc = results["viscous"]
    nf = len(FLUID_POS)
    # the wall's vest: the body's velocity (free slip, viscous) or the mirrored one (full)
    np.testing.assert_allclose(vest_visc[nf:], [WALL_VEL] * len(WALL_POS), rtol=1e-14)
    np.testing.assert_allclose(vest_full[nf:], [_mirrored(k) for k in range(len(WALL_POS))], rtol=1e-12)
    # forces: the mirrored velocity in the viscous term, as the full mode; and the full mode differs from
    # free slip (the test would not notice a missing overlay otherwise)
    np.testing.assert_allclose(f_visc, f_full, rtol=1e-10, atol=1e-12 * np.abs(f_full).max())
    assert np.abs(f_full[:nf] - f_free[:nf]).max() > 1e-3 * np.abs(f_free[:nf]).max()
    # continuity: the fluid sees the wall's own velocity, as with a free-slip wall
    np.testing.assert_array_equal(drho_visc[:nf], drho_free[:nf])
    assert np.abs(drho_full[:nf] - drho_free[:nf]).max() > 0
    # momentum: the overlay's forces on fluid and wall sum to zero
    d = f_visc - f_free
    np.testing.assert_allclose(d.sum(axis=0), 0.0, atol=1e-12 * np.abs(d).max())


def test_overlay_force_by_hand_monaghan():
    """f_f = -m_f m_w [Pi(v_f - v~_w) - Pi(v_f - v_w)] (1/r dW/dr) r_fw, Pi = -alpha 2 c0 mu / (rho_f + rho_w)
    for approaching pairs, mu = h (v . r) / (r^2 + 0.01 h^2) (sph/taitwater's form; h = support)."""
    with Engine() as e:
        f_free = _few(e, None)[0]
    with Engine() as e:
        f_visc = _few(e, "viscous")[0]
        rho = by_id(e, "rho")
    m = 0.1
    expect = np.zeros((len(FLUID_POS), 2))
    for i, (xf, vf) in enumerate(zip(FLUID_POS, FLUID_VEL)):
        for k, xw in enumerate(WALL_POS):
            r = np.array(xf) - np.array(xw)
            rsq = r @ r
            if rsq >= H * H:
                continue
            wfd = lucy_dwdr(np.sqrt(rsq), H) / np.sqrt(rsq)

            def pi(dv):
                vr = r @ dv
                if vr >= 0:
                    return 0.0
                return -ALPHA * 2 * C0 * (H * vr / (rsq + 0.01 * H * H)) / (rho[i] + rho[len(FLUID_POS) + k])
            expect[i] += -m * m * (pi(np.array(vf) - _mirrored(k)) - pi(np.array(vf) - np.array(WALL_VEL))) * wfd * r
    assert np.abs(expect).max() > 0
    np.testing.assert_allclose((f_visc - f_free)[:len(FLUID_POS)], expect, rtol=1e-9, atol=1e-14)


def test_overlay_force_by_hand_morris():
    """f_f = 2 mu m_f m_w / (rho_f rho_w) (1/r dW/dr) (v_w - v~_w) (sph/taitwater/morris's form)."""
    with Engine() as e:
        f_free = _few(e, None, "morris")[0]
    with Engine() as e:
        f_visc = _few(e, "viscous", "morris")[0]
        rho = by_id(e, "rho")
    m = 0.1
    nf = len(FLUID_POS)
    expect = np.zeros((nf, 2))
    for i, xf in enumerate(FLUID_POS):
        for k, xw in enumerate(WALL_POS):
            r = np.array(xf) - np.array(xw)
            d = np.sqrt(r @ r)
            if d >= H:
                continue
            wfd = lucy_dwdr(d, H) / d
            expect[i] += 2 * MU * m * m / (rho[i] * rho[nf + k]) * wfd * (np.array(WALL_VEL) - _mirrored(k))
    np.testing.assert_allclose((f_visc - f_free)[:nf], expect, rtol=1e-9, atol=1e-14)


def test_missing_fix_is_an_error():
    with Engine() as e:
        with pytest.raises(Exception, match="fix ID nofix does not exist|nofix"):
            e.commands("""
dimension 2
units si
atom_style sph
boundary f f p
region box block -1 1 -1 1 -0.01 0.01
create_box 2 box
mass * 0.1
create_atoms 1 single 0.0 0.0 0.0
create_atoms 2 single 0.01 0.0 0.0
pair_style hybrid/overlay sph/taitwater sph/noslip nofix artificial
pair_coeff * * sph/taitwater 1000 10 0.1 0.03
pair_coeff 1 2 sph/noslip 0.1 10 0.03
fix sf all sph
run 0
""")
