"""Published mill-power correlations, to check the DEM's power draw.

* :func:`bond_power` — Bond's ball-mill power per tonne of balls (F. C. Bond,
  *Crushing and grinding calculations*, Allis-Chalmers 1961; metric form of
  C. A. Rowland & D. M. Kjos, "Rod and ball mills", in *Mineral Processing
  Plant Design*, SME 1980; also Rowland, "Bond's method for selection of ball
  mills", in *Advances in Comminution*, SME 2006)::

      kW_b = 4.879 D^0.3 (3.2 − 3 V_p) φ (1 − 0.1 / 2^(9 − 10 φ))   [kW per tonne of balls]

  with D the diameter inside the liners [m], V_p the fraction of the mill
  volume taken by the ball charge (our F_r) and φ the fraction of critical
  speed (the ball-size term S_s, for D > 3.3 m only, is zero here). In
  imperial units Bond wrote 3.1 D_ft^0.3 per short ton:
  3.1 × 0.3048^-0.3 × 1.1023 = 4.88.
* :func:`torque_arm_power` — the torque-arm model of Hogg & Fuerstenau
  (*Trans. SME/AIME* 252, 1972, 418–423): a charge of mass M whose centre of
  mass lies at r_c from the axis, turned by α from the vertical, draws
  ``P = ω M g r_c sin α``; for a charge filling a circular segment of the
  drum, ``r_c = 4 R sin³β / (3 (2β − sin 2β))`` with the half angle β of the
  segment given by ``(2β − sin 2β) / (2π) = F_r``.

* :func:`morrell_power` — Morrell's C-model of the net power of a tumbling
  mill (S. Morrell, "Power draw of wet tumbling mills and its relationship
  to charge dynamics — Part 2: an empirical approach to modelling of mill
  power draw", *Trans. IMM Sect. C* 105, 1996, C54–C62; also T. J.
  Napier-Munn, S. Morrell, R. D. Morrison, T. Kojovic, *Mineral Comminution
  Circuits*, JKMRC 1996, ch. 3). The shoulder and toe angles of the charge
  come from Morrell's empirical fits to photographs of a laboratory mill with
  a glass end; the power is the rate of potential and kinetic energy given to
  the charge as it turns from the toe to the shoulder. See the function for
  the equations.

Units: SI (W, m, kg, rad/s) unless the name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from gearvib.errors import check_range


def bond_power_per_tonne(diameter: float, fill: float, speed_fraction: float) -> float:
    """Bond's ball-mill power per tonne of balls.

    kW_b = 4.879 D^0.3 (3.2 − 3 V_p) φ (1 − 0.1 / 2^(9 − 10 φ)).

    Parameters
    ----------
    diameter : float
        Mill diameter inside the liners D [m].
    fill : float
        Fraction V_p of the mill volume taken by the ball charge (our F_r), in [0, 1] [-].
    speed_fraction : float
        Fraction φ of the critical speed [-].

    Returns
    -------
    float
        kW_b [kW per metric tonne of balls].

    References
    ----------
    .. [1] F. C. Bond, *Crushing and Grinding Calculations*, Allis-Chalmers
       Manufacturing Co., 1961 (metric form: C. A. Rowland and D. M. Kjos,
       "Rod and ball mills", in *Mineral Processing Plant Design*, SME-AIME,
       1980, 239-278).

    Examples
    --------
    >>> round(bond_power_per_tonne(0.8, 0.3, 0.6), 3)   # the paper's drum, F_r 0.3, 0.6 C_s
    6.218
    >>> round(4.879 * 0.8**0.3 * (3.2 - 0.9) * 0.6 * (1 - 0.1 / 2**3), 3)   # by hand
    6.218
    """
    d = check_range("diameter", diameter, 0.0, None, low_inclusive=False, unit="m")
    vp = check_range("fill", fill, 0.0, 1.0)
    phi = check_range("speed", speed_fraction, 0.0, None)
    return 4.879 * d**0.3 * (3.2 - 3.0 * vp) * phi * (1.0 - 0.1 / 2.0 ** (9.0 - 10.0 * phi))


def bond_power(diameter: float, fill: float, speed_fraction: float, ball_mass: float) -> float:
    """Bond's power draw for a ball charge of ``ball_mass``.

    Parameters
    ----------
    diameter : float
        Mill diameter inside the liners D [m].
    fill : float
        Ball-charge volume fraction V_p [-].
    speed_fraction : float
        Fraction φ of the critical speed [-].
    ball_mass : float
        Mass of the ball charge [kg].

    Returns
    -------
    float
        Power [W] = kW_b [kW/t] × ball_mass [t] × 1000.

    References
    ----------
    .. [1] F. C. Bond, *Crushing and Grinding Calculations*, Allis-Chalmers
       Manufacturing Co., 1961 (metric form: C. A. Rowland and D. M. Kjos,
       "Rod and ball mills", in *Mineral Processing Plant Design*, SME-AIME,
       1980, 239-278).

    Examples
    --------
    One tonne of balls draws kW_b kilowatts:

    >>> bond_power(0.8, 0.3, 0.6, 1000.0) == 1000.0 * bond_power_per_tonne(0.8, 0.3, 0.6)
    True
    """
    return 1000.0 * bond_power_per_tonne(diameter, fill, speed_fraction) * ball_mass / 1000.0


def segment_half_angle(fill: float) -> float:
    """Half angle β of the circular segment filling the fraction ``fill`` of a circle.

    Solves (2β − sin 2β) / (2π) = fill.

    Parameters
    ----------
    fill : float
        Area fraction of the circle, in (0, 1) [-].

    Returns
    -------
    float
        β [rad].

    References
    ----------
    .. [1] R. Hogg and D. W. Fuerstenau, "Power relationships for tumbling
       mills", *Trans. SME/AIME* 252 (1972) 418-423.

    Examples
    --------
    Half the circle is the segment of half angle π/2:

    >>> import math
    >>> math.isclose(segment_half_angle(0.5), math.pi / 2)
    True
    """
    f = check_range("fill", fill, 0.0, 1.0, low_inclusive=False, high_inclusive=False)
    return brentq(lambda b: (2.0 * b - math.sin(2.0 * b)) / (2.0 * math.pi) - f, 1e-9, math.pi)


def segment_centroid_radius(radius: float, fill: float) -> float:
    """Distance r_c = 4 R sin³β / (3 (2β − sin 2β)) of the segment's centroid from the centre.

    Parameters
    ----------
    radius : float
        Circle radius R [m].
    fill : float
        Area fraction of the segment, in (0, 1) [-].

    Returns
    -------
    float
        r_c [m].

    References
    ----------
    .. [1] R. Hogg and D. W. Fuerstenau, "Power relationships for tumbling
       mills", *Trans. SME/AIME* 252 (1972) 418-423.

    Examples
    --------
    A half disc: the textbook centroid 4 R / (3 π):

    >>> import math
    >>> math.isclose(segment_centroid_radius(1.0, 0.5), 4.0 / (3.0 * math.pi))
    True
    """
    b = segment_half_angle(fill)
    return 4.0 * radius * math.sin(b) ** 3 / (3.0 * (2.0 * b - math.sin(2.0 * b)))


def torque_arm_power(omega: float, mass: float, r_c: float, alpha: float,
                     gravity: float = 9.81) -> float:
    """Torque-arm power P = ω M g r_c sin α of a charge held off-centre.

    Parameters
    ----------
    omega : float
        Drum speed ω [rad/s].
    mass : float
        Charge mass M [kg].
    r_c : float
        Distance of the charge's centre of mass from the axis [m].
    alpha : float
        Angle of that centre from the vertical [rad].
    gravity : float
        g [m/s²].

    Returns
    -------
    float
        P [W].

    References
    ----------
    .. [1] R. Hogg and D. W. Fuerstenau, "Power relationships for tumbling
       mills", *Trans. SME/AIME* 252 (1972) 418-423.

    Examples
    --------
    >>> import math
    >>> round(torque_arm_power(3.0, 100.0, 0.2, math.pi / 2, 10.0), 6)   # 3 * 100 * 10 * 0.2
    600.0
    """
    return omega * mass * gravity * r_c * math.sin(alpha)


#: Morrell's calibration of the theoretical charge power to measured net power [-]
MORRELL_K = 1.26


@dataclass(frozen=True)
class MorrellPower:
    """Result of :func:`morrell_power`.

    Attributes
    ----------
    power : float
        Net power of the charge ``k · P_t`` [W].
    theoretical_power : float
        P_t, the rate of potential and kinetic energy given to the charge [W].
    shoulder_angle, toe_angle : float
        θ_S and θ_T in Morrell's convention [rad]: from the horizontal through
        the axis on the rising side, counter-clockwise towards the top (the
        shoulder lies at about 0.5-1.2 rad, the toe below the horizontal on the
        other side at about 3.4-4.1 rad).
    speed_fraction : float
        φ, mill speed over the critical speed sqrt(2 g / D) of the shell [-].
    centrifuged : bool
        φ is at or above Morrell's centrifuging speed 0.35 (3.364 − J).

    Examples
    --------
    >>> p = morrell_power(0.8, 0.4, 0.3, 3.0, 7640.0 * 0.6)
    >>> p.power == MORRELL_K * p.theoretical_power, p.centrifuged
    (True, False)
    """

    power: float
    theoretical_power: float
    shoulder_angle: float
    toe_angle: float
    speed_fraction: float
    centrifuged: bool


def morrell_power(diameter: float, length: float, fill: float, omega: float,
                  charge_density: float, k: float = MORRELL_K,
                  gravity: float = 9.81) -> MorrellPower:
    """Morrell's C-model: net power draw of a dry ball charge [W].

    ``diameter`` D inside the liner [m], ``length`` L [m], ``fill`` J (volume
    fraction of the mill taken by the charge, voids included) [-], ``omega``
    the drum speed [rad/s], ``charge_density`` ρ_c (bulk density of the
    charge, voids included) [kg/m³], ``k`` the calibration factor (1.26,
    Morrell 1996). With r_m = D/2, N_m = ω/2π [rev/s] and φ = ω / sqrt(2g/D)::

        φ_c = φ if φ > 0.35 (3.364 − J) else 0.35 (3.364 − J)
        θ_T = 2.5307 (1.2796 − J) (1 − exp(−19.42 (φ_c − φ))) + π/2
        θ_S = π/2 − (θ_T − π/2) [(0.3386 + 0.1041 φ) + (1.54 − 2.5673 φ) J]
        r̄   = r_m/2 (1 + sqrt(1 − 2πJ / (2π + θ_S − θ_T)))
        t_f = sqrt(2 r̄ (sin θ_S − sin θ_T) / g),  t_c = (2π − θ_T + θ_S) / (2π N_m/2)
        β   = t_c / (t_f + t_c),  r_i = r_m sqrt(1 − 2πβJ / (2π + θ_S − θ_T))
        z   = (1 − J)^0.4532
        P_t = π g L N_m r_m / (3 (r_m − z r_i)) · [2 r_m³ − 3 z r_m² r_i + r_i³ (3z − 2)]
              · ρ_c (sin θ_S − sin θ_T)
              + L ρ_c (N_m r_m π / (r_m − z r_i))³ [(r_m − z r_i)⁴ − r_i⁴ (z − 1)⁴]

    and ``power = k P_t``. The model is for overflow/grate mills with a slurry;
    for a dry charge the slurry-pool term (ρ_p, θ_TO) is zero. Above φ_c the
    charge is centrifuged (θ_S = θ_T = π/2) and only the kinetic term is left.

    Parameters
    ----------
    diameter : float
        Mill diameter D inside the liner [m].
    length : float
        Mill length L [m].
    fill : float
        Charge volume fraction J, voids included, in (0, 0.5] [-].
    omega : float
        Drum speed ω [rad/s].
    charge_density : float
        Bulk density ρ_c of the charge, voids included [kg/m³].
    k : float
        Calibration factor [-] (1.26, Morrell 1996).
    gravity : float
        g [m/s²].

    Returns
    -------
    MorrellPower
        Net and theoretical power [W], shoulder and toe angles [rad].

    References
    ----------
    .. [1] S. Morrell, "Power draw of wet tumbling mills and its relationship
       to charge dynamics - Part 2: an empirical approach to modelling of mill
       power draw", *Trans. IMM Sect. C* 105 (1996) C54-C62.

    Examples
    --------
    The paper's drum at 0.6 of the shell's critical speed sqrt(2 g / D):

    >>> import math
    >>> w = 0.6 * math.sqrt(2 * 9.81 / 0.8)
    >>> p = morrell_power(0.8, 0.4, 0.3, w, 7640.0 * 0.6)
    >>> round(p.speed_fraction, 6), round(p.power)   # [-], [W]
    (0.6, 1148)
    >>> p.shoulder_angle < math.pi / 2 < p.toe_angle
    True
    """
    d = check_range("diameter", diameter, 0.0, None, low_inclusive=False, unit="m")
    length = check_range("length", length, 0.0, None, low_inclusive=False, unit="m")
    j = check_range("fill", fill, 0.0, 0.5, low_inclusive=False)
    w = check_range("omega", omega, 0.0, None, low_inclusive=False, unit="rad/s")
    rho = check_range("charge_density", charge_density, 0.0, None, low_inclusive=False,
                      unit="kg/m^3")
    g = gravity
    rm = 0.5 * d
    nm = w / (2.0 * math.pi)
    phi = w / math.sqrt(2.0 * g / d)
    phi_cent = 0.35 * (3.364 - j)
    phi_c = phi if phi > phi_cent else phi_cent
    t_toe = 2.5307 * (1.2796 - j) * (1.0 - math.exp(-19.42 * (phi_c - phi))) + 0.5 * math.pi
    t_sh = 0.5 * math.pi - (t_toe - 0.5 * math.pi) * ((0.3386 + 0.1041 * phi)
                                                      + (1.54 - 2.5673 * phi) * j)
    span = 2.0 * math.pi + t_sh - t_toe
    lift = math.sin(t_sh) - math.sin(t_toe)
    r_mean = 0.5 * rm * (1.0 + math.sqrt(1.0 - 2.0 * math.pi * j / span))
    t_f = math.sqrt(max(0.0, 2.0 * r_mean * lift / g))
    t_c = (2.0 * math.pi - t_toe + t_sh) / (2.0 * math.pi * 0.5 * nm)
    beta = t_c / (t_f + t_c)
    ri = rm * math.sqrt(1.0 - 2.0 * math.pi * beta * j / span)
    z = (1.0 - j) ** 0.4532
    lever = rm - z * ri
    p_pot = (math.pi * g * length * nm * rm / (3.0 * lever)
             * (2.0 * rm**3 - 3.0 * z * rm**2 * ri + ri**3 * (3.0 * z - 2.0)) * rho * lift)
    p_kin = length * rho * (nm * rm * math.pi / lever) ** 3 * (lever**4 - ri**4 * (z - 1.0) ** 4)
    p_t = p_pot + p_kin
    return MorrellPower(power=k * p_t, theoretical_power=p_t, shoulder_angle=t_sh,
                        toe_angle=t_toe, speed_fraction=phi, centrifuged=phi >= phi_cent)
