"""The end-to-end chain and its report (``gearvib report``, run by ``make run``).

mill (DEM) -> drum forces -> gearbox (Newmark) -> signals at nodes 4 and 5
-> indicators and envelope spectrograms -> ``report.md``.

Three gearbox cases share one mill record so that the report answers the
question gearvib exists for — does the crack still show through the balls'
impacts?

* ``cracked_no_mill``: the crack alone (paper §4.2), the gearbox loaded by
  the mill record's mean torque as a constant (so that the cases differ by
  the impacts only, not by the transmitted load);
* ``healthy_mill``: no crack, mill forces (the impulsive environment alone);
* ``cracked_mill``: crack and mill forces (paper §4.3).

Every stage writes its file atomically and records its parameters; a rerun
with the same parameters reuses finished stages (a run resumes where it
stopped), a change of parameters recomputes the stages it affects.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_choice, check_range
from gearvib.io import (
    CHANNEL_RE,
    MillForces,
    SignalSet,
    atomic_path,
    code_version,
    load_mill_forces,
    load_signals,
    plain,
    png_metadata,
)

#: Indicators shown in the report's table (all are in the JSON).
REPORT_INDICATORS = (
    "rms", "crest_factor", "kurtosis", "fm4", "na4", "sideband_index",
    "envelope_snr", "impulse_ratio", "kurtogram_kurtosis",
)
CHANNELS = ("node4_y", "node5_y")
CASES = {
    "cracked_no_mill": {"crack": True, "mill": False},
    "healthy_mill": {"crack": False, "mill": True},
    "cracked_mill": {"crack": True, "mill": True},
}


@dataclass(frozen=True)
class ChainSettings:
    """What the end-to-end chain runs.

    Attributes
    ----------
    fill : float
        Ball filling rate F_r [-] (paper base case 0.30).
    speed : float
        Mill speed N_r as a fraction of the critical speed C_s [-] (0.6).
    ball_diameter : float
        Ball diameter D_b [m] (0.05).
    engine : str
        DEM engine, ``"embedded"`` or ``"yade"``.
    duration : float
        Recorded time of the mill and of the gearbox [s], at least 0.5 s so
        that the envelope spectrum resolves the cracked gear's harmonics.
    rpm : float
        Gearbox input speed [rpm] (paper §4.2: 500).
    fs : float
        Gearbox output sampling frequency [Hz].
    crack : float
        Crack severity δ of the cracked cases [-] (paper Figs. 11, 13: 0.30).
    noise_std : float
        Standard deviation of the Gaussian measurement noise added to every
        channel [m/s²] — the paper's mask noise M_n. The model itself is
        noise-free; without it, ratios such as kurtosis of a residual are
        ratios of round-off. Default 1 m/s², about 12 % of the healthy
        node-4 y RMS at 500 rpm.
    seed : int
        Seed of the mill fill and of the measurement noise.
    channels : tuple of str
        Channels analysed (paper: nodes 4 and 5, y).
    """

    fill: float = 0.30
    speed: float = 0.6
    ball_diameter: float = 0.05
    engine: str = "embedded"
    duration: float = 2.0
    rpm: float = 500.0
    fs: float = 20000.0
    crack: float = 0.30
    noise_std: float = 1.0
    seed: int = 0
    channels: tuple[str, ...] = field(default=CHANNELS)

    def __post_init__(self) -> None:
        check_choice("engine", self.engine, ("embedded", "yade"))
        # the envelope SNR must resolve the cracked gear's 8.3 Hz harmonics: >= 0.5 s
        check_range("duration", self.duration, 0.5, 600.0, unit="s")
        check_range("crack", self.crack, 0.0, 1.0, high_inclusive=False)
        check_range("noise_std", self.noise_std, 0.0, None, unit="m/s^2")


@dataclass
class ChainReport:
    """What the chain produced: paths, summaries and indicator values."""

    out_dir: Path
    settings: ChainSettings
    mill_summary: dict[str, Any]
    gearbox_summary: dict[str, Any]
    indicators: dict[str, dict[str, dict[str, float]]]  # case -> channel -> name -> value
    figures: dict[str, Path]
    reused: list[str]
    wall_seconds: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "out_dir": str(self.out_dir),
            "settings": dataclasses.asdict(self.settings),
            "mill": self.mill_summary,
            "gearbox": self.gearbox_summary,
            "indicators": self.indicators,
            "figures": {k: str(v) for k, v in self.figures.items()},
            "reused_stages": self.reused,
            "wall_seconds": self.wall_seconds,
            "code_version": code_version(),
        }


def _same_parameters(meta: dict[str, Any], parameters: dict[str, Any]) -> bool:
    return json.loads(json.dumps(meta.get("chain", {}))) == json.loads(json.dumps(parameters))


def run_chain(
    out_dir: str | Path,
    settings: ChainSettings | None = None,
    *,
    scene: Any = None,
    gearbox: Any = None,
    mill_settings: Any = None,
    progress: bool = True,
    log: Callable[[str], None] = lambda msg: None,
) -> ChainReport:
    """Run mill -> gearbox -> indicators into ``out_dir`` and write ``report.md``.

    Parameters
    ----------
    out_dir : path
        Folder for every product (created).
    settings : ChainSettings
        Operating point, durations, speeds, seed.
    scene : gearvib.mill.MillScene, optional
        Full mill scene (its operating point is replaced by ``settings``').
    gearbox : gearvib.model.GearboxParams, optional
        Gearbox parameters (default: the paper's).
    mill_settings : gearvib.mill.RunSettings, optional
        Settling, warm-up, time step of the mill run (default ``RunSettings()``);
        its ``duration`` and ``seed`` are replaced by ``settings``'.
    progress : bool
        Progress bars on stderr.
    log : callable
        Receives one line of text per stage.
    """
    from gearvib.mill import MillScene, RunSettings, run_mill
    from gearvib.model import GearboxParams, simulate
    from gearvib.model.simulate import prepare

    s = ChainSettings() if settings is None else settings
    scene = MillScene() if scene is None else scene
    scene = dataclasses.replace(
        scene,
        operating=dataclasses.replace(
            scene.operating, fill=s.fill, speed=s.speed, ball_diameter=s.ball_diameter
        ),
    )
    gearbox = GearboxParams() if gearbox is None else gearbox
    mill_run = dataclasses.replace(RunSettings() if mill_settings is None else mill_settings,
                                   duration=s.duration, seed=s.seed)
    # every gearbox input is checked before the (long) mill runs
    prepare(gearbox, rpm=s.rpm, duration=s.duration, fs=s.fs, crack=s.crack)
    unknown = [c for c in s.channels if not CHANNEL_RE.match(c)]
    if unknown:
        raise ParameterError("channels", unknown, "must be names like node4_y")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    reused: list[str] = []
    figures: dict[str, Path] = {}

    # ---- 1. mill ---------------------------------------------------------
    mill_params = {"scene": dataclasses.asdict(scene), "engine": s.engine,
                   "run": dataclasses.asdict(mill_run)}
    forces_path = out / "forces.npz"
    summary_path = out / "mill_summary.json"
    forces: MillForces | None = None
    mill_summary: dict[str, Any] = {}
    if forces_path.exists() and summary_path.exists():
        cand = load_mill_forces(forces_path)
        if _same_parameters(cand.meta, mill_params):
            forces = cand
            mill_summary = json.loads(summary_path.read_text())
            reused.append("mill")
            log(f"mill: reusing {forces_path}")
    if forces is None:
        log(f"mill: {scene.n_balls} balls, F_r={s.fill:g}, N_r={s.speed:g} C_s, "
            f"D_b={s.ball_diameter:g} m, {s.duration:g} s recorded ({s.engine})")
        bar = _bar(progress, "mill")
        extra = {"log_path": out / "mill.yade.log"} if s.engine == "yade" else {}
        result = run_mill(scene, mill_run, engine=s.engine, progress=bar, **extra)
        _close(bar)
        mf = result.to_forces()
        forces = MillForces(mf.time, mf.force_x, mf.force_y, mf.torque,
                            meta={**mf.meta, "chain": mill_params})
        mill_summary = result.summary()
        for name, plot in (("mill_forces", result.plot_forces),
                           ("mill_load_profile", result.plot_load_profile)):
            figures[name] = _save_plot(plot, out / f"{name}.png")
        forces.save(forces_path)
        with atomic_path(summary_path) as tmp:
            tmp.write_text(json.dumps(_plain(mill_summary), indent=2))

    # ---- 2. gearbox ------------------------------------------------------
    gearbox_summary: dict[str, Any] = {}
    signals: dict[str, SignalSet] = {}
    # Without the record, the gearbox still transmits the mill's mean torque, so
    # that the cases differ by the balls' impacts only, not by the load level.
    mean_torque = abs(float(np.mean(forces.torque)))
    no_mill_gearbox = dataclasses.replace(
        gearbox, loads=dataclasses.replace(gearbox.loads, resistive_torque=mean_torque))
    for case, what in CASES.items():
        crack = s.crack if what["crack"] else 0.0
        gb = gearbox if what["mill"] else no_mill_gearbox
        params = {"gearbox": dataclasses.asdict(gb), "rpm": s.rpm, "fs": s.fs,
                  "duration": s.duration, "crack": crack, "mill": what["mill"],
                  "noise_std": s.noise_std, "seed": s.seed,
                  "mill_meta": mill_params if what["mill"] else None}
        path = out / f"signals_{case}.npz"
        if path.exists():
            cand_s = load_signals(path)
            if _same_parameters(cand_s.meta, params):
                signals[case] = cand_s
                gearbox_summary[case] = cand_s.meta.get("summary", {})
                reused.append(case)
                log(f"gearbox {case}: reusing {path}")
                continue
        log(f"gearbox {case}: δ={crack:g}, mill forces {'on' if what['mill'] else 'off'}")
        resp = simulate(gb, rpm=s.rpm, duration=s.duration, fs=s.fs, crack=crack,
                        mill_forces=forces if what["mill"] else None,
                        noise_std=s.noise_std, seed=s.seed,
                        progress=progress)
        sig = resp.to_signal_set()
        summ = resp.summary(list(s.channels))
        sig = SignalSet(sig.time, sig.fs, sig.channels,
                        meta={**sig.meta, "chain": params, "summary": _plain(summ)})
        sig.save(path)
        signals[case] = sig
        gearbox_summary[case] = summ

    # ---- 3. indicators and pictures -------------------------------------
    from gearvib.signals import envelope_stft, indicators

    teeth_in = gearbox.input_gear.teeth
    teeth_out = gearbox.output_gear.teeth
    cracked = "gear" if gearbox.defects.cracked_gear == "input" else "mate"
    table: dict[str, dict[str, dict[str, float]]] = {}
    fm = s.rpm / 60.0 * teeth_in
    for case, sig in signals.items():
        table[case] = {}
        for ch in s.channels:
            x = sig.channel(ch)
            table[case][ch] = _plain(indicators(x, sig.fs, s.rpm, teeth_in,
                                                teeth_mate=teeth_out, cracked=cracked))
            res = envelope_stft(x, sig.fs, mesh_frequency=fm)
            path = out / f"envelope_stft_{case}_{ch}.png"
            res.savefig(path)
            figures[f"envelope_stft_{case}_{ch}"] = path

    rep = ChainReport(out, s, _plain(mill_summary), _plain(gearbox_summary), table, figures,
                      reused, time.perf_counter() - t0)
    with atomic_path(out / "report.json") as tmp:
        tmp.write_text(json.dumps(_plain(rep.to_dict()), indent=2))
    with atomic_path(out / "report.md") as tmp:
        tmp.write_text(render_markdown(rep))
    return rep


def render_markdown(rep: ChainReport) -> str:
    """The human report: operating point, mill figures, indicator table, pictures."""
    s = rep.settings
    m = rep.mill_summary
    lines = [
        "# gearvib report",
        "",
        f"Code version `{code_version()}`; wall time {rep.wall_seconds:.1f} s"
        + (f" (reused: {', '.join(rep.reused)})" if rep.reused else "") + ".",
        "",
        "## Operating point",
        "",
        f"* mill: F_r = {s.fill:g}, N_r = {s.speed:g} C_s, D_b = {s.ball_diameter * 1e3:g} mm, "
        f"engine `{s.engine}`, seed {s.seed}, {s.duration:g} s recorded",
        f"* gearbox: {s.rpm:g} rpm input, fs = {s.fs:g} Hz, crack δ = {s.crack:g} "
        f"in the cracked cases, Gaussian measurement noise {s.noise_std:g} m/s² (M_n)",
        "",
        "## Mill (DEM)",
        "",
        "| quantity | value |",
        "|---|---|",
    ]
    from gearvib.mill.result import SUMMARY_UNITS as units

    for k, v in m.items():
        if isinstance(v, int | float) and not isinstance(v, bool):
            lines.append(f"| {k} [{units.get(k, '-')}] | {v:.6g} |")
    lines += ["", "![drum forces](mill_forces.png)", "",
              "![load profile](mill_load_profile.png)", "",
              "## Indicators", "",
              "Cases: `cracked_no_mill` (crack alone, §4.2, under the mill's mean torque as a "
              "constant load), `healthy_mill` (balls alone), `cracked_mill` (both, §4.3). "
              "Kurtosis is the plain 4th standardised moment "
              "(3 for Gaussian noise).", ""]
    header = "| case | channel | " + " | ".join(REPORT_INDICATORS) + " |"
    lines += [header, "|" + "---|" * (2 + len(REPORT_INDICATORS))]
    for case, chans in rep.indicators.items():
        for ch, vals in chans.items():
            cells = []
            for name in REPORT_INDICATORS:
                v = vals.get(name)
                cells.append("n/a" if v is None else f"{v:.4g}")
            lines.append(f"| {case} | {ch} | " + " | ".join(cells) + " |")
    lines += ["", "## Envelope spectrograms (STFT of the envelope, paper Figs. 11-13)", ""]
    for name, path in rep.figures.items():
        if name.startswith("envelope_stft_"):
            lines += [f"### {name[len('envelope_stft_'):]}", "", f"![{name}]({path.name})", ""]
    return "\n".join(lines) + "\n"


def _plain(obj: Any) -> Any:
    return plain(obj, nan_to_none=True)


def _bar(enabled: bool, desc: str):
    """A progress callback (fraction done) drawing a tqdm bar on stderr."""
    if not enabled:
        return None
    from gearvib.cli.common import progress

    bar = progress(total=100, desc=desc, unit="%")

    def update(fraction: float) -> None:
        n = int(round(100 * min(max(fraction, 0.0), 1.0)))
        if n > bar.n:
            bar.update(n - bar.n)

    update.bar = bar  # type: ignore[attr-defined]
    return update


def _close(cb: Any) -> None:
    if cb is not None:
        cb.bar.close()


def _save_plot(plot: Callable[..., Any], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = plot()
    fig = ax.figure if hasattr(ax, "figure") else plt.gcf()
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png", metadata=png_metadata())
    plt.close(fig)
    return path
