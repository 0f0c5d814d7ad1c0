"""Neighbour search: cell lists and Verlet lists with a skin (numba, O(N)).

Balls are binned into a regular grid of cubic cells of edge ≥ 2r + skin
(counting sort, O(N)); each ball then scans the 27 cells around it for the
balls closer than ``2r + skin`` and stores them in its own row of a Verlet
list. The lists are rebuilt when any ball has moved more than ``skin / 2``
since the last build (in the lab frame for ball pairs, in the drum frame for
liner triangles), so that no contact can be missed in between.

Memory layout (what makes the step's cost per ball independent of N): the
builders first write each ball's ids into its fixed-capacity row of an int32
scratch table (N × capacity, touched only at a rebuild); :func:`list_offsets`
and :func:`compact_lists` then pack the rows, in ball order, into one
contiguous list (``idx``, int32) with offsets ``off`` (N + 1) and the
tangential springs ``xi`` (entries × 3) beside it: ball i's entries are
``off[i]:off[i + 1]``. The force kernel, going through the balls in order,
so streams through exactly the bytes it uses (≈ 6.5 neighbours × 28 B per
ball) instead of striding over mostly empty 24-entry rows: with those rows,
single-thread throughput fell by half from 10³ to 10⁵ balls (docs/mill.md,
"Scaling in N"). The packed lists are double-buffered: the new one is packed
from the rows and the old one (whose springs it carries over), and the two
are swapped, not copied.

Each ball owns its range of the lists (and the springs beside it), so the
force kernel can run in parallel over balls without races, and results are
bitwise independent of the thread count.

Liner triangles (static in the drum frame) are binned once into a grid of
the drum frame; each ball's candidate triangles (closer than ``r + skin``)
and the end walls it is near are kept in a second per-ball list.

Lengths in metres.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from gearvib.mill.geometry import closest_point_on_triangle
from gearvib.mill.jit import serial_clone as _serial_clone

END_WALL_LOW = -1   # candidate id of the end wall z = 0
END_WALL_HIGH = -2  # candidate id of the end wall z = L


@njit(cache=True)
def _cell_index(x: float, lo: float, inv: float, n: int) -> int:
    k = int(math.floor((x - lo) * inv))
    if k < 0:
        return 0
    if k >= n:
        return n - 1
    return k


@njit(cache=True)
def bin_points(pos, lo, inv, dims, cell_start, sorted_idx, cell_of):
    """Counting sort of points into the cells of a regular grid (serial, O(N + cells)).

    Parameters
    ----------
    pos : numpy.ndarray
        (N, 3) points [m].
    lo : numpy.ndarray
        (3,) grid origin [m].
    inv : float
        1 / cell edge [1/m].
    dims : numpy.ndarray
        (3,) int64 cell counts; points outside are clamped into the border cells.
    cell_start : numpy.ndarray
        (n_cells + 1,) int64 out: offsets of each cell's points in ``sorted_idx``.
    sorted_idx : numpy.ndarray
        (N,) int64 out: point ids, cell by cell, ascending within a cell.
    cell_of : numpy.ndarray
        (N,) int64 out: the cell of each point (x fastest, then y, z).

    Returns
    -------
    None
        The three output arrays are filled in place.

    References
    ----------
    .. [1] M. P. Allen and D. J. Tildesley, *Computer Simulation of Liquids*,
       2nd ed., Oxford University Press, 2017, §5.3 (cell lists),
       doi:10.1093/oso/9780198803195.001.0001.

    Examples
    --------
    Balls 0 and 1 share the cell x in [0, 0.1) m; ball 2 is two cells further:

    >>> import numpy as np
    >>> pos = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0], [0.2, 0.0, 0.0]])  # 3 balls [m]
    >>> lo, inv, dims = np.full(3, -0.1), 10.0, np.array([4, 2, 2])  # 0.1 m cells
    >>> cell_start, sorted_idx = np.zeros(17, np.int64), np.zeros(3, np.int64)
    >>> cell_of = np.zeros(3, np.int64)
    >>> bin_points(pos, lo, inv, dims, cell_start, sorted_idx, cell_of)
    >>> cell_of.tolist(), sorted_idx.tolist()   # cell (iz * ny + iy) * nx + ix
    ([13, 13, 15], [0, 1, 2])
    >>> cell_start[13:].tolist()   # cell 13 holds sorted_idx[0:2], cell 15 sorted_idx[2:3]
    [0, 2, 2, 3]
    """
    nx, ny, nz = dims[0], dims[1], dims[2]
    ncell = nx * ny * nz
    for c in range(ncell + 1):
        cell_start[c] = 0
    n = pos.shape[0]
    for i in range(n):
        ix = _cell_index(pos[i, 0], lo[0], inv, nx)
        iy = _cell_index(pos[i, 1], lo[1], inv, ny)
        iz = _cell_index(pos[i, 2], lo[2], inv, nz)
        c = (iz * ny + iy) * nx + ix
        cell_of[i] = c
        cell_start[c] += 1
    # inclusive prefix sums: cell_start[c] = end of cell c; then fill every cell
    # from its end, balls in descending order, so that each cell holds its balls in
    # ascending order and cell_start[c] ends at the cell's start (no work array)
    for c in range(1, ncell):
        cell_start[c] += cell_start[c - 1]
    cell_start[ncell] = n
    for i in range(n - 1, -1, -1):
        c = cell_of[i]
        cell_start[c] -= 1
        sorted_idx[cell_start[c]] = i


@njit(cache=True)
def _clamp_counts(cnt, cap):
    """Largest of the row lengths ``cnt`` (N,), which are then clamped to ``cap``
    in place (serial; the list builders return it instead of a temporary array)."""
    longest = 0
    for i in range(cnt.shape[0]):
        if cnt[i] > longest:
            longest = cnt[i]
        if cnt[i] > cap:
            cnt[i] = cap
    return longest


def _build_ball_lists_kernel(pos, cutoff, lo, inv, dims, cell_start, sorted_idx, cell_of,
                             row_idx, row_cnt):
    """Ids of the balls closer than ``cutoff`` to each ball, into its row of a table.

    Each ball scans the 27 cells around its own (parallel over balls;
    ``build_ball_lists_serial`` is the one-thread clone).
    :func:`compact_lists` then packs the rows and carries the springs.

    Parameters
    ----------
    pos : numpy.ndarray
        (N, 3) ball centres [m].
    cutoff : float
        Search distance 2r + skin [m] (at most the cell edge).
    lo, inv, dims, cell_start, sorted_idx, cell_of
        The grid and the binning of :func:`bin_points`.
    row_idx : numpy.ndarray
        (N, cap) int32 out: neighbour ids of each ball.
    row_cnt : numpy.ndarray
        (N,) int64 out: row lengths, clamped to ``cap``.

    Returns
    -------
    int
        The largest row length before clamping: above ``cap`` rows were
        truncated and the caller must treat that as an error.

    Examples
    --------
    With a cutoff of 55 mm only balls 0 and 1 (50 mm apart) are neighbours:

    >>> import numpy as np
    >>> pos = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0], [0.2, 0.0, 0.0]])  # 3 balls [m]
    >>> lo, inv, dims = np.full(3, -0.1), 10.0, np.array([4, 2, 2])  # 0.1 m cells
    >>> cell_start, sorted_idx = np.zeros(17, np.int64), np.zeros(3, np.int64)
    >>> cell_of = np.zeros(3, np.int64)
    >>> bin_points(pos, lo, inv, dims, cell_start, sorted_idx, cell_of)
    >>> row_idx, row_cnt = np.zeros((3, 4), np.int32), np.zeros(3, np.int64)
    >>> build_ball_lists_serial(pos, 0.055, lo, inv, dims, cell_start, sorted_idx, cell_of,
    ...                         row_idx, row_cnt)
    1
    >>> row_cnt.tolist(), int(row_idx[0, 0]), int(row_idx[1, 0])
    ([1, 1, 0], 1, 0)
    """
    cap = row_idx.shape[1]
    for i in prange(pos.shape[0]):
        nx, ny, nz = dims[0], dims[1], dims[2]
        c2 = cutoff * cutoff
        c = cell_of[i]
        ix = c % nx
        iy = (c // nx) % ny
        iz = c // (nx * ny)
        pix = pos[i, 0]
        piy = pos[i, 1]
        piz = pos[i, 2]
        cnt = 0
        for dz in range(-1, 2):
            jz = iz + dz
            if jz < 0 or jz >= nz:
                continue
            for dy in range(-1, 2):
                jy = iy + dy
                if jy < 0 or jy >= ny:
                    continue
                for dx in range(-1, 2):
                    jx = ix + dx
                    if jx < 0 or jx >= nx:
                        continue
                    cc = (jz * ny + jy) * nx + jx
                    for q in range(cell_start[cc], cell_start[cc + 1]):
                        j = sorted_idx[q]
                        if j == i:
                            continue
                        ddx = pos[j, 0] - pix
                        ddy = pos[j, 1] - piy
                        ddz = pos[j, 2] - piz
                        if ddx * ddx + ddy * ddy + ddz * ddz < c2:
                            if cnt < cap:
                                row_idx[i, cnt] = j
                            cnt += 1
        row_cnt[i] = cnt  # the full length for now: clamped below
    return _clamp_counts(row_cnt, cap)


build_ball_lists_parallel = njit(cache=True, parallel=True)(_build_ball_lists_kernel)
build_ball_lists_serial = njit(cache=True)(
    _serial_clone(_build_ball_lists_kernel, "build_ball_lists_serial"))



@njit(cache=True)
def bin_triangles(corners, margin, lo, inv, dims):
    """Triangles per cell of a drum-frame grid: bounding box grown by ``margin`` touches it.

    Parameters
    ----------
    corners : numpy.ndarray
        (n_t, 3, 3) triangle corners [m].
    margin : float
        Growth of each bounding box [m] (ball radius + skin).
    lo : numpy.ndarray
        (3,) grid origin [m].
    inv : float
        1 / cell edge [1/m].
    dims : numpy.ndarray
        (3,) int64 cell counts.

    Returns
    -------
    cell_start : numpy.ndarray
        (n_cells + 1,) int64 offsets into ``cell_tris``.
    cell_tris : numpy.ndarray
        Triangle ids, cell by cell.

    Examples
    --------
    One small triangle in the first cell of a 2 x 1 x 1 grid:

    >>> import numpy as np
    >>> tri = np.array([[[0.01, 0.01, 0.0], [0.05, 0.01, 0.0], [0.01, 0.05, 0.0]]])
    >>> start, tris = bin_triangles(tri, 0.01, np.zeros(3), 10.0, np.array([2, 1, 1]))
    >>> start.tolist(), tris.tolist()
    ([0, 1, 1], [0])
    """
    nx, ny, nz = dims[0], dims[1], dims[2]
    ncell = nx * ny * nz
    nt = corners.shape[0]
    counts = np.zeros(ncell + 1, dtype=np.int64)
    for pass_ in range(2):
        if pass_ == 1:
            for c in range(ncell):
                counts[c + 1] += counts[c]
            tris = np.empty(counts[ncell], dtype=np.int64)
            fill = counts[:ncell].copy()
        for t in range(nt):
            i0 = np.empty(3, dtype=np.int64)
            i1 = np.empty(3, dtype=np.int64)
            for a in range(3):
                mn = min(corners[t, 0, a], corners[t, 1, a], corners[t, 2, a]) - margin
                mx = max(corners[t, 0, a], corners[t, 1, a], corners[t, 2, a]) + margin
                i0[a] = _cell_index(mn, lo[a], inv, dims[a])
                i1[a] = _cell_index(mx, lo[a], inv, dims[a])
            for kz in range(i0[2], i1[2] + 1):
                for ky in range(i0[1], i1[1] + 1):
                    for kx in range(i0[0], i1[0] + 1):
                        c = (kz * ny + ky) * nx + kx
                        if pass_ == 0:
                            counts[c + 1] += 1
                        else:
                            tris[fill[c]] = t
                            fill[c] += 1
    return counts, tris


def _build_wall_lists_kernel(pos, theta, radius, skin, length, corners, lo, inv, dims,
                             tcell_start, tcell_tris, row_idx, row_cnt):
    """Per ball: liner triangles and end walls closer than ``radius + skin``.

    Drum frame, the drum turned by ``theta``; end walls are entered as
    :data:`END_WALL_LOW` / :data:`END_WALL_HIGH` (parallel over balls;
    ``build_wall_lists_serial`` is the one-thread clone).

    Parameters
    ----------
    pos : numpy.ndarray
        (N, 3) ball centres, lab frame [m].
    theta : float
        Drum angle [rad].
    radius, skin : float
        Ball radius and Verlet skin [m].
    length : float
        Drum length L [m] (end walls at z = 0 and L).
    corners : numpy.ndarray
        (n_t, 3, 3) triangle corners, drum frame [m].
    lo, inv, dims
        The triangle grid [m], [1/m], [-].
    tcell_start, tcell_tris
        :func:`bin_triangles` of ``corners``.
    row_idx : numpy.ndarray
        (N, cap) int32 out: candidate ids.
    row_cnt : numpy.ndarray
        (N,) int64 out: row lengths, clamped to ``cap``.

    Returns
    -------
    int
        The longest row length before clamping.

    Examples
    --------
    A 25 mm ball 20 mm above a triangle and 20 mm from the end wall z = 0:

    >>> import numpy as np
    >>> tri = np.array([[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.1]]])
    >>> lo, inv, dims = np.array([-0.1, -0.1, -0.1]), 5.0, np.array([2, 2, 2])
    >>> tcs, ttr = bin_triangles(tri, 0.03, lo, inv, dims)
    >>> row_idx, row_cnt = np.zeros((1, 4), np.int32), np.zeros(1, np.int64)
    >>> pos = np.array([[0.02, 0.02, 0.02]])
    >>> build_wall_lists_serial(pos, 0.0, 0.025, 0.005, 0.4, tri, lo, inv, dims, tcs, ttr,
    ...                         row_idx, row_cnt)
    2
    >>> row_idx[0, :2].tolist() == [0, END_WALL_LOW]
    True
    """
    cap = row_idx.shape[1]
    nx, ny, nz = dims[0], dims[1], dims[2]
    c = math.cos(theta)
    s = math.sin(theta)
    cut = radius + skin
    cut2 = cut * cut
    for i in prange(pos.shape[0]):
        px = c * pos[i, 0] + s * pos[i, 1]
        py = -s * pos[i, 0] + c * pos[i, 1]
        pz = pos[i, 2]
        cnt = 0
        ix = _cell_index(px, lo[0], inv, nx)
        iy = _cell_index(py, lo[1], inv, ny)
        iz = _cell_index(pz, lo[2], inv, nz)
        cc = (iz * ny + iy) * nx + ix
        for q in range(tcell_start[cc], tcell_start[cc + 1]):
            t = tcell_tris[q]
            qx, qy, qz, _ = closest_point_on_triangle(
                px, py, pz, corners[t, 0, 0], corners[t, 0, 1], corners[t, 0, 2],
                corners[t, 1, 0], corners[t, 1, 1], corners[t, 1, 2],
                corners[t, 2, 0], corners[t, 2, 1], corners[t, 2, 2])
            d2 = (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2
            if d2 < cut2:
                if cnt < cap:
                    row_idx[i, cnt] = t
                cnt += 1
        if pz < cut:
            if cnt < cap:
                row_idx[i, cnt] = END_WALL_LOW
            cnt += 1
        if pz > length - cut:
            if cnt < cap:
                row_idx[i, cnt] = END_WALL_HIGH
            cnt += 1
        row_cnt[i] = cnt  # the full length for now: clamped below
    return _clamp_counts(row_cnt, cap)


build_wall_lists_parallel = njit(cache=True, parallel=True)(_build_wall_lists_kernel)
build_wall_lists_serial = njit(cache=True)(
    _serial_clone(_build_wall_lists_kernel, "build_wall_lists_serial"))


@njit(cache=True)
def list_offsets(row_cnt, off):
    """Offsets of packed rows: ``off[0] = 0``, ``off[i + 1] = off[i] + row_cnt[i]`` (serial, O(N)).

    Parameters
    ----------
    row_cnt : numpy.ndarray
        (N,) row lengths.
    off : numpy.ndarray
        (N + 1,) int64 out: offsets.

    Returns
    -------
    None
        ``off`` is filled in place.

    Examples
    --------
    >>> import numpy as np
    >>> off = np.zeros(4, np.int64)
    >>> list_offsets(np.array([2, 0, 3]), off)
    >>> off.tolist()
    [0, 2, 2, 5]
    """
    off[0] = 0
    for i in range(row_cnt.shape[0]):
        off[i + 1] = off[i] + row_cnt[i]


def _compact_lists_kernel(row_idx, row_cnt, old_off, old_idx, old_xi, new_off, new_idx,
                          new_xi):
    """Pack the rows into one contiguous list, carrying each entry's tangential spring.

    ``row_idx[i, :row_cnt[i]]`` goes to ``new_idx[new_off[i]:new_off[i + 1]]``
    (offsets from :func:`list_offsets`); each entry's spring ``xi`` is copied
    from the old packed list when the same id was in ball i's old range, else
    zero. Every ball writes only its own range (parallel, no races;
    ``compact_lists_serial`` is the one-thread clone).

    Parameters
    ----------
    row_idx, row_cnt : numpy.ndarray
        (N, cap) int32 rows and (N,) int64 lengths from the list builders.
    old_off, old_idx, old_xi : numpy.ndarray
        The previous packed list: offsets (N + 1,), ids, springs (entries, 3) [m].
    new_off : numpy.ndarray
        (N + 1,) offsets of the new list.
    new_idx, new_xi : numpy.ndarray
        Out: ids and springs [m] of the new list.

    Returns
    -------
    None
        ``new_idx`` and ``new_xi`` are filled in place.

    Examples
    --------
    Ball 0 keeps neighbour 1 (its spring carried) and gains neighbour 2 (zero spring):

    >>> import numpy as np
    >>> rows, cnt = np.array([[1, 2], [0, 0], [0, 0]], np.int32), np.array([2, 1, 1])
    >>> old_off, old_idx = np.array([0, 1, 2, 2]), np.array([1, 0], np.int32)
    >>> old_xi = np.array([[1e-6, 0.0, 0.0], [-1e-6, 0.0, 0.0]])
    >>> new_off = np.zeros(4, np.int64)
    >>> list_offsets(cnt, new_off)
    >>> new_idx, new_xi = np.zeros(4, np.int32), np.zeros((4, 3))
    >>> compact_lists_serial(rows, cnt, old_off, old_idx, old_xi, new_off, new_idx, new_xi)
    >>> new_idx.tolist(), new_xi[:, 0].tolist()
    ([1, 2, 0, 0], [1e-06, 0.0, -1e-06, 0.0])
    """
    for i in prange(row_cnt.shape[0]):
        b = new_off[i]
        o0 = old_off[i]
        o1 = old_off[i + 1]
        for k in range(row_cnt[i]):
            j = row_idx[i, k]
            new_idx[b + k] = j
            xi0 = 0.0
            xi1 = 0.0
            xi2 = 0.0
            for q in range(o0, o1):
                if old_idx[q] == j:
                    xi0 = old_xi[q, 0]
                    xi1 = old_xi[q, 1]
                    xi2 = old_xi[q, 2]
                    break
            new_xi[b + k, 0] = xi0
            new_xi[b + k, 1] = xi1
            new_xi[b + k, 2] = xi2


compact_lists_parallel = njit(cache=True, parallel=True)(_compact_lists_kernel)
compact_lists_serial = njit(cache=True)(
    _serial_clone(_compact_lists_kernel, "compact_lists_serial"))
