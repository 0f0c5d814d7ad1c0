"""Critical speed of a tumbling mill (paper Eq. 1).

Eq. 1 of the paper, ``C_s = 42.3 / sqrt(D_M)``, is in **rpm** with D_M in
metres. It is the speed at which a ball centre on the circle of diameter D_M
is held against the shell by centrifugal force at the top of its path:
``omega_c**2 * D_M / 2 = g``, i.e. ``omega_c = sqrt(2 g / D_M)``, and
``60 / (2 pi) * sqrt(2 * 9.81) = 42.30``.

We take D_M = D − D_b (the diameter of the circle of the ball *centres* on
the shell): for D = 0.8 m and D_b = 50 mm this gives 48.84 rpm = 5.115 rad/s,
1.5 % above the paper's 5.04 rad/s (which corresponds to D_M = 0.772 m);
D_M = D would give 4.953 rad/s (−1.7 %). See docs/mill.md.
"""

from __future__ import annotations

import math

from gearvib.errors import check_range

#: the constant of Eq. 1 [rpm·m^0.5]
EQ1_CONSTANT = 42.3


def critical_speed_rpm(d_m: float) -> float:
    """Eq. 1: critical speed C_s = 42.3 / sqrt(D_M) of a tumbling mill [rpm].

    Parameters
    ----------
    d_m : float
        Mean mill diameter D_M [m], > 0 (the diameter of the circle of the
        ball centres: D − D_b in this package).

    Returns
    -------
    float
        Critical speed [rpm].

    Raises
    ------
    gearvib.errors.ParameterError
        If ``d_m`` is not a positive finite number.

    References
    ----------
    .. [1] B. A. Wills and J. A. Finch, *Wills' Mineral Processing
       Technology*, 8th ed., Butterworth-Heinemann, 2016, §7.3.

    Examples
    --------
    The paper's drum (D = 0.8 m), with D_M = D:

    >>> round(critical_speed_rpm(0.8), 1)
    47.3

    The constant is sqrt(2 g) in rpm: omega_c^2 D_M / 2 = g.

    >>> import math
    >>> round(60 / (2 * math.pi) * math.sqrt(2 * 9.81), 2)
    42.3
    """
    d_m = check_range("D_M", d_m, 0.0, None, low_inclusive=False, unit="m")
    return EQ1_CONSTANT / math.sqrt(d_m)


def rpm_to_rad_s(rpm: float) -> float:
    """Convert a rotation speed from rpm to rad/s.

    Parameters
    ----------
    rpm : float
        Speed [rpm].

    Returns
    -------
    float
        The same speed [rad/s], ``rpm · 2π / 60``.

    Examples
    --------
    >>> rpm_to_rad_s(60.0)   # one revolution per second = 2 pi rad/s
    6.283185307179586
    """
    return rpm * 2.0 * math.pi / 60.0


def critical_speed_rad_s(drum_diameter: float, ball_diameter: float = 0.0) -> float:
    """Critical speed by Eq. 1 with D_M = drum_diameter − ball_diameter [rad/s].

    Parameters
    ----------
    drum_diameter : float
        Inner shell diameter D [m].
    ball_diameter : float
        Ball diameter D_b [m] (0 gives the shell-diameter form of Eq. 1).

    Returns
    -------
    float
        Critical angular speed ω_c [rad/s].

    References
    ----------
    .. [1] B. A. Wills and J. A. Finch, *Wills' Mineral Processing
       Technology*, 8th ed., Butterworth-Heinemann, 2016, §7.3.

    Examples
    --------
    The paper's base case, D = 0.8 m and D_b = 50 mm (48.84 rpm):

    >>> round(critical_speed_rad_s(0.8, 0.05), 3)
    5.115
    """
    return rpm_to_rad_s(critical_speed_rpm(drum_diameter - ball_diameter))
