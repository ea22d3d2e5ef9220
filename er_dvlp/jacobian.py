"""Geometric Jacobian, velocity mapping both ways and singularity measures.

``J`` is ``(..., 6, dofs)``: rows vx vy vz (TIP linear velocity, mm per unit of joint
value) and wx wy wz (angular velocity, rad per unit), all in base coordinates. For
joint i with unit axis w_i through o_i (base coordinates, before its motion):
rotary ``[w_i x (p_tip - o_i); w_i]``, prismatic ``[w_i; 0]``, times the joint
direction because ``theta = direction * q - offset``. The Jacobian comes from the compiled
chain kernels of the forward kinematics (er_dvlp/_kernels/chain.py, jacobian.py).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from .robot import Robot

__all__ = [
    "cartesian_velocity",
    "condition_number",
    "forward_and_jacobian",
    "geometric_jacobian",
    "joint_velocity",
    "manipulability",
]

Array = NDArray[np.float64]


def geometric_jacobian(robot: Robot, q: ArrayLike) -> Array:
    """The TIP's geometric Jacobian ``(..., 6, dofs)`` in base coordinates."""
    return robot.jacobian(q)


def forward_and_jacobian(robot: Robot, q: ArrayLike) -> tuple[Array, Array]:
    """TIP frames ``(..., 4, 4)`` and Jacobians ``(..., 6, dofs)`` from one chain run
    (the compiled chain kernels; NaN for a joint vector with an inf or NaN entry)."""
    tip, _, J = robot._kernel(q, False, True)  # type: ignore[attr-defined]
    return tip, J


def cartesian_velocity(J: ArrayLike, dq: ArrayLike) -> Array:
    """``D = J @ Dq``: joint velocities ``(..., dofs)`` -> twist ``(..., 6)``."""
    return (np.asarray(J, dtype=np.float64) @ np.asarray(dq, dtype=np.float64)[..., None])[..., 0]


def joint_velocity(J: ArrayLike, twist: ArrayLike, rcond: float = 1e-10) -> Array:
    """``Dq = J^-1 @ D``, with the Moore-Penrose pseudo-inverse where dofs != 6 or J is
    singular (least squares for dofs < 6, least norm for dofs > 6)."""
    Jp = np.linalg.pinv(np.asarray(J, dtype=np.float64), rcond=rcond)
    return (Jp @ np.asarray(twist, dtype=np.float64)[..., None])[..., 0]


def manipulability(J: ArrayLike) -> Array:
    """Yoshikawa's measure ``sqrt(det(J J^T))`` (0 at a singularity).

    Mixes units (mm and rad) as every such measure does; compare values of one robot.
    """
    J = np.asarray(J, dtype=np.float64)
    return np.sqrt(np.maximum(0.0, np.linalg.det(J @ np.swapaxes(J, -1, -2))))


def condition_number(J: ArrayLike) -> Array:
    """Ratio of largest to smallest singular value (inf at a singularity)."""
    s = np.linalg.svd(np.asarray(J, dtype=np.float64), compute_uv=False)
    with np.errstate(divide="ignore"):
        return np.where(s[..., -1] > 0, s[..., 0] / s[..., -1], np.inf)
