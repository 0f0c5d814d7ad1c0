"""Run a study: generate every variant's dataset on Dask (DEM runs shared), label, compare.

Variants are generated on Dask (:func:`gearvib.dataset.generate`) one after the
other into ``OUT/datasets/<id>`` with one stage cache ``OUT/cache``, so a
DEM run (keyed by its scene, run settings, engine and code version) is
computed once and reused by every variant that shares its mill scene;
variants that differ only in labelling settings (sensor, band) share one
dataset. Each variant is then labelled by the oracle (:func:`label_cases`,
the one labelling call of the study) and compared with Tables 6-8
(:mod:`gearvib.study.metrics`).
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from gearvib.errors import ParameterError, check_workers
from gearvib.study import metrics
from gearvib.study.design import StudyDesign, Variant

#: kurtogram depth for the ``band = "kurtogram"`` setting: bands at least fs/2 / 16 wide
#: (625 Hz at 20 kHz, the paper band's 550 Hz width or more: the oracle's guard and its
#: five crack harmonics need a band that wide in a 1 s record)
KURTOGRAM_LEVEL: int = 4

#: crack level of the ROC AUC
AUC_CRACK: float = 0.15


def kurtogram_band(signal: np.ndarray, fs: float, mesh_frequency: float) -> tuple[float, float]:
    """The fast kurtogram's best band of ``signal`` [Hz], at most :data:`KURTOGRAM_LEVEL` deep.

    Parameters
    ----------
    signal : numpy.ndarray
        The record [m/s²].
    fs : float
        Sampling frequency [Hz].
    mesh_frequency : float
        Unused (the band-chooser signature of the oracle) [Hz].

    Returns
    -------
    (float, float)
        Band [Hz], lower edge at least 1 Hz.

    References
    ----------
    .. [1] J. Antoni, "Fast computation of the kurtogram for the detection of transient
       faults", Mech. Syst. Signal Process. 21 (2007) 108-124,
       doi:10.1016/j.ymssp.2005.12.002.

    Examples
    --------
    Bursts of a 3 kHz tone in noise: the band holds 3 kHz.

    >>> fs = 20000.0
    >>> t = np.arange(20_000) / fs
    >>> x = 5 * (np.mod(t, 0.1) < 0.005) * np.sin(2 * np.pi * 3000 * t)
    >>> lo, hi = kurtogram_band(x + np.random.default_rng(0).standard_normal(t.size), fs, 550.0)
    >>> bool(lo <= 3000 <= hi), hi - lo >= 625
    (True, True)
    """
    from gearvib.signals.kurtogram import fast_kurtogram

    lo, hi = fast_kurtogram(np.asarray(signal, dtype=float), fs, nlevel=KURTOGRAM_LEVEL).best_band
    return max(float(lo), 1.0), min(float(hi), fs / 2 * 0.999)


def _band_setting(name: str) -> Any:
    return kurtogram_band if name == "kurtogram" else None


def label_cases(ds: Any, *, channel: str, band: str) -> Any:
    """The study's one labelling call: :func:`gearvib.classify.label_dataset` (oracle).

    Parameters
    ----------
    ds : gearvib.dataset.Dataset
        The variant's dataset.
    channel : str
        Sensor channel (``node4_y`` …).
    band : str
        ``paper`` ([f_m/2, 3 f_m/2]) or ``kurtogram`` (:func:`kurtogram_band` per signal).

    Returns
    -------
    gearvib.classify.LabelledDataset
        ``oracle``: manifest rows with ``label``, ``dominant`` and the oracle's
        statistics; ``features``: the indicators of ``channel`` per case.

    Examples
    --------
    >>> import gearvib.dataset as gds
    >>> label_cases(gds.open("paper-ds"), channel="node4_y", band="paper")  # doctest: +SKIP
    """
    from gearvib.classify import label_dataset

    return label_dataset(ds, channel=channel, band=_band_setting(band))


def band_ratio_db(ds: Any, cases: pd.DataFrame, *, channel: str, band: str) -> pd.Series:
    """10 log10(E_mill / E_crack) [dB] per case, the energies in the variant's envelope band.

    ``E_X = mean |z_X|²`` of the analytic signal of component X in the band
    (:func:`gearvib.signals.envelope.analytic_band`), each component with the
    straight line through its end samples removed (as the oracle does).
    NaN where the crack's energy is zero (δ = 0).

    Parameters
    ----------
    ds : gearvib.dataset.Dataset
    cases : pandas.DataFrame
        Rows with ``case_id``, ``fs``, ``mesh_frequency_hz``.
    channel : str
    band : str
        ``paper`` or ``kurtogram``.

    Returns
    -------
    pandas.Series
        By ``case_id`` [dB].

    Examples
    --------
    >>> band_ratio_db(None, pd.DataFrame(columns=["case_id"]), channel="node4_y",
    ...               band="paper").size
    0
    """
    from gearvib.signals.envelope import analytic_band, resolve_band

    out = {}
    if len(cases) == 0:
        return pd.Series(out, dtype=float)
    ch = list(ds.channels).index(channel)
    for r in cases.to_dict("records"):
        c = ds.components(r["case_id"])
        fs, fm = float(r["fs"]), float(r["mesh_frequency_hz"])
        b = (kurtogram_band(np.asarray(c["signal"])[ch], fs, fm) if band == "kurtogram"
             else resolve_band(fs, None, fm))
        e = {}
        for k in ("mill", "crack"):
            a = np.asarray(c[k], dtype=float)[ch]
            a = a - a[0] - (a[-1] - a[0]) * np.linspace(0.0, 1.0, a.size)
            e[k] = float(np.mean(np.abs(analytic_band(a, fs, b)) ** 2))
        out[r["case_id"]] = (10.0 * math.log10(e["mill"] / e["crack"])
                             if e["crack"] > 0 and e["mill"] > 0 else float("nan"))
    return pd.Series(out, dtype=float)


def ratio_map(cases: pd.DataFrame, ratio: pd.Series) -> dict[str, list[list[float | None]]]:
    """Per table and cell (δ rows × level columns): the mean over seeds of the ratio [dB].

    Parameters
    ----------
    cases : pandas.DataFrame
        Manifest rows (``case_id``, ``tables``, ``crack``, the tables' parameters).
    ratio : pandas.Series
        [dB] by ``case_id`` (:func:`band_ratio_db`).

    Returns
    -------
    dict
        ``{"6": [[dB or None] * 4] * 4, ...}`` (None: δ = 0 or no case).

    Examples
    --------
    >>> m = ratio_map(pd.DataFrame({"case_id": ["a"], "tables": ["6"], "crack": [0.15],
    ...                             "fill": [0.05]}), pd.Series({"a": -12.5}))
    >>> m["6"][1][0], m["6"][0][0]
    (-12.5, None)
    """
    from gearvib.classify.tables import CRACK_LEVELS, PAPER_TABLES, table_cases

    cases = cases.assign(_ratio=cases["case_id"].map(ratio))
    out = {}
    for n, t in PAPER_TABLES.items():
        for col in ("ball_diameter", "fill", "speed"):
            if col not in cases.columns:
                cases = cases.assign(**{col: np.nan})
        sub = table_cases(cases, n)
        grid: list[list[float | None]] = []
        for c in CRACK_LEVELS:
            row: list[float | None] = []
            for lv in t.levels:
                m = (np.isclose(sub["crack"].astype(float), c)
                     & np.isclose(sub[t.parameter].astype(float), lv))
                v = sub.loc[m, "_ratio"].astype(float)
                v = v[np.isfinite(v)]
                row.append(round(float(v.mean()), 2) if len(v) else None)
            grid.append(row)
        out[n] = grid
    return out


def indicator_auc(cases: pd.DataFrame, features: pd.DataFrame) -> dict[str, float | None]:
    """Each indicator's ROC AUC, δ = 15 % against δ = 0, pooled over the variant's cases.

    AUC = P(I_cracked > I_healthy) + ½ P(=) (:func:`gearvib.signals.roc_auc`)
    over every healthy and every δ = 15 % case (all operating points and
    seeds together). 0.5: no separation.

    Parameters
    ----------
    cases : pandas.DataFrame
        Rows with ``case_id`` and ``crack``.
    features : pandas.DataFrame
        Indicators per case (index ``case_id``), as the dataset stores them.

    Returns
    -------
    dict
        Indicator -> AUC [-] (None when undefined).

    Examples
    --------
    >>> c = pd.DataFrame({"case_id": ["a", "b", "c"], "crack": [0.0, 0.15, 0.15]})
    >>> f = pd.DataFrame({"rms": [1.0, 2.0, 3.0]}, index=["a", "b", "c"])
    >>> indicator_auc(c, f)
    {'rms': 1.0}
    """
    from gearvib.signals import roc_auc

    crack = cases["crack"].astype(float).to_numpy()
    ids = cases["case_id"].astype(str).to_numpy()
    h_ids, f_ids = ids[np.isclose(crack, 0.0)], ids[np.isclose(crack, AUC_CRACK)]
    out: dict[str, float | None] = {}
    if not len(h_ids) or not len(f_ids):
        return out
    for name in features.columns:
        h = features.loc[h_ids, name].astype(float).to_numpy()
        f = features.loc[f_ids, name].astype(float).to_numpy()
        h, f = h[np.isfinite(h)], f[np.isfinite(f)]
        out[str(name)] = round(float(roc_auc(h, f)), 4) if h.size and f.size else None
    return out


def _dataset_id(study: StudyDesign, v: Variant) -> str:
    tag = hashlib.sha256((study.name + str(study.quick) + str(study.seeds)
                          + v.dataset_key).encode()).hexdigest()[:10]
    return f"{study.name}{'-quick' if study.quick else ''}-{tag}"


def _trends(cases: pd.DataFrame) -> list[dict[str, Any]]:
    from gearvib.classify.tables import check_trends

    keep = ("key", "statement", "section", "component", "variable", "verdict", "tau", "p_value",
            "levels", "share", "paper_share")
    return [{k: t.as_dict()[k] for k in keep} for t in check_trends(cases)]


def evaluate_variant(ds: Any, v: Variant) -> dict[str, Any]:
    """Label one variant's dataset and compare it with the paper (one entry of ``variants``).

    Parameters
    ----------
    ds : gearvib.dataset.Dataset
    v : Variant

    Returns
    -------
    dict
        ``name``, ``settings``, ``agreement`` ({"6", "7", "8"}: majority and seed
        range of exact agreement), ``agreement_prevailing``, ``agreement_components``,
        ``trends``, ``ratio_db``, ``auc``, ``n_cases``, ``n_labelled``.

    Examples
    --------
    >>> evaluate_variant(None, None)   # doctest: +SKIP
    """
    ch, band = v.labelling["channel"], v.labelling["band"]
    ld = label_cases(ds, channel=ch, band=band)
    lab = ld.oracle.drop(columns=["gears"], errors="ignore")
    ok = lab[lab["label"].notna()].reset_index(drop=True)
    agr = metrics.agreement(ok)
    ratio = band_ratio_db(ds, ok[ok["crack"].astype(float) > 0], channel=ch, band=band)
    return {
        "name": v.name, "settings": {"levels": v.levels, "generation": v.generation,
                                     "labelling": v.labelling, "cost": v.cost},
        "agreement": agr["exact"], "agreement_prevailing": agr["prevailing"],
        "agreement_components": agr["components"], "trends": _trends(ok),
        "ratio_db": ratio_map(ok, ratio), "auc": indicator_auc(ok, ld.features),
        "n_cases": int(len(lab)), "n_labelled": int(len(ok)),
        "label_counts": {str(k): int(n) for k, n in ok["label"].value_counts().items()},
    }


STUDY_ENTRIES = ("cache", "datasets", "study.json")
"""What a study folder holds: the shared DEM cache, one dataset per variant, the result."""


def check_study_folder(root: str | Path) -> Path:
    """Refuse ``--out`` unless it is new, empty or a study folder (nothing else overwritten).

    A study folder holds only :data:`STUDY_ENTRIES`, a ``.lock`` and the hidden
    temporaries of an interrupted write (``.study.json.*``); a study resumes there.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_study_folder(d) == d
    True
    >>> _ = (d / "notes.txt").write_text("mine")
    >>> check_study_folder(d)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid --out = '...': ... (it holds notes.txt)
    """
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise ParameterError("--out", str(root), "must be a folder (it is a file)")
    if root.is_dir():
        other = sorted(p.name for p in root.iterdir()
                       if p.name not in STUDY_ENTRIES and p.name != ".lock"
                       and not p.name.startswith(".study.json."))
        if other:
            raise ParameterError("--out", str(root), "must be a new or empty folder, or a "
                                 "study folder (it holds " + ", ".join(other[:3])
                                 + (", ..." if len(other) > 3 else "") + ")")
    return root


def run_study(study: StudyDesign, out: str | Path, *, workers: int = 1,
              progress: bool = False, log: Callable[[str], None] = lambda m: None
              ) -> dict[str, Any]:
    """Generate, label and compare every variant of ``study`` into ``out``.

    Parameters
    ----------
    study : StudyDesign
        From :func:`gearvib.study.load_study`.
    out : path
        Folder for the datasets and the shared stage cache.
    workers : int
        Dask worker processes.
    progress : bool
        Progress bars on stderr.
    log : callable
        Receives one line per step.

    Returns
    -------
    dict
        ``baseline``, ``variants``, ``calibration``, ``ceiling`` (docs/study.md), and
        ``run`` (what ran: design, seeds, quick, wall times, DEM runs computed and reused,
        variants skipped).

    Examples
    --------
    >>> run_study(None, "out")   # doctest: +SKIP
    """
    from gearvib.dataset import generate
    from gearvib.dataset import open as open_ds
    from gearvib.io import code_version

    workers = check_workers(workers)
    root = Path(out)
    check_study_folder(root)  # read-only: nothing is created yet
    root.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    runnable = [v for v in study.variants if not v.unavailable]
    datasets: dict[str, Any] = {}
    for v in runnable:
        datasets.setdefault(v.dataset_key, (v, study.paper_design(v)))
    gen_stats: dict[str, Any] = {}
    # every DEM run is computed by the first dataset that needs it and read from the
    # shared cache by the others
    for key, (v, design) in datasets.items():
        did = _dataset_id(study, v)
        log(f"generating dataset {did} ({len(design.cases)} cases) for variant {v.name}")
        s = generate(design, root / "datasets" / did, workers=workers, progress=progress,
                     log=log, cache=root / "cache")
        gen_stats[key] = {"dataset": did, **{k: s[k] for k in (
            "n_cases", "n_complete", "n_failed", "mill_runs", "mill_computed",
            "mill_cache_hits", "wall_s")}}
    t_gen = time.perf_counter() - t0
    results = []
    for v in study.variants:
        if v.unavailable:
            results.append({"name": v.name, "settings": {"levels": v.levels}, "agreement": None,
                            "skipped": v.unavailable})
            log(f"variant {v.name} skipped: {v.unavailable}")
            continue
        tv = time.perf_counter()
        ds = open_ds(root / "datasets" / gen_stats[v.dataset_key]["dataset"])
        r = evaluate_variant(ds, v)
        r["label_wall_s"] = round(time.perf_counter() - tv, 2)
        r["dataset"] = gen_stats[v.dataset_key]["dataset"]
        results.append(r)
        log(f"variant {v.name}: exact " + ", ".join(
            f"T{n} {a['majority']}/16" for n, a in r["agreement"].items()))
    return {
        "baseline": metrics.baseline(),
        "variants": results,
        "calibration": metrics.calibration(results),
        "ceiling": metrics.ceiling(),
        "run": {"study": study.name, "design_text": study.text,
                "paper_design_text": study.paper_text, "quick": study.quick,
                "paper_quick": study.paper_quick,
                "seeds": study.seeds, "variants": [v.name for v in study.variants],
                "code_version": code_version(), "workers": workers,
                "generate_wall_s": round(t_gen, 1),
                "wall_s": round(time.perf_counter() - t0, 1),
                "datasets": list(gen_stats.values()),
                "dem_runs_computed": int(sum(s["mill_computed"] for s in gen_stats.values())),
                "dem_runs_reused": int(sum(s["mill_runs"] - s["mill_computed"]
                                           for s in gen_stats.values())),
                "skipped": {v.name: v.unavailable for v in study.variants if v.unavailable}},
    }
