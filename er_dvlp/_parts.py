"""The parts a robot is made of (the bottom of the model): DH rows, joints, the inverse
selection, bodies, and the constant frames of the ``mdh`` and ``chain`` descriptions.

:mod:`er_dvlp.robot` builds the :class:`~er_dvlp.robot.Robot` from them and re-exports
the public classes (``er_dvlp.robot.Joint`` ...); nothing here imports anything of er_dvlp
but frames and errors. Units: mm and rad.

The chain form of the ``mdh`` and ``chain`` descriptions: every description runs
``base @ pre``, then per joint ``Motion_i(m_i) @ Post_i``. For a modified-DH (Craig) table,
``T(i-1, i) = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``: ``pre`` is the first row's
``Rx(alpha_0) Tx(a_0)`` and ``Post_i`` is ``Tz(d_i)`` (R) or ``Rz(theta_i)`` (T) followed by
the next row's ``Rx Tx``. For a chain (the URDF model), joint i has an origin (4x4, mm) and
an axis u_i; an alignment frame A_i (``A_i e_z = u_i``) turns the motion into one about /
along local z: ``origin_i @ A_i @ Rz(m) @ A_i^T``, so ``pre = origin_1 @ A_1`` and
``Post_i = A_i^T @ origin_{i+1} @ A_{i+1}`` (the last one ``A_n^T @ tip``, the fixed joints
after the last moving one).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .frames import rob_kin_rot, trans

__all__ = ["MOTIONS", "STANDARD_KEYS", "STANDARD_MOTIONS", "Array", "Body", "DHParams",
           "DHTable", "InverseSelection", "Joint", "Kinematics", "align", "pre_frame",
           "with_posts"]

Array = NDArray[np.float64]
Kinematics = Literal["standard", "dh", "mdh", "universal", "chain", "plugin"]
MOTIONS = ("Rx", "Ry", "Rz", "Tx", "Ty", "Tz")
STANDARD_MOTIONS = ("Rz", "Ry", "Ry", "Rz", "Ry", "Rz")
STANDARD_KEYS = ("l1x", "l1y", "l1z", "l2x", "l2y", "l2z", "l3x", "l3y", "l3z", "l5z")


@dataclass(frozen=True)
class DHParams:
    """One row of ``inq_rob_dh_activ()`` as written: theta and alfa in rad, d and a in mm.

    In a ``dh`` table (standard) a and alfa lead from joint i to joint i+1; in an ``mdh``
    table (Craig) row i holds a_{i-1} and alpha_{i-1}, which lead from joint i-1 to joint i.
    """

    type: Literal["R", "T"]
    theta: float
    d: float
    a: float
    alfa: float

    @property
    def alpha(self) -> float:
        return self.alfa


class DHTable(tuple):  # type: ignore[type-arg]
    """The rows of ``inq_rob_dh_activ()`` (a tuple of :class:`DHParams`) and
    ``.convention``: ``"dh"`` (standard) or ``"mdh"`` (modified, Craig)."""

    convention: str

    def __new__(cls, rows: Sequence[DHParams], convention: str) -> DHTable:
        t = super().__new__(cls, rows)
        t.convention = convention
        return t


@dataclass(frozen=True)
class Joint:
    """One axis of a robot.

    ``motion`` is the chain motion ("Rx" .. "Tz"; DH, MDH and chain joints move
    about/along z). ``x, y, z`` are universal lengths [mm] (zero otherwise), ``dh`` the DH
    or MDH row as written (None otherwise). ``offset`` [rad or mm], ``direction`` +-1 and
    ``range`` (lo, hi) [rad or mm, joint values] as in the robot file.

    A ``chain`` joint (the URDF model) has ``origin``, the 4x4 frame [mm] from the previous
    joint's frame (the robot base for joint 1) to this joint's frame, fixed joints before it
    folded in, and ``unit``, its axis (unit vector) in that frame. ``post`` is the constant
    frame after the motion for the descriptions where it depends on the next row (``mdh``,
    ``chain``); the loader and ``er_dvlp.formats`` fill it (``with_posts``). ``name``:
    the joint's own name (kept from a URDF, written back by ``convert --to urdf``).
    """

    motion: str
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    dh: DHParams | None = None
    offset: float = 0.0
    direction: int = 1
    range: tuple[float, float] = (-math.inf, math.inf)
    origin: Array | None = field(default=None, compare=False)
    unit: tuple[float, float, float] | None = None
    post: Array | None = field(default=None, compare=False, repr=False)
    #: the joint's own name (a URDF joint's ``name``, a robot file's ``name``), or ""
    name: str = field(default="", compare=False)

    @property
    def rotary(self) -> bool:
        return self.motion[0] == "R"

    @property
    def axis(self) -> int:
        return "xyz".index(self.motion[1])


@dataclass(frozen=True)
class InverseSelection:
    """The robot file's ``[inverse]``: Inverse Kinematic No., Sub_ID, configurations."""

    number: int
    sub_id: int = 0
    configs: int = 1




@dataclass(frozen=True)
class Body:
    """One body: ``mesh`` path, ``axis`` (0 = foot), ``offset`` 4x4 in the axis frame.

    ``offset`` places the mesh's coordinates in the axis frame; its rotation columns may
    carry a scale per mesh axis (a mesh in m scaled to mm: 1000), see
    :func:`split_offset`."""

    name: str
    mesh: Path
    axis: int
    offset: Array
    color: tuple[float, float, float] = (0.7, 0.7, 0.7)

    @property
    def missing(self) -> bool:
        """The mesh file is not there (the robot loaded with a warning; pictures leave the
        body out and say so, distances to it raise :class:`BodyError`)."""
        return not self.mesh.is_file()


def align(u: ArrayLike) -> Array:
    """Rotation frame A (4x4) with ``A e_z = u`` for a unit axis u.

    Exact (entries 0 and +-1) for the coordinate axes; for them and for any u the x column
    is the cyclically next coordinate axis made perpendicular to u, y = z cross x.
    """
    a = np.asarray(u, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = int(np.argmax(np.abs(a)))
    e = np.zeros(3)
    e[(k + 1) % 3] = 1.0
    n = e - (e @ a) * a
    n = n / np.linalg.norm(n)
    A = np.eye(4)
    A[:3, 0] = n
    A[:3, 1] = np.cross(a, n)
    A[:3, 2] = a
    return A


def _readonly(a: Array) -> Array:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _mdh_link(j: Joint) -> Array:
    """``Rx(alpha) Tx(a)`` of an MDH row: the part that leads to its joint."""
    assert j.dh is not None
    return rob_kin_rot(0, j.dh.alfa) @ trans(j.dh.a, 0.0, 0.0)


def pre_frame(kinematics: str, first: Joint) -> Array:
    """``pre`` of an ``mdh`` or ``chain`` robot from its first joint."""
    if kinematics == "mdh":
        return _mdh_link(first)
    assert first.origin is not None and first.unit is not None
    return np.asarray(first.origin) @ align(first.unit)


def with_posts(kinematics: str, joints: Sequence[Joint], tip: ArrayLike | None = None
               ) -> tuple[Joint, ...]:
    """The joints with ``post`` filled (``mdh``: from the next row; ``chain``: from the
    next origin, and ``tip`` (4x4 mm, the fixed frame after the last joint) at the end)."""
    out = []
    n = len(joints)
    for i, j in enumerate(joints):
        if kinematics == "mdh":
            assert j.dh is not None
            own = trans(0.0, 0.0, j.dh.d) if j.rotary else rob_kin_rot(2, j.dh.theta)
            nxt = _mdh_link(joints[i + 1]) if i + 1 < n else np.eye(4)
            post = own @ nxt
        else:
            assert j.unit is not None
            A_T = align(j.unit).T
            if i + 1 < n:
                nj = joints[i + 1]
                assert nj.origin is not None and nj.unit is not None
                post = A_T @ np.asarray(nj.origin) @ align(nj.unit)
            else:
                post = A_T @ (np.eye(4) if tip is None else np.asarray(tip, float))
        out.append(dataclasses.replace(j, post=_readonly(post)))
    return tuple(out)
