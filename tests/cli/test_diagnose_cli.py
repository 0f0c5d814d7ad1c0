"""``gearvib diagnose`` (issue 19): the acceptance commands on the CWRU records, the JSON
form, the gear orders from --teeth, exit 2 naming the flag."""

import json

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import SignalSet

ORDERS = "bpfi=5.4152,bpfo=3.5848,bsf=4.714"


def _run(capsys, *argv):
    rc = main(["diagnose", *map(str, argv)])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


@pytest.mark.parametrize("record, channel, rpm, expected", [
    ("IR007_0", "X105_DE_time", 1797, ["bpfi"]),
    ("OR007@6_0", "X130_DE_time", 1796, ["bpfo"]),
    ("normal_0", "X097_DE_time", 1796, []),
])
def test_acceptance_on_the_cwru_records(capsys, cwru, record, channel, rpm, expected):
    f = cwru / f"{record}.mat"
    if not f.is_file():
        pytest.skip(f"no {f}")
    rc, out, _ = _run(capsys, f, "--channel", channel, "--fs", 12000, "--rpm", rpm,
                      "--orders", ORDERS, "--method", "envelope", "--json")
    assert rc == 0 and out.count("\n") == 1
    obj = json.loads(out)
    assert set(obj) == {"method", "band", "orders", "detected"}
    assert obj["method"] == "envelope" and obj["detected"] == expected
    assert set(obj["orders"]) == {"bpfi", "bpfo", "bsf"}
    for v in obj["orders"].values():
        assert set(v) == {"frequency", "prominence", "detected"}


def test_gear_orders_from_teeth_and_the_plot(tmp_path, capsys):
    # a 66-tooth gear at 500 rpm, a cracked tooth's impulse once per revolution
    fs, fr = 20000.0, 500 / 60
    n = int(6 * fs)  # 6 s: 0.17 Hz bins resolve the mate's shaft (9.32 Hz) from 8.33 Hz
    t = np.arange(n) / fs
    hits = np.zeros(n)
    hits[(np.arange(0, 6, 1 / fr) * fs).astype(int)] = 1.0
    ring = np.exp(-t[:200] * 800) * np.sin(2 * np.pi * 4000 * t[:200])
    x = (np.cos(2 * np.pi * 66 * fr * t) + 5 * np.convolve(hits, ring)[:n]
         + np.random.default_rng(0).standard_normal(n))
    f = tmp_path / "gear.npz"
    SignalSet(t, fs, {"node4_y": x}, {}).save(f)
    png = tmp_path / "d.png"
    rc, out, _ = _run(capsys, f, "--rpm", 500, "--teeth", 66, "--json", "--plot", png)
    assert rc == 0
    obj = json.loads(out)
    assert set(obj["orders"]) == {"shaft", "mesh"}
    assert obj["orders"]["shaft"]["frequency"] == pytest.approx(fr, abs=fs / n)
    assert "shaft" in obj["detected"]
    assert png.read_bytes()[:4] == b"\x89PNG"
    # the mate's shaft (59 teeth) as a third line, at 66/59 of the --rpm shaft's speed
    rc, out, _ = _run(capsys, f, "--rpm", 500, "--teeth", 66, "--teeth-mate", 59, "--json")
    obj = json.loads(out)
    assert rc == 0 and set(obj["orders"]) == {"shaft", "mesh", "mate"}
    assert obj["orders"]["mate"]["frequency"] == pytest.approx(fr * 66 / 59, abs=fs / n)
    assert "mate" not in obj["detected"]


@pytest.fixture
def noise_file(tmp_path):
    f = tmp_path / "noise.npz"
    fs = 12000.0
    SignalSet(np.arange(12000) / fs, fs,
              {"acc": np.random.default_rng(0).standard_normal(12000)}, {}).save(f)
    return f


@pytest.mark.parametrize("extra, flag", [
    (["--orders", "bpfi:5.4"], "--orders"),
    (["--orders", "bpfi=5.4,bpfo"], "--orders"),
    (["--orders", "bpfi=0"], "--orders"),
    (["--orders", "bpfi=-3"], "--orders"),
    (["--orders", "bpfi=5.4", "--method", "nosuchmethod"], "--method"),
    (["--orders", "ftf=0.3983"], "--orders"),          # 12 Hz needs 0.67 s; 1 s at 1797 rpm ok
    (["--orders", "ftf=0.1"], "--orders"),             # 3 Hz needs 2.7 s: the record is 1 s
    (["--orders", "bpfi=5.4", "--band", "10", "9000"], "--band"),
    (["--orders", "bpfi=5.4", "--method", "kurtogram", "--band", "10", "900"], "--band"),
    (["--orders", "bpfi=5.4", "--false-alarm", "0"], "--false-alarm"),
    (["--orders", "bpfi=5.4", "--speed-tolerance", "0.5"], "--speed-tolerance"),
    ([], "--orders"),
    (["--teeth-mate", "59"], "--teeth-mate"),
    (["--teeth", "0"], "--teeth"),
])
def test_bad_input_exits_2_naming_the_flag(capsys, noise_file, extra, flag):
    rc, out, err = _run(capsys, noise_file, "--rpm", 1797, *extra)
    if extra == ["--orders", "ftf=0.3983"]:  # the control: this one is valid
        assert rc == 0
        return
    assert rc == 2 and out == ""
    named = f"missing {flag}:" if extra == [] else f"invalid {flag} ="
    assert named in err and "Traceback" not in err


# ------------------------------------------------- a method's own settings: --option KEY=VALUE

def _bearing_file(tmp_path, fs=12000.0, n=36000):
    """Impulses at 5.4152 × 30 Hz ringing at 3 kHz, in Gaussian noise (a BPFI by hand)."""
    t = np.arange(n) / fs
    hits = np.zeros(n)
    hits[(np.arange(0, n / fs, 1 / (5.4152 * 30.0)) * fs).astype(int)] = 1.0
    ring = np.exp(-t[:60] * 2000) * np.sin(2 * np.pi * 3000 * t[:60])
    x = 3 * np.convolve(hits, ring)[:n] + np.random.default_rng(0).standard_normal(n)
    f = tmp_path / "b.npz"
    SignalSet(t, fs, {"node4_y": x}, {}).save(f)
    return f


def test_an_option_reaches_the_method(tmp_path, capsys):
    # nlevel = 1: the tree holds levels 0 and 1 only, so the band is fs/2 or fs/4 wide
    f = _bearing_file(tmp_path)
    rc, out, _ = _run(capsys, f, "--rpm", 1800, "--orders", ORDERS, "--method", "kurtogram",
                      "--option", "nlevel=1", "--json")
    assert rc == 0
    obj = json.loads(out)
    assert obj["band"][1] - obj["band"][0] in (3000.0, 6000.0)
    assert obj["detected"] == ["bpfi"]


@pytest.mark.parametrize("argv, flag, words", [
    (["--method", "cycbd", "--option", "loading=2"], "--option loading", "[0, 1]"),
    (["--method", "kurtogram", "--option", "nlevel=0"], "--option nlevel", "[1, 12]"),
    (["--method", "cycbd", "--option", "bogus=1"], "--option bogus",
     "its options are filter_length, iterations, harmonics, tol, loading"),
    (["--method", "cpw", "--option", "nlevel=3"], "--option nlevel", "it has none"),
    (["--method", "cycbd", "--option", "loading"], "--option", "KEY=VALUE"),
    (["--method", "cycbd", "--option", "loading=x"], "--option loading", "a number"),
    (["--method", "cycbd", "--option", "loading=0.1", "--option", "loading=0.2"],
     "--option", "twice"),
    (["--method", "autogram", "--option", "prewhiten=3"], "--option prewhiten", "true or false"),
    (["--option", "band=1,2", "--band", "1", "2"], "--band", "twice"),
])
def test_bad_options_exit_2_naming_the_option_before_reading(tmp_path, capsys, argv, flag,
                                                              words):
    missing = tmp_path / "not-read.npz"  # the options are checked before the file is opened
    rc, _, err = _run(capsys, missing, "--rpm", 1800, "--orders", ORDERS, *argv)
    assert rc == 2
    assert f"invalid {flag}" in err and words in err, err
    assert "not-read" not in err


def test_list_options_prints_every_field_of_the_settings_record(capsys):
    import dataclasses

    from gearvib.fields import range_text
    from gearvib.signals.diagnosis import method_names, method_settings

    with pytest.raises(SystemExit) as e:
        main(["diagnose", "--list-options", "cycbd"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    kind = method_settings("cycbd")
    assert out.startswith(f"cycbd: {kind.__module__}.{kind.__name__}")
    for f in dataclasses.fields(kind):
        assert f"  {f.name}={'auto' if f.default is None else f.default}" in out
        assert range_text(f) in out
    with pytest.raises(SystemExit) as e:  # no METHOD: every method
        main(["diagnose", "--list-options"])
    out = capsys.readouterr().out
    assert e.value.code == 0
    assert all(out.count(f"\n{m}: ") + out.startswith(f"{m}: ") == 1 for m in method_names())
    with pytest.raises(SystemExit) as e:
        main(["diagnose", "--list-options", "nope"])
    assert e.value.code == 2 and "invalid --list-options = 'nope'" in capsys.readouterr().err


def test_a_setting_the_record_cannot_take_names_the_option(tmp_path, capsys):
    # nlevel 12 on 36,000 samples: a band of level 12 is decimated to 2 x fs / 2^13, so its
    # envelope holds about 36000 / 2^12 = 8.8 samples, below the 16 it must keep
    # (gearvib.signals.bands.selection.MIN_BAND_SAMPLES)
    f = _bearing_file(tmp_path)
    rc, _, err = _run(capsys, f, "--rpm", 1800, "--orders", ORDERS, "--method", "kurtogram",
                      "--option", "nlevel=12")
    assert rc == 2 and "invalid --option nlevel = 12" in err and "too deep" in err, err
