"""Built-in 14 - Numerical Inv.Kin + Data: damped least squares from the current joints.

Works for any robot the host can describe (2 to 7+ axes, rotary and linear), one
configuration: it iterates from the current joints (``inq_q_solut()``, set with
``host.move_to``), so it finds the solution nearest to where the robot is; only if that
start fails does it try further starts.

Options (robot file ``[numerical]``, or :class:`NumericalOptions`):

| option | default | meaning |
|---|---|---|
| ``tol_rot`` | 0.1 deg | orientation tolerance (EASY-ROB's default) |
| ``tol_trans`` | 0.1 mm | position tolerance (EASY-ROB's default) |
| ``iterations`` | 50 | iterations per start (at most) |
| ``weights`` | 1 per joint | 0..1: 0 = the joint never moves, 0.5 = half steps |
| ``mask`` | 1 1 1 1 1 1 | per Cartesian DOF x y z rx ry rz (base frame): 0 = ignored |
| ``restarts`` | 100 (7+ axes: 300) | further starts from random joints in the ranges |
| ``seed`` | 0 | seed of those starts (the same sequence for every target: see below) |

Each step is a Levenberg-Marquardt step on the weighted, masked analytic Jacobian
(rotation rows scaled by the robot's size so mm and rad weigh alike), accepted only if it
reduces the error; the solver converges quadratically near the solution, so tighter
tolerances (0.001 mm, 0.001 deg) cost a few more iterations. A start is given up early
when it stalls (no step reduces the error) or progresses too slowly (the squared error
does not halve in 10 iterations: a local minimum, where a fresh start is cheaper). The
iteration itself is free (clamping at the limits stalls it); its result is brought into
the travel ranges (the +-360 deg alternative, then clipped onto the limits) and judged
again by the forward kinematics; a result clipped by a hair (<= 0.1 rad or mm) is
iterated once more with the joints on their limits held. A target is ``WARN_OK`` only if
the forward kinematics of the joints returned lies within both tolerances and inside the
ranges; otherwise it is ``WARN_UNREACH`` with the reason. It never reports success off
target.

Each target is solved on its own in a compiled kernel (er_dvlp/_kernels/numerical.py);
the restart points are one fixed random sequence seeded by ``seed`` (the same for every
target), so a batch gives exactly (bit for bit) the answers of one-by-one calls, whatever
else is in the batch, and an answer does not hang on the target's last bits. The default
restarts (100, or 300 for arms of 7 or more axes, whose joint limits and self-motion make
starts fail more often) solve every one of 10,000 random reachable targets of the
KR 125/2, a UR5, a Panda and an iiwa from zero joints (tests/test_numerical_kernel.py);
a start that fails costs about 10 iterations (the progress window), so the restarts cost
time only on hard and unreachable targets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._kernels import load
from ..context import current, info_line_msg
from ..errors import KinematicsError
from ..frames import DEG, RAD
from ..hookspecs import NUMERICAL, SolverProfile, hookimpl
from ..robot import Robot
from ..warnings import Warn

__all__ = ["NAME", "NUMBER", "PROFILE", "NumericalOptions", "NumericalResult", "solve",
           "tolerance"]

NUMBER = 14
NAME = "Numerical Inv.Kin + Data"
#: default further starts (6 axes or fewer; 7 or more)
RESTARTS, RESTARTS_7 = 100, 300

Array = NDArray[np.float64]


@dataclass(frozen=True)
class NumericalOptions:
    """Tolerances [rad, mm], iteration limit, joint weights, mask, restarts (see module)."""

    tol_rot: float = 0.1 * RAD
    tol_trans: float = 0.1
    iterations: int = 50
    weights: tuple[float, ...] | None = None
    mask: tuple[float, ...] = (1.0,) * 6
    restarts: int | None = None  # None: 100, or 300 for 7 or more axes
    seed: int = 0

    def __post_init__(self) -> None:
        from .._robot_dict import MAX_ITERATIONS, MAX_RESTARTS, MAX_SEED

        def bad(what: str) -> KinematicsError:
            return KinematicsError(f"numerical solver 14: {what}")

        for name in ("tol_rot", "tol_trans"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or \
                    not (math.isfinite(v) and v > 0):
                raise bad(f"{name} must be a finite number > 0, got {v!r}")
        for name, lo, hi in (("iterations", 1, MAX_ITERATIONS), ("restarts", 0, MAX_RESTARTS),
                             ("seed", 0, MAX_SEED)):
            v = getattr(self, name)
            if v is None and name == "restarts":  # None: the default for the arm's axes
                continue
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or not lo <= v <= hi:
                raise bad(f"{name} must be an integer {lo} .. {hi}, got {v!r}")
        if len(self.mask) != 6 or any(x not in (0.0, 1.0) for x in self.mask) or \
                not any(self.mask):
            raise bad(f"mask must be 6 entries of 1 (used) or 0 (masked out), at least one "
                      f"1 (all 0 would 'reach' any target), got {self.mask!r}")
        if self.weights is not None and (
                any(not 0.0 <= x <= 1.0 for x in self.weights) or not any(self.weights)):
            raise bad(f"weights must be 0..1 each, at least one > 0, got {self.weights!r}")

    def restarts_for(self, dofs: int) -> int:
        """The further starts for an arm of ``dofs`` axes (the default when None)."""
        if self.restarts is not None:
            return int(self.restarts)
        return RESTARTS_7 if dofs >= 7 else RESTARTS

    @classmethod
    def from_robot(cls, robot: Robot, **overrides: Any) -> NumericalOptions:
        """The robot file's ``[numerical]`` table, with keyword overrides."""
        return replace(cls(**dict(robot.numerical)), **overrides)


class NumericalResult:
    """Per target: joints ``q (N, dofs)``, whether it converged (OK), iterations over all
    starts, residuals (masked; mm and rad, from the forward kinematics of ``q``) and the
    reason (built when read)."""

    __slots__ = ("_reasons", "_starts", "_stats", "converged", "iterations", "q",
                 "residual_rot", "residual_trans")

    def __init__(self, q: Array, stats: Array, iterations_per_start: int, starts: int):
        self.q = q
        self._stats = stats
        self.converged: NDArray[np.bool_] = stats[:, 0] != 0.0
        self.iterations: NDArray[np.int64] = stats[:, 1].astype(np.int64)
        self.residual_trans: Array = stats[:, 2]  # mm
        self.residual_rot: Array = stats[:, 3]  # rad
        self._starts = (iterations_per_start, starts)
        self._reasons: tuple[str, ...] | None = None

    @property
    def warnings(self) -> NDArray[np.int64]:
        return np.where(self.converged, int(Warn.OK), int(Warn.UNREACH)).astype(np.int64)

    @property
    def reasons(self) -> tuple[str, ...]:
        """Per target "converged" or why not (iterations, starts, residuals)."""
        if self._reasons is None:
            its, starts = self._starts
            self._reasons = tuple(
                "converged" if ok else
                f"no convergence in {its} iterations x {starts} start(s): residual "
                f"{t:.3g} mm / {r * DEG:.3g} deg (target out of reach or too few restarts)"
                for ok, t, r in zip(self.converged.tolist(), self.residual_trans.tolist(),
                                    self.residual_rot.tolist(), strict=True))
        return self._reasons


def _size(robot: Robot) -> float:
    """The robot's size [mm] that scales rotation rows: the TIP's distance from the
    base origin at zero joints, at least 100 mm."""
    return robot.cached("numerical.size", lambda: max(100.0, float(np.linalg.norm(
        robot.forward(np.zeros(robot.dofs))[:3, 3]))))


def solve(robot: Robot, bTt: ArrayLike, q0: ArrayLike,
          options: NumericalOptions | None = None) -> NumericalResult:
    """Solve N targets ``(N, 4, 4)`` (base -> TIP) from ``q0`` ``(dofs,)`` or ``(N, dofs)``.

    Each target is solved on its own in the compiled kernel (er_dvlp/_kernels/numerical.py),
    its restart points seeded by ``options.seed`` and the target itself: a batch gives
    exactly (bit for bit) the answers of one-by-one calls.
    """
    if robot.kinematics == "plugin":
        raise KinematicsError(f"{robot.name}: solver {NUMBER} needs the robot's own forward "
                              "kinematics; a 'plugin' robot brings its inverse with it")
    opt = options or robot.cached("numerical.options",
                                  lambda: NumericalOptions.from_robot(robot))
    dofs = robot.dofs
    T = np.ascontiguousarray(bTt, dtype=np.float64)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise KinematicsError(f"{robot.name}: solver {NUMBER} takes targets (N, 4, 4), "
                              f"got {T.shape}")
    n = T.shape[0]
    q_start = np.asarray(q0, dtype=np.float64)
    if q_start.shape == (dofs,):
        q_start = q_start.reshape(1, dofs) if n == 1 else np.broadcast_to(q_start, (n, dofs))
    if q_start.shape != (n, dofs):
        raise KinematicsError(f"{robot.name}: start joints must be ({dofs},) or ({n}, {dofs}), "
                              f"got {q_start.shape}")
    q, stats = load("numerical").solve(robot._packed, T, np.ascontiguousarray(q_start),  # type: ignore[attr-defined]
                                       _kernel_params(robot, opt))
    return NumericalResult(q, stats, opt.iterations, opt.restarts_for(dofs) + 2)


def _kernel_params(robot: Robot, opt: NumericalOptions) -> Array:
    """The kernel's parameter vector for these options (checked once per robot and
    options): weights, lower and upper travel limits [rad or mm], mask, tol_trans [mm],
    tol_rot [rad], size [mm], iterations, restarts, seed."""
    table = robot.cached("numerical.params", dict)
    try:
        params = table.get(opt)
    except TypeError:  # options holding a list (unhashable): not cached
        params = table = None
    if params is None:
        dofs = robot.dofs
        w = np.ones(dofs) if opt.weights is None else np.asarray(opt.weights, float)
        if w.shape != (dofs,):
            raise KinematicsError(f"{robot.name}: {dofs} joint weights needed, got {w.size}")
        mask = np.asarray(opt.mask, dtype=np.float64)
        if mask.shape != (6,):
            raise KinematicsError(f"mask needs 6 entries (x y z rx ry rz), got {mask.size}")
        if not 0 <= opt.seed < 2**53:
            raise KinematicsError(f"seed must be 0 .. 2**53 - 1, got {opt.seed}")
        params = np.concatenate([w, robot.lower, robot.upper, mask, [
            opt.tol_trans, opt.tol_rot, _size(robot), opt.iterations, opt.restarts_for(dofs),
            opt.seed]]).astype(np.float64)
        params.setflags(write=False)
        if table is not None:
            table[opt] = params
    return params  # type: ignore[no-any-return]


def _message(res: NumericalResult) -> str:
    """The message window's line for the first target."""
    ok, its, t, r = res._stats[0].tolist()
    return (f"{NUMBER}: {'converged' if ok else res.reasons[0]} after {int(its)} iterations, "
            f"residual {t:.2e} mm / {r * DEG:.2e} deg")


def inverse(bTt: Array) -> None:
    ctx = current()
    res = solve(ctx.robot, bTt[None], ctx.q_solut)
    for k in range(ctx.configs):  # every configuration gets the one solution
        ctx.q[k] = res.q[0]
        ctx.warnings[k] = res.warnings[0]
    info_line_msg(_message(res))


def inverse_batch(T: Array) -> tuple[Array, NDArray[np.int64]]:
    ctx = current()
    res = solve(ctx.robot, T, ctx.q_solut)
    if len(T) == 1:  # one target (the host's single call): the message window as inverse
        info_line_msg(_message(res))
    k = max(ctx.configs, 1)
    return (np.repeat(res.q[:, None], k, axis=1), np.repeat(res.warnings[:, None], k, axis=1))


def tolerance(robot: Robot) -> tuple[float, float]:
    """14's own promise for ``robot`` ``(mm, rad)``: the robot file's ``[numerical]``
    tolerances (0.1 mm / 0.1 deg by default); rad is inf when the mask leaves a
    rotation out (positions only, as ``er-dvlp ik`` judges it)."""
    opt = NumericalOptions.from_robot(robot)
    rad = opt.tol_rot if all(opt.mask[3:]) else math.inf
    return float(opt.tol_trans), float(rad)


#: the conformance kit's profile of 14: numerical, its own tolerance, from the current joints
PROFILE = SolverProfile(NUMERICAL, tolerance=tolerance, uses_current_joints=True)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=1, inverse_batch=inverse_batch,
             profile=PROFILE)
