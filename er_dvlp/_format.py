"""Formatting and argument helpers shared by the command line, the tutorial runner and the
conformance report: a low module (it imports neither the host nor the CLI).

Units: the user sees mm and degrees; the API holds mm and radians.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ErDvlpError
from .frames import DEG, RAD, frame_to_xyzabc
from .robot import Robot, load_robot

__all__ = [
    "SHIPPED_ROBOTS",
    "UsageError",
    "emit_json",
    "fmt_vec",
    "joints_to_internal",
    "joints_to_user",
    "open_robot",
    "pose_to_user",
    "resolve_robot",
]

ROOT = Path(__file__).resolve().parents[1]
SHIPPED_ROBOTS = ROOT / "tutorial" / "robots"


class UsageError(ErDvlpError):
    """Bad command-line input (exit 2)."""


def resolve_robot(arg: str) -> Path:
    """A robot file path, or the stem of a shipped robot (``kr125_dh``)."""
    p = Path(arg)
    if p.exists():
        return p
    for cand in (SHIPPED_ROBOTS / arg, SHIPPED_ROBOTS / f"{arg}.toml"):
        if cand.exists():
            return cand
    return p  # load_robot reports "no such file" with the path the user gave


def open_robot(arg: str) -> Robot:
    return load_robot(resolve_robot(arg))


def joints_to_internal(robot: Robot, values: Sequence[float]) -> np.ndarray:
    """deg/mm from the command line -> rad/mm."""
    if len(values) != robot.dofs:
        raise UsageError(f"{robot.name} has {robot.dofs} axes; --q needs {robot.dofs} values, "
                         f"got {len(values)}")
    scale = np.where(robot.rotary, RAD, 1.0)
    return np.asarray(values, dtype=np.float64) * scale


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


def emit_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")
