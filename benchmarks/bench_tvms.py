"""Benchmark of the potential-energy mesh stiffness and of ``simulate`` (issue 9).

* the PE stiffness of one revolution of the cracked gear (66 mesh periods,
  256 cells each, 8 points per cell, healthy + cracked tooth), from cold
  caches: goal < 1 s;
* ``simulate`` (2 s at 20 kHz, crack 30 %, default solver step 1e-5 s) with
  this tree's defaults (PE mesh + geometric crack) against the same call
  on the tree named by ``--baseline`` (default /work/main: today's main, the
  1-harmonic square wave with the rectangular pulse), each in a fresh process
  after a warm-up run, best of 2 runs x ``--repeats`` alternating processes: goal
  within 20 %.

Run: ``python benchmarks/bench_tvms.py [--baseline DIR] [--repeats 3]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
SNIPPET = """
import time, json
from gearvib.model import simulate
simulate(duration=0.05, crack=0.3)          # numba cache, tables, first touch
best = 1e9
for _ in range({repeats}):
    t = time.perf_counter(); simulate(duration=2.0, fs=20000.0, crack=0.3)
    best = min(best, time.perf_counter() - t)
print(json.dumps({{"simulate_s": best}}))
"""


def time_simulate(tree: Path, repeats: int) -> float:
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, "-c", SNIPPET.format(repeats=repeats)], env=env,
                         capture_output=True, text=True, check=True, cwd=tree).stdout
    return json.loads(out.strip().splitlines()[-1])["simulate_s"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--baseline", default="/work/main")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    sys.path.insert(0, str(HERE))
    from gearvib.model import GearboxParams
    from gearvib.model.registry import crack_depth_from_severity, gear_pair
    from gearvib.model.tvms import mesh_table

    p = GearboxParams()
    q = crack_depth_from_severity(p, 0.3)
    best = 1e9
    for _ in range(a.repeats):
        mesh_table.cache_clear()
        t0 = time.perf_counter()
        tab = mesh_table(gear_pair(p), q)
        best = min(best, time.perf_counter() - t0)
    print(f"PE stiffness, one revolution ({tab.cells.size} cells, cracked): {best:.3f} s "
          f"(goal < 1 s)")
    # alternate the two trees so that a change of the machine's load hits both
    new = old = float("inf")
    for _ in range(a.repeats):
        new = min(new, time_simulate(HERE, 2))
        old = min(old, time_simulate(Path(a.baseline), 2))
    print(f"simulate 2 s @ 20 kHz, crack 0.3: this tree {new:.3f} s, baseline {a.baseline} "
          f"{old:.3f} s -> ratio {new / old:.3f} (goal <= 1.2)")


if __name__ == "__main__":
    main()
