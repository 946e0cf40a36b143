"""MPI: pair mlj and fix wall/mlj give the same forces, torques and energies on 1 and 2 ranks and with
newton on and off, for a few hundred particles straddling a processor boundary (and a periodic one)."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
MPIRUN = Path(sys.executable).parent / "mpirun"


def run_script(np_, out):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [str(MPIRUN), "-np", str(np_), sys.executable, str(HERE / "_mlj_mpi_script.py"), str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=HERE)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return dict(np.load(out))


@pytest.mark.mpi
def test_forces_identical_1_and_2_ranks_newton_on_off(tmp_path):
    r1 = run_script(1, tmp_path / "np1.npz")
    r2 = run_script(2, tmp_path / "np2.npz")
    assert len(r2["on_nlocal"]) == 2 and r2["on_nlocal"].min() > 100     # both ranks own many atoms
    ref = r1["on_f0"]
    scale = np.abs(ref).max()
    assert scale > 0
    tscale = np.abs(r1["on_t0"]).max()
    assert tscale > 0                                                     # friction torques are present
    d = r1["on_x1"] - r1["on_x0"]
    d[:, :2] -= np.round(d[:, :2] / [1.0, 0.5]) * [1.0, 0.5]
    assert np.abs(d).max() > 0.01                                         # more than the skin: rebuilds
    for r in (r1, r2):
        for newton in ("on", "off"):
            assert np.allclose(r[f"{newton}_f0"], ref, rtol=0, atol=1e-12 * scale)
            assert np.allclose(r[f"{newton}_t0"], r1["on_t0"], rtol=0, atol=1e-12 * tscale)
            assert abs(r[f"{newton}_pe0"] - r1["on_pe0"]) <= 1e-12 * abs(r1["on_pe0"])
            # 300 steps later (neighbour rebuilds, atoms migrating): trajectories agree to round-off growth
            assert np.allclose(r[f"{newton}_x1"], r1["on_x1"], rtol=0, atol=1e-12)
            assert np.allclose(r[f"{newton}_f1"], r1["on_f1"], rtol=0, atol=1e-9 * scale)
            assert np.allclose(r[f"{newton}_w1"], r1["on_w1"], rtol=0, atol=1e-9 * np.abs(r1["on_w1"]).max())
            assert abs(r[f"{newton}_pe1"] - r1["on_pe1"]) <= 1e-9 * abs(r1["on_pe1"])
