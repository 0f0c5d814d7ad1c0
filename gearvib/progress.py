"""One progress helper for the whole package (tqdm bars on stderr).

Every long computation reports progress through one of two shapes:

* an iterable / counter bar: :func:`progress` (a ``tqdm`` on stderr);
* a *fraction callback* ``f(done: float)`` with ``done`` in [0, 1], which the
  mill engines call from time to time: :func:`fraction_bar` turns one into a
  bar, ``None`` means no bar.

Lives outside :mod:`gearvib.cli` so that the physics layers and the dataset
stages can show bars without importing the command line.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable
from typing import Any


def progress(iterable: Iterable | None = None, *, total: int | None = None, desc: str = "",
             unit: str = "it", enabled: bool = True, leave: bool = False) -> Any:
    """A tqdm progress bar on stderr (disabled when ``enabled`` is false).

    Examples
    --------
    >>> bar = progress(total=3, desc="cases", enabled=False)
    >>> bar.update(3); bar.close()
    """
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, desc=desc, unit=unit, file=sys.stderr,
                disable=not enabled, dynamic_ncols=True, leave=leave)


class FractionBar:
    """A callable ``f(fraction)`` drawing a 0–100 % bar; ``close()`` when done."""

    def __init__(self, desc: str, enabled: bool = True) -> None:
        self._bar = progress(total=100, desc=desc, unit="%", enabled=enabled)

    def __call__(self, fraction: float) -> None:
        n = int(round(100 * min(max(float(fraction), 0.0), 1.0)))
        if n > self._bar.n:
            self._bar.update(n - self._bar.n)

    def close(self) -> None:
        self._bar.close()


def fraction_bar(enabled: bool, desc: str) -> FractionBar | None:
    """A :class:`FractionBar` when ``enabled``, else ``None`` (no callback at all)."""
    return FractionBar(desc) if enabled else None


def close(cb: Callable[[float], None] | None) -> None:
    """Close a bar made by :func:`fraction_bar` (``None`` is fine)."""
    if cb is not None and hasattr(cb, "close"):
        cb.close()
