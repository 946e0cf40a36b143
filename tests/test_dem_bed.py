"""Bed preparation: a small bed settles to rest, packs like spheres do, and round-trips through its file."""
import math

import numpy as np

from lmpsed.dem.bed import BedSpec, bed_statistics, load_bed, prepare_bed, save_bed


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
