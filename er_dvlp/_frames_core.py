"""The core of :mod:`er_dvlp.frames` (import them from there): elementary rotations and
translations, products and inverses of frames, batched over leading axes, with the
one-input shortcuts through the compiled helper kernels. Conventions as in frames: 4x4
float64 frames with columns n, o, a, p; radians; mm.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import FrameError

__all__ = ["R_mal_R", "T_mal_T", "invT", "mul_invT_T", "rob_kin_rot", "rot", "trans"]

Array = NDArray[np.float64]


def _f64(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=np.float64)


_F64 = np.dtype(np.float64)
#: Types of one number that the scalar shortcuts take (np.float64 is a float subclass,
#: but its arithmetic is slower than float's: it is converted first).
_NUM = frozenset({float, int, np.float64, np.float32, np.int64, np.int32})
_EYE4 = np.eye(4)
_helpers = None


def _hk():  # type: ignore[no-untyped-def]
    """The helper kernels (numba), imported on first use. The one-input shortcuts write
    ``(_helpers or _hk())``: once loaded, a global's truth test instead of a call."""
    global _helpers
    if _helpers is None:
        from ._kernels import load

        _helpers = load("helpers")
    return _helpers

# The single-frame shortcuts test ``type(A) is np.ndarray and A.dtype == _F64 and
# A.shape == (4, 4)`` inline (a helper function's call would cost as much as the test),
# allocate the result with np.empty and let the kernel fill it: a kernel's returned
# array costs ~0.4 us of boxing, np.empty ~0.1 us.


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
    if type(A) is np.ndarray and type(B) is np.ndarray and A.dtype == _F64 \
            and B.dtype == _F64 and A.shape == (4, 4) and B.shape == (4, 4):
        out = np.empty((4, 4))
        (_helpers or _hk()).mul_rot(A, B, out)
        return out
    return _frame_from(_rotation_part(A) @ _rotation_part(B))


def T_mal_T(A: ArrayLike, B: ArrayLike) -> Array:
    """Frame product ``A @ B`` (EASY-ROB ``T_mal_T``)."""
    if type(A) is np.ndarray and type(B) is np.ndarray and A.dtype == _F64 \
            and B.dtype == _F64 and A.shape == (4, 4) and B.shape == (4, 4):
        out = np.empty((4, 4))
        (_helpers or _hk()).mul(A, B, out)
        return out
    return _f64(A) @ _f64(B)


def invT(T: ArrayLike) -> Array:
    """Inverse of homogeneous frame(s): ``[R^T, -R^T p]``."""
    if type(T) is np.ndarray and T.dtype == _F64 and T.shape == (4, 4):
        out = np.empty((4, 4))
        (_helpers or _hk()).inv(T, out)
        return out
    return _inv_frames(T)


def _inv_frames(T: ArrayLike) -> Array:
    """:func:`invT` in numpy (what the solvers' geometry uses: it compiles nothing)."""
    T = _f64(T)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return _frame_from(Rt, -(Rt @ T[..., :3, 3:4])[..., 0])


def mul_invT_T(A: ArrayLike, B: ArrayLike) -> Array:
    """``A^-1 @ B`` without a general inverse (EASY-ROB ``mul_invT_T``)."""
    if type(A) is np.ndarray and type(B) is np.ndarray and A.dtype == _F64 \
            and B.dtype == _F64 and A.shape == (4, 4) and B.shape == (4, 4):
        out = np.empty((4, 4))
        (_helpers or _hk()).mul_inv(A, B, out)
        return out
    A = _f64(A)
    B = _f64(B)
    Rt = np.swapaxes(A[..., :3, :3], -1, -2)
    out = np.zeros(np.broadcast_shapes(A.shape, B.shape))
    out[..., :3, :3] = Rt @ B[..., :3, :3]
    out[..., :3, 3] = (Rt @ (B[..., :3, 3] - A[..., :3, 3])[..., None])[..., 0]
    out[..., 3, 3] = 1.0
    return out
