"""What the host returns: :class:`InverseResult` (one per ``host.inverse`` call) and
:class:`TraceResult` (one per ``host.jog_tcp``). Re-exported by :mod:`er_dvlp.host`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._select import (
    Limits,
    check_seed,
    check_weights,
    near_turns,
    nearest_index,
    turn_variants,
)
from .errors import KinematicsError
from .warnings import Warn

__all__ = ["TRACE_TOL", "InverseResult", "TraceResult", "with_nearest"]

Array = NDArray[np.float64]

#: Largest deviation [mm] of a jog's reached TCP points from the commanded ones for
#: :attr:`TraceResult.passed` (the conformance kit's OK tolerance, 1e-6 mm).
TRACE_TOL = 1e-6


class InverseResult:
    """What one ``host.inverse`` call returns (read-only attributes).

    ``q``: ``(configs, dofs)`` joint values [rad/mm] (``(N, configs, dofs)`` for a batch),
    NaN where a configuration is Unreach, Cnfg or No InvKin and left unset;
    ``warnings``: one :class:`~er_dvlp.Warn` code per configuration (int64); both arrays
    are read-only (``write=False``). ``messages``: the message-window lines of the call;
    ``number``/``sub_id``/``name``: what was called; ``labels``: one short name per
    configuration (the plugin's ``register(..., labels=)``, else ``"cfg 0"`` ..).
    ``nearest``: with ``host.inverse(..., near=q_seed)`` the configuration nearest the
    seed (``None`` if none is OK or Singular; an int64 array with -1 for a batch), else
    ``None``; :meth:`turns` lists every +-360 deg variant of a configuration.
    """

    __slots__ = ("_labels", "_limits", "_messages", "_name", "_nearest", "_number", "_q",
                 "_sub_id", "_warnings")

    def __init__(self, q: Array, warnings: NDArray[np.int64], messages: tuple[str, ...],
                 number: int, sub_id: int, name: str, labels: tuple[str, ...] = ()) -> None:
        q.setflags(write=False)
        warnings.setflags(write=False)
        self._q = q
        self._warnings = warnings
        self._messages = messages
        self._number = number
        self._sub_id = sub_id
        self._name = name
        self._labels = labels or tuple(f"cfg {k}" for k in range(q.shape[-2]))
        self._limits: Any = None  # (rotary, lower, upper) of the robot, set by the host
        self._nearest: Any = None

    q = property(lambda self: self._q, doc="joint values [rad/mm], read-only")
    warnings = property(lambda self: self._warnings, doc="warning codes, read-only")
    messages = property(lambda self: self._messages, doc="message-window lines")
    number = property(lambda self: self._number, doc="the slot that answered")
    sub_id = property(lambda self: self._sub_id, doc="the Sub_ID of the call")
    name = property(lambda self: self._name, doc="the solver's name")
    labels = property(lambda self: self._labels, doc="one name per configuration")
    nearest = property(lambda self: self._nearest,
                       doc="the configuration nearest the seed of near= (None without)")

    def turns(self, k: int, i: int | None = None) -> Array:
        """``(V, dofs)`` every +-360 deg variant of configuration ``k``'s joints [rad/mm]
        inside the travel ranges (of target ``i`` for a batch); ``(0, dofs)`` where its
        joints are unset (NaN). A joint with no variant inside keeps its value."""
        if self._limits is None:
            raise KinematicsError("turns() needs the robot's travel ranges: use a result "
                                  "of host.inverse")
        if not 0 <= k < self.configs:
            raise KinematicsError(f"configuration {k} does not exist (0..{self.configs - 1})")
        if self._q.ndim == 3:
            if i is None:
                raise KinematicsError("a batch result: give the target, turns(k, i)")
            return turn_variants(self._q[i, k], self._limits)
        return turn_variants(self._q[k], self._limits)

    @property
    def configs(self) -> int:
        return int(self._q.shape[-2])

    @property
    def ok(self) -> NDArray[np.bool_]:
        """True where the configuration is marked OK."""
        return self._warnings == int(Warn.OK)

    def warning_names(self) -> list[str]:
        """EASY-ROB's names ("OK", "Unreach", ...) of a single call's warnings."""
        return [Warn(int(w)).label for w in np.ravel(self._warnings)]

    def __repr__(self) -> str:
        return (f"InverseResult(number={self._number}, sub_id={self._sub_id}, "
                f"name={self._name!r}, q.shape={self._q.shape}, "
                f"warnings={self._warnings.tolist()!r})")


@dataclass(frozen=True)
class TraceResult:
    """A TCP jog: where the TCP was commanded to go and where it went.

    Rows are steps, the start first: ``targets`` ``(M, 3)`` the commanded TCP points
    [mm] (start TCP + s * offset); ``points`` ``(M, 3)`` the TCP positions reached, from
    the forward kinematics of the joints the inverse returned (NaN where a step failed);
    ``q`` ``(M, dofs)`` those joints (NaN where failed); ``failed``: row indices of the
    steps whose configuration was not reached (Unreach, Cnfg, No InvKin), skipped;
    ``config``: the configuration index followed.

    ``deviation``: largest distance [mm] of a reached point from its commanded point;
    ``straightness``: largest distance [mm] of a reached point from the commanded line;
    ``drift``: distance [mm] of the last reached point from its commanded point. All
    ~0 for a correct inverse. ``tol`` [mm]: the tolerance of :attr:`passed`.
    """

    points: Array
    q: Array
    config: int
    straightness: float
    drift: float
    failed: tuple[int, ...] = field(default_factory=tuple)
    targets: Array = field(default_factory=lambda: np.zeros((0, 3)))
    deviation: float = 0.0
    tol: float = TRACE_TOL

    @property
    def passed(self) -> bool:
        """True if every step was reached and every reached point lies within ``tol`` of
        its commanded point (which bounds straightness and drift too)."""
        return not self.failed and bool(self.deviation <= self.tol)

    @property
    def reached(self) -> NDArray[np.bool_]:
        """``(M,)`` True for the rows whose step was reached."""
        ok = np.ones(len(self.points), dtype=bool)
        ok[list(self.failed)] = False
        return ok


def with_nearest(res: InverseResult, seed: ArrayLike, weights: ArrayLike | None,
                 limits: Limits) -> InverseResult:
    """``res`` with every configuration moved to its turn nearest ``seed`` and the
    nearest configuration named (:attr:`InverseResult.nearest`)."""
    dofs = res.q.shape[-1]
    s = check_seed(seed, dofs, res.q.shape[:-2])
    w = check_weights(weights, dofs)
    q = near_turns(res.q, s[..., None, :], limits)
    k = nearest_index(q, res.warnings, s, w)
    out = InverseResult(q, res.warnings, res.messages, res.number, res.sub_id, res.name,
                        res.labels)
    out._limits = limits
    out._nearest = (None if k < 0 else int(k)) if k.ndim == 0 else k
    return out
