"""The EASY-ROB style ``inq_*`` functions and the context they read.

EASY-ROB's user kinematics read the robot through global functions (``inq_num_dofs()``,
``inq_achs_length()`` ...). Here those functions read a :class:`KinContext` held in a
:mod:`contextvars` variable that the host sets for the duration of one kinematics call
(and that :func:`activate` sets for scripts and tests). Outside such a call they raise
:class:`~er_dvlp.errors.NoActiveRobotError`. Nothing here is module-level state: two
threads or two hosts each see their own context.

Units as everywhere in the Python API: mm and radians.
"""

from __future__ import annotations

import contextvars
import logging

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import KinematicsError, NoActiveRobotError
from .frames import _hk, travel_range_alternative
from .robot import DHParams, Robot
from .warnings import WARN_CNFG

__all__ = [
    "KinContext",
    "activate",
    "current",
    "info_line_msg",
    "inq_achs_length",
    "inq_achs_offsets1",
    "inq_achs_offsets2",
    "inq_bT0",
    "inq_invkin_no",
    "inq_invkin_sub",
    "inq_joint_offset",
    "inq_num_configs",
    "inq_num_dofs",
    "inq_q",
    "inq_q_solut",
    "inq_rob_dh_activ",
    "inq_tTw",
    "inq_verpolt",
    "inq_warnings",
    "rob_kin_chk_travel_range",
]

MESSAGE_LOGGER = logging.getLogger("er_dvlp.messages")
"""Every ``info_line_msg`` line is also logged here at INFO level."""

Array = NDArray[np.float64]


def _readonly(a: ArrayLike) -> Array:
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out


def readonly_view(a: ArrayLike) -> Array:
    """A view of a private read-only copy of ``a``: ``setflags(write=True)`` on it fails
    (a view of a read-only array cannot be made writable), so nobody holding it can
    change the original."""
    return _readonly(a).view()


class KinContext:
    """What one kinematics call sees: the robot, current joints, Sub_ID and the outputs.

    ``q`` ``(configs, dofs)`` and ``warnings`` ``(configs,)`` are the output buffers a
    plugin fills EASY-ROB style (``inq_q(k)[:] = ...``, ``inq_warnings()[k] = ...``);
    they start as NaN and ``WARN_CNFG`` (not provided): a configuration the plugin does
    not write stays "not provided" with NaN joints. ``warnings`` is an int64 array;
    :func:`inq_warnings` hands it out as a :class:`WarningBuffer` that refuses
    non-integers. ``q_solut`` is a read-only view that cannot be made
    writable.
    """

    __slots__ = ("configs", "messages", "number", "q", "q_solut", "robot", "sub_id",
                 "warnings")

    def __init__(self, robot: Robot, q_solut: ArrayLike, configs: int, sub_id: int = 0,
                 number: int | None = None) -> None:
        self.robot = robot
        self.q_solut = readonly_view(q_solut)
        self.configs = configs
        self.sub_id = sub_id
        self.number = number
        self.q = np.empty((configs, robot.dofs))
        self.q.fill(np.nan)
        self.warnings = np.empty(configs, dtype=np.int64)
        self.warnings.fill(_CNFG)
        self.messages: list[str] = []

    def __repr__(self) -> str:
        return (f"KinContext({self.robot!r}, configs={self.configs}, sub_id={self.sub_id}, "
                f"number={self.number})")


_CNFG = int(WARN_CNFG)

_ACTIVE: contextvars.ContextVar[KinContext | None] = contextvars.ContextVar(
    "er_dvlp_active_robot", default=None
)


class activate:  # noqa: N801  (used as a function: ``with er.activate(robot):``)
    """Make ``robot`` the active robot for the ``inq_*`` functions inside the block.

    ``q_solut`` defaults to zeros, ``configs`` and ``sub_id`` to the robot file's
    ``[inverse]`` (1 and 0 without one). Blocks nest; the previous context returns
    on exit. The block's value is the :class:`KinContext`.

    >>> from er_dvlp import load_robot, activate, inq_num_dofs
    >>> with activate(load_robot("tutorial/robots/sr6_dh.toml")):
    ...     inq_num_dofs()
    4
    """

    __slots__ = ("ctx", "token")

    def __init__(self, robot: Robot, q_solut: ArrayLike | None = None,
                 configs: int | None = None, sub_id: int | None = None,
                 number: int | None = None) -> None:
        inv = robot.inverse
        self.ctx = KinContext(
            robot, np.zeros(robot.dofs) if q_solut is None else q_solut,
            configs if configs is not None else (inv.configs if inv else 1),
            sub_id if sub_id is not None else (inv.sub_id if inv else 0),
            number if number is not None else (inv.number if inv else None))
        self.token: contextvars.Token[KinContext | None] | None = None

    def __enter__(self) -> KinContext:
        self.token = _ACTIVE.set(self.ctx)
        return self.ctx

    def __exit__(self, *exc: object) -> None:
        assert self.token is not None
        _ACTIVE.reset(self.token)


def current() -> KinContext:
    """The active context, or :class:`NoActiveRobotError`."""
    ctx = _ACTIVE.get()
    if ctx is None:
        raise NoActiveRobotError(
            "no active robot: inq_* functions work inside a kinematics call made by "
            "er_dvlp.Host, or inside `with er_dvlp.activate(robot):`"
        )
    return ctx


def inq_num_dofs() -> int:
    """Number of axes of the active robot."""
    return current().robot.dofs


def inq_num_configs() -> int:
    """Number of configurations the call asks for (robot file ``[inverse].configs``)."""
    return current().configs


def inq_q_solut() -> Array:
    """Current joint values ``(dofs,)`` [rad or mm], a read-only view that cannot be made
    writable."""
    return current().q_solut


def inq_q(k: int) -> Array:
    """Output joint vector of configuration ``k`` (a writable view: ``inq_q(k)[:] = q``).

    Before the plugin writes it holds NaN, and its warning is ``WARN_CNFG`` (not provided).
    """
    ctx = current()
    if not 0 <= k < ctx.configs:
        raise IndexError(f"configuration {k} does not exist; this call has {ctx.configs} "
                         f"(0..{ctx.configs - 1})")
    return ctx.q[k]


class WarningBuffer(np.ndarray):
    """What :func:`inq_warnings` returns: a view of the call's int64 warning codes that
    refuses a value which is not an integer (``0.9``, ``2.5``, ``True``, ``"0"``,
    ``np.float64(0.0)``) instead of numpy's silent cast (0.9 would become 0, OK)."""

    def __setitem__(self, key: object, value: object) -> None:
        kind = np.asarray(value).dtype.kind
        if kind not in "iu":
            raise KinematicsError(
                f"inq_warnings()[{key!r}] = {value!r}: a warning is an integer WARN_* code "
                "(er_dvlp.WARN_OK, WARN_UNREACH, ...), not "
                f"{type(value).__name__}")
        super().__setitem__(key, value)  # type: ignore[no-untyped-call]

    def fill(self, value: object) -> None:
        self[...] = value


def inq_warnings() -> NDArray[np.int64]:
    """Output warning codes ``(configs,)``, writable: ``inq_warnings()[k] = WARN_OK``.
    Writing a value that is not an integer raises :class:`KinematicsError`."""
    return current().warnings.view(WarningBuffer)


def inq_verpolt() -> NDArray[np.int64]:
    """Joint directions ("verpolt"), +1 or -1 per axis."""
    return np.array([j.direction for j in current().robot.joints], dtype=np.int64)


def inq_joint_offset() -> Array:
    """Robot Joint Offsets per axis [rad or mm]."""
    return _readonly(current().robot.offsets)


def inq_achs_length() -> Array:
    """Universal z lengths per axis [mm] (universal and standard robots)."""
    return _readonly(current().robot.achs_lengths()[2])


def inq_achs_offsets1() -> Array:
    """Universal x lengths per axis [mm] (universal and standard robots)."""
    return _readonly(current().robot.achs_lengths()[0])


def inq_achs_offsets2() -> Array:
    """Universal y lengths per axis [mm] (universal and standard robots)."""
    return _readonly(current().robot.achs_lengths()[1])


def inq_rob_dh_activ() -> tuple[DHParams, ...]:
    """DH rows per axis: ``dh[i].theta``, ``.d``, ``.a``, ``.alfa`` (rad, mm); DH robots."""
    return current().robot.dh_table()


def inq_invkin_sub() -> int:
    """Sub_ID of this call (0..99)."""
    return current().sub_id


def inq_invkin_no() -> int | None:
    """Inverse Kinematic No. (slot) of this call."""
    return current().number


def inq_tTw() -> Array:
    """Tool frame tTw (TIP -> TCP), 4x4, read-only (a view that cannot be made writable)."""
    r = current().robot
    view: Array = r.cached("er_dvlp.context.tTw", lambda: readonly_view(r.tool))
    return view


def inq_bT0() -> Array:
    """Base frame bT0 (Robot Base to 1st Joint), 4x4, read-only (a view that cannot be
    made writable)."""
    r = current().robot
    view: Array = r.cached("er_dvlp.context.bT0", lambda: readonly_view(r.base))
    return view


def info_line_msg(text: object) -> None:
    """Write a line to the message window (the result's ``.messages``, logger
    ``er_dvlp.messages``). EASY-ROB's ``_info_line_msg(0, text)``."""
    ctx = current()
    line = str(text)
    ctx.messages.append(line)
    MESSAGE_LOGGER.info(line)


def rob_kin_chk_travel_range(q: ArrayLike) -> tuple[Array, NDArray[np.bool_]]:
    """Check joint values ``(..., dofs)`` against the active robot's travel ranges.

    Returns ``(q_in, ok)``: ``q_in`` with each rotary joint outside its range replaced
    by the +-360 deg alternative that lies inside, where one exists; ``ok`` ``(...)``
    True where every joint then lies inside. Give ``WARN_SWE_EXCEED`` where not ok.
    One float64 joint vector takes a compiled shortcut (~1 us): ``q_in`` a new array,
    ``ok`` a numpy bool.
    """
    r = current().robot
    if type(q) is np.ndarray and q.ndim == 1 and q.dtype == _F64 and q.shape[0] == r.dofs:
        L = r._cache.get("travel-ranges")
        if L is None:
            L = r.cached("travel-ranges", lambda: np.stack([r.lower, r.upper, r.rotary]))
        q_in = np.empty(q.shape[0])  # filled by the kernel (cheaper than its boxing)
        return q_in, (np.True_ if _hk().travel(q, L, q_in) else np.False_)
    q_in, inside = travel_range_alternative(q, r.lower, r.upper, r.rotary)
    return q_in, np.all(inside, axis=-1)


_F64 = np.dtype(np.float64)
