"""Solver 16's plan of a robot (private to :mod:`.general6r`): which two consecutive axes
meet, where the loop is cut and which closed-form subproblem the 1-D search feeds, read
from the joint axes at q = 0; and the vector helpers of the subproblems. Units: mm, rad;
vectors batched over leading axes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..robot import Robot
from ._common import line_meet

__all__ = ["GEOM_TOL", "NUMBER", "Plan", "applies", "plan", "poe"]

#: The solver this plans for (its messages name it).
NUMBER = 16

Array = NDArray[np.float64]

#: Family checks: sines of angles between axes, distances as a fraction of the size.
GEOM_TOL = 1e-9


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


def poe(robot: Robot) -> tuple[Array, Array, Array, float]:
    """The arm as a product of exponentials, read from its forward kinematics at q = 0:
    axis directions w (6, 3) (turning with +q), a point on each axis p (6, 3) [mm], the
    TIP at q = 0 M (4, 4) [mm] and the length scale size [mm]."""
    q0 = np.zeros(robot.dofs)
    M = robot.forward(q0)
    J = robot.jacobian(q0)
    w = J[3:].T.copy()
    w /= np.linalg.norm(w, axis=1)[:, None]
    # v_i = w_i x (o_tip - p_i)  ->  a point on axis i: o_tip + w_i x v_i
    p = M[:3, 3] + np.cross(w, J[:3].T)
    size = float(max(1.0, np.abs(p - p[0]).max() + np.linalg.norm(M[:3, 3] - p[0])))
    return w, p, M, size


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


def _plan(robot: Robot) -> Plan:
    if robot.kinematics == "plugin":
        raise _refuse(robot, "its forward kinematics comes from a plugin")
    if robot.dofs != 6:
        raise _refuse(robot, f"it has {robot.dofs} axes, not 6")
    if not np.all(robot.rotary):
        raise _refuse(robot, "not every axis is rotary")
    w, p, M, size = poe(robot)
    tol = GEOM_TOL * size
    gaps = []
    best: tuple[float, Plan] | None = None
    for k in range(5):
        s, d = _line_gap(w[k], p[k], w[k + 1], p[k + 1])
        gaps.append(f"{k + 1}-{k + 2}: {d:.3g} mm" if s >= GEOM_TOL else
                    f"{k + 1}-{k + 2}: parallel")
        if s < GEOM_TOL or d > tol:
            continue
        O = line_meet(p[k], w[k], p[k + 1], w[k + 1])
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
                    kind, Q = "meet", line_meet(p[ia], w[ia], p[ib], w[ib])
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


def _dangle(a: Array, b: Array) -> Array:
    """|a - b| of angles, modulo 2 pi [rad]."""
    d = np.mod(a - b, 2.0 * np.pi)
    return np.minimum(d, 2.0 * np.pi - d)


def _sp1(w: Array, u: Array, v: Array) -> Array:
    """The turn about w that takes u's direction across w to v's."""
    return np.arctan2(_dot(w, np.cross(u, v)), _dot(u, v) - _dot(w, u) * _dot(w, v))


def _pick(w: Array) -> Array:
    """A direction not parallel to unit w (..., 3)."""
    return np.where(np.abs(w[..., :1]) < 0.9, np.array([1.0, 0.0, 0.0]),
                    np.array([0.0, 1.0, 0.0]))
