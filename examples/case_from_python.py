"""A scenario written in Python instead of a case file: a small 2D dam break, run, and a picture of it.

    python examples/case_from_python.py [OUT_DIR]

The dictionary has the same tables as a TOML case file (docs/ and cases/ show every key); lmpsed validates it
before anything runs. Writes OUT_DIR/plots/snapshot_*.png and the ParaView files OUT_DIR/vtk/particles.pvd.
"""
import sys
from pathlib import Path

import lmpsed
from lmpsed import plots
from lmpsed.export import write_vtk

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples/case_from_python")
case = lmpsed.case_from_dict({
    "case": {"name": "dam_break_small", "dimension": 2, "description": "a 0.1 m x 0.2 m water column collapses"},
    "domain": {"lo": [-0.04, -0.04], "hi": [0.44, 0.3]},
    "fluid": {"sound_speed": 20.0, "spacing": 0.01, "alpha": 0.02, "density_diffusion": 0.1,
              "density_diffusion_variant": "fourtakas", "density_diffusion_limiter": "pair", "wall_model": "extrapolate",
              "blocks": [{"lo": [0.0, 0.0], "hi": [0.1, 0.2]}]},
    "walls": [{"kind": "particles", "region": {"style": "block", "lo": [-0.03, -0.03], "hi": [0.43, 0.0]}},
              {"kind": "particles", "region": {"style": "block", "lo": [-0.03, 0.0], "hi": [0.0, 0.28]}},
              {"kind": "particles", "region": {"style": "block", "lo": [0.4, 0.0], "hi": [0.43, 0.28]}}],
    "run": {"time": 0.3, "dump_interval": 0.05, "cfl": 0.05},
})
results = lmpsed.run_case(case, out, progress=False)
print(f"status {results['status']}, {results['particles']['fluid']} fluid particles, "
      f"{results['wall_time_s']:.1f} s wall")
for p in plots.snapshot(out, times=[0.0, 0.15, 0.3], color="velocity"):
    print("wrote", p)
print("wrote", write_vtk(out)[0])
assert results["status"] == "ok"
