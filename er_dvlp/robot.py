"""The robot model, its TOML loader and forward kinematics for every description.

Units: the robot file is in mm and degrees; a :class:`Robot` holds mm and radians.
Joint value q (what users and inverse kinematics see) and model value theta are
related as in EASY-ROB: ``q = direction * (theta + offset)``, so
``theta = direction * q - offset``. For a DH joint the table's theta (R) or d (T) is
added on top of theta.

Every description is reduced to one chain form: joint i contributes
``Motion_i(m_i) @ Post_i`` with ``m_i = theta_i + bias_i``, where ``Motion_i`` is a
rotation or translation about x, y or z and ``Post_i`` is constant; the chain starts
at ``base @ pre`` (:func:`_pre_frame`: identity except for ``mdh`` and ``chain``).
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import FrameError, KinematicsError, RobotFileError
from .frames import RAD, rob_kin_rot, trans, xyzabc_to_frame

__all__ = ["DHParams", "DHTable", "InverseSelection", "Joint", "Robot", "load_robot"]

Array = NDArray[np.float64]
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
        object.__setattr__(self, "_axis", tuple(j.axis for j in self.joints))
        object.__setattr__(self, "_rot", np.array([j.rotary for j in self.joints], dtype=bool))
        bias = [0.0 if j.dh is None else (j.dh.theta if j.rotary else j.dh.d) for j in self.joints]
        object.__setattr__(self, "_bias", np.array(bias, dtype=np.float64).reshape(n))
        post = np.stack([_post_frame(j) for j in self.joints])
        # per joint: translation of the constant part (or None), its rotation^T (or None)
        steps = []
        for P in post:
            t = P[:3, 3].copy() if np.any(P[:3, 3]) else None
            RT = np.ascontiguousarray(P[:3, :3].T) if not np.allclose(P[:3, :3], np.eye(3),
                                                                       rtol=0, atol=0) else None
            steps.append((t, RT))
        object.__setattr__(self, "_steps", tuple(steps))
        start = np.asarray(self.base, float) @ _pre_frame(self)
        object.__setattr__(self, "_start", start)
        # the same steps as Python floats, for the single-vector path
        object.__setattr__(self, "_py_base", start.tolist())
        object.__setattr__(self, "_py_steps", tuple(
            (j.axis, j.rotary, None if t is None else tuple(t.tolist()),
             None if RT is None else tuple(tuple(r) for r in RT.tolist()))
            for j, (t, RT) in zip(self.joints, steps, strict=True)))
        object.__setattr__(self, "_dir", np.array([j.direction for j in self.joints], float))
        object.__setattr__(self, "_off", np.array([j.offset for j in self.joints], float))
        object.__setattr__(self, "_py_range", ([j.range[0] for j in self.joints],
                                               [j.range[1] for j in self.joints]))
        object.__setattr__(self, "_py_rotary", [j.rotary for j in self.joints])
        object.__setattr__(self, "_py_dob", (self._dir.tolist(),  # type: ignore[attr-defined]
                                             self._off.tolist(),  # type: ignore[attr-defined]
                                             self._bias.tolist()))  # type: ignore[attr-defined]
        for name in ("base", "tool"):
            a = np.asarray(getattr(self, name), dtype=np.float64)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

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
        a = np.asarray(q, dtype=np.float64)
        if a.ndim == 0 or a.shape[-1] != self.dofs:
            raise FrameError(
                f"{self.name}: joint vector must have shape (..., {self.dofs}), got {a.shape}"
            )
        return a

    # --- forward kinematics -----------------------------------------------------
    def _chain(self, q: ArrayLike, frames: bool) -> tuple[Array, Array | None]:
        """Run the chain. Returns TIP frames and, if asked, the frame before each motion."""
        if self.kinematics == "plugin":
            raise KinematicsError(
                f"{self.name}: the forward kinematics of a 'plugin' robot comes from the "
                f"plugin on slot {self.inverse.number if self.inverse else '?'}; "
                "use Host(robot).forward(q)"
            )
        theta = self.theta(q)
        batch = theta.shape[:-1]
        if not batch and not frames:
            return self._run_one((theta + self._bias).tolist()), None  # type: ignore[attr-defined]
        m = theta.reshape(-1, self.dofs) + self._bias  # type: ignore[attr-defined]
        tip, before = self._run(m, self.dofs, frames)
        out = tip.reshape(*batch, 4, 4)
        if before is not None:
            return out, before.reshape(*batch, self.dofs, 4, 4)
        return out, None

    def _run_one(self, m: list[float]) -> Array:
        """The whole chain for one joint vector in Python floats: a dozen numpy calls
        cost more than the arithmetic of six 3x4 frames."""
        c0, c1, c2, p = self._py_cols(m)
        return np.array([[c0[0], c1[0], c2[0], p[0]], [c0[1], c1[1], c2[1], p[1]],
                         [c0[2], c1[2], c2[2], p[2]], [0.0, 0.0, 0.0, 1.0]])

    def _py_cols(self, m: list[float]) -> list[list[float]]:
        """Columns n, o, a, p (lists of 3 floats) of the frame after the first len(m)
        joints, for motion values m."""
        b = self._py_base  # type: ignore[attr-defined]
        cols = [[b[0][j], b[1][j], b[2][j]] for j in range(4)]
        for mi, (ax, rot, t, RT) in zip(m, self._py_steps, strict=False):  # type: ignore[attr-defined]
            if rot:
                u, v = (ax + 1) % 3, (ax + 2) % 3
                c, s = math.cos(mi), math.sin(mi)
                cu, cv = cols[u], cols[v]
                cols[u] = [c * cu[0] + s * cv[0], c * cu[1] + s * cv[1], c * cu[2] + s * cv[2]]
                cols[v] = [c * cv[0] - s * cu[0], c * cv[1] - s * cu[1], c * cv[2] - s * cu[2]]
            else:
                ca, p = cols[ax], cols[3]
                cols[3] = [p[0] + mi * ca[0], p[1] + mi * ca[1], p[2] + mi * ca[2]]
            c0, c1, c2 = cols[0], cols[1], cols[2]
            if t is not None:
                p = cols[3]
                t0, t1, t2 = t
                cols[3] = [p[0] + t0 * c0[0] + t1 * c1[0] + t2 * c2[0],
                           p[1] + t0 * c0[1] + t1 * c1[1] + t2 * c2[1],
                           p[2] + t0 * c0[2] + t1 * c1[2] + t2 * c2[2]]
            if RT is not None:
                (a0, a1, a2), (b0, b1, b2), (d0, d1, d2) = RT
                cols[0] = [a0 * c0[0] + a1 * c1[0] + a2 * c2[0],
                           a0 * c0[1] + a1 * c1[1] + a2 * c2[1],
                           a0 * c0[2] + a1 * c1[2] + a2 * c2[2]]
                cols[1] = [b0 * c0[0] + b1 * c1[0] + b2 * c2[0],
                           b0 * c0[1] + b1 * c1[1] + b2 * c2[1],
                           b0 * c0[2] + b1 * c1[2] + b2 * c2[2]]
                cols[2] = [d0 * c0[0] + d1 * c1[0] + d2 * c2[0],
                           d0 * c0[1] + d1 * c1[1] + d2 * c2[1],
                           d0 * c0[2] + d1 * c1[2] + d2 * c2[2]]
        return cols

    def _run(self, m: Array, k: int, frames: bool = False) -> tuple[Array, Array | None]:
        """The chain of the first ``k`` joints for motion values ``m (n, >=k)``.

        Returns the frames after joint k (``(n, 4, 4)``, constant part included) and, if
        asked, the frame before each motion ``(n, k, 4, 4)``.
        """
        th = np.ascontiguousarray(m[:, :k].T)
        n = th.shape[1]
        # column layout: cols[j] is column j (n, o, a, p) of every frame, rows x y z,
        # so each step works on contiguous (3, n) blocks and the constant part is one
        # small matrix product.
        cols = np.empty((4, 3, n))
        cols[:] = self._start[:3, :].T[:, :, None]  # type: ignore[attr-defined]
        before = np.empty((k, 4, 3, n)) if frames else None
        steps = self._steps  # type: ignore[attr-defined]
        axes = self._axis  # type: ignore[attr-defined]
        rotary = self._rot  # type: ignore[attr-defined]
        for i in range(k):
            if before is not None:
                before[i] = cols
            ax = axes[i]
            mi = th[i]
            if rotary[i]:
                u, v = (ax + 1) % 3, (ax + 2) % 3
                c, s = np.cos(mi), np.sin(mi)
                cu = cols[u].copy()
                cols[u] *= c
                cols[u] += s * cols[v]
                cols[v] *= c
                cols[v] -= s * cu
            else:
                cols[3] += mi * cols[ax]
            t, RT = steps[i]
            rot = cols[:3].reshape(3, 3 * n)
            if t is not None:
                cols[3] += (t @ rot).reshape(3, n)
            if RT is not None:
                cols[:3] = (RT @ rot).reshape(3, 3, n)
        out = np.empty((n, 4, 4))
        out[:, :3, :] = cols.transpose(2, 1, 0)
        out[:, 3, :] = (0.0, 0.0, 0.0, 1.0)
        if before is None:
            return out, None
        fr = np.empty((n, k, 4, 4))
        fr[:, :, :3, :] = before.transpose(3, 0, 2, 1)
        fr[:, :, 3, :] = (0.0, 0.0, 0.0, 1.0)
        return out, fr

    def forward(self, q: ArrayLike) -> Array:
        """Base -> TIP (flange) frame(s) ``(..., 4, 4)`` for joint values ``q (..., dofs)``.

        Includes the base frame bT0, not the tool (see :meth:`forward_tcp`).
        """
        if type(q) is np.ndarray and q.shape == (self.dofs,) and self.kinematics != "plugin":
            # one joint vector: straight to the Python-float chain
            d, o, b = self._py_dob  # type: ignore[attr-defined]
            qs = q.tolist()
            return self._run_one([d[i] * qs[i] - o[i] + b[i] for i in range(self.dofs)])
        return self._chain(q, frames=False)[0]

    def forward_tcp(self, q: ArrayLike) -> Array:
        """Base -> TCP frame(s): ``forward(q) @ tTw``."""
        return self.forward(q) @ self.tool

    def link_frames(self, q: ArrayLike) -> Array:
        """All link frames ``(..., dofs + 2, 4, 4)`` in base coordinates, for drawing.

        Index 0 is bT0 (the first joint's frame), index i (1..dofs) is the frame after
        joint i, index dofs+1 is the TCP. Index dofs is the TIP.
        """
        tip, before = self._chain(q, frames=True)
        assert before is not None
        return np.concatenate([before, tip[..., None, :, :],
                               (tip @ self.tool)[..., None, :, :]], axis=-3)

    def jacobian(self, q: ArrayLike) -> Array:
        """Geometric Jacobian ``(..., 6, dofs)`` of the TIP in base coordinates.

        Rows vx vy vz [mm/rad or mm/mm] and wx wy wz; column i is the TIP twist per
        unit of joint value q_i (the joint direction is included).
        """
        from .jacobian import geometric_jacobian

        return geometric_jacobian(self, q)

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


def load_robot(path: str | Path, **options: Any) -> Robot:
    """Read a robot file: TOML, or by its suffix a URDF (``.urdf``; options ``base_link``,
    ``tip_link``, see :func:`er_dvlp.formats.load_urdf`) or a ROS-Industrial OPW parameter
    file (``.yaml``/``.yml``). Raises :class:`RobotFileError` naming file and field."""
    p = Path(path)
    if p.suffix.lower() in (".urdf", ".yaml", ".yml"):
        from .formats import load_file

        return load_file(p, **options)
    if options:
        raise RobotFileError(p, None, f"options {sorted(options)} apply only to URDF files")
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RobotFileError(p, None, "no such file") from None
    except OSError as exc:
        raise RobotFileError(p, None, f"cannot read: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    return _parse(data, p)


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


def _parse(data: Mapping[str, Any], path: Path | None) -> Robot:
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
