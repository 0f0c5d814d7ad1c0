"""``gearvib dataset``: generate a design on Dask, inspect, verify and export datasets."""

from __future__ import annotations

import argparse
import sys

from gearvib.cli import common

COMMAND = "dataset"
HELP = "generate a dataset from a design (Dask), inspect, verify or export it"
DESCRIPTION = """\
A dataset is every signal of a design with the exact parts it is made of
(healthy mesh response, the crack's contribution, the mill forces'
contribution, measurement noise), one Zarr store per case and a Parquet
manifest of every parameter, seed, checksum and wall time.

  gearvib dataset generate --design paper --out paper-ds --quick
  gearvib dataset info paper-ds --json
  gearvib dataset verify paper-ds
  gearvib dataset generate --design paper --out paper-ds --quick --repair
  gearvib dataset export paper-ds --format mat --out paper-mat

--design takes a TOML file or the name of a packaged design (paper, wide).
generate runs the DEM mill once per operating point and shares it with every
gearbox case there; it resumes: a rerun skips finished cases (after a kill
too) and retries failed ones; --repair also checks every finished case and
cache entry against its checksums and regenerates what is damaged.
--scheduler tcp://HOST:PORT uses a running dask scheduler and its workers
instead of a local cluster. verify exits 1 naming every case or file that is
missing, pending, failed, edited or damaged.
"""


#: names the layers below give parameters -> this command's flags (gearvib.cli.main)
FLAGS = {"out": "--out", "design": "--design", "scheduler": "--scheduler",
         "workers": "--workers", "format": "--format", "dataset": "DIR", "force": "--force"}


INFO_DESCRIPTION = """\
What a dataset folder holds: its design, how many cases are complete,
failed or still to run, and its size on disk. Reads the manifest and
the folder sizes, nothing else.

  gearvib dataset info paper-ds
  gearvib dataset info paper-ds --json | jq .n_complete
"""

VERIFY_DESCRIPTION = """\
Check a dataset is complete and intact: the design file, every manifest row
and its parameters, the checksum of every case and cache entry, and that the
stored components add up to the signal. Exit 0 when all holds, 1 naming each
finding (then 'gearvib dataset generate ... --repair' regenerates them).

  gearvib dataset verify paper-ds
  gearvib dataset verify paper-ds --json
"""

EXPORT_DESCRIPTION = """\
One file per complete case, for MATLAB, a spreadsheet or numpy: time [s],
fs [Hz], and per channel the signal and each component (m/s^2), with the
case's parameters and meta. Every case is checked before anything is written.

  gearvib dataset export paper-ds --format mat --out paper-mat
  gearvib dataset export paper-ds --format csv --out paper-csv
"""


def register(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", metavar="<action>")
    sub.required = True
    g = sub.add_parser("generate", help="run a design into a dataset folder (resumes)",
                       description=DESCRIPTION,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    g.add_argument("--design", required=True, metavar="FILE",
                   help="TOML design, or the name of a packaged one: paper (the paper's "
                        "Tables 6-8), wide (see datasets/README.md)")
    g.add_argument("--out", required=True, metavar="DIR", help="dataset folder (created)")
    g.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a running dask scheduler, e.g. tcp://127.0.0.1:8786 "
                        "(default: a local cluster)")
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the local cluster (default: 1; each gets "
                        "cores/N threads)")
    g.add_argument("--quick", action="store_true",
                   help="apply the design's [quick] overrides (shorter runs, for a fast look); "
                        "recorded in the manifest")
    g.add_argument("--repair", action="store_true",
                   help="check every finished case and cache entry against its checksums "
                        "and regenerate what is damaged (then run verify)")
    g.add_argument("--force", action="store_true",
                   help=f"read a design of more than {_max_cases()} cases")
    g.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    common.add_json(g)

    raw = argparse.RawDescriptionHelpFormatter
    i = sub.add_parser("info", help="cases, completion, failures, size of a dataset",
                       formatter_class=raw, description=INFO_DESCRIPTION)
    i.add_argument("dataset", metavar="DIR", help="a dataset folder (gearvib dataset generate)")
    common.add_json(i)

    v = sub.add_parser("verify", help="check the dataset is complete and intact: design, "
                                      "manifest rows and parameters, checksums of every case "
                                      "and cache entry (exit 1 naming each finding)",
                       formatter_class=raw, description=VERIFY_DESCRIPTION)
    v.add_argument("dataset", metavar="DIR", help="a dataset folder (gearvib dataset generate)")
    common.add_json(v)

    e = sub.add_parser("export", help="one .mat / .csv / .npz file per case, with components",
                       formatter_class=raw, description=EXPORT_DESCRIPTION)
    e.add_argument("dataset", metavar="DIR", help="a dataset folder (gearvib dataset generate)")
    e.add_argument("--format", required=True, choices=("mat", "csv", "npz"),
                   help="mat: MATLAB variables signal, healthy ... (n_samples x n_channels); "
                        "csv: one table, '# parameters' and '# meta' comment lines above it; "
                        "npz: numpy arrays")
    e.add_argument("--out", required=True, metavar="DIR",
                   help="folder for the files (created; outside the dataset)")
    common.add_json(e)


def _max_cases() -> int:
    from gearvib.dataset.design import MAX_CASES

    return MAX_CASES


def run(args: argparse.Namespace) -> int:
    return {"generate": _generate, "info": _info, "verify": _verify,
            "export": _export}[args.action](args)


def _generate(args: argparse.Namespace) -> int:
    from gearvib.dataset import generate, load_design
    from gearvib.errors import ParameterError, check_workers

    if args.workers is not None and args.scheduler:
        raise ParameterError("workers", args.workers,
                             "applies to the local cluster only; with --scheduler the "
                             "scheduler's workers run the cases")
    workers = 1 if args.workers is None else args.workers
    check_workers(workers, "workers")
    from gearvib.classify.records import check_record_lengths

    show = not (args.no_progress or args.json)
    design = load_design(args.design, quick=args.quick, force=args.force, progress=show)
    check_record_lengths(design)  # a table case the oracle could not label: refused now
    rep = generate(design, args.out, scheduler=args.scheduler, workers=workers,
                   progress=show, repair=args.repair,
                   log=lambda m: common.info(m, quiet=args.json))
    if args.json:
        common.emit_json(rep)
    else:
        common.info(summary(rep))
    return 0 if rep["n_failed"] == 0 else 1


def summary(rep: dict) -> str:
    """The one-line report of a generation (its numbers cannot contradict each other).

    Examples
    --------
    Four cases on two operating points: two DEM runs, each shared by two cases:

    >>> text = summary({"root": "ds", "n_complete": 4, "n_cases": 4, "n_failed": 0,
    ...                 "skipped": 0, "n_run": 4, "cases_with_mill": 4, "mill_runs": 2,
    ...                 "mill_computed": 2, "mill_cache_hits": 0, "repaired": [],
    ...                 "cache_discarded": [], "wall_s": 12.0})
    >>> text.split("; ")[2]
    '4 cases on 2 DEM runs (2 computed, 0 read from the cache) (12.0 s)'
    """
    text = (f"{rep['root']}: {rep['n_complete']}/{rep['n_cases']} complete, "
            f"{rep['n_failed']} failed; {rep['n_run']} cases run now, {rep['skipped']} were "
            "already done")
    if rep["cases_with_mill"]:
        text += (f"; {rep['cases_with_mill']} cases on {rep['mill_runs']} DEM runs "
                 f"({rep['mill_computed']} computed, {rep['mill_cache_hits']} read from the "
                 "cache)")
    if rep["repaired"]:
        text += f"; {len(rep['repaired'])} damaged cases repaired"
    if rep["cache_discarded"]:
        text += f"; {len(rep['cache_discarded'])} damaged cache entries discarded"
    return text + f" ({rep['wall_s']:.1f} s)"


def _info(args: argparse.Namespace) -> int:
    from gearvib.dataset import info

    out = info(args.dataset)
    if args.json:
        common.emit_json(out)
    else:
        for k, v in out.items():
            print(f"{k}: {v}")
    return 0


def _verify(args: argparse.Namespace) -> int:
    from gearvib.dataset import verify

    broken = verify(args.dataset)
    if args.json:
        findings: dict[str, list[str]] = {}
        for what, why in broken:
            findings.setdefault(what, []).append(why)
        common.emit_json({"ok": not broken, "broken": findings})
    for what, why in broken:
        kind = "" if ("/" in what or what.endswith(".toml")) else "case "
        print(f"gearvib dataset verify: {kind}{what}: {why}", file=sys.stderr)
    if broken:
        print(f"gearvib dataset verify: {args.dataset} is not complete and intact "
              f"({len(broken)} finding{'s' if len(broken) != 1 else ''}); "
              f"'gearvib dataset generate --design ... --out "
              f"{args.dataset} --repair' regenerates what is damaged or missing",
              file=sys.stderr)
    elif not args.json:
        print(f"{args.dataset}: complete and intact: every case of the design is there with "
              "its parameters, every checksum matches, components add up")
    return 1 if broken else 0


def _export(args: argparse.Namespace) -> int:
    from gearvib.dataset import export
    from gearvib.io import check_output_path

    # before any work: a folder (or none yet) that can be written, outside every dataset
    check_output_path(args.out, flag="--out", directory=True, inputs=[("DIR", args.dataset)])
    files = export(args.dataset, args.format, args.out)
    if args.json:
        common.emit_json({"files": [str(f) for f in files]})
    else:
        common.info(f"{len(files)} files written to {args.out}")
    return 0
