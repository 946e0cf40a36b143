"""pair sph/artstress (Monaghan 2000 artificial stress, thesis 4.27-4.31): force on two particles by hand,
'off' = plain LAMMPS bit-for-bit, 1-vs-2-rank agreement."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import (assert_rank_agreement, by_id, few_particles, lucy_dwdr, lucy_w, run_tank_state,
                             tait_p)

H, DS, C0, RHO0, M = 0.03, 0.01, 10.0, 1000.0, 0.1


def forces(pos, rho, eps, n=4, eps_pos=None, dim=2):
    with Engine() as e:
        few_particles(e, pos, rho, dim=dim, mass=M)
        extra = "" if eps_pos is None else f" {eps_pos}"
        e.commands(f"""
pair_style sph/artstress
pair_coeff 1 1 {RHO0} {C0} {eps} {n} {H} {DS}{extra}
run 0
""")
        return by_id(e, "f").copy()


def hand_force(pos, rho, eps, n, eps_pos, dim=2):
    """F_i = -m_i m_j R_ij (W(r)/W(ds))^n grad_i W_ij, thesis (4.27)-(4.31)."""
    p = tait_p(rho, C0)
    pr = p / np.asarray(rho) ** 2
    if p[0] > 0 and p[1] > 0:
        r_ab = eps_pos * (pr[0] + pr[1])
    else:
        r_ab = sum(eps * abs(pr[k]) for k in range(2) if p[k] < 0)
    d = np.subtract(pos[0], pos[1])
    r = np.linalg.norm(d)
    fab = (lucy_w(r, H, dim) / lucy_w(DS, H, dim)) ** n
    f0 = -M * M * r_ab * fab * lucy_dwdr(r, H, dim) * d / r
    return f0


@pytest.mark.parametrize("rho,label", [([995.0, 990.0], "both negative"), ([1004.0, 1002.0], "both positive"),
                                       ([996.0, 1003.0], "mixed")])
def test_two_particles_by_hand(rho, label):
    pos = [(0.0, 0.0), (0.006, 0.002)]
    eps = 0.2
    got = forces(pos, rho, eps)
    want = hand_force(pos, rho, eps, 4, 0.01)
    np.testing.assert_allclose(got[0, :2], want, rtol=1e-12)
    np.testing.assert_allclose(got[1, :2], -want, rtol=1e-12)   # central, equal and opposite
    # always repulsive: the force on 0 points away from 1
    assert want @ np.subtract(pos[0], pos[1]) > 0


def test_negative_pressure_value():
    # both at rho = 990: p = B((0.99)^7 - 1) = 14285.71 * (-0.0679346) = -970.50 Pa, B = c0^2 rho0 / 7
    p = tait_p(990.0, C0)
    assert p == pytest.approx(100.0 * 1000.0 / 7.0 * (0.99**7 - 1), rel=1e-12)
    assert p == pytest.approx(-970.50, abs=0.01)
    pos = [(0.0, 0.0), (0.0, DS)]          # at r = ds, f = 1
    got = forces(pos, [990.0, 990.0], 0.2)
    # R = 2 * 0.2 * 970.50 / 990^2 = 3.9609e-4 m^5/(kg s^2); dW/dr(ds) = -12*5/pi*0.01*0.02^2/0.03^6 = -104794
    r_ab = 2 * 0.2 * abs(p) / 990.0**2
    assert got[0, 1] == pytest.approx(-M * M * r_ab * (-104793.8) * (-1.0), rel=1e-5)
    assert got[0, 1] < 0


def test_eps_pos_keyword_and_exponent():
    pos = [(0.0, 0.0), (0.008, 0.0)]
    rho = [1004.0, 1002.0]
    np.testing.assert_allclose(forces(pos, rho, 0.2, eps_pos=0.05)[0, :2], hand_force(pos, rho, 0.2, 4, 0.05),
                               rtol=1e-12)
    np.testing.assert_allclose(forces(pos, rho, 0.2, n=2)[0, :2], hand_force(pos, rho, 0.2, 2, 0.01), rtol=1e-12)
    assert np.all(forces(pos, rho, 0.2, eps_pos=0.0) == 0.0)


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    off = run_tank_state("sph/artstress", "pair_coeff * * sph/artstress 1000 14 0.0 4 0.03 0.01 0.0")
    for a, b in zip(plain, off):
        assert np.array_equal(a, b)
    on = run_tank_state("sph/artstress", "pair_coeff * * sph/artstress 1000 14 0.2 4 0.03 0.01")
    assert not np.array_equal(plain[0], on[0])


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, "sph/artstress", "pair_coeff * * sph/artstress 1000 14 0.2 4 0.03 0.01")
