"""Parameter fields that state their unit, range and meaning once.

Every field of a frozen parameter dataclass (:mod:`gearvib.model.params`,
:mod:`gearvib.mill.scene`, :mod:`gearvib.mill.settings`) is declared with
:func:`param`, which stores in the field's ``metadata``

* ``"unit"``: the SI unit (``"m"``, ``"N/m"``, ``"-"`` for dimensionless);
* ``"range"``: a :class:`Range` (bounds, open or closed, integer or real) or,
  for text fields, ``"choices"``: the allowed names (a tuple, or a callable
  returning a registry so that no physics module is imported here);
* ``"doc"``: the description (source of the value, reason for a choice);
* ``"name"``: the name an error reports, where it differs from
  ``<_name>.<field>`` (a CLI flag such as ``"face-width"``).

Three readers use this one statement:

(a) :func:`validate` (called from ``__post_init__``) checks every field
    against its range and raises :class:`gearvib.errors.ParameterError` with
    the name, the value and the range text, through the validators of
    :mod:`gearvib.errors` (so the messages are theirs);
(b) ``gearvib config show`` prints the unit and the range of every key
    (:func:`gearvib.config.field_units`, :func:`gearvib.config.field_ranges`);
(c) :func:`documented`, a class decorator, appends a numpydoc
    ``Attributes`` section generated from the metadata to the class
    docstring.

A bound may name another field of the same dataclass (``lt="length"``): it is
read from the instance when validating and shown by name in the docs.
Cross-field rules that are not a bound (``bore < root circle``) stay as code
in ``__post_init__``.

Examples
--------
>>> from dataclasses import dataclass
>>> from gearvib.errors import ParameterError
>>> @documented
... @dataclass(frozen=True)
... class Beam:
...     '''A beam.'''
...     _name = "beam"
...     length: float = param(1.0, unit="m", gt=0.0, le=100.0, doc="Span L.")
...     def __post_init__(self):
...         validate(self)
>>> print(Beam.__doc__.split("Attributes")[1].strip())
----------
length : float
    Span L. Unit: m; range (0, 100].
>>> try:
...     Beam(length=-1.0)
... except ParameterError as exc:
...     print(exc)
invalid beam.length = -1.0: must be a finite number in (0, 100] m
"""

from __future__ import annotations

import dataclasses
import textwrap
from collections.abc import Callable, Iterable
from dataclasses import MISSING, dataclass
from typing import Any

from gearvib.errors import check_choice, check_int, check_range, format_bound

Bound = float | int | str | None


@dataclass(frozen=True)
class Range:
    """The valid range of a numeric parameter.

    Parameters
    ----------
    low, high : float, int, str or None
        Bounds in the field's unit; ``None`` = unbounded; a string names
        another field of the same dataclass whose value (``"length"``) or a
        multiple of it (``"0.5*module"``) is the bound.
    low_inclusive, high_inclusive : bool
        Whether the bound itself is valid (``[`` / ``]``) or not (``(`` / ``)``).
    integer : bool
        An integer parameter (always closed bounds, checked by
        :func:`gearvib.errors.check_int`).

    Examples
    --------
    >>> Range(0.0, 0.5, low_inclusive=False).text()
    '(0, 0.5]'
    >>> Range(2, 200, integer=True).text()
    'integer in [2, 200]'
    """

    low: Bound = None
    high: Bound = None
    low_inclusive: bool = True
    high_inclusive: bool = True
    integer: bool = False

    def text(self) -> str:
        """The range as ``(lo, hi]`` with ``inf`` for an open side [-]."""
        def fmt(b: Bound, inf: str) -> str:
            if b is None:
                return inf
            return b if isinstance(b, str) else format_bound(b)

        lo_br = "[" if self.low_inclusive and self.low is not None else "("
        hi_br = "]" if self.high_inclusive and self.high is not None else ")"
        body = f"{lo_br}{fmt(self.low, '-inf')}, {fmt(self.high, 'inf')}{hi_br}"
        return ("integer in " + body) if self.integer else body

    def check(self, name: str, value: Any, owner: Any = None, unit: str = "") -> Any:
        """Validate ``value`` (bounds naming fields read from ``owner``); raise or return it."""
        lo, hi = _resolve(self.low, owner), _resolve(self.high, owner)
        if self.integer:
            return check_int(name, value, lo, hi)
        return check_range(name, value, lo, hi, low_inclusive=self.low_inclusive,
                           high_inclusive=self.high_inclusive,
                           unit="" if unit in ("-", "") else unit)


def _resolve(bound: Bound, owner: Any) -> float | int | None:
    """A bound's value: a number, or ``"field"`` / ``"factor*field"`` read from ``owner``."""
    if not isinstance(bound, str):
        return bound
    factor, _, name = bound.rpartition("*")
    return (float(factor) if factor else 1.0) * getattr(owner, name)


def param(default: Any = MISSING, *, unit: str | None = "-", doc: str = "",
          ge: Bound = None, gt: Bound = None, le: Bound = None, lt: Bound = None,
          integer: bool = False, choices: Iterable[str] | Callable[[], Iterable[str]] | None = None,
          name: str | None = None, optional: bool = False,
          default_factory: Any = MISSING) -> Any:
    """A dataclass field carrying its unit, range and description.

    Parameters
    ----------
    default : Any
        Default value (omit for a required field).
    unit : str or None
        SI unit of the value (``"-"`` for a dimensionless number; ``None``
        for a nested dataclass).
    doc : str
        Description for the generated ``Attributes`` section.
    ge, gt, le, lt : float, int, str or None
        Lower bound (``ge`` closed, ``gt`` open) and upper bound (``le``
        closed, ``lt`` open); a string names another field.
    integer : bool
        The value must be an integer (bounds closed).
    choices : iterable of str or callable, optional
        The allowed names of a text field; a callable is called at
        validation time (lazy import of a registry).
    name : str, optional
        Name an error reports instead of ``<_name>.<field>``.
    optional : bool
        ``None`` is valid too (then no range check).
    default_factory : callable, optional
        As :func:`dataclasses.field`.

    Returns
    -------
    dataclasses.Field
        A field whose ``metadata`` holds ``unit``, ``range`` or ``choices``,
        ``doc`` and ``name``.

    Examples
    --------
    >>> f = param(0.5, unit="m", gt=0.0, le=100.0, doc="Shaft length.")
    >>> f.metadata["unit"], f.metadata["range"].text()
    ('m', '(0, 100]')
    """
    if ge is not None and gt is not None or le is not None and lt is not None:
        raise TypeError("give at most one lower (ge/gt) and one upper (le/lt) bound")
    rng = None
    if choices is None and (integer or any(b is not None for b in (ge, gt, le, lt))):
        rng = Range(low=gt if gt is not None else ge, high=lt if lt is not None else le,
                    low_inclusive=gt is None, high_inclusive=lt is None, integer=integer)
    meta = {"unit": unit, "doc": doc, "range": rng, "choices": choices, "name": name,
            "optional": optional}
    kw: dict[str, Any] = {"metadata": meta}
    if default is not MISSING:
        kw["default"] = default
    if default_factory is not MISSING:
        kw["default_factory"] = default_factory
    return dataclasses.field(**kw)


def choices_of(f: dataclasses.Field) -> tuple[str, ...] | None:
    """The allowed names of a text field (calling a lazy registry), or ``None``.

    Examples
    --------
    >>> from dataclasses import fields
    >>> choices_of(fields(Range)[0]) is None
    True
    """
    c = f.metadata.get("choices")
    if c is None:
        return None
    return tuple(c() if callable(c) else c)


def range_text(f: dataclasses.Field) -> str:
    """The valid values of a field as text: ``(0, 100]``, ``one of 'a', 'b'`` or ``""``.

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> @dataclass
    ... class C:
    ...     kind: str = param("a", choices=("a", "b"))
    >>> range_text(dataclasses.fields(C)[0])
    "one of 'a', 'b'"
    """
    rng = f.metadata.get("range")
    if rng is not None:
        return rng.text() + (" or None" if f.metadata.get("optional") else "")
    names = choices_of(f)
    if names is not None:
        return "one of " + ", ".join(map(repr, names))
    return ""


def error_name(obj: Any, f: dataclasses.Field) -> str:
    """The name a :class:`~gearvib.errors.ParameterError` reports for field ``f`` of ``obj``.

    ``metadata["name"]`` if given, else ``<_name>.<field>`` where the class has
    a ``_name`` (its config key), else the bare field name.

    Examples
    --------
    >>> f = dataclasses.fields(Range)[0]
    >>> error_name(Range(), f)
    'low'
    """
    if f.metadata.get("name"):
        return f.metadata["name"]
    prefix = getattr(type(obj), "_name", "")
    return f"{prefix}.{f.name}" if prefix else f.name


def validate(obj: Any) -> None:
    """Check every :func:`param` field of dataclass ``obj`` against its metadata.

    Fields are checked in declaration order; a field without a range or
    choices (a nested dataclass, a free text) is skipped.

    Parameters
    ----------
    obj : dataclass instance
        The instance being constructed (call from ``__post_init__``).

    Raises
    ------
    gearvib.errors.ParameterError
        Naming the field (:func:`error_name`), its value and its range.

    Examples
    --------
    >>> from gearvib.mill.settings import RunSettings
    >>> validate(RunSettings())  # the defaults are valid: no error
    """
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None and f.metadata.get("optional"):
            continue
        rng = f.metadata.get("range")
        if rng is not None:
            rng.check(error_name(obj, f), value, obj, f.metadata.get("unit", ""))
        names = choices_of(f)
        if names is not None:
            check_choice(error_name(obj, f), value, names)


def _type_name(f: dataclasses.Field) -> str:
    t = f.type if isinstance(f.type, str) else getattr(f.type, "__name__", str(f.type))
    return t.replace(" | None", " or None")


def attributes_section(cls: type) -> str:
    r"""The numpydoc ``Attributes`` section of a dataclass, from its fields' metadata.

    Fields declared without :func:`param` (nested dataclasses) are listed
    with their type and no unit.

    Parameters
    ----------
    cls : type
        A dataclass.

    Returns
    -------
    str
        ``Attributes`` heading, underline and one entry per field.

    Examples
    --------
    >>> from gearvib.model.params import BearingParams
    >>> print("\n".join(attributes_section(BearingParams).splitlines()[:5]))
    Attributes
    ----------
    stiffness : float
        Radial stiffness, same in x and y (choice: 1e8, a deep-groove ball bearing
        of this bore size; the paper gives none). Unit: N/m; range (0, 1e+14].
    """
    lines = ["Attributes", "----------"]
    for f in dataclasses.fields(cls):
        lines.append(f"{f.name} : {_type_name(f)}")
        doc = f.metadata.get("doc", "")
        if f.metadata.get("unit") is not None:
            rng = range_text(f)
            tail = f"Unit: {f.metadata['unit']}" + (f"; range {rng}." if rng else ".")
            doc = f"{doc} {tail}".strip()
        if doc:
            lines.extend("    " + ln for ln in textwrap.wrap(doc, 76))
    return "\n".join(lines)


def documented(cls: type) -> type:
    """Class decorator: append the generated ``Attributes`` section to ``cls.__doc__``.

    Apply *outside* ``@dataclass`` (it needs the fields). The docstring's own
    text (summary, Examples) stays first; the section is inserted before an
    ``Examples`` section if there is one.

    Examples
    --------
    >>> from gearvib.model.params import BearingParams
    >>> "stiffness : float" in BearingParams.__doc__
    True
    """
    doc = textwrap.dedent(cls.__doc__ or "").strip("\n")
    first, _, rest = doc.partition("\n")
    doc = first + "\n" + textwrap.dedent(rest)
    section = attributes_section(cls)
    marker = "\nExamples\n--------"
    if marker in doc:
        head, _, tail = doc.partition(marker)
        doc = head.rstrip() + "\n\n" + section + "\n" + marker + tail
    else:
        doc = doc.rstrip() + "\n\n" + section + "\n"
    cls.__doc__ = doc
    return cls
