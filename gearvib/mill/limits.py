"""Size limits of a DEM run: ball count and memory, estimated before any work.

``gearvib mill``, ``gearvib dataset`` and any caller that starts a mill run
call :func:`check_run_size` first: beyond :data:`MAX_BALLS` balls or an
estimated :data:`MAX_MEMORY_FRACTION` of the physical memory the run is
refused unless forced (docs/io.md §4). ``--ball-diameter 0.002`` on the
paper's drum gives 8.64 million balls; without this check it allocated until
a MemoryError.
"""

from __future__ import annotations

import math
import os
from typing import Any

from gearvib.errors import ParameterError

#: largest ball count run without --force (the paper's cases have 553 balls, docs/mill.md)
MAX_BALLS = 200_000
#: largest share of the physical memory a run may be estimated to need without --force
MAX_MEMORY_FRACTION = 0.5
#: working memory per ball of the embedded engine [B]: its system arrays (state, forces,
#: double-buffered contact lists, cell grid) held 3.5 kB per ball at 8 640 balls
#: (docs/io.md §4), rounded up
BYTES_PER_BALL = 4096
#: bytes per ball and snapshot (positions and velocities, 6 float64) [B]
BYTES_PER_SNAPSHOT_BALL = 48


def run_size(scene: Any, settings: Any) -> dict[str, float]:
    """Estimated size of a DEM run, before any work: balls, steps, memory.

    ``memory_bytes`` = balls × (:data:`BYTES_PER_BALL` + snapshots ×
    :data:`BYTES_PER_SNAPSHOT_BALL`) + recorded samples × 64 B; an upper
    estimate of the embedded engine's arrays (Yade's own are of the same
    order per ball). ``particle_steps`` = balls × time steps of settle,
    warm-up and record.

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        The scene (ball count, time step).
    settings : gearvib.mill.settings.RunSettings
        Durations [s], output rate [Hz] and snapshot interval [s].

    Returns
    -------
    dict
        ``n_balls`` [-], ``time_step_s`` [s], ``steps`` [-],
        ``particle_steps`` [-], ``memory_bytes`` [B].

    Examples
    --------
    >>> from gearvib.mill.scene import MillScene
    >>> from gearvib.mill.settings import RunSettings
    >>> size = run_size(MillScene(), RunSettings(duration=1.0, warmup=0.0, settle_time=0.0))
    >>> size["n_balls"], size["steps"] * size["time_step_s"]   # 1 s of simulated time [s]
    (553, 1.0)
    """
    from gearvib.mill.integrate import choose_time_step

    n = int(scene.n_balls)
    dt, _ = choose_time_step(scene, settings)
    total_time = settings.settle_time + settings.warmup + settings.duration
    steps = total_time / dt
    n_snap = settings.duration / settings.snapshot_interval + 1
    samples = settings.duration * settings.output_rate
    mem = n * (BYTES_PER_BALL + n_snap * BYTES_PER_SNAPSHOT_BALL) + samples * 64
    return {"n_balls": n, "time_step_s": dt, "steps": steps, "particle_steps": n * steps,
            "memory_bytes": mem}


def physical_memory() -> float:
    """Physical memory of this machine [B] (inf where unknown).

    Returns
    -------
    float
        Installed RAM [B], from ``os.sysconf``.

    Examples
    --------
    >>> physical_memory() > 2**20   # more than 1 MiB
    True
    """
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def check_run_size(scene: Any, settings: Any, force: bool = False) -> dict[str, float]:
    """Refuse a run beyond :data:`MAX_BALLS` or the memory limit unless ``force``.

    Call it before any work; the error names ``ball_diameter`` (too many
    balls) or ``duration`` (too much memory), which the CLI shows as
    ``--ball-diameter`` / ``--duration``.

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        The scene.
    settings : gearvib.mill.settings.RunSettings
        The run settings.
    force : bool
        Return the estimate without refusing.

    Returns
    -------
    dict
        :func:`run_size`.

    Raises
    ------
    gearvib.errors.ParameterError
        Above :data:`MAX_BALLS` balls or :data:`MAX_MEMORY_FRACTION` of the memory.

    Examples
    --------
    2 mm balls in the paper's drum: 8.64 million balls.

    >>> from gearvib.mill.scene import MillScene
    >>> from gearvib.mill.settings import RunSettings
    >>> scene = MillScene.from_operating_point(ball_diameter=0.002)
    >>> check_run_size(scene, RunSettings(), force=True)["n_balls"]
    8640000
    >>> check_run_size(scene, RunSettings())
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid ball_diameter = 0.002: gives 8,640,000 balls ...
    """
    size = run_size(scene, settings)
    if force:
        return size
    d = scene.operating.ball_diameter
    if size["n_balls"] > MAX_BALLS:
        raise ParameterError("ball_diameter", d, f"gives {size['n_balls']:,} balls (estimated "
                             f"{size['memory_bytes'] / 2**30:.3g} GiB, "
                             f"{size['particle_steps']:.3g} particle-steps); at most "
                             f"{MAX_BALLS:,} without force (--force; raise the diameter D_b "
                             "or lower the fill F_r)")
    limit = MAX_MEMORY_FRACTION * physical_memory()
    if size["memory_bytes"] > limit:
        raise ParameterError("duration", settings.duration, f"the run is estimated to need "
                             f"{size['memory_bytes'] / 2**30:.3g} GiB, more than "
                             f"{MAX_MEMORY_FRACTION:.0%} of this machine's memory "
                             f"({limit / 2**30:.3g} GiB); shorten it or force it (--force)")
    return size
