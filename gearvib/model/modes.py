"""Natural frequencies and mode shapes of the gearbox at the mean mesh stiffness.

Undamped generalised eigenproblem K̄ φ = ω² M φ of the assembled model
(:func:`gearvib.model.assembly.assemble`). Each mode gets a short
description from where its kinetic and strain energy sit: the share of
kinetic energy in x, y and θz and on each shaft, and the share of strain
energy stored in the mesh spring.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.linalg import eigh

from gearvib.model.assembly import GearboxModel, assemble
from gearvib.model.params import GearboxParams


@dataclass(frozen=True)
class ModalResult:
    """Modes of the gearbox.

    Attributes
    ----------
    frequencies : ndarray (n,)
        Natural frequencies [Hz], ascending (the rigid-body rotation ≈ 0).
    shapes : ndarray (n_dof, n)
        Mass-normalised mode shapes (columns) over all DOF of the model: the
        24 observable ones named by ``labels`` first, then the internal
        slopes of the unreduced shafts (``GearboxModel.internal_labels``).
    descriptions : tuple[str, ...]
        One line per mode.
    energy : list[dict]
        Per mode: kinetic-energy shares ``x``, ``y``, ``theta``, ``input``,
        ``output`` and strain-energy share ``mesh`` [-].
    labels : tuple[str, ...]
        Names ``node{N}_{x|y|theta}`` of the observable DOF (the first rows of ``shapes``).
    mesh_stiffness : float
        The mesh stiffness the modes were computed at [N/m].

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> m = natural_frequencies(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> len(m.frequencies), m.labels[0]
    (40, 'node1_x')
    >>> m.descriptions[0]
    'rigid-body rotation of the drive line (shafts turning through the mesh)'
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    descriptions: tuple[str, ...]
    energy: list[dict[str, float]]
    labels: tuple[str, ...]
    mesh_stiffness: float

    def to_dict(self, count: int | None = None) -> dict[str, Any]:
        """Plain values for JSON: frequencies [Hz] and descriptions."""
        n = self.frequencies.size if count is None else min(count, self.frequencies.size)
        return {
            "mesh_stiffness_n_m": self.mesh_stiffness,
            "modes": [
                {"index": i + 1, "frequency_hz": float(self.frequencies[i]),
                 "description": self.descriptions[i],
                 "energy": {k: round(v, 4) for k, v in self.energy[i].items()}}
                for i in range(n)
            ],
        }

    def plot(self, index: int = 1, ax=None):
        """Bar plot of mode ``index`` (1-based) over the DOF; returns the Axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(9, 3))
        v = self.shapes[: len(self.labels), index - 1]  # the observable DOF
        ax.bar(np.arange(v.size), v / (np.abs(v).max() or 1.0))
        ax.set_xticks(np.arange(v.size), self.labels, rotation=90, fontsize=6)
        ax.set_title(f"mode {index}: {self.frequencies[index - 1]:.1f} Hz — "
                     f"{self.descriptions[index - 1]}")
        ax.set_ylabel("normalised amplitude [-]")
        return ax


def _describe(freq: float, e: dict[str, float]) -> str:
    if freq < 1e-3:
        return "rigid-body rotation of the drive line (shafts turning through the mesh)"
    kind = max(("x", "y", "theta"), key=lambda k: e[k])
    what = {"x": "lateral x", "y": "lateral y", "theta": "torsional"}[kind]
    if e["input"] > 0.8:
        where = "input shaft"
    elif e["output"] > 0.8:
        where = "output shaft"
    else:
        where = "both shafts"
    text = f"{what}, {where}"
    if e["mesh"] > 0.3:
        text += f", mesh-dominated ({100 * e['mesh']:.0f} % strain energy in the mesh)"
    return text


def natural_frequencies(
    params: GearboxParams | None = None,
    *,
    mesh_stiffness: float | None = None,
    model: GearboxModel | None = None,
) -> ModalResult:
    """Modes of the gearbox at the mean (or given) mesh stiffness.

    Solves the generalised eigenproblem K̄ φ = ω² M φ of the assembled model.

    Parameters
    ----------
    params : GearboxParams, optional
        Model parameters (default ``GearboxParams()``).
    mesh_stiffness : float, optional
        Mesh stiffness to use instead of the model's mean k_m [N/m].
    model : GearboxModel, optional
        An assembled model (then ``params`` is not used).

    Returns
    -------
    ModalResult
        Frequencies [Hz], mass-normalised shapes, descriptions, energy shares.

    References
    ----------
    .. [1] M. I. Friswell, J. E. T. Penny, S. D. Garvey and A. W. Lees,
       *Dynamics of Rotating Machines*, Cambridge University Press, 2010,
       doi:10.1017/CBO9780511780509.

    Examples
    --------
    One rigid-body rotation (0 Hz), then the first bending modes of the
    shafts (on 1e8 N/m bearings) near 140 Hz:

    >>> import numpy as np
    >>> from gearvib.model.params import GearboxParams, MeshParams
    >>> m = natural_frequencies(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> bool(abs(m.frequencies[0]) < 1e-3), np.round(m.frequencies[1:3], 1)
    (True, array([139.6, 140.4]))
    >>> from gearvib.model.assembly import assemble
    >>> model = assemble(GearboxParams(mesh=MeshParams(stiffness_model="square")))
    >>> phi = natural_frequencies(model=model).shapes   # mass-normalised: phi^T M phi = I
    >>> bool(np.allclose(phi.T @ model.mass @ phi, np.eye(phi.shape[1]), atol=1e-8))
    True
    """
    m = assemble(params) if model is None else model
    K = m.stiffness
    km = m.k_mean
    if mesh_stiffness is not None:
        K = K + (float(mesh_stiffness) - km) * np.outer(m.sigma, m.sigma)
        km = float(mesh_stiffness)
    w2, V = eigh(K, m.mass)
    # eigenvalues within the round-off floor (1e-12 of the largest) are rigid-body
    # motions: exactly 0 Hz, not sqrt(noise)
    w2 = np.where(w2 < 1e-12 * np.abs(w2).max(), 0.0, w2)
    freqs = np.sqrt(w2) / (2 * np.pi)
    ninput = sum(1 for s in m.node_shaft if s == "input")
    nobs = m.n_observed
    # kinetic energy of the slopes φx (φy) counts in the x-z (y-z) bending plane
    slope_in = [nobs + 2 * k + j for k in range(ninput) for j in (0, 1)]
    dirs = {d: np.r_[np.arange(j, nobs, 3), np.arange(nobs + j, m.n_dof, 2) if j < 2 else []]
            for j, d in enumerate(("x", "y", "theta"))}
    shaft_in = np.r_[np.arange(3 * ninput), slope_in if m.n_internal else []].astype(int)
    energy: list[dict[str, float]] = []
    desc: list[str] = []
    for i in range(V.shape[1]):
        v = V[:, i]
        ke = v * (m.mass @ v)
        tot = ke.sum() or 1.0
        se = v @ K @ v
        mesh = km * (m.sigma @ v) ** 2 / se if se > 0 else 0.0
        e_in = float(ke[shaft_in].sum() / tot)
        e = {
            "x": float(ke[dirs["x"].astype(int)].sum() / tot),
            "y": float(ke[dirs["y"].astype(int)].sum() / tot),
            "theta": float(ke[dirs["theta"].astype(int)].sum() / tot),
            "input": e_in,
            "output": 1.0 - e_in,
            "mesh": float(mesh),
        }
        energy.append(e)
        desc.append(_describe(freqs[i] if i > 0 or w2[0] > 1e-6 * w2.max() else 0.0, e))
    return ModalResult(frequencies=freqs, shapes=V, descriptions=tuple(desc), energy=energy,
                       labels=m.dof_labels, mesh_stiffness=km)
