"""The builder's spatial search (k-d tree) selects exactly the particles the all-pairs comparison selects, with
periodic images; the data file's fast formatting writes the same text as per-value f-strings; a system without
its arrays keeps its counts; the boundary-particle grain's surface particles stand for its volume."""
import math

import numpy as np
import pytest

from lmpsed.builder import FLUID, System, _within
from lmpsed.deck import data_file


def _system(x, periodic, lo=(0.0, 0.0, 0.0), hi=(1.0, 0.5, 0.8), dim=3):
    n = len(x)
    return System(dim, list(lo[:dim]), list(hi[:dim]), list(periodic[:dim]), x, np.full(n, FLUID), np.zeros(n),
                  np.full(n, 1e-3), np.full(n, 1000.0), derived={"spacing": 0.01})


def _brute(system, cand, centers, radii):
    d = system.dimension
    period = np.array([(b - a) if p else 0.0 for a, b, p in zip(system.box_lo, system.box_hi, system.periodic)])
    out = np.zeros(len(system.x), bool)
    for c, r in zip(centers, radii):
        dx = system.x[:, :d] - np.asarray(c)[:d]
        dx -= period * np.round(dx / np.where(period > 0, period, 1.0))
        out |= np.isin(np.arange(len(system.x)), cand) & (np.sum(dx ** 2, axis=1) < r * r)
    return out


@pytest.mark.parametrize("periodic", [(False, False, False), (True, False, False), (True, True, False)])
def test_within_equals_all_pairs_with_periodic_images(periodic):
    rng = np.random.default_rng(7)
    hi = np.array([1.0, 0.5, 0.8])
    x = rng.random((20000, 3)) * hi
    # a lattice too: points exactly on a sphere's surface (distance == r) must be left out, as by "<"
    g = np.stack(np.meshgrid(*(np.arange(0.025, h, 0.05) for h in hi), indexing="ij"), -1).reshape(-1, 3)
    x = np.vstack([x, g])
    system = _system(x, periodic)
    centers = np.vstack([rng.random((40, 3)) * hi, [[0.0, 0.25, 0.4], [0.99, 0.01, 0.3], [0.525, 0.275, 0.425]]])
    radii = np.concatenate([rng.uniform(0.01, 0.08, 40), [0.07, 0.05, 0.1]])
    cand = np.flatnonzero(rng.random(len(x)) < 0.7)
    got = _within(system, cand, centers, radii)
    want = _brute(system, cand, centers, radii)
    assert got.sum() > 100
    assert np.array_equal(got, want)
    if periodic[0]:     # the grain at x = 0 takes water from the far end of the box (its periodic image)
        assert np.any(got & (x[:, 0] > 0.9))


def test_within_2d_and_empty():
    x = np.array([[0.05, 0.05, 0.0], [0.95, 0.05, 0.0], [0.5, 0.5, 0.0]])
    s = _system(x, (True, False), lo=(0.0, 0.0), hi=(1.0, 1.0), dim=2)
    assert _within(s, np.arange(3), [[0.0, 0.05, 0.0]], [0.06]).tolist() == [True, True, False]
    assert not _within(s, np.arange(0), [[0.0, 0.05, 0.0]], [0.06]).any()
    assert not _within(s, np.arange(3), np.zeros((0, 3)), np.zeros(0)).any()


def _data_file_fstrings(system):
    # the former per-value f-string form of data_file's rows
    vol = np.where(system.diameter > 0, 4.0 / 3.0 * np.pi * (system.diameter / 2) ** 3, 1.0)
    dens = system.mass / vol
    return [f"{i + 1} {t} {x[0]:.12g} {x[1]:.12g} {x[2]:.12g} {dia:.10g} {de:.12g} {r:.12g} 0 1"
            for i, (t, x, dia, de, r) in enumerate(zip(system.type, system.x, system.diameter, dens, system.rho))]


def test_data_file_rows_equal_fstrings():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(500, 3)) * [1.0, 1e-7, 3e5]
    s = _system(x, (False, False, False))
    s.diameter[::7] = rng.random(len(s.diameter[::7])) * 0.01
    s.rho = rng.random(500) * 1000.0
    s.v = rng.normal(size=(500, 3))
    text = data_file(s).splitlines()
    start = text.index("Atoms # hybrid") + 2
    assert text[start:start + 500] == _data_file_fstrings(s)
    vstart = text.index("Velocities") + 2
    assert text[vstart] == f"1 {s.v[0, 0]:.12g} {s.v[0, 1]:.12g} {s.v[0, 2]:.12g} 0 0 0"


def test_without_arrays_keeps_counts():
    s = _system(np.zeros((5, 3)), (False, False, False))
    light = s.without_arrays()
    assert len(light.x) == 0 and light.counts == s.counts == {"fluid": 5, "boundary": 0, "grains": 0, "total": 5}


def test_within_leaves_out_the_sphere_itself():
    # distances exact in binary: a particle at exactly r from the centre is not inside (as the all-pairs "<")
    x = np.array([[0.5, 0.25, 0.5], [0.75, 0.25, 0.5], [0.25, 0.25, 0.5], [0.5, 0.25, 0.25 + 2 ** -20]])
    s = _system(x, (True, False, False))
    assert _within(s, np.arange(4), [[0.5, 0.25, 0.5]], [0.25]).tolist() == [True, False, False, True]



@pytest.mark.parametrize("dim, r_ds, expected", [
    (2, 3.0, math.pi * 9.0),                       # shells at 2.5, 1.5, 0.5 ds: the disc filled
    (2, 6.0, math.pi * (36.0 - 9.0)),              # 5.5, 4.5, 3.5 ds, then the kernel support: a core of 3 ds
    (2, 4.3, math.pi * (4.3 ** 2 - 1.3 ** 2)),     # 3.8, 2.8, 1.8 ds: core 1.3 ds
    (3, 1.5, 4.0 / 3.0 * math.pi * 1.5 ** 3),      # a shell at 1 ds and the centre point
    (3, 3.0, 4.0 / 3.0 * math.pi * 27.0),
    (3, 6.0, 4.0 / 3.0 * math.pi * (216.0 - 27.0))])
def test_surface_particles_stand_for_the_grains_volume(dim, r_ds, expected):
    """Boundary-particle grains (kernel support 3 ds): the volume the shells stand for is the ball's, or the
    ball less the core deeper than the support (no fluid particle reaches it), by hand; the particles lie in
    that region and their count is its volume to the shells' rounding."""
    from lmpsed.builder import surface_points, surface_volume
    ds = 0.005
    r = r_ds * ds
    vol = surface_volume(r, ds, dim, 3.0 * ds)
    assert vol == pytest.approx(expected * ds ** dim, rel=1e-12)
    pts = surface_points(r, ds, dim, 3.0 * ds)
    assert np.all(np.linalg.norm(pts, axis=1) < r)
    assert abs(len(pts) * ds ** dim / vol - 1.0) < 0.12


def test_surface_particle_mass_makes_the_grain_volume_exact():
    """In the built system N m_S / rho_0 equals pi r_s^2 exactly (the fluid particles' rho_0 ds^2 would leave
    28 ds^2 for 28.27 ds^2 at r_s = 3 ds), and the deck declares that mass for the surface type."""
    from pathlib import Path
    from lmpsed.builder import build_system
    from lmpsed.deck import make_deck
    from lmpsed.scenario import load_case
    case = load_case(Path(__file__).resolve().parents[1] / "cases/demo/buoyancy_2d.toml")
    system = build_system(case)
    S = system.surface_type
    m = system.mass[system.type == S]
    assert len(m) == 28 and np.allclose(m, m[0])
    assert len(m) * m[0] / case.fluid.rest_density == pytest.approx(math.pi * 0.015 ** 2, rel=1e-12)
    assert abs(system.derived["surface_volume_error"][0]) < 1e-12
    assert f"mass {S} {m[0]:.12g}" in make_deck(system).setup
