"""N-D input for the 1-D signal functions, the way :func:`scipy.signal.welch` takes ``axis``.

:func:`batched` turns a function of one 1-D signal into one that also takes
an N-D array: the signal axis is ``axis`` (default ``-1``), the other axes
are batch axes (channels, records). The 1-D function is applied to every
signal in turn and the results are stacked so that each keeps the leading
(batch) shape:

* a float per signal -> an ndarray of the leading shape (a float stays a
  float for 1-D input);
* an ndarray per signal -> an ndarray of shape ``leading + its shape``;
* a dict -> a dict of the stacked values; a tuple -> a tuple of them;
* a result dataclass -> the same dataclass with its ``_BATCHED`` fields
  stacked (the others, e.g. frequencies, are the same for every signal).

Because every signal goes through the very same 1-D code on a contiguous
copy of its samples, N-D results equal the loop of 1-D calls exactly (bit
for bit), whatever ``axis``. 1-D input takes the 1-D path unchanged.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from gearvib.errors import ParameterError


def check_axis(axis: Any, ndim: int) -> int:
    """``axis`` as a non-negative index into an array of ``ndim`` dimensions, else raise."""
    if isinstance(axis, bool) or not isinstance(axis, int | np.integer) or not -ndim <= axis < ndim:
        raise ParameterError("axis", axis, f"must be an integer in [{-ndim}, {ndim - 1}] for a "
                             f"{ndim}-D signal array")
    return int(axis) % ndim


def check_signal_nd(x: Any, name: str) -> np.ndarray:
    """``x`` as a float array of >= 2 dims, non-empty and finite (the 1-D checks, batched)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(name, type(x).__name__, "must be an array of numbers") from exc
    if a.size == 0:
        raise ParameterError(name, f"shape {a.shape}", "must not be empty")
    if not np.all(np.isfinite(a)):
        n_bad = int(np.count_nonzero(~np.isfinite(a)))
        raise ParameterError(name, f"{n_bad} non-finite samples", "must be finite (no NaN/inf)")
    return a


def _rows(value: Any, axis: int, lead: tuple[int, ...], name: str) -> np.ndarray:
    """A per-signal companion array moved like the signal, as rows (n_signals, n)."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return np.broadcast_to(a, (int(np.prod(lead)),))
    if a.ndim != len(lead) + 1:
        raise ParameterError(name, f"shape {a.shape}", f"must have the signal's leading shape "
                             f"{lead} and one signal axis")
    m = np.ascontiguousarray(np.moveaxis(a, axis, -1))
    if m.shape[:-1] != lead:
        raise ParameterError(name, f"shape {a.shape}",
                             f"must have the signal's leading shape {lead}")
    return m.reshape(-1, m.shape[-1])


def combine(results: list[Any], lead: tuple[int, ...]) -> Any:
    """Stack per-signal results so that each keeps the leading shape (module docstring)."""
    r0 = results[0]
    if isinstance(r0, dict):
        return {k: combine([r[k] for r in results], lead) for k in r0}
    if isinstance(r0, tuple) and not dataclasses.is_dataclass(r0):
        return tuple(combine([r[i] for r in results], lead) for i in range(len(r0)))
    if isinstance(r0, list):
        return [combine([r[i] for r in results], lead) for i in range(len(r0))]
    if dataclasses.is_dataclass(r0):
        fields = getattr(type(r0), "_BATCHED", ())
        return dataclasses.replace(r0, **{f: combine([getattr(r, f) for r in results], lead)
                                          for f in fields})
    if isinstance(r0, np.ndarray):
        return np.stack(results).reshape(lead + r0.shape)
    return np.asarray(results, dtype=float).reshape(lead)


def batched(*, name: str = "signal", min_length: int = 1, per_row: Sequence[str] = (),
            per_row_seq: Sequence[str] = ()) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorator: give a 1-D signal function a keyword ``axis`` and N-D input (module docstring).

    Parameters
    ----------
    name : str
        The signal parameter's name in errors (the function's first parameter).
    min_length : int
        Fewest samples along ``axis`` (the 1-D function checks its own limit too).
    per_row : sequence of str
        Other parameters that are arrays with the signal's shape (one per
        signal, e.g. the regular signal of :func:`energy_ratio`); a scalar
        is broadcast.
    per_row_seq : sequence of str
        Parameters that are sequences of such arrays (e.g. the earlier
        records of NA4).
    """

    def deco(core: Callable[..., Any]) -> Callable[..., Any]:
        sig = inspect.signature(core)
        first = next(iter(sig.parameters))

        @functools.wraps(core)
        def wrapper(*args: Any, axis: int = -1, **kwargs: Any) -> Any:
            ba = sig.bind(*args, **kwargs)
            x = ba.arguments[first]
            try:
                ndim = np.ndim(x)
            except (TypeError, ValueError):  # let the 1-D checks name the problem
                ndim = 1
            if ndim <= 1:
                if ndim == 1:
                    check_axis(axis, 1)
                return core(*args, **kwargs)
            a = check_signal_nd(x, name)
            ax = check_axis(axis, a.ndim)
            if a.shape[ax] < min_length:
                raise ParameterError(name, f"{a.shape[ax]} samples along axis {axis}",
                                     f"must hold at least {min_length} samples")
            moved = np.ascontiguousarray(np.moveaxis(a, ax, -1))
            lead = moved.shape[:-1]
            flat = moved.reshape(-1, moved.shape[-1])
            extra: dict[str, Any] = {}
            for p in per_row:
                if ba.arguments.get(p) is not None:
                    extra[p] = _rows(ba.arguments[p], ax, lead, p)
            for p in per_row_seq:
                seq = ba.arguments.get(p)
                if seq is not None and len(seq):
                    parts = [_rows(v, ax, lead, p) for v in seq]
                    extra[p] = [[part[i] for part in parts] for i in range(flat.shape[0])]
            results = []
            for i in range(flat.shape[0]):
                ba.arguments[first] = flat[i]
                for p, rows in extra.items():
                    ba.arguments[p] = rows[i]
                results.append(core(*ba.args, **ba.kwargs))
            return combine(results, lead)

        params = list(sig.parameters.values())
        ax_param = inspect.Parameter("axis", inspect.Parameter.KEYWORD_ONLY, default=-1,
                                     annotation="int")
        pos = next((i for i, p in enumerate(params) if p.kind is p.VAR_KEYWORD), len(params))
        params.insert(pos, ax_param)
        wrapper.__signature__ = sig.replace(parameters=params)  # type: ignore[attr-defined]
        wrapper.__wrapped_1d__ = core  # type: ignore[attr-defined]
        return wrapper

    return deco
