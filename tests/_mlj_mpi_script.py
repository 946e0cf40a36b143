"""Run under ``mpirun -np N``: a few hundred fluid points around grains that straddle the processor boundary
(x = 0 with ``processors 2 1 1``) and the periodic boundary, over an MLJ bed; pair mlj and fix wall/mlj with
friction and damping. Writes forces, torques and energies (by atom ID) for newton on and off to an .npz file.

usage: python _mlj_mpi_script.py OUT.npz
"""
import sys

import numpy as np

from lmpsed.engine import Engine, is_root

RS, K, D0, DW = 0.05, 2.0, 0.015, 0.045
GRAINS = np.array([[0.0, 0.0, 0.1], [0.02, 0.11, 0.22], [-0.03, -0.12, 0.3], [0.49, 0.0, 0.15]])


def system():
    rng = np.random.default_rng(2012)
    pts = []
    for c in GRAINS:
        d = rng.normal(size=(80, 3))
        d /= np.linalg.norm(d, axis=1)[:, None]
        pts.append(c + d * (RS + rng.uniform(-0.002, DW, size=(80, 1))))
    bed = np.column_stack([rng.uniform(-0.5, 0.5, 100), rng.uniform(-0.25, 0.25, 100), rng.uniform(1e-3, DW, 100)])
    fluid = np.vstack(pts + [bed])
    fluid[:, 0] = (fluid[:, 0] + 0.5) % 1.0 - 0.5
    fluid[:, 1] = (fluid[:, 1] + 0.25) % 0.5 - 0.25
    x = np.vstack([GRAINS, fluid])
    v = rng.normal(scale=0.1, size=x.shape)
    types = [2] * len(GRAINS) + [1] * len(fluid)
    return x, v, types, rng.normal(scale=5.0, size=(len(GRAINS), 3))


def run(newton):
    x, v, types, omega = system()
    n = len(x)
    e = Engine()
    e.commands(f"""
units si
dimension 3
newton {newton}
boundary p p f
atom_style hybrid sphere sph
atom_modify map array
comm_modify vel yes
processors * 1 1
region box block -0.5 0.5 -0.25 0.25 0 0.5
create_box 2 box
mass * 1.0
neighbor 0.01 bin
""")
    e.lmp.create_atoms(n, list(range(1, n + 1)), types, x.ravel().tolist(), v.ravel().tolist())
    e.commands(f"""
group grain type 2
group fluid type 1
set group grain diameter {2 * RS}
set group grain density 2650
set group fluid diameter 0
set group fluid mass 1e-3
""")
    for i, w in enumerate(omega):
        e.command(f"set atom {i + 1} omega {float(w[0])!r} {float(w[1])!r} {float(w[2])!r}")
    e.commands(f"""
pair_style mlj
pair_coeff * * {K} {D0} {DW} friction 0.4 20 damping 0.05
region bed plane 0 0 0 0 0 1
fix w fluid wall/mlj bed law mlj {K} {D0} {DW} friction 0.4 20 damping 0.05
fix_modify w energy yes
fix ig grain nve/sphere
fix if fluid nve
timestep 1e-4
thermo_style custom step pe
run 0
""")
    nloc = e.comm.allgather(e.lmp.extract_global("nlocal"))
    out = {"nlocal": np.array(nloc), "pe0": e.thermo("pe")}
    out["x0"] = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(n, 3)
    out["f0"] = np.array(e.lmp.gather_atoms("f", 1, 3)).reshape(n, 3)
    out["t0"] = np.array(e.lmp.gather_atoms("torque", 1, 3)).reshape(n, 3)
    e.command("run 300")
    out["pe1"] = e.thermo("pe")
    out["x1"] = np.array(e.lmp.gather_atoms("x", 1, 3)).reshape(n, 3)
    out["f1"] = np.array(e.lmp.gather_atoms("f", 1, 3)).reshape(n, 3)
    out["w1"] = np.array(e.lmp.gather_atoms("omega", 1, 3)).reshape(n, 3)
    e.close()
    return out


if __name__ == "__main__":
    res = {}
    for newton in ("on", "off"):
        for key, val in run(newton).items():
            res[f"{newton}_{key}"] = val
    if is_root():
        np.savez(sys.argv[1], **res)
