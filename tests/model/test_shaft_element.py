"""Shaft elements against the exact Timoshenko beam and two-inertia torsion."""

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

from gearvib.model.params import ShaftParams
from gearvib.model.shaft_element import (
    assemble_shaft,
    guyan_condense,
    paper_appendix_b_element,
    plane_dofs,
    section_properties,
    shaft_matrices,
    shaft_node_positions,
    timoshenko_shaft_element,
    torsion_element,
)

SHAFT = ShaftParams()  # Table 4: L = 0.5 m, r = 18 mm, steel, unreduced Timoshenko
GUYAN = ShaftParams(model="timoshenko_guyan")  # the slopes condensed (paper's 3 DOF/node)
SEC = section_properties(SHAFT)


def _beam_constants(sec):
    return (sec.density * sec.area, sec.density * sec.second_moment,
            sec.young_modulus * sec.second_moment,
            sec.shear_coefficient * sec.shear_modulus * sec.area)


def exact_pinned_pinned(n, L, sec):
    """n-th frequency [Hz] of a simply supported Timoshenko beam.

    w = W sin(kz), ψ = Ψ cos(kz), k = nπ/L in  κGA(w'' - ψ') = ρA ẅ,
    EIψ'' + κGA(w' - ψ) = ρI ψ̈  gives
    (ρAω² - κGAk²)(ρIω² - EIk² - κGA) - (κGAk)² = 0; lower root.
    """
    rA, rI, EI, kGA = _beam_constants(sec)
    k = n * np.pi / L
    a = rA * rI
    b = -(rA * (EI * k**2 + kGA) + rI * kGA * k**2)
    c = kGA * k**2 * (EI * k**2 + kGA) - (kGA * k) ** 2
    w2 = (-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return np.sqrt(w2) / (2 * np.pi)


def _free_free_det(omega, L, sec):
    """Determinant of the free-free boundary conditions (real basis).

    s² roots of (κGA s² + ρAω²)(EI s² - κGA + ρIω²) + (κGA s)² = 0:
    s² = a² > 0 and s² = -b² < 0 below the shear cut-off. Basis
    w = cosh, sinh (ψ = r sinh, r cosh with r = (κGA a² + ρAω²)/(κGA a)) and
    w = cos, sin (ψ = q sin, -q cos with q = (ρAω² - κGA b²)/(κGA b)).
    Free ends: moment EIψ' = 0 and shear κGA(w' - ψ) = 0 at z = 0, L.
    """
    rA, rI, EI, kGA = _beam_constants(sec)
    w2 = omega**2
    A2 = EI * kGA
    B2 = kGA * (rI * w2 - kGA) + rA * w2 * EI + kGA**2
    C2 = rA * w2 * (rI * w2 - kGA)
    disc = np.sqrt(B2 * B2 - 4 * A2 * C2)
    s2 = np.array([(-B2 + disc) / (2 * A2), (-B2 - disc) / (2 * A2)])
    a, b = np.sqrt(s2[0]), np.sqrt(-s2[1])
    r = (kGA * a * a + rA * w2) / (kGA * a)
    q = (rA * w2 - kGA * b * b) / (kGA * b)

    def rows(z):
        ch, sh, co, si = np.cosh(a * z), np.sinh(a * z), np.cos(b * z), np.sin(b * z)
        # columns: cosh, sinh, cos, sin basis functions
        psi_d = [r * a * ch, r * a * sh, q * b * co, q * b * si]  # ψ'
        wd_minus_psi = [a * sh - r * sh, a * ch - r * ch, -b * si - q * si, b * co + q * co]
        return [psi_d, wd_minus_psi]

    D = np.array(rows(0.0) + rows(L))
    D /= np.abs(D).max(axis=1, keepdims=True)
    return np.linalg.det(D)


def exact_free_free(count, L, sec):
    """Lowest ``count`` elastic free-free Timoshenko frequencies [Hz] (root scan)."""
    ws = np.linspace(2 * np.pi * 10.0, 2 * np.pi * 40000.0, 40000)
    d = np.array([_free_free_det(w, L, sec) for w in ws])
    roots = []
    for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
        roots.append(brentq(_free_free_det, ws[i], ws[i + 1], args=(L, sec)) / (2 * np.pi))
        if len(roots) == count:
            break
    return np.array(roots)


def _planar_x(M, K, nnode, keep):
    """x-z bending plane: x of the nodes in ``keep`` (others pinned), all slopes φx."""
    idx = plane_dofs(nnode, M.shape[0], "x")
    idx = np.r_[idx[list(keep)], idx[nnode:]]
    return M[np.ix_(idx, idx)], K[np.ix_(idx, idx)]


def _freqs(M, K):
    w2 = eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)


def test_element_matrices_symmetric_and_definite():
    M, K = timoshenko_shaft_element(0.1, SEC)
    np.testing.assert_allclose(M, M.T, atol=0)
    np.testing.assert_allclose(K, K.T, atol=0)
    assert np.linalg.eigvalsh(M).min() > 0
    ev = np.linalg.eigvalsh(K)
    # free element: 2 translations + 2 tilts + 1 spin = 5 rigid-body modes
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 5
    assert ev.min() > -1e-9 * ev.max()
    Mp, Kp = paper_appendix_b_element(0.1, SEC)
    np.testing.assert_allclose(Mp, Mp.T)
    assert np.linalg.eigvalsh(Mp).min() > 0


def test_element_rigid_modes_are_rigid_motions():
    """Rigid translation, tilt (w = z, φ = 1) and spin cost no strain energy."""
    L = 0.2
    _, K = timoshenko_shaft_element(L, SEC)
    tilt_x = np.zeros(10)
    tilt_x[[3, 8]] = 1.0  # φx = 1 at both nodes
    tilt_x[5] = L  # x2 = L
    for v in (np.r_[1, 0, 0, 0, 0, 1, 0, 0, 0, 0], np.r_[0, 0, 1, 0, 0, 0, 0, 1, 0, 0], tilt_x):
        assert abs(v @ K @ v) < 1e-9 * np.abs(K).max()


@pytest.mark.parametrize("shaft,size", [(GUYAN, 12), (SHAFT, 20)])
def test_shaft_keeps_five_rigid_modes(shaft, size):
    """Condensed (12 DOF) or unreduced (12 observable + 8 slopes) shaft of 3 elements."""
    M, K, z = shaft_matrices(shaft)
    assert M.shape == (size, size) and np.allclose(z, [0, 0.15, 0.3, 0.5])
    ev = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 5
    assert np.linalg.eigvalsh(M).min() > 0
    # total translational mass is the shaft's mass ρ A L (a rigid translation)
    e = np.zeros(size)
    e[0:12:3] = 1.0
    assert e @ M @ e == pytest.approx(SEC.density * SEC.area * 0.5, rel=1e-12)


def test_unreduced_shaft_is_the_assembled_element_reordered():
    """``shaft_matrices`` of the default model is the node-by-node assembly, with
    [x, y, θz] of every node first and [φx, φy] after (a permutation, nothing lost)."""
    M, K, z = shaft_matrices(SHAFT)
    Ma, Ka, _ = assemble_shaft(z, SEC)
    order = [5 * i + j for i in range(4) for j in range(3)] + [5 * i + j for i in range(4)
                                                               for j in (3, 4)]
    np.testing.assert_array_equal(M, Ma[np.ix_(order, order)])
    np.testing.assert_array_equal(K, Ka[np.ix_(order, order)])


def test_node_positions_put_the_gear_on_a_node():
    for n in (2, 3, 6, 11):
        z = shaft_node_positions(0.5, 0.3, n)
        assert z.size == n + 1 and z[0] == 0 and z[-1] == 0.5
        assert np.any(np.isclose(z, 0.3))


@pytest.mark.parametrize("n_el", [40])
def test_pinned_pinned_converges_to_exact_timoshenko(n_el):
    z = np.linspace(0, SHAFT.length, n_el + 1)
    M, K, _ = shaft_matrices(SHAFT, positions=z)
    interior = range(1, n_el)  # bearings: x = 0 at both ends, slopes free
    Mx, Kx = _planar_x(M, K, n_el + 1, interior)
    f = _freqs(Mx, Kx)[:4]
    exact = np.array([exact_pinned_pinned(n, SHAFT.length, SEC) for n in range(1, 5)])
    np.testing.assert_allclose(f, exact, rtol=5e-3)
    # and the error shrinks with refinement
    z = np.linspace(0, SHAFT.length, 9)
    Mc, Kc, _ = shaft_matrices(SHAFT, positions=z)
    fc = _freqs(*_planar_x(Mc, Kc, 9, range(1, 8)))[:4]
    assert np.all(np.abs(fc / exact - 1) >= np.abs(f / exact - 1) - 1e-6)


def test_free_free_converges_to_exact_timoshenko():
    n_el = 40
    z = np.linspace(0, SHAFT.length, n_el + 1)
    M, K, _ = shaft_matrices(SHAFT, positions=z)
    f = _freqs(*_planar_x(M, K, n_el + 1, range(n_el + 1)))
    assert np.all(f[:2] < 1.0)  # translation and tilt
    exact = exact_free_free(3, SHAFT.length, SEC)
    np.testing.assert_allclose(f[2:5], exact, rtol=5e-3)


def test_unreduced_element_also_converges():
    n_el = 20
    z = np.linspace(0, SHAFT.length, n_el + 1)
    M, K, ndof = assemble_shaft(z, SEC)
    keep = [5 * i for i in range(1, n_el)] + [5 * i + 3 for i in range(n_el + 1)]
    f = _freqs(M[np.ix_(keep, keep)], K[np.ix_(keep, keep)])[:3]
    exact = np.array([exact_pinned_pinned(n, SHAFT.length, SEC) for n in range(1, 4)])
    np.testing.assert_allclose(f, exact, rtol=5e-3)


def test_torsion_two_inertias_on_massless_shaft():
    sec = section_properties(ShaftParams())
    from dataclasses import replace

    massless = replace(sec, density=0.0)
    L, J1, J2 = 0.5, 0.00125, 0.007
    M, K = torsion_element(L, massless)
    M = M + np.diag([J1, J2])
    f = _freqs(M, K)
    GJ = sec.shear_modulus * sec.polar_moment
    expected = np.sqrt(GJ / L * (1 / J1 + 1 / J2)) / (2 * np.pi)
    assert f[0] == pytest.approx(0.0, abs=1e-6)
    assert f[1] == pytest.approx(expected, rel=1e-12)


def test_guyan_is_exact_for_static_loads():
    """Condensation keeps the static flexibility: cantilever tip deflection.

    Timoshenko cantilever under tip load P: δ = P L³/(3EI) + P L/(κGA).
    """
    n_el = 4
    z = np.linspace(0, SHAFT.length, n_el + 1)
    M, K, _ = assemble_shaft(z, SEC)
    masters = np.array([5 * i + j for i in range(n_el + 1) for j in range(3)])
    _, Kr, _ = guyan_condense(M, K, masters)
    # clamp node 0 fully: needs slope fixed, so use the unreduced K for reference
    free = np.arange(5, K.shape[0])
    F = np.zeros(K.shape[0])
    F[5 * n_el] = 1.0
    d = np.linalg.solve(K[np.ix_(free, free)], F[free])
    L, EI = SHAFT.length, SEC.young_modulus * SEC.second_moment
    kGA = SEC.shear_coefficient * SEC.shear_modulus * SEC.area
    assert d[-5] == pytest.approx(L**3 / (3 * EI) + L / kGA, rel=1e-10)
    # pinned-pinned midspan load on the condensed model: δ = PL³/(48EI) + PL/(4κGA)
    idx = np.array([3 * i for i in range(1, n_el)])
    Fx = np.zeros(idx.size)
    Fx[(n_el // 2) - 1] = 1.0
    dx = np.linalg.solve(Kr[np.ix_(idx, idx)], Fx)
    assert dx[(n_el // 2) - 1] == pytest.approx(L**3 / (48 * EI) + L / (4 * kGA), rel=1e-10)


@pytest.mark.parametrize("mass,expected", [(0.0, (277.46, 1011.87)), (2.5, (189.711, 934.049))])
def test_thirty_elements_match_the_timoshenko_continuum_on_bearings(mass, expected):
    """Issue 9: the shaft as the gearbox builds it (shaft_matrices, 30 elements) on
    1e8 N/m bearings at both ends, bare or with 2.5 kg at 0.3 m, against the exact
    Timoshenko continuum values of the issue (x-plane bending), within 0.05 %."""
    import scipy.linalg

    from gearvib.model.params import ShaftParams
    from gearvib.model.shaft_element import shaft_matrices

    M, K, z = shaft_matrices(ShaftParams(n_elements=30))
    idx = plane_dofs(z.size, M.shape[0], "x")  # x of every node, then the slopes φx
    M, K = M[np.ix_(idx, idx)].copy(), K[np.ix_(idx, idx)].copy()
    for end in (int(np.argmin(z)), int(np.argmax(z))):
        K[end, end] += 1e8
    if mass:
        i = int(np.argmin(np.abs(z - 0.3)))
        M[i, i] += mass
    f = np.sqrt(np.abs(scipy.linalg.eigh(K, M, eigvals_only=True))) / (2 * np.pi)
    np.testing.assert_allclose(f[:2], expected, rtol=5e-4)
