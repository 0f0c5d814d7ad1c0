"""Errors raised for bad input, and small validators that raise them.

Every check names the parameter, the value it got and the valid range, and
runs before any work starts. The CLI turns :class:`ParameterError` into exit
status 2.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any


class ParameterError(ValueError):
    """A parameter is outside its valid range (or of the wrong kind).

    Attributes
    ----------
    name : str
        The parameter's name as the user spells it (e.g. ``"duration"``).
    value : Any
        The value that was rejected.
    valid : str
        A human-readable statement of the valid range.
    """

    def __init__(self, name: str, value: Any, valid: str, hint: str = "") -> None:
        self.name = name
        self.value = value
        self.valid = valid
        # no value at all is a missing one: "missing --rpm: ...", not "--rpm = None"
        msg = (f"missing {name}: {valid}" if value is None
               else f"invalid {name} = {value!r}: {valid}")
        if hint:
            msg += f" ({hint})"
        super().__init__(msg)


class EngineError(RuntimeError):
    """An external program or numerical engine failed (blow-up, missing program)."""


def _is_number(value: Any) -> bool:
    try:
        return not isinstance(value, bool) and isinstance(float(value), float)
    except (TypeError, ValueError):
        return False


def format_bound(bound: float) -> str:
    """``bound`` as short as it can be written and still read back as the same number.

    A message's range must hold the value it prints: ``0.004996`` for a closed
    bound of 0.0049958 would be refused itself.

    >>> format_bound(0.3), format_bound(1e-4), format_bound(0.0049958333)
    ('0.3', '0.0001', '0.0049958333')
    """
    if isinstance(bound, int) and not isinstance(bound, bool):
        return str(bound)  # an integer bound as it is (2**63 - 1 is no float)
    short = f"{bound:g}"
    return short if float(short) == float(bound) else repr(float(bound))


def check_range(
    name: str,
    value: Any,
    low: float | None = None,
    high: float | None = None,
    *,
    low_inclusive: bool = True,
    high_inclusive: bool = True,
    unit: str = "",
) -> float:
    """Return ``float(value)`` if it is a finite number in the range, else raise.

    ``low``/``high`` of ``None`` mean unbounded on that side. ``unit`` is only
    used in the message (e.g. ``"s"``).
    """
    # an unbounded side is open: infinity is not a finite number the value could take
    lo_br = "[" if low_inclusive and low is not None else "("
    hi_br = "]" if high_inclusive and high is not None else ")"
    lo_s = "-inf" if low is None else format_bound(low)
    hi_s = "inf" if high is None else format_bound(high)
    u = f" {unit}" if unit else ""
    valid = f"must be a finite number in {lo_br}{lo_s}, {hi_s}{hi_br}{u}"
    if not _is_number(value):
        raise ParameterError(name, value, valid)
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(name, value, valid)
    if low is not None and (v < low or (v == low and not low_inclusive)):
        raise ParameterError(name, value, valid)
    if high is not None and (v > high or (v == high and not high_inclusive)):
        raise ParameterError(name, value, valid)
    return v


def check_int(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """Return ``int(value)`` if it is an integer in ``[low, high]``, else raise."""
    lo_s = "-inf" if low is None else str(low)
    hi_s = "inf" if high is None else str(high)
    valid = f"must be an integer in {'(' if low is None else '['}{lo_s}, {hi_s}" + (
        ")" if high is None else "]")
    if (isinstance(value, bool) or not _is_number(value) or not math.isfinite(float(value))
            or float(value) != int(float(value))):
        raise ParameterError(name, value, valid)
    v = int(float(value))
    if (low is not None and v < low) or (high is not None and v > high):
        raise ParameterError(name, value, valid)
    return v


MAX_WORKERS = 256
"""The most worker processes (or threads) any command takes: one bound for every caller."""


def check_workers(value: Any, name: str = "--workers") -> int:
    """Return ``value`` as a worker count in ``[1, MAX_WORKERS]``, else raise naming ``name``.

    >>> check_workers(2)
    2
    >>> check_workers(0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid --workers = 0: must be an integer in [1, 256]
    """
    if isinstance(value, bool) or not isinstance(value, int):  # 2.0 or "3" is a caller's slip
        raise ParameterError(name, value, f"must be an integer in [1, {MAX_WORKERS}]")
    return check_int(name, value, 1, MAX_WORKERS)


def check_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise naming them all."""
    choices = list(choices)
    if value not in choices:
        raise ParameterError(name, value, "must be one of " + ", ".join(map(repr, choices)))
    return value
