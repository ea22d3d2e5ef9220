"""Solver 16's elimination (private to :mod:`.general6r`): every solution of ANY 6R arm
by the Raghavan-Roth / Manocha-Canny elimination, numpy, batch-first.

Per target T (the arm in product-of-exponentials form, lengths divided by its size):

1. the loop ``E0 .. E5 = G`` (``G = T M^-1``, or ``G^-1`` with the chain reversed and
   the angles negated, opened at one of six places: the axes after the cut moved by
   ``G^-1``; :func:`arrangement` picks one per robot);
2. a point p and the direction l of loop axis 5 are fixed by E5, so
   ``E2 E3 E4 (p, l) = E1^-1 E0^-1 G (p, l)``; in a frame with its origin on axis 2 and z
   along it ``E2 = Rz(t2)``. The 14 Raghavan-Roth quantities of (p, l) -- p, l, p x l,
   (p.p) l - 2 (p.l) p, p.p, p.l -- give ``Rz(t2) U x34 = V x01``, with ``x34`` the 9
   monomials ``[s3s4, s3c4, c3s4, c3c4, s3, c3, s4, c4, 1]`` (``x01`` alike). U and V
   (14 x 9) come from the 3 x 3 angle grid :data:`GRID` and the inverse of its monomial
   matrix (:func:`_fit`: the quantities are bilinear, a test checks it at random angles);
3. the 6 left null vectors of V's first 8 columns remove ``x01``: 6 equations in
   ``x34`` affine in (c2, s2); half angles ``x = tan((t - delta) / 2)`` with the fixed
   offsets :data:`OFFSETS`, and the same 6 times x3: ``Sigma(x2) m = 0``, 12 x 12,
   quadratic in x2, ``m = [x3^i x4^j]`` (i <= 3, j <= 2);
4. ``det Sigma = 0`` as a 24 x 24 companion eigenproblem (batched ``np.linalg.eig``);
   the nearly real roots give t2; t3, t4 from Sigma's null vector there; t0, t1 from
   ``V x01 = Rz(t2) U x34`` (least squares); t5 from the rest of the loop.

The candidates are finished by :func:`._g6_finish._newton` and judged by ``_answers``
(never OK off target). Units: mm, rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..robot import Robot
from ._g6_plan import NUMBER, Plan, _dot, _rot, _rotm, _turn, plan, poe

__all__ = ["GRID", "OFFSETS", "Elim", "applies", "arrangement", "bilinear", "candidates",
           "method", "sigma"]

Array = NDArray[np.float64]

#: The angle grid [rad] the bilinear coefficients are read on (each of two angles).
GRID = 2.0 * np.pi * np.arange(3) / 3.0
#: Fixed offsets [rad] of the half-angle substitutions of loop angles 2, 3, 4 (so that
#: no solution sits at x = infinity by accident).
OFFSETS = (0.7138, -1.3297, 2.4163)
#: A root x2 is taken when ``|Im x2| / (1 + |x2|^2)`` is below this (nearly real).
IMAG_TOL = 0.05
#: Sigma's null space is taken as 2-D where its second smallest singular value is below
#: this share of its largest (two solutions sharing loop angle 2).
NULL_TOL = 1e-6
#: Poses per arrangement when one is chosen for a robot.
TRIAL_POSES = 12
#: An arrangement is usable when its candidates meet the trial poses this often.
USABLE = 0.75


@dataclass(frozen=True)
class Elim:
    """How the elimination takes one robot: its exponentials and the loop's arrangement."""

    w: Array       # (6, 3) axis directions at q = 0
    p: Array       # (6, 3) a point on each axis [mm]
    M: Array       # (4, 4) TIP at q = 0 [mm]
    size: float    # length scale [mm]
    sign: float    # +1: the chain as it is; -1: reversed (angles negated, G -> G^-1)
    cut: int       # the loop starts at chain position ``cut``
    quality: float  # share of trial poses met (1.0: all)


def _monomials(a: Array, b: Array) -> Array:
    """``[sa sb, sa cb, ca sb, ca cb, sa, ca, sb, cb, 1]`` (..., 9) of angles a, b."""
    sa, ca, sb, cb = np.sin(a), np.cos(a), np.sin(b), np.cos(b)
    one = np.ones_like(sa * sb)
    return np.stack(np.broadcast_arrays(sa * sb, sa * cb, ca * sb, ca * cb, sa, ca, sb,
                                        cb, one), axis=-1)


#: Index pairs of the monomials into ([s, c, 1] of the first angle, of the second).
_PAIRS = ((0, 0), (0, 1), (1, 0), (1, 1), (0, 2), (1, 2), (2, 0), (2, 1), (2, 2))
_G0, _G1 = np.meshgrid(GRID, GRID, indexing="ij")
_GA, _GB = _G0.ravel(), _G1.ravel()
_GRID_INV = np.linalg.inv(_monomials(_GA, _GB))  # (9, 9): rows grid points


def _rr(x: Array, l: Array) -> Array:
    """The 14 Raghavan-Roth quantities (..., 14) of a point x and a direction l: four
    vectors (x, l, x cross l, (x.x) l - 2 (x.l) x) then x.x, x.l."""
    xx, xl = _dot(x, x), _dot(x, l)
    return np.concatenate([x, l, np.cross(x, l), xx[..., None] * l
                           - 2.0 * xl[..., None] * x, xx[..., None], xl[..., None]],
                          axis=-1)


def _fit(values: Array) -> Array:
    """Coefficients (..., 14, 9) of quantities read on the grid ``values (..., 9, 14)``."""
    return np.einsum("...gq,mg->...qm", values, _GRID_INV)


def _loop(el: Elim, T: Array) -> tuple[Array, Array, Array, NDArray[np.int64]]:
    """The loop per target: axes W (N, 6, 3), points P (N, 6, 3) (size units) and G
    (N, 4, 4), and the chain's axis index of each loop position (6,)."""
    M = el.M.copy()
    M[:3, 3] /= el.size
    Ts = T.copy()
    Ts[:, :3, 3] /= el.size
    G = Ts @ np.linalg.inv(M)
    chain = np.arange(6)
    if el.sign < 0:
        chain, G = chain[::-1], np.linalg.inv(G)
    R, t = G[:, :3, :3], G[:, :3, 3]
    n = T.shape[0]
    W, P = np.zeros((n, 6, 3)), np.zeros((n, 6, 3))
    axis = np.zeros(6, dtype=np.int64)
    for j in range(6):
        c = (el.cut + j) % 6
        i = int(chain[c])
        axis[j] = i
        w, p = el.w[i], el.p[i] / el.size
        if c < el.cut:  # after the cut: moved by G^-1
            W[:, j] = w @ R
            P[:, j] = np.einsum("nji,nj->ni", R, p - t)
        else:
            W[:, j], P[:, j] = w, p
    return W, P, G, axis


def _frame(W: Array, P: Array) -> tuple[Array, Array]:
    """Rotation (N, 3, 3) with z along loop axis 2 and its origin (N, 3) on it."""
    z = W[:, 2]
    e = np.where(np.abs(z[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    x = np.cross(e, z)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    return np.stack([x, np.cross(z, x), z], axis=-1), P[:, 2]


def bilinear(W: Array, P: Array, G: Array) -> tuple[Array, Array]:
    """(U, V) (N, 14, 9): ``Rz(t2) U x34(t3, t4) = V x01(t0, t1)`` in loop axis 2's frame."""
    R, o = _frame(W, P)
    Rt = np.swapaxes(R, 1, 2)[:, None]
    p, l = P[:, None, 5], W[:, None, 5]
    a, b = _GA[None, :], _GB[None, :]
    # left: E3(a) E4(b) (p, l)
    xp = _turn(W[:, None, 3], P[:, None, 3], a, _turn(W[:, None, 4], P[:, None, 4], b, p))
    xl = _rot(W[:, None, 3], a, _rot(W[:, None, 4], b, l + 0 * xp))
    U = _fit(_rr(np.einsum("ngij,ngj->ngi", Rt, xp - o[:, None]),
                 np.einsum("ngij,ngj->ngi", Rt, xl)))
    # right: E1(b)^-1 E0(a)^-1 G (p, l)
    gp = np.einsum("nij,nj->ni", G[:, :3, :3], P[:, 5]) + G[:, :3, 3]
    gl = np.einsum("nij,nj->ni", G[:, :3, :3], W[:, 5])
    yp = _turn(W[:, None, 1], P[:, None, 1], -b, _turn(W[:, None, 0], P[:, None, 0], -a,
                                                       gp[:, None] + 0 * a[..., None]))
    yl = _rot(W[:, None, 1], -b, _rot(W[:, None, 0], -a, gl[:, None] + 0 * yp))
    V = _fit(_rr(np.einsum("ngij,ngj->ngi", Rt, yp - o[:, None]),
                 np.einsum("ngij,ngj->ngi", Rt, yl)))
    return U, V


def _spin(U: Array, V: Array) -> tuple[Array, Array, Array]:
    """``Rz(t2) U - v0 e9^T = P0 + c2 Pc + s2 Ps`` (each (N, 14, 9))."""
    P0, Pc, Ps = U.copy(), np.zeros_like(U), np.zeros_like(U)
    for k in range(4):  # the four vectors: x, y rows turn, z rows stay
        x, y = 3 * k, 3 * k + 1
        P0[:, x], P0[:, y] = 0.0, 0.0
        Pc[:, x], Pc[:, y] = U[:, x], U[:, y]
        Ps[:, x], Ps[:, y] = -U[:, y], U[:, x]
    P0[:, :, 8] -= V[:, :, 8]
    return P0, Pc, Ps


def _half(delta: float) -> Array:
    """(3, 3): rows s, c, 1 of an angle ``delta + 2 atan x`` times (1 + x^2) as
    coefficients of 1, x, x^2."""
    s, c = np.sin(delta), np.cos(delta)
    return np.array([[s, 2.0 * c, -s], [c, -2.0 * s, -c], [1.0, 0.0, 1.0]])


_H3, _H4 = _half(OFFSETS[1]), _half(OFFSETS[2])
#: (9, 9): the monomials x34 times (1 + x3^2)(1 + x4^2) as x3^i x4^j (column 3 i + j).
_K = np.array([np.outer(_H3[a], _H4[b]).ravel() for a, b in _PAIRS])
_H2 = _half(OFFSETS[0])


def sigma(U: Array, V: Array) -> tuple[Array, Array, Array, Array, Array]:
    """``Sigma(x2) = S0 + S1 x2 + S2 x2^2`` (each (N, 12, 12)), the left null vectors
    of V's first 8 columns (N, 6, 14) and the smallest / largest singular value of those
    columns (N,) (their rank must be 8)."""
    Uq, sv, _ = np.linalg.svd(V[:, :, :8], full_matrices=True)
    Nl = np.swapaxes(Uq[:, :, 8:], 1, 2)
    P0, Pc, Ps = _spin(U, V)
    B0, Bc, Bs = (Nl @ X @ _K for X in (P0, Pc, Ps))
    out = []
    for k in range(3):
        S = B0 * _H2[2, k] + Bs * _H2[0, k] + Bc * _H2[1, k]
        Z = np.zeros((S.shape[0], 12, 12))
        Z[:, :6, :9], Z[:, 6:, 3:] = S, S
        out.append(Z)
    return out[0], out[1], out[2], Nl, sv[:, 7] / np.maximum(sv[:, 0], 1e-300)


def _roots(S0: Array, S1: Array, S2: Array) -> Array:
    """The 24 roots x2 (N, 24) of ``det(S0 + S1 x + S2 x^2)`` (complex; the companion
    of the better conditioned end, x or 1 / x)."""
    n = S0.shape[0]
    flip = np.linalg.cond(S2) > np.linalg.cond(S0)
    A, B, C = np.where(flip[:, None, None], S2, S0), S1, np.where(flip[:, None, None], S0, S2)
    Ci = np.linalg.pinv(C)
    comp = np.zeros((n, 24, 24))
    comp[:, :12, 12:] = np.eye(12)
    comp[:, 12:, :12] = -Ci @ A
    comp[:, 12:, 12:] = -Ci @ B
    lam = np.linalg.eigvals(comp)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(flip[:, None], 1.0 / lam, lam)


def _exp(w: Array, p: Array, t: Array) -> Array:
    """The turns (..., 4, 4) by t about the axes (w, p)."""
    R = _rotm(w, t)
    E = np.zeros((*R.shape[:-2], 4, 4))
    E[..., :3, :3] = R
    E[..., :3, 3] = p - np.einsum("...ij,...j->...i", R, p)
    E[..., 3, 3] = 1.0
    return E


def _solve(el: Elim, T: Array) -> tuple[Array, Array]:
    """Candidate joint vectors (M, 6) [rad] and their target index (M,)."""
    W, P, G, axis = _loop(el, T)
    U, V = bilinear(W, P, G)
    S0, S1, S2, _, _ = sigma(U, V)
    x = _roots(S0, S1, S2)
    fin = np.isfinite(x)
    xs = np.where(fin, x, 0.0)
    real = fin & (np.abs(xs.imag) < IMAG_TOL * (1.0 + np.abs(xs) ** 2))
    ti, ri = np.nonzero(real)
    x2 = xs[ti, ri].real
    t2 = OFFSETS[0] + 2.0 * np.arctan(x2)
    Sig = S0[ti] + S1[ti] * x2[:, None, None] + S2[ti] * (x2 ** 2)[:, None, None]
    _, sv, vh = np.linalg.svd(Sig)
    # Sigma's null vector m = [x3^i x4^j] (at 3 i + j); where two solutions share x2
    # (a structured arm) the null space is 2-D: m = N c with x3 N_hi c = N_lo c (the
    # shift x3 between monomials), a 2 x 2 eigenproblem giving both
    two = sv[:, -2] < NULL_TOL * sv[:, 0]
    d = np.nonzero(two)[0]
    Nn = np.swapaxes(vh[d, -2:], 1, 2)  # (D, 12, 2)
    _, c = np.linalg.eig(np.linalg.pinv(Nn[:, :9]) @ Nn[:, 3:])
    m2 = np.einsum("dik,dkj->dji", Nn, c.real)  # (D, 2, 12)
    m = np.concatenate([vh[:, -1], m2[:, 0], m2[:, 1]])
    ti = np.concatenate([ti, ti[d], ti[d]])
    t2 = np.concatenate([t2, t2[d], t2[d]])
    lo, hi = m[:, :9], m[:, 3:]
    x3 = _dot(hi, lo) / np.maximum(_dot(lo, lo), 1e-300)
    up = m.reshape(-1, 4, 3)
    x4 = _dot(up[:, :, 1:].reshape(-1, 8), up[:, :, :2].reshape(-1, 8)) / np.maximum(
        _dot(up[:, :, :2].reshape(-1, 8), up[:, :, :2].reshape(-1, 8)), 1e-300)
    t3 = OFFSETS[1] + 2.0 * np.arctan(x3)
    t4 = OFFSETS[2] + 2.0 * np.arctan(x4)
    P0, Pc, Ps = _spin(U[ti], V[ti])
    rhs = (P0 + np.cos(t2)[:, None, None] * Pc + np.sin(t2)[:, None, None] * Ps) @ \
        _monomials(t3, t4)[..., None]
    x01 = (np.linalg.pinv(V[ti, :, :8]) @ rhs)[..., 0]
    t0 = np.arctan2(x01[:, 4], x01[:, 5])
    t1 = np.arctan2(x01[:, 6], x01[:, 7])
    th = np.stack([t0, t1, t2, t3, t4], axis=1)
    Wt, Pt = W[ti], P[ti]
    H = np.broadcast_to(np.eye(4), (ti.size, 4, 4))
    for j in range(5):
        H = H @ _exp(Wt[:, j], Pt[:, j], th[:, j])
    R5 = (np.linalg.inv(H) @ G[ti])[:, :3, :3]
    w5 = Wt[:, 5]
    e = np.cross(w5, np.where(np.abs(w5[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]),
                              np.array([0.0, 1.0, 0.0])))
    f = np.einsum("nij,nj->ni", R5, e)
    t5 = np.arctan2(_dot(w5, np.cross(e, f)), _dot(e, f))
    q = np.zeros((ti.size, 6))
    q[:, axis] = el.sign * np.concatenate([th, t5[:, None]], axis=1)
    return q, ti


def candidates(el: Elim, T: Array) -> tuple[Array, Array]:
    """Candidate joint vectors (M, 6) [rad] (before Newton) of targets T (N, 4, 4) [mm],
    and their target index (M,). Batch-first: no loop over targets."""
    if T.shape[0] == 0:
        return np.zeros((0, 6)), np.zeros(0, dtype=np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        q, ti = _solve(el, T)
    keep = np.all(np.isfinite(q), axis=1)
    return q[keep], ti[keep]


def _trial(robot: Robot, el: Elim) -> float:
    """Share of random poses whose joints the arrangement's candidates come within
    1e-4 rad of (before Newton)."""
    rng = np.random.default_rng(1616)
    Q = rng.uniform(-np.pi, np.pi, (TRIAL_POSES, 6))
    q, ti = candidates(el, robot.forward(Q))
    if ti.size == 0:
        return 0.0
    d = np.abs(np.angle(np.exp(1j * (q - Q[ti])))).max(axis=1)
    best = np.full(TRIAL_POSES, np.inf)
    np.minimum.at(best, ti, d)
    return float(np.mean(best < 1e-4))


def applies(robot: Robot) -> str | None:
    """None if solver 16 takes ``robot`` (by the search or by elimination), otherwise
    the reason."""
    try:
        method(robot)
    except KinematicsError as exc:
        return str(getattr(exc, "why", exc))
    return None


def method(robot: Robot) -> Plan | Elim:
    """The robot's 1-D search plan where it applies, else its elimination arrangement
    (a KinematicsError where neither does)."""
    try:
        return plan(robot)
    except KinematicsError:
        return arrangement(robot)  # refuses what is not six rotary axes itself


def arrangement(robot: Robot) -> Elim:
    """The robot's arrangement (cached): of the loop's 12 openings (six cuts, the chain
    either way) the first that meets every trial pose, else the best; a KinematicsError
    where none meets :data:`USABLE` of them or the robot is not six rotary axes."""
    return robot.cached("general6r-elim", lambda: _arrange(robot))  # type: ignore[no-any-return]


def _arrange(robot: Robot) -> Elim:
    def refuse(why: str) -> KinematicsError:
        exc = KinematicsError(f"{robot.name}: solver {NUMBER} does not apply ({why}); "
                              "use 14 (numerical) or a plugin")
        exc.why = why  # type: ignore[attr-defined]
        return exc

    if robot.kinematics == "plugin":
        raise refuse("its forward kinematics comes from a plugin")
    if robot.dofs != 6:
        raise refuse(f"it has {robot.dofs} axes, not 6")
    if not np.all(robot.rotary):
        raise refuse("not every axis is rotary")
    w, p, M, size = poe(robot)
    best: Elim | None = None
    for sign in (1.0, -1.0):
        for cut in range(6):
            el = Elim(w, p, M, size, sign, cut, 0.0)
            quality = _trial(robot, el)
            el = Elim(w, p, M, size, sign, cut, quality)
            if best is None or quality > best.quality:
                best = el
            if quality == 1.0:
                return el
    assert best is not None
    if best.quality < USABLE:
        raise refuse(f"the elimination meets {best.quality:.0%} of {TRIAL_POSES} trial "
                     "poses in its best arrangement")
    return best
