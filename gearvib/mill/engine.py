"""Run a mill scene with a chosen engine: ``run_mill(scene, settings, engine=...)``.

A thin call into the engine registry :mod:`gearvib.mill.engines` (``embedded``:
the numba engine of :mod:`gearvib.mill.engine_embedded`; ``yade``:
:func:`gearvib.mill.yade.run_yade`; any engine registered there). Every
engine returns a :class:`~gearvib.mill.result.MillResult`.
"""

from __future__ import annotations

from typing import Any

from gearvib.mill.engines import get_engine
from gearvib.mill.result import MillResult
from gearvib.mill.scene import MillScene
from gearvib.mill.settings import RunSettings
from gearvib.progress import Progress


def run_mill(scene: MillScene | None = None, settings: RunSettings | None = None,
             engine: str = "embedded", progress: Progress = None,
             **kwargs: Any) -> MillResult:
    """Simulate ``scene`` under ``settings`` and return the recorded :class:`MillResult`.

    Parameters
    ----------
    scene : MillScene, optional
        The mill (default: ``MillScene()``, the paper's base case).
    settings : RunSettings, optional
        Phases, output rate [Hz], time step [s], seed, threads.
    engine : str
        A registered engine (:func:`gearvib.mill.engines.engine_names`:
        ``embedded``, ``yade``, …).
    progress : None, bool or callable
        :data:`gearvib.progress.Progress`: None/False silent, True a bar on
        stderr, a callable receiving the fraction done (0..1).
    **kwargs
        The engine's options (``get_engine(engine).options``; embedded: see
        :func:`gearvib.mill.engine_embedded.run_embedded`, Yade:
        :func:`gearvib.mill.yade.run_yade`).

    Returns
    -------
    MillResult
        The recorded drum forces [N], torques [N·m], contacts and snapshots.

    Raises
    ------
    gearvib.errors.ParameterError
        Unknown engine or option, bad scene/settings, before any work.
    gearvib.errors.EngineError
        Numerical blow-up (NaN, a ball outside the drum) or engine failure.

    Examples
    --------
    37 balls at the paper's drum (F_r = 2 %), just settled: the drum carries
    their weight, so the mean vertical drum force is −m g:

    >>> from gearvib.mill import MillScene, RunSettings
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> res = run_mill(scene, RunSettings(duration=0.1, settle_time=0.5, warmup=0.0,
    ...                                   output_rate=1000.0))
    >>> res.engine, res.n_balls
    ('embedded', 37)
    >>> round(float(-res.force_y.mean() / (scene.charge_mass * scene.gravity)), 1)
    1.0
    """
    return get_engine(engine).run(scene, settings, progress=progress, **kwargs)
