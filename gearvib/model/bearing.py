"""Bearings: constant radial springs and dampers at the shaft ends (paper §3.1.2).

The paper models the four bearings as "constant rigidities mounted in
parallel" without values; ours are in :class:`gearvib.model.params.BearingParams`.
A bearing acts on the x and y DOF of its node only (no tilt or torsional
stiffness: the condensed model has no tilt DOF, and a rolling bearing does
not restrain the shaft's rotation).
"""

from __future__ import annotations

import numpy as np


def bearing_matrices(stiffness: float, damping: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping of one bearing on the node DOF ``[x, y, θz]``.

    Parameters
    ----------
    stiffness : float
        Radial stiffness k, same in x and y [N/m].
    damping : float
        Radial viscous damping c [N·s/m].

    Returns
    -------
    K : numpy.ndarray
        diag(k, k, 0) [N/m] (no torsional restraint).
    C : numpy.ndarray
        diag(c, c, 0) [N·s/m].

    References
    ----------
    .. [1] T. A. Harris and M. N. Kotzalas, *Rolling Bearing Analysis*, 5th
       ed., CRC Press, 2006.

    Examples
    --------
    >>> import numpy as np
    >>> K, C = bearing_matrices(1.0e8, 500.0)
    >>> np.diag(K), bool(np.array_equal(K, K.T))   # symmetric, free in rotation
    (array([1.e+08, 1.e+08, 0.e+00]), True)
    >>> float(C[1, 1])
    500.0
    """
    K = np.diag([stiffness, stiffness, 0.0])
    C = np.diag([damping, damping, 0.0])
    return K, C
