"""Conversion between the descriptions: ``dh``, ``mdh``, ``universal``, ``chain``.

Every robot reduces to its joint axes at zero model values (theta = 0) and the TIP frame
there; two serial chains with the same axes and the same TIP at zero have the same forward
kinematics everywhere (product of exponentials). A target description is fitted to that
geometry, keeping each joint's offset, direction and travel range, and a new base frame
bT0 where the target needs one; the result is then held to the source by FK over random
joint vectors (1e-9 mm, 1e-12 in the rotation). Where the target cannot express the robot,
:class:`ConversionError` says why:

- ``chain``: always (the URDF model holds any serial chain);
- ``universal``: every axis parallel to a coordinate axis of the TIP frame at zero;
- ``dh`` (standard): the TIP frame's x axis meets the last axis at a right angle;
- ``mdh`` (Craig): the TIP lies on the last axis with its z along it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from .._parts import with_posts
from ..errors import ErDvlpError
from ..robot import DHParams, Joint, Robot
from ._chainform import chain_form

__all__ = ["TARGETS", "ConversionError", "convert"]

Array = NDArray[np.float64]
TARGETS = ("dh", "mdh", "universal", "chain")
GEOM_TOL = 1e-9
FK_TOL = 1e-9


class ConversionError(ErDvlpError, ValueError):
    """The robot cannot be written exactly in the asked description (says why)."""


def _zero_geometry(robot: Robot) -> tuple[list[Array], list[Array], Array]:
    """World joint frames at theta = 0 (z or x/y: see axes), their axes, the TIP."""
    cf = chain_form(robot, fold_joint=False)
    G = np.eye(4)
    frames, axes = [], []
    for origin, e in zip(cf.origins, cf.axes, strict=True):
        G = G @ origin
        frames.append(G)
        axes.append(G[:3, :3] @ e)
    return frames, axes, G @ cf.tip


def _size(robot: Robot, frames: list[Array], tip: Array) -> float:
    pts = np.array([f[:3, 3] for f in [*frames, tip]])
    return float(max(1.0, np.abs(pts - robot.base[:3, 3]).max()))


def convert(robot: Robot, to: str) -> Robot:
    """``robot`` written as ``to`` (``dh``, ``mdh``, ``universal``, ``chain``), with the same
    joint values, TIP and tool; raises :class:`ConversionError` where it cannot be exact."""
    if to not in TARGETS:
        raise ConversionError(f"unknown description {to!r}; use {', '.join(TARGETS)} "
                              "(or urdf to write a URDF file)")
    if robot.kinematics == "plugin":
        raise ConversionError(f"{robot.name}: a 'plugin' robot's forward kinematics is its "
                              "plugin's; it has no description to convert")
    if to == robot.kinematics:
        return robot
    out = {"chain": _to_chain, "universal": _to_universal, "dh": _to_dh, "mdh": _to_mdh}[to](
        robot)
    out = out.replace(name=robot.name, tool=robot.tool, inverse=robot.inverse,
                      description=robot.description, numerical=robot.numerical,
                      plugins=robot.plugins, path=robot.path,
                      bodies=_move_bodies(robot, out), links=robot.links,
                      joints=tuple(dataclasses.replace(jo, name=ji.name)  # names survive
                                   for jo, ji in zip(out.joints, robot.joints, strict=True)))
    check_same(robot, out)
    return out


def check_same(a: Robot, b: Robot, n: int = 64, seed: int = 0) -> None:
    """Raise :class:`ConversionError` unless ``a`` and ``b`` give the same TIP (1e-9 mm)
    at ``n`` random joint vectors inside the travel ranges (+-pi or +-1000 mm if none)."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(a.lower), a.lower, np.where(a.rotary, -math.pi, -1000.0))
    hi = np.where(np.isfinite(a.upper), a.upper, np.where(a.rotary, math.pi, 1000.0))
    q = rng.uniform(lo, hi, (n, a.dofs))
    d = np.abs(a.forward(q) - b.forward(q))
    err_p, err_r = float(d[:, :3, 3].max()), float(d[:, :3, :3].max())
    if err_p > FK_TOL or err_r > FK_TOL:
        raise ConversionError(f"{a.name}: the {b.kinematics} rewrite differs from the "
                              f"{a.kinematics} source by {err_p:.3g} mm / {err_r:.3g} in the "
                              "rotation (its geometry is only nearly of that form); not "
                              "written: use chain, which holds any serial robot exactly")


def _move_bodies(src: Robot, dst: Robot) -> tuple[object, ...]:
    """Bodies re-placed on the target's axis frames (the same place in space)."""
    if not src.bodies:
        return ()
    import dataclasses

    q = np.zeros(src.dofs)
    Fs, Fd = src.link_frames(q), dst.link_frames(q)
    out = []
    for b in src.bodies:
        if b.axis == 0:
            out.append(b)
            continue
        off = np.linalg.inv(Fd[b.axis]) @ Fs[b.axis] @ np.asarray(b.offset)
        out.append(dataclasses.replace(b, offset=off))
    return tuple(out)


def _to_chain(robot: Robot) -> Robot:
    cf = chain_form(robot, fold_joint=False)
    joints = []
    base_inv = np.linalg.inv(robot.base)
    for i, (j, origin, e) in enumerate(zip(robot.joints, cf.origins, cf.axes, strict=True)):
        o = base_inv @ origin if i == 0 else np.array(origin)
        o.setflags(write=False)
        joints.append(Joint("Rz" if j.rotary else "Tz", offset=j.offset, direction=j.direction,
                            range=j.range, origin=o, unit=tuple(e.tolist())))  # type: ignore[arg-type]
    return Robot(name=robot.name, kinematics="chain",
                 joints=with_posts("chain", joints, cf.tip), base=robot.base)


def _to_universal(robot: Robot) -> Robot:
    frames, axes, tip = _zero_geometry(robot)
    R0 = tip[:3, :3]
    joints = []
    for i, (j, u) in enumerate(zip(robot.joints, axes, strict=True)):
        local = R0.T @ u
        k = int(np.argmax(np.abs(local)))
        if abs(abs(local[k]) - 1.0) > GEOM_TOL:
            raise ConversionError(
                f"{robot.name}: axis {i + 1} is not parallel to a coordinate axis of the TIP "
                "frame at zero (universal joints move about x, y or z of one common frame, "
                "and nothing turns the TIP after them); use chain or dh")
        sign = 1 if local[k] > 0 else -1
        nxt = frames[i + 1][:3, 3] if i + 1 < len(frames) else tip[:3, 3]
        x, y, z = (R0.T @ (nxt - frames[i][:3, 3])).tolist()
        joints.append(Joint(("R" if j.rotary else "T") + "xyz"[k], x, y, z,
                            offset=sign * j.offset, direction=sign * j.direction,
                            range=j.range))
    base = np.eye(4)
    base[:3, :3] = R0
    base[:3, 3] = frames[0][:3, 3]
    return Robot(name=robot.name, kinematics="universal", joints=tuple(joints), base=base)


def _angle(a: Array, b: Array, about: Array) -> float:
    return float(math.atan2(np.cross(a, b) @ about, a @ b))


def _dh_rows(robot: Robot) -> tuple[Array, list[tuple[float, float, float, float]], int]:
    """bT0, per row (theta, d, a, alpha) of a standard-DH fit, and the sign of the last
    axis (-1: it turns the other way round, joint direction and offset flipped so that the
    TIP's z can run along it), or ConversionError."""
    frames, axes, tip = _zero_geometry(robot)
    last = -1 if axes[-1] @ tip[:3, 2] < 0 else 1
    axes[-1] = last * axes[-1]
    tol = GEOM_TOL * _size(robot, frames, tip)
    n = robot.dofs
    pts = [f[:3, 3] for f in frames]
    z = [*axes[1:], tip[:3, 2]]  # z_i of DH frames 1..n (frame n = TIP)
    xs: list[Array] = []
    os_: list[Array] = []
    for i in range(n - 1):  # frame i+1: z along axis i+2, origin on it
        u, w, p, r = axes[i], axes[i + 1], pts[i], pts[i + 1]
        c = np.cross(u, w)
        if np.linalg.norm(c) > GEOM_TOL:
            x = c / np.linalg.norm(c)
            # closest point on line (r, w) to line (p, u)
            t = np.cross(r - p, u) @ c / (c @ c)
            o = r + t * w
        else:
            prev = os_[-1] if os_ else None
            base_pt = prev if prev is not None else p
            o = r + ((base_pt - r) @ w) * w
            v = o - base_pt
            if np.linalg.norm(v) > 1e-3 * tol:  # only coincident axes share x
                x = v / np.linalg.norm(v)
            else:
                x = xs[-1] if xs else _perp(u)
        xs.append(x)
        os_.append(o)
    # the TIP as frame n
    xT, oT = tip[:3, 0], tip[:3, 3]
    u_n = axes[-1]
    if abs(xT @ u_n) > GEOM_TOL:
        raise ConversionError(f"{robot.name}: the TIP frame's x axis is not perpendicular to "
                              f"axis {n} (standard DH ends with Tx(a) Rx(alpha) along it); "
                              "use mdh, universal or chain, or move the rest into the tool")
    # frame 0: z along axis 1, x along frame 1's x (theta_1 = 0 at zero), origin on axis 1
    # next to the old bT0's origin
    x1 = xs[0] if xs else xT
    o0 = pts[0] + ((robot.base[:3, 3] - pts[0]) @ axes[0]) * axes[0]
    xs_all = [x1, *xs, xT]
    os_all = [o0, *os_, oT]
    zs_all = [axes[0], *z]
    rows = []
    for i in range(n):
        zp, xp, op = zs_all[i], xs_all[i], os_all[i]
        zi, xi, oi = zs_all[i + 1], xs_all[i + 1], os_all[i + 1]
        v = oi - op
        d, a = float(v @ zp), float(v @ xi)
        if np.linalg.norm(v - d * zp - a * xi) > tol or abs(xi @ zp) > GEOM_TOL:
            what = "the TIP frame's x axis does not meet axis" if i == n - 1 else "frame"
            raise ConversionError(f"{robot.name}: {what} {i + 1}: no standard-DH row leads "
                                  "there; use mdh, universal or chain")
        rows.append((_angle(xp, xi, zp), d, a, _angle(zp, zi, xi)))
    base = np.eye(4)
    base[:3, 0], base[:3, 1], base[:3, 2], base[:3, 3] = x1, np.cross(axes[0], x1), axes[0], o0
    return base, rows, last


def _perp(u: Array) -> Array:
    e = np.eye(3)[int(np.argmin(np.abs(u)))]
    v = e - (e @ u) * u
    return v / np.linalg.norm(v)


def _dh_joints(robot: Robot, rows: list[tuple[float, float, float, float]], last: int = 1
               ) -> list[Joint]:
    out = []
    n = len(rows)
    for i, (j, (th, d, a, al)) in enumerate(zip(robot.joints, rows, strict=True)):
        jt = "R" if j.rotary else "T"
        s = last if i == n - 1 else 1
        out.append(Joint(f"{jt}z", dh=DHParams(jt, th, d, a, al), offset=s * j.offset,  # type: ignore[arg-type]
                         direction=s * j.direction, range=j.range))
    return out


def _to_dh(robot: Robot) -> Robot:
    if robot.kinematics == "mdh":  # regroup: always exact, with a new bT0
        from ..frames import rob_kin_rot, trans

        t = robot.dh_table()
        rows = [(r.theta, r.d, t[i + 1].a if i + 1 < len(t) else 0.0,
                 t[i + 1].alfa if i + 1 < len(t) else 0.0) for i, r in enumerate(t)]
        base = robot.base @ rob_kin_rot(0, t[0].alfa) @ trans(t[0].a, 0.0, 0.0)
        last = 1
    else:
        base, rows, last = _dh_rows(robot)
    return Robot(name=robot.name, kinematics="dh",
                 joints=tuple(_dh_joints(robot, rows, last)), base=base)


def _to_mdh(robot: Robot) -> Robot:
    dh = robot if robot.kinematics == "dh" else _to_dh(robot)
    t = dh.dh_table()
    if abs(t[-1].a) > GEOM_TOL * _size(robot, [], robot.forward(np.zeros(robot.dofs))) or abs(
            math.remainder(t[-1].alfa, 2 * math.pi)) > GEOM_TOL:
        raise ConversionError(f"{robot.name}: the TIP is not on axis {robot.dofs} with its z "
                              "along it (a modified-DH table ends at the last joint's frame); "
                              "use dh, universal or chain")
    rows = [(r.theta, r.d, t[i - 1].a if i else 0.0, t[i - 1].alfa if i else 0.0)
            for i, r in enumerate(t)]
    joints = with_posts("mdh", _dh_joints(dh, rows))
    return Robot(name=robot.name, kinematics="mdh", joints=joints, base=dh.base)
