"""``gearvib modes --json`` and ``gearvib config show``."""

import json
import tomllib

import numpy as np
import pytest

from gearvib.cli import main


def test_modes_json(capsys):
    rc = main(["modes", "--json"])
    out = capsys.readouterr().out
    assert rc == 0 and out.count("\n") == 1
    d = json.loads(out)
    f = np.array([m["frequency_hz"] for m in d["modes"]])
    # unreduced shafts: 24 observable DOF + 16 internal slopes -> 40 modes
    assert d["n_observed"] == 24 and d["n_dof"] == 40
    assert f.size == d["n_dof"] and np.all(np.diff(f) >= 0)
    assert f[0] < 1e-3 and "rigid" in d["modes"][0]["description"]
    assert all(isinstance(m["description"], str) and m["description"] for m in d["modes"])
    assert d["pinion_node"] == 4 and d["wheel_node"] == 5


def test_modes_stiffer_mesh_never_lowers_a_frequency(capsys):
    """Rayleigh's monotonicity: adding PSD stiffness (Δk σσᵀ) cannot lower any eigenvalue."""
    freqs = []
    for k in ("1e8", "1e9"):
        main(["modes", "--json", "--mesh-stiffness", k])
        d = json.loads(capsys.readouterr().out)
        freqs.append(np.array([m["frequency_hz"] for m in d["modes"]]))
    assert np.all(freqs[1] >= freqs[0] - 1e-6)  # stiffer mesh never lowers a frequency


def test_modes_bad_input(capsys):
    assert main(["modes", "--count", "0"]) == 2
    assert "invalid --count" in capsys.readouterr().err


def test_config_show_round_trips(tmp_path, capsys):
    pytest.importorskip("gearvib.mill.scene")
    assert main(["config", "show"]) == 0
    text = capsys.readouterr().out
    data = tomllib.loads(text)
    assert data["gearbox"]["mesh"]["mean_stiffness"] == 1.5e8
    assert data["gearbox"]["input_gear"]["teeth"] == 66
    cfg = tmp_path / "all.toml"
    cfg.write_text(text)  # the whole default set is a valid --config
    assert main(["modes", "--json", "--config", str(cfg)]) == 0
    capsys.readouterr()
    sub = tmp_path / "sub.toml"
    sub.write_text("[gearbox.bearing]\nstiffness = 2e8\n")
    assert main(["config", "show", "--config", str(sub)]) == 0
    assert tomllib.loads(capsys.readouterr().out)["gearbox"]["bearing"]["stiffness"] == 2e8
