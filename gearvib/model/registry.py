"""One registry per model family: mesh stiffness and tooth crack (pvlib-style tables).

Each entry names the model, the parameters it reads (fields of
:class:`~gearvib.model.params.MeshParams` / :class:`~gearvib.model.params.DefectParams`),
the function that evaluates it and whether its waveform is *exact* (not
band-limited). Parameter validation (``check_choice`` on these keys),
``gearvib config show`` (the docstrings of the fields), the CLI choices
(``gearvib mesh --model``, ``gearvib simulate --mesh-model/--crack-model``)
and docs/model.md read these tables; nothing else lists the names.

Mesh-stiffness functions: ``f(model, t, window, f_mesh) -> k`` [N/m], the
healthy stiffness averaged over [t - w/2, t + w/2] (w = ``window`` [s]).
Crack functions: ``g(model, t, window, k_healthy, ctx) -> k`` [N/m], the
cracked mesh stiffness, where ``ctx`` is a :class:`CrackContext`.

A user may also give a tabulated k(angle) or a function of the input gear's
angle (:class:`TabulatedMesh`): ``simulate(..., mesh_stiffness=...)``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gearvib.errors import ParameterError, format_bound

if TYPE_CHECKING:  # pragma: no cover
    from gearvib.model.assembly import GearboxModel
    from gearvib.model.params import GearboxParams
    from gearvib.model.tvms import GearPair, MeshTable


@dataclass(frozen=True)
class ModelSpec:
    """A registry entry.

    Attributes
    ----------
    params : tuple[str, ...]
        Fields of the parameter section that the model reads.
    function : callable
        The model (signatures in the module docstring).
    exact : bool
        True when the waveform keeps all its harmonics (jumps included).
    description : str
        One line for the CLI help and the docs.
    needs_healthy : bool
        Crack models: whether ``function`` uses the healthy series (False:
        it evaluates the whole cracked mesh itself).

    Examples
    --------
    >>> MESH_STIFFNESS_MODELS["square"].params
    ('mean_stiffness', 'stiffness_ratio', 'stiffness_harmonics')
    >>> CRACK_MODELS["geometric"].needs_healthy
    False
    """

    params: tuple[str, ...]
    function: Callable[..., np.ndarray]
    exact: bool
    description: str
    needs_healthy: bool = True


@dataclass(frozen=True)
class CrackContext:
    """What a crack model needs besides the time axis.

    Attributes
    ----------
    severity : float
        δ, the largest relative drop of the mesh stiffness [-].
    depth : float
        q, crack depth [m] (the geometric model; 0 for the others).
    rotation_frequency : float
        f_c of the cracked gear [Hz].
    teeth : int
        Z_c of the cracked gear.
    phase : float
        Fraction of a revolution at which the cracked tooth enters mesh [-].

    Examples
    --------
    >>> c = CrackContext(severity=0.2, depth=0.0, rotation_frequency=500 / 60, teeth=66, phase=0.0)
    >>> round(c.rotation_frequency * c.teeth, 6)   # the cracked tooth's mesh frequency [Hz]
    550.0
    """

    severity: float
    depth: float
    rotation_frequency: float
    teeth: int
    phase: float


# ---------------------------------------------------------------------------
# the potential-energy pair of a parameter set
# ---------------------------------------------------------------------------
def gear_pair(params: GearboxParams) -> GearPair:
    """The :class:`gearvib.model.tvms.GearPair` of ``params`` (input gear drives).

    Parameters
    ----------
    params : GearboxParams
        Teeth, module, pressure angle, addendum/dedendum, bore, material, face width.

    Returns
    -------
    GearPair
        Driver = input gear, driven = output gear.

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams
    >>> pair = gear_pair(GearboxParams())
    >>> pair.gear1.teeth, pair.gear2.teeth, pair.face_width
    (66, 59, 0.00784)
    """
    from gearvib.model.tvms import GearPair, ToothGeometry

    m = params.mesh
    alpha = math.radians(m.pressure_angle_deg)
    bore = m.bore_diameter / 2.0

    def tooth(z: int) -> ToothGeometry:
        return ToothGeometry(m.module, z, alpha, m.addendum_coefficient, m.dedendum_coefficient,
                             bore)

    pair = GearPair(tooth(params.input_gear.teeth), tooth(params.output_gear.teeth),
                    m.young_modulus, m.poisson_ratio, m.face_width)
    pair.validate()
    return pair


def relief(params: GearboxParams, load: float | None = None):
    """The :class:`gearvib.model.tvms.TipRelief` of ``params`` at mesh force ``load``.

    ``None``: the mesh force of the configured resistive torque,
    |C_R|/R_b2. Without relief the load does not matter (and is dropped).

    Parameters
    ----------
    params : GearboxParams
        Its ``mesh.tip_relief`` [m], ``mesh.tip_relief_length`` [-] and loads.
    load : float, optional
        Mesh force F [N].

    Returns
    -------
    TipRelief
        Amount [m], start [-], load [N].

    Examples
    --------
    With 10 µm relief the load is the resistive torque's mesh force
    C_R / R_b2 = 50 N·m / 55.44 mm:

    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> relief(GearboxParams())
    TipRelief(amount=0.0, start=1.0, load=0.0)
    >>> round(relief(GearboxParams(mesh=MeshParams(tip_relief=1e-5))).load, 1)
    901.8
    """
    from gearvib.model.tvms import TipRelief

    m = params.mesh
    if m.tip_relief <= 0.0:
        return TipRelief()
    if load is None:
        alpha = math.radians(m.pressure_angle_deg)
        rb2 = m.module * params.output_gear.teeth * math.cos(alpha) / 2.0
        load = params.loads.resistive_torque / rb2
    return TipRelief(m.tip_relief, m.tip_relief_length, float(abs(load)))


def _crack_args(params: GearboxParams) -> tuple[float, int]:
    d = params.defects
    return math.radians(d.crack_angle_deg), 1 if d.cracked_gear == "input" else 2


def pe_table(params: GearboxParams, depth: float = 0.0, load: float | None = None) -> MeshTable:
    """Potential-energy mesh stiffness over a revolution of the cracked gear.

    Parameters
    ----------
    params : GearboxParams
        Tooth geometry, material, crack angle and cracked gear, table points.
    depth : float
        Root-crack depth q [m] (0: healthy).
    load : float, optional
        Mesh force [N] for the tip-relieved (loaded) stiffness.

    Returns
    -------
    MeshTable
        Cell means [N/m] (cached per parameter set).

    References
    ----------
    .. [1] P. Sainsot, P. Velex and O. Duverger, "Contribution of gear body to
       tooth deflections - a new bidimensional analytical formula", *J. Mech.
       Des.* 126 (2004) 748-752, doi:10.1115/1.1758252.

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> t = pe_table(GearboxParams(mesh=MeshParams(table_points=32)))
    >>> t.teeth, t.cells.shape, round(float(t.healthy.mean()) / 1e8, 3)
    (66, (2112,), 1.5)
    """
    from gearvib.model.tvms import mesh_table

    angle, cracked = _crack_args(params)
    return mesh_table(gear_pair(params), float(depth), angle, cracked, params.mesh.table_points,
                      relief(params, load))


def crack_depth_from_severity(params: GearboxParams, severity: float,
                              load: float | None = None) -> float:
    """Depth q whose largest mesh-stiffness drop is δ = ``severity`` (PE geometry).

    Parameters
    ----------
    params : GearboxParams
        The tooth model.
    severity : float
        δ [-], in [0, the drop of the deepest crack of the model].
    load : float, optional
        Mesh force [N] of a tip-relieved stiffness.

    Returns
    -------
    float
        q [m].

    Raises
    ------
    gearvib.errors.ParameterError
        δ beyond what the model's deepest crack gives.

    Examples
    --------
    Round trip through :func:`severity_from_crack_depth`:

    >>> from gearvib.model.params import GearboxParams
    >>> p = GearboxParams()
    >>> q = crack_depth_from_severity(p, 0.2)
    >>> round(q * 1e3, 2), round(severity_from_crack_depth(p, q), 6)
    (3.81, 0.2)
    """
    from gearvib.model.tvms import crack_depth_for_drop

    angle, cracked = _crack_args(params)
    key = (gear_pair(params), float(severity), angle, cracked, relief(params, load))
    if key not in _DEPTH_CACHE:
        _DEPTH_CACHE[key] = crack_depth_for_drop(*key)
    return _DEPTH_CACHE[key]


def severity_from_crack_depth(params: GearboxParams, depth: float,
                              load: float | None = None) -> float:
    """δ of a crack of depth q = ``depth`` (PE geometry); checks the range.

    Parameters
    ----------
    params : GearboxParams
        The tooth model.
    depth : float
        q [m], in [0, :func:`gearvib.model.tvms.max_crack_depth`].
    load : float, optional
        Mesh force [N] of a tip-relieved stiffness.

    Returns
    -------
    float
        δ [-].

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams
    >>> severity_from_crack_depth(GearboxParams(), 0.0)
    0.0
    >>> round(severity_from_crack_depth(GearboxParams(), 2e-3), 4)   # 2 mm root crack
    0.0288
    """
    from gearvib.model.tvms import max_crack_depth, stiffness_drop

    angle, cracked = _crack_args(params)
    pair = gear_pair(params)
    q_max = max_crack_depth(pair, angle, cracked)
    if not (np.isfinite(depth) and 0.0 <= depth <= q_max):
        raise ParameterError("crack_depth", depth,
                             f"must be a finite number in [0, {format_bound(q_max)}] m "
                             f"(deepest crack "
                             f"leaving a 10 % ligament at {math.degrees(angle):g} deg)")
    return stiffness_drop(pair, float(depth), angle, cracked, relief(params, load))


_DEPTH_CACHE: dict[tuple, float] = {}


# ---------------------------------------------------------------------------
# a user's table or function
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class TabulatedMesh:
    """A user's healthy mesh stiffness k(θ) over one revolution of the input gear.

    Build it with :meth:`from_table` (angles [rad] in [0, 2π), stiffness
    [N/m], periodic, linearly interpolated) or :meth:`from_function`
    (``f(theta) -> k`` vectorised, θ [rad]). Cell means on a grid of
    ``n_per_mesh`` cells per mesh period are what the solver uses.

    Attributes
    ----------
    cells : ndarray (teeth · n_per_mesh,)
        Cell means of k over one revolution of the input gear [N/m].
    teeth : int
        Teeth of the input gear [-].
    n_per_mesh : int
        Cells per mesh period [-].

    Examples
    --------
    A table of two points per revolution, linearly interpolated (periodic):

    >>> import numpy as np
    >>> t = TabulatedMesh.from_table(np.array([0.0, np.pi]), np.array([1e8, 2e8]), 66, 8)
    >>> round(float(t.cells.mean()) / 1e8, 6)
    1.5
    """

    cells: np.ndarray
    teeth: int
    n_per_mesh: int

    @classmethod
    def from_function(cls, f: Callable[[np.ndarray], np.ndarray], teeth: int,
                      n_per_mesh: int = 256, sub: int = 8) -> TabulatedMesh:
        """Sample ``f`` (θ [rad] of the input gear -> k [N/m]) into cell means."""
        n = teeth * n_per_mesh * sub
        theta = 2.0 * np.pi * (np.arange(n) + 0.5) / n
        k = np.asarray(f(theta), dtype=float)
        if k.shape != theta.shape or not np.all(np.isfinite(k)) or np.any(k <= 0.0):
            raise ParameterError("mesh_stiffness", "function",
                                 "must return finite positive stiffnesses [N/m] of θ's shape")
        return cls(k.reshape(-1, sub).mean(axis=1), int(teeth), int(n_per_mesh))

    @classmethod
    def from_table(cls, angle: np.ndarray, k: np.ndarray, teeth: int,
                   n_per_mesh: int = 256) -> TabulatedMesh:
        """From a periodic table: ``angle`` [rad] increasing in [0, 2π), ``k`` [N/m]."""
        a = np.asarray(angle, dtype=float)
        kk = np.asarray(k, dtype=float)
        if a.ndim != 1 or a.shape != kk.shape or a.size < 2 or np.any(np.diff(a) <= 0) \
                or a[0] < 0 or a[-1] >= 2 * np.pi:
            raise ParameterError("mesh_stiffness", "table",
                                 "angles must increase within [0, 2π) rad, one k [N/m] each")
        return cls.from_function(lambda th: np.interp(th, a, kk, period=2 * np.pi), teeth,
                                 n_per_mesh)

    def table(self, contact_ratio: float) -> MeshTable:
        """As a :class:`gearvib.model.tvms.MeshTable` (one revolution of the input gear)."""
        from gearvib.model.tvms import MeshTable

        return MeshTable(cells=self.cells, healthy=self.cells, n_per_mesh=self.n_per_mesh,
                         teeth=self.teeth, contact_ratio=contact_ratio)


def as_tabulated(obj: Any, teeth: int, n_per_mesh: int = 256) -> TabulatedMesh | None:
    """A user's mesh stiffness as a :class:`TabulatedMesh`.

    Parameters
    ----------
    obj : None, TabulatedMesh, callable or (angle, k)
        ``None`` (no user table), a table, a vectorised ``f(theta) -> k``
        (θ [rad], k [N/m]) or a pair of arrays (angles [rad] in [0, 2π),
        stiffness [N/m]).
    teeth : int
        Teeth of the input gear [-].
    n_per_mesh : int
        Cells per mesh period [-].

    Returns
    -------
    TabulatedMesh or None

    Raises
    ------
    gearvib.errors.ParameterError
        Any other kind of object (names ``mesh_stiffness``).

    Examples
    --------
    A constant 1.5e8 N/m over a revolution of the 66-tooth gear:

    >>> t = as_tabulated(lambda theta: 1.5e8 + 0.0 * theta, 66, 16)
    >>> t.cells.shape, float(t.cells.mean())
    ((1056,), 150000000.0)
    >>> as_tabulated(None, 66) is None
    True
    """
    if obj is None or isinstance(obj, TabulatedMesh):
        return obj
    if callable(obj):
        return TabulatedMesh.from_function(obj, teeth, n_per_mesh)
    if isinstance(obj, tuple | list) and len(obj) == 2:
        return TabulatedMesh.from_table(obj[0], obj[1], teeth, n_per_mesh)
    raise ParameterError("mesh_stiffness", type(obj).__name__,
                         "must be None, a TabulatedMesh, a function of θ or (angle, k) arrays")


# ---------------------------------------------------------------------------
# mesh-stiffness models
# ---------------------------------------------------------------------------
def _square(model: GearboxModel, t: np.ndarray, window: float, f_mesh: float) -> np.ndarray:
    from gearvib.model.mesh import mesh_stiffness_average

    return mesh_stiffness_average(t, window, f_mesh, model.contact_ratio, model.k1, model.k2,
                                  harmonics=model.params.mesh.stiffness_harmonics)


def _table_healthy(model: GearboxModel, t: np.ndarray, window: float,
                   f_mesh: float) -> np.ndarray:
    tab = model.mesh_table
    if tab.teeth == 1 or tab.healthy.size != tab.cells.size:  # PE: one mesh period
        from gearvib.model.tvms import MeshTable

        one = MeshTable(tab.healthy, tab.healthy, tab.n_per_mesh, 1, tab.contact_ratio)
        return one.average(t * f_mesh, window * f_mesh)
    return tab.average(t * f_mesh, window * f_mesh)  # a user's revolution table


MESH_STIFFNESS_MODELS: dict[str, ModelSpec] = {
    "potential_energy": ModelSpec(
        params=("module", "pressure_angle_deg", "addendum_coefficient", "dedendum_coefficient",
                "face_width", "bore_diameter", "young_modulus", "poisson_ratio",
                "table_points"),
        function=_table_healthy, exact=True,
        description="tooth geometry: Hertz + bending + shear + axial + fillet foundation "
                    "(Sainsot 2004), pairs summed over the mesh cycle"),
    "square": ModelSpec(
        params=("mean_stiffness", "stiffness_ratio", "stiffness_harmonics"),
        function=_square, exact=False,  # exact only with stiffness_harmonics = 0
        description="Eq. 8 square wave K1/K2 around k_m (stiffness_harmonics = N > 0: "
                    "its Fourier series to N Gmf)"),
}


# ---------------------------------------------------------------------------
# crack models
# ---------------------------------------------------------------------------
def _degradation(name: str):
    def g(model: GearboxModel, t: np.ndarray, window: float, k_healthy: np.ndarray,
          ctx: CrackContext) -> np.ndarray:
        from gearvib.model.defects import crack_degradation_average

        d = model.params.defects
        return k_healthy * (1.0 - crack_degradation_average(
            t, window, ctx.severity, ctx.rotation_frequency, ctx.teeth, name, d.fourier_terms,
            ctx.phase))

    return g


def _geometric(model: GearboxModel, t: np.ndarray, window: float, k_healthy: np.ndarray,
               ctx: CrackContext) -> np.ndarray:
    tab = pe_table(model.params, ctx.depth, model.mesh_load)
    z = ctx.teeth
    phase = round(ctx.phase * z) / z  # the tooth enters where a pair enters the mesh
    return tab.average((t * ctx.rotation_frequency - phase) * z, window * ctx.rotation_frequency
                       * z)


CRACK_MODELS: dict[str, ModelSpec] = {
    "geometric": ModelSpec(
        params=("crack_angle_deg", "cracked_gear", "crack_phase"), function=_geometric,
        exact=True, needs_healthy=False,
        description="root crack of depth q at angle ν weakening bending + shear of one tooth "
                    "over its engagement (potential-energy mesh model)"),
    "pulse": ModelSpec(
        params=("cracked_gear", "crack_phase"), function=_degradation("pulse"), exact=True,
        description="Eqs. 9-10: rectangular drop δ for one mesh period per revolution"),
    "fourier": ModelSpec(
        params=("cracked_gear", "crack_phase", "fourier_terms"),
        function=_degradation("fourier"), exact=False,
        description="that pulse as its Fourier series to fourier_terms harmonics of f_c"),
    "paper_eq9": ModelSpec(
        params=("cracked_gear", "crack_phase", "fourier_terms"),
        function=_degradation("paper_eq9"), exact=False,
        description="Eq. 9 as printed (no factor 2 on the harmonics)"),
}


class WaveformWarning(UserWarning):
    """The crack and the healthy mesh are not treated alike (docs/model.md, item 32).

    Examples
    --------
    >>> import warnings
    >>> from gearvib.model.params import DefectParams, GearboxParams, MeshParams
    >>> p = GearboxParams(mesh=MeshParams(stiffness_model="square"),
    ...                   defects=DefectParams(crack_model="pulse"))
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     check_waveforms(p)
    >>> w[0].category.__name__
    'WaveformWarning'
    """


def check_waveforms(params: GearboxParams, user_table: bool = False, crack: bool = True) -> None:
    """Refuse or warn about a crack treated unlike the healthy mesh.

    Refused (``ParameterError``): the geometric crack without the
    potential-energy mesh (it has no tooth to crack). Warned
    (:class:`WaveformWarning`): an exact pulse on a band-limited square wave,
    a band-limited crack on an exact mesh or with another band limit than the
    mesh's (fourier_terms != stiffness_harmonics · Z_c), and any Eqs. 9-10
    pulse on the geometric mesh (its width and depth do not follow from it).

    Parameters
    ----------
    params : GearboxParams
        Mesh and crack models.
    user_table : bool
        The healthy mesh is a user's table (exact).
    crack : bool
        A crack is simulated (else only the mesh is checked).

    Raises
    ------
    gearvib.errors.ParameterError
        The geometric crack on the square-wave mesh.

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> check_waveforms(GearboxParams())   # geometric crack on the PE mesh: fine
    >>> check_waveforms(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid crack-model = 'geometric': needs the ...
    """
    if not crack:
        return
    m, d = params.mesh, params.defects
    mesh_name = "table" if user_table else m.stiffness_model
    if d.crack_model == "geometric":
        if mesh_name != "potential_energy":
            raise ParameterError(
                "crack-model", d.crack_model,
                "needs the 'potential_energy' mesh model (got "
                f"{mesh_name!r}); use 'pulse' or 'fourier' with it")
        return
    z_c = params.input_gear.teeth if d.cracked_gear == "input" else params.output_gear.teeth
    msg = None
    if mesh_name in ("potential_energy", "table"):
        msg = (f"crack model {d.crack_model!r} on the {mesh_name!r} mesh: the pulse's width "
               "(one mesh period) and depth do not follow from the teeth; 'geometric' does")
    elif m.stiffness_harmonics == 0 and d.crack_model != "pulse":
        msg = (f"crack model {d.crack_model!r} is band-limited while the square wave is exact "
               "(stiffness_harmonics = 0); use 'pulse'")
    elif m.stiffness_harmonics > 0 and d.crack_model == "pulse":
        msg = (f"exact crack pulse on a square wave cut at {m.stiffness_harmonics} Gmf: the "
               "pulse's harmonics drive the mesh modes the mesh model removed; use 'fourier' "
               f"with fourier_terms = {m.stiffness_harmonics * z_c}")
    elif m.stiffness_harmonics > 0 and d.fourier_terms != m.stiffness_harmonics * z_c:
        msg = (f"crack series to {d.fourier_terms} f_c but mesh to {m.stiffness_harmonics} Gmf "
               f"= {m.stiffness_harmonics * z_c} f_c: not the same band")
    if msg is not None:
        warnings.warn(msg, WaveformWarning, stacklevel=3)
