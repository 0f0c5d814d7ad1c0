"""The gear element: geometry, geometric vector σ and mesh stiffness (paper §3.1.1, App. A).

* :func:`base_radius`, :func:`contact_ratio`, :func:`mesh_frequency` — spur
  gear geometry (Table 3: m = 2 mm, α = 20°, Z = 66 / 59).
* :func:`geometric_vector` — σ of Eq. A14 on ``[x_p, y_p, θ_p, x_g, y_g, θ_g]``
  (Eq. 7 / A11), rotated from the paper's mesh frame (X_o along the line of
  action, Eqs. A7-A8) into the global frame (x horizontal, y up).
* :func:`gear_stiffness_matrix` — K_gear = k σσᵀ (Eqs. 2-5, A18).
* :func:`mesh_stiffness` — the square wave of Eq. 8 with K1/K2 around k_m.
"""

from __future__ import annotations

import numpy as np

from gearvib.errors import ParameterError
from gearvib.gearing import mesh_frequency  # noqa: F401  (re-exported: the one mesh frequency)


def pitch_radius(module: float, teeth: int) -> float:
    """Pitch (reference) radius r = m Z / 2 [m].

    Parameters
    ----------
    module : float
        Module m [m].
    teeth : int
        Number of teeth Z [-].

    Returns
    -------
    float
        r [m].

    References
    ----------
    .. [1] ISO 21771:2007, *Gears - Cylindrical involute gears and gear pairs
       - Concepts and geometry*.

    Examples
    --------
    The paper's 66-tooth gear of module 2 mm (Table 3 lists 66 mm as R_b):

    >>> pitch_radius(0.002, 66)
    0.066
    """
    return module * teeth / 2.0


def base_radius(module: float, teeth: int, pressure_angle: float) -> float:
    """Base-circle radius R_b = m Z cos α / 2 [m].

    Parameters
    ----------
    module : float
        Module m [m].
    teeth : int
        Number of teeth Z [-].
    pressure_angle : float
        Pressure angle α [rad].

    Returns
    -------
    float
        R_b [m].

    References
    ----------
    .. [1] ISO 21771:2007, *Gears - Cylindrical involute gears and gear pairs
       - Concepts and geometry*.

    Examples
    --------
    >>> import math
    >>> round(float(base_radius(0.002, 66, math.radians(20.0))), 6)
    0.06202
    """
    return module * teeth * np.cos(pressure_angle) / 2.0


def contact_ratio(
    module: float, teeth_1: int, teeth_2: int, pressure_angle: float, addendum: float = 1.0
) -> float:
    """Transverse contact ratio ε of an external spur pair at standard centre distance [-].

    ε = [√(r_a1² - r_b1²) + √(r_a2² - r_b2²) - a sin α] / (π m cos α),
    r_a = r + h_a*·m, r_b = r cos α, a = r_1 + r_2.

    Parameters
    ----------
    module : float
        Module m [m].
    teeth_1, teeth_2 : int
        Teeth of the two gears [-].
    pressure_angle : float
        α [rad].
    addendum : float
        Addendum coefficient h_a* [-].

    Returns
    -------
    float
        ε [-].

    References
    ----------
    .. [1] ISO 21771:2007, *Gears - Cylindrical involute gears and gear pairs
       - Concepts and geometry*.

    Examples
    --------
    The paper's 66/59 pair, 20°, full-depth teeth: between one and two pairs in mesh.

    >>> import math
    >>> round(contact_ratio(0.002, 66, 59, math.radians(20.0)), 4)
    1.7906
    """
    r1, r2 = pitch_radius(module, teeth_1), pitch_radius(module, teeth_2)
    rb1, rb2 = r1 * np.cos(pressure_angle), r2 * np.cos(pressure_angle)
    ra1, ra2 = r1 + addendum * module, r2 + addendum * module
    a = r1 + r2
    path = np.sqrt(ra1**2 - rb1**2) + np.sqrt(ra2**2 - rb2**2) - a * np.sin(pressure_angle)
    return float(path / (np.pi * module * np.cos(pressure_angle)))




def stiffness_levels(mean: float, ratio: float, eps: float) -> tuple[float, float]:
    """One-pair and two-pair stiffness (K1, K2) of the Eq. 8 square wave.

    K2 = ratio·K1 during the fraction ε - 1 of each mesh period and K1 during
    2 - ε, with mean k_m = (ε - 1) K2 + (2 - ε) K1. Needs 1 <= ε < 2.

    Parameters
    ----------
    mean : float
        Mean mesh stiffness k_m [N/m].
    ratio : float
        K2 / K1 [-].
    eps : float
        Contact ratio ε, in [1, 2) [-].

    Returns
    -------
    k1, k2 : float
        [N/m].

    References
    ----------
    .. [1] F. Chaari, T. Fakhfakh and M. Haddar, "Analytical modelling of spur
       gear tooth crack and influence on gearmesh stiffness", *Eur. J. Mech.
       A/Solids* 28 (2009) 461-468, doi:10.1016/j.euromechsol.2008.10.001.

    Examples
    --------
    >>> k1, k2 = stiffness_levels(1.5e8, 1.5, 1.7906)
    >>> round(k1 / 1e8, 4), round(k2 / k1, 12)
    (1.075, 1.5)
    >>> round((0.7906 * k2 + (2 - 1.7906) * k1) / 1e8, 12)   # the mean is k_m
    1.5
    """
    if not (1.0 <= eps < 2.0):
        raise ParameterError("contact ratio", eps, "must lie in [1, 2) for the Eq. 8 square wave")
    k1 = mean / (ratio * (eps - 1.0) + 2.0 - eps)
    return float(k1), float(ratio * k1)


def mesh_stiffness(
    t: np.ndarray,
    mesh_freq: float,
    eps: float,
    k1: float,
    k2: float,
    phase: float = 0.0,
    harmonics: int = 0,
) -> np.ndarray:
    """Mesh stiffness of Eq. 8 [N/m] at times ``t`` [s].

    With τ = frac(t·f_m + phase) and d = ε - 1: K2 (two pairs) for τ < d, K1
    (one pair) otherwise. ``phase`` is a fraction of a mesh period [-].
    ``harmonics`` = N > 0 gives instead the square wave's Fourier series
    truncated after N harmonics (as Eq. 9 does for the crack):
    k_m + (K2 - K1) Σ_{n=1}^{N} 2 sin(nπd)/(nπ) cos(2πn(τ - d/2)).

    Parameters
    ----------
    t : numpy.ndarray
        Times [s].
    mesh_freq : float
        Mesh frequency f_m [Hz].
    eps : float
        Contact ratio ε [-].
    k1, k2 : float
        One- and two-pair stiffness [N/m].
    phase : float
        Fraction of a mesh period [-].
    harmonics : int
        0: the square wave; N > 0: its Fourier series to N harmonics [-].

    Returns
    -------
    numpy.ndarray
        k(t) [N/m].

    References
    ----------
    .. [1] F. Chaari, T. Fakhfakh and M. Haddar, "Analytical modelling of spur
       gear tooth crack and influence on gearmesh stiffness", *Eur. J. Mech.
       A/Solids* 28 (2009) 461-468, doi:10.1016/j.euromechsol.2008.10.001.

    Examples
    --------
    Two pairs carry the load during ε - 1 = 79 % of the period; the mean is k_m:

    >>> import numpy as np
    >>> k1, k2 = stiffness_levels(1.5e8, 1.5, 1.7906)
    >>> t = np.arange(1000) / 1000 / 550.0
    >>> k = mesh_stiffness(t, 550.0, 1.7906, k1, k2)
    >>> round(float(np.mean(k == k2)), 2), round(float(k.mean()) / 1e8, 3)
    (0.79, 1.5)
    """
    d = eps - 1.0
    tau = np.mod(np.asarray(t, dtype=float) * mesh_freq + phase, 1.0)
    if harmonics <= 0:
        return np.where(tau < d, k2, k1)
    out = np.full(tau.shape, d * k2 + (1.0 - d) * k1)
    for n in range(1, harmonics + 1):
        out += (k2 - k1) * 2.0 * np.sin(n * np.pi * d) / (n * np.pi) * np.cos(
            2.0 * np.pi * n * (tau - d / 2.0))
    return out


def mesh_stiffness_average(
    t: np.ndarray,
    window: float,
    mesh_freq: float,
    eps: float,
    k1: float,
    k2: float,
    phase: float = 0.0,
    harmonics: int = 0,
) -> np.ndarray:
    """Exact mean of :func:`mesh_stiffness` over [t - w/2, t + w/2] [N/m].

    Square wave: from its integral G(u) = n k_m + K2 min(τ, d) + K1 max(τ - d, 0)
    (u = t f_m + phase = n + τ). Fourier series: each harmonic is scaled by
    sinc(n f_m w). ``window`` w [s]; 0 gives the point values.

    Parameters
    ----------
    t : numpy.ndarray
        Window centres [s].
    window : float
        Window length w [s].
    mesh_freq : float
        Mesh frequency f_m [Hz].
    eps : float
        Contact ratio ε [-].
    k1, k2 : float
        One- and two-pair stiffness [N/m].
    phase : float
        Fraction of a mesh period [-].
    harmonics : int
        As :func:`mesh_stiffness`.

    Returns
    -------
    numpy.ndarray
        Window means of k [N/m].

    Examples
    --------
    Over one whole mesh period the mean is exactly k_m:

    >>> import numpy as np
    >>> k1, k2 = stiffness_levels(1.5e8, 1.5, 1.7906)
    >>> mesh_stiffness_average(np.array([0.3]), 1 / 550.0, 550.0, 1.7906, k1, k2).round(3)
    array([1.5e+08])
    """
    t = np.asarray(t, dtype=float)
    if window <= 0.0:
        return mesh_stiffness(t, mesh_freq, eps, k1, k2, phase, harmonics)
    d = eps - 1.0
    if harmonics > 0:
        tau = np.mod(t * mesh_freq + phase, 1.0)
        out = np.full(tau.shape, d * k2 + (1.0 - d) * k1)
        for n in range(1, harmonics + 1):
            out += (k2 - k1) * 2.0 * np.sin(n * np.pi * d) / (n * np.pi) * np.sinc(
                n * mesh_freq * window) * np.cos(2.0 * np.pi * n * (tau - d / 2.0))
        return out
    km = d * k2 + (1.0 - d) * k1

    def integral(u: np.ndarray) -> np.ndarray:
        n = np.floor(u)
        tau = u - n
        return n * km + k2 * np.minimum(tau, d) + k1 * np.maximum(tau - d, 0.0)

    u = t * mesh_freq + phase
    du = window * mesh_freq
    # shift to the current period to keep the difference accurate for large u
    base = np.floor(u - du / 2.0)
    return (integral(u + du / 2.0 - base) - integral(u - du / 2.0 - base)) / du


def line_of_action_angle(
    pressure_angle: float, configuration: int, centre_line_angle: float = 0.0
) -> float:
    """Angle ψ of the line of action (the paper's X_o axis) from global x [rad].

    In the paper's frame (Eqs. A3-A5) the pitch point I lies at
    N_1 - I = (μ_1, λ_1), N_2 - I = (μ_2, λ_2): configuration 1 puts the line
    of centres N_1→N_2 at -(π/2 - α) from X_o, configuration 2 at +(π/2 - α).
    Rotating so that the line of centres lies at ``centre_line_angle`` gives
    ψ = centre_line_angle ± (π/2 - α) (+ for configuration 1).

    Parameters
    ----------
    pressure_angle : float
        α [rad].
    configuration : int
        1 or 2 (Table 2).
    centre_line_angle : float
        Angle of the line of centres from global x [rad].

    Returns
    -------
    float
        ψ [rad].

    Examples
    --------
    Shafts side by side (line of centres horizontal), α = 20°: the line of
    action is 70° from the horizontal.

    >>> import math
    >>> round(math.degrees(line_of_action_angle(math.radians(20.0), 1)), 9)
    70.0
    >>> round(math.degrees(line_of_action_angle(math.radians(20.0), 2)), 9)
    -70.0
    """
    sign = 1.0 if configuration == 1 else -1.0
    return centre_line_angle + sign * (np.pi / 2.0 - pressure_angle)


def geometric_vector(
    rb_pinion: float,
    rb_wheel: float,
    pressure_angle: float,
    configuration: int = 1,
    helix_angle: float = 0.0,
    centre_line_angle: float | None = None,
) -> np.ndarray:
    """Geometric vector σ of the mesh on ``[x_p, y_p, θ_p, x_g, y_g, θ_g]`` (Eq. A14).

    Paper frame: σ = [c, 0, λ_1 c, -c, 0, -λ_2 c], c = cos β, with
    λ_1 = R_b1, λ_2 = -R_b2 (configuration 1, Eq. A4) or λ_1 = -R_b1,
    λ_2 = R_b2 (configuration 2). The deflection of the mesh is Σ = σᵀ X
    (Eq. A12), positive in compression.

    With ``centre_line_angle`` (rad) the translation part is rotated from the
    paper's X_o (line of action) into the global frame: [c cos ψ, c sin ψ]
    (:func:`line_of_action_angle`). ``None`` keeps the paper's frame
    literally (ψ = 0: the y DOF then do not see the mesh at all).
    Radii in m, angles in rad; σ in [-] (translations) and [m] (rotations).

    Parameters
    ----------
    rb_pinion, rb_wheel : float
        Base radii R_b1, R_b2 [m].
    pressure_angle : float
        α [rad].
    configuration : int
        1 or 2 (Table 2).
    helix_angle : float
        β [rad].
    centre_line_angle : float or None
        Angle of the line of centres from global x [rad]; ``None``: paper frame.

    Returns
    -------
    numpy.ndarray
        σ, shape (6,) [-, m].

    Examples
    --------
    Paper frame, configuration 1: σ = [1, 0, R_b1, -1, 0, R_b2] for a spur pair.

    >>> import numpy as np
    >>> geometric_vector(0.062, 0.0554, np.radians(20.0), 1)
    array([ 1.    ,  0.    ,  0.062 , -1.    , -0.    ,  0.0554])
    """
    if configuration not in (1, 2):
        raise ParameterError("mesh.configuration", configuration, "must be 1 or 2")
    c = np.cos(helix_angle)
    lam1, lam2 = (rb_pinion, -rb_wheel) if configuration == 1 else (-rb_pinion, rb_wheel)
    psi = 0.0 if centre_line_angle is None else line_of_action_angle(
        pressure_angle, configuration, centre_line_angle)
    cx, cy = c * np.cos(psi), c * np.sin(psi)
    return np.array([cx, cy, lam1 * c, -cx, -cy, -lam2 * c])


def gear_stiffness_matrix(sigma: np.ndarray, k: float) -> np.ndarray:
    """Mesh stiffness matrix K_gear = k σσᵀ (Eqs. 3, 5, A18): 6x6, rank one.

    Parameters
    ----------
    sigma : numpy.ndarray
        Geometric vector σ (6,) [-, m] (:func:`geometric_vector`).
    k : float
        Mesh stiffness [N/m].

    Returns
    -------
    numpy.ndarray
        (6, 6) [N/m, N, N·m].

    Examples
    --------
    Symmetric, rank one; a rigid rotation of both gears that rolls the pitch
    circles (R_b1 θ_p = -R_b2 θ_g in configuration 1) loads nothing:

    >>> import numpy as np
    >>> s = geometric_vector(0.062, 0.0554, np.radians(20.0), 1)
    >>> K = gear_stiffness_matrix(s, 1.5e8)
    >>> bool(np.allclose(K, K.T)), int(np.linalg.matrix_rank(K))
    (True, 1)
    >>> x = np.array([0.0, 0.0, 1 / 0.062, 0.0, 0.0, -1 / 0.0554])
    >>> bool(abs(x @ K @ x) < 1e-3)
    True
    """
    s = np.asarray(sigma, dtype=float)
    return k * np.outer(s, s)
