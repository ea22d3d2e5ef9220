"""The robot model, its TOML loader and forward kinematics for every description.

Units: the robot file is in mm and degrees; a :class:`Robot` holds mm and radians.
Joint value q (what users and inverse kinematics see) and model value theta are
related as in EASY-ROB: ``q = direction * (theta + offset)``, so
``theta = direction * q - offset``. For a DH joint the table's theta (R) or d (T) is
added on top of theta.

Every description is reduced to one chain form: start at ``base @ pre`` (``pre`` a
constant frame, the identity for today's descriptions), then joint i contributes
``Motion_i(m_i) @ Post_i`` with ``m_i = theta_i + bias_i``, where ``Motion_i`` is a
rotation or translation about x, y or z and ``Post_i`` is constant; ``pre`` is
:func:`_pre_frame` (identity except for ``mdh`` and ``chain``). The forward
kinematics, link frames and Jacobian run in one compiled kernel on these arrays
(er_dvlp/_kernels/chain.py, numba imported on first use).
"""

from __future__ import annotations

import math
import numbers
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._kernels import load
from .errors import FrameError, KinematicsError, RobotFileError
from .frames import RAD, rob_kin_rot, trans, xyzabc_to_frame

__all__ = ["DHParams", "DHTable", "InverseSelection", "Joint", "Robot", "load_robot"]

Array = NDArray[np.float64]
_F64 = np.dtype(np.float64)
Kinematics = Literal["standard", "dh", "mdh", "universal", "chain", "plugin"]
MOTIONS = ("Rx", "Ry", "Rz", "Tx", "Ty", "Tz")
STANDARD_MOTIONS = ("Rz", "Ry", "Ry", "Rz", "Ry", "Rz")
STANDARD_KEYS = ("l1x", "l1y", "l1z", "l2x", "l2y", "l2z", "l3x", "l3y", "l3z", "l5z")


@dataclass(frozen=True)
class DHParams:
    """One row of ``inq_rob_dh_activ()`` as written: theta and alfa in rad, d and a in mm.

    In a ``dh`` table (standard) a and alfa lead from joint i to joint i+1; in an ``mdh``
    table (Craig) row i holds a_{i-1} and alpha_{i-1}, which lead from joint i-1 to joint i.
    """

    type: Literal["R", "T"]
    theta: float
    d: float
    a: float
    alfa: float

    @property
    def alpha(self) -> float:
        return self.alfa


class DHTable(tuple):  # type: ignore[type-arg]
    """The rows of ``inq_rob_dh_activ()`` (a tuple of :class:`DHParams`) and
    ``.convention``: ``"dh"`` (standard) or ``"mdh"`` (modified, Craig)."""

    convention: str

    def __new__(cls, rows: Sequence[DHParams], convention: str) -> DHTable:
        t = super().__new__(cls, rows)
        t.convention = convention
        return t


@dataclass(frozen=True)
class Joint:
    """One axis of a robot.

    ``motion`` is the chain motion ("Rx" .. "Tz"; DH, MDH and chain joints move
    about/along z). ``x, y, z`` are universal lengths [mm] (zero otherwise), ``dh`` the DH
    or MDH row as written (None otherwise). ``offset`` [rad or mm], ``direction`` +-1 and
    ``range`` (lo, hi) [rad or mm, joint values] as in the robot file.

    A ``chain`` joint (the URDF model) has ``origin``, the 4x4 frame [mm] from the previous
    joint's frame (the robot base for joint 1) to this joint's frame, fixed joints before it
    folded in, and ``unit``, its axis (unit vector) in that frame. ``post`` is the constant
    frame after the motion for the descriptions where it depends on the next row (``mdh``,
    ``chain``); the loader and ``er_dvlp.formats`` fill it (``with_posts``).
    """

    motion: str
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    dh: DHParams | None = None
    offset: float = 0.0
    direction: int = 1
    range: tuple[float, float] = (-math.inf, math.inf)
    origin: Array | None = field(default=None, compare=False)
    unit: tuple[float, float, float] | None = None
    post: Array | None = field(default=None, compare=False, repr=False)

    @property
    def rotary(self) -> bool:
        return self.motion[0] == "R"

    @property
    def axis(self) -> int:
        return "xyz".index(self.motion[1])


@dataclass(frozen=True)
class InverseSelection:
    """The robot file's ``[inverse]``: Inverse Kinematic No., Sub_ID, configurations."""

    number: int
    sub_id: int = 0
    configs: int = 1


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot: its joints, base frame bT0, tool frame tTw and inverse selection.

    Build one with :func:`load_robot` or :meth:`Robot.from_dict`. All arrays are
    float64; frames are 4x4 with columns n, o, a, p.
    """

    name: str
    kinematics: Kinematics
    joints: tuple[Joint, ...]
    base: Array = field(default_factory=lambda: np.eye(4))
    tool: Array = field(default_factory=lambda: np.eye(4))
    inverse: InverseSelection | None = None
    plugins: tuple[Path, ...] = ()
    path: Path | None = None
    standard: Mapping[str, float] | None = None
    description: str = ""
    numerical: Mapping[str, Any] = field(default_factory=dict)
    bodies: tuple[Any, ...] = ()
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def cached(self, key: str, build: Any) -> Any:
        """Memo of derived data (a solver's geometry): ``build()`` runs once per robot."""
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def __post_init__(self) -> None:
        n = len(self.joints)
        for name in ("base", "tool"):
            a = np.asarray(getattr(self, name), dtype=np.float64)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        # the chain form (module docstring): start = base @ pre, per joint the motion's
        # axis, rotary flag, constant frame Post_i, direction, offset and bias
        axes = np.array([j.axis for j in self.joints], dtype=np.int64).reshape(n)
        rot = np.array([j.rotary for j in self.joints], dtype=bool).reshape(n)
        bias = [0.0 if j.dh is None else (j.dh.theta if j.rotary else j.dh.d) for j in self.joints]
        directions = np.array([j.direction for j in self.joints], float).reshape(n)
        offsets = np.array([j.offset for j in self.joints], float).reshape(n)
        pre = np.asarray(_pre_frame(self), dtype=np.float64)
        posts = np.stack([_post_frame(j) for j in self.joints])
        start = self.base @ pre
        for name, value in (("_axis", tuple(int(a) for a in axes)), ("_axes", axes),
                            ("_rot", rot), ("_bias", np.array(bias, float).reshape(n)),
                            ("_dir", directions), ("_off", offsets), ("_pre", pre),
                            ("_posts", posts), ("_start", start)):
            object.__setattr__(self, name, value)
        # the kernels' input (_pack_chain, plain numpy: no numba here)
        object.__setattr__(self, "_packed", _pack_chain(
            start, axes, rot, posts, directions, offsets, self._bias))  # type: ignore[attr-defined]
        object.__setattr__(self, "_shape1", (n,))

    # --- joint data ---------------------------------------------------------------
    @property
    def dofs(self) -> int:
        """Number of axes."""
        return len(self.joints)

    @property
    def rotary(self) -> NDArray[np.bool_]:
        """``(dofs,)`` True for rotary joints."""
        return self._rot.copy()  # type: ignore[attr-defined,no-any-return]

    @property
    def directions(self) -> Array:
        """``(dofs,)`` joint directions +-1."""
        return self._dir.copy()  # type: ignore[attr-defined,no-any-return]

    @property
    def offsets(self) -> Array:
        """``(dofs,)`` Robot Joint Offsets [rad or mm]."""
        return self._off.copy()  # type: ignore[attr-defined,no-any-return]

    @property
    def lower(self) -> Array:
        """``(dofs,)`` lower travel limits [rad or mm] (``-inf`` if unlimited)."""
        return np.array([j.range[0] for j in self.joints], dtype=np.float64)

    @property
    def upper(self) -> Array:
        """``(dofs,)`` upper travel limits [rad or mm] (``+inf`` if unlimited)."""
        return np.array([j.range[1] for j in self.joints], dtype=np.float64)

    def theta(self, q: ArrayLike) -> Array:
        """Model values ``theta = direction * q - offset`` of joint values ``q``."""
        q = self._check_q(q)
        return self._dir * q - self._off  # type: ignore[attr-defined,no-any-return]

    def q_from_theta(self, theta: ArrayLike) -> Array:
        """Joint values ``q = direction * (theta + offset)`` of model values."""
        return self._dir * (np.asarray(theta, dtype=np.float64) + self._off)  # type: ignore[attr-defined,no-any-return]

    def within_range(self, q: ArrayLike) -> NDArray[np.bool_]:
        """``(...)`` True where every joint of ``q`` lies inside its travel range."""
        q = self._check_q(q)
        return np.all((q >= self.lower - 1e-9) & (q <= self.upper + 1e-9), axis=-1)

    def _check_q(self, q: ArrayLike) -> Array:
        """``q`` as float64 ``(..., dofs)``; FrameError naming the shape and dtype if the
        joints are not real numbers (strings, complex, ragged lists) or the shape is wrong."""
        try:
            a = np.asarray(q)
        except ValueError:  # a ragged sequence
            raise FrameError(f"{self.name}: joint values must be an array (..., {self.dofs}) "
                             f"of real numbers [rad or mm], got a ragged sequence") from None
        if a.dtype != _F64:
            conv = None
            if a.dtype.kind in "biuf" or (a.dtype.kind == "O" and all(
                    isinstance(x, numbers.Real) for x in a.flat)):  # not None, "1", 1j
                conv = a.astype(np.float64)
            if conv is None:
                raise FrameError(
                    f"{self.name}: joint values must be real numbers [rad or mm], got an "
                    f"array of shape {a.shape} and dtype {a.dtype}")
            a = conv
        if a.ndim == 0 or a.shape[-1] != self.dofs:
            raise FrameError(
                f"{self.name}: joint vector must have shape (..., {self.dofs}), got {a.shape}"
            )
        return a

    # --- forward kinematics -----------------------------------------------------
    def _kernel(self, q: ArrayLike, frames: bool, jacobian: bool
                ) -> tuple[Array, Array | None, Array | None]:
        """The chain kernel on joint values ``q (..., dofs)``: TIP frames ``(..., 4, 4)``
        and, if asked, the frame before each motion ``(..., dofs, 4, 4)`` and the
        geometric Jacobian ``(..., 6, dofs)`` (see :meth:`jacobian`)."""
        self._no_plugin()
        a = self._check_q(q)
        batch = a.shape[:-1]
        Q = np.ascontiguousarray(a.reshape(-1, self.dofs))
        ch = load("chain")
        if not frames and not jacobian:
            return ch.forward(self._packed, Q).reshape(*batch, 4, 4), None, None  # type: ignore[attr-defined]
        tip, before, J = ch.frames_jacobian(self._packed, Q, frames, jacobian)  # type: ignore[attr-defined]
        n = self.dofs
        return (tip.reshape(*batch, 4, 4),
                before.reshape(*batch, n, 4, 4) if frames else None,
                J.reshape(*batch, 6, n) if jacobian else None)

    def _no_plugin(self) -> None:
        if self.kinematics == "plugin":
            raise KinematicsError(
                f"{self.name}: the forward kinematics of a 'plugin' robot comes from the "
                f"plugin on slot {self.inverse.number if self.inverse else '?'}; "
                "use Host(robot).forward(q)"
            )

    def _chain(self, q: ArrayLike, frames: bool) -> tuple[Array, Array | None]:
        """Run the chain on joint values ``q (..., dofs)``. Returns TIP frames
        ``(..., 4, 4)`` and, if asked, the frame before each motion ``(..., dofs, 4, 4)``."""
        tip, before, _ = self._kernel(q, frames, False)
        return tip, before

    def forward(self, q: ArrayLike) -> Array:
        """Base -> TIP (flange) frame(s) ``(..., 4, 4)`` for joint values ``q (..., dofs)``
        [rad or mm]; one vector ``(dofs,)`` gives one frame ``(4, 4)``.

        Includes the base frame bT0, not the tool (see :meth:`forward_tcp`). A joint
        vector with an inf or NaN entry gives a frame of NaN (all 16 entries) for that
        vector, single or in a batch; no exception and no RuntimeWarning (the other
        vectors of a batch are unaffected). Joints that are not real numbers (strings,
        complex) or a wrong shape raise :class:`~er_dvlp.errors.FrameError`.
        """
        if (type(q) is np.ndarray and q.shape == self._shape1  # type: ignore[attr-defined]
                and q.dtype == _F64 and q.flags.c_contiguous
                and self.kinematics != "plugin"):
            # one joint vector: straight to the kernel as a batch of one
            return load("chain").forward(self._packed, q.reshape(1, -1))[0]  # type: ignore[attr-defined,no-any-return]
        return self._kernel(q, False, False)[0]

    def forward_tcp(self, q: ArrayLike) -> Array:
        """Base -> TCP frame(s): ``forward(q) @ tTw``."""
        return self.forward(q) @ self.tool

    def link_frames(self, q: ArrayLike) -> Array:
        """All link frames ``(..., dofs + 2, 4, 4)`` in base coordinates, for drawing.

        Index 0 is bT0 (the first joint's frame), index i (1..dofs) is the frame after
        joint i, index dofs+1 is the TCP. Index dofs is the TIP. NaN for a joint vector
        with an inf or NaN entry (as :meth:`forward`).
        """
        tip, before, _ = self._kernel(q, True, False)
        assert before is not None
        return np.concatenate([before, tip[..., None, :, :],
                               (tip @ self.tool)[..., None, :, :]], axis=-3)

    def jacobian(self, q: ArrayLike) -> Array:
        """Geometric Jacobian ``(..., 6, dofs)`` of the TIP in base coordinates.

        Rows vx vy vz [mm/rad or mm/mm] and wx wy wz; column i is the TIP twist per
        unit of joint value q_i (the joint direction is included). NaN for a joint
        vector with an inf or NaN entry (as :meth:`forward`).
        """
        return self._kernel(q, False, True)[2]  # type: ignore[return-value]

    # --- description data for the inq_* functions -------------------------------
    def achs_lengths(self) -> tuple[Array, Array, Array]:
        """Universal lengths per axis ``(x, y, z)`` [mm], each ``(dofs,)``."""
        if self.kinematics not in ("universal", "standard"):
            raise RobotFileError(
                self.path or self.name, "kinematics",
                f"the robot is described as {self.kinematics!r}; universal lengths "
                "(inq_achs_length, inq_achs_offsets1/2) exist only for universal and "
                "standard robots; read inq_rob_dh_activ() instead",
            )
        xs = np.array([j.x for j in self.joints])
        ys = np.array([j.y for j in self.joints])
        zs = np.array([j.z for j in self.joints])
        return xs, ys, zs

    def dh_table(self) -> DHTable:
        """The DH or MDH rows as written (``inq_rob_dh_activ()``), with ``.convention``
        ``"dh"`` or ``"mdh"``."""
        if self.kinematics not in ("dh", "mdh"):
            raise RobotFileError(
                self.path or self.name, "kinematics",
                f"the robot is described as {self.kinematics!r}, not 'dh' or 'mdh'; "
                "inq_rob_dh_activ() exists only for DH and MDH robots; read "
                "inq_achs_length() and inq_achs_offsets1/2() instead (universal), or "
                "convert it (er-dvlp convert FILE --to dh)",
            )
        return DHTable([j.dh for j in self.joints], self.kinematics)  # type: ignore[misc]

    # --- construction -------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Mapping[str, Any], path: str | Path | None = None) -> Robot:
        """Build a robot from the parsed content of a robot file (see docs/robot-files.md)."""
        return _parse(data, Path(path) if path is not None else None)

    def replace(self, **changes: Any) -> Robot:
        """A copy with some fields changed (e.g. ``tool=...``)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, kinematics={self.kinematics!r}, dofs={self.dofs})"


def _pre_frame(robot: Robot) -> Array:
    """The constant frame between bT0 and joint 1's motion: Rx(alpha_0) Tx(a_0) of an MDH
    table's first row, origin_1 @ A_1 of a chain (A_1 turns z onto joint 1's axis),
    identity for the other descriptions."""
    if not robot.joints or robot.kinematics not in ("mdh", "chain"):
        return np.eye(4)
    if any(j.post is None for j in robot.joints):
        raise KinematicsError(
            f"{robot.name}: the joints of a {robot.kinematics!r} robot need their constant "
            "frames: build them with er_dvlp.formats.with_posts(kinematics, joints, tip) "
            "or load the robot from a file")
    from .formats._chain import pre_frame

    return pre_frame(robot.kinematics, robot.joints[0])


def _pack_chain(start: Array, axes: NDArray[np.int64], rotary: NDArray[np.bool_],
                posts: Array, direction: Array, offset: Array, bias: Array) -> Array:
    """The chain kernels' robot input ``(dofs + 1, 20)`` float64 (layout in
    er_dvlp/_kernels/chain.py): the start frame ``base @ pre`` (4, 4), then per joint its
    constant frame Post_i (4, 4), axis (0 x, 1 y, 2 z), rotary flag, direction, offset
    and bias [rad or mm], and whether Post_i's rotation is the identity."""
    n = len(axes)
    c = np.zeros((n + 1, 20))
    c[0, :12] = start[:3, :4].ravel()
    c[1:, :12] = posts[:, :3, :4].reshape(n, 12)
    c[1:, 12] = axes
    c[1:, 13] = rotary
    c[1:, 14] = direction
    c[1:, 15] = offset
    c[1:, 16] = bias
    c[1:, 17] = [np.array_equal(P[:3, :3], np.eye(3)) for P in posts]
    c.setflags(write=False)
    return c


def _post_frame(j: Joint) -> Array:
    if j.post is not None:  # mdh and chain: it depends on the next row
        return np.array(j.post, dtype=np.float64)
    if j.dh is not None:
        d = j.dh
        rest = rob_kin_rot(0, d.alfa)
        if j.rotary:  # Rz(theta) Tz(d) Tx(a) Rx(alpha)
            return trans(0.0, 0.0, d.d) @ trans(d.a, 0.0, 0.0) @ rest
        # Rz(theta) Tz(d + m) Tx(a) Rx(alpha) == Tz(d + m) Rz(theta) Tx(a) Rx(alpha)
        return rob_kin_rot(2, d.theta) @ trans(d.a, 0.0, 0.0) @ rest
    return trans(j.x, j.y, j.z)


# --- loader ---------------------------------------------------------------------------


def load_robot(path: str | Path, *, allow_outside_plugins: bool = False,
               **options: Any) -> Robot:
    """Read a robot file: TOML (UTF-8), or by its suffix a URDF (``.urdf``; options
    ``base_link``, ``tip_link``, see :func:`er_dvlp.formats.load_urdf`) or a ROS-Industrial
    OPW parameter file (``.yaml``/``.yml``). Raises :class:`RobotFileError` naming file and
    field.

    The file's ``plugins`` entries must lie inside the file's own folder (relative paths
    such as ``"my_kin.py"`` or ``"plugins/"``); an absolute path or one that leaves the
    folder (``"../x.py"``) is refused, since loading a robot file would run that code.
    ``allow_outside_plugins=True`` accepts them, for a robot file you trust (on the command
    line: ``--trust-robot-plugins``).
    """
    if not isinstance(path, str) and not hasattr(path, "__fspath__"):
        raise RobotFileError(repr(path), None, "a robot file is given by its path (a str or "
                             f"pathlib.Path), got {type(path).__name__}")
    p = Path(path)
    if p.suffix.lower() in (".urdf", ".yaml", ".yml"):
        from .formats import load_file

        return load_file(p, **options)
    if options:
        raise RobotFileError(p, None, f"options {sorted(options)} apply only to URDF files")
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise RobotFileError(p, None, "no such file") from None
    except OSError as exc:
        raise RobotFileError(p, None, f"cannot read: {exc.strerror or exc}") from None
    text = _decode(p, raw)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    return _parse(data, p, allow_outside_plugins=allow_outside_plugins)


def _decode(p: Path, raw: bytes) -> str:
    """The text of a robot file: UTF-8 (a leading UTF-8 byte-order mark is dropped)."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise RobotFileError(p, None, "is UTF-16 encoded; robot files are UTF-8 text "
                             "(save it again as UTF-8)")
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise RobotFileError(p, None, f"is not a text file (a NUL byte at line {line}, byte "
                             f"offset {nul}); robot files are UTF-8 TOML text")
    try:
        return raw.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise RobotFileError(p, None, f"is not UTF-8: byte 0x{raw[exc.start]:02X} at line "
                             f"{line}, column {col} (byte offset {exc.start}); save the "
                             "file as UTF-8 (a Latin-1 umlaut in a comment is enough)"
                             ) from None


class _Reader:
    """Typed access to one table of a robot file, with messages naming the field."""

    def __init__(self, path: Path | str, prefix: str, table: Mapping[str, Any]) -> None:
        self.path = path
        self.prefix = prefix
        self.table = table

    def err(self, key: str | None, problem: str) -> RobotFileError:
        name = self.prefix if key is None else (f"{self.prefix}.{key}" if self.prefix else key)
        return RobotFileError(self.path, name or None, problem)

    def only(self, allowed: Sequence[str]) -> None:
        for key in self.table:
            if key not in allowed:
                raise self.err(key, f"unknown key; allowed here: {', '.join(allowed)}")

    def number(self, key: str, default: float | None = None) -> float:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (a number is required)")
            return default
        v = self.table[key]
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise self.err(key, f"must be a number, got {type(v).__name__} {v!r}")
        if not math.isfinite(v):
            raise self.err(key, f"must be finite, got {v!r}")
        return float(v)

    def integer(self, key: str, default: int | None = None) -> int:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (an integer is required)")
            return default
        v = self.table[key]
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.err(key, f"must be an integer, got {type(v).__name__} {v!r}")
        return v

    def string(self, key: str, default: str | None = None) -> str:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (a string is required)")
            return default
        v = self.table[key]
        if not isinstance(v, str):
            raise self.err(key, f"must be a string, got {type(v).__name__} {v!r}")
        return v

    def vector(self, key: str, n: int, default: Sequence[float] | None = None) -> list[float]:
        if key not in self.table:
            if default is None:
                raise self.err(key, f"missing (a list of {n} numbers is required)")
            return list(default)
        v = self.table[key]
        if not isinstance(v, list) or len(v) != n:
            raise self.err(key, f"must be a list of {n} numbers, got {v!r}")
        out = []
        for i, x in enumerate(v):
            if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                raise self.err(f"{key}[{i}]", f"must be a finite number, got {x!r}")
            out.append(float(x))
        return out

    def sub(self, key: str, required: bool = False) -> _Reader | None:
        if key not in self.table:
            if required:
                raise self.err(key, "missing table")
            return None
        v = self.table[key]
        if not isinstance(v, Mapping):
            raise self.err(key, f"must be a table, got {type(v).__name__}")
        return _Reader(self.path, f"{self.prefix}.{key}" if self.prefix else key, v)


TOP_KEYS = ("name", "description", "kinematics", "inverse", "base", "tool", "joints",
            "standard", "plugins", "numerical", "bodies")
NUMERICAL_KEYS = ("tol_rot", "tol_trans", "iterations", "weights", "mask", "restarts", "seed")


def _frame_table(r: _Reader | None) -> Array:
    if r is None:
        return np.eye(4)
    r.only(("xyz", "abc"))
    xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
    abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
    return xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))


def _plugins_inside(top: _Reader, root: Path, raw: Sequence[str], paths: Sequence[Path]
                    ) -> None:
    """Refuse a robot file's plugin entry that is absolute or leaves the file's folder."""
    inside = root.resolve()
    for i, (x, full) in enumerate(zip(raw, paths, strict=True)):
        absolute = Path(x).is_absolute()
        if absolute or not full.is_relative_to(inside):
            why = "is an absolute path" if absolute else f"leaves the robot file's folder {inside}"
            raise top.err(f"plugins[{i}]", f"{x!r} {why}: a robot file names its plugins by "
                          "paths inside its own folder, since loading it runs their code. If "
                          "you trust this file, pass allow_outside_plugins=True to load_robot "
                          "(command line: --trust-robot-plugins)")


def _parse(data: Mapping[str, Any], path: Path | None, *,
           allow_outside_plugins: bool = False) -> Robot:
    where: Path | str = path if path is not None else "<robot>"
    top = _Reader(where, "", data)
    top.only(TOP_KEYS)
    name = top.string("name")
    kin = top.string("kinematics")
    if kin not in ("standard", "dh", "mdh", "universal", "chain", "plugin"):
        raise top.err("kinematics", f"unknown description {kin!r}; use 'standard', 'dh', "
                      "'mdh', 'universal', 'chain' (or 'plugin' for a forward kinematics "
                      "from a plugin)")
    description = top.string("description", "")

    inverse = None
    inv = top.sub("inverse")
    if inv is not None:
        inv.only(("number", "sub_id", "configs"))
        number = inv.integer("number")
        if not 2 <= number <= 99:
            raise inv.err("number", f"must be 2..99 (Inverse Kinematic No.), got {number}")
        sub_id = inv.integer("sub_id", 0)
        if not 0 <= sub_id <= 99:
            raise inv.err("sub_id", f"must be 0..99, got {sub_id}")
        configs = inv.integer("configs", 1)
        if not 0 <= configs <= 8:
            raise inv.err("configs", f"must be 0..8, got {configs}")
        inverse = InverseSelection(number, sub_id, configs)

    base = _frame_table(top.sub("base"))
    tool = _frame_table(top.sub("tool"))

    plugins: list[Path] = []
    if "plugins" in data:
        raw = data["plugins"]
        if not isinstance(raw, list) or not all(isinstance(x, str) for x in raw):
            raise top.err("plugins", f"must be a list of file paths (strings), got {raw!r}")
        root = path.parent if path is not None else Path.cwd()
        plugins = [(root / x).resolve() for x in raw]
        if path is not None and not allow_outside_plugins:
            _plugins_inside(top, root, raw, plugins)

    raw_joints = data.get("joints")
    if raw_joints is None:
        raise top.err("joints", "missing: one [[joints]] table per axis is required")
    if not isinstance(raw_joints, list) or not raw_joints or not all(
        isinstance(t, Mapping) for t in raw_joints
    ):
        raise top.err("joints", "must be one or more [[joints]] tables")

    common = ("offset", "direction", "range")
    standard = None
    if kin == "standard":
        if len(raw_joints) != 6:
            raise top.err("joints", f"a 'standard' (RRR:RRR) robot has exactly 6 axes, got "
                          f"{len(raw_joints)}; describe it as 'dh' or 'universal'")
        st = top.sub("standard", required=True)
        assert st is not None
        st.only((*STANDARD_KEYS, "l6z"))
        if "l5z" in st.table and "l6z" in st.table:
            raise st.err("l6z", "give l5z or its old name l6z, not both")
        standard = {k: st.number(k, 0.0) for k in STANDARD_KEYS}
        if "l6z" in st.table:
            standard["l5z"] = st.number("l6z")
        lens = [(standard["l1x"], standard["l1y"], standard["l1z"]),
                (standard["l2x"], standard["l2y"], standard["l2z"]),
                (standard["l3x"], standard["l3y"], standard["l3z"]),
                (0.0, 0.0, 0.0), (0.0, 0.0, standard["l5z"]), (0.0, 0.0, 0.0)]
    elif "standard" in data:
        raise top.err("standard", f"only a 'standard' robot has a [standard] table, "
                      f"this one is {kin!r}")

    joints = []
    fixed = np.eye(4)  # chain: fixed joints since the last moving one
    for i, table in enumerate(raw_joints):
        r = _Reader(where, f"joints[{i}]", table)
        axis_u = origin = None
        if kin == "chain":
            from .formats._chain import read_chain_joint

            fixed, origin, axis_u = read_chain_joint(r, fixed, common)
            if origin is None:  # a fixed joint
                continue
            motion = "Rz" if r.table.get("type", "R") == "R" else "Tz"
            x = y = z = 0.0
            dh = None
        elif kin == "standard":
            r.only(common)
            motion = STANDARD_MOTIONS[i]
            x, y, z = lens[i]
            dh = None
        elif kin == "universal":
            r.only(("motion", "x", "y", "z", *common))
            motion = r.string("motion")
            if motion not in MOTIONS:
                raise r.err("motion", f"unknown motion {motion!r}; use one of "
                            f"{', '.join(MOTIONS)}")
            x, y, z = r.number("x", 0.0), r.number("y", 0.0), r.number("z", 0.0)
            dh = None
        elif kin in ("dh", "mdh"):
            r.only(("type", "theta", "d", "a", "alpha", *common))
            jt = r.string("type", "R")
            if jt not in ("R", "T"):
                raise r.err("type", f"must be 'R' (rotation) or 'T' (translation), got {jt!r}")
            motion = "Rz" if jt == "R" else "Tz"
            dh = DHParams(jt, r.number("theta", 0.0) * RAD, r.number("d", 0.0),  # type: ignore[arg-type]
                          r.number("a", 0.0), r.number("alpha", 0.0) * RAD)
            x = y = z = 0.0
        else:  # plugin: the forward kinematics comes from the plugin on [inverse].number
            r.only(("type", *common))
            jt = r.string("type", "R")
            if jt not in ("R", "T"):
                raise r.err("type", f"must be 'R' (rotation) or 'T' (translation), got {jt!r}")
            motion = "Rz" if jt == "R" else "Tz"
            x = y = z = 0.0
            dh = None
        unit = RAD if motion[0] == "R" else 1.0
        offset = r.number("offset", 0.0) * unit
        direction = r.integer("direction", 1)
        if direction not in (1, -1):
            raise r.err("direction", f"must be 1 or -1, got {direction}")
        lo, hi = -math.inf, math.inf
        if "range" in table:
            lo_d, hi_d = r.vector("range", 2)
            if lo_d > hi_d:
                raise r.err("range", f"min {lo_d:g} is greater than max {hi_d:g}")
            lo, hi = lo_d * unit, hi_d * unit
        joints.append(Joint(motion, x, y, z, dh, offset, direction, (lo, hi), origin,
                            axis_u))  # type: ignore[arg-type]
    if kin == "chain" and not joints:
        raise top.err("joints", "a chain needs at least one 'R' or 'T' joint")
    if kin in ("mdh", "chain"):
        from .formats._chain import with_posts

        joints = list(with_posts(kin, joints, fixed))

    numerical: dict[str, Any] = {}
    num = top.sub("numerical")
    if num is not None:
        num.only(NUMERICAL_KEYS)
        if "tol_rot" in num.table:
            numerical["tol_rot"] = num.number("tol_rot") * RAD
        if "tol_trans" in num.table:
            numerical["tol_trans"] = num.number("tol_trans")
        for key in ("iterations", "restarts", "seed"):
            if key in num.table:
                numerical[key] = num.integer(key)
                if numerical[key] < (1 if key == "iterations" else 0):
                    raise num.err(key, f"must be >= {1 if key == 'iterations' else 0}")
        for key in ("tol_rot", "tol_trans"):
            if key in numerical and numerical[key] <= 0:
                raise num.err(key, "must be > 0")
        if "weights" in num.table:
            wts = num.vector("weights", len(joints))
            if any(not 0.0 <= x <= 1.0 for x in wts):
                raise num.err("weights", f"each joint weight must be 0..1, got {wts}")
            numerical["weights"] = tuple(wts)
        if "mask" in num.table:
            mask = num.vector("mask", 6)
            if any(x not in (0.0, 1.0) for x in mask):
                raise num.err("mask", f"each entry is 1 (used) or 0 (masked out), got {mask}")
            numerical["mask"] = tuple(mask)

    bodies: tuple[Any, ...] = ()
    if "bodies" in data:
        from .bodies import parse_bodies

        bodies = parse_bodies(where, data["bodies"], len(joints))

    if kin == "plugin" and inverse is None:
        raise top.err("inverse", "a 'plugin' robot needs [inverse] number = the slot whose "
                      "plugin brings the forward kinematics")

    return Robot(name=name, kinematics=kin, joints=tuple(joints), base=base, tool=tool,  # type: ignore[arg-type]
                 inverse=inverse, plugins=tuple(plugins), path=path, standard=standard,
                 description=description, numerical=numerical, bodies=bodies)
