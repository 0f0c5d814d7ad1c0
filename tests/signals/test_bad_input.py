"""Bad input to every public entry point -> ParameterError naming the parameter, before work."""

import numpy as np
import pytest

from gearvib.errors import ParameterError
from gearvib.signals import (
    amplitude_spectrum,
    envelope,
    envelope_stft,
    fast_kurtogram,
    indicators,
    spectral_kurtosis,
    spectrogram,
    tsa,
)
from gearvib.signals.snr import envelope_snr

FS = 20000.0
GOOD = np.random.default_rng(0).standard_normal(int(FS))  # 1 s = 8.3 revolutions at 500 rpm

CALLS = {
    "amplitude_spectrum": lambda x, fs: amplitude_spectrum(x, fs),
    "envelope": lambda x, fs: envelope(x, fs, (100.0, 900.0)),
    "envelope_stft": lambda x, fs: envelope_stft(x, fs, mesh_frequency=550.0, nperseg=64),
    "spectrogram": lambda x, fs: spectrogram(x, fs, nperseg=64),
    "tsa": lambda x, fs: tsa(x, fs, rotation_frequency=500 / 60),
    "spectral_kurtosis": lambda x, fs: spectral_kurtosis(x, fs, nperseg=16),
    "fast_kurtogram": lambda x, fs: fast_kurtogram(x, fs, nlevel=1),
    "envelope_snr": lambda x, fs: envelope_snr(x, fs, 8.33, mesh_frequency=550.0),
    "indicators": lambda x, fs: indicators(x, fs, rotation_frequency=500 / 60, teeth=66),
}


@pytest.mark.parametrize("name", CALLS)
@pytest.mark.parametrize("bad", [np.array([]), np.r_[GOOD[:-1], np.nan], np.r_[np.inf, GOOD]])
def test_empty_or_non_finite_signal(name, bad):
    with pytest.raises(ParameterError) as e:
        CALLS[name](bad, FS)
    assert e.value.name == "signal"


@pytest.mark.parametrize("name", CALLS)
@pytest.mark.parametrize("fs", [0.0, -20000.0, np.nan, np.inf])
def test_fs_not_positive(name, fs):
    with pytest.raises(ParameterError) as e:
        CALLS[name](GOOD, fs)
    assert e.value.name == "fs"


@pytest.mark.parametrize("band", [(100.0, 10001.0), (10500.0, 11000.0)])
def test_band_above_nyquist(band):
    for call in (lambda: envelope(GOOD, FS, band), lambda: envelope_stft(GOOD, FS, band),
                 lambda: indicators(GOOD, FS, rotation_frequency=500 / 60, teeth=66, band=band),
                 lambda: envelope_snr(GOOD, FS, 8.33, band=band)):
        with pytest.raises(ParameterError) as e:
            call()
        assert e.value.name == "band"


def test_too_few_revolutions_for_tsa():
    short = GOOD[:4000]  # 0.2 s = 1.67 revolutions at 500 rpm
    for call in (lambda: tsa(short, FS, rotation_frequency=500 / 60),
                 lambda: indicators(short, FS, rotation_frequency=500 / 60, teeth=66)):
        with pytest.raises(ParameterError) as e:
            call()
        assert e.value.name == "signal" and "revolutions" in str(e.value)


def test_speed_array_in_indicators():
    with pytest.raises(ParameterError) as e:
        indicators(GOOD, FS, rotation_frequency=np.full(GOOD.size, 500 / 60), teeth=66)
    assert e.value.name == "rotation_frequency"
