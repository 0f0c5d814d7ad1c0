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
from dataclasses import dataclass, field
from typing import ClassVar

from gearvib.errors import ParameterError, check_choice, check_int, check_range


def _pos(name: str, value: float, unit: str, high: float | None = None) -> None:
    check_range(name, value, 0.0, high, low_inclusive=False, unit=unit)


def _nonneg(name: str, value: float, unit: str, high: float | None = None) -> None:
    check_range(name, value, 0.0, high, unit=unit)


@dataclass(frozen=True)
class ShaftParams:
    """One shaft (input and output shafts are alike, paper Table 4).

    Attributes
    ----------
    length : float
        Shaft length L [m] (paper Table 4: 0.5).
    gear_position : float
        Axial position L_g of the gear, measured from the drive end z = 0 [m]
        (paper Table 4: 0.3). Always a node of the mesh.
    outer_radius : float
        Outer radius r_e [m] (paper Table 4: 0.018).
    inner_radius : float
        Bore radius [m] (choice: 0, solid shaft; the paper gives none).
    density : float
        Mass density ρ [kg/m³] (paper Table 4: 7800).
    young_modulus : float
        Young's modulus E [Pa] (paper Table 4: 2e11).
    poisson_ratio : float
        Poisson's ratio ν [-] (choice: 0.3, steel; gives G = E / (2(1 + ν))).
    n_elements : int
        Finite elements per shaft (issue default 3 -> 4 nodes; the paper's
        text says 4 or 6 in different places). At least 2 so that the gear
        node is interior.
    model : str
        A name of :data:`gearvib.model.shaft_element.SHAFT_MODELS`.
        ``"timoshenko"`` (default): Timoshenko beam elements (bending in two
        planes with shear and rotary inertia, plus torsion), the bending
        slopes kept as internal DOF (the exact FE model of the mesh; outputs
        stay x, y, θz of the nodes). ``"timoshenko_guyan"``: the same, slopes
        statically (Guyan) condensed out of the assembled shaft (the paper's
        3 DOF per node; modes above ~900 Hz too high, docs/model.md).
        ``"paper_appendix_b"``: the paper's reduced 6x6 element matrices
        (Eqs. A22, A23), typos corrected (see docs/model.md).
    """

    length: float = 0.5  # m
    gear_position: float = 0.3  # m
    outer_radius: float = 0.018  # m
    inner_radius: float = 0.0  # m
    density: float = 7800.0  # kg/m^3
    young_modulus: float = 2.0e11  # Pa
    poisson_ratio: float = 0.3  # -
    n_elements: int = 3  # -
    model: str = "timoshenko"

    _name: ClassVar[str] = "shaft"

    def __post_init__(self) -> None:
        _pos(f"{self._name}.length", self.length, "m", 100.0)
        check_range(f"{self._name}.gear_position", self.gear_position, 0.0, self.length,
                    low_inclusive=False, high_inclusive=False, unit="m")
        _pos(f"{self._name}.outer_radius", self.outer_radius, "m", 10.0)
        check_range(f"{self._name}.inner_radius", self.inner_radius, 0.0, self.outer_radius,
                    high_inclusive=False, unit="m")
        _pos(f"{self._name}.density", self.density, "kg/m^3", 1e5)
        _pos(f"{self._name}.young_modulus", self.young_modulus, "Pa")
        check_range(f"{self._name}.poisson_ratio", self.poisson_ratio, 0.0, 0.5,
                    high_inclusive=False)
        check_int(f"{self._name}.n_elements", self.n_elements, 2, 200)
        from gearvib.model.shaft_element import SHAFT_MODELS

        check_choice(f"{self._name}.model", self.model, SHAFT_MODELS)

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G = E / (2 (1 + ν)) [Pa]."""
        return self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))


@dataclass(frozen=True)
class GearParams:
    """One gear body: teeth, mass and polar moment of inertia (paper Table 3).

    Attributes
    ----------
    teeth : int
        Number of teeth Z [-].
    mass : float
        Mass [kg], added to the x and y DOF of the gear node.
    inertia : float
        Polar moment of inertia J [kg·m²], added to the θz DOF of the gear node.
    """

    teeth: int
    mass: float  # kg
    inertia: float  # kg m^2

    _name: ClassVar[str] = "gear"

    def __post_init__(self) -> None:
        check_int(f"{self._name}.teeth", self.teeth, 8, 1000)
        _nonneg(f"{self._name}.mass", self.mass, "kg", 1e5)
        _nonneg(f"{self._name}.inertia", self.inertia, "kg·m²", 1e5)


@dataclass(frozen=True)
class MeshParams:
    """The gear mesh: tooth geometry and mesh stiffness (paper §3.1.1, Tables 2-3).

    Attributes
    ----------
    module : float
        Module m [m] (paper Table 3: 2 mm).
    pressure_angle_deg : float
        Pressure angle α [deg] (paper Table 3: 20).
    helix_angle_deg : float
        Helix angle β [deg] (spur gear: 0; Eq. A15 c = cos β).
    addendum_coefficient : float
        Addendum h_a* (addendum = h_a*·m) [-] (choice: 1, standard full-depth
        teeth); used for the contact ratio ε.
    stiffness_model : str
        Mesh-stiffness model, a name of
        :data:`gearvib.model.registry.MESH_STIFFNESS_MODELS`:
        ``"potential_energy"`` (default: from the tooth geometry, Hertzian +
        bending + shear + axial + fillet foundation, pairs summed over the
        mesh cycle) or ``"square"`` (Eq. 8: K1/K2 around k_m).
    mean_stiffness : float
        Mean mesh stiffness k_m of the ``"square"`` model [N/m] (paper
        Table 3: 1.5e8). The potential-energy model computes its own mean
        (1.5e8 N/m with the default face width, by the choice of that width).
    stiffness_ratio : float
        K2/K1, two-pair over one-pair mesh stiffness of the square wave
        (Eq. 8) [-] (choice: 1.5; the paper gives only k_m). 1 gives a
        constant mesh stiffness.
    stiffness_harmonics : int
        ``"square"`` model only. 0: the exact square wave of Eq. 8; N > 0: its
        Fourier series truncated after N harmonics of the mesh frequency [-].
    face_width : float
        Face width L of both gears [m] (choice: 7.84 mm, the width for which
        the potential-energy mean stiffness is the paper's k_m = 1.5e8 N/m;
        the paper gives none).
    bore_diameter : float
        Bore of both gear bodies [m] (choice: the shaft diameter 36 mm;
        Sainsot's fillet-foundation term depends on root radius / bore radius).
    dedendum_coefficient : float
        Dedendum h_f* (root at r - h_f*·m) [-] (choice: 1.25, ISO 53).
    young_modulus, poisson_ratio : float
        Material of the gears, E [Pa] and ν [-] (choice: steel, as the shafts).
    table_points : int
        Cells per mesh period of the tabulated potential-energy stiffness [-].
    tip_relief : float
        Linear tip relief C_a of both gears along the line of action [m]
        (choice: 0, unmodified involutes as the paper's gears). With C_a > 0
        the stiffness is the loaded (secant) one, F/δ, at the run's mesh
        force F = |C_R|/R_b2.
    tip_relief_length : float
        Share of the double-contact zone (ε - 1 base pitches) the relief
        covers from each tip [-] (1 = "long" relief).
    radius_convention : str
        ``"base"``: base radius R_b = m·Z·cos α / 2 (geometry, default);
        ``"paper_table3"``: R_b = the Table 3 value, which equals the pitch
        radius m·Z/2 (59 / 66 mm).
    configuration : int
        Mesh configuration 1 or 2 of Table 2 / Eqs. A4-A5 (which flank
        carries the load). Default 2: the drum (output shaft) turns at +ω,
        so the input turns clockwise and configuration 2 keeps the loaded
        mesh in compression.
    centre_line_angle_deg : float
        Angle from the global x axis (horizontal) of the line of centres from
        the input to the output shaft [deg] (choice: 0, shafts side by side).
        The line of action follows from it and α (see docs/model.md).
    """

    module: float = 0.002  # m
    pressure_angle_deg: float = 20.0  # deg
    helix_angle_deg: float = 0.0  # deg
    addendum_coefficient: float = 1.0  # -
    stiffness_model: str = "potential_energy"
    mean_stiffness: float = 1.5e8  # N/m
    stiffness_ratio: float = 1.5  # -
    stiffness_harmonics: int = 1  # -
    face_width: float = 7.84e-3  # m
    bore_diameter: float = 0.036  # m
    dedendum_coefficient: float = 1.25  # -
    young_modulus: float = 2.0e11  # Pa
    poisson_ratio: float = 0.3  # -
    table_points: int = 256  # -
    tip_relief: float = 0.0  # m
    tip_relief_length: float = 1.0  # -
    radius_convention: str = "base"
    configuration: int = 2
    centre_line_angle_deg: float = 0.0  # deg

    def __post_init__(self) -> None:
        _pos("gearbox.mesh.module", self.module, "m", 1.0)
        check_range("gearbox.mesh.pressure_angle_deg", self.pressure_angle_deg, 0.0, 45.0,
                    low_inclusive=False, unit="deg")
        check_range("gearbox.mesh.helix_angle_deg", self.helix_angle_deg, -45.0, 45.0, unit="deg")
        check_range("gearbox.mesh.addendum_coefficient", self.addendum_coefficient, 0.0, 2.0,
                    low_inclusive=False)
        _pos("gearbox.mesh.mean_stiffness", self.mean_stiffness, "N/m", 1e13)
        check_range("gearbox.mesh.stiffness_ratio", self.stiffness_ratio, 1.0, 10.0)
        check_int("gearbox.mesh.stiffness_harmonics", self.stiffness_harmonics, 0, 1000)
        from gearvib.model.registry import MESH_STIFFNESS_MODELS

        check_choice("gearbox.mesh.stiffness_model", self.stiffness_model, MESH_STIFFNESS_MODELS)
        check_range("face-width", self.face_width, 0.0, 1.0, low_inclusive=False, unit="m")
        check_range("bore", self.bore_diameter, 0.0, 10.0, low_inclusive=False, unit="m")
        check_range("gearbox.mesh.dedendum_coefficient", self.dedendum_coefficient, 0.0, 2.0,
                    low_inclusive=False)
        _pos("gearbox.mesh.young_modulus", self.young_modulus, "Pa")
        check_range("gearbox.mesh.poisson_ratio", self.poisson_ratio, 0.0, 0.5,
                    high_inclusive=False)
        check_int("gearbox.mesh.table_points", self.table_points, 16, 65536)
        check_range("tip-relief", self.tip_relief, 0.0, 0.5 * self.module, unit="m")
        check_range("gearbox.mesh.tip_relief_length", self.tip_relief_length, 0.0, 1.0,
                    low_inclusive=False)
        check_choice("gearbox.mesh.radius_convention", self.radius_convention,
                     ("base", "paper_table3"))
        check_int("gearbox.mesh.configuration", self.configuration, 1, 2)
        check_range("gearbox.mesh.centre_line_angle_deg", self.centre_line_angle_deg, -360.0, 360.0,
                    unit="deg")


@dataclass(frozen=True)
class BearingParams:
    """The four bearings, one at each shaft end, as linear springs (paper §3.1.2).

    Attributes
    ----------
    stiffness : float
        Radial stiffness, same in x and y [N/m] (choice: 1e8, a deep-groove
        ball bearing of this bore size; the paper gives none).
    damping : float
        Radial viscous damping [N·s/m] (choice: 0 — Rayleigh damping already
        covers the structure; set it to add bearing damping).
    """

    stiffness: float = 1.0e8  # N/m
    damping: float = 0.0  # N s/m

    def __post_init__(self) -> None:
        _pos("gearbox.bearing.stiffness", self.stiffness, "N/m", 1e14)
        _nonneg("gearbox.bearing.damping", self.damping, "N·s/m", 1e9)


@dataclass(frozen=True)
class LumpedParams:
    """A rigid body lumped at a node: mass on x, y and polar inertia on θz.

    Attributes
    ----------
    mass : float
        Mass [kg].
    inertia : float
        Polar moment of inertia [kg·m²].
    """

    mass: float  # kg
    inertia: float  # kg m^2

    _name: ClassVar[str] = "lumped"

    def __post_init__(self) -> None:
        _nonneg(f"{self._name}.mass", self.mass, "kg", 1e6)
        _nonneg(f"{self._name}.inertia", self.inertia, "kg·m²", 1e6)


@dataclass(frozen=True)
class DampingParams:
    """Rayleigh damping C = a·M + b·K̄ (paper Eq. 21) fitted to a modal ratio.

    Attributes
    ----------
    ratio : float
        Modal damping ratio ζ reached at both fit frequencies [-] (choice 0.05,
        within the 0.03-0.1 usual for gear transmissions).
    frequency_low, frequency_high : float
        The two fit frequencies [Hz] (choice 500 and 5000 Hz, around the mesh
        frequency and its first harmonics).
    """

    ratio: float = 0.05  # -
    frequency_low: float = 500.0  # Hz
    frequency_high: float = 5000.0  # Hz

    def __post_init__(self) -> None:
        check_range("gearbox.damping.ratio", self.ratio, 0.0, 1.0)
        _pos("gearbox.damping.frequency_low", self.frequency_low, "Hz", 1e6)
        check_range("gearbox.damping.frequency_high", self.frequency_high, self.frequency_low, 1e6,
                    low_inclusive=False, unit="Hz")


@dataclass(frozen=True)
class DefectParams:
    """Where and how the defects act (severity and size come from ``simulate``).

    Attributes
    ----------
    cracked_gear : str
        ``"input"`` (66-tooth gear, default) or ``"output"``.
    crack_model : str
        A name of :data:`gearvib.model.registry.CRACK_MODELS`.
        ``"geometric"`` (default): a root crack of depth q at ``crack_angle_deg``
        weakening bending and shear of one tooth over its whole engagement
        (potential-energy mesh model only); ``"pulse"``: rectangular pulse of
        depth δ lasting one mesh period per revolution of the cracked gear
        (the exact function whose Fourier series Eq. 9 is); ``"fourier"``:
        that series truncated to ``fourier_terms`` harmonics;
        ``"paper_eq9"``: Eq. 9 literally (no factor 2 on the harmonics; see
        docs/model.md).
    crack_angle_deg : float
        Angle ν of the geometric crack to the tooth centre line [deg], in
        (0, 90) (choice: 45, as Wu, Zuo & Parey 2008).
    fourier_terms : int
        Harmonics n = 1..N kept in the Fourier series [-].
    crack_phase : float
        Fraction of a revolution of the cracked gear at which the cracked
        tooth enters the mesh [-], in [0, 1).
    eccentric_gear : str
        ``"input"`` (default) or ``"output"``: gear whose eccentricity gives a
        transmission error at its rotation frequency (§4.2).
    eccentricity_phase_deg : float
        Phase of that transmission error at t = 0 [deg].
    """

    cracked_gear: str = "input"
    crack_model: str = "geometric"
    crack_angle_deg: float = 45.0  # deg
    fourier_terms: int = 132
    crack_phase: float = 0.0
    eccentric_gear: str = "input"
    eccentricity_phase_deg: float = 0.0  # deg

    def __post_init__(self) -> None:
        check_choice("gearbox.defects.cracked_gear", self.cracked_gear, ("input", "output"))
        from gearvib.model.registry import CRACK_MODELS

        check_choice("gearbox.defects.crack_model", self.crack_model, CRACK_MODELS)
        check_range("crack-angle", self.crack_angle_deg, 0.0, 90.0, low_inclusive=False,
                    high_inclusive=False, unit="deg")
        check_int("gearbox.defects.fourier_terms", self.fourier_terms, 1, 100000)
        check_range("gearbox.defects.crack_phase", self.crack_phase, 0.0, 1.0, high_inclusive=False)
        check_choice("gearbox.defects.eccentric_gear", self.eccentric_gear, ("input", "output"))
        check_range("gearbox.defects.eccentricity_phase_deg", self.eccentricity_phase_deg,
                    -360.0, 360.0, unit="deg")


@dataclass(frozen=True)
class LoadParams:
    """External torques and the use of a mill-force record (paper Eqs. 18-20).

    Attributes
    ----------
    resistive_torque : float
        Magnitude of the constant resistive torque C_R on the output shaft
        (node of the mill) when no mill record gives it [N·m] (choice: 50;
        the paper gives no value). The motor torque C_M balances it through
        the gear ratio.
    mill_torque : str
        With a mill record: ``"mean"`` (C_R = the record's mean torque, the
        paper's constant torques; default), ``"full"`` (C_R(t) = the record's
        torque, fluctuation included), ``"params"`` (ignore the record's
        torque, use ``resistive_torque``).
    mill_policy : str
        A mill record shorter than the simulated span: ``"error"`` (default),
        ``"tile"`` (repeat it periodically) or ``"zero"`` (forces zero after
        its end).
    """

    resistive_torque: float = 50.0  # N m
    mill_torque: str = "mean"
    mill_policy: str = "error"

    def __post_init__(self) -> None:
        _nonneg("gearbox.loads.resistive_torque", self.resistive_torque, "N·m", 1e7)
        check_choice("gearbox.loads.mill_torque", self.mill_torque, ("mean", "full", "params"))
        check_choice("gearbox.loads.mill_policy", self.mill_policy, ("error", "tile", "zero"))


@dataclass(frozen=True)
class SolverParams:
    """Newmark integration (paper §3.1.4; α = 1/2, β = 1/4 of the paper are these).

    Attributes
    ----------
    gamma, beta : float
        Newmark parameters γ, β [-] (average acceleration: 1/2, 1/4).
    max_step : float
        Largest solver step [s]: each output sample interval 1/fs is split into
        ceil(1 / (fs · max_step)) equal steps (choice 1e-5 s: the period error
        (ω dt)²/12 of the scheme stays below 0.2 % up to 2 kHz).
    settle_time : float
        Simulated time before t = 0 that is discarded, starting from static
        equilibrium [s].
    mesh_harmonics : int
        Mesh harmonics the output must resolve: fs must exceed
        2 · mesh_harmonics · Z · f_rot [-].
    """

    gamma: float = 0.5  # -
    beta: float = 0.25  # -
    max_step: float = 1.0e-5  # s
    settle_time: float = 0.1  # s
    mesh_harmonics: int = 3  # -

    def __post_init__(self) -> None:
        check_range("gearbox.solver.gamma", self.gamma, 0.5, 1.0)
        check_range("gearbox.solver.beta", self.beta, 0.25 * (0.5 + self.gamma) ** 2, 0.5)
        check_range("gearbox.solver.max_step", self.max_step, 1e-9, 1.0, unit="s")
        check_range("gearbox.solver.settle_time", self.settle_time, 0.0, 100.0, unit="s")
        check_int("gearbox.solver.mesh_harmonics", self.mesh_harmonics, 1, 100)


@dataclass(frozen=True)
class InputShaftParams(ShaftParams):
    """The input shaft (motor end at z = 0); fields as :class:`ShaftParams`."""

    _name: ClassVar[str] = "gearbox.input_shaft"


@dataclass(frozen=True)
class OutputShaftParams(ShaftParams):
    """The output shaft (mill end at z = 0); fields as :class:`ShaftParams`."""

    _name: ClassVar[str] = "gearbox.output_shaft"


@dataclass(frozen=True)
class InputGearParams(GearParams):
    """The gear on the input shaft (Table 3 "pinion", 66 teeth)."""

    _name: ClassVar[str] = "gearbox.input_gear"


@dataclass(frozen=True)
class OutputGearParams(GearParams):
    """The gear on the output shaft (Table 3 "wheel", 59 teeth)."""

    _name: ClassVar[str] = "gearbox.output_gear"


@dataclass(frozen=True)
class MotorParams(LumpedParams):
    """The motor rotor lumped at node 1 (Table 3)."""

    _name: ClassVar[str] = "gearbox.motor"


@dataclass(frozen=True)
class MillDrumParams(LumpedParams):
    """The mill drum lumped at the mill node (our choice, docs/model.md)."""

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


@dataclass(frozen=True)
class GearboxParams:
    """Every parameter of the gearbox model (``[gearbox]`` in the TOML config).

    Default-constructible; ``GearboxParams.paper_literal()`` gives the
    paper's literal variant where we deviate (Table 3 radii and inertias,
    Appendix B shaft matrices, Eq. 9 as printed).
    """

    input_shaft: ShaftParams = field(default_factory=InputShaftParams)
    output_shaft: ShaftParams = field(default_factory=OutputShaftParams)
    input_gear: GearParams = field(default_factory=_input_gear)
    output_gear: GearParams = field(default_factory=_output_gear)
    mesh: MeshParams = field(default_factory=MeshParams)
    bearing: BearingParams = field(default_factory=BearingParams)
    motor: LumpedParams = field(default_factory=_motor)
    mill: LumpedParams = field(default_factory=_mill)
    damping: DampingParams = field(default_factory=DampingParams)
    defects: DefectParams = field(default_factory=DefectParams)
    loads: LoadParams = field(default_factory=LoadParams)
    solver: SolverParams = field(default_factory=SolverParams)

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

    @staticmethod
    def config_comments() -> dict[str, str]:
        """Comments of ``gearvib config show``: the names each model registry accepts."""
        from gearvib.model.registry import CRACK_MODELS, MESH_STIFFNESS_MODELS
        from gearvib.model.shaft_element import SHAFT_MODELS

        shaft = "one of " + ", ".join(SHAFT_MODELS)
        return {"mesh.stiffness_model": "one of " + ", ".join(MESH_STIFFNESS_MODELS),
                "defects.crack_model": "one of " + ", ".join(CRACK_MODELS),
                "input_shaft.model": shaft, "output_shaft.model": shaft}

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
