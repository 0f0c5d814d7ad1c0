"""The benchmark the paper asks for: separation methods against ground truth.

Every registered method (:data:`gearvib.signals.diagnosis.METHODS`) is judged three ways,
each time through the one decision of :func:`gearvib.signals.diagnosis.diagnose`:

1. **The paper design** (a dataset of ``gearvib dataset generate``). For every
   method × operating point × crack level δ the *detection statistic* is the
   prominence of the cracked gear's shaft line (order 1 of ``f_cracked`` of
   the case's :class:`gearvib.gearing.GearTrain`) in the method's spectrum
   of the signal alone. Against
   the dataset's ground truth (δ): the ROC AUC healthy (δ = 0) against each δ, with
   its standard error (:func:`gearvib.signals.evaluation.roc_auc_standard_error`);
   the detection rate per δ at the empirical 5 % false-alarm threshold (the
   largest healthy statistic that at most 5 % of the healthy cases exceed); the
   smallest δ detected there (rate ≥ 1/2). The same on the *mill-free* signals
   (``signal − mill`` from the stored components), so that the mill's cost is a
   number. The stated-null decision is reported too (its false-alarm rate on
   the healthy cases, its detection rate per δ).
2. **Real faults under simulated impacts.** The CWRU records (README of
   ``../shared/cwru``: 12 kHz, SKF 6205) cut into segments as long as the
   dataset's records, each plus the gearbox's simulated mill contribution
   (the ``mill`` component of healthy cases at ``channel``, resampled to
   12 kHz by a polyphase filter) scaled to a signal-to-impulse ratio
   ``SIR = 10 log10(P_record / P_mill)`` from +10 to −20 dB. A mixture is
   *right* when the diagnosis names exactly the record's fault (nothing on
   ``normal_0``). The mill records are named by case id, operating point and
   DEM seed. The control: each mill record diagnosed alone at the CWRU
   shaft speed, so that a name on a ``normal_0`` mixture can be traced to a
   line of the mill record itself.
3. **Real measurements alone**: every method on every whole CWRU record; the
   rolling-element and 0.014 in records reported as they come (not tuned for).

A method that fails on a record (raises) is recorded with its error and a
NaN statistic; the others go on.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_workers
from gearvib.fields import documented, param, validate

__all__ = ["CWRU_RECORDS", "BenchmarkResult", "BenchmarkSettings", "SKF6205_ORDERS",
           "check_method_options", "default_cwru_dir", "empirical_threshold", "mix_at_ratio",
           "report_step", "run_benchmark"]

#: the CWRU records: file stem -> (drive-end channel, nominal rpm, fault named by the README)
CWRU_RECORDS: dict[str, tuple[str, float, str | None]] = {
    "normal_0": ("X097_DE_time", 1796.0, None),
    "IR007_0": ("X105_DE_time", 1797.0, "bpfi"),
    "IR021_0": ("X209_DE_time", 1797.0, "bpfi"),
    "OR007@6_0": ("X130_DE_time", 1796.0, "bpfo"),
    "OR014@6_0": ("X197_DE_time", 1796.0, "bpfo"),
    "B007_0": ("X118_DE_time", 1796.0, "bsf"),
}

#: the SKF 6205's lines as orders (README; ``bsf`` is the ball-spall line, 2 × BSF)
SKF6205_ORDERS = {"bpfi": 5.4152, "bpfo": 3.5848, "bsf": 4.714}

#: the records whose fault the literature finds by envelope analysis in a well-chosen band
#: (Smith & Randall 2015); the others are reported, not scored
DIAGNOSABLE = ("IR007_0", "IR021_0", "OR007@6_0")

CWRU_FS = 12000.0


def default_cwru_dir() -> Path | None:
    """``GEARVIB_CWRU``, else ``../shared/cwru`` (or two levels up) from the working folder.

    Returns
    -------
    Path or None
        The folder, or None where no such folder exists.

    Examples
    --------
    >>> p = default_cwru_dir()
    >>> p is None or (p / "README.md").is_file()
    True
    """
    env = os.environ.get("GEARVIB_CWRU")
    if env:
        return Path(env)
    here = Path.cwd()
    for up in (here.parent, here.parent.parent):
        if (up / "shared" / "cwru").is_dir():
            return up / "shared" / "cwru"
    return None


@documented
@dataclass(frozen=True)
class BenchmarkSettings:
    """What :func:`run_benchmark` computes (module docstring).

    Examples
    --------
    >>> BenchmarkSettings().ratios_db
    (10.0, 5.0, 0.0, -5.0, -10.0, -15.0, -20.0)
    """

    _name = "methods"
    channel: str = param("node4_y", unit=None, name="--channel",
                         doc="Channel of the dataset judged (and whose mill component is mixed "
                             "into the CWRU records).")
    false_alarm: float = param(0.01, unit="-", gt=0.0, lt=0.5, name="--false-alarm",
                               doc="False-alarm level of the stated-null decision.")
    empirical_false_alarm: float = param(0.05, unit="-", ge=0.0, lt=0.5,
                                         doc="Largest fraction of healthy cases above the "
                                             "empirical threshold.")
    n_mill: int = param(3, unit="-", integer=True, ge=1, le=100, name="--mill-records",
                        doc="Mill records (healthy cases, spread over the operating points) "
                            "mixed into the CWRU records.")
    n_segments: int = param(2, unit="-", integer=True, ge=1, le=100, name="--segments",
                            doc="Segments of each CWRU record, each as long as a mill record.")
    ratios_db: tuple[float, ...] = param(default_factory=lambda: (10.0, 5.0, 0.0, -5.0, -10.0,
                                                                  -15.0, -20.0),
                                         unit="dB", name="--ratios",
                                         doc="Signal-to-impulse ratios of the mixtures.")
    method_options: tuple[tuple[str, Any], ...] = param(
        default_factory=tuple, unit=None, name="--option",
        doc="Settings given to every method judged, as (key, value) pairs (a mapping is "
            "accepted): the fields of each method's settings record "
            "(gearvib.signals.diagnosis.method_settings); each key must be a setting of "
            "every method judged. Empty: the methods' defaults.")

    @classmethod
    def light(cls, **kw: Any) -> BenchmarkSettings:
        """The profile of ``make run``: 2 mill records, 1 segment, ratios +10, 0, −10, −20 dB.

        Parameters
        ----------
        **kw
            Any field, overriding the profile.

        Returns
        -------
        BenchmarkSettings
            The settings.

        Examples
        --------
        >>> BenchmarkSettings.light().n_mill, BenchmarkSettings.light().ratios_db
        (2, (10.0, 0.0, -10.0, -20.0))
        """
        return cls(**{"n_mill": 2, "n_segments": 1, "ratios_db": (10.0, 0.0, -10.0, -20.0),
                      **kw})

    def __post_init__(self) -> None:
        validate(self)
        r = tuple(float(v) for v in self.ratios_db)
        if not r or not all(math.isfinite(v) and -60 <= v <= 60 for v in r):
            raise ParameterError("--ratios", self.ratios_db,
                                 "must be one or more finite ratios in [-60, 60] dB")
        if len(set(r)) < len(r):
            raise ParameterError("--ratios", self.ratios_db, "must name each ratio once")
        object.__setattr__(self, "ratios_db", r)
        opts = self.method_options
        items = opts.items() if isinstance(opts, Mapping) else opts
        try:
            pairs = tuple(sorted((str(k), v) for k, v in items))
        except (TypeError, ValueError):
            raise ParameterError("--option", opts, "must be (key, value) pairs or a "
                                 "mapping of key -> value") from None
        object.__setattr__(self, "method_options", pairs)


@dataclass
class BenchmarkResult:
    """The three parts of the benchmark, as row lists (JSON-ready).

    Attributes
    ----------
    methods : list of str
        The methods judged.
    paper_cases : list of dict
        One row per method × variant (``signal``, ``mill_free``) × case: the
        statistic [-], the stated-null decision, the case's parameters.
    paper_summary : list of dict
        Per method × variant × δ > 0: ``auc``, ``rate_at_empirical_fa``,
        ``null_detection_rate``; with ``min_delta_detected`` and the
        ``null_false_alarm_rate`` on the healthy cases.
    mixtures : list of dict
        One row per method × record × segment × mill record × ratio.
    mixture_summary : list of dict
        Per method × ratio: the fraction right over the diagnosable fault
        records, and on ``normal_0``.
    alone : list of dict
        One row per method × whole CWRU record: what it detected.
    mill_alone : list of dict
        One row per method × mill record, diagnosed alone at the CWRU shaft
        speed (no bearing record): the control of the mixtures. What a method
        names here is a line of the simulated mill contribution itself inside a
        candidate's window, so the same name on a ``normal_0`` mixture is the
        mill's line, not the bearing's.
    mill_records : list of dict
        The mill records mixed in (case id, operating point, seed).
    settings : dict
        The settings and the dataset.
    timings : dict
        Wall time of each method [s].
    """

    methods: list[str]
    paper_cases: list[dict[str, Any]] = field(default_factory=list)
    paper_summary: list[dict[str, Any]] = field(default_factory=list)
    mixtures: list[dict[str, Any]] = field(default_factory=list)
    mixture_summary: list[dict[str, Any]] = field(default_factory=list)
    alone: list[dict[str, Any]] = field(default_factory=list)
    mill_alone: list[dict[str, Any]] = field(default_factory=list)
    mill_records: list[dict[str, Any]] = field(default_factory=list)
    settings: dict[str, Any] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Everything, JSON-ready (NaN as None)."""
        from gearvib.io import plain

        return plain({"methods": self.methods, "settings": self.settings,
                      "paper_summary": self.paper_summary,
                      "mixture_summary": self.mixture_summary, "alone": self.alone,
                      "mill_alone": self.mill_alone, "mill_records": self.mill_records,
                      "timings": self.timings,
                      "paper_cases": self.paper_cases, "mixtures": self.mixtures},
                     nan_to_none=True)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> BenchmarkResult:
        """The result back from :meth:`to_dict` (a stored ``methods.json``).

        Parameters
        ----------
        d : dict
            As :meth:`to_dict` wrote it.

        Returns
        -------
        BenchmarkResult
            The rows and summaries (None where :meth:`to_dict` wrote NaN).

        Examples
        --------
        >>> r = BenchmarkResult(methods=["envelope"], timings={"envelope": 1.5})
        >>> BenchmarkResult.from_dict(r.to_dict()).timings
        {'envelope': 1.5}
        """
        def nan(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
            keys = ("auc", "auc_se", "rate_at_empirical_fa", "statistic", "faults_right",
                    "null_detection_rate", "null_false_alarm_rate", "empirical_threshold")
            return [{k: (math.nan if k in keys and v is None else v) for k, v in r.items()}
                    for r in rows]

        return cls(methods=list(d["methods"]), paper_cases=nan(d.get("paper_cases", [])),
                   paper_summary=nan(d.get("paper_summary", [])),
                   mixtures=d.get("mixtures", []),
                   mixture_summary=nan(d.get("mixture_summary", [])),
                   alone=d.get("alone", []), mill_alone=d.get("mill_alone", []),
                   mill_records=d.get("mill_records", []),
                   settings=d.get("settings", {}), timings=d.get("timings", {}))

    # ------------------------------------------------------------------ tables

    def paper_table(self) -> tuple[list[str], list[list[Any]]]:
        """Header and rows: per method, AUC per δ and the smallest δ at 5 % FA, with
        the mill and without it."""
        deltas = sorted({r["crack"] for r in self.paper_summary})
        header = ["method"]
        for v in ("signal", "mill_free"):
            tag = "" if v == "signal" else " (mill-free)"
            header += [f"AUC δ={d:g}{tag}" for d in deltas] + [f"min δ at 5 % FA{tag}"]
        rows = []
        for m in self.methods:
            row: list[Any] = [m]
            for v in ("signal", "mill_free"):
                sel = [r for r in self.paper_summary if r["method"] == m and r["variant"] == v]
                by = {r["crack"]: r for r in sel}
                row += [_fmt_auc(by[d]) if d in by else "" for d in deltas]
                md = sel[0]["min_delta_detected"] if sel else None
                row.append("none" if md is None else f"{md:g}")
            rows.append(row)
        return header, rows

    def mixture_table(self) -> tuple[list[str], list[list[Any]]]:
        """Header and rows: per method, the fraction of mixtures right per ratio, on
        ``normal_0``, and what it names on each mill record alone (the control)."""
        ratios = sorted({r["ratio_db"] for r in self.mixture_summary}, reverse=True)
        header = ["method"] + [f"{q:+g} dB" for q in ratios] + ["normal_0 right (all ratios)"]
        if self.mill_alone:
            header.append("mill records alone name")
        rows = []
        for m in self.methods:
            sel = {r["ratio_db"]: r for r in self.mixture_summary if r["method"] == m}
            normal = [r["normal_right"] for r in sel.values() if r["normal_right"] is not None]
            row = ([m] + [_fmt(sel[q]["faults_right"]) if q in sel else "" for q in ratios]
                   + [_fmt(float(np.mean(normal))) if normal else ""])
            if self.mill_alone:
                row.append("; ".join("error" if r.get("error") else
                                     (", ".join(r["detected"]) or "–")
                                     for r in self.mill_alone if r["method"] == m))
            rows.append(row)
        return header, rows

    def alone_table(self) -> tuple[list[str], list[list[Any]]]:
        """Header and rows: per method, what it names on each whole CWRU record."""
        records = list(dict.fromkeys(r["record"] for r in self.alone))
        header = ["method"] + [f"{r} ({CWRU_RECORDS[r][2] or 'healthy'})" for r in records]
        rows = []
        for m in self.methods:
            by = {r["record"]: r for r in self.alone if r["method"] == m}
            cells = []
            for rec in records:
                r = by.get(rec)
                if r is None:
                    cells.append("")
                elif r.get("error"):
                    cells.append("error")
                else:
                    cells.append(", ".join(r["detected"]) or "nothing")
            rows.append([m] + cells)
        return header, rows

    def markdown(self) -> str:
        """The three tables as Markdown."""
        parts = []
        for title, (h, rows) in (("Paper design", self.paper_table()),
                                 ("CWRU records under simulated mill impacts",
                                  self.mixture_table()),
                                 ("CWRU records alone", self.alone_table())):
            if not rows or len(h) < 2:
                continue
            parts.append(f"### {title}\n\n| " + " | ".join(h) + " |\n|"
                         + "---|" * len(h) + "\n"
                         + "\n".join("| " + " | ".join(map(str, r)) + " |" for r in rows))
        return "\n\n".join(parts) + "\n"

    def add_to(self, doc: Any, figure: str | None = None) -> None:
        """Append the benchmark as a section of a :class:`gearvib.report_doc.Doc`.

        Parameters
        ----------
        doc : gearvib.report_doc.Doc
            The report being written.
        figure : str, optional
            File name of the figure written by :meth:`savefig` (relative to the report).
        """
        doc.h(2, "Separation methods: crack against mill, real faults against impacts")
        doc.p("Detection statistic: the prominence of the cracked gear's shaft line in each "
              "method's squared-envelope-type spectrum (gearvib.signals.diagnosis; "
              "docs/methods.md). AUC: healthy against each crack level, operating points "
              "pooled, ± its standard error (Hanley & McNeil 1982: with 12 cases of each "
              "class about 0.12 at AUC 0.5, 0.09 at 0.8); mill-free: the same signals less "
              "their mill component.")
        h, rows = self.paper_table()
        doc.table(h, rows)
        if self.mixtures:
            names = ", ".join(f"`{m['case_id']}` (F_r {m['fill']:g}, N_r {m['speed']:g}, "
                              f"D_b {m['ball_diameter']:g} m, seed {m['seed']})"
                              for m in self.mill_records)
            doc.p("Real CWRU faults (IR007, IR021, OR007) plus the simulated mill "
                  f"contribution at `{self.settings.get('channel')}` resampled to 12 kHz, "
                  f"mill records {names}: fraction of mixtures where the method names "
                  "exactly the record's fault. Last column: what the method names on each "
                  "mill record alone at the CWRU shaft speed (the control: a name there is a "
                  "line of the mill record inside that candidate's window).")
            h, rows = self.mixture_table()
            doc.table(h, rows)
        if self.alone:
            doc.p("Whole CWRU records, no mill: what each method names (BPFI on IR, BPFO "
                  "on OR, nothing on normal_0 expected; B007/OR014 as they come).")
            h, rows = self.alone_table()
            doc.table(h, rows)
        if figure:
            doc.figure(figure, "Separation methods: AUC against crack level with and "
                               "without the mill (left); CWRU faults found against the "
                               "signal-to-impulse ratio (right)")

    # ------------------------------------------------------------------ figure

    def plot(self, fig: Any = None):
        """AUC against δ (solid with mill, dashed mill-free) and the mixtures' rate
        against SIR [dB]."""
        import matplotlib.pyplot as plt

        if fig is None:
            fig = plt.figure(figsize=(11, 4.2), constrained_layout=True)
        a1, a2 = fig.subplots(1, 2)
        for i, m in enumerate(self.methods):
            c = f"C{i % 10}"
            for v, ls in (("signal", "-"), ("mill_free", "--")):
                sel = sorted((r for r in self.paper_summary
                              if r["method"] == m and r["variant"] == v),
                             key=lambda r: r["crack"])
                if sel:
                    a1.plot([r["crack"] for r in sel], [r["auc"] for r in sel], ls, color=c,
                            marker="o", label=m if v == "signal" else None)
            sel = sorted((r for r in self.mixture_summary if r["method"] == m),
                         key=lambda r: r["ratio_db"])
            if sel:
                a2.plot([r["ratio_db"] for r in sel], [r["faults_right"] for r in sel],
                        color=c, marker="o", label=m)
        a1.set_xlabel("crack level δ [-]")
        a1.set_ylabel("ROC AUC, healthy vs δ [-]")
        a1.set_ylim(0.0, 1.05)
        a1.axhline(0.5, color="k", lw=0.5)
        a1.set_title("paper design (solid: signal, dashed: mill-free)")
        a1.legend(fontsize=8)
        a2.set_xlabel("signal-to-impulse ratio [dB]")
        a2.set_ylabel("fraction of mixtures naming the fault [-]")
        a2.set_ylim(-0.05, 1.05)
        a2.invert_xaxis()
        a2.set_title("CWRU faults + simulated mill")
        if self.mixture_summary:
            a2.legend(fontsize=8)
        return fig

    def savefig(self, path: str | os.PathLike[str]) -> Path:
        """Plot and write the figure atomically."""
        from gearvib.signals.plotting import save_figure

        return save_figure(self.plot(), path)


def _fmt_auc(row: dict[str, Any]) -> str:
    """``0.81 ± 0.09``: the AUC and its standard error (a stored result without it: the AUC)."""
    se = row.get("auc_se")
    if se is None or not (isinstance(se, float) and math.isfinite(se)) or not _fmt(row["auc"]):
        return _fmt(row["auc"])
    return f"{row['auc']:.2f} ± {se:.2f}"


def _fmt(v: Any) -> str:
    return "" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.2f}"


def _diagnose(x: np.ndarray, fs: float, fr: float, orders: dict[str, float], method: str,
              s: BenchmarkSettings) -> tuple[Any, str | None, float]:
    from gearvib.signals.diagnosis import diagnose

    t0 = time.perf_counter()
    try:
        d = diagnose(x, fs, shaft_frequency=fr, orders=orders, method=method,
                     false_alarm=s.false_alarm, method_options=dict(s.method_options))
        err = None
    except Exception as exc:  # noqa: BLE001 - a failing method is a result, not a crash
        d, err = None, f"{type(exc).__name__}: {exc}"
    return d, err, time.perf_counter() - t0


def empirical_threshold(healthy: Sequence[float], false_alarm: float) -> float:
    """The smallest healthy value that at most ``false_alarm`` of the healthy values exceed.

    Parameters
    ----------
    healthy : sequence of float
        The statistic on healthy records.
    false_alarm : float
        Largest fraction of them allowed above it [-].

    Returns
    -------
    float
        The threshold (a statistic *above* it is a detection).

    Examples
    --------
    Of 20 healthy values, one may exceed at 5 %: the second largest:

    >>> empirical_threshold(list(range(20)), 0.05)
    18.0
    """
    h = np.sort(np.asarray(healthy, dtype=float))
    h = h[np.isfinite(h)]
    if not h.size:
        return math.nan
    k = int(math.floor(false_alarm * h.size + 1e-9))
    return float(h[h.size - 1 - min(k, h.size - 1)])


def _paper(ds: Any, methods: Sequence[str], s: BenchmarkSettings, res: BenchmarkResult,
           progress: Callable[[float], None] | None) -> None:
    from gearvib.signals.evaluation import roc_auc, roc_auc_standard_error

    done = ds.complete()
    channels = list(ds.channels)
    if s.channel not in channels:
        raise ParameterError("--channel", s.channel, "must be a channel of the dataset: "
                             + ", ".join(channels))
    from gearvib.classify.workflow import gear_train_of

    ic = channels.index(s.channel)
    rows = list(done.itertuples(index=False))
    for n, row in enumerate(rows):
        comp = ds.components(row.case_id)
        x = np.asarray(comp["signal"][ic], dtype=float)
        free = x - np.asarray(comp["mill"][ic], dtype=float)
        # the cracked gear's shaft, from the case's own gear train (order 1 only: a 1 s
        # record does not resolve the mate's shaft 12 % away)
        f_cracked = gear_train_of(row._asdict()).f_cracked
        for m in methods:
            for variant, y in (("signal", x), ("mill_free", free)):
                d, err, wall = _diagnose(y, float(row.fs), f_cracked, {"shaft": 1.0}, m, s)
                res.timings[m] = res.timings.get(m, 0.0) + wall
                line = None if d is None else d.lines["shaft"]
                res.paper_cases.append({
                    "method": m, "variant": variant, "case_id": row.case_id,
                    "op_id": row.op_id, "tables": row.tables, "fill": float(row.fill),
                    "speed": float(row.speed), "ball_diameter": float(row.ball_diameter),
                    "seed": int(row.seed), "crack": float(row.crack),
                    "statistic": math.nan if line is None else line.prominence,
                    "null_detected": None if line is None else bool(line.detected),
                    "band": None if d is None or d.band is None else list(d.band),
                    "error": err, "wall_s": wall})
        if progress:
            progress((n + 1) / max(len(rows), 1))
    for m in methods:
        for variant in ("signal", "mill_free"):
            sel = [r for r in res.paper_cases if r["method"] == m and r["variant"] == variant]
            healthy = [r["statistic"] for r in sel if r["crack"] == 0.0]
            h_ok = [v for v in healthy if math.isfinite(v)]
            thr = empirical_threshold(h_ok, s.empirical_false_alarm)
            null_fa = [r["null_detected"] for r in sel
                       if r["crack"] == 0.0 and r["null_detected"] is not None]
            summary = []
            for delta in sorted({r["crack"] for r in sel if r["crack"] > 0}):
                f = [r["statistic"] for r in sel if r["crack"] == delta]
                f_ok = [v for v in f if math.isfinite(v)]
                nd = [r["null_detected"] for r in sel
                      if r["crack"] == delta and r["null_detected"] is not None]
                auc = roc_auc(h_ok, f_ok) if h_ok and f_ok else math.nan
                se = (roc_auc_standard_error(auc, len(h_ok), len(f_ok)) if math.isfinite(auc)
                      else math.nan)
                rate = float(np.mean(np.asarray(f_ok) > thr)) if f_ok and h_ok else math.nan
                summary.append({"method": m, "variant": variant, "crack": delta, "auc": auc,
                                "auc_se": se,
                                "rate_at_empirical_fa": rate,
                                "empirical_threshold": thr,
                                "null_detection_rate": float(np.mean(nd)) if nd else math.nan,
                                "null_false_alarm_rate": (float(np.mean(null_fa))
                                                          if null_fa else math.nan),
                                "n_healthy": len(h_ok), "n_faulty": len(f_ok)})
            hit = [r["crack"] for r in summary
                   if math.isfinite(r["rate_at_empirical_fa"]) and r["rate_at_empirical_fa"] >= 0.5]
            for r in summary:
                r["min_delta_detected"] = min(hit) if hit else None
            res.paper_summary.extend(summary)


def mix_at_ratio(record: np.ndarray, impulses: np.ndarray, ratio_db: float) -> np.ndarray:
    """``record + g · impulses`` with ``g`` set for a signal-to-impulse ratio [dB].

    ``SIR = 10 log10(var(record) / mean((g · impulses)²))``: the record's power
    about its mean against the added contribution's mean square.

    Parameters
    ----------
    record : ndarray
        The measured record [its unit].
    impulses : ndarray
        The contribution added (same length) [any unit: it is rescaled].
    ratio_db : float
        The signal-to-impulse ratio [dB].

    Returns
    -------
    ndarray
        The mixture [the record's unit].

    Examples
    --------
    >>> import numpy as np
    >>> r = np.array([1.0, -1.0, 1.0, -1.0])      # power 1
    >>> m = np.array([0.0, 2.0, 0.0, 0.0])        # mean square 1
    >>> mix_at_ratio(r, m, -20.0) - r             # 20 dB more: amplitude x 10
    array([ 0., 20.,  0.,  0.])
    """
    record = np.asarray(record, dtype=float)
    impulses = np.asarray(impulses, dtype=float)
    if record.shape != impulses.shape:
        raise ParameterError("impulses", f"shape {impulses.shape}",
                             f"must have the record's shape {record.shape}")
    p_rec = float(np.mean((record - record.mean()) ** 2))
    p_imp = float(np.mean(impulses ** 2))
    g = math.sqrt(p_rec / (p_imp * 10 ** (ratio_db / 10))) if p_imp > 0 else 0.0
    return record + g * impulses


def _resample(x: np.ndarray, fs_from: float, fs_to: float) -> np.ndarray:
    from scipy.signal import resample_poly

    q = Fraction(fs_to / fs_from).limit_denominator(1000)
    return resample_poly(x, q.numerator, q.denominator)


def _mill_records(ds: Any, s: BenchmarkSettings) -> list[tuple[dict[str, Any], np.ndarray]]:
    """The mill component at ``s.channel`` of ``n_mill`` healthy cases, spread over the
    operating points (sorted by table, then fill, speed, ball size), at 12 kHz."""
    done = ds.complete()
    healthy = done[done["crack"] == 0.0].sort_values(
        ["tables", "fill", "speed", "ball_diameter", "seed"])
    if not len(healthy):
        return []
    idx = np.unique(np.linspace(0, len(healthy) - 1, min(s.n_mill, len(healthy))).round()
                    .astype(int))
    ic = list(ds.channels).index(s.channel)
    out = []
    for i in idx:
        row = healthy.iloc[int(i)]
        mill = np.asarray(ds.components(row["case_id"])["mill"][ic], dtype=float)
        meta = {"case_id": row["case_id"], "op_id": row["op_id"], "fill": float(row["fill"]),
                "speed": float(row["speed"]), "ball_diameter": float(row["ball_diameter"]),
                "seed": int(row["seed"]), "noise_seed": int(row.get("noise_seed", -1)),
                "channel": s.channel, "fs_from": float(row["fs"])}
        out.append((meta, _resample(mill, float(row["fs"]), CWRU_FS)))
    return out


def _load_cwru(cwru_dir: Path, name: str) -> np.ndarray:
    from gearvib.io import load_signals

    ch = CWRU_RECORDS[name][0]
    return load_signals(cwru_dir / f"{name}.mat", fs=CWRU_FS, flag="--cwru").channel(
        ch, flag="--cwru")


def _mixtures(ds: Any, cwru_dir: Path, methods: Sequence[str], s: BenchmarkSettings,
              res: BenchmarkResult) -> None:
    mills = _mill_records(ds, s)
    res.mill_records = [m for m, _ in mills]
    if not mills:
        return
    n_seg = min(m.size for _, m in mills)
    rpm0 = CWRU_RECORDS["normal_0"][1]  # the control: each mill record with no bearing
    for meta, mill in mills:
        for m in methods:
            d, err, wall = _diagnose(mill[:n_seg], CWRU_FS, rpm0 / 60.0, SKF6205_ORDERS, m, s)
            res.timings[m] = res.timings.get(m, 0.0) + wall
            res.mill_alone.append({
                "method": m, "mill_case": meta["case_id"],
                "detected": [] if d is None else list(d.detected), "error": err,
                "band": None if d is None or d.band is None else list(d.band),
                "lines": {} if d is None else {k: {"frequency": v.frequency,
                                                   "prominence": v.prominence}
                                               for k, v in d.lines.items()}})
    for name, (_, rpm, fault) in CWRU_RECORDS.items():
        x = _load_cwru(cwru_dir, name)
        for k in range(min(s.n_segments, x.size // n_seg)):
            seg = x[k * n_seg:(k + 1) * n_seg]
            for meta, mill in mills:
                for q in s.ratios_db:
                    y = mix_at_ratio(seg, mill[:n_seg], q)
                    for m in methods:
                        d, err, wall = _diagnose(y, CWRU_FS, rpm / 60.0, SKF6205_ORDERS, m, s)
                        res.timings[m] = res.timings.get(m, 0.0) + wall
                        det = [] if d is None else list(d.detected)
                        res.mixtures.append({
                            "method": m, "record": name, "fault": fault, "segment": k,
                            "segment_start_s": k * n_seg / CWRU_FS, "mill_case": meta["case_id"],
                            "ratio_db": q, "detected": det, "error": err,
                            "right": None if err else det == ([] if fault is None else [fault]),
                            "wall_s": wall})
    for m in methods:
        for q in s.ratios_db:
            sel = [r for r in res.mixtures if r["method"] == m and r["ratio_db"] == q]
            faults = [bool(r["right"]) for r in sel if r["record"] in DIAGNOSABLE]
            normal = [bool(r["right"]) for r in sel if r["record"] == "normal_0"]
            per = {rec: float(np.mean([bool(r["right"]) for r in sel if r["record"] == rec]))
                   for rec in CWRU_RECORDS if any(r["record"] == rec for r in sel)}
            res.mixture_summary.append({
                "method": m, "ratio_db": q,
                "faults_right": float(np.mean(faults)) if faults else math.nan,
                "normal_right": float(np.mean(normal)) if normal else None,
                "per_record": per, "n": len(sel)})


def _alone(cwru_dir: Path, methods: Sequence[str], s: BenchmarkSettings,
           res: BenchmarkResult) -> None:
    for name, (_, rpm, fault) in CWRU_RECORDS.items():
        x = _load_cwru(cwru_dir, name)
        for m in methods:
            d, err, wall = _diagnose(x, CWRU_FS, rpm / 60.0, SKF6205_ORDERS, m, s)
            res.timings[m] = res.timings.get(m, 0.0) + wall
            res.alone.append({
                "method": m, "record": name, "fault": fault,
                "detected": [] if d is None else list(d.detected), "error": err,
                "band": None if d is None or d.band is None else list(d.band),
                "prominence": {} if d is None else {k: v.prominence
                                                    for k, v in d.lines.items()},
                "right": None if err else (list(d.detected) == ([] if fault is None
                                                                  else [fault]))})


def check_method_options(methods: Sequence[str], options: Mapping[str, Any]) -> None:
    """Every method is registered and has every setting of ``options``, each in its range.

    Parameters
    ----------
    methods : sequence of str
        Keys of :data:`gearvib.signals.diagnosis.METHODS`.
    options : mapping
        Settings given to every one of them (``BenchmarkSettings.method_options``).

    Raises
    ------
    gearvib.errors.ParameterError
        An unknown method (named ``method``), or a setting a method lacks or a value out
        of its range (named ``method_options.KEY``).

    Examples
    --------
    >>> check_method_options(["kurtogram", "gini"], {"nlevel": 5})  # both have it: no error
    >>> check_method_options(["kurtogram", "cpw"],
    ...                      {"nlevel": 5})  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    gearvib.errors.ParameterError: invalid method_options.nlevel = 5: is not an option of ...
    """
    from gearvib.signals.diagnosis import method_settings

    for m in methods:
        kind = method_settings(m)  # resolves the name: an unknown method is refused
        if kind is not None:
            kind.from_options(options, m)


def _one_method(args: tuple[Any, ...]) -> BenchmarkResult:
    """A worker's task: the whole benchmark of one method (spawned process)."""
    dataset, cwru_dir, method, settings = args
    return run_benchmark(dataset, cwru_dir=cwru_dir, methods=[method], settings=settings)


def _merge(results: Sequence[BenchmarkResult], methods: list[str]) -> BenchmarkResult:
    out = BenchmarkResult(methods=methods, settings=results[0].settings,
                          mill_records=results[0].mill_records)
    for r in results:
        for name in ("paper_cases", "paper_summary", "mixtures", "mixture_summary", "alone",
                     "mill_alone"):
            getattr(out, name).extend(getattr(r, name))
        out.timings.update(r.timings)
    return out


def run_benchmark(dataset: Any, *, cwru_dir: str | os.PathLike[str] | bool | None = None,
                  methods: Sequence[str] | None = None,
                  settings: BenchmarkSettings | None = None,
                  progress: Callable[[float], None] | None = None,
                  workers: int = 1) -> BenchmarkResult:
    """Judge every method on a dataset's ground truth and on the CWRU records.

    Parameters
    ----------
    dataset : str, Path or gearvib.dataset.Dataset
        A dataset folder of ``gearvib dataset generate`` (or the opened dataset).
    cwru_dir : path or False, optional
        Folder of the CWRU records; None: :func:`default_cwru_dir`; where there
        is none, or False, the two CWRU parts are skipped (``settings["cwru"]``
        says so).
    methods : sequence of str, optional
        Keys of :data:`gearvib.signals.diagnosis.METHODS` (default: all).
    settings : BenchmarkSettings, optional
        Channel, levels, mixtures.
    progress : callable, optional
        Receives the fraction of the paper part done (one worker), or of the
        methods done (several).
    workers : int
        Processes (spawned), one method each at a time; 1: this process.

    Returns
    -------
    BenchmarkResult
        The rows, the summaries, the tables (:meth:`BenchmarkResult.markdown`)
        and the figure (:meth:`BenchmarkResult.savefig`).

    Raises
    ------
    gearvib.errors.ParameterError
        An unknown method, a channel the dataset lacks, a CWRU folder without
        the records — before any work.

    References
    ----------
    Smith & Randall (2015), Mech. Syst. Signal Process. 64–65, 100–131,
    doi:10.1016/j.ymssp.2015.04.021 (the CWRU benchmark).

    Examples
    --------
    >>> run_benchmark("no-such-dataset")  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    gearvib.errors.ParameterError: invalid dataset = 'no-such-dataset': must be a dataset folder
    """
    from gearvib.signals.diagnosis import method_names

    s = BenchmarkSettings() if settings is None else settings
    if isinstance(dataset, (str, os.PathLike)):
        from gearvib.dataset.api import open_dataset

        ds = open_dataset(dataset)
    else:
        ds = dataset
    methods = list(method_names() if methods is None else methods)
    check_method_options(methods, dict(s.method_options))  # before any work
    if s.channel not in ds.channels:
        raise ParameterError("--channel", s.channel, "must be a channel of the dataset: "
                             + ", ".join(ds.channels))
    cw = (None if cwru_dir is False else default_cwru_dir() if cwru_dir is None
          else Path(cwru_dir))
    if cw is not None:
        missing = [n for n in CWRU_RECORDS if not (cw / f"{n}.mat").is_file()]
        if missing and cwru_dir is not None:
            raise ParameterError("--cwru", str(cw), "must be a folder holding the CWRU "
                                 "records " + ", ".join(f"{n}.mat" for n in missing))
        if missing:
            cw = None
    workers = check_workers(workers)
    if workers > 1 and len(methods) > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        target = ds.root if Path(ds.root).is_dir() else ds  # a folder: each worker opens it
        ctx = multiprocessing.get_context("spawn")
        parts = []
        with ProcessPoolExecutor(max_workers=min(workers, len(methods)),
                                 mp_context=ctx) as pool:
            # no CWRU folder (--no-cwru, or none found) is False for the workers: None would
            # send each of them looking for the default folder
            part_cwru = False if cw is None else cw
            for i, r in enumerate(pool.map(_one_method, [(target, part_cwru, m, s)
                                                         for m in methods])):
                parts.append(r)
                if progress:
                    progress((i + 1) / len(methods))
        return _merge(parts, methods)
    res = BenchmarkResult(methods=methods)
    res.settings = {"dataset": str(ds.root), "quick": bool(ds.info.get("quick", False)),
                    "channel": s.channel, "false_alarm": s.false_alarm,
                    "empirical_false_alarm": s.empirical_false_alarm,
                    "ratios_db": list(s.ratios_db), "n_mill": s.n_mill,
                    "n_segments": s.n_segments, "cwru": None if cw is None else str(cw),
                    "method_options": dict(s.method_options)}
    _paper(ds, methods, s, res, progress)
    if cw is not None:
        _mixtures(ds, cw, methods, s, res)
        _alone(cw, methods, s, res)
    return res


def report_step(dataset: Any, out: str | os.PathLike[str], *, workers: int = 1,
                cwru_dir: str | os.PathLike[str] | bool | None = None,
                methods: Sequence[str] | None = None) -> tuple[BenchmarkResult, str]:
    """The benchmark as ``gearvib report`` runs it: the light profile, every method.

    Writes ``OUT/methods.png`` and ``OUT/methods.json``; the report adds the
    tables with :meth:`BenchmarkResult.add_to`.

    Parameters
    ----------
    dataset : path or gearvib.dataset.Dataset
        The paper design's dataset.
    out : path
        The report's folder.
    workers : int
        Processes (one method each).
    cwru_dir : path or False, optional
        The CWRU records (default :func:`default_cwru_dir`; skipped where absent or
        False).
    methods : sequence of str, optional
        Registered method names (default: every one).

    Returns
    -------
    (BenchmarkResult, str)
        The result and the figure's file name (relative to ``out``).

    Examples
    --------
    >>> report_step("no-such-dataset", "out")  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    gearvib.errors.ParameterError: invalid dataset = 'no-such-dataset': must be a dataset folder
    """
    import hashlib
    import json

    from gearvib.io import atomic_path, code_version, provenance
    from gearvib.signals.diagnosis import METHODS

    if isinstance(dataset, (str, os.PathLike)):
        from gearvib.dataset.api import open_dataset

        dataset = open_dataset(dataset)
    settings = BenchmarkSettings.light()
    cw = (None if cwru_dir is False else default_cwru_dir() if cwru_dir is None
          else Path(cwru_dir))
    done = dataset.complete()
    key = hashlib.sha256(json.dumps({
        "cases": sorted(map(str, done["case_id"])),
        "checksums": sorted(map(str, done["checksums"])) if "checksums" in done else None,
        "settings": repr(settings), "methods": METHODS, "code": code_version(),
        "chosen": None if methods is None else list(methods),
        "cwru": None if cw is None else str(cw)}, sort_keys=True, default=str).encode()
    ).hexdigest()
    out = Path(out)
    path = out / "methods.json"
    if path.is_file() and (out / "methods.png").is_file():  # a rerun: the same inputs
        try:
            old = json.loads(path.read_text())
            if old.get("key") == key:
                return BenchmarkResult.from_dict(old), "methods.png"
        except (ValueError, KeyError, TypeError):
            pass
    res = run_benchmark(dataset, cwru_dir=cwru_dir, settings=settings, workers=workers,
                        methods=methods)
    res.savefig(out / "methods.png")
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps({**res.to_dict(), "key": key,
                                   "provenance": provenance(res.settings)},
                                  indent=1, allow_nan=False, default=str))
    return res, "methods.png"
