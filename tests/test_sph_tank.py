"""Still 2D tank (0.2 x 0.1 m, ds = 0.01 m, c0 = 14 m/s, three rows of fixed wall particles, hydrostatic
initial density): density diffusion (sph/delta, default antuono) reduces the particle pressure noise,
keeps the mean density profile in place, conserves mass exactly and lets the total energy only decay."""
import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import G, by_id, pressure_noise, tait_energy, tait_p, tank_2d

DS, C0, T_END, NSNAP = 0.01, 14.0, 1.0, 10


def run(overlay="", extra=""):
    with Engine() as e:
        # dt = 0.125 (h/2)/c0: plain sph/taitwater needs this half of the usual 0.25 to stay stable here
        h, dt = tank_2d(e, ds=DS, c0=C0, overlay=overlay, extra=extra, dt=0.125 * 0.015 / C0)
        nsteps = int(round(T_END / dt)) // NSNAP
        e.command("run 0")
        m = e.lmp.numpy.extract_atom("mass")[1]
        ty = by_id(e, "type")
        f = ty == 1
        rho_start = by_id(e, "rho")[f].copy()
        y_start = by_id(e, "x")[f, 1].copy()
        noise, energy, mass = [], [], []
        for _ in range(NSNAP):
            e.command(f"run {nsteps} pre no post no")
            x, v, rho = by_id(e, "x"), by_id(e, "v"), by_id(e, "rho")
            noise.append(pressure_noise(x[f, 1], tait_p(rho[f], C0), DS))
            # kinetic + gravitational (fluid) + elastic Tait energy (fluid and wall particles)
            energy.append(m * np.sum(0.5 * np.sum(v[f] ** 2, 1) + G * x[f, 1]) + m * np.sum(tait_energy(rho, C0)))
            mass.append(m * np.count_nonzero(by_id(e, "type") == 1))
        return dict(noise=np.array(noise), energy=np.array(energy), mass=np.array(mass), natoms=e.natoms(),
                    rho_start=rho_start, y_start=y_start, rho_end=rho[f].copy(), y_end=x[f, 1].copy(), m=m)


def row_means(y, rho):
    k = np.floor(y / DS).astype(int)
    return np.bincount(k, weights=rho) / np.bincount(k)


@pytest.fixture(scope="module")
def runs():
    return run(), run("sph/delta", "pair_coeff 1 1 sph/delta 0.1 0.03 14")


def test_delta_reduces_pressure_noise(runs):
    plain, delta = runs
    n_plain = plain["noise"][NSNAP // 2:].mean()
    n_delta = delta["noise"][NSNAP // 2:].mean()
    print(f"pressure noise, t = 0.5..1 s: plain {n_plain:.1f} Pa, delta {n_delta:.1f} Pa, "
          f"factor {n_plain / n_delta:.2f} (bottom pressure {1000 * G * 0.1:.0f} Pa)")
    assert n_delta < 0.5 * n_plain


def test_delta_mass_exact_and_energy_decays(runs):
    plain, delta = runs
    for r in runs:
        assert r["natoms"] == 572
        assert np.all(r["mass"] == 200 * r["m"])      # no particle lost: mass exactly conserved
    e = delta["energy"]
    # never grows (beyond round-off of the sum ~1e-12 relative), and ends below the start
    assert np.all(np.diff(e) <= 1e-9 * abs(e[0]))
    assert e[-1] < e[0]


def test_delta_keeps_hydrostatic_profile(runs):
    plain, delta = runs
    start = row_means(delta["y_start"], delta["rho_start"])
    end = row_means(delta["y_start"], delta["rho_end"])   # rows by initial position
    # the hydrostatic density difference over the depth is 1000 g H / c0^2 = 5 kg/m3: the mean profile
    # moves by much less (no diffusion of the hydrostatic stratification)
    drift = np.abs(end - start)[:-1].max()   # top row: free surface
    print(f"max drift of the row-mean density: {drift:.4f} kg/m3")
    assert drift < 0.05 * (start[0] - start[-1])
