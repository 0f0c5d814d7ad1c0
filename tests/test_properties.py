"""Property-based tests (hypothesis): random bytes, values and arrays in and out of range.

For every command and the public API: a valid result or
:class:`~gearvib.errors.ParameterError` (exit status 2), never another
exception (a traceback), never a changed input file. Examples are bounded so
the file runs in seconds.
"""

import contextlib
import io
import json
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearvib.cli import main
from gearvib.errors import ParameterError
from gearvib.io import SignalSet, check_output_path, load_mill_forces, load_signals
from gearvib.signals import indicators

FAST = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])
SLOWER = settings(max_examples=12, deadline=None, derandomize=True, database=None,
                  suppress_health_check=[HealthCheck.too_slow])

#: floats in and far out of every range, the non-finite ones included
ANY_FLOAT = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                      st.sampled_from([0.0, -1.0, 1e-300, 1e300, math.nan, -math.inf]))


def cli(*argv: object) -> tuple[int, str, str]:
    """Run ``gearvib`` in-process; (status, stdout, stderr), SystemExit of argparse included."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse: a value that is not a number at all
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def folder():
    with tempfile.TemporaryDirectory() as d:
        yield Path(d)


@pytest.fixture(scope="module")
def good_signal(folder):
    t = np.arange(6000) / 1e4
    x = np.cos(2 * np.pi * 550 * t) + 0.1 * np.random.default_rng(0).standard_normal(t.size)
    return SignalSet(t, 1e4, {"node4_y": x}, {"parameters": {"run": {"rpm": 500.0}}}).save(
        folder / "good.npz")


@pytest.mark.parametrize("suffix", [".npz", ".csv", ".mat", ".wav"])
@FAST
@given(data=st.binary(max_size=600))
def test_random_bytes_never_a_traceback(folder, suffix, data):
    f = folder / f"rnd{suffix}"
    f.write_bytes(data)
    try:
        s = load_signals(f)
    except ParameterError as exc:
        assert str(f) in str(exc) or exc.name == "--fs"
    else:
        assert isinstance(s, SignalSet)
    rc, out, err = cli("indicators", f, "--rpm", 500)
    assert rc in (0, 2) and "Traceback" not in err
    assert f.read_bytes() == data  # the input is never changed


@SLOWER
@given(cut=st.integers(0, 20000), flip=st.integers(0, 20000))
def test_truncated_or_flipped_real_files(folder, good_signal, cut, flip):
    good = good_signal.read_bytes()
    data = bytearray(good[: min(cut, len(good))])
    if data:
        data[flip % len(data)] ^= 0x5A
    f = folder / "cut.npz"
    f.write_bytes(bytes(data))
    with contextlib.suppress(ParameterError):
        load_signals(f)
    with contextlib.suppress(ParameterError):
        load_mill_forces(f)
    rc, _, err = cli("simulate", "--duration", 0.01, "--mill-forces", f,
                     "--out", folder / "o.npz")
    assert rc in (0, 2) and "Traceback" not in err
    assert f.read_bytes() == bytes(data)


@FAST
@given(text=st.one_of(st.binary(max_size=300).map(lambda b: b.decode("latin-1")),
                      st.text(max_size=300),
                      st.sampled_from(["[mill]\nfill = 2\n", "[gearbox]\nx = 1\n",
                                       "[mill.operating]\nfill = nan\n", "mill = 3\n",
                                       "[gearbox.input_gear]\nteeth = 1.5\n"])))
def test_random_config_files(folder, text):
    f = folder / "c.toml"
    f.write_bytes(text.encode("utf-8", "surrogatepass") if text.isascii() else
                  text.encode("latin-1", "replace"))
    before = f.read_bytes()
    rc, _, err = cli("config", "show", "--config", f)
    assert rc in (0, 2) and "Traceback" not in err
    if rc == 2:
        assert "--config" in err or str(f) in err
    assert f.read_bytes() == before


@SLOWER
@given(rpm=ANY_FLOAT, teeth=st.integers(-5, 400), fs=st.one_of(st.none(), ANY_FLOAT),
       band=st.one_of(st.none(), st.tuples(ANY_FLOAT, ANY_FLOAT)))
def test_indicators_flags(folder, good_signal, rpm, teeth, fs, band):
    before = good_signal.read_bytes()
    argv = ["indicators", good_signal, f"--rpm={rpm}", "--teeth", teeth]
    if fs is not None:
        argv.append(f"--fs={fs}")
    if band is not None:
        argv += ["--band", *map(str, band)]  # "--band 0 -1e+16": a negative value
    rc, out, err = cli(*argv)
    assert rc in (0, 2) and "Traceback" not in err, err
    if rc == 2:
        assert "error" in err
    assert good_signal.read_bytes() == before


@SLOWER
@given(kind=st.sampled_from(["time", "spectrum", "spectrogram", "envelope-stft"]),
       rpm=st.one_of(st.none(), ANY_FLOAT), fmax=st.one_of(st.none(), ANY_FLOAT),
       nperseg=st.one_of(st.none(), st.integers(-10, 10**7)))
def test_plot_flags(folder, good_signal, kind, rpm, fmax, nperseg):
    before = good_signal.read_bytes()
    argv = ["plot", good_signal, "--kind", kind, "--out", folder / "p.png"]
    if rpm is not None:
        argv.append(f"--rpm={rpm}")
    if fmax is not None:
        argv.append(f"--fmax={fmax}")
    if nperseg is not None:
        argv += ["--nperseg", nperseg]
    rc, _, err = cli(*argv)
    assert rc in (0, 2) and "Traceback" not in err, err
    assert good_signal.read_bytes() == before


@SLOWER
@given(duration=st.one_of(st.floats(-1, 0.03), st.sampled_from([math.nan, math.inf, 0.0])),
       fs=st.one_of(st.floats(-1e3, 2e4), st.sampled_from([math.nan, 0.0])),
       rpm=st.one_of(st.floats(-1e3, 1e3), st.sampled_from([math.nan, math.inf])),
       crack=ANY_FLOAT, ecc=ANY_FLOAT, noise=ANY_FLOAT)
def test_simulate_flags(folder, duration, fs, rpm, crack, ecc, noise):
    out = folder / "s.npz"
    rc, _, err = cli("simulate", f"--duration={duration}", f"--fs={fs}", f"--rpm={rpm}",
                     f"--crack={crack}", f"--eccentricity={ecc}", f"--noise={noise}",
                     "--out", out)
    assert rc in (0, 2) and "Traceback" not in err, err
    assert not list(folder.glob(".s.npz.*"))  # never a partial (temporary) file left


@FAST
@given(fill=ANY_FLOAT, speed=ANY_FLOAT, d=ANY_FLOAT, fs=ANY_FLOAT)
def test_mill_flags_refused_or_sized_before_work(folder, fill, speed, d, fs):
    # --duration 1e3: any run that got past the checks would take hours; a valid
    # operating point is therefore stopped here by a short --settle of -1.
    rc, _, err = cli("mill", f"--fill={fill}", f"--speed={speed}", f"--ball-diameter={d}",
                     f"--fs={fs}", "--settle=-1", "--duration=1000", "--no-progress",
                     "--out", folder / "f.npz")
    assert rc == 2 and "Traceback" not in err and "invalid" in err


@FAST
@given(x=st.lists(st.one_of(st.floats(-1e6, 1e6), st.sampled_from([math.nan, math.inf])),
                  min_size=0, max_size=300).map(np.array),
       fs=ANY_FLOAT, rpm=ANY_FLOAT, teeth=st.integers(-3, 200))
def test_indicators_api_random_arrays(x, fs, rpm, teeth):
    try:
        res = indicators(x, fs, rotation_frequency=rpm / 60, teeth=teeth)
    except ParameterError:
        return
    assert set(res) and all(isinstance(v, float) for v in res.values())


@FAST
@given(n=st.integers(6000, 8000), fs=st.floats(8e3, 2e4), rpm=st.floats(400, 3000),
       teeth=st.integers(10, 80), seed=st.integers(0, 3))
def test_indicators_api_valid_random_records(n, fs, rpm, teeth, seed):
    x = np.random.default_rng(seed).standard_normal(n)
    try:
        res = indicators(x, fs, rotation_frequency=rpm / 60, teeth=teeth, teeth_mate=59)
    except ParameterError as exc:  # only a record too short / a mesh order too high for fs
        assert exc.name in ("signal", "teeth", "teeth_mate", "band", "mesh_frequency"), exc
        return
    assert res["rms"] == pytest.approx(np.sqrt(np.mean(x**2)))
    assert res["kurtosis"] > 0


@FAST
@given(name=st.text(min_size=0, max_size=30), suffix=st.sampled_from(["", ".npz", ".json",
                                                                       ".PNG", "/"]))
def test_check_output_path_random_names(folder, name, suffix):
    try:
        p = check_output_path(str(folder / name) + suffix, flag="--out",
                              suffixes=(".npz",), inputs=[("FILE", folder / "good.npz")])
    except (ParameterError, ValueError):  # ValueError: a NUL byte in the name (os refuses)
        return
    assert p.suffix.lower() == ".npz" and not p.is_dir()


@SLOWER
@given(k=ANY_FLOAT, count=st.integers(-3, 40))
def test_modes_flags(k, count):
    rc, out, err = cli("modes", f"--mesh-stiffness={k}", "--count", count, "--json")
    assert rc in (0, 2) and "Traceback" not in err, err
    if rc == 2:
        assert "invalid --" in err


@settings(max_examples=6, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(width=ANY_FLOAT, depth=ANY_FLOAT)
def test_mesh_flags(width, depth):
    rc, _, err = cli("mesh", f"--face-width={width}", f"--crack-depth={depth}", "--json")
    assert rc in (0, 2) and "Traceback" not in err, err


@FAST
@given(data=st.one_of(st.binary(max_size=400),
                      st.sampled_from([b"{}", b"[]", b"null", b'{"name": 1}',
                                       b'{"channels": "x", "cases": 3}'])))
def test_random_dataset_folders(folder, data):
    ds = folder / "ds"
    ds.mkdir(exist_ok=True)
    (ds / "dataset.json").write_bytes(data)
    for argv in (["dataset", "info", ds], ["tables", ds]):
        rc, _, err = cli(*argv)
        assert rc in (0, 2) and "Traceback" not in err, err
    assert (ds / "dataset.json").read_bytes() == data


NAMES = st.text(alphabet=st.sampled_from("abcdefghXYZ_ 0123456789()[]"), min_size=1,
                max_size=10).filter(lambda s: s.strip() == s and not s[0].isdigit()
                                    and s.lower() not in ("t", "time", "fs", "meta")
                                    and not s.startswith("Unnamed"))


@FAST
@given(names=st.lists(NAMES, min_size=1, max_size=4, unique_by=str.lower),
       sep=st.sampled_from([",", ";", "\t", "|"]), index=st.booleans(),
       fs=st.sampled_from([100.0, 1000.0, 25600.0]), n=st.integers(3, 60),
       seed=st.integers(0, 9))
def test_pandas_csv_round_trip(folder, names, sep, index, fs, n, seed):
    """Whatever pandas writes (names, delimiter, index column), the reader gives back."""
    import pandas as pd

    rng = np.random.default_rng(seed)
    data = {"time": np.arange(n) / fs}
    data.update({c: rng.normal(size=n) * 10.0 ** rng.integers(-6, 6) for c in names})
    f = folder / "rt.csv"
    pd.DataFrame(data).to_csv(f, sep=sep, index=index)
    s = load_signals(f)
    assert s.fs == pytest.approx(fs, rel=1e-9)
    assert sorted(s.channels) == sorted(names)
    for c in names:
        np.testing.assert_array_equal(s.channel(c), data[c])


@SLOWER
@given(rpm=st.floats(100, 5000), teeth=st.integers(8, 120),
       kind=st.sampled_from(["spectrum", "envelope-stft"]))
def test_in_range_flags_give_a_result_or_a_named_refusal(folder, good_signal, rpm, teeth, kind):
    """Within the flags' own ranges a combination may still be refused (a record too
    short for that speed, a mesh order above the TSA Nyquist order): then by name."""
    rc, out, err = cli("indicators", good_signal, f"--rpm={rpm}", "--teeth", teeth, "--json")
    assert rc in (0, 2) and "Traceback" not in err, err
    if rc == 0:
        assert json.loads(out)["meta"]["rpm"] == pytest.approx(rpm)
    else:
        assert "good.npz" in err or "--teeth" in err or "--rpm" in err, err
    rc, _, err = cli("plot", good_signal, "--kind", kind, f"--rpm={rpm}", "--teeth", teeth,
                     "--out", folder / "q.png")
    assert rc in (0, 2) and "Traceback" not in err, err
