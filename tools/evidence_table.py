"""The evidence table (issue 9, item 8): which component prevails at nodes 4 and 5.

For each operating point (the base case F_r 0.30, 0.6 C_s, D_b 50 mm and the
corners of Table 1), each mesh/crack model and δ = 0, 15, 30, 45 %, the RMS
[m/s²] and kurtosis [-] at node4_y and node5_y (500 rpm, fs 20 kHz) of

* healthy: run(no crack, no mill), the gearbox loaded by the record's mean
  torque;
* crack: run(crack, no mill) - run(no crack, no mill);
* mill: run(crack, mill) - run(crack, no mill) (for δ = 0: run(mill) - run());
* noise: the chain's Gaussian measurement noise M_n (1 m/s², docs item 28).

The mill forces come from short DEM runs (tools/evidence_forces.py: 0.3 s
settling, 1 s warm-up, 1.1 s recorded; cached in /tmp/gearvib_evidence).

    python tools/evidence_table.py [--points base|all] [--write-docs]

``--write-docs`` replaces the block between the evidence-table markers in
docs/model.md (atomically), naming the commit it was measured at.
"""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE / "tools"))

from evidence_forces import BASE, CORNERS, mill_forces  # noqa: E402

from gearvib.model import GearboxParams, simulate  # noqa: E402
from gearvib.model.params import DefectParams, LoadParams, MeshParams  # noqa: E402
from gearvib.model.registry import WaveformWarning, gear_pair  # noqa: E402

DELTAS = (0.0, 0.15, 0.30, 0.45)
CHANNELS = ("node4_y", "node5_y")
NOISE_STD = 1.0  # m/s², docs/model.md item 28
BEGIN, END = "<!-- evidence-table:begin -->", "<!-- evidence-table:end -->"


def design_relief(load: float) -> float:
    """Long tip relief equal to one pair's largest static deflection at ``load`` [N] -> [m]."""
    pair = gear_pair(GearboxParams())
    s = np.linspace(0.0, pair.contact_ratio, 401)
    return float(load * pair.pair_compliance(s).min())


def models(load: float) -> dict[str, GearboxParams]:
    """The mesh/crack combinations compared (name -> parameters)."""
    sq = dict(stiffness_model="square")
    return {
        "PE + geometric (default)": GearboxParams(),
        "PE + geometric, long tip relief": GearboxParams(
            mesh=MeshParams(tip_relief=design_relief(load))),
        "square N=1 + fourier 66 (consistent)": GearboxParams(
            mesh=MeshParams(**sq, stiffness_harmonics=1),
            defects=DefectParams(crack_model="fourier", fourier_terms=66)),
        "square N=0 + pulse (Eq. 8-10 exact)": GearboxParams(
            mesh=MeshParams(**sq, stiffness_harmonics=0),
            defects=DefectParams(crack_model="pulse")),
        "square N=1 + pulse (old default)": GearboxParams(
            mesh=MeshParams(**sq, stiffness_harmonics=1),
            defects=DefectParams(crack_model="pulse")),
    }


def stats(x: np.ndarray) -> tuple[float, float]:
    """(RMS [m/s²], kurtosis = 4th standardised moment [-]) of a component."""
    rms = float(np.sqrt(np.mean(x**2)))
    xc = x - x.mean()
    v = np.mean(xc**2)
    return rms, float(np.mean(xc**4) / v**2) if v > 0 else float("nan")


def point_rows(point, duration, fs, names=None) -> list[dict]:
    """Rows of one operating point: every model and δ."""
    forces = mill_forces(point)
    torque = abs(float(np.mean(forces.torque)))
    load = torque / gear_pair(GearboxParams()).gear2.base_radius
    rows = []
    for name, p in models(load).items():
        if names is not None and name not in names:
            continue
        p0 = dataclasses.replace(p, loads=LoadParams(resistive_torque=torque))
        def run(params, delta, mill):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", WaveformWarning)
                r = simulate(params, crack=delta, mill_forces=forces if mill else None,
                             duration=duration, fs=fs)
            return {c: r.channel(c) for c in CHANNELS}

        healthy = run(p0, 0.0, False)
        for delta in DELTAS:
            c = healthy if delta == 0.0 else run(p0, delta, False)
            cm = run(p, delta, True)
            row = {"point": point, "model": name, "delta": delta, "torque": torque}
            for ch in CHANNELS:
                row[f"healthy_{ch}"] = stats(healthy[ch])
                row[f"crack_{ch}"] = stats(c[ch] - healthy[ch]) if delta > 0 else (0.0, np.nan)
                row[f"mill_{ch}"] = stats(cm[ch] - c[ch])
            rows.append(row)
    return rows


def fmt(v: tuple[float, float]) -> str:
    rms, k = v
    if rms == 0.0:
        return "–"
    return f"{rms:.3g} / {k:.3g}"


def table(rows: list[dict]) -> str:
    head = ("| F_r, N_r, D_b | model | δ | healthy n4 | crack n4 | mill n4 | healthy n5 | "
            "crack n5 | mill n5 |")
    out = [head, "|" + "---|" * 9]
    for r in rows:
        f, s, d = r["point"]
        cells = [f"{f:.2f}, {s:.1f}, {d * 1000:.0f} mm", r["model"], f"{r['delta']:.2f}"]
        for ch in CHANNELS:
            cells += [fmt(r[f"healthy_{ch}"]), fmt(r[f"crack_{ch}"]), fmt(r[f"mill_{ch}"])]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def commit() -> str:
    try:
        return subprocess.run(["git", "-C", str(HERE), "describe", "--always", "--dirty"],
                              capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return "unknown"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", choices=("base", "all"), default="all")
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--fs", type=float, default=20000.0)
    ap.add_argument("--write-docs", action="store_true")
    a = ap.parse_args()
    rows = point_rows(BASE, a.duration, a.fs)
    corner_rows = []
    if a.points == "all":
        keep = {"PE + geometric (default)", "square N=1 + fourier 66 (consistent)",
                "square N=1 + pulse (old default)"}
        for pt in CORNERS:
            corner_rows += point_rows(pt, a.duration, a.fs, keep)
    n = np.random.default_rng(0).normal(0.0, NOISE_STD, int(a.duration * a.fs))
    noise = stats(n)
    text = "\n".join([
        BEGIN,
        f"Measured at commit `{commit()}` by `python tools/evidence_table.py "
        f"--points {a.points} --write-docs`: 500 rpm, {a.duration:g} s at {a.fs:g} Hz, "
        "crack on the input gear, eccentricity 1 µm; each cell is RMS [m/s²] / kurtosis [-]; "
        "no-mill runs carry the record's mean torque. Mill forces: short DEM runs "
        "(0.3 s settling, 1 s warm-up, 1.1 s recorded, seed 0). Measurement noise M_n "
        f"(Gaussian, σ = {NOISE_STD:g} m/s²): {fmt(noise)} at both nodes.",
        "",
        "**Base case** (F_r 0.30, 0.6 C_s, D_b 50 mm; record mean torque "
        f"{rows[0]['torque']:.0f} N·m):",
        "",
        table(rows),
        "",
    ] + ([
        "**Corners of Table 1** (three of the models):",
        "",
        table(corner_rows),
        "",
    ] if corner_rows else []) + [END])
    print(text)
    if a.write_docs:
        from gearvib.io import atomic_path

        doc = HERE / "docs" / "model.md"
        old = doc.read_text()
        if BEGIN in old and END in old:
            new = old[: old.index(BEGIN)] + text + old[old.index(END) + len(END):]
        else:
            new = old.rstrip("\n") + "\n\n" + text + "\n"
        with atomic_path(doc) as tmp:
            Path(tmp).write_text(new)


if __name__ == "__main__":
    main()
