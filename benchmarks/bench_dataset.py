"""Dataset generation: cases per hour with 1 and 2 workers, DEM cache, memory, time shares.

    python benchmarks/bench_dataset.py [--design datasets/paper.toml] [--full]

Runs the design (``--quick`` unless ``--full``) into fresh folders with 1 and
then 2 LocalCluster workers (the DEM cache is not shared between the two, so
both compute everything) and prints, for each: cases per hour, the ratio of
the 2-worker rate to the 1-worker rate measured in this same process, the DEM
cache hit rate, the peak resident memory of a worker, and the shares of
worker time in DEM, gearbox and writing. Then a rerun of the 2-worker folder,
which must skip every case.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default=str(ROOT / "datasets" / "paper.toml"))
    ap.add_argument("--full", action="store_true", help="the full design, not --quick")
    args = ap.parse_args()

    import gearvib.dataset as gds

    design = gds.load_design(args.design, quick=not args.full)
    print(f"design {design.name} ({'full' if args.full else 'quick'}): {len(design.cases)} cases, "
          f"{len(design.operating_points())} operating points")
    rates = {}
    with tempfile.TemporaryDirectory() as tmp:
        for workers in (1, 2):
            out = Path(tmp) / f"w{workers}"
            t0 = time.perf_counter()
            rep = gds.generate(design, out, workers=workers, progress=False)
            wall = time.perf_counter() - t0
            m = gds.open(out).manifest
            rates[workers] = rep["n_complete"] / wall * 3600
            mill = m.groupby("op_id")["mill_wall_s"].max().sum()
            gear, write = m["gearbox_wall_s"].sum(), m["write_wall_s"].sum()
            total = mill + gear + write
            print(f"{workers} worker(s): {rep['n_complete']}/{rep['n_cases']} in {wall:.1f} s = "
                  f"{rates[workers]:.0f} cases/h; DEM hit rate {rep['mill_hit_rate']:.0%}; "
                  f"peak RSS per worker {m['worker_peak_rss_mb'].max():.0f} MB; "
                  f"worker time: DEM {mill / total:.0%}, gearbox {gear / total:.0%}, "
                  f"writing {write / total:.0%}")
        print(f"ratio 2 workers / 1 worker (same process): {rates[2] / rates[1]:.2f}")
        t0 = time.perf_counter()
        rep = gds.generate(design, Path(tmp) / "w2", workers=2, progress=False)
        print(f"rerun: {rep['skipped']} of {rep['n_cases']} skipped in "
              f"{time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
