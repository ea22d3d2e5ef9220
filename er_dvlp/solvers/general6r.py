"""Built-in 16 - General 6R, all solutions: every configuration (up to 16) of any arm of
six rotary axes, by subproblems and a 1-D search where two consecutive axes meet, by
elimination everywhere else.

The search's family (:mod:`._g6_plan`): two consecutive axes (k, k+1) meeting in one
point O, and, among the three axes that follow k+1 round the closed loop, two consecutive
ones that meet or are parallel (the FANUC CRX, the ABB GoFa, the UR family, arms with a
shoulder or elbow offset). Every other 6R arm goes to the Raghavan-Roth / Manocha-Canny
elimination of :mod:`._g6_elim` (a 24 x 24 eigenproblem per target). A robot that is
not six rotary axes, or whose elimination fails in every arrangement of its loop, is
refused with a KinematicsError saying why (:func:`applies`).

The search (IK-Geo's subproblem decomposition, Elias and Wen 2022, written anew for this
package in numpy, batch-first; docs/solvers.md gives it step by step): the loop
``E1 .. E6 = T M^-1`` opened before the meeting pair, one angle sampled on
:data:`SAMPLES` points, the next three in closed form, and the roots of what is left
(``w1 . R_H w2 = w1 . w2``) along each branch. Where it applies the elimination runs
too. Every candidate is finished by Newton on the full 6-D error of the robot's own
forward kinematics, deduplicated (1e-6 rad), and called OK only when its forward
kinematics meets the target to :data:`OK_POS` mm and :data:`OK_ROT` rad.

Warnings: Unreach > SWE Exceed > Singular > OK. An answer is Singular where two
solutions merge (the scaled Jacobian's smallest singular value below
:data:`SINGULAR_TOL`); it is then on target to REACH_TOL mm. Joint values lie in
[-pi, pi), or on the +-360 deg alternative inside the travel range (else SWE Exceed).
The solutions are sorted by their joint values (q1 first); the slots after the last are
Unreach (zero joints). A target with none is Unreach in all.
"""

from __future__ import annotations

import contextlib
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..hookspecs import ALL_SOLUTIONS, SolverProfile, hookimpl
from ..robot import Robot
from ..warnings import Warn
from ._common import single_and_batch, targets
from ._g6_elim import Elim, applies, arrangement, candidates, method
from ._g6_finish import (  # noqa: F401  (re-exported: the module's constants)
    CONFIGS,
    NEWTON_STEPS,
    OK_POS,
    OK_ROT,
    SAME_TOL,
    SINGULAR_TOL,
    _answers,
    _judge,
    _newton,
)
from ._g6_plan import (  # noqa: F401  (GEOM_TOL, Plan, plan: re-exported)
    GEOM_TOL,
    NUMBER,
    Plan,
    _dangle,
    _dot,
    _pick,
    _rot,
    _rotm,
    _sp1,
    _trig,
    _turn,
    plan,
)

__all__ = ["CONFIGS", "CONFIG_LABELS", "NAME", "NUMBER", "PROFILE", "Plan", "applies", "plan",
           "solve"]

NAME = "General 6R, all solutions"
CONFIG_LABELS = tuple(f"solution {i + 1}" for i in range(CONFIGS))
#: The kit's profile: every solution from the target alone, sorted, no labels.
PROFILE = SolverProfile(ALL_SOLUTIONS)

Array = NDArray[np.float64]

#: Samples of the search angle on [-pi, pi).
SAMPLES = 256
#: A local minimum of |residual| below this along a branch is tried as a double root.
TOUCH_TOL = 1e-2
#: Fixed starts of the fall-back Newton runs for a target the search found nothing for
#: (special poses where the search degenerates, e.g. a search axis through O).
FALLBACK_STARTS = 64
#: Regula falsi steps on a sign change of the residual.
FALSI_STEPS = 12
#: Samples of a closer look around a fold or a touch (over two coarse steps).
ZOOM = 33
#: Candidates kept per target (a continuum of solutions gives them without end).
MAX_CANDIDATES = 256
#: How many times a closer look may look closer again.
ZOOM_DEPTH = 2
#: A change of the residual between neighbouring samples above this, or of a loop angle
#: above JUMP [rad], is looked at closer (the branch moves fast: a narrow spike may hide
#: a root).
FAST, JUMP = 0.1, 0.25
#: A branch whose margin (see _roots) peaks below zero by less than this between two
#: samples is looked at closer (it may exist on a short stretch between them).
ISLAND = 0.02

# --- vector helpers, batch-first on (..., 3) ----------------------------------------------


def _roots(A: Array, B: Array, d: Array) -> tuple[Array, Array, Array]:
    """The two t of ``A cos t + B sin t = d`` and the margin ``1 - |d| / |(A, B)|``
    (>= 0 where they exist; the roots of the clipped equation where not)."""
    r = np.hypot(A, B)
    with np.errstate(invalid="ignore", divide="ignore"):
        x = d / r
    margin = np.where(np.isfinite(x), 1.0 - np.abs(x), -np.inf)
    phi = np.arctan2(B, A)
    delta = np.arccos(np.clip(np.nan_to_num(x), -1.0, 1.0))
    return phi + delta, phi - delta, margin


def _inner(pl: Plan, W: Array, P: Array, Q: Array, x: Array, y: Array
           ) -> tuple[Array, Array]:
    """``Ea(ta) Eb(tb) Ec(tc) x = y`` for the plan's axes (a, b, c): angles (..., 4, 3)
    as (ta, tb, tc) and the margin (..., 4) (>= 0 where the branch exists); branch =
    2 * (root of tc) + (second root)."""
    a, b, c = pl.inner
    wa, wb, wc = W[..., a, :], W[..., b, :], W[..., c, :]
    pa, pb, pc = P[..., a, :], P[..., b, :], P[..., c, :]
    z = x - pc
    if pl.kind == "meet":
        A, B, C = _trig(pc - Q, wc, z)
        rhs = 0.5 * (_dot(y - Q, y - Q) - _dot(pc - Q, pc - Q) - _dot(z, z)) - C
    else:
        n = Q
        A, B, C = _trig(n, wc, z)
        rhs = _dot(n, y - pa) - _dot(n, pc - pa) - C
    tc1, tc2, mc = _roots(A, B, rhs)
    shape = x.shape[:-1]
    out = np.zeros((*shape, 4, 3))
    ok = np.zeros((*shape, 4))  # the margin: >= 0 where the branch exists
    for i, tc in enumerate((tc1, tc2)):
        xc = _turn(wc, pc, tc, x)
        if pl.kind == "meet":
            u, v = xc - Q, y - Q
            cab = _dot(wa, wb)
            s2 = 1.0 - cab * cab
            x1 = (_dot(wa, v) - cab * _dot(wb, u)) / s2
            x2 = (_dot(wb, u) - cab * _dot(wa, v)) / s2
            c0 = x1[..., None] * wa + x2[..., None] * wb
            rem = _dot(u, u) - _dot(c0, c0)
            x3 = np.sqrt(np.maximum(rem, 0.0) / s2)
            wab = np.cross(wa, wb)
            for j, sg in enumerate((1.0, -1.0)):
                cc = c0 + (sg * x3)[..., None] * wab
                tb = _sp1(wb, u, cc)
                ta = _sp1(wa, cc, v)
                out[..., 2 * i + j, :] = np.stack([ta, tb, tc], axis=-1)
                with np.errstate(invalid="ignore", divide="ignore"):
                    m2 = rem / np.maximum(_dot(u, u), 1e-300)
                ok[..., 2 * i + j] = np.minimum(mc, m2)
        else:
            n = Q
            d = pb - pa
            d = d - _dot(d, n)[..., None] * n
            zb = xc - pb
            zp = zb - _dot(zb, n)[..., None] * n
            yp = y - pa
            yp = yp - _dot(yp, n)[..., None] * n
            A2, B2, C2 = _trig(d, wb, zp)
            rhs2 = 0.5 * (_dot(yp, yp) - _dot(d, d) - _dot(zp, zp)) - C2
            tb1, tb2, mb = _roots(A2, B2, rhs2)
            for j, tb in enumerate((tb1, tb2)):
                yb = _turn(wb, pb, tb, xc)
                ta = _sp1(wa, yb - pa, y - pa)
                out[..., 2 * i + j, :] = np.stack([ta, tb, tc], axis=-1)
                ok[..., 2 * i + j] = np.minimum(mc, mb)
    return out, ok


def _branch(pl: Plan, W: Array, P: Array, RG: Array, u: Array, Qp: Array, t: Array
            ) -> tuple[Array, Array, Array]:
    """For search angles t (..., ): the loop's six angles (..., 4, 6) on the four
    branches, the residual (..., 4) and the margin (..., 4) (>= 0: the branch exists
    there). W, P, RG, u, Qp broadcast."""
    O = pl.O
    s = pl.search
    if s == 5:
        v = _turn(W[..., 5, :], P[..., 5, :], t, u)
        x, y = (O + 0 * v, v) if pl.reverse else (v, O + 0 * v)
    else:
        yy = _turn(W[..., 2, :], P[..., 2, :], -t, O + 0 * u)
        x, y = (yy, u + 0 * yy) if pl.reverse else (u + 0 * yy, yy)
    ang, ok = _inner(pl, W, P, Qp, x, y)
    if pl.reverse:
        ang = -ang
    a, b, c = pl.inner
    th = np.zeros((*ang.shape[:-1], 6))
    th[..., a], th[..., b], th[..., c] = ang[..., 0], ang[..., 1], ang[..., 2]
    th[..., s] = t[..., None]
    # R_H = R_G (E3 E4 E5 E6)^T, applied to w2 and to e (normal to w2) only
    w0, w1 = W[..., None, 0, :], W[..., None, 1, :]
    e = np.cross(w1, _pick(w1))
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    v = np.stack(np.broadcast_arrays(w1 + 0 * th[..., :1], e + 0 * th[..., :1]), axis=-2)
    for j in (2, 3, 4, 5):
        v = _rot(W[..., None, None, j, :], -th[..., None, j], v)
    v = np.einsum("...ij,...kj->...ki", RG[..., None, :, :], v)
    Rw1, Re = v[..., 0, :], v[..., 1, :]
    f = _dot(w0, Rw1) - _dot(w0, w1)
    th[..., 0] = _sp1(w0, w1, Rw1)
    th[..., 1] = _sp1(w1, e, _rot(w0, -th[..., 0], Re))
    return th, f, ok


def _loop(pl: Plan, T: Array) -> tuple[Array, Array, Array, Array, Array]:
    """Per target: the loop's axes W (N, 6, 3), points P (N, 6, 3), R_G (N, 3, 3),
    u = G^-1 O (N, 3) and the subproblem's point or direction Q (N, 3), moved by G^-1
    with its axes when they lie after the cut."""
    Minv = np.linalg.inv(pl.M)
    G = T @ Minv
    RG, tG = G[:, :3, :3], G[:, :3, 3]
    RGt = np.swapaxes(RG, 1, 2)
    n = T.shape[0]
    W = np.zeros((n, 6, 3))
    P = np.zeros((n, 6, 3))
    for j, i in enumerate(pl.order):
        if i >= pl.k:
            W[:, j], P[:, j] = pl.w[i], pl.p[i]
        else:
            W[:, j] = pl.w[i] @ RG  # R_G^T w
            P[:, j] = np.einsum("nij,nj->ni", RGt, pl.p[i] - tG)
    u = np.einsum("nij,nj->ni", RGt, pl.O - tG)
    Q = np.broadcast_to(pl.Q, (n, 3))
    if pl.order[pl.inner[0]] < pl.k:
        Q = pl.Q @ RG if pl.kind == "parallel" else np.einsum("nij,nj->ni", RGt, pl.Q - tG)
    return W, P, RG, u, Q


def _falsi(pl: Plan, L: tuple[Array, ...], ti: Array, bi: Array, lo: Array, hi: Array,
           flo: Array, fhi: Array, best: Array) -> Array:
    """Regula falsi (Illinois) on branch bi of target ti between lo and hi, where the
    residual changes sign: the loop angles (M, 6) at the root (``best`` where a step
    leaves the branch's domain)."""
    W, P, RG, u, Q = (x[ti] for x in L)
    sel = np.arange(ti.size)
    side = np.zeros(ti.size)
    for _ in range(FALSI_STEPS):
        with np.errstate(invalid="ignore", divide="ignore"):
            tm = lo - flo * (hi - lo) / (fhi - flo)
        tm = np.where(np.isfinite(tm) & (tm >= lo) & (tm <= hi), tm, 0.5 * (lo + hi))
        thm, fm, mgm = _branch(pl, W, P, RG, u, Q, tm)
        fm, okm, thm = fm[sel, bi], mgm[sel, bi] >= 0.0, thm[sel, bi]
        best = np.where(okm[:, None], thm, best)
        left = np.sign(fm) == np.sign(flo)
        keep_lo = okm & left   # the root lies in (tm, hi)
        keep_hi = okm & ~left  # the root lies in (lo, tm)
        fhi = np.where(keep_lo & (side == 1.0), 0.5 * fhi, fhi)
        flo = np.where(keep_hi & (side == -1.0), 0.5 * flo, flo)
        lo, flo = np.where(keep_lo, tm, lo), np.where(keep_lo, fm, flo)
        hi, fhi = np.where(keep_hi, tm, hi), np.where(keep_hi, fm, fhi)
        side = np.where(keep_lo, 1.0, np.where(keep_hi, -1.0, 0.0))
    return best


def _scan(pl: Plan, L: tuple[Array, ...], ti: Array, t: Array, depth: int = 0
          ) -> tuple[list[Array], list[Array]]:
    """Roots on the grids ``t (M, S)`` of targets ti (M,): sign changes (refined),
    folds, touches and domain ends with a small residual. Returns loop-angle candidates
    and their target indices."""
    W, P, RG, u, Q = (x[ti][:, None] for x in L)
    th, f, mg = _branch(pl, W, P, RG, u, Q, t)  # (M, S, 4, 6), (M, S, 4)
    ok = mg >= 0.0
    S = t.shape[1]
    cyclic = S == SAMPLES
    nxt = np.roll(np.arange(S), -1)
    prv = np.roll(np.arange(S), 1)
    f1, ok1, okp = f[:, nxt], ok[:, nxt], ok[:, prv]
    if not cyclic:
        ok1 = ok1.copy()
        okp = okp.copy()
        ok1[:, -1] = False
        okp[:, 0] = False
    cross = ok & ok1 & (np.sign(f) != np.sign(f1))
    end = ok & (~ok1 | ~okp)
    fold = np.zeros_like(ok)
    for flip in (1, 2):
        other = np.arange(4) ^ flip
        fold |= end & ok[..., other] & (np.sign(f) != np.sign(f[..., other]))
    af = np.abs(f)
    # a local minimum of |f| below the curvature there: a double root, or two close ones
    curv = np.abs(f1 - 2.0 * f + f[:, prv])
    touch = ok & ok1 & okp & (af <= af[:, nxt]) & (af < af[:, prv]) & (af <= curv) & \
        (af < TOUCH_TOL)
    small_end = end & (af < TOUCH_TOL)
    # the residual changes fast between two samples: a narrow spike may hide a root
    # a branch that exists on no sample but nearly so: a small island may lie between
    mgn, mgp = mg[:, nxt], mg[:, prv]
    island = ~ok & (mg >= mgn) & (mg > mgp) & (mg > -ISLAND)
    jump = _dangle(th[:, nxt], th).max(axis=-1)
    fast = ok & ok1 & ((np.abs(f1 - f) > FAST) | (jump > JUMP))
    out_th, out_i = [], []
    m, si, bi = np.nonzero(cross)
    if m.size:
        t1 = t[m, nxt[si]]
        if cyclic:
            t1 = np.where(nxt[si] == 0, t1 + 2.0 * np.pi, t1)
        out_th.append(_falsi(pl, L, ti[m], bi, t[m, si], t1, f[m, si, bi],
                             f1[m, si, bi], th[m, si, bi]))
        out_i.append(ti[m])
    m, si, bi = np.nonzero(fold | touch | small_end)
    if m.size and depth == ZOOM_DEPTH:  # the last look: Newton decides
        out_th.append(th[m, si, bi])
        out_i.append(ti[m])
    # look closer where the grid may hide two roots, a root by a fold or in a spike
    m, si, _ = np.nonzero(end | touch | fast | island)
    if depth < ZOOM_DEPTH and m.size:
        sites = np.unique(np.stack([m, si], axis=1), axis=0)
        m, si = sites[:, 0], sites[:, 1]
        step = t[0, 1] - t[0, 0]
        zt = t[m, si][:, None] + np.linspace(-step, step, ZOOM)
        zth, zidx = _scan(pl, L, ti[m], zt, depth + 1)
        out_th += zth
        out_i += zidx
    return out_th, out_i


def _candidates(pl: Plan, T: Array) -> tuple[Array, Array]:
    """Candidate joint vectors (M, 6) (axis order) and their target index (M,)."""
    n = T.shape[0]
    L = _loop(pl, T)
    grid = -np.pi + 2.0 * np.pi * np.arange(SAMPLES) / SAMPLES
    out_th, out_i = _scan(pl, L, np.arange(n), np.broadcast_to(grid, (n, SAMPLES)))
    if not out_th:
        return np.zeros((0, 6)), np.zeros(0, np.int64)
    lth = np.concatenate(out_th)
    idx = np.concatenate(out_i)
    # a target with a continuum of solutions (a special pose) gives candidates without
    # end: keep the first MAX_CANDIDATES of each
    order = np.argsort(idx, kind="stable")
    lth, idx = lth[order], idx[order]
    first = np.searchsorted(idx, idx)
    keep = np.arange(idx.size) - first < MAX_CANDIDATES
    lth, idx = lth[keep], idx[keep]
    q = np.zeros_like(lth)
    q[:, list(pl.order)] = lth
    return q, idx


def solve(robot: Robot, bTt: Array, _only: str | None = None
          ) -> tuple[Array, NDArray[np.int64]]:
    """All solutions of N targets: ``bTt (N, 4, 4)`` (base -> TIP, mm) -> ``q (N, 16, 6)``
    joint values [rad] and ``warnings (N, 16)`` (see the module). One target is a batch
    of one; the answers of a target do not depend on the rest of the batch.

    Where the search applies the elimination runs too (where usable), and Newton
    finishes the candidates of both: what one misses (the search's samples stepped over
    2 of 8 on one UR5 pose in 10,000) the other finds. ``_only`` (private): ``"search"``
    or ``"elim"``, one method alone."""
    first = arrangement(robot) if _only == "elim" else (
        plan(robot) if _only == "search" else method(robot))
    methods: list[Plan | Elim] = [first]
    if isinstance(first, Plan) and _only is None:
        with contextlib.suppress(KinematicsError):  # else the search alone
            methods.append(arrangement(robot))
    size = methods[0].size
    T = targets(robot, bTt, NUMBER)
    n = T.shape[0]
    q_out = np.zeros((n, CONFIGS, 6))
    w_out = np.full((n, CONFIGS), int(Warn.UNREACH), dtype=np.int64)
    if n == 0:
        return q_out, w_out
    good = np.all(np.isfinite(T.reshape(n, 16)), axis=1)
    Tg = np.where(good[:, None, None], T, np.eye(4))
    found = [_candidates(m, Tg) if isinstance(m, Plan) else candidates(m, Tg)
             for m in methods]
    keep = [good[i] for _, i in found]
    qc = [_newton(robot, q[k], T[i[k]], size) for (q, i), k in zip(found, keep, strict=True)]
    idx = [i[k] for (_, i), k in zip(found, keep, strict=True)]
    rank = [np.full(i.size, 2 * k) for k, i in enumerate(idx)]
    judged = [_judge(robot, size, T, q, i) for q, i in zip(qc, idx, strict=True)]
    # the first method found nothing (it degenerated): Newton from fixed starts, ranked 1
    empty = good.copy()
    empty[idx[0][judged[0][0]]] = False
    if empty.any():
        ti = np.repeat(np.nonzero(empty)[0], FALLBACK_STARTS)
        starts = np.random.default_rng(16).uniform(-np.pi, np.pi, (FALLBACK_STARTS, 6))
        qc.append(_newton(robot, np.tile(starts, (int(empty.sum()), 1)), T[ti], size,
                          steps=4 * NEWTON_STEPS))
        idx.append(ti)
        rank.append(np.ones(ti.size, dtype=np.int64))
        judged.append(_judge(robot, size, T, qc[-1], ti))
    return _answers(robot, size, T, np.concatenate(qc), np.concatenate(idx), q_out, w_out,
                    np.concatenate(rank),
                    tuple(np.concatenate(part) for part in zip(*judged, strict=True)))


inverse, inverse_batch = single_and_batch(solve)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=CONFIGS,
             inverse_batch=inverse_batch, labels=CONFIG_LABELS, profile=PROFILE)
