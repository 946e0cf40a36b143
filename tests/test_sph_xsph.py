"""fix sph/xsph (XSPH, thesis 4.32): displacement of three particles by hand, 'off' = plain LAMMPS
bit-for-bit, 1-vs-2-rank agreement."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import assert_rank_agreement, by_id, few_particles, lucy_w, run_tank_state

H, M, DT = 0.03, 0.1, 1.0e-4
POS = [(0.0, 0.0), (0.01, 0.0), (0.004, 0.011)]
RHO = [1000.0, 1010.0, 995.0]
VEL = [(0.0, 0.0), (1.0, 0.0), (0.0, -2.0)]


def one_step(eps, steps=1):
    with Engine() as e:
        few_particles(e, POS, RHO, vel=VEL, mass=M)
        e.commands(f"""
pair_style zero {H}
pair_coeff * *
fix 1 all sph
{'' if eps is None else f'fix 2 all sph/xsph {eps} {H}'}
timestep {DT}
run {steps}
""")
        return by_id(e, "x")[:, :2].copy()


def test_three_particles_by_hand():
    # no forces: fix sph alone moves x by dt v; XSPH adds dt * eps sum_j m_j (v_j - v_i) / rho_ij W_ij
    eps = 0.5
    got = one_step(eps) - one_step(None)
    pos, vel, rho = np.array(POS), np.array(VEL), np.array(RHO)
    want = np.zeros((3, 2))
    for i in range(3):
        for j in range(3):
            if i != j:
                r = np.linalg.norm(pos[i] - pos[j])
                want[i] += eps * M * (vel[j] - vel[i]) / (0.5 * (rho[i] + rho[j])) * lucy_w(r, H)
    want *= DT
    # particle 0 by hand: W(0.01) = 5/(pi 0.03^2) (1+1)(2/3)^3 = 1047.93 m^-2; Delta u_0,x = 0.5 * 0.1 * (1 - 0)
    # / 1005 * 1047.93 = 0.052136 m/s (particle 2 moves in y only)
    w01 = 5 / np.pi / H**2 * 2 * (2 / 3) ** 3
    assert w01 == pytest.approx(1047.93, rel=1e-5)
    assert want[0, 0] == pytest.approx(DT * 0.5 * 0.1 / 1005.0 * w01, rel=1e-12)
    assert want[0, 0] / DT == pytest.approx(0.052136, rel=1e-4)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-18)
    # momentum-like sum: equal masses, symmetric weights -> the corrections sum to zero
    assert np.abs(want.sum(0)).max() < 1e-15


def test_vector_output_and_off():
    with Engine() as e:
        few_particles(e, POS, RHO, vel=VEL, mass=M)
        e.commands(f"""
pair_style zero {H}
pair_coeff * *
fix 1 all sph
fix 2 all sph/xsph 0.5 {H}
run 0
""")
        assert e.lmp.extract_fix("2", 0, 1, 0) > 0.0
    np.testing.assert_array_equal(one_step(0.0, steps=3), one_step(None, steps=3))


def test_off_is_plain_lammps_bitwise():
    plain = run_tank_state()
    off = run_tank_state(extra="fix xs fluid sph/xsph 0.0 0.03")
    for a, b in zip(plain, off):
        assert np.array_equal(a, b)
    on = run_tank_state(extra="fix xs fluid sph/xsph 0.5 0.03")
    assert not np.array_equal(plain[0], on[0])


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, "", "fix xs fluid sph/xsph 0.5 0.03")
