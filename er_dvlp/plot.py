"""Pictures: a robot at a joint vector, all configurations of a target, a TCP trace.

matplotlib with the Agg backend (no screen needed); install with ``pip install
'er-dvlp[plot]'``. Lengths in mm; the pictures show the robot base frame's x, y, z.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ErDvlpError
from .warnings import Warn

if TYPE_CHECKING:
    from .host import Host, TraceResult
    from .robot import Robot

__all__ = ["config_labels", "draw_robot", "save_configs", "save_pose", "save_trace"]

Array = NDArray[np.float64]
WARN_COLORS = {Warn.OK: "#2e7d32", Warn.SINGULAR: "#f9a825", Warn.SWE_EXCEED: "#ef6c00",
               Warn.UNREACH: "#c62828", Warn.CNFG: "#757575", Warn.NO_INVKIN: "#757575"}


def _mpl() -> Any:
    try:
        import matplotlib
    except ImportError as exc:
        raise ErDvlpError("pictures need matplotlib: pip install 'er-dvlp[plot]'") from exc
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def config_labels(number: int, configs: int) -> list[str]:
    """Names of the configurations of a solver (built-ins) or ``cfg k``."""
    from .solvers import opw, scara

    if configs == 8 and number in (10, 11, 15, 17):
        return list(opw.CONFIG_LABELS)
    if configs == 2 and number in (12, 13, 19):
        return list(scara.CONFIG_LABELS)
    return [f"cfg {k}" for k in range(configs)]


def _frames(host_or_robot: Host | Robot, q: Array) -> tuple[Robot, Array]:
    from .host import Host

    if isinstance(host_or_robot, Host):
        robot = host_or_robot.robot
        if robot.kinematics == "plugin":
            T = host_or_robot.forward(q)
            return robot, np.stack([robot.base, T, T @ robot.tool])
        return robot, robot.link_frames(q)
    return host_or_robot, host_or_robot.link_frames(q)


def draw_robot(ax: Any, host_or_robot: Host | Robot, q: ArrayLike, *, bodies: bool = True,
               frames: bool = True, alpha: float = 0.55, frame_size: float | None = None
               ) -> None:
    """Draw the robot at joints ``q`` (rad/mm) into a 3-D axes: bodies, the chain of link
    frame origins, small n/o/a triads (red, green, blue) and the TCP."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from .bodies import body_triangles

    robot, F = _frames(host_or_robot, np.asarray(q, dtype=np.float64))
    pts = F[:, :3, 3]
    reach = float(np.ptp(pts, axis=0).max()) or 100.0
    size = frame_size or 0.08 * reach
    if bodies and robot.bodies:
        for b in robot.bodies:
            tri = body_triangles(robot, b, q, F)
            ax.add_collection3d(Poly3DCollection(tri, facecolor=b.color, edgecolor="none",
                                                 alpha=alpha))
    ax.plot(pts[:-1, 0], pts[:-1, 1], pts[:-1, 2], "-o", color="#263238", lw=2, ms=3)
    if frames:
        for f in F:
            for k, col in enumerate(("#d32f2f", "#388e3c", "#1976d2")):
                e = f[:3, 3] + size * f[:3, k]
                ax.plot([f[0, 3], e[0]], [f[1, 3], e[1]], [f[2, 3], e[2]], color=col, lw=1)
    tcp = F[-1, :3, 3]
    ax.scatter([tcp[0]], [tcp[1]], [tcp[2]], color="#000000", s=18, marker="x")


def _limits(ax: Any, pts: Array) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = 0.5 * (lo + hi), 0.55 * float((hi - lo).max() or 1.0)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(max(0.0, c[2] - r) if lo[2] >= 0 else c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")


def _extent(robot: Robot, Q: Array) -> Array:
    from .bodies import body_triangles

    pts = []
    for q in Q:
        F = robot.link_frames(q)  # once per pose, for every body
        pts.append(F[:, :3, 3])
        pts += [body_triangles(robot, b, q, F).reshape(-1, 3) for b in robot.bodies]
    return np.concatenate(pts)


def save_pose(host_or_robot: Host | Robot, q: ArrayLike, path: str | Path, *,
              title: str | None = None, view: tuple[float, float] = (25.0, -60.0),
              size: tuple[float, float] = (6.0, 6.0), dpi: int = 100) -> Path:
    """One picture of the robot at ``q``; returns the PNG's path."""
    plt = _mpl()
    robot, F = _frames(host_or_robot, np.asarray(q, dtype=np.float64))
    fig = plt.figure(figsize=size, dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    draw_robot(ax, host_or_robot, q)
    pts = F[:, :3, 3] if robot.kinematics == "plugin" else _extent(robot, np.asarray(q)[None])
    _limits(ax, pts)
    ax.view_init(*view)
    ax.set_title(title or robot.name, fontsize=10)
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out


def save_configs(host: Host, bTt: ArrayLike, path: str | Path, number: int | None = None,
                 *, view: tuple[float, float] = (25.0, -60.0), dpi: int = 90) -> Path:
    """All configurations of one target side by side, each titled with its label and
    warning (unreachable ones drawn as the solver's best effort, greyed)."""
    plt = _mpl()
    res = host.inverse(bTt, number=number)
    # the plugin's own labels (register(..., labels=[...])) where it gives them
    own = getattr(res, "labels", None) or getattr(host.entry(res.number), "labels", None)
    labels = list(own) if own and len(own) >= res.configs else \
        config_labels(res.number, res.configs)
    n = res.configs
    cols = 4 if n > 4 else n
    rows = int(np.ceil(n / cols))
    fig = plt.figure(figsize=(3.2 * cols, 3.3 * rows + 0.4), dpi=dpi)
    Q = res.q[[k for k in range(n) if np.all(np.isfinite(res.q[k]))]]
    pts = _extent(host.robot, Q) if len(Q) else np.zeros((1, 3))
    for k in range(n):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        w = Warn(int(res.warnings[k]))
        if np.all(np.isfinite(res.q[k])):
            draw_robot(ax, host, res.q[k], frames=False,
                       alpha=0.55 if w in (Warn.OK, Warn.SINGULAR) else 0.15)
        T = np.asarray(bTt)
        ax.scatter([T[0, 3]], [T[1, 3]], [T[2, 3]], color="#e91e63", s=25, marker="*")
        _limits(ax, np.vstack([pts, T[None, :3, 3]]))
        ax.view_init(*view)
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.set_zlabel("")
        ax.set_title(f"{k}: {labels[k]}\n{w.label}", fontsize=9, color=WARN_COLORS[w])
    fig.suptitle(f"{host.robot.name}: {res.number} - {res.name}", fontsize=11)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out


def save_trace(host: Host, trace: TraceResult, path: str | Path, *,
               title: str | None = None, dpi: int = 100) -> Path:
    """The TCP trace of a jog in 3-D, with the robot at its last pose, and the deviation
    from the commanded line along the path."""
    plt = _mpl()
    fig = plt.figure(figsize=(10, 4.8), dpi=dpi)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    draw_robot(ax, host, trace.q[-1], frames=False, alpha=0.35)
    P = trace.points
    ax.plot(P[:, 0], P[:, 1], P[:, 2], color="#e91e63", lw=2)
    _limits(ax, np.vstack([_extent(host.robot, trace.q[-1:]), P]))
    ax.set_title(title or f"TCP trace, configuration {trace.config}", fontsize=10)
    ax2 = fig.add_subplot(1, 2, 2)
    d = P[-1] - P[0] if np.linalg.norm(P[-1] - P[0]) > 1e-9 else P[np.argmax(
        np.linalg.norm(P - P[0], axis=1))] - P[0]
    u = d / (np.linalg.norm(d) or 1.0)
    rel = P - P[0]
    dev = np.linalg.norm(rel - (rel @ u)[:, None] * u, axis=1)
    ax2.plot(np.arange(len(P)), dev, "-o", ms=3, color="#e91e63")
    ax2.set_xlabel("step")
    ax2.set_ylabel("distance from the line [mm]")
    ax2.set_title(f"straightness {trace.straightness:.2e} mm, drift {trace.drift:.2e} mm",
                  fontsize=10)
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out
