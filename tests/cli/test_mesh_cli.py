"""``gearvib mesh`` and the geometry / crack flags of ``gearvib simulate`` (issue 9, item 5)."""

import json

import pytest

from gearvib.cli import main


def _json(capsys, argv):
    rc = main(argv)
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    assert cap.out.count("\n") == 1
    return json.loads(cap.out)


def test_mesh_json_keys_and_values(capsys):
    d = _json(capsys, ["mesh", "--json"])
    for k in ("k_min", "k_max", "k_mean", "contact_ratio"):
        assert k in d
    assert d["k_min"] < d["k_mean"] < d["k_max"]
    assert d["k_mean"] == pytest.approx(1.5e8, rel=2e-3)  # the chosen face width
    assert "max_drop" not in d


def test_mesh_crack_delta_and_duration(capsys, tmp_path):
    png = tmp_path / "k.png"
    d = _json(capsys, ["mesh", "--json", "--crack", "0.3", "--plot", str(png)])
    assert d["max_drop"] == pytest.approx(0.3, rel=1e-2)
    # the cracked tooth is engaged ε mesh periods (cell resolution 1/256)
    assert d["crack_duration_mesh_periods"] == pytest.approx(d["contact_ratio"], abs=2 / 256)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    q = d["crack_depth_m"]
    d2 = _json(capsys, ["mesh", "--json", "--crack-depth", repr(q)])
    assert d2["max_drop"] == pytest.approx(0.3, rel=1e-2)


def test_mesh_square_model_with_a_pulse(capsys):
    from gearvib.model.registry import WaveformWarning

    with pytest.warns(WaveformWarning):  # exact pulse on the 1-harmonic square wave
        d = _json(capsys, ["mesh", "--json", "--model", "square", "--crack-model", "pulse",
                           "--crack", "0.3"])
    assert d["max_drop"] == pytest.approx(0.3, rel=1e-12)
    assert d["crack_duration_mesh_periods"] == pytest.approx(1.0, abs=2 / 256)


@pytest.mark.parametrize("cmd", [["mesh"], ["simulate", "--duration", "0.01"]])
@pytest.mark.parametrize("flags,name,rng", [
    (["--crack-depth", "-0.001"], "crack-depth", "[0, "),
    (["--crack-depth", "0.01"], "crack-depth", "[0, "),
    (["--crack-angle", "0"], "crack-angle", "(0, 90)"),
    (["--crack-angle", "95"], "crack-angle", "(0, 90)"),
    (["--face-width", "0"], "face-width", "(0, "),
    (["--bore", "-0.01"], "bore", "(0, "),
    (["--bore", "0.2"], "bore", "(0, 0.113)"),
])
def test_bad_input_exit_2_naming_flag_and_range(capsys, tmp_path, cmd, flags, name, rng):
    extra = ["--out", str(tmp_path / "s.npz")] if cmd[0] == "simulate" else []
    assert main(cmd + flags + extra) == 2
    err = capsys.readouterr().err
    assert f"invalid {name}" in err and rng in err


def test_simulate_crack_depth_flag(capsys, tmp_path):
    d = _json(capsys, ["simulate", "--duration", "0.05", "--crack-depth", "0.004", "--json",
                       "--out", str(tmp_path / "s.npz")])
    assert d["crack_depth_m"] == 0.004 and 0.0 < d["crack"] < 1.0
    assert main(["simulate", "--duration", "0.05", "--crack", "0.3", "--crack-depth", "0.004",
                 "--out", str(tmp_path / "s.npz")]) == 2
    assert "crack-depth" in capsys.readouterr().err
