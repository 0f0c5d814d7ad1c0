"""Readers of the files gearvib reads: its own forces and signals, and measurements.

**Forces** (:func:`load_mill_forces`): the ``.npz`` of ``gearvib mill``.

**Signals** (:func:`load_signals`): gearvib's own ``.npz``/``.csv``/``.mat``,
or a measurement from elsewhere: a CSV with a header row (as pandas writes
it; the delimiter is sniffed), ``.npz``, MATLAB ``.mat`` v5 (scipy) or v7.3
(HDF5, h5py) and WAV. Every numeric 1-D column/variable other than
``time``/``fs`` is a channel, under its own name, in the file's units. The
rate comes from ``fs=`` (argument or ``--fs``), else the file's ``fs``, else
its ``time`` column.

Every reader here turns an unreadable, corrupt, truncated, wrongly typed or
non-finite file into :class:`~gearvib.errors.ParameterError` naming the
flag, the file, the problem and what is expected (docs/io.md).
"""

from __future__ import annotations

import csv
import io as _stdio
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_range
from gearvib.io.files import check_input_file, file_error
from gearvib.io.records import MillForces, SignalSet

__all__ = ["FORCES_EXPECTED", "READ_SIGNAL_SUFFIXES", "SIGNALS_EXPECTED", "load_mill_forces",
           "load_signals"]

#: suffixes :func:`load_signals` reads (measured signals too)
READ_SIGNAL_SUFFIXES = (".npz", ".csv", ".tsv", ".txt", ".mat", ".wav")
#: names read as the time column of a measured file (case-insensitive, units stripped)
TIME_NAMES = ("time", "t", "time_s", "times")
#: relative tolerance on the uniformity of a time column and on fs vs time [-]
TIME_TOLERANCE = 1e-3

FORCES_EXPECTED = ("a forces file written by 'gearvib mill' (.npz with 1-D arrays time [s], "
                   "force_x, force_y [N], torque [N·m] of one length)")



def _read_npz(path: Path, flag: str, expected: str) -> dict[str, np.ndarray]:
    """Every array of an ``.npz`` (no pickles), or a ParameterError naming the file."""
    if path.stat().st_size == 0:
        raise file_error(flag, path, "the file is empty", expected)
    try:
        import zipfile

        if zipfile.is_zipfile(path):  # every member's CRC, so that flipped bits are caught
            with zipfile.ZipFile(path) as zf:
                bad = zf.testzip()
            if bad is not None:
                raise ValueError(f"member {bad} fails its CRC check (corrupt file)")
        # our own handle: np.load leaks its file when the archive is damaged
        with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as z:
            if not hasattr(z, "files"):
                raise ValueError("a single .npy array, not an .npz archive")
            return {k: np.array(z[k]) for k in z.files}
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - numpy/zipfile raise many kinds for bad bytes
        why = str(exc).split(". If you trust")[0]
        raise file_error(flag, path, f"is not a readable .npz archive ({type(exc).__name__}: "
                         f"{why[:160]})", expected) from None


def _parse_meta(raw: Any, path: Path, flag: str) -> dict[str, Any]:
    """The ``meta`` entry: a JSON object (text), else a ParameterError naming the file."""
    try:
        if isinstance(raw, np.ndarray):
            raw = raw.tolist() if raw.dtype.kind in "US" else raw
        if isinstance(raw, bytes):
            raw = raw.decode("utf-8")
        if not isinstance(raw, str):
            raise TypeError(f"a {type(raw).__name__}, not text")
        meta = json.loads(raw)
    except (ValueError, TypeError, UnicodeDecodeError) as exc:
        raise file_error(flag, path, f"its 'meta' entry is not JSON ({exc})",
                         "a JSON object as written by gearvib, or no 'meta' entry") from None
    if not isinstance(meta, dict):
        raise file_error(flag, path, f"its 'meta' entry is a JSON {type(meta).__name__}",
                         "a JSON object")
    return meta


def _numeric(a: Any, what: str, path: Path, flag: str, expected: str,
             finite: bool = True) -> np.ndarray:
    """``a`` as a float array, or an error naming the file and the entry."""
    arr = np.asarray(a)
    if arr.dtype.kind not in "biuf":
        raise file_error(flag, path, f"'{what}' holds {arr.dtype} values, not numbers", expected)
    arr = arr.astype(float)
    if finite and not np.all(np.isfinite(arr)):
        n_bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise file_error(flag, path, f"'{what}' holds {n_bad} non-finite values (NaN/inf)",
                         "finite numbers")
    return arr


def load_mill_forces(path: str | os.PathLike[str], *, flag: str = "--mill-forces"
                     ) -> MillForces:
    """Read a forces ``.npz`` (``time``, ``force_x``, ``force_y``, ``torque``).

    Any unreadable, truncated, wrongly typed or non-finite content raises
    :class:`ParameterError` naming ``flag``, the file and the problem.
    """
    p, _ = check_input_file(path, flag=flag, suffixes=(".npz",))
    z = _read_npz(p, flag, FORCES_EXPECTED)
    missing = [k for k in ("time", "force_x", "force_y", "torque") if k not in z]
    if missing:
        raise file_error(flag, p, "missing " + ", ".join(missing), FORCES_EXPECTED)
    arrays = {k: _numeric(z[k], k, p, flag, FORCES_EXPECTED)
              for k in ("time", "force_x", "force_y", "torque")}
    meta = _parse_meta(z["meta"], p, flag) if "meta" in z else {}
    try:
        return MillForces(**arrays, meta=meta)
    except ParameterError as exc:
        raise file_error(flag, p, f"'{exc.name}' {exc.value}: {exc.valid}",
                         FORCES_EXPECTED) from None


SIGNALS_EXPECTED = ("a signal file: .npz/.mat with 'time' [s] and/or 'fs' [Hz] and 1-D channels, "
                    "a CSV with a header row, or a WAV")


#: time units read from a column header (``Time [ms]``, ``t (us)``, ``time_ms``) -> seconds
TIME_UNITS = {"s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0,
              "ms": 1e-3, "msec": 1e-3, "us": 1e-6, "µs": 1e-6, "μs": 1e-6, "usec": 1e-6}
#: time-column names that carry their unit as a suffix
_SUFFIXED_TIME = {f"{n}_{u}": u for n in ("time", "t") for u in ("s", "ms", "us")}
_HEADER = re.compile(r"^\s*(?P<base>.*?)\s*(?:[\[(]\s*(?P<unit>[^\])]*?)\s*[\])])?\s*$")


@dataclass(frozen=True)
class _Options:
    """How :func:`load_signals` reads a file (its keyword arguments, checked)."""

    fs: float | None = None
    scale: float = 1.0
    unit: str | None = None
    decimal: str | None = None
    variable: str | None = None


def _split_header(name: str) -> tuple[str, str | None]:
    """``"acc [g]"`` -> ``("acc", "g")``; ``"acc"`` -> ``("acc", None)``."""
    m = _HEADER.match(str(name))
    if m is None:
        return str(name).strip(), None
    unit = m.group("unit")
    return m.group("base"), (unit.strip() if unit is not None else None)


def _is_time_name(name: str) -> bool:
    base = _split_header(name)[0].lower()
    return base in TIME_NAMES or base in _SUFFIXED_TIME


def _time_factor(name: str, path: Path, flag: str) -> float:
    """Seconds per unit of the time column ``name``; an unknown unit is refused."""
    base, unit = _split_header(name)
    unit = _SUFFIXED_TIME.get(base.lower(), unit)
    if unit is None:
        return 1.0  # a bare 'time' is in seconds (gearvib's own files; SI)
    factor = TIME_UNITS.get(unit) or TIME_UNITS.get(unit.lower())
    if factor is None:
        raise file_error(flag, path, f"its time column {name!r} is in {unit!r}, a unit "
                         "gearvib does not read as time",
                         "a time column in s, ms or us ('time [s]', 'Time [ms]', 't [us]'), "
                         "or no time column and --fs HZ")
    return factor


def _rate(time: np.ndarray | None, fs_file: float | None, fs: float | None, n: int,
          path: Path, flag: str) -> tuple[np.ndarray, float]:
    """The time axis [s] and rate [Hz]: ``fs`` (flag) > the file's fs > its time column.

    A time column is checked whatever gives the rate: samples whose times do not
    strictly increase are out of order, and no rate makes them a record.
    """
    if time is not None:
        if time.shape != (n,):
            raise file_error(flag, path, f"its time column has shape {time.shape}, its channels "
                             f"{n} samples", "a time column as long as the channels")
        if n < 2:
            raise file_error(flag, path, f"it holds {n} sample(s)", "at least 2 samples")
        dt = np.diff(time)
        if np.any(dt <= 0):
            k = int(np.flatnonzero(dt <= 0)[0])
            raise file_error(flag, path, f"its time column does not strictly increase (sample "
                             f"{k + 1} at {time[k + 1]:.9g} s follows {time[k]:.9g} s; "
                             f"{int(np.count_nonzero(dt <= 0))} step(s) so): the rows are out "
                             "of order or repeated",
                             "one row per sample, in time order")
    if fs is not None:
        fs_v = check_range("--fs", fs, 0.0, None, low_inclusive=False, unit="Hz")
        t0 = float(time[0]) if time is not None and time.size else 0.0
        return t0 + np.arange(n) / fs_v, fs_v
    if time is not None:
        dt = np.diff(time)
        step = float(np.median(dt))
        if float(np.max(np.abs(dt - step))) > 0.01 * step:
            raise file_error(flag, path, "its time column is not uniformly sampled (steps "
                             f"{dt.min():.4g} to {dt.max():.4g} s)",
                             "uniform sampling (resample it, or give --fs HZ to override)")
        fs_t = (n - 1) / float(time[-1] - time[0])
        if fs_file is not None:
            if not (math.isfinite(fs_file) and fs_file > 0):
                raise file_error(flag, path, f"its fs = {fs_file!r}", "a finite rate > 0 Hz")
            if abs(fs_file - fs_t) > TIME_TOLERANCE * fs_t:
                raise file_error(flag, path, f"its fs = {fs_file:g} Hz disagrees with its time "
                                 f"column ({fs_t:.6g} Hz)",
                                 "fs = 1 / time step (or give --fs HZ to override)")
            return time, float(fs_file)
        return time, fs_t
    if fs_file is not None:
        if not (math.isfinite(fs_file) and fs_file > 0):
            raise file_error(flag, path, f"its fs = {fs_file!r}", "a finite rate > 0 Hz")
        return np.arange(n) / fs_file, float(fs_file)
    raise ParameterError("--fs", None, f"{path} records no sampling rate (no 'fs' entry, no "
                         "time column): give --fs HZ")


def _scalar(a: Any, what: str, path: Path, flag: str) -> float:
    arr = np.asarray(a)
    if arr.size != 1 or arr.dtype.kind not in "biuf":
        raise file_error(flag, path, f"'{what}' is {arr.dtype} of shape {arr.shape}",
                         f"'{what}' a single number")
    return float(arr.reshape(()))


def _channel_names(raw: Any) -> list[str] | None:
    """A file's list of channel names (text array, cell array, comma-separated text)."""
    if raw is None:
        return None
    a = np.atleast_1d(np.asarray(raw, dtype=object)).ravel()
    if a.size == 1 and isinstance(a[0], str) and "," in a[0]:
        return [s.strip() for s in a[0].split(",")]
    out = [str(x).strip() for x in a]
    return out if all(out) else None


def _shape_text(shape: tuple[int, ...]) -> str:
    return "×".join(map(str, shape)) if shape else "scalar"


class _Container:
    """A MATLAB struct or an HDF5 group found in a file: its fields, read on demand."""

    def __init__(self, kind: str, fields: dict[str, Any]) -> None:
        self.kind = kind
        self.fields = fields

    def describe(self) -> str:
        inner = ", ".join(f"{k} ({_describe_value(v)})" for k, v in self.fields.items())
        return f"{self.kind} with {inner or 'nothing'}"


def _describe_value(v: Any) -> str:
    if isinstance(v, _Container):
        return v.kind
    a = np.asarray(v)
    if a.dtype.kind in "biuf":
        return _shape_text(a.shape)
    kind = "text" if a.dtype.kind in "US" else str(a.dtype)
    return f"{kind} {_shape_text(a.shape)}"


def _found(entries: Mapping[str, Any]) -> str:
    """What a file holds, for a message: every variable with its kind and shape."""
    return "; ".join(f"{k}: {_describe_value(v)}" if not isinstance(v, _Container)
                     else f"{k}: {v.describe()}" for k, v in entries.items()) or "nothing"


def _select(entries: dict[str, Any], variable: str, path: Path, flag: str) -> dict[str, Any]:
    """The fields of the struct/group ``variable`` (``a.b`` or ``a/b`` for a nested one)."""
    node: Any = _Container("file", entries)
    walked = []
    for part in [p for p in re.split(r"[./]", variable) if p]:
        if not isinstance(node, _Container) or part not in node.fields:
            where = "/".join(walked) or "the file"
            have = (", ".join(node.fields) if isinstance(node, _Container) else "no fields")
            raise ParameterError("--variable", variable, f"must name a struct or group of "
                                 f"{path}: {where} has {have}")
        walked.append(part)
        node = node.fields[part]
    if not isinstance(node, _Container):
        raise ParameterError("--variable", variable, f"must name a struct or group of {path}; "
                             f"it is an array ({_describe_value(node)}): pick a channel with "
                             "--channel instead")
    return dict(node.fields)


def _from_arrays(entries: Mapping[str, Any], path: Path, flag: str, opts: _Options,
                 meta: dict[str, Any], units: Mapping[str, str] | None = None) -> SignalSet:
    """A SignalSet from named arrays (npz/mat/csv): time, fs, every 1-D numeric channel.

    A 2-D matrix is read as one channel per column (or row, the axis as long as
    the record) where a time vector or a rate (the file's or ``--fs``) says how
    long the record is.
    """
    time_key = next((k for k in entries if _is_time_name(k)), None)
    time = None
    if time_key is not None:
        time = _numeric(np.squeeze(entries[time_key]), time_key, path, flag, SIGNALS_EXPECTED)
        time = np.atleast_1d(time) * _time_factor(time_key, path, flag)
    fs_file = _scalar(entries["fs"], "fs", path, flag) if "fs" in entries else None
    names = _channel_names(entries.get("channels"))
    chans: dict[str, np.ndarray] = {}
    matrices: dict[str, np.ndarray] = {}
    for k, v in entries.items():
        if k in ("fs", "meta", "channels") or k == time_key or isinstance(v, _Container):
            continue
        a = np.squeeze(np.asarray(v))
        if a.dtype.kind not in "biuf":
            continue
        if a.ndim == 1 and a.size >= 2:
            chans[k] = a.astype(float)
        elif a.ndim == 2:
            matrices[k] = a
    rated = time is None and (fs_file is not None or opts.fs is not None)
    for k, a in matrices.items():
        n_rec = time.size if time is not None else (
            max(chans[c].size for c in chans) if chans else max(a.shape) if rated else None)
        if n_rec is None or n_rec not in a.shape:
            continue
        # a matrix of channels (MATLAB style, e.g. 'gearvib dataset export'): one
        # channel per column (or row), named by a 'channels' list where it has one
        cols = a if a.shape[0] == n_rec else a.T
        labels = names if names and len(names) == cols.shape[1] else [
            str(i + 1) for i in range(cols.shape[1])]
        for i, lab in enumerate(labels):
            chans[f"{k}_{lab}"] = cols[:, i].astype(float)
    if not chans:
        hints = []
        if any(isinstance(v, _Container) for v in entries.values()):
            first = next(k for k, v in entries.items() if isinstance(v, _Container))
            hints.append(f"give --variable {first} to read the fields of '{first}' as the "
                         "file's variables")
        if matrices and time is None:
            first = next(iter(matrices))
            hints.append(f"give --fs HZ to read the columns of the matrix '{first}' as "
                         "channels: the file has no time vector and no rate")
        raise file_error(flag, path, "it holds no 1-D numeric channel; it holds "
                         + _found(entries) + (" (" + "; ".join(hints) + ")" if hints else ""),
                         SIGNALS_EXPECTED)
    lengths = {a.size for a in chans.values()}
    n = time.size if time is not None else max(lengths)
    chans = {k: a for k, a in chans.items() if a.size == n}
    if not chans:
        raise file_error(flag, path, f"no channel is as long as its time column ({n})",
                         SIGNALS_EXPECTED)
    t, rate = _rate(time, fs_file, opts.fs, n, path, flag)
    units = {k: u for k, u in (units or {}).items() if k in chans}
    return SignalSet(time=t, fs=rate, channels=chans, meta=meta, source=str(path), units=units)


def _mat_value(v: Any) -> Any:
    """A loadmat value: a struct becomes a :class:`_Container`, anything else stays."""
    a = np.asarray(v) if not isinstance(v, np.ndarray) else v
    if a.dtype.names:  # a MATLAB struct (squeeze_me: a 0-d record; an array of them)
        if a.size != 1:
            return _Container(f"struct array {_shape_text(a.shape)}", {})
        rec = a.reshape(())
        return _Container("struct", {n: _mat_value(rec[n].item() if rec[n].dtype == object
                                                   else rec[n]) for n in a.dtype.names})
    return v


def _read_mat(path: Path, flag: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """Variables of a MATLAB file: v5 (scipy) or v7.3 (HDF5 via h5py); structs and groups kept."""
    expected = "a MATLAB .mat file (v5 or v7.3) with numeric vectors"
    if path.stat().st_size == 0:
        raise file_error(flag, path, "the file is empty", expected)
    import h5py

    if h5py.is_hdf5(path):
        return _read_mat73(path, flag, expected)
    from scipy.io import loadmat

    try:
        m = loadmat(path, squeeze_me=True)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - scipy raises many kinds for bad bytes
        raise file_error(flag, path, f"is not a readable .mat file ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    entries = {k: _mat_value(v) for k, v in m.items() if not k.startswith("__")}
    meta = _parse_meta(str(entries.pop("meta")), path, flag) if "meta" in entries else {}
    return entries, meta


def _read_mat73(path: Path, flag: str, expected: str) -> tuple[dict[str, Any], dict[str, Any]]:
    import h5py

    meta: dict[str, Any] = {}

    def group(g: Any, top: bool) -> dict[str, Any]:
        nonlocal meta
        out: dict[str, Any] = {}
        for k, ds in g.items():
            if k.startswith("#"):
                continue
            if isinstance(ds, h5py.Group):
                out[k] = _Container("group", group(ds, False))
                continue
            if not isinstance(ds, h5py.Dataset):
                continue
            cls = ds.attrs.get("MATLAB_class", b"")
            cls = cls.decode() if isinstance(cls, bytes) else str(cls)
            a = np.array(ds)
            if cls == "char" or a.dtype.kind in "SUO":
                if k == "meta" and top:
                    text = ("".join(map(chr, a.ravel().astype(int))) if cls == "char"
                            else (a.item() if a.size == 1 else a.tobytes()))
                    meta = _parse_meta(text, path, flag)
                continue
            out[k] = a
        return out

    try:
        with h5py.File(path, "r") as f:
            entries = group(f, True)
    except ParameterError:
        raise
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - h5py raises many kinds for bad files
        raise file_error(flag, path, f"is not a readable MATLAB v7.3 file ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    return entries, meta


#: spellings of a number that are not finite; a cell reading so is a NaN/inf, not text
_NONFINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity",
              "-infinity"}
_DECIMAL_COMMA = re.compile(r"^[-+]?\d+,\d*(?:[eE][-+]?\d+)?$")


def _dialect(lines: list[str], decimal: str | None, path: Path,
             flag: str) -> tuple[str, str]:
    """The separator and decimal mark of a CSV: ``(",", ".")``, ``(";", ",")``, ...

    The header's separator is the one it has (``;`` or a tab where it has no
    comma), else the sniffed one; the decimal mark is ``decimal`` where given,
    else a comma when the separator is not a comma and most sample cells read
    ``1,5``.
    """
    header = lines[0] if lines else ""
    if ";" in header and "," not in header:
        sep = ";"
    elif "\t" in header:
        sep = "\t"
    else:
        try:
            sep = csv.Sniffer().sniff("\n".join(lines[:20]), delimiters=",;\t| ").delimiter
        except csv.Error:
            sep = ","
    if decimal is None:
        cells = [c.strip() for line in lines[1:21] for c in line.split(sep) if c.strip()]
        comma = sum(bool(_DECIMAL_COMMA.match(c)) for c in cells)
        decimal = "," if sep != "," and cells and comma > len(cells) / 2 else "."
    if decimal == "," and sep == ",":
        raise ParameterError("--decimal", ",", f"cannot be read from {path}: its columns are "
                             "separated by commas too (a decimal-comma file separates them "
                             "by ';' or tabs)")
    return sep, decimal


def _numeric_column(col: Any, name: str, decimal: str, path: Path, flag: str) -> np.ndarray | None:
    """A CSV column as numbers; ``None`` for a text column; a text cell among numbers refused."""
    import pandas as pd

    text = col.astype(str).str.strip()
    if decimal == ",":
        text = text.str.replace(",", ".", regex=False)
    num = pd.to_numeric(text, errors="coerce")
    if num.isna().all():
        return None  # a text column (labels, timestamps): not a channel
    bad = num.isna() & ~text.str.lower().isin(_NONFINITE)
    if bad.any():
        rows = np.flatnonzero(bad.to_numpy())
        cell = str(col.iloc[rows[0]])
        what = "is empty" if not cell.strip() else f"holds the text {cell!r}"
        raise file_error(flag, path, f"column {name!r} {what} in data row {rows[0] + 1} "
                         f"({rows.size} cell(s) so)",
                         "a number in every cell of a channel column (or remove the rows)")
    return num.to_numpy(dtype=float)


def _read_csv(path: Path, flag: str, opts: _Options) -> SignalSet:
    """A gearvib CSV (``# fs=``/``# meta=`` comments, ``# time,...`` header) or a plain one."""
    expected = "a CSV with one header row of column names (as pandas writes it) and numbers"
    try:
        raw = path.read_bytes()
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise file_error(flag, path, "is not UTF-8 text (binary?)", expected) from None
    if not text.strip():
        raise file_error(flag, path, "the file is empty", expected)
    meta: dict[str, Any] = {}
    fs_file: float | None = None
    names: list[str] = []
    body_lines: list[str] = []
    for line in text.splitlines():
        if line.startswith("#"):
            c = line[1:].strip()
            if c.startswith("fs="):
                try:
                    fs_file = float(c[3:])
                except ValueError:
                    raise file_error(flag, path, f"its '# fs=' line reads {c[3:]!r}",
                                     "a number [Hz]") from None
            elif c.startswith("meta="):
                meta = _parse_meta(c[5:], path, flag)
            elif re.fullmatch(r"time(,[^,\s]+)*", c):  # gearvib's own header line
                names = [s.strip() for s in c.split(",")]
        elif line.strip():
            body_lines.append(line)
    if names:  # gearvib's own layout: header in the last comment line
        try:
            data = np.loadtxt(_stdio.StringIO("\n".join(body_lines)), delimiter=",", ndmin=2)
        except ValueError as exc:
            raise file_error(flag, path, f"has non-numeric rows ({exc})", expected) from None
        if data.shape[1] != len(names):
            raise file_error(flag, path, f"{data.shape[1]} columns under a header of "
                             f"{len(names)} names", expected)
        entries = {n: data[:, i] for i, n in enumerate(names)}
        if fs_file is not None:
            entries["fs"] = np.float64(fs_file)
        return _from_arrays(entries, path, flag, opts, meta)
    import pandas as pd

    sep, decimal = _dialect(body_lines, opts.decimal, path, flag)
    try:
        df = pd.read_csv(_stdio.StringIO("\n".join(body_lines)), sep=sep, dtype=str,
                         skipinitialspace=True, keep_default_na=False, na_filter=False)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - pandas parser errors of many kinds
        raise file_error(flag, path, f"cannot be parsed as CSV ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    cols = [str(c) for c in df.columns]
    if all(_looks_numeric(c.replace(",", ".") if decimal == "," else c) for c in cols):
        raise file_error(flag, path, "its first row holds numbers, not column names",
                         expected)
    entries: dict[str, Any] = {}
    units: dict[str, str] = {}
    for c, col in zip(cols, df.columns, strict=True):
        if c.startswith("Unnamed: ") or c == "":  # pandas' index column
            continue
        values = _numeric_column(df[col], c, decimal, path, flag)
        if values is None:
            continue
        entries[c] = values
        unit = _split_header(c)[1]
        if unit:
            units[c] = unit
    if fs_file is not None:
        entries["fs"] = np.float64(fs_file)
    return _from_arrays(entries, path, flag, opts, meta, units)


def _looks_numeric(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


#: full scale of each integer WAV sample type: (offset, scale) so that
#: (sample - offset) / scale lies in [-1, 1). scipy reads 24-bit PCM left-justified into
#: int32, so int32 covers 24- and 32-bit files alike.
WAV_FULL_SCALE = {np.dtype(np.uint8): (128.0, 128.0), np.dtype(np.int16): (0.0, 2.0**15),
                  np.dtype(np.int32): (0.0, 2.0**31), np.dtype(np.int64): (0.0, 2.0**63)}
#: the unit of a WAV file's channels
WAV_UNIT = "full scale"


def _read_wav(path: Path, flag: str, opts: _Options) -> SignalSet:
    """A WAV file: channels ``channel_1`` … in full scale (±1), rate from the header."""
    from scipy.io import wavfile

    expected = "a PCM or float WAV file"
    try:
        rate, data = wavfile.read(path)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - wavfile raises ValueError/EOFError/...
        # scipy's own words where it has them; its internal slips (a header with no
        # 'fmt ' chunk raises UnboundLocalError) are a damaged header to a user
        if isinstance(exc, ValueError | EOFError | OSError):
            why = f"{type(exc).__name__}: {str(exc)[:160]}"
        else:
            why = "damaged header" + (": no 'fmt ' chunk" if isinstance(exc, UnboundLocalError)
                                      else "")
        raise file_error(flag, path, f"is not a readable WAV file ({why})", expected) from None
    data = np.asarray(data)
    if data.dtype in WAV_FULL_SCALE:
        offset, full = WAV_FULL_SCALE[data.dtype]
        data = (data.astype(float) - offset) / full
    elif data.dtype.kind != "f":
        raise file_error(flag, path, f"holds {data.dtype} samples", expected)
    if data.ndim == 1:
        data = data[:, None]
    entries: dict[str, Any] = {f"channel_{i + 1}": data[:, i] for i in range(data.shape[1])}
    entries["fs"] = np.float64(rate)
    units = {k: WAV_UNIT for k in entries if k != "fs"}
    return _from_arrays(entries, path, flag, opts, {}, units)


def _options(fs: float | None, scale: float | None, unit: str | None, decimal: str | None,
             variable: str | None, suffix: str) -> _Options:
    if scale is not None:
        scale = check_range("--scale", scale)
        if scale == 0.0:
            raise ParameterError("--scale", scale, "must be a finite number other than 0 "
                                 "(the calibration factor: the unit wanted per unit of the file)")
    if unit is not None and not str(unit).strip():
        raise ParameterError("--unit", unit, "must be a non-empty unit name, e.g. m/s^2")
    if decimal is not None and decimal not in (".", ","):
        raise ParameterError("--decimal", decimal, "must be '.' or ','")
    if decimal is not None and suffix not in (".csv", ".tsv", ".txt"):
        raise ParameterError("--decimal", decimal, "applies to CSV text files only")
    if variable is not None and suffix != ".mat":
        raise ParameterError("--variable", variable, "applies to MATLAB .mat files only (a "
                             "struct or group inside one)")
    return _Options(fs=fs, scale=1.0 if scale is None else float(scale), unit=unit,
                    decimal=decimal, variable=variable)


def load_signals(path: str | os.PathLike[str], *, fs: float | None = None,
                 flag: str = "file", scale: float | None = None, unit: str | None = None,
                 decimal: str | None = None, variable: str | None = None) -> SignalSet:
    """Read a signal file: gearvib's own or a measurement.

    Parameters
    ----------
    path : path
        ``.npz``, ``.csv``/``.tsv``/``.txt`` (header row; separator and
        decimal mark detected: ``,``/``.`` or ``;``/``,``), ``.mat`` (v5 or
        v7.3) or ``.wav``.
    fs : float, optional
        Sampling rate [Hz]; overrides the file's (its time axis is rebuilt as
        ``t0 + k / fs``) or supplies one where the file has none.
    flag : str
        How errors name the file (``"FILE"``, ``"--signals"``).
    scale : float, optional
        Calibration factor [wanted unit per file unit] every channel is
        multiplied by (``--scale``; e.g. a WAV's full scale in m/s²).
    unit : str, optional
        The channels' unit after ``scale`` (``--unit``); default: the file's
        unit, times the factor where one is given.
    decimal : {".", ","}, optional
        A CSV's decimal mark (``--decimal``); default: detected.
    variable : str, optional
        A struct of a v5 ``.mat`` or a group of a v7.3 one (``a/b`` nested)
        whose fields are read as the file's variables (``--variable``).

    Returns
    -------
    SignalSet
        Every numeric 1-D channel under its own name; ``meta`` from the file's
        ``meta`` entry (``{}`` for measurements); ``units`` as the file states
        them (a CSV header's ``acc [g]``; ``"full scale"`` for a WAV, whose
        integer samples are scaled to ±1: 8-bit without its 128 offset,
        16-, 24- and 32-bit by 2^15, 2^31, 2^31). A time column's unit is read
        from its header (``[s]``, ``[ms]``, ``[us]``); another is refused.

    Raises
    ------
    ParameterError
        Missing, empty, corrupt, truncated, wrongly typed file, a non-JSON
        ``meta``, a time column out of order, non-uniform or in an unknown
        unit, a rate that disagrees with it, a text cell in a number column;
        a file without a channel names what it holds and the flag that picks
        one.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> f = Path(tempfile.mkdtemp()) / "m.csv"
    >>> _ = f.write_text("Time [ms];acc [g]\\n0;0,5\\n0,5;1,5\\n1;-0,5\\n")
    >>> s = load_signals(f)
    >>> s.fs, s.channels["acc [g]"].tolist(), s.unit("acc [g]")  # 0.5 ms steps: 2 kHz
    (2000.0, [0.5, 1.5, -0.5], 'g')
    """
    p, suffix = check_input_file(path, flag=flag, suffixes=READ_SIGNAL_SUFFIXES)
    opts = _options(fs, scale, unit, decimal, variable, suffix)
    if suffix == ".npz":
        z = _read_npz(p, flag, SIGNALS_EXPECTED)
        meta = _parse_meta(z.pop("meta"), p, flag) if "meta" in z else {}
        sig = _from_arrays(z, p, flag, opts, meta)
    elif suffix == ".mat":
        entries, meta = _read_mat(p, flag)
        if opts.variable is not None:
            entries = _select(entries, opts.variable, p, flag)
        sig = _from_arrays(entries, p, flag, opts, meta)
    elif suffix == ".wav":
        sig = _read_wav(p, flag, opts)
    else:
        sig = _read_csv(p, flag, opts)
    if opts.scale == 1.0 and opts.unit is None:
        return sig
    units = {k: opts.unit or (f"{sig.unit(k)} × {opts.scale:g}" if opts.scale != 1.0
                              else sig.unit(k)) for k in sig.channels}
    return SignalSet(time=sig.time, fs=sig.fs, meta=sig.meta, source=sig.source, units=units,
                     channels={k: np.asarray(a, dtype=float) * opts.scale
                               for k, a in sig.channels.items()})
