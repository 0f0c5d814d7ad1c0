"""Verbatim copies of modules at an earlier commit, the baselines of refactors.

``engine_embedded_7908aa1.py`` and ``newmark_7908aa1.py`` are
``git show 7908aa1:gearvib/mill/engine_embedded.py`` and
``git show 7908aa1:gearvib/model/newmark.py``, the kernels before issue 13 item 2
(state passed as records). ``benchmarks/bench_mill.py --baseline`` and
``benchmarks/bench_gearbox.py --kernel-only`` import them beside the current
code, time both in one process and check that the results are bitwise equal.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

HERE = Path(__file__).resolve().parent


def load(name: str) -> ModuleType:
    """Import ``benchmarks/_baseline/<name>.py`` as a module of its own."""
    spec = importlib.util.spec_from_file_location(f"_baseline_{name}", HERE / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    # registered before it runs, so that numba's on-disk cache can find it again
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod
