"""pair sph/delta (density diffusion): formula on a few particles by hand, the renormalised variant's
exactness for a linear density field, 'off' = plain LAMMPS bit-for-bit, and 1-vs-2-rank agreement."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import (assert_rank_agreement, by_id, few_particles, lucy_dwdr, run_tank_state,
                             tank_2d)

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


def test_fourtakas_two_particles_by_hand():
    g, rho0 = 9.81, 1000.0
    pos = [(0.0, 0.0), (0.003, 0.01)]
    rho = [1001.0, 1000.2]
    got = drho_of(f"fourtakas 0 -{g} 0 {rho0}", pos, rho)
    want = np.zeros(2)
    for i, j in ((0, 1), (1, 0)):
        rji = np.subtract(pos[j], pos[i])
        rho_h = rho0 * ((1 + 7 * (-g * rji[1]) / C0**2) ** (1 / 7) - 1)   # hydrostatic rho_j - rho_i
        want[i] = COEF * 2 * (rho[j] - rho[i] - rho_h) * rji @ grad_w(pos[i], pos[j]) / (rji @ rji) * M / rho[j]
    np.testing.assert_allclose(got, want, rtol=1e-12)
    # particle 1 is 1 cm above 0: hydrostatic difference rho_1 - rho_0 = 1000 ((1 - 0.0068670)^(1/7) - 1)
    # = -0.98390 kg/m3 (linearised: -rho0 g dz / c0^2 = -0.981)
    assert rho0 * ((1 - 7 * g * 0.01 / C0**2) ** (1 / 7) - 1) == pytest.approx(-0.98390, rel=1e-4)


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    for variant in ("", "molteni", "fourtakas 0 -9.81 0 1000"):
        off = run_tank_state(f"sph/delta {variant}", "pair_coeff * * sph/delta 0.0 0.03 14")
        for a, b in zip(plain, off):
            assert np.array_equal(a, b)
    on = run_tank_state("sph/delta", "pair_coeff * * sph/delta 0.1 0.03 14")
    assert not np.array_equal(plain[2], on[2])


@pytest.mark.mpi
@pytest.mark.parametrize("variant", ["antuono", "molteni", "fourtakas 0 -9.81 0 1000"])
def test_one_vs_two_ranks(tmp_path, variant):
    assert_rank_agreement(tmp_path, f"sph/delta {variant}", "pair_coeff * * sph/delta 0.1 0.03 14")
