"""``gearvib <command>``: one command line for the whole chain.

Each sub-command lives in its own module of this package and exposes

* ``COMMAND`` — its name, ``HELP`` — a one-line summary,
* ``register(parser)`` — adds its flags to an ``argparse`` sub-parser
  (use the shared adders of :mod:`gearvib.cli.common` so flag names agree),
* ``run(args) -> int`` — does the work, returns the exit status.

Commands are discovered from the package, so adding one never edits this
file. :class:`gearvib.errors.ParameterError` anywhere becomes a one-line
message on stderr and exit status 2 (as argparse does for bad flags). A
command module may define ``FLAGS``: the names its layers give parameters
(``noise_std``) -> the flag the user typed (``--noise``), so that every
message speaks in flags. A value that came from ``--config`` is named by its
config key and file instead (:func:`gearvib.config.load_config`).

A negative number after a flag that takes one value (``--eccentricity
-1e-6``) is read as that value, not as a flag.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import signal
import sys
import threading
from collections.abc import Sequence

from gearvib import __version__
from gearvib.errors import EngineError, ParameterError

_SKIP = {"common"}

EPILOG = """\
The chain, one way: mill -> forces -> gearbox -> signals -> indicators.
  gearvib mill --fill 0.30 --speed 0.6 --duration 3 --out forces.npz
  gearvib simulate --mill-forces forces.npz --crack 0.3 --out signals.npz
  gearvib indicators signals.npz --channel node4_y --rpm 500 --teeth 66
  gearvib plot signals.npz --kind envelope-stft --out stft.png
The paper's question, one signal per case of a design:
  gearvib dataset generate --design datasets/paper.toml --out paper-ds --quick
  gearvib tables paper-ds              # Tables 6-8 beside the paper's
  gearvib report                       # all of it, into report/ (make run)
SI units throughout; the physics and diagnostics commands take --config FILE
(see 'gearvib config show'),
a dataset design takes any of its keys.
"""


def _command_modules() -> list:
    mods = []
    pkg = importlib.import_module(__name__)
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda i: i.name):
        if info.name in _SKIP or info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(mod, "COMMAND") and hasattr(mod, "register") and hasattr(mod, "run"):
            mods.append(mod)
    return mods


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gearvib",
        description=(
            "Synthetic vibration of a ball-mill gearbox with a tooth crack inside an "
            "impulsive (DEM) environment, and the diagnostics to judge indicators there."
        ),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"gearvib {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="<command>")
    sub.required = True
    for mod in _command_modules():
        p = sub.add_parser(
            mod.COMMAND,
            help=mod.HELP,
            description=getattr(mod, "DESCRIPTION", mod.HELP),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        mod.register(p)
        _strict(p)
        p.set_defaults(_run=mod.run)
    return parser


def _strict(parser: argparse.ArgumentParser) -> None:
    """``parser`` and the action parsers below it: no flag abbreviations, float negatives.

    ``--fil`` is not ``--fill``: a typo is refused, not guessed (``allow_abbrev``).
    """
    parser.allow_abbrev = False
    parser._negative_number_matcher = NEGATIVE_NUMBER  # noqa: SLF001 - see NEGATIVE_NUMBER
    for action in parser._actions:  # noqa: SLF001 - argparse has no public listing
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            for child in action.choices.values():
                _strict(child)


#: what argparse reads as a negative number (a value), not as a flag: any float
#: spelling, exponent, inf and nan included (argparse's own pattern misses "-1e-6")
_NUM = r"(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?"
NEGATIVE_NUMBER = re.compile(rf"^-{_NUM}(,\s*[-+]?{_NUM})*$|^-(inf|infinity|nan)$",
                             re.IGNORECASE)


def in_user_terms(exc: ParameterError, flags: dict[str, str]) -> ParameterError:
    """``exc`` named by the flag the user typed (``FLAGS`` of the command), else as it is.

    A keyword of the layers below quoted in the message (``"or give band="``)
    becomes the flag too (``"or give --band"``).
    """
    flag = flags.get(exc.name)
    valid = str(exc.valid)
    for key, f in flags.items():
        if key.isidentifier():
            valid = re.sub(rf"(?<![\w.-]){re.escape(key)}=(?=[\s)(,;]|$)", f, valid)
    if flag is None and valid == exc.valid:
        return exc
    new = ParameterError(flag or exc.name, exc.value, valid)
    new.__cause__ = exc.__cause__
    return new


def chosen_actions(parser: argparse.ArgumentParser,
                   args: argparse.Namespace) -> list[argparse.Action]:
    """The actions of the (sub-)parsers ``args`` went through, sub-commands followed."""
    out: list[argparse.Action] = []
    for action in parser._actions:  # noqa: SLF001 - argparse has no public listing
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            chosen = getattr(args, action.dest, None)
            if chosen in action.choices:
                out += chosen_actions(action.choices[chosen], args)
        elif not isinstance(action, argparse._HelpAction | argparse._VersionAction):  # noqa: SLF001
            out.append(action)
    return out


def refuse_empty(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """ParameterError for any flag or argument given as an empty (or blank) string.

    No flag of gearvib means anything by ``""``: a path of ``""`` would be the
    current folder (``--out ""`` once started a study there), a name of ``""``
    none. Checked before any command runs.
    """
    for action in chosen_actions(parser, args):
        value = getattr(args, action.dest, None)
        for v in value if isinstance(value, list | tuple) else [value]:
            if isinstance(v, str) and not v.strip():
                name = (max(action.option_strings, key=len) if action.option_strings
                        else str(action.metavar or action.dest))
                raise ParameterError(name, v, "must not be empty")


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    return f"gearvib: warning: {message}\n"


def main(argv: Sequence[str] | None = None) -> int:
    import warnings

    warnings.formatwarning = _one_line_warning
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0].startswith("-") and argv[0] not in ("-h", "--help", "--version"):
        # a flag before any command: argparse would only say a command is required
        parser.error(f"unrecognized argument {argv[0]!r} before the command: flags follow "
                     "it (gearvib COMMAND --help lists them)")
    args = parser.parse_args(argv)
    from gearvib.io import code_version

    code_version()  # the commit this run starts at, recorded in all it writes
    flags = getattr(sys.modules.get(args._run.__module__), "FLAGS", {})
    previous = _exit_on_sigterm()
    try:
        refuse_empty(parser, args)
        return int(args._run(args) or 0)
    except ParameterError as exc:
        print(f"gearvib {args.command}: error: {in_user_terms(exc, flags)}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (``gearvib ... | head``): stop quietly
        _silence_stdout()
        return 141  # 128 + SIGPIPE, what a Unix tool killed by the closed pipe returns
    except OSError as exc:  # the file system refused a read or write after the checks
        print(f"gearvib {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except EngineError as exc:
        print(f"gearvib {args.command}: engine error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that flushing it at exit raises no second error."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # stdout without a file descriptor
        pass


def _exit_on_sigterm():
    """Turn SIGTERM (``kill PID``, a batch system's time limit) into SystemExit(143).

    Python's default is to die at once, skipping every ``finally``: a killed
    ``gearvib mill --engine yade`` then left its Yade process and its
    ``gearvib-yade-*`` folder behind. As an exception, the clean-ups run.
    Returns the previous handler (None where signals cannot be set: not
    the main thread).
    """
    if threading.current_thread() is not threading.main_thread():
        return None

    def handler(signum, frame):  # noqa: ARG001 - the signal API
        raise SystemExit(128 + signum)

    return signal.signal(signal.SIGTERM, handler)


if __name__ == "__main__":  # python -m gearvib.cli
    sys.exit(main())
