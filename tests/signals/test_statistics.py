"""Statistical indicators against their definitions, analytic values and scipy.stats."""

import numpy as np
import pytest
import scipy.stats

from gearvib.errors import ParameterError
from gearvib.signals import statistics as st


def test_gaussian_noise_kurtosis_is_3_within_sampling_tolerance():
    n = 200_000
    x = np.random.default_rng(1).standard_normal(n)
    # sampling sd of the kurtosis estimate of Gaussian noise: sqrt(24/N)
    assert abs(st.kurtosis(x) - 3.0) < 4 * np.sqrt(24 / n)


def test_sine_kurtosis_crest_rms():
    n_per, periods = 200, 50
    x = 2.5 * np.sin(2 * np.pi * np.arange(n_per * periods) / n_per)
    assert st.kurtosis(x) == pytest.approx(1.5, abs=1e-12)
    assert st.rms(x) == pytest.approx(2.5 / np.sqrt(2), rel=1e-12)
    assert st.crest_factor(x) == pytest.approx(np.sqrt(2), rel=1e-12)
    assert st.skewness(x) == pytest.approx(0.0, abs=1e-12)
    assert st.peak_to_peak(x) == pytest.approx(5.0, rel=1e-12)


@pytest.mark.parametrize("period", [2, 5, 40, 1000])
def test_periodic_impulse_train_kurtosis_analytic(period):
    # one impulse of height a every P samples: a Bernoulli(p = 1/P) variable times a,
    # plain kurtosis (1 - 3pq) / (pq), q = 1 - p
    x = np.zeros(period * 300)
    x[::period] = 7.0
    p = 1 / period
    q = 1 - p
    assert st.kurtosis(x) == pytest.approx((1 - 3 * p * q) / (p * q), rel=1e-10)
    # crest factor: a / sqrt(p a²)
    assert st.crest_factor(x) == pytest.approx(1 / np.sqrt(p), rel=1e-12)


def test_agrees_with_scipy_stats():
    x = np.random.default_rng(2).exponential(size=5000)
    assert st.kurtosis(x) == pytest.approx(scipy.stats.kurtosis(x, fisher=False), rel=1e-12)
    assert st.skewness(x) == pytest.approx(scipy.stats.skew(x), rel=1e-12)
    assert st.standardized_moment(x, 6) == pytest.approx(
        scipy.stats.moment(x, 6) / np.var(x) ** 3, rel=1e-10)


def test_higher_gaussian_moments():
    x = np.random.default_rng(3).standard_normal(1_000_000)
    assert st.standardized_moment(x, 6) == pytest.approx(15.0, rel=0.05)
    assert st.standardized_moment(x, 8) == pytest.approx(105.0, rel=0.12)


@pytest.mark.parametrize("bad", [[], [1.0, np.nan, 2.0], [np.inf, 1.0], 1.0,
                                 np.ones((3, 0)), [[1.0, np.nan]]])
def test_bad_signal_names_the_parameter(bad):
    with pytest.raises(ParameterError) as e:
        st.kurtosis(bad)
    assert e.value.name == "signal"
