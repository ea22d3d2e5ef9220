"""A robot as robot-file text (TOML, mm and degrees) for ``dh``, ``mdh``, ``universal``,
``chain`` and ``standard`` robots; floats are written in full (``repr``) so that the file
loads back to the same numbers up to the degree <-> radian rounding."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .._parts import align
from ..bodies import split_offset
from ..frames import DEG, frame_to_xyzabc
from ..robot import Robot

__all__ = ["to_toml"]


def _num(x: float) -> str:
    v = float(x) + 0.0
    return repr(v) if v != int(v) or abs(v) >= 1e15 else f"{v:.1f}"


def _vec(v: object) -> str:
    return "[" + ", ".join(_num(x) for x in v) + "]"  # type: ignore[attr-defined]


def _str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _frame(name: str, T: np.ndarray, lines: list[str], always: bool = False) -> None:
    if not always and np.array_equal(T, np.eye(4)):
        return
    v = frame_to_xyzabc(T)
    lines += ["", f"[{name}]", f"xyz = {_vec(v[:3])}", f"abc = {_vec(v[3:] * DEG)}"]


def to_toml(robot: Robot, out_dir: str | Path | None = None) -> str:
    """Robot-file text; mesh paths relative to ``out_dir`` (absolute if None); a scaled
    body (a URDF mesh in m) keeps its ``scale``."""
    k = robot.kinematics
    lines = [f"# written by er-dvlp convert: kinematics {k!r}, mm and degrees",
             f"name = {_str(robot.name)}"]
    if robot.description:
        lines.append(f"description = {_str(robot.description)}")
    lines.append(f"kinematics = {_str(k)}")
    if robot.links:  # a top-level key: before the first table
        lines.append(f"links = [{', '.join(_str(x) for x in robot.links)}]")
    if robot.inverse is not None:
        inv = robot.inverse
        lines += ["", "[inverse]", f"number = {inv.number}", f"sub_id = {inv.sub_id}",
                  f"configs = {inv.configs}"]
    _frame("base", robot.base, lines)
    _frame("tool", robot.tool, lines)
    if k == "standard" and robot.standard is not None:
        lines += ["", "[standard]", *(f"{key} = {_num(v)}" for key, v in robot.standard.items())]
    for j in robot.joints:
        unit = DEG if j.rotary else 1.0
        lines += ["", "[[joints]]"]
        if j.name:
            lines.append(f"name = {_str(j.name)}")
        if k in ("dh", "mdh"):
            assert j.dh is not None
            lines += [f'type = "{j.dh.type}"', f"theta = {_num(j.dh.theta * DEG)}",
                      f"d = {_num(j.dh.d)}", f"a = {_num(j.dh.a)}",
                      f"alpha = {_num(j.dh.alfa * DEG)}"]
        elif k == "universal":
            lines += [f'motion = "{j.motion}"', f"x = {_num(j.x)}", f"y = {_num(j.y)}",
                      f"z = {_num(j.z)}"]
        elif k == "chain":
            assert j.origin is not None and j.unit is not None
            v = frame_to_xyzabc(np.asarray(j.origin))
            lines += [f'type = "{"R" if j.rotary else "T"}"', f"xyz = {_vec(v[:3])}",
                      f"abc = {_vec(v[3:] * DEG)}", f"axis = {_vec(j.unit)}"]
        if j.offset:
            lines.append(f"offset = {_num(j.offset * unit)}")
        if j.direction != 1:
            lines.append(f"direction = {j.direction}")
        lo, hi = j.range
        if math.isfinite(lo) and math.isfinite(hi):
            lines.append(f"range = {_vec((lo * unit, hi * unit))}")
    if k == "chain":
        last = robot.joints[-1]  # the fixed frame [mm] from the last joint's to the TIP
        assert last.unit is not None and last.post is not None
        tip = align(last.unit) @ np.asarray(last.post)
        if not np.allclose(tip, np.eye(4), rtol=0, atol=0):
            v = frame_to_xyzabc(tip)
            lines += ["", "[[joints]]  # the TIP: fixed joints after the last axis",
                      'type = "fixed"', f"xyz = {_vec(v[:3])}", f"abc = {_vec(v[3:] * DEG)}"]
    for b in robot.bodies:
        placement, scale = split_offset(b.offset)
        mesh = os.path.relpath(b.mesh, out_dir) if out_dir is not None else str(b.mesh)
        v = frame_to_xyzabc(placement)
        lines += ["", "[[bodies]]", f"name = {_str(b.name)}",
                  f"mesh = {_str(Path(mesh).as_posix())}", f"axis = {b.axis}",
                  f"xyz = {_vec(v[:3])}", f"abc = {_vec(v[3:] * DEG)}"]
        if not np.allclose(scale, 1.0, rtol=0, atol=1e-12):
            lines.append(f"scale = {_vec(scale)}")
        lines.append(f"color = {_vec(b.color)}")
    return "\n".join(lines) + "\n"
