"""``gearvib tables``: JSON schema, empty cells reported (not an error), bad input exit 2."""

import json

import pytest

from gearvib.classify.blind import load_model
from gearvib.cli import main
from gearvib.cli import tables as cli_tables

from .synth import FakeDataset

DROPPED = ["T6-fill=0.35-s0-crack=0.45", "T8-ball_diameter=0.03-s0-crack=0"]
FAILED = ["T7-speed=0.9-s0-crack=0.3"]


@pytest.fixture()
def fake(monkeypatch, tmp_path):
    ds = FakeDataset(seeds=(0,), drop=DROPPED, failed=FAILED)
    monkeypatch.setattr(cli_tables, "open_dataset", lambda path: ds)
    return tmp_path


def test_json_schema_and_empty_cells(fake, capsys):
    rc = main(["tables", str(fake), "--json"])
    out = capsys.readouterr().out
    assert rc == 0 and out.count("\n") == 1
    obj = json.loads(out)
    assert set(obj["tables"]) == {"6", "7", "8"}
    for t in obj["tables"].values():
        assert len(t["ours"]) == 4 and all(len(r) == 4 for r in t["ours"])
        assert len(t["paper"]) == 4
        k, n = t["agreement"].split("/")
        assert n == "16" and 0 <= int(k) <= 16
    assert obj["tables"]["6"]["ours"][3][3] is None
    assert obj["tables"]["6"]["empty"] == ["δ=45% × F_r=35%"]
    assert obj["tables"]["8"]["empty"] == ["δ=0% × D_b=30mm"]
    assert obj["tables"]["7"]["empty"] == ["δ=30% × N_r=0.9C_s"]
    assert obj["missing_cases"] == FAILED
    assert [t["key"] for t in obj["trends"]] == ["fill_impulsive", "speed_impulsive",
                                                 "balls_mask", "defect_severity"]
    assert set(obj["classifier"]) >= {"name", "grouped_cv_accuracy",
                                      "majority_baseline_accuracy"}
    assert obj["classifier"]["name"] == "oracle"


def test_text_names_the_empty_cells(fake, capsys):
    assert main(["tables", str(fake)]) == 0
    out = capsys.readouterr().out
    for n in ("Table 6", "Table 7", "Table 8"):
        assert n in out
    assert "empty cells (no complete case): δ=45% × F_r=35%" in out
    assert "not complete" in out and FAILED[0] in out


def test_blind_reports_grouped_cv_and_baseline_and_saves(fake, capsys):
    out_file = fake / "t.json"
    model = fake / "m.joblib"
    rc = main(["tables", str(fake), "--classifier", "blind", "--json", "--out", str(out_file),
               "--save-model", str(model), "--splits", "3"])
    obj = json.loads(capsys.readouterr().out)
    assert rc == 0
    c = obj["classifier"]
    assert c["name"] == "blind" and c["n_splits"] == 3
    assert 0 <= c["grouped_cv_accuracy"] <= 1 and 0 <= c["majority_baseline_accuracy"] <= 1
    saved = json.loads(out_file.read_text())
    assert saved["classifier"]["grouped_cv_accuracy"] == c["grouped_cv_accuracy"]
    assert "code_version" in saved["meta"]
    assert hasattr(load_model(model), "predict")


def test_a_table_with_no_case_at_all(monkeypatch, tmp_path, capsys):
    ds = FakeDataset(seeds=(0,))
    ds.manifest = ds.manifest[ds.manifest["tables"] != "8"].reset_index(drop=True)
    monkeypatch.setattr(cli_tables, "open_dataset", lambda path: ds)
    assert main(["tables", str(tmp_path), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["tables"]["8"]["agreement"] == "0/16"
    assert len(obj["tables"]["8"]["empty"]) == 16
    assert obj["trends"][2]["verdict"] == "no data"


def test_bad_input_exit_2(fake, tmp_path, capsys):
    assert main(["tables", str(fake), "--channel", "node9_y"]) == 2
    assert "channel" in capsys.readouterr().err
    assert main(["tables", str(fake), "--splits", "1"]) == 2
    assert main(["tables", str(fake), "--save-model", "m.joblib"]) == 2


def test_missing_dataset_exit_2(tmp_path, capsys):
    assert main(["tables", str(tmp_path / "nope")]) == 2
    assert "DATASET" in capsys.readouterr().err
