"""The mill scene: drum, liner, material and operating point (paper Table 5, §2.3).

:class:`MillScene` is the single description of a ball-mill simulation that
*both* engines (the embedded numba engine and Yade) run. It is a frozen,
default-constructible dataclass made of small frozen dataclasses, each field
with its unit, so that it is also the ``[mill]`` section of the TOML
configuration (``gearvib config show``).

Frame and sign conventions (shared by every part of :mod:`gearvib.mill`):

* lab frame: x horizontal, y vertically up, z along the drum axis; the drum
  occupies ``0 <= z <= L`` and its axis is the line ``x = y = 0``;
* the drum turns at ``+omega`` about +z, i.e. **counter-clockwise seen from
  +z** (right-hand rule): the bottom of the shell moves towards +x, so the
  charge is lifted on the **rising side x > 0**;
* gravity is ``(0, -g, 0)``.

Units: SI throughout (m, kg, s, N, rad/s); ``speed`` is a fraction of the
critical speed C_s (Eq. 1), ``fill`` a fraction of the drum volume.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from gearvib.errors import ParameterError, check_range
from gearvib.fields import documented, param, validate

#: Bulk packing fraction of a settled ball charge (solid volume / bulk volume).
#: 0.6 = bed porosity 0.4, the value used for ball charges in the mill-power
#: literature (Bond 1961; Austin, Klimpel & Luckie 1984, §9; Morrell 1996).
BULK_PACKING_FRACTION = 0.6

LINER_KINDS = ("smooth", "lifters", "mesh")


@documented
@dataclass(frozen=True)
class Drum:
    """Drum geometry (paper Table 5).

    Examples
    --------
    >>> d = Drum()
    >>> round(d.volume, 4)   # pi D^2 L / 4 of the paper's 0.8 m x 0.4 m drum [m^3]
    0.2011
    """

    diameter: float = param(0.80, unit="m", gt=0.0,
                            doc="Inner diameter D of the shell (at the shell surface, lifters "
                                "not counted).")
    length: float = param(0.40, unit="m", gt=0.0, doc="Inner width L between the two end walls.")

    _name: ClassVar[str] = "drum"

    def __post_init__(self) -> None:
        validate(self)

    @property
    def radius(self) -> float:
        """Shell radius D/2 [m]."""
        return 0.5 * self.diameter

    @property
    def volume(self) -> float:
        """Gross inner volume π D² L / 4 [m³] (the reference of the filling rate)."""
        return math.pi * self.diameter**2 * self.length / 4.0


@documented
@dataclass(frozen=True)
class Liner:
    """The shell liner: a triangle mesh (built-in generator or imported file).

    Examples
    --------
    >>> Liner().n_lifters, Liner().lifter_height   # default bars, docs/mill.md §2 [-], [m]
    (24, 0.025)
    >>> Liner(lifter_face_angle=80.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid liner.lifter_face_angle = 80.0: must be a finite number
    in [0, 75] deg
    """

    kind: str = param(
        "lifters", unit=None, choices=LINER_KINDS,
        doc="``\"lifters\"`` (default: cylinder with ``n_lifters`` lifter bars), "
            "``\"smooth\"`` (plain faceted cylinder) or ``\"mesh\"`` (``mesh_file``). The "
            "default bars — 24 trapezoids 25 mm high, 25 mm wide on top, faces at 60° — are "
            "chosen so that the charge's power draw follows Morrell's C-model from 0.3 to "
            "0.9 C_s and the charge centrifuges above C_s (docs/mill.md §2 and §9); "
            "``Liner(n_lifters=8, lifter_face_angle=0)`` is the earlier liner of 8 "
            "rectangular bars, whose drop heights at 0.6 C_s are closer to the paper's.")
    n_lifters: int = param(
        24, unit="count", integer=True, ge=1, le=360,
        doc="Number of lifter bars, evenly spaced, running the full drum length.")
    lifter_height: float = param(0.025, unit="m", gt=0.0,
                                 doc="Radial height of a bar above the shell (below D/4).")
    lifter_width: float = param(
        0.025, unit="m", gt=0.0,
        doc="Width of the top of a bar (tangential), below the lifter pitch.")
    lifter_face_angle: float = param(
        60.0, unit="deg", ge=0.0, le=75.0,
        doc="Angle of each face of a bar from the radial direction: 0 gives a rectangular "
            "bar, larger angles a trapezoid whose faces run at that angle from the top edges "
            "down to the shell.")
    n_segments: int = param(120, unit="count", integer=True, ge=12, le=100000,
                            doc="Number of straight segments approximating the full circle of "
                                "the shell cross-section.")
    mesh_file: str = param(
        "", unit="path",
        doc="STL / Gmsh / any meshio-readable surface mesh for ``kind=\"mesh\"``: "
            "coordinates in metres, drum axis on the z axis, liner spanning 0 <= z <= L; it "
            "must be closed around the drum (every edge shared by exactly two triangles, "
            "except edges lying in the end planes).")

    _name: ClassVar[str] = "liner"

    def __post_init__(self) -> None:
        validate(self)
        if self.kind == "mesh":
            p = Path(self.mesh_file)
            if not self.mesh_file or not p.is_file():
                raise ParameterError("liner.mesh_file", self.mesh_file,
                                     "must be an existing mesh file (STL, Gmsh .msh, ...)")


def _contact_laws() -> tuple[str, ...]:
    from gearvib.mill.contact_model import contact_law_names

    return contact_law_names()


@documented
@dataclass(frozen=True)
class Material:
    """Ball material and contact law parameters (paper Table 5, Eqs. 14-15).

    The paper's damping coefficients η_n = η_s = 10⁶ N·s/m are not used: the
    viscous coefficients are derived from the restitution coefficients (see
    :mod:`gearvib.mill.contact`).

    Examples
    --------
    >>> Material(restitution_ball=0.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid restitution_ball = 0.0: must be a finite number in (0, 1]
    """

    density: float = param(7640.0, unit="kg/m^3", gt=0.0, doc="Ball density ρ.")
    normal_stiffness: float = param(1.0e6, unit="N/m", gt=0.0,
                                    doc="K_n of the linear normal spring (Eq. 14).")
    tangential_stiffness: float = param(1.0e6, unit="N/m", ge=0.0,
                                        doc="K_s of the tangential spring (Eq. 15).")
    restitution_ball: float = param(
        0.75, unit="-", gt=0.0, le=1.0,
        doc="Normal coefficient of restitution e of ball–ball contacts.")
    restitution_wall: float = param(
        0.75, unit="-", gt=0.0, le=1.0,
        doc="Normal coefficient of restitution e of ball–liner/end-wall contacts.")
    friction_ball: float = param(0.30, unit="-", ge=0.0,
                                 doc="Coulomb friction coefficient μ of ball–ball contacts.")
    friction_wall: float = param(
        0.30, unit="-", ge=0.0,
        doc="Coulomb friction coefficient μ of ball–liner/end-wall contacts.")
    rolling_friction: float = param(
        0.0, unit="-", ge=0.0,
        doc="Rolling-resistance coefficient μ_r (constant directional torque μ_r · R · F_n "
            "opposing the relative rolling); 0 = off (default).")
    contact_law: str = param(
        "linear", unit=None, choices=_contact_laws,
        doc="Contact law (gearvib.mill.contact_model.CONTACT_LAWS): 'linear' (the paper's "
            "Eqs. 14-15 with normal_stiffness, tangential_stiffness) or 'hertz_mindlin' (Hertz "
            "normal force from young_modulus and poisson_ratio with Tsuji's damping, Mindlin's "
            "incremental tangential stiffness; the two stiffnesses are then not used).")
    young_modulus: float = param(
        210.0e9, unit="Pa", ge=1.0e6, le=1.0e12,
        doc="Young's modulus E of balls and liner (hertz_mindlin; default: steel).")
    poisson_ratio: float = param(
        0.3, unit="-", ge=0.0, lt=0.5,
        doc="Poisson's ratio ν of balls and liner (hertz_mindlin; default: steel).")
    liner_young_modulus: float | None = param(
        None, unit="Pa", ge=1.0e6, le=1.0e12, optional=True,
        doc="Young's modulus of the liner and end walls if not the balls' (hertz_mindlin).")
    liner_poisson_ratio: float | None = param(
        None, unit="-", ge=0.0, lt=0.5, optional=True,
        doc="Poisson's ratio of the liner and end walls if not the balls' (hertz_mindlin).")

    @property
    def liner_elastic(self) -> tuple[float, float]:
        """(E [Pa], ν [-]) of the liner: its own where set, else the balls'."""
        e = self.young_modulus if self.liner_young_modulus is None else self.liner_young_modulus
        n = self.poisson_ratio if self.liner_poisson_ratio is None else self.liner_poisson_ratio
        return float(e), float(n)

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class OperatingPoint:
    """The three operating parameters of the paper's design (Table 1, §2.3).

    Examples
    --------
    >>> OperatingPoint(fill=0.6)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid fill = 0.6: must be a finite number in (0, 0.5]
    """

    fill: float = param(0.30, unit="-", gt=0.0, le=0.5,
                        doc="Ball filling rate F_r: bulk volume of the charge / gross drum volume.")
    speed: float = param(0.6, unit="-", gt=0.0, le=2.0,
                         doc="Mill speed N_r as a fraction of the critical speed C_s (Eq. 1).")
    ball_diameter: float = param(
        0.05, unit="m", gt=0.0,
        doc="Ball diameter D_b, below D/4 (the paper's Table 5 says \"radii 50 mm\", its text "
            "and Table 1 use diameters: we read 50 mm as the diameter).")

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class MillScene:
    """Everything that defines a mill simulation except run-time settings.

    Default-constructible: ``MillScene()`` is the paper's base case (F_r =
    30 %, N_r = 0.6 C_s, D_b = 50 mm, Table 5 materials) with our default
    liner (24 trapezoidal lifter bars, 25 mm high, 60° faces; docs/mill.md §2).
    Cross-field rules: D_b < D/4, lifter height < D/4, lifter width < pitch.

    Examples
    --------
    >>> s = MillScene()
    >>> round(s.critical_speed * 60 / (2 * 3.141592653589793), 1)  # 42.3/sqrt(D - d) [rpm]
    48.8
    >>> round(s.ball_mass, 3)   # rho pi D_b^3 / 6 [kg]
    0.5
    >>> s.n_balls
    553
    """

    drum: Drum = param(default_factory=Drum, unit=None, doc="Shell diameter and length.")
    liner: Liner = param(default_factory=Liner, unit=None, doc="Shell liner mesh description.")
    material: Material = param(default_factory=Material, unit=None,
                               doc="Density, stiffnesses, restitution and friction.")
    operating: OperatingPoint = param(default_factory=OperatingPoint, unit=None,
                                      doc="F_r [-], N_r [fraction of C_s], D_b [m].")
    packing_fraction: float = param(
        BULK_PACKING_FRACTION, unit="-", gt=0.0, le=0.74048,
        doc="Bulk packing fraction φ of the charge used to turn F_r into a ball count "
            "(:func:`gearvib.mill.packing.ball_count`); at most the densest sphere packing "
            "π/√18.")
    gravity: float = param(9.81, unit="m/s^2", ge=0.0,
                           doc="Gravitational acceleration g, acting along -y.")

    def __post_init__(self) -> None:
        validate(self)
        d_max = self.drum.diameter / 4.0
        check_range("ball_diameter", self.operating.ball_diameter, 0.0, d_max,
                    low_inclusive=False, high_inclusive=False,
                    unit=f"m (D_b < D/4, drum.diameter D = {self.drum.diameter:g} m)")
        if self.liner.kind == "lifters":
            h = self.liner.lifter_height
            if h >= 0.5 * self.drum.radius:
                raise ParameterError("liner.lifter_height", h,
                                     f"must be < D/4 = {0.5 * self.drum.radius:g} m")
            gap = 2.0 * math.pi * (self.drum.radius - h) / self.liner.n_lifters
            if self.liner.lifter_width >= gap:
                raise ParameterError("liner.lifter_width", self.liner.lifter_width,
                                     f"must be < the lifter pitch {gap:g} m")

    # -- convenience ------------------------------------------------------
    @classmethod
    def from_operating_point(cls, fill: float = 0.30, speed: float = 0.6,
                             ball_diameter: float = 0.05, **changes) -> MillScene:
        """A scene with the given F_r [-], N_r [fraction of C_s], D_b [m].

        ``changes`` may replace ``drum``, ``liner``, ``material``,
        ``packing_fraction`` or ``gravity``.
        """
        return cls(operating=OperatingPoint(fill=fill, speed=speed,
                                            ball_diameter=ball_diameter), **changes)

    @property
    def ball_radius(self) -> float:
        """Ball radius D_b / 2 [m]."""
        return 0.5 * self.operating.ball_diameter

    @property
    def ball_mass(self) -> float:
        """Ball mass m = ρ π D_b³ / 6 [kg] (Eq. 13)."""
        return self.material.density * math.pi * self.operating.ball_diameter**3 / 6.0

    @property
    def ball_inertia(self) -> float:
        """Ball moment of inertia I = 2 m r² / 5 [kg·m²] (Eq. 13)."""
        return 0.4 * self.ball_mass * self.ball_radius**2

    @property
    def n_balls(self) -> int:
        """Number of balls from F_r and the packing fraction [-]."""
        from gearvib.mill.packing import ball_count

        return ball_count(self)

    @property
    def critical_speed(self) -> float:
        """Critical speed C_s [rad/s] (Eq. 1 with D_M = D − D_b)."""
        from gearvib.mill.critical_speed import critical_speed_rad_s

        return critical_speed_rad_s(self.drum.diameter, self.operating.ball_diameter)

    @property
    def omega(self) -> float:
        """Drum angular velocity ω = N_r · C_s [rad/s], counter-clockwise seen from +z."""
        return self.operating.speed * self.critical_speed

    @property
    def charge_mass(self) -> float:
        """Mass of all balls [kg]."""
        return self.n_balls * self.ball_mass
