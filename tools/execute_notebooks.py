"""Execute the notebooks' jupytext sources and write the paired, executed ``.ipynb`` files.

    python tools/execute_notebooks.py [NAME ...]      # default: every notebooks/[0-9]*.py

Runs each notebook in ``notebooks/`` with the venv's kernel (nbclient) at its
full size (``GEARVIB_NOTEBOOK_QUICK`` unset) and writes ``notebooks/NAME.ipynb``
atomically. Notebook 03 reads the quick paper dataset that ``make run`` leaves
in ``report/datasets`` (and generates it when it is missing).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(names: list[str]) -> int:
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    os.environ.pop("GEARVIB_NOTEBOOK_QUICK", None)
    os.environ.pop("MPLBACKEND", None)  # the kernel's inline backend keeps the figures
    paths = ([ROOT / "notebooks" / f"{n}.py" for n in names] if names
             else sorted((ROOT / "notebooks").glob("[0-9]*.py")))
    for path in paths:
        t0 = time.perf_counter()
        nb = jupytext.read(path)
        NotebookClient(nb, timeout=3600, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        out = path.with_suffix(".ipynb")
        tmp = out.with_suffix(".ipynb.tmp")
        nbformat.write(nb, tmp)
        os.replace(tmp, out)
        print(f"{out.relative_to(ROOT)}: executed in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
