"""TOML parameter sets: round trip through tomllib, overrides, and clear errors."""

import tomllib
from dataclasses import dataclass, field

import pytest

from gearvib.config import apply_overrides, to_dict, to_toml
from gearvib.errors import ParameterError, check_int, check_range


@dataclass(frozen=True)
class Bearing:
    stiffness: float = 1.0e8  # N/m
    damping: float = 0.0  # N s/m


@dataclass(frozen=True)
class Rig:
    rpm: float = 500.0
    teeth: tuple = (66, 59)
    name: str = "survib"
    lifters: int = 8
    exact_crack: bool = True
    bearing: Bearing = field(default_factory=Bearing)


def test_toml_round_trip_is_exact():
    text = to_toml({"rig": to_dict(Rig())})
    back = tomllib.loads(text)["rig"]
    assert back == {"rpm": 500.0, "teeth": [66, 59], "name": "survib", "lifters": 8,
                    "exact_crack": True, "bearing": {"stiffness": 1.0e8, "damping": 0.0}}
    assert apply_overrides(Rig(), back) == Rig()


def test_subset_override_keeps_other_defaults():
    r = apply_overrides(Rig(), {"bearing": {"damping": 50}, "rpm": 1000})
    assert r.bearing == Bearing(stiffness=1.0e8, damping=50.0)
    assert r.rpm == 1000.0 and isinstance(r.rpm, float)
    assert r.lifters == 8


def test_unknown_key_names_valid_keys():
    with pytest.raises(ParameterError) as exc:
        apply_overrides(Rig(), {"bearing": {"stifness": 1.0}}, prefix="rig")
    assert "rig.bearing.stifness" in str(exc.value)
    assert "rig.bearing.stiffness" in str(exc.value)


@pytest.mark.parametrize("key,value", [("rpm", "fast"), ("lifters", 2.5), ("exact_crack", 1),
                                       ("rpm", float("nan"))])
def test_wrong_types_rejected(key, value):
    with pytest.raises(ParameterError, match=key):
        apply_overrides(Rig(), {key: value})


def test_check_range_messages():
    with pytest.raises(ParameterError, match=r"duration.*\(0, inf\)"):
        check_range("duration", -1.0, 0.0, None, low_inclusive=False)
    with pytest.raises(ParameterError, match="duration"):
        check_range("duration", float("nan"), 0.0)
    assert check_range("crack", 0.3, 0.0, 1.0, high_inclusive=False) == 0.3
    with pytest.raises(ParameterError, match=r"crack.*\[0, 1\)"):
        check_range("crack", 1.0, 0.0, 1.0, high_inclusive=False)
    with pytest.raises(ParameterError, match="elements"):
        check_int("elements", 2.5, 1)


@pytest.mark.parametrize("section, key, value, valid", [
    # a wrong type is told the range a right value takes, as an out-of-range one is
    ("gearbox.solver", "beta", float("nan"), "must be a finite number in [0.25, 0.5]"),
    ("mill.liner", "n_lifters", 2.5, "must be an integer in [1, 360]"),
    ("mill.liner", "n_lifters", "a", "must be an integer in [1, 360]"),
    ("gearbox.solver", "beta", "x", "must be a finite number in [0.25, 0.5]"),
])
def test_a_wrong_type_in_a_config_names_the_range(section, key, value, valid):
    from gearvib.config import section_class

    top, sub = section.split(".")
    cls = section_class(top)
    with pytest.raises(ParameterError) as info:
        apply_overrides(cls(), {sub: {key: value}}, prefix=top)
    assert info.value.name == f"{section}.{key}" and info.value.valid.startswith(valid), info.value
