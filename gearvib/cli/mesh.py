"""``gearvib mesh``: the mesh stiffness over one revolution of the cracked gear."""

from __future__ import annotations

import argparse
from pathlib import Path

from gearvib.cli import common
from gearvib.errors import check_range

COMMAND = "mesh"
HELP = "mesh stiffness k(θ) over one revolution of the cracked gear (min/max/mean, crack drop)"
DESCRIPTION = """\
Mesh stiffness of the gear pair over one revolution of the cracked gear,
from the configured model (default: potential energy of the tooth geometry)
and crack (default: a geometric root crack). Prints k_min, k_max, k_mean
[N/m] of the healthy mesh over a mesh period, the contact ratio and, with a
crack, the largest relative drop δ it causes and how many mesh periods the
cracked tooth's engagement lasts.

  gearvib mesh --json
  gearvib mesh --crack-depth 0.0035 --plot k.png
  gearvib mesh --crack 0.3 --json          # the depth whose drop is 30 %
"""


#: names the layers below give parameters -> this command's flags (gearvib.cli.main)
FLAGS = {"crack": "--crack", "crack-depth": "--crack-depth", "crack_depth": "--crack-depth",
         **common.GEOMETRY_FLAGS, "model": "--model", "points": "--points"}


def register(p: argparse.ArgumentParser) -> None:
    common.add_gear_geometry(p, "--model")
    p.add_argument("--crack", type=float, default=0.0, metavar="DELTA",
                   help="crack given by its largest stiffness drop δ in [0, 1) instead of "
                        "--crack-depth (default: 0)")
    p.add_argument("--points", type=int, default=256, metavar="N",
                   help="points per mesh period (default: 256)")
    common.add_config(p)
    common.add_json(p)
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="PNG of k over the revolution, the cracked tooth's window marked")


def mesh_report(params, crack: float = 0.0, crack_depth: float | None = None,
                points: int = 256) -> dict:
    """k over one revolution of the cracked gear and its summary (see the module)."""
    import numpy as np

    from gearvib.gearing import GearTrain
    from gearvib.model.assembly import assemble
    from gearvib.model.registry import check_waveforms
    from gearvib.model.simulate import mesh_stiffness_series, resolve_crack

    check_range("crack", crack, 0.0, 1.0, high_inclusive=False)
    delta, depth = resolve_crack(params, crack, crack_depth)
    check_waveforms(params, crack=delta > 0.0)
    model = assemble(params)
    d = params.defects
    rpm = 60.0  # one revolution of the input gear per second; the result is in angle
    gears = GearTrain.from_params(params, rpm)
    z_c = gears.teeth_cracked
    f_c = gears.f_cracked  # [Hz]: revolutions of the cracked gear per second
    n = z_c * points
    # the revolution of the cracked gear, from where its cracked tooth enters
    t = (np.arange(n) + 0.5) / (n * f_c) + d.crack_phase / f_c
    k_h = mesh_stiffness_series(model, t, rpm, 0.0)
    k_c = mesh_stiffness_series(model, t, rpm, delta) if delta > 0.0 else k_h
    one = k_h[:points]
    out = {"model": params.mesh.stiffness_model, "k_min": float(one.min()),
           "k_max": float(one.max()), "k_mean": float(k_h.mean()),
           "contact_ratio": model.contact_ratio, "face_width_m": params.mesh.face_width,
           "bore_diameter_m": params.mesh.bore_diameter, "cracked_gear": d.cracked_gear,
           "teeth_cracked_gear": z_c}
    angle = 360.0 * (np.arange(n) + 0.5) / n
    window = None
    if delta > 0.0:
        drop = (k_h - k_c) / k_h
        hit = drop > 1e-9
        out.update({"crack_model": d.crack_model, "crack_severity": delta,
                    "crack_depth_m": None if not np.isfinite(depth) else depth,
                    "crack_angle_deg": d.crack_angle_deg,
                    "max_drop": float(drop.max()),
                    "crack_duration_mesh_periods": float(hit.sum() / points)})
        window = (float(angle[hit].min()), float(angle[hit].max()))
    return {"summary": out, "angle_deg": angle, "k_healthy": k_h, "k_cracked": k_c,
            "window_deg": window}


def run(args: argparse.Namespace) -> int:
    from gearvib.config import load_config, section_from_config
    from gearvib.errors import check_int

    check_int("points", args.points, 16, 65536)
    if args.plot is not None:
        from gearvib.io import check_output_path

        check_output_path(args.plot, flag="--plot", suffixes=(".png",),
                          inputs=[("--config", args.config)])
    params = common.apply_gear_geometry(section_from_config("gearbox", load_config(args.config)),
                                        args)
    with common.mesh_model_blamed(args, "--model"):
        rep = mesh_report(params, args.crack, args.crack_depth, args.points)
    s = rep["summary"]
    if args.plot is not None:
        _plot(rep, Path(args.plot))
        s["plot"] = args.plot
    if args.json:
        common.emit_json(s)
        return 0
    print(f"{s['model']}: k_min {s['k_min']:.4g}, k_max {s['k_max']:.4g}, "
          f"k_mean {s['k_mean']:.4g} N/m; contact ratio {s['contact_ratio']:.4f}")
    if "max_drop" in s:
        q = s["crack_depth_m"]
        print(f"crack ({s['crack_model']}{'' if q is None else f', q = {q * 1e3:.3f} mm'}): "
              f"largest drop {100 * s['max_drop']:.2f} % over "
              f"{s['crack_duration_mesh_periods']:.3f} mesh periods")
    return 0


def _plot(rep: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gearvib.signals.plotting import save_figure

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(rep["angle_deg"], rep["k_healthy"], lw=0.6, color="0.5", label="healthy")
    if rep["window_deg"] is not None:
        ax.plot(rep["angle_deg"], rep["k_cracked"], lw=0.8, color="C3", label="cracked")
        ax.axvspan(*rep["window_deg"], color="C3", alpha=0.15, label="cracked tooth in mesh")
    ax.set_xlabel("angle of the cracked gear [deg]")
    ax.set_ylabel("mesh stiffness [N/m]")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)  # atomic, with the version in a PNG text chunk
