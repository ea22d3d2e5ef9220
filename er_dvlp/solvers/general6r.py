"""Built-in 16 - General 6R, all solutions: every configuration (up to 16) of a 6R arm
with two consecutive axes that meet, by subproblems and a 1-D search.

The family: six rotary axes, two consecutive ones (k, k+1) meeting in one point O, and,
among the three axes that follow k+1 round the closed loop (see below), two consecutive
ones that meet or are parallel; no other condition on lengths, twists or offsets. The
FANUC CRX and ABB GoFa CRB 15000 (axes 1 and 2 meet, 2 || 3, and more), the UR family and
arms with a shoulder or elbow offset are in it. A robot outside it is refused with a
KinematicsError saying which condition fails and by how much (:func:`applies`).

The method (IK-Geo's subproblem decomposition, Elias and Wen 2022, written anew for this
package in numpy, batch-first), per target T:

1. the arm as a product of exponentials from its forward kinematics at q = 0:
   ``T = E1(q1) .. E6(q6) M``, ``Ei`` the turn about axis i (direction w_i, point p_i);
2. the loop ``E1 .. E6 = G = T M^-1`` is opened just before the meeting pair (k, k+1):
   ``Ek .. E6 E'1 .. E'(k-1) = G`` (the axes after the cut moved by ``G^-1``); call the
   loop's axes 1..6 from here on, axes 1 and 2 meeting in O;
3. ``E1 E2`` keeps O in place, so ``E3 E4 E5 E6 u = O`` with ``u = G^-1 O``: three
   equations in four angles. The search angle (loop axis 6, or 3) is sampled on
   :data:`SAMPLES` points of [-pi, pi); for each sample the other three follow in closed
   form (a circle equation ``A cos + B sin = C`` for the axis that moves first, then the
   two-axis subproblem of the meeting or parallel pair): four branches;
4. what is left, ``R_H = E1 E2`` (a turn about O), must be a turn about axis 1 times one
   about axis 2: ``w1 . R_H w2 = w1 . w2``. Its roots along each branch (sign changes,
   refined by regula falsi, and folds where two branches end) are the solutions; q1 and
   q2 follow by the one-axis subproblem;
5. every candidate is finished by Newton on the full 6-D error of the robot's own
   forward kinematics, deduplicated (1e-6 rad), and called OK only when its forward
   kinematics meets the target to :data:`OK_POS` mm and :data:`OK_ROT` rad.

Warnings: Unreach > SWE Exceed > Singular > OK. An answer is Singular where two
solutions merge: where the arm's Jacobian there (positions divided by the robot's size)
has a smallest singular value below :data:`SINGULAR_TOL` (a double root of step 4); it is
then on target to :data:`REACH_TOL` mm. Joint values lie in [-pi, pi), or on the +-360 deg
alternative inside the travel range; an answer outside the range is SWE Exceed. The
configurations are the solutions found, sorted by their joint values (q1 first); the
slots after the last are Unreach (all zero joints). A target with none is Unreach in all.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..hookspecs import ALL_SOLUTIONS, SolverProfile, hookimpl
from ..robot import Robot
from ..warnings import Warn
from ._common import REACH_TOL, single_and_batch, targets

__all__ = [
    "CONFIGS",
    "CONFIG_LABELS",
    "NAME",
    "NUMBER",
    "PROFILE",
    "Plan",
    "applies",
    "plan",
    "solve",
]

NUMBER = 16
NAME = "General 6R, all solutions"
CONFIGS = 16
CONFIG_LABELS = tuple(f"solution {i + 1}" for i in range(CONFIGS))
#: The kit's profile: every solution from the target alone, sorted, no labels.
PROFILE = SolverProfile(ALL_SOLUTIONS)

Array = NDArray[np.float64]

#: Samples of the search angle on [-pi, pi).
SAMPLES = 256
#: Family checks: sines of angles between axes, distances as a fraction of the size.
GEOM_TOL = 1e-9
#: An OK answer's forward kinematics meets its target to this [mm] and [rad].
OK_POS, OK_ROT = 1e-9, 1e-12
#: Smallest singular value of the scaled Jacobian below which an answer is Singular.
SINGULAR_TOL = 1e-6
#: Two answers closer than this in every joint [rad] are one.
SAME_TOL = 1e-6
#: Newton iterations on a candidate.
NEWTON_STEPS = 12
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
_RANGE_EPS = 1e-9  # as er_dvlp._kernels._scalar.RANGE_EPS


@dataclass(frozen=True)
class Plan:
    """How solver 16 takes one robot: the arm as exponentials at q = 0 and the cut."""

    w: Array        # (6, 3) axis directions, base frame at q = 0 (turning with +q)
    p: Array        # (6, 3) a point on each axis [mm]
    M: Array        # (4, 4) TIP at q = 0
    size: float     # length scale [mm]
    k: int          # the meeting pair is (k, k+1), 0-based: the loop starts at axis k
    O: Array        # the point where axes k and k+1 meet [mm]
    search: int     # loop position searched: 5 (the last) or 2
    inner: tuple[int, int, int]  # loop positions (a, b, c) of the closed-form subproblem
    reverse: bool   # the subproblem runs the axes backwards (angles negated)
    kind: str       # "meet" or "parallel": how axes a and b lie
    Q: Array        # where a and b meet (kind "meet"), or their direction ("parallel")
    order: tuple[int, ...]  # loop position j -> axis index (k + j) % 6


def applies(robot: Robot) -> str | None:
    """None if solver 16 takes ``robot``, otherwise the reason (with how far off)."""
    try:
        plan(robot)
    except KinematicsError as exc:
        return str(getattr(exc, "why", exc))
    return None


def plan(robot: Robot) -> Plan:
    """The robot's plan (cached on the robot), or a KinematicsError saying why not."""
    return robot.cached("general6r-plan", lambda: _plan(robot))  # type: ignore[no-any-return]


def _refuse(robot: Robot, why: str) -> KinematicsError:
    exc = KinematicsError(
        f"{robot.name}: solver {NUMBER} does not apply ({why}); it needs six rotary axes, "
        "two consecutive ones meeting, and two consecutive ones meeting or parallel among "
        "the next three: use 14 (numerical) or a plugin")
    exc.why = why  # type: ignore[attr-defined]
    return exc


def _line_gap(w1: Array, p1: Array, w2: Array, p2: Array) -> tuple[float, float]:
    """(sin of the angle, distance [mm]) between two lines."""
    c = np.cross(w1, w2)
    s = float(np.linalg.norm(c))
    d = p2 - p1
    if s < GEOM_TOL:
        return s, float(np.linalg.norm(d - (d @ w1) * w1))
    return s, abs(float(d @ c)) / s


def _meet(w1: Array, p1: Array, w2: Array, p2: Array) -> Array:
    """The point where two meeting lines meet (midpoint of the closest points)."""
    c = np.cross(w1, w2)
    cc = c @ c
    d = p2 - p1
    t1 = np.cross(d, w2) @ c / cc
    t2 = np.cross(d, w1) @ c / cc
    return 0.5 * ((p1 + t1 * w1) + (p2 + t2 * w2))


def _plan(robot: Robot) -> Plan:
    if robot.kinematics == "plugin":
        raise _refuse(robot, "its forward kinematics comes from a plugin")
    if robot.dofs != 6:
        raise _refuse(robot, f"it has {robot.dofs} axes, not 6")
    if not np.all(robot.rotary):
        raise _refuse(robot, "not every axis is rotary")
    q0 = np.zeros(6)
    M = robot.forward(q0)
    J = robot.jacobian(q0)
    w = J[3:].T.copy()
    w /= np.linalg.norm(w, axis=1)[:, None]
    # v_i = w_i x (o_tip - p_i)  ->  a point on axis i: o_tip + w_i x v_i
    p = M[:3, 3] + np.cross(w, J[:3].T)
    size = float(max(1.0, np.abs(p - p[0]).max() + np.linalg.norm(M[:3, 3] - p[0])))
    tol = GEOM_TOL * size
    gaps = []
    best: tuple[float, Plan] | None = None
    for k in range(5):
        s, d = _line_gap(w[k], p[k], w[k + 1], p[k + 1])
        gaps.append(f"{k + 1}-{k + 2}: {d:.3g} mm" if s >= GEOM_TOL else
                    f"{k + 1}-{k + 2}: parallel")
        if s < GEOM_TOL or d > tol:
            continue
        O = _meet(w[k], p[k], w[k + 1], p[k + 1])
        order = tuple((k + j) % 6 for j in range(6))
        for search, inner_fwd in ((5, (2, 3, 4)), (2, (3, 4, 5))):
            for reverse in (False, True):
                a, b, c = inner_fwd[::-1] if reverse else inner_fwd
                ia, ib, ic = order[a], order[b], order[c]
                lo = min(order[j] for j in inner_fwd)
                if max(order[j] for j in inner_fwd) - lo != 2:
                    continue  # the three straddle the cut: their geometry hangs on T
                sab, dab = _line_gap(w[ia], p[ia], w[ib], p[ib])
                if sab < GEOM_TOL:
                    kind, Q = "parallel", w[ia].copy()
                    quality = float(np.linalg.norm(np.cross(w[ic], w[ia])))
                elif dab <= tol:
                    kind, Q = "meet", _meet(w[ia], p[ia], w[ib], p[ib])
                    quality = float(np.linalg.norm(np.cross(p[ic] - Q, w[ic]))) / size
                else:
                    continue
                quality = min(quality, s)
                if quality > 1e-6 and (best is None or quality > best[0] + 1e-9):
                    best = (quality, Plan(w, p, M, size, k, O, search, (a, b, c),
                                          reverse, kind, Q, order))
    if best is None:
        if not any("mm" in g and float(g.split(": ")[1].split()[0]) <= tol for g in gaps):
            raise _refuse(robot, "no two consecutive axes meet (closest: "
                          + ", ".join(gaps) + ")")
        raise _refuse(robot, "no two consecutive axes meet or are parallel among the three "
                      "after a meeting pair")
    return best[1]


# --- vector helpers, batch-first on (..., 3) ----------------------------------------------

def _dot(a: Array, b: Array) -> Array:
    return np.einsum("...i,...i->...", a, b)


def _rot(w: Array, t: Array, v: Array) -> Array:
    """Rodrigues: v turned by angle t about unit w."""
    c, s = np.cos(t)[..., None], np.sin(t)[..., None]
    return v * c + np.cross(w, v) * s + w * (_dot(w, v)[..., None] * (1.0 - c))


def _turn(w: Array, p: Array, t: Array, x: Array) -> Array:
    """Point x turned by t about the axis (w, p)."""
    return p + _rot(w, t, x - p)


def _rotm(w: Array, t: Array) -> Array:
    """Rotation matrices (..., 3, 3) about unit w by t."""
    c, s = np.cos(t)[..., None, None], np.sin(t)[..., None, None]
    K = np.zeros((*np.broadcast_shapes(w.shape, (*t.shape, 3)), 3))
    w = np.broadcast_to(w, K.shape[:-1])
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def _trig(a: Array, w: Array, z: Array) -> tuple[Array, Array, Array]:
    """``a . rot(w, t) z = A cos t + B sin t + C``: (A, B, C)."""
    C = _dot(a, w) * _dot(w, z)
    return _dot(a, z) - C, _dot(z, np.cross(a, w)), C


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


def _dangle(a: Array, b: Array) -> Array:
    """|a - b| of angles, modulo 2 pi [rad]."""
    d = np.mod(a - b, 2.0 * np.pi)
    return np.minimum(d, 2.0 * np.pi - d)


def _sp1(w: Array, u: Array, v: Array) -> Array:
    """The turn about w that takes u's direction across w to v's."""
    return np.arctan2(_dot(w, np.cross(u, v)), _dot(u, v) - _dot(w, u) * _dot(w, v))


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


def _pick(w: Array) -> Array:
    """A direction not parallel to unit w (..., 3)."""
    return np.where(np.abs(w[..., :1]) < 0.9, np.array([1.0, 0.0, 0.0]),
                    np.array([0.0, 1.0, 0.0]))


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


def _error(robot: Robot, q: Array, T: Array, size: float) -> tuple[Array, Array, Array]:
    """6-D error (M, 6) (mm / size, rad), |position error| [mm], |rotation error| [rad]."""
    F = robot.forward(q)
    dp = T[:, :3, 3] - F[:, :3, 3]
    E = T[:, :3, :3] @ np.swapaxes(F[:, :3, :3], 1, 2)
    om = 0.5 * np.stack([E[:, 2, 1] - E[:, 1, 2], E[:, 0, 2] - E[:, 2, 0],
                         E[:, 1, 0] - E[:, 0, 1]], axis=1)
    tr = np.clip((np.trace(E, axis1=1, axis2=2) - 1.0) * 0.5, -1.0, 1.0)
    sn = np.linalg.norm(om, axis=1)
    ang = np.arctan2(sn, tr)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(sn > 1e-300, ang / sn, 1.0)
    om = om * scale[:, None]
    return (np.concatenate([dp / size, om], axis=1), np.linalg.norm(dp, axis=1), ang)


def _newton(robot: Robot, q: Array, T: Array, size: float, steps: int = NEWTON_STEPS
            ) -> Array:
    """Newton (pseudo-inverse) on the 6-D error from q (M, 6) toward targets T (M, 4, 4);
    a step is at most 0.5 rad per joint (fall-back starts from afar)."""
    q = q.copy()
    act = np.arange(q.shape[0])
    for _ in range(steps):
        e, dp, da = _error(robot, q[act], T[act], size)
        live = ~((dp <= 0.1 * OK_POS) & (da <= 0.1 * OK_ROT)) & np.isfinite(dp)
        act, e = act[live], e[live]
        if act.size == 0:
            break
        J = robot.jacobian(q[act])
        J[:, :3] /= size
        Jt = np.swapaxes(J, 1, 2)
        # damped normal equations: the step of the pseudo-inverse where J is regular
        A = Jt @ J + 1e-14 * np.eye(6)
        step = np.linalg.solve(A, np.einsum("nij,nj->ni", Jt, e)[..., None])[..., 0]
        big = np.abs(step).max(axis=1, keepdims=True)
        step = np.where(big > 0.5, step * (0.5 / np.maximum(big, 1e-300)), step)
        q[act] += step
    return q


def _range(robot: Robot, q: Array) -> tuple[Array, Array]:
    """Joint values wrapped into [-pi, pi), or the +-360 alternative inside the travel
    range (er_dvlp._kernels._scalar.range1): (values, inside)."""
    v = q - 2.0 * np.pi * np.floor((q + np.pi) / (2.0 * np.pi))
    lo, hi = robot.lower, robot.upper
    inside = (v >= lo - _RANGE_EPS) & (v <= hi + _RANGE_EPS)
    fin = np.isfinite(lo)
    with np.errstate(invalid="ignore"):
        alt = np.where(fin, lo + np.mod(v - lo, 2.0 * np.pi), v)
        alt = np.where(fin & (alt - 2.0 * np.pi >= lo - _RANGE_EPS), alt - 2.0 * np.pi, alt)
        ok_alt = fin & (alt <= hi + _RANGE_EPS)
    use = ~inside & ok_alt
    return np.where(use, alt, v), np.all(inside | use, axis=-1)


def solve(robot: Robot, bTt: Array) -> tuple[Array, NDArray[np.int64]]:
    """All solutions of N targets: ``bTt (N, 4, 4)`` (base -> TIP, mm) -> ``q (N, 16, 6)``
    joint values [rad] and ``warnings (N, 16)`` (see the module). One target is a batch
    of one; the answers of a target do not depend on the rest of the batch."""
    pl = plan(robot)
    T = targets(robot, bTt, NUMBER)
    n = T.shape[0]
    q_out = np.zeros((n, CONFIGS, 6))
    w_out = np.full((n, CONFIGS), int(Warn.UNREACH), dtype=np.int64)
    if n == 0:
        return q_out, w_out
    good = np.all(np.isfinite(T.reshape(n, 16)), axis=1)
    qc, idx = _candidates(pl, np.where(good[:, None, None], T, np.eye(4)))
    keep = good[idx]
    qc, idx = qc[keep], idx[keep]
    qc = _newton(robot, qc, T[idx], pl.size)
    q_out, w_out = _answers(robot, pl, T, qc, idx, q_out, w_out)
    empty = good & np.all(w_out == int(Warn.UNREACH), axis=1)
    if empty.any():  # the search degenerated: Newton from fixed starts
        ti = np.repeat(np.nonzero(empty)[0], FALLBACK_STARTS)
        starts = np.random.default_rng(16).uniform(-np.pi, np.pi, (FALLBACK_STARTS, 6))
        qf = np.tile(starts, (int(empty.sum()), 1))
        qf = _newton(robot, qf, T[ti], pl.size, steps=4 * NEWTON_STEPS)
        q_out, w_out = _answers(robot, pl, T, qf, ti, q_out, w_out)
    return q_out, w_out


def _answers(robot: Robot, pl: Plan, T: Array, qc: Array, idx: Array, q_out: Array,
             w_out: NDArray[np.int64]) -> tuple[Array, NDArray[np.int64]]:
    """Finished candidates qc of targets idx into the answer arrays: the ones on target,
    deduplicated, ranged, sorted, with their warnings."""
    if idx.size == 0:
        return q_out, w_out
    _e, dp, da = _error(robot, qc, T[idx], pl.size)
    J = robot.jacobian(qc)
    J[:, :3] /= pl.size
    smin = np.linalg.svd(J, compute_uv=False)[:, -1]
    fine = np.isfinite(dp) & np.isfinite(da)
    on = fine & (dp <= OK_POS) & (da <= OK_ROT)
    near = fine & (dp <= REACH_TOL) & (da <= REACH_TOL / pl.size)
    singular = smin < SINGULAR_TOL
    use = on | (near & singular)
    qc, idx, dp, singular = qc[use], idx[use], dp[use], singular[use] | ~on[use]
    if idx.size == 0:
        return q_out, w_out
    qv, inside = _range(robot, qc)
    # per target: unique answers (the closest to its target first), sorted by joints
    order = np.lexsort((dp, idx))
    starts = np.searchsorted(idx[order], np.unique(idx))
    ends = np.append(starts[1:], order.size)
    for a, b in zip(starts, ends, strict=True):
        rows = order[a:b]
        i = int(idx[rows[0]])
        chosen: list[int] = []
        for r in rows:  # greedy, at most CONFIGS kept (a continuum of solutions: 16)
            if not chosen or _dangle(qc[chosen], qc[r]).max(axis=-1).min() > SAME_TOL:
                chosen.append(int(r))
                if len(chosen) == CONFIGS:
                    break
        chosen.sort(key=lambda r: tuple(qv[r]))
        for slot, r in enumerate(chosen):
            q_out[i, slot] = qv[r]
            w_out[i, slot] = int(Warn.SWE_EXCEED if not inside[r] else
                                 Warn.SINGULAR if singular[r] else Warn.OK)
    return q_out, w_out


inverse, inverse_batch = single_and_batch(solve)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=CONFIGS,
             inverse_batch=inverse_batch, labels=CONFIG_LABELS, profile=PROFILE)
