"""The impulsive statistics of a drum-force record against hand computations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearvib.errors import ParameterError
from gearvib.mill.impulse import impulsive_statistics


def test_gaussian_series_kurtosis_three_and_excursion_rate_of_the_tail():
    rate = 10000.0
    rng = np.random.default_rng(7)
    n = 4_000_000
    x = 300.0 * rng.standard_normal(n) + 5.0
    y = 400.0 * rng.standard_normal(n) - 1300.0
    s = impulsive_statistics(x, y, rate)
    assert s["kurtosis_x"] == pytest.approx(3.0, abs=0.02)
    assert s["kurtosis_y"] == pytest.approx(3.0, abs=0.02)
    # two-sided Gaussian tail beyond 4 sigma: 2 P(Z > 4) = erfc(4 / sqrt 2)
    p = math.erfc(4.0 / math.sqrt(2.0))
    expected = p * rate  # [1/s]; ~254 excursions in the 400 s record
    assert s["excursion_rate_x"] == pytest.approx(expected, rel=0.15)
    assert s["excursion_rate_y"] == pytest.approx(expected, rel=0.15)
    assert s["excursion_rate_raw_x"] == pytest.approx(expected, rel=0.15)
    # the largest of n Gaussian samples lies near sqrt(2 ln n) sigma
    assert s["peak_sigma_x"] == pytest.approx(math.sqrt(2.0 * math.log(n)), rel=0.12)


def test_spike_train_known_values():
    """n samples, zero except k spikes of height a: mean a k/n, m2, m4 by hand."""
    rate, n, k, a = 1000.0, 10000, 10, 50.0
    x = np.zeros(n)
    x[np.arange(k) * (n // k) + 17] = a
    p = k / n
    m2 = a * a * p * (1 - p)
    m4 = a**4 * (p * (1 - p) ** 4 + (1 - p) * p**4)
    s = impulsive_statistics(x, np.cos(np.arange(n) * 0.3), rate)
    assert s["kurtosis_x"] == pytest.approx(m4 / m2**2, rel=1e-12)
    assert s["peak_sigma_x"] == pytest.approx(a * (1 - p) / math.sqrt(m2), rel=1e-12)
    assert s["excursion_rate_x"] == pytest.approx(k / (n / rate), rel=1e-12)  # 1 per second
    # a sampled cosine: kurtosis 1.5, peak sqrt 2 sigma, never beyond 4 sigma
    assert s["kurtosis_y"] == pytest.approx(1.5, rel=2e-3)
    assert s["peak_sigma_y"] == pytest.approx(math.sqrt(2.0), rel=2e-3)
    assert s["excursion_rate_y"] == 0.0


def test_a_wide_spike_is_one_excursion_and_the_magnitude_is_hypot():
    rate = 100.0
    x = np.zeros(2000)
    x[500:505] = 100.0  # one excursion of 5 samples
    y = np.full(2000, 3.0)
    s = impulsive_statistics(x, y, rate)
    assert s["excursion_rate_x"] == pytest.approx(1.0 / 20.0)
    mag = np.hypot(x, y)
    d = mag - mag.mean()
    assert s["kurtosis_mag"] == pytest.approx(np.mean(d**4) / np.mean(d**2) ** 2, rel=1e-12)


@pytest.mark.parametrize("kw", [dict(force_x=[1.0, 2.0], force_y=[1.0, 2.0], rate=10.0),
                                dict(force_x=np.ones(8), force_y=np.ones(7), rate=10.0),
                                dict(force_x=np.ones(8), force_y=np.ones(8), rate=0.0),
                                dict(force_x=np.r_[np.ones(7), np.nan], force_y=np.ones(8),
                                     rate=10.0)])
def test_bad_input_raises(kw):
    with pytest.raises(ParameterError):
        impulsive_statistics(**kw)


def test_hold_off_merges_runs_closer_than_it():
    """Two spikes 1 ms apart are one impact (hold-off 2 ms), 3 ms apart two."""
    rate = 10000.0
    x = np.zeros(20000)  # 2 s
    x[[1000, 1010]] = 80.0  # 9 samples (0.9 ms) below the threshold between them
    x[[9000, 9030]] = 80.0  # 29 samples (2.9 ms)
    s = impulsive_statistics(x, np.cos(np.arange(x.size) * 0.3), rate)
    assert s["excursion_rate_raw_x"] == pytest.approx(4 / 2.0)
    assert s["excursion_rate_x"] == pytest.approx(3 / 2.0)
    s0 = impulsive_statistics(x, np.cos(np.arange(x.size) * 0.3), rate, hold_off=0.0)
    assert s0["excursion_rate_x"] == s0["excursion_rate_raw_x"] == pytest.approx(2.0)
