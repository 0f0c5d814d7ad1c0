"""Closest point of a triangle to a point (numba), for sphere–liner contacts.

Ericson, *Real-Time Collision Detection* (2005), §5.1.5. The region code says
which feature of the triangle the closest point lies on: 0 = face interior,
1 = edge ab, 2 = edge bc, 3 = edge ca, 4 = vertex a, 5 = vertex b,
6 = vertex c. Lengths in metres.
"""

from __future__ import annotations

from numba import njit

FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERT_A, VERT_B, VERT_C = range(7)


@njit(cache=True, inline="always")
def closest_point_on_triangle(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Closest point (qx, qy, qz) of triangle abc to point p, and its region code.

    Parameters
    ----------
    px, py, pz : float
        The point p [m].
    ax, ay, az, bx, by, bz, cx, cy, cz : float
        The triangle's vertices a, b, c [m].

    Returns
    -------
    tuple
        ``(qx, qy, qz, region)``: the closest point [m] and the feature it lies
        on (0 face, 1-3 edges ab, bc, ca, 4-6 vertices a, b, c).

    References
    ----------
    .. [1] C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann, 2005,
       §5.1.5.

    Examples
    --------
    Above the face of the unit right triangle in z = 0, and beyond vertex b:

    >>> closest_point_on_triangle(0.2, 0.2, 1.0, 0, 0, 0, 1, 0, 0, 0, 1, 0)
    (0.2, 0.2, 0.0, 0)
    >>> closest_point_on_triangle(2.0, -1.0, 0.0, 0, 0, 0, 1, 0, 0, 0, 1, 0)
    (1.0, 0.0, 0.0, 5)
    """
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az, 4
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bx, by, bz, 5
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return ax + v * abx, ay + v * aby, az + v * abz, 1
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cx, cy, cz, 6
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return ax + w * acx, ay + w * acy, az + w * acz, 3
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz), 2
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return ax + abx * v + acx * w, ay + aby * v + acy * w, az + abz * v + acz * w, 0
