"""A custom analysis on a run's files: the time series in timeseries.h5 and the saved system.

    python examples/custom_analysis.py RUN_DIR

Reads the grain's position and velocity series, differentiates the position and checks it against the recorded
velocity, and reports the fluid's energy budget (kinetic + potential + elastic) over the run.
"""
import sys

import h5py
import numpy as np

import lmpsed

run = sys.argv[1] if len(sys.argv) > 1 else "runs/examples/run_a_case"
with h5py.File(f"{run}/timeseries.h5", "r") as f:
    print("series:", ", ".join(k for k in f if k != "final"))
    t = f["time"][()]
    y = f["grain1/position_y"][()]
    vy = f["grain1/velocity_y"][()]
    energy = f["fluid/kinetic_energy"][()] + f["fluid/potential_energy"][()] + f["sph/elastic_energy"][()]

dydt = np.gradient(y, t)                              # central differences of the sampled position
moving = np.abs(vy) > 0.05
err = np.max(np.abs(dydt[moving] - vy[moving])) if moving.any() else 0.0
print(f"grain fell {y[0] - y[-1]:.4f} m; |dy/dt - v_y| <= {err:.4f} m/s while it moved")
print(f"fluid energy {energy[0]:.3f} -> {energy[-1]:.3f} J/m (the falling grain's work on the water, less what "
      f"the viscosity dissipated)")
system = lmpsed.load_system(run)                      # the particles as built, without rebuilding them
print(f"{system.counts['fluid']} fluid particles, grain radius {system.grains[0].radius} m")
assert err < 0.1 * max(np.max(np.abs(vy)), 1e-9)
