"""Liner geometry: triangle meshes of the drum shell (paper §3.1.3.1, Fig. 6a).

The paper loads its shell liner as a triangulated surface from CAD/Gmsh and
models the end walls as planes. We do the same: the shell is a
:class:`TriangleMesh` in the **drum frame** (which turns with the drum), axis
z, spanning ``0 <= z <= L``; the two end walls are the planes ``z = 0`` and
``z = L`` (handled analytically by the engines).

Built-in generators:

* :func:`smooth_cylinder` — a faceted cylinder of radius D/2;
* :func:`lifter_liner` — the cylinder with N lifter bars, rectangular or
  trapezoidal (the default liner: 24 trapezoids with 60° faces, see
  docs/mill.md §2 for why);
* :func:`load_mesh` — any meshio-readable surface (STL, Gmsh ``.msh``, ...).

All lengths in metres.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearvib.errors import ParameterError


@dataclass(frozen=True)
class TriangleMesh:
    """A triangle surface mesh.

    Attributes
    ----------
    vertices : ndarray, shape (n_v, 3)
        Vertex coordinates [m] in the drum frame (axis z).
    triangles : ndarray of int64, shape (n_t, 3)
        Vertex indices of each triangle.

    Examples
    --------
    A single triangle, with its three boundary edges (an open surface):

    >>> import numpy as np
    >>> m = TriangleMesh(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    >>> m.n_triangles, len(m.boundary_edges()[0])
    (1, 3)
    """

    vertices: np.ndarray
    triangles: np.ndarray

    def __post_init__(self) -> None:
        v = np.ascontiguousarray(self.vertices, dtype=np.float64)
        t = np.ascontiguousarray(self.triangles, dtype=np.int64)
        if v.ndim != 2 or v.shape[1] != 3 or t.ndim != 2 or t.shape[1] != 3 or len(t) == 0:
            raise ParameterError("mesh", f"vertices {v.shape}, triangles {t.shape}",
                                 "must be (n, 3) vertices and (m >= 1, 3) triangles")
        if t.min() < 0 or t.max() >= len(v):
            raise ParameterError("mesh", "triangle indices", "must index existing vertices")
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "triangles", t)

    @property
    def n_triangles(self) -> int:
        """Number of triangles [-]."""
        return int(len(self.triangles))

    def corners(self) -> np.ndarray:
        """Triangle corner coordinates, shape (n_t, 3, 3) [m]."""
        return self.vertices[self.triangles]

    def boundary_edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Edges used by one triangle only, and edges used by more than two.

        Returns ``(open_edges, nonmanifold_edges)``, each of shape (k, 2)
        (vertex indices).
        """
        t = self.triangles
        e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        e.sort(axis=1)
        uniq, counts = np.unique(e, axis=0, return_counts=True)
        return uniq[counts == 1], uniq[counts > 2]

    def closedness_problem(self, z_min: float, z_max: float, tol: float = 1e-6) -> str:
        """Why the mesh is *not* closed around the drum, or ``""`` when it is.

        Closed around the drum means: every edge is shared by exactly two
        triangles, except edges lying entirely in the end planes
        ``z = z_min`` or ``z = z_max`` [m] (where the end walls close the
        drum); ``tol`` is relative to the drum length.
        """
        open_e, bad_e = self.boundary_edges()
        if len(bad_e):
            return f"{len(bad_e)} edges shared by more than two triangles"
        if len(open_e):
            z = self.vertices[open_e, 2]
            atol = tol * max(abs(z_max - z_min), 1.0)
            on_end = np.all(np.abs(z - z_min) < atol, axis=1) | np.all(
                np.abs(z - z_max) < atol, axis=1)
            n_open = int(np.count_nonzero(~on_end))
            if n_open:
                return f"{n_open} open edges (holes) away from the end planes"
        return ""

    def inner_radius(self) -> float:
        """Smallest distance from the z axis to the surface [m] (sampled on each triangle)."""
        c = self.corners()
        w = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [.5, .5, 0], [0, .5, .5], [.5, 0, .5],
                      [1 / 3, 1 / 3, 1 / 3], [.25, .75, 0], [.75, .25, 0], [0, .25, .75],
                      [0, .75, .25], [.25, 0, .75], [.75, 0, .25]])
        pts = np.einsum("sk,tkd->tsd", w, c)
        return float(np.min(np.hypot(pts[..., 0], pts[..., 1])))

    def save(self, path: str | Path) -> Path:
        """Write the mesh (STL, .msh, .vtk, ... by suffix) atomically via meshio."""
        import meshio

        from gearvib.io import atomic_path

        path = Path(path)
        with atomic_path(path) as tmp:
            meshio.write(tmp, meshio.Mesh(self.vertices, [("triangle", self.triangles)]))
        return path


def _extrude(profile: np.ndarray, length: float) -> TriangleMesh:
    """Extrude a closed 2-D profile (n, 2) [m] along z from 0 to ``length`` [m]."""
    n = len(profile)
    v = np.zeros((2 * n, 3))
    v[:n, :2] = profile
    v[n:, :2] = profile
    v[n:, 2] = length
    k = np.arange(n)
    k1 = (k + 1) % n
    tri = np.concatenate([np.stack([k, k1, k1 + n], axis=1),
                          np.stack([k, k1 + n, k + n], axis=1)])
    return TriangleMesh(v, tri)


def smooth_cylinder(radius: float, length: float, n_segments: int = 120) -> TriangleMesh:
    """A faceted cylinder, axis z, from z = 0 to ``length``, vertices on ``radius``.

    Parameters
    ----------
    radius : float
        Radius of the vertices [m].
    length : float
        Axial length [m].
    n_segments : int
        Facets around the circle [-].

    Returns
    -------
    TriangleMesh
        Two triangles per facet, closed around the axis.

    Examples
    --------
    The paper's shell, D = 0.8 m, L = 0.4 m, closed except in the end planes:

    >>> m = smooth_cylinder(0.4, 0.4, 120)
    >>> m.n_triangles, m.closedness_problem(0.0, 0.4)
    (240, '')
    >>> round(m.inner_radius(), 5)   # 0.4 cos(pi / 120): the facets' mid-lines
    0.39986
    """
    a = 2.0 * math.pi * np.arange(n_segments) / n_segments
    return _extrude(np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1), length)


def lifter_profile(radius: float, n_lifters: int, height: float, width: float,
                   n_segments: int = 120, face_angle: float = 0.0) -> np.ndarray:
    """Cross-section of a shell with lifter bars, counter-clockwise.

    Bar k is centred on the angle 2πk/N from +x; its top, ``width`` wide,
    lies ``height`` inside the shell of ``radius``. With ``face_angle = 0``
    its sides are parallel to that radius (a rectangular bar); otherwise
    each side leans out by ``face_angle`` from it down to the shell (a
    trapezoid). The shell arcs between bars are split into segments of at
    most 2π/``n_segments``.

    Parameters
    ----------
    radius : float
        Shell radius [m].
    n_lifters : int
        Number of bars N [-].
    height : float
        Radial height of a bar [m].
    width : float
        Width of a bar's top [m].
    n_segments : int
        Segments of the full circle [-].
    face_angle : float
        Lean of each bar face from the radius [deg].

    Returns
    -------
    numpy.ndarray
        Shape (n, 2) profile points [m].

    Examples
    --------
    The bar tops lie at radius - height:

    >>> import numpy as np
    >>> p = lifter_profile(0.4, 8, 0.025, 0.025)
    >>> round(float(np.hypot(p[:, 0], p[:, 1]).min()), 4)
    0.375
    """
    hw = 0.5 * width
    # a face runs from the top corner (R - h, hw) at the face angle from the radial
    # direction until it meets the shell circle: (R - h + t cos a)^2 + (hw + t sin a)^2 = R^2
    a = math.radians(face_angle)
    x0 = radius - height
    bq = x0 * math.cos(a) + hw * math.sin(a)
    t = -bq + math.sqrt(bq * bq - (x0 * x0 + hw * hw - radius * radius))
    u_shell = x0 + t * math.cos(a)
    hb = hw + t * math.sin(a)
    half = math.atan2(hb, u_shell)
    if 2.0 * half * n_lifters >= 2.0 * math.pi:
        raise ParameterError("liner.lifter_face_angle", face_angle,
                             f"must leave room between the {n_lifters} bars (their bases "
                             f"of {2 * hb:.4g} m would overlap)")
    pts: list[tuple[float, float]] = []
    pitch = 2.0 * math.pi / n_lifters
    for k in range(n_lifters):
        phi = k * pitch
        c, s = math.cos(phi), math.sin(phi)
        for u, v in ((u_shell, -hb), (radius - height, -hw), (radius - height, hw),
                     (u_shell, hb)):
            pts.append((u * c - v * s, u * s + v * c))
        a0, a1 = phi + half, phi + pitch - half
        n_arc = max(1, math.ceil((a1 - a0) / (2.0 * math.pi / n_segments)))
        for j in range(1, n_arc):
            a = a0 + (a1 - a0) * j / n_arc
            pts.append((radius * math.cos(a), radius * math.sin(a)))
    return np.array(pts)


def lifter_liner(radius: float, length: float, n_lifters: int, height: float, width: float,
                 n_segments: int = 120, face_angle: float = 0.0) -> TriangleMesh:
    """Shell with ``n_lifters`` bars (see :func:`lifter_profile`), extruded along z.

    Parameters
    ----------
    radius : float
        Shell radius [m].
    length : float
        Axial length [m].
    n_lifters : int
        Number of bars [-].
    height : float
        Radial height of a bar [m].
    width : float
        Width of a bar's top [m].
    n_segments : int
        Segments of the full circle [-].
    face_angle : float
        Lean of each bar face from the radius [deg].

    Returns
    -------
    TriangleMesh
        The liner surface, drum frame [m].

    Examples
    --------
    >>> m = lifter_liner(0.4, 0.4, 24, 0.025, 0.025, face_angle=60.0)
    >>> m.closedness_problem(0.0, 0.4), round(m.inner_radius(), 4)
    ('', 0.375)
    """
    return _extrude(lifter_profile(radius, n_lifters, height, width, n_segments, face_angle),
                    length)


def load_mesh(path: str | Path) -> TriangleMesh:
    """Read a triangle surface (STL, Gmsh .msh, ...) with meshio; coordinates in m.

    Duplicate vertices (STL stores each triangle's corners separately) are
    merged.

    Parameters
    ----------
    path : str or pathlib.Path
        The mesh file.

    Returns
    -------
    TriangleMesh
        Its triangles.

    Raises
    ------
    gearvib.errors.ParameterError
        Missing or unreadable file, or no triangle cells (names
        ``liner.mesh_file``).

    Examples
    --------
    A round trip through STL keeps the triangles:

    >>> import tempfile, pathlib
    >>> m = smooth_cylinder(0.4, 0.4, 24)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = load_mesh(m.save(pathlib.Path(d) / "shell.stl"))
    >>> back.n_triangles, len(back.vertices)
    (48, 48)
    """
    import meshio

    p = Path(path)
    if not p.is_file():
        raise ParameterError("liner.mesh_file", str(p), "must be an existing mesh file")
    try:
        with warnings.catch_warnings():  # meshio's binary-STL size probe overflows noisily
            warnings.simplefilter("ignore", RuntimeWarning)
            m = meshio.read(p)
    except Exception as exc:  # meshio raises many kinds
        raise ParameterError("liner.mesh_file", str(p),
                             f"must be a mesh meshio can read ({exc})") from None
    tris = [c.data for c in m.cells if c.type == "triangle"]
    if not tris:
        raise ParameterError("liner.mesh_file", str(p), "must contain triangle cells")
    tri = np.concatenate(tris)
    # merge duplicate vertices (STL stores each triangle's corners separately)
    pts = np.asarray(m.points, dtype=float)[:, :3]
    key = np.round(pts / (1e-9 + 1e-7 * np.ptp(pts)), 0)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return TriangleMesh(pts[first], inverse.reshape(-1)[tri])


def liner_mesh(scene) -> TriangleMesh:
    """The shell mesh of a :class:`~gearvib.mill.scene.MillScene` (drum frame, m).

    Parameters
    ----------
    scene : gearvib.mill.scene.MillScene
        Its drum and liner description.

    Returns
    -------
    TriangleMesh
        The generated (smooth, lifters) or imported (mesh) liner.

    Raises
    ------
    gearvib.errors.ParameterError
        For an imported mesh that is not closed around the drum.

    Examples
    --------
    >>> from gearvib.mill.scene import MillScene
    >>> m = liner_mesh(MillScene())
    >>> round(float(m.vertices[:, 2].max()), 3)   # spans the drum length L [m]
    0.4
    """
    lin, drum = scene.liner, scene.drum
    if lin.kind == "smooth":
        return smooth_cylinder(drum.radius, drum.length, lin.n_segments)
    if lin.kind == "lifters":
        return lifter_liner(drum.radius, drum.length, lin.n_lifters, lin.lifter_height,
                            lin.lifter_width, lin.n_segments, lin.lifter_face_angle)
    mesh = load_mesh(lin.mesh_file)
    problem = mesh.closedness_problem(0.0, drum.length)
    if problem:
        raise ParameterError("liner.mesh_file", lin.mesh_file,
                             "must be a surface closed around the drum (every edge in two "
                             "triangles except in the end planes z=0 and z=L)", hint=problem)
    return mesh
