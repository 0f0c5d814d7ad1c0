"""Data flows one way: mill -> forces -> gearbox -> components -> indicators -> labels -> tables.

A lower layer never imports a higher one (checked on the source's import
statements, so a lazy import inside a function counts too).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "gearvib"

#: layer -> the gearvib layers it must not import
FORBIDDEN = {
    "mill": ("model", "signals", "chain", "dataset", "classify", "cli", "report", "report_doc"),
    "model": ("signals", "chain", "dataset", "classify", "cli", "report", "report_doc"),
    "signals": ("mill", "chain", "dataset", "classify", "cli", "report", "report_doc"),
    "chain": ("dataset", "classify", "cli", "report", "report_doc"),
    "dataset": ("classify", "cli", "report", "report_doc"),
    "classify": ("dataset", "cli", "report", "report_doc"),
    "io": ("mill", "model", "signals", "chain", "dataset", "classify", "cli", "report"),
    "progress": ("cli", "report"),
}


def _module_files(layer: str) -> list[Path]:
    d = PKG / layer
    return sorted(d.rglob("*.py")) if d.is_dir() else [PKG / f"{layer}.py"]


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names |= {f"{node.module}.{a.name}" for a in node.names}
    return {n for n in names if n.startswith("gearvib.")}


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_no_lower_layer_imports_a_higher_one(layer):
    bad = []
    for f in _module_files(layer):
        for name in _imports(f):
            top = name.split(".")[1]
            if top in FORBIDDEN[layer]:
                bad.append(f"{f.relative_to(PKG.parent)} imports {name}")
    assert not bad, "\n".join(bad)


def test_the_checker_sees_a_forbidden_import(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("def f():\n    from gearvib.cli.common import progress\n")
    assert "gearvib.cli.common" in _imports(f)
