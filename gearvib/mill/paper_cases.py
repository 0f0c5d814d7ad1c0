"""The paper's mill cases (Figures 7-10) run by the embedded engine, for docs/mill.md.

``python -m gearvib.mill.paper_cases [--out docs/figures] [--duration S]`` runs
every operating point of Figures 7-10 on the full drum (D = 0.8 m, L = 0.4 m),
prints one Markdown table of H_f, CAF, power and angles beside the paper's
values, and writes load-profile and force pictures ``mill_*.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

#: (figure, F_r, N_r [C_s], D_b [m], paper H_f [m] or None, paper CAF [N] or None)
CASES = (
    ("7a", 0.15, 0.3, 0.05, None, 496.5),
    ("7b", 0.25, 0.3, 0.05, None, 1772.5),
    ("7c", 0.35, 0.3, 0.05, None, 5145.8),
    ("8-1", 0.05, 0.6, 0.05, None, None),
    ("8-2", 0.15, 0.6, 0.05, 0.6262, None),
    ("8-3", 0.25, 0.6, 0.05, None, None),
    ("8-4", 0.35, 0.6, 0.05, 0.8943, None),
    ("9-1", 0.30, 0.3, 0.05, None, None),
    ("9-2", 0.30, 0.6, 0.05, 0.6366, None),
    ("9-3", 0.30, 0.7, 0.05, None, None),
    ("9-4", 0.30, 0.9, 0.05, 0.7351, None),
    ("10-1", 0.30, 0.3, 0.03, None, None),
    ("10-2", 0.30, 0.3, 0.06, 0.6911, None),
    ("10-3", 0.30, 0.3, 0.09, None, None),
    ("10-4", 0.30, 0.3, 0.12, 0.5966, None),
    # Figure 10's text says "the same rotational speed" as Figure 9: also at 0.6 C_s
    ("10-2@0.6", 0.30, 0.6, 0.06, 0.6911, None),
    ("10-4@0.6", 0.30, 0.6, 0.12, 0.5966, None),
)


def main(argv: list[str] | None = None) -> int:
    """Run the paper's mill cases (:data:`CASES`), print the table, write the pictures.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``--out`` folder, ``--duration`` recorded
        time [s], ...); default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status (0).

    Examples
    --------
    The full run takes minutes (17 DEM runs); its options:

    >>> try:
    ...     main(["--help"])
    ... except SystemExit as exc:
    ...     print("exit", exc.code)
    usage: ...
    --duration DURATION  recorded time [s]
    ...
    exit 0
    """
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="docs/figures", help="folder of the pictures")
    ap.add_argument("--duration", type=float, default=2.0, help="recorded time [s]")
    ap.add_argument("--only", default="", help="comma-separated case ids")
    args = ap.parse_args(argv)  # before the heavy imports: --help stays fast

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from gearvib.mill import MillScene, OperatingPoint, RunSettings, run_mill
    from gearvib.mill.power import bond_power, morrell_power

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    only = {c for c in args.only.split(",") if c}
    rows = []
    print("| case | F_r | N_r/C_s | D_b [mm] | N | H_f [m] | paper H_f [m] | p95 drop [m] | "
          "CAF [N] | paper CAF [N] | mean abs F [N] | weight [N] | power [W] | C-model [W] | "
          "Bond [W] | toe [deg] | shoulder [deg] |")
    print("|---" * 17 + "|")
    for case, fr, sp, db, hf, caf in CASES:
        if only and case not in only:
            continue
        scene = MillScene(operating=OperatingPoint(fr, sp, db))
        r = run_mill(scene, RunSettings(duration=args.duration, settle_time=0.5, warmup=1.5,
                                        seed=0, snapshot_interval=0.02))
        s = r.summary()
        p95 = float(np.percentile(r.flight_drops, 95)) if r.flight_drops.size else 0.0
        bond = bond_power(0.8, fr, sp, r.n_balls * scene.ball_mass)
        cmod = morrell_power(scene.drum.diameter, scene.drum.length, fr, scene.omega,
                             scene.material.density * scene.packing_fraction).power
        row = dict(case=case, fill=fr, speed=sp, d_b=db, n=r.n_balls, hf=s["drop_height"],
                   paper_hf=hf, p95=p95, caf=s["caf"], paper_caf=caf, fmean=s["force_mean"],
                   weight=s["charge_weight"], power=s["power"], c_model=cmod, bond=bond,
                   toe=s["toe_angle"], shoulder=s["shoulder_angle"], wall=s["wall_seconds"])
        rows.append(row)

        def f(v, fmt):
            return "–" if v is None else format(v, fmt)

        print(f"| {case} | {fr:.2f} | {sp:.1f} | {db * 1e3:.0f} | {r.n_balls} | "
              f"{row['hf']:.3f} | {f(hf, '.4f')} | {p95:.3f} | {row['caf']:.0f} | "
              f"{f(caf, '.1f')} | {row['fmean']:.0f} | {row['weight']:.0f} | "
              f"{row['power']:.0f} | {cmod:.0f} | {bond:.0f} | {row['toe']:.0f} | "
              f"{row['shoulder']:.0f} |",
              flush=True)
        ax = r.plot_load_profile(index=-1)
        ax.set_title(f"Fig. {case}: F_r={fr:g}, {sp:g} C_s, D_b={db * 1e3:g} mm, "
                     f"H_f={row['hf']:.2f} m", fontsize=9)
        _save_png(ax.figure, out / f"mill_profile_{case}.png")
        plt.close(ax.figure)
        if case.startswith("7"):
            ax = r.plot_forces()
            ax.set_xlim(0, min(1.0, args.duration))
            ax.set_title(f"Fig. {case}: F_r={fr:g}, 0.3 C_s, 50 mm", fontsize=9)
            _save_png(ax.figure, out / f"mill_forces_{case}.png")
            plt.close(ax.figure)
    if not only:  # the whole table only
        (out / "mill_paper_cases.json").write_text(json.dumps(rows, indent=1))
    return 0


def _save_png(fig, path: Path) -> None:
    """Write ``fig`` atomically as PNG with the gearvib version in its text chunk."""
    from gearvib.io import atomic_path, png_metadata

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png", metadata=png_metadata())


if __name__ == "__main__":
    sys.exit(main())
