"""Flags as typed: no guessed abbreviations, no empty values, bounds a user can type back.

Each case is a bad input found by running every command by hand; each must
exit 2 naming the flag before any work (no file read, nothing written).
"""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import SignalSet

FS = 12000.0


@pytest.fixture
def sig(tmp_path):
    t = np.arange(int(0.5 * FS)) / FS
    f = tmp_path / "sig.npz"
    rng = np.random.default_rng(0)
    SignalSet(t, FS, {"node4_y": rng.standard_normal(t.size)}, {}).save(f)
    return f


def _run(capsys, *argv) -> tuple[int, str, str]:
    try:
        rc = main([*map(str, argv)])
    except SystemExit as exc:  # argparse's own refusals (and --help / --list-options)
        rc = exc.code
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    return rc, cap.out, cap.err


@pytest.mark.parametrize("argv, typo", [
    (["mesh", "--poi", "64"], "--poi"),                      # --points
    (["mill", "--fil", "0.3"], "--fil"),                     # --fill
    (["dataset", "generate", "--design", "paper", "--out", "OUT", "--work", "2"],
     "--work"),                                              # --workers
])
def test_an_abbreviated_flag_is_refused_not_guessed(capsys, tmp_path, argv, typo):
    argv = [str(tmp_path / "d") if a == "OUT" else a for a in argv]
    rc, _, err = _run(capsys, *argv)
    assert rc == 2 and typo in err and "unrecognized arguments" in err, err
    assert not (tmp_path / "d").exists()


@pytest.mark.parametrize("argv, flag", [
    (["study", "datasets/unknowns.toml", "--out", ""], "--out"),
    (["simulate", "--duration", "0.1", "--mill-forces", "", "--out", "OUT"], "--mill-forces"),
    (["indicators", "SIG", "--rpm", "500", "--teeth", "66", "--out", ""], "--out"),
    (["plot", "SIG", "--kind", "time", "--out", " "], "--out"),
    (["diagnose", "--list-options", ""], "--list-options"),
])
def test_an_empty_value_is_refused_before_any_work(capsys, tmp_path, sig, monkeypatch,
                                                   argv, flag):
    repo = os.getcwd()
    argv = [os.path.join(repo, a) if a.endswith(".toml") else a for a in argv]
    argv = [str(sig) if a == "SIG" else str(tmp_path / "o.npz") if a == "OUT" else a
            for a in argv]
    work = tmp_path / "cwd"
    work.mkdir()
    monkeypatch.chdir(work)  # an empty path would be this folder
    rc, out, err = _run(capsys, *argv)
    refusal = "must be one of" if flag == "--list-options" else "must not be empty"
    assert rc == 2 and f"invalid {flag} = " in err and refusal in err, err
    assert list(work.iterdir()) == [] and not (tmp_path / "o.npz").exists()


def test_list_options_without_a_method_lists_every_method(capsys):
    from gearvib.signals.diagnosis import method_names

    rc, out, _ = _run(capsys, "diagnose", "--list-options")
    assert rc == 0
    assert all(m in out for m in method_names()) and len(method_names()) > 3


@pytest.mark.parametrize("extra, flag", [
    (["--false-alarm", "0.7"], "--false-alarm"),        # (0, 0.5)
    (["--speed-tolerance", "-0.1"], "--speed-tolerance"),  # [0, 0.1]
    (["--band", "900", "10"], "--band"),                # LOW < HIGH
    (["--band", "-5", "10"], "--band"),                 # 0 <= LOW
])
def test_diagnose_settings_are_checked_before_the_file_is_read(capsys, tmp_path, extra, flag):
    missing = tmp_path / "not-read.npz"  # were it read first, the error would name FILE
    rc, _, err = _run(capsys, "diagnose", missing, "--rpm", 1797, "--orders", "bpfi=5.4",
                      *extra)
    assert rc == 2 and f"invalid {flag} = " in err, err


@pytest.mark.parametrize("command", ["indicators", "plot"])
def test_a_reversed_band_is_refused_before_the_file_is_read(capsys, tmp_path, command):
    missing = tmp_path / "not-read.npz"
    argv = [command, missing, "--rpm", "500", "--teeth", "66", "--band", "2000", "1000"]
    if command == "plot":
        argv += ["--kind", "envelope-stft", "--out", tmp_path / "p.png"]
    rc, _, err = _run(capsys, *argv)
    assert rc == 2 and "invalid --band = " in err, err


def test_a_missing_value_is_called_missing(capsys, tmp_path, sig):
    rc, _, err = _run(capsys, "diagnose", sig, "--orders", "bpfi=5.4")
    assert rc == 2 and "missing --rpm:" in err and "None" not in err, err


def test_the_crack_depth_bound_printed_is_a_depth_accepted(capsys):
    """The closed upper bound the message prints, typed back, is inside the range."""
    rc, _, err = _run(capsys, "mesh", "--crack-depth", "nan", "--points", "16")
    assert rc == 2 and "invalid --crack-depth = nan" in err and "(-inf, inf)" not in err, err
    bound = re.search(r"in \[0, ([0-9.e+-]+)\] m", err).group(1)
    rc, _, err = _run(capsys, "mesh", "--crack-depth", bound, "--points", "16", "--json")
    assert rc == 0, err
    rc, _, err = _run(capsys, "mesh", "--crack-depth", float(bound) * (1 + 1e-9),
                      "--points", "16")
    assert rc == 2 and "invalid --crack-depth" in err, err


def test_format_bound_reads_back_as_the_same_number():
    from gearvib.errors import format_bound

    for x in (0.3, 1e-4, 0.0049955270633, 2.0 / 3.0, 1e300, -7.25):
        assert float(format_bound(x)) == x
    assert format_bound(0.3) == "0.3"  # short where short is exact


def test_mesh_points_is_named_as_typed(capsys):
    rc, _, err = _run(capsys, "mesh", "--points", "0")
    assert rc == 2 and "invalid --points = 0" in err, err


@pytest.mark.parametrize("extra, flag, words", [
    (["--light", "--ratios", "10,0"], "--light", "--ratios"),
    (["--light", "--segments", "1"], "--light", "--segments"),
    (["--methods", "kurtogram,kurtogram"], "--methods", "once"),
    (["--methods", "kurtogram,"], "--methods", "empty"),
    (["--ratios", "10,10"], "--ratios", "once"),
    (["--no-cwru", "--cwru", "CWRU"], "--no-cwru", "--cwru"),
    (["--workers", "0"], "--workers", "[1, 256]"),
])
def test_methods_flags_are_checked_before_the_dataset_is_opened(capsys, tmp_path, extra,
                                                                 flag, words):
    # the dataset does not exist: a refusal naming it would mean the flags came second
    missing = tmp_path / "no-dataset"
    rc, _, err = _run(capsys, "methods", missing, *extra)
    assert rc == 2 and flag in err and words in err, err
    assert "no-dataset" not in err


def test_study_never_writes_into_a_folder_holding_something_else(capsys, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("a user's file")
    rc, _, err = _run(capsys, "study", "datasets/unknowns.toml", "--out", out, "--quick")
    assert rc == 2 and "--out" in err and "notes.txt" in err, err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]  # nothing created


def test_a_study_folder_is_accepted_for_resuming(tmp_path):
    from gearvib.study.run import STUDY_ENTRIES, check_study_folder
    for name in STUDY_ENTRIES[:2]:
        (tmp_path / name).mkdir()
    (tmp_path / "study.json").write_text("{}")
    (tmp_path / ".lock").write_text("")
    assert check_study_folder(tmp_path) == tmp_path


@pytest.mark.parametrize("command", ["study", "methods", "report", "dataset"])
def test_every_command_bounds_workers_the_same(capsys, tmp_path, command):
    argv = {"study": ["study", "datasets/unknowns.toml", "--out", tmp_path / "s"],
            "methods": ["methods", tmp_path / "none"],
            "report": ["report", "--out", tmp_path / "r"],
            "dataset": ["dataset", "generate", "--design", "paper", "--out", tmp_path / "d"]}
    rc, _, err = _run(capsys, *argv[command], "--workers", "257")
    assert rc == 2 and "--workers" in err and "[1, 256]" in err, err


@pytest.mark.parametrize("extra, flag", [
    (["--rpm", "-5"], "--rpm"),
    (["--crack", "1.5"], "--crack"),
    (["--fs", "100"], "--fs"),            # below 2 x 3 mesh harmonics x Gmf
    (["--channels", "node4_y,node4_y"], "--channels"),
])
def test_simulate_checks_the_run_before_printing_its_size(capsys, tmp_path, extra, flag):
    out = tmp_path / "s.npz"
    rc, _, err = _run(capsys, "simulate", "--duration", "0.1", "--out", out, *extra)
    assert rc == 2 and flag in err, err
    assert "solver steps" not in err and not out.exists()


def test_report_refuses_no_train_with_a_train_design(capsys, tmp_path):
    rc, _, err = _run(capsys, "report", "--out", tmp_path / "r", "--no-train",
                      "--train-design", "datasets/wide.toml")
    assert rc == 2 and "--no-train" in err and "--train-design" in err, err
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("argv, flag", [
    # the geometric crack (the config's) has no tooth to crack on the square wave
    (["mesh", "--model", "square", "--crack", "0.3"], "--model"),
    (["mesh", "--model", "square", "--crack-model", "geometric", "--crack", "0.3"],
     "--crack-model"),
    (["simulate", "--mesh-model", "square", "--crack", "0.3", "--duration", "0.05",
      "--out", "OUT"], "--mesh-model"),
])
def test_a_mesh_without_teeth_blames_the_flag_given(capsys, tmp_path, argv, flag):
    argv = [str(tmp_path / "s.npz") if a == "OUT" else a for a in argv]
    rc, _, err = _run(capsys, *argv)
    assert rc == 2 and f"invalid {flag} =" in err and "potential_energy" in err, err
    assert not (tmp_path / "s.npz").exists()


def test_a_flag_before_the_command_is_named(capsys):
    rc, _, err = _run(capsys, "--bogus")
    assert rc == 2 and "'--bogus'" in err and "before the command" in err, err


def test_a_wav_without_a_format_chunk_is_a_damaged_header(capsys, tmp_path):
    f = tmp_path / "damaged.wav"
    f.write_bytes(b"RIFF\x24\x00\x00\x00WAVE" + bytes(range(100)))  # no 'fmt ' chunk
    rc, _, err = _run(capsys, "indicators", f, "--rpm", "500", "--teeth", "66")
    assert rc == 2 and "damaged header" in err and "UnboundLocalError" not in err, err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no named pipes here")
def test_a_named_pipe_is_not_called_missing(capsys, tmp_path):
    f = tmp_path / "pipe.npz"
    os.mkfifo(f)
    rc, _, err = _run(capsys, "indicators", f, "--rpm", "500", "--teeth", "66")
    assert rc == 2 and "not a regular file" in err and "does not exist" not in err, err


def test_a_list_of_negative_numbers_is_a_value_not_a_flag():
    from gearvib.cli import NEGATIVE_NUMBER
    for text in ("-10,-20", "-10, -5", "-1e-6", "-.5", "-inf", "-10,0,10"):
        assert NEGATIVE_NUMBER.match(text), text
    for text in ("--ratios", "-x", "-10,a", "-"):
        assert not NEGATIVE_NUMBER.match(text), text


def test_methods_reads_ratios_that_start_negative(capsys, tmp_path):
    # parsed as the value of --ratios (argparse used to read -10,-20 as a flag): the
    # refusal is then the missing dataset, not "expected one argument"
    rc, _, err = _run(capsys, "methods", tmp_path / "none", "--ratios", "-10,-20")
    assert rc == 2 and "expected one argument" not in err, err


@pytest.mark.parametrize("value", [float("inf"), float("nan"), 2.0, "3", True])
def test_a_worker_count_is_an_integer_or_refused(value):
    from gearvib.errors import ParameterError, check_workers
    with pytest.raises(ParameterError, match=r"--workers.*\[1, 256\]"):
        check_workers(value)


def test_an_integer_bound_reads_back_exactly():
    from gearvib.errors import format_bound
    assert int(format_bound(2**63 - 1)) == 2**63 - 1
