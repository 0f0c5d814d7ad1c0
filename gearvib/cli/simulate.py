"""``gearvib simulate``: the 24-DOF gearbox under mesh, defects and mill forces -> signals."""

from __future__ import annotations

import argparse
import dataclasses
import sys

from gearvib.cli import common
from gearvib.errors import ParameterError, check_choice

COMMAND = "simulate"
HELP = "simulate the gearbox (Timoshenko shafts, spur mesh, crack, eccentricity, mill forces)"
DESCRIPTION = """\
Simulate the 24-DOF gearbox of the paper (Timoshenko shafts, time-varying
spur mesh stiffness, tooth crack, eccentricity, bearings, Newmark) and write
the accelerations of every node as a signal file (.npz, .csv or .mat by the
suffix): arrays time [s], fs [Hz] and node{N}_{x|y|theta} [m/s², rad/s²].
Nodes 4 and 5 are the pinion and the wheel; the mill sits on node 8.

  gearvib simulate --crack 0.3 --duration 2 --out signals.npz
  gearvib simulate --mill-forces forces.npz --crack 0.3 --duration 3 --out signals.npz
  gearvib simulate --crack-depth 0.0035 --crack-angle 45 --out signals.npz

--crack δ is the largest relative drop of the mesh stiffness; with the
default geometric crack it is turned into the root-crack depth that causes
it (see 'gearvib mesh'). The mesh stiffness comes from the tooth geometry
(potential energy) unless --mesh-model square (the paper's Eq. 8).

Every model parameter: 'gearvib config show' ([gearbox] section), any subset
back in with --config FILE. See docs/model.md.
"""


def register(p: argparse.ArgumentParser) -> None:
    common.add_rpm(p, 500.0)
    common.add_duration(p, 2.0)
    common.add_fs(p, 20000.0, "output sampling frequency")
    common.add_crack(p, 0.0)
    common.add_gear_geometry(p)
    p.add_argument("--eccentricity", type=float, default=1e-6, metavar="M",
                   help="eccentricity of the eccentric gear [m] in [0, 1e-3] (paper §4.2; "
                        "default: 1e-06)")
    p.add_argument("--mill-forces", metavar="FILE", default=None,
                   help="forces file of 'gearvib mill' (.npz: time, force_x, force_y, torque); "
                        "applied to node 8 (paper Eq. 19)")
    p.add_argument("--mill-policy", choices=("error", "tile", "zero"), default=None,
                   help="when the mill record is shorter than the run: error (default), "
                        "tile it periodically, or zero force after its end")
    p.add_argument("--mill-torque", choices=("mean", "full", "params"), default=None,
                   help="resistive torque from the mill record: its mean (default, constant "
                        "C_R as in the paper), the full fluctuating torque, or the config value")
    p.add_argument("--noise", type=float, default=0.0, metavar="STD",
                   help="std of Gaussian measurement noise added to every channel [m/s²] "
                        "(default: 0)")
    p.add_argument("--channels", default=None, metavar="LIST",
                   help="comma-separated channels to write, e.g. node4_y,node5_y (default: all)")
    common.add_seed(p)
    p.add_argument("--force", action="store_true",
                   help="run even beyond the size limits (5e6 output samples, 5e7 solver "
                        "steps; the estimate is printed first)")
    common.add_config(p)
    common.add_out(p, "signals.npz", "signal file (.npz, .csv or .mat)")
    common.add_json(p)


#: names the layers below give parameters -> the flags of this command
FLAGS = {"rpm": "--rpm", "duration": "--duration", "fs": "--fs", "crack": "--crack",
         "eccentricity": "--eccentricity", "noise_std": "--noise", "seed": "--seed",
         "channels": "--channels", "mill_forces": "--mill-forces",
         "crack-depth": "--crack-depth", "crack_depth": "--crack-depth",
         **common.GEOMETRY_FLAGS}


def run(args: argparse.Namespace) -> int:
    from gearvib.config import load_config, section_from_config
    from gearvib.io import SIGNAL_SUFFIXES, check_output_path, load_mill_forces
    from gearvib.model.assembly import assemble
    from gearvib.model.run import GearboxRun
    from gearvib.model.simulate import run_size, simulate

    out = check_output_path(args.out, flag="--out", suffixes=SIGNAL_SUFFIXES,
                            inputs=[("--mill-forces", args.mill_forces),
                                    ("--config", args.config)])
    if args.mill_forces is None:
        for flag, value in (("--mill-policy", args.mill_policy),
                            ("--mill-torque", args.mill_torque)):
            if value is not None:
                raise ParameterError(flag, value, "must come with --mill-forces FILE (it "
                                     "says how to use the mill record; there is none)")
    params = section_from_config("gearbox", load_config(args.config))
    loads = params.loads
    if args.mill_policy is not None:
        loads = dataclasses.replace(loads, mill_policy=check_choice(
            "--mill-policy", args.mill_policy, ("error", "tile", "zero")))
    if args.mill_torque is not None:
        loads = dataclasses.replace(loads, mill_torque=args.mill_torque)
    params = common.apply_gear_geometry(dataclasses.replace(params, loads=loads), args)
    labels = assemble(params).dof_labels
    channels = None
    if args.channels is not None:
        channels = [c.strip() for c in args.channels.split(",") if c.strip()]
        if not channels:
            raise ParameterError("--channels", args.channels, "must name at least one channel, "
                                 "e.g. node4_y,node5_y (leave the flag out for all)")
        if len(set(channels)) < len(channels):
            raise ParameterError("--channels", args.channels, "must name each channel once")
        for c in channels:
            if c not in labels:
                raise ParameterError("--channels", c, "must be one of " + ", ".join(labels))
    # every run setting checked (size limits aside) before the estimate is printed
    run_ = GearboxRun(rpm=args.rpm, duration=args.duration, fs=args.fs, crack=args.crack,
                      eccentricity=args.eccentricity, noise_std=args.noise,
                      seed=args.seed).check(params, force=True)
    mill = load_mill_forces(args.mill_forces, flag="--mill-forces") if args.mill_forces else None
    size = run_size(params, run_.duration, run_.fs)
    common.info(f"gearbox: {size['samples']:.3g} samples, {size['steps']:.3g} solver steps, "
                f"~{size['memory_bytes'] / 2**20:.3g} MiB", quiet=args.json)

    with common.mesh_model_blamed(args, "--mesh-model"):
        resp = simulate(params, run_, mill_forces=mill, progress=sys.stderr.isatty(),
                        crack_depth=args.crack_depth, force=args.force)
    resp.meta["parameters"]["run"]["mill_forces_file"] = args.mill_forces
    path = resp.save(out, channels)
    info = resp.info
    common.info(
        f"contact ratio ε = {info['contact_ratio']:.4f}; Gmf = {info['mesh_frequency_hz']:g} Hz; "
        f"f_in = {info['input_rotation_hz']:.4g} Hz, f_out = {info['output_rotation_hz']:.4g} Hz; "
        f"{info['solver_steps']} steps in {info['wall_time_s']:.2f} s -> {path}",
        quiet=args.json)
    if args.json:
        summary = resp.summary(channels)
        summary.update({"out": str(path), "crack": info["crack_severity"],
                        "crack_depth_m": info["crack_depth_m"],
                        "stiffness_model": info["stiffness_model"],
                        "crack_model": info["crack_model"], "eccentricity_m": args.eccentricity,
                        "mill_forces": args.mill_forces, "noise_m_s2": args.noise,
                        "seed": args.seed, "channels": channels or list(labels)})
        common.emit_json(summary)
    return 0
