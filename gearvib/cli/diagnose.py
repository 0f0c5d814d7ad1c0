"""``gearvib diagnose FILE``: which named fault order shows in one channel, by a method."""

from __future__ import annotations

import argparse
import math

from gearvib.cli import common
from gearvib.errors import ParameterError

COMMAND = "diagnose"
HELP = "which named fault order (gear or bearing) shows in a channel, by a separation method"
DESCRIPTION = """\
Diagnose one channel of a signal file (gearvib's own, or a measurement: CSV,
.npz, .mat v5/v7.3, .wav): a separation method (gearvib.signals.diagnosis.METHODS)
gives a squared-envelope-type spectrum, and every named line (an order of the
shaft speed) is tested in it with a +-1 % speed search. A line is reported
when it is significant at the stated false-alarm level (Gaussian null) and
the strongest content of its record's reference range apart from the named
series (docs/methods.md).

Orders: --orders NAME=ORDER[,NAME=ORDER...] (bearings: gearvib.signals.bearing.
fault_orders), and/or --teeth Z for a gear (the cracked shaft at order 1,
'shaft'; the mesh at order Z, 'mesh').

  gearvib diagnose IR007_0.mat --channel X105_DE_time --fs 12000 --rpm 1797 \\
      --orders bpfi=5.4152,bpfo=3.5848,bsf=4.714 --method envelope --json

A method's own settings: --option KEY=VALUE (repeatable; VALUE a number, true,
false, auto, or LOW,HIGH), e.g. --method cycbd --option loading=0.05;
--list-options [METHOD] prints them with their units, ranges and defaults.
"""

#: names the layers below give parameters -> the flags of this command
FLAGS = {"orders": "--orders", "method": "--method", "fs": "--fs", "band": "--band",
         "gears.teeth_in": "--teeth", "gears.teeth_out": "--teeth-mate",
         "false_alarm": "--false-alarm", "speed_tolerance": "--speed-tolerance",
         "signal": "--channel"}


def parse_orders(text: str | None, flag: str = "--orders") -> dict[str, float]:
    """``"a=1.5,b=3"`` -> ``{"a": 1.5, "b": 3.0}``; ParameterError naming ``flag`` otherwise.

    Parameters
    ----------
    text : str or None
        The flag's value.
    flag : str
        The flag named in errors.

    Returns
    -------
    dict of str to float
        Line names and orders [-] (empty for None).

    Examples
    --------
    >>> parse_orders("bpfi=5.4152, bpfo=3.5848")
    {'bpfi': 5.4152, 'bpfo': 3.5848}
    >>> parse_orders("bpfi:5")  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    gearvib.errors.ParameterError: invalid --orders = 'bpfi:5': must be NAME=ORDER...
    """
    if text is None:
        return {}
    syntax = "must be NAME=ORDER[,NAME=ORDER...] with each ORDER a number > 0 (orders of the " \
             "shaft speed, e.g. bpfi=5.4152,bpfo=3.5848)"
    out: dict[str, float] = {}
    for item in text.split(","):
        name, eq, value = item.partition("=")
        name = name.strip()
        if not eq or not name or not value.strip():
            raise ParameterError(flag, text, syntax)
        try:
            order = float(value)
        except ValueError:
            raise ParameterError(flag, text, syntax) from None
        if not (math.isfinite(order) and order > 0):
            raise ParameterError(flag, f"{name}={value.strip()}", syntax)
        if name in out:
            raise ParameterError(flag, text, f"names {name!r} twice")
        out[name] = order
    return out


def options_text(method: str) -> str:
    """The settings of ``method`` as a table: key, default, unit, range, meaning."""
    import dataclasses
    import textwrap

    from gearvib.fields import range_text
    from gearvib.signals.diagnosis import method_settings

    kind = method_settings(method)
    head = f"{method}: {kind.__module__}.{kind.__name__}"
    fields = dataclasses.fields(kind)
    if not fields:
        return head + "\n  no options\n"
    lines = [head]
    for f in fields:
        d = "auto" if f.default is None else f.default
        unit = f.metadata.get("unit")
        unit = f"  [{unit}]" if unit else ""
        lines.append(f"  {f.name}={d}{unit}  {range_text(f) or 'any'}".rstrip())
        lines += textwrap.wrap(f.metadata.get("doc", ""), 76, initial_indent="      ",
                               subsequent_indent="      ")
    return "\n".join(lines) + "\n"


#: ``--list-options`` given without a METHOD (an empty string is a bad METHOD, not this)
_EVERY = object()


class ListOptions(argparse.Action):
    """``--list-options [METHOD]``: print the method's (or every method's) settings, exit 0."""

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: D102
        from gearvib.signals.diagnosis import method_names, resolve_method

        if values is not _EVERY:
            try:
                resolve_method(values)
            except ParameterError as exc:
                parser.exit(2, f"gearvib diagnose: error: invalid --list-options = "
                               f"{values!r}: {exc.valid}\n")
        for m in [values] if values is not _EVERY else method_names():
            print(options_text(m))
        parser.exit(0)


def register(p: argparse.ArgumentParser) -> None:
    from gearvib.cli.indicators import add_input_flags

    add_input_flags(p)
    common.add_rpm(p, None, "speed of the shaft the orders refer to (required)")
    p.add_argument("--orders", default=None, metavar="NAME=ORDER[,...]",
                   help="named lines as orders of the shaft speed, e.g. "
                        "bpfi=5.4152,bpfo=3.5848,bsf=4.714 (the CWRU SKF 6205)")
    p.add_argument("--teeth", type=int, default=None, metavar="Z",
                   help="teeth of the gear on that shaft: adds 'shaft' (order 1, a cracked "
                        "tooth's once-per-revolution impulse) and 'mesh' (order Z)")
    p.add_argument("--teeth-mate", type=int, default=None, metavar="Z",
                   help="teeth of the mating gear (with --teeth): adds 'mate', its shaft's line "
                        "(order Z_teeth / Z_mate)")
    p.add_argument("--method", default="envelope", metavar="NAME",
                   help="separation method, a key of gearvib.signals.diagnosis.METHODS "
                        "(default: envelope, the full-band squared-envelope spectrum)")
    p.add_argument("--band", type=float, nargs=2, default=None, metavar=("LOW", "HIGH"),
                   help="fixed demodulation band [Hz] for --method envelope (default: full band)")
    common.add_option(p, "--method")
    p.add_argument("--list-options", nargs="?", const=_EVERY, default=None, metavar="METHOD",
                   action=ListOptions,
                   help="print the settings of METHOD (default: of every method) with units, "
                        "ranges and defaults, and exit")
    p.add_argument("--false-alarm", type=float, default=0.01, metavar="P",
                   help="probability that any named line is reported on a record of Gaussian "
                        "noise (default: 0.01)")
    p.add_argument("--speed-tolerance", type=float, default=0.01, metavar="FRAC",
                   help="relative speed error searched around each line, +- (default: 0.01)")
    p.add_argument("--plot", default=None, metavar="PNG",
                   help="also draw the spectrum with the search windows and levels (.png)")
    common.add_json(p)


def run(args: argparse.Namespace) -> int:
    from gearvib.cli.indicators import pick_channel
    from gearvib.errors import check_int, check_range
    from gearvib.gearing import GearTrain
    from gearvib.io import check_output_path, load_signals
    from gearvib.signals.diagnosis import (
        DiagnosisSettings,
        diagnose,
        gear_orders,
        method_settings,
        resolve_method,
    )

    orders = parse_orders(args.orders)
    if args.teeth_mate is not None and args.teeth is None:
        raise ParameterError("--teeth-mate", args.teeth_mate, "needs --teeth (the gear on the "
                                                             "shaft of --rpm)")
    if args.teeth is not None:
        z = check_int("--teeth", args.teeth, 1, 10**6)
        mate = None if args.teeth_mate is None else check_int("--teeth-mate", args.teeth_mate,
                                                              1, 10**6)
        # the gear on the --rpm shaft is the cracked one (the input of the stage)
        train = GearTrain(teeth_in=z, teeth_out=z if mate is None else mate, cracked="input",
                          rpm=60.0)
        for name, order in gear_orders(train, mate=mate is not None)[1].items():
            if name in orders:
                raise ParameterError("--orders", args.orders,
                                     f"names {name!r}, which --teeth adds: rename it")
            orders[name] = order
    if not orders:
        raise ParameterError("--orders", None, "give --orders NAME=ORDER[,...] and/or --teeth Z")
    if args.rpm is None:
        raise ParameterError("--rpm", None, "is required: the speed of the shaft the orders "
                                            "refer to [rpm]")
    rpm = check_range("--rpm", args.rpm, 0.0, 1e6, low_inclusive=False, unit="rpm")
    DiagnosisSettings(speed_tolerance=args.speed_tolerance, false_alarm=args.false_alarm)
    common.check_band_flag(args.band)
    resolve_method(args.method)
    options = common.parse_options(args.option)
    if args.band is not None:
        if args.method != "envelope":
            raise ParameterError("--band", args.band, "applies to --method envelope only: "
                                 f"{args.method} chooses its own band")
        if "band" in options:
            raise ParameterError("--band", args.band, "is given twice: with --option band too")
        options["band"] = tuple(args.band)
    kind = method_settings(args.method)
    try:  # every key and value of the method's settings, before any work
        kind.from_options(options, args.method)
    except ParameterError as exc:
        raise common.option_error(exc) from None
    # a setting the method refuses for this record is named --option KEY; a --band keeps
    # its own name (FLAGS)
    keys = tuple(k for k in options if not (k == "band" and args.band is not None))
    plot = None
    if args.plot:
        plot = check_output_path(args.plot, flag="--plot", suffixes=(".png",),
                                 inputs=[("FILE", args.file)])
    sig = load_signals(args.file, flag="FILE", **common.reading_options(args))
    name = pick_channel(sig, args.channel)
    x = sig.channel(name, flag="--channel")
    common.info(f"{args.file}: {name}, {x.size} samples at {sig.fs:g} Hz, {rpm:g} rpm, "
                f"method {args.method}", quiet=args.json)
    try:
        d = diagnose(x, sig.fs, shaft_frequency=rpm / 60.0, orders=orders, method=args.method,
                     speed_tolerance=args.speed_tolerance, false_alarm=args.false_alarm,
                     method_options=options)
    except ParameterError as exc:
        if exc.name == "orders":  # the record is too short or a line is beyond Nyquist
            raise ParameterError("--orders", exc.value,
                                 f"{exc.valid} (at --rpm {rpm:g}, --fs {sig.fs:g})") from None
        if exc.name == "signal":
            raise ParameterError(f"channel {name} of {args.file}", exc.value,
                                 exc.valid) from None
        raise common.option_error(exc, keys) from None
    if plot is not None:
        d.savefig(plot)
        common.info(f"wrote {plot}", quiet=args.json)
    if args.json:
        common.emit_json(d.to_dict())
        return 0
    band = "none" if d.band is None else f"{d.band[0]:.1f}-{d.band[1]:.1f} Hz"
    print(f"method {d.method}, band {band}, false-alarm level {d.false_alarm:g}")
    for k, v in d.lines.items():
        verdict = "DETECTED" if v.detected else "-"
        print(f"  {k:<10} order {v.order:<8g} {v.frequency:9.2f} Hz  prominence "
              f"{v.prominence:10.4g}  (significant above {v.threshold:.3g}, "
              f"background {v.background:.4g})  {verdict}")
    print("detected: " + (", ".join(d.detected) if d.detected else "none"))
    return 0

