"""``indicators(..., names=)`` computes only what is asked, and the values equal the full call."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from gearvib.errors import ParameterError

from .synth import gear_signal

ind = importlib.import_module("gearvib.signals.indicators")

FS, FR, Z, ZM = 20000.0, 500 / 60, 66, 59
#: the expensive stages, as the names indicators() calls them by
EXPENSIVE = ("angle_resample", "spectral_kurtosis", "fast_kurtogram", "envelope_snr",
             "nonsynchronous")


@pytest.fixture
def calls(monkeypatch):
    """Count the calls of each expensive stage (the real functions still run)."""
    counts = dict.fromkeys(EXPENSIVE, 0)
    for name in EXPENSIVE:
        real = getattr(ind, name)

        def counted(*a, _real=real, _name=name, **k):
            counts[_name] += 1
            return _real(*a, **k)

        monkeypatch.setattr(ind, name, counted)
    return counts


def _x():
    return gear_signal(duration=1.0, crack=1.0, seed=4, impulse_rate=3.0)


def test_raw_names_skip_the_kurtogram_and_every_other_expensive_stage(calls):
    x = _x()
    d = ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM,
                       names=("rms", "kurtosis"))
    assert list(d) == ["rms", "kurtosis"]
    assert calls == dict.fromkeys(EXPENSIVE, 0)
    full = ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM)
    assert calls == dict.fromkeys(EXPENSIVE, 1)  # the counter does see the full call
    assert d == {"rms": full["rms"], "kurtosis": full["kurtosis"]}
    # independent reference for the two values
    assert d["rms"] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-12)
    xc = x - x.mean()
    assert d["kurtosis"] == pytest.approx(np.mean(xc**4) / np.mean(xc**2) ** 2, rel=1e-12)


@pytest.mark.parametrize("stage", sorted(set(ind.INDICATOR_STAGE.values()) - {"raw"}))
def test_each_stage_runs_alone_and_gives_the_full_call_values(calls, stage):
    x = _x()
    names = [n for n, s in ind.INDICATOR_STAGE.items() if s == stage]
    d = ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM, names=names)
    called = {k for k, v in calls.items() if v}
    expect = {"tsa": {"angle_resample"}, "kurtogram": {"fast_kurtogram"}}.get(stage, {stage})
    assert called == expect
    full = ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, teeth_mate=ZM)
    np.testing.assert_array_equal([d[n] for n in names], [full[n] for n in names])


def test_names_order_and_a_single_name():
    x = _x()
    d = ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, names=["kurtosis", "fm4", "rms"])
    assert list(d) == ["kurtosis", "fm4", "rms"]
    assert list(ind.indicators(x, FS, rotation_frequency=FR, teeth=Z, names="rms")) == ["rms"]


@pytest.mark.parametrize("names", [("rms", "bogus"), (), [3], "kurtosi"])
def test_unknown_names_are_refused_naming_names_the_value_and_the_valid_ones(calls, names):
    with pytest.raises(ParameterError) as e:
        ind.indicators(_x(), FS, rotation_frequency=FR, teeth=Z, names=names)
    assert e.value.name == "names"
    assert "fm4" in str(e.value) and "moors_kurtosis" in str(e.value)
    if names == ("rms", "bogus"):
        assert "bogus" in str(e.value)
    assert calls == dict.fromkeys(EXPENSIVE, 0)


def test_every_indicator_has_a_stage():
    assert set(ind.INDICATOR_STAGE) == set(ind.INDICATOR_NAMES)
