"""The embedded engine against a stored short trajectory (regression reference).

``tests/mill/data/kernel_reference.npz`` was written by
``tools/make_kernel_reference.py`` from the engine *before* the kernel refactor of
issue 13 (item 2: the state passed as records instead of 81 positional arrays);
the commit that made it is stored in the file. It is not a physics reference: the
refactor must not change a single bit of the arithmetic, and the issue asks for
this check explicitly ("add one against a stored short trajectory"). The physics
of the engine is tested elsewhere (conservation laws, analytic impacts, friction).
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "mill" / "data" / "kernel_reference.npz"


def _tool():
    spec = importlib.util.spec_from_file_location(
        "make_kernel_reference", ROOT / "tools" / "make_kernel_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("parallel", [False, True], ids=["serial", "parallel"])
def test_short_trajectory_is_bitwise_the_stored_one(parallel):
    ref = np.load(DATA)
    assert str(ref["commit"]).startswith("7908aa1")
    got = _tool().scenario(parallel=parallel)
    # the scene exercises ball-ball and wall contacts, end walls and flights
    assert ref["ball_contact_count"].sum() > 0 and ref["contact_count"].max() > 0
    assert np.abs(ref["force_ends"][:, 2]).max() > 0 and ref["flight_drops"].size > 0
    names = sorted(set(ref.files) - {"commit", "script"})
    assert set(got) == set(names)
    bad = [k for k in names if not np.array_equal(got[k], ref[k])]
    assert not bad, f"differ from the stored trajectory: {bad}"
