"""Frames and the EASY-ROB matrix helpers, all batched over leading axes.

Conventions (see ``docs/conventions.md``):

* A frame is a 4x4 homogeneous float64 matrix whose columns are n, o, a, p
  (normal, orientation, approach, position). Batches put the batch axes first:
  ``(..., 4, 4)``. A rotation is ``(..., 3, 3)``; where a helper takes a rotation
  it also accepts a frame and uses its upper-left 3x3 block.
* Angles are radians (``RAD`` = pi/180 converts degrees), lengths are the robot
  file's unit (mm).
* Euler/Cardan angles ``(a, b, c)`` in order ``ROT_IJK`` mean the *intrinsic*
  product ``R = R_I(a) @ R_J(b) @ R_K(c)``: ``ROT_ZYZ`` is the wrist of a 6-axis arm,
  ``ROT_ZYX`` is KUKA's A, B, C.

One input, fast: ``sssa``, ``ssa``, ``sas`` and ``rob_kin_rot`` take a shortcut in plain
``math`` for Python or numpy scalars (and return a Python float, or a new 4x4 array), and
``R_mal_R``, ``T_mal_T``, ``mul_invT_T``, ``invT``, ``frame_to_vec_idx``,
``vec_idx_to_frame``, ``check_frame`` and ``orthonormalize`` one for a single float64
frame (or angle vector) through a compiled kernel (``er_dvlp._kernels.helpers``, loaded on
first use), 0.6 - 1.4 us a call where numpy's fixed cost is several; batches take the numpy
code. The two paths give the same values to rounding.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._frames_core import (
    R_mal_R,
    T_mal_T,
    _f64,
    _frame_from,
    _inv_frames,  # noqa: F401  (the solvers take it from here)
    _rotation_part,
    invT,
    mul_invT_T,
    rob_kin_rot,
    rot,
    trans,
)
from ._frames_core import _hk as _core_hk
from ._triangles import (
    parallel_trapezoid,
    sas,
    ssa,
    sssa,
    travel_range_alternative,
    vec_angle,
)
from .errors import FrameError

__all__ = [
    "DEG",
    "RAD",
    "ROT_X",
    "ROT_Y",
    "ROT_Z",
    "EulerOrder",
    "R_mal_R",
    "T_mal_T",
    "abc_to_frame",
    "check_frame",
    "frame_to_abc",
    "frame_to_vec_idx",
    "frame_to_xyzabc",
    "invT",
    "mul_invT_T",
    "orthonormalize",
    "parallel_trapezoid",
    "rob_kin_rot",
    "rot",
    "rotation_angle",
    "sas",
    "ssa",
    "sssa",
    "trans",
    "travel_range_alternative",
    "vec_angle",
    "vec_idx_to_frame",
    "xyzabc_to_frame",
]

Array = NDArray[np.float64]

RAD: float = np.pi / 180.0
"""Degrees to radians: ``180*RAD == pi`` as in EASY-ROB's C code."""
DEG: float = 180.0 / np.pi
"""Radians to degrees."""

ROT_X, ROT_Y, ROT_Z = 0, 1, 2
"""Axis selectors of :func:`rob_kin_rot` (EASY-ROB's ROT_X, ROT_Y, ROT_Z)."""

#: Below this value of |cos b| (Cardan) or |sin b| (Euler) the angles are in gimbal
#: lock and the third angle is set to 0 (see :func:`frame_to_vec_idx`).
GIMBAL_EPS = 1e-12


class EulerOrder(IntEnum):
    """The twelve rotation orders of :func:`frame_to_vec_idx` (intrinsic products)."""

    XYZ = 0
    XZY = 1
    YXZ = 2
    YZX = 3
    ZXY = 4
    ZYX = 5
    XYX = 6
    XZX = 7
    YXY = 8
    YZY = 9
    ZXZ = 10
    ZYZ = 11

    @property
    def axes(self) -> tuple[int, int, int]:
        return tuple("XYZ".index(ch) for ch in self.name)  # type: ignore[return-value]


ROT_XYZ, ROT_XZY, ROT_YXZ, ROT_YZX, ROT_ZXY, ROT_ZYX = (EulerOrder(i) for i in range(6))
_AXES = tuple(o.axes for o in EulerOrder)
ROT_XYX, ROT_XZX, ROT_YXY, ROT_YZY, ROT_ZXZ, ROT_ZYZ = (EulerOrder(i) for i in range(6, 12))
__all__ += [f"ROT_{o.name}" for o in EulerOrder]


_F64 = np.dtype(np.float64)
_helpers = None


def _hk():  # type: ignore[no-untyped-def]
    """The helper kernels (numba), imported on first use (as :mod:`._frames_core` does;
    this module's own global keeps ``(_helpers or _hk())`` one truth test)."""
    global _helpers
    if _helpers is None:
        _helpers = _core_hk()
    return _helpers


def _parity(i: int, j: int, k: int) -> float:
    return 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0


def _angle_about(M: Array, axis: int) -> Array:
    """The angle of a rotation known to be about ``axis``."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    return np.arctan2(M[..., v, u], M[..., u, u])


def frame_to_vec_idx(R: ArrayLike, idx: int | EulerOrder) -> Array:
    """Euler/Cardan angles ``(..., 3)`` [rad] of a rotation in order ``idx``.

    ``R = R_I(a) @ R_J(b) @ R_K(c)`` for ``idx = ROT_IJK``. Ranges: for Cardan orders
    (three different axes) ``b`` in [-pi/2, pi/2]; for Euler orders (``ROT_ZYZ`` ...)
    ``b`` in [0, pi]; ``a`` and ``c`` in (-pi, pi].

    Gimbal-lock rule: where ``|cos b|`` (Cardan) or ``|sin b|`` (Euler) is below
    ``GIMBAL_EPS`` only ``a`` and ``c`` together are defined; then ``c = 0`` and
    ``a`` carries the whole rotation. For the ZYZ wrist this means q6 = 0 at q5 = 0.
    """
    if type(R) is np.ndarray and R.dtype == _F64 and R.shape in ((4, 4), (3, 3)) \
            and type(idx) in (int, EulerOrder) and 0 <= idx < 12:
        i, j, k = _AXES[idx]
        out = np.empty(3)
        (_helpers or _hk()).frame_to_vec(R, i, j, k, out)
        return out
    return _frame_to_vec(R, idx)


def _frame_to_vec(R: ArrayLike, idx: int | EulerOrder) -> Array:
    """:func:`frame_to_vec_idx` in numpy (also what printing a pose uses: commands that
    solve nothing compile nothing)."""
    order = EulerOrder(idx)
    M = _rotation_part(R)
    i, j, k = order.axes
    out = np.empty((*M.shape[:-2], 3))
    if i != k:  # Cardan / Tait-Bryan
        s = _parity(i, j, k)
        cos_b = np.hypot(M[..., i, i], M[..., i, j])
        b = np.arctan2(s * M[..., i, k], cos_b)
        c = np.arctan2(-s * M[..., i, j], M[..., i, i])
        lock = cos_b < GIMBAL_EPS
    else:  # proper Euler
        k = 3 - i - j
        s = _parity(i, j, k)
        sin_b = np.hypot(M[..., i, j], M[..., i, k])
        b = np.arctan2(sin_b, M[..., i, i])
        c = np.arctan2(M[..., i, j], s * M[..., i, k])
        lock = sin_b < GIMBAL_EPS
    c = np.where(lock, 0.0, c)
    # a from what is left once b and c are undone: R_I(a) = R @ (R_J(b) R_K(c))^T.
    # This keeps vec -> frame exact to rounding even next to gimbal lock.
    rest = M @ np.swapaxes(rot(j, b) @ rot(order.axes[2], c), -1, -2)
    out[..., 0] = _angle_about(rest, i)
    out[..., 1] = b
    out[..., 2] = c
    return out


def vec_idx_to_frame(vec: ArrayLike, idx: int | EulerOrder) -> Array:
    """Inverse of :func:`frame_to_vec_idx`: angles ``(..., 3)`` -> frame ``(..., 4, 4)``."""
    if type(vec) is np.ndarray and vec.dtype == _F64 and vec.shape == (3,) \
            and type(idx) in (int, EulerOrder) and 0 <= idx < 12:
        i, j, k = _AXES[idx]
        out = np.empty((4, 4))
        (_helpers or _hk()).vec_to_frame(vec, i, j, k, out)
        return out
    return _vec_to_frame(vec, idx)


def _vec_to_frame(vec: ArrayLike, idx: int | EulerOrder) -> Array:
    """:func:`vec_idx_to_frame` in numpy (also what robot files use: loading a robot
    never compiles anything)."""
    order = EulerOrder(idx)
    v = _f64(vec)
    if v.shape[-1:] != (3,):
        raise FrameError(f"expected angles of shape (..., 3), got {v.shape}")
    i, j, k = order.axes
    return _frame_from(rot(i, v[..., 0]) @ rot(j, v[..., 1]) @ rot(k, v[..., 2]))


def abc_to_frame(abc: ArrayLike) -> Array:
    """KUKA A, B, C [rad] -> rotation frame: ``R = Rz(A) Ry(B) Rx(C)``."""
    return _vec_to_frame(abc, ROT_ZYX)


def frame_to_abc(T: ArrayLike) -> Array:
    """Frame -> KUKA A, B, C [rad] (``ROT_ZYX``; B in [-pi/2, pi/2])."""
    return _frame_to_vec(T, ROT_ZYX)


def xyzabc_to_frame(xyzabc: ArrayLike) -> Array:
    """``(..., 6)`` X Y Z [mm], A B C [rad] -> frame ``(..., 4, 4)``."""
    v = _f64(xyzabc)
    if v.shape[-1:] != (6,):
        raise FrameError(f"a pose X Y Z A B C needs 6 numbers, got shape {v.shape}")
    T = abc_to_frame(v[..., 3:])
    T[..., :3, 3] = v[..., :3]
    return T


def frame_to_xyzabc(T: ArrayLike) -> Array:
    """Frame ``(..., 4, 4)`` -> ``(..., 6)`` X Y Z [mm], A B C [rad]."""
    T = _f64(T)
    return np.concatenate([T[..., :3, 3], frame_to_abc(T)], axis=-1)


def rotation_angle(A: ArrayLike, B: ArrayLike) -> Array:
    """Angle [rad] of the rotation between two frames or rotations, ``(...)``.

    Computed as ``atan2(|skew part|, cos part)`` of ``R_A^T R_B``: exact to rounding
    near 0, where ``arccos((trace - 1) / 2)`` loses half the digits.
    """
    R = np.swapaxes(_rotation_part(A), -1, -2) @ _rotation_part(B)
    s = 0.5 * np.sqrt((R[..., 2, 1] - R[..., 1, 2]) ** 2 + (R[..., 0, 2] - R[..., 2, 0]) ** 2
                      + (R[..., 1, 0] - R[..., 0, 1]) ** 2)
    c = 0.5 * (R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2] - 1.0)
    return np.arctan2(s, c)


_FRAME_ERRORS = {
    1: "contains NaN or inf",
    2: "last row must be (0, 0, 0, 1)",
}


def check_frame(T: ArrayLike, name: str = "frame", tol: float = 1e-6) -> Array:
    """Return ``T`` as float64 ``(..., 4, 4)`` or raise :class:`FrameError`.

    Refused: a wrong shape, NaN or inf, a last row other than (0, 0, 0, 1), and a
    rotation part whose ``R^T R`` differs from identity by more than ``tol`` or whose
    determinant is not +1 within ``tol`` (in that order of precedence over a batch).
    The host's check of inverse targets (at ``tol`` = 1e-6) is the same compiled code;
    one pass over the frames, ~0.7 us for one frame.
    """
    if type(T) is np.ndarray and T.dtype == _F64:
        A = T
    else:
        try:
            A = np.asarray(T, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise FrameError(f"{name}: not a numeric array ({exc})") from None
    if A.ndim < 2 or A.shape[-2:] != (4, 4):
        raise FrameError(f"{name}: expected shape (..., 4, 4), got {A.shape}")
    flat = A[None] if A.ndim == 2 else A.reshape(-1, 4, 4)
    code, first = _hk().check_frames(flat, float(tol))
    if code == 0:
        return A
    if code in _FRAME_ERRORS:
        raise FrameError(f"{name}: {_FRAME_ERRORS[code]}")
    at = ""
    if A.ndim > 2:
        where = np.unravel_index(first, A.shape[:-2])
        at = f" (first at index {tuple(int(x) for x in where)})"
    raise FrameError(
        f"{name}: rotation part is not orthonormal with det +1 within {tol:g}{at}; "
        "build targets with xyzabc_to_frame or re-orthonormalise them (orthonormalize)"
    )


def orthonormalize(T: ArrayLike) -> Array:
    """The frame(s) ``(..., 4, 4)`` with each rotation part replaced by the nearest
    rotation (its orthogonal polar factor, the rotation closest in the Frobenius norm),
    the position kept and the last row set to (0, 0, 0, 1).

    For a rotation part off by e (``R^T R - I`` of size e), the result is orthonormal to
    rounding and moves each entry by about e/2: what re-orthonormalising a target that
    :func:`check_frame` accepted (e <= 1e-6) does before it is solved: the host projects
    with the same compiled code, and passes a rotation already orthonormal to 1e-13 on
    bit for bit, where this function still iterates. Newton's iteration
    ``R <- (R + R^-T) / 2``, 2 or 3 steps there; a rotation part that is not finite,
    singular or mirrored (det <= 0) raises :class:`FrameError`.
    """
    if type(T) is np.ndarray and T.dtype == _F64 and T.shape == (4, 4):  # one frame
        one = np.empty((1, 4, 4))
        if (_helpers or _hk()).orthonormalize(T[None], one) < 0:
            return one[0]  # type: ignore[no-any-return]
    A = T if type(T) is np.ndarray and T.dtype == _F64 else _f64(T)  # type: ignore[union-attr]
    if A.ndim < 2 or A.shape[-2:] != (4, 4):
        raise FrameError(f"orthonormalize: expected shape (..., 4, 4), got {A.shape}")
    out = np.empty(A.shape)
    if A.ndim == 2:
        bad = (_helpers or _hk()).orthonormalize(A[None], out[None])
    else:
        bad = (_helpers or _hk()).orthonormalize(A.reshape(-1, 4, 4), out.reshape(-1, 4, 4))
    if bad >= 0:
        at = f" (first at index {tuple(int(x) for x in np.unravel_index(bad, A.shape[:-2]))})" \
            if A.ndim > 2 else ""
        raise FrameError(f"orthonormalize: a rotation part is not finite, singular or "
                         f"mirrored (det <= 0){at}: no rotation is near it")
    return out
