"""The ``er-dvlp`` command line (also ``python -m er_dvlp``).

Units on the command line: mm and degrees; a pose is ``X Y Z A B C`` with
``R = Rz(A) Ry(B) Rx(C)``. Bad input exits 2 with one message on standard error.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._format import (
    SHIPPED_ROBOTS,
    UsageError,
    emit_json,
    fmt_vec,
    joints_to_internal,
    joints_to_user,
    open_robot,
    pose_to_user,
)
from .errors import ErDvlpError, FrameError, RobotFileError
from .frames import DEG, RAD
from .robot import Robot, load_robot
from .warnings import Warn

__all__ = ["main"]

#: Modules that add their own sub-commands: each has ``add_commands(sub)``, which adds
#: parsers to the ``sub`` action and sets ``func`` (``args -> exit code``) on each.
COMMAND_MODULES: tuple[str, ...] = ("er_dvlp.testing._cli",)

# --- commands ------------------------------------------------------------------------


def cmd_robots(args: argparse.Namespace) -> int:
    folder = Path(args.dir) if args.dir else SHIPPED_ROBOTS
    rows = []
    for path in sorted(folder.glob("*.toml")):
        try:
            r = load_robot(path)
        except RobotFileError as exc:
            rows.append({"file": path.name, "error": str(exc)})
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
    robot = open_robot(args.file)
    q = joints_to_internal(robot, args.q)
    host = make_host(args, robot)  # a 'plugin' robot's forward comes from its plugin
    T = host.forward_tcp(q) if args.tcp else host.forward(q)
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


def make_host(args: argparse.Namespace, robot: Robot) -> Any:
    from .host import Host

    return Host(robot, plugins=args.plugins or (),
                entry_points=False if args.no_entry_points else None)


def add_plugin_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("--plugins", action="append", metavar="PATH",
                   help="plugin file or folder (repeatable)")
    s.add_argument("--no-entry-points", action="store_true",
                   help="do not load plugins of installed distributions")


def cmd_kinematics(args: argparse.Namespace) -> int:
    from .plugins import collect, make_plugin_manager

    if args.robot:
        host = make_host(args, open_robot(args.robot))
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


def parse_pose(values: Sequence[float]) -> np.ndarray:
    from .frames import xyzabc_to_frame

    v = np.asarray(values, dtype=np.float64)
    v[3:] *= RAD
    return xyzabc_to_frame(v)


def round_trip_error(T_reached: np.ndarray, T_target: np.ndarray) -> tuple[float, float]:
    """Position error [mm] and rotation error [deg] between two frames."""
    from .frames import rotation_angle

    dp = float(np.linalg.norm(T_reached[:3, 3] - T_target[:3, 3]))
    return dp, float(rotation_angle(T_reached, T_target)) * DEG


def cmd_ik(args: argparse.Namespace) -> int:
    from .frames import invT
    from .warnings import WARN_CNFG, Warn

    robot = open_robot(args.file)
    host = make_host(args, robot)
    target = parse_pose(args.pose)
    if args.tcp:
        target = target @ invT(robot.tool)
    if args.current:
        host.move_to(joints_to_internal(robot, args.current))
    res = host.inverse(target, number=args.kin, sub_id=args.sub_id)
    rows = []
    for k in range(res.configs):
        w = Warn(int(res.warnings[k]))
        if w == WARN_CNFG:
            rows.append({"config": k, "warning": w.label, "q": None, "error_mm": None,
                         "error_deg": None})
            continue
        dp, da = round_trip_error(host.forward(res.q[k]), target)
        rows.append({"config": k, "warning": w.label,
                     "q": [float(x) for x in joints_to_user(robot, res.q[k])],
                     "error_mm": dp, "error_deg": da})
    if args.json:
        emit_json({"robot": robot.name, "number": res.number, "sub_id": res.sub_id,
                   "name": res.name, "pose": list(map(float, args.pose)),
                   "configurations": rows, "messages": list(res.messages)})
        return 0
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
        print(f"  {row['config']:>3} {fmt_vec(row['q'])}  {row['warning']:<11} "
              f"{row['error_mm']:9.2e} {row['error_deg']:9.2e}")
    return 0


def cmd_new_plugin(args: argparse.Namespace) -> int:
    from .templates import write_plugin

    path = write_plugin(args.name, args.slot, Path(args.dir), force=args.force)
    print(f"wrote {path}")
    print(f"try it:  er-dvlp ik kr125_universal --pose 1620 0 1910 0 90 0 --kin {args.slot} "
          f"--plugins {path}")
    return 0


def cmd_tutorial(args: argparse.Namespace) -> int:
    from . import tutorial as tut

    if args.action == "list":
        if args.name or args.stage:
            raise UsageError("tutorial list takes no NAME or STAGE")
        for series, title in tut.SERIES.items():
            print(f"{series}: {title}")
            for st in tut.stages(series):
                print(f"  {st.id}  {st.robot.name:<42} {st.adds}")
        return 0
    if not args.name or not args.stage:
        raise UsageError(f"tutorial {args.action} needs NAME and STAGE, e.g. "
                         f"`er-dvlp tutorial {args.action} kuka-universal 03`")
    if args.action == "diff":
        sys.stdout.write(tut.diff_stage(args.name, args.stage))
        return 0
    run = tut.run_stage(args.name, args.stage, robot=args.robot)
    if args.json:
        emit_json({"series": args.name, "stage": run.stage.id, "adds": run.stage.adds,
                   "slot": run.slot, "robot": str(run.robot_path), "ok": run.ok,
                   "messages": run.messages,
                   "targets": [{"label": t.label, "warnings": [Warn(int(w)).label
                                                               for w in t.warnings],
                                "q": t.q.tolist(), "error_mm": t.errors_mm,
                                "error_rad": t.errors_rad, "misses": t.misses}
                               for t in run.targets]})
    else:
        print(tut.format_run(run))
    return 0 if run.ok else 1


def _out(path: str) -> Path:
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise UsageError(f"-o {path}: pictures are PNG files (name ending in .png)")
    if not out.parent.exists():
        raise UsageError(f"-o {path}: folder {out.parent} does not exist")
    return out


def cmd_show(args: argparse.Namespace) -> int:
    from .plot import save_pose

    robot = open_robot(args.file)
    host = make_host(args, robot)
    q = joints_to_internal(robot, args.q)
    path = save_pose(host, q, _out(args.o), view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_configs(args: argparse.Namespace) -> int:
    from .plot import save_configs

    robot = open_robot(args.file)
    host = make_host(args, robot)
    path = save_configs(host, parse_pose(args.pose), _out(args.o), number=args.kin,
                        view=(args.elev, args.azim))
    print(f"wrote {path}")
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    from .plot import save_trace

    robot = open_robot(args.file)
    host = make_host(args, robot)
    host.move_to(joints_to_internal(robot, args.q))
    tr = host.jog_tcp(*args.jog, frame=args.frame, steps=args.steps, passes=args.passes,
                      number=args.kin)
    path = save_trace(host, tr, _out(args.o))
    print(f"configuration {tr.config}: straightness {tr.straightness:.3e} mm, "
          f"drift {tr.drift:.3e} mm" + (f", {len(tr.failed)} steps not reached"
                                         if tr.failed else ""))
    print(f"wrote {path}")
    return 0


def add_view_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("-o", required=True, metavar="FILE.png", help="picture to write")
    s.add_argument("--elev", type=float, default=25.0, help="view elevation, deg")
    s.add_argument("--azim", type=float, default=-60.0, help="view azimuth, deg")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="er-dvlp",
        description="Write, run and test robot inverse-kinematics plugins, EASY-ROB style. "
                    "Lengths in mm, angles in degrees; a pose is X Y Z A B C with "
                    "R = Rz(A) Ry(B) Rx(C).",
        epilog="Every FILE also takes the name of a shipped robot (er-dvlp robots).")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    s = sub.add_parser("robots", help="list the shipped robot files")
    s.add_argument("--dir", help="list this folder instead")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_robots)

    s = sub.add_parser("fk", help="forward kinematics: joints (deg/mm) -> pose")
    s.add_argument("file", help="robot file, or the name of a shipped robot (kr125_dh)")
    s.add_argument("--q", type=float, nargs="+", required=True, metavar="Q",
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
    s.add_argument("--pose", type=float, nargs=6, required=True,
                   metavar=("X", "Y", "Z", "A", "B", "C"),
                   help="target base -> TIP: mm and deg, R = Rz(A) Ry(B) Rx(C)")
    s.add_argument("--tcp", action="store_true", help="the pose is the TCP, not the TIP")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--sub-id", type=int, help="Sub_ID (default: robot file)")
    s.add_argument("--current", type=float, nargs="+", metavar="Q",
                   help="current joints (deg/mm), where the numerical solver starts")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_ik)

    s = sub.add_parser("show", help="picture of the robot at a joint vector")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--q", type=float, nargs="+", required=True, metavar="Q",
                   help="joint values, deg / mm")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_show)

    s = sub.add_parser("configs", help="picture of every configuration of a target")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--pose", type=float, nargs=6, required=True,
                   metavar=("X", "Y", "Z", "A", "B", "C"), help="target base -> TIP, mm/deg")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_configs)

    s = sub.add_parser("trace", help="jog the TCP along a line and picture its trace")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--q", type=float, nargs="+", required=True, metavar="Q",
                   help="start joints, deg / mm")
    s.add_argument("--jog", type=float, nargs=3, required=True, metavar=("DX", "DY", "DZ"),
                   help="the move, mm")
    s.add_argument("--frame", choices=("world", "tool"), default="world")
    s.add_argument("--steps", type=int, default=20)
    s.add_argument("--passes", type=int, default=2, help="back-and-forth passes")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    add_view_options(s)
    add_plugin_options(s)
    s.set_defaults(func=cmd_trace)

    s = sub.add_parser("tutorial", help="the report's step-by-step solvers: list, run, diff")
    s.add_argument("action", choices=("list", "run", "diff"))
    s.add_argument("name", nargs="?", help="kuka-universal, kuka-dh, scara-universal, scara-dh")
    s.add_argument("stage", nargs="?", help="00, 01, ...")
    s.add_argument("--robot", help="another robot file for the stage (e.g. the _TAG variant)")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_tutorial)

    s = sub.add_parser("new-plugin", help="write a plugin file that loads and runs at once")
    s.add_argument("name", help="module name of the plugin, e.g. my_kuka")
    s.add_argument("--slot", type=int, required=True, help="user kinematics slot 2..13")
    s.add_argument("--dir", default=".", help="folder to write NAME.py into")
    s.add_argument("--force", action="store_true", help="overwrite an existing file")
    s.set_defaults(func=cmd_new_plugin)

    for mod in COMMAND_MODULES:  # commands that live next to their subject
        importlib.import_module(mod).add_commands(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (ErDvlpError, FrameError) as exc:
        print(f"er-dvlp: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
