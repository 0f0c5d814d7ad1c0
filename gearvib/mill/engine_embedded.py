"""The embedded DEM engine (numba): balls, liner triangles, end walls, rotating drum.

One time step (Eq. 16, :mod:`gearvib.mill.integrate`):

1. rebuild the Verlet lists when a ball has moved more than half the skin
   (:mod:`gearvib.mill.neighbours`);
2. :func:`ball_forces` — **per ball, in parallel**: its ball–ball contacts
   (each pair is evaluated by both balls, in exactly mirrored arithmetic, so
   the two forces are exact opposites and momentum is conserved to round-off)
   and its liner/end-wall contacts (Eqs. 14–15, :mod:`gearvib.mill.contact`);
   every ball writes only its own rows, so there are no races and the result
   does not depend on the thread count; the same kernel turns the ball's
   force and torque into its new half-step velocities (Eq. 16), written into
   a second velocity buffer (its neighbours still read the old one);
3. :func:`~gearvib.mill.integrate.leapfrog` — the positions, in parallel; the
   two velocity buffers are swapped;
4. a serial, fixed-order loop sums the drum force/torque over the balls
   (deterministic), collects finished flights and checks for a blow-up.

Sphere–liner contacts: the liner is a triangle mesh static in the drum frame;
a ball's centre is turned into the drum frame, and each candidate triangle
gives its closest point (face, edge or vertex) and distance. A faceted
surface would otherwise push a ball once per facet it overlaps, so the
contacts are grouped by surface patch: the deepest overlap is kept and every
other one whose normal lies within :data:`SURFACE_ANGLE` (30°) of it is
dropped; repeated until none is left. The force is then the gradient of
``½ K_n max(δ)²`` over each patch — still conservative (energy is kept with
e = 1, see the tests) —, while a ball in the concave corner of a lifter
and the shell (90°) keeps both contacts. When the deepest facet of a patch
changes, the tangential spring moves with it. The end walls are the planes
z = 0 and z = L, turning with the drum.

Memory layout, so that a step costs the same per ball at 10³ and 10⁵ balls
(docs/mill.md, "Scaling in N"): at 10⁵ balls nothing fits a cache, and a step
is paid in the bytes it streams from memory, so

* the neighbour and wall-candidate lists are packed (CSR-like, int32 ids,
  :mod:`gearvib.mill.neighbours`) and double-buffered by swapping;
* the scratch of the liner-contact grouping (``wc_*``: candidate slot, kind,
  closest point, distance, in-contact flags) is only needed within one ball's
  iteration, so it has one row per *thread* (``numba.get_thread_id()``), not
  per ball, and stays in L1 cache;
* forces and torques never go through memory (step 2 above), and the drum
  frame of the rebuild's reference positions is recomputed, not stored;
* a ball's shares of the drum force are written only while it touches a
  wall (``ncw > 0``); the recorder adds only those (the others are exactly
  zero, so the sums are bitwise the same).

The balls are never re-sorted: :func:`~gearvib.mill.packing.initial_packing`
numbers them along the drum axis, and balls hardly travel along it, so a
ball's neighbours stay within a few hundred ids (a window of ≈ 70 kB of
positions and velocities, L2-resident) for the whole run; a random numbering
costs ≈ 1.8× at 10⁵ balls (docs/mill.md).

Kernel records (issue 13): :func:`advance` hands the compiled step loop
``_advance`` its state as a few :class:`typing.NamedTuple` records grouped by
meaning, built from :class:`DemSystem` (whose ``arrays`` dict holds the
buffers) and the :class:`Recorder` at each call — N balls, T threads, M liner
triangles, S samples:

* :class:`Stepping` — dt [s], drum speed ω [rad/s] and its start step,
  gravity [m/s²], 1/m [1/kg], 1/I [1/(kg·m²)], fixed rotation, skin [m], box
  radius [m]; :class:`Contact` — r [m], K_n, K_s [N/m], the four dampings
  [N·s/m], μ_ball, μ_wall, μ_roll [-], drum length L [m] (= ``DemSystem.fp``);
* :class:`Balls` — positions (N, 3) [m], velocities v(t − dt/2) [m/s] and
  angular velocities [rad/s], and the two buffers the force kernel writes
  v(t + dt/2), ω(t + dt/2) into (swapped by the loop);
* :class:`BallLoads` — per ball: its force on the shell and on the end walls
  (N, 3) [N], their torques about +z (N,) [N·m], the sum of its wall-force
  magnitudes [N], its wall and ball contact counts, and its flight state
  (flying, apex [m], drop height of a flight that just ended [m]);
* four :class:`PackedList` — the ball–ball and ball–wall candidate lists
  (offsets, int32 ids; −1/−2 = end walls z = 0 / L) with their tangential
  springs ξ (capacity, 3) [m], each current and spare (double-buffered);
  :class:`ListRows` — the unpacked rows the list builders fill;
* :class:`WallScratch` — per-thread rows (T, ·) of the one-contact-per-patch
  grouping: slot, state, closest point [m], distance [m], spring in use;
* :class:`Liner` — triangle corners (M, 3, 3) [m] in the drum frame and their
  cell grid; :class:`BallGrid` — the balls' cell grid (lab frame);
  :class:`Moved` — positions [m] and drum angle (cos, sin) at the last list
  build, squared displacements since [m²], blow-up flags;
* :class:`Recording` — first recorded step, steps per sample, the per-sample
  sums (S, ·) of the drum force [N], torque [N·m], force magnitudes [N] and
  contact counts, the flight drops [m] and counters, the smallest drop [m].

The force kernel reads every field it needs into a local before its
``prange`` loop (numba 0.68 loses stores into an array reached through a
NamedTuple attribute, or a tuple unpacked, inside a parallel loop) and is
split into inlined helpers that take and return scalars only (pair force,
wall-contact force, rolling resistance, end-wall point, velocity kick,
flight), as :mod:`gearvib.mill.contact` does: helpers that took the arrays
made a step 1.5–2.7× slower. Results are bitwise those of the 81-argument
kernel of commit 7908aa1 (``tests/mill/test_kernel_reference.py``).

All SI units (m, s, kg, N, rad).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numba
import numpy as np
from numba import njit, prange

from gearvib.errors import EngineError, ParameterError, check_int
from gearvib.mill.contact import (
    damping_coefficient,
    effective_mass,
    normal_force,
    tangential_force,
)
from gearvib.mill.contact_model import SURFACE_ANGLE
from gearvib.mill.geometry import closest_point_on_triangle
from gearvib.mill.integrate import choose_time_step, leapfrog_parallel, leapfrog_serial
from gearvib.mill.jit import serial_clone as _serial_clone
from gearvib.mill.liner import TriangleMesh, liner_mesh
from gearvib.mill.neighbours import (
    bin_points,
    bin_triangles,
    build_ball_lists_parallel,
    build_ball_lists_serial,
    build_wall_lists_parallel,
    build_wall_lists_serial,
    compact_lists_parallel,
    compact_lists_serial,
    list_offsets,
)
from gearvib.mill.packing import initial_packing
from gearvib.mill.result import MillResult
from gearvib.progress import Progress, check_progress, fraction_progress

#: capacity of a ball's ball-neighbour list (12 touching + skin) [-]
MAX_BALL_NEIGHBOURS = 24
#: smallest capacity of a ball's wall-candidate list [-] (grown with r / facet size)
MIN_WALL_CANDIDATES = 24
#: below this many balls the serial kernels are used with numba's workqueue/TBB layers,
#: whose two thread synchronisations per step cost more than they save below it [-]
PARALLEL_MIN_BALLS = 2000
#: ... and with numba's OpenMP threading layer (:mod:`gearvib.mill.jit`, the default
#: here), whose regions start in microseconds: 2 threads gave 1.3x serial at 553 balls [-]
PARALLEL_MIN_BALLS_OMP = 500
#: Verlet skin as a fraction of the ball diameter [-]
SKIN_FRACTION = 0.1

# indices into the float parameter vector ``DemSystem.fp`` (the fields of :class:`Contact`)
_R, _KN, _KS, _CNB, _CTB, _CNW, _CTW, _MUB, _MUW, _MUR, _L = range(11)


# ---------------------------------------------------------------------------
# kernel records (layout and units: module docstring, "Kernel records")
# ---------------------------------------------------------------------------
class Contact(NamedTuple):
    """Contact law (Eqs. 14–15) and drum length: ``DemSystem.fp`` as a record.

    Attributes
    ----------
    r : float
        Ball radius [m].
    kn, ks : float
        Normal and tangential stiffness K_n, K_s [N/m].
    cnb, ctb : float
        Ball–ball normal and tangential damping η_n, η_s [N·s/m].
    cnw, ctw : float
        Ball–wall normal and tangential damping η_n, η_s [N·s/m].
    mub, muw : float
        Ball–ball and ball–wall friction coefficients μ [-].
    mur : float
        Rolling friction coefficient [-].
    length : float
        Drum length L: end walls at z = 0 and z = L [m].

    Examples
    --------
    The stiffness and length are the scene's; with the same restitution for
    both, the wall damping is √2 times the ball–ball one (η ∝ √m*, effective
    mass m for a ball on the wall, m/2 for two balls):

    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> cp = Contact(*contact_parameters(scene).tolist())
    >>> cp.kn == scene.material.normal_stiffness, cp.length == scene.drum.length
    (True, True)
    >>> scene.material.restitution_ball == scene.material.restitution_wall
    True
    >>> round(cp.cnw / cp.cnb, 6)
    1.414214
    """

    r: float
    kn: float
    ks: float
    cnb: float
    ctb: float
    cnw: float
    ctw: float
    mub: float
    muw: float
    mur: float
    length: float


class Stepping(NamedTuple):
    """Time step, drum motion and the balls' common constants.

    Attributes
    ----------
    dt : float
        Time step [s].
    omega : float
        Drum speed once it turns [rad/s].
    rot_start : int
        Global step from which the drum turns [-].
    gx, gy, gz : float
        Gravity [m/s²].
    inv_m : float
        1 / ball mass [1/kg].
    inv_i : float
        1 / ball moment of inertia [1/(kg·m²)].
    fix_rot : bool
        The balls' rotation is blocked.
    skin : float
        Verlet skin [m].
    bound_r : float
        Radius a ball centre must stay within [m].

    Examples
    --------
    Built by ``_kernel_records`` from a :class:`DemSystem`: the 37 ball masses
    sum to the charge mass, I = 2 m r² / 5 (solid sphere), the skin is 0.1 D_b:

    >>> import math
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> sp.dt, sp.gy, sp.omega
    (2e-05, -9.81, 0.0)
    >>> math.isclose(system.n_balls / sp.inv_m, scene.charge_mass)
    True
    >>> math.isclose(1.0 / sp.inv_i, 0.4 / sp.inv_m * cp.r**2)
    True
    >>> round(sp.skin / (2.0 * cp.r), 12)
    0.1
    """

    dt: float
    omega: float
    rot_start: int
    gx: float
    gy: float
    gz: float
    inv_m: float
    inv_i: float
    fix_rot: bool
    skin: float
    bound_r: float


class Balls(NamedTuple):
    """Kinematic state of the N balls (lab frame).

    Attributes
    ----------
    pos : ndarray (N, 3)
        Centres x(t) [m].
    vel : ndarray (N, 3)
        Velocities v(t − dt/2) [m/s].
    angvel : ndarray (N, 3)
        Angular velocities ω(t − dt/2) [rad/s].
    vel_new : ndarray (N, 3)
        v(t + dt/2), written by the force kernel [m/s].
    angvel_new : ndarray (N, 3)
        ω(t + dt/2), written by the force kernel [rad/s].

    Examples
    --------
    The record holds the system's own arrays (no copies):

    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> balls.pos.shape, balls.vel.dtype
    ((37, 3), dtype('float64'))
    >>> balls.pos is system.pos, balls.vel is system.vel
    (True, True)
    """

    pos: np.ndarray
    vel: np.ndarray
    angvel: np.ndarray
    vel_new: np.ndarray
    angvel_new: np.ndarray


class BallLoads(NamedTuple):
    """Per-ball results of the last step: shares of the drum load, contacts, flights.

    The shares (``fdsh`` … ``fabs``) are written only for balls with a wall
    contact (``ncw > 0``); the recorder reads them only for those.

    Attributes
    ----------
    fdsh : ndarray (N, 3)
        Force of the ball on the shell (liner) [N].
    fden : ndarray (N, 3)
        Force of the ball on the end walls [N].
    tdsh : ndarray (N,)
        Torque about +z of that force on the shell [N·m].
    tden : ndarray (N,)
        The same on the end walls [N·m].
    fabs : ndarray (N,)
        Sum of the wall-contact force magnitudes [N].
    ncw, ncb : ndarray (N,) of int32
        Wall and ball contacts [-].
    flying : ndarray (N,) of bool
        The ball touches nothing.
    apex : ndarray (N,)
        Highest y of the current flight [m].
    landed : ndarray (N,)
        Drop height of a flight that ended this step, else −1 [m].

    Examples
    --------
    Every ball–ball contact is counted by both balls, so the total is even; a
    ball flies exactly when it touches nothing:

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> out.ncw.dtype, out.fdsh.shape
    (dtype('int32'), (37, 3))
    >>> int(out.ncb.sum()) % 2
    0
    >>> bool(np.all(out.flying == (out.ncw + out.ncb == 0)))
    True
    """

    fdsh: np.ndarray
    fden: np.ndarray
    tdsh: np.ndarray
    tden: np.ndarray
    fabs: np.ndarray
    ncw: np.ndarray
    ncb: np.ndarray
    flying: np.ndarray
    apex: np.ndarray
    landed: np.ndarray


class PackedList(NamedTuple):
    """One packed (CSR-like) contact-candidate list with its tangential springs.

    Ball i's entries are ``off[i]:off[i + 1]``; ``idx`` holds ball ids (ball–ball
    list) or liner triangle ids, −1 (end wall z = 0), −2 (z = L) (wall list).

    Attributes
    ----------
    off : ndarray (N + 1,) of int64
        Offsets [-].
    idx : ndarray (capacity,) of int32
        Ids [-].
    xi : ndarray (capacity, 3)
        Tangential spring elongations ξ (Eq. 15) [m].

    Examples
    --------
    ``lists`` = (ball–ball current, spare, ball–wall current, spare); the
    ball–ball list is symmetric (both balls of a pair evaluate it):

    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> nb = lists[0]
    >>> nb.off.shape, int(nb.off[0]), nb.idx.dtype, nb.xi.shape == (nb.idx.size, 3)
    ((38,), 0, dtype('int32'), True)
    >>> pairs = {(i, int(j)) for i in range(37) for j in nb.idx[nb.off[i]:nb.off[i + 1]]}
    >>> pairs == {(j, i) for i, j in pairs}
    True
    """

    off: np.ndarray
    idx: np.ndarray
    xi: np.ndarray


class ListRows(NamedTuple):
    """Unpacked rows the list builders fill before packing.

    Attributes
    ----------
    nb_row : ndarray (N, MAX_BALL_NEIGHBOURS) of int32
        Ball ids [-].
    nb_rcnt : ndarray (N,) of int64
        Entries per row [-].
    wl_row : ndarray (N, n_wall) of int32
        Wall ids [-].
    wl_rcnt : ndarray (N,) of int64
        Entries per row [-].

    Examples
    --------
    The current :class:`PackedList` is these rows, packed:

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> nb = lists[0]
    >>> rows.nb_row.shape == (37, MAX_BALL_NEIGHBOURS)
    True
    >>> bool(np.array_equal(nb.off[1:], np.cumsum(rows.nb_rcnt)))
    True
    >>> all(np.array_equal(nb.idx[nb.off[i]:nb.off[i + 1]], rows.nb_row[i, :rows.nb_rcnt[i]])
    ...     for i in range(37))
    True
    """

    nb_row: np.ndarray
    nb_rcnt: np.ndarray
    wl_row: np.ndarray
    wl_rcnt: np.ndarray


class WallScratch(NamedTuple):
    """Per-thread scratch of the one-contact-per-patch grouping (row = thread id).

    Attributes
    ----------
    slot : ndarray (T, n_wall) of int64
        Slot of the candidate in the ball's wall list [-].
    kind : ndarray (T, n_wall) of int64
        State (0 open, 1 kept, −1 dropped; 3 end wall) [-].
    q : ndarray (T, n_wall, 3)
        Closest point, drum frame [m].
    d : ndarray (T, n_wall)
        Distance centre–closest point [m].
    on : ndarray (T, n_wall) of bool
        The list slot's spring is in use this step.

    Examples
    --------
    One row per numba thread, as wide as a ball's wall-candidate row:

    >>> import numba
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> sc.slot.shape == (numba.config.NUMBA_NUM_THREADS, rows.wl_row.shape[1])
    True
    >>> sc.q.shape[2], sc.on.dtype
    (3, dtype('bool'))
    """

    slot: np.ndarray
    kind: np.ndarray
    q: np.ndarray
    d: np.ndarray
    on: np.ndarray


class Liner(NamedTuple):
    """The liner triangles (static in the drum frame) and their grid.

    Attributes
    ----------
    corners : ndarray (M, 3, 3)
        Triangle corners, drum frame [m].
    tri_vid : ndarray (M, 3)
        Vertex ids of the triangles [-].
    lo : ndarray (3,)
        Grid origin [m].
    inv : float
        1 / cell size [1/m].
    dims : ndarray (3,) of int64
        Cells per axis [-].
    cell_start : ndarray (cells + 1,) of int64
        Offsets into ``cell_tris`` [-].
    cell_tris : ndarray
        Triangle ids per cell [-].

    Examples
    --------
    The corners are the mesh's vertices; the outermost lie on the shell
    (D = 0.8 m):

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> bool(np.array_equal(liner.corners, system.mesh.vertices[liner.tri_vid]))
    True
    >>> int(liner.cell_start[-1]) == liner.cell_tris.size
    True
    >>> round(float(np.hypot(liner.corners[..., 0], liner.corners[..., 1]).max()), 6)
    0.4
    """

    corners: np.ndarray
    tri_vid: np.ndarray
    lo: np.ndarray
    inv: float
    dims: np.ndarray
    cell_start: np.ndarray
    cell_tris: np.ndarray


class BallGrid(NamedTuple):
    """Cell grid of the balls (lab frame) of the list rebuilds.

    Attributes
    ----------
    lo : ndarray (3,)
        Grid origin [m].
    inv : float
        1 / cell size [1/m].
    dims : ndarray (3,) of int64
        Cells per axis [-].
    cell_start : ndarray (cells + 1,) of int64
        Offsets into ``sorted_idx`` [-].
    sorted_idx : ndarray (N,) of int64
        Ball ids sorted by cell [-].
    cell_of : ndarray (N,) of int64
        Cell of each ball [-].

    Examples
    --------
    Every ball is binned once; a cell is one diameter plus the skin (1.1 D_b):

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> bool(np.array_equal(np.sort(grid.sorted_idx), np.arange(37)))
    True
    >>> int(grid.cell_start[-1]), bool(grid.cell_start.size == np.prod(grid.dims) + 1)
    (37, True)
    >>> round(1.0 / grid.inv / (2.0 * cp.r), 12)
    1.1
    """

    lo: np.ndarray
    inv: float
    dims: np.ndarray
    cell_start: np.ndarray
    sorted_idx: np.ndarray
    cell_of: np.ndarray


class Moved(NamedTuple):
    """Displacements since the last list build, and the blow-up flags.

    Attributes
    ----------
    ref_lab : ndarray (N, 3)
        Centres at the last build, lab frame [m].
    ref_cs : ndarray (2,)
        Cosine and sine of the drum angle at that build [-].
    disp2 : ndarray (N,)
        Squared displacement since then (lab or drum frame) [m²].
    bad : ndarray (N,) of bool
        Not finite or outside the drum.

    Examples
    --------
    With the drum at rest (angle 0) the drum frame is the lab frame:

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)   # 37 balls
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)   # 0.1 s of falling and bouncing, drum at rest
    >>> sp, cp, balls, out, lists, rows, sc, liner, grid, moved, rec = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> moved.ref_cs
    array([1., 0.])
    >>> d2 = ((system.pos - moved.ref_lab) ** 2).sum(axis=1)
    >>> bool(np.allclose(moved.disp2, d2, rtol=0.0, atol=1e-18)), bool(moved.bad.any())
    (True, False)
    """

    ref_lab: np.ndarray
    ref_cs: np.ndarray
    disp2: np.ndarray
    bad: np.ndarray


class Recording(NamedTuple):
    """The recorder's buffers (:class:`Recorder`): sums over the steps of a sample.

    Attributes
    ----------
    start : int
        Global step of the first recorded step [-].
    sps : int
        Steps per sample [-].
    fsh : ndarray (S, 3)
        Force on the shell [N].
    fen : ndarray (S, 3)
        Force on the end walls [N].
    tsh : ndarray (S,)
        Torque about +z on the shell [N·m].
    ten : ndarray (S,)
        Torque about +z on the end walls [N·m].
    fabs : ndarray (S,)
        Sum of the wall-contact force magnitudes [N].
    ncw : ndarray (S,) of int64
        Wall contacts [-].
    ncb : ndarray (S,) of int64
        Ball contacts (each pair twice) [-].
    flights : ndarray (F,)
        Drop heights of the finished flights [m].
    counters : ndarray (2,)
        [number of flights, largest drop [m]].
    min_drop : float
        Smallest drop counted as a flight [m].

    Examples
    --------
    The record holds the :class:`Recorder`'s own buffers:

    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5)
    >>> recorder = Recorder(n_samples=4, steps_per_sample=50, start_step=0)
    >>> r = _kernel_records(system, recorder)[-1]
    >>> r.fsh is recorder.fsh, r.fsh.shape, r.sps, r.start
    (True, (4, 3), 50, 0)
    """

    start: int
    sps: int
    fsh: np.ndarray
    fen: np.ndarray
    tsh: np.ndarray
    ten: np.ndarray
    fabs: np.ndarray
    ncw: np.ndarray
    ncb: np.ndarray
    flights: np.ndarray
    counters: np.ndarray
    min_drop: float


# ---------------------------------------------------------------------------
# force kernel: scalar pieces (inlined; arrays are read and written only by the
# kernel itself: helpers that took the arrays made a step 1.5-2.7x slower,
# probably numba's reference counting of array arguments; docs/mill.md §6)
# ---------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _ball_pair(law, dt, bi, dvec, vj, wj, xi, acc):
    """Ball–ball contact force (Eqs. 14–15) of ball j on ball i.

    ``law`` = (r [m], K_n, K_s [N/m], η_n, η_s [N·s/m], μ, μ_roll [-]); ``bi`` =
    ball i's centre [m], velocity [m/s], angular velocity [rad/s] (9 values);
    ``dvec`` = (x_j − x_i (3) [m], its squared length [m²], 0 < d² < 4r²); ``vj``,
    ``wj`` ball j's velocity [m/s] and angular velocity [rad/s]; ``xi`` the old
    tangential spring [m]; ``acc`` the force [N] and torque [N·m] sums on i.
    Returns ``acc`` with this contact added, and the new spring (9 values). Both
    balls of a pair evaluate it in exactly mirrored arithmetic (opposite forces
    to round-off)."""
    r, kn, ks, cn, ct, mu, mur = law
    pix, piy, piz, vix, viy, viz, wix, wiy, wiz = bi
    dx, dy, dz, d2 = dvec
    vjx, vjy, vjz = vj
    wjx, wjy, wjz = wj
    fx, fy, fz, tx, ty, tz = acc
    d = math.sqrt(d2)
    nx = dx / d
    ny = dy / d
    nz = dz / d
    overlap = 2.0 * r - d
    sx = r * wix + r * wjx
    sy = r * wiy + r * wjy
    sz = r * wiz + r * wjz
    vrx = (vix - vjx) + (sy * nz - sz * ny)
    vry = (viy - vjy) + (sz * nx - sx * nz)
    vrz = (viz - vjz) + (sx * ny - sy * nx)
    vn = vrx * nx + vry * ny + vrz * nz
    fn = normal_force(kn, cn, overlap, vn)
    vtx = vrx - vn * nx
    vty = vry - vn * ny
    vtz = vrz - vn * nz
    f0, f1, f2, x0, x1, x2, _ = tangential_force(
        xi[0], xi[1], xi[2], nx, ny, nz, vtx, vty, vtz, ks, ct, mu, fn, dt)
    fx += f0 - fn * nx
    fy += f1 - fn * ny
    fz += f2 - fn * nz
    # torque on i: (r n) x F_t
    tx += r * (ny * f2 - nz * f1)
    ty += r * (nz * f0 - nx * f2)
    tz += r * (nx * f1 - ny * f0)
    if mur > 0.0 and fn > 0.0:
        tx, ty, tz = _rolling_resistance(mur * r * fn, wix - wjx, wiy - wjy, wiz - wjz,
                                         tx, ty, tz)
    return fx, fy, fz, tx, ty, tz, x0, x1, x2


@njit(cache=True, inline="always")
def _rolling_resistance(mag, wx, wy, wz, tx, ty, tz):
    """Rolling resistance: the torque sums (tx, ty, tz) [N·m] minus ``mag`` [N·m]
    (μ_roll r F_n) along the relative angular velocity (wx, wy, wz) [rad/s]."""
    wn = math.sqrt(wx * wx + wy * wy + wz * wz)
    if wn > 0.0:
        m = mag / wn
        tx -= m * wx
        ty -= m * wy
        tz -= m * wz
    return tx, ty, tz


@njit(cache=True, inline="always")
def _end_wall_point(t, px, py, length):
    """Closest point [m] of end wall ``t`` (−1: z = 0, −2: z = ``length`` [m]) to
    the centre (px, py, ·) [m] (drum frame)."""
    if t == -1:
        return px, py, 0.0
    return px, py, length


@njit(cache=True, inline="always")
def _ball_wall(law, dt, omega, cs, p, bi, qd, dd, xi, end_wall, acc, sh):
    """Force of one kept wall contact (liner facet or end wall) on ball i.

    ``law`` as in :func:`_ball_pair` (wall damping and friction); drum angle of
    cosine/sine ``cs``, turning at ``omega`` [rad/s]; ``p`` the centre and ``qd``
    the contact's closest point, drum frame [m], at distance ``dd`` [m];
    ``bi`` ball i's state (lab frame, as in :func:`_ball_pair`); ``xi`` the old
    spring [m]; ``end_wall``: the contact is with an end wall. Returns ``acc``
    (force [N] and torque [N·m] sums on the ball) and ``sh`` (the ball's load on
    the drum: force on the shell (3) and on the end walls (3) [N], their torques
    about +z [N·m], the sum of the force magnitudes [N]) with this contact
    added, and the new spring (18 values)."""
    r, kn, ks, cn, ct, mu, mur = law
    c, s = cs
    px, py, pz = p
    pix, piy, piz, vix, viy, viz, wix, wiy, wiz = bi
    qdx, qdy, qdz = qd
    fx, fy, fz, tx, ty, tz = acc
    sfx, sfy, sfz, efx, efy, efz, stz, etz, fsum = sh
    ndx = (px - qdx) / dd
    ndy = (py - qdy) / dd
    ndz = (pz - qdz) / dd
    # to the lab frame
    nx = c * ndx - s * ndy
    ny = s * ndx + c * ndy
    nz = ndz
    qx = c * qdx - s * qdy
    qy = s * qdx + c * qdy
    overlap = r - dd
    # velocity of the ball's contact point (lever -r n) minus the wall's
    lx = -r * nx
    ly = -r * ny
    lz = -r * nz
    vrx = vix + (wiy * lz - wiz * ly) + omega * qy
    vry = viy + (wiz * lx - wix * lz) - omega * qx
    vrz = viz + (wix * ly - wiy * lx)
    vdot = vrx * nx + vry * ny + vrz * nz
    fn = normal_force(kn, cn, overlap, -vdot)  # overlap rate = -vdot
    vtx = vrx - vdot * nx
    vty = vry - vdot * ny
    vtz = vrz - vdot * nz
    f0, f1, f2, x0, x1, x2, _ = tangential_force(
        xi[0], xi[1], xi[2], nx, ny, nz, vtx, vty, vtz, ks, ct, mu, fn, dt)
    bx = fn * nx + f0
    by = fn * ny + f1
    bz = fn * nz + f2
    fx += bx
    fy += by
    fz += bz
    tx += ly * f2 - lz * f1
    ty += lz * f0 - lx * f2
    tz += lx * f1 - ly * f0
    if mur > 0.0 and fn > 0.0:
        tx, ty, tz = _rolling_resistance(mur * r * fn, wix, wiy, wiz - omega, tx, ty, tz)
    # on the drum: -F at q; torque about +z
    tq = qx * (-by) - qy * (-bx)
    fsum += math.sqrt(bx * bx + by * by + bz * bz)
    if end_wall:
        efx -= bx
        efy -= by
        efz -= bz
        etz += tq
    else:
        sfx -= bx
        sfy -= by
        sfz -= bz
        stz += tq
    return (fx, fy, fz, tx, ty, tz, sfx, sfy, sfz, efx, efy, efz, stz, etz, fsum,
            x0, x1, x2)


@njit(cache=True, inline="always")
def _kick(bi, acc, kin, fix_rot):
    """Eq. 16, velocities: v(t + dt/2) = v(t − dt/2) + a(t) dt and the same for ω,
    from ball i's state ``bi`` (as in :func:`_ball_pair`), its force and torque
    sums ``acc`` [N, N·m] and ``kin`` = (dt [s], 1/m [1/kg], 1/I [1/(kg·m²)],
    gravity x, y, z [m/s²]); ``fix_rot`` keeps ω. Returns (v, ω) [m/s, rad/s]."""
    pix, piy, piz, vix, viy, viz, wix, wiy, wiz = bi
    fx, fy, fz, tx, ty, tz = acc
    dt, inv_m, inv_i, gx, gy, gz = kin
    vx = vix + (fx * inv_m + gx) * dt
    vy = viy + (fy * inv_m + gy) * dt
    vz = viz + (fz * inv_m + gz) * dt
    if fix_rot:
        return vx, vy, vz, wix, wiy, wiz
    return vx, vy, vz, wix + tx * inv_i * dt, wiy + ty * inv_i * dt, wiz + tz * inv_i * dt


@njit(cache=True, inline="always")
def _flight(flying, apex, ncontacts, y):
    """A ball's free flight after a step at height ``y`` [m] with ``ncontacts``
    contacts: it starts when the ball touches nothing and ends at its next
    contact. Returns the new (flying, apex [m]) and the drop height apex − y [m]
    of a flight that ended now (else −1)."""
    landed = -1.0
    if flying:
        if ncontacts > 0:
            landed = apex - y
            flying = False
        elif y > apex:
            apex = y
    elif ncontacts == 0:
        flying = True
        apex = y
    return flying, apex, landed


def _ball_forces_kernel(cp, sp, theta, omega, balls, nb, wl, liner, sc, out):
    """Contact forces and torques on every ball, turned at once into its new
    (half-step) velocities ``balls.vel_new``, ``balls.angvel_new`` (Eq. 16, first
    half), and each ball's share of the drum load into ``out``, in parallel over
    balls (no races: every ball writes its own rows; ``balls.vel``/``angvel`` are
    only read).

    Every record field is read into a local before the ``prange`` loop: with
    numba 0.68 a store into an array reached inside a parallel loop through a
    NamedTuple attribute, or through a tuple unpacked there, is lost (the serial
    kernel is unaffected; ``tests/mill/test_kernel_reference.py`` catches it).
    The helpers take and return scalars only. ``ball_forces_parallel`` and
    ``ball_forces_serial`` compile this kernel with and without threads; they
    give bitwise the same result.

    Parameters
    ----------
    cp : Contact
        Contact law [m, N/m, N·s/m, -].
    sp : Stepping
        Time step [s], gravity [m/s²], 1/m [1/kg], 1/I [1/(kg·m²)].
    theta : float
        Drum angle of this step [rad].
    omega : float
        Drum speed of this step, 0 before it starts [rad/s].
    balls : Balls
        Positions [m] and velocities [m/s, rad/s]; ``vel_new`` and
        ``angvel_new`` are overwritten.
    nb, wl : PackedList
        The current ball–ball and ball–wall lists; their springs ξ [m] are updated.
    liner : Liner
        Triangles, drum frame [m].
    sc : WallScratch
        Per-thread scratch (overwritten).
    out : BallLoads
        Overwritten with each ball's drum-load shares [N, N·m], contact counts
        and flight state.

    Returns
    -------
    None
        The results are in ``balls.vel_new``, ``balls.angvel_new``, ``out``.

    References
    ----------
    .. [1] P. A. Cundall and O. D. L. Strack, "A discrete numerical model for
       granular assemblies", *Géotechnique* 29 (1979) 47-65,
       doi:10.1680/geot.1979.29.1.47.

    Examples
    --------
    37 balls after 0.1 s of bouncing in the drum at rest. The ball–ball
    forces cancel in pairs, so the balls' total momentum change over the step
    is their weight minus the forces they put on the walls (Newton's third
    law), N m g − Σ F_wall = m Σ Δv / dt:

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)
    >>> sp, cp, balls, out, lists, rows, sc, liner, *_ = _kernel_records(
    ...     system, Recorder(1, 1, 0))
    >>> ball_forces_serial(cp, sp, 0.0, 0.0, balls, lists[0], lists[2], liner, sc, out)
    >>> m, w = system.mass, out.ncw > 0
    >>> lhs = m * (balls.vel_new - balls.vel).sum(axis=0) / sp.dt
    >>> rhs = (system.n_balls * m * np.array(system.gravity)
    ...        - (out.fdsh[w] + out.fden[w]).sum(axis=0))
    >>> bool(np.allclose(lhs, rhs, rtol=1e-9, atol=1e-9)), int(out.ncb.sum()) > 0
    (True, True)

    The threaded kernel on a twin of that system gives bitwise the same:

    >>> twin = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(twin, 5000)
    >>> sp2, cp2, balls2, out2, lists2, rows2, sc2, liner2, *_ = _kernel_records(
    ...     twin, Recorder(1, 1, 0))
    >>> ball_forces_parallel(cp2, sp2, 0.0, 0.0, balls2, lists2[0], lists2[2], liner2,
    ...                      sc2, out2)
    >>> (bool(np.array_equal(balls2.vel_new, balls.vel_new)),
    ...  bool(np.array_equal(out2.fdsh, out.fdsh)))
    (True, True)
    """
    pos, vel, angvel, vel_new, angvel_new = balls[0], balls[1], balls[2], balls[3], balls[4]
    nb_off = nb.off
    nb_idx = nb.idx
    nb_xi = nb.xi
    wl_off = wl.off
    wl_idx = wl.idx
    wl_xi = wl.xi
    corners = liner.corners
    wc_slot = sc.slot
    wc_kind = sc.kind
    wc_q = sc.q
    wc_d = sc.d
    wc_on = sc.on
    fdsh = out.fdsh
    fden = out.fden
    tdsh = out.tdsh
    tden = out.tden
    fabs = out.fabs
    ncw = out.ncw
    ncb = out.ncb
    flying = out.flying
    apex = out.apex
    landed = out.landed
    r = cp.r
    length = cp.length
    law_b = (r, cp.kn, cp.ks, cp.cnb, cp.ctb, cp.mub, cp.mur)
    law_w = (r, cp.kn, cp.ks, cp.cnw, cp.ctw, cp.muw, cp.mur)
    dt = sp.dt
    kin = (dt, sp.inv_m, sp.inv_i, sp.gx, sp.gy, sp.gz)
    fix_rot = sp.fix_rot
    c = math.cos(theta)
    s = math.sin(theta)
    d2c = 4.0 * r * r
    cos_patch = math.cos(SURFACE_ANGLE)
    for i in prange(pos.shape[0]):
        # ball i's state in locals (the stores into the lists below could alias it
        # for the compiler); the same values, hence the same arithmetic
        pix = pos[i, 0]
        piy = pos[i, 1]
        piz = pos[i, 2]
        bi = (pix, piy, piz, vel[i, 0], vel[i, 1], vel[i, 2],
              angvel[i, 0], angvel[i, 1], angvel[i, 2])
        fx = 0.0
        fy = 0.0
        fz = 0.0
        tx = 0.0
        ty = 0.0
        tz = 0.0
        nbc = 0
        # ---------------- ball-ball ----------------
        for k in range(nb_off[i], nb_off[i + 1]):
            j = nb_idx[k]
            dx = pos[j, 0] - pix
            dy = pos[j, 1] - piy
            dz = pos[j, 2] - piz
            d2 = dx * dx + dy * dy + dz * dz
            if d2 >= d2c or d2 == 0.0:
                nb_xi[k, 0] = 0.0
                nb_xi[k, 1] = 0.0
                nb_xi[k, 2] = 0.0
                continue
            nbc += 1
            fx, fy, fz, tx, ty, tz, x0, x1, x2 = _ball_pair(
                law_b, dt, bi, (dx, dy, dz, d2), (vel[j, 0], vel[j, 1], vel[j, 2]),
                (angvel[j, 0], angvel[j, 1], angvel[j, 2]),
                (nb_xi[k, 0], nb_xi[k, 1], nb_xi[k, 2]), (fx, fy, fz, tx, ty, tz))
            nb_xi[k, 0] = x0
            nb_xi[k, 1] = x1
            nb_xi[k, 2] = x2
        # ---------------- ball-wall ----------------
        w0 = wl_off[i]  # ball i's candidates: wl_idx[w0:w0 + cnt]
        cnt = wl_off[i + 1] - w0
        # this thread's rows of the wall-contact scratch (asked only when needed)
        tid = numba.get_thread_id() if cnt > 0 else 0
        nac = 0
        sfx = 0.0
        sfy = 0.0
        sfz = 0.0
        efx = 0.0
        efy = 0.0
        efz = 0.0
        stz = 0.0
        etz = 0.0
        fsum = 0.0
        for k in range(cnt):
            wc_on[tid, k] = False
        if cnt > 0:
            px = c * pix + s * piy
            py = -s * pix + c * piy
            pz = piz
            # every candidate within reach: closest point (facet: face, edge or
            # vertex; end wall: the foot of the normal) and distance
            ncand = 0
            for k in range(cnt):
                t = wl_idx[w0 + k]
                if t < 0:
                    qx, qy, qz = _end_wall_point(t, px, py, length)
                else:
                    qx, qy, qz, _reg = closest_point_on_triangle(
                        px, py, pz, corners[t, 0, 0], corners[t, 0, 1], corners[t, 0, 2],
                        corners[t, 1, 0], corners[t, 1, 1], corners[t, 1, 2],
                        corners[t, 2, 0], corners[t, 2, 1], corners[t, 2, 2])
                dd2 = (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2
                if dd2 >= r * r or dd2 == 0.0:
                    continue
                wc_slot[tid, ncand] = k
                wc_kind[tid, ncand] = 0
                wc_q[tid, ncand, 0] = qx
                wc_q[tid, ncand, 1] = qy
                wc_q[tid, ncand, 2] = qz
                wc_d[tid, ncand] = math.sqrt(dd2)
                ncand += 1
            # one contact per smooth surface patch: take the deepest candidate, drop
            # every other one whose normal is within SURFACE_ANGLE of it, repeat
            for _rep in range(ncand):
                best = -1
                for a in range(ncand):
                    if wc_kind[tid, a] == 0 and (best < 0 or wc_d[tid, a] < wc_d[tid, best]):
                        best = a
                if best < 0:
                    break
                wc_kind[tid, best] = 1
                db = wc_d[tid, best]
                bx0 = (px - wc_q[tid, best, 0]) / db
                by0 = (py - wc_q[tid, best, 1]) / db
                bz0 = (pz - wc_q[tid, best, 2]) / db
                for a in range(ncand):
                    if wc_kind[tid, a] == 0:
                        da = wc_d[tid, a]
                        cosang = (bx0 * (px - wc_q[tid, a, 0]) + by0 * (py - wc_q[tid, a, 1])
                                  + bz0 * (pz - wc_q[tid, a, 2])) / da
                        if cosang > cos_patch:
                            wc_kind[tid, a] = -1
            # the kept ones to the front (kind 3: an end wall, 0: a facet)
            for a in range(ncand):
                if wc_kind[tid, a] == 1:
                    wc_slot[tid, nac] = wc_slot[tid, a]
                    wc_kind[tid, nac] = 3 if wl_idx[w0 + wc_slot[tid, a]] < 0 else 0
                    wc_q[tid, nac, 0] = wc_q[tid, a, 0]
                    wc_q[tid, nac, 1] = wc_q[tid, a, 1]
                    wc_q[tid, nac, 2] = wc_q[tid, a, 2]
                    wc_d[tid, nac] = wc_d[tid, a]
                    nac += 1
            # a contact that moved to a neighbouring facet keeps its tangential spring
            for a in range(nac):
                k = wc_slot[tid, a]
                wc_on[tid, k] = True
            for a in range(nac):
                k = wc_slot[tid, a]
                if wl_xi[w0 + k, 0] == 0.0 and wl_xi[w0 + k, 1] == 0.0 and wl_xi[w0 + k, 2] == 0.0:
                    for kk in range(cnt):
                        if not wc_on[tid, kk] and (wl_xi[w0 + kk, 0] != 0.0
                                                   or wl_xi[w0 + kk, 1] != 0.0
                                                   or wl_xi[w0 + kk, 2] != 0.0):
                            if (wl_idx[w0 + kk] < 0) == (wl_idx[w0 + k] < 0):
                                wl_xi[w0 + k, 0] = wl_xi[w0 + kk, 0]
                                wl_xi[w0 + k, 1] = wl_xi[w0 + kk, 1]
                                wl_xi[w0 + k, 2] = wl_xi[w0 + kk, 2]
                                wl_xi[w0 + kk, 0] = 0.0
                                wl_xi[w0 + kk, 1] = 0.0
                                wl_xi[w0 + kk, 2] = 0.0
                                break
            for a in range(nac):
                k = wc_slot[tid, a]
                (fx, fy, fz, tx, ty, tz, sfx, sfy, sfz, efx, efy, efz, stz, etz, fsum,
                 x0, x1, x2) = _ball_wall(
                    law_w, dt, omega, (c, s), (px, py, pz), bi,
                    (wc_q[tid, a, 0], wc_q[tid, a, 1], wc_q[tid, a, 2]), wc_d[tid, a],
                    (wl_xi[w0 + k, 0], wl_xi[w0 + k, 1], wl_xi[w0 + k, 2]),
                    wc_kind[tid, a] == 3, (fx, fy, fz, tx, ty, tz),
                    (sfx, sfy, sfz, efx, efy, efz, stz, etz, fsum))
                wl_xi[w0 + k, 0] = x0
                wl_xi[w0 + k, 1] = x1
                wl_xi[w0 + k, 2] = x2
                wc_on[tid, k] = True
            for k in range(cnt):
                if not wc_on[tid, k]:
                    wl_xi[w0 + k, 0] = 0.0
                    wl_xi[w0 + k, 1] = 0.0
                    wl_xi[w0 + k, 2] = 0.0
        # Eq. 16, velocities (fused here so that the forces never go through memory)
        (vel_new[i, 0], vel_new[i, 1], vel_new[i, 2],
         angvel_new[i, 0], angvel_new[i, 1], angvel_new[i, 2]) = _kick(
            bi, (fx, fy, fz, tx, ty, tz), kin, fix_rot)
        # ---------------- drum-load shares, counts, free flights ----------------
        if nac > 0:
            fdsh[i, 0] = sfx
            fdsh[i, 1] = sfy
            fdsh[i, 2] = sfz
            fden[i, 0] = efx
            fden[i, 1] = efy
            fden[i, 2] = efz
            tdsh[i] = stz
            tden[i] = etz
            fabs[i] = fsum
        ncw[i] = nac
        ncb[i] = nbc
        flying[i], apex[i], landed[i] = _flight(flying[i], apex[i], nac + nbc, piy)


ball_forces_parallel = njit(cache=True, parallel=True)(_ball_forces_kernel)
ball_forces_serial = njit(cache=True)(
    _serial_clone(_ball_forces_kernel, "ball_forces_serial"))


@njit(cache=True)
def _drum_angle(step, rot_start, omega, dt):
    if step <= rot_start:
        return 0.0
    return omega * (step - rot_start) * dt


@njit(cache=True)
def _rebuild_lists(par, cp, skin, theta, pos, grid, liner, rows, lists, moved):
    """Rebuild the Verlet lists at drum angle ``theta`` [rad] (skin [m]): bin the
    balls, fill the rows, pack them into the spare lists of ``lists`` =
    (ball–ball current, spare, ball–wall current, spare) carrying the springs, and
    note the reference positions in ``moved``. Returns ``(status, count)``: status
    0 ok, 2 (3) a ball has ``count`` ball (wall) candidates, more than the rows
    hold (nothing packed then)."""
    nb, nb2, wl, wl2 = lists
    r = cp.r
    length = cp.length
    bin_points(pos, grid.lo, grid.inv, grid.dims, grid.cell_start, grid.sorted_idx,
               grid.cell_of)
    if par:
        lb = build_ball_lists_parallel(pos, 2.0 * r + skin, grid.lo, grid.inv, grid.dims,
                                       grid.cell_start, grid.sorted_idx, grid.cell_of,
                                       rows.nb_row, rows.nb_rcnt)
        lw = build_wall_lists_parallel(pos, theta, r, skin, length, liner.corners, liner.lo,
                                       liner.inv, liner.dims, liner.cell_start,
                                       liner.cell_tris, rows.wl_row, rows.wl_rcnt)
    else:
        lb = build_ball_lists_serial(pos, 2.0 * r + skin, grid.lo, grid.inv, grid.dims,
                                     grid.cell_start, grid.sorted_idx, grid.cell_of,
                                     rows.nb_row, rows.nb_rcnt)
        lw = build_wall_lists_serial(pos, theta, r, skin, length, liner.corners, liner.lo,
                                     liner.inv, liner.dims, liner.cell_start,
                                     liner.cell_tris, rows.wl_row, rows.wl_rcnt)
    if lb > rows.nb_row.shape[1]:
        return 2, lb
    if lw > rows.wl_row.shape[1]:
        return 3, lw
    # pack the rows into the spare lists, carrying the springs (the caller swaps)
    list_offsets(rows.nb_rcnt, nb2.off)
    list_offsets(rows.wl_rcnt, wl2.off)
    if par:
        compact_lists_parallel(rows.nb_row, rows.nb_rcnt, nb.off, nb.idx, nb.xi,
                               nb2.off, nb2.idx, nb2.xi)
        compact_lists_parallel(rows.wl_row, rows.wl_rcnt, wl.off, wl.idx, wl.xi,
                               wl2.off, wl2.idx, wl2.xi)
    else:
        compact_lists_serial(rows.nb_row, rows.nb_rcnt, nb.off, nb.idx, nb.xi,
                             nb2.off, nb2.idx, nb2.xi)
        compact_lists_serial(rows.wl_row, rows.wl_rcnt, wl.off, wl.idx, wl.xi,
                             wl2.off, wl2.idx, wl2.xi)
    ref_lab = moved.ref_lab
    for i in range(pos.shape[0]):
        ref_lab[i, 0] = pos[i, 0]
        ref_lab[i, 1] = pos[i, 1]
        ref_lab[i, 2] = pos[i, 2]
    moved.ref_cs[0] = math.cos(theta)  # the drum frame of the reference positions
    moved.ref_cs[1] = math.sin(theta)
    return 0, 0


@njit(cache=True)
def _collect(st, out, moved, rec):
    """The serial, fixed-order pass after step ``st``: the blow-up check, the
    largest squared displacement since the last build [m²], and (while ``st`` is
    recorded) the sums of the drum loads, contact counts and finished flights into
    ``rec``. Returns ``(bad_ball, max_disp2)``; ``bad_ball`` −1 if none (else the
    pass stopped there, nothing added to the samples)."""
    bad = moved.bad
    disp2 = moved.disp2
    counters = rec.counters
    flights = rec.flights
    ncw = out.ncw
    n_samples = rec.fsh.shape[0]
    recording = st >= rec.start and (st - rec.start) // rec.sps < n_samples
    sm = (st - rec.start) // rec.sps
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    b0 = 0.0
    b1 = 0.0
    b2 = 0.0
    ts = 0.0
    te = 0.0
    fa = 0.0
    nw = 0
    nbb = 0
    maxd = 0.0
    for i in range(bad.shape[0]):
        if bad[i]:
            return i, maxd
        if disp2[i] > maxd:
            maxd = disp2[i]
        if recording:
            if ncw[i] > 0:  # the others' shares are zero (and not written)
                a0 += out.fdsh[i, 0]
                a1 += out.fdsh[i, 1]
                a2 += out.fdsh[i, 2]
                b0 += out.fden[i, 0]
                b1 += out.fden[i, 1]
                b2 += out.fden[i, 2]
                ts += out.tdsh[i]
                te += out.tden[i]
                fa += out.fabs[i]
            nw += ncw[i]
            nbb += out.ncb[i]
            h = out.landed[i]
            if h > rec.min_drop:
                if h > counters[1]:
                    counters[1] = h
                nf = int(counters[0])
                if nf < flights.shape[0]:
                    flights[nf] = h
                counters[0] += 1.0
    if recording:
        rec.fsh[sm, 0] += a0
        rec.fsh[sm, 1] += a1
        rec.fsh[sm, 2] += a2
        rec.fen[sm, 0] += b0
        rec.fen[sm, 1] += b1
        rec.fen[sm, 2] += b2
        rec.tsh[sm] += ts
        rec.ten[sm] += te
        rec.fabs[sm] += fa
        rec.ncw[sm] = nw
        rec.ncb[sm] = nbb
    return -1, maxd


@njit(cache=True)
def _advance(n_steps, step0, force_rebuild, par, sp, cp, balls, out, lists, rows, sc,
             liner, grid, moved, rec):
    """Integrate ``n_steps`` steps from global step ``step0`` (records: module
    docstring; ``lists`` = (ball–ball current, spare, ball–wall current, spare)
    :class:`PackedList`; ``force_rebuild``: rebuild the lists first; ``par``: the
    parallel kernels). Returns ``(status, ball, steps_done, rebuilds, swapped,
    vswapped, need)``; status 0 ok, 1 a ball blew up or left the drum, 2 (3) a
    ball (wall) list overflowed. The packed lists are double-buffered, and so are
    the velocities (``balls.vel``/``angvel`` and ``vel_new``/``angvel_new``):
    ``swapped`` (``vswapped``) is True when the current lists (velocities) are, on
    return, in the arrays passed as the spare; ``need``: the lists must be rebuilt
    before the next step (a ball moved more than half the skin in the last one),
    so that a call's last step hands its pending rebuild on."""
    pos, vel, angvel, vel2, angvel2 = balls
    nb, nb2, wl, wl2 = lists
    r = cp.r
    length = cp.length
    dt = sp.dt
    need = force_rebuild
    half2 = 0.25 * sp.skin * sp.skin
    rebuilds = 0
    swaps = 0
    vswaps = 0
    for k in range(n_steps):
        st = step0 + k
        theta = _drum_angle(st, sp.rot_start, sp.omega, dt)
        om = sp.omega if st >= sp.rot_start else 0.0
        if need:
            rebuilds += 1
            status, count = _rebuild_lists(par, cp, sp.skin, theta, pos, grid, liner, rows,
                                           (nb, nb2, wl, wl2), moved)
            if status != 0:
                return status, count, k, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, True
            nb, nb2 = nb2, nb
            wl, wl2 = wl2, wl
            swaps += 1
            need = False
        theta_next = _drum_angle(st + 1, sp.rot_start, sp.omega, dt)
        b = Balls(pos, vel, angvel, vel2, angvel2)
        if par:
            ball_forces_parallel(cp, sp, theta, om, b, nb, wl, liner, sc, out)
            leapfrog_parallel(pos, vel2, angvel2, dt, theta_next, moved.ref_lab,
                              moved.ref_cs[0], moved.ref_cs[1], moved.disp2, moved.bad,
                              sp.bound_r, 2.0 * r, length)
        else:
            ball_forces_serial(cp, sp, theta, om, b, nb, wl, liner, sc, out)
            leapfrog_serial(pos, vel2, angvel2, dt, theta_next, moved.ref_lab,
                            moved.ref_cs[0], moved.ref_cs[1], moved.disp2, moved.bad,
                            sp.bound_r, 2.0 * r, length)
        # the new velocities are the current ones from here on
        vel, vel2 = vel2, vel
        angvel, angvel2 = angvel2, angvel
        vswaps += 1
        bad_ball, maxd = _collect(st, out, moved, rec)
        if bad_ball >= 0:
            return 1, bad_ball, k, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, True
        if maxd > half2:
            need = True
    return 0, -1, n_steps, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, need


# ---------------------------------------------------------------------------
# Python side: system state, recorder, driver
# ---------------------------------------------------------------------------
@dataclass
class Recorder:
    """Output buffers of a recording of ``n_samples`` samples of ``steps_per_sample``
    steps, starting at global step ``start_step``. Values are sums over the steps
    of each sample until :meth:`finish` divides them.

    Attributes
    ----------
    n_samples : int
        Samples S [-].
    steps_per_sample : int
        Steps summed into one sample [-].
    start_step : int
        Global step of the first recorded step [-].
    min_drop : float
        Smallest drop counted as a flight [m].
    flight_capacity : int
        Flights kept (later ones are still counted) [-].
    fsh, fen : ndarray (S, 3)
        Sums of the force on the shell and on the end walls [N].
    tsh, ten : ndarray (S,)
        Sums of their torques about +z [N·m].
    fabs : ndarray (S,)
        Sums of the wall-contact force magnitudes [N].
    ncw, ncb : ndarray (S,) of int64
        Wall and ball contacts of the sample's last step [-].
    flights : ndarray (flight_capacity,)
        Drop heights of the finished flights [m].
    counters : ndarray (2,)
        [number of flights, largest drop [m]].

    Examples
    --------
    Impulse and momentum: over the recorded steps the impulse the balls put on
    the walls, Σ F dt, is their weight's impulse N m g T minus their momentum
    gain (the ball–ball forces cancel):

    >>> import numpy as np
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, omega=0.0)
    >>> advance(system, 5000)
    >>> rec = Recorder(n_samples=10, steps_per_sample=50, start_step=system.step)
    >>> p0 = system.mass * system.vel.sum(axis=0)
    >>> advance(system, 500, rec)
    >>> impulse = (rec.fsh + rec.fen).sum(axis=0) * system.dt
    >>> weight = system.n_balls * system.mass * np.array(system.gravity) * 500 * system.dt
    >>> gain = system.mass * system.vel.sum(axis=0) - p0
    >>> bool(np.allclose(impulse, weight - gain, rtol=1e-9, atol=1e-12))
    True
    >>> res = rec.finish()
    >>> res["force_shell"].shape, res["contact_count"].dtype
    ((10, 3), dtype('int64'))
    """

    n_samples: int
    steps_per_sample: int
    start_step: int
    min_drop: float = 0.0
    flight_capacity: int = 1_000_000

    def __post_init__(self) -> None:
        ns = max(1, self.n_samples)
        self.fsh = np.zeros((ns, 3))
        self.fen = np.zeros((ns, 3))
        self.tsh = np.zeros(ns)
        self.ten = np.zeros(ns)
        self.fabs = np.zeros(ns)
        self.ncw = np.zeros(ns, dtype=np.int64)
        self.ncb = np.zeros(ns, dtype=np.int64)
        self.flights = np.zeros(self.flight_capacity)
        self.counters = np.zeros(2)  # [n_flights, max_drop]

    def finish(self) -> dict[str, np.ndarray]:
        """Interval means of the recorded sums, and the flights."""
        k = float(self.steps_per_sample)
        nf = int(min(self.counters[0], self.flight_capacity))
        return {"force_shell": self.fsh / k, "force_ends": self.fen / k,
                "torque_shell": self.tsh / k, "torque_ends": self.ten / k,
                "contact_force_sum": self.fabs / k, "contact_count": self.ncw.copy(),
                # every ball counts its own ball-ball contacts, so each pair twice
                "ball_contact_count": self.ncb // 2,
                "flight_drops": self.flights[:nf].copy()}


@dataclass
class DemSystem:
    """State of the embedded engine: balls, liner, lists, clock.

    Build it with :func:`make_system`; advance it with :func:`advance`. Positions
    [m], velocities [m/s], angular velocities [rad/s] in the lab frame; the drum
    turns at ``omega`` [rad/s] from global step ``rot_start`` on.

    Attributes
    ----------
    pos : ndarray (N, 3)
        Ball centres x(t) [m].
    vel, angvel : ndarray (N, 3)
        Velocities v(t − dt/2) [m/s] and angular velocities ω(t − dt/2) [rad/s].
    dt : float
        Time step [s].
    omega : float
        Drum speed once it turns [rad/s].
    rot_start : int
        Global step from which the drum turns [-].
    fp : ndarray (11,)
        Contact parameters (:func:`contact_parameters`, the fields of
        :class:`Contact`) [m, N/m, N·s/m, -].
    gravity : tuple of float
        Gravity (g_x, g_y, g_z) [m/s²].
    mass, inertia : float
        Ball mass [kg] and moment of inertia [kg·m²].
    fix_rotation : bool
        The balls' rotation is blocked.
    skin : float
        Verlet skin [m].
    bound_r : float
        Radius a ball centre must stay within [m].
    mesh : TriangleMesh
        The liner, drum frame [m].
    step : int
        Global step [-].
    arrays : dict of str to ndarray
        The kernels' buffers (lists, scratch, grids, per-ball loads).
    need_rebuild : bool
        The lists must be rebuilt before the next step.
    rebuilds : int
        List rebuilds so far [-].
    parallel : bool
        Use the threaded kernels.

    Examples
    --------
    The drum starts turning after step 100; the clock and the drum angle follow:

    >>> import math
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5, rot_start=100)
    >>> system.n_balls, system.time, system.drum_angle
    (37, 0.0, 0.0)
    >>> advance(system, 600)
    >>> math.isclose(system.time, 600 * 2e-5), math.isclose(system.drum_angle,
    ...                                                      scene.omega * 500 * 2e-5)
    (True, True)
    """

    pos: np.ndarray
    vel: np.ndarray
    angvel: np.ndarray
    dt: float
    omega: float
    rot_start: int
    fp: np.ndarray
    gravity: tuple[float, float, float]
    mass: float
    inertia: float
    fix_rotation: bool
    skin: float
    bound_r: float
    mesh: TriangleMesh
    step: int = 0
    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    need_rebuild: bool = True
    rebuilds: int = 0
    parallel: bool = False

    @property
    def time(self) -> float:
        """Simulated time [s] since the start."""
        return self.step * self.dt

    @property
    def drum_angle(self) -> float:
        """Drum angle [rad] at the current step."""
        return self.omega * max(0, self.step - self.rot_start) * self.dt

    @property
    def n_balls(self) -> int:
        """Number of balls [-]."""
        return int(self.pos.shape[0])


def contact_parameters(scene) -> np.ndarray:
    """The float parameter vector of the kernels from a scene (damping from e).

    Parameters
    ----------
    scene : MillScene
        Its ball radius [m], material (K_n, K_s [N/m], restitution e, friction
        [-]), ball mass [kg] and drum length [m].

    Returns
    -------
    ndarray (11,)
        The fields of :class:`Contact`, in order: r [m], K_n, K_s [N/m], the
        ball–ball and ball–wall dampings η_n, η_s [N·s/m] (effective mass m/2
        and m), μ_ball, μ_wall, μ_roll [-], L [m].

    References
    ----------
    .. [1] C. Thornton, S. J. Cummins and P. W. Cleary, "An investigation of
       the comparative behaviour of alternative contact force models during
       inelastic collisions", *Powder Technology* 233 (2013) 30-46,
       doi:10.1016/j.powtec.2012.08.012.

    Examples
    --------
    The ball–ball normal damping by hand, η_n = 2 ζ √(K_n m/2) with
    ζ = −ln e / √(π² + ln² e):

    >>> import math
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> fp = contact_parameters(scene)
    >>> fp.shape
    (11,)
    >>> e, k = scene.material.restitution_ball, scene.material.normal_stiffness
    >>> zeta = -math.log(e) / math.sqrt(math.pi**2 + math.log(e) ** 2)
    >>> math.isclose(Contact(*fp).cnb, 2.0 * zeta * math.sqrt(k * scene.ball_mass / 2.0))
    True
    """
    mat = scene.material
    m = scene.ball_mass
    mb = effective_mass(m, m)
    mw = effective_mass(m)
    fp = np.zeros(11)
    fp[_R] = scene.ball_radius
    fp[_KN] = mat.normal_stiffness
    fp[_KS] = mat.tangential_stiffness
    fp[_CNB] = damping_coefficient(mat.restitution_ball, mat.normal_stiffness, mb)
    fp[_CTB] = damping_coefficient(mat.restitution_ball, mat.tangential_stiffness, mb)
    fp[_CNW] = damping_coefficient(mat.restitution_wall, mat.normal_stiffness, mw)
    fp[_CTW] = damping_coefficient(mat.restitution_wall, mat.tangential_stiffness, mw)
    fp[_MUB] = mat.friction_ball
    fp[_MUW] = mat.friction_wall
    fp[_MUR] = mat.rolling_friction
    fp[_L] = scene.drum.length
    return fp


def _packed_lists(prefix: str, n: int, capacity: int) -> dict[str, np.ndarray]:
    """Two (double-buffered) packed lists of ``n`` balls holding up to ``capacity``
    entries: offsets ``off`` (n + 1,), ids ``idx`` int32, springs ``xi`` [m]."""
    out = {}
    for suffix in ("", "2"):
        out[f"{prefix}_off{suffix}"] = np.zeros(n + 1, np.int64)
        out[f"{prefix}_idx{suffix}"] = np.zeros(capacity, np.int32)
        out[f"{prefix}_xi{suffix}"] = np.zeros((capacity, 3))
    return out


def make_system(scene, positions: np.ndarray, *, dt: float,
                velocities: np.ndarray | None = None,
                angular_velocities: np.ndarray | None = None,
                mesh: TriangleMesh | None = None, omega: float | None = None,
                rot_start: int = 0, gravity: tuple[float, float, float] | None = None,
                fix_rotation: bool = False) -> DemSystem:
    """Build the engine state for ``scene`` with balls at ``positions`` (N, 3) [m].

    Parameters
    ----------
    scene : MillScene
        Drum, liner, balls, material, drum speed.
    positions : ndarray (N, 3)
        Ball centres, lab frame [m] (copied).
    dt : float
        Time step [s].
    velocities, angular_velocities : ndarray (N, 3), optional
        Initial v(−dt/2) [m/s] and ω(−dt/2) [rad/s]; default zero.
    mesh : TriangleMesh, optional
        Replaces the scene's liner (tests use e.g. a tilted plane) [m].
    omega : float, optional
        Replaces the scene's drum speed (0 = drum at rest) [rad/s].
    rot_start : int
        Global step from which the drum turns [-].
    gravity : tuple of float, optional
        Replaces ``(0, −g, 0)`` [m/s²].
    fix_rotation : bool
        Block the balls' rotation (a sliding block instead of a rolling sphere).

    Returns
    -------
    DemSystem
        At step 0, lists to be built on the first step, serial kernels.

    Examples
    --------
    The 37 ball masses sum to the charge mass; the skin is 0.1 D_b:

    >>> import math
    >>> from gearvib.mill.packing import initial_packing
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> system = make_system(scene, initial_packing(scene, 0), dt=2e-5)
    >>> math.isclose(system.n_balls * system.mass, scene.charge_mass)
    True
    >>> system.omega == scene.omega, system.gravity, round(system.skin / 0.05, 12)
    (True, (0.0, -9.81, 0.0), 0.1)
    >>> system.arrays["nb_row"].shape, system.need_rebuild
    ((37, 24), True)
    """
    pos = np.ascontiguousarray(positions, dtype=np.float64).copy()
    n = pos.shape[0]
    vel = (np.zeros((n, 3)) if velocities is None
           else np.ascontiguousarray(velocities, dtype=np.float64).copy())
    angvel = (np.zeros((n, 3)) if angular_velocities is None
              else np.ascontiguousarray(angular_velocities, dtype=np.float64).copy())
    mesh = liner_mesh(scene) if mesh is None else mesh
    r = scene.ball_radius
    skin = SKIN_FRACTION * 2.0 * r
    length = scene.drum.length
    rmax = float(np.max(np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 1])))
    rmax = max(rmax, scene.drum.radius)
    bound_r = rmax + 2.0 * r
    # ball grid (lab frame) and triangle grid (drum frame), cell >= 2r + skin
    cell = 2.0 * r + skin
    lo = np.array([-bound_r, -bound_r, -2.0 * r])
    hi = np.array([bound_r, bound_r, length + 2.0 * r])
    dims = np.maximum(1, np.ceil((hi - lo) / cell).astype(np.int64))
    inv = 1.0 / cell
    corners = np.ascontiguousarray(mesh.corners())
    tcs, ttr = bin_triangles(corners, r + skin, lo, inv, dims)
    nb = MAX_BALL_NEIGHBOURS
    c3 = mesh.corners()
    edge = np.min(np.linalg.norm(c3 - np.roll(c3, 1, axis=1), axis=2), axis=1)
    seg = float(np.median(edge))
    nw = MIN_WALL_CANDIDATES + 4 * int(math.ceil(2.0 * (r + skin) / max(seg, 1e-6)))
    nt = numba.config.NUMBA_NUM_THREADS  # rows of the per-thread scratch
    a = {
        "vel2": np.zeros((n, 3)), "angvel2": np.zeros((n, 3)),  # see _advance
        # rows filled by the list builders, then packed (see the module docstring)
        "nb_row": np.zeros((n, nb), np.int32), "nb_rcnt": np.zeros(n, np.int64),
        "wl_row": np.zeros((n, nw), np.int32), "wl_rcnt": np.zeros(n, np.int64),
        **_packed_lists("nb", n, n * nb), **_packed_lists("wl", n, n * nw),
        "wc_slot": np.zeros((nt, nw), np.int64), "wc_kind": np.zeros((nt, nw), np.int64),
        "wc_q": np.zeros((nt, nw, 3)), "wc_d": np.zeros((nt, nw)),
        "wc_on": np.zeros((nt, nw), np.bool_),
        "corners": corners, "tri_vid": np.ascontiguousarray(mesh.triangles),
        "tlo": lo, "tinv": inv, "tdims": dims, "tcell_start": tcs, "tcell_tris": ttr,
        "blo": lo, "binv": inv, "bdims": dims,
        "cell_start": np.zeros(int(np.prod(dims)) + 1, np.int64),
        "sorted_idx": np.zeros(n, np.int64), "cell_of": np.zeros(n, np.int64),
        "ref_lab": np.zeros((n, 3)), "ref_cs": np.zeros(2), "disp2": np.zeros(n),
        "bad": np.zeros(n, np.bool_),
        "fdsh": np.zeros((n, 3)), "fden": np.zeros((n, 3)), "tdsh": np.zeros(n),
        "tden": np.zeros(n), "fabs": np.zeros(n), "ncw": np.zeros(n, np.int32),
        "ncb": np.zeros(n, np.int32), "flying": np.zeros(n, np.bool_), "apex": np.zeros(n),
        "landed": np.zeros(n),
    }
    g = (0.0, -scene.gravity, 0.0) if gravity is None else tuple(float(x) for x in gravity)
    return DemSystem(pos=pos, vel=vel, angvel=angvel, dt=float(dt),
                     omega=scene.omega if omega is None else float(omega),
                     rot_start=int(rot_start), fp=contact_parameters(scene), gravity=g,
                     mass=scene.ball_mass, inertia=scene.ball_inertia,
                     fix_rotation=bool(fix_rotation), skin=skin, bound_r=bound_r, mesh=mesh,
                     arrays=a)


def _kernel_records(system: DemSystem, rec: Recorder) -> tuple:
    """The records :func:`_advance` takes after its four scalars, built from
    ``system`` (its ``arrays`` dict holds the buffers) and the recorder ``rec``:
    (:class:`Stepping`, :class:`Contact`, :class:`Balls`, :class:`BallLoads`, the
    four :class:`PackedList` (ball–ball current, spare, ball–wall current,
    spare), :class:`ListRows`, :class:`WallScratch`, :class:`Liner`,
    :class:`BallGrid`, :class:`Moved`, :class:`Recording`). The scalars are cast
    to one type each, so that numba compiles one signature."""
    a = system.arrays
    g = system.gravity
    sp = Stepping(dt=float(system.dt), omega=float(system.omega),
                  rot_start=int(system.rot_start), gx=float(g[0]), gy=float(g[1]),
                  gz=float(g[2]), inv_m=1.0 / system.mass, inv_i=1.0 / system.inertia,
                  fix_rot=bool(system.fix_rotation), skin=float(system.skin),
                  bound_r=float(system.bound_r))
    cp = Contact(*(float(x) for x in system.fp))
    balls = Balls(system.pos, system.vel, system.angvel, a["vel2"], a["angvel2"])
    out = BallLoads(a["fdsh"], a["fden"], a["tdsh"], a["tden"], a["fabs"], a["ncw"], a["ncb"],
                    a["flying"], a["apex"], a["landed"])
    lists = tuple(PackedList(a[f"{p}_off{s}"], a[f"{p}_idx{s}"], a[f"{p}_xi{s}"])
                  for p in ("nb", "wl") for s in ("", "2"))
    rows = ListRows(a["nb_row"], a["nb_rcnt"], a["wl_row"], a["wl_rcnt"])
    sc = WallScratch(a["wc_slot"], a["wc_kind"], a["wc_q"], a["wc_d"], a["wc_on"])
    liner = Liner(a["corners"], a["tri_vid"], a["tlo"], float(a["tinv"]), a["tdims"],
                  a["tcell_start"], a["tcell_tris"])
    grid = BallGrid(a["blo"], float(a["binv"]), a["bdims"], a["cell_start"], a["sorted_idx"],
                    a["cell_of"])
    moved = Moved(a["ref_lab"], a["ref_cs"], a["disp2"], a["bad"])
    recording = Recording(int(rec.start_step), int(rec.steps_per_sample), rec.fsh, rec.fen,
                          rec.tsh, rec.ten, rec.fabs, rec.ncw, rec.ncb, rec.flights,
                          rec.counters, float(rec.min_drop))
    return sp, cp, balls, out, lists, rows, sc, liner, grid, moved, recording


def advance(system: DemSystem, n_steps: int, recorder: Recorder | None = None) -> None:
    """Integrate ``n_steps`` steps in place; raise :class:`EngineError` on a blow-up.

    Parameters
    ----------
    system : DemSystem
        Advanced in place (positions [m], velocities [m/s, rad/s], lists, step).
    n_steps : int
        Steps of ``system.dt`` [s] to take; none if ≤ 0 [-].
    recorder : Recorder, optional
        Adds the drum loads [N, N·m], contact counts and flights of the steps
        it records.

    Returns
    -------
    None

    Raises
    ------
    gearvib.errors.EngineError
        A ball is not finite or left the drum, or a candidate list overflowed.

    References
    ----------
    .. [1] P. A. Cundall and O. D. L. Strack, "A discrete numerical model for
       granular assemblies", *Géotechnique* 29 (1979) 47-65,
       doi:10.1680/geot.1979.29.1.47.

    Examples
    --------
    One ball falling freely from rest in the drum's centre: the leapfrog
    (Eq. 16) gives v(t_k + dt/2) = −g k dt and y_k = −g dt² k (k + 1) / 2 exactly:

    >>> import math
    >>> import numpy as np
    >>> from gearvib.mill.scene import MillScene
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> one = make_system(scene, np.array([[0.0, 0.0, 0.2]]), dt=1e-4, omega=0.0)
    >>> advance(one, 1000)
    >>> g, dt, k = scene.gravity, 1e-4, 1000
    >>> math.isclose(one.pos[0, 1], -0.5 * g * dt**2 * k * (k + 1), rel_tol=1e-12)
    True
    >>> math.isclose(one.vel[0, 1], -g * k * dt, rel_tol=1e-12), one.step
    (True, 1000)
    """
    if n_steps <= 0:
        return
    rec = recorder if recorder is not None else _NO_RECORDER
    a = system.arrays
    st, ball, done, nreb, swapped, vswapped, need = _advance(
        int(n_steps), int(system.step), bool(system.need_rebuild), bool(system.parallel),
        *_kernel_records(system, rec))
    if vswapped:  # keep the caller's arrays (and their identity) current
        system.vel[:] = a["vel2"]
        system.angvel[:] = a["angvel2"]
    if swapped:
        for key in ("nb_off", "nb_idx", "nb_xi", "wl_off", "wl_idx", "wl_xi"):
            a[key], a[key + "2"] = a[key + "2"], a[key]
    system.rebuilds += int(nreb)
    system.step += int(done)
    if st != 0:
        system.need_rebuild = True
        t = system.step * system.dt
        if st == 1:
            p = system.pos[ball]
            raise EngineError(
                f"DEM blow-up at t = {t:.6g} s (step {system.step}): ball {ball} at "
                f"x = ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m, v = "
                f"{np.linalg.norm(system.vel[ball]):.4g} m/s is not finite or left the drum; "
                f"reduce dt (now {system.dt:.4g} s) or check the liner mesh")
        if st == 2:
            raise EngineError(
                f"DEM blow-up at t = {t:.6g} s: a ball has {ball} neighbours within the skin, "
                f"more than the list capacity {MAX_BALL_NEIGHBOURS} (balls overlap far too "
                f"much); reduce dt")
        raise EngineError(
            f"a ball has {ball} liner facets within reach at t = {t:.6g} s, more than the "
            f"list capacity {system.arrays['wl_row'].shape[1]}: the liner mesh is too fine "
            f"for this ball size; coarsen it")
    system.need_rebuild = bool(need)


_NO_RECORDER = Recorder(n_samples=1, steps_per_sample=1, start_step=2**62, flight_capacity=1)


def _parallel_floor() -> int:
    """Smallest N for the parallel kernels (automatic or asked-for threads): lower
    when numba will use (or already uses) its OpenMP threading layer."""
    try:
        layer = numba.threading_layer()  # only known once parallel code has run
    except ValueError:
        layer = str(numba.config.THREADING_LAYER).lower()
        if layer == "default":
            layer = numba.config.THREADING_LAYER_PRIORITY[0]
    return PARALLEL_MIN_BALLS_OMP if layer == "omp" else PARALLEL_MIN_BALLS


def run_embedded(scene, settings, progress: Progress = None, *,
                 positions: np.ndarray | None = None, threads: int | None = None,
                 parallel: bool | None = None) -> MillResult:
    """Run ``scene`` with the embedded engine: fill, settle, warm up, record.

    Parameters
    ----------
    scene : MillScene
    settings : RunSettings
    progress : None, bool or callable
        :data:`gearvib.progress.Progress`: None/False silent, True a bar on
        stderr, a callable receiving the fraction done (0..1) after each
        chunk of steps.
    positions : ndarray (N, 3), optional
        Start positions [m] instead of :func:`~gearvib.mill.packing.initial_packing`.
    threads : int, optional
        Overrides ``settings.threads`` (0 = all cores).
    parallel : bool, optional
        Force the parallel (True) or serial (False) kernels; default: parallel
        when more than one thread is available and N >= 500 with numba's OpenMP
        threading layer (the default here; :data:`PARALLEL_MIN_BALLS_OMP`),
        N >= 2000 with the other layers. Both give bitwise the same result.

    Returns
    -------
    MillResult
        The recorded run (``engine = "embedded"``): drum forces [N], torques
        [N·m], snapshots, drop heights.

    References
    ----------
    .. [1] P. A. Cundall and O. D. L. Strack, "A discrete numerical model for
       granular assemblies", *Géotechnique* 29 (1979) 47-65,
       doi:10.1680/geot.1979.29.1.47.

    Examples
    --------
    37 balls (F_r = 2 %) settle for 0.5 s, then 0.1 s is recorded at 1 kHz
    (the first call in a process compiles or loads the numba kernels). On
    average the drum carries the charge's weight m g along -y:

    >>> from gearvib.mill.scene import MillScene
    >>> from gearvib.mill.settings import RunSettings
    >>> scene = MillScene.from_operating_point(fill=0.02)
    >>> r = run_embedded(scene, RunSettings(duration=0.1, settle_time=0.5, warmup=0.0,
    ...                                     output_rate=1000.0))
    >>> r.n_balls, r.force_shell.shape
    (37, (100, 3))
    >>> round(float(-r.force_y.mean() / (scene.charge_mass * scene.gravity)), 1)
    1.0
    """
    t_wall = time.perf_counter()
    mesh = liner_mesh(scene)  # validates an imported mesh before any work
    dt, sps = choose_time_step(scene, settings)
    check_progress(progress)
    if positions is None:
        pos0 = initial_packing(scene, settings.seed)
    else:
        try:
            pos0 = np.asarray(positions, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError("positions", type(positions).__name__,
                                 "must be an (N, 3) array of positions [m]") from None
    if pos0.ndim != 2 or pos0.shape[1] != 3:
        raise ParameterError("positions", f"shape {pos0.shape}", "must be (N, 3)")
    nthreads = settings.threads if threads is None else check_int("threads", threads, 0, 4096)
    old_threads = numba.get_num_threads()
    if nthreads > 0:
        numba.set_num_threads(min(nthreads, numba.config.NUMBA_NUM_THREADS))
    try:
        n_settle = int(round(settings.settle_time / dt))
        n_warm = int(round(settings.warmup / dt))
        n_samples = settings.n_samples
        n_rec = n_samples * sps
        system = make_system(scene, pos0, dt=dt, mesh=mesh, rot_start=n_settle)
        if parallel is None:
            # all cores from 500 balls with the OpenMP layer (2000 otherwise), whether
            # the threads were asked for or automatic (0)
            parallel = numba.get_num_threads() > 1 and system.n_balls >= _parallel_floor()
        system.parallel = bool(parallel)
        # flights kept for H_f statistics: ~2.4 per ball and recorded second at the base
        # case; room for 20 (later ones are still counted, and H_f keeps the maximum)
        cap = int(math.ceil(20.0 * system.n_balls * max(settings.duration, 1.0)))
        rec = Recorder(n_samples, sps, n_settle + n_warm, min_drop=scene.ball_radius,
                       flight_capacity=max(10_000, cap))
        k_snap = max(1, int(round(settings.snapshot_interval / dt)))
        total = n_settle + n_warm + n_rec
        chunk = max(1, min(k_snap, int(round(0.02 / dt))))
        snaps_t: list[float] = []
        snaps_p: list[np.ndarray] = []
        snaps_v: list[np.ndarray] = []
        rec_start = n_settle + n_warm
        with fraction_progress(progress, desc="mill") as update:
            while system.step < total:
                n = min(chunk, total - system.step)
                if system.step < rec_start:
                    n = min(n, rec_start - system.step)
                else:
                    into = system.step - rec_start
                    n = min(n, k_snap - into % k_snap)
                advance(system, n, rec)
                if system.step >= rec_start and (system.step - rec_start) % k_snap == 0:
                    snaps_t.append((system.step - rec_start) * dt)
                    snaps_p.append(system.pos.copy())
                    snaps_v.append(system.vel.copy())
                update(system.step / total)
        out = rec.finish()
        wall = time.perf_counter() - t_wall
        n_balls = system.n_balls
        return MillResult(
            scene=scene, settings=settings, engine="embedded",
            time=np.arange(n_samples) / settings.output_rate,
            snapshot_time=np.array(snaps_t),
            snapshot_positions=(np.array(snaps_p) if snaps_p else np.zeros((0, n_balls, 3))),
            snapshot_velocities=(np.array(snaps_v) if snaps_v else np.zeros((0, n_balls, 3))),
            dt=dt, n_balls=n_balls, n_steps=total, wall_seconds=wall,
            drum_angle0=scene.omega * n_warm * dt,
            meta={"threads": numba.get_num_threads(), "parallel": system.parallel,
                  "steps_per_sample": sps,
                  "list_rebuilds": system.rebuilds,
                  "n_flights_total": int(rec.counters[0]),
                  "phases_steps": {"settle": n_settle, "warmup": n_warm, "record": n_rec}},
            **out)
    finally:
        numba.set_num_threads(old_threads)
