"""``gearvib report``: the longest end-to-end chain, into one folder with report.md."""

from __future__ import annotations

import argparse

from gearvib.cli import common

COMMAND = "report"
HELP = "run mill -> gearbox -> indicators end to end and write a report (make run)"
DESCRIPTION = """\
Run the whole chain for one operating point and write OUT/report.md:

  1. the DEM mill (--fill, --speed, --ball-diameter, --engine) -> OUT/forces.npz
  2. the gearbox three times on that record: crack alone, balls alone, both
     -> OUT/signals_<case>.npz (channels node{N}_{x|y|theta}, m/s^2)
  3. indicators at nodes 4 and 5 (y) and envelope spectrograms (PNG)

Finished stages are reused when a rerun asks for the same parameters, so an
interrupted run resumes. Example:

  gearvib report --out report --fill 0.30 --speed 0.6 --crack 0.3 --duration 2
"""


class _DeprecatedAlias(argparse.Action):
    """Store the value like the new flag and say on stderr that the old name is deprecated."""

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: D102
        common.info(f"gearvib report: {option_string} is deprecated; use --noise")
        setattr(namespace, self.dest, values)


def register(p: argparse.ArgumentParser) -> None:
    common.add_mill_operating_point(p)
    common.add_engine(p)
    common.add_duration(p, 2.0, "recorded time of the mill and of the gearbox")
    common.add_rpm(p, 500.0)
    common.add_fs(p, 20000.0, "gearbox output sampling frequency")
    common.add_crack(p, 0.30)
    p.add_argument("--noise", dest="noise", type=float, default=None, metavar="STD",
                   help="std of Gaussian measurement noise (mask noise M_n) added to every "
                        "channel [m/s²] (default: 1)")
    p.add_argument("--noise-std", dest="noise", type=float, action=_DeprecatedAlias,
                   metavar="STD", help="deprecated alias of --noise")
    common.add_seed(p)
    p.add_argument("--force", action="store_true",
                   help="run the mill even beyond its size limits (see gearvib mill --help)")
    common.add_config(p)
    p.add_argument("--out", metavar="DIR", default="report",
                   help="folder for every product and report.md (default: report)")
    common.add_json(p)


#: names the layers below give parameters -> the flags of this command
FLAGS = {"fill": "--fill", "speed": "--speed", "ball_diameter": "--ball-diameter",
         "duration": "--duration", "rpm": "--rpm", "fs": "--fs", "crack": "--crack",
         "noise_std": "--noise", "seed": "--seed", "engine": "--engine"}


def run(args: argparse.Namespace) -> int:
    import dataclasses

    from gearvib.cli.mill import check_run_size
    from gearvib.config import load_config, section_from_config
    from gearvib.io import check_output_path
    from gearvib.mill.settings import RunSettings
    from gearvib.report import ChainSettings, run_chain

    check_output_path(args.out, flag="--out", directory=True,
                      inputs=[("--config", args.config)])
    cfg = load_config(args.config)
    settings = ChainSettings(fill=args.fill, speed=args.speed, ball_diameter=args.ball_diameter,
                             engine=args.engine, duration=args.duration, rpm=args.rpm,
                             fs=args.fs, crack=args.crack,
                             noise_std=1.0 if args.noise is None else args.noise,
                             seed=args.seed)
    scene = section_from_config("mill", cfg)
    gearbox = section_from_config("gearbox", cfg)
    sized = dataclasses.replace(scene, operating=dataclasses.replace(
        scene.operating, fill=settings.fill, speed=settings.speed,
        ball_diameter=settings.ball_diameter))
    check_run_size(sized, RunSettings(duration=settings.duration, seed=settings.seed),
                   args.force)
    rep = run_chain(args.out, settings, scene=scene, gearbox=gearbox,
                    progress=not args.json,
                    log=lambda m: common.info(m, quiet=args.json))
    if args.json:
        common.emit_json(rep.to_dict())
    else:
        common.info(f"report: {rep.out_dir / 'report.md'} ({rep.wall_seconds:.1f} s)")
    return 0
