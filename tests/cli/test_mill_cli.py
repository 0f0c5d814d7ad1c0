"""gearvib mill: the forces file, the --json object, exit 2 on bad input."""

import json

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import load_mill_forces

FAST = ["--duration", "0.05", "--warmup", "0.05", "--settle", "0.1", "--no-progress"]


def test_mill_writes_the_forces_contract_and_json(tmp_path, capsys):
    cfg = tmp_path / "mill.toml"
    cfg.write_text("[mill.drum]\nlength = 0.1\n")
    out = tmp_path / "forces.npz"
    rc = main(["mill", "--fill", "0.2", "--speed", "0.6", "--ball-diameter", "0.05",
               "--config", str(cfg), "--out", str(out), "--json", "--seed", "4",
               "--vtk", str(tmp_path / "vtk"), *FAST])
    assert rc == 0
    obj = json.loads(capsys.readouterr().out)  # one JSON object, nothing else on stdout
    for key in ("n_balls", "dt", "force_mean", "force_rms", "force_peak", "force_x_std",
                "force_y_std", "caf", "power", "drop_height", "shoulder_angle", "toe_angle",
                "wall_seconds", "particle_steps_per_s"):
        assert key in obj
    assert obj["n_balls"] == round(0.2 * np.pi * 0.8**2 * 0.1 / 4 * 0.6 / (np.pi * 0.05**3 / 6))
    f = load_mill_forces(out)
    assert len(f.time) == 500  # 0.05 s at 10 kHz
    assert f.meta["seed"] == 4
    assert np.hypot(f.force_x, f.force_y).max() == pytest.approx(obj["force_peak"])
    assert (tmp_path / "vtk" / "mill.pvd").is_file()


@pytest.mark.parametrize("flags, name, valid", [
    (["--fill", "0"], "--fill", "(0, 0.5]"),
    (["--fill", "0.6"], "--fill", "(0, 0.5]"),
    (["--speed", "0"], "--speed", "(0, 2]"),
    (["--speed", "2.5"], "--speed", "(0, 2]"),
    (["--ball-diameter", "0.2"], "--ball-diameter", "D_b < D/4"),
    (["--duration", "-1"], "--duration", "(0, 3600]"),
    (["--fs", "0"], "--fs", "[1, 1e+07] Hz"),
    (["--settle", "-1"], "--settle", "[0, 60] s"),
    (["--out", "forces.csv"], "--out", ".npz"),
])
def test_bad_input_exits_2_naming_the_parameter(tmp_path, capsys, flags, name, valid):
    args = ["mill", "--out", str(tmp_path / "f.npz"), *FAST, *flags]
    if "--out" in flags:
        args = ["mill", *FAST, *flags]
    assert main(args) == 2
    err = capsys.readouterr().err
    # the flag as typed, the rejected value and the valid range, on one line
    assert f"invalid {name}" in err and flags[1] in err and valid in err, err


def test_folder_that_cannot_be_created_is_refused_before_any_work(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    # a 1000 s run: it would take hours if the check came after the work
    assert main(["mill", "--out", str(tmp_path / "f.npz"), "--vtk", str(blocker / "vtk"),
                 "--duration", "1000", "--no-progress"]) == 2
    assert "invalid --vtk" in capsys.readouterr().err


def test_bad_config_values_exit_2(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[mill.material]\nrestitution_ball = 1.5\n")
    assert main(["mill", "--config", str(cfg), "--out", str(tmp_path / "f.npz"), *FAST]) == 2
    assert "restitution_ball" in capsys.readouterr().err
