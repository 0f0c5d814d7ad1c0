"""One shaft-speed unit (Hz, ``rotation_frequency``) and one mesh frequency across the layer."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pytest

import gearvib.model.mesh
import gearvib.signals

OLD_SPEED_KEYWORDS = {"rpm", "other_rpm", "shaft_hz", "f_shaft", "rpm_c"}


def _public_callables():
    for info in pkgutil.iter_modules(gearvib.signals.__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"gearvib.signals.{info.name}")
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if callable(obj) and getattr(obj, "__module__", None) == mod.__name__:
                yield f"{info.name}.{name}", obj


def test_no_public_signals_function_takes_a_speed_in_rpm():
    bad = []
    for name, obj in _public_callables():
        target = obj.__init__ if inspect.isclass(obj) else obj
        try:
            params = inspect.signature(target).parameters
        except (TypeError, ValueError):
            continue
        bad += [f"{name}({p})" for p in params if p in OLD_SPEED_KEYWORDS]
    assert not bad, bad


def test_one_mesh_frequency_keyword_only():
    assert gearvib.signals.mesh_frequency is gearvib.model.mesh.mesh_frequency
    assert gearvib.signals.indicators.__module__ == "gearvib.signals.indicators"
    # paper §4.2: 66 teeth at 500 rpm mesh at 66 · 500 / 60 = 550 Hz
    assert gearvib.signals.mesh_frequency(teeth=66, rotation_frequency=500 / 60) == \
        pytest.approx(550.0, rel=1e-15)
    with pytest.raises(TypeError):  # an old positional (rpm, teeth) call cannot pass silently
        gearvib.signals.mesh_frequency(500.0, 66)


def test_speed_is_keyword_only_where_its_unit_changed():
    import numpy as np

    from gearvib.signals import indicators, tsa

    x = np.random.default_rng(0).standard_normal(20000)
    with pytest.raises(TypeError):
        tsa(x, 20000.0, 500.0)  # was rpm, positional: refused rather than read as 500 Hz
    with pytest.raises(TypeError):
        indicators(x, 20000.0, 500.0, 66)
