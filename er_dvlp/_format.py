"""Formatting and argument helpers shared by the command line, the tutorial runner and the
conformance report: a low module (it imports neither the host nor the CLI).

Units: the user sees mm and degrees; the API holds mm and radians.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ._shipped import ROBOT_SUFFIXES, find_robot, near_names, shipped
from .errors import ErDvlpError
from .formats import load_robot
from .frames import DEG, RAD, frame_to_xyzabc
from .robot import Robot

__all__ = [
    "SHIPPED_ROBOTS",
    "Progress",
    "UsageError",
    "add_link_options",
    "emit_json",
    "finite_float",
    "fmt_vec",
    "joints_to_internal",
    "joints_to_user",
    "json_safe",
    "link_options",
    "near_names",
    "open_robot",
    "pose_to_user",
    "resolve_robot",
    "robot_files",
]

SHIPPED_ROBOTS = shipped("tutorial", "robots")


class UsageError(ErDvlpError):
    """Bad command-line input (exit 2)."""


def resolve_robot(arg: str) -> Path:
    """A robot file path, or the stem of a shipped robot (``kr125_dh``): see
    :func:`er_dvlp._shipped.find_robot` (the error names both places it looked)."""
    return find_robot(arg)


def robot_files(folder: Path) -> list[Path]:
    """The robot files of a folder: TOML robot files, URDF files and ROS-Industrial OPW yaml
    files, sorted by name (an entry that is no readable file becomes an error row)."""
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in ROBOT_SUFFIXES)


def open_robot(arg: str, *, allow_outside_plugins: bool = False, **options: Any) -> Robot:
    """The robot of a FILE argument (a path or a shipped stem); ``options`` are the URDF
    loader's (``base_link``, ``tip_link``)."""
    return load_robot(resolve_robot(arg), allow_outside_plugins=allow_outside_plugins,
                      **options)


def add_link_options(s: Any) -> None:
    """``--base-link`` / ``--tip-link`` / ``--package-dir``: the chain of a URDF robot file
    argument and where its ``package://`` meshes lie."""
    s.add_argument("--base-link", metavar="LINK",
                   help="URDF files: the chain's first link (default: the root link)")
    s.add_argument("--tip-link", metavar="LINK",
                   help="URDF files: the chain's last link (default: the one leaf)")
    s.add_argument("--package-dir", action="append", metavar="PKG=DIR",
                   help="URDF files: package://PKG/... meshes lie in DIR (repeatable; "
                        "default: found from the URDF's own folder)")


def add_numerical_option(s: Any) -> None:
    """``--numerical KEY=VALUE``: built-in 14's options for any robot file."""
    s.add_argument("--numerical", action="append", metavar="KEY=VALUE",
                   help="built-in 14's options over the robot file's [numerical] table "
                        "(repeatable): tol_trans=MM, tol_rot=DEG, iterations=N, "
                        "restarts=N, seed=N, weights=[..], mask=[..]")


def numerical_options(robot: Robot, args: Any) -> Robot:
    """``robot`` with the ``--numerical`` options of ``args`` (if any)."""
    pairs = getattr(args, "numerical", None)
    if not pairs:
        return robot
    from ._robot_dict import numerical_from_pairs

    return robot.replace(numerical={**robot.numerical,
                                    **numerical_from_pairs(pairs, robot.dofs)})


def link_options(args: Any) -> dict[str, Any]:
    """The URDF options the user gave (none for a TOML or yaml file)."""
    out: dict[str, Any] = {k: v for k in ("base_link", "tip_link")
                           if (v := getattr(args, k, None))}
    pairs = getattr(args, "package_dir", None)
    if pairs:
        dirs = {}
        for pair in pairs:
            pkg, eq, folder = pair.partition("=")
            if not eq or not pkg or not folder:
                raise UsageError(f"--package-dir {pair!r}: expected PKG=DIR, e.g. "
                                 "--package-dir kuka_kr6_support=/ws/src/kuka_kr6_support")
            if not Path(folder).is_dir():
                raise UsageError(f"--package-dir {pair!r}: {folder} is not a folder")
            dirs[pkg] = folder
        out["package_dirs"] = dirs
    return out


def finite_float(text: str) -> float:
    """argparse type: a finite number (``inf`` and ``nan`` are refused, naming the option)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return v


def joints_to_internal(robot: Robot, values: Sequence[float], option: str = "--q"
                       ) -> np.ndarray:
    """deg/mm from the command line -> rad/mm; ``option`` names the option in messages."""
    if len(values) != robot.dofs:
        raise UsageError(f"{robot.name} has {robot.dofs} axes; {option} needs {robot.dofs} "
                         f"values, got {len(values)}")
    v = np.asarray(values, dtype=np.float64)
    if not np.all(np.isfinite(v)):
        raise UsageError(f"{option}: every joint value must be a finite number, got "
                         f"{list(map(float, values))}")
    return v * np.where(robot.rotary, RAD, 1.0)


def joints_to_user(robot: Robot, q: np.ndarray) -> np.ndarray:
    """rad/mm -> deg/mm."""
    return np.asarray(q) * np.where(robot.rotary, DEG, 1.0)


def pose_to_user(T: np.ndarray) -> list[float]:
    v = frame_to_xyzabc(T)
    v[3:] *= DEG
    return [float(x) for x in v]


def fmt_vec(v: Sequence[float], width: int = 10, prec: int = 3) -> str:
    """Fixed-point numbers; values that round to zero print as 0 (no "-0.000")."""
    tiny = 0.5 * 10.0**-prec
    return " ".join(f"{(0.0 if abs(x) < tiny else x):{width}.{prec}f}" for x in v)


def json_safe(obj: Any) -> Any:
    """``obj`` with numpy values as Python ones and every NaN / inf float as ``None``
    (JSON has no NaN or Infinity)."""
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def emit_json(obj: dict[str, Any]) -> None:
    """One JSON object on standard output; non-finite numbers become ``null``."""
    sys.stdout.write(json.dumps(json_safe(obj), allow_nan=False) + "\n")


class Progress:
    """Progress of a long run on standard error, shown once the run has taken more than
    :attr:`delay` seconds: a redrawn bar on a terminal, one line per phase otherwise.

    Call it as ``progress(phase, done, total)`` (the callback of ``check_kinematics``: a
    phase is a property name there); ``phases`` lists them all (for "k/n"), ``verb`` and
    ``unit`` make the line ("checking ok-means-reached (2/9, 100 examples)"). Use it as a
    context manager, or call :meth:`close`, to end the bar's line.
    """

    delay: float = 1.0

    def __init__(self, verb: str, unit: str, phases: Sequence[str] = (), *,
                 quiet: bool = False, stream: TextIO | None = None, tty: bool | None = None,
                 delay: float | None = None) -> None:
        self.verb, self.unit, self.phases, self.quiet = verb, unit, list(phases), quiet
        if delay is not None:
            self.delay = delay
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(self.stream.isatty()) if tty is None else tty
        self.start = time.monotonic()
        self.done: dict[str, int] = {}
        self.logged: set[str] = set()
        self.drawn = False

    def __call__(self, phase: str, done: int, total: int) -> None:
        if self.quiet or self.done.get(phase) == done:
            return
        self.done[phase] = done
        if time.monotonic() - self.start < self.delay:
            return
        n = len(self.phases) or 1
        k = self.phases.index(phase) if phase in self.phases else 0
        of = f"{k + 1}/{n}, " if n > 1 else ""
        if self.tty:
            frac = (k + (done / total if total else 1.0)) / n
            self.stream.write(f"\r[{'#' * int(30 * frac):<30}] {self.verb} {phase:<24} "
                              f"{done:>5}/{total}" + (f" ({k + 1}/{n})" if n > 1 else ""))
            self.drawn = True
        elif phase not in self.logged:  # a log, not a redrawn bar
            self.logged.add(phase)
            self.stream.write(f"{self.verb} {phase} ({of}{total} {self.unit})\n")
        self.stream.flush()

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
