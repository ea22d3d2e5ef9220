"""The host: one robot, its plugins, its current joints; calls kinematics on slots.

Data flows one way: robot file -> :class:`~er_dvlp.Robot` -> :class:`Host` -> slot ->
:class:`InverseResult`. Units: mm and radians; targets are bTt, base -> TIP.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._answers import (
    CODE_MAX,
    CODE_MIN,
    UNSET_OK,
    check_arrays,
    check_batch,
    from_pairs,
    plugin_failed,
    who,
)
from ._kernels import load
from ._results import TRACE_TOL, InverseResult, TraceResult
from ._targets import _KERNELS, BLOCK, TARGET_TOL, _kernels, as_targets, check_block, check_one
from .context import _ACTIVE, KinContext, activate
from .errors import FrameError, KinematicsError, RangeWarning, RobotFileError
from .plugins import KinematicsEntry, Registry, collect, make_plugin_manager
from .robot import Robot, load_robot
from .warnings import WARN_CNFG, Warn

__all__ = ["BLOCK", "TARGET_TOL", "TRACE_TOL", "UNSET_OK", "Host", "InverseResult",
           "TraceResult"]

Array = NDArray[np.float64]
Progress = Callable[[int, int], object]
_CNFG = int(WARN_CNFG)
_TWO_PI = 2.0 * math.pi
_F64 = np.dtype(np.float64)
_BAD_ONE = None


def _bad_one() -> Any:
    global _BAD_ONE
    _BAD_ONE = load("host").bad_one
    return _BAD_ONE
#: Built-ins whose single call is not their batch at N = 1: 14 writes its convergence
#: line to the message window in its single path only.
_SINGLE_PATH = frozenset({14})


class _Selection:
    """One (number, sub_id) of a host, resolved once: the entry, what the call asks for,
    and the reusable KinContexts (a pool: a host used from two threads, or re-entered
    from a plugin, takes a second one)."""

    __slots__ = ("configs", "e", "labels", "note", "pool", "q0", "sub_id", "via_batch",
                 "w0")

    def __init__(self, e: KinematicsEntry, configs: int, sub_id: int, note: str | None,
                 dofs: int) -> None:
        self.e, self.configs, self.sub_id, self.note = e, configs, sub_id, note
        self.labels = e.labels[:configs]
        self.via_batch = e.builtin and e.inverse_batch is not None and \
            e.slot not in _SINGLE_PATH
        self.pool: list[KinContext] = []
        self.q0 = np.full((configs, dofs), np.nan)  # what inq_q(k) holds before the call
        self.w0 = np.full(configs, _CNFG, dtype=np.int64)


def _deg(v: float, rotary: bool) -> str:
    return f"{math.degrees(v):.6g} deg" if rotary else f"{v:.6g} mm"


class Host:
    """The kinematics host for one robot.

    ``Host(robot, plugins=(...))``: ``robot`` is a :class:`Robot` or a robot-file path;
    ``plugins`` files, folders or modules, or one path (see :mod:`er_dvlp.plugins` for
    every place plugins come from); ``entry_points=False`` switches installed entry points
    off; ``env=False`` ignores ``ER_DVLP_PLUGINS``; ``q`` the start joints [rad/mm].

    A host keeps a few buffers between calls; use one host per thread.
    """

    def __init__(
        self,
        robot: Robot | str | Path,
        plugins: Sequence[str | Path | ModuleType | object] | str | Path = (),
        *,
        entry_points: bool | None = None,
        env: bool = True,
        q: ArrayLike | None = None,
    ) -> None:
        if isinstance(robot, Robot):
            self.robot = robot
        elif isinstance(robot, str | os.PathLike):
            self.robot = load_robot(robot)
        else:
            raise RobotFileError(repr(robot), None, "not a robot: Host() takes a Robot or the "
                                 f"path of a robot file (str or Path), got {type(robot).__name__}")
        self.plugin_manager = make_plugin_manager(
            plugins, robot_plugins=self.robot.plugins, entry_points=entry_points, env=env,
            robot_file=self.robot.path)
        self.registry: Registry = collect(self.plugin_manager)
        #: Notes of the plugin set-up (an explicit plugin taking an installed one's slot).
        self.notes: tuple[str, ...] = tuple(self.registry.notes)
        self._dofs = self.robot.dofs
        self._rot = self.robot.rotary
        self._lo, self._hi = self.robot.lower, self.robot.upper
        self._selections: dict[tuple[Any, Any], _Selection] = {}
        self._set_q(np.zeros(self._dofs))
        self._trace: list[Array] = []
        self._forward_entry = self._find_forward()
        if q is not None:
            self.move_to(q)

    # --- selection list ----------------------------------------------------------
    def kinematics(self) -> list[KinematicsEntry]:
        """The selection list: every registered solver, by slot."""
        return list(self.registry)

    def entry(self, number: int | None = None) -> KinematicsEntry:
        """The solver on ``number`` (default: the robot file's ``[inverse] number``)."""
        if number is None:
            if self.robot.inverse is None:
                raise KinematicsError(
                    f"{self.robot.name}: no inverse kinematics selected; give number= "
                    "(--kin N) or add [inverse] number = N to the robot file")
            number = self.robot.inverse.number
        if isinstance(number, bool) or not isinstance(number, int | np.integer):
            raise KinematicsError(f"number must be an integer slot (e.g. 17), got "
                                  f"{type(number).__name__} {number!r}")
        e = self.registry.get(int(number))
        if e is None:
            have = ", ".join(str(x.slot) for x in self.registry) or "none"
            raise KinematicsError(
                f"no kinematics on slot {number} (registered: {have}); load the plugin "
                "that provides it with plugins= / --plugins PATH or ER_DVLP_PLUGINS")
        return e

    def _select(self, number: Any, sub_id: Any) -> _Selection:
        e = self.entry(number)
        inv = self.robot.inverse
        selected = inv is not None and inv.number == e.slot
        if sub_id is None:
            sid = inv.sub_id if selected and inv is not None else 0
        elif isinstance(sub_id, bool) or not isinstance(sub_id, int | np.integer):
            raise KinematicsError(f"sub_id must be an integer 0..99, got "
                                  f"{type(sub_id).__name__} {sub_id!r}")
        elif not 0 <= sub_id <= 99:
            raise KinematicsError(f"sub_id must be 0..99, got {sub_id}")
        else:
            sid = int(sub_id)
        configs, note = e.configs, None
        if selected and inv is not None and inv.configs != e.configs:
            if inv.configs < e.configs:
                configs = inv.configs
            else:
                note = (f"robot file asks for {inv.configs} configurations; slot {e.slot} "
                        f"provides {e.configs}")
        sel = _Selection(e, configs, sid, note, self._dofs)
        if (number is None or type(number) is int) and (sub_id is None or type(sub_id) is int):
            self._selections[(number, sub_id)] = sel
        return sel

    def _find_forward(self) -> KinematicsEntry | None:
        inv = self.robot.inverse
        e = self.registry.get(inv.number) if inv else None
        if e is not None and e.forward is not None:
            return e
        if self.robot.kinematics == "plugin":
            raise KinematicsError(
                f"{self.robot.name}: a 'plugin' robot needs a plugin on slot "
                f"{inv.number if inv else '?'} that registers forward=; none does")
        return None

    # --- state -------------------------------------------------------------------
    @property
    def q(self) -> Array:
        """Current joint values [rad/mm] (``inq_q_solut()`` inside a call)."""
        return self._q.copy()

    def _set_q(self, q: Array) -> None:
        a = np.array(q, dtype=np.float64)
        a.flags.writeable = False
        self._q = a
        self._qv = a.view()  # what plugins see: a view of a read-only array stays read-only

    def move_to(self, q: ArrayLike, *, allow_outside: bool = False) -> None:
        """Set the current joints [rad/mm]; the numerical solver starts from them.

        Joints outside their travel ranges are refused (naming axis, value and range)
        unless ``allow_outside=True``.
        """
        try:
            a = np.asarray(q, dtype=np.float64)
        except (TypeError, ValueError):
            raise FrameError(f"{self.robot.name}: move_to needs {self._dofs} joint values "
                             f"[rad/mm], got {q!r}") from None
        if a.shape != (self._dofs,) or not np.all(np.isfinite(a)):
            raise FrameError(f"{self.robot.name}: move_to needs {self._dofs} finite joint "
                             f"values, got shape {a.shape}")
        if not allow_outside:
            out = np.flatnonzero((a < self._lo - 1e-9) | (a > self._hi + 1e-9))
            if out.size:
                j = int(out[0])
                rot = bool(self._rot[j])
                raise KinematicsError(
                    f"{self.robot.name}: axis {j + 1} = {_deg(a[j], rot)}"
                    + (f" ({a[j]:.6g} rad)" if rot else "")
                    + f" lies outside its travel range {_deg(self._lo[j], rot)} .. "
                    f"{_deg(self._hi[j], rot)}; the API takes radians (use er.RAD); pass "
                    "allow_outside=True to move there anyway")
        self._set_q(a)

    def move_to_config(self, k: int, number: int | None = None) -> InverseResult:
        """Drive to configuration ``k`` of the current TIP pose ("Simulate / Move to /
        Configuration"). Refused if that configuration is Unreach or not provided."""
        res = self.inverse(self.forward(self._q), number=number)
        if not 0 <= k < res.configs:
            raise KinematicsError(f"configuration {k} does not exist; slot {res.number} "
                                  f"gives {res.configs} (0..{res.configs - 1})")
        w = Warn(int(res.warnings[k]))
        if w in (Warn.UNREACH, Warn.CNFG, Warn.NO_INVKIN):
            raise KinematicsError(f"configuration {k} of the current pose is {w.label}; "
                                  "the robot stays where it is")
        self._set_q(res.q[k])
        return res

    # --- forward kinematics ------------------------------------------------------
    def _warn_far(self, q: ArrayLike) -> None:
        a = np.asarray(q, dtype=np.float64)
        if a.ndim == 0 or a.shape[-1] != self._dofs:
            return  # the forward kinematics says what is wrong
        far = self._rot & ((a < self._lo - _TWO_PI) | (a > self._hi + _TWO_PI))
        if far.any():
            idx = np.argwhere(far)[0]
            j = int(idx[-1])
            v = float(a[tuple(idx)])
            warnings.warn(
                f"{self.robot.name}: axis {j + 1} = {v:.6g} rad ({math.degrees(v):.6g} deg) "
                f"lies more than 360 deg outside its travel range "
                f"{_deg(self._lo[j], True)} .. {_deg(self._hi[j], True)}: degrees passed as "
                "radians? (the API takes radians; use er.RAD)", RangeWarning, stacklevel=3)

    def forward(self, q: ArrayLike) -> Array:
        """Base -> TIP, from the robot's description or from the plugin's ``forward``.

        Warns (:class:`~er_dvlp.RangeWarning`, once per call) when a rotary joint lies
        more than 360 deg outside its travel range: degrees passed as radians.
        """
        self._warn_far(q)
        e = self._forward_entry
        if e is None:
            return self.robot.forward(q)
        qa = self.robot._check_q(q)
        flat = qa.reshape(-1, self._dofs)
        out = np.empty((flat.shape[0], 4, 4))
        for i, qi in enumerate(flat):  # a user plugin's forward takes one joint vector
            with activate(self.robot, q_solut=qi, configs=e.configs, number=e.slot):
                try:
                    T = np.asarray(e.forward(qi.copy()), dtype=np.float64)
                except (Exception, KeyboardInterrupt, SystemExit) as exc:
                    plugin_failed(e, "forward", exc)
            if T.shape != (4, 4) or not np.all(np.isfinite(T)):
                raise KinematicsError(f"{who(e)}: forward returned {T.shape} / non-finite "
                                      "values; it must return one finite 4x4 frame")
            out[i] = self.robot.base @ T
        return out.reshape(*qa.shape[:-1], 4, 4)

    def forward_tcp(self, q: ArrayLike) -> Array:
        """Base -> TCP: ``forward(q) @ tTw``."""
        return self.forward(q) @ self.robot.tool

    # --- inverse kinematics ------------------------------------------------------
    def inverse(self, bTt: ArrayLike, number: int | None = None, sub_id: int | None = None,
                *, progress: Progress | None = None) -> InverseResult:
        """Solve the target(s) bTt (base -> TIP, ``(4, 4)`` or ``(N, 4, 4)``, mm).

        Uses the robot file's ``[inverse]`` unless ``number``/``sub_id`` say otherwise.
        Every configuration's joint vector comes back with a warning code. A batch is
        checked and solved in blocks of :data:`BLOCK` targets; ``progress(done, total)``
        is called after each block. Targets are checked and re-orthonormalised as
        :mod:`er_dvlp._targets` says (docs/hooks.md).
        """
        sel = self._selections.get((number, sub_id)) if (
            (number is None or type(number) is int)
            and (sub_id is None or type(sub_id) is int)) else None
        if sel is None:
            sel = self._select(number, sub_id)
        if type(bTt) is np.ndarray and bTt.dtype is _F64 and bTt.shape == (4, 4):
            T = np.empty((4, 4))  # the common case, inline: one kernel call
            if (_KERNELS or _kernels())[1](bTt, TARGET_TOL, T):
                check_one(bTt)  # raises with what is wrong
            return self._one(sel, T)
        A = as_targets(bTt)
        if A.ndim == 2:
            return self._one(sel, check_one(A))
        return self._batch(sel, A, progress)

    def _context(self, sel: _Selection) -> KinContext:
        """A KinContext for one call (or one block), its buffers as before a call."""
        ctx = sel.pool.pop() if sel.pool else KinContext(
            self.robot, self._q, sel.configs, sel.sub_id, sel.e.slot)
        ctx.q = sel.q0.copy()
        ctx.warnings = sel.w0.copy()
        ctx.messages = []
        ctx.q_solut = self._qv
        return ctx

    def _one(self, sel: _Selection, T: Array) -> InverseResult:
        e, configs = sel.e, sel.configs
        ctx = sel.pool.pop() if sel.pool else KinContext(
            self.robot, self._q, configs, sel.sub_id, e.slot)
        ctx.messages = []
        ctx.q_solut = self._qv
        token = _ACTIVE.set(ctx)
        try:
            if sel.via_batch:
                ans = e.inverse_batch(T[None])
            else:
                ctx.q = sel.q0.copy()
                ctx.warnings = sel.w0.copy()
                T.setflags(write=False)  # the plugin's own copy, read-only
                ans = e.inverse(T)
        except (Exception, KeyboardInterrupt, SystemExit) as exc:
            plugin_failed(e, "inverse", exc)
        finally:
            _ACTIVE.reset(token)
        if sel.via_batch:
            q3, w2 = ans  # the host's own solvers answer in shape
            q, w = q3[0, :configs], w2[0, :configs]
        else:
            if ans is None:
                q, w = ctx.q, ctx.warnings
            else:
                q, w = from_pairs(e, ans, configs, self._dofs)
            if (_BAD_ONE or _bad_one())(q, w, CODE_MIN, CODE_MAX) >= 0:
                check_arrays(e, q[None], w[None], "inverse")
        msgs = tuple(ctx.messages) if ctx.messages else ()
        sel.pool.append(ctx)
        if sel.note:
            msgs = (sel.note, *msgs)
        return InverseResult(q, w, msgs, e.slot, sel.sub_id, e.name, sel.labels)

    def _batch(self, sel: _Selection, A: Array, progress: Progress | None) -> InverseResult:
        e, configs, sid, note, labels = sel.e, sel.configs, sel.sub_id, sel.note, sel.labels
        n, dofs = A.shape[0], self._dofs
        for s in range(0, n, BLOCK):  # every target is checked before any plugin runs
            check_block(A[s:s + BLOCK], start=s)
        q = np.empty((n, configs, dofs))
        w = np.empty((n, configs), dtype=np.int64)
        msgs: list[str] = [note] if note else []
        for s in range(0, n, BLOCK):
            blk = check_block(A[s:s + BLOCK], start=s)
            m = blk.shape[0]
            ctx = self._context(sel)
            token = _ACTIVE.set(ctx)
            try:
                if e.inverse_batch is not None:
                    if not e.builtin:
                        blk.flags.writeable = False  # a read-only copy of the caller's
                    try:
                        ans = e.inverse_batch(blk)
                    except (Exception, KeyboardInterrupt, SystemExit) as exc:
                        plugin_failed(e, "inverse_batch", exc)
                    q[s:s + m], w[s:s + m] = check_batch(e, ans, m, configs, dofs, s)
                else:
                    self._per_target(e, ctx, blk, q[s:s + m], w[s:s + m])
                    check_arrays(e, q[s:s + m], w[s:s + m], "inverse", s)
            finally:
                _ACTIVE.reset(token)
            msgs += ctx.messages
            sel.pool.append(ctx)
            if progress is not None:
                progress(s + m, n)
        return InverseResult(q, w, tuple(msgs), e.slot, sid, e.name, labels)

    def _per_target(self, e: KinematicsEntry, ctx: KinContext, blk: Array, q: Array,
                    w: NDArray[np.int64]) -> None:
        """A user plugin solves one target per call: call it for each row of ``blk``."""
        blk.flags.writeable = False
        configs, dofs, nan = ctx.configs, self._dofs, np.nan
        cq, cw, inverse = ctx.q, ctx.warnings, e.inverse
        for i in range(blk.shape[0]):
            if i:
                cq.fill(nan)
                cw.fill(_CNFG)
            try:
                ans = inverse(blk[i])
            except (Exception, KeyboardInterrupt, SystemExit) as exc:
                plugin_failed(e, "inverse", exc)
            if ans is None:
                q[i] = cq
                w[i] = cw
            else:
                from_pairs(e, ans, configs, dofs, q[i], w[i])

    # --- TCP jog and trace -------------------------------------------------------
    def _config_of_current(self, number: int | None) -> int:
        res = self.inverse(self.forward(self._q), number=number)
        d = np.angle(np.exp(1j * (res.q - self._q)))
        d = np.where(self.robot.rotary, d, res.q - self._q)
        err = np.nan_to_num(np.abs(d).max(axis=-1), nan=np.inf)
        err = np.where(res.warnings == WARN_CNFG, np.inf, err)
        return int(np.argmin(err))

    def jog_tcp(
        self,
        dx: float,
        dy: float,
        dz: float,
        frame: Literal["world", "tool"] = "world",
        steps: int = 20,
        passes: int = 1,
        number: int | None = None,
        *,
        tol: float = TRACE_TOL,
    ) -> TraceResult:
        """Jog the TCP by (dx, dy, dz) mm along the world (base) or tool frame.

        The move is cut into ``steps`` straight steps, each solved by the inverse in
        the configuration the robot is in now; ``passes`` > 1 goes back and forth that
        many times (there and back is one pass when ``passes`` > 1). Each step's reached
        TCP (FK of the solution) is measured against its commanded point on the line
        start TCP + s * offset; ``tol`` [mm] decides :attr:`TraceResult.passed`. The
        reached positions are recorded in :attr:`trace`.
        """
        from ._jog import jog

        return jog(self, dx, dy, dz, frame, steps, passes, number, tol)

    @property
    def trace(self) -> Array:
        """``(M, 3)`` every TCP position recorded by :meth:`jog_tcp` since the last clear."""
        return np.array(self._trace).reshape(-1, 3)

    def clear_trace(self) -> None:
        self._trace.clear()

    def __repr__(self) -> str:
        return f"Host({self.robot!r}, slots={[e.slot for e in self.registry]})"

