"""fix sph/shepard (periodic Shepard density re-initialisation): value on three particles by hand,
'off' = plain LAMMPS bit-for-bit, 1-vs-2-rank agreement."""
import numpy as np

import pytest

from lmpsed.engine import Engine
from test_sph_common import assert_rank_agreement, by_id, few_particles, lucy_w, run_tank_state

H, M = 0.03, 0.1
POS = [(0.0, 0.0), (0.01, 0.0), (0.004, 0.011)]
RHO = [1000.0, 1010.0, 995.0]


def density_after(nfreq, steps):
    with Engine() as e:
        few_particles(e, POS, RHO, mass=M)
        e.commands(f"""
pair_style zero {H}
pair_coeff * *
fix 1 all sph
fix 2 all sph/shepard {nfreq} {H}
timestep 1e-4
run {steps}
""")
        return by_id(e, "rho").copy()


def test_three_particles_by_hand():
    pos, rho = np.array(POS), np.array(RHO)
    num = np.zeros(3)
    den = np.zeros(3)
    for i in range(3):
        for j in range(3):
            w = lucy_w(np.linalg.norm(pos[i] - pos[j]), H)
            num[i] += M * w
            den[i] += M / rho[j] * w
    # particle 0 by hand: W(0) = 5/(pi h^2) = 1768.4 m^-2
    assert lucy_w(0.0, H) == pytest.approx(1768.39, rel=1e-5)
    np.testing.assert_allclose(density_after(1, 1), num / den, rtol=1e-12)
    # not on steps that are not multiples of N, never at set-up
    np.testing.assert_array_equal(density_after(5, 4), RHO)
    np.testing.assert_array_equal(density_after(1, 0), RHO)
    # a uniform density is left unchanged
    with Engine() as e:
        few_particles(e, POS, [1000.0] * 3, mass=M)
        e.commands(f"pair_style zero {H}\npair_coeff * *\nfix 1 all sph\nfix 2 all sph/shepard 1 {H}\nrun 1")
        np.testing.assert_allclose(by_id(e, "rho"), 1000.0, rtol=1e-14)


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    off = run_tank_state(extra="fix sh all sph/shepard 0 0.03")
    for a, b in zip(plain, off):
        assert np.array_equal(a, b)
    on = run_tank_state(extra="fix sh fluid sph/shepard 20 0.03")
    assert not np.array_equal(plain[2], on[2])


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, "", "fix sh fluid sph/shepard 20 0.03")
