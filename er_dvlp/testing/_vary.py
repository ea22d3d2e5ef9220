"""``check --vary-robot N``: the kit on N robots of the same description with other
lengths, offsets and directions, so that a plugin that reads its lengths through
``inq_*`` but assumes one of them zero, or swaps two, is caught on the robots where that
matters (docs/testing.md, "Other robots of the same kind").

A varied robot keeps the file's kind (``dh``, ``mdh``, ``universal``, ``standard``), its
joint types and motions, its DH angles (alpha, theta: the frames' shape), its travel
ranges and its base and tool. Every length that is not zero is scaled by a factor in
[0.5, 1.5]; directions flip with probability 1/2, joint offsets are drawn in +-30 deg
(rotary) / +-50 mm (linear). Robots 0, 2, 4 ... keep the zeros of the file (the same
shape: a plugin for this robot must solve them); robots 1, 3, 5 ... also make one length
that is zero in the file a length of 5 % to 25 % of the arm's size (either sign), so that
a plugin that assumes it zero either refuses the robot or is caught. Robot k of a seed
is the same in every run. A plugin may refuse a varied robot (a
:class:`~er_dvlp.KinematicsError` at the first target, as the finished tutorial plugins
do for shapes they do not solve, or No InvKin in every configuration, as their C versions
do): that robot is reported as refused, not failed; answering it wrongly fails.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ErDvlpError, KinematicsError
from ..formats import load_robot
from ..host import Host
from ..robot import Joint, Robot
from ..warnings import Warn

__all__ = ["VariedRun", "check_varied", "vary_robot"]

KINDS = ("dh", "mdh", "universal", "standard")


def _size(robot: Robot) -> float:
    total = 0.0
    for j in robot.joints:
        if j.dh is not None:
            total += abs(j.dh.a) + abs(j.dh.d)
        total += abs(j.x) + abs(j.y) + abs(j.z)
    return total or 1000.0


def vary_robot(robot: Robot, k: int, seed: int = 0) -> tuple[Robot, list[str]]:
    """Robot ``k`` of the family of ``robot`` (see the module docstring) and a line per
    change (``"dh[1].d 0 -> 73.2 mm"``)."""
    if robot.kinematics not in KINDS:
        raise ErDvlpError(f"{robot.name}: --vary-robot varies {', '.join(KINDS)} robot files; "
                          f"this one is {robot.kinematics!r} (convert it: er-dvlp convert "
                          "FILE --to dh)")
    rng = np.random.default_rng([seed, k, 0x7A51])
    size = _size(robot)
    notes: list[str] = []
    zeros = [f"dh[{i}].{f}" for i, j in enumerate(robot.joints) if j.dh is not None
             for f in ("a", "d") if abs(getattr(j.dh, f)) <= 1e-9]
    zeros += [f"joint {i + 1} {ax}" for i, j in enumerate(robot.joints) if j.dh is None
              for ax in ("x", "y", "z") if abs(getattr(j, ax)) <= 1e-9]
    grow = zeros[int(rng.integers(len(zeros)))] if k % 2 == 1 and zeros else None

    def length(name: str, v: float) -> float:
        if abs(v) > 1e-9:
            new = v * float(rng.uniform(0.5, 1.5))
        elif name == grow:
            new = float(rng.choice((-1.0, 1.0)) * rng.uniform(0.05, 0.25) * size)
        else:
            return v
        notes.append(f"{name} {v:g} -> {new:.1f} mm")
        return new

    joints: list[Joint] = []
    for i, j in enumerate(robot.joints):
        ch: dict[str, Any] = {}
        if j.dh is not None:
            dh = j.dh
            ch["dh"] = dataclasses.replace(dh, a=length(f"dh[{i}].a", dh.a),
                                           d=length(f"dh[{i}].d", dh.d))
        else:
            for ax in ("x", "y", "z"):
                ch[ax] = length(f"joint {i + 1} {ax}", getattr(j, ax))
        if rng.uniform() < 0.5:
            ch["direction"] = -j.direction
            notes.append(f"joint {i + 1} direction {j.direction} -> {-j.direction}")
        off = float(rng.uniform(-30, 30) * math.pi / 180 if j.rotary else rng.uniform(-50, 50))
        ch["offset"] = j.offset + off
        notes.append(f"joint {i + 1} offset {off * (180 / math.pi if j.rotary else 1):+.1f}"
                     f" {'deg' if j.rotary else 'mm'}")
        joints.append(dataclasses.replace(j, **ch))
    varied = robot.replace(joints=tuple(joints), name=f"{robot.name} (varied {k})", path=None)
    if robot.kinematics == "mdh":
        from ..formats import with_posts

        varied = varied.replace(joints=with_posts("mdh", list(varied.joints), robot.tool))
    return varied, notes


@dataclass
class VariedRun:
    robot: Robot
    changes: list[str]
    report: Any = None  # a CheckReport, or None where the plugin refused the robot
    refused: str | None = None

    @property
    def passed(self) -> bool:
        return self.refused is not None or (self.report is not None and self.report.passed)


def check_varied(robot: Robot | str | Path, kin: int | None, plugins: Sequence[str | Path],
                 n: int, *, seed: int = 0, entry_points: bool | None = None,
                 run: Callable[..., Any], **kit: Any) -> list[VariedRun]:
    """The kit (``run``: :func:`er_dvlp.testing.check_kinematics`, with ``kit`` its
    options) on ``n`` varied robots of ``robot``'s family."""
    base = robot if isinstance(robot, Robot) else load_robot(robot)
    out = []
    for k in range(n):
        varied, changes = vary_robot(base, k, seed)
        host = Host(varied, plugins=plugins, entry_points=entry_points)
        lo = np.where(np.isfinite(varied.lower), varied.lower, -1.0)
        hi = np.where(np.isfinite(varied.upper), varied.upper, 1.0)
        try:
            res = host.inverse(host.forward(lo + 0.6 * (hi - lo)), number=kin)
        except KinematicsError as exc:
            out.append(VariedRun(varied, changes, refused=str(exc).splitlines()[0]))
            continue
        if np.all(res.warnings == Warn.NO_INVKIN):  # EASY-ROB style: No InvKin everywhere
            said = " / ".join(res.messages[-1:]) or "No InvKin in every configuration"
            out.append(VariedRun(varied, changes, refused=said))
            continue
        report = run(varied, kin, plugins, seed=seed, entry_points=entry_points, **kit)
        out.append(VariedRun(varied, changes, report=report))
    return out
