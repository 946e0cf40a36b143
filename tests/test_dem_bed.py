"""Bed preparation: a small bed settles to rest, packs like spheres do, and round-trips through its file."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lmpsed.dem.bed import BedSpec, bed_statistics, load_bed, prepare_bed, save_bed

MPIRUN = Path(sys.executable).parent / "mpirun"


def test_small_bed_settles_to_rest_and_saves(tmp_path):
    spec = BedSpec(count=150, length=0.06, width=0.06, max_time=1.0)
    bed = prepare_bed(spec)
    assert bed.info["at_rest"] and bed.ke_per_grain < bed.ke_threshold
    assert np.all(bed.positions[:, 2] - bed.radii > -0.05 * spec.diameter)   # nothing through the floor
    assert 0.3 < bed.porosity < 0.55       # random/loose sphere packings: 0.36-0.45, plus wall effects
    vs = np.sum(4 / 3 * math.pi * bed.radii ** 3)
    assert abs(bed.height - vs / (spec.length * spec.width * (1 - bed.porosity))) < 1e-12
    save_bed(bed, tmp_path / "bed.npz")
    back = load_bed(tmp_path / "bed.npz")
    assert np.array_equal(back.positions, bed.positions) and back.porosity == bed.porosity


def test_statistics_of_a_simple_cubic_packing():
    d = 0.01
    g = (np.arange(10) + 0.5) * d
    x, y, z = np.meshgrid(g, g, g[:6], indexing="ij")
    st = bed_statistics(np.column_stack([x.ravel(), y.ravel(), z.ravel()]), np.full(600, d / 2), 0.1, 0.1, d)
    assert abs(st["height"] - 0.06) < 1e-12
    assert abs(st["porosity"] - (1 - math.pi / 6)) < 1e-9          # 0.476
    assert abs(st["porosity_bulk"] - (1 - math.pi / 6)) < 0.02


_MPI_SCRIPT = """
import sys, json
from lmpsed.dem.bed import BedSpec, prepare_bed, save_bed
from lmpsed.engine import is_root, nprocs
bed = prepare_bed(BedSpec(count=150, length=0.06, width=0.06, max_time=1.0))
save_bed(bed, sys.argv[1])
if is_root():
    print(json.dumps({"ranks": nprocs(), "n": len(bed.radii), "at_rest": bed.info["at_rest"]}))
"""


@pytest.mark.mpi
def test_bed_preparation_on_two_ranks(tmp_path):
    # every rank gathers the whole bed (gather_atoms); rank 0 writes it; same packing statistics as 1 rank
    out = {}
    for n in (1, 2):
        path = tmp_path / f"bed{n}.npz"
        proc = subprocess.run([str(MPIRUN), "-np", str(n), sys.executable, "-c", _MPI_SCRIPT, str(path)],
                              capture_output=True, text=True, timeout=300,
                              env=dict(os.environ, OMP_NUM_THREADS="1"))
        assert proc.returncode == 0, proc.stdout + proc.stderr
        info = json.loads(proc.stdout.strip().splitlines()[-1])
        assert info == {"ranks": n, "n": 150, "at_rest": True}
        out[n] = load_bed(path)
    b1, b2 = out[1], out[2]
    assert len(b2.radii) == 150 and np.all(np.isfinite(b2.positions))
    assert len(np.unique(np.round(b2.positions, 6), axis=0)) == 150        # all grains, none twice
    assert np.all(b2.positions[:, 2] - b2.radii > -0.05 * 0.01)
    # DEM is chaotic: summation order differs between 1 and 2 ranks, so compare the packing, not positions
    assert abs(b2.porosity - b1.porosity) < 0.03 and abs(b2.height - b1.height) < 0.003
