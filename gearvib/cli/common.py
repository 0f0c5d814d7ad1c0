"""Flags shared by every ``gearvib`` command, so that names and units agree.

Flag names (DEVELOPERS.md): ``--duration`` [s], ``--fs`` [Hz], ``--rpm``,
``--crack`` (severity δ, 0–1), ``--fill``, ``--speed`` (fraction of the
critical speed C_s), ``--ball-diameter`` [m], ``--engine``, ``--seed``,
``--config FILE``, ``--out FILE``, ``--json``.

Values are parsed here as plain numbers; their ranges are checked by the
physics' own validators (which raise :class:`gearvib.errors.ParameterError`,
turned into exit status 2 by :func:`gearvib.cli.main`) before any work.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import re
import sys
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from gearvib.errors import ParameterError


def add_duration(p: argparse.ArgumentParser, default: float, what: str = "simulated time") -> None:
    p.add_argument("--duration", type=float, default=default, metavar="S",
                   help=f"{what} [s] (default: {default:g})")


def add_fs(p: argparse.ArgumentParser, default: float, what: str = "sampling frequency") -> None:
    p.add_argument("--fs", type=float, default=default, metavar="HZ",
                   help=f"{what} [Hz] (default: {default:g})")


def add_rpm(p: argparse.ArgumentParser, default: float | None,
            what: str = "input-shaft speed") -> None:
    d = "" if default is None else f" (default: {default:g})"
    p.add_argument("--rpm", type=float, default=default, metavar="RPM", help=f"{what} [rpm]{d}")


def add_crack(p: argparse.ArgumentParser, default: float = 0.0) -> None:
    p.add_argument("--crack", type=float, default=default, metavar="DELTA",
                   help=f"tooth-crack severity δ in [0, 1): fraction of mesh stiffness lost "
                        f"while the cracked tooth meshes (paper Eq. 9-10) (default: {default:g})")


def add_mill_operating_point(p: argparse.ArgumentParser, fill: float = 0.30, speed: float = 0.6,
                             ball_diameter: float = 0.05) -> None:
    p.add_argument("--fill", type=float, default=fill, metavar="FR",
                   help=f"ball filling rate F_r, fraction of the drum volume in (0, 0.5] "
                        f"(default: {fill:g})")
    p.add_argument("--speed", type=float, default=speed, metavar="NR",
                   help=f"mill speed N_r as a fraction of the critical speed C_s (Eq. 1), "
                        f"in (0, 2] (default: {speed:g})")
    p.add_argument("--ball-diameter", type=float, default=ball_diameter, metavar="M",
                   help=f"ball diameter D_b [m] (default: {ball_diameter:g})")


def add_engine(p: argparse.ArgumentParser, default: str | None = "embedded",
               what: str = "DEM engine") -> None:
    """``--engine``: the choices and their descriptions read from the engine
    registry (:mod:`gearvib.mill.engines`) when the parser is built."""
    from gearvib.mill.engines import engine_descriptions, engine_names

    reg = engine_descriptions()  # an engine that cannot load is still listed, not fatal
    d = "the designs'" if default is None else default
    text = "; ".join(f"{k}: {e.description if not isinstance(e, str) else '(unavailable)'}"
                     for k, e in reg.items()).replace("%", "%%")
    p.add_argument("--engine", choices=engine_names(), default=default,
                   help=f"{what}: {text} (default: {d})")


def add_seed(p: argparse.ArgumentParser, default: int = 0) -> None:
    p.add_argument("--seed", type=int, default=default, metavar="S",
                   help=f"seed of every random choice (default: {default})")


def add_config(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE", default=None,
                   help="TOML file with any subset of 'gearvib config show'")


def add_out(p: argparse.ArgumentParser, default: str | None, what: str) -> None:
    d = "" if default is None else f" (default: {default})"
    p.add_argument("--out", metavar="FILE", default=default, help=f"{what}{d}")


def add_reading_flags(p: argparse.ArgumentParser) -> None:
    """``--scale``, ``--unit``, ``--decimal``, ``--variable``: how a measured file is read.

    They are the keywords of :func:`gearvib.io.load_signals`; pass them on with
    :func:`reading_options`.
    """
    p.add_argument("--scale", type=float, default=None, metavar="FACTOR",
                   help="calibration factor every channel is multiplied by [wanted unit per "
                        "unit of the file], e.g. the m/s^2 of a WAV's full scale (default: 1)")
    p.add_argument("--unit", default=None, metavar="NAME",
                   help="unit of the channels after --scale, for labels and JSON (default: "
                        "the file's: a CSV header's 'acc [g]', 'full scale' for a WAV)")
    p.add_argument("--decimal", choices=(".", ","), default=None,
                   help="decimal mark of a CSV (default: detected; ',' with ';' or tab "
                        "separators)")
    p.add_argument("--variable", default=None, metavar="NAME",
                   help="a struct (v5) or group (v7.3, a/b nested) of a .mat file whose "
                        "fields are read as the file's variables")


def reading_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keywords of :func:`gearvib.io.load_signals` from :func:`add_reading_flags`'s flags."""
    return {k: getattr(args, k, None) for k in ("fs", "scale", "unit", "decimal", "variable")}


def check_band_flag(band: Sequence[float] | None, flag: str = "--band") -> None:
    """Refuse a ``--band LOW HIGH`` that no record could take, before any file is read.

    The record's Nyquist frequency is checked later, when its rate is known.

    Examples
    --------
    >>> check_band_flag([500.0, 1500.0])
    >>> check_band_flag([1500.0, 500.0])
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid --band = [1500.0, 500.0]: must be LOW HIGH [Hz] with
    0 <= LOW < HIGH (and HIGH <= the record's Nyquist frequency)
    """
    if band is None:
        return
    lo, hi = band
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise ParameterError(flag, list(band), "must be LOW HIGH [Hz] with 0 <= LOW < HIGH "
                                               "(and HIGH <= the record's Nyquist frequency)")


def band_error(exc: Any, args: argparse.Namespace, *, fs: float,
               mesh_frequency: float | None, teeth: int | None = None) -> Any:
    """A signal layer's complaint about the envelope band, blamed on the flag that causes it.

    The layers below speak of ``mesh_frequency``, ``rotation_frequency`` and
    ``band=``; the user typed ``--fs`` (or the file gave its rate), ``--teeth``
    and ``--band``. Returns the :class:`~gearvib.errors.ParameterError` to
    raise, or ``None`` where ``exc`` is about something else.

    * default band ``[f_m/2, 3 f_m/2]`` starting above Nyquist: the **rate**
      is too low for the mesh frequency (``--fs``, or the file's rate);
    * a shaft's harmonic band wider than the envelope band: the **teeth** set
      the default band's width ``f_m = teeth · f_shaft`` (the speed cancels), or
      ``--band`` is too narrow.

    Parameters
    ----------
    exc : ParameterError
        The layer's error.
    args : argparse.Namespace
        The command's flags (``fs``, ``band``, ``teeth``, ``file``).
    fs : float
        The record's sampling rate [Hz].
    mesh_frequency : float or None
        The mesh frequency of ``--rpm``/``--teeth`` [Hz].
    teeth : int, optional
        The teeth that set it (named in the message).

    Returns
    -------
    ParameterError or None

    Examples
    --------
    >>> from gearvib.errors import ParameterError
    >>> args = argparse.Namespace(fs=1.0, band=None, teeth=66, file="s.npz")
    >>> exc = ParameterError("mesh_frequency", 550.0, "must be below Nyquist = 0.5 Hz")
    >>> band_error(exc, args, fs=1.0, mesh_frequency=550.0).name
    '--fs'
    >>> exc = ParameterError("rotation_frequency", 8.3, "its first harmonic band must lie ...")
    >>> band_error(exc, argparse.Namespace(fs=None, band=None, teeth=1), fs=2e4,
    ...            mesh_frequency=8.3, teeth=1).name  # width f_m = 1 x f_shaft: the teeth
    '--teeth'
    """
    from gearvib.errors import ParameterError

    given_fs = getattr(args, "fs", None) is not None
    band = getattr(args, "band", None)
    if exc.name == "mesh_frequency" and "Nyquist" in str(exc.valid) and band is None:
        fm = exc.value if mesh_frequency is None else mesh_frequency
        name, value = ("--fs", args.fs) if given_fs else (f"the rate of {args.file}", fs)
        return ParameterError(name, value, f"is too low for the mesh frequency {fm:g} Hz of "
                              f"--rpm/--teeth: the default envelope band [f_m/2, 3 f_m/2] "
                              f"must start below Nyquist = {fs / 2:g} Hz (a rate above "
                              f"{fm:g} Hz, or --band LOW HIGH below {fs / 2:g} Hz)")
    if exc.name == "rotation_frequency" and "harmonic band" in str(exc.valid):
        if band is None and mesh_frequency is not None:
            name = "--teeth" if getattr(args, "teeth", None) is not None else (
                "teeth (from --config or the file's meta)")
            return ParameterError(name, teeth, f"gives a default envelope band of width f_m = "
                                  f"{mesh_frequency:g} Hz, narrower than 1.5 × the cracked "
                                  f"gear's shaft frequency {exc.value:g} Hz, so no shaft "
                                  "harmonic fits in it (check --teeth, or give a wider "
                                  "--band LOW HIGH)")
        return ParameterError("--band", band, f"is too narrow for the cracked gear's shaft "
                              f"frequency {exc.value:g} Hz: its width must be at least 1.5 × "
                              "that, so that one shaft harmonic and its side bands fit")
    return None


def add_methods(p: argparse.ArgumentParser, *, allow_none: bool = False) -> None:
    """``--methods NAME[,NAME...]``: separation methods of the registry (``none`` to skip)."""
    extra = "; none: skip the step" if allow_none else ""
    p.add_argument("--methods", default=None, metavar="NAME[,NAME...]",
                   help=f"separation methods to judge (default: every registered one{extra}; "
                        "gearvib diagnose --help lists them)")


def parse_methods(value: str | None, *, allow_none: bool = False) -> tuple[str, ...] | None:
    """The ``--methods`` value as registered names; ``None`` (flag absent) stays ``None``.

    Every name is checked against :data:`gearvib.signals.diagnosis.METHODS`; an
    unknown one, or an empty list, raises :class:`~gearvib.errors.ParameterError`
    naming ``--methods``. With ``allow_none``, ``none`` gives ``()`` (no method).
    """
    from gearvib.errors import ParameterError
    from gearvib.signals.diagnosis import resolve_method

    if value is None:
        return None
    if allow_none and value.strip().lower() == "none":
        return ()
    names = tuple(m.strip() for m in value.split(","))
    if not any(names):
        raise ParameterError("--methods", value, "must name at least one method"
                             + (" (or none)" if allow_none else ""))
    if not all(names):
        raise ParameterError("--methods", value, "must be names separated by single commas "
                                                 "(an empty name between two)")
    if len(set(names)) < len(names):
        raise ParameterError("--methods", value, "must name each method once")
    for m in names:
        try:
            resolve_method(m)
        except ParameterError as exc:
            raise ParameterError("--methods", m, exc.valid) from None
    return names


def add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true",
                   help="print one JSON object on stdout and nothing else there")


def _plain(obj: Any) -> Any:
    """JSON-ready values, NaN/inf as null (see :func:`gearvib.io.plain`)."""
    from gearvib.io import plain

    return plain(obj, nan_to_none=True)


def emit_json(obj: Mapping[str, Any]) -> None:
    """Print ``obj`` as one JSON object on stdout (NaN/inf become null)."""
    sys.stdout.write(json.dumps(_plain(obj), allow_nan=False) + "\n")
    sys.stdout.flush()


def info(msg: str, quiet: bool = False) -> None:
    """Human-readable progress text: stderr, so that stdout stays clean for --json."""
    if not quiet:
        print(msg, file=sys.stderr)


#: the names the model gives the fields of :func:`add_gear_geometry` (their config keys,
#: :func:`gearvib.fields.error_name`) -> the flags; a command that adds those flags puts
#: these into its ``FLAGS`` map
GEOMETRY_FLAGS = {"gearbox.mesh.face_width": "--face-width",
                  "gearbox.mesh.bore_diameter": "--bore",
                  "gearbox.mesh.tip_relief": "--tip-relief",
                  "gearbox.defects.crack_angle_deg": "--crack-angle"}


def add_gear_geometry(p: argparse.ArgumentParser, mesh_model_flag: str = "--mesh-model") -> None:
    """Flags of the tooth geometry, the mesh-stiffness and crack models (docs/model.md).

    Defaults ``None`` keep the config's values; choices come from
    :mod:`gearvib.model.registry`.
    """
    from gearvib.model.registry import CRACK_MODELS, MESH_STIFFNESS_MODELS

    p.add_argument(mesh_model_flag, dest="mesh_model", choices=tuple(MESH_STIFFNESS_MODELS),
                   default=None,
                   help="mesh-stiffness model: " + "; ".join(
                       f"{k}: {v.description}" for k, v in MESH_STIFFNESS_MODELS.items())
                   + " (default: the config's, potential_energy)")
    p.add_argument("--crack-model", choices=tuple(CRACK_MODELS), default=None,
                   help="crack model: " + "; ".join(
                       f"{k}: {v.description}" for k, v in CRACK_MODELS.items())
                   + " (default: the config's, geometric)")
    p.add_argument("--crack-depth", type=float, default=None, metavar="M",
                   help="root-crack depth q [m] instead of --crack (0 up to the deepest crack "
                        "leaving a 10 %% ligament)")
    p.add_argument("--crack-angle", type=float, default=None, metavar="DEG",
                   help="crack angle ν to the tooth centre line [deg], in (0, 90) (default 45)")
    p.add_argument("--face-width", type=float, default=None, metavar="M",
                   help="face width of both gears [m] (default 0.00784: mean 1.5e8 N/m)")
    p.add_argument("--bore", type=float, default=None, metavar="M",
                   help="bore diameter of both gear bodies [m], below the root circle "
                        "(default 0.036, the shaft)")
    p.add_argument("--tip-relief", type=float, default=None, metavar="M",
                   help="linear tip relief of both gears [m] (default 0; > 0: loaded stiffness "
                        "at the run's mesh force)")


def apply_gear_geometry(params: Any, args: argparse.Namespace) -> Any:
    """``params`` (GearboxParams) with the flags of :func:`add_gear_geometry` applied."""
    import dataclasses

    mesh = {k: v for k, v in (("stiffness_model", args.mesh_model),
                              ("face_width", args.face_width),
                              ("bore_diameter", args.bore),
                              ("tip_relief", args.tip_relief)) if v is not None}
    defects = {k: v for k, v in (("crack_model", args.crack_model),
                                 ("crack_angle_deg", args.crack_angle)) if v is not None}
    return dataclasses.replace(params,
                               mesh=dataclasses.replace(params.mesh, **mesh),
                               defects=dataclasses.replace(params.defects, **defects))


@contextlib.contextmanager
def mesh_model_blamed(args: argparse.Namespace, flag: str) -> Iterator[None]:
    """Name the input a crack-model refusal comes from: a flag as typed, or the config key.

    The geometric crack needs the potential-energy mesh: ``--model square``
    with the config's crack model is that flag's mistake (``flag``), and the
    message says which ``--crack-model`` to add.
    """
    try:
        yield
    except ParameterError as exc:
        if exc.name != "crack-model":
            raise
        if getattr(args, "crack_model", None) is not None:  # the flag as typed
            raise ParameterError("--crack-model", exc.value, exc.valid) from None
        if getattr(args, "mesh_model", None) is not None:
            raise ParameterError(flag, args.mesh_model, "cannot carry the configured crack "
                                 f"model {exc.value!r}, which needs the 'potential_energy' "
                                 "mesh: add --crack-model pulse or fourier") from None
        raise ParameterError("gearbox.defects.crack_model", exc.value, exc.valid) from None


# ----------------------------------------------------------- a method's settings: --option


def add_option(p: argparse.ArgumentParser, of: str) -> None:
    """``--option KEY=VALUE`` (repeatable): a setting of the method(s) of ``of``."""
    p.add_argument("--option", action="append", default=None, metavar="KEY=VALUE",
                   help=f"a setting of {of} (repeatable), e.g. loading=0.05 for cycbd, "
                        "nlevel=5 for a band selector; 'gearvib diagnose --list-options "
                        "[METHOD]' lists them with units and ranges")


def parse_option_value(flag: str, text: str) -> object:
    """A ``--option`` VALUE: ``auto``/``none`` -> None, ``true``/``false``, an int, a float,
    or ``LOW,HIGH`` -> a tuple of floats.

    Examples
    --------
    >>> [parse_option_value("--option k", v) for v in ("auto", "true", "5", "0.05", "1,2")]
    [None, True, 5, 0.05, (1.0, 2.0)]
    """
    t = text.strip()
    low = t.lower()
    if low in ("auto", "none"):
        return None
    if low in ("true", "false"):
        return low == "true"
    try:
        if "," in t:
            return tuple(float(v) for v in t.split(","))
        return int(t) if re.fullmatch(r"[+-]?\d+", t) else float(t)
    except ValueError:
        raise ParameterError(flag, text, "must be a number, true, false, auto, or "
                                         "LOW,HIGH") from None


def parse_options(items: list[str] | None) -> dict[str, object]:
    """``--option KEY=VALUE`` items -> ``method_options`` (each key once).

    Examples
    --------
    >>> parse_options(["loading=0.05", "harmonics=5"])
    {'loading': 0.05, 'harmonics': 5}
    """
    out: dict[str, object] = {}
    for item in items or []:
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or not key.isidentifier():
            raise ParameterError("--option", item, "must be KEY=VALUE, e.g. loading=0.05 "
                                                   "(--list-options METHOD lists the keys)")
        if key in out:
            raise ParameterError("--option", item, f"gives {key} twice")
        out[key] = parse_option_value(f"--option {key}", value)
    return out


def option_error(exc: ParameterError, keys: tuple[str, ...] = ()) -> ParameterError:
    """An error of ``method_options.KEY`` (or of a setting the method checks itself, named
    ``KEY``, one of ``keys``) named by the flag typed, ``--option KEY``."""
    key = (exc.name.split(".", 1)[1] if exc.name.startswith("method_options.")
           else exc.name if exc.name in keys else None)
    if key is None:
        return exc
    return ParameterError(f"--option {key}", exc.value, exc.valid)
