"""``gearvib methods DATASET``: every separation method against the ground truth."""

from __future__ import annotations

import argparse
import json

from gearvib.cli import common
from gearvib.errors import ParameterError

COMMAND = "methods"
HELP = "benchmark the separation methods: crack vs mill on a dataset, real CWRU faults"
DESCRIPTION = """\
For every method of gearvib.signals.diagnosis.METHODS:

1. on DATASET (gearvib dataset generate): per case the prominence of the
   cracked gear's shaft line in the method's spectrum; ROC AUC healthy vs each
   crack level, the smallest level detected at 5 % false alarms, with and
   without the mill (signal - its stored mill component);
2. the CWRU records (--cwru, README there) plus the dataset's simulated mill
   contribution resampled to 12 kHz at signal-to-impulse ratios +10...-20 dB:
   the fraction of mixtures where the method names exactly the record's fault;
3. the whole CWRU records alone: what each method names.

--option KEY=VALUE gives every method judged one of its settings (gearvib
diagnose --list-options METHOD lists them), e.g. --methods cycbd --option
loading=0.05; without it each method runs at its defaults.

  gearvib methods report/datasets/paper-quick-XXXX --cwru ../shared/cwru --out methods.json
"""

#: names the layers below give parameters -> the flags of this command
FLAGS = {"method": "--methods", "dataset": "DATASET"}


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("dataset", metavar="DATASET", help="dataset folder (gearvib.dataset.open)")
    p.add_argument("--cwru", default=None, metavar="DIR",
                   help="folder of the CWRU records (default: $GEARVIB_CWRU, else "
                        "../shared/cwru; without one the CWRU parts are skipped)")
    p.add_argument("--no-cwru", action="store_true",
                   help="skip the CWRU parts (the dataset part only)")
    common.add_methods(p)
    p.add_argument("--channel", default="node4_y",
                   help="channel judged, and whose mill component is mixed in (default: node4_y)")
    p.add_argument("--mill-records", type=int, default=None, metavar="N",
                   help="mill records mixed into the CWRU records (default: 3)")
    p.add_argument("--segments", type=int, default=None, metavar="N",
                   help="segments of each CWRU record, each as long as a mill record "
                        "(default: 2)")
    p.add_argument("--ratios", default=None, metavar="DB[,DB...]",
                   help="signal-to-impulse ratios [dB] (default: 10,5,0,-5,-10,-15,-20)")
    p.add_argument("--false-alarm", type=float, default=0.01, metavar="P",
                   help="false-alarm level of the diagnosis (default: 0.01)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="processes, one method each at a time (default: 1)")
    p.add_argument("--light", action="store_true",
                   help="the profile of make run: 2 mill records, 1 segment, ratios "
                        "10,0,-10,-20 dB (instead of those three flags)")
    common.add_option(p, "every method of --methods (each must have it)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw the figure (.png)")
    common.add_out(p, None, "also write the result: .json (every row) or .md (the tables)")
    common.add_json(p)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from gearvib.errors import check_workers
    from gearvib.io import atomic_path, check_output_path, provenance
    from gearvib.method_benchmark import BenchmarkSettings, check_method_options, run_benchmark
    from gearvib.signals.diagnosis import method_names

    out = plot = None
    if args.out:
        out = check_output_path(args.out, flag="--out", suffixes=(".json", ".md"),
                                inputs=[("DATASET", args.dataset)])
    if args.plot:
        plot = check_output_path(args.plot, flag="--plot", suffixes=(".png",),
                                 inputs=[("DATASET", args.dataset)])
    chosen = common.parse_methods(args.methods)
    methods = list(method_names()) if chosen is None else list(chosen)
    profile = {}  # what --light sets, given as flags instead
    if args.ratios is not None:
        try:
            profile["ratios_db"] = tuple(float(v) for v in args.ratios.split(","))
        except ValueError:
            raise ParameterError("--ratios", args.ratios, "must be numbers [dB] separated by "
                                                          "commas, e.g. 10,0,-10,-20") from None
    for key, value in (("n_mill", args.mill_records), ("n_segments", args.segments)):
        if value is not None:
            profile[key] = value
    if args.light and profile:
        given = {"ratios_db": "--ratios", "n_mill": "--mill-records",
                 "n_segments": "--segments"}
        raise ParameterError("--light", True, "sets --mill-records, --segments and --ratios "
                             "itself: give --light or " + ", ".join(given[k] for k in profile))
    if args.no_cwru and args.cwru:
        raise ParameterError("--no-cwru", True, "contradicts --cwru: give one of them")
    check_workers(args.workers)
    options = common.parse_options(args.option)
    make = BenchmarkSettings.light if args.light else BenchmarkSettings
    s = make(channel=args.channel, false_alarm=args.false_alarm, method_options=options,
             **profile)
    try:  # every --option is a setting of every method, before any work
        check_method_options(methods, options)
    except ParameterError as exc:
        raise common.option_error(exc) from None
    if not Path(args.dataset).is_dir():
        raise ParameterError("DATASET", args.dataset, "must be a dataset folder "
                                                      "(gearvib dataset generate)")
    from gearvib.dataset import open as open_ds

    ds = open_ds(args.dataset)
    common.info(f"{args.dataset}: {len(ds.complete())} complete cases; methods "
                + ", ".join(methods), quiet=args.json)
    res = run_benchmark(ds, cwru_dir=False if args.no_cwru else args.cwru, methods=methods,
                        settings=s, workers=args.workers)
    if res.settings["cwru"] is None and not args.no_cwru:
        common.info("no CWRU records found (--cwru): their parts are skipped", quiet=args.json)
    obj = res.to_dict()
    if out is not None:
        with atomic_path(out) as tmp:
            if out.suffix == ".json":
                tmp.write_text(json.dumps({**obj, "provenance": provenance(res.settings)},
                                          indent=1, allow_nan=False, default=str))
            else:
                tmp.write_text(res.markdown())
        common.info(f"wrote {out}", quiet=args.json)
    if plot is not None:
        res.savefig(plot)
        common.info(f"wrote {plot}", quiet=args.json)
    if args.json:
        common.emit_json({k: v for k, v in obj.items() if k not in ("paper_cases", "mixtures")})
    else:
        print(res.markdown())
        print("wall time per method [s]: " + ", ".join(f"{k} {v:.1f}"
                                                      for k, v in res.timings.items()))
    return 0
