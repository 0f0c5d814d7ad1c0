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


#: most positional parameters (positional-only + regular) a function may take (issue 13)
MAX_POSITIONAL = 20


def _wide_functions(path: Path, limit: int = MAX_POSITIONAL) -> list[str]:
    """``file:line name (n positional)`` for every function of ``path`` with more than
    ``limit`` positional parameters (nested functions and lambdas included)."""
    tree = ast.parse(path.read_text())
    out = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            n = len(node.args.posonlyargs) + len(node.args.args)
            if n > limit:
                name = getattr(node, "name", "<lambda>")
                where = path.relative_to(PKG.parent) if path.is_relative_to(PKG.parent) else path
                out.append(f"{where}:{node.lineno} {name} ({n} positional parameters)")
    return out


def test_no_function_takes_more_than_20_positional_parameters():
    # kernels pass their state as a few records grouped by meaning (issue 13, item 2)
    bad = [w for f in sorted(PKG.rglob("*.py")) for w in _wide_functions(f)]
    assert not bad, "\n".join(bad)


def test_the_checker_counts_positional_parameters(tmp_path):
    f = tmp_path / "x.py"
    names = ", ".join(f"a{i}" for i in range(20))
    f.write_text(f"def ok({names}, *, k=1, **kw):\n    pass\n"
                 f"def wide(p, /, {names}):\n    pass\n")
    bad = _wide_functions(f)
    assert len(bad) == 1 and "wide (21 positional parameters)" in bad[0]
