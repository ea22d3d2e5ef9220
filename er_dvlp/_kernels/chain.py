"""Forward kinematics, link frames and the geometric Jacobian of the chain form (numba).

Every robot description reduces to one chain: start at ``base @ pre``, then per joint i
``Motion_i(m_i) @ Post_i`` with the motion value ``m_i = direction_i * q_i - offset_i +
bias_i`` and ``Motion_i`` a rotation [rad] or translation [mm] about/along the local x, y
or z axis. ``Robot.__post_init__`` packs that into ONE float64 array ``(dofs + 1, 20)``
(``er_dvlp.robot._pack_chain``, plain numpy), the kernels' only robot input:

- row 0, entries 0..11: the start frame's rows 0..2 (3x4: n o a p columns);
- row 1 + i, entries 0..11: ``Post_i`` rows 0..2; entry 12: the axis (0 x, 1 y, 2 z);
  13: 1.0 rotary / 0.0 linear; 14: direction; 15: offset; 16: bias; 17: 1.0 if Post_i's
  rotation is the identity (its product is skipped).

Joint vectors come in as a batch ``(N, dofs)`` (one vector is a batch of one); frames go
out as ``(N, 4, 4)`` float64 with columns n, o, a, p. A joint vector with any inf or NaN
entry gives all-NaN outputs for that vector (its frames and its Jacobian), no exception
and no warning.

Entry points (explicit signature, ``cache=True``): :func:`forward` (TIP frames, one
thread) and :func:`forward_range` (a chunk, GIL released), which :func:`forward_batch`
runs on the batch threads for large batches; the frame
before each motion and the geometric Jacobian are ``_kernels/jacobian.py``'s
(``frames_jacobian``, on these helpers: a command that needs neither does not compile
it). The per-pose helpers :func:`walk` and :func:`walk_jacobian` are
shared with the numerical solver's kernel (``_kernels/numerical.py``).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import types

from . import _parallel

__all__ = ["GRAIN", "forward", "forward_batch", "forward_range", "walk", "walk_jacobian"]

_RO2 = types.Array(types.float64, 2, "C", readonly=True)
_F2 = types.Array(types.float64, 2, "C")
_F3 = types.Array(types.float64, 3, "C")

#: Helpers called only from compiled code: no Python or C-callable wrapper to compile
#: (each cost ~0.1 s of a cold start); compiled for the types they are called with.
_inner = nb.njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)


@_inner
def _start(chain, F):
    for r in range(3):
        for c in range(4):
            F[r, c] = chain[0, 4 * r + c]


@_inner
def _step(chain, i, m, F):
    """F (3x4) <- F @ Motion_i(m) @ Post_i, in place (chain entries read directly: a row
    view would cost a reference count per call)."""
    j = 1 + i
    ax = int(chain[j, 12])
    if chain[j, 13] != 0.0:
        u = (ax + 1) % 3
        v = (ax + 2) % 3
        c = math.cos(m)
        s = math.sin(m)
        for r in range(3):
            fu = F[r, u]
            fv = F[r, v]
            F[r, u] = c * fu + s * fv
            F[r, v] = c * fv - s * fu
    else:
        for r in range(3):
            F[r, 3] += m * F[r, ax]
    if chain[j, 17] != 0.0:  # pure translation
        t0, t1, t2 = chain[j, 3], chain[j, 7], chain[j, 11]
        for r in range(3):
            F[r, 3] += t0 * F[r, 0] + t1 * F[r, 1] + t2 * F[r, 2]
    else:
        for r in range(3):
            f0, f1, f2 = F[r, 0], F[r, 1], F[r, 2]
            F[r, 0] = f0 * chain[j, 0] + f1 * chain[j, 4] + f2 * chain[j, 8]
            F[r, 1] = f0 * chain[j, 1] + f1 * chain[j, 5] + f2 * chain[j, 9]
            F[r, 2] = f0 * chain[j, 2] + f1 * chain[j, 6] + f2 * chain[j, 10]
            F[r, 3] += f0 * chain[j, 3] + f1 * chain[j, 7] + f2 * chain[j, 11]


@_inner
def _motion(chain, i, qi):
    return chain[1 + i, 14] * qi - chain[1 + i, 15] + chain[1 + i, 16]


@_inner
def walk(chain, q, F):
    """F (3x4) <- the TIP frame of joint values q (dofs,). Returns False (F undefined)
    if q has an entry that is not finite."""
    _start(chain, F)
    for i in range(chain.shape[0] - 1):
        qi = q[i]
        if not math.isfinite(qi):
            return False
        _step(chain, i, _motion(chain, i, qi), F)
    return True


@_inner
def walk_jacobian(chain, q, F, J):
    """F (3x4) <- TIP frame, J (6, dofs) <- geometric Jacobian of q (dofs,) in base
    coordinates (rows vx vy vz [mm per unit], wx wy wz [rad per unit], joint direction
    included). Returns False if q has an entry that is not finite."""
    _start(chain, F)
    n = chain.shape[0] - 1
    for i in range(n):
        qi = q[i]
        if not math.isfinite(qi):
            return False
        ax = int(chain[1 + i, 12])
        for r in range(3):  # the motion axis w (rows 0..2) and origin o (rows 3..5)
            J[r, i] = F[r, ax]
            J[3 + r, i] = F[r, 3]
        _step(chain, i, _motion(chain, i, qi), F)
    _to_jacobian(chain, F, J)
    return True


@_inner
def _to_jacobian(chain, F, J):
    """Columns (w; o) -> (w x (p - o); w) for rotary, (w; 0) for linear, times direction."""
    for i in range(chain.shape[0] - 1):
        d = chain[1 + i, 14]
        w0, w1, w2 = J[0, i], J[1, i], J[2, i]
        if chain[1 + i, 13] != 0.0:
            r0 = F[0, 3] - J[3, i]
            r1 = F[1, 3] - J[4, i]
            r2 = F[2, 3] - J[5, i]
            J[0, i] = d * (w1 * r2 - w2 * r1)
            J[1, i] = d * (w2 * r0 - w0 * r2)
            J[2, i] = d * (w0 * r1 - w1 * r0)
            J[3, i] = d * w0
            J[4, i] = d * w1
            J[5, i] = d * w2
        else:
            J[0, i] = d * w0
            J[1, i] = d * w1
            J[2, i] = d * w2
            J[3, i] = 0.0
            J[4, i] = 0.0
            J[5, i] = 0.0


@_inner
def _put(F, out):
    for r in range(3):
        for c in range(4):
            out[r, c] = F[r, c]
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


#: Joint vectors per chunk of a threaded batch (er_dvlp._kernels._parallel).
GRAIN = 16384


def forward_batch(chain, q):  # type: ignore[no-untyped-def]
    """:func:`forward` of ``q (N, dofs)``; a batch of more than :data:`GRAIN` vectors
    runs :func:`forward_range` on the batch threads (``er_dvlp._kernels._parallel``:
    chunks taken dynamically; the frames are bit for bit those of one thread)."""
    N = q.shape[0]
    if N <= GRAIN:
        return forward(chain, q)
    out = np.empty((N, 4, 4))
    _parallel.run(N, lambda i0, i1: forward_range(chain, q, out, i0, i1), GRAIN)
    return out


@nb.njit(types.int64(_RO2, _RO2, _F3, types.int64, types.int64), cache=True, nogil=True)
def forward_range(chain, q, out, i0, i1):
    """:func:`forward` of vectors ``i0 .. i1 - 1`` into ``out (N, 4, 4)`` (one chunk of a
    threaded batch; GIL released); -1."""
    F = np.empty((3, 4))
    for k in range(i0, i1):
        if walk(chain, q[k], F):
            _put(F, out[k])
        else:
            out[k, :, :] = np.nan
    return -1


@nb.njit(_F3(_RO2, _RO2), cache=True)
def forward(chain, q):
    """TIP frames ``(N, 4, 4)`` of joint values ``q (N, dofs)`` (all-NaN where a vector
    is not finite)."""
    N = q.shape[0]
    out = np.empty((N, 4, 4))
    F = np.empty((3, 4))
    for k in range(N):
        if walk(chain, q[k], F):
            _put(F, out[k])
        else:
            out[k, :, :] = np.nan
    return out
