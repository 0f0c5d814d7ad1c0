"""The file contracts between the parts of gearvib, and the input and output layers.

Two contracts (DEVELOPERS.md, "Contracts between the parts"):

* **Mill forces** — written by ``gearvib mill --out forces.npz``, read by
  ``gearvib simulate --mill-forces forces.npz``: arrays ``time`` [s],
  ``force_x``, ``force_y`` [N] (force of the balls *on the drum*; x
  horizontal, y up) and ``torque`` [N·m] (about the drum axis, positive
  counter-clockwise seen from +z, i.e. with the right-hand rule on z).
* **Signals** — written by ``gearvib simulate --out FILE``, read by every
  diagnostics command: ``time`` [s], ``fs`` [Hz] and one array per channel
  named ``node{N}_{x|y|theta}`` [m/s² for x, y; rad/s² for theta].
  ``.npz``, ``.csv`` and ``.mat`` by the file's suffix.

Both file kinds may carry a ``meta`` entry: a JSON string with the
parameters, seeds and code version that made the file (reproducibility).
Readers ignore any other extra entry.

**Measured signals** (:func:`load_signals`) may come from elsewhere: a CSV
with a header row (as pandas writes it; the delimiter is sniffed), ``.npz``,
MATLAB ``.mat`` v5 (scipy) or v7.3 (HDF5, h5py) and WAV. Every numeric 1-D
column/variable other than ``time``/``fs`` is a channel, under its own
name, in the file's units. The rate comes from ``fs=`` (argument or
``--fs``), else the file's ``fs``, else its ``time`` column.

**Input layer.** Every reader here turns an unreadable, corrupt, truncated,
wrongly typed or non-finite file into :class:`~gearvib.errors.ParameterError`
naming the flag, the file, the problem and what is expected.

**Output layer.** :func:`check_output_path` checks an output path *before*
any work (suffix, not a directory, writable, not an input of the same
command); :func:`atomic_path` writes it atomically with the mode the user's
umask gives (0644 under umask 022).
"""

from __future__ import annotations

import contextlib
import csv
import io as _stdio
import json
import math
import os
import re
import subprocess
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_range

CHANNEL_RE = re.compile(r"^node(\d+)_(x|y|theta)$")
#: suffixes ``gearvib simulate`` writes
SIGNAL_SUFFIXES = (".npz", ".csv", ".mat")
#: suffixes :func:`load_signals` reads (measured signals too)
READ_SIGNAL_SUFFIXES = (".npz", ".csv", ".tsv", ".txt", ".mat", ".wav")
#: names read as the time column of a measured file (case-insensitive, units stripped)
TIME_NAMES = ("time", "t", "time_s", "times")
#: relative tolerance on the uniformity of a time column and on fs vs time [-]
TIME_TOLERANCE = 1e-3


# ---------------------------------------------------------------------------
# provenance
# ---------------------------------------------------------------------------
def _checkout_root(package_dir: Path) -> Path | None:
    """``package_dir``'s parent when it is the top of a gearvib git checkout, else None."""
    top = package_dir.parent
    pyproject = top / "pyproject.toml"
    if not (top / ".git").exists() or not pyproject.is_file():
        return None
    try:
        text = pyproject.read_text(errors="replace")
    except OSError:
        return None
    return top if re.search(r'(?m)^name\s*=\s*"gearvib"\s*$', text) else None


def code_version() -> str:
    """The gearvib version: the one recorded at install, plus the commit in a checkout.

    The version is :data:`gearvib.__version__` (``importlib.metadata``, i.e.
    what was recorded when the package was installed). ``git describe`` is
    added only when the folder above the package is itself the top of a
    gearvib checkout (its ``pyproject.toml`` names ``gearvib``), so that a
    copy installed inside another repository never records that repository's
    commit.
    """
    from gearvib import __version__

    top = _checkout_root(Path(__file__).resolve().parent)
    if top is None:
        return __version__
    try:
        sha = subprocess.run(
            ["git", "-C", str(top), "describe", "--always", "--dirty"],
            capture_output=True, text=True, timeout=5, check=False,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        sha = ""
    return f"{__version__}+g{sha}" if sha else __version__


def provenance(parameters: Mapping[str, Any], seed: int | None = None) -> dict[str, Any]:
    """A ``meta`` record: parameters, seed and code version."""
    return {
        "parameters": _jsonable(parameters),
        "seed": seed,
        "code_version": code_version(),
    }


def png_metadata() -> dict[str, str]:
    """PNG text chunks (``tEXt``) naming the software that drew the picture."""
    return {"Software": f"gearvib {code_version()}"}


def plain(obj: Any, nan_to_none: bool = False) -> Any:
    """``obj`` as plain JSON-ready Python values (dataclasses, numpy, paths).

    With ``nan_to_none`` non-finite floats become ``None`` (JSON has no NaN).
    """
    if hasattr(obj, "__dataclass_fields__") and not isinstance(obj, type):
        from dataclasses import asdict

        return plain(asdict(obj), nan_to_none)
    if isinstance(obj, Mapping):
        return {str(k): plain(v, nan_to_none) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v, nan_to_none) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist(), nan_to_none)
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, Path):
        return str(obj)
    if nan_to_none and isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


_jsonable = plain  # the provenance records keep NaN as NaN


# ---------------------------------------------------------------------------
# output layer: checks before work, atomic writes with the user's umask
# ---------------------------------------------------------------------------
def current_umask() -> int:
    """The process's file-creation mask (read without changing it where /proc allows)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    old = os.umask(0o022)
    os.umask(old)
    return old


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it onto ``path`` on success.

    A crash or an exception leaves any earlier file at ``path`` untouched and
    no half-written file behind. The temporary name keeps ``path``'s suffix so
    that writers that choose a format by suffix still work. The file gets the
    mode a plain ``open()`` would give it: ``0o666 & ~umask`` (0644 under
    umask 022), not ``mkstemp``'s 0600.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~current_umask())
        os.replace(tmp_path, path)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.abspath(a) == os.path.abspath(b)


def _probe_writable(folder: Path, flag: str, path: Path) -> None:
    """Refuse unless a file can be created in ``folder`` (or in its nearest existing parent)."""
    existing = folder
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        raise ParameterError(flag, str(path), f"{existing} is not a folder; the output must go "
                                              "into a folder that exists or can be created")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".gearvib-probe-")
    except OSError as exc:
        raise ParameterError(flag, str(path), f"cannot write in the folder {existing} "
                             f"({exc.strerror or exc}); choose a writable location") from None
    os.close(fd)
    os.unlink(probe)


def check_output_path(
    path: str | os.PathLike[str],
    *,
    flag: str,
    suffixes: Iterable[str] = (),
    inputs: Iterable[Any] = (),
    directory: bool = False,
) -> Path:
    """Check an output path before any work starts; return it as a :class:`Path`.

    Parameters
    ----------
    path : path
        Where the command will write.
    flag : str
        The flag that gave it (``"--out"``), named in every error.
    suffixes : iterable of str
        Allowed suffixes (lower case, with the dot); empty = any. Ignored for
        ``directory=True``.
    inputs : iterable of paths or ``(flag, path)`` pairs
        Every file the same command reads (``None`` entries are skipped): the
        output may be none of them (nothing the user gave is overwritten).
    directory : bool
        The output is a folder (``gearvib report --out DIR``): it must be a
        folder or not exist yet; otherwise it must not be a folder.

    Raises
    ------
    ParameterError
        Suffix not allowed, a folder where a file is wanted (or the reverse),
        an input of the same command, or a location where nothing can be
        written (probed by creating and removing a file there).
    """
    p = Path(path)
    sfx = tuple(s.lower() for s in suffixes)
    if not str(path).strip():
        raise ParameterError(flag, str(path), "must be a non-empty path")
    if directory:
        if p.exists() and not p.is_dir():
            raise ParameterError(flag, str(p), "exists and is not a folder; give a folder "
                                              "(created if missing)")
    else:
        if sfx and p.suffix.lower() not in sfx:
            raise ParameterError(flag, str(p), "file suffix must be " + " or ".join(sfx)
                                 + " (the format is chosen by the suffix)")
        if p.is_dir():
            raise ParameterError(flag, str(p), "is a folder; give a file path")
    for item in inputs:
        in_flag, in_path = item if isinstance(item, tuple) else ("an input", item)
        if in_path is None:
            continue
        q = Path(in_path)
        if _same_file(p, q):
            raise ParameterError(flag, str(p), f"is also {in_flag} of this command ({q}); "
                                 "choose another output so that the input is not overwritten")
    _probe_writable(p if directory else p.parent, flag, p)
    return p


def check_output_folder(path: str | os.PathLike[str], *, flag: str) -> Path:
    """Create the output folder ``path`` now (before work) or refuse it."""
    p = check_output_path(path, flag=flag, directory=True)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(flag, str(p), "must be a folder that can be created "
                             f"({exc.strerror or exc})") from None
    return p


def _save_npz(path: Path, arrays: Mapping[str, Any]) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)


def _check_suffix(path: Path, allowed: tuple[str, ...], name: str) -> str:
    suffix = path.suffix.lower()
    if suffix not in allowed:
        raise ParameterError(name, str(path), "file suffix must be one of " + ", ".join(allowed))
    return suffix


# ---------------------------------------------------------------------------
# input layer
# ---------------------------------------------------------------------------
def file_error(flag: str, path: Any, problem: str, expected: str) -> ParameterError:
    """A :class:`ParameterError` naming the flag, the file, the problem and what is expected."""
    return ParameterError(flag, str(path), f"{problem}; expected {expected}")


def check_input_file(path: str | os.PathLike[str], *, flag: str,
                     suffixes: Iterable[str] = ()) -> tuple[Path, str]:
    """An existing, readable file with an allowed suffix; return it and its suffix."""
    p = Path(path)
    sfx = tuple(s.lower() for s in suffixes)
    suffix = p.suffix.lower()
    if sfx and suffix not in sfx:
        raise ParameterError(flag, str(p), "file suffix must be one of " + ", ".join(sfx))
    if not p.is_file():
        what = "is a folder" if p.is_dir() else "does not exist"
        raise ParameterError(flag, str(p), f"must be an existing file ({what})")
    if not os.access(p, os.R_OK):
        raise ParameterError(flag, str(p), "must be a readable file (permission denied)")
    return p, suffix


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
        with np.load(path, allow_pickle=False) as z:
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


# ---------------------------------------------------------------------------
# mill forces
# ---------------------------------------------------------------------------
FORCES_EXPECTED = ("a forces file written by 'gearvib mill' (.npz with 1-D arrays time [s], "
                   "force_x, force_y [N], torque [N·m] of one length)")


@dataclass(frozen=True)
class MillForces:
    """Time series of the force and torque of the balls on the drum.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Sample times [s], strictly increasing.
    force_x, force_y : ndarray, shape (n,)
        Force of the balls on the drum [N]; x horizontal, y vertical up.
    torque : ndarray, shape (n,)
        Torque of the balls on the drum about its axis [N·m] (right-hand rule
        about +z). With the drum turning at +ω, the charge brakes it, so the
        mean torque is negative and the mill's power draw is ``-torque·ω``.
    meta : dict
        Provenance: parameters, seed, code version.
    """

    time: np.ndarray
    force_x: np.ndarray
    force_y: np.ndarray
    torque: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.asarray(self.time, dtype=float)
        arrays = {
            k: np.asarray(getattr(self, k), dtype=float) for k in ("force_x", "force_y", "torque")
        }
        if t.ndim != 1 or t.size < 2:
            raise ParameterError("time", f"shape {t.shape}", "must be 1-D with at least 2 samples")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ParameterError("time", "non-increasing or non-finite", "must strictly increase")
        for k, a in arrays.items():
            if a.shape != t.shape:
                raise ParameterError(k, f"shape {a.shape}", f"must match time {t.shape}")
            if not np.all(np.isfinite(a)):
                raise ParameterError(k, "non-finite values", "must be finite")
        object.__setattr__(self, "time", t)
        for k, a in arrays.items():
            object.__setattr__(self, k, a)

    @property
    def duration(self) -> float:
        """Recorded span [s]."""
        return float(self.time[-1] - self.time[0])

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the forces contract ``.npz`` atomically; return the path."""
        path = Path(path)
        _check_suffix(path, (".npz",), "out")
        _save_npz(
            path,
            {
                "time": self.time,
                "force_x": self.force_x,
                "force_y": self.force_y,
                "torque": self.torque,
                "meta": np.array(json.dumps(_jsonable(self.meta))),
            },
        )
        return path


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


# ---------------------------------------------------------------------------
# signals
# ---------------------------------------------------------------------------
def channel_unit(name: str) -> str:
    """A channel's unit: m/s² (``node{N}_x|y``), rad/s² (``node{N}_theta``), else the file's."""
    m = CHANNEL_RE.match(name)
    if not m:
        return "as in the file"
    return "rad/s^2" if m.group(2) == "theta" else "m/s^2"


@dataclass(frozen=True)
class SignalSet:
    """Sampled channels of one simulated (or measured) record.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Sample times [s].
    fs : float
        Sampling frequency [Hz].
    channels : dict[str, ndarray]
        Channel name -> samples. Simulated files name them
        ``node{N}_{x|y|theta}`` [m/s² or rad/s²]; a measured file keeps its
        own names and units.
    meta : dict
        Provenance: parameters, seed, code version.
    source : str
        The file it was read from ("" when built in memory), named in errors.
    """

    time: np.ndarray
    fs: float
    channels: dict[str, np.ndarray]
    meta: dict[str, Any] = field(default_factory=dict)
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.time, dtype=float)
        object.__setattr__(self, "time", t)
        if not (np.isfinite(self.fs) and self.fs > 0):
            raise ParameterError("fs", self.fs, "must be a finite number > 0 Hz")
        if t.ndim != 1:
            raise ParameterError("time", f"shape {t.shape}", "must be 1-D")
        for name, a in self.channels.items():
            if not isinstance(name, str) or not name.strip() or name in ("time", "fs", "meta"):
                raise ParameterError("channel", name, "channel names must be non-empty text "
                                     "other than time, fs and meta")
            if np.shape(a) != t.shape:
                raise ParameterError(name, f"shape {np.shape(a)}", f"must match time {t.shape}")

    def channel(self, name: str, flag: str = "channel") -> np.ndarray:
        """The samples of one channel, finite; a clear error lists the ones there are."""
        where = f" in {self.source}" if self.source else ""
        if name not in self.channels:
            have = ", ".join(sorted(self.channels, key=_chan_key)) or "(none)"
            raise ParameterError(flag, name, f"must be one of the channels{where}: {have}")
        a = np.asarray(self.channels[name])
        if a.dtype.kind not in "biuf":
            raise ParameterError(flag, name, f"must be a numeric channel{where} "
                                 f"(it holds {a.dtype} values)")
        a = a.astype(float)
        if not np.all(np.isfinite(a)):
            n_bad = int(np.count_nonzero(~np.isfinite(a)))
            raise ParameterError(flag, name, f"must hold finite samples{where} "
                                 f"({n_bad} of {a.size} are NaN/inf)")
        return a

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write ``.npz``, ``.csv`` or ``.mat`` (by suffix), atomically."""
        path = Path(path)
        suffix = _check_suffix(path, SIGNAL_SUFFIXES, "out")
        names = sorted(self.channels, key=_chan_key)
        meta_json = json.dumps(_jsonable(self.meta))
        if suffix == ".npz":
            arrays: dict[str, Any] = {"time": self.time, "fs": np.float64(self.fs)}
            arrays.update({k: np.asarray(self.channels[k], dtype=float) for k in names})
            arrays["meta"] = np.array(meta_json)
            _save_npz(path, arrays)
        elif suffix == ".mat":
            from scipy.io import savemat

            mdict: dict[str, Any] = {"time": self.time, "fs": float(self.fs)}
            mdict.update({k: np.asarray(self.channels[k], dtype=float) for k in names})
            mdict["meta"] = meta_json
            with atomic_path(path) as tmp:
                savemat(tmp, mdict)
        else:  # csv: version, fs and meta go into '#' comment lines
            data = np.column_stack([self.time] + [self.channels[k] for k in names])
            header = (f"gearvib_version={code_version()}\nfs={self.fs!r}\nmeta={meta_json}\n"
                      + ",".join(["time", *names]))
            with atomic_path(path) as tmp:
                np.savetxt(tmp, data, delimiter=",", header=header, comments="# ")
        return path


def _chan_key(name: str) -> tuple[int, int, str]:
    m = CHANNEL_RE.match(name)
    if not m:
        return (10**9, 0, name)
    return (int(m.group(1)), ("x", "y", "theta").index(m.group(2)), "")


SIGNALS_EXPECTED = ("a signal file: .npz/.mat with 'time' [s] and/or 'fs' [Hz] and 1-D channels, "
                    "a CSV with a header row, or a WAV")


def _is_time_name(name: str) -> bool:
    base = re.sub(r"\s*[\[(].*$", "", str(name)).strip().lower()
    return base in TIME_NAMES


def _rate(time: np.ndarray | None, fs_file: float | None, fs: float | None, n: int,
          path: Path, flag: str) -> tuple[np.ndarray, float]:
    """The time axis [s] and rate [Hz]: ``fs`` (flag) > the file's fs > its time column."""
    if fs is not None:
        fs_v = check_range("--fs", fs, 0.0, None, low_inclusive=False, unit="Hz")
        t0 = float(time[0]) if time is not None and time.size else 0.0
        return t0 + np.arange(n) / fs_v, fs_v
    if time is not None:
        if time.shape != (n,):
            raise file_error(flag, path, f"its time column has shape {time.shape}, its channels "
                             f"{n} samples", "a time column as long as the channels")
        if n < 2:
            raise file_error(flag, path, f"it holds {n} sample(s)", "at least 2 samples")
        dt = np.diff(time)
        if np.any(dt <= 0):
            raise file_error(flag, path, "its time column does not strictly increase",
                             "increasing sample times [s] (or give --fs HZ)")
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


def _from_arrays(entries: Mapping[str, Any], path: Path, flag: str, fs: float | None,
                 meta: dict[str, Any]) -> SignalSet:
    """A SignalSet from named arrays (npz/mat): time, fs, every 1-D numeric channel."""
    time_key = next((k for k in entries if _is_time_name(k)), None)
    time = None
    if time_key is not None:
        time = _numeric(np.squeeze(entries[time_key]), time_key, path, flag, SIGNALS_EXPECTED)
        time = np.atleast_1d(time)
    fs_file = _scalar(entries["fs"], "fs", path, flag) if "fs" in entries else None
    names = _channel_names(entries.get("channels"))
    chans: dict[str, np.ndarray] = {}
    for k, v in entries.items():
        if k in ("fs", "meta", "channels") or k == time_key:
            continue
        a = np.squeeze(np.asarray(v))
        if a.dtype.kind not in "biuf":
            continue
        if a.ndim == 1 and a.size >= 2:
            chans[k] = a.astype(float)
        elif a.ndim == 2 and time is not None and time.size in a.shape:
            # a matrix of channels (MATLAB style, e.g. 'gearvib dataset export'): one
            # channel per column (or row), named by a 'channels' list where it has one
            cols = a if a.shape[0] == time.size else a.T
            labels = names if names and len(names) == cols.shape[1] else [
                str(i + 1) for i in range(cols.shape[1])]
            for i, lab in enumerate(labels):
                chans[f"{k}_{lab}"] = cols[:, i].astype(float)
    if not chans:
        raise file_error(flag, path, "it holds no 1-D numeric channel", SIGNALS_EXPECTED)
    lengths = {a.size for a in chans.values()}
    n = time.size if time is not None else max(lengths)
    chans = {k: a for k, a in chans.items() if a.size == n}
    if not chans:
        raise file_error(flag, path, f"no channel is as long as its time column ({n})",
                         SIGNALS_EXPECTED)
    t, rate = _rate(time, fs_file, fs, n, path, flag)
    return SignalSet(time=t, fs=rate, channels=chans, meta=meta, source=str(path))


def _read_mat(path: Path, flag: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """Variables of a MATLAB file: v5 (scipy) or v7.3 (HDF5 via h5py)."""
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
    entries = {k: v for k, v in m.items() if not k.startswith("__")}
    meta = _parse_meta(str(entries.pop("meta")), path, flag) if "meta" in entries else {}
    return entries, meta


def _read_mat73(path: Path, flag: str, expected: str) -> tuple[dict[str, Any], dict[str, Any]]:
    import h5py

    entries: dict[str, Any] = {}
    meta: dict[str, Any] = {}
    try:
        with h5py.File(path, "r") as f:
            for k, ds in f.items():
                if not isinstance(ds, h5py.Dataset) or k.startswith("#"):
                    continue
                cls = ds.attrs.get("MATLAB_class", b"")
                cls = cls.decode() if isinstance(cls, bytes) else str(cls)
                a = np.array(ds)
                if cls == "char" or a.dtype.kind in "SUO":
                    if k == "meta":
                        text = ("".join(map(chr, a.ravel().astype(int))) if cls == "char"
                                else (a.item() if a.size == 1 else a.tobytes()))
                        meta = _parse_meta(text, path, flag)
                    continue
                entries[k] = a
    except ParameterError:
        raise
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - h5py raises many kinds for bad files
        raise file_error(flag, path, f"is not a readable MATLAB v7.3 file ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    return entries, meta


def _read_csv(path: Path, flag: str, fs: float | None) -> SignalSet:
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
        return _from_arrays(entries, path, flag, fs, meta)
    import pandas as pd

    sample = "\n".join(body_lines[:20])
    try:
        sep = csv.Sniffer().sniff(sample, delimiters=",;\t| ").delimiter
    except csv.Error:
        sep = ","
    try:
        df = pd.read_csv(_stdio.StringIO("\n".join(body_lines)), sep=sep,
                         skipinitialspace=True)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - pandas parser errors of many kinds
        raise file_error(flag, path, f"cannot be parsed as CSV ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    cols = [str(c) for c in df.columns]
    if all(_looks_numeric(c) for c in cols):
        raise file_error(flag, path, "its first row holds numbers, not column names",
                         expected)
    entries = {}
    for c, col in zip(cols, df.columns, strict=True):
        if c.startswith("Unnamed: ") or c == "":  # pandas' index column
            continue
        s = pd.to_numeric(df[col], errors="coerce")
        if s.isna().all():
            continue  # a text column (labels, timestamps): not a channel
        entries[c] = s.to_numpy(dtype=float)
    if fs_file is not None:
        entries["fs"] = np.float64(fs_file)
    return _from_arrays(entries, path, flag, fs, meta)


def _looks_numeric(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _read_wav(path: Path, flag: str, fs: float | None) -> SignalSet:
    """A WAV file: channels ``channel_1`` … (raw sample values), rate from the header."""
    from scipy.io import wavfile

    expected = "a PCM or float WAV file"
    try:
        rate, data = wavfile.read(path)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # noqa: BLE001 - wavfile raises ValueError/EOFError/...
        raise file_error(flag, path, f"is not a readable WAV file ({type(exc).__name__}: "
                         f"{str(exc)[:160]})", expected) from None
    data = np.asarray(data)
    if data.ndim == 1:
        data = data[:, None]
    entries: dict[str, Any] = {f"channel_{i + 1}": data[:, i] for i in range(data.shape[1])}
    entries["fs"] = np.float64(rate)
    return _from_arrays(entries, path, flag, fs, {})


def load_signals(path: str | os.PathLike[str], *, fs: float | None = None,
                 flag: str = "file") -> SignalSet:
    """Read a signal file: gearvib's own or a measurement.

    Parameters
    ----------
    path : path
        ``.npz``, ``.csv``/``.tsv``/``.txt`` (header row; delimiter sniffed),
        ``.mat`` (v5 or v7.3) or ``.wav``.
    fs : float, optional
        Sampling rate [Hz]; overrides the file's (its time axis is rebuilt as
        ``t0 + k / fs``) or supplies one where the file has none.
    flag : str
        How errors name the file (``"FILE"``, ``"--signals"``).

    Returns
    -------
    SignalSet
        Every numeric 1-D channel under its own name; ``meta`` from the file's
        ``meta`` entry (``{}`` for measurements).

    Raises
    ------
    ParameterError
        Missing, empty, corrupt, truncated, wrongly typed file, a non-JSON
        ``meta``, a non-uniform time column or a rate that disagrees with it.
    """
    p, suffix = check_input_file(path, flag=flag, suffixes=READ_SIGNAL_SUFFIXES)
    if suffix == ".npz":
        z = _read_npz(p, flag, SIGNALS_EXPECTED)
        meta = _parse_meta(z.pop("meta"), p, flag) if "meta" in z else {}
        return _from_arrays(z, p, flag, fs, meta)
    if suffix == ".mat":
        entries, meta = _read_mat(p, flag)
        return _from_arrays(entries, p, flag, fs, meta)
    if suffix == ".wav":
        return _read_wav(p, flag, fs)
    return _read_csv(p, flag, fs)
