"""Impulsive statistics of the drum force: embedded engine against Yade (issue 9, item 7).

Reads ``tests/mill/data/impulse_stats.json``, written by
``tools/impulse_stats.py`` (both engines, same scene, packing, dt and
output_rate, several seeds per ball size; docs/yade.md, "Impulsive character of
the drum force"). Yade is the reference; it is not needed to run this test.

Criterion per ball size D_b and figure (kurtosis and peak/σ of F_x, F_y, |F|,
4σ-excursion rate): the seed means agree within 15 %, **or** — the measured
reason documented in docs/yade.md — their difference is within the sampling
error of the seed means: ``|Δ| ≤ Z · sqrt(s_e²/n + s_y²/n)`` (s the standard
deviation over the n seeds). Kurtosis and peaks are 4th-order / extreme-value
statistics of a record holding only a few impacts per second at large D_b, and
one seed differs from the next by up to a factor 1.8 (measured), so at a few
seeds the 15 % is below the resolution of the ensemble; where the engines
really differed (a difference beyond Z standard errors) the test fails; the
cells where they do (:data:`OPEN`, the 4σ-excursion rate) are strict expected
failures naming the open item of docs/yade.md.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).with_name("data") / "impulse_stats.json"
REL = 0.15  # the acceptance tolerance on seed means
Z = 2.5  # standard errors of the difference of two seed means
#: (D_b [m], figure) where Yade's seed mean is beyond 15 % *and* beyond Z standard
#: errors: the open difference of docs/yade.md ("Impulsive character", item 3:
#: Yade's force has 1.2-2.2x more 4-sigma excursions; reason not found). Strict:
#: should new data make one agree, the test fails and the docs must be updated.
OPEN = {(0.05, "excursion_rate_mag"), (0.12, "excursion_rate_x"), (0.12, "excursion_rate_mag")}
FIGURES = ("kurtosis_x", "kurtosis_y", "kurtosis_mag", "peak_sigma_x", "peak_sigma_y",
           "peak_sigma_mag", "excursion_rate_x", "excursion_rate_y", "excursion_rate_mag")


def _doc() -> dict:
    return json.loads(DATA.read_text())


def _sizes() -> list[float]:
    return sorted({r["ball_diameter"] for r in _doc()["runs"]})


def _paired(d_b: float) -> dict[str, list[dict]]:
    runs = [r for r in _doc()["runs"] if r["ball_diameter"] == d_b]
    seeds = sorted({r["seed"] for r in runs if r["engine"] == "yade"}
                   & {r["seed"] for r in runs if r["engine"] == "embedded"})
    return {e: sorted((r for r in runs if r["engine"] == e and r["seed"] in seeds),
                      key=lambda r: r["seed"]) for e in ("embedded", "yade")}


def test_provenance_and_same_sampling():
    doc = _doc()
    assert doc["yade_version"].startswith("20")
    assert doc["commands"] and all(c.startswith("python tools/impulse_stats.py")
                                   for c in doc["commands"])
    assert set(_sizes()) >= {0.05, 0.09, 0.12}
    for d in _sizes():
        p = _paired(d)
        assert len(p["embedded"]) == len(p["yade"]) >= 1
        for a, b in zip(p["embedded"], p["yade"], strict=True):
            assert a["seed"] == b["seed"]
            assert a["n_balls"] == b["n_balls"]
            assert a["dt"] == b["dt"]
            assert a["output_rate"] == b["output_rate"] == doc["settings"]["output_rate"]
            assert b["yade_version"] == doc["yade_version"]


def _cases() -> list:
    out = []
    for d in _sizes():
        for f in FIGURES:
            marks = ([pytest.mark.xfail(strict=True, reason="open: docs/yade.md, Impulsive "
                                        "character, item 3")] if (d, f) in OPEN else [])
            out.append(pytest.param(d, f, marks=marks, id=f"{d * 1000:.0f}mm-{f}"))
    return out


@pytest.mark.parametrize(("d_b", "figure"), _cases())
def test_seed_means_agree_or_differ_by_sampling_error_only(d_b, figure):
    p = _paired(d_b)
    e = np.array([r[figure] for r in p["embedded"]])
    y = np.array([r[figure] for r in p["yade"]])
    n = e.size
    me, my = float(e.mean()), float(y.mean())
    msg = (f"D_b = {d_b * 1000:.0f} mm, {figure}, {n} seeds: embedded {me:.3g} "
           f"(per seed {np.round(e, 2).tolist()}), Yade {my:.3g} ({np.round(y, 2).tolist()})")
    if abs(me - my) <= REL * abs(my):
        return
    assert n >= 3, msg + ": outside 15 % with too few seeds to measure the sampling error"
    se = math.sqrt(e.var(ddof=1) / n + y.var(ddof=1) / n)
    assert abs(me - my) <= Z * se, msg + f": beyond {Z} standard errors ({se:.3g})"
