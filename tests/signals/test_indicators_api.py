"""indicators(signal, fs, rotation_frequency=, teeth=, ...) -> dict.

Keys, definitions, the cracked shaft, errors.
"""

import math

import numpy as np
import pytest
import scipy.stats

from gearvib.errors import ParameterError
from gearvib.signals import INDICATOR_NAMES, indicators

from .synth import gear_signal

FS, RPM, Z, ZM = 20000.0, 500.0, 66, 59


def test_every_indicator_is_a_float_with_a_snake_case_key():
    x = gear_signal(seed=26, crack=1.0, impulse_rate=3.0)
    d = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z, teeth_mate=ZM)
    assert tuple(d) == INDICATOR_NAMES
    for k in ("rms", "kurtosis", "crest_factor", "fm0", "fm4", "na4", "sideband_index"):
        assert k in d
    assert all(isinstance(v, float) for v in d.values())
    assert all(k == k.lower() and " " not in k for k in d)
    assert math.isnan(d["na4_star"])  # no baseline given
    assert all(math.isfinite(v) for k, v in d.items() if k != "na4_star")


def test_raw_statistics_are_those_of_the_signal():
    x = gear_signal(seed=27, noise=0.5)
    d = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z)
    assert d["kurtosis"] == pytest.approx(scipy.stats.kurtosis(x, fisher=False), rel=1e-12)
    assert d["rms"] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-12)
    assert d["crest_factor"] == pytest.approx(np.max(np.abs(x)) / d["rms"], rel=1e-12)


def test_sideband_index_of_the_am_gear_signal():
    # (1 + m cos 2π f_r t) cos 2π f_m t: first-order sidebands m/2 on the 66-tooth gear's shaft
    x = gear_signal(seed=0, harmonics=(1.0,), am_depth=0.2, noise=0.0)
    d = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z)
    assert d["sideband_index"] == pytest.approx(0.1, rel=1e-9)
    # FM0 = PP / A(f_m): one revolution (2400 samples) is the TSA of this noise-free signal,
    # PP ≈ 2 (1 + m) and the one mesh harmonic has amplitude 1
    rev = x[:2400]
    assert d["fm0"] == pytest.approx((rev.max() - rev.min()) / 1.0, rel=1e-9)
    assert d["fm0"] == pytest.approx(2.4, rel=1e-3)


def test_cracked_mate_uses_the_other_shaft():
    t = np.arange(int(6 * FS)) / FS
    f_mate = RPM / 60 * Z / ZM
    x = (1 + 0.2 * np.cos(2 * np.pi * f_mate * t)) * np.cos(2 * np.pi * 550.0 * t)
    on_mate = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z, teeth_mate=ZM,
                         cracked="mate", min_revolutions=2)
    on_gear = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z, teeth_mate=ZM)
    assert on_mate["sideband_index"] == pytest.approx(0.1, rel=0.02)
    assert on_gear["sideband_index"] < 0.01
    assert on_mate["envelope_snr"] > on_gear["envelope_snr"] + 10


def test_na4_star_with_a_baseline():
    x = gear_signal(seed=28)
    d = indicators(x, FS, rotation_frequency=RPM / 60, teeth=Z, baseline_variance=0.01)
    assert math.isfinite(d["na4_star"]) and d["na4_star"] > 0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"signal": []}, "signal"),
        ({"signal": [1.0, np.nan] * 40000}, "signal"),
        ({"fs": 0.0}, "fs"),
        ({"fs": -1.0}, "fs"),
        ({"rotation_frequency": 0.0}, "rotation_frequency"),
        ({"teeth": 0}, "teeth"),
        ({"band": (500.0, 15000.0)}, "band"),
        ({"signal": np.ones(2000)}, "signal"),  # 0.1 s < 2 revolutions
        ({"cracked": "mate"}, "teeth_mate"),
        ({"cracked": "pinion"}, "cracked"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    args = {"signal": gear_signal(duration=1.0, seed=1), "fs": FS, "rotation_frequency": RPM / 60,
            "teeth": Z}
    args.update(kwargs)
    with pytest.raises(ParameterError) as e:
        indicators(args.pop("signal"), args.pop("fs"), **args)
    assert e.value.name == name
