"""VTK export of the load-profile snapshots for ParaView (via meshio)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np


def export_vtk(result, directory: str | os.PathLike[str]) -> list[Path]:
    """Write the load-profile snapshots of a mill run as VTK files for ParaView.

    Per snapshot ``balls_XXXX.vtu`` (vertex cells; point data ``radius`` [m],
    ``velocity`` [m/s], ``speed`` [m/s]) and ``liner_XXXX.vtu`` (the liner
    turned to the snapshot's drum angle), plus ``mill.pvd`` (time series);
    atomic writes.

    Parameters
    ----------
    result : gearvib.mill.result.MillResult
        A run with snapshots (positions [m], velocities [m/s]).
    directory : str or path-like
        Output folder (created).

    Returns
    -------
    list of pathlib.Path
        The files written, ``mill.pvd`` last.

    Examples
    --------
    One snapshot of two balls at rest (a synthetic result, no DEM run):

    >>> import tempfile
    >>> import numpy as np
    >>> from gearvib.mill.result import MillResult
    >>> from gearvib.mill.scene import MillScene
    >>> from gearvib.mill.settings import RunSettings
    >>> z = np.zeros(2)
    >>> r = MillResult(MillScene(), RunSettings(duration=0.1), "embedded", np.arange(2) * 1e-4,
    ...                np.zeros((2, 3)), np.zeros((2, 3)), z, z, z.astype(int), z,
    ...                snapshot_time=np.zeros(1),
    ...                snapshot_positions=np.array([[[0.0, -0.3, 0.1], [0.05, -0.3, 0.1]]]),
    ...                snapshot_velocities=np.zeros((1, 2, 3)))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     print([p.name for p in export_vtk(r, d)])
    ['balls_0000.vtu', 'liner_0000.vtu', 'mill.pvd']
    """
    import meshio

    from gearvib.io import atomic_path
    from gearvib.mill.liner import liner_mesh

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    mesh = liner_mesh(result.scene)
    written: list[Path] = []
    entries: list[str] = []
    n = result.snapshot_positions.shape[1] if result.snapshot_positions.ndim == 3 else 0
    for k, t in enumerate(result.snapshot_time):
        p = np.asarray(result.snapshot_positions[k], dtype=float)
        v = np.asarray(result.snapshot_velocities[k], dtype=float)
        balls = meshio.Mesh(p, [("vertex", np.arange(n).reshape(-1, 1))],
                            point_data={"radius": np.full(n, result.scene.ball_radius),
                                        "velocity": v, "speed": np.linalg.norm(v, axis=1)})
        ang = result.drum_angle0 + result.omega * float(t)
        c, s = math.cos(ang), math.sin(ang)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        liner = meshio.Mesh(mesh.vertices @ rot.T, [("triangle", mesh.triangles)])
        for name, m in ((f"balls_{k:04d}.vtu", balls), (f"liner_{k:04d}.vtu", liner)):
            path = out / name
            with atomic_path(path) as tmp:
                meshio.write(tmp, m, file_format="vtu")
            written.append(path)
            entries.append(f'    <DataSet timestep="{float(t):.6g}" part="{name[:5] == "liner"}:d" '
                           f'file="{name}"/>')
    pvd = out / "mill.pvd"
    body = "\n".join(e.replace('part="False:d"', 'part="0"').replace('part="True:d"', 'part="1"')
                     for e in entries)
    with atomic_path(pvd) as tmp:
        tmp.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                       f"  <Collection>\n{body}\n  </Collection>\n</VTKFile>\n")
    written.append(pvd)
    return written
