"""Cartesian paths: a straight line between two poses, position interpolated linearly and
orientation by slerp, each step solved nearest the step before (``Host.path``).

EASY-ROB's use of an inverse in CP mode ("after every interpolation step"). Units: mm
and rad; the poses are bTt (base -> TIP), or TCP poses with ``tcp=True`` (then the line is
the TCP's). The rule that chooses each step's joints is :mod:`er_dvlp._select`'s: every
configuration as its +-360 deg turn nearest the previous step's joints, the nearest OK or
Singular configuration taken; the same for built-in solvers and plugins.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._results import TRACE_TOL
from .errors import KinematicsError
from .frames import invT, rotation_angle
from .warnings import Warn

if TYPE_CHECKING:
    from ._hostlike import HostLike

__all__ = ["MAX_JUMP", "PathResult", "interpolate", "run_path", "slerp_frames"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Largest change [rad] of a rotary joint between two steps that is not a flip (30 deg).
MAX_JUMP = math.radians(30.0)
#: Largest rotation error [rad] of a step's pose that keeps it on the path.
ROT_TOL = 1e-6


def _quat(R: Array) -> Array:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    i = int(np.argmax([t, R[0, 0], R[1, 1], R[2, 2]]))
    if i == 0:
        w = 0.5 * math.sqrt(1.0 + t)
        q = [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
             (R[1, 0] - R[0, 1]) / (4 * w)]
    else:
        a = i - 1
        b, c = (a + 1) % 3, (a + 2) % 3
        r = 0.5 * math.sqrt(max(0.0, 1.0 + R[a, a] - R[b, b] - R[c, c]))
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[c, b] - R[b, c]) / (4 * r)
        q[1 + a] = r
        q[1 + b] = (R[b, a] + R[a, b]) / (4 * r)
        q[1 + c] = (R[c, a] + R[a, c]) / (4 * r)
    v = np.array(q)
    return v / np.linalg.norm(v)


def _mat(q: Array) -> Array:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def slerp_frames(A: Array, B: Array, s: ArrayLike) -> Array:
    """Frames ``(M, 4, 4)`` from A to B at fractions ``s (M,)``: the position on the
    straight line, the rotation by slerp (the shorter way; the end rotations are kept
    exactly at s = 0 and s = 1)."""
    s = np.asarray(s, dtype=np.float64).reshape(-1)
    qa, qb = _quat(A[:3, :3]), _quat(B[:3, :3])
    if qa @ qb < 0.0:
        qb = -qb
    omega = math.acos(min(1.0, max(-1.0, float(qa @ qb))))
    out = np.zeros((len(s), 4, 4))
    out[:, 3, 3] = 1.0
    for i, t in enumerate(s):
        if t == 0.0:
            R = A[:3, :3]
        elif t == 1.0:
            R = B[:3, :3]
        elif omega < 1e-12:
            R = A[:3, :3]
        else:
            so = math.sin(omega)
            R = _mat(math.sin((1 - t) * omega) / so * qa + math.sin(t * omega) / so * qb)
        out[i, :3, :3] = R
        out[i, :3, 3] = A[:3, 3] + t * (B[:3, 3] - A[:3, 3])
    return out


def interpolate(A: Array, B: Array, steps: int) -> Array:
    """``steps + 1`` frames from A to B, both included."""
    return slerp_frames(A, B, np.linspace(0.0, 1.0, steps + 1))


@dataclass(frozen=True)
class PathResult:
    """A Cartesian path, step by step (rows: step 0 = the start pose .. step N = the end).

    ``targets (M, 4, 4)`` the commanded frames (TIP, or TCP with ``tcp``); ``q (M, dofs)``
    the joints chosen [rad/mm] (NaN where none); ``configs (M,)`` their configuration
    index (-1: none); ``labels`` its label; ``warnings (M,)`` its warning code (where
    none: SWE Exceed if a configuration reached the pose outside the ranges, else Unreach
    or what the solver said); ``jumps (M, dofs)`` |change| of each joint from the step
    before (step 0: from the seed) [rad/mm]; ``errors_mm``/``errors_rad (M,)`` the
    reached pose against the commanded one (NaN where none).

    ``failed``: steps with no OK or Singular configuration; ``singular``: steps whose
    configuration is Singular; ``changes``: steps where the configuration index changes,
    or a rotary joint moves by more than ``max_jump`` [rad] (a flip under the same label).
    """

    targets: Array
    q: Array
    configs: IntArray
    labels: tuple[str, ...]
    warnings: IntArray
    jumps: Array
    errors_mm: Array
    errors_rad: Array
    number: int
    name: str
    tcp: bool = False
    tol: float = TRACE_TOL
    max_jump: float = MAX_JUMP
    failed: tuple[int, ...] = field(default_factory=tuple)
    singular: tuple[int, ...] = field(default_factory=tuple)
    changes: tuple[int, ...] = field(default_factory=tuple)

    @property
    def deviation(self) -> float:
        """Largest distance [mm] of a reached step from its commanded pose (0 if none)."""
        e = self.errors_mm[np.isfinite(self.errors_mm)]
        return float(e.max()) if e.size else 0.0

    @property
    def rotation_deviation(self) -> float:
        """Largest rotation error [rad] of a reached step."""
        e = self.errors_rad[np.isfinite(self.errors_rad)]
        return float(e.max()) if e.size else 0.0

    @property
    def passed(self) -> bool:
        """Every step reached, none singular, no configuration change, and every reached
        pose within ``tol`` mm and :data:`ROT_TOL` rad of its commanded pose."""
        return (not self.failed and not self.singular and not self.changes
                and self.deviation <= self.tol and self.rotation_deviation <= ROT_TOL)


def _frame(name: str, T: ArrayLike) -> Array:
    from ._targets import check_one

    try:
        a = np.array(T, dtype=np.float64)
    except (TypeError, ValueError):
        raise KinematicsError(f"path {name} must be a 4x4 frame, got {T!r}") from None
    if a.shape != (4, 4):
        raise KinematicsError(f"path {name} must be a 4x4 frame, got shape {a.shape}")
    return check_one(a)[0]  # type: ignore[no-any-return]


def _no_answer(ws: IntArray) -> int:
    for code in (Warn.SWE_EXCEED, Warn.UNREACH, Warn.NO_INVKIN):
        if (ws == int(code)).any():
            return int(code)
    return int(Warn.CNFG)


def run_path(host: HostLike, start: ArrayLike, end: ArrayLike, steps: int,
             near: ArrayLike | None, weights: ArrayLike | None, number: int | None,
             sub_id: int | None, tcp: bool, tol: float, max_jump: float) -> PathResult:
    """See :meth:`er_dvlp.Host.path`."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise KinematicsError(f"steps must be an integer >= 1, got {steps!r}")
    if not (max_jump > 0 and tol > 0):
        raise KinematicsError(f"tol and max_jump must be > 0, got {tol!r}, {max_jump!r}")
    A, B = _frame("start", start), _frame("end", end)
    targets = interpolate(A, B, int(steps))
    tip = targets @ invT(host.robot.tool) if tcp else targets
    robot, dofs = host.robot, host.robot.dofs
    seed = host.q if near is None else np.asarray(near, dtype=np.float64)
    m = len(targets)
    q = np.full((m, dofs), np.nan)
    configs = np.full(m, -1, dtype=np.int64)
    warns = np.empty(m, dtype=np.int64)
    jumps = np.full((m, dofs), np.nan)
    err_mm, err_rad = np.full(m, np.nan), np.full(m, np.nan)
    labels: list[str] = []
    failed, singular, changes = [], [], []
    prev, prev_k = seed, -1
    number_out, name = 0, ""
    for i in range(m):
        res = host.inverse(tip[i], number=number, sub_id=sub_id, near=prev, weights=weights)
        number_out, name = res.number, res.name
        k = res.nearest
        if k is None:
            failed.append(i)
            warns[i] = _no_answer(res.warnings)
            labels.append("")
            continue
        qi = res.q[k]
        q[i], configs[i], warns[i] = qi, k, int(res.warnings[k])
        labels.append(res.labels[k])
        jumps[i] = np.abs(qi - prev)
        if warns[i] == int(Warn.SINGULAR):
            singular.append(i)
        if i > 0 and ((prev_k >= 0 and k != prev_k) or bool(
                (robot.rotary & (jumps[i] > max_jump)).any())):
            changes.append(i)
        T = host.forward(qi)
        if tcp:
            T = T @ robot.tool
        err_mm[i] = float(np.linalg.norm(T[:3, 3] - targets[i, :3, 3]))
        err_rad[i] = float(rotation_angle(T, targets[i]))
        host._set_q(qi)  # the robot moves along (the numerical solver starts there)
        prev, prev_k = qi, k
    return PathResult(targets, q, configs, tuple(labels), warns, jumps, err_mm, err_rad,
                      number_out, name, bool(tcp), float(tol), float(max_jump),
                      tuple(failed), tuple(singular), tuple(changes))
