"""The command line's contracts, one test per case (in-process, fast): bad input refused,
outputs checked before any work, inputs never overwritten, provenance in every file.

Each bad input must exit 2 with a one-line message naming the flag or the
file, without a traceback, and leave every input file as it was; each valid
input must succeed.
"""

import json
import os
import stat
import struct
import zlib

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import MillForces, SignalSet, code_version, load_signals

FS = 10000.0
MILL_FAST = ["--ball-diameter", "0.08", "--warmup", "0.05", "--settle", "0.05",
             "--duration", "0.3", "--no-progress"]


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    return rc, cap.out, cap.err


def signal_file(path, duration=1.0, meta=None, fs=FS, channels=("node4_y", "node4_theta")):
    t = np.arange(int(duration * fs)) / fs
    rng = np.random.default_rng(0)
    fr = 500 / 60
    x = (1 + 0.3 * np.cos(2 * np.pi * fr * t)) * np.cos(2 * np.pi * 66 * fr * t)
    chans = {c: x + 0.1 * rng.standard_normal(t.size) for c in channels}
    SignalSet(t, fs, chans, {"parameters": {"run": {"rpm": 500.0}}} if meta is None
              else meta).save(path)
    return path


@pytest.fixture
def sig(tmp_path):
    return signal_file(tmp_path / "s.npz")


@pytest.fixture
def forces(tmp_path):
    t = np.arange(0, 0.3, 1e-4)
    return MillForces(t, 10 * np.sin(40 * t), 500 + 0 * t, -30 + 0 * t).save(tmp_path / "f.npz")


# ---------------------------------------------------------------- data loss
def test_indicators_out_equal_to_input_keeps_the_signal(capsys, sig):
    before = sig.read_bytes()
    rc, out, err = run(capsys, "indicators", sig, "--rpm", 500, "--out", sig)
    assert rc == 2 and "--out" in err and out == ""
    assert sig.read_bytes() == before


def test_indicators_out_suffix_is_checked(capsys, sig, tmp_path):
    other = tmp_path / "x.npz"
    rc, _, err = run(capsys, "indicators", sig, "--rpm", 500, "--out", other)
    assert rc == 2 and ".json" in err and not other.exists()


def test_simulate_out_equal_to_mill_forces_keeps_the_forces(capsys, forces):
    before = forces.read_bytes()
    rc, _, err = run(capsys, "simulate", "--duration", 0.1, "--mill-forces", forces,
                     "--out", forces)
    assert rc == 2 and "--out" in err and "--mill-forces" in err
    assert forces.read_bytes() == before


@pytest.mark.parametrize("flag", ["--out", "--result"])
def test_mill_unwritable_output_refused_before_the_run(capsys, tmp_path, flag):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    bad = blocker / "x.npz"  # inside a file: nothing can be written there
    argv = ["mill", *MILL_FAST, "--duration", 1000]  # hours of work if checked afterwards
    argv += (["--out", bad] if flag == "--out" else
             ["--out", tmp_path / "m.npz", "--result", bad])
    rc, _, err = run(capsys, *argv)
    assert rc == 2 and f"invalid {flag}" in err
    assert not (tmp_path / "m.npz").exists()  # no half of the outputs


def test_mill_proc_output_refused(capsys, tmp_path):
    rc, _, err = run(capsys, "mill", *MILL_FAST, "--out", "/proc/x.npz")
    assert rc == 2 and "--out" in err and "/proc" in err


# ---------------------------------------------------------------- tracebacks
def _zip_with_bad_crc(path):
    good = signal_file(path.with_name("good.npz"), 0.1).read_bytes()
    i = good.index(b"\x93NUMPY") + 200  # past the .npy header: inside the first array
    path.write_bytes(good[:i] + bytes([good[i] ^ 0xFF]) + good[i + 1:])



def _npy_bytes(a: np.ndarray) -> bytes:
    """``a`` as the bytes of a single .npy array (np.save into memory)."""
    import io

    buf = io.BytesIO()
    np.save(buf, a)
    return buf.getvalue()


BAD_NPZ = {
    "random": lambda p: p.write_bytes(np.random.default_rng(1).bytes(1000)),
    "empty": lambda p: p.write_bytes(b""),
    "truncated": lambda p: p.write_bytes(signal_file(p.with_name("g.npz"), 0.1)
                                         .read_bytes()[:3000]),
    "not-zip": lambda p: p.write_text("hello\n"),
    "npy": lambda p: p.write_bytes(_npy_bytes(np.arange(3.0))),
    "bad-crc": _zip_with_bad_crc,
    "meta-not-json": lambda p: np.savez(p, time=np.arange(100) / 1e3, fs=1e3,
                                        node4_y=np.ones(100), meta=np.array("not json")),
    "text-arrays": lambda p: np.savez(p, time=np.array(["a", "b"]), fs=1.0,
                                      node4_y=np.array(["x", "y"])),
}


@pytest.mark.parametrize("kind", sorted(BAD_NPZ))
def test_bad_npz_signal_exits_2_naming_the_file(capsys, tmp_path, kind):
    f = tmp_path / "bad.npz"
    BAD_NPZ[kind](f)
    before = f.read_bytes()
    rc, out, err = run(capsys, "indicators", f, "--rpm", 500)
    assert rc == 2 and "invalid FILE" in err and "bad.npz" in err, err
    assert out == "" and f.read_bytes() == before


@pytest.mark.parametrize("kind", sorted(BAD_NPZ))
def test_bad_npz_forces_exits_2_naming_the_flag(capsys, tmp_path, kind):
    f = tmp_path / "bad.npz"
    BAD_NPZ[kind](f)
    rc, _, err = run(capsys, "simulate", "--duration", 0.05, "--mill-forces", f,
                     "--out", tmp_path / "s.npz")
    assert rc == 2 and "--mill-forces" in err and "bad.npz" in err
    assert not (tmp_path / "s.npz").exists()


def test_non_finite_forces_name_the_file_and_array(capsys, tmp_path):
    f = tmp_path / "f.npz"
    t = np.arange(10) / 1e3
    np.savez(f, time=t, force_x=np.r_[np.nan, np.zeros(9)], force_y=0 * t, torque=0 * t)
    rc, _, err = run(capsys, "simulate", "--duration", 0.05, "--mill-forces", f,
                     "--out", tmp_path / "s.npz")
    assert rc == 2 and "force_x" in err and "non-finite" in err


def test_binary_config_exits_2(capsys, tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_bytes(bytes(range(256)))
    rc, _, err = run(capsys, "simulate", "--config", cfg, "--out", tmp_path / "s.npz")
    assert rc == 2 and "--config" in err and "binary" in err


def test_all_zero_channel_exits_2(capsys, tmp_path):
    f = tmp_path / "z.npz"
    t = np.arange(10000) / FS
    np.savez(f, time=t, fs=FS, node4_y=np.zeros_like(t))
    rc, _, err = run(capsys, "indicators", f, "--rpm", 500)
    assert rc == 2 and "node4_y" in err and "constant" in err


@pytest.mark.parametrize("cmd", ["simulate", "report"])
def test_out_a_folder_or_unwritable(capsys, tmp_path, cmd):
    folder = tmp_path / "d.npz"
    folder.mkdir()
    blocker = tmp_path / "file"
    blocker.write_text("x")
    if cmd == "simulate":
        cases = [folder, blocker / "s.npz"]
    else:
        cases = [blocker, blocker / "sub"]  # an existing file; a folder inside a file
    for out in cases:
        extra = ["--duration", 1] if cmd == "simulate" else []
        rc, _, err = run(capsys, cmd, *extra, "--out", out)
        assert rc == 2 and "invalid --out" in err, (out, err)


def test_plot_spectrum_rpm_nan(capsys, sig, tmp_path):
    rc, _, err = run(capsys, "plot", sig, "--kind", "spectrum", "--rpm", "nan",
                     "--out", tmp_path / "p.png")
    assert rc == 2 and "--rpm" in err


def test_pandas_csv_with_a_node_column_succeeds(capsys, tmp_path):
    import pandas as pd

    t = np.arange(6000) / FS
    x = np.random.default_rng(2).standard_normal(t.size)
    f = tmp_path / "p.csv"
    pd.DataFrame({"time": t, "node4_y": x}).to_csv(f, index=False)
    rc, out, err = run(capsys, "indicators", f, "--rpm", 500, "--json")
    assert rc == 0, err
    assert json.loads(out)["rms"] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-9)


def test_matlab_v73_succeeds(capsys, tmp_path):
    import h5py

    t = np.arange(6000) / FS
    x = np.random.default_rng(3).standard_normal(t.size)
    f = tmp_path / "m.mat"
    with h5py.File(f, "w", userblock_size=512) as h:
        h["acc"] = x.reshape(1, -1)
        h["fs"] = np.array([[FS]])
    rc, out, err = run(capsys, "indicators", f, "--channel", "acc", "--rpm", 500, "--json")
    assert rc == 0, err
    assert json.loads(out)["kurtosis"] == pytest.approx(
        np.mean((x - x.mean()) ** 4) / np.var(x) ** 2, rel=1e-9)


def test_tiny_balls_refused_before_allocating(capsys, tmp_path):
    rc, _, err = run(capsys, "mill", "--ball-diameter", 0.002, "--duration", 0.1,
                     "--out", tmp_path / "f.npz", "--no-progress")
    assert rc == 2 and "--ball-diameter" in err and "8,640,000 balls" in err
    assert "--force" in err


# ------------------------------------------------------ wrong parameter blamed
def test_bad_config_value_blames_the_config_not_the_flag(capsys, tmp_path):
    cfg = tmp_path / "fillneg.toml"
    cfg.write_text("[mill.operating]\nfill = -0.3\n")
    rc, _, err = run(capsys, "mill", "--config", cfg, "--fill", 0.3, *MILL_FAST,
                     "--out", tmp_path / "f.npz")
    assert rc == 2
    assert "mill.operating.fill" in err and "fillneg.toml" in err and "-0.3" in err
    assert "invalid --fill" not in err


@pytest.mark.parametrize("argv, flag, internal", [
    (["simulate", "--noise", "-1"], "--noise", "noise_std"),
    (["mill", "--fs", "0"], "--fs", "output_rate"),
    (["mill", "--settle", "-1"], "--settle", "settle_time"),
    (["indicators", "SIG", "--band", "500", "20000"], "--band", "band="),
    (["plot", "SIG", "--kind", "envelope-stft", "--rpm", "20000"], "--rpm", "mesh_frequency"),
    (["indicators", "SIG", "--rpm", "50"], "channel node4_y of", "rotation_frequency"),
])
def test_messages_name_flags_not_internal_names(capsys, sig, tmp_path, argv, flag, internal):
    argv = [str(sig) if a == "SIG" else a for a in argv]
    out = ["--out", tmp_path / ("p.png" if argv[0] == "plot" else "o.npz")]
    if argv[0] == "indicators":
        out = []
    rc, _, err = run(capsys, *argv, *out)
    assert rc == 2 and flag in err and internal not in err, err


def test_minimum_record_length_is_the_one_needed(capsys, tmp_path):
    # 500 rpm: f_c = 8.33 Hz; the envelope SNR needs T > 4 / f_c = 0.48 s (TSA: 0.24 s)
    short = signal_file(tmp_path / "short.npz", duration=0.47)
    rc, _, err = run(capsys, "indicators", short, "--rpm", 500)
    assert rc == 2 and "0.48 s" in err
    ok = signal_file(tmp_path / "ok.npz", duration=0.49)
    rc, _, err = run(capsys, "indicators", ok, "--rpm", 500)
    assert rc == 0, err


def test_fs_inconsistent_with_time_names_the_file(capsys, tmp_path):
    f = tmp_path / "fs.npz"
    t = np.arange(10000) / 2e4
    np.savez(f, time=t, fs=1e4, node4_y=np.random.default_rng(0).standard_normal(t.size))
    rc, _, err = run(capsys, "indicators", f, "--rpm", 500)
    assert rc == 2 and "fs.npz" in err and "disagrees with its time column" in err
    assert "teeth" not in err


# ---------------------------------------------------------- silently ignored
@pytest.mark.parametrize("argv, flag", [
    (["plot", "SIG", "--kind", "time", "--rpm", "-5"], "--rpm"),
    (["plot", "SIG", "--kind", "spectrum", "--rpm", "500", "--teeth", "0"], "--teeth"),
    (["plot", "SIG", "--kind", "spectrogram", "--band", "1", "2"], "--band"),
    (["simulate", "--mill-policy", "tile"], "--mill-policy"),
    (["simulate", "--channels", ","], "--channels"),
    (["mill", "--timeout", "-1", *MILL_FAST], "--timeout"),
    (["mill", "--timeout", "5", *MILL_FAST], "--timeout"),
])
def test_flags_that_do_not_apply_are_refused(capsys, sig, tmp_path, argv, flag):
    argv = [str(sig) if a == "SIG" else a for a in argv]
    suffix = ".png" if argv[0] == "plot" else ".npz"
    rc, _, err = run(capsys, *argv, "--out", tmp_path / f"o{suffix}")
    assert rc == 2 and f"invalid {flag}" in err, err
    assert not (tmp_path / f"o{suffix}").exists()


# --------------------------------------------------------- silently different
def test_teeth_66_keeps_the_mate_and_the_numbers(capsys, sig):
    _, a, _ = run(capsys, "indicators", sig, "--rpm", 500, "--json")
    _, b, _ = run(capsys, "indicators", sig, "--rpm", 500, "--teeth", 66, "--json")
    a, b = json.loads(a), json.loads(b)
    assert b["meta"]["teeth_mate"] == a["meta"]["teeth_mate"] == 59
    assert b["moors_kurtosis"] == a["moors_kurtosis"]


# ----------------------------------------------------------------------- other
@pytest.fixture
def umask022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def test_outputs_are_0644_under_umask_022(capsys, tmp_path, umask022, sig):
    outs = {"s": tmp_path / "s2.csv", "j": tmp_path / "i.json", "p": tmp_path / "p.png"}
    assert run(capsys, "simulate", "--duration", 0.05, "--out", outs["s"])[0] == 0
    assert run(capsys, "indicators", sig, "--out", outs["j"])[0] == 0
    assert run(capsys, "plot", sig, "--kind", "time", "--out", outs["p"])[0] == 0
    for p in outs.values():
        assert stat.S_IMODE(p.stat().st_mode) == 0o644, p


def _png_text_chunks(data):
    out, i = {}, 8
    while i < len(data):
        n, kind = struct.unpack(">I4s", data[i:i + 8])
        body = data[i + 8:i + 8 + n]
        if kind == b"tEXt":
            k, v = body.split(b"\0", 1)
            out[k.decode()] = v.decode("latin-1")
        elif kind == b"zTXt":
            k, rest = body.split(b"\0", 1)
            out[k.decode()] = zlib.decompress(rest[1:]).decode("latin-1")
        i += 12 + n
    return out


def test_png_and_csv_carry_the_package_version(capsys, tmp_path, sig):
    png = tmp_path / "p.png"
    assert run(capsys, "plot", sig, "--kind", "time", "--out", png)[0] == 0
    assert _png_text_chunks(png.read_bytes())["Software"] == f"gearvib {code_version()}"
    csv = signal_file(tmp_path / "s.csv", 0.05)
    assert f"# gearvib_version={code_version()}" in csv.read_text().splitlines()
    assert load_signals(csv).fs == FS  # the comment line does not disturb the reader


def test_code_version_ignores_a_foreign_repository(tmp_path):
    from gearvib import __version__
    from gearvib.io import _checkout_root

    other = tmp_path / "other-repo"
    (other / ".git").mkdir(parents=True)
    (other / "gearvib").mkdir()
    (other / "pyproject.toml").write_text('[project]\nname = "someone-else"\n')
    assert _checkout_root(other / "gearvib") is None
    (other / "pyproject.toml").write_text('[project]\nname = "gearvib"\n')
    assert _checkout_root(other / "gearvib") == other
    assert code_version().startswith(__version__)


def test_noise_is_one_name_in_every_command():
    """``--noise`` [m/s²] wherever noise is a flag; no command spells it otherwise."""
    from gearvib.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    spellings = {o for p in sub.choices.values() for a in p._actions for o in a.option_strings
                 if "noise" in o and not a.help.startswith("deprecated")}
    assert spellings == {"--noise"}


def test_theta_channels_are_labelled_rad_s2(capsys, tmp_path):
    rc, out, _ = run(capsys, "simulate", "--duration", 0.05, "--out", tmp_path / "s.npz",
                     "--channels", "node4_y,node4_theta", "--json")
    obj = json.loads(out)
    assert rc == 0
    assert list(obj["rms_m_s2"]) == ["node4_y"] and list(obj["rms_rad_s2"]) == ["node4_theta"]


def test_indicator_json_says_the_channel_unit(capsys, tmp_path):
    f = signal_file(tmp_path / "s.npz")
    rc, out, _ = run(capsys, "indicators", f, "--channel", "node4_theta", "--json")
    meta = json.loads(out)["meta"]
    assert rc == 0 and meta["channel_unit"] == "rad/s^2"
    assert meta["units"]["rms"] == "rad/s^2" and meta["units"]["envelope_snr"] == "dB"
    assert meta["units"]["kurtosis"] == "-"


def test_config_show_lists_units_and_run_settings(capsys):
    rc, out, _ = run(capsys, "config", "show")
    assert rc == 0
    assert "length = 0.5  # [m]" in out and "young_modulus = 2" in out
    for line in [ln for ln in out.splitlines() if "=" in ln and not ln.startswith("#")]:
        assert "# [" in line, line  # every parameter has its unit
    for flag in ("--rpm = 500.0  [rpm]", "--duration", "--crack", "--warmup = 1.5  [s]"):
        assert flag in out, flag


def test_negative_number_after_a_flag_is_its_value(capsys, tmp_path):
    rc, _, err = run(capsys, "simulate", "--eccentricity", "-1e-6", "--out",
                     tmp_path / "s.npz")
    assert rc == 2 and "invalid --eccentricity = -1e-06" in err and "[0, 0.001] m" in err


def test_gearbox_size_limit_and_force(capsys, tmp_path, monkeypatch):
    rc, _, err = run(capsys, "simulate", "--duration", 300, "--fs", 20000,
                     "--out", tmp_path / "big.npz")
    assert rc == 2 and "invalid --duration" in err and "--force" in err
    assert "6e+06 samples" in err  # the estimate is printed before the refusal
    import importlib

    # the limit lives with the run record (gearvib.model.run.GearboxRun checks it)
    grun = importlib.import_module("gearvib.model.run")
    monkeypatch.setattr(grun, "MAX_SAMPLES", 100)  # 0.05 s at 10 kHz = 500 samples
    argv = ["simulate", "--duration", 0.05, "--fs", 10000, "--out", tmp_path / "s.npz"]
    assert run(capsys, *argv)[0] == 2
    assert run(capsys, *argv, "--force")[0] == 0
    assert load_signals(tmp_path / "s.npz").time.size == 500


def test_mill_json_gives_every_key_its_unit(capsys, tmp_path):
    rc, out, err = run(capsys, "mill", *MILL_FAST, "--duration", 0.05, "--out",
                       tmp_path / "f.npz", "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert set(obj) - {"units", "out"} <= set(obj["units"])
    assert obj["units"]["power"] == "W" and obj["units"]["drop_height_p95"] == "m"


def test_mill_size_limit_is_a_library_check(tmp_path):
    """The dataset generator and any caller refuse like the CLI (gearvib.mill.limits)."""
    from gearvib.errors import ParameterError
    from gearvib.mill.limits import check_run_size, run_size
    from gearvib.mill.scene import MillScene
    from gearvib.mill.settings import RunSettings

    scene = MillScene.from_operating_point(ball_diameter=0.002)
    settings = RunSettings(duration=0.1)
    with pytest.raises(ParameterError, match="8,640,000 balls") as exc:
        check_run_size(scene, settings)
    assert exc.value.name == "ball_diameter"
    assert check_run_size(scene, settings, force=True)["n_balls"] == 8_640_000
    small = run_size(MillScene(), settings)["n_balls"]
    assert small == 553


def test_mesh_plot_checked_before_work(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    rc, _, err = run(capsys, "mesh", "--plot", blocker / "k.png")
    assert rc == 2 and "invalid --plot" in err


def test_short_record_for_plot_blames_the_record_not_an_untyped_flag(capsys, tmp_path):
    f = tmp_path / "tiny.npz"
    t = np.arange(30) / FS
    np.savez(f, time=t, fs=FS, node4_y=np.sin(1e3 * t))
    rc, _, err = run(capsys, "plot", f, "--kind", "envelope-stft", "--band", 100, 200,
                     "--out", tmp_path / "p.png")
    assert rc == 2 and "channel node4_y of" in err and "30 samples" in err
    assert "invalid --nperseg" not in err
    rc, _, err = run(capsys, "plot", f, "--kind", "spectrogram", "--nperseg", 64,
                     "--out", tmp_path / "p.png")
    assert rc == 2 and "invalid --nperseg = 64" in err  # typed: then the flag is named


def test_mesh_png_carries_the_version(capsys, tmp_path):
    png = tmp_path / "k.png"
    rc, _, err = run(capsys, "mesh", "--plot", png)
    assert rc == 0, err
    assert _png_text_chunks(png.read_bytes())["Software"] == f"gearvib {code_version()}"


def test_a_closed_pipe_ends_the_command_quietly(tiny_dataset):
    """``gearvib dataset info DS | head``: the reader closes the pipe before the command
    writes; the command stops with 141 (128 + SIGPIPE) and prints no traceback or error."""
    import subprocess
    import sys

    r, w = os.pipe()
    os.close(r)  # the reader is gone before the command starts
    try:
        proc = subprocess.run([sys.executable, "-c", "import sys; from gearvib.cli import main; "
                               "sys.exit(main())", "dataset", "info", str(tiny_dataset)],
                              stdout=w, stderr=subprocess.PIPE,
                              text=True, timeout=120, check=False)
    finally:
        os.close(w)
    assert proc.returncode == 141, proc.stderr
    assert "Traceback" not in proc.stderr and "Broken pipe" not in proc.stderr


def test_every_help_text_reads_as_typed():
    """argparse %-formats an argument's help but not a description: a '%%' written for it
    would show doubled. Every command's and subcommand's --help, as the user reads it."""
    import argparse

    from gearvib.cli import build_parser

    def walk(p):
        yield p
        for a in p._actions:  # noqa: SLF001 - argparse keeps its subparsers there
            if isinstance(a, argparse._SubParsersAction):  # noqa: SLF001
                for sp in a.choices.values():
                    yield from walk(sp)

    parsers = list(walk(build_parser()))
    assert len(parsers) > 10
    for p in parsers:
        text = p.format_help()
        assert "%%" not in text, p.prog
        assert "%(" not in text, p.prog


def test_code_version_is_asked_once_per_process(monkeypatch):
    """A run records the commit it started at: git is asked once, however many files are
    written (a commit made during a 15-minute study used to reach the files written after)."""
    import importlib
    import subprocess

    provenance = importlib.import_module("gearvib.io.provenance")  # the module, not the function
    calls = []
    real = subprocess.run

    def counting(*a, **k):
        calls.append(a[0])
        return real(*a, **k)

    provenance.code_version.cache_clear()
    monkeypatch.setattr(provenance.subprocess, "run", counting)
    first = provenance.code_version()
    assert provenance.code_version() == first and provenance.code_version() == first
    assert len(calls) <= 1  # none outside a checkout, one in it
    provenance.code_version.cache_clear()


def _leaf_parsers(p):
    import argparse

    subs = [a for a in p._actions  # noqa: SLF001 - argparse keeps its subparsers there
            if isinstance(a, argparse._SubParsersAction)]  # noqa: SLF001
    if not subs:
        yield p
    for a in subs:
        for sp in a.choices.values():
            yield from _leaf_parsers(sp)


def _examples(text: str):
    """The ``  gearvib ...`` lines of a description, ``\\`` continuations joined, without
    a trailing ``# comment``, ``| pipe`` or ``> redirection``."""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("  gearvib "):
            cmd = lines[i].strip()
            while cmd.endswith("\\") and i + 1 < len(lines):
                i += 1
                cmd = cmd[:-1] + " " + lines[i].strip()
            yield cmd.split("  #")[0].split(" | ")[0].split(" > ")[0]
        i += 1


def test_every_command_teaches_by_examples_that_parse():
    """Each command's --help shows how it is typed, and what it shows is accepted as typed
    (a renamed flag left in an example would fail here)."""
    import shlex

    from gearvib.cli import build_parser

    leaves = list(_leaf_parsers(build_parser()))
    assert len(leaves) >= 15
    for p in leaves:
        examples = list(_examples(p.description or ""))
        own = [c for c in examples if (c + " ").startswith(p.prog + " ")]
        assert own, f"{p.prog} --help shows no example of itself"
        for cmd in examples:
            argv = shlex.split(cmd)[1:]
            try:
                build_parser().parse_args(argv)
            except SystemExit as exc:
                raise AssertionError(f"{p.prog} --help example does not parse: {cmd}") from exc
