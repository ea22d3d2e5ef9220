"""Singular and special joint vectors of any arm the host can load.

Numerically: the smallest singular value of the scaled Jacobian is driven to zero by
Newton steps from random starts inside the ranges, then walked along the singular set
(a step in its tangent space, projected back). Special values: multiples of 90 deg,
the angles that stretch or fold two links (found from the link frames of the robot's
own description), and the range ends. Everything computed is cached per robot.

Units: rad and mm; arrays ``(n, dofs)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._box import sampling_box as _box
from ._tolerance import scaled_jacobian

__all__ = ["alignments", "axis_one", "numeric_singular", "on_axis_one", "special_values",
           "special_vectors"]

Array = NDArray[np.float64]


def _sigma(host: Any, Q: Array) -> tuple[Array, Array, Array]:
    """Smallest singular value (relative), its left and right vectors, per row of Q."""
    J = scaled_jacobian(host, Q)
    assert J is not None
    U, S, Vt = np.linalg.svd(J)
    rel = S[:, -1] / np.maximum(S[:, 0], 1e-300)
    return rel, U[:, :, S.shape[1] - 1], Vt[:, -1, :]


def _gradient(host: Any, Q: Array, u: Array, v: Array, h: float = 1e-6) -> Array:
    """d sigma_min / dq by central differences of J along each axis: u^T dJ v."""
    n, dofs = Q.shape
    g = np.empty((n, dofs))
    for i in range(dofs):
        e = np.zeros(dofs)
        e[i] = h
        Jp = scaled_jacobian(host, Q + e)
        Jm = scaled_jacobian(host, Q - e)
        assert Jp is not None and Jm is not None
        dJ = (Jp - Jm) / (2 * h)
        g[:, i] = np.einsum("nr,nrc,nc->n", u, dJ, v)
    return g


def _project(host: Any, Q: Array, iters: int = 30) -> tuple[Array, Array]:
    """Newton steps toward sigma_min = 0 (sigma_min ~ |linear| near the singular set)."""
    lo, hi = _box(host.robot)
    for _ in range(iters):
        rel, u, v = _sigma(host, Q)
        J = scaled_jacobian(host, Q)
        assert J is not None
        smax = np.linalg.svd(J, compute_uv=False)[:, 0]
        g = _gradient(host, Q, u, v) / smax[:, None]
        gg = np.maximum((g * g).sum(axis=1), 1e-300)
        step = -(rel / gg)[:, None] * g
        step = np.clip(step, -0.3, 0.3)
        Q = np.clip(Q + step, lo, hi)
        if float(rel.max()) < 1e-13:
            break
    rel, _, _ = _sigma(host, Q)
    return Q, rel


def numeric_singular(host: Any, n: int = 64, seed: int = 0, walk: int = 3) -> Array:
    """Joint vectors ``(m, dofs)`` where the robot's Jacobian loses rank (relative
    smallest singular value below 1e-9): Newton from ``n`` random starts, then ``walk``
    steps along the singular set from each point found. Cached per robot."""
    robot = host.robot
    if robot.kinematics == "plugin":
        return np.empty((0, robot.dofs))

    def build() -> Array:
        rng = np.random.default_rng(seed)
        lo, hi = _box(robot)
        Q, rel = _project(host, rng.uniform(lo, hi, (n, robot.dofs)))
        found = [Q[rel < 1e-9]]
        cur = found[0]
        for _ in range(walk):
            if not len(cur):
                break
            _, u, v = _sigma(host, cur)
            g = _gradient(host, cur, u, v)
            d = rng.normal(size=cur.shape)  # a random direction tangent to the set
            gg = np.maximum((g * g).sum(axis=1, keepdims=True), 1e-300)
            d -= (d * g).sum(axis=1, keepdims=True) / gg * g
            d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
            nxt, rel = _project(host, np.clip(cur + 0.2 * d, lo, hi), iters=15)
            cur = nxt[rel < 1e-9]
            found.append(cur)
        return np.concatenate(found) if found else np.empty((0, robot.dofs))

    return robot.cached(f"conformance-singular-{n}-{seed}-{walk}", build)  # type: ignore[no-any-return]


def special_values(host: Any) -> list[list[float]]:
    """Per axis, the special joint values [rad/mm]: 0 and multiples of 90 deg inside the
    range, the angles that stretch or fold the links on either side of the axis, and
    the range ends. Cached per robot."""
    robot = host.robot

    def build() -> list[list[float]]:
        lo, hi = _box(robot)
        out: list[list[float]] = []
        for i in range(robot.dofs):
            vals = [float(lo[i]), float(hi[i])]
            if robot.rotary[i]:
                k = np.arange(np.ceil(lo[i] / (np.pi / 2)), np.floor(hi[i] / (np.pi / 2)) + 1)
                vals += [float(x) for x in k * np.pi / 2]
                vals += alignments(host)[i]
            elif lo[i] <= 0.0 <= hi[i]:
                vals.append(0.0)
            out.append(sorted(set(vals)))
        return out

    return robot.cached("conformance-special", build)  # type: ignore[no-any-return]


def alignments(host: Any) -> list[list[float]]:
    """Per axis, the angles [rad] inside the range that stretch or fold the links on
    either side of it (the outer and inner reach), the other joints at 0. Cached."""
    robot = host.robot

    def build() -> list[list[float]]:
        lo, hi = _box(robot)
        q0 = np.zeros(robot.dofs)
        return [_alignments(robot, q0, i, float(lo[i]), float(hi[i]))
                if robot.rotary[i] and robot.kinematics != "plugin" else []
                for i in range(robot.dofs)]

    return robot.cached("conformance-alignments", build)  # type: ignore[no-any-return]


def _alignments(robot: Any, q0: Array, i: int, lo: float, hi: float) -> list[float]:
    """Angles of axis i where the distance from the frame before it to a frame after
    it is extremal: the two links on either side are stretched or folded."""
    grid = np.linspace(lo, hi, 721)
    Q = np.repeat(q0[None], len(grid), axis=0)
    Q[:, i] = grid
    F = robot.link_frames(Q)[:, :, :3, 3]  # (n, dofs + 2, 3)
    out: list[float] = []
    pairs = [(k, j) for k in range(i + 1) for j in range(i + 1, robot.dofs + 1)]
    for k, j in pairs:
        d = np.linalg.norm(F[:, j] - F[:, k], axis=1)
        if np.ptp(d) < 1e-9 * (1.0 + d.max()):
            continue  # the axis does not move frame j relative to frame i
        for m in range(1, len(grid) - 1):
            if (d[m] - d[m - 1]) * (d[m + 1] - d[m]) <= 0:  # an extremum: refine
                a, b = grid[m - 1], grid[m + 1]
                sign = 1.0 if d[m] >= d[m - 1] else -1.0  # max or min
                for _ in range(40):  # golden-section search
                    c1, c2 = b - 0.618 * (b - a), a + 0.618 * (b - a)
                    Qc = np.repeat(q0[None], 2, axis=0)
                    Qc[:, i] = (c1, c2)
                    Fc = robot.link_frames(Qc)[:, :, :3, 3]
                    f1, f2 = (sign * np.linalg.norm(Fc[:, j] - Fc[:, k], axis=1)).tolist()
                    a, b = (c1, b) if f2 > f1 else (a, c2)
                out.append(float(0.5 * (a + b)))
    out = sorted(out)
    return [x for m, x in enumerate(out) if m == 0 or x - out[m - 1] > 1e-9]


def special_vectors(host: Any, n: int, rng: np.random.Generator) -> Array:
    """``n`` joint vectors ``(n, dofs)``: each axis a special value with probability
    0.7 (else uniform in the range), half of them at a numerically found singular
    pose, a fifth with a wrist point or the TIP on axis 1 (:func:`on_axis_one`)."""
    robot = host.robot
    lo, hi = _box(robot)
    vals = special_values(host)
    Q = rng.uniform(lo, hi, (n, robot.dofs))
    pick = rng.random((n, robot.dofs)) < 0.7
    for i, v in enumerate(vals):
        Q[pick[:, i], i] = rng.choice(np.array(v), int(pick[:, i].sum()))
    S = numeric_singular(host)
    if len(S):
        half = n // 2
        Q[:half] = S[rng.integers(0, len(S), half)]
    A, _ = on_axis_one(host)
    if len(A):  # a fifth: a wrist point or the TIP on axis 1 (straight above the base)
        fifth = n // 5
        Q[n - fifth:] = A[rng.integers(0, len(A), fifth)]
    return Q


def axis_one(host: Any) -> tuple[Array, Array] | None:
    """Axis 1 in base coordinates: a point on it [mm] and its unit direction, found from
    the motion axis 1 makes (a turn of 0.5 rad); None for a linear axis 1 or a plugin
    robot (no link frames). Cached per robot."""
    robot = host.robot
    if robot.kinematics == "plugin" or not robot.rotary[0]:
        return None

    def build() -> tuple[Array, Array] | None:
        lo, hi = _box(robot)
        q = np.clip(np.zeros(robot.dofs), lo, hi)
        qt = q.copy()
        qt[0] += 0.5
        A, B = robot.link_frames(np.stack([q, qt]))[:, -1]
        M = B @ np.linalg.inv(A)  # the turn about axis 1, in base coordinates
        R, t = M[:3, :3], M[:3, 3]
        w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        if np.linalg.norm(w) < 1e-6:
            return None
        w /= np.linalg.norm(w)
        c = np.linalg.lstsq(np.eye(3) - R, t, rcond=1e-9)[0]
        return c - (c @ w) * w, w

    return robot.cached("conformance-axis-one", build)  # type: ignore[no-any-return]


def _off_axis(robot: Any, Q: Array, m: int, c: Array, w: Array) -> Array:
    """Link frame m's origin's offset from axis 1, perpendicular to it [mm], ``(n, 3)``."""
    P = robot.link_frames(Q)[:, m, :3, 3] - c
    return P - (P @ w)[:, None] * w


def _axis_points(robot: Any) -> list[int]:
    """The link frames whose origin axes 2.. move (the wrist point, the TIP, ...), each
    place once."""
    lo, hi = _box(robot)
    Q = np.random.default_rng(1).uniform(lo, hi, (8, robot.dofs))
    F = robot.link_frames(Q)[:, :, :3, 3]
    out: list[int] = []
    for m in range(2, robot.dofs + 2):
        if float(np.abs(F[:, m] - F[:, 1]).max()) < 1e-9:
            continue  # does not move with the axes after axis 1
        if out and float(np.abs(F[:, m] - F[:, out[-1]]).max()) < 1e-9:
            continue  # the same place as the point before
        out.append(m)
    return out


def on_axis_one(host: Any, n: int = 48, seed: int = 0) -> tuple[Array, Array]:
    """Joint vectors ``(m, dofs)`` inside the ranges at which a wrist point or the TIP
    (a link frame's origin that axes 2.. move) lies on axis 1: straight above or below
    the base of an arm with a vertical axis 1, where a label taken from the side of
    axis 1 changes and a 6-axis arm has its shoulder singularity. Gauss-Newton on axes
    2.. from ``n`` random starts per point. Also, per row, a unit joint direction
    ``(m, dofs)`` along which that point crosses axis 1 fastest (axis 1 not moved).
    Empty where axis 1 is linear or no point reaches it. Cached per robot."""
    robot = host.robot
    empty = (np.empty((0, robot.dofs)), np.empty((0, robot.dofs)))
    ax = axis_one(host)
    if ax is None or robot.dofs < 2:
        return empty
    c, w = ax

    def build() -> tuple[Array, Array]:
        rng = np.random.default_rng(seed)
        lo, hi = _box(robot)
        size = 1.0 + float(np.linalg.norm(robot.link_frames(np.clip(
            np.zeros(robot.dofs), lo, hi))[-1, :3, 3] - c))
        found, dirs = [], []
        for m in _axis_points(robot):
            Q = rng.uniform(lo, hi, (n, robot.dofs))
            for _ in range(30):
                v = _off_axis(robot, Q, m, c, w)
                J = _axis_jacobian(robot, Q, m, c, w, v)
                step = -(np.linalg.pinv(J, rcond=1e-9) @ v[:, :, None])[:, :, 0]
                Q[:, 1:] = np.clip(Q[:, 1:] + np.clip(step, -0.3, 0.3), lo[1:], hi[1:])
            v = _off_axis(robot, Q, m, c, w)
            ok = np.linalg.norm(v, axis=1) < 1e-9 * size
            if not ok.any():
                continue
            Q = Q[ok]
            J = _axis_jacobian(robot, Q, m, c, w, v[ok])
            _, S, Vt = np.linalg.svd(J)
            keep = S[:, 0] > 1e-6 * size  # the point can cross axis 1 there
            d = np.zeros((int(keep.sum()), robot.dofs))
            d[:, 1:] = Vt[keep, 0, :]
            found.append(Q[keep])
            dirs.append(d)
        if not found:
            return empty
        return np.concatenate(found), np.concatenate(dirs)

    return robot.cached(f"conformance-axis-one-{n}-{seed}", build)  # type: ignore[no-any-return]


def _axis_jacobian(robot: Any, Q: Array, m: int, c: Array, w: Array, v: Array,
                   h: float = 1e-7) -> Array:
    """d(offset from axis 1) / d(axes 2..) by forward differences, ``(n, 3, dofs - 1)``."""
    cols = []
    for i in range(1, robot.dofs):
        E = Q.copy()
        E[:, i] += h
        cols.append((_off_axis(robot, E, m, c, w) - v) / h)
    return np.stack(cols, axis=-1)
