"""The unreduced shafts through the Newmark path (issue 9, item 6).

Guyan condensation is exact for static loads (Guyan 1965), so the static
equilibrium ``prepare`` builds must be the same at the 24 observable DOF with
the unreduced (``"timoshenko"``) and the condensed (``"timoshenko_guyan"``)
shafts; the dynamics differ only through the modes the condensation stiffens.
"""

from dataclasses import replace

import numpy as np
import pytest

from gearvib.model import GearboxParams, simulate
from gearvib.model.params import InputShaftParams, MeshParams, OutputShaftParams
from gearvib.model.simulate import prepare

GUYAN = GearboxParams(input_shaft=InputShaftParams(model="timoshenko_guyan"),
                      output_shaft=OutputShaftParams(model="timoshenko_guyan"))
KW = dict(rpm=500.0, duration=0.02, fs=20000.0, crack=0.3)


@pytest.fixture(scope="module")
def problems():
    return prepare(GearboxParams(), **KW), prepare(GUYAN, **KW)


def test_static_equilibrium_is_the_condensed_one(problems):
    exact, guyan = problems
    n = exact.model.n_observed
    assert exact.model.n_dof == 40 and guyan.model.n_dof == 24
    np.testing.assert_allclose(exact.x0[:n], guyan.x0, rtol=1e-9,
                               atol=1e-9 * np.abs(guyan.x0).max())
    np.testing.assert_array_equal(exact.dk, guyan.dk)  # same k(t) - k_m along σ
    np.testing.assert_array_equal(exact.model.sigma[:n], guyan.model.sigma)
    assert np.all(exact.model.sigma[n:] == 0.0)


def test_equilibrium_and_rigid_projection_hold_with_slopes(problems):
    """(K + Δk₀σσᵀ) x₀ = B_e l₀ on all 40 DOF, the slopes' rows included; no
    rigid-body component; the projected load has no net torque on φ_r."""
    m = problems[0].model
    p = problems[0]
    K0 = m.stiffness + p.dk0 * np.outer(m.sigma, m.sigma)
    f = p.B @ p.load0
    np.testing.assert_allclose(K0 @ p.x0, f, atol=1e-9 * np.abs(f).max())
    scale = np.abs(m.rigid_mode).max() * np.abs(m.mass).max() * np.abs(p.x0).max()
    assert abs(m.rigid_mode @ m.mass @ p.x0) < 1e-12 * scale
    np.testing.assert_allclose(m.rigid_mode @ p.B, 0.0, atol=1e-12)
    assert np.abs(p.x0[m.n_observed:]).max() > 0  # the loaded shafts do bend


def test_response_keeps_the_24_channel_contract():
    r = simulate(GearboxParams(), **KW)
    assert r.displacement.shape[1] == 24 and r.acceleration.shape[1] == 24
    assert r.labels == tuple(f"node{n}_{d}" for n in range(1, 9) for d in ("x", "y", "theta"))


def test_low_frequency_response_agrees_with_condensed():
    """A mesh excitation far below the first shaft-bending modes (constant mesh,
    eccentricity at f_rot = 8.3 Hz): both shaft models give the same node4_y
    displacement within 1 % (the condensation error lives above ~900 Hz)."""
    mesh = MeshParams(stiffness_model="square", stiffness_ratio=1.0)
    kw = dict(rpm=500.0, duration=0.24, fs=20000.0, eccentricity=1e-6)
    a = simulate(GearboxParams(mesh=mesh), **kw).channel("node4_y", "displacement")
    b = simulate(replace(GUYAN, mesh=mesh), **kw).channel("node4_y", "displacement")
    assert np.sqrt(np.mean((a - b) ** 2)) < 1e-2 * np.sqrt(np.mean(b**2))
