"""Built-in 15 - Standard RRR:RRR: the inverse of a robot described by a ``[standard]``
table (Rz Ry Ry : Rz Ry Rz), 8 configurations, from its lengths (the kernel of 17)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..hookspecs import hookimpl
from ..robot import Robot
from . import opw
from ._common import single_and_batch

NUMBER = 15
NAME = "Standard RRR:RRR"
CONFIG_LABELS = opw.CONFIG_LABELS

Array = NDArray[np.float64]


def _standard(robot: Robot) -> None:
    if robot.kinematics != "standard":
        raise KinematicsError(
            f"{robot.name} is described as {robot.kinematics!r}; {NUMBER} ({NAME}) solves "
            "robots with a [standard] table; use 17 for any ortho-parallel arm")


def solve(robot: Robot, T: Array) -> tuple[Array, NDArray[np.int64]]:
    """:func:`er_dvlp.solvers.opw.solve` for a robot with a ``[standard]`` table."""
    _standard(robot)
    return opw.solve(robot, T)


def kernel_of(robot: Robot) -> tuple[Any, Array]:
    """:func:`er_dvlp.solvers.opw.kernel_of` for a robot with a ``[standard]`` table."""
    _standard(robot)
    return opw.kernel_of(robot)


inverse, inverse_batch = single_and_batch(solve, kernel_of)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=8,
                     inverse_batch=inverse_batch, labels=CONFIG_LABELS)
