"""``gearvib plot FILE --kind ...``: a PNG of one channel (time, spectrum, spectrograms)."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from gearvib.cli import common
from gearvib.cli.indicators import add_gear_flags, add_input_flags, gear_setup, pick_channel
from gearvib.errors import ParameterError

COMMAND = "plot"
HELP = "PNG of a channel: time series, spectrum, spectrogram or STFT of the envelope"
KINDS = ("spectrum", "envelope-stft", "spectrogram", "time")
DESCRIPTION = """\
Draw one channel of a signal file as a PNG:
  time           the acceleration against time
  spectrum       one-sided amplitude spectrum (Hann), mesh harmonics marked
  spectrogram    STFT amplitude of the raw signal
  envelope-stft  STFT of the envelope in the band around the mesh frequency
                 (the paper's main picture, section 4)

  gearvib plot signals.npz --kind envelope-stft --channel node4_y --out stft.png
"""


def register(p: argparse.ArgumentParser) -> None:
    add_input_flags(p)
    p.add_argument("--kind", choices=KINDS, default="envelope-stft",
                   help="what to draw (default: envelope-stft)")
    common.add_rpm(p, None, "speed of the shaft of the --teeth gear, for the mesh frequency "
                            "(default: the file's meta; needed by envelope-stft without --band)")
    add_gear_flags(p)
    p.add_argument("--fmax", type=float, default=None, metavar="HZ",
                   help="upper frequency of the plot [Hz]")
    p.add_argument("--nperseg", type=int, default=None, metavar="N",
                   help="STFT frame length [samples] (default: ~50 ms)")
    common.add_config(p)
    common.add_out(p, None, "PNG to write (default: FILE's stem + _KIND.png beside it)")
    common.add_json(p)


#: names the layers below give parameters -> the flags of this command
FLAGS = {"rpm": "--rpm", "teeth": "--teeth", "band": "--band", "fmax": "--fmax",
         "nperseg": "--nperseg", "fs": "--fs"}

#: the flags each kind uses (any other gear/frequency flag given is refused, with the reason)
USES = {
    "time": set(),
    "spectrum": {"rpm", "teeth", "fmax"},
    "spectrogram": {"fmax", "nperseg"},
    "envelope-stft": {"rpm", "teeth", "band", "fmax", "nperseg"},
}
WHY = {
    "time": "a time plot marks no frequency",
    "spectrum": "the amplitude spectrum is neither demodulated nor framed, and marks the "
                "mesh harmonics of --rpm/--teeth only",
    "spectrogram": "the raw-signal spectrogram marks no gear frequency",
    "envelope-stft": "the envelope STFT uses the mesh frequency of --rpm/--teeth only",
}


def _refuse_unused(args: argparse.Namespace) -> None:
    for name in ("rpm", "teeth", "teeth_mate", "cracked", "band", "fmax", "nperseg"):
        if getattr(args, name) is not None and name not in USES[args.kind]:
            flag = "--" + name.replace("_", "-")
            raise ParameterError(flag, getattr(args, name),
                                 f"does not apply to --kind {args.kind}: {WHY[args.kind]}")


@contextlib.contextmanager
def _default_frame(args: argparse.Namespace, channel: str, n: int):
    """A record shorter than the *default* STFT frame is the record's fault, not --nperseg's."""
    try:
        yield
    except ParameterError as exc:
        if exc.name != "nperseg" or args.nperseg is not None:
            raise
        raise ParameterError(f"channel {channel} of {args.file}", f"{n} samples",
                             f"must hold at least one default STFT frame ({exc.value} "
                             "samples, ~50 ms); give a smaller --nperseg or a longer "
                             "record") from None


@contextlib.contextmanager
def _blame_band(args: argparse.Namespace, fs: float, fm: float | None):
    """An envelope-band error named by the flag behind it (--fs, --band; common.band_error)."""
    try:
        yield
    except ParameterError as exc:
        blamed = common.band_error(exc, args, fs=fs, mesh_frequency=fm)
        if blamed is None:
            raise
        raise blamed from None


def run(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gearvib.errors import check_int, check_range
    from gearvib.io import check_output_path, load_signals
    from gearvib.model.mesh import mesh_frequency
    from gearvib.signals import amplitude_spectrum, envelope_stft, spectrogram
    from gearvib.signals.plotting import save_figure

    out = Path(args.out) if args.out else Path(args.file).with_name(
        f"{Path(args.file).stem}_{args.kind}.png")
    out = check_output_path(out, flag="--out", suffixes=(".png",),
                            inputs=[("FILE", args.file), ("--config", args.config)])
    _refuse_unused(args)
    common.check_band_flag(args.band)
    if args.fmax is not None:
        check_range("--fmax", args.fmax, 0.0, None, low_inclusive=False, unit="Hz")
    if args.nperseg is not None:
        check_int("--nperseg", args.nperseg, 4, 10**8)
    sig = load_signals(args.file, flag="FILE", **common.reading_options(args))
    name = pick_channel(sig, args.channel)
    x = sig.channel(name, flag="--channel")
    fm = None
    if args.kind in ("spectrum", "envelope-stft"):
        try:
            g = gear_setup(args, sig.meta)
            fm = mesh_frequency(teeth=g["teeth"], rotation_frequency=g["rpm"] / 60.0)
        except ParameterError as exc:
            # only a missing speed is tolerated where the picture needs none
            if exc.value is not None or (args.kind == "envelope-stft" and args.band is None):
                raise
    title = f"{Path(args.file).name}: {name}"
    unit = sig.unit(name)  # the file's own where it states one (a CSV header, a WAV)
    if args.kind == "time":
        fig, ax = plt.subplots(figsize=(8, 3.5), constrained_layout=True)
        ax.plot(sig.time, x, lw=0.5)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.set_title(title)
    elif args.kind == "spectrum":
        spec = amplitude_spectrum(x, sig.fs, "hann")
        marks = {}
        if fm is not None:
            marks = {f"{h}×f_m": h * fm for h in range(1, 6) if h * fm < sig.fs / 2}
        fmax = args.fmax or (min(6 * fm, sig.fs / 2) if fm else None)
        ax = spec.plot(fmax=fmax, marks=marks, unit=unit)
        fig = ax.figure
        ax.set_title(f"{title}, amplitude spectrum")
    elif args.kind == "spectrogram":
        with _default_frame(args, name, x.size):
            res = spectrogram(x, sig.fs, args.nperseg)
        ax = res.plot(fmax=args.fmax, unit=unit)
        fig = ax.figure
        ax.set_title(f"{title}, spectrogram")
    else:
        with _default_frame(args, name, x.size), _blame_band(args, sig.fs, fm):
            res = envelope_stft(x, sig.fs, args.band, mesh_frequency=fm, nperseg=args.nperseg)
        ax = res.plot(fmax=args.fmax, unit=unit)
        fig = ax.figure
        ax.set_title(f"{title}, {ax.get_title()}")
    save_figure(fig, out)
    common.info(f"wrote {out}", quiet=args.json)
    if args.json:
        common.emit_json({"out": str(out), "kind": args.kind, "channel": name,
                          "channel_unit": unit})
    return 0
