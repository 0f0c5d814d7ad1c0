"""Natural frequencies of the gearbox against ROSS's (issue 9, item 6).

tests/model/data/ross_modes.json holds the frequencies ROSS 2.3.0 (an
independent FE rotordynamics code) computes for the same gearbox — two shafts
of 3 Timoshenko elements, gears, motor, mill, 1e8 N/m bearings and a constant
1.5e8 N/m mesh spring along the line of action — written by
``python tools/ross_modes.py``. ROSS is not a test dependency: only its
committed numbers are read here.
"""

import json
from pathlib import Path

import numpy as np

from gearvib.cli import main
from gearvib.model.assembly import assemble
from gearvib.model.modes import natural_frequencies
from gearvib.model.params import GearboxParams, InputShaftParams, OutputShaftParams

ROSS = json.loads((Path(__file__).parent / "data" / "ross_modes.json").read_text())
F_MAX = ROSS["f_max_hz"]


def _compare(ours, ross, rtol):
    ours, ross = np.asarray(ours), np.asarray(ross)
    assert ours.size == ross.size
    rigid = ross < 1.0  # free rotations: ~0 Hz in both, compared absolutely
    np.testing.assert_allclose(ours[rigid], 0.0, atol=1e-3)
    np.testing.assert_allclose(ours[~rigid], ross[~rigid], rtol=rtol)


def test_committed_numbers_name_their_versions():
    assert ROSS["versions"]["ross"] == "2.3.0" and "numpy" in ROSS["versions"]
    assert ROSS["axial_coupling_relative"] < 1e-12  # the removed axial DOF are uncoupled
    assert ROSS["n_dof_without_axial"] == 40  # x, y, θz, φx, φy at 8 nodes, as ours


def test_gearvib_modes_cli_equals_ross_gearbox(capsys):
    """``gearvib modes --mesh-stiffness 1.5e8``: every mode below 3 kHz within 0.1 %."""
    assert main(["modes", "--mesh-stiffness", str(ROSS["mesh_stiffness_n_m"]), "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    f = [m["frequency_hz"] for m in modes if m["frequency_hz"] < F_MAX]
    _compare(f, ROSS["frequencies_hz"], 1e-3)


def test_modes_up_to_10_khz_equal_ross():
    """Beyond the acceptance's 3 kHz: the mesh-torsion mode (3.35 kHz) and the
    higher shaft modes of the same 3-element model, within 0.1 %."""
    ross = np.asarray(ROSS["frequencies_below_10khz_hz"])
    res = natural_frequencies(mesh_stiffness=ROSS["mesh_stiffness_n_m"])
    _compare(res.frequencies[:ross.size], ross, 1e-3)
    mesh_mode = int(np.argmax([e["mesh"] for e in res.energy]))
    assert 3000.0 < ross[mesh_mode] < 3500.0


def test_uncoupled_shafts_equal_ross():
    """Without the mesh the two shafts' bending and torsion modes, each against ROSS."""
    m = assemble()
    f = natural_frequencies(model=m, mesh_stiffness=1e-9).frequencies
    ross = np.sort(ROSS["uncoupled_input_shaft_hz"] + ROSS["uncoupled_output_shaft_hz"])
    _compare(f[f < F_MAX], ross, 1e-3)


def test_condensed_shafts_are_the_issue_s_error():
    """The paper's 24-DOF Guyan variant against the same ROSS model: equal below the
    first bending modes of the shafts, 1.5-3.5 % too high from ~1 kHz, ~25 % from
    2 kHz (the error issue 9 item 6 removes from the default)."""
    p = GearboxParams(input_shaft=InputShaftParams(model="timoshenko_guyan"),
                      output_shaft=OutputShaftParams(model="timoshenko_guyan"))
    ross = np.asarray(ROSS["frequencies_hz"])
    f = natural_frequencies(p, mesh_stiffness=ROSS["mesh_stiffness_n_m"]).frequencies[:ross.size]
    err = f[1:] / ross[1:] - 1
    low, mid, high = ross[1:] < 600, (ross[1:] > 1000) & (ross[1:] < 1500), ross[1:] > 2000
    assert np.all(np.abs(err[low]) < 1e-3)
    assert np.all((err[mid] > 0.015) & (err[mid] < 0.035))
    assert np.all(err[high] > 0.2)
    assert err[~low].min() > 0  # condensation only stiffens (Rayleigh's principle)
