"""pair sph/split and fix sph/hydrostatic (the hydrostatic pressure taken out of the SPH pairs and added back
as a body force): the hydrostatic column by hand, the pair term on a few particles (with sph/taitwater it
equals the pressure force of p - p_H), the body forces on fluid particles and on a grain sphere by hand,
and 1-vs-2-rank agreement."""
import math

import numpy as np
import pytest

from lmpsed.engine import Engine
from test_sph_common import assert_rank_agreement, by_id, few_particles, lucy_dwdr, tait_p

H = 0.03
C0 = 10.0
RHO0 = 1000.0
G = 9.81
ZS = 0.1          # water level
M = 0.1
B = C0**2 * RHO0 / 7.0
SPLIT = f"{ZS} {RHO0} {C0} 0 -{G} 0"


def p_hyd(y):
    """Tait-consistent column: dp/dd = rho(p) g, p = 0 at the surface (sph_common.h)."""
    d = np.maximum(ZS - np.asarray(y, float), 0.0)
    return B * ((1 + 6 / 7 * RHO0 * G * d / B) ** (7 / 6) - 1)


def rho_hyd(y):
    d = np.maximum(ZS - np.asarray(y, float), 0.0)
    return RHO0 * (1 + 6 / 7 * RHO0 * G * d / B) ** (1 / 6)


def test_column_by_hand():
    # 5 cm below the surface, c0 = 10 m/s: a d = (6/7) 1000 9.81 0.05 / 14285.71 = 0.0294300,
    # p_H = B (1.02943^(7/6) - 1) = 491.693 Pa (rho0 g d = 490.5 Pa), rho_H = 1000 (1.02943)^(1/6) = 1004.846
    assert p_hyd(0.05) == pytest.approx(491.693, abs=1e-3)
    assert rho_hyd(0.05) == pytest.approx(1004.846, abs=1e-3)
    # it is hydrostatic: dp_H/dy = -rho_H g, and p_H = tait_p(rho_H)
    y, dy = 0.03, 1e-6
    assert (p_hyd(y + dy) - p_hyd(y - dy)) / (2 * dy) == pytest.approx(-rho_hyd(y) * G, rel=1e-8)
    assert tait_p(rho_hyd(y), C0) == pytest.approx(p_hyd(y), rel=1e-12)
    assert p_hyd(0.12) == 0.0 and rho_hyd(0.12) == RHO0


POS = [(0.0, 0.05), (0.01, 0.052), (-0.004, 0.062), (0.008, 0.095), (0.002, 0.104)]   # the last above ZS
RHO = [1004.0, 1005.3, 1003.2, 1000.6, 1000.0]


def forces(pair, coeffs, extra=""):
    with Engine() as e:
        few_particles(e, POS, RHO, mass=M)
        e.commands(f"pair_style {pair}\n{coeffs}\n{extra}\nrun 0")
        return by_id(e, "f")[:, :2].copy()


def pair_sum(pressure):
    """sum_j -m^2 (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij for the given particle pressures."""
    pos, rho = np.array(POS), np.array(RHO)
    f = np.zeros((len(rho), 2))
    for i in range(len(rho)):
        for j in range(len(rho)):
            d = pos[i] - pos[j]
            r = np.linalg.norm(d)
            if i == j or r >= H:
                continue
            f[i] -= M * M * (pressure[i] / rho[i]**2 + pressure[j] / rho[j]**2) * lucy_dwdr(r, H) * d / r
    return f


def test_split_pair_by_hand():
    """sph/split alone: the opposite of the hydrostatic part of the pairwise pressure force."""
    got = forces(f"sph/split {SPLIT}", f"pair_coeff 1 1 {H}")
    want = -pair_sum(p_hyd(np.array(POS)[:, 1]))
    assert np.abs(want).max() > 1e-3
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-14)
    assert np.abs(got.sum(axis=0)).max() < 1e-12 * np.abs(got).max()    # pairwise: momentum conserved


def test_taitwater_plus_split_is_pressure_force_of_p_prime():
    got = forces(f"hybrid/overlay sph/taitwater sph/split {SPLIT}",
                 f"pair_coeff * * sph/taitwater {RHO0} {C0} 0.0 {H}\npair_coeff * * sph/split {H}")
    p_prime = tait_p(np.array(RHO), C0) - p_hyd(np.array(POS)[:, 1])
    np.testing.assert_allclose(got, pair_sum(p_prime), rtol=1e-10, atol=1e-13)


def test_fix_hydrostatic_fluid_by_hand():
    """-m grad p_H / rho = m rho_H g / rho upwards below the surface, nothing above."""
    got = forces("zero 0.01", "pair_coeff * *", f"fix hs all sph/hydrostatic {SPLIT}")
    y = np.array(POS)[:, 1]
    want = np.where(y < ZS, M * rho_hyd(y) * G / np.array(RHO), 0.0)
    np.testing.assert_allclose(got[:, 1], want, rtol=1e-12)
    assert np.all(got[:, 0] == 0.0) and got[-1, 1] == 0.0
    assert got[0, 1] == pytest.approx(M * G * 1004.846 / 1004.0, rel=1e-6)   # 5 cm deep, rho_H = 1004.846


def grain_forces(dim, r, ys, keywords):
    """Vertical force of fix sph/hydrostatic ... grain [keywords] on spheres of radius r at heights ys, and the
    fix's total."""
    with Engine() as e:
        e.commands(f"""
dimension {dim}
units si
atom_style sphere
atom_modify map array
boundary f f {'p' if dim == 2 else 'f'}
region box block -1 1 -1 1 {-0.01 if dim == 2 else -1} {0.01 if dim == 2 else 1}
create_box 1 box
pair_style zero 0.01
pair_coeff * *
""")
        for k, y in enumerate(ys):
            e.command(f"create_atoms 1 single {0.1 * k} {y} 0.0")
        e.command(f"set type 1 diameter {2 * r}")
        e.command(f"fix hs all sph/hydrostatic {ZS} {RHO0} {C0} 0 -{G} 0 grain{keywords}")
        e.command("run 0")
        return by_id(e, "f")[:, 1].copy(), e.lmp.extract_fix("hs", 0, 1, 1)


@pytest.mark.parametrize("dim", [2, 3])
def test_fix_hydrostatic_grain_buoyancy(dim):
    """Archimedes on the submerged part of a sphere (3D) or circle (2D, per unit length), r = 0.015 m:
    centre at the surface -> half the volume at rho0; centre 0.05 m deep -> the whole volume at rho_H;
    above the surface -> 0; lowest point 0.5 r below the surface -> a cap of height r/2."""
    r = 0.015
    ys = [ZS, ZS - 0.05, ZS + 0.02, ZS + r / 2]
    fy, total = grain_forces(dim, r, ys, "")
    if dim == 3:
        vol, cap = 4 / 3 * math.pi * r**3, math.pi * (r / 2) ** 2 * (3 * r - r / 2) / 3
    else:
        vol, cap = math.pi * r**2, r**2 * math.acos(0.5) - (r / 2) * math.sqrt(2 * r * (r / 2) - (r / 2) ** 2)
    want = [RHO0 * G * vol / 2, rho_hyd(ZS - 0.05) * G * vol, 0.0, RHO0 * G * cap]
    np.testing.assert_allclose(fy, want, rtol=1e-12)
    assert total == pytest.approx(sum(want), rel=1e-12)


@pytest.mark.mpi
def test_one_vs_two_ranks(tmp_path):
    assert_rank_agreement(tmp_path, f"sph/split {SPLIT}",
                          f"pair_coeff * * sph/split {H};fix hs fluid sph/hydrostatic {SPLIT}")


def _run_case(tmp_path, case, *sets):
    import json
    import subprocess

    from conftest import ROOT, lmpsed_cmd
    args = ["run", ROOT / case, "--out", tmp_path / "run", "--quiet"]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.run(lmpsed_cmd(*args), capture_output=True, text=True, timeout=600)
    res = json.loads((tmp_path / "run" / "results.json").read_text())
    assert proc.returncode == 0 and res["status"] == "ok", proc.stdout + proc.stderr
    return res["metrics"]


PB = 300.0     # background pressure for the tests below: the ramp runs from p_H = 150 to 450 Pa (1.5 .. 4.6 cm)


def ramp(ph, pb=PB):
    """p_R = S(p_H - pb): 0 below -D, (x + D)^2 / (4 D) within |x| < D, x above, D = pb / 2 (sph_common.h)."""
    x, d = np.asarray(ph, float) - pb, pb / 2
    return np.where(x <= -d, 0.0, np.where(x >= d, x, (x + d) ** 2 / (4 * d)))


def ramp_slope(ph, pb=PB):
    x, d = np.asarray(ph, float) - pb, pb / 2
    return np.where(x <= -d, 0.0, np.where(x >= d, 1.0, (x + d) / (2 * d)))


def test_background_ramp_is_c1_and_keeps_pb_at_depth():
    ph = np.linspace(0.0, 1000.0, 100001)
    pr = ramp(ph)
    assert np.all(ph - pr >= -1e-12)                         # the pairs never keep less than nothing
    assert np.all(pr[ph <= PB / 2] == 0.0)                   # near the surface: the whole pressure stays
    np.testing.assert_allclose((ph - pr)[ph >= 1.5 * PB], PB)  # deep: the background pb stays
    np.testing.assert_allclose(np.gradient(pr, ph), ramp_slope(ph), atol=2e-4)   # C1: the slope is continuous


def test_split_pair_with_background_by_hand():
    """sph/split ... background pb removes p_R instead of p_H (the particles lie 0.5 .. 5 cm deep: on both
    sides of the ramp's ends)."""
    got = forces(f"sph/split {SPLIT} background {PB}", f"pair_coeff 1 1 {H}")
    ph = p_hyd(np.array(POS)[:, 1])
    assert ramp(ph).min() == 0.0 and (ph - ramp(ph)).max() == pytest.approx(PB)
    want = -pair_sum(ramp(ph))
    assert np.abs(want).max() > 1e-3
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-14)


def test_fix_hydrostatic_fluid_with_background_by_hand():
    """-m grad p_R / rho = S'(p_H - pb) m rho_H g / rho."""
    got = forces("zero 0.01", "pair_coeff * *", f"fix hs all sph/hydrostatic {SPLIT} background {PB}")
    y = np.array(POS)[:, 1]
    want = np.where(y < ZS, ramp_slope(p_hyd(y)) * M * rho_hyd(y) * G / np.array(RHO), 0.0)
    assert 0 < want.min() < want.max() or 0 < np.sort(want)[-1]
    np.testing.assert_allclose(got[:, 1], want, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("dim", [2, 3])
def test_fix_hydrostatic_grain_with_background_by_hand(dim):
    """Grain: rho_H(centre) g times the volume weighted by S' (Gauss quadrature in the plugin; here a fine
    trapezoid rule): a sphere straddling the ramp, one below it (the whole volume), one near the surface (0)."""
    r = 0.015
    ys = [ZS - 0.03, ZS - 0.08, ZS + 0.002]
    fy = grain_forces(dim, r, ys, f" background {PB}")[0]
    want = []
    for yc in ys:
        s = np.linspace(-r, r, 200001)
        area = 2 * np.sqrt(r * r - s * s) if dim == 2 else math.pi * (r * r - s * s)
        y = yc + s
        w = np.where(y < ZS, ramp_slope(p_hyd(y)), 0.0)
        want.append(rho_hyd(yc) * G * np.trapezoid(area * w, s))
    vol = math.pi * r**2 if dim == 2 else 4 / 3 * math.pi * r**3
    assert want[1] == pytest.approx(rho_hyd(ys[1]) * G * vol, rel=1e-6) and want[2] == 0.0
    assert 0.1 * want[1] < want[0] < 0.9 * want[1]
    np.testing.assert_allclose(fy, want, rtol=2e-5, atol=1e-9)


@pytest.mark.parametrize("background", [0.0, 300.0])
def test_split_tank_stays_hydrostatic(tmp_path, background):
    """The still 2D tank (ds = 0.01 m, particle bottom) with the split: the pressure, now p' in the pairs plus
    p_H as a body force, stays hydrostatic within 2 % of rho g H, and the water stays still; also with a
    background pressure of 300 Pa kept in the pairs (split level 3 cm below the surface of the 0.1 m tank)."""
    m = _run_case(tmp_path, "cases/hydrostatic/tank_2d.toml", "fluid.spacing=0.01", "tank.bottom=particles",
                  "fluid.hydrostatic_split=true", f"fluid.hydrostatic_split_background={background}")
    print({k: v for k, v in m.items() if not k.startswith("pressure_line")})
    assert m["pressure_error_max_pct"] <= 2.0
    assert m["particles_outside_walls"] == 0 and m["mass_conserved_exactly"]
    # measured kinetic energy at 2 s: 2.6e-8 J without background, 6.9e-5 J with 300 Pa kept in the pairs,
    # 1.8e-4 J without the split (the pairs' pressure noise grows with the pressure they carry)
    assert m["kinetic_energy_end_j"] < (1e-6 if background == 0 else 1e-5) * m["energy_start_j"]


@pytest.mark.parametrize("background", [0.0, 300.0])
def test_split_buoyancy_of_a_resolved_sphere(tmp_path, background):
    """Buoyancy case A (2D, rho_s = 2800, ds = 0.01 m) with boundary particles and the split: the load cell
    reads the submerged weight (3.43) within 0.5 % (measured -0.14 %). The hydrostatic part is Archimedes on
    the grain by construction; what is tested is that the rest (the pairs with p' at the surface particles,
    extrapolated with fix sph/moving hydro) adds no net force in still water. Also with a background pressure."""
    m = _run_case(tmp_path, "cases/buoyancy/A2d_rho2800_ds0.01.toml", "coupling.method=boundary_particles",
                  "tank.bottom=particles", "fluid.hydrostatic_split=true",
                  f"fluid.hydrostatic_split_background={background}")
    print(m["error_pct"], m["load_cell_force"], m["submerged_weight_exact"])
    # with 300 Pa kept in the pairs (the sphere, 3.5-6.5 cm deep, lies mostly below the ramp): measured
    # +1.82 %, between the split alone and the boundary-particle coupling without the split (-3.16 %,
    # docs/buoyancy.md): the pairs' discretisation error now acts with the background pressure
    assert abs(m["error_pct"]) <= (0.5 if background == 0 else 2.5)
