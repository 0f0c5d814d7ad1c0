"""``gearvib modes``: natural frequencies and mode descriptions of the gearbox."""

from __future__ import annotations

import argparse

from gearvib.cli import common
from gearvib.errors import check_int, check_range

COMMAND = "modes"
HELP = "natural frequencies [Hz] and mode descriptions at the mean mesh stiffness"
DESCRIPTION = """\
Natural frequencies [Hz] of the assembled gearbox (undamped, at the mean
mesh stiffness k_m unless --mesh-stiffness is given), each with a short
description (lateral x / y or torsional, which shaft, mesh share). The
default unreduced Timoshenko shafts carry 24 observable DOF (x, y, θz at 8
nodes) plus 16 internal bending slopes; shaft.model = "timoshenko_guyan" in
--config gives the paper's condensed 24-DOF model.

  gearvib modes --json
"""


def register(p: argparse.ArgumentParser) -> None:
    p.add_argument("--count", type=int, default=None, metavar="N",
                   help="number of modes to list (default: all)")
    p.add_argument("--mesh-stiffness", type=float, default=None, metavar="N_PER_M",
                   help="mesh stiffness [N/m] (default: the mean k_m of the config)")
    common.add_config(p)
    common.add_json(p)


def run(args: argparse.Namespace) -> int:
    from gearvib.config import load_config, section_from_config
    from gearvib.model.assembly import assemble
    from gearvib.model.modes import natural_frequencies

    if args.count is not None:
        check_int("--count", args.count, 1, 10**6)
    if args.mesh_stiffness is not None:
        check_range("--mesh-stiffness", args.mesh_stiffness, 0.0, 1e13, low_inclusive=False,
                    unit="N/m")
    params = section_from_config("gearbox", load_config(args.config))
    model = assemble(params)
    res = natural_frequencies(model=model, mesh_stiffness=args.mesh_stiffness)
    d = res.to_dict(args.count)
    d.update({"n_dof": model.n_dof, "n_observed": model.n_observed,
              "shaft_models": [params.input_shaft.model, params.output_shaft.model],
              "contact_ratio": model.contact_ratio,
              "pinion_node": model.pinion_node, "wheel_node": model.wheel_node,
              "gear_ratio": model.gear_ratio})
    if args.json:
        common.emit_json(d)
        return 0
    print(f"{model.n_dof} DOF ({model.n_observed} observable), shafts "
          f"{params.input_shaft.model}, mesh stiffness {res.mesh_stiffness:.4g} N/m, "
          f"contact ratio {model.contact_ratio:.4f}")
    for m in d["modes"]:
        print(f"{m['index']:3d}  {m['frequency_hz']:10.2f} Hz  {m['description']}")
    return 0
