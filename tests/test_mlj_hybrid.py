"""pair mlj as a sub-style of hybrid/overlay: it adds exactly the closed-form MLJ force between the fluid and
the grains and nothing else; the fluid keeps its SPH style and the grains their granular style."""
import numpy as np

from _mlj_common import atom_vec, engine, header, sphere_force

RS, K, D0, DW = 0.03, 0.5, 0.01, 0.02
DS = 0.01


def forces(with_mlj):
    e = engine()
    e.commands(header(box=(-0.2, 0.2, -0.2, 0.2, -0.2, 0.2)) + f"""
lattice sc {DS} origin 0.5 0.5 0.5
region water block -0.06 0.06 -0.06 0.06 0.0 0.06 units box
create_atoms 1 region water
region gr sphere 0 0 0 {RS + 0.004} units box
delete_atoms region gr
create_atoms 2 single 0 0 0 units box
create_atoms 2 single 0 0 {-2 * RS + 0.001} units box
group fluid type 1
group grain type 2
set group fluid diameter 0
set group fluid mass 1e-6
set group fluid sph/rho 1000
set group grain diameter {2 * RS}
set group grain density 2650
mass 1 1e-6
""")
    coupling = f"pair_coeff 1 2 mlj {K} {D0} {DW}" if with_mlj else "pair_coeff 1 2 none"
    e.commands(f"""
pair_style hybrid/overlay sph/taitwater granular {'mlj' if with_mlj else ''}
pair_coeff 1 1 sph/taitwater 1000 10 0.1 {3 * DS}
pair_coeff 2 2 granular hooke 1e4 0.0 tangential linear_nohistory 1.0 0.0
{coupling}
run 0
""")
    x, f, t = atom_vec(e, "x"), atom_vec(e, "f"), atom_vec(e, "type")
    e.close()
    return x, f, t


def test_mlj_adds_only_the_fluid_grain_force():
    x, f1, t = forces(True)
    _, f0, _ = forces(False)
    grains = np.where(t == 2)[0]
    fluid = np.where(t == 1)[0]
    expect = np.zeros_like(f1)
    nact = 0
    for g in grains:
        for i in fluid:
            d = x[i] - x[g]
            r = np.linalg.norm(d)
            fn = sphere_force(r - RS, K, D0, DW, RS)
            if fn != 0.0:
                nact += 1
            expect[i] += fn * d / r
            expect[g] -= fn * d / r
    assert nact > 20
    scale = np.abs(expect).max()
    assert np.allclose(f1 - f0, expect, rtol=0, atol=1e-10 * scale)
    # the grains overlap each other: their granular contact is there in both runs
    assert abs(f0[grains[1]][2]) > 0
