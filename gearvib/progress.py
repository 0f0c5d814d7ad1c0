"""One progress helper for the whole package (tqdm bars on stderr).

An iterable / counter bar: :func:`progress` (a ``tqdm`` on stderr).

Lives outside :mod:`gearvib.cli` so that the physics layers and the dataset
stages can show bars without importing the command line.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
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
