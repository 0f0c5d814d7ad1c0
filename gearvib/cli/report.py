"""``gearvib report``: the main job — the paper design, its labels, Tables 6-8, a report."""

from __future__ import annotations

import argparse

from gearvib.cli import common

COMMAND = "report"

#: names the layers below give parameters -> this command's flags (gearvib.cli.main)
FLAGS = {"channel": "--channel", "workers": "--workers", "out": "--out", "design": "--design"}
HELP = "the main job (make run): paper design -> labels -> Tables 6-8 -> report/"
DESCRIPTION = """\
The paper's question end to end, into OUT/ (report.md, report.html, report.json
and the figures):

  1. generate the paper's design (48 signals: Table 1 x crack 0/15/30/45 %) and a
     wider training design, on a local Dask cluster (resumes after a kill)
  2. label every case from its exact components: M_n, P_i, IDC (the oracle)
  3. print Tables 6, 7 and 8 beside the paper's, check the paper's trends
  4. train the blind indicator classifier and the transparent rules on the
     training design's oracle labels (grouped CV), apply them to the paper design
  5. figures: the tables, envelope spectrograms at each table's corners, the
     indicator evaluation, the drum forces
  6. the separation methods judged on the paper design and on the real CWRU
     bearing faults under the simulated mill (gearvib methods --light)

  gearvib report                      # quick size (see README for what it takes)
  gearvib report --full --workers 2   # the design's full record lengths
  gearvib report --methods envelope,sync_median   # judge only these methods
  gearvib report --methods none       # skip step 6
"""


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("--design", default="datasets/paper.toml", metavar="FILE",
                   help="the paper's design (default: datasets/paper.toml)")
    p.add_argument("--train-design", default=None, metavar="FILE",
                   help="design the blind classifier is trained on (default: datasets/wide.toml)")
    p.add_argument("--no-train", action="store_true",
                   help="no training design: cross-validate the classifiers on the paper design")
    p.add_argument("--full", action="store_true",
                   help="the designs' full record lengths instead of their [quick] settings")
    common.add_engine(p, default=None, what="DEM engine for every case")
    p.add_argument("--workers", type=int, default=2, metavar="N",
                   help="local Dask worker processes (default: 2)")
    p.add_argument("--channel", default="node4_y",
                   help="channel of the tables (default: node4_y, the paper's node 4, y)")
    p.add_argument("--out", metavar="DIR", default="report",
                   help="folder for the datasets, figures and report (default: report)")
    common.add_methods(p, allow_none=True)
    p.add_argument("--no-progress", action="store_true", help="no progress bars on stderr")
    common.add_json(p)


def run(args: argparse.Namespace) -> int:
    from gearvib.errors import ParameterError, check_workers
    from gearvib.io import check_output_path
    from gearvib.report import ReportSettings, format_tables, run_report

    if args.no_train and args.train_design is not None:
        raise ParameterError("--no-train", True, "contradicts --train-design "
                             f"{args.train_design}: give one of them")
    # no --train-design: ReportSettings' own default (datasets/wide.toml)
    train = (None if args.no_train else
             ReportSettings.train_design if args.train_design is None else args.train_design)
    # a folder (or none yet) where files can be created, checked before any work
    out = check_output_path(args.out, flag="--out", directory=True,
                            inputs=[("--design", args.design), ("--train-design", train)])
    check_workers(args.workers)
    settings = ReportSettings(design=args.design, train_design=train,
                              quick=not args.full, engine=args.engine, workers=args.workers,
                              channel=args.channel,
                              methods=common.parse_methods(args.methods, allow_none=True))
    res = run_report(out, settings, progress=not (args.no_progress or args.json),
                     log=lambda m: common.info(m, quiet=args.json))
    if args.json:
        common.emit_json(res.to_dict())
    else:
        print(format_tables(res))
        for kind in ("blind", "rules"):
            c = res.classifiers.get(kind)
            if c:
                print(f"{kind} classifier: grouped-CV accuracy on the paper design "
                      f"{c['grouped_cv_accuracy']:.2f} (majority baseline "
                      f"{c['majority_baseline_accuracy']:.2f}); its tables' labels agree with "
                      f"the oracle's in {c['paper_design_accuracy']:.0%} of the cases")
        common.info(f"report: {out / 'report.md'} and {out / 'report.html'}")
    return 0
