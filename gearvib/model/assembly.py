"""Assembly of the 24-DOF gearbox: shafts, gears, motor, mill, bearings, mesh (paper §3.1.4).

Node numbering (default 3 elements per shaft, docs/model.md has the figure)::

      z [m]:    0            0.15          0.30          0.50
    input    [1]-----------[2]-----------[4]-----------[3]
            motor, B1                 pinion 66 T      B2
                                         | mesh
    output   [8]-----------[7]-----------[5]-----------[6]
            mill, B4                  wheel 59 T       B3

Each shaft is numbered from its ends towards its gear: the input shaft from
the motor end (z = 0) up to the gear, then from the far end (z = L) back,
the gear node last; the output shaft is its mirror image (gear first, mill
end last). So the mesh couples nodes 4 and 5 — the paper's measurement
points — the motor sits on node 1 and the mill on node 8 (Eqs. 19-20: motor
torque on DOF 3, mill forces on DOF 22-23, resistive torque on DOF 24).
Bearings sit at the shaft ends (nodes 1, 3, 6, 8). DOF of node N (1-based):
3(N-1) + {0: x, 1: y, 2: θz}.

With the default unreduced Timoshenko shafts (``shaft.model =
"timoshenko"``) the bending slopes φx, φy of every node are internal DOF,
placed after the 24 observable ones: DOF 24 + 2(N-1) + {0: φx, 1: φy}
(:attr:`GearboxModel.internal_labels`). They carry no load and are no output
channel; the 24 observable DOF keep their numbering and names.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gearvib.errors import ParameterError
from gearvib.model.bearing import bearing_matrices
from gearvib.model.damping import rayleigh_coefficients, rayleigh_damping
from gearvib.model.mesh import (
    base_radius,
    contact_ratio,
    geometric_vector,
    pitch_radius,
    stiffness_levels,
)
from gearvib.model.params import GearboxParams
from gearvib.model.shaft_element import shaft_matrices

DIRECTIONS = ("x", "y", "theta")


@dataclass(frozen=True)
class GearboxModel:
    """The assembled linear model M Ẍ + C Ẋ + (K̄ + Δk(t) σσᵀ) X = F (Eq. 18).

    Attributes
    ----------
    mass, stiffness, damping : ndarray (n, n)
        M [kg, kg·m²], K̄ at the mean mesh stiffness [N/m, N·m/rad], and the
        Rayleigh C = a M + b K̄ plus bearing dampers [N·s/m].
    sigma : ndarray (n,)
        Global geometric vector of the mesh (Eq. A14): Σ = σᵀ X [m].
    node_z : ndarray (n_nodes,)
        Axial position of each node [m]; ``node_shaft`` names its shaft.
    pinion_node, wheel_node, motor_node, mill_node : int
        1-based node numbers.
    bearing_nodes : tuple[int, ...]
        Nodes carrying a bearing (the shaft ends).
    base_radius_in, base_radius_out : float
        Radii used in σ [m].
    contact_ratio : float
        ε [-] from the gear geometry.
    k1, k2, k_mean : float
        One-pair, two-pair and mean mesh stiffness [N/m] (Eq. 8); for a
        tabulated model (potential energy, a user's table) the smallest and
        largest healthy cell and the mean over a mesh period.
    rayleigh : tuple[float, float]
        (a [1/s], b [s]).
    rigid_mode : ndarray (n,)
        Mass-normalised rigid-body rotation of the two geared shafts
        (θ = 1 on the input, -R_b1/R_b2 on the output, scaled).
    params : GearboxParams
        What it was built from.
    mesh_table : MeshTable or None
        The healthy tabulated mesh stiffness (``"potential_energy"`` or a
        user's table), ``None`` for the square wave.
    user_mesh : bool
        True when the table came from the user (``mesh_stiffness=``).
    mesh_load : float or None
        Mesh force [N] of the loaded (tip-relieved) stiffness; ``None``: the
        configured resistive torque's.
    n_internal : int
        Internal DOF after the observable ones (the bending slopes of the
        unreduced shafts, 2 per node; 0 for the condensed / App. B shafts).

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> p = GearboxParams(mesh=MeshParams(stiffness_model="square"))
    >>> m = assemble(p)
    >>> m.mass.shape, m.n_internal, (m.motor_node, m.pinion_node, m.wheel_node, m.mill_node)
    ((40, 40), 16, (1, 4, 5, 8))
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    sigma: np.ndarray
    node_z: np.ndarray
    node_shaft: tuple[str, ...]
    pinion_node: int
    wheel_node: int
    motor_node: int
    mill_node: int
    bearing_nodes: tuple[int, ...]
    base_radius_in: float
    base_radius_out: float
    contact_ratio: float
    k1: float
    k2: float
    k_mean: float
    rayleigh: tuple[float, float]
    rigid_mode: np.ndarray
    params: GearboxParams
    mesh_table: Any = None
    user_mesh: bool = False
    mesh_load: float | None = None
    n_internal: int = 0

    @property
    def n_dof(self) -> int:
        """Number of DOF of the matrices, internal slopes included (40 by default)."""
        return self.mass.shape[0]

    @property
    def n_observed(self) -> int:
        """Number of observable DOF x, y, θz of the nodes (24), the first of the matrices."""
        return 3 * self.n_nodes

    @property
    def internal_labels(self) -> tuple[str, ...]:
        """Names of the internal DOF, ``node{N}_phi_{x|y}`` (slopes; no output channel)."""
        if not self.n_internal:
            return ()
        return tuple(f"node{n + 1}_phi_{d}" for n in range(self.n_nodes) for d in ("x", "y"))

    @property
    def n_nodes(self) -> int:
        """Number of nodes (8 by default)."""
        return self.node_z.size

    @property
    def gear_ratio(self) -> float:
        """Output over input speed, Z_in / Z_out [-] (66/59 = 1.119 by default)."""
        return self.params.input_gear.teeth / self.params.output_gear.teeth

    @property
    def dof_labels(self) -> tuple[str, ...]:
        """Channel name of every observable DOF, ``node{N}_{x|y|theta}`` (the first 24)."""
        return tuple(f"node{n + 1}_{d}" for n in range(self.n_nodes) for d in DIRECTIONS)

    def dof(self, node: int, direction: str) -> int:
        """0-based DOF index of ``direction`` (x, y, theta) at 1-based ``node``."""
        if not (1 <= node <= self.n_nodes):
            raise ParameterError("node", node, f"must be an integer in [1, {self.n_nodes}]")
        if direction not in DIRECTIONS:
            raise ParameterError("direction", direction, "must be one of x, y, theta")
        return 3 * (node - 1) + DIRECTIONS.index(direction)

    def mesh_deflection(self, displacement: np.ndarray) -> np.ndarray:
        """Σ = σᵀ X [m] for displacement(s) of shape (n,) or (nt, n) (Eq. A12).

        ``n`` is ``n_dof`` or ``n_observed`` (σ acts on the observable x, y, θz
        of the gear nodes only, so a response's 24 channels suffice).
        """
        x = np.asarray(displacement)
        return x @ self.sigma[: x.shape[-1]]


def shaft_node_order(z: np.ndarray, gear_position: float) -> list[int]:
    """Order of a shaft's nodes (indices into ascending ``z``) in the global numbering.

    From the drive end (z = 0) up to the gear, then from the far end (z = L)
    back towards it, the gear node last (see the module docstring).

    Parameters
    ----------
    z : numpy.ndarray
        Ascending axial node positions of one shaft [m].
    gear_position : float
        Axial position of the gear [m] (one of ``z``).

    Returns
    -------
    list of int
        Indices into ``z`` in global order.

    Examples
    --------
    Four elements, gear at 0.3 m: nodes 0, 1, 2 from the drive end, then the
    far end (0.5 m) and the gear node last:

    >>> import numpy as np
    >>> shaft_node_order(np.array([0.0, 0.1, 0.2, 0.3, 0.5]), 0.3)
    [0, 1, 2, 4, 3]
    """
    z = np.asarray(z, dtype=float)
    g = int(np.argmin(np.abs(z - gear_position)))
    return list(range(g)) + list(range(z.size - 1, g, -1)) + [g]


def gear_radii(params: GearboxParams) -> tuple[float, float]:
    """Radii R_b1 (input gear), R_b2 (output gear) used in σ [m] (Table 3 / docs).

    Parameters
    ----------
    params : GearboxParams
        Teeth, module, pressure angle and ``mesh.radius_convention``.

    Returns
    -------
    rb1, rb2 : float
        [m].

    Examples
    --------
    Base radii m Z cos α / 2 of the 66- and 59-tooth gears:

    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> [round(float(r), 5) for r in gear_radii(GearboxParams())]
    [0.06202, 0.05544]
    >>> lit = GearboxParams(mesh=MeshParams(radius_convention="paper_table3"))
    >>> [float(r) for r in gear_radii(lit)]   # the pitch radii, as Table 3
    [0.066, 0.059]
    """
    m = params.mesh
    alpha = np.deg2rad(m.pressure_angle_deg)
    zi, zo = params.input_gear.teeth, params.output_gear.teeth
    if m.radius_convention == "paper_table3":
        return pitch_radius(m.module, zi), pitch_radius(m.module, zo)
    return base_radius(m.module, zi, alpha), base_radius(m.module, zo, alpha)


def mesh_levels(params: GearboxParams, mesh_stiffness: Any = None,
                mesh_load: float | None = None) -> tuple[Any, float, float, float, float]:
    """(table, ε, k1, k2, k_mean) of the mesh-stiffness model of ``params`` [-, N/m].

    ``mesh_stiffness``: a user's k(θ) (see :func:`gearvib.model.registry.as_tabulated`),
    which replaces the configured model.

    Parameters
    ----------
    params : GearboxParams
        The mesh parameters.
    mesh_stiffness : callable or (angle, k), optional
        A user's k(θ) [N/m].
    mesh_load : float, optional
        Mesh force [N] of a tip-relieved (loaded) stiffness.

    Returns
    -------
    table : MeshTable or None
        The tabulated stiffness (``None`` for the square wave).
    eps : float
        Contact ratio ε [-].
    k1, k2, k_mean : float
        [N/m].

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> p = GearboxParams(mesh=MeshParams(stiffness_model="square"))
    >>> table, eps, k1, k2, km = mesh_levels(p)
    >>> table is None, round(eps, 4), round(k2 / k1, 12), km
    (True, 1.7906, 1.5, 150000000.0)
    """
    from gearvib.model.registry import as_tabulated, pe_table

    mp = params.mesh
    alpha = np.deg2rad(mp.pressure_angle_deg)
    eps = contact_ratio(mp.module, params.input_gear.teeth, params.output_gear.teeth, alpha,
                        mp.addendum_coefficient)
    user = as_tabulated(mesh_stiffness, params.input_gear.teeth, mp.table_points)
    if user is not None:
        tab = user.table(eps)
    elif mp.stiffness_model == "potential_energy":
        tab = pe_table(params, 0.0, mesh_load)
    else:
        k1, k2 = stiffness_levels(mp.mean_stiffness, mp.stiffness_ratio, eps)
        return None, eps, k1, k2, mp.mean_stiffness
    return tab, eps, float(tab.healthy.min()), float(tab.healthy.max()), tab.k_mean


def assemble(params: GearboxParams | None = None, mesh_stiffness: Any = None,
             mesh_load: float | None = None) -> GearboxModel:
    """Assemble M, K̄, C and σ of the gearbox from its parameters (Eq. 18).

    ``mesh_stiffness``: optional user k(θ) of the input gear (a function or
    an (angle, k) table, :func:`gearvib.model.registry.as_tabulated`);
    ``mesh_load`` [N]: the mesh force of a tip-relieved (loaded) stiffness.

    Parameters
    ----------
    params : GearboxParams, optional
        Model parameters (default ``GearboxParams()``).
    mesh_stiffness : callable or (angle, k), optional
        A user's k(θ) of the input gear [N/m].
    mesh_load : float, optional
        Mesh force of a tip-relieved stiffness [N].

    Returns
    -------
    GearboxModel
        M, K̄, C, σ and the node numbering.

    References
    ----------
    .. [1] M. I. Friswell, J. E. T. Penny, S. D. Garvey and A. W. Lees,
       *Dynamics of Rotating Machines*, Cambridge University Press, 2010,
       doi:10.1017/CBO9780511780509.

    Examples
    --------
    A rigid x translation of everything carries the total mass (two steel
    shafts 2 × 3.97 kg, gears 1.8 + 2.5 kg, motor 8 kg, drum 125.4 kg); K̄ has
    one zero mode, the drive-line rotation:

    >>> import numpy as np
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> p = GearboxParams(mesh=MeshParams(stiffness_model="square"))
    >>> m = assemble(p)
    >>> u = np.zeros(len(m.mass)); u[0:24:3] = 1.0   # x of the 8 nodes
    >>> round(float(u @ m.mass @ u), 4)
    145.6394
    >>> round(2 * 7800 * np.pi * 0.018**2 * 0.5 + 1.8 + 2.5 + 8.0 + 125.4, 4)
    145.6394
    >>> int(np.sum(np.linalg.eigvalsh(m.stiffness) < 1e-3))
    1
    """
    p = GearboxParams() if params is None else params
    Mi, Ki, zi = shaft_matrices(p.input_shaft)
    Mo, Ko, zo = shaft_matrices(p.output_shaft)
    ni, no = zi.size, zo.size
    si = (Mi.shape[0] - 3 * ni) // ni  # internal (slope) DOF per node: 2 or 0
    so = (Mo.shape[0] - 3 * no) // no
    order_i = shaft_node_order(zi, p.input_shaft.gear_position)
    order_o = shaft_node_order(zo, p.output_shaft.gear_position)[::-1]
    nobs = 3 * (ni + no)
    n = nobs + si * ni + so * no
    # global index of each shaft matrix row: observable block first, slopes after
    gi_in = np.empty(Mi.shape[0], dtype=int)
    gi_out = np.empty(Mo.shape[0], dtype=int)
    for pos, k in enumerate(order_i):
        gi_in[3 * k: 3 * k + 3] = 3 * pos + np.arange(3)
        gi_in[3 * ni + si * k: 3 * ni + si * (k + 1)] = nobs + si * pos + np.arange(si)
    for pos, k in enumerate(order_o):
        gi_out[3 * k: 3 * k + 3] = 3 * (ni + pos) + np.arange(3)
        gi_out[3 * no + so * k: 3 * no + so * (k + 1)] = (nobs + si * ni + so * pos
                                                           + np.arange(so))
    zi, zo = zi[order_i], zo[order_o]
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    Cb = np.zeros((n, n))
    M[np.ix_(gi_in, gi_in)] = Mi
    K[np.ix_(gi_in, gi_in)] = Ki
    M[np.ix_(gi_out, gi_out)] = Mo
    K[np.ix_(gi_out, gi_out)] = Ko
    node_z = np.concatenate([zi, zo])
    shaft = ("input",) * ni + ("output",) * no
    pinion = 1 + int(np.argmin(np.abs(zi - p.input_shaft.gear_position)))
    wheel = ni + 1 + int(np.argmin(np.abs(zo - p.output_shaft.gear_position)))
    motor_node, mill_node = 1, ni + no

    def add_lumped(node: int, mass: float, inertia: float) -> None:
        b = 3 * (node - 1)
        M[b, b] += mass
        M[b + 1, b + 1] += mass
        M[b + 2, b + 2] += inertia

    add_lumped(motor_node, p.motor.mass, p.motor.inertia)
    add_lumped(mill_node, p.mill.mass, p.mill.inertia)
    add_lumped(pinion, p.input_gear.mass, p.input_gear.inertia)
    add_lumped(wheel, p.output_gear.mass, p.output_gear.inertia)

    length_i, length_o = p.input_shaft.length, p.output_shaft.length
    bearings = tuple(sorted(
        [1 + int(np.argmin(np.abs(zi - z))) for z in (0.0, length_i)]
        + [ni + 1 + int(np.argmin(np.abs(zo - z))) for z in (0.0, length_o)]))
    Kb, Cbe = bearing_matrices(p.bearing.stiffness, p.bearing.damping)
    for node in bearings:
        sl = slice(3 * (node - 1), 3 * node)
        K[sl, sl] += Kb
        Cb[sl, sl] += Cbe

    mp = p.mesh
    alpha = np.deg2rad(mp.pressure_angle_deg)
    rb1, rb2 = gear_radii(p)
    table, eps, k1, k2, k_mean = mesh_levels(p, mesh_stiffness, mesh_load)
    s6 = geometric_vector(rb1, rb2, alpha, mp.configuration, np.deg2rad(mp.helix_angle_deg),
                          np.deg2rad(mp.centre_line_angle_deg))
    sigma = np.zeros(n)
    gi = np.r_[3 * (pinion - 1): 3 * pinion, 3 * (wheel - 1): 3 * wheel]
    sigma[gi] = s6
    K += k_mean * np.outer(sigma, sigma)

    a, b = rayleigh_coefficients(p.damping.ratio, p.damping.frequency_low,
                                 p.damping.frequency_high)
    C = rayleigh_damping(M, K, a, b) + Cb

    rigid = np.zeros(n)
    th_in = np.arange(2, 3 * ni, 3)
    th_out = np.arange(3 * ni + 2, nobs, 3)
    rigid[th_in] = 1.0
    rigid[th_out] = -sigma[3 * (pinion - 1) + 2] / sigma[3 * (wheel - 1) + 2]
    rigid /= np.sqrt(rigid @ M @ rigid)

    return GearboxModel(
        mass=0.5 * (M + M.T), stiffness=0.5 * (K + K.T), damping=0.5 * (C + C.T), sigma=sigma,
        node_z=node_z, node_shaft=shaft, pinion_node=pinion, wheel_node=wheel,
        motor_node=motor_node, mill_node=mill_node, bearing_nodes=bearings,
        base_radius_in=rb1, base_radius_out=rb2, contact_ratio=eps, k1=k1, k2=k2,
        k_mean=k_mean, rayleigh=(a, b), rigid_mode=rigid, params=p, mesh_table=table,
        user_mesh=mesh_stiffness is not None, mesh_load=mesh_load, n_internal=n - nobs,
    )
