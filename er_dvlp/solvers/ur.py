"""Built-in 18 - Universal Robots UR series: closed form for 6R arms with three parallel
axes, 8 configurations.

The family: six rotary axes, axes 2, 3 and 4 parallel (direction n), axes 5 and 6
meeting in one point O5, axis 1 not parallel to n, axis 5 not parallel to n and axis 6
not parallel to axis 5 (the UR3/5/10/16/20/30 and their e-Series, and arms built like
them, with any shoulder offset and any tool). The geometry is read from the robot's own
description (dh, mdh, universal, chain, URDF), once per robot, from its joint axes at
zero motion: no table of named parameters. A robot outside the family is refused with a
KinematicsError that says which condition fails and by how much.

The solution (one compiled kernel, :mod:`er_dvlp._kernels.ur`), per target, with
R06 = R_t R_tip0^T the rotation the six axes must make:

1. O5 from the target (its place in the TIP frame is fixed);
2. axis 1: the motions about n keep ``n . (O5 - O1)`` seen from link 1, which is the
   constant ``n . (O5 - O1)`` at zero motion: ``n . rot(h1, -m1) (O5 - O1) = D1``, two
   roots, shoulder front/back;
3. axis 5: axis 6 keeps its angle to n through the motions about n:
   ``n . rot(h5, m5) h6 = n . rot(h1, -m1) R06 h6``, two roots, wrist no flip/flip;
4. axis 6 turns ``R16^T n`` into ``rot(h5, -m5) n`` about h6 (one root), and what is left
   of the rotation is a turn theta = m2 + m3 + m4 about n;
5. axes 2, 3: a triangle in the plane normal to n (O2 -> O3 -> O4, law of cosines), two
   roots, elbow up/down; m4 = theta - m2 - m3.

Configuration k = 4*shoulder + 2*elbow + wrist, each bit 0 for front / up / no flip.
"Front" turns axis 1 so that the arm plane's direction ``n x h1`` (the sign that holds
at q = 0) points toward O5; "up" puts the elbow on the side of the line O2 -> O4 toward
axis 1's positive direction when the arm reaches to the front; "no flip" is the wrist root
with sin(q5) >= 0 (on the UR family, where q5 = 0 has axis 6 parallel to n).
Warnings: Unreach > SWE Exceed > Singular > OK; the reach tolerance is the absolute
:data:`~er_dvlp.solvers._common.REACH_TOL` (mm).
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

__all__ = ["CONFIG_LABELS", "NAME", "NUMBER", "URGeometry", "geometry", "kernel_of",
           "solve"]

NUMBER = 18
NAME = "Universal Robots UR series"
CONFIG_LABELS = tuple(
    f"{s}, elbow {e}, {w}"
    for s in ("front", "back") for e in ("up", "down") for w in ("no flip", "flip")
)
"""Labels of configurations 0..7."""

Array = NDArray[np.float64]

#: Tolerance of the family checks: sines of angles between axes, and distances as a
#: fraction of the robot's size. A robot off the family by that much is solved as if it
#: were in it: its answers miss by at most a few times 1e-10 x its size (~1e-7 mm),
#: inside the host's OK tolerance (1e-6 mm).
GEOM_TOL = 1e-10
#: Singular when the two roots of the wrist equation, or those of the shoulder equation
#: (times the robot's size, mm), lie closer than this, or |sin q5| (the angle between
#: axis 6 and n) is below it.
SINGULAR_TOL = 1e-6
#: |sin| of the elbow angle below which the arm counts as stretched or folded.
ELBOW_TOL = 1e-5
#: The wrist equation's reach tolerance (dimensionless: a cosine).
ORIENT_TOL = 1e-9


@dataclass(frozen=True)
class URGeometry:
    """The family geometry of one robot, in the base frame at zero motion (mm)."""

    h: Array          # (6, 3) axis directions
    o: Array          # (6, 3) a point on each axis (O1 on axis 1, O2, O3, O4 in one plane
    #                   normal to n, O5 and O6 the point where axes 5 and 6 meet)
    n: Array          # the common direction of axes 2, 3, 4
    signs: Array      # (3,) axis 2, 3, 4 = sign * n
    c_tip: Array      # O5 in the TIP frame
    R_tip0: Array     # TIP rotation at zero motion
    a: Array          # arm plane basis: (a, b, n) right-handed
    b: Array
    L2v: Array        # O2 -> O3 in (a, b)
    L3v: Array        # O3 -> O4 in (a, b)
    sig1: float       # the shoulder root that is "front"
    size: float       # length scale of the tolerances [mm]


def geometry(robot: Robot) -> URGeometry:
    """The robot's geometry (cached on the robot), or a KinematicsError saying why the
    robot is outside the family and by how much."""
    return robot.cached("ur-geometry", lambda: _geometry(robot))  # type: ignore[no-any-return]


def _refuse(robot: Robot, why: str) -> KinematicsError:
    return KinematicsError(
        f"{robot.name} is not a 6R arm with three parallel axes ({why}); solver {NUMBER} "
        "needs axes 2, 3, 4 parallel, axes 5 and 6 meeting in one point, axis 1 and axis 5 "
        "not parallel to axis 2, axis 6 not parallel to axis 5: use 14 (numerical) or a "
        "plugin")


def _angle(u: Array, v: Array) -> str:
    """The angle between two lines of directions u, v (degrees, for messages)."""
    return f"{np.degrees(np.arcsin(min(1.0, float(np.linalg.norm(np.cross(u, v)))))):.3g} deg"


def _geometry(robot: Robot) -> URGeometry:
    if robot.kinematics == "plugin":
        raise _refuse(robot, "its forward kinematics comes from a plugin")
    if robot.dofs != 6:
        raise _refuse(robot, f"it has {robot.dofs} axes, not 6")
    if not robot.rotary.all():
        raise _refuse(robot, "not every axis is rotary")
    bias = robot._bias  # type: ignore[attr-defined]
    q_zero = robot.q_from_theta(-bias)  # zero motion: every m_i = 0
    tip0, before = robot._chain(q_zero, frames=True)
    assert before is not None
    axes = robot._axis  # type: ignore[attr-defined]
    h = np.stack([before[i, :3, int(axes[i])] for i in range(6)])
    h = h / np.linalg.norm(h, axis=1)[:, None]
    po = before[:, :3, 3].copy()
    size = float(max(1.0, np.abs(po - po[0]).max() + np.linalg.norm(tip0[:3, 3] - po[0])))
    tol = GEOM_TOL * size
    n = h[1]
    for i in (2, 3):
        if np.linalg.norm(np.cross(n, h[i])) > GEOM_TOL:
            raise _refuse(robot, f"axes 2 and {i + 1} are not parallel: "
                          f"{_angle(n, h[i])} apart")
    if np.linalg.norm(np.cross(h[0], n)) < GEOM_TOL:
        raise _refuse(robot, "axis 1 is parallel to axes 2, 3, 4")
    if np.linalg.norm(np.cross(h[4], n)) < GEOM_TOL:
        raise _refuse(robot, "axis 5 is parallel to axes 2, 3, 4")
    if np.linalg.norm(np.cross(h[5], h[4])) < GEOM_TOL:
        raise _refuse(robot, "axis 6 is parallel to axis 5")
    # axes 5 and 6 meet: the closest points of the two lines
    m = np.cross(h[4], h[5])
    mm = m @ m
    dd = po[5] - po[4]
    gap = abs(dd @ m) / np.sqrt(mm)
    if gap > tol:
        raise _refuse(robot, f"axes 5 and 6 do not meet: {gap:.3g} mm apart")
    t5 = np.cross(dd, h[5]) @ m / mm
    t6 = np.cross(dd, h[4]) @ m / mm
    O5 = 0.5 * ((po[4] + t5 * h[4]) + (po[5] + t6 * h[5]))
    signs = np.sign(h[1:4] @ n)
    O1 = po[0]
    O2 = po[1]
    O3 = po[2] + ((O2 - po[2]) @ n) * n
    O4 = po[3] + ((O2 - po[3]) @ n) * n
    # the arm plane basis: a along O2 -> O3 where the upper arm has a length
    L2 = O3 - O2
    a = L2 - (L2 @ n) * n
    if np.linalg.norm(a) < tol:
        raise _refuse(robot, f"the upper arm (axis 2 -> axis 3) has no length across the "
                      f"axes: {np.linalg.norm(a):.3g} mm")
    a = a / np.linalg.norm(a)
    b = np.cross(n, a)
    L3 = O4 - O3
    L2v = np.array([L2 @ a, L2 @ b])
    L3v = np.array([L3 @ a, L3 @ b])
    if np.hypot(*L3v) < tol:
        raise _refuse(robot, f"the forearm (axis 3 -> axis 4) has no length across the "
                      f"axes: {np.hypot(*L3v):.3g} mm")
    tipinv = _inv_frames(tip0)
    c_tip = (tipinv @ np.append(O5, 1.0))[:3]
    # "front" at q = 0: the sign of (n x h1) . (O5 - O1) there
    tip_q0, before_q0 = robot._chain(np.zeros(6), frames=True)
    assert before_q0 is not None
    n_q0 = before_q0[1, :3, int(axes[1])]
    n_q0 = n_q0 / np.linalg.norm(n_q0)
    O5_q0 = (tip_q0 @ np.append(c_tip, 1.0))[:3]
    front = np.cross(n_q0, h[0]) @ (O5_q0 - O1)
    sig1 = -1.0 if front < -tol else 1.0
    o = np.stack([O1, O2, O3, O4, O5, O5])
    return URGeometry(h, o, n, signs, c_tip, tip0[:3, :3].copy(), a, b, L2v, L3v, sig1,
                      size)


def _params(robot: Robot) -> Array:
    """The geometry as the kernel's parameter array (layout: er_dvlp._kernels.ur)."""
    g = geometry(robot)  # a robot outside the family is refused before any compile
    K = load("ur")
    P = np.zeros(K.NP)
    h1, h5, h6, n = g.h[0], g.h[4], g.h[5], g.n
    P[K.P_CTIP:K.P_CTIP + 3] = g.c_tip
    P[K.P_K:K.P_K + 9] = g.R_tip0.T.ravel()
    P[K.P_O1:K.P_O1 + 3] = g.o[0]
    P[K.P_H1:K.P_H1 + 3] = h1
    P[K.P_N:K.P_N + 3] = n
    P[K.P_HN] = h1 @ n
    P[K.P_HXN:K.P_HXN + 3] = np.cross(h1, n)
    P[K.P_D1] = n @ (g.o[4] - g.o[0])
    P[K.P_O21:K.P_O21 + 3] = g.o[1] - g.o[0]
    P[K.P_T45:K.P_T45 + 3] = g.o[4] - g.o[3]
    P[K.P_A:K.P_A + 3] = g.a
    P[K.P_B:K.P_B + 3] = g.b
    P[K.P_L2V:K.P_L2V + 2] = g.L2v
    P[K.P_L3V:K.P_L3V + 2] = g.L3v
    P[K.P_L2], P[K.P_L3] = np.hypot(*g.L2v), np.hypot(*g.L3v)
    delta = float(np.arctan2(g.L3v[1], g.L3v[0]) - np.arctan2(g.L2v[1], g.L2v[0]))
    P[K.P_DELTA], P[K.P_CDELTA], P[K.P_SDELTA] = delta, np.cos(delta), np.sin(delta)
    P[K.P_H5:K.P_H5 + 3] = h5
    P[K.P_H6:K.P_H6 + 3] = h6
    # n . rot(h5, m5) h6 = A5 cos m5 + B5 sin m5 + C5
    c5 = (n @ h5) * (h5 @ h6)
    A5 = n @ h6 - c5
    B5 = n @ np.cross(h5, h6)
    P[K.P_A5], P[K.P_B5], P[K.P_C5] = A5, B5, c5
    eta = np.arctan2(np.linalg.norm(np.cross(n, h5)), n @ h5)
    gamma = np.arctan2(np.linalg.norm(np.cross(h5, h6)), h5 @ h6)
    P[K.P_AL5], P[K.P_AL5B] = abs(eta - gamma), eta + gamma
    P[K.P_SIG1] = g.sig1
    # "no flip": the root with sin(q5) >= 0 in joint values (at a generic kappa)
    m5 = np.arctan2(B5, A5) + 1.0
    q5 = robot.directions[4] * (m5 - robot._bias[4] + robot.offsets[4])  # type: ignore[attr-defined]
    P[K.P_SIG5] = 1.0 if np.sin(q5) >= 0.0 else -1.0
    P[K.P_S2:K.P_S2 + 3] = g.signs
    P[K.P_SING] = SINGULAR_TOL * g.size
    P[K.P_REACH] = REACH_TOL
    P[K.P_OREACH] = ORIENT_TOL
    put_joint_data(P, K, robot)
    return P


params, kernel_of, solve = kernel_functions("ur", NUMBER, _params)


inverse, inverse_batch = single_and_batch(solve, kernel_of)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=8,
             inverse_batch=inverse_batch, labels=CONFIG_LABELS)
