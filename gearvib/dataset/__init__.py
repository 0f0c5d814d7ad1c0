"""Datasets: designs of cases, their generation on Dask, and reading them back.

* :func:`load_design` / :func:`parse_design` — a TOML design (``datasets/``);
* :func:`generate` — run it (``gearvib dataset generate``);
* :func:`open` — a dataset folder as a :class:`Dataset`: the manifest as a
  pandas DataFrame and lazy access to each case's arrays;
* :func:`verify`, :func:`export`, :func:`info` — the other sub-commands.

See ``docs/dataset.md``.
"""

from gearvib.dataset.api import Dataset, export, info, open, verify
from gearvib.dataset.design import Case, Design, load_design, parse_design
from gearvib.dataset.generate import generate

__all__ = ["Case", "Dataset", "Design", "export", "generate", "info", "load_design", "open",
           "parse_design", "verify"]
