"""The ``ik`` command's choice options: ``--near``/``--weights``, ``--turns``, ``--vendor``
with ``--status``/``--turn`` (KUKA) or ``--cf`` (ABB), ``--axis-offset`` and
``--axis-direction`` (private to :mod:`er_dvlp.cli`). Units on the command line: deg for
rotary joints, mm for linear ones.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ._format import UsageError, finite_float, fmt_vec, joints_to_internal, joints_to_user
from .frames import DEG, RAD
from .robot import Robot

__all__ = ["Choice", "add_ik_options", "bits"]


def bits(text: str) -> int:
    """An integer as KUKA writes it (``'B010'`` binary, also ``B010``, ``0b10``) or in
    decimal."""
    t = text.strip().strip("'\"")
    try:
        if t[:1] in "Bb" and len(t) > 1 and t[1:2] in "01":
            return int(t[1:], 2)
        return int(t, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer (decimal, or binary "
                                         "as 'B010')") from None


def add_ik_options(s: argparse.ArgumentParser) -> None:
    """Add the choice options to the ``ik`` parser ``s``."""
    num = finite_float
    s.add_argument("--near", type=num, nargs="+", metavar="Q",
                   help="joints (deg/mm) to be near: each configuration as its +-360 turn "
                        "nearest them, and the nearest configuration named")
    s.add_argument("--weights", type=num, nargs="+", metavar="W",
                   help="one weight >= 0 per joint for --near's distance (default 1)")
    s.add_argument("--turns", action="store_true",
                   help="list every +-360 deg variant of each configuration inside the ranges")
    s.add_argument("--vendor", choices=("kuka", "abb"),
                   help="configuration bits per configuration: KUKA Status/Turn or ABB "
                        "cf1 cf4 cf6 cfx (6-axis OPW arms)")
    s.add_argument("--status", type=bits, metavar="S",
                   help="with --turn: select the joint vector of KUKA Status S")
    s.add_argument("--turn", type=bits, metavar="T",
                   help="with --status: select the joint vector of KUKA Turn T")
    s.add_argument("--cf", type=int, nargs=4, metavar=("CF1", "CF4", "CF6", "CFX"),
                   help="select the joint vector of ABB confdata cf1 cf4 cf6 cfx")
    s.add_argument("--axis-offset", type=num, nargs="+", metavar="D",
                   help="controller axis value = direction * joint value + D (deg/mm, one "
                        "per joint) for the vendor bits (default 0)")
    s.add_argument("--axis-direction", type=int, nargs="+", metavar="S", choices=(1, -1),
                   help="+1 or -1 per joint: whether the controller's axis turns as the "
                        "robot file's joint (default all +1)")


class Choice:
    """What the choice options ask of one ``ik`` call, checked before it runs."""

    def __init__(self, args: argparse.Namespace, robot: Robot) -> None:
        self.robot = robot
        self.near = (joints_to_internal(robot, args.near, "--near")
                     if args.near is not None else None)
        self.weights = None
        if args.weights is not None:
            if self.near is None:
                raise UsageError("--weights needs --near (the joints the weights measure from)")
            if len(args.weights) != robot.dofs or min(args.weights) < 0 or not any(
                    args.weights):
                raise UsageError(f"--weights: {robot.dofs} numbers >= 0, not all 0, one per "
                                 f"joint; got {len(args.weights)}")
            self.weights = np.array(args.weights, dtype=np.float64)
        self.turns = bool(args.turns)
        vendor = args.vendor
        if args.status is not None or args.turn is not None:
            if args.status is None or args.turn is None:
                raise UsageError("--status and --turn go together (KUKA's S and T)")
            if vendor not in (None, "kuka"):
                raise UsageError("--status/--turn are KUKA's bits: use them with --vendor kuka")
            vendor = "kuka"
        if args.cf is not None:
            if vendor not in (None, "abb"):
                raise UsageError("--cf is ABB's confdata: use it with --vendor abb")
            vendor = "abb"
        self.vendor = vendor
        self.status, self.turn, self.cf = args.status, args.turn, args.cf
        off = _per_joint(args.axis_offset, "--axis-offset", "values (deg/mm)", vendor, robot)
        self.offsets = None if off is None else np.where(robot.rotary, off * RAD, off)
        self.directions = _per_joint(args.axis_direction, "--axis-direction",
                                     "values +1 or -1", vendor, robot)

    def inverse_kwargs(self) -> dict[str, Any]:
        return {} if self.near is None else {"near": self.near, "weights": self.weights}

    def annotate(self, res: Any, rows: list[dict[str, Any]]) -> dict[str, Any]:
        """Add ``turns`` / ``status``, ``turn`` / ``cf`` to the rows; the top-level keys
        (``nearest``, ``vendor``, ``selected``) as a dict."""
        from . import vendor as vd

        robot, extra = self.robot, {}
        if self.near is not None:
            extra["nearest"] = res.nearest
        for row in rows:
            k = row["config"]
            have = row["q"] is not None
            if self.turns:
                row["turns"] = ([[float(x) for x in joints_to_user(robot, v)]
                                 for v in res.turns(k)] if have else [])
            axes = (self.offsets, self.directions)
            if self.vendor == "kuka":
                row["status"] = int(vd.kuka_status(robot, res.q[k], *axes)) if have else None
                row["turn"] = int(vd.kuka_turn(robot, res.q[k], *axes)) if have else None
            elif self.vendor == "abb":
                row["cf"] = vd.abb_cf(robot, res.q[k], *axes).tolist() if have else None
        if self.vendor is not None:
            phi, sense = vd.stretched_angle(robot)
            extra["vendor"] = {"name": self.vendor, "stretched_q3_deg": phi * DEG,
                               "q3_sense": int(sense)}
        if self.status is not None:
            k, q = vd.select_kuka(robot, res, self.status, self.turn, self.offsets,
                                  self.directions)
            extra["selected"] = {"config": k, "q": [float(x) for x in
                                                    joints_to_user(robot, q)]}
        elif self.cf is not None:
            k, q = vd.select_abb(robot, res, self.cf, self.offsets, self.directions)
            extra["selected"] = {"config": k, "q": [float(x) for x in
                                                    joints_to_user(robot, q)]}
        return extra

    def print_text(self, rows: list[dict[str, Any]], extra: dict[str, Any]) -> None:
        """The choice lines under the ``ik`` table."""
        dofs = self.robot.dofs
        if self.turns:
            print("  every turn inside the ranges:")
            for row in rows:
                for v in row.get("turns", []):
                    print(f"  {row['config']:>3} {fmt_vec(v)}")
        if self.vendor == "kuka":
            print(f"  KUKA Status/Turn (bit 1 changes at q3 = "
                  f"{extra['vendor']['stretched_q3_deg']:.6g} deg, the stretched arm):")
            for row in rows:
                if row.get("status") is not None:
                    print(f"  {row['config']:>3}  S 'B{row['status']:03b}' ({row['status']})"
                          f"  T 'B{row['turn']:0{dofs}b}' ({row['turn']})")
        elif self.vendor == "abb":
            print("  ABB confdata [cf1, cf4, cf6, cfx]:")
            for row in rows:
                if row.get("cf") is not None:
                    print(f"  {row['config']:>3}  {row['cf']}")
        if "nearest" in extra:
            k = extra["nearest"]
            print("  nearest to --near: " + (f"configuration {k}" if k is not None else
                                            "none (no configuration OK or Singular)"))
        if "selected" in extra:
            sel = extra["selected"]
            what = (f"Status {self.status} Turn {self.turn}" if self.status is not None
                    else "cf " + " ".join(map(str, self.cf)))
            print(f"  {what}: configuration {sel['config']}  {fmt_vec(sel['q'])}")


def _per_joint(values: list[float] | None, option: str, what: str, vendor: str | None,
               robot: Robot) -> np.ndarray | None:
    """The values of a vendor option that takes one value per joint, checked."""
    if values is None:
        return None
    if vendor is None:
        raise UsageError(f"{option} needs --vendor kuka|abb")
    if len(values) != robot.dofs:
        raise UsageError(f"{option}: {robot.dofs} {what}, one per joint; got {len(values)}")
    return np.array(values, dtype=np.float64)
