"""``er-dvlp export-c ROBOT --kin 17 [-o FILE] [--dll N]``: a built-in solver as an
EASY-ROB C plugin for one robot (docs/c-plugins.md, "C out")."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from .._format import UsageError, resolve_robot
from ..formats import load_robot

__all__ = ["add_commands", "cmd_export_c"]

#: the built-in solvers export-c writes as C
EXPORTABLE = (17,)


def cmd_export_c(args: argparse.Namespace) -> int:
    from ._export import export_opw

    if args.kin not in EXPORTABLE:
        raise UsageError(f"--kin {args.kin}: export-c writes built-in "
                         f"{', '.join(map(str, EXPORTABLE))} (KUKA KR series, every "
                         "ortho-parallel arm with a spherical wrist) as C")
    robot = load_robot(resolve_robot(args.file))
    text = export_opw(robot, dll=args.dll)
    if args.output is None:
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"-o {args.output}: cannot write ({exc.strerror or exc})") from None
    print(f"wrote {out}: DLL #{args.dll} (slot {args.dll + 1}), built-in {args.kin} for "
          f"{robot.name}; check it: er-dvlp check {args.file} --kin {args.dll + 1} "
          f"--plugins {out}", file=sys.stderr)
    return 0


def add_commands(sub: Any) -> None:
    """Add ``export-c`` to the ``er-dvlp`` sub-commands."""
    s = sub.add_parser("export-c", help="write built-in 17 for a robot as an EASY-ROB C "
                       "plugin (INV_USER.CPP) that compiles against er_dvlp.h")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--kin", type=int, required=True, help="the built-in solver: 17")
    s.add_argument("-o", "--output", metavar="FILE", help="write here (default: stdout)")
    s.add_argument("--dll", type=int, default=9, metavar="N",
                   help="the DLL number 1..12 of the function inv_kin_user_N (slot N + 1; "
                        "default 9)")
    s.set_defaults(func=cmd_export_c)
