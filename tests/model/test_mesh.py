"""Gear element: geometry, σ vector (Eq. A14) and mesh stiffness (Eq. 8)."""

import numpy as np
import pytest

from gearvib.model.mesh import (
    base_radius,
    contact_ratio,
    gear_stiffness_matrix,
    geometric_vector,
    line_of_action_angle,
    mesh_frequency,
    mesh_stiffness,
    stiffness_levels,
)

ALPHA = np.deg2rad(20.0)


def test_contact_ratio_hand_computation():
    # m = 2 mm, Z = 66 / 59, α = 20°, h_a = m (Table 3), by hand:
    # r = 66, 59 mm; r_a = 68, 61 mm; r_b = r cos α = 62.0197, 55.4419 mm
    # √(68² - 62.0197²) = 27.8837, √(61² - 55.4419²) = 25.4404, a sin α = 125 x 0.34202 = 42.7525
    # p_b = π m cos α = 5.90437 mm -> ε = (27.8837 + 25.4404 - 42.7525) / 5.90437 = 1.7905
    eps = contact_ratio(0.002, 66, 59, ALPHA)
    assert eps == pytest.approx(1.7905, abs=2e-4)
    assert base_radius(0.002, 66, ALPHA) == pytest.approx(0.0620197, rel=1e-5)


def test_mesh_frequency_paper_value():
    # §4.2: Gmf = 550 Hz
    assert mesh_frequency(teeth=66, rotation_frequency=500 / 60) == pytest.approx(550.0)


def test_square_wave_mean_and_duty():
    eps, km = 1.79, 1.5e8
    k1, k2 = stiffness_levels(km, 1.5, eps)
    assert k2 == pytest.approx(1.5 * k1)
    fm = 550.0
    t = (np.arange(200000) + 0.5) / (200000 * fm) * 10  # 10 mesh periods, midpoints
    k = mesh_stiffness(t, fm, eps, k1, k2)
    assert k.mean() == pytest.approx(km, rel=1e-4)  # Eq. 8 fluctuates around k_m
    assert np.mean(k == k2) == pytest.approx(eps - 1.0, abs=1e-4)  # two pairs for (ε-1) T_m


def test_truncated_series_converges_to_square_wave():
    eps = 1.79
    k1, k2 = stiffness_levels(1.5e8, 1.5, eps)
    t = (np.arange(20000) + 0.5) / 20000 / 550.0
    exact = mesh_stiffness(t, 550.0, eps, k1, k2)
    errs = [np.sqrt(np.mean((mesh_stiffness(t, 550.0, eps, k1, k2, harmonics=n) - exact) ** 2))
            for n in (1, 4, 16, 64)]
    assert all(b < a for a, b in zip(errs, errs[1:], strict=False))
    # first harmonic of a pulse of width d: 2 (K2 - K1) sin(π d) / π (Fourier)
    k = mesh_stiffness(t, 550.0, eps, k1, k2, harmonics=1)
    amp = (k.max() - k.min()) / 2
    assert amp == pytest.approx(2 * (k2 - k1) * np.sin(np.pi * (eps - 1)) / np.pi, rel=1e-6)
    assert k.mean() == pytest.approx(1.5e8, rel=1e-9)


@pytest.mark.parametrize("config", [1, 2])
def test_sigma_kinematics(config):
    rb1, rb2 = 0.062, 0.0554
    s = geometric_vector(rb1, rb2, ALPHA, config, 0.0, 0.0)
    # turning the pinion alone by θ moves its pitch point by R_b1 θ along the normal
    assert abs(s[2]) == pytest.approx(rb1)
    assert abs(s[5]) == pytest.approx(rb2)
    # rolling without deflection: θ_g = -(R_b1 / R_b2) θ_p gives Σ = 0
    x = np.array([0, 0, 1.0, 0, 0, -rb1 / rb2])
    assert s @ x == pytest.approx(0.0, abs=1e-15)
    # a common translation of both gears does not deflect the mesh
    assert s @ np.array([1.0, 0.7, 0, 1.0, 0.7, 0]) == pytest.approx(0.0, abs=1e-15)
    # the line of action makes 90° - α with the line of centres (here global x)
    n = s[:2]
    assert np.linalg.norm(n) == pytest.approx(1.0)
    assert abs(n[0]) == pytest.approx(np.sin(ALPHA))
    assert abs(n[1]) == pytest.approx(np.cos(ALPHA))


def test_sigma_paper_frame_has_no_y():
    s = geometric_vector(0.062, 0.0554, ALPHA, 1, 0.0, None)  # Eq. A14 literally
    np.testing.assert_allclose(s, [1, 0, 0.062, -1, 0, 0.0554])


def test_line_of_action_angle():
    assert line_of_action_angle(ALPHA, 1, 0.0) == pytest.approx(np.pi / 2 - ALPHA)
    assert line_of_action_angle(ALPHA, 2, 0.0) == pytest.approx(-(np.pi / 2 - ALPHA))


def test_gear_matrix_rank_one_psd():
    s = geometric_vector(0.062, 0.0554, ALPHA, 2, 0.0, 0.0)
    K = gear_stiffness_matrix(s, 1.5e8)
    np.testing.assert_allclose(K, K.T)
    ev = np.linalg.eigvalsh(K)
    assert np.sum(ev > 1e-6 * ev.max()) == 1 and ev.min() > -1e-6 * ev.max()
    assert ev.max() == pytest.approx(1.5e8 * (s @ s))


@pytest.mark.parametrize("harmonics", [0, 3])
def test_window_average_is_the_mean_over_the_window(harmonics):
    """Exact window means against brute-force averaging of the point values."""
    from gearvib.model.mesh import mesh_stiffness_average

    eps = 1.79
    k1, k2 = stiffness_levels(1.5e8, 1.5, eps)
    rng = np.random.default_rng(0)
    t = rng.uniform(0, 3.0, 50)  # up to 1650 mesh periods
    w = 7.3e-5
    avg = mesh_stiffness_average(t, w, 550.0, eps, k1, k2, harmonics=harmonics)
    sub = (np.arange(20000) + 0.5) / 20000 - 0.5
    brute = mesh_stiffness(t[:, None] + w * sub[None, :], 550.0, eps, k1, k2,
                           harmonics=harmonics).mean(axis=1)
    np.testing.assert_allclose(avg, brute, rtol=2e-5)
