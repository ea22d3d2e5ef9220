"""The sampling box of a robot: where the kit draws joint vectors (the strategies and
the singular-pose search both start from it). Units: rad and mm."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..robot import Robot

__all__ = ["sampling_box"]

Array = NDArray[np.float64]


def sampling_box(robot: Robot) -> tuple[Array, Array]:
    """The travel ranges, with +-pi (rotary) or +-1000 mm (linear) where unlimited."""
    lo = np.where(np.isfinite(robot.lower), robot.lower,
                  np.where(robot.rotary, -np.pi, -1000.0))
    hi = np.where(np.isfinite(robot.upper), robot.upper,
                  np.where(robot.rotary, np.pi, 1000.0))
    return lo, hi
