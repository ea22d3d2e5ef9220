"""Glue between a compiled solver and the host's single and batch calls, and the
tolerances the closed-form solvers share."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..context import current
from ..robot import Robot

__all__ = ["REACH_TOL", "register_builtin", "single_and_batch"]

#: Reach tolerance of the closed-form solvers 15, 17 and 19 [mm], one absolute figure for
#: every robot and description: a target whose wrist centre lies farther than this
#: beyond the arm's reach (the arm triangle, or the arm plane's offset b from axis 1) is
#: Unreach. One that lies beyond by less is solved stretched (Singular) and misses by at
#: most this much: a tenth of the OK tolerance (1e-6 mm), leaving room for rounding.
REACH_TOL = 1e-7

BatchSolver = Callable[[Robot, NDArray[np.float64]], tuple[NDArray[np.float64],
                                                            NDArray[np.int64]]]


def single_and_batch(solve: BatchSolver) -> tuple[Callable[..., None], Callable[..., Any]]:
    """``inverse(bTt)`` (EASY-ROB style, fills the context) and ``inverse_batch(T)``, both
    through the one batch function ``solve(robot, T (N, 4, 4))`` (one target is N = 1)."""

    def inverse(bTt: NDArray[np.float64]) -> None:
        ctx = current()
        q, w = solve(ctx.robot, np.asarray(bTt, dtype=np.float64)[None])
        k = ctx.configs
        ctx.q[:] = q[0, :k]
        ctx.warnings[:] = w[0, :k]

    def inverse_batch(T: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        return solve(current().robot, T)

    return inverse, inverse_batch


def register_builtin(register: Any, **entry: Any) -> None:
    """``register(**entry)`` with the solver's configuration labels (``labels=``) where
    the registry takes them."""
    try:
        register(**entry)
    except TypeError as exc:  # TODO(lead): drop this fallback once register takes labels=
        if "labels" not in str(exc):
            raise
        entry.pop("labels")
        register(**entry)
