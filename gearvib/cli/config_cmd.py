"""``gearvib config show``: the complete parameter set as TOML."""

from __future__ import annotations

import argparse
import sys

from gearvib.cli import common

COMMAND = "config"
HELP = "print the complete default parameter set as TOML ('gearvib config show')"
DESCRIPTION = """\
Print every parameter of every part (gearbox, mill) as TOML. Any subset of
it goes back into every command with --config FILE; with --config here the
file's values are shown merged into the defaults.

  gearvib config show > my.toml
"""


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=("show",), help="'show': print the parameters as TOML")
    common.add_config(p)


def run(args: argparse.Namespace) -> int:
    from gearvib import config

    cfg = config.load_config(args.config)
    sections = {}
    comments: dict[str, str] = {}
    for name in config.SECTIONS:
        try:
            obj = config.section_from_config(name, cfg)
            sections[name] = config.to_dict(obj)
            notes = getattr(type(obj), "config_comments", None)
            if notes is not None:
                comments.update({f"{name}.{k}": v for k, v in notes().items()})
        except ImportError as exc:  # a part not installed/built yet: say so, show the rest
            common.info(f"gearvib config: section [{name}] unavailable ({exc})")
    sys.stdout.write(config.to_toml(sections, comments))
    return 0
