"""``gearvib indicators``: one JSON object, the API's numbers, exit 2 on bad input."""

import json

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import SignalSet
from gearvib.signals import indicators

FS = 20000.0


def make_file(path, seed=0):
    t = np.arange(int(2 * FS)) / FS
    fr = 500 / 60
    rng = np.random.default_rng(seed)
    x = (1 + 0.2 * np.cos(2 * np.pi * fr * t)) * np.cos(2 * np.pi * 66 * fr * t)
    x = x + 0.1 * rng.standard_normal(t.size)
    SignalSet(t, FS, {"node4_y": x, "node5_y": 0.5 * x},
              {"parameters": {"rpm": 500.0}, "seed": seed}).save(path)
    return x


@pytest.mark.parametrize("suffix", [".npz", ".csv", ".mat"])
def test_json_is_one_object_with_the_api_values(tmp_path, capsys, suffix):
    f = tmp_path / f"sig{suffix}"
    x = make_file(f)
    rc = main(["indicators", str(f), "--channel", "node4_y", "--rpm", "500", "--teeth", "66",
               "--json"])
    out = capsys.readouterr().out
    assert rc == 0
    assert out.count("\n") == 1
    obj = json.loads(out)
    for k in ("rms", "kurtosis", "crest_factor", "fm4", "na4", "sideband_index"):
        assert k in obj
    ref = indicators(x, FS, rotation_frequency=500 / 60, teeth=66, teeth_mate=59)
    tol = 1e-12 if suffix != ".csv" else 1e-6  # CSV stores 18 significant digits
    assert obj["kurtosis"] == pytest.approx(ref["kurtosis"], rel=tol)
    assert obj["sideband_index"] == pytest.approx(0.1, rel=0.05)
    assert obj["meta"]["mesh_frequency"] == pytest.approx(550.0)
    assert obj["na4_star"] is None  # NaN -> null


def test_text_output_and_rpm_from_the_file_meta(tmp_path, capsys):
    f = tmp_path / "sig.npz"
    make_file(f)
    assert main(["indicators", str(f), "--out", str(tmp_path / "ind.json")]) == 0
    out = capsys.readouterr().out
    assert "kurtosis" in out and "fm4" in out
    rec = json.loads((tmp_path / "ind.json").read_text())
    assert "provenance" in rec and rec["meta"]["rpm"] == 500.0


@pytest.mark.parametrize(
    "extra, name",
    [
        (["--channel", "node9_y"], "channel"),
        (["--rpm", "-5"], "rpm"),
        (["--teeth", "0"], "teeth"),
        (["--band", "500", "20000"], "band"),
        (["--cracked", "mate", "--teeth", "40"], "--teeth-mate"),  # mate of 40 teeth unknown
    ],
)
def test_bad_input_exits_2_naming_the_parameter(tmp_path, capsys, extra, name):
    f = tmp_path / "sig.npz"
    make_file(f)
    rc = main(["indicators", str(f), "--json", *extra])
    err = capsys.readouterr()
    assert rc == 2
    assert err.out == ""
    assert name in err.err


def test_missing_file_exits_2(tmp_path, capsys):
    assert main(["indicators", str(tmp_path / "nope.npz")]) == 2
    assert "file" in capsys.readouterr().err


def test_speed_and_gears_from_a_simulate_style_meta(tmp_path, capsys):
    t = np.arange(int(2 * FS)) / FS
    f_out = 400 / 60 * 40 / 50  # output shaft of a 40/50 gear pair at 400 rpm
    x = (1 + 0.2 * np.cos(2 * np.pi * f_out * t)) * np.cos(2 * np.pi * 50 * f_out * t)
    meta = {"parameters": {"run": {"rpm": 400.0},
                           "gearbox": {"input_gear": {"teeth": 40},
                                       "output_gear": {"teeth": 50},
                                       "defects": {"cracked_gear": "output"}}}}
    f = tmp_path / "sim.npz"
    SignalSet(t, FS, {"node4_y": x}, meta).save(f)
    assert main(["indicators", str(f), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["meta"]["rpm"] == 400.0 and obj["meta"]["teeth"] == 40
    assert obj["meta"]["teeth_mate"] == 50 and obj["meta"]["cracked"] == "mate"
    # analysed on the cracked output shaft: its AM sidebands of 0.1 are found
    assert obj["sideband_index"] == pytest.approx(0.1, rel=0.02)
