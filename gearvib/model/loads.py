"""External loads of the gearbox (paper Eqs. 18-20).

* F_ext (Eq. 20): motor torque C_M on θz of node 1, resistive torque C_R on
  θz of the mill node (8). The two balance through the gear ratio:
  C_M φ_r(θ_1) + C_R φ_r(θ_8) = 0 with φ_r the rigid-body rotation, i.e.
  C_M = C_R R_b1 / R_b2 in magnitude. The mill drum turns at +ω about +z (the
  mill's convention, :class:`gearvib.io.MillForces`), so the input turns
  clockwise, C_R < 0 and C_M < 0.
* F_BM (Eq. 19): force of the balls on the drum, F_BMx, F_BMy, on x and y
  of the mill node, read from a :class:`~gearvib.io.MillForces` record and
  interpolated linearly onto the solver's steps.

Rigid-body rotation: the load is projected onto the elastic modes,
F_e = F - M φ_r φ_rᵀ F (φ_r mass-normalised), so that no net torque can
spin the unrestrained drive line and the signals do not drift; with
balanced constant torques the projection removes nothing.
"""

from __future__ import annotations

import numpy as np

from gearvib.errors import ParameterError
from gearvib.io import MillForces
from gearvib.model.assembly import GearboxModel

#: columns of the load-distribution matrix B
LOAD_COLUMNS = ("motor_torque", "resistive_torque", "mill_force_x", "mill_force_y",
                "mesh_error_force")


def load_matrix(model: GearboxModel) -> np.ndarray:
    """B (n x 5) mapping [C_M, C_R, F_BMx, F_BMy, k e] onto the DOF (Eqs. 19-20).

    The last column is σ: a transmission error e(t) loads the mesh with the
    force k(t) e(t) along σ.

    Parameters
    ----------
    model : GearboxModel
        The assembled model (node numbers, σ).

    Returns
    -------
    numpy.ndarray
        B, shape (n_dof, 5): unit torque [N·m] / force [N] to DOF loads.

    Examples
    --------

    >>> from gearvib.model.assembly import assemble
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> model = assemble(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> B = load_matrix(model)
    >>> B.shape, float(B[:, 0].sum()), float(B[:, 2].sum())   # unit torque, unit force
    ((40, 5), 1.0, 1.0)
    """
    B = np.zeros((model.n_dof, len(LOAD_COLUMNS)))
    B[model.dof(model.motor_node, "theta"), 0] = 1.0
    B[model.dof(model.mill_node, "theta"), 1] = 1.0
    B[model.dof(model.mill_node, "x"), 2] = 1.0
    B[model.dof(model.mill_node, "y"), 3] = 1.0
    B[:, 4] = model.sigma
    return B


def elastic_projection(model: GearboxModel, B: np.ndarray) -> np.ndarray:
    """B - M φ_r φ_rᵀ B: remove what would accelerate the rigid-body rotation.

    Parameters
    ----------
    model : GearboxModel
        Its mass matrix M and mass-normalised rigid mode φ_r.
    B : numpy.ndarray
        Load matrix, shape (n_dof, k).

    Returns
    -------
    numpy.ndarray
        The projected loads, orthogonal to φ_r.

    Examples
    --------

    >>> from gearvib.model.assembly import assemble
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> model = assemble(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> import numpy as np
    >>> P = elastic_projection(model, load_matrix(model))
    >>> bool(np.abs(model.rigid_mode @ P).max() < 1e-12)
    True
    """
    phi = model.rigid_mode
    return B - np.outer(model.mass @ phi, phi @ B)


def motor_torque(model: GearboxModel, resistive: float) -> float:
    """Motor torque C_M that balances the resistive torque C_R.

    From the virtual power of the rigid-body rotation φ_r:
    C_M φ_r(θ_motor) + C_R φ_r(θ_mill) = 0.

    Parameters
    ----------
    model : GearboxModel
        The assembled model.
    resistive : float
        C_R [N·m].

    Returns
    -------
    float
        C_M [N·m].

    Examples
    --------
    The gear ratio R_b1 / R_b2 = 66 / 59 (the input gear is the larger one):


    >>> from gearvib.model.assembly import assemble
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> model = assemble(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> round(motor_torque(model, 50.0), 4), round(50.0 * 66 / 59, 4)
    (55.9322, 55.9322)
    """
    phi = model.rigid_mode
    return float(-resistive * phi[model.dof(model.mill_node, "theta")]
                 / phi[model.dof(model.motor_node, "theta")])


def mill_series(
    mill: MillForces, t: np.ndarray, policy: str = "error"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F_BMx, F_BMy [N] and torque [N·m] of a mill record at gearbox times ``t`` [s].

    Gearbox time 0 is the start of the record's first sample interval. Each
    mill sample is the mean over its interval ``[t_k, t_k + Δ)`` (a box filter,
    :class:`gearvib.mill.RunSettings`), so it is placed at the interval's
    midpoint ``t_k + Δ/2`` and interpolated linearly between midpoints
    (placing it at ``t_k`` would delay the forces by Δ/2, 50 µs at 10 kHz).
    Before the first midpoint (the settling span included) the first sample
    is held. The record covers the run if its span
    reaches ``max(t)`` within one record sample interval (its last sample is
    then held). Beyond: ``policy`` ``"error"`` raises, ``"tile"`` repeats the
    record periodically (period = span + one sample interval), ``"zero"``
    gives zero force and torque.

    Parameters
    ----------
    mill : gearvib.io.MillForces
        The record (times [s], forces [N], torque [N·m]).
    t : numpy.ndarray
        Gearbox times [s].
    policy : str
        ``"error"``, ``"tile"`` or ``"zero"`` beyond the record.

    Returns
    -------
    force_x, force_y : numpy.ndarray
        [N] at ``t``.
    torque : numpy.ndarray
        [N·m] at ``t``.

    Examples
    --------
    Samples of a 10 kHz record sit at their interval midpoints:

    >>> import numpy as np
    >>> from gearvib.io import MillForces
    >>> rec = MillForces(np.arange(4) * 1e-4, [1.0, 2.0, 3.0, 4.0], np.zeros(4), -np.ones(4))
    >>> fx, fy, tq = mill_series(rec, np.array([0.0, 0.5e-4, 1.0e-4, 1.5e-4]))
    >>> fx
    array([1. , 1. , 1.5, 2. ])
    """
    t = np.asarray(t, dtype=float)
    rt = mill.time - mill.time[0]
    dt_rec = float(np.median(np.diff(rt)))
    period = rt[-1] + dt_rec
    end = float(t.max()) if t.size else 0.0
    if end > rt[-1] + dt_rec * (1 + 1e-9):
        if policy == "error":
            raise ParameterError(
                "mill-forces", f"record of {period:g} s",
                f"must cover the simulated {end:g} s (shorten --duration, or choose "
                "--mill-policy tile or zero)")
        if policy not in ("tile", "zero"):
            raise ParameterError("mill_policy", policy, "must be one of 'error', 'tile', 'zero'")
    else:
        policy = "hold"
    tq = np.clip(t, 0.0, None)
    mid = rt + 0.5 * dt_rec  # each sample stands for the mean over its interval
    if policy == "tile":
        tq = np.mod(tq, period)
        xs = np.r_[mid[-1] - period, mid, mid[0] + period]
        cols = [np.r_[a[-1], a, a[0]] for a in (mill.force_x, mill.force_y, mill.torque)]
        return tuple(np.interp(tq, xs, c) for c in cols)  # type: ignore[return-value]
    out = [np.interp(tq, mid, a) for a in (mill.force_x, mill.force_y, mill.torque)]
    if policy == "zero":
        beyond = t > rt[-1] + dt_rec
        for a in out:
            a[beyond] = 0.0
    return out[0], out[1], out[2]
