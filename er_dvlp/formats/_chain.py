"""The chain form of the ``mdh`` and ``chain`` descriptions (used by the robot loader).

Every description runs ``base @ pre``, then per joint ``Motion_i(m_i) @ Post_i``. For a
modified-DH (Craig) table, ``T(i-1, i) = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``:
``pre`` is the first row's ``Rx(alpha_0) Tx(a_0)`` and ``Post_i`` is ``Tz(d_i)`` (R) or
``Rz(theta_i)`` (T) followed by the next row's ``Rx Tx``. For a chain (the URDF model),
joint i has an origin (4x4, mm) and an axis u_i; an alignment frame A_i (``A_i e_z = u_i``)
turns the motion into one about / along local z: ``origin_i @ A_i @ Rz(m) @ A_i^T``, so
``pre = origin_1 @ A_1`` and ``Post_i = A_i^T @ origin_{i+1} @ A_{i+1}`` (the last one
``A_n^T @ tip``, the fixed joints after the last moving one).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..frames import RAD, rob_kin_rot, trans, xyzabc_to_frame

if TYPE_CHECKING:
    from .._robot_file import _Reader
    from ..robot import Joint, Robot

__all__ = ["align", "chain_tip", "pre_frame", "read_chain_joint", "with_posts"]

Array = NDArray[np.float64]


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


def chain_tip(robot: Robot) -> Array:
    """The fixed frame [mm] from the last joint's frame to the TIP of a ``chain`` robot."""
    last = robot.joints[-1]
    assert last.unit is not None and last.post is not None
    return align(last.unit) @ np.asarray(last.post)


def read_chain_joint(r: _Reader, fixed: Array, common: Sequence[str]
                     ) -> tuple[Array, Array | None, tuple[float, float, float] | None]:
    """One ``[[joints]]`` table of a ``chain`` file, after the fixed frame ``fixed`` [mm]
    gathered since the last moving joint. Returns the new fixed frame and, for a moving
    joint, its origin (read-only 4x4) and unit axis; ``(fixed, None, None)`` for a fixed
    joint."""
    table = r.table
    jt = r.string("type", "R")
    if jt not in ("R", "T", "fixed"):
        raise r.err("type", f"must be 'R' (rotation), 'T' (translation) or 'fixed', got {jt!r}")
    r.only(("type", "xyz", "rpy", "abc") if jt == "fixed"
           else ("type", "xyz", "rpy", "abc", "axis", *common))
    if "rpy" in table and "abc" in table:
        raise r.err("abc", "give rpy (URDF: R = Rz(y) Ry(p) Rx(r)) or abc "
                    "(R = Rz(A) Ry(B) Rx(C)), not both")
    xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
    abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
    if "rpy" in table:
        abc = r.vector("rpy", 3)[::-1]
    fixed = fixed @ xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))
    if jt == "fixed":
        return fixed, None, None
    u = np.array(r.vector("axis", 3, (0.0, 0.0, 1.0)))
    if np.linalg.norm(u) < 1e-9:
        raise r.err("axis", f"must be a non-zero vector, got {u.tolist()}")
    unit = tuple((u / np.linalg.norm(u)).tolist())
    fixed.setflags(write=False)
    return np.eye(4), fixed, unit  # type: ignore[return-value]
