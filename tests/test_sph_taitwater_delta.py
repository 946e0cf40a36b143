"""pair sph/taitwater/delta (sph/taitwater and the single-pass density diffusion of sph/delta in one neighbour loop)
gives the two overlaid styles' motion up to the summation order: 2D tank started off hydrostatic (so that it
moves), 200 steps, with the term on all pairs and on fluid-fluid pairs only; a 3D cluster with random velocities
(viscosity on); the same with Morris' viscosity (keyword morris) against sph/taitwater/morris + sph/delta; and
the same on 1 and 2 ranks."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import RHO0, assert_rank_agreement, by_id, few_particles, run_tank_state

VARIANTS = ["molteni", "fourtakas 0 -9.81 0 1000"]
H, C0, ALPHA = 0.03, 14.0, 0.1   # tank_2d's support, speed of sound and alpha


def fused(variant, fluid_only=False):
    lines = [f"pair_style sph/taitwater/delta {variant}"]
    if fluid_only:
        lines += [f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0.0", f"pair_coeff 1 1 {RHO0} {C0} {ALPHA} {H} 0.1"]
    else:
        lines += [f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0.1"]
    return "\n".join(lines)


def assert_same_state(a, b):
    for name, p, q in zip(("x", "v", "rho"), a, b):
        scale = np.abs(p).max()
        np.testing.assert_allclose(q, p, rtol=0, atol=1e-12 * scale, err_msg=name)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("fluid_only", [False, True])
def test_tank_equals_overlay(variant, fluid_only):
    pairs = "1 1" if fluid_only else "* *"
    over = run_tank_state(f"sph/delta {variant}", f"pair_coeff {pairs} sph/delta 0.1 {H} {C0}")
    one = run_tank_state("", fused(variant, fluid_only))
    assert_same_state(over, one)
    # and the term matters at this tolerance: without it the state differs
    plain = run_tank_state()
    assert np.abs(plain[2] - over[2]).max() > 1e-6 * np.abs(over[2]).max()


def cluster_3d(style_lines):
    rng = np.random.default_rng(7)
    pos = rng.uniform(-0.02, 0.02, size=(40, 3))
    rho = RHO0 * (1.0 + rng.uniform(-0.01, 0.01, size=40))
    vel = rng.uniform(-0.3, 0.3, size=(40, 3))
    with Engine() as e:
        few_particles(e, pos, rho, vel=vel, dim=3, mass=0.03**3 * RHO0)
        e.commands(style_lines + "\nfix int all sph\ntimestep 1e-5\nrun 20")
        return by_id(e, "x").copy(), by_id(e, "v").copy(), by_id(e, "rho").copy(), by_id(e, "esph").copy()


@pytest.mark.parametrize("variant", VARIANTS)
def test_3d_cluster_equals_overlay(variant):
    over = cluster_3d(f"pair_style hybrid/overlay sph/taitwater sph/delta {variant}\n"
                      f"pair_coeff * * sph/taitwater {RHO0} {C0} {ALPHA} {H}\n"
                      f"pair_coeff * * sph/delta 0.1 {H} {C0}")
    one = cluster_3d(fused(variant))
    assert_same_state(over[:3], one[:3])
    assert np.abs(over[3]).max() > 0   # the viscosity's heating is on
    np.testing.assert_allclose(one[3], over[3], rtol=0, atol=1e-12 * np.abs(over[3]).max())


def test_refuses_the_limiters():
    from lmpsed.engine import LammpsError
    for variant in ("", "molteni dissipative pair", "antuono dissipative global",
                    "fourtakas 0 -9.81 0 1000 dissipative pair"):
        with Engine() as e:
            few_particles(e, [(0.0, 0.0)], [RHO0])
            with pytest.raises(LammpsError, match="sph/taitwater/delta"):
                e.command(f"pair_style sph/taitwater/delta {variant}")


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, "", fused(VARIANTS[1]).replace("\n", ";"))


MU = 0.05    # Pa s: Morris' viscosity large enough to move the 3D cluster's state well beyond round-off


@pytest.mark.parametrize("variant", VARIANTS)
def test_3d_cluster_morris_equals_overlay(variant):
    over = cluster_3d(f"pair_style hybrid/overlay sph/taitwater/morris sph/delta {variant}\n"
                      f"pair_coeff * * sph/taitwater/morris {RHO0} {C0} {MU} {H}\n"
                      f"pair_coeff * * sph/delta 0.1 {H} {C0}")
    one = cluster_3d(f"pair_style sph/taitwater/delta {variant} morris\n"
                     f"pair_coeff * * {RHO0} {C0} {MU} {H} 0.1")
    for a, b in zip(over, one):     # x, v, rho, esph
        scale = np.abs(a).max()
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * scale)
    # Morris' term is not Monaghan's: the artificial-viscosity style with alpha = mu gives another motion
    monaghan = cluster_3d(fused(variant).replace(f"{ALPHA} {H}", f"{MU} {H}"))
    assert np.abs(monaghan[1] - one[1]).max() > 1e-6 * np.abs(one[1]).max()
    assert np.abs(one[3]).max() > 0     # the viscous heating is on


@pytest.mark.parametrize("variant", ["molteni", "fourtakas 0 -9.81 0 1000"])
@pytest.mark.parametrize("fluid_only", [False, True])
def test_tank_morris_equals_overlay(variant, fluid_only):
    pairs = "1 1" if fluid_only else "* *"
    over = run_tank_state("", f"pair_style hybrid/overlay sph/taitwater/morris sph/delta {variant}\n"
                              f"pair_coeff * * sph/taitwater/morris {RHO0} {C0} {MU} {H}\n"
                              f"pair_coeff {pairs} sph/delta 0.1 {H} {C0}")
    lines = [f"pair_style sph/taitwater/delta {variant} morris"]
    if fluid_only:
        lines += [f"pair_coeff * * {RHO0} {C0} {MU} {H} 0.0", f"pair_coeff 1 1 {RHO0} {C0} {MU} {H} 0.1"]
    else:
        lines += [f"pair_coeff * * {RHO0} {C0} {MU} {H} 0.1"]
    one = run_tank_state("", "\n".join(lines))
    for name, a, b in zip(("x", "v", "rho"), over, one):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max(), err_msg=name)


ML = "sph/mixing_length kappa 0.41 axis z bed -0.03 depth 0.1"   # the cluster (|z| < 0.02) inside 0 < y < H


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("morris", [True, False])
def test_3d_cluster_eddy_equals_overlay(variant, morris):
    """The eddy viscosity of sph/mixing_length added in the fused loop (keyword eddy; the mixing length with
    forces no, listed first) equals the overlay of the two styles (the mixing length applying its forces)."""
    visc, word = (MU, " morris") if morris else (ALPHA, "")
    base = f"sph/taitwater/delta {variant}{word}"
    over = cluster_3d(f"pair_style hybrid/overlay {base} {ML}\n"
                      f"pair_coeff * * sph/taitwater/delta {RHO0} {C0} {visc} {H} 0.1\n"
                      f"pair_coeff * * sph/mixing_length {H}")
    one = cluster_3d(f"pair_style hybrid/overlay {ML} forces no {base} eddy\n"
                     f"pair_coeff * * sph/taitwater/delta {RHO0} {C0} {visc} {H} 0.1\n"
                     f"pair_coeff * * sph/mixing_length {H}")
    for a, b in zip(over, one):     # x, v, rho, esph
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max())
    # the eddy viscosity matters at this tolerance: without it the motion differs
    plain = cluster_3d(f"pair_style {base}\npair_coeff * * {RHO0} {C0} {visc} {H} 0.1")
    assert np.abs(plain[1] - one[1]).max() > 1e-6 * np.abs(one[1]).max()


@pytest.mark.parametrize("lines,match", [
    (f"pair_style hybrid/overlay sph/taitwater/delta molteni eddy {ML} forces no", "must come before"),
    (f"pair_style hybrid/overlay {ML} sph/taitwater/delta molteni eddy", "forces no"),
    ("pair_style sph/taitwater/delta molteni eddy", "needs one pair sph/mixing_length"),
])
def test_eddy_refuses_a_wrong_set_up(lines, match):
    from lmpsed.engine import LammpsError
    coeffs = f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0.1" if "hybrid" not in lines else (
        f"pair_coeff * * sph/taitwater/delta {RHO0} {C0} {ALPHA} {H} 0.1\npair_coeff * * sph/mixing_length {H}")
    with pytest.raises(LammpsError, match=match):
        cluster_3d(f"{lines}\n{coeffs}")


# -- antuono (a gradient pass first) and the hydrostatic split in the fused loop ----------------------------
SPLIT = "0.1 1000 14 0 -9.81 0"     # tank_2d's water level, rho0, c0 and gravity (pair sph/split's arguments)


@pytest.mark.parametrize("fluid_only", [False, True])
def test_tank_antuono_equals_overlay(fluid_only):
    pairs = "1 1" if fluid_only else "* *"
    over = run_tank_state("sph/delta antuono", f"pair_coeff {pairs} sph/delta 0.1 {H} {C0}")
    one = run_tank_state("", fused("antuono", fluid_only))
    assert_same_state(over, one)
    plain = run_tank_state()
    assert np.abs(plain[2] - over[2]).max() > 1e-6 * np.abs(over[2]).max()


def test_tank_antuono_mixed_supports_equals_overlay():
    """A fluid-wall support smaller than the fluid's (the gradient pass then files the pairs by the type of j,
    not by one support for all): the same motion as the overlay with the same supports."""
    h2 = 0.8 * H
    over = run_tank_state("sph/delta antuono", f"pair_coeff 1 2 sph/taitwater {RHO0} {C0} {ALPHA} {h2}\n"
                                               f"pair_coeff * * sph/delta 0.1 {H} {C0}\n"
                                               f"pair_coeff 1 2 sph/delta 0.1 {h2} {C0}")
    one = run_tank_state("", fused("antuono") + f"\npair_coeff 1 2 {RHO0} {C0} {ALPHA} {h2} 0.1")
    assert_same_state(over, one)
    same = run_tank_state("", fused("antuono"))    # and the smaller support matters at this tolerance
    assert np.abs(same[2] - one[2]).max() > 1e-6 * np.abs(one[2]).max()


def test_3d_cluster_antuono_equals_overlay():
    over = cluster_3d(f"pair_style hybrid/overlay sph/taitwater sph/delta antuono\n"
                      f"pair_coeff * * sph/taitwater {RHO0} {C0} {ALPHA} {H}\n"
                      f"pair_coeff * * sph/delta 0.1 {H} {C0}")
    one = cluster_3d(fused("antuono"))
    for a, b in zip(over, one):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max())


@pytest.mark.parametrize("variant", VARIANTS + ["antuono"])
@pytest.mark.parametrize("background", ["", " background 300"])
def test_tank_split_equals_overlay(variant, background):
    """The hydrostatic split (keyword split: p - p_R in the fused pressure term) equals hybrid/overlay
    sph/taitwater sph/split sph/delta; the tank starts hydrostatic, so p_R carries most of the pressure."""
    def state(lines):
        from lmpsed.engine import Engine
        from test_sph_common import tank_2d
        with Engine() as e:
            tank_2d(e, extra=lines, hydrostatic=True, dt=1.0e-4)
            e.command("run 200")
            return by_id(e, "x").copy(), by_id(e, "v").copy(), by_id(e, "rho").copy()
    over = state(f"pair_style hybrid/overlay sph/taitwater sph/split {SPLIT}{background} sph/delta {variant}\n"
                 f"pair_coeff * * sph/taitwater {RHO0} {C0} {ALPHA} {H}\n"
                 f"pair_coeff * * sph/split {H}\npair_coeff 1 1 sph/delta 0.1 {H} {C0}")
    one = state(f"pair_style sph/taitwater/delta {variant} split {SPLIT}{background}\n"
                f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0.0\npair_coeff 1 1 {RHO0} {C0} {ALPHA} {H} 0.1")
    for name, a, b in zip(("x", "v", "rho"), over, one):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max(), err_msg=name)
    # the split matters: without it (and without fix sph/hydrostatic) the water moves otherwise
    nosplit = state(f"pair_style sph/taitwater/delta {variant}\n"
                    f"pair_coeff * * {RHO0} {C0} {ALPHA} {H} 0.0\npair_coeff 1 1 {RHO0} {C0} {ALPHA} {H} 0.1")
    assert np.abs(nosplit[1] - one[1]).max() > 1e-3 * np.abs(one[1]).max()


# -- Fourtakas with its global limiter (dissipative global) in the fused loop ---------------------------------
GLOBAL = "fourtakas 0 -9.81 0 1000 dissipative global"


@pytest.mark.parametrize("fluid_only", [False, True])
@pytest.mark.parametrize("morris", [False, True])
def test_tank_global_limiter_equals_overlay(fluid_only, morris):
    """dissipative global in the fused loop (the energy-raising pairs' diffusion scaled by one factor after the
    loop) equals hybrid/overlay sph/taitwater[/morris] sph/delta ... dissipative global; and the limiter acts
    here (the state differs from the unlimited variant's)."""
    pairs = "1 1" if fluid_only else "* *"
    visc, word, style = (MU, " morris", "sph/taitwater/morris") if morris else (ALPHA, "", "sph/taitwater")
    over = run_tank_state("", f"pair_style hybrid/overlay {style} sph/delta {GLOBAL}\n"
                              f"pair_coeff * * {style} {RHO0} {C0} {visc} {H}\n"
                              f"pair_coeff {pairs} sph/delta 0.1 {H} {C0}")
    one = run_tank_state("", fused(GLOBAL + word, fluid_only).replace(f"{ALPHA} {H}", f"{visc} {H}"))
    assert_same_state(over, one)
    unlimited = run_tank_state("", fused(VARIANTS[1] + word, fluid_only).replace(f"{ALPHA} {H}", f"{visc} {H}"))
    assert np.abs(unlimited[2] - one[2]).max() > 1e-9 * np.abs(one[2]).max()


def test_3d_cluster_global_limiter_equals_overlay():
    over = cluster_3d(f"pair_style hybrid/overlay sph/taitwater sph/delta {GLOBAL}\n"
                      f"pair_coeff * * sph/taitwater {RHO0} {C0} {ALPHA} {H}\n"
                      f"pair_coeff * * sph/delta 0.1 {H} {C0}")
    one = cluster_3d(fused(GLOBAL))
    for a, b in zip(over, one):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max())


@pytest.mark.mpi
def test_global_limiter_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, "", fused(GLOBAL).replace("\n", ";"))
