"""The study's summary from a committed result: text, figures, a report section.

``gearvib report`` (``make run``) reads the committed result of the full study
(``datasets/unknowns.result.json``) — it never reruns the study — and adds its
summary: the agreement per table against each factor, and the mill-to-crack
ratio map. ``python -m gearvib.study.summary RESULT`` prints the text summary.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

#: the committed result of the full study, relative to the repository root
COMMITTED_RESULT = Path("datasets/unknowns.result.json")


def load_result(path: str | Path = COMMITTED_RESULT) -> dict[str, Any] | None:
    """The study result JSON at ``path``, or None when there is none.

    Parameters
    ----------
    path : path
        A ``study.json`` written by ``gearvib study``.

    Returns
    -------
    dict or None

    Examples
    --------
    >>> load_result("no-such-file.json") is None
    True
    """
    p = Path(path)
    if not p.is_file():
        return None
    result = json.loads(p.read_text(encoding="utf-8"))
    result["later_runs"] = later_runs(p, result)
    return result


def later_runs(path: str | Path, result: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Variants the result skipped that were run later on their own.

    ``gearvib study DESIGN --variant NAME --json`` (the full settings: every seed) or
    ``... --quick --variant NAME`` writes a result of one variant; committed beside the
    full result as ``<stem>.<NAME>.result.json`` or ``<stem>.quick.<NAME>.result.json``
    (e.g. ``datasets/unknowns.quick.contact_hertz.result.json``), it is found here so
    that the summary says what became of a skipped variant. A full run is preferred to
    a quick one.

    Parameters
    ----------
    path : path
        The full result's file.
    result : dict
        The full result.

    Returns
    -------
    dict
        Variant name -> ``{"file", "setting", "code_version", "seeds", "agreement"}``
        (``setting`` is ``"full"`` or ``"quick"``; the majority agreement per table).

    Examples
    --------
    >>> later_runs("no-such-file.json", {"variants": []})
    {}
    """
    p = Path(path)
    stem = p.name.removesuffix(".result.json")
    out: dict[str, dict[str, Any]] = {}
    for v in result.get("variants", []):
        if v.get("agreement"):
            continue
        for setting, f in (("full", p.with_name(f"{stem}.{v['name']}.result.json")),
                           ("quick", p.with_name(f"{stem}.quick.{v['name']}.result.json"))):
            if not f.is_file():
                continue
            later = json.loads(f.read_text(encoding="utf-8"))
            ran = [w for w in later.get("variants", []) if w.get("name") == v["name"]
                   and w.get("agreement")]
            if ran:
                out[v["name"]] = {"file": str(f), "setting": setting,
                                  "code_version": later["run"].get("code_version"),
                                  "seeds": later["run"].get("seeds"),
                                  "agreement": {t: a["majority"]
                                                for t, a in ran[0]["agreement"].items()}}
                break
    return out


def skipped_text(result: dict[str, Any], variant: dict[str, Any]) -> str:
    """What the summary says of a skipped variant: why, and a later run alone if there is one.

    Parameters
    ----------
    result : dict
        The full result (with ``later_runs`` from :func:`load_result`).
    variant : dict
        One of its variants, skipped.

    Returns
    -------
    str

    Examples
    --------
    >>> skipped_text({}, {"name": "x", "skipped": "too costly"})
    'skipped: too costly'
    """
    text = "skipped: " + variant.get("skipped", "")
    later = result.get("later_runs", {}).get(variant["name"])
    if later:
        ag = later["agreement"]
        text += (f"; run later alone, {later.get('setting', 'quick')} "
                 f"(seeds {later['seeds']}, "
                 f"{later['code_version']}, {later['file']}): exact "
                 + " / ".join(str(ag[t]) for t in sorted(ag)) + f" ({sum(ag.values())})")
    return text


def format_result(result: dict[str, Any]) -> str:
    """The text summary (one line per variant, baseline, ceiling, calibration).

    Parameters
    ----------
    result : dict
        A study result.

    Returns
    -------
    str

    Examples
    --------
    >>> r = {"baseline": {n: {"exact": {"label": "M_n", "agreement": k},
    ...                       "prevailing": {"agreement": k}} for n, k in zip("678", (6, 9, 11))},
    ...      "ceiling": {n: {"exact": 16, "prevailing": 16} for n in "678"},
    ...      "variants": [], "calibration": []}
    >>> "baseline" in format_result(r)
    True
    """
    base, ceil = result["baseline"], result["ceiling"]
    lines = ["variant                     exact T6/T7/T8 (seed range)      prevailing    "
             "M_n/IDC/P_i presence (sum of 48)"]
    for v in result["variants"]:
        if v.get("agreement") is None:
            lines.append(f"{v['name']:<27} {skipped_text(result, v)}")
            continue
        ex = " ".join(f"{a['majority']:>2}[{a['seed_min']}-{a['seed_max']}]"
                      for a in v["agreement"].values())
        pv = " ".join(f"{a['majority']:>2}" for a in v["agreement_prevailing"].values())
        comp = "/".join(str(sum(c[k] for c in v["agreement_components"].values()))
                        for k in ("M_n", "IDC", "P_i"))
        lines.append(f"{v['name']:<27} {ex:<32} {pv:<13} {comp}")
    lines.append("constant-label baseline     " + " ".join(
        f"{base[n]['exact']['agreement']:>2}" for n in base) + f"  ({base['6']['exact']['label']})"
        + "  prevailing " + " ".join(f"{base[n]['prevailing']['agreement']}" for n in base))
    lines.append("monotone-in-δ ceiling       " + " ".join(f"{ceil[n]['exact']:>2}" for n in ceil)
                 + "  prevailing " + " ".join(f"{ceil[n]['prevailing']}" for n in ceil))
    for c in result["calibration"]:
        lines.append(f"calibrated on Table {c['fit_table']}: {c['chosen']} "
                     f"({c['fit_agreement']}/16); held out "
                     + ", ".join(f"T{k} {v}/16" for k, v in c["held_out"].items())
                     + " (default " + ", ".join(f"T{k} {v}" for k, v in
                                                c["default_held_out"].items()) + ")")
    return "\n".join(lines)


def plot_agreement(result: dict[str, Any], path: str | Path) -> Path:
    """Agreement (exact, majority over seeds) per table for each variant, grouped by factor.

    Parameters
    ----------
    result : dict
        A study result.
    path : path
        PNG to write.

    Returns
    -------
    Path

    Examples
    --------
    >>> plot_agreement(load_result(), "agreement.png")   # doctest: +SKIP
    """
    import matplotlib.pyplot as plt

    vs = [v for v in result["variants"] if v.get("agreement")]
    names = [v["name"] for v in vs]
    fig, axes = plt.subplots(1, 3, figsize=(15, 0.32 * len(names) + 1.8), sharey=True)
    y = np.arange(len(names))
    for ax, n in zip(axes, ("6", "7", "8"), strict=True):
        maj = [v["agreement"][n]["majority"] for v in vs]
        lo = [v["agreement"][n]["seed_min"] for v in vs]
        hi = [v["agreement"][n]["seed_max"] for v in vs]
        prev = [v["agreement_prevailing"][n]["majority"] for v in vs]
        ax.barh(y, maj, color="#4c72b0", label="exact (majority over seeds)")
        # the seed range (each seed's own table); the majority over seeds may lie outside it
        ax.hlines(y, lo, hi, colors="k", lw=1.5, label="seed range")
        ax.plot(prev, y, "o", color="#dd8452", label="prevailing component")
        ax.axvline(result["baseline"][n]["exact"]["agreement"], color="#c44e52", ls="--",
                   label=f"constant {result['baseline'][n]['exact']['label']}")
        ax.axvline(result["ceiling"][n]["exact"], color="#55a868", ls=":",
                   label="monotone ceiling")
        ax.set_xlim(0, 16)
        ax.set_title(f"Table {n}: cells agreeing (of 16)", fontsize=10)
        ax.set_yticks(y, names, fontsize=8)
        ax.invert_yaxis()
    axes[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return _save(fig, path)


def plot_ratio_map(result: dict[str, Any], path: str | Path,
                   variants: tuple[str, ...] = ("default", "torque_mill_mean", "drum_light",
                                                "sensor_node5_y")) -> Path:
    """Mill-to-crack band-energy ratio per cell [dB] for a few variants (rows) and tables.

    Parameters
    ----------
    result : dict
        A study result.
    path : path
        PNG to write.
    variants : tuple of str
        Variant names (those present are drawn).

    Returns
    -------
    Path

    Examples
    --------
    >>> plot_ratio_map(load_result(), "ratio.png")   # doctest: +SKIP
    """
    import matplotlib.pyplot as plt

    from gearvib.classify.tables import PAPER_TABLES

    by = {v["name"]: v for v in result["variants"] if v.get("ratio_db")}
    names = [n for n in variants if n in by] or list(by)[:4]
    fig, axes = plt.subplots(len(names), 3, figsize=(14, 3.0 * len(names) + 0.6), squeeze=False,
                             gridspec_kw={"hspace": 0.45})
    vals = [x for n in names for t in by[n]["ratio_db"].values() for row in t for x in row
            if x is not None]
    lim = max(abs(min(vals, default=-1)), abs(max(vals, default=1)), 1.0)
    im = None
    for i, name in enumerate(names):
        for j, t in enumerate(("6", "7", "8")):
            ax = axes[i, j]
            grid = np.array([[np.nan if x is None else x for x in row]
                             for row in by[name]["ratio_db"][t]])[1:]
            im = ax.imshow(grid, cmap="RdBu_r", vmin=-lim, vmax=lim, aspect="auto")
            for r in range(grid.shape[0]):
                for c in range(grid.shape[1]):
                    if np.isfinite(grid[r, c]):
                        ax.text(c, r, f"{grid[r, c]:.0f}", ha="center", va="center", fontsize=8)
            ax.set_xticks(range(4), [x.split("=")[1] for x in PAPER_TABLES[t].level_names],
                          fontsize=7)
            ax.set_xlabel(PAPER_TABLES[t].level_names[0].split("=")[0], fontsize=7)
            ax.set_yticks(range(3), ["15 %", "30 %", "45 %"], fontsize=7)
            ax.set_title(f"{name}: Table {t}", fontsize=9)
    if im is not None:
        fig.colorbar(im, ax=axes, shrink=0.6, label="10 log10(E_mill / E_crack) [dB]")
    return _save(fig, path)


def _save(fig: Any, path: str | Path) -> Path:
    import matplotlib.pyplot as plt

    from gearvib.io import atomic_path, png_metadata

    p = Path(path)
    with atomic_path(p) as tmp:
        fig.savefig(tmp, dpi=100, format="png", metadata=png_metadata(),
                    bbox_inches="tight")
    plt.close(fig)
    return p


def add_to_report(doc: Any, out: Path, path: str | Path = COMMITTED_RESULT) -> list[str]:
    """A report section on the committed study result; its figures written into ``out``.

    Parameters
    ----------
    doc : gearvib.report_doc.Doc
        The report being written.
    out : Path
        The report folder.
    path : path
        The committed result.

    Returns
    -------
    list of str
        The figure file names written (none when there is no result).

    Examples
    --------
    >>> from gearvib.report_doc import Doc
    >>> add_to_report(Doc(), Path("."), "no-such-file.json")
    []
    """
    result = load_result(path)
    if result is None:
        return []
    run = result.get("run", {})
    doc.h(2, "The paper's unknowns: the committed study (docs/study.md)")
    doc.p(f"From `{path}` (commit `{run.get('code_version')}`, seeds {run.get('seeds')}, "
          f"{len(result['variants'])} variants; rerun with `gearvib study "
          "datasets/unknowns.toml --out DIR`). Cells agreeing with Tables 6/7/8: exact label "
          "(majority over seeds, seed range), prevailing component; beside them the best "
          "constant labelling and the best labelling monotone in δ.")
    rows = []
    for v in result["variants"]:
        if not v.get("agreement"):
            rows.append([v["name"], skipped_text(result, v), "", ""])
            continue
        rows.append([v["name"],
                     " / ".join(f"{a['majority']} [{a['seed_min']}-{a['seed_max']}]"
                                for a in v["agreement"].values()),
                     " / ".join(str(a["majority"]) for a in v["agreement_prevailing"].values()),
                     sum(a["majority"] for a in v["agreement"].values())])
    b, c = result["baseline"], result["ceiling"]
    rows.append([f"constant `{b['6']['exact']['label']}`",
                 " / ".join(str(b[n]["exact"]["agreement"]) for n in b),
                 " / ".join(str(b[n]["prevailing"]["agreement"]) for n in b),
                 sum(b[n]["exact"]["agreement"] for n in b)])
    rows.append(["monotone ceiling", " / ".join(str(c[n]["exact"]) for n in c),
                 " / ".join(str(c[n]["prevailing"]) for n in c), sum(c[n]["exact"] for n in c)])
    doc.table(["variant", "exact T6 / T7 / T8", "prevailing T6 / T7 / T8", "exact, of 48"], rows)
    doc.bullets([f"calibrated on Table {k['fit_table']}: `{k['chosen']}` "
                 f"({k['fit_agreement']}/16); held out "
                 + ", ".join(f"Table {t} {a}/16" for t, a in k["held_out"].items())
                 + " (default: " + ", ".join(f"{a}" for a in k["default_held_out"].values())
                 + ")" + ("; wins out of sample" if k["wins_out_of_sample"] else
                          "; does not beat the default out of sample")
                 for k in result["calibration"]])
    names = ["study_agreement.png", "study_ratio_map.png"]
    plot_agreement(result, out / names[0])
    plot_ratio_map(result, out / names[1])
    doc.figure(names[0], "Agreement per table and variant (bars: exact, majority over seeds; "
                         "whiskers: seed range; dots: prevailing component; dashed: constant "
                         "label; dotted: monotone ceiling)")
    doc.figure(names[1], "Mill-to-crack band-energy ratio per cell [dB] (δ = 15–45 %), node "
                         "and band of each variant")
    return names


def main(argv: list[str] | None = None) -> int:
    """``python -m gearvib.study.summary [RESULT]``: print the text summary."""
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0]) if args else COMMITTED_RESULT
    result = load_result(path)
    if result is None:
        print(f"no study result at {path}", file=sys.stderr)
        return 1
    print(f"study {path} (commit {result.get('run', {}).get('code_version')}):")
    print(format_result(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


def markdown(result: dict[str, Any]) -> str:
    """The result as Markdown tables (docs/study.md §3 is made with it).

    Parameters
    ----------
    result : dict
        A study result.

    Returns
    -------
    str

    Examples
    --------
    >>> markdown(load_result()).startswith("| variant")   # doctest: +SKIP
    True
    """
    out = ["| variant | cost | exact T6 / T7 / T8 [seed range] | exact of 48 | prevailing "
           "T6 / T7 / T8 | M_n / IDC / P_i presence (of 48) | labels |",
           "|---|---|---|---|---|---|---|"]
    for v in result["variants"]:
        if not v.get("agreement"):
            out.append(f"| {v['name']} | — | {skipped_text(result, v)} | | | | |")
            continue
        ex = " / ".join(f"{a['majority']} [{a['seed_min']}–{a['seed_max']}]"
                        for a in v["agreement"].values())
        pv = " / ".join(str(a["majority"]) for a in v["agreement_prevailing"].values())
        comp = " / ".join(str(sum(c[k] for c in v["agreement_components"].values()))
                          for k in ("M_n", "IDC", "P_i"))
        labs = ", ".join(f"{k} {n}" for k, n in v.get("label_counts", {}).items())
        out.append(f"| {v['name']} | {v['settings'].get('cost', '')} | {ex} | "
                   f"{sum(a['majority'] for a in v['agreement'].values())} | {pv} | {comp} | "
                   f"{labs} |")
    b, c = result["baseline"], result["ceiling"]
    out.append(f"| constant `{b['6']['exact']['label']}` (baseline) | — | "
               + " / ".join(str(b[n]["exact"]["agreement"]) for n in b) + " | "
               + str(sum(b[n]["exact"]["agreement"] for n in b)) + " | "
               + " / ".join(str(b[n]["prevailing"]["agreement"]) for n in b) + " | "
               + " / ".join(str(sum(b[n]["components"][k]["agreement"] for n in b))
                            for k in ("M_n", "IDC", "P_i")) + " | |")
    out.append("| monotone ceiling | — | " + " / ".join(str(c[n]["exact"]) for n in c) + " | "
               + str(sum(c[n]["exact"] for n in c)) + " | "
               + " / ".join(str(c[n]["prevailing"]) for n in c) + " | "
               + " / ".join(str(sum(c[n]["components"][k] for n in c))
                            for k in ("M_n", "IDC", "P_i")) + " | |")
    out += ["", "| fitted on | chosen | its agreement there | held out | the default held out "
                "| beats the default out of sample |", "|---|---|---|---|---|---|"]
    for k in result["calibration"]:
        out.append(f"| Table {k['fit_table']} | `{k['chosen']}` | {k['fit_agreement']}/16 | "
                   + ", ".join(f"T{t} {a}/16" for t, a in k["held_out"].items()) + " | "
                   + ", ".join(f"T{t} {a}/16" for t, a in k["default_held_out"].items())
                   + f" | {'yes' if k['wins_out_of_sample'] else 'no'} |")
    out += ["", "| variant | §4.1.2 P_i grows with F_r | §4.1.3 P_i falls towards C_s | "
                "§4.1.4 small balls favour M_n | IDC at high δ | median AUC (δ 15 %) | best "
                "indicator AUC |", "|---|---|---|---|---|---|---|"]
    for v in result["variants"]:
        if not v.get("agreement"):
            continue
        tr = {t["key"]: t for t in v["trends"]}
        cells = [f"{tr[k]['verdict']}" + (f" (τ {tr[k]['tau']:.2f})"
                                          if tr[k].get("tau") is not None
                                          and tr[k]["tau"] == tr[k]["tau"] else "")
                 for k in ("fill_impulsive", "speed_impulsive", "balls_mask", "defect_severity")]
        auc = {k: x for k, x in v["auc"].items() if x is not None}
        med = float(np.median(list(auc.values()))) if auc else float("nan")
        best = max(auc, key=lambda k: abs(auc[k] - 0.5)) if auc else ""
        out.append(f"| {v['name']} | " + " | ".join(cells) + f" | {med:.2f} | "
                   + (f"{best} {auc[best]:.2f}" if best else "") + " |")
    return "\n".join(out)
