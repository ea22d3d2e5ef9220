"""Built-in 14's Levenberg-Marquardt, one target at a time, compiled (numba).

Each target is solved on its own (a batch is a loop over targets, so a batch gives
exactly the answers of one-by-one calls): Levenberg-Marquardt on the weighted, masked
analytic Jacobian of the chain kernel (:func:`er_dvlp._kernels.chain.walk_jacobian`),
rotation rows scaled by the robot's size ``size`` [mm] so that mm and rad weigh alike.
A start's result is brought into the travel ranges (the +-360 deg alternative, then
clipped onto the limits, for joints that move); a result on a limit that misses is
iterated once more with the joints on their limits held. Restart points are uniform in
the sampling box (travel ranges; +-pi for an unlimited rotary joint, q0 +-500 mm for an
unlimited linear one), drawn from a splitmix64 stream seeded by ``seed`` alone: the same
fixed sequence for every target, so the answer never depends on the target's last bits
(a stream seeded by the target's bits once made a reachable 7-axis target Unreach as an
exact matrix and OK when rounded at 1e-13) nor on the rest of the batch.

Units: mm and rad; frames 4x4 (columns n o a p); batch axis first. The robot comes in
as the packed chain of ``er_dvlp.robot._pack_chain``.

Batches run on the batch threads of ``er_dvlp._kernels._parallel`` (chunks of
:data:`GRAIN` targets taken dynamically, the GIL released in :func:`solve_range`); a
batch of one chunk runs on the calling thread. ``prange`` was measured on the 2-core
machine (16.9 s instead of 10.3 s CPU to compile cold, no batch gain while other jobs
load the cores, and a single target 7x slower for the thread wake-up), so it is not used.

Compile time (a fresh install compiles this module on its first ``ik --kin 14``): every
compiled function that calls others is optimised and emitted again with all it calls,
so the per-target loop body is ``solve`` itself (no function per target), the weights
have one array type (one ``_lm``), and the helpers have no Python wrappers: about 5 s
CPU instead of 12 s, the same machine code speed.

numba's cache does not see edits of the chain helpers this module calls; the loader
(``er_dvlp._kernels.DEPENDS``) drops this module's cache when chain.py is newer.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import types

# absolute: the kit's mutation tests load this source as a plugin file
from er_dvlp._kernels import _parallel

from ._lmlib import _cholesky_solve, _seed_state, _uniform
from .chain import walk, walk_jacobian

__all__ = ["GRAIN", "solve", "solve_range"]

_RO1 = types.Array(types.float64, 1, "C", readonly=True)
_RO2 = types.Array(types.float64, 2, "C", readonly=True)
_RO3 = types.Array(types.float64, 3, "C", readonly=True)
_F2 = types.Array(types.float64, 2, "C")

#: Helpers called only from compiled code: no Python or C-callable wrapper to compile
#: (each cost ~0.1 s of a cold start); compiled for the types they are called with.
_inner = nb.njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)

_TWO_PI = 2.0 * math.pi
RANGE_EPS = 1e-9  # as er_dvlp.frames.RANGE_EPS
_WINDOW = 10  # iterations over which the squared error must fall to _PROGRESS of itself
_PROGRESS = 0.5
_HAIR = 0.1  # a start clipped by at most this [rad or mm] is iterated again on the limit


@_inner
def _rot_error(T, F, e, E):
    """e[3:6] <- rotation vector w with ``R_T = exp([w]) R_F`` (base frame)."""
    for i in range(3):
        for j in range(3):
            E[i, j] = T[i, 0] * F[j, 0] + T[i, 1] * F[j, 1] + T[i, 2] * F[j, 2]
    v0 = 0.5 * (E[2, 1] - E[1, 2])
    v1 = 0.5 * (E[0, 2] - E[2, 0])
    v2 = 0.5 * (E[1, 0] - E[0, 1])
    s = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    c = 0.5 * (E[0, 0] + E[1, 1] + E[2, 2] - 1.0)
    ang = math.atan2(s, c)
    if c < 0.0 and s < 1e-6:  # next to 180 deg: the axis from (sym(E) + I) / 2 = a a^T
        k = 0
        best = -1.0
        for i in range(3):
            if E[i, i] > best:
                best = E[i, i]
                k = i
        a0 = 0.25 * (E[0, k] + E[k, 0])
        a1 = 0.25 * (E[1, k] + E[k, 1])
        a2 = 0.25 * (E[2, k] + E[k, 2])
        if k == 0:
            a0 += 0.5
        elif k == 1:
            a1 += 0.5
        else:
            a2 += 0.5
        nrm = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        if v0 * a0 + v1 * a1 + v2 * a2 < 0.0:  # the side the antisymmetric part shows
            nrm = -nrm
        e[3] = a0 / nrm * ang
        e[4] = a1 / nrm * ang
        e[5] = a2 / nrm * ang
        return
    scale = ang / s if s > 1e-12 else 1.0
    e[3] = v0 * scale
    e[4] = v1 * scale
    e[5] = v2 * scale


@_inner
def _error(chain, T, q, F, J, e, E, jac):
    """e (6) <- pose error (target - current: position [mm], rotation vector [rad]) and,
    if ``jac``, J (6, dofs) <- the Jacobian at q. False if q is not finite."""
    ok = walk_jacobian(chain, q, F, J) if jac else walk(chain, q, F)
    if not ok:
        return False
    for r in range(3):
        e[r] = T[r, 3] - F[r, 3]
    _rot_error(T, F, e, E)
    return True


@_inner
def _residuals(e, mask):
    """Masked position [mm] and rotation [rad] residual norms of a pose error."""
    rt = 0.0
    rr = 0.0
    for r in range(3):
        rt += (e[r] * mask[r]) ** 2
        rr += (e[3 + r] * mask[3 + r]) ** 2
    return math.sqrt(rt), math.sqrt(rr)


@_inner
def _wnorm2(e, scale):
    s = 0.0
    for r in range(6):
        s += (e[r] * scale[r]) ** 2
    return s


@_inner
def _lm(chain, T, q, w, scale, mask, tol_t, tol_r, iters, ws, lo, hi, clamp):
    """Levenberg-Marquardt from q (updated in place) with joint weights w; ``clamp``:
    every trial point is projected onto the travel ranges (joints that move, finite
    limits), else the iteration is free. Returns the number of iterations taken (a
    stalled start counts its last rejected step)."""
    F, Fn, J, Jn, e, en, E, H, g, step, qn = ws
    n = q.shape[0]
    if not _error(chain, T, q, F, J, e, E, True):
        return 0
    lam = 1e-3
    it = 0
    cur = _wnorm2(e, scale)
    hist = np.empty(_WINDOW)
    for _ in range(iters):
        rt, rr = _residuals(e, mask)
        if rt <= tol_t and rr <= tol_r:
            break
        if it >= _WINDOW and cur > _PROGRESS * hist[it % _WINDOW]:
            break  # too slow: a local minimum or a long way off; the next start is cheaper
        hist[it % _WINDOW] = cur
        for r in range(6):  # Jn <- the weighted, scaled Jacobian (Jn is free here)
            for a in range(n):
                Jn[r, a] = J[r, a] * scale[r] * w[a]
        trace = 0.0
        for a in range(n):
            ga = 0.0
            for r in range(6):
                ga += Jn[r, a] * e[r] * scale[r]
            g[a] = ga
            for b in range(a + 1):
                h = 0.0
                for r in range(6):
                    h += Jn[r, a] * Jn[r, b]
                H[a, b] = h
                H[b, a] = h
            trace += H[a, a]
        damp = lam * max(trace / n, 1e-12)
        for a in range(n):
            H[a, a] += damp
        accepted = False
        if _cholesky_solve(H, g, step):
            big = 0.0
            for a in range(n):
                step[a] *= w[a]
                if chain[1 + a, 13] != 0.0 and abs(step[a]) > big:
                    big = abs(step[a])
            f = 1.0 / big if big > 1.0 else 1.0  # rotary steps of at most 1 rad
            for a in range(n):
                qn[a] = q[a] + step[a] * f
                if clamp and w[a] > 0.0:
                    if qn[a] < lo[a]:
                        qn[a] = lo[a]
                    elif qn[a] > hi[a]:
                        qn[a] = hi[a]
            if _error(chain, T, qn, Fn, Jn, en, E, True):
                new = _wnorm2(en, scale)
                if new < cur:
                    accepted = True
                    cur = new
                    for a in range(n):
                        q[a] = qn[a]
                    for r in range(6):
                        e[r] = en[r]
                        for a in range(n):
                            J[r, a] = Jn[r, a]
        it += 1
        if accepted:
            lam = max(lam / 3.0, 1e-9)
        else:
            lam *= 4.0
            if lam > 1e8:  # stalled: no step reduces the error
                break
    return it


@_inner
def _in_range(q, lo, hi, chain, movable):
    """The +-360 deg alternative inside the travel range (rotary joints with a finite
    lower limit), then, for joints that move, clipped onto the limits. In place; returns
    the largest distance a joint was clipped by [rad or mm]."""
    clip = 0.0
    for j in range(q.shape[0]):
        v = q[j]
        if not (v >= lo[j] - RANGE_EPS and v <= hi[j] + RANGE_EPS):
            if chain[1 + j, 13] != 0.0 and math.isfinite(lo[j]):
                alt = lo[j] + (v - lo[j]) % _TWO_PI  # Python's (and np.mod's) sign rule
                if alt - _TWO_PI >= lo[j] - RANGE_EPS:
                    alt -= _TWO_PI
                if alt <= hi[j] + RANGE_EPS:
                    v = alt
        if movable[j]:
            if v < lo[j]:
                clip = max(clip, lo[j] - v)
                v = lo[j]
            elif v > hi[j]:
                clip = max(clip, v - hi[j])
                v = hi[j]
        q[j] = v
    return clip


@_inner
def _judge(chain, T, q, mask, F, J, e, E):
    """Masked residuals [mm, rad] of q by the forward kinematics (inf if q not finite)."""
    if not _error(chain, T, q, F, J, e, E, False):
        return math.inf, math.inf
    return _residuals(e, mask)


#: Targets per chunk of a threaded batch (one target takes 10 us to a few ms: a chunk
#: 1 - 10 ms, so that taking one, a lock and a GIL hand-over, stays below 1 %).
GRAIN = 128


def solve(chain, T, q0, params):  # type: ignore[no-untyped-def]
    """Targets T ``(N, 4, 4)`` (base -> TIP) from starts q0 ``(N, dofs)``; ``params`` is
    one float64 vector (few arguments: each costs the call time): joint weights (dofs),
    lower and upper travel limits (dofs each) [rad or mm], the mask (6), tol_trans [mm],
    tol_rot [rad], size [mm], iterations, restarts, seed. Returns the joints ``(N, dofs)``
    and per target ``(converged 1/0, iterations, residual mm, residual rad)`` ``(N, 4)``.

    A batch of more than :data:`GRAIN` targets runs :func:`solve_range` on the batch
    threads (``er_dvlp._kernels._parallel``: chunks taken dynamically); each target's
    answer is its own, so they are bit for bit those of one thread."""
    N = T.shape[0]
    q_out = np.empty((N, q0.shape[1]))
    stats = np.empty((N, 4))
    if N <= GRAIN:
        solve_range(chain, T, q0, params, q_out, stats, 0, N)
    else:
        _parallel.run(N, lambda i0, i1: solve_range(chain, T, q0, params, q_out, stats,
                                                    i0, i1), GRAIN)
    return q_out, stats


@nb.njit(types.int64(_RO2, _RO3, _RO2, _RO1, _F2, _F2, types.int64, types.int64),
         cache=True, nogil=True)
def solve_range(chain, T, q0, params, q_out, stats, i0, i1):
    """:func:`solve` of targets ``i0 .. i1 - 1`` into ``q_out (N, dofs)`` and ``stats
    (N, 4)`` (one chunk of a threaded batch; GIL released); -1."""
    n = q0.shape[1]
    w = params[:n].copy()  # writable, as the held weights: one type, one _lm to compile
    lo = params[n:2 * n]
    hi = params[2 * n:3 * n]
    mask = params[3 * n:3 * n + 6]
    k0 = 3 * n + 6
    tol_t = params[k0]
    tol_r = params[k0 + 1]
    size = params[k0 + 2]
    iters = int(params[k0 + 3])
    restarts = int(params[k0 + 4])
    seed = int(params[k0 + 5])
    ws = (np.empty((3, 4)), np.empty((3, 4)), np.empty((6, n)), np.empty((6, n)),
          np.empty(6), np.empty(6), np.empty((3, 3)), np.empty((n, n)), np.empty(n),
          np.empty(n), np.empty(n))
    F, J, e, E = ws[0], ws[2], ws[4], ws[6]
    scale = np.empty(6)
    for r in range(3):
        scale[r] = mask[r]
        scale[3 + r] = mask[3 + r] * size
    movable = np.empty(n, dtype=np.bool_)
    any_movable = False
    for j in range(n):
        movable[j] = w[j] > 0.0
        any_movable = any_movable or movable[j]
    box_lo = np.empty(n)
    box_hi = np.empty(n)
    w2 = np.empty(n)
    st = np.empty(1, dtype=np.uint64)
    q = np.empty(n)
    for k in range(i0, i1):
        Tk = T[k]
        q0k = q0[k]
        q_best = q_out[k]
        for j in range(n):
            rot = chain[1 + j, 13] != 0.0
            box_lo[j] = lo[j] if math.isfinite(lo[j]) else (-math.pi if rot else q0k[j] - 500.0)
            box_hi[j] = hi[j] if math.isfinite(hi[j]) else (math.pi if rot else q0k[j] + 500.0)
        _seed_state(seed, st)
        best_t = math.inf
        best_r = math.inf
        total = 0
        for j in range(n):
            q_best[j] = q0k[j]
        for attempt in range(restarts + 2):
            # attempt 0: free from the current joints; 1: the same start projected onto
            # the ranges (a solution next to the start with joints near their limits,
            # which the free iteration overshoots); 2..: the fixed restart sequence
            for j in range(n):
                if attempt <= 1 or not movable[j]:
                    q[j] = q0k[j]
                else:
                    q[j] = box_lo[j] + (box_hi[j] - box_lo[j]) * _uniform(st)
            it = _lm(chain, Tk, q, w, scale, mask, tol_t, tol_r, iters, ws, lo, hi,
                     attempt == 1)
            clip = _in_range(q, lo, hi, chain, movable)
            rt, rr = _judge(chain, Tk, q, mask, F, J, e, E)
            conv = rt <= tol_t and rr <= tol_r
            if not conv and clip <= _HAIR:
                # on a limit: the free iteration may end a hair beyond it and the clip
                # moved it off target; iterate once more with those joints held there
                held = False
                for j in range(n):
                    at = movable[j] and (abs(q[j] - lo[j]) < 1e-9 or abs(q[j] - hi[j]) < 1e-9)
                    w2[j] = 0.0 if at else w[j]
                    held = held or at
                if held:
                    it += _lm(chain, Tk, q, w2, scale, mask, tol_t, tol_r, iters, ws, lo,
                              hi, False)
                    _in_range(q, lo, hi, chain, movable)
                    rt, rr = _judge(chain, Tk, q, mask, F, J, e, E)
                    conv = rt <= tol_t and rr <= tol_r
            total += it
            if conv or rt + rr * size < best_t + best_r * size:
                best_t = rt
                best_r = rr
                for j in range(n):
                    q_best[j] = q[j]
            if conv:
                break
        # the final word comes from the forward kinematics of the joints returned
        rt, rr = _judge(chain, Tk, q_best, mask, F, J, e, E)
        inside = True
        for j in range(n):
            inside = (inside and q_best[j] >= lo[j] - RANGE_EPS
                      and q_best[j] <= hi[j] + RANGE_EPS)
        ok = rt <= tol_t and rr <= tol_r and (inside or not any_movable)
        stats[k, 0] = 1.0 if ok else 0.0
        stats[k, 1] = total
        stats[k, 2] = rt
        stats[k, 3] = rr
    return -1
