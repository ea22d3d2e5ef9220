"""The ``er-dvlp`` command line (also ``python -m er_dvlp``).

Units on the command line: mm and degrees; a pose is ``X Y Z A B C`` with
``R = Rz(A) Ry(B) Rx(C)``. Exit codes: 0 ok; 1 a defect found (a configuration flagged
reached that misses its target, a trace off its line, a failed check); 2 bad input, one
message on standard error and no traceback (with ``--json`` also ``{"error", "kind"}`` on
standard output); 130 interrupted. See docs/cli.md.
"""

from __future__ import annotations

import argparse
import importlib
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _cli_select
from ._cli_common import (
    REACHED,
    add_plugin_options,
    add_trust_option,
    ik_tolerance,
    make_host,
    parse_pose,
    parse_pose_json,
    robot_of,
    round_trip_error,
)
from ._cli_guard import OneLineParser, run_guarded
from ._format import (
    SHIPPED_ROBOTS,
    UsageError,
    emit_json,
    finite_float,
    fmt_vec,
    joints_to_internal,
    joints_to_user,
    pose_to_user,
    robot_files,
)
from .errors import ErDvlpError, PluginCrashError
from .formats import load_robot
from .frames import RAD
from .robot import Robot
from .warnings import Warn

__all__ = ["main"]

#: Modules that add their own sub-commands: each has ``add_commands(sub)``, which adds
#: parsers to the ``sub`` action and sets ``func`` (``args -> exit code``) on each.
COMMAND_MODULES: tuple[str, ...] = ("er_dvlp.reach._cli", "er_dvlp.formats._cli",
                                    "er_dvlp.testing._cli", "er_dvlp._cli_docs",
                                    "er_dvlp._cli_path", "er_dvlp._cli_tutorial",
                                    "er_dvlp.cplugin._cli")

# --- commands ------------------------------------------------------------------------


def cmd_robots(args: argparse.Namespace) -> int:
    folder = Path(args.dir) if args.dir else SHIPPED_ROBOTS
    if not folder.is_dir():
        if args.dir:
            raise UsageError(f"--dir {args.dir}: not a folder")
        raise UsageError(f"the shipped robot files are missing ({folder}): the installation "
                         "is incomplete; reinstall er-dvlp (pip install --force-reinstall "
                         "er-dvlp)")
    rows = []
    for path in robot_files(folder):
        try:
            r = load_robot(path, allow_outside_plugins=args.trust_robot_plugins)
        except ErDvlpError as exc:  # one bad file is a row of the list, not the end of it
            rows.append({"file": path.name, "error": str(exc)})
            continue
        except (OSError, UnicodeError, ValueError, RecursionError, MemoryError) as exc:
            # a file the parsers could not even read is a row too, never the end of the list
            rows.append({"file": path.name,
                         "error": f"{path}: cannot read: {type(exc).__name__}: {exc}"})
            continue
        inv = r.inverse
        rows.append({"file": path.name, "name": r.name, "kinematics": r.kinematics,
                     "dofs": r.dofs, "inverse": inv.number if inv else None,
                     "sub_id": inv.sub_id if inv else None,
                     "configs": inv.configs if inv else None})
    if args.json:
        emit_json({"folder": str(folder), "robots": rows})
        return 0
    print(f"robots in {folder}:")
    for row in rows:
        if "error" in row:
            print(f"  {row['file']:<40} ERROR {row['error']}")
            continue
        inv = f"inverse {row['inverse']}/{row['sub_id']}, {row['configs']} cfg" \
            if row["inverse"] else "no inverse"
        print(f"  {row['file']:<40} {row['kinematics']:<9} {row['dofs']} axes  {inv:<24} "
              f"{row['name']}")
    return 0


def cmd_fk(args: argparse.Namespace) -> int:
    robot = robot_of(args, args.file)
    q = joints_to_internal(robot, args.q, "--q")
    host = make_host(args, robot)  # a 'plugin' robot's forward comes from its plugin
    T = host.forward_tcp(q) if args.tcp else host.forward(q)
    if not np.all(np.isfinite(T)):
        raise UsageError(f"--q {' '.join(f'{x:g}' for x in args.q)}: the pose is not finite "
                         "(joint values too large?)")
    pose = pose_to_user(T)
    what = "TCP" if args.tcp else "TIP"
    if args.json:
        emit_json({"robot": robot.name, "frame": what, "q": list(map(float, args.q)),
                   "pose": dict(zip("XYZABC", pose, strict=True)), "matrix": T.tolist(),
                   "within_range": bool(robot.within_range(q))})
        return 0
    print(f"{robot.name}: base -> {what}")
    print("       X          Y          Z          A          B          C")
    print(fmt_vec(pose))
    print("matrix (columns n o a p):")
    for row in T:
        print("  " + fmt_vec(row, 12, 6))
    if not robot.within_range(q):
        print("note: q lies outside the travel ranges")
    return 0


def cmd_kinematics(args: argparse.Namespace) -> int:
    from .plugins import collect, make_plugin_manager

    if args.robot:
        host = make_host(args, robot_of(args, args.robot))
        entries = host.kinematics()
        selected = host.robot.inverse.number if host.robot.inverse else None
    else:
        pm = make_plugin_manager(args.plugins or (),
                                 entry_points=False if args.no_entry_points else None)
        entries = list(collect(pm))
        selected = None
    if args.json:
        emit_json({"kinematics": [{"number": e.slot, "name": e.name, "configs": e.configs,
                                   "plugin": e.plugin, "builtin": e.builtin,
                                   "forward": e.forward is not None,
                                   "selected": e.slot == selected} for e in entries]})
        return 0
    for e in entries:
        mark = "*" if e.slot == selected else " "
        src = "built-in" if e.builtin else e.plugin
        print(f"{mark} {e.label:<44} {e.configs} cfg  {src}")
    if not entries:
        print("no kinematics registered")
    return 0


def cmd_ik(args: argparse.Namespace) -> int:
    from .frames import invT

    robot = robot_of(args, args.file)
    host = make_host(args, robot)
    target = parse_pose(args.pose) if args.pose is not None else parse_pose_json(args.pose_json)
    if args.tcp:
        target = target @ invT(robot.tool)
    if args.current:
        host.move_to(joints_to_internal(robot, args.current, "--current"))
    choice = _cli_select.Choice(args, robot)  # --near, --turns, --vendor ...
    try:
        res = host.inverse(target, number=args.kin, sub_id=args.sub_id,
                           **choice.inverse_kwargs())
    except PluginCrashError as exc:  # a C plugin crashed or hung on it: a defect found
        print(f"er-dvlp: {exc}", file=sys.stderr)
        if args.json:
            emit_json({"error": str(exc), "kind": "PluginCrashError"})
        return 1
    tol_mm, tol_rad, position_only = ik_tolerance(args, robot, res.number, host)
    rows, misses = [], []
    for k in range(res.configs):
        w = Warn(int(res.warnings[k]))
        row: dict[str, Any] = {"config": k, "warning": w.label, "q": None, "error_mm": None,
                               "error_deg": None}
        rows.append(row)
        if w == Warn.CNFG or not np.all(np.isfinite(res.q[k])):
            continue  # not provided, or joints left unset (Unreach, No InvKin)
        dp, da = round_trip_error(host.forward(res.q[k]), target)
        row.update(q=[float(x) for x in joints_to_user(robot, res.q[k])], error_mm=dp,
                   error_deg=da)
        if w in REACHED and not (dp <= tol_mm and (position_only or da * RAD <= tol_rad)):
            misses.append(k)
    extra = choice.annotate(res, rows)
    broken = _expectations(args, robot, res)
    if args.json:
        emit_json({"robot": robot.name, "number": res.number, "sub_id": res.sub_id,
                   "name": res.name, "pose": pose_to_user(target) if args.pose is None
                   else list(map(float, args.pose)),
                   "configurations": rows, "misses": misses, "expectations": broken,
                   "tolerance": {"mm": tol_mm, "rad": None if position_only else tol_rad},
                   "messages": list(res.messages), **extra})
        return 1 if misses or broken else 0
    print(f"{robot.name}: {res.number} - {res.name} (Sub_ID {res.sub_id})")
    for line in res.messages:
        print(f"  | {line}")
    head = " ".join(f"{'q' + str(i + 1):>10}" for i in range(robot.dofs))
    print(f"  cfg {head}  {'warning':<11} {'err mm':>9} {'err deg':>9}")
    for row in rows:
        if row["q"] is None:
            print(f"  {row['config']:>3} {'-':>10}{' ' * (11 * (robot.dofs - 1))}  "
                  f"{row['warning']:<11}")
            continue
        mark = f"  <-- {row['warning']} but misses the target" if row["config"] in misses \
            else ""
        print(f"  {row['config']:>3} {fmt_vec(row['q'])}  {row['warning']:<11} "
              f"{row['error_mm']:9.2e} {row['error_deg']:9.2e}{mark}")
    choice.print_text(rows, extra)
    if misses:
        print(f"FAILED: {len(misses)} configuration(s) flagged reached miss the target by more "
              f"than {tol_mm:g} mm" + ("" if position_only else f" / {tol_rad:.3g} rad")
              + f": {', '.join(map(str, misses))}")
    for line in broken:
        print(f"FAILED: {line}")
    return 1 if misses or broken else 0


def _expectations(args: argparse.Namespace, robot: Robot, res: Any) -> list[str]:
    """What the ``--expect-*`` options asked for and the answer does not give (the
    reproduce lines of ``check`` use them, so that ``ik`` shows the defect: exit 1)."""
    from .frames import travel_range_alternative

    reached = [k for k in range(res.configs) if Warn(int(res.warnings[k])) in REACHED
               and np.all(np.isfinite(res.q[k]))]
    out = []

    def diff(a: np.ndarray, b: np.ndarray) -> float:
        d = np.where(robot.rotary, np.abs(np.angle(np.exp(1j * (a - b)))), np.abs(a - b))
        return float(d.max())

    if args.expect_joints is not None:
        q = joints_to_internal(robot, args.expect_joints, "--expect-joints")
        if not any(diff(res.q[k], q) < 1e-6 for k in reached):
            out.append("the expected joints are not among the configurations flagged "
                       "reached")
    if args.expect_reached and not reached:
        out.append("no configuration reaches the target (every one "
                   + ", ".join(sorted({Warn(int(w)).label for w in res.warnings})) + ")")
    if args.expect_distinct:
        for i, a in enumerate(reached):
            for b in reached[i + 1:]:
                if diff(res.q[a], res.q[b]) < 1e-9:
                    out.append(f"configurations {a} and {b} are the same joints")
    if args.expect_swe_exactly:
        for k in reached:
            _, inside = travel_range_alternative(res.q[k], robot.lower, robot.upper,
                                                 robot.rotary)
            outside = not bool(np.all(inside))
            if outside != (Warn(int(res.warnings[k])) == Warn.SWE_EXCEED):
                out.append(f"configuration {k} is {Warn(int(res.warnings[k])).label} with "
                           f"its joints {'outside' if outside else 'inside'} the ranges")
    return out


def cmd_new_plugin(args: argparse.Namespace) -> int:
    from .templates import write_plugin

    folder = Path(args.dir)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"--dir {args.dir}: is a file, not a folder")
    style = "batch" if args.batch else "numba" if args.numba else "plain"
    try:
        path = write_plugin(args.name, args.slot, folder, force=args.force, style=style)
    except OSError as exc:
        raise UsageError(f"--dir {args.dir}: cannot write there ({exc.strerror or exc})"
                         ) from None
    print(f"wrote {path}")
    print(f"try it:  er-dvlp ik kr125_universal --pose 1620 0 1910 0 90 0 --kin {args.slot} "
          f"--plugins {shlex.quote(str(path))}")
    if style != "plain":
        print(f"check it:  er-dvlp check kr125_universal --kin {args.slot} "
              f"--plugins {shlex.quote(str(path))}")
    return 0


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command; if ``command`` (the one about to run) is one of this
    module's own, without the commands of :data:`COMMAND_MODULES` (importing those costs
    a start-up its share: ``check`` imports hypothesis, ``reach`` matplotlib's helpers)."""
    from . import _cli_pictures

    p = OneLineParser(
        prog="er-dvlp",
        description="Write, run and test robot inverse-kinematics plugins, EASY-ROB style. "
                    "Lengths in mm, angles in degrees; a pose is X Y Z A B C with "
                    "R = Rz(A) Ry(B) Rx(C).",
        epilog="Every FILE also takes the name of a shipped robot (er-dvlp robots). "
               "Exit codes: 0 ok, 1 a defect found (a miss, a failed check), 2 bad input, "
               "130 interrupted.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    num = finite_float

    s = sub.add_parser("robots", help="list the shipped robot files")
    s.add_argument("--dir", help="list this folder instead")
    add_trust_option(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_robots)

    s = sub.add_parser("fk", help="forward kinematics: joints (deg/mm) -> pose")
    s.add_argument("file", help="robot file, or the name of a shipped robot (kr125_dh)")
    s.add_argument("--q", type=num, nargs="+", required=True, metavar="Q",
                   help="joint values, deg for rotary and mm for linear axes")
    s.add_argument("--tcp", action="store_true", help="apply the tool frame")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_fk)

    s = sub.add_parser("kinematics", help="the selection list: numbers and names")
    s.add_argument("--robot", help="robot file: also loads its plugins, marks its selection")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_kinematics)

    s = sub.add_parser("ik", help="inverse kinematics: pose -> every configuration")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    g = s.add_mutually_exclusive_group(required=True)
    g.add_argument("--pose", type=num, nargs=6, metavar=("X", "Y", "Z", "A", "B", "C"),
                   help="target base -> TIP: mm and deg, R = Rz(A) Ry(B) Rx(C)")
    g.add_argument("--pose-json", metavar="JSON",
                   help="the target as a JSON 4x4 matrix (rows, mm), taken exactly: what "
                        "the reproduce lines of `check` give")
    s.add_argument("--tcp", action="store_true", help="the pose is the TCP, not the TIP")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--sub-id", type=int, help="Sub_ID (default: robot file)")
    s.add_argument("--current", type=num, nargs="+", metavar="Q",
                   help="current joints (deg/mm), where the numerical solver starts")
    s.add_argument("--tol-mm", type=num, help="how far a configuration flagged reached may "
                   "miss, mm (default 1e-6; 14: its own tolerance)")
    s.add_argument("--tol-deg", type=num, help="the same for the orientation, deg (default "
                   "1e-6 rad; 14: its own tolerance)")
    _cli_select.add_ik_options(s)
    s.add_argument("--expect-joints", type=num, nargs="+", metavar="Q",
                   help="exit 1 unless these joints (deg/mm, modulo 360 deg) are among the "
                        "configurations flagged OK, Singular or SWE Exceed")
    s.add_argument("--expect-reached", action="store_true",
                   help="exit 1 when no configuration is OK, Singular or SWE Exceed")
    s.add_argument("--expect-distinct", action="store_true",
                   help="exit 1 when two configurations flagged reached are the same joints")
    s.add_argument("--expect-swe-exactly", action="store_true",
                   help="exit 1 when a configuration flagged reached is SWE Exceed with its "
                        "joints inside the ranges, or not SWE Exceed with a joint outside "
                        "(and no +-360 alternative inside)")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_ik)

    _cli_pictures.add_commands(sub)

    s = sub.add_parser("new-plugin", help="write a plugin file that loads and runs at once")
    s.add_argument("name", help="module name of the plugin, e.g. my_kuka")
    s.add_argument("--slot", type=int, required=True, help="user kinematics slot 2..13")
    s.add_argument("--dir", default=".", help="folder to write NAME.py into")
    s.add_argument("--force", action="store_true", help="overwrite an existing file")
    fast = s.add_mutually_exclusive_group()
    fast.add_argument("--batch", action="store_true",
                      help="a finished KUKA-shape solver with inverse_batch in numpy")
    fast.add_argument("--numba", action="store_true",
                      help="the same solver, its per-target core compiled by numba")
    s.set_defaults(func=cmd_new_plugin)

    if command is not None and command in sub.choices:
        return p
    for mod in COMMAND_MODULES:  # commands that live next to their subject
        importlib.import_module(mod).add_commands(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns the exit code (0 ok, 1 a defect found, 2 bad input,
    130 interrupted). Never raises, never prints a traceback."""
    args = list(sys.argv[1:] if argv is None else argv)
    return run_guarded(lambda: build_parser(args[0] if args else None), args)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
