"""Pictures: a robot at a joint vector, all configurations of a target, a TCP trace.

matplotlib with the Agg backend (no screen needed); install with ``pip install
'er-dvlp[plot]'``. Lengths in mm; the pictures show the robot base frame's x, y, z.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._output import atomic_output
from .errors import ErDvlpError, RobotFileWarning
from .warnings import Warn

if TYPE_CHECKING:
    from .host import Host, TraceResult
    from .path import PathResult
    from .robot import Robot

__all__ = ["config_labels", "draw_robot", "save_configs", "save_path", "save_pose",
           "save_trace", "trace_deviation", "trace_steps"]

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
    if configs == 8 and number == 18:
        from .solvers import ur

        return list(ur.CONFIG_LABELS)
    if configs == 16 and number == 16:
        from .solvers import general6r

        return list(general6r.CONFIG_LABELS)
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
        shown, missing = _present(robot)
        for b in shown:
            tri = body_triangles(robot, b, q, F)
            ax.add_collection3d(Poly3DCollection(tri, facecolor=b.color, edgecolor="none",
                                                 alpha=alpha))
        if missing:
            ax.text2D(0.02, 0.02, "missing bod" + ("y: " if len(missing) == 1 else "ies: ")
                      + ", ".join(f"{b.name} ({b.mesh.name})" for b in missing),
                      transform=ax.transAxes, fontsize=7, color="#b71c1c")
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
        pts += [body_triangles(robot, b, q, F).reshape(-1, 3) for b in _present(robot)[0]]
    return np.concatenate(pts)


def _present(robot: Robot) -> tuple[list[Any], list[Any]]:
    """The robot's bodies whose mesh files exist, and the missing ones (each warned about
    once per picture, naming the file: the robot file loaded without them)."""
    shown = [b for b in robot.bodies if not b.missing]
    missing = [b for b in robot.bodies if b.missing]
    for b in missing:
        warnings.warn(f"{robot.name}: body {b.name!r}: mesh file {b.mesh} is missing; the "
                      "picture leaves it out", RobotFileWarning, stacklevel=3)
    return shown, missing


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
    return _save(plt, fig, path)


def _save(plt: Any, fig: Any, path: str | Path) -> Path:
    """Write the figure as PNG and close it; a path that cannot be written is an
    :class:`ErDvlpError` naming it."""
    out = Path(path)
    try:
        with atomic_output(out) as tmp:
            fig.savefig(tmp)
    except OSError as exc:
        raise ErDvlpError(f"{out}: cannot write the picture ({exc.strerror or exc})") from None
    finally:
        plt.close(fig)
    return out


def save_configs(host: Host, bTt: ArrayLike, path: str | Path, number: int | None = None,
                 *, view: tuple[float, float] = (25.0, -60.0), dpi: int = 90) -> Path:
    """All configurations of one target side by side, each titled with its label and
    warning (unreachable ones drawn as the solver's best effort, greyed)."""
    plt = _mpl()
    res = host.inverse(bTt, number=number)
    # the plugin's own labels (register(..., labels=[...])) where it gives them
    own = list(getattr(res, "labels", None) or ())
    given = len(own) >= res.configs and own != [f"cfg {k}" for k in range(len(own))]
    labels = own if given else config_labels(res.number, res.configs)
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
    return _save(plt, fig, path)


def trace_steps(trace: TraceResult) -> tuple[Array, Array]:
    """``(C, P)``: the commanded and the reached TCP point [mm] of each of the ``n`` steps
    of a jog, both ``(n, 3)``, the start not counted; ``P`` is NaN where a step was not
    reached (``trace.targets`` and ``trace.points`` have the start as their first row)."""
    P = np.asarray(trace.points, dtype=np.float64).reshape(-1, 3).copy()
    P[list(trace.failed)] = np.nan
    return np.asarray(trace.targets, dtype=np.float64).reshape(-1, 3)[1:], P[1:]


def trace_deviation(trace: TraceResult) -> Array:
    """``(n,)`` distance [mm] of each step's reached TCP point from its commanded point,
    NaN for a step not reached."""
    C, P = trace_steps(trace)
    return np.linalg.norm(P - C, axis=1)


def save_trace(host: Host, trace: TraceResult, path: str | Path, *,
               title: str | None = None, dpi: int = 100) -> Path:
    """The TCP trace of a jog in 3-D, with the robot at its last reached pose, the
    commanded line dashed and a red cross at each commanded point not reached; beside it,
    the distance of each step's TCP from its commanded point."""
    plt = _mpl()
    C, P = trace_steps(trace)
    dev = np.linalg.norm(P - C, axis=1)
    missed = ~np.isfinite(dev)
    start = np.asarray(trace.points, dtype=np.float64)[:1]
    Q = np.asarray(trace.q, dtype=np.float64)
    q_last = Q[np.all(np.isfinite(Q), axis=1)][-1]
    fig = plt.figure(figsize=(10, 4.8), dpi=dpi)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    draw_robot(ax, host, q_last, frames=False, alpha=0.35)
    line = np.vstack([start, C])
    ax.plot(line[:, 0], line[:, 1], line[:, 2], "--", color="#455a64", lw=1,
            label="commanded")
    reached = np.vstack([start, P[~missed]])
    ax.plot(reached[:, 0], reached[:, 1], reached[:, 2], color="#e91e63", lw=2,
            label="reached")
    if missed.any():
        ax.scatter(C[missed, 0], C[missed, 1], C[missed, 2], color="#d50000", marker="x", s=40,
                   label=f"not reached ({int(missed.sum())})")
    ax.legend(fontsize=8, loc="upper left")
    robot, F = _frames(host, q_last)
    body = F[:, :3, 3] if robot.kinematics == "plugin" else _extent(robot, q_last[None])
    _limits(ax, np.vstack([body, reached, C]))
    ax.set_title(title or f"TCP trace, configuration {trace.config}", fontsize=10)
    ax2 = fig.add_subplot(1, 2, 2)
    steps = np.arange(1, len(C) + 1)
    ax2.plot(steps, dev, "-o", ms=3, color="#e91e63")
    if missed.any():
        ax2.plot(steps[missed], np.zeros(int(missed.sum())), "x", color="#d50000", ms=7,
                 label="not reached")
        ax2.legend(fontsize=8)
    ax2.set_xlabel("step")
    ax2.set_ylabel("distance from the commanded point [mm]")
    worst = float(np.nanmax(dev)) if (~missed).any() else float("nan")
    ax2.set_title(f"largest {worst:.2e} mm" + (f", {int(missed.sum())} steps not reached"
                                              if missed.any() else ""), fontsize=10)
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    return _save(plt, fig, path)


def save_path(robot: Robot, path_result: PathResult, out: str | Path, *,
              title: str | None = None, dpi: int = 100) -> Path:
    """The joints [deg, mm] along a Cartesian path (``Host.path``), one line per axis
    over the steps; a grey band where a step is not reached, a vertical red line where
    the configuration changes, an orange dot at each singular step."""
    plt = _mpl()
    pr = path_result
    steps = np.arange(len(pr.q))
    Q = np.asarray(pr.q) * np.where(robot.rotary, 180.0 / np.pi, 1.0)
    fig, ax = plt.subplots(figsize=(9, 4.8), dpi=dpi)
    for j in range(Q.shape[1]):
        unit = "deg" if robot.rotary[j] else "mm"
        ax.plot(steps, Q[:, j], "-o", ms=2.5, lw=1.2, label=f"q{j + 1} [{unit}]")
    for i in pr.failed:
        ax.axvspan(i - 0.5, i + 0.5, color="#bdbdbd", alpha=0.6, lw=0)
    for i in pr.changes:
        ax.axvline(i - 0.5, color="#d50000", lw=1.2, ls="--")
    if pr.singular:
        s = list(pr.singular)
        for j in range(Q.shape[1]):
            ax.plot(s, Q[s, j], "o", color="#f9a825", ms=5, zorder=3)
    ax.set_xlabel("step")
    ax.set_ylabel("joint value")
    what = ("passed" if pr.passed else
            ", ".join(x for x in (f"{len(pr.failed)} not reached" if pr.failed else "",
                                  f"{len(pr.changes)} configuration changes"
                                  if pr.changes else "",
                                  f"{len(pr.singular)} singular" if pr.singular else "",
                                  f"off the line by {pr.deviation:.2e} mm"
                                  if pr.deviation > pr.tol else "") if x))
    ax.set_title(title or f"{robot.name}: joints along the path ({what})", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best", ncol=2)
    fig.tight_layout()
    return _save(plt, fig, out)
