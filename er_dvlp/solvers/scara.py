"""Built-in 19 - Bosch TurboSCARA SR series: closed form for RRTR SCARAs, 2 configurations.

Any 4-axis robot whose axes 1, 2 and 4 turn about, and axis 3 slides along, one common
direction (the Bosch SR series, and SCARAs in general). The geometry is read from the
robot's own description once: the arm lengths (axis 1 -> axis 2 -> axis 4 in the plane
perpendicular to the axes), the height at zero stroke, the stand (bT0), offsets and
directions. A SCARA can turn its tool only about the vertical: a target whose approach
is tilted against it more than 1e-6 rad is Unreach (nothing is silently projected).

Configuration 0 is the right arm (the forearm turned counter-clockwise from the upper
arm, seen from above: the elbow right of the line base -> tool), 1 the left arm. The
solution runs in one compiled kernel (:mod:`er_dvlp._kernels.scara`); the reach tolerance
is the absolute :data:`~er_dvlp.solvers._common.REACH_TOL` (mm).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._kernels import load
from ..errors import KinematicsError
from ..frames import _inv_frames
from ..hookspecs import hookimpl
from ..robot import Robot
from ._common import (
    REACH_TOL,
    kernel_functions,
    put_joint_data,
    single_and_batch,
)
from .opw import GEOM_TOL, _align

__all__ = ["CONFIG_LABELS", "NAME", "NUMBER", "solve"]

NUMBER = 19
NAME = "Bosch TurboSCARA SR series"
CONFIG_LABELS = ("right arm", "left arm")
TILT_TOL = 1e-6

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ScaraGeometry:
    A: Array          # base -> frame of axis 1 with z along the axes
    signs: Array      # (4,) each axis = sign * z
    L1v: Array        # axis 1 -> axis 2 in the plane (x, y)
    L2v: Array        # axis 2 -> the wrist point on axis 4
    c_tip: Array      # the wrist point (on axis 4, at the TIP's height) in the TIP frame
    z0: float         # its height at zero motion
    R_tip0: Array     # TIP rotation at zero motion (in A)
    size: float


def _refuse(robot: Robot, why: str) -> KinematicsError:
    return KinematicsError(
        f"{robot.name} is not an RRTR SCARA ({why}); solver {NUMBER} needs axes 1, 2 and 4 "
        "rotary and axis 3 linear, all along one direction: use 14 (numerical) or a plugin")


def geometry(robot: Robot) -> ScaraGeometry:
    return robot.cached("scara-geometry", lambda: _geometry(robot))  # type: ignore[no-any-return]


def _geometry(robot: Robot) -> ScaraGeometry:
    if robot.kinematics == "plugin":
        raise _refuse(robot, "its forward kinematics comes from a plugin")
    if robot.kinematics == "standard":
        raise _refuse(robot, "a Standard RRR:RRR robot is a 6-axis arm")
    if robot.dofs != 4:
        raise _refuse(robot, f"it has {robot.dofs} axes, not 4")
    if robot.rotary.tolist() != [True, True, False, True]:
        raise _refuse(robot, "the axis types are not R R T R")
    bias = robot._bias  # type: ignore[attr-defined]
    q_zero = robot.q_from_theta(-bias)
    tip0, before = robot._chain(q_zero, frames=True)
    assert before is not None
    axes = robot._axis  # type: ignore[attr-defined]
    A = before[0] @ _align(int(axes[0]))
    Ainv = _inv_frames(A)
    F = Ainv @ before
    w = np.stack([F[i, :3, int(axes[i])] for i in range(4)])
    signs = w[:, 2].copy()
    if np.abs(np.abs(signs) - 1.0).max() > GEOM_TOL:
        raise _refuse(robot, "its axes are not parallel")
    tipA = Ainv @ tip0
    o4 = F[3, :3, 3]
    size = float(max(1.0, np.abs(F[:, :3, 3]).max() + np.linalg.norm(tipA[:3, 3])))
    # the wrist point: axis 4 at the TIP's height, fixed in the TIP frame
    c = np.array([o4[0], o4[1], tipA[2, 3]])
    c_tip = (_inv_frames(tipA) @ np.append(c, 1.0))[:3]
    L1v = F[1, :2, 3] - F[0, :2, 3]
    L2v = c[:2] - F[1, :2, 3]
    if np.hypot(*L1v) < GEOM_TOL * size or np.hypot(*L2v) < GEOM_TOL * size:
        raise _refuse(robot, "an arm has no length")
    return ScaraGeometry(A, signs, L1v, L2v, c_tip, float(c[2]), tipA[:3, :3], size)


def _params(robot: Robot) -> Array:
    """The geometry as the kernel's parameter array (layout: er_dvlp._kernels.scara)."""
    g = geometry(robot)  # a robot outside the family is refused before any compile
    K = load("scara")
    P = np.zeros(K.NP)
    P[K.P_AINV:K.P_AINV + 12] = _inv_frames(g.A)[:3].ravel()
    P[K.P_CTIP:K.P_CTIP + 3] = g.c_tip
    P[K.P_RTIP0:K.P_RTIP0 + 9] = g.R_tip0.ravel()
    P[K.P_L1V:K.P_L1V + 2] = g.L1v
    P[K.P_L2V:K.P_L2V + 2] = g.L2v
    P[K.P_L1], P[K.P_L2] = float(np.hypot(*g.L1v)), float(np.hypot(*g.L2v))
    P[K.P_DELTA] = float(np.arctan2(g.L2v[1], g.L2v[0]) - np.arctan2(g.L1v[1], g.L1v[0]))
    P[K.P_Z0] = g.z0
    P[K.P_SIGN:K.P_SIGN + 4] = g.signs
    P[K.P_REACH] = REACH_TOL
    P[K.P_TILT] = TILT_TOL
    put_joint_data(P, K, robot)
    return P


params, kernel_of, solve = kernel_functions("scara", NUMBER, _params)


inverse, inverse_batch = single_and_batch(solve, kernel_of)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=2,
                     inverse_batch=inverse_batch, labels=CONFIG_LABELS)
