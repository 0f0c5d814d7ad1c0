"""``gearvib study DESIGN --out DIR``: the paper's unknowns, variant by variant, vs Tables 6-8."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from gearvib.cli import common

COMMAND = "study"
HELP = "run a study of the paper's unknowns (variants of the 48 cases) against Tables 6-8"
DESCRIPTION = """\
Generate every variant of a study design (datasets/unknowns.toml: the paper's
48 cases under other torque models, drums, tip reliefs, noise, contact laws,
sensors, envelope bands) on Dask — each DEM run once, shared by every variant
with its mill scene —, label each with the oracle and compare it with the
paper's Tables 6-8: agreement at three grains (exact label, prevailing
component, presence of each component) beside the constant-label baseline,
the paper's four trends, the mill-to-crack band-energy ratio per cell [dB],
each indicator's ROC AUC at δ = 15 %, a calibration on one table tested on the
other two, and the ceiling of any labelling monotone in δ. docs/study.md.

  gearvib study datasets/unknowns.toml --out study-out --quick --json
  gearvib study datasets/unknowns.toml --out study-out --variant torque_mill_mean

--variant NAME reruns that variant alone and says whether it reproduces the
agreement committed beside the design (<design>.result.json, or
<design>.quick.result.json with --quick).
"""

#: names the layers below give parameters -> this command's flags
FLAGS = {"out": "--out", "workers": "--workers", "variant": "--variant", "design": "DESIGN"}


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("design", metavar="DESIGN", help="study design (TOML), e.g. "
                                                   "datasets/unknowns.toml")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="folder for the datasets, the shared cache and study.json (created)")
    p.add_argument("--quick", action="store_true",
                   help="the paper design's quick runs, the design's quick_seeds and "
                        "quick_variants")
    p.add_argument("--variant", metavar="NAME", default=None,
                   help="run this variant alone and compare with the committed result")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="Dask worker processes (default: 1)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    common.add_json(p)


def committed_path(design: Path, quick: bool) -> Path:
    """Where the committed result of ``design`` lies (beside it)."""
    return design.with_name(design.stem + (".quick" if quick else "") + ".result.json")


def _compare(result: dict[str, Any], committed: Path) -> dict[str, Any]:
    if not committed.is_file():
        return {"file": str(committed), "found": False}
    old = {v["name"]: v for v in json.loads(committed.read_text())["variants"]}
    out: dict[str, Any] = {"file": str(committed), "found": True}
    for v in result["variants"]:
        ref = old.get(v["name"])
        keys = ("agreement", "agreement_prevailing", "agreement_components")
        out[v["name"]] = (ref is not None and all(ref.get(k) == json.loads(json.dumps(v.get(k)))
                                                  for k in keys))
    return out


def run(args: argparse.Namespace) -> int:
    from gearvib.errors import check_workers
    from gearvib.io import atomic_path
    from gearvib.study import load_study, run_study
    from gearvib.study.run import check_study_folder
    from gearvib.study.summary import format_result

    out = check_study_folder(args.out)  # before the design is read: nothing overwritten
    check_workers(args.workers)
    design = Path(args.design)
    study = load_study(design, quick=args.quick, only=args.variant)  # every check, no work
    quiet = args.json
    common.info(f"study {study.name}: {len(study.variants)} variants, seeds {study.seeds}"
                + (" (quick)" if study.quick else ""), quiet)
    result = run_study(study, out, workers=args.workers,
                       progress=not (args.no_progress or args.json),
                       log=lambda m: common.info(m, quiet))
    if args.variant is not None:
        cmp = _compare(result, committed_path(design, args.quick))
        for v in result["variants"]:
            if v.get("agreement") is not None:
                v["reproduces_committed"] = cmp.get(v["name"]) if cmp["found"] else None
        common.info(f"committed result {cmp['file']}: "
                    + (f"reproduced = {cmp.get(args.variant)}" if cmp["found"] else "not found"),
                    quiet)
    path = out / "study.json"
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(common._plain(result), indent=1, allow_nan=False) + "\n")
    if args.json:
        common.emit_json(result)
    else:
        print(format_result(result))
        print(f"written: {path}")
    return 0
