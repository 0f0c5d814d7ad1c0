"""Ball count from the filling rate, and the seeded initial fill (both engines).

Ball count (the *packing formula*)::

    N = round( F_r · V_drum · φ / V_ball ),  V_drum = π D² L / 4,  V_ball = π D_b³ / 6

with F_r the filling rate (bulk charge volume / gross drum volume) and φ the
bulk packing fraction of the charge (:data:`gearvib.mill.scene.BULK_PACKING_FRACTION`
= 0.6, i.e. bed porosity 0.4).

Initial fill (:func:`initial_packing`): a face-centred-cubic lattice of
nearest-neighbour spacing ``(1 + GAP) · D_b`` is laid inside the free space
of the drum (inside the innermost point of the liner, between the end walls);
N sites are drawn at random (seeded) among the lowest ``ceil(1.5 N)`` ones,
and each ball is moved by a random offset of norm < ``GAP · D_b / 2``, so
that no two balls overlap and none touches a wall. The balls are numbered
by slabs of 2 D_b along the drum axis, then by height (memory locality). The engines then let the
balls settle under gravity (``RunSettings.settle_time``).
"""

from __future__ import annotations

import math

import numpy as np

from gearvib.errors import ParameterError

#: relative gap of the lattice spacing over the ball diameter [-]
GAP = 0.02


def ball_count(scene) -> int:
    """Number of balls N = round(F_r · V_drum · φ / V_ball) (at least 1).

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        Its filling rate F_r [-], drum volume [m³], packing fraction φ [-] and
        ball diameter D_b [m].

    Returns
    -------
    int
        N [-].

    References
    ----------
    .. [1] L. G. Austin, R. R. Klimpel and P. T. Luckie, *Process Engineering
       of Size Reduction: Ball Milling*, SME-AIME, New York, 1984, §9.

    Examples
    --------
    The paper's base case (F_r = 0.3, D = 0.8 m, L = 0.4 m, D_b = 50 mm, φ = 0.6):

    >>> import math
    >>> from gearvib.mill.scene import MillScene
    >>> ball_count(MillScene())
    553
    >>> round(0.3 * math.pi * 0.8**2 * 0.4 / 4 * 0.6 / (math.pi * 0.05**3 / 6))
    553
    """
    op = scene.operating
    v_ball = math.pi * op.ball_diameter**3 / 6.0
    return max(1, int(round(op.fill * scene.drum.volume * scene.packing_fraction / v_ball)))


def _fcc_sites(r_free: float, z_lo: float, z_hi: float, a: float) -> np.ndarray:
    """FCC lattice sites with nearest-neighbour distance ``a`` [m] in the cylinder
    ``x² + y² <= r_free²``, ``z_lo <= z <= z_hi`` [m], sorted by (y, z, x)."""
    c = a * math.sqrt(2.0)  # cubic cell edge
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * c
    nx = int(math.ceil(r_free / c)) + 1
    nz = int(math.ceil((z_hi - z_lo) / c)) + 1
    ix = np.arange(-nx, nx + 1)
    iz = np.arange(0, nz + 1)
    gx, gy, gz = np.meshgrid(ix, ix, iz, indexing="ij")
    cells = np.stack([gx.ravel() * c, gy.ravel() * c, z_lo + gz.ravel() * c], axis=1)
    pts = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    keep = ((np.hypot(pts[:, 0], pts[:, 1]) <= r_free) & (pts[:, 2] >= z_lo - 1e-12)
            & (pts[:, 2] <= z_hi + 1e-12))
    pts = pts[keep]
    order = np.lexsort((pts[:, 0], pts[:, 2], pts[:, 1]))
    return pts[order]


def free_radius(scene) -> float:
    """Radius of the largest axis-centred cylinder free of liner [m].

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        The scene (drum radius and liner).

    Returns
    -------
    float
        The radius [m]: the inscribed radius of the faceted shell, or the
        innermost point of the lifters.

    Examples
    --------
    >>> from gearvib.mill.scene import Liner, MillScene
    >>> round(free_radius(MillScene(liner=Liner(kind="smooth"))), 5)  # 0.4 cos(pi / 120)
    0.39986
    >>> round(free_radius(MillScene()), 3)    # 25 mm lifter bars: 0.4 - 0.025 m
    0.375
    """
    from gearvib.mill.liner import liner_mesh

    if scene.liner.kind == "smooth":
        n = scene.liner.n_segments
        return scene.drum.radius * math.cos(math.pi / n)
    return liner_mesh(scene).inner_radius()


def initial_packing(scene, seed: int = 0) -> np.ndarray:
    """Seeded random non-overlapping ball centres in the lab frame.

    Both engines start from these positions (drum angle 0, all velocities
    zero).

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        The scene (ball count and size, free space of the drum).
    seed : int
        Seed of the random choice of lattice sites and offsets.

    Returns
    -------
    numpy.ndarray
        Shape (N, 3) ball centres [m].

    Raises
    ------
    gearvib.errors.ParameterError
        When the N balls do not fit into the free space of the drum.

    Examples
    --------
    >>> import numpy as np
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> pos = initial_packing(scene, seed=1)
    >>> pos.shape
    (37, 3)
    >>> d = np.linalg.norm(pos[:, None] - pos[None], axis=-1) + np.eye(len(pos))
    >>> bool(d.min() > scene.operating.ball_diameter)   # no two balls overlap
    True
    """
    n = ball_count(scene)
    d = scene.operating.ball_diameter
    r = 0.5 * d
    a = (1.0 + GAP) * d
    jitter = 0.45 * GAP * d  # max offset norm: 2 * jitter < (a - d)
    r_free = free_radius(scene) - 1e-6
    sites = _fcc_sites(r_free - r - jitter, r + jitter, scene.drum.length - r - jitter, a)
    if len(sites) < n:
        raise ParameterError("fill", scene.operating.fill,
                             f"too many balls ({n}) for the free drum volume: at most "
                             f"{len(sites)} fit the initial lattice")
    rng = np.random.default_rng(seed)
    pool = min(len(sites), int(math.ceil(1.5 * n)))
    chosen = np.sort(rng.choice(pool, size=n, replace=False))
    # offsets uniform in a ball of radius `jitter`
    off = rng.normal(size=(n, 3))
    off *= (jitter * rng.uniform(size=(n, 1)) ** (1.0 / 3.0)
            / np.linalg.norm(off, axis=1, keepdims=True))
    pos = sites[chosen] + off
    # number the balls along the drum axis first (then y, x): neighbours get close
    # indices, which keeps the engine's memory accesses local in long drums
    order = np.lexsort((pos[:, 0], pos[:, 1], np.floor(pos[:, 2] / (2.0 * d))))
    return np.ascontiguousarray(pos[order])
