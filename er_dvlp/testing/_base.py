"""Shared pieces of the conformance checks: counterexamples, the answer cache of the
sweep, ``assume`` that works in the sweep and in the search, and small helpers.

Units: rad and mm; frames 4x4.
"""

from __future__ import annotations

import warnings
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from hypothesis import assume as _hypothesis_assume
from hypothesis import strategies as st
from numpy.typing import NDArray

from ..errors import ErDvlpError, PluginCrashError, RangeWarning
from ..frames import rotation_angle
from ..hookspecs import ALL_SOLUTIONS, CLOSED_FORM, NUMERICAL, SolverProfile
from ..host import Host
from ..warnings import Warn
from . import _tolerance as tp
from . import strategies as ers
from ._tolerance import Tolerance

__all__ = ["ANSWERS", "BOTH", "FRAMES", "REACHED", "SWEEPING", "Counterexample",
           "NotApplicable", "Property", "PropertyFailed", "assume", "brute_force", "label",
           "profile_of", "restore_home", "set_home"]

Array = NDArray[np.float64]
REACHED = (int(Warn.OK), int(Warn.SINGULAR), int(Warn.SWE_EXCEED))


@dataclass(frozen=True)
class Counterexample:
    """One shrunk failing example, in the Python API's units (rad, mm)."""

    property: str
    target: Array
    q: Array | None = None
    config: int | None = None
    expected: str = ""
    got: str = ""
    error: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


class PropertyFailed(AssertionError):  # noqa: N818  (a failed property, not an error)
    def __init__(self, cx: Counterexample) -> None:
        self.cx = cx
        super().__init__(f"{cx.property}: expected {cx.expected}, got {cx.got} ({cx.error})")


BOTH = (CLOSED_FORM, NUMERICAL, ALL_SOLUTIONS)  # every kind


@dataclass(frozen=True)
class Property:
    """A named check. ``kinds``: the solver kinds (:class:`~er_dvlp.SolverProfile`) it
    means something for; ``why_not``: what it says when skipped for another kind."""

    name: str
    description: str
    strategy: Callable[[Host], st.SearchStrategy[Any]]
    check: Callable[[Host, int, Any, Tolerance], None]
    kinds: tuple[str, ...] = BOTH
    why_not: str = ""


def profile_of(host: Host, number: int) -> SolverProfile:
    """The profile slot ``number`` declares (closed form when it declares none)."""
    return host.entry(number).profile or SolverProfile()


#: the joints each host stood at when the check began: restored before every example
_HOMES: weakref.WeakKeyDictionary[Host, Array] = weakref.WeakKeyDictionary()


def set_home(host: Host) -> None:
    """Remember where ``host`` stands now (the start of a check)."""
    _HOMES[host] = host.q


def restore_home(host: Host) -> None:
    """Put ``host`` back where the check began: an answer of a solver that starts from
    the current joints must not depend on the example before it (replays, shrinking)."""
    home = _HOMES.get(host)
    if home is not None and not np.array_equal(host.q, home):
        host.move_to(home, allow_outside=True)


FULL_CONFIGS = {6: 8, 4: 2, 3: 4}


#: answers and FK frames the sweep computed in one batch, by bytes (see _sweep)
ANSWERS: dict[bytes, Any] = {}
FRAMES: dict[bytes, Array] = {}


class NotApplicable(Exception):  # noqa: N818  (an example a property does not apply to)
    """Raised by :func:`assume` outside Hypothesis (the sweep)."""


#: True while the sweep runs the checks (no Hypothesis test around them)
SWEEPING = [False]


def assume(condition: Any) -> bool:
    """``hypothesis.assume`` inside the search, :class:`NotApplicable` in the sweep."""
    from hypothesis.control import currently_in_test_context

    if SWEEPING[0] or not currently_in_test_context():
        if not condition:
            raise NotApplicable
        return True
    return bool(_hypothesis_assume(condition))


def _solve(host: Host, number: int, T: Array, name: str, q: Array | None = None,
           fresh: bool = False) -> Any:
    """The answer to T: the sweep's (by target bytes) unless ``fresh`` (a solve from
    where the host stands now), else a new call."""
    hit = ANSWERS.get(T.tobytes()) if ANSWERS and not fresh else None
    if hit is not None:
        return hit
    try:
        return host.inverse(T, number=number)
    except ErDvlpError as exc:  # a C plugin's crash or hang: "crashed: SIGSEGV" ...
        got = exc.reason if isinstance(exc, PluginCrashError) else "an error"
        raise PropertyFailed(Counterexample(name, T, q, None, "an answer", got,
                                            str(exc).splitlines()[0])) from None


def answer_frames(host: Host, q: Array) -> Array:
    """``host.forward(q)`` of joints a plugin answered, without the host's
    :class:`~er_dvlp.RangeWarning`: the kit judges wrong answers by where they lead; a
    "degrees passed as radians?" note about them would blame the kit's own call."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)
        return host.forward(q)


def _pose_error(host: Host, qk: Array, T: Array) -> tuple[float, float]:
    Tq = FRAMES.get(qk.tobytes()) if FRAMES else None
    if Tq is None:
        Tq = answer_frames(host, qk)
    return float(np.linalg.norm(Tq[:3, 3] - T[:3, 3])), float(rotation_angle(Tq, T))


def _position_only(host: Host) -> bool:
    return host.robot.dofs < 4


def _joint_diff(host: Host, a: Array, b: Array) -> Array:
    d = np.abs(a - b)
    return np.where(host.robot.rotary, np.abs(np.angle(np.exp(1j * (a - b)))), d).max(axis=-1)


def _size(host: Host) -> float:
    return tp.size(host)


def _scaled_jacobian(host: Host, q: Array) -> Array | None:
    return tp.scaled_jacobian(host, q)


def _singular(host: Host, q: Array, tol: float = 1e-5) -> bool:
    return bool(tp.singularity(host, q) < tol)


def label(host: Host, number: int, k: int | None) -> str:
    """"configuration k" with the plugin's label for it, when it gives labels."""
    if k is None:
        return "no configuration"
    labels = getattr(host.entry(number), "labels", None)
    name = labels[k] if labels and k < len(labels) else None
    if name == f"cfg {k}":  # the host's default name says nothing more
        name = None
    return f"configuration {k}" + (f" ({name})" if name else "")


def _warns(res: Any) -> str:
    """'every configuration Unreach' or the list of warnings."""
    names = [Warn(int(w)).label for w in res.warnings]
    if len(set(names)) == 1:
        return f"every configuration {names[0]}"
    return "warnings " + ", ".join(names)


def _singular_measure(host: Host, q: Array) -> float:
    """Signed determinant of the scaled Jacobian (square robots): it changes sign where
    a path crosses a singularity. A non-square Jacobian (5 axes, 7 axes) has no
    determinant: its smallest singular value relative to its largest (> 0, near 0 at a
    singularity), so the "no singularity on the path" precondition is measured for it
    too (it was 1.0, never tested); 1.0 for a plugin robot (nothing to differentiate)."""
    J = _scaled_jacobian(host, q)
    if J is None:
        return 1.0
    if J.shape[0] != J.shape[1]:
        return float(tp.singularity(host, q))
    return float(np.linalg.det(J))


#: starts of the brute force that decides whether a numerical solver's Unreach is right
BRUTE_STARTS = 24
BRUTE_SEED = 20261220


def brute_force(host: Host, number: int, T: Array, name: str) -> Array | None:
    """A numerical solver from many starts: the first of :data:`BRUTE_STARTS` start
    joints (a fixed sequence in the sampling box) from which it reaches T, or None when
    none does. The host's joints are restored afterwards."""
    r = host.robot
    lo, hi = ers.sampling_box(r)
    starts = np.random.default_rng(BRUTE_SEED).uniform(lo, hi, (BRUTE_STARTS, r.dofs))
    home = host.q
    try:
        for s in starts:
            host.move_to(s, allow_outside=True)
            res = _solve(host, number, T, name, None, fresh=True)
            if any(w in REACHED for w in res.warnings.tolist()):
                return s
    finally:
        host.move_to(home, allow_outside=True)
    return None


def _reachable(host: Host) -> st.SearchStrategy[Any]:
    """``(q, target)`` pairs: joints in the ranges, one in five with a wrist point or the
    TIP on axis 1 (a special target: straight above the base)."""
    plain = ers.reachable_targets(host.robot, host.forward)
    axis = ers.axis_one_joint_vectors(host.robot, host).map(lambda q: (q, host.forward(q)))
    return st.one_of(plain, plain, plain, plain, axis)

