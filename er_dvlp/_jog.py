"""``Host.jog_tcp``: a straight TCP move, each step solved and measured against the
commanded line (private to :mod:`er_dvlp.host`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._results import TraceResult
from .errors import KinematicsError
from .frames import invT
from .warnings import Warn

if TYPE_CHECKING:
    from ._hostlike import HostLike

__all__ = ["MAX_PASSES", "MAX_STEPS", "jog"]

_REACHED = (int(Warn.OK), int(Warn.SINGULAR), int(Warn.SWE_EXCEED))


#: Largest ``steps`` and ``passes`` of a jog (each step is one inverse call and a row of
#: the trace).
MAX_STEPS = 100_000
MAX_PASSES = 1_000


def _count(name: str, v: object, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int | np.integer) or not 1 <= v <= hi:
        raise KinematicsError(f"{name} must be an integer 1 .. {hi}, got {v!r}")
    return int(v)


def jog(host: HostLike, dx: float, dy: float, dz: float, frame: str, steps: int, passes: int,
        number: int | None, tol: float) -> TraceResult:
    """See :meth:`er_dvlp.Host.jog_tcp`."""
    if frame not in ("world", "tool"):
        raise KinematicsError(f"frame must be 'world' or 'tool', got {frame!r}")
    steps, passes = _count("steps", steps, MAX_STEPS), _count("passes", passes, MAX_PASSES)
    if isinstance(tol, bool) or not isinstance(tol, int | float | np.floating) or \
            not (np.isfinite(tol) and tol > 0):
        raise KinematicsError(f"tol must be a finite number > 0 [mm], got {tol!r}")
    try:
        d = np.array([dx, dy, dz], dtype=np.float64)
    except (TypeError, ValueError):
        raise KinematicsError(f"dx, dy, dz must be numbers [mm], got {dx!r}, {dy!r}, {dz!r}"
                              ) from None
    if not np.all(np.isfinite(d)):
        raise KinematicsError(f"dx, dy, dz must be finite [mm], got {d.tolist()}")
    k = host._config_of_current(number)
    start_tcp = host.forward_tcp(host._q)
    offset = d if frame == "world" else start_tcp[:3, :3] @ d
    s = np.linspace(0.0, 1.0, steps + 1)[1:]
    path = s if passes == 1 else np.tile(np.concatenate([s, 1.0 - s]), passes)
    targets_tcp = np.broadcast_to(start_tcp, (len(path), 4, 4)).copy()
    targets_tcp[:, :3, 3] += path[:, None] * offset
    targets = targets_tcp @ invT(host.robot.tool)
    m = len(path) + 1
    commanded = np.empty((m, 3))
    commanded[0] = start_tcp[:3, 3]
    commanded[1:] = targets_tcp[:, :3, 3]
    points = np.full((m, 3), np.nan)
    qs = np.full((m, host.robot.dofs), np.nan)
    points[0], qs[0] = start_tcp[:3, 3], host._q
    failed = []
    for i, target in enumerate(targets, start=1):
        res = host.inverse(target, number=number)
        if int(res.warnings[k]) not in _REACHED:
            failed.append(i)
            continue
        host._set_q(res.q[k])
        qs[i] = res.q[k]
        points[i] = host.forward_tcp(res.q[k])[:3, 3]
    reached = np.isfinite(points[:, 0])
    host._trace.extend(points[reached])
    pts, cmd = points[reached], commanded[reached]
    u = offset / (np.linalg.norm(offset) or 1.0)
    rel = pts - commanded[0]
    perp = rel - (rel @ u)[:, None] * u
    straightness = float(np.linalg.norm(perp, axis=1).max())
    miss = np.linalg.norm(pts - cmd, axis=1)
    return TraceResult(points, qs, k, straightness, float(miss[-1]), tuple(failed),
                       commanded, float(miss.max()), float(tol))
