"""The chain form of any robot, read from the robot's own description (for the writers)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..frames import rob_kin_rot, trans
from ..robot import Robot, _post_frame, _pre_frame

__all__ = ["ChainForm", "chain_form", "motion_frame"]

Array = NDArray[np.float64]


def motion_frame(motion: str, value: float) -> Array:
    """``Rx .. Tz`` of ``value`` [rad or mm] as a 4x4 frame."""
    axis = "xyz".index(motion[1])
    if motion[0] == "R":
        return rob_kin_rot(axis, value)
    t = [0.0, 0.0, 0.0]
    t[axis] = value
    return trans(*t)


@dataclass(frozen=True)
class ChainForm:
    """``start`` = base @ pre; per joint the frame ``origins[i]`` from the previous joint's
    frame (the world for joint 1, base included) to this joint's frame, in which it moves
    about / along ``axes[i]`` (a coordinate axis, +-1 times e_x, e_y or e_z: the joint
    direction is folded in, so the motion value is the joint value q); ``tip`` from the last
    joint's frame to the TIP. ``posts[i]`` is the frame after joint i of the description
    relative to the joint's own moved frame (``Post_i``), for placing bodies."""

    origins: tuple[Array, ...]
    axes: tuple[Array, ...]
    rotary: tuple[bool, ...]
    tip: Array
    posts: tuple[Array, ...]


def chain_form(robot: Robot, fold_joint: bool = True) -> ChainForm:
    """Joint frames with the constant part of every motion (table theta/d, offset) folded
    in, so that joint i's frame moves by its joint value q_i about/along ``axes[i]``.

    With ``fold_joint=False`` only the table's theta/d is folded in: joint i's frame moves
    by its model value ``theta_i = direction * q_i - offset_i`` about/along ``+e``."""
    if robot.kinematics == "plugin":
        raise KinematicsError(f"{robot.name}: a 'plugin' robot's forward kinematics is the "
                              "plugin's own; it has no description to convert")
    bias = robot._bias  # type: ignore[attr-defined]
    prev = np.asarray(robot.base, float) @ _pre_frame(robot)
    origins, axes, posts = [], [], []
    for j, b in zip(robot.joints, bias, strict=True):
        # m = direction * q - offset + bias: the constant part joins the origin
        const = float(b) - j.offset if fold_joint else float(b)
        origins.append(prev @ motion_frame(j.motion, const))
        e = np.zeros(3)
        e[j.axis] = float(j.direction) if fold_joint else 1.0
        axes.append(e)
        prev = _post_frame(j)
        posts.append(prev)
    return ChainForm(tuple(origins), tuple(axes), tuple(j.rotary for j in robot.joints),
                     prev, tuple(posts))
