"""The deck's neighbour-list style is a speed choice only: a fluid-grain case whose grain cut-offs (granular contact
2 r_s, where there are two grains or more; MLJ D_w + r_s) exceed 1.5 times the SPH support gets per-type-pair
stencils ('neighbor ... multi'), and its forces and density rates at the first step equal those of plain binned
lists up to the summation order. A single grain has no contact pair: no pair granular (whose size-weighted list
would be a second list build) and binned lists."""
import numpy as np

from conftest import ROOT
from lmpsed.engine import Engine
from lmpsed.runner import prepare
from lmpsed.scenario import load_case

CASE = ROOT / "cases" / "settling" / "AA.toml"   # 2D, ds = 0.005 m, r_s = 3 ds: 2 r_s = 2 x the SPH support


def first_step(folder, neighbor_style=None):
    # the cylinder moved into the water (it starts above the surface), so the MLJ fluid-grain pairs are compared too
    case = load_case(CASE, ["grains.0.center=[0.075,0.3]"])
    _, deck = prepare(case, folder, str(CASE))
    setup = deck.setup_in(folder)
    if neighbor_style:
        setup = "\n".join(" ".join(l.split()[:2] + [neighbor_style]) if l.startswith("neighbor ") else l
                          for l in setup.splitlines())
    with Engine() as e:
        e.commands(setup)
        e.command("run 0")
        ids = e.lmp.numpy.extract_atom("id").copy()
        order = np.argsort(ids)
        f = e.lmp.numpy.extract_atom("f")[order].copy()
        drho = e.lmp.numpy.extract_atom("drho")[order].copy()
    return setup, f, drho


def neighbor_style(path, tmp_path):
    _, deck = prepare(load_case(path), tmp_path, str(path))
    (line,) = [ln for ln in deck.setup.splitlines() if ln.startswith("neighbor ")]
    return line.split()[-1], deck.setup


def test_contacts_choose_multi_and_a_single_grain_has_no_contact_pair(tmp_path):
    # two grains of r_s = 3 ds (a sphere on its support): contacts 2 r_s = 2 x the support -> multi
    style, setup = neighbor_style(ROOT / "cases" / "buoyancy" / "B2d_rho2800_ds0.005.toml", tmp_path / "b")
    assert style == "multi" and "granular" in next(ln for ln in setup.splitlines() if ln.startswith("pair_style"))
    # one grain: no granular; MLJ's D_w + r_s < 1.5 x the support -> bin, its type left to `* * none`
    style, setup = neighbor_style(CASE, tmp_path / "aa")
    assert style == "bin" and "granular" not in next(ln for ln in setup.splitlines() if ln.startswith("pair_style"))
    assert "pair_coeff * * none" in setup


def test_multi_lists_give_the_binned_forces(tmp_path):
    setup, f_multi, drho_multi = first_step(tmp_path / "multi", neighbor_style="multi")
    assert any(l.startswith("neighbor ") and l.split()[-1] == "multi" for l in setup.splitlines())
    _, f_bin, drho_bin = first_step(tmp_path / "bin", neighbor_style="bin")
    scale_f = np.abs(f_bin).max()
    scale_r = np.abs(drho_bin).max()
    assert scale_f > 0 and scale_r > 0
    grain = np.argmax(np.abs(f_bin[:, 1]))    # the cylinder: the MLJ forces on it dominate
    assert abs(f_bin[grain, 1]) > 1e3 * np.median(np.abs(f_bin[:, 1]))
    np.testing.assert_allclose(f_multi, f_bin, rtol=0, atol=1e-12 * scale_f)
    # drho is a sum of near-cancelling terms in the still tank: round-off reaches 2e-12 of its largest value
    np.testing.assert_allclose(drho_multi, drho_bin, rtol=0, atol=1e-10 * scale_r)
