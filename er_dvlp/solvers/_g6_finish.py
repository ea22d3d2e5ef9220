"""Solver 16's finish (private to :mod:`.general6r`): Newton on the full 6-D error from
each candidate, the travel ranges (+-360 alternatives), and the answers: on target
(OK), where two merge (Singular), outside the ranges (SWE Exceed), deduplicated and
sorted. Units: mm, rad."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..robot import Robot
from ..warnings import Warn
from ._common import REACH_TOL
from ._g6_plan import _dangle

__all__ = ["CONFIGS", "NEWTON_STEPS", "OK_POS", "OK_ROT", "SAME_TOL", "SINGULAR_TOL",
           "_answers", "_judge", "_newton"]

Array = NDArray[np.float64]

#: Solutions a target can have (a 6R arm: at most 16).
CONFIGS = 16
#: An OK answer's forward kinematics meets its target to this [mm] and [rad].
OK_POS, OK_ROT = 1e-9, 1e-12
#: Smallest singular value of the scaled Jacobian below which an answer is Singular.
SINGULAR_TOL = 1e-6
#: Two answers closer than this in every joint [rad] are one.
SAME_TOL = 1e-6
#: Newton iterations on a candidate.
NEWTON_STEPS = 12
_RANGE_EPS = 1e-9  # as er_dvlp._kernels._scalar.RANGE_EPS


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


def _judge(robot: Robot, size: float, T: Array, qc: Array, idx: Array
           ) -> tuple[NDArray[np.bool_], Array, NDArray[np.bool_]]:
    """Which finished candidates qc of targets idx are answers: on target (OK), or near
    it where two merge (Singular): (use, |position error| [mm], singular), each (M,)."""
    if idx.size == 0:
        return np.zeros(0, dtype=bool), np.zeros(0), np.zeros(0, dtype=bool)
    _e, dp, da = _error(robot, qc, T[idx], size)
    J = robot.jacobian(qc)
    J[:, :3] /= size
    smin = np.linalg.svd(J, compute_uv=False)[:, -1]
    fine = np.isfinite(dp) & np.isfinite(da)
    on = fine & (dp <= OK_POS) & (da <= OK_ROT)
    near = fine & (dp <= REACH_TOL) & (da <= REACH_TOL / size)
    singular = smin < SINGULAR_TOL
    return on | (near & singular), dp, singular | ~on


def _answers(robot: Robot, size: float, T: Array, qc: Array, idx: Array, q_out: Array,
             w_out: NDArray[np.int64], rank: NDArray[np.int64] | None = None,
             judged: tuple[NDArray[np.bool_], Array, NDArray[np.bool_]] | None = None
             ) -> tuple[Array, NDArray[np.int64]]:
    """Finished candidates qc of targets idx into the answer arrays: the ones on target,
    deduplicated, ranged, sorted, with their warnings. Where a target has more than
    :data:`CONFIGS` distinct ones (a continuum), the lower ``rank`` (the method that
    gave the candidate; default all 0) goes first, then the closer to the target.
    ``judged``: :func:`_judge` of these candidates, where the caller has it already."""
    rank = np.zeros(idx.size, dtype=np.int64) if rank is None else rank
    if idx.size == 0:
        return q_out, w_out
    use, dp, singular = _judge(robot, size, T, qc, idx) if judged is None else judged
    qc, idx, dp, singular, rank = qc[use], idx[use], dp[use], singular[use], rank[use]
    if idx.size == 0:
        return q_out, w_out
    qv, inside = _range(robot, qc)
    # per target: unique answers (lower rank, then closer to the target first), sorted
    order = np.lexsort((dp, rank, idx))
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
