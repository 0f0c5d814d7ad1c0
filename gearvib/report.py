"""The main job (``gearvib report``, run by ``make run``): the paper's question end to end.

A chain of small steps filling a :class:`ReportResult` (pvlib ModelChain
style), each resumable because the datasets are:

1. ``datasets``: generate the paper's design (``datasets/paper.toml``,
   ``--quick`` by default) and the wider training design
   (``datasets/wide.toml``) with :func:`gearvib.dataset.generate`;
2. ``oracle``: label every case of both from its stored components and
   read the indicators each case stored at generation time
   (:func:`gearvib.classify.label_dataset`, which also gives the threshold
   sensitivity);
3. ``tables``: Tables 6–8 and the paper's trends from the oracle labels;
4. ``learned``: the blind indicator pipeline and the transparent rules,
   trained on the training design's oracle labels (grouped CV there), then
   applied blind to the paper design's indicators
   (:meth:`gearvib.classify.LabelledDataset.relabel`);
5. ``figures``: the tables beside the paper's, one envelope spectrogram per
   table corner, the indicator evaluation, the base case's drum forces;
6. ``write``: ``report.md``, ``report.html`` and ``report.json``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_choice, check_workers
from gearvib.io import CHANNEL_RE, atomic_path, code_version, plain

#: colours of the labels in the table figure
LABEL_COLOURS = {"M_n": "#9ecae1", "P_i": "#fdae6b", "IDC": "#e6550d", "M_n + IDC": "#fd8d3c",
                 "IDC + P_i": "#a63603", "M_n + P_i": "#c6dbef"}


@dataclass(frozen=True)
class ReportSettings:
    """What the main job runs.

    Attributes
    ----------
    design : str
        The paper's design file (default ``datasets/paper.toml``).
    train_design : str or None
        The wider design the blind classifier is trained on (``None``: the
        blind and rule classifiers are cross-validated on the paper design).
    quick : bool
        Apply the designs' ``[quick]`` overrides (short runs).
    engine : str or None
        DEM engine for every case (a registered engine,
        :func:`gearvib.mill.engines.engine_names`); ``None``: the designs'.
    workers : int
        Local Dask worker processes.
    channel : str
        Channel the tables are made on (paper: node 4, y).
    methods : tuple of str or None
        Separation methods the ``methods`` step judges
        (:data:`gearvib.signals.diagnosis.METHODS` names); ``None``: every
        registered one; ``()``: the step is skipped.
    """

    design: str = "datasets/paper.toml"
    train_design: str | None = "datasets/wide.toml"
    quick: bool = True
    engine: str | None = None
    workers: int = 2
    channel: str = "node4_y"
    methods: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if self.engine is not None:
            from gearvib.mill.engines import engine_names

            check_choice("engine", self.engine, engine_names())
        check_workers(self.workers, "workers")
        if not CHANNEL_RE.match(self.channel):
            raise ParameterError("channel", self.channel, "must be a name like node4_y")
        if self.methods is not None:
            from gearvib.signals.diagnosis import resolve_method

            object.__setattr__(self, "methods", tuple(self.methods))
            for m in self.methods:
                resolve_method(m)


@dataclass
class ReportResult:
    """What the steps filled in."""

    out: Path
    settings: ReportSettings
    generation: dict[str, dict[str, Any]] = field(default_factory=dict)
    oracle: Any = None  # DataFrame: paper cases with oracle labels
    train_oracle: Any = None
    tables: dict[str, Any] = field(default_factory=dict)  # classifier -> {number: TableResult}
    trends: dict[str, list[Any]] = field(default_factory=dict)
    classifiers: dict[str, dict[str, Any]] = field(default_factory=dict)
    figures: dict[str, str] = field(default_factory=dict)
    methods: Any = None  # gearvib.method_benchmark.BenchmarkResult (docs/methods.md)
    sensitivity: list[dict[str, Any]] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    #: "paper" (and "train") -> gearvib.classify.LabelledDataset, oracle-labelled
    labelled: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return plain({
            "settings": asdict(self.settings), "code_version": code_version(),
            "generation": self.generation,
            "tables": {k: {n: t.as_dict() for n, t in v.items()} for k, v in self.tables.items()},
            "trends": {k: [t.as_dict() for t in v] for k, v in self.trends.items()},
            "classifiers": self.classifiers, "figures": self.figures,
            "sensitivity": self.sensitivity, "timings": self.timings,
        }, nan_to_none=True)


def _design(path: str, s: ReportSettings, flag: str) -> Any:
    from gearvib.dataset import load_design
    from gearvib.dataset.design import resolve_design

    try:  # a file, or the name of a packaged design (paper, wide)
        path = str(resolve_design(path))
    except ParameterError as exc:
        raise ParameterError(flag, path, exc.valid) from None
    return load_design(path, quick=s.quick, overrides={"engine": s.engine} if s.engine else None)


def run_report(out: str | Path, settings: ReportSettings | None = None, *,
               progress: bool = True, log: Callable[[str], None] = lambda m: None
               ) -> ReportResult:
    """Run the steps of the module docstring into folder ``out``; return the result."""
    s = ReportSettings() if settings is None else settings
    designs = {"paper": _design(s.design, s, "--design")}
    if s.train_design:
        designs["train"] = _design(s.train_design, s, "--train-design")
    for d in designs.values():
        _check_record_length(d)
    res = ReportResult(out=Path(out), settings=s)
    res.out.mkdir(parents=True, exist_ok=True)
    for step in (_datasets, _oracle, _tables, _sensitivity, _learned, _figures, _methods,
                 _write):
        t0 = time.perf_counter()
        step(res, designs, progress, log)
        res.timings[step.__name__.strip("_")] = time.perf_counter() - t0
    return res


def _check_record_length(design: Any) -> None:
    """Refuse, before any work, a record too short for the oracle's envelope spectrum."""
    from gearvib.classify.records import check_record_lengths

    check_record_lengths(design, tables_only=False)


def _dataset_dir(res: ReportResult, design: Any) -> Path:
    """``OUT/datasets/<name>[-quick]-<design hash>``: an edited design never meets an old one."""
    return res.out / "datasets" / (design.name + ("-quick" if design.quick else "")
                                   + "-" + design.design_hash[:8])


def _datasets(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    from gearvib.dataset import generate

    for role, d in designs.items():
        log(f"{role} design '{d.name}': {len(d.cases)} cases, "
            f"{len(d.operating_points())} DEM runs" + (" (quick)" if d.quick else ""))
        rep = generate(d, _dataset_dir(res, d), workers=res.settings.workers,
                       progress=progress, log=log)
        res.generation[role] = rep
        if rep["n_complete"] == 0:
            raise ParameterError(f"{role} design", d.name,
                                 "produced no complete case: " + json.dumps(rep["failures"]))


def _open(res: ReportResult, designs: dict[str, Any], role: str) -> Any:
    import gearvib.dataset as gds

    return gds.open(_dataset_dir(res, designs[role]))


def _oracle(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    """Oracle labels, indicators, threshold sensitivity (:func:`gearvib.classify.label_dataset`)."""
    from gearvib.classify import label_dataset

    log("oracle labels from the stored components")
    res.labelled["paper"] = label_dataset(_open(res, designs, "paper"),
                                          channel=res.settings.channel, sensitivity=True)
    res.oracle = res.labelled["paper"].oracle
    if "train" in designs:
        res.labelled["train"] = label_dataset(_open(res, designs, "train"),
                                              channel=res.settings.channel)
        res.train_oracle = res.labelled["train"].oracle


def _tables(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    paper = res.labelled["paper"]
    res.tables["oracle"] = paper.tables
    res.trends["oracle"] = paper.trends
    counts = res.oracle["label"].value_counts()
    res.classifiers["oracle"] = {"name": "oracle", "label_counts": counts.to_dict(),
                                 "majority_share": float(counts.iloc[0] / len(res.oracle))}


def _sensitivity(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    """Labels and table cells that change when each oracle threshold moves by ±50 %."""
    log("oracle threshold sensitivity (each threshold x 0.5 and x 1.5)")
    res.sensitivity = res.labelled["paper"].sensitivity.records()


def _learned(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    """Blind and rule classifiers: grouped CV on the paper design, and trained on the wide one.

    The tables of a learned classifier are its labels of the paper design:
    from the model trained on the training design's oracle labels when there
    is one (it never saw the paper design), else its out-of-fold predictions.
    """
    paper, train = res.labelled["paper"], res.labelled.get("train")
    oracle = res.oracle
    for kind in ("blind", "rules"):
        log(f"{kind} classifier: grouped cross-validation on the paper design")
        ld = paper.relabel(kind)
        entry = {**ld.cv.as_dict(), "cv_design": "paper"}
        if train is not None:
            log(f"{kind} classifier: trained on the training design, applied to the paper's")
            ld = paper.relabel(kind, train=train)
            entry["train_design"] = {k: ld.train_cv.as_dict()[k] for k in (
                "grouped_cv_accuracy", "majority_baseline_accuracy", "n_groups")}
        ok = oracle["label"].notna().to_numpy()
        entry["labels_from"] = "train design model" if train is not None else "out-of-fold"
        entry["paper_design_accuracy"] = float(np.mean(
            ld.cases["label"].to_numpy()[ok] == oracle["label"].to_numpy()[ok]))
        res.tables[kind] = ld.tables
        res.trends[kind] = ld.trends
        res.classifiers[kind] = entry


# ---------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------
def _savefig(fig: Any, path: Path) -> None:
    import matplotlib.pyplot as plt

    from gearvib.io import png_metadata

    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png", metadata=png_metadata())
    plt.close(fig)


def _figures(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    import matplotlib

    matplotlib.use("Agg")
    log("figures")
    paper = _open(res, designs, "paper")
    res.figures["tables"] = _plot_tables(res)
    for number, table in res.tables["oracle"].items():
        res.figures[f"corners_{number}"] = _plot_corners(res, paper, number, table)
    res.figures["evaluation"] = _plot_evaluation(res, paper)
    res.figures["mill_forces"] = _plot_mill(res, paper)


def _plot_tables(res: ReportResult) -> str:
    import matplotlib.pyplot as plt

    kinds = [k for k in ("oracle", "blind") if k in res.tables]
    fig, axes = plt.subplots(3, len(kinds) + 1, figsize=(5.2 * (len(kinds) + 1), 9))
    for i, number in enumerate(("6", "7", "8")):
        paper = res.tables["oracle"][number].paper
        grids = [(f"Table {number}, paper", [list(r) for r in paper.cells])]
        grids += [(f"Table {number}, ours ({k})", res.tables[k][number].ours) for k in kinds]
        for j, (title, cells) in enumerate(grids):
            ax = axes[i, j]
            for r, row in enumerate(cells):
                for c, lab in enumerate(row):
                    colour = LABEL_COLOURS.get(lab, "#eeeeee") if lab else "#ffffff"
                    ax.add_patch(plt.Rectangle((c, 3 - r), 1, 1, color=colour, ec="k", lw=0.5))
                    agree = j > 0 and lab == paper.cells[r][c]
                    ax.text(c + 0.5, 3.5 - r, (lab or "empty") + (" ✓" if agree else ""),
                            ha="center", va="center", fontsize=7)
            ax.set_xlim(0, 4)
            ax.set_ylim(0, 4)
            ax.set_xticks(np.arange(4) + 0.5, paper.level_names, fontsize=7)
            ax.set_yticks(np.arange(4) + 0.5, ["45 %", "30 %", "15 %", "0 %"], fontsize=7)
            ax.set_title(title, fontsize=9)
    path = res.out / "tables.png"
    _savefig(fig, path)
    return path.name


def _case_at(oracle: Any, number: str, crack: float, level: float) -> Any:
    from gearvib.classify.tables import PAPER_TABLES, table_cases

    sub = table_cases(oracle, number)
    param = PAPER_TABLES[number].parameter
    sel = sub[np.isclose(sub["crack"], crack) & np.isclose(sub[param], level)]
    return None if sel.empty else sel.sort_values("seed").iloc[0]


def _plot_corners(res: ReportResult, paper_ds: Any, number: str, table: Any) -> str:
    import matplotlib.pyplot as plt

    from gearvib.signals import envelope_stft

    ch = paper_ds.channels.index(res.settings.channel)
    p = table.paper
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for ax, (crack, j) in zip(axes.flat, ((0.0, 0), (0.0, 3), (0.45, 0), (0.45, 3)),
                              strict=True):
        row = _case_at(res.oracle, number, crack, p.levels[j])
        if row is None:
            ax.set_title(f"δ = {crack:.0%}, {p.level_names[j]}: no case")
            continue
        x = paper_ds.components(row["case_id"])["signal"][ch]
        envelope_stft(x, float(row["fs"]), mesh_frequency=float(row["mesh_frequency_hz"])
                      ).plot(ax=ax)
        ax.set_title(f"δ = {crack:.0%}, {p.level_names[j]}: oracle {row['label']} "
                     f"(paper {p.cells[round(crack / 0.15)][j]})", fontsize=9)
    fig.suptitle(f"Table {number} corners: envelope STFT of {res.settings.channel}")
    path = res.out / f"envelope_stft_table{number}.png"
    _savefig(fig, path)
    return path.name


def _plot_evaluation(res: ReportResult, paper_ds: Any) -> str:
    """ROC AUC of each indicator, crack level vs healthy, without and with the mill."""
    import pandas as pd

    from gearvib.signals import INDICATOR_NAMES, evaluate_indicators

    paper = res.labelled["paper"]
    feats = {"no mill": paper.features_of("no_mill"), "mill": paper.features}
    rows, values = [], []
    for r in res.oracle.to_dict("records"):
        for env in ("no mill", "mill"):
            rows.append({"severity": r["crack"], "environment": env, "seed": r["seed"],
                         "rotation_frequency": float(r["rpm"]) / 60.0})
            values.append(feats[env].loc[r["case_id"]])
    table = pd.concat([pd.DataFrame(rows), pd.DataFrame(values).reset_index(drop=True)], axis=1)
    names = [c for c in INDICATOR_NAMES if c in table.columns]  # not the speed column
    ev = evaluate_indicators(table, names, severity="severity", environment="environment")
    path = res.out / "indicator_evaluation.png"
    ev.savefig(path)
    res.classifiers.setdefault("indicator_ranking", ev.ranking.head(8).to_dict("records"))
    return path.name


def _plot_mill(res: ReportResult, paper_ds: Any) -> str:
    import matplotlib.pyplot as plt

    m = paper_ds.complete()
    base = m[np.isclose(m["fill"], 0.3) & np.isclose(m["speed"], 0.6)
             & np.isclose(m["ball_diameter"], 0.05)]
    row = (base if len(base) else m).iloc[0]
    rec = paper_ds.mill_forces(str(row["op_id"]))
    fig, ax = plt.subplots(figsize=(9, 3))
    if rec is not None:
        ax.plot(rec.time, rec.force_x, lw=0.5, label="F_x")
        ax.plot(rec.time, rec.force_y, lw=0.5, label="F_y")
        ax.legend(loc="upper right")
    ax.set(xlabel="time [s]", ylabel="force of the balls on the drum [N]",
           title=f"drum forces, F_r = {row['fill']:g}, N_r = {row['speed']:g} C_s, "
                 f"D_b = {1000 * row['ball_diameter']:g} mm")
    path = res.out / "mill_forces.png"
    _savefig(fig, path)
    return path.name


# ---------------------------------------------------------------------------
# the documents
# ---------------------------------------------------------------------------
def _doc(res: ReportResult) -> Any:
    from gearvib.report_doc import Doc

    s = res.settings
    doc = Doc()
    doc.h(1, "gearvib report: does the crack still show through the balls' impacts?")
    gen = res.generation["paper"]
    doc.p(f"Code version `{code_version()}`. Paper design `{s.design}`"
          + (" with `--quick` (short runs, a fast look)" if s.quick else "")
          + f": {gen['n_complete']}/{gen['n_cases']} cases, channel `{s.channel}`. "
          f"Wall time {sum(res.timings.values()):.0f} s.")
    doc.p("Labels: `M_n` Gaussian mask noise (Gaussian part of the mill's contribution plus "
          "the measurement noise), `P_i` the mill's non-cyclic impulsive noise, `IDC` the "
          "crack's cyclic impulses (docs/classify.md). The oracle labels each case from its "
          "stored exact components (docs/dataset.md); the blind classifier sees only the "
          "signal.")
    doc.h(2, "Tables 6–8, beside the paper's")
    for number, t in res.tables["oracle"].items():
        blind = res.tables.get("blind", {}).get(number)
        doc.h(3, f"Table {number} — {t.paper.title}: {t.agreement}/{t.n_cells} cells agree "
                 "(oracle)" + (f", {blind.agreement}/{blind.n_cells} (blind)" if blind else ""))
        rows = []
        for i, row in enumerate(t.cells):
            cells = []
            for j, c in enumerate(row):
                p = t.paper.cells[i][j]
                mark = "✓" if c.label == p else "✗"
                ours = "empty" if c.label is None else c.label
                if c.n > 1:
                    ours += f" ({c.share:.0%} of {c.n})"
                cells.append(f"{ours} {mark} paper: {p}")
            rows.append([f"{round(100 * (0.15 * i))} %", *cells])
        doc.table(["crack δ", *t.paper.level_names], rows)
        if t.empty:
            doc.p("Empty cells (no complete case): " + ", ".join(t.empty_names()))
    doc.figure(res.figures["tables"], "Tables 6–8: the paper's cells and ours (✓ agrees)")
    doc.h(2, "The paper's trends, on our data (oracle labels)")
    doc.bullets([t.format() for t in res.trends["oracle"]])
    doc.h(2, "How much the oracle's thresholds matter")
    doc.p("Each threshold of the oracle (docs/classify.md §1.4) multiplied by 0.5 and 1.5 in "
          "turn: the labels of the paper design that change, and the cells of Tables 6, 7, 8 "
          "whose majority label changes.")
    doc.table(["threshold", "factor", "labels changed", "of cases", "cells 6", "cells 7",
               "cells 8", "cells in all"],
              [[r["threshold"], r["factor"], r["n_changed_labels"], r["n_cases"],
                r.get("changed_cells_6"), r.get("changed_cells_7"), r.get("changed_cells_8"),
                r["changed_cells"]] for r in res.sensitivity])
    doc.h(2, "Classifiers")
    oc = res.classifiers["oracle"]
    doc.p(f"Oracle label counts: {oc['label_counts']} (majority share "
          f"{oc['majority_share']:.2f}).")
    rows = []
    for kind in ("blind", "rules"):
        c = res.classifiers.get(kind)
        if c:
            t = c.get("train_design", {})
            rows.append([kind, c["grouped_cv_accuracy"], c["majority_baseline_accuracy"],
                         c["n_groups"], t.get("grouped_cv_accuracy"),
                         t.get("majority_baseline_accuracy"), c["paper_design_accuracy"]])
    doc.p("Grouped cross-validation: the folds split the mill runs (`op_id`), so no signal "
          "is judged by a model that saw its mill record. The last column: the labels the "
          "tables of that classifier use (from the model trained on the training design, "
          "which never saw the paper design) against the oracle.")
    doc.table(["classifier", "grouped-CV accuracy, paper design", "majority baseline",
               "CV groups", "grouped-CV accuracy, training design", "its majority baseline",
               "paper-design labels vs oracle"], rows)
    doc.h(2, "Figures")
    for number in ("6", "7", "8"):
        doc.figure(res.figures[f"corners_{number}"],
                   f"Table {number}: envelope STFT at the four corners (δ 0/45 %, first/last "
                   "level)")
    doc.figure(res.figures["evaluation"],
               "Indicator evaluation: ROC AUC of each indicator, crack level vs healthy, "
               "without and with the mill forces (the paper design's operating points pooled)")
    doc.figure(res.figures["mill_forces"], "Drum forces of the base operating point (DEM)")
    if res.methods is not None:
        res.methods.add_to(doc, res.figures.get("methods"))
    from gearvib.study.summary import add_to_report  # the committed study (docs/study.md)

    add_to_report(doc, res.out)
    doc.h(2, "Where our physics disagrees with the paper")
    doc.p("Cells that differ are findings, not bugs: the thresholds of the oracle are "
          "statistical (docs/classify.md) and were never tuned to the paper's tables; the "
          "component magnitudes behind every cell are in the datasets (`gearvib dataset "
          "info`, docs/model.md's evidence table).")
    return doc


def _methods(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    """The separation methods on the paper design and the CWRU records (issue 19)."""
    from gearvib.method_benchmark import report_step

    if res.settings.methods == ():
        log("separation methods: skipped (--methods none)")
        return
    log("separation methods: paper design, CWRU records (gearvib methods --light)")
    res.methods, res.figures["methods"] = report_step(
        _open(res, designs, "paper"), res.out, workers=res.settings.workers,
        methods=res.settings.methods)


def _write(res: ReportResult, designs: dict[str, Any], progress: bool, log) -> None:
    doc = _doc(res)
    with atomic_path(res.out / "report.md") as tmp:
        tmp.write_text(doc.markdown())
    with atomic_path(res.out / "report.html") as tmp:
        tmp.write_text(doc.html("gearvib report"))
    with atomic_path(res.out / "report.json") as tmp:
        tmp.write_text(json.dumps(res.to_dict(), indent=2, default=str))


def format_tables(res: ReportResult, kind: str = "oracle") -> str:
    """Tables 6, 7, 8 as text (what ``make run`` prints)."""
    return "\n\n".join(t.format() for t in res.tables[kind].values())
