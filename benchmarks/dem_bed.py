"""Benchmark (issue 8): prepare the pier-scour bed of thesis section 6.3, 2,484 grains of d = 0.01 m
(rho 2500, E 4e8, mu 0.45, mu_r 0.001 m) in 5 layers: 0.29 m x 0.15 m (see lmpsed.dem.bed.BedSpec); must
finish < 5 min on 2 cores and be at rest (mean KE, translational + rotational, per grain < 1e-6 m g d).
Writes runs/dem_bed/bed_np<N>.npz and report_np<N>.json, prints the numbers.

    .venv/bin/python benchmarks/dem_bed.py                                 # serial
    .venv/bin/mpirun -np 2 .venv/bin/python benchmarks/dem_bed.py          # 2 ranks
"""
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lmpsed.dem.bed import BedSpec, prepare_bed, save_bed  # noqa: E402
from lmpsed.engine import is_root, nprocs  # noqa: E402

out = Path("runs/dem_bed")
out.mkdir(parents=True, exist_ok=True)
np_ = nprocs()
t0 = time.perf_counter()
spec = BedSpec()
bed = prepare_bed(spec, log=str(out / f"log_np{np_}.lammps"))
total = time.perf_counter() - t0
save_bed(bed, out / f"bed_np{np_}.npz")
if is_root():
    rep = {"ranks": np_, "grains": len(bed.radii), "length_m": spec.length, "width_m": spec.width,
           "height_m": bed.height, "height_in_d": bed.layers, "porosity": bed.porosity,
           "porosity_bulk": bed.porosity_bulk, "ke_per_grain_J": bed.ke_per_grain, "ke_threshold_J": bed.ke_threshold,
           "simulated_s": bed.simulated_time, "run_wall_s": bed.wall_time, "total_wall_s": total, "dt_s": bed.dt,
           "at_rest": bed.info["at_rest"], "contact": bed.info["contact"]}
    (out / f"report_np{np_}.json").write_text(json.dumps(rep, indent=1))
    print(f"{np_} rank(s): {bed.summary()}")
    print(f"total wall time {total:.0f} s (limit 300 s): {'OK' if total < 300 and bed.info['at_rest'] else 'FAIL'}")
