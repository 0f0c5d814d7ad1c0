"""Impulsive statistics of a drum-force record: what separates P_i from M_n.

The mill's contribution to the gearbox excitation has two parts in the paper:
a Gaussian mask noise M_n and an impulsive noise P_i (ball impacts). The
second-order figures the Yade cross-validation compared first (σ(F_x),
σ(F_y), power, CAF) cannot tell them apart; the figures here can
(docs/yade.md, "Impulsive character"). For a force series x (F_x, F_y or
the in-plane |F| = sqrt(F_x² + F_y²)), with mean x̄ and standard deviation σ
over the record (population moments, ``ddof = 0``):

* **kurtosis** ``m4 / m2²`` [-] (plain, not excess: 3 for Gaussian noise,
  1.5 for a sine, N/… large for a sparse spike train); the same estimator as
  ``gearvib.signals.statistics.kurtosis`` and ``scipy.stats.kurtosis(fisher=False)``;
* **peak/σ** ``max |x − x̄| / σ`` [-] (crest factor of the fluctuation);
* **excursion rate above 4σ** [1/s]: the number of *excursions* — maximal
  runs of consecutive samples with ``|x − x̄| > 4σ`` — divided by the record
  length ``n / rate``. For white Gaussian noise each sample exceeds with
  probability ``2·P(Z > 4) = 6.334·10⁻⁵`` and runs of two are ~10⁴ times
  rarer, so the rate is ``2·P(Z > 4)·rate``; a train of isolated spikes gives
  its spike rate.

Both engines record each sample as the mean over its output interval (a box
filter, :class:`~gearvib.mill.result.MillResult`), so records taken at the same
``output_rate`` are comparable sample by sample.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_range

#: the threshold of an excursion, in standard deviations [-]
EXCURSION_SIGMA = 4.0

#: keys of :func:`impulsive_statistics` and their units
IMPULSE_UNITS: dict[str, str] = {
    **{f"kurtosis_{c}": "-" for c in ("x", "y", "mag")},
    **{f"peak_sigma_{c}": "-" for c in ("x", "y", "mag")},
    **{f"excursion_rate_{c}": "1/s" for c in ("x", "y", "mag")},
}


def _one(x: np.ndarray, rate: float, k: float) -> tuple[float, float, float]:
    """(kurtosis [-], peak/σ [-], excursion rate [1/s]) of one series."""
    d = x - x.mean()
    m2 = float(np.mean(d * d))
    if not m2 > 0.0:
        return float("nan"), float("nan"), 0.0
    sigma = m2**0.5
    kurt = float(np.mean(d**4)) / (m2 * m2)
    peak = float(np.max(np.abs(d))) / sigma
    above = np.abs(d) > k * sigma
    starts = int(above[0]) + int(np.count_nonzero(above[1:] & ~above[:-1]))
    return kurt, peak, starts / (x.size / rate)


def impulsive_statistics(force_x: Any, force_y: Any, rate: float,
                         threshold_sigma: float = EXCURSION_SIGMA) -> dict[str, float]:
    """Kurtosis, peak/σ and 4σ-excursion rate of F_x, F_y and |F| (module docstring).

    Parameters
    ----------
    force_x, force_y : array_like, shape (n,)
        The drum force components [N], sampled at ``rate`` (box-filtered samples
        of :class:`~gearvib.mill.result.MillResult`); n ≥ 4.
    rate : float
        Sampling rate [Hz] (``RunSettings.output_rate``).
    threshold_sigma : float
        Excursion threshold in standard deviations [-] (default 4).

    Returns
    -------
    dict
        ``kurtosis_{x,y,mag}`` [-], ``peak_sigma_{x,y,mag}`` [-],
        ``excursion_rate_{x,y,mag}`` [1/s] (``mag`` = sqrt(F_x² + F_y²)); units in
        :data:`IMPULSE_UNITS`.

    References
    ----------
    Randall, R. B. (2011). *Vibration-based Condition Monitoring*, Wiley,
    §3.6 (kurtosis and crest factor as impulsiveness indicators),
    doi:10.1002/9780470977668.
    """
    fx = np.asarray(force_x, dtype=float).ravel()
    fy = np.asarray(force_y, dtype=float).ravel()
    if fx.size < 4:
        raise ParameterError("force_x", f"{fx.size} samples", "needs at least 4 samples")
    if fy.shape != fx.shape:
        raise ParameterError("force_y", f"{fy.size} samples", f"must match force_x ({fx.size})")
    if not (np.all(np.isfinite(fx)) and np.all(np.isfinite(fy))):
        raise ParameterError("force_x", "non-finite samples", "must be finite")
    rate = check_range("rate", rate, 0.0, None, low_inclusive=False, unit="Hz")
    k = check_range("threshold_sigma", threshold_sigma, 0.0, None, low_inclusive=False)
    out: dict[str, float] = {}
    for name, x in (("x", fx), ("y", fy), ("mag", np.hypot(fx, fy))):
        kurt, peak, exc = _one(x, rate, k)
        out[f"kurtosis_{name}"] = kurt
        out[f"peak_sigma_{name}"] = peak
        out[f"excursion_rate_{name}"] = exc
    return out


def result_impulsive_statistics(result) -> dict[str, float]:
    """:func:`impulsive_statistics` of a :class:`~gearvib.mill.result.MillResult`'s
    total drum force (shell + end walls) at its ``settings.output_rate`` [Hz]."""
    return impulsive_statistics(result.force_x, result.force_y, result.settings.output_rate)
