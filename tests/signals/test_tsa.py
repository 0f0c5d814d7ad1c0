"""TSA: noise falls as 1/sqrt(revolutions), angle resampling, regular/residual/difference."""

import numpy as np
import pytest

from gearvib.errors import ParameterError
from gearvib.signals.gear_indicators import fm4
from gearvib.signals.tsa import (
    band_envelope,
    difference_signal,
    nonsynchronous,
    regular_signal,
    residual_signal,
    tsa,
)


def periodic(theta):
    """A shaft-periodic waveform of shaft angle theta [rev]: orders 1, 20, 40, 41."""
    return (0.3 * np.cos(2 * np.pi * theta) + np.cos(2 * np.pi * 20 * theta)
            + 0.2 * np.sin(2 * np.pi * 40 * theta) + 0.05 * np.cos(2 * np.pi * 41 * theta))


@pytest.mark.parametrize("sigma", [0.5, 2.0])
def test_tsa_lowers_noise_rms_by_sqrt_revolutions(sigma):
    fs, rpm = 12000.0, 600.0  # 1200 samples per revolution
    n_rev = 100
    m = 1200
    n = n_rev * m + 37
    t = np.arange(n) / fs
    x = periodic(t * rpm / 60) + sigma * np.random.default_rng(9).standard_normal(n)
    res = tsa(x, fs, rotation_frequency=rpm / 60)
    assert res.revolutions == n_rev and res.samples_per_rev == m
    noise = res.signal - periodic(np.arange(m) / m)
    # RMS estimate over M samples: relative sd 1/sqrt(2M) ~ 2 %
    assert np.sqrt(np.mean(noise**2)) == pytest.approx(sigma / np.sqrt(n_rev), rel=0.08)


def test_angle_resampling_off_grid_and_variable_speed():
    fs = 10000.0
    n = 40000
    t = np.arange(n) / fs
    # constant 437 rpm: 1372.99 samples per revolution, not an integer
    res = tsa(periodic(t * 437 / 60), fs, rotation_frequency=437 / 60)
    ref = periodic(np.arange(res.samples_per_rev) / res.samples_per_rev)
    assert np.max(np.abs(res.signal - ref)) < 1e-3
    # speed ramp 400 -> 600 rpm, the waveform is periodic in angle
    rpm = np.linspace(400.0, 600.0, n)
    theta = np.concatenate(([0.0], np.cumsum((rpm[1:] + rpm[:-1]) / 2 / 60) / fs))
    res = tsa(periodic(theta), fs, rotation_frequency=rpm / 60, samples_per_rev=1024)
    ref = periodic(np.arange(1024) / 1024)
    assert np.max(np.abs(res.signal - ref)) < 1e-3


def test_regular_difference_residual_keep_the_defined_orders():
    m, z = 2048, 20
    th = np.arange(m) / m

    def c(o, a=1.0):
        return a * np.cos(2 * np.pi * o * th + 0.1 * o)

    mesh = c(z) + c(2 * z, 0.5) + c(3 * z, 0.2)
    first_sb = c(z - 1, 0.1) + c(z + 1, 0.12) + c(2 * z + 1, 0.05)
    shaft = c(1, 0.3)
    other = c(7, 0.04) + c(z + 3, 0.03) + c(2 * z - 2, 0.02)
    rev = 0.25 + mesh + first_sb + shaft + other
    np.testing.assert_allclose(regular_signal(rev, z), mesh + first_sb + shaft, atol=1e-12)
    np.testing.assert_allclose(difference_signal(rev, z), other, atol=1e-12)
    np.testing.assert_allclose(residual_signal(rev, z), first_sb + other, atol=1e-12)


def test_fm4_of_noise_only_difference_signal_is_about_3():
    fs, rpm = 48000.0, 500.0  # 5760 samples per revolution
    n = 5760 * 20
    x = np.random.default_rng(10).standard_normal(n)
    d = difference_signal(tsa(x, fs, rotation_frequency=rpm / 60).signal, 66)
    assert fm4(d) == pytest.approx(3.0, abs=4 * np.sqrt(24 / d.size))


def test_nonsynchronous_removes_the_cyclic_part():
    fs, rpm = 12000.0, 600.0
    n = 1200 * 30
    t = np.arange(n) / fs
    noise = 0.1 * np.random.default_rng(11).standard_normal(n)
    ns = nonsynchronous(periodic(t * rpm / 60) + noise, fs, rotation_frequency=rpm / 60)
    # what is left is the noise minus its own (1/R-variance) average
    assert np.std(ns) == pytest.approx(0.1 * np.sqrt(1 - 1 / 30), rel=0.03)


def test_band_envelope_of_am_tsa():
    m, z = 4096, 30
    th = np.arange(m) / m
    rev = (1 + 0.5 * np.cos(2 * np.pi * th)) * np.cos(2 * np.pi * z * th)
    np.testing.assert_allclose(band_envelope(rev, z), 1 + 0.5 * np.cos(2 * np.pi * th),
                               atol=1e-12)


def test_too_few_revolutions_is_an_error_naming_the_signal():
    with pytest.raises(ParameterError) as e:
        tsa(np.ones(3000), 20000.0, rotation_frequency=500 / 60)  # 0.15 s = 1.25 revolutions
    assert e.value.name == "signal" and "revolutions" in str(e.value)
    with pytest.raises(ParameterError) as e:
        tsa(np.ones(30000), 20000.0, rotation_frequency=500 / 60, min_revolutions=20)
    assert e.value.name == "signal"


@pytest.mark.parametrize("f", [0.0, -10.0, np.nan, "fast"])
def test_bad_rotation_frequency(f):
    with pytest.raises(ParameterError) as e:
        tsa(np.ones(30000), 20000.0, rotation_frequency=f)
    assert e.value.name == "rotation_frequency"


def test_mesh_order_above_tsa_nyquist():
    with pytest.raises(ParameterError) as e:
        regular_signal(np.ones(64), 40)
    assert e.value.name == "teeth"


def test_nonsynchronous_removes_both_shafts():
    fs, n = 20000.0, 20000 * 6
    t = np.arange(n) / fs
    f_in, f_out = 500 / 60, 500 / 60 * 66 / 59
    sync = (periodic(t * f_in) + 0.5 * np.cos(2 * np.pi * 3 * f_out * t)
            + 0.3 * np.cos(2 * np.pi * 59 * f_out * t + 1.0))
    noise = 0.05 * np.random.default_rng(33).standard_normal(n)
    ns = nonsynchronous(sync + noise, fs, rotation_frequency=500 / 60,
                        other_rotation_frequency=500 / 60 * 66 / 59)
    # R = 50 and 55 revolutions: what remains is the noise, less ~1/R of its variance
    assert np.std(ns) == pytest.approx(0.05, rel=0.05)
    # the output shaft part stays
    assert np.std(nonsynchronous(sync + noise, fs, rotation_frequency=500 / 60)) > 0.3
