"""The robot model and its forward kinematics for every description (its parts, joints
and DH rows, live in :mod:`er_dvlp._parts`; robot files are read by :mod:`er_dvlp.formats`,
``er_dvlp.load_robot``).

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
kinematics, link frames and Jacobian run in compiled kernels on these arrays
(er_dvlp/_kernels/chain.py and jacobian.py, numba imported on first use).
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._kernels import load
from ._parts import (
    DHParams,
    DHTable,
    InverseSelection,
    Joint,
    Kinematics,
    pre_frame,
)
from ._robot_dict import robot_fields
from .errors import FrameError, KinematicsError, RobotFileError
from .frames import rob_kin_rot, trans

__all__ = ["DHParams", "DHTable", "InverseSelection", "Joint", "Robot"]

Array = NDArray[np.float64]
_F64 = np.dtype(np.float64)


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
    #: link names, base first, then the link each joint moves, then the TIP's (dofs + 2;
    #: kept from a URDF, written back by ``convert --to urdf``), or () for the defaults
    links: tuple[str, ...] = ()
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
        if not frames and not jacobian:
            return load("chain").forward_batch(self._packed, Q).reshape(*batch, 4, 4), None, None  # type: ignore[attr-defined]
        tip, before, J = load("jacobian").frames_jacobian(self._packed, Q, frames, jacobian)  # type: ignore[attr-defined]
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
    def from_dict(cls, data: Mapping[str, Any], path: str | Path | None = None, *,
                  allow_outside_plugins: bool = False) -> Robot:
        """Build a robot from the parsed content of a robot file (see docs/robot-files.md);
        ``path`` is the file it came from (messages name it; plugins resolve from its
        folder and must lie inside it unless ``allow_outside_plugins``)."""
        return cls(**robot_fields(data, Path(path) if path is not None else None,
                                  allow_outside_plugins=allow_outside_plugins))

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
