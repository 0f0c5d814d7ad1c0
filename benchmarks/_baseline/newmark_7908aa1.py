"""Newmark time integration with a rank-one time-varying stiffness (paper §3.1.4).

Equation of motion (Eq. 18 with the mesh term split off)::

    M ẍ + C ẋ + (K̄ + Δk(t) σσᵀ) x = B u(t)

Newmark's scheme with γ, β (the paper's "α = 1/2, β = 1/4": average
acceleration, unconditionally stable, no numerical damping), in its
acceleration form (Newmark 1959, doi:10.1061/JMCEA3.0000098; Géradin &
Rixen, *Mechanical Vibrations*, §7.3): with the predictors
x̃ = x + dt ẋ + dt²(1/2 - β) ẍ and ṽ = ẋ + dt (1 - γ) ẍ, each step solves

    (S + β dt² Δk_{n+1} σσᵀ) ẍ_{n+1} = B u_{n+1} - C ṽ - (K̄ + Δk_{n+1} σσᵀ) x̃,
    S = M + γ dt C + β dt² K̄,

then x_{n+1} = x̃ + β dt² ẍ_{n+1}, ẋ_{n+1} = ṽ + γ dt ẍ_{n+1} — the same
scheme as the displacement form (A x = r, A = K̄ + M/(β dt²) + γ C/(β dt)),
with two n x n products per step instead of three. S is inverted once; the
rank-one mesh term is handled by the Sherman-Morrison formula

    ẍ = z - c (σᵀz) / (1 + c σᵀu) u,   c = β dt² Δk,  u = S⁻¹ σ,

so no matrix is factorised inside the loop. The loop is compiled with numba.
:func:`newmark_reference` is the straightforward loop calling
``numpy.linalg.solve`` every step (baseline of the benchmark).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from gearvib.errors import ParameterError


@dataclass(frozen=True)
class NewmarkResult:
    """States recorded every ``record_every`` steps.

    Attributes
    ----------
    displacement, velocity, acceleration : ndarray (n_rec, n)
        x [m, rad], ẋ [m/s, rad/s], ẍ [m/s², rad/s²] at the recorded steps
        (velocity is ``None`` unless requested).
    """

    displacement: np.ndarray
    velocity: np.ndarray | None
    acceleration: np.ndarray


def newmark_constants(dt: float, gamma: float = 0.5, beta: float = 0.25) -> tuple[float, ...]:
    """(a0 … a5) of Newmark's scheme for step ``dt`` [s] (Bathe, Table 9.3)."""
    a0 = 1.0 / (beta * dt * dt)
    a1 = gamma / (beta * dt)
    a2 = 1.0 / (beta * dt)
    a3 = 1.0 / (2.0 * beta) - 1.0
    a4 = gamma / beta - 1.0
    a5 = dt / 2.0 * (gamma / beta - 2.0)
    return a0, a1, a2, a3, a4, a5


@numba.njit(cache=True, fastmath=True)
def _newmark_kernel(GK, GC, GB, u, sigma, su, dk, loads, x, v, a,
                    bdt2, gdt, dt, gamma, beta, every, out_x, out_v, out_a, rec0, want_v):
    """Advance ``loads.shape[0]`` steps in place; record every ``every`` steps.

    Acceleration form: predictors x̃ = x + dt v + dt²(1/2 - β) a,
    ṽ = v + dt (1 - γ) a; then S a' = B l - C ṽ - (K + Δk σσᵀ)(x̃ + β dt² a')
    with S = M + γ dt C + β dt² K, i.e. z = S⁻¹(B l - C ṽ - K x̃) - Δk (σᵀx̃) u
    and Sherman-Morrison a' = z - c (σᵀz) / (1 + c σᵀu) u, c = β dt² Δk,
    u = S⁻¹σ. Two n x n products per step (GK = S⁻¹K, GC = S⁻¹C). Records the
    first ``out_x.shape[1]`` DOF (the observable ones).
    """
    n = x.size
    m = loads.shape[1]
    nsteps = loads.shape[0]
    nr = out_x.shape[1]
    xt = np.empty(n)
    vt = np.empty(n)
    z = np.empty(n)
    h1 = dt * dt * (0.5 - beta)
    h2 = dt * (1.0 - gamma)
    rec = rec0
    for step in range(nsteps):
        for i in range(n):
            xt[i] = x[i] + dt * v[i] + h1 * a[i]
            vt[i] = v[i] + h2 * a[i]
        for i in range(n):
            acc = 0.0
            for j in range(n):
                acc -= GK[i, j] * xt[j] + GC[i, j] * vt[j]
            for j in range(m):
                acc += GB[i, j] * loads[step, j]
            z[i] = acc
        d = dk[step]
        if d != 0.0:
            sx = 0.0
            for i in range(n):
                sx += sigma[i] * xt[i]
            for i in range(n):
                z[i] -= d * sx * u[i]
            sz = 0.0
            for i in range(n):
                sz += sigma[i] * z[i]
            c = bdt2 * d
            f = c * sz / (1.0 + c * su)
            for i in range(n):
                z[i] -= f * u[i]
        for i in range(n):
            a[i] = z[i]
            x[i] = xt[i] + bdt2 * z[i]
            v[i] = vt[i] + gdt * z[i]
        if (step + 1) % every == 0:
            for i in range(nr):
                out_x[rec, i] = x[i]
                out_a[rec, i] = a[i]
                if want_v:
                    out_v[rec, i] = v[i]
            rec += 1
    return rec


def _check_system(M, C, K, B, loads, sigma, dk, x0, v0):
    n = M.shape[0]
    for name, mat in (("mass", M), ("damping", C), ("stiffness", K)):
        if mat.shape != (n, n):
            raise ParameterError(name, f"shape {mat.shape}", f"must be ({n}, {n})")
    if B.shape[0] != n or loads.ndim != 2 or loads.shape[1] != B.shape[1]:
        raise ParameterError("loads", f"shape {loads.shape}",
                             f"must be (n_steps, {B.shape[1]}) for B of shape {B.shape}")
    if sigma.shape != (n,) or dk.shape != (loads.shape[0],):
        raise ParameterError("dk", f"shape {dk.shape}", f"must be ({loads.shape[0]},)")
    if x0.shape != (n,) or v0.shape != (n,):
        raise ParameterError("x0", f"shape {x0.shape}", f"must be ({n},)")


def initial_acceleration(M, C, K, B, load0, x0, v0, sigma=None, dk0=0.0) -> np.ndarray:
    """ẍ_0 from the equation of motion at t_0: M ẍ = B u - C ẋ - (K + Δk σσᵀ) x."""
    f = B @ load0 - C @ v0 - K @ x0
    if sigma is not None and dk0:
        f = f - dk0 * sigma * (sigma @ x0)
    return np.linalg.solve(M, f)


def newmark(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    B: np.ndarray,
    loads: np.ndarray,
    dt: float,
    x0: np.ndarray,
    v0: np.ndarray,
    *,
    sigma: np.ndarray | None = None,
    dk: np.ndarray | None = None,
    gamma: float = 0.5,
    beta: float = 0.25,
    record_every: int = 1,
    with_velocity: bool = False,
    load0: np.ndarray | None = None,
    dk0: float = 0.0,
    chunk: int | None = None,
    callback: Callable[[int], None] | None = None,
    n_record: int | None = None,
) -> NewmarkResult:
    """Integrate M ẍ + C ẋ + (K + Δk_n σσᵀ) x = B u_n over ``loads.shape[0]`` steps.

    Parameters
    ----------
    M, C, K : (n, n) arrays
        Mass [kg], damping [N·s/m], constant stiffness [N/m] (SI, any
        consistent set).
    B : (n, m) array
        Load distribution; the load at step k is ``B @ loads[k]``.
    loads : (n_steps, m) array
        Load amplitudes at t_1 … t_N (step k ends at t_0 + (k+1) dt).
    dt : float
        Time step [s].
    x0, v0 : (n,) arrays
        Initial displacement and velocity at t_0.
    sigma, dk : (n,) and (n_steps,) arrays, optional
        Rank-one stiffness change Δk_k σσᵀ at the end of step k [N/m].
    gamma, beta : float
        Newmark parameters (default: average acceleration).
    record_every : int
        Keep every ``record_every``-th step.
    load0, dk0
        Load amplitudes and stiffness change at t_0 (default: zero), from
        which the initial acceleration follows (equation of motion).
    chunk, callback
        Steps per kernel call, and ``callback(steps_done)`` after each call
        (progress bars).
    n_record : int, optional
        Record only the first ``n_record`` DOF (default: all), e.g. the
        observable DOF of a model whose internal DOF come last.
    """
    M = np.asarray(M, dtype=float)
    C = np.asarray(C, dtype=float)
    K = np.asarray(K, dtype=float)
    B = np.asarray(B, dtype=float).reshape(M.shape[0], -1)
    loads = np.ascontiguousarray(np.asarray(loads, dtype=float).reshape(-1, B.shape[1]))
    n = M.shape[0]
    nsteps = loads.shape[0]
    sigma = np.zeros(n) if sigma is None else np.asarray(sigma, dtype=float)
    dk = np.zeros(nsteps) if dk is None else np.ascontiguousarray(dk, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    _check_system(M, C, K, B, loads, sigma, dk, x0, v0)
    if not (np.isfinite(dt) and dt > 0):
        raise ParameterError("dt", dt, "must be a finite number > 0 s")
    bdt2, gdt = beta * dt * dt, gamma * dt
    G = np.linalg.inv(M + gdt * C + bdt2 * K)
    GK = np.ascontiguousarray(G @ K)
    GC = np.ascontiguousarray(G @ C)
    GB = np.ascontiguousarray(G @ B)
    u = G @ sigma
    su = float(sigma @ u)
    x = x0.copy()
    v = v0.copy()
    l0 = np.zeros(B.shape[1]) if load0 is None else np.asarray(load0, dtype=float)
    acc = initial_acceleration(M, C, K, B, l0, x0, v0, sigma, dk0)
    nrec = nsteps // record_every
    nr = n if n_record is None else int(n_record)
    if not (1 <= nr <= n):
        raise ParameterError("n_record", n_record, f"must be an integer in [1, {n}]")
    out_x = np.empty((nrec, nr))
    out_a = np.empty((nrec, nr))
    out_v = np.empty((nrec if with_velocity else 0, nr))
    chunk = nsteps if not chunk else int(chunk)
    chunk = max(record_every, (chunk // record_every) * record_every)
    rec = 0
    done = 0
    while done < nsteps:
        stop = min(nsteps, done + chunk)
        rec = _newmark_kernel(GK, GC, GB, u, sigma, su, dk[done:stop], loads[done:stop],
                              x, v, acc, bdt2, gdt, dt, gamma, beta, record_every,
                              out_x, out_v, out_a, rec, with_velocity)
        done = stop
        if callback is not None:
            callback(done)
    return NewmarkResult(out_x, out_v if with_velocity else None, out_a)


def newmark_reference(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    B: np.ndarray,
    loads: np.ndarray,
    dt: float,
    x0: np.ndarray,
    v0: np.ndarray,
    acc0: np.ndarray,
    *,
    sigma: np.ndarray | None = None,
    dk: np.ndarray | None = None,
    gamma: float = 0.5,
    beta: float = 0.25,
) -> tuple[np.ndarray, np.ndarray]:
    """Straightforward Newmark loop with ``numpy.linalg.solve`` every step.

    Same equation and arguments as :func:`newmark` (plus the initial
    acceleration ``acc0``); returns (displacement, acceleration) of every
    step. The benchmark's baseline, and an independent check of the fast path.
    """
    n = M.shape[0]
    sigma = np.zeros(n) if sigma is None else sigma
    dk = np.zeros(loads.shape[0]) if dk is None else dk
    a0, a1, a2, a3, a4, a5 = newmark_constants(dt, gamma, beta)
    x, v, a = x0.copy(), v0.copy(), acc0.copy()
    ss = np.outer(sigma, sigma)
    out_x = np.empty((loads.shape[0], n))
    out_a = np.empty((loads.shape[0], n))
    for k in range(loads.shape[0]):
        Keff = K + dk[k] * ss + a0 * M + a1 * C
        r = B @ loads[k] + M @ (a0 * x + a2 * v + a3 * a) + C @ (a1 * x + a4 * v + a5 * a)
        xn = np.linalg.solve(Keff, r)
        an = a0 * (xn - x) - a2 * v - a3 * a
        v = v + dt * ((1 - gamma) * a + gamma * an)
        x, a = xn, an
        out_x[k] = x
        out_a[k] = a
    return out_x, out_a
