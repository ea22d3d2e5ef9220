"""The picture commands of the command line: ``show``, ``configs`` and ``trace``.

Lengths in mm, angles in degrees. ``trace`` exits 1 when a step of the jog is not reached
or a reached TCP point lies farther than ``--tol-mm`` from its commanded point.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ._cli_common import TOL_MM, add_plugin_options, make_host, parse_pose, robot_of
from ._format import UsageError, finite_float, joints_to_internal
from ._jog import MAX_PASSES, MAX_STEPS
from ._output import check_output
from .errors import ErDvlpError

__all__ = ["add_commands"]


def _out(args: argparse.Namespace) -> Path:
    """``-o``, checked before any work (an existing picture is kept unless --overwrite;
    never the robot file)."""
    try:
        return check_output(args.o, suffixes=(".png",), what="a picture (PNG)",
                            overwrite=args.overwrite, inputs=(args.file,))
    except ErDvlpError as exc:
        raise UsageError(str(exc)) from None


def cmd_show(args: argparse.Namespace) -> int:
    from .plot import save_pose

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    q = joints_to_internal(robot, args.q, "--q")
    path = save_pose(host, q, _out(args), view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_configs(args: argparse.Namespace) -> int:
    from .plot import save_configs

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    path = save_configs(host, parse_pose(args.pose), _out(args), number=args.kin,
                        view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    from .plot import save_trace

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    out = _out(args)
    if not (1 <= args.steps <= MAX_STEPS and 1 <= args.passes <= MAX_PASSES):
        raise UsageError(f"--steps {args.steps} --passes {args.passes}: give 1 .. "
                         f"{MAX_STEPS} steps and 1 .. {MAX_PASSES} passes")
    if args.tol_mm is not None and not args.tol_mm > 0:
        raise UsageError(f"--tol-mm {args.tol_mm:g}: a tolerance is a number > 0 mm")
    host.move_to(joints_to_internal(robot, args.q, "--q"))
    if args.tol_mm is None:  # 1e-6 mm, a C plugin's at its float precision
        from .cplugin import precision_bounds

        args.tol_mm = precision_bounds(host.entry(args.kin), host, TOL_MM, 1.0)[0]
    tr = host.jog_tcp(*args.jog, frame=args.frame, steps=args.steps, passes=args.passes,
                      number=args.kin, tol=args.tol_mm)
    path = save_trace(host, tr, out)
    steps = len(tr.targets) - 1  # rows: the start, then every step
    head = f"configuration {tr.config}: {steps - len(tr.failed)} of {steps} steps reached"
    figures = (f"deviation {tr.deviation:.3e} mm (largest distance from a commanded point), "
               f"straightness {tr.straightness:.3e} mm, drift {tr.drift:.3e} mm (at the last "
               "step reached)")
    if tr.passed:
        print(f"passed: {head}, {figures}")
    else:
        why = [f"{len(tr.failed)} steps not reached"] if tr.failed else []
        if tr.deviation > args.tol_mm:
            why.append(f"off the commanded line by up to {tr.deviation:.3e} mm > "
                       f"{args.tol_mm:g} mm")
        print(f"FAILED: {', '.join(why)}; {head}, {figures}")
    print(f"wrote {path}")
    return 0 if tr.passed else 1


def add_view_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("-o", required=True, metavar="FILE.png", help="picture to write")
    s.add_argument("--overwrite", action="store_true", help="replace an existing picture")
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
    s.add_argument("--tol-mm", type=num, default=None,
                   help=f"largest distance from a commanded point, mm (default {TOL_MM:g}; "
                        "a C plugin: 64 float eps x the arm's size)")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_trace)
