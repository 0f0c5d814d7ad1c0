"""Crack and healthy mesh treated alike (issue 9, item 3) and the model registries (item 4)."""

import warnings

import numpy as np
import pytest

from gearvib.errors import ParameterError
from gearvib.model import GearboxParams, assemble, simulate
from gearvib.model.params import DefectParams, MeshParams
from gearvib.model.registry import (
    CRACK_MODELS,
    MESH_STIFFNESS_MODELS,
    TabulatedMesh,
    WaveformWarning,
)
from gearvib.model.simulate import mesh_stiffness_series

F_ROT = 500 / 60


def _spectra(params, delta=0.3, per_mesh=2048):
    """Power spectra of the healthy k(t) and of the crack's part k_c - k_h over a revolution."""
    m = assemble(params)
    n = 66 * per_mesh
    fs = n * F_ROT
    t = np.arange(n) / fs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveformWarning)
        kh = mesh_stiffness_series(m, t, 500.0, 0.0)
        kc = mesh_stiffness_series(m, t, 500.0, delta)
    f = np.fft.rfftfreq(n, 1 / fs)
    return f, np.abs(np.fft.rfft(kh - kh.mean())) ** 2, np.abs(np.fft.rfft(kc - kh)) ** 2


def _excess(params):
    """Share of the crack's energy beyond twice the healthy mesh's 99 % bandwidth f_B.

    k_c - k_h is the healthy stiffness times a once-per-revolution window: the
    product may reach f_B + (the window's band) <= 2 f_B when the window is
    treated like the mesh. Content beyond is content the mesh model does not have.
    """
    f, ph, pc = _spectra(params)
    f_b = f[np.searchsorted(np.cumsum(ph) / ph.sum(), 0.99)]
    return pc[f > 2.0 * f_b * (1 + 1e-9)].sum() / pc.sum()


def test_default_crack_has_no_content_beyond_the_default_mesh():
    assert _excess(GearboxParams()) < 0.01


def test_old_default_fails_the_same_criterion():
    """1-harmonic square wave with the exact pulse (main before issue 9): the
    crack carries content far beyond what its mesh model has."""
    old = GearboxParams(mesh=MeshParams(stiffness_model="square", stiffness_harmonics=1),
                        defects=DefectParams(crack_model="pulse"))
    assert _excess(old) > 0.02
    consistent = GearboxParams(mesh=MeshParams(stiffness_model="square", stiffness_harmonics=1),
                               defects=DefectParams(crack_model="fourier", fourier_terms=66))
    assert _excess(consistent) < 1e-12


@pytest.mark.parametrize("mesh,crack,terms", [
    ({"stiffness_model": "square", "stiffness_harmonics": 1}, "pulse", 132),
    ({"stiffness_model": "square", "stiffness_harmonics": 0}, "fourier", 132),
    ({"stiffness_model": "square", "stiffness_harmonics": 2}, "fourier", 66),
    ({}, "pulse", 132),
])
def test_inconsistent_combinations_warn(mesh, crack, terms):
    p = GearboxParams(mesh=MeshParams(**mesh),
                      defects=DefectParams(crack_model=crack, fourier_terms=terms))
    with pytest.warns(WaveformWarning):
        simulate(p, duration=0.01, crack=0.3)


def test_consistent_combinations_are_silent():
    for p in (GearboxParams(),
              GearboxParams(mesh=MeshParams(stiffness_model="square", stiffness_harmonics=0),
                            defects=DefectParams(crack_model="pulse")),
              GearboxParams(mesh=MeshParams(stiffness_model="square", stiffness_harmonics=2),
                            defects=DefectParams(crack_model="fourier", fourier_terms=132))):
        with warnings.catch_warnings():
            warnings.simplefilter("error", WaveformWarning)
            simulate(p, duration=0.01, crack=0.3)


def test_geometric_crack_needs_the_tooth_model():
    p = GearboxParams(mesh=MeshParams(stiffness_model="square"))
    with pytest.raises(ParameterError, match="crack-model"):
        simulate(p, duration=0.01, crack=0.3)
    simulate(p, duration=0.01)  # healthy: nothing to refuse


def test_registries_drive_validation():
    assert set(MESH_STIFFNESS_MODELS) == {"potential_energy", "square"}
    assert set(CRACK_MODELS) == {"geometric", "pulse", "fourier", "paper_eq9"}
    for name, spec in {**MESH_STIFFNESS_MODELS, **CRACK_MODELS}.items():
        cls = MeshParams if name in MESH_STIFFNESS_MODELS else DefectParams
        fields = set(cls.__dataclass_fields__)
        assert set(spec.params) <= fields, name
    with pytest.raises(ParameterError, match="stiffness_model"):
        MeshParams(stiffness_model="nope")
    with pytest.raises(ParameterError, match="crack_model"):
        DefectParams(crack_model="nope")


def test_user_table_and_function():
    """A user's k(θ) (function or table) is what the solver sees: a constant k gives
    the static mesh force T / R_b over k exactly like the square wave with K2 = K1."""
    k0 = 1.2e8
    const = simulate(duration=0.02, mesh_stiffness=lambda th: np.full_like(th, k0),
                     eccentricity=0.0)
    assert const.mesh_stiffness == pytest.approx(k0, rel=1e-9)  # round-off of the integral
    sq = simulate(GearboxParams(mesh=MeshParams(stiffness_model="square", mean_stiffness=k0,
                                                stiffness_ratio=1.0)),
                  duration=0.02, eccentricity=0.0)
    scale = np.abs(sq.displacement).max()
    np.testing.assert_allclose(const.displacement, sq.displacement, rtol=0, atol=1e-9 * scale)
    th = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    k = 1.5e8 + 2e7 * np.cos(66 * th)
    r = simulate(duration=0.02, mesh_stiffness=(th, k), eccentricity=0.0)
    assert r.info["stiffness_model"] == "table"
    assert r.mesh_stiffness.min() < 1.33e8 and r.mesh_stiffness.max() > 1.67e8
    with pytest.raises(ParameterError, match="mesh_stiffness"):
        TabulatedMesh.from_table(th[::-1], k, 66)
    with pytest.raises(ParameterError, match="crack-model"):
        simulate(duration=0.01, crack=0.3, mesh_stiffness=(th, k))
