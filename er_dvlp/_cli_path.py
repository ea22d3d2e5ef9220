"""The ``path`` command: a straight Cartesian line solved step by step, each step nearest
the one before (``Host.path``). Lengths in mm, angles in degrees. Exit 1 when a step is not
reached, is singular, changes configuration or leaves the line by more than the tolerance.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ._format import (
    UsageError,
    emit_json,
    finite_float,
    fmt_vec,
    joints_to_internal,
    joints_to_user,
)
from .frames import DEG, RAD
from .warnings import Warn

__all__ = ["add_commands"]


def _pose(args: argparse.Namespace, which: str) -> np.ndarray:
    from ._cli_common import parse_pose, parse_pose_json

    v, js = getattr(args, f"{which}_pose"), getattr(args, f"{which}_json")
    if v is not None:
        return parse_pose(v)
    try:
        return parse_pose_json(js)
    except UsageError as exc:
        raise UsageError(str(exc).replace("--pose-json", f"--{which}-json")) from None


def cmd_path(args: argparse.Namespace) -> int:
    from ._cli_common import ik_tolerance, make_host, robot_of

    robot = robot_of(args, args.file)
    if args.steps < 1:
        raise UsageError(f"--steps {args.steps}: must be >= 1")
    if args.max_jump <= 0:
        raise UsageError(f"--max-jump {args.max_jump:g}: must be > 0 (deg)")
    out = None
    if args.o:
        from ._cli_pictures import _out
        from .plot import _mpl

        out = _out(args)
        _mpl()  # no matplotlib: say so before the work
    host = make_host(args, robot)
    start, end = _pose(args, "from"), _pose(args, "to")
    near = joints_to_internal(robot, args.near, "--near") if args.near is not None else None
    if args.weights is not None and (len(args.weights) != robot.dofs
                                     or min(args.weights) < 0 or not any(args.weights)):
        raise UsageError(f"--weights: {robot.dofs} numbers >= 0, not all 0, one per joint")
    number = host.entry(args.kin).slot
    tol_mm, tol_rad, position_only = ik_tolerance(args, robot, number, host)
    pr = host.path(start, end, args.steps, near=near, weights=args.weights, number=args.kin,
                   sub_id=args.sub_id, tcp=args.tcp, tol=tol_mm, max_jump=args.max_jump * RAD)
    off = pr.errors_rad[np.isfinite(pr.errors_rad)]
    rot_off = bool(not position_only and off.size and off.max() > tol_rad)
    passed = (not pr.failed and not pr.singular and not pr.changes
              and pr.deviation <= tol_mm and not rot_off)
    unit = np.where(robot.rotary, DEG, 1.0)
    rows: list[dict[str, Any]] = []
    for i in range(len(pr.q)):
        have = pr.configs[i] >= 0
        rows.append({
            "step": i, "s": i / args.steps, "config": int(pr.configs[i]) if have else None,
            "label": pr.labels[i] or None, "warning": Warn(int(pr.warnings[i])).label,
            "q": [float(x) for x in joints_to_user(robot, pr.q[i])] if have else None,
            "jump": [float(x) for x in pr.jumps[i] * unit] if have else None,
            "error_mm": float(pr.errors_mm[i]) if have else None,
            "error_deg": float(pr.errors_rad[i] * DEG) if have else None})
    if out is not None:
        from .plot import save_path

        save_path(robot, pr, out)
    why = []
    if pr.failed:
        why.append(f"{len(pr.failed)} steps not reached")
    if pr.singular:
        why.append(f"singular at steps {', '.join(map(str, pr.singular))}")
    if pr.changes:
        why.append(f"configuration changes at steps {', '.join(map(str, pr.changes))}")
    if pr.deviation > tol_mm or rot_off:
        why.append(f"off the line by up to {pr.deviation:.3e} mm / "
                   f"{pr.rotation_deviation * DEG:.3e} deg")
    if args.json:
        emit_json({"robot": robot.name, "number": pr.number, "name": pr.name,
                   "frame": "TCP" if args.tcp else "TIP", "steps": rows,
                   "failed": list(pr.failed), "singular": list(pr.singular),
                   "changes": list(pr.changes), "deviation_mm": pr.deviation,
                   "deviation_deg": pr.rotation_deviation * DEG, "passed": passed,
                   "tolerance": {"mm": tol_mm, "rad": None if position_only else tol_rad,
                                 "max_jump_deg": args.max_jump},
                   "picture": str(out) if out is not None else None})
        return 0 if passed else 1
    print(f"{robot.name}: {pr.number} - {pr.name}, {args.steps} steps, "
          f"{'TCP' if args.tcp else 'TIP'} on a straight line, each step nearest the last")
    head = " ".join(f"{'q' + str(j + 1):>10}" for j in range(robot.dofs))
    print(f"  step cfg {head}  {'warning':<11} {'jump':>9} {'err mm':>9}")
    for r in rows:
        if r["q"] is None:
            print(f"  {r['step']:>4}   - {'':>{11 * robot.dofs - 1}}  {r['warning']:<11}")
            continue
        mark = "  <-- configuration change" if r["step"] in pr.changes else ""
        print(f"  {r['step']:>4} {r['config']:>3} {fmt_vec(r['q'])}  {r['warning']:<11} "
              f"{max(r['jump']):9.3f} {r['error_mm']:9.2e}{mark}")
    steps = (pr.jumps[1:] * unit)[np.isfinite(pr.jumps[1:]).all(axis=1)]
    figures = (f"deviation {pr.deviation:.3e} mm / {pr.rotation_deviation * DEG:.3e} deg, "
               f"largest step " + (f"{steps.max():.3g} (deg/mm)" if steps.size else "-"))
    print(("passed: " if passed else f"FAILED: {'; '.join(why)}; ") + figures)
    if out is not None:
        print(f"wrote {out}")
    return 0 if passed else 1


def add_commands(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``path`` to the sub-command action ``sub``."""
    from ._cli_common import add_plugin_options

    num = finite_float
    s = sub.add_parser("path", help="a straight Cartesian line, solved step by step")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    for which in ("from", "to"):
        g = s.add_mutually_exclusive_group(required=True)
        g.add_argument(f"--{which}", dest=f"{which}_pose", type=num, nargs=6,
                       metavar=("X", "Y", "Z", "A", "B", "C"),
                       help=f"the path's {'start' if which == 'from' else 'end'}: mm and "
                            "deg, R = Rz(A) Ry(B) Rx(C)")
        g.add_argument(f"--{which}-json", dest=f"{which}_json", metavar="JSON",
                       help="the same as a JSON 4x4 matrix (rows, mm), taken exactly")
    s.add_argument("--steps", type=int, default=50, help="number of steps (default 50)")
    s.add_argument("--near", type=num, nargs="+", metavar="Q",
                   help="joints (deg/mm) the first step is solved nearest (default 0)")
    s.add_argument("--weights", type=num, nargs="+", metavar="W",
                   help="one weight >= 0 per joint for the nearest rule (default 1)")
    s.add_argument("--tcp", action="store_true", help="the poses and the line are the TCP's")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--sub-id", type=int, help="Sub_ID (default: robot file)")
    s.add_argument("--max-jump", type=num, default=30.0, metavar="DEG",
                   help="a rotary joint moving more than this in one step is a "
                        "configuration change (default 30 deg)")
    s.add_argument("--tol-mm", type=num, help="how far a step may lie from the line, mm "
                   "(default 1e-6; 14: its own tolerance)")
    s.add_argument("--tol-deg", type=num, help="the same for the orientation, deg "
                   "(default 1e-6 rad; 14: its own tolerance)")
    s.add_argument("-o", metavar="FILE.png", help="picture of the joints along the path")
    s.add_argument("--overwrite", action="store_true",
                   help="replace an existing picture (it is kept otherwise)")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_path)
