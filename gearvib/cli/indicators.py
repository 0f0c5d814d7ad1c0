"""``gearvib indicators FILE``: every gear condition indicator of one channel."""

from __future__ import annotations

import argparse
import json
from typing import Any

from gearvib.cli import common
from gearvib.errors import ParameterError

COMMAND = "indicators"
HELP = "condition indicators (RMS, kurtosis, FM0, FM4, NA4, SI, SK, kurtogram, ...) of a channel"
DESCRIPTION = """\
Condition indicators of one channel of a signal file (.npz/.csv/.mat as
written by 'gearvib simulate'): statistics of the raw signal, TSA-based gear
indicators of the cracked gear, spectral kurtosis, fast kurtogram,
envelope-spectrum SNR and robust impulsiveness. See docs/signals.md.

  gearvib indicators signals.npz --channel node4_y --rpm 500 --teeth 66 --json
"""


def add_gear_flags(p: argparse.ArgumentParser) -> None:
    """``--teeth``, ``--teeth-mate``, ``--cracked`` and ``--band``."""
    p.add_argument("--teeth", type=int, default=None, metavar="Z",
                   help="teeth of the gear on the shaft whose speed --rpm gives "
                        "(default: the input gear of --config / the model, 66)")
    p.add_argument("--teeth-mate", type=int, default=None, metavar="Z",
                   help="teeth of the mating gear, for its shaft's frequency "
                        "(default: the output gear of --config / the model, 59)")
    p.add_argument("--cracked", choices=("gear", "mate"), default=None,
                   help="which gear carries the crack: the --teeth gear or its mate "
                        "(default: from --config [gearbox.defects] cracked_gear, else 'gear')")
    p.add_argument("--band", type=float, nargs=2, default=None, metavar=("LOW", "HIGH"),
                   help="envelope band [Hz] (default: [f_m/2, 3 f_m/2] around the mesh frequency)")


def _get(d: Any, *path: str) -> Any:
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


#: names the layers below give parameters -> the flags of this command
FLAGS = {"rpm": "--rpm", "teeth": "--teeth",
         "teeth_mate": "--teeth-mate",
         "cracked": "--cracked", "band": "--band", "fs": "--fs"}


def _meta_gears(meta: dict[str, Any]) -> dict[str, Any] | None:
    """The GearTrain keys a signal file's meta records, or None.

    ``gearvib simulate`` stores ``parameters.gears`` (:meth:`GearTrain.as_dict`);
    an exported dataset case has them flat (its manifest row); an older
    simulate file has the gearbox and the run nested.
    """
    from gearvib.gearing import GEAR_TRAIN_KEYS

    params = _get(meta, "parameters") or {}
    for d in (_get(params, "gears"), meta):
        if isinstance(d, dict) and all(k in d for k in GEAR_TRAIN_KEYS):
            return {k: d[k] for k in GEAR_TRAIN_KEYS}
    gb = _get(params, "gearbox") or {}
    old = {"teeth_in": _get(gb, "input_gear", "teeth"),
           "teeth_out": _get(gb, "output_gear", "teeth"),
           "cracked": _get(gb, "defects", "cracked_gear"),
           "rpm": _get(params, "run", "rpm") or _get(params, "rpm") or _get(meta, "rpm")}
    old = {k: v for k, v in old.items() if v is not None}
    return old or None


def gear_setup(args: argparse.Namespace, meta: dict[str, Any]) -> dict[str, Any]:
    """The gears analysed: a :class:`~gearvib.gearing.GearTrain`, from the flags, --config, meta.

    The gear train comes from ``--config``'s gearbox, else from the signal
    file's meta (:func:`_meta_gears`: ``gearvib simulate`` records its
    GearTrain, an exported dataset case its manifest row), else the model's
    defaults (the paper's 66/59 teeth, crack on the input gear). ``--rpm``
    [rpm] sets the input speed (required when the file records none: a
    measurement); ``--teeth-mate`` the output gear's teeth, ``--cracked``
    which of the two is analysed (``gear`` the input gear, ``mate`` the
    output gear). A ``--teeth`` other than that train's input gear describes
    another gear, turning at ``--rpm``: its mate is unknown (left out) unless
    ``--teeth-mate`` gives it.

    Returns
    -------
    dict
        ``rpm``, ``teeth``, ``teeth_mate`` (None: unknown), ``cracked``
        (``gear``/``mate``, of the ``teeth`` gear) and ``gears`` (the
        GearTrain, or None when the mate is unknown).
    """
    from gearvib.config import load_config, section_from_config
    from gearvib.errors import check_int, check_range
    from gearvib.gearing import GearTrain

    cfg = load_config(getattr(args, "config", None))
    src = None if cfg else _meta_gears(meta)
    base = GearTrain.from_params(section_from_config("gearbox", cfg), GearTrain().rpm)
    where = "(from --config or the file's meta)"
    teeth_in = check_int(f"teeth {where}", (src or {}).get("teeth_in", base.teeth_in), 1, 10**6)
    teeth_out = check_int(f"teeth_mate {where}", (src or {}).get("teeth_out", base.teeth_out),
                          1, 10**6)
    cracked_src = str((src or {}).get("cracked", base.cracked))
    teeth, mate, cracked = args.teeth, args.teeth_mate, args.cracked
    if teeth is not None:
        teeth = check_int("--teeth", teeth, 1, 10**6)
    if mate is not None:
        mate = check_int("--teeth-mate", mate, 1, 10**6)
    if mate is None and (teeth is None or teeth == teeth_in):
        mate = teeth_out
    if teeth is None:
        teeth = teeth_in
    if cracked is None:
        cracked = "mate" if cracked_src == "output" else "gear"
    rpm = args.rpm
    if rpm is None:
        rpm = (src or {}).get("rpm")
        if rpm is None:
            raise ParameterError("--rpm", None, "is required: the signal file records no "
                                 "shaft speed (give --rpm, the speed of the --teeth gear's "
                                 "shaft [rpm])")
        rpm = check_range("rpm (from the file's meta)", rpm, 0.0, 1e6, low_inclusive=False,
                          unit="rpm")
    else:
        rpm = check_range("--rpm", rpm, 0.0, 1e6, low_inclusive=False, unit="rpm")
    gears = None if mate is None else GearTrain(
        teeth_in=int(teeth), teeth_out=int(mate),
        cracked="input" if cracked == "gear" else "output", rpm=float(rpm))
    return {"rpm": float(rpm), "teeth": int(teeth),
            "teeth_mate": None if mate is None else int(mate), "cracked": cracked,
            "gears": gears}


def gear_kwargs(g: dict[str, Any]) -> dict[str, Any]:
    """The gear keywords of :func:`gearvib.signals.indicators` for a :func:`gear_setup`."""
    if g["gears"] is not None:
        return {"gears": g["gears"]}
    return {"rotation_frequency": g["rpm"] / 60.0, "teeth": g["teeth"],
            "teeth_mate": g["teeth_mate"], "cracked": g["cracked"]}


def pick_channel(sig: Any, name: str | None) -> str:
    """``--channel``, else node4_y where there is one, else a file's only channel."""
    if name is not None:
        return name
    if "node4_y" in sig.channels or not sig.channels:
        return "node4_y"
    if len(sig.channels) == 1:
        return next(iter(sig.channels))
    raise ParameterError("--channel", None, f"is required: {sig.source} holds several "
                         "channels (" + ", ".join(sig.channels) + ")")


def add_input_flags(p: argparse.ArgumentParser) -> None:
    """FILE, ``--channel`` and ``--fs`` of the commands that read one signal file."""
    p.add_argument("file", metavar="FILE",
                   help="signal file: .npz/.csv/.mat of 'gearvib simulate', or a measurement "
                        "(CSV with a header row, .npz, .mat v5/v7.3, .wav)")
    p.add_argument("--channel", default=None, metavar="NAME",
                   help="channel to analyse, any name the file has (default: node4_y, or "
                        "the file's only channel)")
    p.add_argument("--fs", type=float, default=None, metavar="HZ",
                   help="sampling rate [Hz]: overrides the file's, or supplies it where the "
                        "file has none (default: the file's fs, else its time column)")
    common.add_reading_flags(p)


def register(p: argparse.ArgumentParser) -> None:
    add_input_flags(p)
    common.add_rpm(p, None, "speed of the shaft of the --teeth gear (default: the file's meta; "
                            "required for a measurement)")
    add_gear_flags(p)
    common.add_config(p)
    common.add_out(p, None, "also write the JSON object to this file (.json)")
    common.add_json(p)


def run(args: argparse.Namespace) -> int:
    from gearvib.io import atomic_path, check_output_path, load_signals, provenance
    from gearvib.model.mesh import mesh_frequency
    from gearvib.signals import indicators

    common.check_band_flag(args.band)
    if args.out:
        out = check_output_path(args.out, flag="--out", suffixes=(".json",),
                                inputs=[("FILE", args.file), ("--config", args.config)])
    sig = load_signals(args.file, flag="FILE", **common.reading_options(args))
    name = pick_channel(sig, args.channel)
    x = sig.channel(name, flag="--channel")
    g = gear_setup(args, sig.meta)
    common.info(f"{args.file}: {name}, {x.size} samples at {sig.fs:g} Hz, "
                f"{g['rpm']:g} rpm, {g['teeth']} teeth", quiet=args.json)
    try:
        res = indicators(x, sig.fs, **gear_kwargs(g), band=args.band)
    except ParameterError as exc:
        fm = mesh_frequency(teeth=g["teeth"], rotation_frequency=g["rpm"] / 60.0)
        blamed = common.band_error(exc, args, fs=sig.fs, mesh_frequency=fm, teeth=g["teeth"])
        if blamed is not None:
            raise blamed from None
        if exc.name == "rotation_frequency":  # the layer below works in Hz, the flag in rpm
            raise ParameterError("--rpm", g["rpm"], f"{exc.valid} (at {g['rpm'] / 60.0:g} Hz; "
                                 "check --band and --teeth too)") from None
        if exc.name != "signal":
            raise
        raise ParameterError(f"channel {name} of {args.file}", exc.value, exc.valid) from None
    unit = sig.unit(name)
    gears = g["gears"]
    meta = {"file": str(args.file), "channel": name, "channel_unit": unit, "fs": sig.fs,
            **{k: v for k, v in g.items() if k != "gears"},
            "gears": None if gears is None else gears.as_dict(),
            "mesh_frequency": (gears.mesh_frequency if gears is not None else
                               mesh_frequency(teeth=g["teeth"],
                                              rotation_frequency=g["rpm"] / 60.0)),
            "band": args.band,
            "units": indicator_units(unit)}
    obj = {**res, "meta": meta}
    if args.out:
        record = {**obj, "provenance": provenance({**meta, "source_meta": sig.meta})}
        with atomic_path(out) as tmp:
            tmp.write_text(json.dumps(common._plain(record), indent=1, allow_nan=False))
        common.info(f"wrote {out}", quiet=args.json)
    if args.json:
        common.emit_json(obj)
    else:
        w = max(len(k) for k in res)
        units = meta["units"]
        for k, v in res.items():
            print(f"{k:<{w}}  {v:.6g}  [{units[k]}]")
    return 0


#: unit of each indicator: "signal" = the channel's unit, "Hz", "dB" or "-" (dimensionless)
INDICATOR_UNITS = {"rms": "signal", "peak": "signal", "peak_to_peak": "signal",
                   "sideband_index": "signal", "sk_max_frequency": "Hz",
                   "kurtogram_center": "Hz", "kurtogram_bandwidth": "Hz",
                   "envelope_snr": "dB", "energy_operator": "-"}


def indicator_units(unit: str) -> dict[str, str]:
    """Unit of every key of :func:`gearvib.signals.indicators` for a channel in ``unit``."""
    from gearvib.signals.indicators import INDICATOR_NAMES

    out = {}
    for k in INDICATOR_NAMES:
        u = INDICATOR_UNITS.get(k, "-")
        out[k] = unit if u == "signal" else u
    out["mesh_frequency"] = "Hz"
    out["fs"] = "Hz"
    out["rpm"] = "rpm"
    out["band"] = "Hz"
    return out
