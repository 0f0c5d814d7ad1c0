"""No ``gearvib-yade-*`` folder outlives a Yade run, even a killed or timed-out one.

Runs without Yade: the installation is faked by this Python interpreter and
the driver script by a few lines that sleep past the timeout or kill
themselves, which is what the runner sees of a hung or killed Yade.
"""

import sys
import tempfile

import numpy as np
import pytest

from gearvib.errors import EngineError
from gearvib.mill import yade

SLEEP = "import time\ntime.sleep(60)\n"
KILLED = "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)\n"
OK = ("import sys, numpy as np\n"
      "np.savez(sys.argv[3], x=np.arange(3.0))\n")


@pytest.fixture
def fake_yade(monkeypatch, tmp_path):
    inst = yade.YadeInstallation(python=sys.executable, pythonpath="", launcher=None,
                                 version="fake")
    monkeypatch.setattr(yade, "require_yade", lambda: inst)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    return tmp_path


def _leftovers(folder):
    return sorted(p.name for p in folder.glob("gearvib-yade-*"))


def _run(monkeypatch, source, **kw):
    monkeypatch.setattr(yade, "script_source", lambda: source)
    return yade.run_yade_raw({"a": np.zeros(2)}, {"p": 1}, **kw)


def test_timeout_leaves_no_work_folder(fake_yade, monkeypatch):
    log = fake_yade / "keep" / "run.log"
    with pytest.raises(EngineError, match="timeout of 0.5 s"):
        _run(monkeypatch, SLEEP, timeout=0.5, log_path=log)
    assert _leftovers(fake_yade) == []
    assert log.is_file()  # the log asked for survives


def test_killed_yade_leaves_no_work_folder(fake_yade, monkeypatch):
    with pytest.raises(EngineError, match="exit status -9"):
        _run(monkeypatch, KILLED)
    assert _leftovers(fake_yade) == []


def test_success_returns_output_and_leaves_no_folder(fake_yade, monkeypatch):
    out, info = _run(monkeypatch, OK)
    np.testing.assert_array_equal(out["x"], [0.0, 1.0, 2.0])
    assert _leftovers(fake_yade) == [] and "workdir" not in info


def test_keep_workdir_keeps_it(fake_yade, monkeypatch):
    with pytest.raises(EngineError):
        _run(monkeypatch, KILLED, keep_workdir=True)
    assert len(_leftovers(fake_yade)) == 1


def test_interrupt_leaves_no_work_folder(fake_yade, monkeypatch):
    """Ctrl-C while waiting for Yade: the process group is killed, the folder removed."""
    import subprocess

    real_wait = subprocess.Popen.wait
    calls = {"n": 0}

    def interrupted_wait(self, timeout=None):
        calls["n"] += 1
        if calls["n"] == 1:  # the runner's wait for Yade to finish
            raise KeyboardInterrupt
        return real_wait(self, timeout=timeout)

    monkeypatch.setattr(subprocess.Popen, "wait", interrupted_wait)
    with pytest.raises(KeyboardInterrupt):
        _run(monkeypatch, SLEEP)
    assert _leftovers(fake_yade) == []
