"""``gearvib plot``: every kind writes a PNG; bad input exits 2."""

import json

import numpy as np
import pytest

from gearvib.cli import main
from gearvib.io import SignalSet

FS = 20000.0


@pytest.fixture
def sigfile(tmp_path):
    t = np.arange(int(1.5 * FS)) / FS
    x = np.cos(2 * np.pi * 550.0 * t) + 0.1 * np.random.default_rng(0).standard_normal(t.size)
    f = tmp_path / "sig.npz"
    SignalSet(t, FS, {"node4_y": x}, {}).save(f)
    return f


@pytest.mark.parametrize("kind", ["spectrum", "envelope-stft", "spectrogram", "time"])
def test_every_kind_writes_a_png(tmp_path, capsys, sigfile, kind):
    out = tmp_path / f"{kind}.png"
    gear = ["--rpm", "500", "--teeth", "66"] if kind in ("spectrum", "envelope-stft") else []
    rc = main(["plot", str(sigfile), "--kind", kind, "--channel", "node4_y", *gear,
               "--out", str(out), "--json"])
    assert rc == 0
    assert json.loads(capsys.readouterr().out)["out"] == str(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_envelope_stft_with_a_band_needs_no_rpm(tmp_path, sigfile):
    out = tmp_path / "e.png"
    assert main(["plot", str(sigfile), "--band", "300", "800", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000


@pytest.mark.parametrize(
    "extra, name",
    [
        ([], "rpm"),  # envelope-stft, no --band, no rpm in the file
        (["--band", "300", "12000"], "band"),
        (["--channel", "node5_x", "--rpm", "500"], "channel"),
        (["--rpm", "500", "--out", "x.jpg"], "out"),
    ],
)
def test_bad_input_exits_2(tmp_path, capsys, sigfile, extra, name):
    args = ["plot", str(sigfile), "--kind", "envelope-stft", *extra]
    if "--out" not in extra:
        args += ["--out", str(tmp_path / "p.png")]
    assert main(args) == 2
    assert name in capsys.readouterr().err


def test_unknown_kind_is_an_argparse_error(sigfile):
    with pytest.raises(SystemExit) as e:
        main(["plot", str(sigfile), "--kind", "waterfall"])
    assert e.value.code == 2
