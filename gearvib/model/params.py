"""Parameters of the gearbox model (24 observable DOF), as small frozen dataclasses.

Every field carries its unit and its source: *paper* means the specification
paper (Tables 2-4, §3.1, §4.2); *choice* means the paper gives no value and
the reason for ours is in ``docs/model.md``. ``gearvib config show`` prints
all of them as the ``[gearbox]`` TOML section (registered in
:mod:`gearvib.config`); ``--config FILE`` overrides any subset.

Each dataclass validates itself on construction and raises
:class:`gearvib.errors.ParameterError` naming the field and its valid range,
so a bad ``--config`` value is rejected before any work starts.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

from gearvib.errors import ParameterError, check_range
from gearvib.fields import documented, param, validate


def _shaft_models() -> tuple[str, ...]:
    from gearvib.model.shaft_element import SHAFT_MODELS

    return tuple(SHAFT_MODELS)


def _mesh_models() -> tuple[str, ...]:
    from gearvib.model.registry import MESH_STIFFNESS_MODELS

    return tuple(MESH_STIFFNESS_MODELS)


def _crack_models() -> tuple[str, ...]:
    from gearvib.model.registry import CRACK_MODELS

    return tuple(CRACK_MODELS)


@documented
@dataclass(frozen=True)
class ShaftParams:
    """One shaft (input and output shafts are alike, paper Table 4).

    Examples
    --------
    >>> s = ShaftParams()
    >>> round(s.shear_modulus / 1e9, 2)   # G = E / (2 (1 + nu)) = 2e11 / 2.6 [GPa]
    76.92
    >>> ShaftParams(outer_radius=0.01, inner_radius=0.02)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid shaft.inner_radius = 0.02: must be a finite number in
    [0, 0.01) m
    """

    length: float = param(0.5, unit="m", gt=0.0, le=100.0,
                          doc="Shaft length L (paper Table 4: 0.5).")
    gear_position: float = param(
        0.3, unit="m", gt=0.0, lt="length",
        doc="Axial position L_g of the gear, measured from the drive end z = 0 (paper "
            "Table 4: 0.3). Always a node of the mesh.")
    outer_radius: float = param(0.018, unit="m", gt=0.0, le=10.0,
                                doc="Outer radius r_e (paper Table 4: 0.018).")
    inner_radius: float = param(0.0, unit="m", ge=0.0, lt="outer_radius",
                                doc="Bore radius (choice: 0, solid shaft; the paper gives none).")
    density: float = param(7800.0, unit="kg/m^3", gt=0.0, le=1e5,
                           doc="Mass density ρ (paper Table 4: 7800).")
    young_modulus: float = param(2.0e11, unit="Pa", gt=0.0,
                                 doc="Young's modulus E (paper Table 4: 2e11).")
    poisson_ratio: float = param(
        0.3, unit="-", ge=0.0, lt=0.5,
        doc="Poisson's ratio ν (choice: 0.3, steel; gives G = E / (2(1 + ν))).")
    n_elements: int = param(
        3, unit="count", integer=True, ge=2, le=200,
        doc="Finite elements per shaft (issue default 3 -> 4 nodes; the paper's text says 4 or "
            "6 in different places). At least 2 so that the gear node is interior.")
    model: str = param(
        "timoshenko", unit=None, choices=_shaft_models,
        doc="A name of :data:`gearvib.model.shaft_element.SHAFT_MODELS`. ``\"timoshenko\"`` "
            "(default): Timoshenko beam elements (bending in two planes with shear and rotary "
            "inertia, plus torsion), the bending slopes kept as internal DOF (the exact FE "
            "model of the mesh; outputs stay x, y, θz of the nodes). "
            "``\"timoshenko_guyan\"``: the same, slopes statically (Guyan) condensed out of "
            "the assembled shaft (the paper's 3 DOF per node; modes above ~900 Hz too high, "
            "docs/model.md). ``\"paper_appendix_b\"``: the paper's reduced 6x6 element "
            "matrices (Eqs. A22, A23), typos corrected (see docs/model.md).")

    _name: ClassVar[str] = "shaft"

    def __post_init__(self) -> None:
        validate(self)

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G = E / (2 (1 + ν)) [Pa]."""
        return self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))


@documented
@dataclass(frozen=True)
class GearParams:
    """One gear body: teeth, mass and polar moment of inertia (paper Table 3).

    Examples
    --------
    >>> g = GearParams(teeth=66, mass=1.8, inertia=0.0014)
    >>> g.teeth * 0.002 / 2   # pitch radius m Z / 2 of the 2 mm module [m]
    0.066
    """

    teeth: int = param(unit="count", integer=True, ge=8, le=1000, doc="Number of teeth Z.")
    mass: float = param(unit="kg", ge=0.0, le=1e5,
                        doc="Mass, added to the x and y DOF of the gear node.")
    inertia: float = param(unit="kg·m²", ge=0.0, le=1e5,
                           doc="Polar moment of inertia J, added to the θz DOF of the gear node.")

    _name: ClassVar[str] = "gear"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class MeshParams:
    """The gear mesh: tooth geometry and mesh stiffness (paper §3.1.1, Tables 2-3).

    Examples
    --------
    >>> import math
    >>> m = MeshParams()
    >>> round(m.module * 66 * math.cos(math.radians(m.pressure_angle_deg)) / 2, 5)  # R_b [m]
    0.06202
    >>> MeshParams(face_width=0.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.mesh.face_width = 0.0: must be a finite number
    in (0, 1] m
    """

    module: float = param(0.002, unit="m", gt=0.0, le=1.0, doc="Module m (paper Table 3: 2 mm).")
    pressure_angle_deg: float = param(20.0, unit="deg", gt=0.0, le=45.0,
                                      doc="Pressure angle α (paper Table 3: 20).")
    helix_angle_deg: float = param(0.0, unit="deg", ge=-45.0, le=45.0,
                                   doc="Helix angle β (spur gear: 0; Eq. A15 c = cos β).")
    addendum_coefficient: float = param(
        1.0, unit="-", gt=0.0, le=2.0,
        doc="Addendum h_a* (addendum = h_a*·m) (choice: 1, standard full-depth teeth); used "
            "for the contact ratio ε.")
    stiffness_model: str = param(
        "potential_energy", unit=None, choices=_mesh_models,
        doc="Mesh-stiffness model, a name of "
            ":data:`gearvib.model.registry.MESH_STIFFNESS_MODELS`: ``\"potential_energy\"`` "
            "(default: from the tooth geometry, Hertzian + bending + shear + axial + fillet "
            "foundation, pairs summed over the mesh cycle) or ``\"square\"`` (Eq. 8: K1/K2 "
            "around k_m).")
    mean_stiffness: float = param(
        1.5e8, unit="N/m", gt=0.0, le=1e13,
        doc="Mean mesh stiffness k_m of the ``\"square\"`` model (paper Table 3: 1.5e8). The "
            "potential-energy model computes its own mean (1.5e8 N/m with the default face "
            "width, by the choice of that width).")
    stiffness_ratio: float = param(
        1.5, unit="-", ge=1.0, le=10.0,
        doc="K2/K1, two-pair over one-pair mesh stiffness of the square wave (Eq. 8) (choice: "
            "1.5; the paper gives only k_m). 1 gives a constant mesh stiffness.")
    stiffness_harmonics: int = param(
        1, unit="count", integer=True, ge=0, le=1000,
        doc="``\"square\"`` model only. 0: the exact square wave of Eq. 8; N > 0: its "
            "Fourier series truncated after N harmonics of the mesh frequency.")
    face_width: float = param(
        7.84e-3, unit="m", gt=0.0, le=1.0,
        doc="Face width L of both gears (choice: 7.84 mm, the width for which the "
            "potential-energy mean stiffness is the paper's k_m = 1.5e8 N/m; the paper gives "
            "none).")
    bore_diameter: float = param(
        0.036, unit="m", gt=0.0, le=10.0,
        doc="Bore of both gear bodies (choice: the shaft diameter 36 mm; Sainsot's "
            "fillet-foundation term depends on root radius / bore radius).")
    dedendum_coefficient: float = param(
        1.25, unit="-", gt=0.0, le=2.0,
        doc="Dedendum h_f* (root at r - h_f*·m) (choice: 1.25, ISO 53).")
    young_modulus: float = param(
        2.0e11, unit="Pa", gt=0.0,
        doc="Young's modulus E of the gears (choice: steel, as the shafts).")
    poisson_ratio: float = param(0.3, unit="-", ge=0.0, lt=0.5,
                                 doc="Poisson's ratio ν of the gears (choice: steel).")
    table_points: int = param(
        256, unit="count", integer=True, ge=16, le=65536,
        doc="Cells per mesh period of the tabulated potential-energy stiffness.")
    tip_relief: float = param(
        0.0, unit="m", ge=0.0, le="0.5*module",
        doc="Linear tip relief C_a of both gears along the line of action (choice: 0, "
            "unmodified involutes as the paper's gears). With C_a > 0 the "
            "stiffness is the loaded (secant) one, F/δ, at the run's mesh force F = |C_R|/R_b2.")
    tip_relief_length: float = param(
        1.0, unit="-", gt=0.0, le=1.0,
        doc="Share of the double-contact zone (ε - 1 base pitches) the relief covers from "
            "each tip (1 = \"long\" relief).")
    radius_convention: str = param(
        "base", unit=None, choices=("base", "paper_table3"),
        doc="``\"base\"``: base radius R_b = m·Z·cos α / 2 (geometry, default); "
            "``\"paper_table3\"``: R_b = the Table 3 value, which equals the pitch radius "
            "m·Z/2 (59 / 66 mm).")
    configuration: int = param(
        2, unit="count", integer=True, ge=1, le=2,
        doc="Mesh configuration 1 or 2 of Table 2 / Eqs. A4-A5 (which flank carries the "
            "load). Default 2: the drum (output shaft) turns at +ω, so the input turns "
            "clockwise and configuration 2 keeps the loaded mesh in compression.")
    centre_line_angle_deg: float = param(
        0.0, unit="deg", ge=-360.0, le=360.0,
        doc="Angle from the global x axis (horizontal) of the line of centres from the input "
            "to the output shaft (choice: 0, shafts side by side). The line of action follows "
            "from it and α (see docs/model.md).")

    _name: ClassVar[str] = "gearbox.mesh"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class BearingParams:
    """The four bearings, one at each shaft end, as linear springs (paper §3.1.2).

    Examples
    --------
    >>> BearingParams().stiffness   # [N/m]
    100000000.0
    """

    stiffness: float = param(
        1.0e8, unit="N/m", gt=0.0, le=1e14,
        doc="Radial stiffness, same in x and y (choice: 1e8, a deep-groove ball bearing of "
            "this bore size; the paper gives none).")
    damping: float = param(
        0.0, unit="N·s/m", ge=0.0, le=1e9,
        doc="Radial viscous damping (choice: 0 — Rayleigh damping already covers the "
            "structure; set it to add bearing damping).")

    _name: ClassVar[str] = "gearbox.bearing"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class LumpedParams:
    """A rigid body lumped at a node: mass on x, y and polar inertia on θz.

    Examples
    --------
    >>> LumpedParams(mass=8.0, inertia=0.00125).mass   # the motor of Table 3 [kg]
    8.0
    """

    mass: float = param(unit="kg", ge=0.0, le=1e6, doc="Mass.")
    inertia: float = param(unit="kg·m²", ge=0.0, le=1e6, doc="Polar moment of inertia.")

    _name: ClassVar[str] = "lumped"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class DampingParams:
    """Rayleigh damping C = a·M + b·K̄ (paper Eq. 21) fitted to a modal ratio.

    Examples
    --------
    >>> DampingParams(frequency_low=600.0, frequency_high=500.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.damping.frequency_high = 500.0: must be a
    finite number in (600, 1e+06] Hz
    """

    ratio: float = param(
        0.05, unit="-", ge=0.0, le=1.0,
        doc="Modal damping ratio ζ reached at both fit frequencies (choice 0.05, within the "
            "0.03-0.1 usual for gear transmissions).")
    frequency_low: float = param(
        500.0, unit="Hz", gt=0.0, le=1e6,
        doc="Lower fit frequency (choice 500 Hz, around the mesh frequency).")
    frequency_high: float = param(
        5000.0, unit="Hz", gt="frequency_low", le=1e6,
        doc="Upper fit frequency (choice 5000 Hz, around the first mesh harmonics).")

    _name: ClassVar[str] = "gearbox.damping"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class DefectParams:
    """Where and how the defects act (severity and size come from ``simulate``).

    Examples
    --------
    >>> DefectParams(crack_angle_deg=90.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.defects.crack_angle_deg = 90.0: must be a finite
    number in (0, 90) deg
    """

    cracked_gear: str = param("input", unit=None, choices=("input", "output"),
                              doc="``\"input\"`` (66-tooth gear, default) or ``\"output\"``.")
    crack_model: str = param(
        "geometric", unit=None, choices=_crack_models,
        doc="A name of :data:`gearvib.model.registry.CRACK_MODELS`. ``\"geometric\"`` "
            "(default): a root crack of depth q at ``crack_angle_deg`` weakening bending and "
            "shear of one tooth over its whole engagement (potential-energy mesh model only); "
            "``\"pulse\"``: rectangular pulse of depth δ lasting one mesh period per "
            "revolution of the cracked gear (the exact function whose Fourier series Eq. 9 "
            "is); ``\"fourier\"``: that series truncated to ``fourier_terms`` harmonics; "
            "``\"paper_eq9\"``: Eq. 9 literally (no factor 2 on the harmonics; see "
            "docs/model.md).")
    crack_angle_deg: float = param(
        45.0, unit="deg", gt=0.0, lt=90.0,
        doc="Angle ν of the geometric crack to the tooth centre line (choice: 45, as Wu, Zuo "
            "& Parey 2008, doi:10.1016/j.jsv.2008.03.038).")
    fourier_terms: int = param(132, unit="count", integer=True, ge=1, le=100000,
                               doc="Harmonics n = 1..N kept in the Fourier series.")
    crack_phase: float = param(
        0.0, unit="-", ge=0.0, lt=1.0,
        doc="Fraction of a revolution of the cracked gear at which the cracked tooth enters "
            "the mesh.")
    eccentric_gear: str = param(
        "input", unit=None, choices=("input", "output"),
        doc="``\"input\"`` (default) or ``\"output\"``: gear whose eccentricity gives a "
            "transmission error at its rotation frequency (§4.2).")
    eccentricity_phase_deg: float = param(0.0, unit="deg", ge=-360.0, le=360.0,
                                          doc="Phase of that transmission error at t = 0.")

    _name: ClassVar[str] = "gearbox.defects"

    def __post_init__(self) -> None:
        validate(self)


def _torque_models() -> tuple[str, ...]:
    from gearvib.model.loads import torque_model_names

    return torque_model_names()


@documented
@dataclass(frozen=True)
class LoadParams:
    """External torques and the use of a mill-force record (paper Eqs. 18-20).

    Examples
    --------
    >>> LoadParams(mill_torque="peak")
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.loads.mill_torque = 'peak': must be one of
    'mean', 'full', 'params'
    """

    resistive_torque: float = param(
        50.0, unit="N·m", ge=0.0, le=1e7,
        doc="Magnitude of the constant resistive torque C_R on the output shaft (node of the "
            "mill) when no mill record gives it (choice: 50; the paper gives no value). The "
            "motor torque C_M balances it through the gear ratio.")
    mill_torque: str = param(
        "mean", unit=None, choices=("mean", "full", "params"),
        doc="With a mill record: ``\"mean\"`` (a constant C_R from the record's mean torque "
            "by ``torque_model``, the paper's constant torques; default), ``\"full\"`` (the "
            "record's torque fluctuation added, scaled as the mean by the torque model), "
            "``\"params\"`` (ignore the record's torque, use ``resistive_torque``).")
    torque_model: str = param(
        "power_balance", unit=None, choices=_torque_models,
        doc="How C_R follows from a mill record (registry ``gearvib.model.loads."
            "TORQUE_MODELS``): ``\"power_balance\"`` (default: a final drive of ratio "
            "i = ω_out / ω_drum between gearbox and drum, C_R = mean mill torque / i, so "
            "C_R ω_out = P_mill), ``\"mill_mean\"`` (C_R = the mean mill torque itself), "
            "``\"fixed\"`` (C_R = ``resistive_torque``).")
    drum_speed: float | None = param(
        None, unit="rad/s", gt=0.0, le=1000.0, optional=True,
        doc="Drum speed ω_drum for ``power_balance`` when the mill record states none "
            "(gearvib's records carry it; None: take the record's).")
    mill_policy: str = param(
        "error", unit=None, choices=("error", "tile", "zero"),
        doc="A mill record shorter than the simulated span: ``\"error\"`` (default), "
            "``\"tile\"`` (repeat it periodically) or ``\"zero\"`` (forces zero after its end).")

    _name: ClassVar[str] = "gearbox.loads"

    def __post_init__(self) -> None:
        validate(self)


@documented
@dataclass(frozen=True)
class SolverParams:
    """Newmark integration (paper §3.1.4; α = 1/2, β = 1/4 of the paper are these).

    Besides its own range, β must be at least (γ + 1/2)² / 4 (unconditional
    stability of the Newmark scheme; Newmark 1959, doi:10.1061/JMCEA3.0000098).

    Examples
    --------
    >>> SolverParams(gamma=0.6, beta=0.25)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.solver.beta = 0.25: must be a finite number in
    [0.3025, 0.5]
    """

    gamma: float = param(0.5, unit="-", ge=0.5, le=1.0,
                         doc="Newmark parameter γ (average acceleration: 1/2).")
    beta: float = param(0.25, unit="-", ge=0.25, le=0.5,
                        doc="Newmark parameter β (average acceleration: 1/4); at least "
                            "(γ + 1/2)² / 4.")
    max_step: float = param(
        1.0e-5, unit="s", ge=1e-9, le=1.0,
        doc="Largest solver step: each output sample interval 1/fs is split into "
            "ceil(1 / (fs · max_step)) equal steps (choice 1e-5 s: the period error "
            "(ω dt)²/12 of the scheme stays below 0.2 % up to 2 kHz).")
    settle_time: float = param(
        0.1, unit="s", ge=0.0, le=100.0,
        doc="Simulated time before t = 0 that is discarded, starting from static equilibrium.")
    mesh_harmonics: int = param(
        3, unit="count", integer=True, ge=1, le=100,
        doc="Mesh harmonics the output must resolve: fs must exceed "
            "2 · mesh_harmonics · Z · f_rot.")

    _name: ClassVar[str] = "gearbox.solver"

    def __post_init__(self) -> None:
        validate(self)
        # the stability bound to 12 digits: float noise (1.1² / 4 = 0.30250000000000005) must
        # not make the printed bound 0.3025 itself refused
        check_range("gearbox.solver.beta", self.beta, round(0.25 * (0.5 + self.gamma) ** 2, 12),
                    0.5)


@documented
@dataclass(frozen=True)
class InputShaftParams(ShaftParams):
    """The input shaft (motor end at z = 0); fields as :class:`ShaftParams`.

    Examples
    --------
    >>> InputShaftParams(n_elements=1)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.input_shaft.n_elements = 1: must be an integer
    in [2, 200]
    """

    _name: ClassVar[str] = "gearbox.input_shaft"


@documented
@dataclass(frozen=True)
class OutputShaftParams(ShaftParams):
    """The output shaft (mill end at z = 0); fields as :class:`ShaftParams`.

    Examples
    --------
    >>> OutputShaftParams().length   # paper Table 4 [m]
    0.5
    """

    _name: ClassVar[str] = "gearbox.output_shaft"


@documented
@dataclass(frozen=True)
class InputGearParams(GearParams):
    """The gear on the input shaft (Table 3 "pinion", 66 teeth); fields as :class:`GearParams`.

    Examples
    --------
    >>> InputGearParams(teeth=66, mass=1.8, inertia=0.0014).teeth
    66
    """

    _name: ClassVar[str] = "gearbox.input_gear"


@documented
@dataclass(frozen=True)
class OutputGearParams(GearParams):
    """The gear on the output shaft (Table 3 "wheel", 59 teeth); fields as :class:`GearParams`.

    Examples
    --------
    >>> OutputGearParams(teeth=4, mass=2.5, inertia=0.007)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.output_gear.teeth = 4: must be an integer in
    [8, 1000]
    """

    _name: ClassVar[str] = "gearbox.output_gear"


@documented
@dataclass(frozen=True)
class MotorParams(LumpedParams):
    """The motor rotor lumped at node 1 (Table 3); fields as :class:`LumpedParams`.

    Examples
    --------
    >>> MotorParams(mass=8.0, inertia=0.00125).inertia   # paper Table 3 [kg m^2]
    0.00125
    """

    _name: ClassVar[str] = "gearbox.motor"


@documented
@dataclass(frozen=True)
class MillDrumParams(LumpedParams):
    """The mill drum lumped at the mill node (our choice, docs/model.md).

    Fields as :class:`LumpedParams`.

    Examples
    --------
    >>> MillDrumParams(mass=-1.0, inertia=15.0)
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid gearbox.mill.mass = -1.0: must be a finite number in
    [0, 1e+06] kg
    """

    _name: ClassVar[str] = "gearbox.mill"


def _input_gear() -> GearParams:
    # Table 3 "pinion" column: 66 teeth (550 Hz at 500 rpm, see docs), 1.8 kg;
    # inertia: Table 3 lists 0.007 for the pinion and 0.0014 for the wheel;
    # swapped here so that the inertias rank like the masses (docs/model.md).
    return InputGearParams(teeth=66, mass=1.8, inertia=0.0014)


def _output_gear() -> GearParams:
    return OutputGearParams(teeth=59, mass=2.5, inertia=0.007)


def _motor() -> LumpedParams:
    return MotorParams(mass=8.0, inertia=0.00125)  # paper Table 3


def _mill() -> LumpedParams:
    # choice: empty steel drum D = 0.8 m, width 0.4 m (Table 5), shell and two
    # end plates 8 mm thick: 62.7 + 62.7 kg, J = 10.0 + 5.0 kg m^2 (docs).
    return MillDrumParams(mass=125.4, inertia=15.0)


@documented
@dataclass(frozen=True)
class GearboxParams:
    """Every parameter of the gearbox model (``[gearbox]`` in the TOML config).

    Default-constructible; ``GearboxParams.paper_literal()`` gives the
    paper's literal variant where we deviate (Table 3 radii and inertias,
    Appendix B shaft matrices, Eq. 9 as printed). Every field is one of the
    parameter classes of this module; the two gears must sit at the same
    axial position (they mesh in one plane).

    Examples
    --------
    >>> p = GearboxParams()
    >>> p.input_gear.teeth, p.output_gear.teeth   # paper Table 3
    (66, 59)
    >>> GearboxParams.paper_literal().mesh.stiffness_model
    'square'
    """

    input_shaft: ShaftParams = param(default_factory=InputShaftParams, unit=None,
                                     doc="The input shaft (motor end at z = 0).")
    output_shaft: ShaftParams = param(default_factory=OutputShaftParams, unit=None,
                                      doc="The output shaft (mill end at z = 0).")
    input_gear: GearParams = param(default_factory=_input_gear, unit=None,
                                   doc="Table 3 \"pinion\": 66 teeth, 1.8 kg.")
    output_gear: GearParams = param(default_factory=_output_gear, unit=None,
                                    doc="Table 3 \"wheel\": 59 teeth, 2.5 kg.")
    mesh: MeshParams = param(default_factory=MeshParams, unit=None,
                             doc="Tooth geometry and mesh stiffness.")
    bearing: BearingParams = param(default_factory=BearingParams, unit=None,
                                   doc="The four bearings.")
    motor: LumpedParams = param(default_factory=_motor, unit=None,
                                doc="Motor rotor (Table 3).")
    mill: LumpedParams = param(default_factory=_mill, unit=None,
                               doc="Mill drum lumped at the mill node.")
    damping: DampingParams = param(default_factory=DampingParams, unit=None,
                                   doc="Rayleigh damping fit.")
    defects: DefectParams = param(default_factory=DefectParams, unit=None,
                                  doc="Where and how the defects act.")
    loads: LoadParams = param(default_factory=LoadParams, unit=None,
                              doc="External torques and the mill record's use.")
    solver: SolverParams = param(default_factory=SolverParams, unit=None,
                                 doc="Newmark integration.")

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not dataclasses.is_dataclass(v):
                raise ParameterError(f"gearbox.{f.name}", v, "must be a table of sub-keys")
        if not math.isclose(self.input_shaft.gear_position, self.output_shaft.gear_position):
            raise ParameterError(
                "gearbox.output_shaft.gear_position", self.output_shaft.gear_position,
                f"must equal input_shaft.gear_position = {self.input_shaft.gear_position} m "
                "(the two gears mesh in one plane)")

    @classmethod
    def paper_literal(cls) -> GearboxParams:
        """The paper's literal variant: Table 3 inertias and radii, Eqs. A22-A23, Eq. 9."""
        return cls(
            input_shaft=InputShaftParams(model="paper_appendix_b"),
            output_shaft=OutputShaftParams(model="paper_appendix_b"),
            input_gear=InputGearParams(teeth=66, mass=1.8, inertia=0.007),
            output_gear=OutputGearParams(teeth=59, mass=2.5, inertia=0.0014),
            mesh=MeshParams(radius_convention="paper_table3", stiffness_model="square",
                            stiffness_harmonics=0),
            defects=DefectParams(crack_model="paper_eq9"),
        )
