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

__all__ = ["alignments", "numeric_singular", "special_values", "special_vectors"]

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
    pose with some axes set to special values."""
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
    return Q
