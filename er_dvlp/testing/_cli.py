"""``er-dvlp check``: the conformance run on the command line (added by cli.COMMAND_MODULES).

Units on the command line: mm and degrees. Exit 0 when every property holds, 1 with the
counterexamples, 2 for bad input, 130 when interrupted (Ctrl-C: the partial table).
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
from pathlib import Path
from typing import Any

from .._cli_common import add_plugin_options
from .._format import (
    Progress,
    UsageError,
    emit_json,
    link_options,
    numerical_options,
    resolve_robot,
)
from ..formats import load_robot
from ..frames import RAD

__all__ = ["add_commands", "cmd_check"]



def add_commands(sub: Any) -> None:
    """Add the ``check`` parser to the CLI's sub-parsers."""
    s = sub.add_parser("check", help="property-based conformance run of a kinematics")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--examples", type=int, default=100,
                   help="search examples per property after the sweep (default 100)")
    s.add_argument("--sweep", type=int, default=10000, metavar="N",
                   help="random joint vectors of the sweep, plus N/10 at singular and "
                        "special poses (default 10000; 0: no sweep)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--property", action="append", help="run only this property")
    s.add_argument("--tol-mm", type=float, default=None,
                   help="position tolerance of 'reaches the target', mm (default: the "
                        "solver's own, 0.1 for 14; else 1e-6)")
    s.add_argument("--tol-deg", type=float, default=None,
                   help="orientation tolerance, deg (default: the solver's own, 0.1 for "
                        "14; else 1e-6 rad)")
    s.add_argument("--strict", action="store_true",
                   help="no tolerance bands (singular, travel limit, reach): the tight "
                        "tolerance everywhere")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.add_argument("--vary-robot", type=int, default=0, metavar="N",
                   help="also run the kit on N robots of the same description with other "
                        "lengths, offsets and directions (a plugin may refuse one; "
                        "default 0)")
    add_plugin_options(s)  # --plugins, --no-entry-points, trust, link and numerical options
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_check)


def _flags(args: argparse.Namespace) -> list[str]:
    """Every flag of the run that changes what it checks (for the reproduce lines)."""
    out = [f"--plugins {p}" for p in args.plugins or ()]
    if args.no_entry_points:
        out.append("--no-entry-points")
    if args.trust_robot_plugins:
        out.append("--trust-robot-plugins")
    out += [f"--{k.replace('_', '-')} {v}" for k, v in link_options(args).items()
            if k != "package_dirs"]
    out += [f"--package-dir {shlex.quote(p)}" for p in getattr(args, "package_dir", None) or ()]
    out += [f"--numerical {shlex.quote(v)}" for v in args.numerical or ()]
    if args.tol_mm is not None:
        out.append(f"--tol-mm {args.tol_mm!r}")
    if args.tol_deg is not None:
        out.append(f"--tol-deg {args.tol_deg!r}")
    if args.strict:
        out.append("--strict")
    return out


def _check_varied(args: argparse.Namespace, target: Any, names: list[str], tol: Any) -> int:
    """``--vary-robot N``: the robot file's robot, then N varied ones (testing._vary)."""
    from . import check_kinematics, format_report, report_json
    from ._vary import check_varied

    base = target if not isinstance(target, str | Path) else load_robot(target)
    ep = False if args.no_entry_points else None
    kit = {"examples": args.examples, "properties": names, "tol": tol, "sweep": args.sweep}
    with Progress("checking varied robots", "robots", quiet=args.quiet) as progress:
        first = check_kinematics(base, args.kin, plugins=args.plugins or (),
                                 seed=args.seed, entry_points=ep, **kit)
        runs = check_varied(base, args.kin, args.plugins or (), args.vary_robot,
                            seed=args.seed, entry_points=ep, run=check_kinematics, **kit)
        progress("robots", args.vary_robot, args.vary_robot)
    ok = first.passed and all(r.passed for r in runs)
    if args.json:
        emit_json({"passed": ok, "robot": report_json(first, ""),
                   "varied": [{"robot": r.robot.name, "changes": r.changes,
                               "refused": r.refused,
                               "report": None if r.report is None else report_json(r.report, "")}
                              for r in runs]})
        return 0 if ok else 1
    print(format_report(first, ""))
    for r in runs:
        print(f"\n{r.robot.name}: {'; '.join(r.changes) or 'no change'}")
        if r.refused is not None:
            print(f"  refused by the plugin (allowed): {r.refused}")
        else:
            print(format_report(r.report, ""))
    refused = sum(r.refused is not None for r in runs)
    failed = sum(not r.passed for r in runs)
    print(f"\nvaried robots: {len(runs) - refused - failed} passed, {failed} failed, "
          f"{refused} refused by the plugin (seed {args.seed}: the same robots every run)")
    return 0 if ok else 1


#: Bounds of check's counts: examples per property, joint vectors of the sweep, the seed.
MAX_EXAMPLES = 100_000
MAX_SWEEP = 10_000_000
MAX_SEED = 2**32 - 1


def _validate(args: argparse.Namespace) -> None:
    if not 1 <= args.examples <= MAX_EXAMPLES:
        raise UsageError(f"--examples {args.examples}: give 1 .. {MAX_EXAMPLES} examples per "
                         "property")
    if not 0 <= args.sweep <= MAX_SWEEP:
        raise UsageError(f"--sweep {args.sweep}: give 0 (no sweep) .. {MAX_SWEEP} joint "
                         "vectors")
    if not 0 <= args.seed <= MAX_SEED:
        raise UsageError(f"--seed {args.seed}: give a seed 0 .. {MAX_SEED}")
    if not 0 <= args.vary_robot <= 100:
        raise UsageError(f"--vary-robot {args.vary_robot}: give 0 .. 100 robots")
    for opt, v in (("--tol-mm", args.tol_mm), ("--tol-deg", args.tol_deg)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise UsageError(f"{opt} {v}: a tolerance is a finite number > 0")


def _solver_takes(target: Any, args: argparse.Namespace) -> None:
    """A built-in solver that refuses the robot (17 on a SCARA) is bad input (exit 2,
    its one message), not 11 failed properties."""
    from ..host import Host

    host = Host(target, plugins=args.plugins or (),
                entry_points=False if args.no_entry_points else None)
    e = host.entry(args.kin)
    kernel_of = getattr(e.inverse_batch, "kernel_of", None) if e.builtin else None
    if kernel_of is not None:
        kernel_of(host.robot)  # raises the solver's refusal (an ErDvlpError)


def cmd_check(args: argparse.Namespace) -> int:
    from . import PROPERTIES, Tolerance, check_kinematics, format_report, report_json

    _validate(args)
    names = args.property or list(PROPERTIES)
    progress = Progress("checking", "examples", ["sweep", *names], quiet=args.quiet,
                        delay=0.0)
    tol = None  # the solver's own tolerance (its profile), else the kit's 1e-6
    if args.tol_mm is not None or args.tol_deg is not None:
        tol = Tolerance(mm=1e-6 if args.tol_mm is None else args.tol_mm,
                        rad=1e-6 if args.tol_deg is None else args.tol_deg * RAD,
                        strict=args.strict)
    robot = resolve_robot(args.file)
    flags = _flags(args)
    # the robot file's plugins may lie outside its folder when the user trusts it
    links = link_options(args)
    target = load_robot(robot, allow_outside_plugins=args.trust_robot_plugins, **links) \
        if args.trust_robot_plugins or links or args.numerical else robot
    if args.numerical:
        target = numerical_options(target, args)
    _solver_takes(target, args)
    if args.vary_robot:
        return _check_varied(args, target, names, tol)
    try:
        report = check_kinematics(target, args.kin, plugins=args.plugins or (),
                                  examples=args.examples, seed=args.seed, properties=names,
                                  entry_points=False if args.no_entry_points else None,
                                  progress=progress, tol=tol, sweep=args.sweep, flags=flags,
                                  strict=args.strict)
    except KeyboardInterrupt:
        progress.close()
        print("interrupted", file=sys.stderr)
        return 130
    progress.close()
    only = " ".join(f"--property {n}" for n in args.property or ())
    command = " ".join([f"er-dvlp check {robot} --kin {report.number}", *flags,
                        f"--examples {args.examples} --sweep {args.sweep} --seed {args.seed}",
                        only]).strip()
    if args.json:
        emit_json(report_json(report, command))
    else:
        print(format_report(report, command))
    if report.interrupted:
        print("interrupted", file=sys.stderr)
        return 130
    return 0 if report.passed else 1
