"""The builder on a large 3D case: a periodic bed of fixed and mobile grains under water, about 2 million
particles (issue: 2 M particles built in <= 60 s and <= 4 GB).

    python benchmarks/bench_builder.py [--spacing 0.0025] [--json]

The case (made here, not a case file): a periodic box 0.6 m x 0.3 m, water 0.19 m deep on the fluid lattice of
``--spacing`` (0.0025 m: 240 x 120 x 76 = 2,188,800 lattice points), two layers of grains of d = 0.01 m
(a fixed base and a mobile layer, 3,600 grains, MLJ coupling: the water inside them is removed). Timed: the
builder (``build_system``), the data file's text, the deck written to a temporary folder; the peak resident
memory of the process (``ru_maxrss``). One process, one rank.
"""
import argparse
import json
import resource
import tempfile
import time
from pathlib import Path


def case_data(spacing: float) -> dict:
    L, W, H = 0.6, 0.3, 0.19
    return {
        "case": {"name": "bench_builder", "dimension": 3, "description": "builder benchmark: bed under water"},
        "domain": {"lo": [0.0, 0.0, -0.01], "hi": [L, W, H + 0.05], "periodic": [True, True, False]},
        "gravity": {"magnitude": 9.81, "slope": 0.01},
        "fluid": {"rest_density": 1000.0, "sound_speed": 15.0, "spacing": spacing, "smoothing_ratio": 1.5,
                  "alpha": 0.01, "blocks": [{"lo": [0.0, 0.0, 0.0], "hi": [L, W, H], "surface": H}]},
        "walls": [{"kind": "mlj", "grains": False, "psi_eq": 0.5, "water_column": H,
                   "region": {"style": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]}}],
        "grains": [{"kind": "lattice", "lo": [0.0, 0.0, 0.0], "hi": [L, W, 0.01], "spacing": 0.01,
                    "radius": 0.005, "density": 2500.0, "fixed": True},
                   {"kind": "lattice", "lo": [0.0, 0.0, 0.01], "hi": [L, W, 0.02], "spacing": 0.01,
                    "radius": 0.005, "density": 2500.0}],
        "material": {"youngs_modulus": 4e8, "poisson": 0.25, "friction": 0.45, "restitution": 0.5},
        "coupling": {"method": "mlj", "d_w0_over_h": 1.0, "psi_eq": 0.5, "reference_force": "hydrostatic"},
        "run": {"time": 0.001},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.0025)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    from lmpsed.builder import build_system
    from lmpsed.deck import make_deck
    from lmpsed.scenario import case_from_dict

    case = case_from_dict(case_data(args.spacing))
    t0 = time.perf_counter()
    system = build_system(case)
    t1 = time.perf_counter()
    deck = make_deck(system, None)
    t2 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        deck.write(Path(tmp))
        size = (Path(tmp) / "particles.data").stat().st_size
    t3 = time.perf_counter()
    out = {"particles": int(len(system.x)), "counts": system.counts, "build_s": round(t1 - t0, 3),
           "deck_s": round(t2 - t1, 3), "write_s": round(t3 - t2, 3), "total_s": round(t3 - t0, 3),
           "data_file_mb": round(size / 1e6, 1),
           "peak_rss_gb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6, 3)}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"{out['particles']:,} particles ({out['counts']['grains']:,} grains): build {out['build_s']} s, "
              f"deck {out['deck_s']} s, write {out['write_s']} s, total {out['total_s']} s (limit 60), "
              f"peak memory {out['peak_rss_gb']} GB (limit 4), data file {out['data_file_mb']} MB")


if __name__ == "__main__":
    main()
