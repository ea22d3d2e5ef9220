"""What the command line's commands share (private to the CLI modules: cli.py and its
``_cli_*`` and ``*/_cli.py`` command modules): the robot and host of a command, the plugin
options, poses from the command line, the round-trip tolerance of ``ik``.

Units on the command line: mm and degrees; a pose is ``X Y Z A B C`` with
``R = Rz(A) Ry(B) Rx(C)``.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ._format import (
    UsageError,
    add_link_options,
    add_numerical_option,
    link_options,
    numerical_options,
    open_robot,
)
from .frames import DEG, RAD
from .robot import Robot
from .warnings import Warn

__all__ = ["REACHED", "TOL_MM", "TOL_RAD", "add_plugin_options", "add_trust_option",
           "ik_tolerance", "make_host", "parse_pose", "parse_pose_json", "robot_of",
           "round_trip_error"]

#: A configuration flagged reached (OK, Singular, SWE Exceed) farther than this from its
#: target, or a jog step farther than this from its commanded point, is a defect (exit 1).
TOL_MM = 1e-6
TOL_RAD = 1e-6
REACHED = (Warn.OK, Warn.SINGULAR, Warn.SWE_EXCEED)


def robot_of(args: argparse.Namespace, arg: str) -> Robot:
    """The robot of a FILE argument, its plugins refused outside its folder unless the
    user passed --trust-robot-plugins."""
    robot = open_robot(arg, allow_outside_plugins=getattr(args, "trust_robot_plugins", False),
                       **link_options(args))
    return numerical_options(robot, args)


def make_host(args: argparse.Namespace, robot: Robot) -> Any:
    from .host import Host

    return Host(robot, plugins=args.plugins or (),
                entry_points=False if args.no_entry_points else None)


def add_plugin_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("--plugins", action="append", metavar="PATH",
                   help="plugin file or folder (repeatable)")
    s.add_argument("--no-entry-points", action="store_true",
                   help="do not load plugins of installed distributions")
    add_trust_option(s)
    add_link_options(s)
    add_numerical_option(s)


def add_trust_option(s: argparse.ArgumentParser) -> None:
    s.add_argument("--trust-robot-plugins", action="store_true",
                   help="load a robot file's plugins even from outside its folder")


def parse_pose(values: Sequence[float]) -> np.ndarray:
    from .frames import xyzabc_to_frame

    v = np.asarray(values, dtype=np.float64)
    v[3:] *= RAD
    return xyzabc_to_frame(v)


def parse_pose_json(text: str) -> np.ndarray:
    """``--pose-json``: a 4x4 frame as JSON rows (mm), taken exactly as written."""
    if len(text) > 10_000:
        raise UsageError(f"--pose-json: {len(text)} characters; a 4x4 matrix of numbers "
                         "takes a few hundred")
    try:
        m = np.array(json.loads(text), dtype=np.float64)
    except (ValueError, TypeError, OverflowError) as exc:
        raise UsageError(f"--pose-json: not a JSON 4x4 matrix of numbers ({exc})") from None
    except RecursionError:
        raise UsageError("--pose-json: not a JSON 4x4 matrix of numbers (nested too "
                         "deeply)") from None
    if m.shape != (4, 4) or not np.isfinite(m).all():
        raise UsageError(f"--pose-json: expected 4 rows of 4 finite numbers, got shape "
                         f"{m.shape}")
    return m


def round_trip_error(T_reached: np.ndarray, T_target: np.ndarray) -> tuple[float, float]:
    """Position error [mm] and rotation error [deg] between two frames."""
    from .frames import rotation_angle

    dp = float(np.linalg.norm(T_reached[:3, 3] - T_target[:3, 3]))
    return dp, float(rotation_angle(T_reached, T_target)) * DEG


def ik_tolerance(args: argparse.Namespace, robot: Robot, number: int, host: Any = None
                  ) -> tuple[float, float, bool]:
    """How far [mm, rad] a configuration flagged reached may lie from its target, and
    whether only positions count: --tol-mm / --tol-deg, else the tolerance the slot
    declares (its SolverProfile: for 14 EASY-ROB's 0.1 mm / 0.1 deg unless the robot
    file says otherwise), else 1e-6 mm / 1e-6 rad (widened to float precision for a C
    plugin). A robot with < 4 axes, or a declared rotation tolerance of inf (14 with a
    rotation masked out), is checked on positions only."""
    tol_mm, tol_rad, position_only = TOL_MM, TOL_RAD, robot.dofs < 4
    profile = host.entry(number).profile if host is not None else None
    if profile is None and number == 14:
        from .solvers import numerical

        profile = numerical.PROFILE
    declared = profile.tolerance_for(robot) if profile is not None else None
    if declared is not None:
        tol_mm, tol_rad = declared
        if not math.isfinite(tol_rad):
            position_only, tol_rad = True, TOL_RAD
    elif host is not None:  # a C plugin: float buffers (er_dvlp.cplugin.precision_bounds)
        from .cplugin import precision_bounds

        tol_mm, tol_rad = precision_bounds(host.entry(number), host, tol_mm, tol_rad)
    if args.tol_mm is not None:
        tol_mm = args.tol_mm
    if args.tol_deg is not None:
        tol_rad = args.tol_deg * RAD
    if tol_mm <= 0 or tol_rad <= 0:
        raise UsageError("--tol-mm and --tol-deg must be > 0")
    return tol_mm, tol_rad, position_only
