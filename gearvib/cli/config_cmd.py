"""``gearvib config show``: the complete parameter set as TOML."""

from __future__ import annotations

import argparse
import re
import sys
from typing import Any

from gearvib.cli import common

COMMAND = "config"
HELP = "print the complete default parameter set as TOML ('gearvib config show')"
DESCRIPTION = """\
Print every parameter of every part (gearbox, mill) as TOML, each with its
unit and valid range (or names) in a trailing comment. Any subset of it goes back into every command
with --config FILE; with --config here the file's values are shown merged
into the defaults. The run settings (speed, duration, crack, warm-up, ...)
are flags of each command, not config keys: they close the listing as
comments, with their defaults and units.

  gearvib config show > my.toml
"""


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=("show",), help="'show': print the parameters as TOML")
    common.add_config(p)


def run(args: argparse.Namespace) -> int:
    from gearvib import config

    cfg = config.load_config(args.config)
    sections = {}
    units: dict[str, str] = {}
    comments: dict[str, str] = {}
    for name in config.SECTIONS:
        try:
            obj = config.section_from_config(name, cfg)
        except ImportError as exc:  # a part not installed/built yet: say so, show the rest
            common.info(f"gearvib config: section [{name}] unavailable ({exc})")
            continue
        sections[name] = config.to_dict(obj)
        units.update(config.field_units(obj, name))
        comments.update(config.field_ranges(obj, name))  # from the fields' metadata
    sys.stdout.write(config.to_toml(sections, units, comments))
    sys.stdout.write(run_settings_text())
    return 0


_UNIT_RE = re.compile(r"\[([^\]]+)\]")


def run_settings() -> dict[str, list[tuple[str, Any, str, str]]]:
    """Every value flag of every command: ``command -> [(flag, default, unit, help)]``.

    Read from the parsers themselves, so the listing cannot miss a flag; the
    unit is the first ``[...]`` of the flag's help (``-`` when it has none).
    """
    from gearvib.cli import build_parser

    parser = build_parser()
    out: dict[str, list[tuple[str, Any, str, str]]] = {}
    sub = next(a for a in parser._actions  # noqa: SLF001 - argparse has no public walk
               if isinstance(a, argparse._SubParsersAction))  # noqa: SLF001
    for cmd, p in sub.choices.items():
        rows = []
        for a in p._actions:  # noqa: SLF001
            if not a.option_strings or a.nargs == 0 or a.dest in ("help", "config", "out"):
                continue
            if a.help == argparse.SUPPRESS or (a.help or "").startswith("deprecated"):
                continue
            text = (a.help or "").replace("%%", "%")  # argparse escapes a literal %
            unit = next((u for u in _UNIT_RE.findall(text) if "." not in u and len(u) <= 12),
                        "-")
            default = a.default
            d = re.search(r"\(default: ([^)]*)\)", text)
            if default is None and d:
                default = d.group(1)
            rows.append((a.option_strings[0], default, unit, text.split(" (default")[0]))
        if rows:
            out[cmd] = rows
    return out


def run_settings_text() -> str:
    """The run settings as TOML comments (they are flags, not --config keys)."""
    lines = ["", "# ---- run settings: flags of each command (not read from --config) ----"]
    for cmd, rows in run_settings().items():
        lines.append(f"# gearvib {cmd}")
        for flag, default, unit, text in rows:
            d = "(none)" if default is None else default
            lines.append(f"#   {flag} = {d}  [{unit}]  {text}")
    return "\n".join(lines) + "\n"
