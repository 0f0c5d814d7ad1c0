"""Rayleigh damping C = a M + b K̄ (paper Eq. 21), fitted to a modal damping ratio.

Note: the paper's "α = 1/2 and β = 1/4" next to Eq. 21 are the parameters
γ, β of the Newmark scheme (average acceleration), not damping coefficients;
Eq. 21's α, β are the a, b here.
"""

from __future__ import annotations

import numpy as np

from gearvib.errors import check_range


def rayleigh_coefficients(ratio: float, f_low: float, f_high: float) -> tuple[float, float]:
    """Rayleigh coefficients (a, b) giving ζ(ω) = a/(2ω) + bω/2 = ``ratio`` at both frequencies.

    With ω_i = 2π f_i: a = 2ζ ω_1 ω_2 / (ω_1 + ω_2), b = 2ζ / (ω_1 + ω_2).

    Parameters
    ----------
    ratio : float
        Modal damping ratio ζ, in [0, 1] [-].
    f_low, f_high : float
        The two fit frequencies [Hz], 0 < f_low < f_high.

    Returns
    -------
    a : float
        Mass-proportional coefficient [1/s].
    b : float
        Stiffness-proportional coefficient [s].

    References
    ----------
    .. [1] R. W. Clough and J. Penzien, *Dynamics of Structures*, 3rd ed.,
       Computers & Structures, 2003, §12.4 (Rayleigh damping).

    Examples
    --------
    >>> a, b = rayleigh_coefficients(0.05, 500.0, 5000.0)
    >>> round(a, 2), round(b * 1e6, 4)
    (285.6, 2.8937)
    >>> modal_damping_ratio(a, b, [500.0, 5000.0]).round(12)
    array([0.05, 0.05])
    """
    check_range("damping.ratio", ratio, 0.0, 1.0)
    check_range("damping.frequency_low", f_low, 0.0, low_inclusive=False, unit="Hz")
    check_range("damping.frequency_high", f_high, f_low, low_inclusive=False, unit="Hz")
    w1, w2 = 2 * np.pi * f_low, 2 * np.pi * f_high
    return 2 * ratio * w1 * w2 / (w1 + w2), 2 * ratio / (w1 + w2)


def modal_damping_ratio(a: float, b: float, frequency: np.ndarray) -> np.ndarray:
    """ζ(f) = a/(2ω) + bω/2 of Rayleigh damping at ``frequency`` (ω = 2πf).

    Parameters
    ----------
    a : float
        Mass-proportional coefficient [1/s].
    b : float
        Stiffness-proportional coefficient [s].
    frequency : array_like
        Frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        ζ [-] at each frequency.

    References
    ----------
    .. [1] R. W. Clough and J. Penzien, *Dynamics of Structures*, 3rd ed.,
       Computers & Structures, 2003, §12.4 (Rayleigh damping).

    Examples
    --------
    Between the fit frequencies ζ dips to its minimum sqrt(ab) at ω = sqrt(a/b):

    >>> import numpy as np
    >>> a, b = rayleigh_coefficients(0.05, 500.0, 5000.0)
    >>> f_min = np.sqrt(a / b) / (2 * np.pi)
    >>> round(float(f_min), 1), round(float(modal_damping_ratio(a, b, f_min)), 5)
    (1581.1, 0.02875)
    """
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    return a / (2 * w) + b * w / 2


def rayleigh_damping(M: np.ndarray, K: np.ndarray, a: float, b: float) -> np.ndarray:
    """Rayleigh damping matrix C = a M + b K̄ (Eq. 21).

    Parameters
    ----------
    M : numpy.ndarray
        Mass matrix [kg, kg·m²].
    K : numpy.ndarray
        Mean-stiffness matrix K̄ [N/m, N·m/rad].
    a : float
        [1/s].
    b : float
        [s].

    Returns
    -------
    numpy.ndarray
        C [N·s/m, N·m·s/rad].

    References
    ----------
    .. [1] R. W. Clough and J. Penzien, *Dynamics of Structures*, 3rd ed.,
       Computers & Structures, 2003, §12.4 (Rayleigh damping).

    Examples
    --------
    One DOF: the damping ratio at ω_n = sqrt(k/m) is c / (2 sqrt(k m)):

    >>> import numpy as np
    >>> a, b = rayleigh_coefficients(0.05, 500.0, 5000.0)
    >>> m, wn = 2.0, 2 * np.pi * 500.0
    >>> c = rayleigh_damping(np.array([[m]]), np.array([[m * wn**2]]), a, b)
    >>> round(float(c[0, 0] / (2 * m * wn)), 6)
    0.05
    """
    return a * np.asarray(M) + b * np.asarray(K)
