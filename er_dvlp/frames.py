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
first use), ~1 us a call where numpy's fixed cost is several; batches take the numpy
code. The two paths give the same values to rounding.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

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


def _f64(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=np.float64)


_F64 = np.dtype(np.float64)
#: Types of one number that the scalar shortcuts take (np.float64 is a float subclass,
#: but its arithmetic is slower than float's: it is converted first).
_NUM = frozenset({float, int, np.float64, np.float32, np.int64, np.int32})
_EYE4 = np.eye(4)
_helpers = None


def _hk():  # type: ignore[no-untyped-def]
    """The helper kernels (numba), imported on first use."""
    global _helpers
    if _helpers is None:
        from ._kernels import load

        _helpers = load("helpers")
    return _helpers


def _frame1(A: object) -> bool:
    """True for one float64 4x4 array (the compiled single-frame shortcut)."""
    return type(A) is np.ndarray and A.dtype == _F64 and A.shape == (4, 4)  # type: ignore[attr-defined]


def rot(axis: int, angle: ArrayLike) -> Array:
    """Elementary rotation ``(..., 3, 3)`` about ``axis`` (0=x, 1=y, 2=z) by ``angle`` rad."""
    if axis not in (0, 1, 2):
        raise ValueError(f"axis must be ROT_X, ROT_Y or ROT_Z (0, 1, 2), got {axis!r}")
    t = _f64(angle)
    c, s = np.cos(t), np.sin(t)
    R = np.zeros((*t.shape, 3, 3))
    u, v = (axis + 1) % 3, (axis + 2) % 3
    R[..., axis, axis] = 1.0
    R[..., u, u] = c
    R[..., v, v] = c
    R[..., v, u] = s
    R[..., u, v] = -s
    return R


def _frame_from(R: Array, p: Array | None = None) -> Array:
    T = np.zeros((*R.shape[:-2], 4, 4))
    T[..., :3, :3] = R
    if p is not None:
        T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def rob_kin_rot(axis: int, angle: ArrayLike) -> Array:
    """EASY-ROB's ``rob_kin_rot(ROT_Z, angle, &R)``: a frame rotating about one axis.

    Returns ``(..., 4, 4)`` with zero position.
    """
    if type(angle) in _NUM and axis in (0, 1, 2) and type(axis) is not bool:
        c, s = math.cos(angle), math.sin(angle)  # type: ignore[arg-type]
        T = _EYE4.copy()
        u, v = (axis + 1) % 3, (axis + 2) % 3
        T[u, u] = c
        T[v, v] = c
        T[v, u] = s
        T[u, v] = -s
        return T
    return _frame_from(rot(axis, angle))


def trans(x: ArrayLike = 0.0, y: ArrayLike = 0.0, z: ArrayLike = 0.0) -> Array:
    """Pure translation frame(s) ``(..., 4, 4)`` by (x, y, z) mm."""
    p = np.stack(np.broadcast_arrays(_f64(x), _f64(y), _f64(z)), axis=-1)
    return _frame_from(np.broadcast_to(np.eye(3), (*p.shape[:-1], 3, 3)).copy(), p)


def _rotation_part(R: ArrayLike) -> Array:
    R = _f64(R)
    if R.shape[-2:] == (4, 4):
        return R[..., :3, :3]
    if R.shape[-2:] == (3, 3):
        return R
    raise FrameError(f"expected a (..., 3, 3) rotation or (..., 4, 4) frame, got shape {R.shape}")


def R_mal_R(A: ArrayLike, B: ArrayLike) -> Array:
    """Rotation product ``R_A @ R_B`` as a frame with zero position (EASY-ROB ``R_mal_R``)."""
    if _frame1(A) and _frame1(B):
        return _hk().mul_rot(A, B)  # type: ignore[no-any-return]
    return _frame_from(_rotation_part(A) @ _rotation_part(B))


def T_mal_T(A: ArrayLike, B: ArrayLike) -> Array:
    """Frame product ``A @ B`` (EASY-ROB ``T_mal_T``)."""
    if _frame1(A) and _frame1(B):
        return _hk().mul(A, B)  # type: ignore[no-any-return]
    return _f64(A) @ _f64(B)


def invT(T: ArrayLike) -> Array:
    """Inverse of homogeneous frame(s): ``[R^T, -R^T p]``."""
    if _frame1(T):
        return _hk().inv(T)  # type: ignore[no-any-return]
    T = _f64(T)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return _frame_from(Rt, -(Rt @ T[..., :3, 3:4])[..., 0])


def mul_invT_T(A: ArrayLike, B: ArrayLike) -> Array:
    """``A^-1 @ B`` without a general inverse (EASY-ROB ``mul_invT_T``)."""
    if _frame1(A) and _frame1(B):
        return _hk().mul_inv(A, B)  # type: ignore[no-any-return]
    A = _f64(A)
    B = _f64(B)
    Rt = np.swapaxes(A[..., :3, :3], -1, -2)
    out = np.zeros(np.broadcast_shapes(A.shape, B.shape))
    out[..., :3, :3] = Rt @ B[..., :3, :3]
    out[..., :3, 3] = (Rt @ (B[..., :3, 3] - A[..., :3, 3])[..., None])[..., 0]
    out[..., 3, 3] = 1.0
    return out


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
        return _hk().frame_to_vec(R, i, j, k)  # type: ignore[no-any-return]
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
        return _hk().vec_to_frame(vec, i, j, k)  # type: ignore[no-any-return]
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
    One pass of a compiled kernel over the frames, ~1 us for one frame.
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
    :func:`check_frame` accepted (e <= 1e-6) does before it is solved. Newton's iteration
    ``R <- (R + R^-T) / 2`` in a compiled kernel, 2 or 3 steps there; a rotation part that
    is not finite, singular or mirrored (det <= 0) raises :class:`FrameError`.
    """
    A = T if type(T) is np.ndarray and T.dtype == _F64 else _f64(T)  # type: ignore[union-attr]
    if A.ndim < 2 or A.shape[-2:] != (4, 4):
        raise FrameError(f"orthonormalize: expected shape (..., 4, 4), got {A.shape}")
    out, bad = _hk().orthonormalize(A[None] if A.ndim == 2 else A.reshape(-1, 4, 4))
    if bad >= 0:
        at = f" (first at index {tuple(int(x) for x in np.unravel_index(bad, A.shape[:-2]))})" \
            if A.ndim > 2 else ""
        raise FrameError(f"orthonormalize: a rotation part is not finite, singular or "
                         f"mirrored (det <= 0){at}: no rotation is near it")
    return out[0] if A.ndim == 2 else out.reshape(A.shape)


# --- triangle helpers --------------------------------------------------------------


def _scalars(*xs: object) -> bool:
    """True if every x is one finite Python or numpy number (the ``math`` shortcut)."""
    for x in xs:
        if type(x) not in _NUM or not math.isfinite(x):  # type: ignore[arg-type]
            return False
    return True


def _sssa1(x: float, y: float, z: float) -> float:
    """:func:`sssa` for one finite triangle, the same operations in Python floats."""
    if x <= abs(y - z):
        return 0.0
    if x >= y + z:
        return math.pi
    big, small = (y, z) if y >= z else (z, y)
    mu = x - (big - small) if small >= x else small - (big - x)
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    if den == 0.0:  # sides below ~1e-154 underflow: NaN, as the array path
        return math.nan
    return 2.0 * math.atan(math.sqrt(max(num, 0.0) / den))


def sssa(a: ArrayLike, b: ArrayLike, c: ArrayLike) -> Array:
    """Angle [rad] opposite side ``a`` of the triangle with sides a, b, c.

    Kahan's formula for needle-like triangles, accurate to rounding also where the
    triangle is nearly flat (a stretched or folded arm), where the law of cosines,
    ``acos((b^2 + c^2 - a^2) / 2bc)``, loses half the digits. Sides that form no
    triangle give 0 (``a <= |b - c|``, folded; this rule wins) or pi (``a >= b + c``,
    stretched), as EASY-ROB does: the caller checks reach first and flags
    ``WARN_UNREACH`` (tutorial stage 01). A NaN side gives NaN. Three scalars give a
    Python float (plain ``math``, < 1 us), arrays an array.
    """
    if _scalars(a, b, c):
        return _sssa1(float(a), float(b), float(c))  # type: ignore[arg-type,return-value]
    x, y, z = np.broadcast_arrays(_f64(a), _f64(b), _f64(c))
    big, small = np.maximum(y, z), np.minimum(y, z)  # Kahan: angle C opposite c = x
    mu = np.where(small >= x, x - (big - small), small - (big - x))
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    with np.errstate(divide="ignore", invalid="ignore"):
        ang = 2.0 * np.arctan(np.sqrt(np.maximum(num, 0.0) / den))
    ang = np.where(x >= y + z, np.pi, ang)  # no triangle: stretched
    ang = np.where(x <= np.abs(y - z), 0.0, ang)  # no triangle: folded
    return np.where(np.isnan(x) | np.isnan(y) | np.isnan(z), np.nan, ang)


def ssa(a: ArrayLike, b: ArrayLike, alpha: ArrayLike) -> Array:
    """Angle [rad] opposite side ``b``, from sides a, b and the angle ``alpha`` opposite a.

    Law of sines, the acute solution (the ambiguous case's other answer is pi minus it);
    the sine ``b sin(alpha) / a`` is clipped to [-1, 1] (no such triangle: +-pi/2; a = 0
    and b sin(alpha) = 0: 0). A NaN input gives NaN. Scalars in, a Python float out.
    """
    if _scalars(a, b, alpha):
        num = float(b) * math.sin(alpha)  # type: ignore[arg-type]
        if a != 0:
            sv = num / float(a)  # type: ignore[arg-type]
        elif num == 0:
            sv = 0.0
        else:
            sv = math.copysign(math.inf, num) * math.copysign(1.0, a)  # type: ignore[arg-type]
        return math.asin(min(1.0, max(-1.0, sv)))  # type: ignore[return-value]
    a, b, alpha = _f64(a), _f64(b), _f64(alpha)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = b * np.sin(alpha) / a
    s = np.where(np.isnan(a) | np.isnan(b) | np.isnan(alpha), np.nan,
                 np.nan_to_num(s, nan=0.0))
    return np.arcsin(np.clip(s, -1.0, 1.0))


def sas(b: ArrayLike, c: ArrayLike, alpha: ArrayLike) -> Array:
    """Side opposite the angle ``alpha`` [rad] enclosed by sides b and c (law of cosines,
    never below 0). A NaN input gives NaN. Scalars in, a Python float out."""
    if _scalars(b, c, alpha):
        b1, c1 = float(b), float(c)  # type: ignore[arg-type]
        return math.sqrt(max(0.0, b1 * b1 + c1 * c1 - 2.0 * b1 * c1 * math.cos(alpha)))  # type: ignore[arg-type,return-value]
    b, c, alpha = _f64(b), _f64(c), _f64(alpha)
    return np.sqrt(np.maximum(0.0, b * b + c * c - 2.0 * b * c * np.cos(alpha)))


def parallel_trapezoid(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike
                       ) -> tuple[Array, Array, Array]:
    """Angles and height of the trapezoid with parallel sides ``a`` (base) and ``c`` and
    legs ``b``, ``d`` (the linkage of a parallelogram-driven arm when a == c).

    Returns ``(alpha, delta, h)``: the base angles [rad] between a and b and between a
    and d, and the height. From the triangle (a - c, b, d) with :func:`sssa`; for
    a == c (a parallelogram) the angles are not fixed by the sides: NaN.
    """
    a, b, c, d = (_f64(x) for x in (a, b, c, d))
    e = a - c
    with np.errstate(invalid="ignore"):
        alpha = np.where(np.abs(e) > 0, sssa(d, np.abs(e), b), np.nan)
        delta = np.where(np.abs(e) > 0, sssa(b, np.abs(e), d), np.nan)
    flip = e < 0  # the top is longer: the legs lean outward
    alpha = np.where(flip, np.pi - alpha, alpha)
    delta = np.where(flip, np.pi - delta, delta)
    return alpha, delta, b * np.sin(alpha)


def vec_angle(u: ArrayLike, v: ArrayLike) -> Array:
    """Angle [rad] between vectors ``(..., 3)``, 0..pi, precise near 0 and pi."""
    u, v = _f64(u), _f64(v)
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), (u * v).sum(axis=-1))


# --- travel ranges -------------------------------------------------------------------

RANGE_EPS = 1e-9


def travel_range_alternative(
    q: ArrayLike, lo: ArrayLike, hi: ArrayLike, rotary: ArrayLike
) -> tuple[Array, NDArray[np.bool_]]:
    """Bring joint values into their travel ranges where a +-360 deg alternative allows.

    ``q`` is ``(..., dofs)`` joint values [rad or mm]; ``lo``, ``hi`` and ``rotary`` are
    ``(dofs,)``. A value already inside its range is kept. A rotary value outside is
    replaced by the alternative ``q + k*2pi`` nearest to ``lo`` from above if that one
    lies inside (a 270 deg range admits 135 deg as +135 or -225). Returns the adjusted
    values and a bool ``(..., dofs)`` array, True where the joint lies inside its range.
    """
    q = _f64(q)
    lo = _f64(lo)
    hi = _f64(hi)
    rot_mask = np.asarray(rotary, dtype=bool)
    inside = (q >= lo - RANGE_EPS) & (q <= hi + RANGE_EPS)
    if inside.all():
        return q, inside
    out = q.copy()
    idx = np.nonzero(~inside & rot_mask & np.isfinite(lo))  # rotary joints outside
    if idx[0].size:
        v = q[idx]
        low = np.broadcast_to(lo, q.shape)[idx]
        high = np.broadcast_to(hi, q.shape)[idx]
        two_pi = 2.0 * np.pi
        alt = low + np.mod(v - low, two_pi)
        # a value a hair below lo + 2pi*k wraps to ~lo + 2pi: also try that one - 2pi
        alt = np.where(alt - two_pi >= low - RANGE_EPS, alt - two_pi, alt)
        ok = alt <= high + RANGE_EPS
        sel = tuple(i[ok] for i in idx)
        out[sel] = alt[ok]
        inside = inside.copy()
        inside[sel] = True
    return out, inside
