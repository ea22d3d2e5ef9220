"""The host: one robot, its plugins, its current joints; calls kinematics on slots.

Data flows one way: robot file -> :class:`~er_dvlp.Robot` -> :class:`Host` -> slot ->
:class:`InverseResult`. Units: mm and radians; targets are bTt, base -> TIP.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._answers import UNSET_OK, plugin_failed, who
from ._calls import Progress, Selection, call_batch, call_one
from ._results import TRACE_TOL, InverseResult, TraceResult
from ._targets import _KERNELS, BLOCK, TARGET_TOL, _kernels, as_targets, check_one
from .context import activate, readonly_view
from .errors import ErDvlpError, FrameError, KinematicsError, RangeWarning, RobotFileError
from .formats import load_robot
from .plugins import KinematicsEntry, Registry, collect, make_plugin_manager
from .robot import Robot
from .warnings import WARN_CNFG, Warn

if TYPE_CHECKING:
    from .path import PathResult

__all__ = ["BLOCK", "TARGET_TOL", "TRACE_TOL", "UNSET_OK", "Host", "InverseResult",
           "TraceResult"]

Array = NDArray[np.float64]
_TWO_PI = 2.0 * math.pi
_F64 = np.dtype(np.float64)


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
        self._limits = (self._rot, self._lo, self._hi)
        self._selections: dict[tuple[Any, Any], Selection] = {}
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

    def _select(self, number: Any, sub_id: Any) -> Selection:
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
        sel = Selection(e, configs, sid, note, self._dofs)
        kernel_of = getattr(e.inverse_batch, "kernel_of", None) if e.builtin else None
        if kernel_of is not None:
            try:
                sel.direct = kernel_of(self.robot)
            except ErDvlpError:
                pass  # the solver refuses this robot: its own call says why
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
        self._qv = readonly_view(a)  # what plugins see: read-only down its .base chain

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
        try:
            a = np.asarray(q, dtype=np.float64)
        except (TypeError, ValueError):
            return  # the forward kinematics says what is wrong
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
                *, progress: Progress | None = None, near: ArrayLike | None = None,
                weights: ArrayLike | None = None) -> InverseResult:
        """Solve the target(s) bTt (base -> TIP, ``(4, 4)`` or ``(N, 4, 4)``, mm).

        Uses the robot file's ``[inverse]`` unless ``number``/``sub_id`` say otherwise.
        Every configuration's joint vector comes back with a warning code. A batch is
        checked and solved in blocks of :data:`BLOCK` targets; ``progress(done, total)``
        is called after each block. Targets are checked and re-orthonormalised as
        :mod:`er_dvlp._targets` says (docs/hooks.md).

        ``near`` (joints [rad/mm], ``(dofs,)`` or one per target): each configuration
        comes back as its +-360 deg turn nearest ``near`` inside the travel ranges, and
        :attr:`InverseResult.nearest` names the OK or Singular configuration nearest it
        (distance ``sum(weights * dq**2)``, ``weights`` default 1), for every solver
        alike (docs/configurations.md).
        """
        res = self._inverse(bTt, number, sub_id, progress)
        res._limits = self._limits
        if near is not None:
            from ._results import with_nearest

            return with_nearest(res, near, weights, self._limits)
        if weights is not None:
            raise KinematicsError("weights= needs near= (the seed the weights measure from)")
        return res

    def _inverse(self, bTt: ArrayLike, number: int | None, sub_id: int | None,
                 progress: Progress | None) -> InverseResult:
        sel = self._selections.get((number, sub_id)) if (
            (number is None or type(number) is int)
            and (sub_id is None or type(sub_id) is int)) else None
        if sel is None:
            sel = self._select(number, sub_id)
        if type(bTt) is np.ndarray and bTt.shape == (4, 4) and (
                bTt.dtype is _F64 or bTt.dtype == _F64) and \
                bTt.flags.writeable:  # kernels' arrays: another dtype instance; writable
            T = np.empty((1, 4, 4))  # the common case, inline: one kernel call
            if (_KERNELS or _kernels())[1](bTt, TARGET_TOL, T):
                check_one(bTt)  # raises with what is wrong
            return call_one(self, sel, T)
        A = as_targets(bTt)
        if A.ndim == 2:
            return call_one(self, sel, check_one(A))
        return call_batch(self, sel, A, progress)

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

    def path(self, start: ArrayLike, end: ArrayLike, steps: int = 50, *,
             near: ArrayLike | None = None, weights: ArrayLike | None = None,
             number: int | None = None, sub_id: int | None = None, tcp: bool = False,
             tol: float = TRACE_TOL, max_jump: float = math.radians(30.0)) -> PathResult:
        """A straight Cartesian path from ``start`` to ``end`` (4x4 frames, base -> TIP,
        mm; TCP with ``tcp=True``) in ``steps`` steps: positions on the line, the
        orientation by slerp. Step 0 is solved nearest ``near`` (default: the current
        joints), each later step nearest the step before (``inverse(..., near=)``); the
        robot moves along and stays at the last step reached. :class:`PathResult` reports
        each step's configuration, warning, joint jump and pose error, and where the path
        fails, meets a singular pose or changes configuration (a rotary joint moving more
        than ``max_jump`` [rad] in one step counts as a change)."""
        from .path import run_path

        return run_path(self, start, end, steps, near, weights, number, sub_id, tcp, tol,
                        max_jump)

    @property
    def trace(self) -> Array:
        """``(M, 3)`` every TCP position recorded by :meth:`jog_tcp` since the last clear."""
        return np.array(self._trace).reshape(-1, 3)

    def clear_trace(self) -> None:
        self._trace.clear()

    def __repr__(self) -> str:
        return f"Host({self.robot!r}, slots={[e.slot for e in self.registry]})"

