"""The committed study results carry every key of issue 17 and the design they were run with."""

import json
from pathlib import Path

import pytest

from gearvib.study import metrics

RESULTS = [Path("datasets/unknowns.result.json"), Path("datasets/unknowns.quick.result.json")]


@pytest.mark.parametrize("path", RESULTS, ids=lambda p: p.name)
def test_committed_result_has_every_key(path):
    if not path.is_file():
        pytest.skip(f"{path} not committed")
    r = json.loads(path.read_text())
    assert set(r) == {"baseline", "variants", "calibration", "ceiling", "run"}
    assert set(r["baseline"]) == set(r["ceiling"]) == {"6", "7", "8"}
    # baseline and ceiling are definitions of the paper's tables: recomputed here
    assert r["baseline"] == metrics.baseline() and r["ceiling"] == metrics.ceiling()
    ran = [v for v in r["variants"] if v.get("agreement")]
    assert ran and ran[0]["name"] == "default"
    for v in ran:
        for k in ("name", "settings", "agreement", "agreement_prevailing",
                  "agreement_components", "trends", "ratio_db", "auc"):
            assert k in v, (v["name"], k)
        assert set(v["agreement"]) == {"6", "7", "8"}
        assert all(0 <= a["seed_min"] <= a["majority"] <= 16 or a["seed_min"] <= a["seed_max"]
                   for a in v["agreement"].values())
        assert len(v["trends"]) == 4
    assert [c["fit_table"] for c in r["calibration"]] == ["6", "7", "8"]
    # the exact design it ran with is in the result
    assert "[[variant]]" in r["run"]["design_text"] and r["run"]["code_version"]


def test_a_skipped_variant_run_later_alone_is_named_in_the_summary(tmp_path):
    """The full result skipped a variant; its quick run alone, committed beside it as
    <stem>.quick.<name>.result.json, is read back and stated with its agreement."""
    from gearvib.study.summary import format_result, load_result

    full = json.loads(Path("datasets/unknowns.result.json").read_text())
    (skipped,) = [v for v in full["variants"] if v["name"] == "contact_hertz"]
    assert not skipped.get("agreement")
    path = tmp_path / "unknowns.result.json"
    path.write_text(json.dumps(full))
    assert load_result(path)["later_runs"] == {}  # nothing beside it yet
    later = json.loads(Path("datasets/unknowns.quick.contact_hertz.result.json").read_text())
    (ran,) = later["variants"]
    ag = {t: a["majority"] for t, a in ran["agreement"].items()}
    (tmp_path / "unknowns.quick.contact_hertz.result.json").write_text(json.dumps(later))
    r = load_result(path)
    assert r["later_runs"]["contact_hertz"]["agreement"] == ag
    line = next(ln for ln in format_result(r).splitlines() if ln.startswith("contact_hertz"))
    assert "run later alone, quick" in line
    assert " / ".join(str(ag[t]) for t in "678") + f" ({sum(ag.values())})" in line


def test_a_full_run_alone_is_preferred_to_a_quick_one(tmp_path):
    """With both <stem>.<name>.result.json (every seed) and the quick one beside the full
    result, the summary states the full run, and says so."""
    from gearvib.study.summary import format_result, load_result

    full = json.loads(Path("datasets/unknowns.result.json").read_text())
    path = tmp_path / "unknowns.result.json"
    path.write_text(json.dumps(full))
    quick = json.loads(Path("datasets/unknowns.quick.contact_hertz.result.json").read_text())
    (tmp_path / "unknowns.quick.contact_hertz.result.json").write_text(json.dumps(quick))
    alone = json.loads(json.dumps(quick))
    alone["run"]["seeds"] = [0, 1, 2]
    (ran,) = alone["variants"]
    ran["agreement"] = {t: {**a, "majority": 1} for t, a in ran["agreement"].items()}
    (tmp_path / "unknowns.contact_hertz.result.json").write_text(json.dumps(alone))
    later = load_result(path)["later_runs"]["contact_hertz"]
    assert later["setting"] == "full" and later["seeds"] == [0, 1, 2]
    assert later["agreement"] == {"6": 1, "7": 1, "8": 1}
    line = next(ln for ln in format_result(load_result(path)).splitlines()
                if ln.startswith("contact_hertz"))
    assert "run later alone, full (seeds [0, 1, 2]" in line and "(3)" in line
