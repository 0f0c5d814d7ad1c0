"""Gear defects: tooth crack (paper Eqs. 9-10) and eccentricity (paper §4.2).

* Crack: while the cracked tooth is in mesh — once per revolution of the
  cracked gear, for one mesh period, i.e. a duty cycle α = 1/Z_i — the mesh
  stiffness is weakened by the factor (1 - D(t)), Eq. 10.
  :func:`crack_degradation` gives D(t) as the exact rectangular pulse, as its
  Fourier series truncated to N harmonics, or as Eq. 9 printed (which lacks
  the factor 2 of the harmonics).
* Eccentricity: a gear whose pitch circle is off its axis by e adds a
  transmission error e(t) = e sin(Ω t + φ) along the line of action at the
  gear's rotation frequency (:func:`eccentricity_error`); the mesh force
  becomes k(t) (σᵀX - e(t)).
"""

from __future__ import annotations

import numpy as np

from gearvib.errors import ParameterError


def crack_degradation(
    t: np.ndarray,
    severity: float,
    rotation_frequency: float,
    teeth: int,
    model: str = "pulse",
    terms: int = 100,
    phase: float = 0.0,
) -> np.ndarray:
    """Degradation D(t) of the mesh stiffness by a cracked tooth [-] (Eq. 9).

    Parameters
    ----------
    t : array
        Times [s].
    severity : float
        δ in [0, 1): stiffness fraction lost while the cracked tooth meshes.
    rotation_frequency : float
        f_i, rotation frequency of the cracked gear [Hz]; Ω_i = 2π f_i.
    teeth : int
        Z_i of the cracked gear; duty cycle α = 1/Z_i.
    model : str
        ``"pulse"``: D = δ for frac(f_i t - phase) < α, else 0.
        ``"fourier"``: its Fourier series
        D = αδ [1 + 2 Σ_{n=1}^{N} sin(nαπ)/(nαπ) cos(nΩ_i (t - t_c))]
        with t_c the pulse centre. ``"paper_eq9"``: the same without the
        factor 2 (Eq. 9 as printed; it sums to (αδ + pulse)/2).
    terms : int
        N, harmonics kept by the Fourier models.
    phase : float
        Fraction of a revolution [0, 1) at which the cracked tooth enters mesh.

    Returns
    -------
    numpy.ndarray
        D(t) [-], the fraction of the mesh stiffness lost.

    References
    ----------
    .. [1] S. Wu, M. J. Zuo and A. Parey, "Simulation of spur gear dynamics
       and estimation of fault growth", *J. Sound Vib.* 317 (2008) 608-624,
       doi:10.1016/j.jsv.2008.03.038.

    Examples
    --------
    The pulse: depth δ while the cracked tooth of a 66-tooth gear meshes,
    1/66 of each revolution:

    >>> import numpy as np
    >>> t = np.arange(0.0, 1.0, 1e-5)
    >>> d = crack_degradation(t, 0.2, 10.0, 66)
    >>> float(d.max()), round(float(np.mean(d > 0) * 66), 2)
    (0.2, 1.0)
    """
    if not (0.0 <= severity < 1.0) or not np.isfinite(severity):
        raise ParameterError("crack", severity, "must be a finite number in [0, 1)")
    t = np.asarray(t, dtype=float)
    alpha = 1.0 / teeth
    if severity == 0.0:
        return np.zeros_like(t)
    if model == "pulse":
        tau = np.mod(t * rotation_frequency - phase, 1.0)
        return np.where(tau < alpha, severity, 0.0)
    if model not in ("fourier", "paper_eq9"):
        raise ParameterError("defects.crack_model", model,
                             "must be one of 'pulse', 'fourier', 'paper_eq9'")
    factor = 2.0 if model == "fourier" else 1.0
    n = np.arange(1, terms + 1)
    coef = np.sin(n * alpha * np.pi) / (n * alpha * np.pi)
    centre = (phase + alpha / 2.0) / rotation_frequency
    omega = 2.0 * np.pi * rotation_frequency
    out = np.empty_like(t)
    chunk = max(1, 2_000_000 // terms)
    for i in range(0, t.size, chunk):
        tt = t.ravel()[i:i + chunk]
        series = np.cos(np.outer(tt - centre, n * omega)) @ coef
        out.ravel()[i:i + chunk] = alpha * severity * (1.0 + factor * series)
    return out


def crack_degradation_average(
    t: np.ndarray,
    window: float,
    severity: float,
    rotation_frequency: float,
    teeth: int,
    model: str = "pulse",
    terms: int = 100,
    phase: float = 0.0,
) -> np.ndarray:
    """Exact mean of :func:`crack_degradation` over [t - w/2, t + w/2].

    Pulse: from its integral P(v) = δ (⌊v⌋ α + min(frac v, α)), v = f_i t - phase.
    Fourier models: harmonic n scaled by sinc(n f_i w).

    Parameters
    ----------
    t : numpy.ndarray
        Window centres [s].
    window : float
        Window length w [s] (e.g. the output sample interval).
    severity : float
        δ in [0, 1) [-].
    rotation_frequency : float
        f_i of the cracked gear [Hz].
    teeth : int
        Z_i of the cracked gear [-].
    model : str
        As :func:`crack_degradation`.
    terms : int
        Harmonics of the Fourier models [-].
    phase : float
        Fraction of a revolution at which the cracked tooth enters mesh [-].

    Returns
    -------
    numpy.ndarray
        Window means of D [-].

    Examples
    --------
    Over whole revolutions the mean is α δ = δ / Z exactly:

    >>> import numpy as np
    >>> t = np.arange(0.0, 1.0, 1e-4) + 0.5e-4
    >>> m = crack_degradation_average(t, 1e-4, 0.2, 10.0, 66)
    >>> round(float(m.mean()), 12) == round(0.2 / 66, 12)
    True
    """
    t = np.asarray(t, dtype=float)
    if window <= 0.0 or severity == 0.0:
        return crack_degradation(t, severity, rotation_frequency, teeth, model, terms, phase)
    if not (0.0 <= severity < 1.0) or not np.isfinite(severity):
        raise ParameterError("crack", severity, "must be a finite number in [0, 1)")
    alpha = 1.0 / teeth
    if model == "pulse":
        v = t * rotation_frequency - phase
        dv = window * rotation_frequency
        base = np.floor(v - dv / 2.0)

        def integral(x: np.ndarray) -> np.ndarray:
            n = np.floor(x)
            return severity * (n * alpha + np.minimum(x - n, alpha))

        return (integral(v + dv / 2.0 - base) - integral(v - dv / 2.0 - base)) / dv
    if model not in ("fourier", "paper_eq9"):
        raise ParameterError("defects.crack_model", model,
                             "must be one of 'pulse', 'fourier', 'paper_eq9'")
    factor = 2.0 if model == "fourier" else 1.0
    n = np.arange(1, terms + 1)
    coef = np.sin(n * alpha * np.pi) / (n * alpha * np.pi) * np.sinc(n * rotation_frequency
                                                                     * window)
    centre = (phase + alpha / 2.0) / rotation_frequency
    omega = 2.0 * np.pi * rotation_frequency
    out = np.empty_like(t)
    chunk = max(1, 2_000_000 // terms)
    flat = t.ravel()
    for i in range(0, flat.size, chunk):
        tt = flat[i:i + chunk]
        out.ravel()[i:i + chunk] = alpha * severity * (
            1.0 + factor * (np.cos(np.outer(tt - centre, n * omega)) @ coef))
    return out


def eccentricity_error(
    t: np.ndarray, eccentricity: float, rotation_frequency: float, phase: float = 0.0
) -> np.ndarray:
    """Transmission error of an eccentric gear along the line of action [m].

    e(t) = e sin(2π f_rot t + φ): the pitch point of a gear whose centre is
    off its axis by e moves by e sin(...) along the line of action once per
    revolution (§4.2, default e = 1 µm).

    Parameters
    ----------
    t : numpy.ndarray
        Times [s].
    eccentricity : float
        Eccentricity e [m].
    rotation_frequency : float
        f_rot of the eccentric gear [Hz].
    phase : float
        φ [rad].

    Returns
    -------
    numpy.ndarray
        e(t) [m].

    Examples
    --------
    A quarter revolution after t = 0 the error peaks at e:

    >>> eccentricity_error([0.0, 0.025], 1e-6, 10.0).round(12)
    array([0.e+00, 1.e-06])
    """
    if not (np.isfinite(eccentricity) and eccentricity >= 0.0):
        raise ParameterError("eccentricity", eccentricity, "must be a finite number >= 0 m")
    t = np.asarray(t, dtype=float)
    return eccentricity * np.sin(2.0 * np.pi * rotation_frequency * t + phase)
