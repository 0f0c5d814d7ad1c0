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

All SI units (m, s, kg, N, rad).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numba
import numpy as np
from numba import njit, prange

from gearvib.errors import EngineError, ParameterError
from gearvib.mill.contact import (
    damping_coefficient,
    effective_mass,
    normal_force,
    tangential_force,
)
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
#: contacts of one ball with liner facets whose normals differ by less than this
#: angle belong to one smooth surface patch: only the deepest is kept [rad]
SURFACE_ANGLE = math.radians(30.0)
#: Verlet skin as a fraction of the ball diameter [-]
SKIN_FRACTION = 0.1

# indices into the float parameter vector
_R, _KN, _KS, _CNB, _CTB, _CNW, _CTW, _MUB, _MUW, _MUR, _L = range(11)


def _ball_forces_kernel(pos, vel, angvel, theta, omega, fp, nb_off, nb_idx, nb_xi,
                wl_off, wl_idx, wl_xi, corners, tri_vid,
                wc_slot, wc_kind, wc_q, wc_d, wc_on,
                dt, inv_m, inv_i, gx, gy, gz, fix_rot, vel_new, angvel_new,
                fdsh, fden, tdsh, tden, fabs, ncw, ncb, flying, apex, landed):
    """Contact forces and torques on every ball, turned at once into its new
    (half-step) velocities ``vel_new``, ``angvel_new`` (Eq. 16, first half; gravity
    ``(gx, gy, gz)`` [m/s²], ``inv_m`` [1/kg], ``inv_i`` [1/(kg m²)]), and each
    ball's share of the drum force, in parallel over balls (no races: every ball
    writes its own rows; ``vel``/``angvel`` are only read). The shares ``fdsh`` ...
    ``fabs`` are written only for balls with a wall contact (``ncw > 0``): the
    others' are zero, and the recorder skips them."""
    r = fp[_R]
    kn = fp[_KN]
    ks = fp[_KS]
    cnb = fp[_CNB]
    ctb = fp[_CTB]
    cnw = fp[_CNW]
    ctw = fp[_CTW]
    mub = fp[_MUB]
    muw = fp[_MUW]
    mur = fp[_MUR]
    length = fp[_L]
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
        vix = vel[i, 0]
        viy = vel[i, 1]
        viz = vel[i, 2]
        wix = angvel[i, 0]
        wiy = angvel[i, 1]
        wiz = angvel[i, 2]
        rwix = r * wix
        rwiy = r * wiy
        rwiz = r * wiz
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
            d = math.sqrt(d2)
            nx = dx / d
            ny = dy / d
            nz = dz / d
            overlap = 2.0 * r - d
            sx = rwix + r * angvel[j, 0]
            sy = rwiy + r * angvel[j, 1]
            sz = rwiz + r * angvel[j, 2]
            vrx = (vix - vel[j, 0]) + (sy * nz - sz * ny)
            vry = (viy - vel[j, 1]) + (sz * nx - sx * nz)
            vrz = (viz - vel[j, 2]) + (sx * ny - sy * nx)
            vn = vrx * nx + vry * ny + vrz * nz
            fn = normal_force(kn, cnb, overlap, vn)
            vtx = vrx - vn * nx
            vty = vry - vn * ny
            vtz = vrz - vn * nz
            f0, f1, f2, x0, x1, x2, _ = tangential_force(
                nb_xi[k, 0], nb_xi[k, 1], nb_xi[k, 2], nx, ny, nz,
                vtx, vty, vtz, ks, ctb, mub, fn, dt)
            nb_xi[k, 0] = x0
            nb_xi[k, 1] = x1
            nb_xi[k, 2] = x2
            fx += f0 - fn * nx
            fy += f1 - fn * ny
            fz += f2 - fn * nz
            # torque on i: (r n) x F_t
            tx += r * (ny * f2 - nz * f1)
            ty += r * (nz * f0 - nx * f2)
            tz += r * (nx * f1 - ny * f0)
            if mur > 0.0 and fn > 0.0:
                wx = wix - angvel[j, 0]
                wy = wiy - angvel[j, 1]
                wz = wiz - angvel[j, 2]
                wn = math.sqrt(wx * wx + wy * wy + wz * wz)
                if wn > 0.0:
                    m = mur * r * fn / wn
                    tx -= m * wx
                    ty -= m * wy
                    tz -= m * wz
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
            # every candidate within reach: closest point and distance
            ncand = 0
            for k in range(cnt):
                t = wl_idx[w0 + k]
                if t < 0:
                    if t == -1:
                        qx = px
                        qy = py
                        qz = 0.0
                    else:
                        qx = px
                        qy = py
                        qz = length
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
            nac = 0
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
                dd = wc_d[tid, a]
                qdx = wc_q[tid, a, 0]
                qdy = wc_q[tid, a, 1]
                qdz = wc_q[tid, a, 2]
                ndx = (px - qdx) / dd
                ndy = (py - qdy) / dd
                ndz = (pz - qdz) / dd
                # to the lab frame
                nx = c * ndx - s * ndy
                ny = s * ndx + c * ndy
                nz = ndz
                qx = c * qdx - s * qdy
                qy = s * qdx + c * qdy
                qz = qdz
                overlap = r - dd
                # velocity of the ball's contact point (lever -r n) minus the wall's
                lx = -r * nx
                ly = -r * ny
                lz = -r * nz
                vrx = vix + (wiy * lz - wiz * ly) + omega * qy
                vry = viy + (wiz * lx - wix * lz) - omega * qx
                vrz = viz + (wix * ly - wiy * lx)
                vdot = vrx * nx + vry * ny + vrz * nz
                fn = normal_force(kn, cnw, overlap, -vdot)  # overlap rate = -vdot
                vtx = vrx - vdot * nx
                vty = vry - vdot * ny
                vtz = vrz - vdot * nz
                f0, f1, f2, x0, x1, x2, _ = tangential_force(
                    wl_xi[w0 + k, 0], wl_xi[w0 + k, 1], wl_xi[w0 + k, 2], nx, ny, nz,
                    vtx, vty, vtz, ks, ctw, muw, fn, dt)
                wl_xi[w0 + k, 0] = x0
                wl_xi[w0 + k, 1] = x1
                wl_xi[w0 + k, 2] = x2
                wc_on[tid, k] = True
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
                    wx = wix
                    wy = wiy
                    wz = wiz - omega
                    wn = math.sqrt(wx * wx + wy * wy + wz * wz)
                    if wn > 0.0:
                        m = mur * r * fn / wn
                        tx -= m * wx
                        ty -= m * wy
                        tz -= m * wz
                # on the drum: -F at q; torque about +z
                tq = qx * (-by) - qy * (-bx)
                fsum += math.sqrt(bx * bx + by * by + bz * bz)
                if wc_kind[tid, a] == 3:
                    efx -= bx
                    efy -= by
                    efz -= bz
                    etz += tq
                else:
                    sfx -= bx
                    sfy -= by
                    sfz -= bz
                    stz += tq
            for k in range(cnt):
                if not wc_on[tid, k]:
                    wl_xi[w0 + k, 0] = 0.0
                    wl_xi[w0 + k, 1] = 0.0
                    wl_xi[w0 + k, 2] = 0.0
        # Eq. 16, velocities: v(t + dt/2) = v(t - dt/2) + a(t) dt (the same arithmetic
        # as a separate pass; fused here so that the forces never go through memory)
        vel_new[i, 0] = vix + (fx * inv_m + gx) * dt
        vel_new[i, 1] = viy + (fy * inv_m + gy) * dt
        vel_new[i, 2] = viz + (fz * inv_m + gz) * dt
        if fix_rot:
            angvel_new[i, 0] = wix
            angvel_new[i, 1] = wiy
            angvel_new[i, 2] = wiz
        else:
            angvel_new[i, 0] = wix + tx * inv_i * dt
            angvel_new[i, 1] = wiy + ty * inv_i * dt
            angvel_new[i, 2] = wiz + tz * inv_i * dt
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
        # ---------------- free flights ----------------
        y = piy
        landed[i] = -1.0
        if flying[i]:
            if nac + nbc > 0:
                landed[i] = apex[i] - y
                flying[i] = False
            elif y > apex[i]:
                apex[i] = y
        elif nac + nbc == 0:
            flying[i] = True
            apex[i] = y


ball_forces_parallel = njit(cache=True, parallel=True)(_ball_forces_kernel)
ball_forces_serial = njit(cache=True)(
    _serial_clone(_ball_forces_kernel, "ball_forces_serial"))



@njit(cache=True)
def _drum_angle(step, rot_start, omega, dt):
    if step <= rot_start:
        return 0.0
    return omega * (step - rot_start) * dt


@njit(cache=True)
def _advance(n_steps, step0, rot_start, omega, dt, fp, gx, gy, gz, inv_m, inv_i, fix_rot,
             skin, bound_r, force_rebuild, par,
             pos, vel, angvel, vel2, angvel2,
             nb_row, nb_rcnt, nb_off, nb_idx, nb_xi, nb_off2, nb_idx2, nb_xi2,
             wl_row, wl_rcnt, wl_off, wl_idx, wl_xi, wl_off2, wl_idx2, wl_xi2,
             wc_slot, wc_kind, wc_q, wc_d, wc_on,
             corners, tri_vid, tlo, tinv, tdims, tcell_start, tcell_tris,
             blo, binv, bdims, cell_start, sorted_idx, cell_of,
             ref_lab, ref_cs, disp2, bad,
             fdsh, fden, tdsh, tden, fabs, ncw, ncb, flying, apex, landed,
             rec_start, sps, out_fsh, out_fen, out_tsh, out_ten, out_fabs, out_ncw, out_ncb,
             flights, counters, min_drop):
    """Integrate ``n_steps`` steps from global step ``step0``. Returns
    ``(status, ball, steps_done, rebuilds, swapped, vswapped, need)``; status 0 ok, 1 a
    ball blew up or left the drum, 2 a neighbour list overflowed. ``counters`` =
    [n_flights, max_drop]. The packed lists are double-buffered (``*_off/_idx/_xi``
    the current, ``*2`` the spare), and so are the velocities (``vel``/``angvel``
    and ``vel2``/``angvel2``): ``swapped`` (``vswapped``) is True when the current
    lists (velocities) are, on return, in the arrays passed as the spare; ``need``:
    the lists must be rebuilt before the next step (a ball moved more than half the
    skin in the last one), so that a call's last step hands its pending rebuild on."""
    n = pos.shape[0]
    length = fp[_L]
    r = fp[_R]
    need = force_rebuild
    half2 = 0.25 * skin * skin
    n_samples = out_fsh.shape[0]
    rebuilds = 0
    swaps = 0
    vswaps = 0
    for k in range(n_steps):
        st = step0 + k
        theta = _drum_angle(st, rot_start, omega, dt)
        om = omega if st >= rot_start else 0.0
        if need:
            rebuilds += 1
            bin_points(pos, blo, binv, bdims, cell_start, sorted_idx, cell_of)
            if par:
                lb = build_ball_lists_parallel(pos, 2.0 * r + skin, blo, binv, bdims, cell_start,
                                               sorted_idx, cell_of, nb_row, nb_rcnt)
                lw = build_wall_lists_parallel(pos, theta, r, skin, length, corners, tlo, tinv,
                                               tdims, tcell_start, tcell_tris, wl_row, wl_rcnt)
            else:
                lb = build_ball_lists_serial(pos, 2.0 * r + skin, blo, binv, bdims, cell_start,
                                             sorted_idx, cell_of, nb_row, nb_rcnt)
                lw = build_wall_lists_serial(pos, theta, r, skin, length, corners, tlo, tinv,
                                             tdims, tcell_start, tcell_tris, wl_row, wl_rcnt)
            if lb > nb_row.shape[1]:
                return 2, lb, k, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, True
            if lw > wl_row.shape[1]:
                return 3, lw, k, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, True
            # pack the rows into the spare lists, carrying the springs, then swap
            list_offsets(nb_rcnt, nb_off2)
            list_offsets(wl_rcnt, wl_off2)
            if par:
                compact_lists_parallel(nb_row, nb_rcnt, nb_off, nb_idx, nb_xi,
                                       nb_off2, nb_idx2, nb_xi2)
                compact_lists_parallel(wl_row, wl_rcnt, wl_off, wl_idx, wl_xi,
                                       wl_off2, wl_idx2, wl_xi2)
            else:
                compact_lists_serial(nb_row, nb_rcnt, nb_off, nb_idx, nb_xi,
                                     nb_off2, nb_idx2, nb_xi2)
                compact_lists_serial(wl_row, wl_rcnt, wl_off, wl_idx, wl_xi,
                                     wl_off2, wl_idx2, wl_xi2)
            nb_off, nb_off2 = nb_off2, nb_off
            nb_idx, nb_idx2 = nb_idx2, nb_idx
            nb_xi, nb_xi2 = nb_xi2, nb_xi
            wl_off, wl_off2 = wl_off2, wl_off
            wl_idx, wl_idx2 = wl_idx2, wl_idx
            wl_xi, wl_xi2 = wl_xi2, wl_xi
            swaps += 1
            for i in range(n):
                ref_lab[i, 0] = pos[i, 0]
                ref_lab[i, 1] = pos[i, 1]
                ref_lab[i, 2] = pos[i, 2]
            ref_cs[0] = math.cos(theta)  # the drum frame of the reference positions
            ref_cs[1] = math.sin(theta)
            need = False
        theta_next = _drum_angle(st + 1, rot_start, omega, dt)
        if par:
            ball_forces_parallel(pos, vel, angvel, theta, om, fp, nb_off, nb_idx, nb_xi,
                                 wl_off, wl_idx, wl_xi, corners, tri_vid,
                                 wc_slot, wc_kind, wc_q, wc_d, wc_on,
                                 dt, inv_m, inv_i, gx, gy, gz, fix_rot, vel2, angvel2,
                                 fdsh, fden, tdsh, tden, fabs, ncw, ncb, flying, apex, landed)
            leapfrog_parallel(pos, vel2, angvel2, dt, theta_next, ref_lab, ref_cs[0],
                              ref_cs[1], disp2, bad, bound_r, 2.0 * r, length)
        else:
            ball_forces_serial(pos, vel, angvel, theta, om, fp, nb_off, nb_idx, nb_xi,
                               wl_off, wl_idx, wl_xi, corners, tri_vid,
                               wc_slot, wc_kind, wc_q, wc_d, wc_on,
                               dt, inv_m, inv_i, gx, gy, gz, fix_rot, vel2, angvel2,
                               fdsh, fden, tdsh, tden, fabs, ncw, ncb, flying, apex, landed)
            leapfrog_serial(pos, vel2, angvel2, dt, theta_next, ref_lab, ref_cs[0],
                            ref_cs[1], disp2, bad, bound_r, 2.0 * r, length)
        # the new velocities are the current ones from here on
        vel, vel2 = vel2, vel
        angvel, angvel2 = angvel2, angvel
        vswaps += 1
        recording = st >= rec_start and (st - rec_start) // sps < n_samples
        sm = (st - rec_start) // sps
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
        for i in range(n):
            if bad[i]:
                return 1, i, k, rebuilds, swaps % 2 == 1, vswaps % 2 == 1, True
            if disp2[i] > maxd:
                maxd = disp2[i]
            if recording:
                if ncw[i] > 0:  # the others' shares are zero (and not written)
                    a0 += fdsh[i, 0]
                    a1 += fdsh[i, 1]
                    a2 += fdsh[i, 2]
                    b0 += fden[i, 0]
                    b1 += fden[i, 1]
                    b2 += fden[i, 2]
                    ts += tdsh[i]
                    te += tden[i]
                    fa += fabs[i]
                nw += ncw[i]
                nbb += ncb[i]
                h = landed[i]
                if h > min_drop:
                    if h > counters[1]:
                        counters[1] = h
                    nf = int(counters[0])
                    if nf < flights.shape[0]:
                        flights[nf] = h
                    counters[0] += 1.0
        if recording:
            out_fsh[sm, 0] += a0
            out_fsh[sm, 1] += a1
            out_fsh[sm, 2] += a2
            out_fen[sm, 0] += b0
            out_fen[sm, 1] += b1
            out_fen[sm, 2] += b2
            out_tsh[sm] += ts
            out_ten[sm] += te
            out_fabs[sm] += fa
            out_ncw[sm] = nw
            out_ncb[sm] = nbb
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
    of each sample until :meth:`finish` divides them."""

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
    """The float parameter vector of the kernels from a scene (damping from e)."""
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

    ``mesh`` replaces the scene's liner (tests use e.g. a tilted plane);
    ``omega`` [rad/s] replaces the scene's drum speed (0 = drum at rest);
    ``gravity`` [m/s²] replaces ``(0, −g, 0)``; ``fix_rotation`` blocks the balls'
    rotation (a sliding block instead of a rolling sphere).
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


def advance(system: DemSystem, n_steps: int, recorder: Recorder | None = None) -> None:
    """Integrate ``n_steps`` steps in place; raise :class:`EngineError` on a blow-up."""
    if n_steps <= 0:
        return
    rec = recorder if recorder is not None else _NO_RECORDER
    a = system.arrays
    st, ball, done, nreb, swapped, vswapped, need = _advance(
        int(n_steps), system.step, system.rot_start, system.omega, system.dt, system.fp,
        system.gravity[0], system.gravity[1], system.gravity[2], 1.0 / system.mass,
        1.0 / system.inertia, system.fix_rotation, system.skin, system.bound_r,
        system.need_rebuild, system.parallel,
        system.pos, system.vel, system.angvel, a["vel2"], a["angvel2"],
        a["nb_row"], a["nb_rcnt"], a["nb_off"], a["nb_idx"], a["nb_xi"], a["nb_off2"],
        a["nb_idx2"], a["nb_xi2"],
        a["wl_row"], a["wl_rcnt"], a["wl_off"], a["wl_idx"], a["wl_xi"], a["wl_off2"],
        a["wl_idx2"], a["wl_xi2"],
        a["wc_slot"], a["wc_kind"], a["wc_q"], a["wc_d"], a["wc_on"],
        a["corners"], a["tri_vid"], a["tlo"], a["tinv"], a["tdims"], a["tcell_start"],
        a["tcell_tris"], a["blo"], a["binv"], a["bdims"], a["cell_start"], a["sorted_idx"],
        a["cell_of"], a["ref_lab"], a["ref_cs"], a["disp2"], a["bad"],
        a["fdsh"], a["fden"], a["tdsh"], a["tden"], a["fabs"], a["ncw"], a["ncb"],
        a["flying"], a["apex"], a["landed"],
        rec.start_step, rec.steps_per_sample, rec.fsh, rec.fen, rec.tsh, rec.ten, rec.fabs,
        rec.ncw, rec.ncb, rec.flights, rec.counters, rec.min_drop)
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


def run_embedded(scene, settings, progress: Callable[[float], None] | None = None, *,
                 positions: np.ndarray | None = None, threads: int | None = None,
                 parallel: bool | None = None) -> MillResult:
    """Run ``scene`` with the embedded engine: fill, settle, warm up, record.

    Parameters
    ----------
    scene : MillScene
    settings : RunSettings
    progress : callable, optional
        Called with the fraction done (0..1) after each chunk of steps.
    positions : ndarray (N, 3), optional
        Start positions [m] instead of :func:`~gearvib.mill.packing.initial_packing`.
    threads : int, optional
        Overrides ``settings.threads`` (0 = all cores).
    parallel : bool, optional
        Force the parallel (True) or serial (False) kernels; default: parallel
        when more than one thread is available and N >= 500 with numba's OpenMP
        threading layer (the default here; :data:`PARALLEL_MIN_BALLS_OMP`),
        N >= 2000 with the other layers. Both give bitwise the same result.
    """
    t_wall = time.perf_counter()
    mesh = liner_mesh(scene)  # validates an imported mesh before any work
    dt, sps = choose_time_step(scene, settings)
    pos0 = initial_packing(scene, settings.seed) if positions is None else positions
    if pos0.ndim != 2 or pos0.shape[1] != 3:
        raise ParameterError("positions", f"shape {pos0.shape}", "must be (N, 3)")
    nthreads = settings.threads if threads is None else int(threads)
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
            if progress is not None:
                progress(system.step / total)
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
