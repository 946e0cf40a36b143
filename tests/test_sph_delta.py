"""pair sph/delta (density diffusion): formula on a few particles by hand, the renormalised variant's
exactness for a linear density field, 'off' = plain LAMMPS bit-for-bit, and 1-vs-2-rank agreement."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import (assert_rank_agreement, by_id, few_particles, lucy_dwdr, run_tank_state,
                             tait_p, tank_2d)

H = 0.03
C0 = 10.0
DELTA = 0.1
COEF = DELTA * 0.5 * H * C0   # delta * (h/2) * c0
M = 0.1


def drho_of(variant, pos, rho, dim=2, delta=DELTA):
    with Engine() as e:
        few_particles(e, pos, rho, dim=dim, mass=M)
        e.commands(f"""
pair_style sph/delta {variant}
pair_coeff 1 1 {delta} {H} {C0}
run 0
""")
        return by_id(e, "drho").copy()


def grad_w(ri, rj, dim=2):
    """grad_i W_ij = dW/dr (r_i - r_j)/r."""
    d = np.asarray(ri, float) - np.asarray(rj, float)
    r = np.linalg.norm(d)
    return lucy_dwdr(r, H, dim) * d / r


def test_molteni_three_particles_by_hand():
    pos = [(0.0, 0.0), (0.01, 0.0), (0.0, 0.012)]
    rho = [1000.0, 1010.0, 1003.0]
    got = drho_of("molteni", pos, rho)
    # D_i = delta (h/2) c0 sum_j 2 (rho_j - rho_i) (r_j - r_i).grad_i W_ij / r_ij^2 * m/rho_j
    want = np.zeros(3)
    for i in range(3):
        for j in range(3):
            if i == j:
                continue
            rji = np.subtract(pos[j], pos[i])
            want[i] += COEF * 2 * (rho[j] - rho[i]) * rji @ grad_w(pos[i], pos[j]) / (rji @ rji) * M / rho[j]
    # particle 0 by hand: r01 = 0.01, dW/dr = -12*5/pi*r*(h-r)^2/h^6 = -1.04794e5 (per m), ...
    assert want[0] == pytest.approx(387.43, rel=1e-4)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    # diffusion only moves density between particles: sum_i V_i D_i = 0
    assert np.sum(got * M / np.array(rho)) == pytest.approx(0.0, abs=1e-12 * np.abs(got).max())


def antuono_reference(pos, rho):
    """Antuono et al. (2010) density diffusion written out in numpy (all pairs within h)."""
    pos = np.asarray(pos, float)
    rho = np.asarray(rho, float)
    n = len(rho)
    vol = M / rho
    grad = np.zeros((n, 2))
    dets = []
    for i in range(n):
        a = np.zeros((2, 2))
        b = np.zeros(2)
        for j in range(n):
            if i != j and np.linalg.norm(pos[i] - pos[j]) < H:
                gw = grad_w(pos[i], pos[j])
                a += vol[j] * np.outer(gw, pos[j] - pos[i])
                b += (rho[j] - rho[i]) * vol[j] * gw
        dets.append(np.linalg.det(a))
        grad[i] = np.linalg.solve(a, b)
    d = np.zeros(n)
    for i in range(n):
        for j in range(n):
            if i != j and np.linalg.norm(pos[i] - pos[j]) < H:
                rji = pos[j] - pos[i]
                psi = 2 * (rho[j] - rho[i]) * rji / (rji @ rji) - (grad[i] + grad[j])
                d[i] += COEF * psi @ grad_w(pos[i], pos[j]) * vol[j]
    return d, np.array(dets)


def test_antuono_few_particles_by_hand():
    rng = np.random.default_rng(3)
    base = np.array([(x, y) for x in range(-2, 3) for y in range(-2, 3)], float) * 0.008
    pos = base + rng.uniform(-0.001, 0.001, base.shape)
    rho = 1000.0 + rng.uniform(-5, 5, len(pos))
    want, dets = antuono_reference(pos, rho)
    assert dets.min() > 0.05   # well above the fall-back threshold 1e-2
    got = drho_of("antuono", pos, rho)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
    # the default variant is antuono
    np.testing.assert_array_equal(drho_of("", pos, rho), got)


@pytest.mark.parametrize("dim", [2, 3])
def test_antuono_zero_for_linear_density(dim):
    """The renormalised gradient removes the first-order term: no diffusion for a linear density field,
    also at the free edges of the block, while plain Molteni-Colagrossi diffuses there."""
    ds = 0.01
    n = (7, 5, 4)[:dim]
    grid = np.stack(np.meshgrid(*[np.arange(k) * ds for k in n], indexing="ij"), -1).reshape(-1, dim)
    rho = 1000.0 + grid @ np.array([300.0, -500.0, 200.0][:dim])
    got = drho_of("antuono", grid, rho, dim=dim)
    mc = drho_of("molteni", grid, rho, dim=dim)
    assert np.abs(mc).max() > 1.0
    assert np.abs(got).max() < 1e-9 * np.abs(mc).max()


@pytest.mark.parametrize("dy", [0.01, -0.004, 0.025])   # a = 7 g dy / c0^2 = 0.0069, -0.0027 (series), 0.017 (pow)
def test_fourtakas_two_particles_by_hand(dy):
    g, rho0 = 9.81, 1000.0
    pos = [(0.0, 0.0), (0.003, dy)]
    rho = [1001.0, 1000.2]
    got = drho_of(f"fourtakas 0 -{g} 0 {rho0}", pos, rho)
    want = np.zeros(2)
    for i, j in ((0, 1), (1, 0)):
        rji = np.subtract(pos[j], pos[i])
        rho_h = rho0 * ((1 + 7 * (-g * rji[1]) / C0**2) ** (1 / 7) - 1)   # hydrostatic rho_j - rho_i
        want[i] = COEF * 2 * (rho[j] - rho[i] - rho_h) * rji @ grad_w(pos[i], pos[j]) / (rji @ rji) * M / rho[j]
    np.testing.assert_allclose(got, want, rtol=1e-12)
    if dy != 0.01:
        return
    # particle 1 is 1 cm above 0: hydrostatic difference rho_1 - rho_0 = 1000 ((1 - 0.0068670)^(1/7) - 1)
    # = -0.98390 kg/m3 (linearised: -rho0 g dz / c0^2 = -0.981)
    assert rho0 * ((1 - 7 * g * 0.01 / C0**2) ** (1 / 7) - 1) == pytest.approx(-0.98390, rel=1e-4)


def fourtakas_pairs_reference(pos, rho, g, rho0, dissipative):
    """Fourtakas term written out pair by pair; with ``dissipative`` the pair's flux is the antisymmetric
    part psi = (rho_j - rho_i) - (rho^H_ji - rho^H_ij)/2, dropped where its sign differs from rho_j - rho_i."""
    n = len(rho)
    want = np.zeros(n)
    kept = []
    for i in range(n):
        for j in range(i + 1, n):
            rji = np.subtract(pos[j], pos[i])
            hyd = lambda d: rho0 * ((1 + 7 * (-g * d[1]) / C0**2) ** (1 / 7) - 1)   # hydrostatic rho(r+d) - rho(r)
            geo = 2 * rji @ grad_w(pos[i], pos[j]) / (rji @ rji)   # the same for both: r_ij.grad_j W = r_ji.grad_i W
            if dissipative:
                psi = (rho[j] - rho[i]) - 0.5 * (hyd(rji) - hyd(-rji))
                if psi * (rho[j] - rho[i]) <= 0:
                    psi = 0.0
                kept.append(psi != 0.0)
                psi_i, psi_j = psi, -psi
            else:
                psi_i = rho[j] - rho[i] - hyd(rji)
                psi_j = rho[i] - rho[j] - hyd(-rji)
            want[i] += COEF * psi_i * geo * M / rho[j]
            want[j] += COEF * psi_j * geo * M / rho[i]
    return want, kept


def test_fourtakas_dissipative_by_hand():
    """Keyword dissipative: one antisymmetric flux per pair, kept only where it runs from the denser to the
    lighter particle. Three particles, one above another: pair 0-1 is less stratified than hydrostatic
    (rho_1 - rho_0 = -0.5, hydrostatic -0.98), so the corrected flux would run from the lighter particle 1
    into 0 and is dropped; pairs 0-2 and 1-2 are more stratified than hydrostatic and keep their flux.
    The Tait elastic energy rate sum_i m p_i/rho_i^2 D_i is then <= 0; for the pair 0-1 alone the plain term
    makes it > 0."""
    g, rho0 = 9.81, 1000.0
    pos = [(0.0, 0.0), (0.003, 0.01), (-0.004, 0.012)]
    rho = [1001.0, 1000.5, 999.4]
    variant = f"fourtakas 0 -{g} 0 {rho0}"
    got = drho_of(variant + " dissipative", pos, rho)
    want, kept = fourtakas_pairs_reference(pos, rho, g, rho0, dissipative=True)
    assert kept == [False, True, True]                      # pairs (0,1), (0,2), (1,2)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    plain = drho_of(variant, pos, rho)
    np.testing.assert_allclose(plain, fourtakas_pairs_reference(pos, rho, g, rho0, False)[0], rtol=1e-12)
    rho = np.array(rho)
    power = lambda d, r: np.sum(M * tait_p(r, C0, rho0) / r**2 * d)
    assert power(got, rho) < 0
    # the dropped pair alone: the plain Fourtakas term raises the elastic energy, the limited one is zero
    pair_plain = drho_of(variant, pos[:2], rho[:2])
    assert power(pair_plain, rho[:2]) > 0
    assert np.all(drho_of(variant + " dissipative", pos[:2], rho[:2]) == 0.0)
    # the volumes V_i D_i of each pair cancel: sum_i V_i D_i = 0 (the plain Fourtakas term does not)
    assert np.sum(got * M / rho) == pytest.approx(0.0, abs=1e-12 * np.abs(got).max())


def test_fourtakas_dissipative_global_by_hand():
    """Keyword dissipative global: the plain Fourtakas contributions of the pairs that raise the Tait elastic
    energy are scaled by lambda = min(1, -P_neg / P_pos), P = sum over such pairs / the others of
    m_i p_i/rho_i^2 D_i + m_j p_j/rho_j^2 D_j, so that the term's total rate is <= 0. Three particles of
    the test above: pair 0-1 raises the energy, and the other two outweigh it (lambda = 1, plain Fourtakas)
    once the pressures are those of rho0 = 1000 and c0 = 10; with particle 2 moved away only the raising
    pair is left (lambda = 0: no diffusion); with 2 closer to 0 the rates partly cancel (0 < lambda < 1)."""
    g, rho0 = 9.81, 1000.0
    variant = f"fourtakas 0 -{g} 0 {rho0}"
    rho = np.array([1001.0, 1000.5, 999.4])
    p = tait_p(rho, C0, rho0)

    def reference(pos):
        n = len(pos)
        dpos, dneg, ppos, pneg = np.zeros(n), np.zeros(n), 0.0, 0.0
        for i in range(n):
            for j in range(i + 1, n):
                rji = np.subtract(pos[j], pos[i])
                if np.linalg.norm(rji) >= H:
                    continue
                hyd = lambda d: rho0 * ((1 + 7 * (-g * d[1]) / C0**2) ** (1 / 7) - 1)
                geo = 2 * rji @ grad_w(pos[i], pos[j]) / (rji @ rji)
                di = COEF * (rho[j] - rho[i] - hyd(rji)) * geo * M / rho[j]
                dj = COEF * (rho[i] - rho[j] - hyd(-rji)) * geo * M / rho[i]
                power = M * p[i] / rho[i] ** 2 * di + M * p[j] / rho[j] ** 2 * dj
                acc = dpos if power > 0 else dneg
                acc[i] += di
                acc[j] += dj
                if power > 0:
                    ppos += power
                else:
                    pneg += power
        lam = min(1.0, -pneg / ppos) if ppos > 0 else 1.0
        return dneg + lam * dpos, lam, pneg + lam * ppos

    lams = []
    for pos in ([(0.0, 0.0), (0.003, 0.01), (-0.004, 0.012)],      # the three particles above
                [(0.0, 0.0), (0.003, 0.01), (0.5, 0.5)],           # 2 out of range: the raising pair alone
                [(0.0, 0.0), (0.003, 0.01), (-0.02, 0.015)]):       # 2 at the edge of 0's support
        got = drho_of(variant + " dissipative global", pos, rho)
        want, lam, total = reference(pos)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        assert total <= 1e-15
        lams.append(lam)
    assert lams[0] == 1.0 and lams[1] == 0.0 and 0.0 < lams[2] < 1.0, lams
    three = [(0.0, 0.0), (0.003, 0.01), (-0.004, 0.012)]
    np.testing.assert_allclose(drho_of(variant + " dissipative global", three, rho), drho_of(variant, three, rho),
                               rtol=1e-12)


def test_molteni_dissipative_is_molteni():
    """The Molteni flux always runs down the density difference, so the keyword changes nothing (up to the
    rounding of the two code paths: the plain one sums each owned atom's term in a register)."""
    pos = [(0.0, 0.0), (0.01, 0.0), (0.0, 0.012)]
    rho = [1000.0, 1010.0, 1003.0]
    np.testing.assert_allclose(drho_of("molteni dissipative", pos, rho), drho_of("molteni", pos, rho),
                               rtol=1e-14)


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    for variant in ("", "molteni", "fourtakas 0 -9.81 0 1000"):
        off = run_tank_state(f"sph/delta {variant}", "pair_coeff * * sph/delta 0.0 0.03 14")
        for a, b in zip(plain, off):
            assert np.array_equal(a, b)
    on = run_tank_state("sph/delta", "pair_coeff * * sph/delta 0.1 0.03 14")
    assert not np.array_equal(plain[2], on[2])


@pytest.mark.mpi
@pytest.mark.parametrize("variant", ["antuono", "molteni", "fourtakas 0 -9.81 0 1000",
                                     "fourtakas 0 -9.81 0 1000 dissipative",
                                     "fourtakas 0 -9.81 0 1000 dissipative global"])
def test_one_vs_two_ranks(tmp_path, variant):
    assert_rank_agreement(tmp_path, f"sph/delta {variant}", "pair_coeff * * sph/delta 0.1 0.03 14")
