"""Benchmark of the gearbox Newmark loop (issue 2).

10 s of signal at fs = 20 kHz, 24 DOF, healthy + crack 30 % + eccentricity:

* the fast path (numba kernel, Sherman-Morrison on a pre-inverted effective
  matrix) with one solver step per sample (200 000 steps), as the issue states,
  once cold (first touch of the 77 MB of outputs) and once warm;
* the same with the default sub-stepping (``solver.max_step`` = 1e-5 s, 5
  steps per sample: the accuracy setting ``simulate`` uses);
* the baseline: a straightforward Newmark loop calling ``numpy.linalg.solve``
  every step (:func:`gearvib.model.newmark.newmark_reference`), run in the
  same process on the first ``BASELINE_STEPS`` steps of the same problem
  (it would take minutes for all 200 000), whose results must agree.

Prints steps/s, simulated seconds per wall second, the ratio to the
baseline and peak memory (tracemalloc, plus the process's max RSS).

Shaft models (issue 9 item 6): ``simulate`` of 2 s at 20 kHz (crack 30 %,
default sub-stepping), best of 3 in this process, with the default unreduced
Timoshenko shafts (40 DOF) against the condensed ``timoshenko_guyan`` (24 DOF,
the model of every earlier timing); goal: within 2.5x.

Kernel refactor (issue 13 item 2: ``_newmark_kernel`` takes records instead of
22 positional arguments): ``--kernel-only`` runs only :func:`kernel_refactor`,
``simulate`` of 2 s at 20 kHz (crack 30 %) with the kernel at 7908aa1
(``benchmarks/_baseline/newmark_7908aa1.py``) and the current one, alternated,
best of ``--repeats``; it checks that the responses are bitwise equal and
prints the time ratio (goal: within 5 %).
Run: ``.venv/bin/python benchmarks/bench_gearbox.py [--kernel-only] [--repeats 5]``
"""

from __future__ import annotations

import argparse
import importlib
import os
import resource
import sys
import time
import tracemalloc
from dataclasses import replace

import numpy as np

from gearvib.model import GearboxParams, simulate
from gearvib.model.newmark import initial_acceleration, newmark_reference
from gearvib.model.params import InputShaftParams, OutputShaftParams, SolverParams
from gearvib.model.simulate import prepare, solve

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

DURATION, FS = 10.0, 20000.0
BASELINE_STEPS = 20000


def shaft_model_speed(repeat: int = 3) -> dict[str, float]:
    """Best-of-``repeat`` wall time [s] of ``simulate`` (2 s, 20 kHz) per shaft model."""
    guyan = replace(GearboxParams(), input_shaft=InputShaftParams(model="timoshenko_guyan"),
                    output_shaft=OutputShaftParams(model="timoshenko_guyan"))
    kw = dict(rpm=500.0, duration=2.0, fs=FS, crack=0.3, eccentricity=1e-6)
    out = {}
    for name, p in (("timoshenko_guyan", guyan), ("timoshenko", GearboxParams())):
        simulate(p, duration=0.01, fs=FS)  # compile / warm
        walls = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            simulate(p, **kw)
            walls.append(time.perf_counter() - t0)
        out[name] = min(walls)
    return out


def kernel_refactor(repeat: int = 5) -> dict[str, float]:
    """Best-of-``repeat`` wall time [s] of the Newmark loop of ``simulate`` (2 s,
    20 kHz, crack 0.3, its ``info["wall_time_s"]``) with the Newmark kernel at
    7908aa1 (``old``) and the current one (``new``), alternated in this process;
    raises if the responses are not bitwise equal."""
    from _baseline import load

    sim = importlib.import_module("gearvib.model.simulate")  # the module, not the function

    old = load("newmark_7908aa1").newmark
    new = sim.newmark
    kw = dict(rpm=500.0, duration=2.0, fs=FS, crack=0.3, eccentricity=1e-6)
    p = GearboxParams()
    walls: dict[str, list[float]] = {"old": [], "new": []}
    resp = {}
    try:
        for fn in (old, new):  # compile / warm
            sim.newmark = fn
            simulate(p, duration=0.01, fs=FS)
        for _ in range(repeat):
            for name, fn in (("old", old), ("new", new)):
                sim.newmark = fn
                resp[name] = simulate(p, **kw)
                walls[name].append(resp[name].info["wall_time_s"])  # the Newmark loop
    finally:
        sim.newmark = new
    for field in ("displacement", "acceleration"):
        if not np.array_equal(getattr(resp["old"], field), getattr(resp["new"], field)):
            raise AssertionError(f"kernel refactor changed simulate's {field}")
    return {"old": min(walls["old"]), "new": min(walls["new"])}


def print_kernel_refactor(repeat: int) -> None:
    """Print :func:`kernel_refactor`'s timings, ratio and the load average."""
    load0 = os.getloadavg()[0]
    t = kernel_refactor(repeat)
    print(f"  newmark kernel refactor, Newmark loop of simulate 2 s at 20 kHz, best of "
          f"{repeat} "
          f"(alternated): 7908aa1 {t['old']:.3f} s, current {t['new']:.3f} s -> ratio "
          f"new/old {t['new'] / t['old']:.3f} (bitwise equal responses; load average "
          f"{load0:.1f} -> {os.getloadavg()[0]:.1f})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--kernel-only", action="store_true",
                    help="only the Newmark-kernel refactor check (old vs new kernel)")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    if args.kernel_only:
        print_kernel_refactor(args.repeats)
        return
    one_step = replace(GearboxParams(), solver=SolverParams(max_step=1.0 / FS, settle_time=0.0))
    kw = dict(rpm=500.0, duration=DURATION, fs=FS, crack=0.3, eccentricity=1e-6)
    simulate(one_step, duration=0.01, fs=FS)  # compile / load the numba cache

    t0 = time.perf_counter()
    resp = simulate(one_step, **kw)
    total = time.perf_counter() - t0
    steps = resp.info["solver_steps"]
    loop = resp.info["wall_time_s"]
    fast_rate = steps / loop
    del resp
    # memory in a run of its own: tracemalloc slows allocations, so it never
    # runs during a timing
    tracemalloc.start()
    warm = simulate(one_step, **kw).info["wall_time_s"]
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    warm = min(warm, simulate(one_step, **kw).info["wall_time_s"])  # memory pages mapped

    prob = prepare(one_step, **kw)
    m = prob.model
    n = BASELINE_STEPS
    acc0 = initial_acceleration(m.mass, m.damping, m.stiffness, prob.B, prob.load0, prob.x0,
                                prob.v0, m.sigma, prob.dk0)
    t0 = time.perf_counter()
    xr, _ = newmark_reference(m.mass, m.damping, m.stiffness, prob.B, prob.loads[:n], prob.dt,
                              prob.x0, prob.v0, acc0, sigma=m.sigma, dk=prob.dk[:n])
    base = time.perf_counter() - t0
    base_rate = n / base
    fast = solve(replace(prob, loads=prob.loads[:n], dk=prob.dk[:n]))
    xr = xr[:, : m.n_observed]  # solve() records the observable DOF
    err = np.max(np.abs(fast.displacement - xr)) / np.max(np.abs(xr))

    t0 = time.perf_counter()
    default = simulate(GearboxParams(), **kw)
    total_default = time.perf_counter() - t0
    d_steps, d_loop = default.info["solver_steps"], default.info["wall_time_s"]

    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"gearbox benchmark: {DURATION:g} s at fs = {FS:g} Hz, {m.n_dof} DOF "
          f"({m.n_observed} observable), crack 0.3")
    print(f"  fast, 1 step/sample : {steps} steps, loop {loop:.3f} s -> {fast_rate:,.0f} steps/s, "
          f"{DURATION / loop:.1f} simulated s per wall s (whole call {total:.2f} s: "
          f"{DURATION / total:.1f} s/s)")
    print(f"  same, second run (warm memory): loop {warm:.3f} s -> {steps / warm:,.0f} steps/s, "
          f"{DURATION / warm:.1f} simulated s per wall s")
    print(f"  baseline (np.linalg.solve each step): {n} steps in {base:.2f} s -> "
          f"{base_rate:,.0f} steps/s")
    print(f"  ratio fast/baseline : {fast_rate / base_rate:.1f}x cold, "
          f"{steps / warm / base_rate:.1f}x warm   (max rel. difference {err:.1e})")
    print(f"  default max_step 1e-5 s: {d_steps} steps, loop {d_loop:.3f} s -> "
          f"{d_steps / d_loop:,.0f} steps/s, {DURATION / total_default:.1f} simulated s per wall s")
    print(f"  peak traced memory of the 1-step run: {peak / 2**20:.1f} MB; "
          f"process max RSS {rss:.0f} MB")
    print(f"  goals: >= 400,000 steps/s [{'ok' if fast_rate >= 4e5 else 'MISSED'}], "
          f"< 200 MB [{'ok' if peak < 200 * 2**20 else 'MISSED'}]")
    sm = shaft_model_speed()
    ratio = sm["timoshenko"] / sm["timoshenko_guyan"]
    print(f"  shaft models, simulate 2 s at 20 kHz (best of 3): condensed "
          f"{sm['timoshenko_guyan']:.3f} s, unreduced {sm['timoshenko']:.3f} s -> "
          f"{ratio:.2f}x [{'ok' if ratio <= 2.5 else 'MISSED'} <= 2.5x]")
    print_kernel_refactor(args.repeats)


if __name__ == "__main__":
    main()
