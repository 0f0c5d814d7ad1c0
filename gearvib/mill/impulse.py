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
* **excursion rate above 4σ** [1/s]: the number of *excursions* divided by
  the record length ``n / rate``. An excursion is a maximal run of samples
  with ``|x − x̄| > 4σ``, runs separated by less than ``hold_off`` (default
  :data:`HOLD_OFF` = 2 ms) counting as one: an impact on the liner lasts
  1–8 ms (ball–drum contact at D_b = 30–120 mm), and force chatter from one
  sample to the next — Yade's record has twice the embedded engine's
  (docs/yade.md) — would otherwise split one impact into several runs.
  ``excursion_rate_raw_*`` is the count without hold-off. For white Gaussian
  noise each sample exceeds with probability ``2·P(Z > 4) = 6.334·10⁻⁵``, and
  two exceedances within 2 ms are ~10² times rarer, so both rates are
  ``2·P(Z > 4)·rate``; a train of isolated spikes gives its spike rate.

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

#: excursions closer than this count as one [s]
HOLD_OFF = 0.002

#: keys of :func:`impulsive_statistics` and their units
IMPULSE_UNITS: dict[str, str] = {
    **{f"kurtosis_{c}": "-" for c in ("x", "y", "mag")},
    **{f"peak_sigma_{c}": "-" for c in ("x", "y", "mag")},
    **{f"excursion_rate_{c}": "1/s" for c in ("x", "y", "mag")},
    **{f"excursion_rate_raw_{c}": "1/s" for c in ("x", "y", "mag")},
}


def _one(x: np.ndarray, rate: float, k: float, hold: float
         ) -> tuple[float, float, float, float]:
    """(kurtosis [-], peak/σ [-], excursion rate with / without hold-off [1/s])."""
    d = x - x.mean()
    m2 = float(np.mean(d * d))
    if not m2 > 0.0:
        return float("nan"), float("nan"), 0.0, 0.0
    sigma = m2**0.5
    kurt = float(np.mean(d**4)) / (m2 * m2)
    peak = float(np.max(np.abs(d))) / sigma
    idx = np.flatnonzero(np.abs(d) > k * sigma)
    seconds = x.size / rate
    if idx.size == 0:
        return kurt, peak, 0.0, 0.0
    gaps = np.diff(idx) - 1  # samples below the threshold between two above it
    raw = 1 + int(np.count_nonzero(gaps > 0))
    merged = 1 + int(np.count_nonzero(gaps >= hold * rate))
    return kurt, peak, merged / seconds, raw / seconds


def impulsive_statistics(force_x: Any, force_y: Any, rate: float,
                         threshold_sigma: float = EXCURSION_SIGMA,
                         hold_off: float = HOLD_OFF) -> dict[str, float]:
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
    hold_off : float
        Runs above the threshold separated by fewer than ``hold_off · rate``
        samples below it are one excursion [s] (default 2 ms; 0 = every run).

    Returns
    -------
    dict
        ``kurtosis_{x,y,mag}`` [-], ``peak_sigma_{x,y,mag}`` [-],
        ``excursion_rate_{x,y,mag}`` [1/s] (with hold-off),
        ``excursion_rate_raw_{x,y,mag}`` [1/s] (without; ``mag`` = sqrt(F_x² + F_y²)); units in
        :data:`IMPULSE_UNITS`.

    References
    ----------
    Randall, R. B. (2011). *Vibration-based Condition Monitoring*, Wiley,
    §3.6 (kurtosis and crest factor as impulsiveness indicators),
    doi:10.1002/9780470977668.

    Examples
    --------
    Gaussian noise has kurtosis 3; one large impact raises it:

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> fx, fy = rng.normal(size=20000), rng.normal(size=20000)
    >>> s = impulsive_statistics(fx, fy, 10000.0)
    >>> round(s["kurtosis_x"], 1)
    3.0
    >>> fx[5000] = 50.0
    >>> impulsive_statistics(fx, fy, 10000.0)["kurtosis_x"] > 10
    True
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
    hold = check_range("hold_off", hold_off, 0.0, None, unit="s")
    out: dict[str, float] = {}
    for name, x in (("x", fx), ("y", fy), ("mag", np.hypot(fx, fy))):
        kurt, peak, exc, raw = _one(x, rate, k, hold)
        out[f"kurtosis_{name}"] = kurt
        out[f"peak_sigma_{name}"] = peak
        out[f"excursion_rate_{name}"] = exc
        out[f"excursion_rate_raw_{name}"] = raw
    return out


def result_impulsive_statistics(result) -> dict[str, float]:
    """:func:`impulsive_statistics` of a mill run's total drum force.

    The run is a :class:`~gearvib.mill.result.MillResult`; the total force
    is shell + end walls, at the result's ``settings.output_rate`` [Hz].

    Parameters
    ----------
    result : gearvib.mill.result.MillResult
        A recorded mill run.

    Returns
    -------
    dict
        As :func:`impulsive_statistics`: kurtosis [-], peak/σ [-] and
        excursion rates [1/s] of F_x, F_y and |F|.

    Examples
    --------
    A synthetic record (no DEM run): Gaussian shell force, no end-wall force.

    >>> import numpy as np
    >>> from gearvib.mill.result import MillResult
    >>> from gearvib.mill.scene import MillScene
    >>> from gearvib.mill.settings import RunSettings
    >>> n = 20000
    >>> f = np.random.default_rng(1).normal(size=(n, 3))
    >>> r = MillResult(MillScene(), RunSettings(duration=2.0), "embedded", np.arange(n) / 1e4,
    ...                f, np.zeros((n, 3)), np.zeros(n), np.zeros(n), np.zeros(n, int), np.zeros(n))
    >>> round(result_impulsive_statistics(r)["kurtosis_y"], 1)
    3.0
    """
    return impulsive_statistics(result.force_x, result.force_y, result.settings.output_rate)
