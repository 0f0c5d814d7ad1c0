"""Gear kinematics shared by the gearbox model and the signals layer (SI units).

A leaf module: it imports nothing of gearvib, so ``gearvib.signals`` can use
it without loading ``gearvib.model`` (and numba).
"""

from __future__ import annotations

__all__ = ["mesh_frequency"]


def mesh_frequency(*, teeth: int, rotation_frequency: float) -> float:
    """Gear mesh frequency Gmf = Z f_rot [Hz] of ``teeth`` teeth turning at ``rotation_frequency``.

    The one mesh frequency of the package: ``gearvib.model.mesh`` and
    ``gearvib.signals`` re-export this function (a leaf module, so that the
    signals layer does not load the gearbox model and numba for it).
    Keyword-only, so that no positional call of an older argument order
    (``(rpm, teeth)``) can be read silently in this one.

    Parameters
    ----------
    teeth : int
        Number of teeth Z [-].
    rotation_frequency : float
        Rotation frequency of the gear's shaft [Hz] (rpm / 60).

    Returns
    -------
    float
        Mesh frequency [Hz].

    References
    ----------
    .. [1] R. B. Randall, *Vibration-based Condition Monitoring*, Wiley, 2011,
       §2.2.4, doi:10.1002/9780470977668.

    Examples
    --------
    66 teeth at 500 rpm (paper §4.2):

    >>> print(f"{mesh_frequency(teeth=66, rotation_frequency=500 / 60):.6f}")
    550.000000
    """
    return teeth * rotation_frequency

