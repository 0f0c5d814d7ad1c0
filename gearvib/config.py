"""Parameter sets as TOML: the complete defaults, and ``--config FILE`` overrides.

Every physical part of gearvib keeps its parameters in small frozen
dataclasses (nested where that helps reading). This module turns those
dataclasses into TOML and back:

* :func:`default_config` gathers the default of every registered section
  (``gearvib config show`` prints it);
* :func:`load_config` reads a user's TOML file, which may hold *any subset*
  of it; an unknown section or key is an error naming the valid ones;
* :func:`apply_overrides` builds a dataclass from its default and a mapping.

Sections are registered in :data:`SECTIONS` as ``"module:Class"`` so that
this module imports no physics.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import re
import textwrap
import tomllib
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from gearvib.errors import ParameterError

#: section name -> "module:DataclassName" (instantiated with no arguments for defaults)
SECTIONS: dict[str, str] = {
    "gearbox": "gearvib.model.params:GearboxParams",
    "mill": "gearvib.mill.scene:MillScene",
}


def section_class(section: str) -> type:
    """The dataclass registered for ``section``."""
    if section not in SECTIONS:
        raise ParameterError("config section", section, "must be one of " + ", ".join(SECTIONS))
    module, name = SECTIONS[section].split(":")
    return getattr(importlib.import_module(module), name)


def default_config() -> dict[str, Any]:
    """Every registered section at its defaults, as plain nested dicts."""
    return {name: to_dict(section_class(name)()) for name in SECTIONS}


def to_dict(obj: Any) -> Any:
    """A dataclass (possibly nested) as TOML-ready plain values."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [to_dict(v) for v in obj]
    if isinstance(obj, Path):
        return str(obj)
    return obj


def load_config(path: str | Path | None) -> dict[str, Any]:
    """Read a TOML config file (any subset of :func:`default_config`).

    Unknown sections and keys, and values outside their range, are rejected
    here, before any work starts, naming the config key *and the file*
    (``invalid mill.operating.fill in --config fill.toml = -0.3: ...``), so
    that a bad value in the file is never blamed on a flag. A missing,
    unreadable, binary or non-TOML file names ``--config``. ``None`` gives
    ``{}``.
    """
    if path is None:
        return {}
    p = Path(path)
    if not p.is_file():
        what = "is a folder" if p.is_dir() else "does not exist"
        raise ParameterError("--config", str(p), f"must be an existing TOML file ({what})")
    try:
        text = p.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ParameterError("--config", str(p), "must be a UTF-8 TOML text file (it holds "
                             "binary data); see 'gearvib config show'") from None
    except OSError as exc:
        raise ParameterError("--config", str(p), f"must be readable ({exc.strerror})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError("--config", str(p), f"must be valid TOML ({exc})") from None
    for section, values in data.items():
        try:
            cls = section_class(section)
            if not isinstance(values, Mapping):
                raise ParameterError(f"[{section}]", values, "must be a table")
            apply_overrides(cls(), values, prefix=section)  # validates keys, types, ranges
        except ParameterError as exc:
            raise ParameterError(f"{exc.name} in --config {p}", exc.value, exc.valid) from None
    return data


def section_from_config(section: str, config: Mapping[str, Any]) -> Any:
    """The dataclass of ``section`` with the config's overrides applied."""
    cls = section_class(section)
    return apply_overrides(cls(), config.get(section, {}), prefix=section)


def apply_overrides(default: Any, overrides: Mapping[str, Any], prefix: str = "") -> Any:
    """Return a copy of dataclass ``default`` with ``overrides`` applied (recursively).

    An unknown key raises :class:`ParameterError` naming the valid keys.
    """
    if not overrides:
        return default
    fields = {f.name: f for f in dataclasses.fields(default)}
    hints = typing.get_type_hints(type(default))
    changes: dict[str, Any] = {}
    for key, value in overrides.items():
        dotted = f"{prefix}.{key}" if prefix else key
        if key not in fields:
            raise ParameterError(
                "config key", dotted, "must be one of " + ", ".join(
                    f"{prefix}.{k}" if prefix else k for k in fields
                )
            )
        current = getattr(default, key)
        if dataclasses.is_dataclass(current) and not isinstance(current, type):
            if not isinstance(value, Mapping):
                raise ParameterError(dotted, value, "must be a table of sub-keys")
            changes[key] = apply_overrides(current, value, prefix=dotted)
        else:
            changes[key] = _coerce(dotted, value, hints.get(key, type(current)), current,
                                   _range_text(fields[key]))
    try:
        return dataclasses.replace(default, **changes)
    except ParameterError as exc:
        if prefix and "." not in exc.name and exc.name != "config key":
            raise ParameterError(f"{prefix}.{exc.name}", exc.value, exc.valid) from None
        raise
    except (TypeError, ValueError) as exc:
        raise ParameterError(prefix or "config", overrides, str(exc)) from None


def _range_text(field: dataclasses.Field) -> str:
    """`` in [lo, hi] unit`` of a :func:`gearvib.fields.param` field, or ``""``.

    A wrong type is refused with the range a right value must take, as a
    value out of range is.
    """
    rng = field.metadata.get("range")
    if rng is None:
        return ""
    unit = field.metadata.get("unit") or ""
    body = rng.text().removeprefix("integer in ")
    return f" in {body}" + (f" {unit}" if unit and unit != "-" else "")


def _coerce(name: str, value: Any, hint: Any, current: Any, within: str = "") -> Any:
    """Coerce a TOML value to the field's declared type, or raise (``within``: its range)."""
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        non_none = [a for a in args if a is not type(None)]
        hint = non_none[0] if len(non_none) == 1 else type(current)
        origin = typing.get_origin(hint)
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ParameterError(name, value, "must be a finite number" + within)
        if not math.isfinite(value):
            raise ParameterError(name, value, "must be a finite number" + within)
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(name, value, "must be an integer" + within)
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise ParameterError(name, value, "must be true or false")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise ParameterError(name, value, "must be a string")
        return value
    if hint is tuple or origin is tuple:
        if not isinstance(value, list | tuple):
            raise ParameterError(name, value, "must be an array")
        return tuple(value)
    return value


def _attribute_docs(cls: type) -> dict[str, str]:
    """``name -> description`` from the numpydoc ``Attributes`` section of ``cls`` (or a base).

    A dataclass without a docstring of its own gets an automatic signature as
    ``__doc__``; the first class of the MRO with an ``Attributes`` section wins.
    """
    for klass in getattr(cls, "__mro__", (cls,)):
        doc = klass.__dict__.get("__doc__") or ""
        m = re.search(r"^\s*Attributes\n\s*-+\n(.*?)(?:^\s*\w[^\n]*\n\s*-{3,}\n|\Z)",
                      doc, re.S | re.M)
        if not m:
            continue
        block = textwrap.dedent(m.group(1))
        desc: dict[str, str] = {}
        current: list[str] = []
        for line in block.splitlines():
            head = re.match(r"^(\w[\w, ]*?)\s*:\s*\S", line)
            if head and not line.startswith((" ", "\t")):
                current = [n.strip() for n in head.group(1).split(",")]
                for n in current:
                    desc[n] = ""
            elif current:
                for n in current:
                    desc[n] += " " + line.strip()
        return desc
    return {}


def field_units(obj: Any, prefix: str = "") -> dict[str, str]:
    """``dotted.key -> unit`` of every field of dataclass ``obj`` (recursively).

    The unit is the field's ``metadata["unit"]`` (:func:`gearvib.fields.param`,
    the one statement of it); text choices are ``"choice"``. A field declared
    without metadata falls back to the first ``[...]`` of its description in
    its class's numpydoc ``Attributes`` section, integers to ``"count"``.

    Examples
    --------
    >>> from gearvib.model.params import BearingParams
    >>> field_units(BearingParams(), "gearbox.bearing")
    {'gearbox.bearing.stiffness': 'N/m', 'gearbox.bearing.damping': 'N·s/m'}
    """
    units: dict[str, str] = {}
    docs = _attribute_docs(type(obj))
    for f in dataclasses.fields(obj):
        key = f"{prefix}.{f.name}" if prefix else f.name
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            units.update(field_units(value, key))
            continue
        m = re.search(r"\[([^\]]+)\]", docs.get(f.name, ""))
        if f.metadata.get("choices") is not None:
            units[key] = "choice"
        elif f.metadata.get("unit") is not None:
            units[key] = f.metadata["unit"]
        elif m:
            units[key] = m.group(1)
        elif isinstance(value, str) or value is None and "str" in str(f.type):
            units[key] = "choice"
        elif isinstance(value, bool):
            units[key] = "true/false"
        elif isinstance(value, int):
            units[key] = "count"
        else:
            units[key] = "-"
    return units


def field_ranges(obj: Any, prefix: str = "") -> dict[str, str]:
    """``dotted.key -> valid values`` of every :func:`gearvib.fields.param` field (recursively).

    The text is :func:`gearvib.fields.range_text` of the field's metadata
    (``"(0, 100]"``, ``"one of 'a', 'b'"``); fields without a range are left out.

    Examples
    --------
    >>> from gearvib.mill.scene import OperatingPoint
    >>> field_ranges(OperatingPoint(), "mill.operating")["mill.operating.fill"]
    '(0, 0.5]'
    """
    from gearvib.fields import range_text

    out: dict[str, str] = {}
    for f in dataclasses.fields(obj):
        key = f"{prefix}.{f.name}" if prefix else f.name
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            out.update(field_ranges(value, key))
            continue
        text = range_text(f)
        if text:
            out[key] = text
    return out


def to_toml(config: Mapping[str, Any], units: Mapping[str, str] | None = None,
            comments: Mapping[str, str] | None = None) -> str:
    """Serialise nested plain dicts to TOML (tables for nested dicts).

    With ``units`` (``dotted.key -> unit``) every value line ends in a
    ``# [unit]`` comment; ``comments`` maps a dotted key
    (``"gearbox.mesh.stiffness_model"``) to a further note after it (e.g. the
    names a model registry accepts).
    """
    units = units or {}
    lines: list[str] = []
    comments = comments or {}

    def emit(table: Mapping[str, Any], path: list[str]) -> None:
        scalars = {k: v for k, v in table.items() if not isinstance(v, Mapping)}
        subtables = {k: v for k, v in table.items() if isinstance(v, Mapping)}
        if path:
            if lines:
                lines.append("")
            lines.append("[" + ".".join(path) + "]")
        for k, v in scalars.items():
            unit = units.get(".".join([*path, k]))
            tail = f"  # [{unit}]" if unit else ""
            if v is None:
                lines.append(f"# {k} = (unset){tail}")
            else:
                note = comments.get(".".join([*path, k]))
                lines.append(f"{k} = {_toml_value(v)}{tail}" + (f"  {note}" if note else ""))
        for k, v in subtables.items():
            emit(v, [*path, k])

    emit(config, [])
    return "\n".join(lines) + "\n"


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")
