"""Benchmark (issue 8): prepare the pier-scour bed, 2,500 grains of d = 0.01 m (rho 2500, E 4e8, mu 0.45,
mu_r 0.001 m), in the 0.55 m x 0.15 m movable part of the channel; must finish < 5 min on 2 cores and be
at rest (mean KE per grain < 1e-6 m g d). Writes runs/dem_bed/bed.npz and report.json, prints the numbers.

    .venv/bin/python benchmarks/dem_bed.py            # serial
"""
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lmpsed.dem.bed import BedSpec, prepare_bed, save_bed  # noqa: E402

out = Path("runs/dem_bed")
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
spec = BedSpec(count=2500, diameter=0.01, length=0.55, width=0.15)
bed = prepare_bed(spec, log=str(out / "log.lammps"))
total = time.perf_counter() - t0
save_bed(bed, out / "bed.npz")
rep = {"grains": len(bed.radii), "height_m": bed.height, "porosity": bed.porosity, "porosity_bulk": bed.porosity_bulk,
       "ke_per_grain_J": bed.ke_per_grain, "ke_threshold_J": bed.ke_threshold, "simulated_s": bed.simulated_time,
       "run_wall_s": bed.wall_time, "total_wall_s": total, "dt_s": bed.dt, "at_rest": bed.info["at_rest"],
       "contact": bed.info["contact"]}
(out / "report.json").write_text(json.dumps(rep, indent=1))
print(bed.summary())
print(f"total wall time {total:.0f} s (limit 300 s): {'OK' if total < 300 and bed.info['at_rest'] else 'FAIL'}")
