"""N-D input (samples along ``axis``) equals the loop of 1-D calls, for every signal function.

Definitional check: an N-D call is *defined* as the 1-D call on each
signal with the batch shape kept in front. The comparison is exact
(``assert_array_equal``): the batched path runs the same 1-D code on a
contiguous copy of each signal, so not even round-off may differ.
"""

from __future__ import annotations

import dataclasses
import importlib

import numpy as np
import pytest

from gearvib.errors import ParameterError

from .synth import gear_signal

# modules (gearvib.signals re-exports functions of the same names as some of them)
env, gi, imp, ind, kg, snr, spectrum, statistics, stft, tsa = (
    importlib.import_module(f"gearvib.signals.{m}") for m in (
        "envelope", "gear_indicators", "impulsiveness", "indicators", "kurtogram", "snr",
        "spectrum", "statistics", "stft", "tsa"))

FS, FR, Z, ZM = 20000.0, 500 / 60, 66, 59


def _signals(n_ch: int = 3, duration: float = 0.6) -> np.ndarray:
    """Channels of different content: crack, no crack, a stronger crack with noise."""
    return np.stack([gear_signal(duration=duration, crack=c, seed=k, noise=0.05 + 0.05 * k)
                     for k, c in zip(range(n_ch), (1.0, 0.0, 2.0, 0.5), strict=False)])


def _revs(n_ch: int = 3) -> np.ndarray:
    """TSA revolutions (2400 samples) of the channels."""
    return tsa.tsa(_signals(n_ch), FS, rotation_frequency=FR).signal


#: name -> (function of (array, axis), "signal" or "rev" input)
CASES = {
    "rms": (lambda x, **k: statistics.rms(x, **k), "signal"),
    "peak": (lambda x, **k: statistics.peak(x, **k), "signal"),
    "peak_to_peak": (lambda x, **k: statistics.peak_to_peak(x, **k), "signal"),
    "crest_factor": (lambda x, **k: statistics.crest_factor(x, **k), "signal"),
    "standardized_moment": (lambda x, **k: statistics.standardized_moment(x, 5, **k), "signal"),
    "skewness": (lambda x, **k: statistics.skewness(x, **k), "signal"),
    "kurtosis": (lambda x, **k: statistics.kurtosis(x, **k), "signal"),
    "robust_scale": (lambda x, **k: imp.robust_scale(x, **k), "signal"),
    "impulse_ratio": (lambda x, **k: imp.impulse_ratio(x, 3.0, **k), "signal"),
    "moors_kurtosis": (lambda x, **k: imp.moors_kurtosis(x, **k), "signal"),
    "fm0": (lambda x, **k: gi.fm0(x, Z, **k), "rev"),
    "fm0_matlab": (lambda x, **k: gi.fm0_matlab(x, Z, 3, **k), "rev"),
    "fm4": (lambda x, **k: gi.fm4(x, **k), "rev"),
    "m6a": (lambda x, **k: gi.m6a(x, **k), "rev"),
    "m8a": (lambda x, **k: gi.m8a(x, **k), "rev"),
    "na4": (lambda x, **k: gi.na4(x, **k), "rev"),
    "na4_star": (lambda x, **k: gi.na4_star(x, 0.02, **k), "rev"),
    "nb4": (lambda x, **k: gi.nb4(x, **k), "rev"),
    "sideband_index": (lambda x, **k: gi.sideband_index(x, Z, **k), "rev"),
    "sideband_level_factor": (lambda x, **k: gi.sideband_level_factor(x, Z, **k), "rev"),
    "teager_energy": (lambda x, **k: gi.teager_energy(x, **k), "rev"),
    "energy_operator": (lambda x, **k: gi.energy_operator(x, **k), "rev"),
    "order_amplitudes": (lambda x, **k: tsa.order_amplitudes(x, **k), "rev"),
    "regular_signal": (lambda x, **k: tsa.regular_signal(x, Z, sidebands=2, **k), "rev"),
    "difference_signal": (lambda x, **k: tsa.difference_signal(x, Z, **k), "rev"),
    "residual_signal": (lambda x, **k: tsa.residual_signal(x, Z, **k), "rev"),
    "band_envelope": (lambda x, **k: tsa.band_envelope(x, Z, **k), "rev"),
    "tsa": (lambda x, **k: tsa.tsa(x, FS, rotation_frequency=FR, **k), "signal"),
    "tsa_linear_off_grid": (lambda x, **k: tsa.tsa(x, FS, rotation_frequency=7.9,
                                                   interpolation="linear", **k), "signal"),
    "angle_resample": (lambda x, **k: tsa.angle_resample(x, FS, rotation_frequency=FR, **k),
                       "signal"),
    "synchronous_part": (lambda x, **k: tsa.synchronous_part(x, FS, rotation_frequency=FR, **k),
                         "signal"),
    "nonsynchronous": (lambda x, **k: tsa.nonsynchronous(
        x, FS, rotation_frequency=FR, other_rotation_frequency=FR * Z / ZM, **k), "signal"),
    "analytic_band": (lambda x, **k: env.analytic_band(x, FS, (300.0, 800.0), **k), "signal"),
    "envelope": (lambda x, **k: env.envelope(x, FS, mesh_frequency=550.0, **k), "signal"),
    "envelope_spectrum": (lambda x, **k: env.envelope_spectrum(x, FS, mesh_frequency=550.0, **k),
                          "signal"),
    "squared_envelope_spectrum": (lambda x, **k: env.squared_envelope_spectrum(
        x, FS, (300.0, 800.0), window="boxcar", **k), "signal"),
    "envelope_snr": (lambda x, **k: snr.envelope_snr(x, FS, FR, mesh_frequency=550.0, **k),
                     "signal"),
    "amplitude_spectrum": (lambda x, **k: spectrum.amplitude_spectrum(x, FS, "flattop", **k),
                           "signal"),
    "stft": (lambda x, **k: stft.stft(x, FS, 512, **k), "signal"),
    "spectrogram": (lambda x, **k: stft.spectrogram(x, FS, 256, 64, **k), "signal"),
    "envelope_stft": (lambda x, **k: stft.envelope_stft(x, FS, mesh_frequency=550.0, **k),
                      "signal"),
    "spectral_kurtosis": (lambda x, **k: kg.spectral_kurtosis(x, FS, 128, **k), "signal"),
    "fast_kurtogram": (lambda x, **k: kg.fast_kurtogram(x, FS, 4, **k), "signal"),
    "indicators": (lambda x, **k: ind.indicators(x, FS, rotation_frequency=FR, teeth=Z,
                                                 teeth_mate=ZM, baseline_variance=0.02, **k),
                   "signal"),
    "difference_and_residual": (lambda x, **k: ind.difference_and_residual(
        x, FS, rotation_frequency=FR, teeth=Z, **k), "signal"),
}


def _assert_stacked(batched, singles, lead: tuple[int, ...]) -> None:
    """``batched`` equals the per-signal results stacked in front, exactly."""
    s0 = singles[0]
    if isinstance(s0, dict):
        assert list(batched) == list(s0)
        for k in s0:
            _assert_stacked(batched[k], [s[k] for s in singles], lead)
    elif isinstance(s0, tuple) and not dataclasses.is_dataclass(s0):
        for i in range(len(s0)):
            _assert_stacked(batched[i], [s[i] for s in singles], lead)
    elif isinstance(s0, list):
        for i in range(len(s0)):
            _assert_stacked(batched[i], [s[i] for s in singles], lead)
    elif dataclasses.is_dataclass(s0):
        for f in dataclasses.fields(s0):
            b, v0 = getattr(batched, f.name), getattr(s0, f.name)
            if f.name in type(s0)._BATCHED:
                _assert_stacked(b, [getattr(s, f.name) for s in singles], lead)
            else:  # shared by every signal (frequencies, frame times, counts)
                for s in singles:
                    np.testing.assert_array_equal(getattr(s, f.name), v0)
                np.testing.assert_array_equal(b, v0)
    else:
        expect = np.stack([np.asarray(s) for s in singles]).reshape(lead + np.shape(s0))
        got = np.asarray(batched)
        assert got.shape == expect.shape
        np.testing.assert_array_equal(got, expect)


@pytest.mark.parametrize("name", CASES)
def test_nd_equals_the_loop_of_1d_calls(name):
    f, kind = CASES[name]
    x = _signals() if kind == "signal" else _revs()
    singles = [f(row) for row in x]
    _assert_stacked(f(x), singles, (x.shape[0],))
    # the signal axis first: same numbers
    _assert_stacked(f(x.T, axis=0), singles, (x.shape[0],))
    # two batch axes (2, 2, n): the leading shape is kept
    x4 = np.concatenate([x, x[:1]])[:4].reshape(2, 2, -1)
    _assert_stacked(f(x4), [f(row) for row in x4.reshape(4, -1)], (2, 2))


def test_indicators_on_4_channels_equal_four_1d_calls():
    """The issue's acceptance test: shape (4, n), axis=-1, and axis=0 on the transpose."""
    x = _signals(4)
    singles = [ind.indicators(row, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM)
               for row in x]
    for d in (ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM),
              ind.indicators(x.T, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM, axis=0)):
        assert list(d) == list(ind.INDICATOR_NAMES)
        for k, v in d.items():
            assert isinstance(v, np.ndarray) and v.shape == (4,), k
            np.testing.assert_array_equal(v, [s[k] for s in singles], err_msg=k)
    assert all(isinstance(v, float) for v in singles[0].values())  # 1-D: floats


def test_per_signal_companions_are_sliced_per_signal():
    revs = _revs(2)
    d = tsa.difference_signal(revs, Z)
    reg = tsa.regular_signal(revs, Z)
    np.testing.assert_array_equal(gi.energy_ratio(d, reg),
                                  [gi.energy_ratio(d[i], reg[i]) for i in range(2)])
    r = tsa.residual_signal(revs, Z)
    prev = [1.5 * r, 0.5 * r]  # one history per signal, same leading shape
    np.testing.assert_array_equal(gi.na4(r, prev),
                                  [gi.na4(r[i], [p[i] for p in prev]) for i in range(2)])
    with pytest.raises(ParameterError) as e:
        gi.energy_ratio(d, reg[:1])
    assert e.value.name == "regular"


def test_per_sample_speed_is_shared_by_the_batch():
    x = _signals(2, duration=0.5)
    f = np.linspace(8.0, 9.0, x.shape[1])
    res = tsa.tsa(x, FS, rotation_frequency=f, samples_per_rev=512)
    for i in range(2):
        np.testing.assert_array_equal(res.signal[i],
                                      tsa.tsa(x[i], FS, rotation_frequency=f,
                                              samples_per_rev=512).signal)


@pytest.mark.parametrize("axis", [2, -3, 1.0, True])
def test_bad_axis_names_the_parameter(axis):
    with pytest.raises(ParameterError) as e:
        statistics.rms(np.ones((2, 10)), axis=axis)
    assert e.value.name == "axis"


def test_non_finite_sample_in_any_channel_is_refused_before_work():
    x = _signals(2)
    x[1, 7] = np.nan
    with pytest.raises(ParameterError) as e:
        ind.indicators(x, FS, rotation_frequency=FR, teeth=Z)
    assert e.value.name == "signal" and "non-finite" in str(e.value)


def test_plots_need_one_signal():
    x = _signals(2)
    with pytest.raises(ParameterError):
        spectrum.amplitude_spectrum(x, FS).plot()
    with pytest.raises(ParameterError):
        stft.spectrogram(x, FS, 256).plot()
