"""The picture commands of the command line: ``show``, ``configs`` and ``trace``.

Lengths in mm, angles in degrees. ``trace`` exits 1 when a step of the jog is not reached
or a reached TCP point lies farther than ``--tol-mm`` from its commanded point.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np

from ._format import UsageError, finite_float, joints_to_internal
from .cli import TOL_MM, add_plugin_options, make_host, parse_pose, robot_of

__all__ = ["add_commands"]


def _out(path: str) -> Path:
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise UsageError(f"-o {path}: pictures are PNG files (name ending in .png)")
    folder = out.parent
    if not folder.is_dir():
        raise UsageError(f"-o {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise UsageError(f"-o {path}: cannot write there (no permission)")
    return out


def cmd_show(args: argparse.Namespace) -> int:
    from .plot import save_pose

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    q = joints_to_internal(robot, args.q, "--q")
    path = save_pose(host, q, _out(args.o), view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_configs(args: argparse.Namespace) -> int:
    from .plot import save_configs

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    path = save_configs(host, parse_pose(args.pose), _out(args.o), number=args.kin,
                        view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    from .plot import save_trace, trace_steps

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    out = _out(args.o)
    if args.steps < 1 or args.passes < 1:
        raise UsageError(f"--steps {args.steps} --passes {args.passes}: both must be >= 1")
    q0 = joints_to_internal(robot, args.q, "--q")
    host.move_to(q0)
    start = host.forward_tcp(q0)
    tr = host.jog_tcp(*args.jog, frame=args.frame, steps=args.steps, passes=args.passes,
                      number=args.kin)
    # the commanded points come with the trace (TraceResult.targets); a host without them:
    # the same line rebuilt here
    commanded = None if hasattr(tr, "targets") else _commanded_points(start, args)
    C, P = trace_steps(tr, commanded)
    ok = np.isfinite(P[:, 0])
    dev = np.linalg.norm(P[ok] - C[ok], axis=1)
    worst = float(dev.max()) if len(dev) else float("nan")
    failed = len(C) - len(dev)
    passed = failed == 0 and worst <= args.tol_mm
    path = save_trace(host, tr, out, commanded=commanded)
    head = f"configuration {tr.config}: {len(dev)} of {len(C)} steps reached"
    figures = (f"deviation {worst:.3e} mm (largest distance from a commanded point), "
               f"straightness {_straightness(start[:3, 3], C, P[ok]):.3e} mm, drift "
               f"{dev[-1] if len(dev) else worst:.3e} mm (at the last step reached)")
    if passed:
        print(f"passed: {head}, {figures}")
    else:
        why = [f"{failed} steps not reached"] if failed else []
        if len(dev) and worst > args.tol_mm:
            why.append(f"off the commanded line by up to {worst:.3e} mm > {args.tol_mm:g} mm")
        print(f"FAILED: {', '.join(why)}; {head}, {figures}")
    print(f"wrote {path}")
    return 0 if passed else 1


def _straightness(start: np.ndarray, C: np.ndarray, P: np.ndarray) -> float:
    """Largest distance [mm] of the reached points ``P`` from the commanded line, the line
    through ``start`` and the commanded point farthest from it."""
    far = C[int(np.argmax(np.linalg.norm(C - start, axis=1)))] - start
    u = far / (np.linalg.norm(far) or 1.0)
    rel = P - start
    return float(np.linalg.norm(rel - (rel @ u)[:, None] * u, axis=1).max()) if len(P) else \
        float("nan")


def _commanded_points(start_tcp: np.ndarray, args: argparse.Namespace) -> np.ndarray:
    """(M, 3) the commanded TCP point of every step of ``jog_tcp`` [mm]."""
    d = np.asarray(args.jog, dtype=np.float64)
    offset = d if args.frame == "world" else start_tcp[:3, :3] @ d
    s = np.linspace(0.0, 1.0, args.steps + 1)[1:]
    path = s if args.passes == 1 else np.tile(np.concatenate([s, 1.0 - s]), args.passes)
    return start_tcp[:3, 3] + path[:, None] * offset


def add_view_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("-o", required=True, metavar="FILE.png", help="picture to write")
    s.add_argument("--elev", type=finite_float, default=25.0, help="view elevation, deg")
    s.add_argument("--azim", type=finite_float, default=-60.0, help="view azimuth, deg")


def add_commands(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add show, configs and trace to the sub-command action ``sub``."""
    num = finite_float

    s = sub.add_parser("show", help="picture of the robot at a joint vector")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--q", type=num, nargs="+", required=True, metavar="Q",
                   help="joint values, deg / mm")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_show)

    s = sub.add_parser("configs", help="picture of every configuration of a target")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--pose", type=num, nargs=6, required=True,
                   metavar=("X", "Y", "Z", "A", "B", "C"), help="target base -> TIP, mm/deg")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_configs)

    s = sub.add_parser("trace", help="jog the TCP along a line and picture its trace")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--q", type=num, nargs="+", required=True, metavar="Q",
                   help="start joints, deg / mm")
    s.add_argument("--jog", type=num, nargs=3, required=True, metavar=("DX", "DY", "DZ"),
                   help="the move, mm")
    s.add_argument("--frame", choices=("world", "tool"), default="world")
    s.add_argument("--steps", type=int, default=20)
    s.add_argument("--passes", type=int, default=2, help="back-and-forth passes")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--tol-mm", type=num, default=TOL_MM,
                   help=f"largest distance from a commanded point, mm (default {TOL_MM:g})")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_trace)
