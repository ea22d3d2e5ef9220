"""The host: one robot, its plugins, its current joints; calls kinematics on slots.

Data flows one way: robot file -> :class:`~er_dvlp.Robot` -> :class:`Host` -> slot ->
:class:`InverseResult`. Units: mm and radians; targets are bTt, base -> TIP.
"""

from __future__ import annotations

import traceback
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .context import activate
from .errors import FrameError, KinematicsError
from .frames import check_frame, invT
from .plugins import KinematicsEntry, Registry, collect, make_plugin_manager
from .robot import Robot, load_robot
from .warnings import WARN_CNFG, WARN_NO_INVKIN, WARN_UNREACH, Warn

__all__ = ["Host", "InverseResult", "TraceResult"]

Array = NDArray[np.float64]

#: Largest deviation of R^T R from identity accepted in a target frame.
TARGET_TOL = 1e-6
_CODE_MIN, _CODE_MAX = min(int(w) for w in Warn), max(int(w) for w in Warn)
#: Warnings whose joints may be left unset (NaN): the EASY-ROB idiom for a configuration
#: that is not reached or not provided.
UNSET_OK = (int(WARN_UNREACH), int(WARN_CNFG), int(WARN_NO_INVKIN))


@dataclass(frozen=True)
class InverseResult:
    """What one ``host.inverse`` call returns.

    ``q``: ``(configs, dofs)`` joint values [rad/mm] (``(N, configs, dofs)`` for a batch);
    ``warnings``: one :class:`~er_dvlp.Warn` code per configuration; ``messages``: the
    message-window lines of the call; ``number``/``sub_id``/``name``: what was called.
    """

    q: Array
    warnings: NDArray[np.int64]
    messages: tuple[str, ...]
    number: int
    sub_id: int
    name: str

    @property
    def configs(self) -> int:
        return int(self.q.shape[-2])

    @property
    def ok(self) -> NDArray[np.bool_]:
        """True where the configuration is marked OK."""
        return self.warnings == int(Warn.OK)

    def warning_names(self) -> list[str]:
        """EASY-ROB's names ("OK", "Unreach", ...) of a single call's warnings."""
        return [Warn(int(w)).label for w in np.ravel(self.warnings)]


@dataclass(frozen=True)
class TraceResult:
    """A TCP jog: the TCP positions actually reached and how straight they lie.

    ``points``: ``(M, 3)`` TCP positions [mm] from the forward kinematics of the joints
    the inverse returned (not the targets); ``q``: ``(M, dofs)``; ``config``: the
    configuration index followed; ``straightness``: largest distance [mm] of a point
    from the commanded line; ``drift``: distance [mm] of the last point from where it
    should be (the start after back-and-forth passes, the end of a single move); both
    are ~0 for a correct inverse. ``failed``: steps whose configuration was not
    reached (Unreach, not provided), skipped.
    """

    points: Array
    q: Array
    config: int
    straightness: float
    drift: float
    failed: tuple[int, ...] = field(default_factory=tuple)


class Host:
    """The kinematics host for one robot.

    ``Host(robot, plugins=(...))``: ``robot`` is a :class:`Robot` or a robot-file path;
    ``plugins`` files, folders or modules (see :mod:`er_dvlp.plugins` for every place
    plugins come from); ``entry_points=False`` switches installed entry points off;
    ``env=False`` ignores ``ER_DVLP_PLUGINS``.
    """

    def __init__(
        self,
        robot: Robot | str | Path,
        plugins: Sequence[str | Path | ModuleType | object] = (),
        *,
        entry_points: bool | None = None,
        env: bool = True,
        q: ArrayLike | None = None,
    ) -> None:
        self.robot = robot if isinstance(robot, Robot) else load_robot(robot)
        self.plugin_manager = make_plugin_manager(
            plugins, robot_plugins=self.robot.plugins, entry_points=entry_points, env=env)
        self.registry: Registry = collect(self.plugin_manager)
        self._q = np.zeros(self.robot.dofs)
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
        e = self.registry.get(number)
        if e is None:
            have = ", ".join(str(x.slot) for x in self.registry) or "none"
            raise KinematicsError(
                f"no kinematics on slot {number} (registered: {have}); load the plugin "
                "that provides it with plugins= / --plugins PATH or ER_DVLP_PLUGINS")
        return e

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

    def move_to(self, q: ArrayLike) -> None:
        """Set the current joints; the numerical solver starts from them."""
        a = np.asarray(q, dtype=np.float64)
        if a.shape != (self.robot.dofs,) or not np.all(np.isfinite(a)):
            raise FrameError(f"{self.robot.name}: move_to needs {self.robot.dofs} finite joint "
                             f"values, got shape {a.shape}")
        self._q = a.copy()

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
        self._q = res.q[k].copy()
        return res

    # --- forward kinematics ------------------------------------------------------
    def forward(self, q: ArrayLike) -> Array:
        """Base -> TIP, from the robot's description or from the plugin's ``forward``."""
        e = self._forward_entry
        if e is None:
            return self.robot.forward(q)
        qa = self.robot._check_q(q)
        flat = qa.reshape(-1, self.robot.dofs)
        out = np.empty((flat.shape[0], 4, 4))
        for i, qi in enumerate(flat):  # a user plugin's forward takes one joint vector
            with activate(self.robot, q_solut=qi, configs=e.configs, number=e.slot):
                try:
                    T = np.asarray(e.forward(qi.copy()), dtype=np.float64)
                except Exception as exc:
                    raise self._plugin_failed(e, "forward", exc) from exc
            if T.shape != (4, 4) or not np.all(np.isfinite(T)):
                raise KinematicsError(f"slot {e.slot} {e.name!r} (plugin {e.plugin!r}): "
                                      f"forward returned {T.shape} / non-finite values; "
                                      "it must return one finite 4x4 frame")
            out[i] = self.robot.base @ T
        return out.reshape(*qa.shape[:-1], 4, 4)

    def forward_tcp(self, q: ArrayLike) -> Array:
        """Base -> TCP: ``forward(q) @ tTw``."""
        return self.forward(q) @ self.robot.tool

    # --- inverse kinematics ------------------------------------------------------
    def inverse(
        self, bTt: ArrayLike, number: int | None = None, sub_id: int | None = None
    ) -> InverseResult:
        """Solve the target(s) bTt (base -> TIP, ``(4, 4)`` or ``(N, 4, 4)``).

        Uses the robot file's ``[inverse]`` unless ``number``/``sub_id`` say otherwise.
        Every configuration's joint vector comes back with a warning code.
        """
        T = check_frame(bTt, "target bTt", tol=TARGET_TOL)
        e = self.entry(number)
        inv = self.robot.inverse
        selected = inv is not None and inv.number == e.slot
        if sub_id is None:
            sub_id = inv.sub_id if selected and inv is not None else 0
        elif not 0 <= sub_id <= 99:
            raise KinematicsError(f"sub_id must be 0..99, got {sub_id}")
        configs = e.configs
        note = None
        if selected and inv is not None and inv.configs != e.configs:
            if inv.configs < e.configs:
                configs = inv.configs
            else:
                note = (f"robot file asks for {inv.configs} configurations; slot {e.slot} "
                        f"provides {e.configs}")
        if T.ndim == 2:
            q, w, msgs = self._call(e, T, configs, sub_id)
        elif T.ndim == 3:
            q, w, msgs = self._call_batch(e, T, configs, sub_id)
        else:
            raise FrameError(f"target bTt: expected (4, 4) or (N, 4, 4), got {T.shape}")
        if note:
            msgs = (note, *msgs)
        return InverseResult(q, w, msgs, e.slot, sub_id, e.name)

    def _plugin_failed(self, e: KinematicsEntry, what: str, exc: Exception) -> KinematicsError:
        tb = traceback.extract_tb(exc.__traceback__)[1:]  # drop the host's own frame
        lines = "".join(traceback.format_list(tb)).rstrip()
        return KinematicsError(
            f"slot {e.slot} {e.name!r} (plugin {e.plugin!r}): {what} raised "
            f"{type(exc).__name__}: {exc}" + (f"\n{lines}" if lines else ""))

    def _call(self, e: KinematicsEntry, T: Array, configs: int, sub_id: int
              ) -> tuple[Array, NDArray[np.int64], tuple[str, ...]]:
        target = T.copy()
        target.setflags(write=False)
        with activate(self.robot, q_solut=self._q, configs=configs, sub_id=sub_id,
                      number=e.slot) as ctx:
            try:
                ans = e.inverse(target)
            except Exception as exc:
                raise self._plugin_failed(e, "inverse", exc) from exc
        q, w = self._answer(e, ans, ctx.q, ctx.warnings, configs)
        return q, w, tuple(ctx.messages)

    def _call_batch(self, e: KinematicsEntry, T: Array, configs: int, sub_id: int
                    ) -> tuple[Array, NDArray[np.int64], tuple[str, ...]]:
        if e.inverse_batch is not None:
            with activate(self.robot, q_solut=self._q, configs=configs, sub_id=sub_id,
                          number=e.slot) as ctx:
                try:
                    q, w = e.inverse_batch(T)
                except Exception as exc:
                    raise self._plugin_failed(e, "inverse_batch", exc) from exc
            q = np.asarray(q, dtype=np.float64)
            w = np.asarray(w)
            n, dofs = T.shape[0], self.robot.dofs
            if q.ndim != 3 or q.shape[0] != n or q.shape[1] < configs or q.shape[2] != dofs \
                    or w.shape != q.shape[:2]:
                raise KinematicsError(
                    f"{_who(e)}: inverse_batch returned q {q.shape} and warnings {w.shape}; "
                    f"expected ({n}, {configs}, {dofs}) and ({n}, {configs})")
            q, w = q[:, :configs], w[:, :configs].astype(np.int64)
            if not e.builtin:
                if ((w < _CODE_MIN) | (w > _CODE_MAX)).any():
                    raise KinematicsError(f"{_who(e)}: inverse_batch returned warnings that "
                                          "are no WARN_* codes")
                if (~np.isin(w, UNSET_OK) & ~np.isfinite(q).all(axis=-1)).any():
                    raise KinematicsError(f"{_who(e)}: inverse_batch returned NaN or inf "
                                          "joints for a configuration it provides")
            return q, w, tuple(ctx.messages)
        qs = np.empty((T.shape[0], configs, self.robot.dofs))
        ws = np.empty((T.shape[0], configs), dtype=np.int64)
        msgs: list[str] = []
        for i in range(T.shape[0]):  # a user plugin solves one target per call
            qs[i], ws[i], m = self._call(e, T[i], configs, sub_id)
            msgs += m
        return qs, ws, tuple(msgs)

    def _answer(self, e: KinematicsEntry, ans: Any, q_buf: Array, w_buf: NDArray[np.int64],
                configs: int) -> tuple[Array, NDArray[np.int64]]:
        dofs = self.robot.dofs
        if ans is None:
            q, w = q_buf, w_buf
        else:
            try:
                pairs = list(ans)
            except TypeError:
                raise KinematicsError(f"{_who(e)}: inverse returned {type(ans).__name__}; "
                                      "return None (EASY-ROB style) or (q, warning) pairs"
                                      ) from None
            if len(pairs) < configs:
                raise KinematicsError(f"{_who(e)}: returned {len(pairs)} configurations, "
                                      f"{configs} expected")
            try:
                if not all(len(p) == 2 for p in pairs[:configs]):
                    raise ValueError
                q = np.array([p[0] for p in pairs[:configs]],
                             dtype=np.float64).reshape(configs, dofs)
                w = np.array([p[1] for p in pairs[:configs]], dtype=np.int64)
            except (TypeError, ValueError, IndexError):
                k = next((k for k, p in enumerate(pairs[:configs]) if not _is_pair(p, dofs)), 0)
                raise KinematicsError(
                    f"{_who(e)}: configuration {k} is not a (q, warning) pair with q of "
                    f"{dofs} values: {pairs[k]!r}") from None
        codes = w.tolist()
        for k, code in enumerate(codes):  # a handful of configurations: plain Python
            if not _CODE_MIN <= code <= _CODE_MAX:
                raise KinematicsError(f"{_who(e)}: configuration {k} has warning {code}, "
                                      "not a WARN_* code")
        if not np.isfinite(q).all():  # NaN rows are fine for Unreach, Cnfg and No InvKin
            finite = np.isfinite(q).all(axis=1).tolist()
            for k, code in enumerate(codes):
                if code not in UNSET_OK and not finite[k]:
                    raise KinematicsError(f"{_who(e)}: configuration {k} ({Warn(code).label})"
                                          f" has NaN or inf joint values {q[k].tolist()}")
        return q.copy(), w.copy()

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
    ) -> TraceResult:
        """Jog the TCP by (dx, dy, dz) mm along the world (base) or tool frame.

        The move is cut into ``steps`` straight steps, each solved by the inverse in
        the configuration the robot is in now; ``passes`` > 1 goes back and forth that
        many times (there and back is one pass when ``passes`` > 1). The TCP positions
        reached (FK of the solutions) are recorded in :attr:`trace`.
        """
        if frame not in ("world", "tool"):
            raise KinematicsError(f"frame must be 'world' or 'tool', got {frame!r}")
        if steps < 1 or passes < 1:
            raise KinematicsError("steps and passes must be >= 1")
        k = self._config_of_current(number)
        start_tcp = self.forward_tcp(self._q)
        d = np.array([dx, dy, dz], dtype=np.float64)
        offset = d if frame == "world" else start_tcp[:3, :3] @ d
        s = np.linspace(0.0, 1.0, steps + 1)[1:]
        if passes == 1:
            path = s
        else:
            one = np.concatenate([s, 1.0 - s])
            path = np.tile(one, passes)
        targets_tcp = np.broadcast_to(start_tcp, (len(path), 4, 4)).copy()
        targets_tcp[:, :3, 3] += path[:, None] * offset
        targets = targets_tcp @ invT(self.robot.tool)
        points = [start_tcp[:3, 3].copy()]
        qs = [self._q.copy()]
        failed = []
        for i, target in enumerate(targets):
            res = self.inverse(target, number=number)
            if res.warnings[k] not in (Warn.OK, Warn.SINGULAR, Warn.SWE_EXCEED):
                failed.append(i)
                continue
            self._q = res.q[k].copy()
            qs.append(self._q.copy())
            points.append(self.forward_tcp(self._q)[:3, 3])
        pts = np.array(points)
        self._trace.extend(pts)
        u = offset / (np.linalg.norm(offset) or 1.0)
        rel = pts - pts[0]
        dev = rel - (rel @ u)[:, None] * u
        return TraceResult(pts, np.array(qs), k, float(np.linalg.norm(dev, axis=1).max()),
                           float(np.linalg.norm(pts[-1] - pts[0])) if passes > 1 else
                           float(np.linalg.norm(pts[-1] - (pts[0] + offset))), tuple(failed))

    @property
    def trace(self) -> Array:
        """``(M, 3)`` every TCP position recorded by :meth:`jog_tcp` since the last clear."""
        return np.array(self._trace).reshape(-1, 3)

    def clear_trace(self) -> None:
        self._trace.clear()

    def __repr__(self) -> str:
        return f"Host({self.robot!r}, slots={[e.slot for e in self.registry]})"


def _who(e: KinematicsEntry) -> str:
    return f"slot {e.slot} {e.name!r} (plugin {e.plugin!r})"


def _is_pair(p: Any, dofs: int) -> bool:
    try:
        qk, wk = p
        int(wk)
        return np.asarray(qk, dtype=np.float64).shape == (dofs,)
    except (TypeError, ValueError):
        return False

