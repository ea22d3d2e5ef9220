"""Closed-form inverse for 6R arms with an ortho-parallel base and a spherical wrist.

The OPW family (KUKA KR, ABB IRB 2400/6640, Fanuc R-2000, Staubli TX ...): axes 2 and 3
parallel to each other and perpendicular to axis 1, axes 4, 5, 6 meeting in the wrist
centre, in any mounting (the geometry is taken in axis 1's own frame). The geometry is
read from the robot's own description (any of standard, dh, universal), once per robot,
from its link frames at zero motion; there is no table of named parameters to keep in
step with the robot file.

The solution runs in one compiled kernel (:mod:`er_dvlp._kernels.opw`), per target:

1. wrist centre c = bTt applied to its fixed position in the TIP frame;
2. axis 1: c must lie in the arm plane, which sits at the lateral offset b from axis 1:
   ``r cos(psi - alpha - m1) = b`` gives the shoulder front/back pair;
3. axes 2, 3: a triangle in the arm plane (upper arm L2, forearm L3 to the wrist centre),
   law of cosines: the elbow up/down pair;
4. axes 4, 5, 6: the rest of the rotation, decomposed about the wrist's own axes (ZYZ or
   ZYX after a constant change of basis): the wrist flip pair.

Configuration k = 4*shoulder + 2*elbow + wrist, each bit 0 for front / up / no flip.
"Up" means the elbow lies above the line shoulder -> wrist centre; "no flip" means
sin(q5) >= 0 in joint values. Warnings: Unreach > SWE Exceed > Singular > OK; the reach
tolerance is the absolute :data:`~er_dvlp.solvers._common.REACH_TOL` (mm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._kernels import load
from ..errors import KinematicsError
from ..frames import EulerOrder, _inv_frames, rot
from ..robot import Robot
from ._common import REACH_TOL, kernel_functions, line_meet, put_joint_data

__all__ = ["CONFIG_LABELS", "OPWGeometry", "geometry", "kernel_of", "solve"]

Array = NDArray[np.float64]

CONFIG_LABELS = tuple(
    f"{s}, elbow {e}, {w}"
    for s in ("front", "back") for e in ("up", "down") for w in ("no flip", "flip")
)
"""Labels of configurations 0..7."""

#: Relative tolerance (times the robot's size) of the family checks.
GEOM_TOL = 1e-9
#: |sin q5| (ZYZ wrist; |cos q5| for ZYX) below which the wrist is Singular, and the
#: distance of the wrist centre from axis 1, times the robot's size, below which the
#: shoulder is Singular.
SINGULAR_TOL = 1e-6
#: |sin| of the elbow angle below which the arm counts as stretched or folded: the
#: distance shoulder -> wrist resolves the bend only to second order, so the elbow
#: angle (and the wrist position across the arm) is good to ~1e-6 mm only above it.
ELBOW_TOL = 1e-5


@dataclass(frozen=True)
class OPWGeometry:
    """The family geometry of one robot, in frame A (joint 1's frame, z along axis 1)."""

    A: Array              # base -> A
    c_tip: Array          # wrist centre in the TIP frame (3,)
    alpha: float          # angle of u (axis 2 direction, canonical sign) at zero motion
    b: float              # lateral offset of the arm plane from axis 1
    s2: float             # axis 2 = s2 * u
    s3: float             # axis 3 = s3 * u
    P2: Array             # (z, e) coordinates of axis 2 in the arm plane
    L2v: Array            # axis 2 -> axis 3
    L3v: Array            # axis 3 -> wrist centre
    C: Array              # wrist change of basis: C e4 = z, C b5 = y
    order: EulerOrder     # ROT_ZYZ or ROT_ZYX after the change of basis
    s6: float             # C b6 = s6 * (z or x)
    M_tip: Array          # TIP rotation in frame 4 at zero wrist angles
    size: float           # length scale of the tolerances [mm]: |P2| + l2 + l3 + |c_tip|,
    #                       the same in every description of one robot
    R0: Array             # rotation of the frame before axis 1 (the base) (3, 3)
    posts: Array          # constant rotation after each of axes 1..3 (3, 3, 3)
    axes: tuple[int, int, int]  # local axis (0 x, 1 y, 2 z) of the motions of axes 1..3

    @property
    def l2(self) -> float:
        return float(np.hypot(*self.L2v))

    @property
    def l3(self) -> float:
        return float(np.hypot(*self.L3v))


def _align(axis: int) -> Array:
    """Rotation whose z column is the local ``axis`` (cyclic, right-handed)."""
    e = np.eye(3)
    cols = {0: (1, 2, 0), 1: (2, 0, 1), 2: (0, 1, 2)}[axis]
    M = np.eye(4)
    M[:3, :3] = e[:, cols]
    return M


def _dist_to_line(p: Array, o: Array, w: Array) -> float:
    d = p - o
    return float(np.linalg.norm(d - (d @ w) * w))


def geometry(robot: Robot) -> OPWGeometry:
    """The robot's OPW geometry (cached on the robot), or a KinematicsError saying why
    the robot is outside the family."""
    return robot.cached("opw-geometry", lambda: _geometry(robot))  # type: ignore[no-any-return]


#: a robot whose deviation from the family is at most this many times the tolerance is
#: "near" it (a URDF import then says at load why 17 does not apply, and by how much)
NEAR = 1e6


def _refuse(robot: Robot, why: str, off: float | None = None,
            tol: float | None = None) -> KinematicsError:
    """The refusal; ``off`` and ``tol``: how far the robot is from the family and the
    tolerance (the same unit), stated in ``why`` and kept as ``.near``/``.why``."""
    exc = KinematicsError(
        f"{robot.name} is not an ortho-parallel arm with a spherical wrist ({why}); "
        "solver 17 needs axes 2 and 3 parallel to each other and perpendicular to axis 1, "
        "and axes 4, 5, 6 meeting in one point, in any mounting (floor, wall, ceiling, "
        "tilted: the geometry is read in axis 1's own frame): use 14 (numerical) or a "
        "plugin")
    exc.why = why  # type: ignore[attr-defined]
    exc.near = off is not None and tol is not None and off <= NEAR * tol  # type: ignore[attr-defined]
    return exc


def _deg(x: float) -> str:
    return f"{np.degrees(x):.3g} deg"


def _geometry(robot: Robot) -> OPWGeometry:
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
    A = before[0] @ _align(int(axes[0]))
    Ainv = _inv_frames(A)
    F = Ainv @ before  # (6, 4, 4) frames before each motion, in A
    o = F[:, :3, 3]
    w = np.stack([F[i, :3, int(axes[i])] for i in range(6)])
    tipA = Ainv @ tip0
    size = float(max(1.0, np.linalg.norm(tipA[:3, 3]) + np.abs(o).max()))
    tol = GEOM_TOL * size
    z = np.array([0.0, 0.0, 1.0])
    t = f"tolerance {GEOM_TOL:g} rad"
    if abs(w[1] @ z) > GEOM_TOL:
        off = float(np.arcsin(min(1.0, abs(w[1] @ z))))
        raise _refuse(robot, f"axis 2 is {_deg(off)} ({off:.3g} rad) off perpendicular to "
                      f"axis 1; {t}", off, GEOM_TOL)
    if np.linalg.norm(np.cross(w[1], w[2])) > GEOM_TOL:
        off = float(np.arcsin(min(1.0, np.linalg.norm(np.cross(w[1], w[2])))))
        raise _refuse(robot, f"axes 2 and 3 are {_deg(off)} ({off:.3g} rad) off parallel; "
                      f"{t}", off, GEOM_TOL)
    for i in (3, 5):
        if abs(w[i] @ w[4]) > GEOM_TOL:
            off = float(np.arcsin(min(1.0, abs(w[i] @ w[4]))))
            raise _refuse(robot, f"axis 5 is {_deg(off)} ({off:.3g} rad) off perpendicular "
                          f"to axis {i + 1}; {t}", off, GEOM_TOL)
    if np.linalg.norm(np.cross(w[3], w[4])) < GEOM_TOL:
        raise _refuse(robot, "axes 4 and 5 are parallel")
    c = line_meet(o[3], w[3], o[4], w[4])
    dist = [_dist_to_line(c, o[i], w[i]) for i in (3, 4, 5)]
    if max(dist) > tol:
        i = int(np.argmax(dist))
        what = (f"axis 6 is {dist[2]:.3g} mm off the wrist centre (where axes 4 and 5 "
                "meet)" if i == 2 else f"axes 4 and 5 pass {dist[0] + dist[1]:.3g} mm "
                "apart (no wrist centre)")
        raise _refuse(robot, f"{what}; tolerance {tol:.3g} mm", max(dist), tol)
    c_tip = (_inv_frames(tipA) @ np.append(c, 1.0))[:3]

    # canonical sign of u: e = u x z points toward the wrist centre at q = 0
    u = w[1] / np.linalg.norm(w[1])
    tip_q0, before_q0 = robot._chain(np.zeros(6), frames=True)
    assert before_q0 is not None
    c_q0 = (Ainv @ tip_q0 @ np.append(c_tip, 1.0))[:3]
    th = robot.theta(np.zeros(6)) + bias  # motion at q = 0
    h = rot(2, -th[0]) @ c_q0
    h[2] = 0.0
    if np.linalg.norm(h) < tol:  # wrist centre on axis 1 at q = 0: any side will do
        h = np.cross(u, z)
    if np.cross(u, z) @ h < 0:
        u = -u
    e = np.cross(u, z)
    s2 = float(np.sign(w[1] @ u))
    s3 = float(np.sign(w[2] @ u))
    alpha = float(np.arctan2(u[1], u[0]))
    b = float(c @ u)

    def plane(p: Array) -> Array:
        return np.array([p @ z, p @ e])

    P2, P3, W0 = plane(o[1]), plane(o[2]), plane(c)
    L2v, L3v = P3 - P2, W0 - P3
    if np.hypot(*L2v) < tol or np.hypot(*L3v) < tol:
        raise _refuse(robot, "the upper arm or the forearm has no length")

    # wrist: X = Rot_e4(m4) Rot_b5(m5) Rot_b6(m6) in frame 4
    R4 = F[3, :3, :3]
    e4 = np.eye(3)[int(axes[3])]
    b5 = R4.T @ w[4]
    b6 = R4.T @ w[5]
    C = np.stack([np.cross(b5, e4), b5, e4])
    cb6 = C @ b6
    if abs(abs(cb6[2]) - 1.0) < GEOM_TOL:
        order, s6 = EulerOrder.ZYZ, float(np.sign(cb6[2]))
    elif abs(abs(cb6[0]) - 1.0) < GEOM_TOL:
        order, s6 = EulerOrder.ZYX, float(np.sign(cb6[0]))
    else:
        raise _refuse(robot, "axis 6 is neither parallel nor perpendicular to axis 4")
    M_tip = R4.T @ tipA[:3, :3]
    # the arm's rotation chain (axes 1..3) in base coordinates, from the same link frames
    Rb = before[:4, :3, :3]
    posts = np.stack([Rb[i].T @ Rb[i + 1] for i in range(3)])
    size = float(max(1.0, np.hypot(*P2) + np.hypot(*L2v) + np.hypot(*L3v)
                     + np.linalg.norm(c_tip)))
    return OPWGeometry(A, c_tip, alpha, b, s2, s3, P2, L2v, L3v, C, order, s6, M_tip, size,
                       Rb[0].copy(), posts, (int(axes[0]), int(axes[1]), int(axes[2])))


def _params(robot: Robot) -> Array:
    """The geometry as the kernel's parameter array (layout: er_dvlp._kernels.opw)."""
    g = geometry(robot)  # a robot outside the family is refused before any compile
    K = load("opw")
    P = np.zeros(K.NP)
    P[K.P_AINV:K.P_AINV + 12] = _inv_frames(g.A)[:3].ravel()
    P[K.P_CTIP:K.P_CTIP + 3] = g.c_tip
    P[K.P_K:K.P_K + 9] = (g.C @ g.M_tip).T.ravel()
    P[K.P_C:K.P_C + 9] = g.C.ravel()
    P[K.P_P2:K.P_P2 + 2] = g.P2
    P[K.P_L2V:K.P_L2V + 2] = g.L2v
    P[K.P_L3V:K.P_L3V + 2] = g.L3v
    P[K.P_L2], P[K.P_L3] = g.l2, g.l3
    u0 = np.array([np.cos(g.alpha), np.sin(g.alpha)])
    P[K.P_E0:K.P_E0 + 2] = (u0[1], -u0[0])  # u x z, horizontal
    P[K.P_DELTA] = float(np.arctan2(g.L3v[1], g.L3v[0]) - np.arctan2(g.L2v[1], g.L2v[0]))
    P[K.P_CDELTA], P[K.P_SDELTA] = np.cos(P[K.P_DELTA]), np.sin(P[K.P_DELTA])
    P[K.P_ALPHA], P[K.P_B] = g.alpha, g.b
    P[K.P_CALPHA], P[K.P_SALPHA] = np.cos(g.alpha), np.sin(g.alpha)
    P[K.P_Q5PLAIN] = 1.0 if robot.offsets[4] == 0.0 and robot._bias[4] == 0.0 else 0.0
    P[K.P_S2], P[K.P_S3], P[K.P_S6] = g.s2, g.s3, g.s6
    P[K.P_ZYZ] = 1.0 if g.order == EulerOrder.ZYZ else 0.0
    P[K.P_SING] = SINGULAR_TOL * g.size
    P[K.P_REACH] = REACH_TOL
    P[K.P_R0T:K.P_R0T + 9] = g.R0.T.ravel()
    P[K.P_AX:K.P_AX + 3] = g.axes
    P[K.P_POST1T:K.P_POST1T + 9] = g.posts[0].T.ravel()
    P[K.P_POST2T:K.P_POST2T + 9] = g.posts[1].T.ravel()
    P[K.P_C3:K.P_C3 + 9] = (g.C @ g.posts[2].T).ravel()
    put_joint_data(P, K, robot)
    return P


params, kernel_of, solve = kernel_functions("opw", 17, _params)
