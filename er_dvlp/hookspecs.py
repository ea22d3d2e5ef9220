"""The hook specification: the documented contract between the host and a plugin.

A plugin is a Python module (a file, a folder of files, or an installed distribution's
``er_dvlp`` entry point) with a function decorated by :data:`hookimpl`::

    import er_dvlp as er

    def inverse(bTt):
        ...                                   # EASY-ROB style or (q, warning) pairs

    @er.hookimpl
    def er_register_kinematics(register):
        register(slot=9, name="DLL #8 my robot", inverse=inverse, configs=8)

Misspelled hook names are an error at load time (``check_pending``), not silence.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pluggy
from numpy.typing import NDArray

__all__ = ["ALL_SOLUTIONS", "CLOSED_FORM", "NUMERICAL",
           "PROJECT", "ForwardFn", "InverseFn", "Register",
           "SolverProfile", "hookimpl", "hookspec"]

PROJECT = "er_dvlp"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)
"""Marker for a plugin's hook implementations: ``@er_dvlp.hookimpl``."""

InverseFn = Callable[[NDArray[np.float64]], "Sequence[tuple[Any, int]] | None"]
"""``inverse(bTt)``: bTt is the read-only 4x4 target, robot base -> TIP (mm)."""
ForwardFn = Callable[[NDArray[np.float64]], NDArray[np.float64]]
"""``forward(q)``: one joint vector ``(dofs,)`` [rad/mm] -> first joint frame -> TIP, 4x4."""
InverseBatchFn = Callable[[NDArray[np.float64]], "tuple[NDArray[np.float64], NDArray[np.int64]]"]
"""``inverse_batch(bTt)``: ``(N, 4, 4)`` -> ``q (N, configs, dofs)``, ``warnings (N, configs)``."""


CLOSED_FORM = "closed-form"
NUMERICAL = "numerical"
#: Every solution of a target from the target alone, in an order that is no label (built-in
#: 16: the solutions of a general 6R arm have no names that hold along every path).
ALL_SOLUTIONS = "all-solutions"


@dataclass(frozen=True)
class SolverProfile:
    """What kind of solver a slot holds, so that the conformance kit runs the properties
    that mean something for it (docs/testing.md, "Kit profiles by solver kind").

    ``kind``
        ``"closed-form"`` (the default: every configuration of a target, from the
        target alone), ``"numerical"`` (one answer, found by iterating from a start) or
        ``"all-solutions"`` (every solution of a target from the target alone, sorted,
        with no label that keeps its meaning along a path).
    ``tolerance``
        ``(mm, rad)``: how close an OK answer is to its target by the solver's own
        promise, or a callable ``tolerance(robot) -> (mm, rad)`` when it depends on the
        robot (built-in 14: the robot file's ``[numerical]`` tolerances); ``rad`` may be
        ``math.inf`` (orientation not solved). None: exact to rounding (the kit's
        1e-6 mm / 1e-6 rad).
    ``uses_current_joints``
        The answer depends on the host's current joints (``inq_q_solut()``,
        ``host.move_to``): the kit restores them before every example and checks that
        the solver follows a path from where the robot stands.
    ``label_of``
        ``label_of(robot, q) -> k``: the configuration whose label joints ``q``
        [rad/mm] carry, computed from the joints alone (a closed form's own definition
        of its labels). Declared, it lets ``stable-labels`` accept a configuration that
        changes branch where its label's defining quantity vanishes at a regular pose
        (a 5-axis arm's "front" where the wrist point crosses axis 1), and the kit
        checks it for meaning: every OK configuration k carries label k, and turning
        axis 1 alone never changes a label. None: every jump of a label is a defect.
    """

    kind: str = CLOSED_FORM
    tolerance: tuple[float, float] | Callable[[Any], tuple[float, float]] | None = None
    uses_current_joints: bool = False
    label_of: Callable[[Any, NDArray[np.float64]], int] | None = None

    def __post_init__(self) -> None:
        if self.kind not in (CLOSED_FORM, NUMERICAL, ALL_SOLUTIONS):
            raise ValueError(f"SolverProfile kind must be {CLOSED_FORM!r}, {NUMERICAL!r} or "
                             f"{ALL_SOLUTIONS!r}, got {self.kind!r}")
        tol = self.tolerance
        if tol is not None and not callable(tol):
            _check_tolerance(tol, "SolverProfile tolerance")
        if self.label_of is not None and not callable(self.label_of):
            raise ValueError(f"SolverProfile label_of must be a function label_of(robot, q) "
                             f"-> configuration, got {self.label_of!r}")

    @property
    def numerical(self) -> bool:
        return self.kind == NUMERICAL

    def tolerance_for(self, robot: Any) -> tuple[float, float] | None:
        """The declared ``(mm, rad)`` for ``robot``, or None (exact to rounding)."""
        tol = self.tolerance
        if tol is None:
            return None
        got = tol(robot) if callable(tol) else tol
        return _check_tolerance(got, "SolverProfile tolerance(robot)")


def _check_tolerance(tol: Any, what: str) -> tuple[float, float]:
    try:
        mm, rad = (float(x) for x in tol)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be (mm, rad), got {tol!r}") from None
    if not (math.isfinite(mm) and mm > 0 and rad > 0 and not math.isnan(rad)):
        raise ValueError(f"{what} must be (mm, rad) above 0 (mm finite), got {tol!r}")
    return mm, rad


class Register(Protocol):
    """The ``register`` callable a plugin receives in :func:`er_register_kinematics`."""

    def __call__(
        self,
        slot: int,
        name: str,
        inverse: InverseFn,
        configs: int,
        forward: ForwardFn | None = None,
        inverse_batch: InverseBatchFn | None = None,
        labels: Sequence[str] | None = None,
        profile: SolverProfile | None = None,
    ) -> None: ...


@hookspec
def er_register_kinematics(register: Register) -> None:
    """Register kinematics solvers by calling ``register`` once per solver.

    :param register: ``register(slot, name, inverse, configs, forward=None,
        inverse_batch=None, labels=None, profile=None)``

        ``slot``
            The Inverse Kinematic No. the solver answers to. 2..13 are the twelve user
            kinematics ("DLL #1" .. "DLL #12"), solved with the host's forward kinematics.
            A slot from 20 to 99 that no built-in holds (14, 15, 16, 17, 18, 19 are built in)
            may also bring ``forward``. A plugin given explicitly (``plugins=``,
            ``--plugins``, ``ER_DVLP_PLUGINS``, a robot file) takes the slot from an
            installed (entry-point) plugin, with one note naming both; any other two
            plugins on one slot, or a slot out of range, is a
            :class:`~er_dvlp.PluginError` naming both plugins.
        ``name``
            The text of the selection list, e.g. ``"DLL #10 Univ-DH-KUKA 6 Achsen"``;
            shown as ``"11 - DLL #10 Univ-DH-KUKA 6 Achsen"``.
        ``inverse``
            ``inverse(bTt)``, called with the target frame bTt (4x4, read-only, robot base
            -> TIP, mm) while the ``inq_*`` functions read the robot of the call. Either
            EASY-ROB style: write ``inq_q(k)[:]`` and ``inq_warnings()[k]`` for
            ``k in range(inq_num_configs())`` and return None; or return one
            ``(q, warning)`` pair per configuration, q in rad/mm (a list or tuple; an
            iterator is read up to ``configs + 1`` items). Before the plugin writes,
            ``inq_q(k)`` holds NaN and ``inq_warnings()[k]`` ``WARN_CNFG`` (not
            provided): configurations left untouched stay so. A warning is an integer
            WARN_* code (``int`` or a numpy integer; floats, bools and strings are
            refused). Joints must be finite for OK, Singular and SWE Exceed; for
            Unreach, Cnfg and No InvKin they may stay unset (NaN, or ``None`` in a
            pair), the EASY-ROB idiom.
        ``configs``
            How many configurations the solver computes, 0..8 (8 for a 6-axis arm,
            2 for a SCARA, 1 for a numerical solver).
        ``forward``
            Optional, slots 16..99 only: ``forward(q)`` for one joint vector, returning
            the frame from the first joint (bT0 is applied by the host) to the TIP. The
            host then uses it for every robot whose ``[inverse] number`` is this slot.
        ``inverse_batch``
            Optional: a vectorised ``inverse_batch(bTt)`` for ``(N, 4, 4)`` targets
            returning ``q (N, configs, dofs)`` and ``warnings (N, configs)``, called (in
            the same ``inq_*`` context) when ``host.inverse`` gets a batch, one block of
            at most 4096 targets at a time; ``bTt`` is a read-only copy of the caller's
            targets, and the warnings must be an integer array. Without it the host
            calls ``inverse`` once per target. The built-in solvers bring one.
        ``labels``
            Optional: one short name per configuration (a list of ``configs`` one-line
            strings of 1..40 characters, e.g. ``["front elbow up", ...]``), shown by the
            counterexamples and the ``configs`` picture and stored on the entry and on
            every result (``.labels``); default ``"cfg 0"``, ``"cfg 1"``, ...
        ``profile``
            Optional: a :class:`SolverProfile` saying what kind of solver this is
            (closed form, or numerical with its tolerance and whether it starts from
            the current joints); the conformance kit checks it accordingly. Default:
            closed form, exact to rounding.
    """
