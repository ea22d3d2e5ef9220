"""``er-dvlp convert FILE --to dh|mdh|universal|chain|urdf [-o OUT]``."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path
from typing import Any

from .._format import resolve_robot
from .._output import atomic_output, check_output
from . import load_robot

__all__ = ["add_commands", "cmd_convert"]


def cmd_convert(args: argparse.Namespace) -> int:
    path = resolve_robot(args.file)
    options = {k: v for k, v in (("base_link", args.base_link), ("tip_link", args.tip_link))
               if v is not None}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = load_robot(path, **options)
    for w in caught:
        print(f"er-dvlp: note: {w.message}", file=sys.stderr)
    out = check_output(args.output, option="-o", suffixes=(
        (".urdf",) if args.to == "urdf" else (".toml",)), what=f"a {args.to} robot file",
        overwrite=args.overwrite, inputs=(path,)) if args.output else None
    out_dir = out.resolve().parent if out else Path.cwd()
    if args.to == "urdf":
        from ._urdf_write import to_urdf
        from .convert import check_same, convert
        from .urdf import load_urdf

        text = to_urdf(robot, out_dir)
        if out is not None:  # held to the source: the written file, read back
            with atomic_output(out) as tmp:  # renamed into place only if it holds
                tmp.write_text(text, encoding="utf-8")
                check_same(robot, load_urdf(tmp))
        else:
            check_same(robot, convert(robot, "chain"))
    else:
        from ._toml_write import to_toml
        from .convert import convert

        text = to_toml(convert(robot, args.to), out_dir)
        if out is not None:
            with atomic_output(out) as tmp:
                tmp.write_text(text, encoding="utf-8")
    if out is None:
        sys.stdout.write(text)
    else:
        print(f"wrote {out} ({args.to}; FK checked against {path.name})", file=sys.stderr)
    return 0


def add_commands(sub: Any) -> None:
    """Add ``convert`` to the ``er-dvlp`` sub-commands."""
    s = sub.add_parser(
        "convert", help="write a robot in another description (dh, mdh, universal, chain, "
        "urdf)", description="Write the robot of FILE (TOML, URDF or OPW yaml) in another "
        "description, checked by FK over random joint vectors before it is written; where "
        "the description cannot express the robot exactly, say why (exit 2).")
    s.add_argument("file", help="robot file (.toml, .urdf, .yaml), or a shipped robot's name")
    s.add_argument("--to", required=True, choices=("dh", "mdh", "universal", "chain", "urdf"))
    s.add_argument("-o", "--output", help="file to write (default: standard output): .toml, "
                   ".urdf for --to urdf; an existing one is kept unless --overwrite, and "
                   "never the input FILE")
    s.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    s.add_argument("--base-link", help="URDF: the chain's first link (default: the root)")
    s.add_argument("--tip-link", help="URDF: the TIP link (default: the deepest leaf)")
    s.set_defaults(func=cmd_convert)
