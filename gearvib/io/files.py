"""Files: output checks before any work, atomic writes, input-file checks.

**Output layer.** :func:`check_output_path` checks an output path *before*
any work (suffix, not a directory, writable, not an input of the same
command, not inside a dataset folder); :func:`atomic_path` writes it
atomically with the mode the user's umask gives (0644 under umask 022).

**Input files.** :func:`check_input_file` (exists, readable, suffix) and
:func:`file_error` (a :class:`~gearvib.errors.ParameterError` naming the
flag, the file, the problem and what is expected), used by every reader of
:mod:`gearvib.io.readers`.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError

__all__ = ["DATASET_MARKER", "atomic_path", "check_input_file", "check_output_folder",
           "check_output_path", "current_umask", "dataset_folder", "file_error"]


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


#: the file that marks a dataset folder (``gearvib.dataset.store.INFO``; io sits below the
#: dataset layer, so the name is stated here and a test checks that the two agree)
DATASET_MARKER = "dataset.json"


def dataset_folder(path: str | os.PathLike[str]) -> Path | None:
    """The dataset folder that holds ``path``: it, or its nearest parent, with a ``dataset.json``.

    Parameters
    ----------
    path : path
        A file or folder, existing or not (symbolic links are followed where
        they exist).

    Returns
    -------
    pathlib.Path or None
        The nearest folder at or above ``path`` that holds a
        :data:`DATASET_MARKER` file; ``None`` where there is none.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "ds").mkdir(); _ = (root / "ds" / "dataset.json").write_text("{}")
    >>> dataset_folder(root / "ds" / "cases" / "x.npz") == (root / "ds").resolve()
    True
    >>> dataset_folder(root / "elsewhere.npz") is None
    True
    """
    p = Path(os.path.abspath(Path(path).expanduser()))
    try:
        p = p.resolve()
    except (OSError, RuntimeError):
        pass
    for folder in (p, *p.parents):
        try:
            if (folder / DATASET_MARKER).is_file():
                return folder
        except OSError:
            continue
    return None


def check_output_path(
    path: str | os.PathLike[str],
    *,
    flag: str,
    suffixes: Iterable[str] = (),
    inputs: Iterable[Any] = (),
    directory: bool = False,
    into_dataset: bool = False,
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
        Every file or folder the same command reads (``None`` entries are
        skipped): the output may be none of them (nothing the user gave is
        overwritten).
    directory : bool
        The output is a folder (``gearvib report --out DIR``): it must be a
        folder or not exist yet; otherwise it must not be a folder.
    into_dataset : bool
        Allow a path inside a dataset folder. Only ``gearvib dataset
        generate`` writes there; every other command's output inside a folder
        holding a ``dataset.json`` (at any depth) is refused, so that no
        command replaces a manifest, a case or the dataset's description.

    Returns
    -------
    pathlib.Path
        ``path`` as given (not resolved).

    Raises
    ------
    ParameterError
        Suffix not allowed, a folder where a file is wanted (or the reverse),
        an input of the same command, a path inside a dataset folder, or a
        location where nothing can be written (probed by creating and
        removing a file there).

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> check_output_path(root / "forces.npz", flag="--out", suffixes=(".npz",)).name
    'forces.npz'
    >>> check_output_path(root / "forces.txt", flag="--out", suffixes=(".npz",))
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid --out = '...forces.txt': file suffix must be .npz (the
    format is chosen by the suffix)
    >>> _ = (root / "dataset.json").write_text("{}")
    >>> check_output_path(root / "manifest.parquet", flag="--result")
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid --result = '...manifest.parquet': must not be inside
    the dataset folder ... (it holds dataset.json; only 'gearvib dataset generate' writes
    there): choose a path outside it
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
    if not into_dataset:
        ds = dataset_folder(p)
        if ds is not None:
            raise ParameterError(flag, str(p), f"must not be inside the dataset folder {ds} "
                                 f"(it holds {DATASET_MARKER}; only 'gearvib dataset generate' "
                                 "writes there): choose a path outside it")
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
        what = ("is a folder" if p.is_dir() else "is not a regular file: a pipe, socket or "
                "device" if p.exists() else "does not exist")
        raise ParameterError(flag, str(p), f"must be an existing file ({what})")
    if not os.access(p, os.R_OK):
        raise ParameterError(flag, str(p), "must be a readable file (permission denied)")
    return p, suffix

