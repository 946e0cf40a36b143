"""fix sph/shift (particle shifting, Lind et al. 2012): the shift of three particles by hand, a displaced
particle of a lattice is moved back, a free surface is neither shifted nor expanded, 'off' = plain LAMMPS
bit-for-bit, 1-vs-2-rank agreement."""
import numpy as np
import pytest
from scipy.spatial import cKDTree

from lmpsed.engine import Engine
from test_sph_common import assert_rank_agreement, by_id, few_particles, lucy_dwdr, lucy_w, run_tank_state

H, DS, M, DT = 0.03, 0.01, 0.1, 1.0e-4
POS = [(0.0, 0.0), (0.01, 0.0), (0.004, 0.011)]
RHO = [1000.0, 1010.0, 995.0]
VEL = [(0.0, 0.0), (1.0, 0.0), (0.0, -2.0)]


def positions(fix, pos=POS, rho=RHO, vel=VEL, mass=M, steps=1):
    with Engine() as e:
        few_particles(e, pos, rho, vel=vel, mass=mass)
        e.commands(f"""
pair_style zero {H}
pair_coeff * *
fix 1 all sph
{fix}
timestep {DT}
run {steps}
""")
        return by_id(e, "x")[:, :2].copy()


def test_three_particles_by_hand():
    # dr_i = -A (H/2) U dt sum_j V_j [1 + 0.2 (W_ij / W(ds))^4] dW/dr (x_i - x_j)/r, U = largest speed (2 m/s);
    # 'surface 1e-9': no particle counts as a free-surface particle, 'cap 1e3': no cap
    a = 2.0
    got = positions(f"fix 2 all sph/shift {a} {H} {DS} all surface 1e-9 cap 1e3") - positions("")
    pos, rho = np.array(POS), np.array(RHO)
    wds = lucy_w(DS, H)
    want = np.zeros((3, 2))
    for i in range(3):
        for j in range(3):
            if i != j:
                d = pos[i] - pos[j]
                r = np.linalg.norm(d)
                q = lucy_w(r, H) / wds
                want[i] += M / rho[j] * (1 + 0.2 * q**4) * lucy_dwdr(r, H) / r * d
    want *= -a * 0.5 * H * 2.0 * DT
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-18)
    # particles pushed apart: 0 and 1 (1 cm apart, closer than the others) move away from each other
    assert want[0, 0] < 0 < want[1, 0]
    # a fixed reference velocity instead of the largest speed: the shift scales with it
    half = positions(f"fix 2 all sph/shift {a} {H} {DS} all surface 1e-9 cap 1e3 velocity 1.0") - positions("")
    np.testing.assert_allclose(half, 0.5 * want, rtol=1e-9, atol=1e-18)
    # the cap: |dr| <= cap ds
    capped = positions(f"fix 2 all sph/shift {a} {H} {DS} all surface 1e-9 cap 1e-6") - positions("")
    assert np.linalg.norm(capped, axis=1).max() == pytest.approx(1e-8, rel=1e-9)
    # all three are surface particles with the default lambda_s (0.95): nothing moves
    np.testing.assert_array_equal(positions(f"fix 2 all sph/shift {a} {H} {DS} all"), positions(""))


def lattice(n=15, disp=None):
    """n x n square lattice of spacing DS (water mass per particle), velocity (1, 0); disp = (index, dx, dy)."""
    pos = [(DS * i, DS * j) for j in range(n) for i in range(n)]
    if disp is not None:
        k, dx, dy = disp
        pos[k] = (pos[k][0] + dx, pos[k][1] + dy)
    return pos, [1000.0] * len(pos), [(1.0, 0.0)] * len(pos), 1000.0 * DS * DS


def shift_of(n=15, disp=None, a=2.0):
    pos, rho, vel, m = lattice(n, disp)
    fix = f"fix 2 all sph/shift {a} {H} {DS} all"
    return positions(fix, pos, rho, vel, m) - positions("", pos, rho, vel, m), np.array(pos)


def test_displaced_particle_moves_back_and_surface_stays():
    n = 15
    centre = (n // 2) * n + n // 2
    dr, pos = shift_of(n, (centre, 0.2 * DS, -0.1 * DS))
    # the displaced particle is moved back towards its lattice site
    d = np.array([0.2 * DS, -0.1 * DS])
    assert dr[centre] @ d < -0.5 * np.linalg.norm(dr[centre]) * np.linalg.norm(d)
    assert np.linalg.norm(dr[centre]) > 1e-9
    # the outermost rows and columns are free-surface particles (kernel sum < 0.95): not shifted
    edge = (pos[:, 0] < 0.5 * DS) | (pos[:, 0] > (n - 1.5) * DS) | (pos[:, 1] < 0.5 * DS) | (pos[:, 1] > (n - 1.5) * DS)
    assert np.abs(dr[edge]).max() == 0.0
    # in the undisturbed lattice nothing moves but the displaced particle's neighbours (symmetry)
    far = np.linalg.norm(pos - pos[centre], axis=1) > H + 0.3 * DS
    interior_far = far & (pos[:, 0] > 3.5 * DS) & (pos[:, 0] < (n - 4.5) * DS) & \
        (pos[:, 1] > 3.5 * DS) & (pos[:, 1] < (n - 4.5) * DS)
    assert interior_far.sum() > 10
    assert np.abs(dr[interior_far]).max() < 1e-15


def test_near_surface_shift_is_along_the_surface():
    # below a flat free surface the concentration gradient points into the water, so the plain shift -D grad C
    # would push the surface particles' neighbours outwards: only the component along the surface is kept
    n = 15
    dr, pos = shift_of(n)
    top = pos[:, 1].max()
    near = (pos[:, 1] > top - H - 0.5 * DS) & (pos[:, 0] > 3.5 * DS) & (pos[:, 0] < (n - 4.5) * DS)
    assert near.sum() >= 14
    assert np.abs(dr[near]).max() < 1e-15
    # the same rows without the surface treatment (lambda_s tiny) move outwards (up): what it prevents
    pos_, rho, vel, m = lattice(n)
    fix = f"fix 2 all sph/shift 2.0 {H} {DS} all surface 1e-9"
    plain = positions(fix, pos_, rho, vel, m) - positions("", pos_, rho, vel, m)
    inner_near = near & (np.abs(pos[:, 1] - (top - DS)) < 0.1 * DS)   # (at 2 ds the support is complete)
    assert inner_near.sum() >= 7 and plain[inner_near, 1].min() > 1e-6
    # a near-surface particle displaced along the surface is moved back along it, not outwards
    k = (n - 2) * n + n // 2
    dr, pos = shift_of(n, (k, 0.2 * DS, 0.0))
    assert dr[k, 0] < -1e-9
    assert dr[k, 1] <= 0.0


@pytest.mark.parametrize("dim", [2, 3])
def test_surface_and_near_surface_counts_equal_a_brute_force_search(dim):
    # a jittered block of water: surface = kernel sum lambda_i = sum_j V_j W_ij (self included) < 0.95, near =
    # not surface with a surface particle closer than H; the fix skips atoms far from every surface atom in its
    # second pass (a grid of cells of edge H), which must not change which particles count as near-surface
    rng = np.random.default_rng(7)
    n = 30 if dim == 2 else 16    # 10 / 5 cells of edge H per side: the middle ones are skipped
    grid = np.stack(np.meshgrid(*[np.arange(n)] * dim, indexing="ij"), -1).reshape(-1, dim) * DS
    pos = grid + rng.uniform(-0.1, 0.1, grid.shape) * DS    # no surface particle inside
    rho = 1000.0 + rng.uniform(-5.0, 5.0, len(pos))
    m = 1000.0 * DS**dim
    with Engine() as e:
        few_particles(e, [tuple(p) for p in pos], list(rho), dim=dim, mass=m)
        e.commands(f"""
pair_style zero {H}
pair_coeff * *
fix 1 all sph
fix 2 all sph/shift 2.0 {H} {DS} all velocity 1.0
timestep {DT}
run 0
""")
        counts = [e.lmp.extract_fix("2", 0, 1, k) for k in (1, 2, 3)]
    pairs = cKDTree(pos).query_pairs(H, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    w = lucy_w(np.linalg.norm(pos[i] - pos[j], axis=1), H, dim)
    lam = m / rho * lucy_w(0.0, H, dim)
    np.add.at(lam, i, m / rho[j] * w)
    np.add.at(lam, j, m / rho[i] * w)
    surf = lam < 0.95
    near = np.zeros(len(pos), bool)
    near[i[surf[j]]] = True
    near[j[surf[i]]] = True
    near &= ~surf
    assert 0 < surf.sum() < len(pos) and near.sum() > 0 and (~surf & ~near).sum() > 0
    assert counts == [surf.sum(), near.sum(), (~surf & ~near).sum()]


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    off = run_tank_state(extra="fix sh fluid sph/shift 0.0 0.03 0.01 all")
    for a, b in zip(plain, off):
        assert np.array_equal(a, b)
    on = run_tank_state(extra="fix sh fluid sph/shift 2.0 0.03 0.01 all")
    assert not np.array_equal(plain[0], on[0])


FUSED = "pair_style sph/taitwater/delta molteni\npair_coeff * * 1000 14 0.1 0.03 0.1"   # tank_2d's fluid
SHIFT = "fix sh fluid sph/shift 2.0 0.03 0.01 all"


def test_sums_in_the_fused_pair_loop_equal_the_fix_own():
    # 'sums pair': the first pass's kernel sum and gradient added in pair sph/taitwater/delta's loop instead of a
    # pass of the fix's own: the same motion up to the summation order (50 steps of the 2D tank)
    own = run_tank_state("", f"{FUSED}\n{SHIFT}", steps=50)
    pair = run_tank_state("", f"{FUSED}\n{SHIFT} sums pair", steps=50)
    for name, a, b in zip(("x", "v", "rho"), own, pair):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max(), err_msg=name)
    unshifted = run_tank_state("", FUSED, steps=50)
    assert np.abs(unshifted[0] - own[0]).max() > 1e-7


def test_sums_pair_refuses_a_pair_style_that_is_not_the_shift_s():
    # the pair's support (0.03 m) is not the shift's (0.025 m): its sums differ, found at the set-up
    with pytest.raises(Exception, match="sums differ from the fix's own"):
        run_tank_state("", f"{FUSED}\nfix sh fluid sph/shift 2.0 0.025 0.01 all sums pair", steps=1)
    # and without the fused pair style there is nothing to take the sums
    with pytest.raises(Exception, match="needs one pair style sph/taitwater/delta"):
        run_tank_state("", f"{SHIFT} sums pair", steps=1)


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    # the sums run over a half list: with newton on a ghost's share goes back to its owner (reverse comm), with
    # newton off each rank sums the pairs of its own atoms; both on 2 ranks = 1 rank
    assert_rank_agreement(tmp_path, "", "fix sh fluid sph/shift 2.0 0.03 0.01 all")
    assert_rank_agreement(tmp_path, "", "newton off on\nfix sh fluid sph/shift 2.0 0.03 0.01 all")
    for newton in ("", "newton off on\n"):      # the sums in the fused pair loop
        assert_rank_agreement(tmp_path, "", f"{newton}{FUSED}\n{SHIFT} sums pair")


def test_case_option_writes_the_fix_and_checks_its_range():
    from pathlib import Path

    from lmpsed.builder import build_system
    from lmpsed.deck import make_deck
    from lmpsed.scenario import load_case

    path = Path(__file__).resolve().parents[1] / "cases/settling/A_split.toml"
    # A_split: Antuono's diffusion, in the fused loop (pair sph/taitwater/delta): the sums come from it
    case = load_case(path, ["fluid.shifting=2"])
    deck = make_deck(build_system(case), None).text()
    assert "group sph_support union fluid boundary grain_surface" in deck
    assert "sph/taitwater/delta antuono" in deck
    assert "fix             shift fluid sph/shift 2 0.03 0.01 sph_support sums pair\n" in deck
    # without density diffusion there is no fused loop: the fix's own pass
    plain = make_deck(build_system(load_case(path, ["fluid.shifting=2", "fluid.density_diffusion=0"])), None).text()
    assert "sph/taitwater/delta" not in plain
    assert "fix             shift fluid sph/shift 2 0.03 0.01 sph_support\n" in plain
    assert "sph/shift" not in make_deck(build_system(load_case(path)), None).text()
    with pytest.raises(Exception, match="shifting"):
        load_case(path, ["fluid.shifting=11"])
