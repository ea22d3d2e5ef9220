"""Glue between a compiled solver and the host's single and batch calls, and the
tolerances the closed-form solvers share."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._kernels import _parallel as parallel
from .._kernels import load
from ..context import current
from ..errors import KinematicsError
from ..robot import Robot

__all__ = ["REACH_TOL", "kernel_functions", "kernel_params", "line_meet", "put_joint_data",
           "run_kernel",
           "single_and_batch",
           "targets"]

#: Reach tolerance of the closed-form solvers 15, 17, 18 and 19 [mm], one absolute figure for
#: every robot and description: a target whose wrist centre lies farther than this
#: beyond the arm's reach (the arm triangle, or the arm plane's offset b from axis 1) is
#: Unreach. One that lies beyond by less is solved stretched (Singular) and misses by at
#: most this much: a tenth of the OK tolerance (1e-6 mm), leaving room for rounding.
REACH_TOL = 1e-7

_F64 = np.dtype(np.float64)


def kernel_params(robot: Robot, key: str, build: Callable[[], NDArray[np.float64]]
                  ) -> NDArray[np.float64]:
    """A solver kernel's parameter array of ``robot``, built once (``build()``) and kept
    in the robot's cache under ``key``: one dictionary look-up a call after that."""
    P = robot._cache.get(key)
    if P is None:
        P = robot.cached(key, build)
    return P  # type: ignore[no-any-return]


def put_joint_data(P: NDArray[np.float64], K: Any, robot: Robot) -> None:
    """Write the joint data a kernel reads into its parameter array P at the offsets of
    kernel module K: directions, offsets, DH bias, travel ranges (and rotary flags)."""
    n = robot.dofs
    P[K.P_DIR:K.P_DIR + n] = robot.directions
    P[K.P_OFF:K.P_OFF + n] = robot.offsets
    P[K.P_BIAS:K.P_BIAS + n] = robot._bias  # type: ignore[attr-defined]
    P[K.P_LO:K.P_LO + n] = robot.lower
    P[K.P_HI:K.P_HI + n] = robot.upper
    if hasattr(K, "P_ROT"):
        P[K.P_ROT:K.P_ROT + n] = robot.rotary
    P.setflags(write=False)


def run_kernel(K: Any, T: NDArray[np.float64], P: NDArray[np.float64],
               q: NDArray[np.float64] | None = None, w: NDArray[np.int64] | None = None
               ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The answers of targets ``T (n, 4, 4)`` by kernel module K (``CONFIGS``, ``DOFS``,
    ``GRAIN``, ``solve``, ``solve_range``) into ``q (n, CONFIGS, DOFS)`` and ``w (n,
    CONFIGS)``, allocated here unless given (C-contiguous).

    A batch of more than one chunk (``K.GRAIN`` targets) runs on the batch threads
    (:func:`er_dvlp._kernels._parallel.run`: one region per batch, chunks taken
    dynamically); the answers are bit for bit those of one thread."""
    n = T.shape[0]
    if q is None or w is None:
        q = np.empty((n, K.CONFIGS, K.DOFS))
        w = np.empty((n, K.CONFIGS), dtype=np.int64)
    if n <= K.GRAIN:
        K.solve(T, P, q, w)
    else:
        if q.shape != (n, K.CONFIGS, K.DOFS) or w.shape != (n, K.CONFIGS):
            raise ValueError(f"q must be ({n}, {K.CONFIGS}, {K.DOFS}) and w ({n}, {K.CONFIGS})")
        solve_range = K.solve_range
        parallel.run(n, lambda i0, i1: solve_range(T, P, q, w, i0, i1), K.GRAIN)
    return q, w


def targets(robot: Robot, bTt: Any, number: int) -> NDArray[np.float64]:
    """``bTt`` as float64 ``(N, 4, 4)`` for solver ``number``'s kernel, or a
    KinematicsError (the kernel reads 4 x 4 entries of every target: the shape is
    checked here)."""
    T = bTt if type(bTt) is np.ndarray and bTt.dtype == _F64 else np.asarray(bTt, np.float64)
    if T.ndim != 3 or T.shape[1] != 4 or T.shape[2] != 4:
        raise KinematicsError(f"{robot.name}: solver {number} takes targets (N, 4, 4), "
                              f"got shape {T.shape}")
    return T


BatchSolver = Callable[[Robot, NDArray[np.float64]], tuple[NDArray[np.float64],
                                                            NDArray[np.int64]]]
#: ``kernel_of(robot) -> (K, P)``: a solver's kernel module and the robot's parameter
#: array (a KinematicsError for a robot the solver does not take).
KernelOf = Callable[[Robot], tuple[Any, NDArray[np.float64]]]


def single_and_batch(solve: BatchSolver, kernel_of: KernelOf | None = None
                     ) -> tuple[Callable[..., None], Callable[..., Any]]:
    """``inverse(bTt)`` (EASY-ROB style, fills the context) and ``inverse_batch(T)``, both
    through the one batch function ``solve(robot, T (N, 4, 4))`` (one target is N = 1).

    ``kernel_of`` (solvers with a kernel of :func:`run_kernel`'s form) is kept as
    ``inverse_batch.kernel_of``: the host resolves it once per robot and then calls the
    kernel itself, with its own checked targets and result arrays."""

    def inverse(bTt: NDArray[np.float64]) -> None:
        ctx = current()
        q, w = solve(ctx.robot, np.asarray(bTt, dtype=np.float64)[None])
        k = ctx.configs
        ctx.q[:] = q[0, :k]
        ctx.warnings[:] = w[0, :k]

    def inverse_batch(T: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        return solve(current().robot, T)

    inverse_batch.kernel_of = kernel_of  # type: ignore[attr-defined]
    return inverse, inverse_batch


def kernel_functions(kernel: str, number: int, build: Callable[[Robot], NDArray[np.float64]]
                     ) -> tuple[Callable[[Robot], NDArray[np.float64]], KernelOf, BatchSolver]:
    """The three functions of a solver with one compiled kernel (``er_dvlp._kernels.<kernel>``,
    of :func:`run_kernel`'s form) and a parameter array ``build(robot)``:

    - ``params(robot)``: the parameter array, built once per robot (read-only);
    - ``kernel_of(robot) -> (K, P)``: the kernel module and that array (a KinematicsError
      for a robot outside the family, from ``build``);
    - ``solve(robot, bTt (N, 4, 4)) -> (q (N, CONFIGS, DOFS), warnings (N, CONFIGS))``:
      every configuration of N targets (base -> TIP, mm; joints in rad or mm), one target
      a batch of one."""
    key = f"{kernel}-kernel"

    def params(robot: Robot) -> NDArray[np.float64]:
        return kernel_params(robot, key, lambda: build(robot))

    def kernel_of(robot: Robot) -> tuple[Any, NDArray[np.float64]]:
        return load(kernel), params(robot)

    def solve(robot: Robot, bTt: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        P = params(robot)
        return run_kernel(load(kernel), targets(robot, bTt, number), P)

    for f, what in ((params, "parameter array"), (kernel_of, "kernel and parameters"),
                    (solve, "every configuration of a batch of targets")):
        f.__doc__ = f"Solver {number}'s {what} (:func:`er_dvlp.solvers._common.kernel_functions`)."
    return params, kernel_of, solve


def line_meet(o1: NDArray[np.float64], w1: NDArray[np.float64], o2: NDArray[np.float64],
              w2: NDArray[np.float64]) -> NDArray[np.float64]:
    """Midpoint of the closest points of two non-parallel lines (a point ``o`` and a
    direction ``w`` each): where two axes meet, as the solvers read them [mm]."""
    n = np.cross(w1, w2)
    nn = n @ n
    d = o2 - o1
    t1 = np.cross(d, w2) @ n / nn
    t2 = np.cross(d, w1) @ n / nn
    return 0.5 * ((o1 + t1 * w1) + (o2 + t2 * w2))  # type: ignore[no-any-return]
