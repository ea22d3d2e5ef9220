"""TOML robot files (UTF-8; every key checked by :meth:`er_dvlp.robot.Robot.from_dict`,
errors naming the file and the field)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from ..errors import RobotFileError
from ..robot import Robot
from ._read import decode_text, read_limited

__all__ = ["load_toml"]


def load_toml(path: str | Path, *, allow_outside_plugins: bool = False) -> Robot:
    """A robot from a TOML robot file (see docs/robot-files.md); plugins must lie inside
    the file's folder unless ``allow_outside_plugins``."""
    p = Path(path)
    text = decode_text(p, read_limited(p))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    except RecursionError:
        raise RobotFileError(p, None, "not valid TOML: arrays or tables nested too deeply "
                             "(a robot file needs a few levels)") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    return Robot.from_dict(data, p, allow_outside_plugins=allow_outside_plugins)
