"""The shear viscosity of the SPH fluid, measured in plane Poiseuille flow (2D, and 3D for (4.25)): a channel
of width H between three rows of fixed wall particles, periodic along the flow, driven by a uniform body force g_x, started from
rest and run to steady state (the slowest mode has decayed to < 0.5 %). The steady profile is the parabola
u(y) = g_x / (2 nu) y (H - y); its curvature gives nu independently of the wall's slip, which shifts it by a
constant (the fit's intercept).

* Morris' laminar viscosity (LAMMPS sph/taitwater/morris, mu): nu = mu / rho within 2 %.
* The artificial viscosity (4.25) (LAMMPS sph/taitwater, alpha), 2D and 3D: nu = alpha h c_s / (4 (dim + 2))
  within 8 %, half of Monaghan's all-pairs value (lmpsed.physics.artificial_kinematic_viscosity), since (4.25)
  acts on approaching pairs only. Measured 0.963 (2D) and 0.956 (3D, a 6 x 6 mm periodic cross-section) of the half.
About 40 s on one core for the three (3D: 30 s). (At 1/5 of this viscosity the still channel at zero pressure loses
particles: the tensile instability of weakly compressible SPH without a background pressure.)
"""
import math

import numpy as np
import pytest

import lmpsed.physics as ph
from lmpsed.engine import Engine
from test_sph_common import by_id

H, DS, C0, RHO0, LX = 0.02, 0.001, 24.0, 1000.0, 0.01
HS = 1.5 * DS                    # thesis smoothing length; LAMMPS support 2 HS
NU = 1.125e-3                    # m^2/s for the Morris run (= the artificial one at alpha 0.5): H^2 / nu = 0.36 s
U_MAX = 0.05


def poiseuille(style, coeff, nu_expected, t_end, dim=2):
    """Steady profile of the channel (walls normal to the last axis) driven for the parabola u_max = U_MAX at
    nu_expected; returns the fitted (curvature-) viscosity. 3D: a 6 x 6 mm periodic cross-section."""
    gx = U_MAX * 8.0 * nu_expected / H**2
    dt = 0.125 * HS / C0
    if dim == 2:
        box = f"block 0 {LX} {-4 * DS} {H + 4 * DS} {-DS / 2} {DS / 2}"
        slab = lambda a, b: f"block INF INF {a} {b} INF INF"
        boundary, lattice = "p f p", f"sq {DS} origin 0.5 0.5 0.0"
    else:
        box = f"block 0 0.006 0 0.006 {-4 * DS} {H + 4 * DS}"
        slab = lambda a, b: f"block INF INF INF INF {a} {b}"
        boundary, lattice = "p p f", f"sc {DS} origin 0.5 0.5 0.5"
    with Engine() as e:
        e.commands(f"""
dimension {dim}
units si
atom_style sph
atom_modify map array
boundary {boundary}
region box {box}
create_box 2 box
lattice {lattice}
region fl {slab(0, H)} units box
region wl {slab(-3 * DS, 0)} units box
region wh {slab(H, H + 3 * DS)} units box
create_atoms 1 region fl
create_atoms 2 region wl
create_atoms 2 region wh
group fluid type 1
group wall type 2
mass * {RHO0 * DS**dim}
set group all sph/rho {RHO0}
pair_style {style}
pair_coeff * * {RHO0} {C0} {coeff} {2 * HS}
fix gx fluid addforce {gx * RHO0 * DS**dim} 0 0
fix int fluid sph
fix wal wall sph/stationary
timestep {dt}
run {int(round(t_end / dt))}
""")
        x, v, ty = by_id(e, "x"), by_id(e, "v"), by_id(e, "type")
    f = ty == 1
    y, u = x[f, dim - 1], v[f, 0]
    k = np.floor(y / DS).astype(int)
    ys = np.array([y[k == kk].mean() for kk in np.unique(k)])
    us = np.array([u[k == kk].mean() for kk in np.unique(k)])
    shape = ys * (H - ys) / 2.0                 # u = (g_x / nu) shape + slip
    slope, slip = np.polyfit(shape, us, 1)
    assert abs(slip) < 0.2 * us.max()           # a parabola with a small wall slip, not plug flow
    assert np.max(np.abs(slope * shape + slip - us)) < 0.02 * us.max()     # and parabolic to 2 %
    return gx / slope


def test_morris_viscosity_is_mu_over_rho():
    nu = poiseuille("sph/taitwater/morris", RHO0 * NU, NU, t_end=0.5)      # exp(-pi^2 nu t / H^2) = 1e-6
    assert nu == pytest.approx(NU, rel=0.02)


@pytest.mark.parametrize("dim", [2, 3])
def test_artificial_viscosity_acts_on_approaching_pairs_only(dim):
    alpha = 0.5
    nu_half = ph.artificial_kinematic_viscosity(alpha, HS, C0, dim=dim)
    assert nu_half == pytest.approx(alpha * HS * C0 / (4.0 * (dim + 2)), rel=1e-12)
    assert ph.artificial_kinematic_viscosity(alpha, HS, C0, dim=dim, approaching_only=False) == pytest.approx(2 * nu_half)
    # lmpsed hands LAMMPS alpha / 2 with its support 2h (builder: lammps_alpha); t_end: slowest mode < 0.5 %
    t_end = 5.5 * H**2 / (math.pi**2 * nu_half)
    nu = poiseuille("sph/taitwater", alpha / 2.0, nu_half, t_end=t_end, dim=dim)
    print(f"artificial viscosity ({dim}D): measured nu = {nu:.4g}, half-Monaghan {nu_half:.4g}, ratio {nu / nu_half:.3f}")
    assert nu == pytest.approx(nu_half, rel=0.08)
    assert nu < 0.6 * ph.artificial_kinematic_viscosity(alpha, HS, C0, dim=dim, approaching_only=False)
