"""The embedded-vs-Yade cross-validation case: one scene, its seeds, the figures compared.

One definition read by the live test (``tests/mill/test_yade_crossval.py``,
both engines), the stored-reference test (``tests/mill/test_yade_reference.py``,
embedded engine live against Yade's committed numbers) and the script that
makes the reference (``tools/yade_reference.py``), so that the three cannot
drift apart. docs/yade.md, "Cross-validation" and "Stored Yade reference",
has the measured figures and the reasons for the tolerances.

The case: the paper's drum diameter (0.8 m) cut to a 0.2 m slice, 276 balls
of 50 mm at F_r = 30 %, 0.6 C_s, the default lifter liner; settle 0.3 s, warm
up 1 s, record 1 s at 10 kHz, one thread (Yade's only repeatable setting);
seeds :data:`SEEDS`. The figures are compared as means over the seeds (one
packing differs from the next by up to ~10 % in CAF and in the force
fluctuations; the four-seed mean has a sampling error of about 2-3 %).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from gearvib.mill.scene import Drum, MillScene
from gearvib.mill.settings import RunSettings

#: the cross-validation scene: a 0.2 m slice of the paper's drum, 276 balls of 50 mm
SCENE = MillScene(drum=Drum(length=0.2))
#: seeds of the initial packing; the figures compared are the means over them
SEEDS = (0, 1, 2, 3)
#: run settings (seed replaced by each of :data:`SEEDS`): times [s], 10 kHz output, 1 thread
SETTINGS = RunSettings(duration=1.0, settle_time=0.3, warmup=1.0, seed=0, threads=1)
#: relative tolerance of the seed means of σ(F_x), σ(F_y), power and CAF [-],
#: and of the mean drum force vector (|ΔF̄| ≤ REL·|F̄|)
REL = 0.10
#: tolerance of the seed mean of the charge's centre-of-mass angle [deg]
ANGLE = 5.0
#: the figures of :func:`figures` that are compared (the others are reported only)
COMPARED = ("force_x_std [N]", "force_y_std [N]", "power [W]", "caf [N]")


def settings_for(seed: int) -> RunSettings:
    """:data:`SETTINGS` with the packing seed ``seed`` [-].

    Parameters
    ----------
    seed : int
        Seed of the initial packing [-].

    Returns
    -------
    RunSettings
        The cross-validation settings (times [s], 10 kHz output, one thread).

    Examples
    --------
    >>> settings_for(2).seed, settings_for(2).duration
    (2, 1.0)
    """
    return dataclasses.replace(SETTINGS, seed=int(seed))


def figures(res: Any) -> dict[str, float]:
    """The cross-validation figures of one :class:`~gearvib.mill.result.MillResult`.

    Keys carry their unit: mean and standard deviation of F_x, F_y [N], power
    draw −mean(torque)·ω [W], CAF [N], centre-of-mass angle [deg], H_f [m], mean
    ball–drum contact count [-], throughput [1/s] (machine-dependent, reported
    only).

    Parameters
    ----------
    res : MillResult
        A recorded run (either engine).

    Returns
    -------
    dict
        Figure name (with its unit) -> value.

    Examples
    --------
    37 balls at the paper's drum (F_r = 2 %): the mean vertical drum force
    equals minus the charge's weight:

    >>> from gearvib.mill import MillScene, RunSettings, run_mill
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> f = figures(run_mill(scene, RunSettings(duration=0.1, settle_time=0.5, warmup=0.0,
    ...                                         output_rate=1000.0)))
    >>> f["n_balls"], round(-f["force_y_mean [N]"] / (scene.charge_mass * scene.gravity), 1)
    (37.0, 1.0)
    """
    s = res.summary()
    f = res.force
    return {
        "n_balls": float(res.n_balls),
        "force_x_mean [N]": float(f[:, 0].mean()),
        "force_y_mean [N]": float(f[:, 1].mean()),
        "force_x_std [N]": float(s["force_x_std"]),
        "force_y_std [N]": float(s["force_y_std"]),
        "power [W]": float(s["power"]),
        "caf [N]": float(s["caf"]),
        "com_angle [deg]": float(s["com_angle"]),
        "drop_height [m]": float(s["drop_height"]),
        "contacts [-]": float(np.mean(res.contact_count)),
        "particle_steps_per_s": float(s["particle_steps_per_s"]),
    }


def ensemble(rows: list[dict[str, float]]) -> dict[str, float]:
    """Mean of each figure over the seeds (same keys and units as :func:`figures`).

    Parameters
    ----------
    rows : list of dict
        One :func:`figures` dict per seed.

    Returns
    -------
    dict
        Figure name -> mean over the seeds.

    Examples
    --------
    >>> ensemble([{"caf [N]": 2600.0}, {"caf [N]": 2700.0}])
    {'caf [N]': 2650.0}
    """
    return {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}


def table(a: dict[str, float], b: dict[str, float], names: tuple[str, str] = ("embedded", "yade"),
          ) -> str:
    """Both engines' figures side by side, with their ratio (for failure messages).

    Parameters
    ----------
    a, b : dict
        Figures of the two engines (same keys and units).
    names : tuple of str
        Column titles of ``a`` and ``b``.

    Returns
    -------
    str
        One line per figure: ``a``, ``b`` and ``b / a``.

    Examples
    --------
    >>> print(table({"caf [N]": 2600.0}, {"caf [N]": 2704.0}))  # doctest: +NORMALIZE_WHITESPACE
    embedded yade ratio
    caf [N] 2600 2704 1.040
    """
    lines = [f"{'':24s}{names[0]:>14s}{names[1]:>14s}{'ratio':>10s}"]
    for k in a:
        ratio = b[k] / a[k] if a[k] else float("nan")
        lines.append(f"{k:24s}{a[k]:14.5g}{b[k]:14.5g}{ratio:10.3f}")
    return "\n".join(lines)

