"""``er-dvlp reach`` and ``er-dvlp reach-show``: compute a map, draw a slice of one.

Lengths in mm, angles in degrees; progress and the time left go to standard error, the
summary to standard output. Bad input raises :class:`ReachError` (the CLI exits 2).
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys
import time
from pathlib import Path
from typing import Any

from .._format import emit_json, finite_float, link_options, numerical_options, open_robot
from .._output import check_output
from ..errors import ErDvlpError
from ._compute import compute_map
from ._grid import Grid, ReachError
from ._orient import parse_orientations
from ._picture import save_slice
from ._result import LAYERS, ReachMap, load_map
from ._summary import summary

__all__ = ["add_commands"]

DEFAULT_ORIENTATIONS = "cone:-z,30,16"


def add_commands(sub: Any) -> None:
    """Add ``reach`` and ``reach-show`` to the ``er-dvlp`` sub-command action ``sub``."""
    from .._cli_common import add_plugin_options

    s = sub.add_parser("reach", help="reachability map over a box of TCP positions",
                       description="Solve every voxel of a box times a set of TCP "
                       "orientations and save the map (.npz, or .zarr with zarr).")
    s.add_argument("file", help="robot file, or the name of a shipped robot")
    s.add_argument("--box", type=finite_float, nargs=6, required=True,
                   metavar=("X0", "X1", "Y0", "Y1", "Z0", "Z1"),
                   help="TCP positions in base coordinates, mm")
    s.add_argument("--step", type=finite_float, required=True, metavar="MM",
                   help="grid step, mm")
    s.add_argument("--orientations", default=DEFAULT_ORIENTATIONS, metavar="SPEC",
                   help="cone:AXIS,DEG,N | uniform:N | fixed:A,B,C (deg); default "
                        f"{DEFAULT_ORIENTATIONS}")
    s.add_argument("--kin", type=int, help="Inverse Kinematic No. (default: robot file)")
    s.add_argument("--sub-id", type=int, help="Sub_ID (default: robot file)")
    s.add_argument("--layer", choices=tuple(LAYERS), help="second layer of the map")
    s.add_argument("--count-singular", action="store_true",
                   help="a Singular configuration counts as reached (default: only OK)")
    s.add_argument("-o", required=True, metavar="MAP.npz", help="map file to write "
                   "(checked before the computation; an existing one is kept unless "
                   "--overwrite)")
    s.add_argument("--overwrite", action="store_true", help="replace an existing map file")
    s.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the blocks on a dask cluster: tcp://HOST:8786, or local[:N] "
                        "for a cluster of N worker processes on this machine")
    s.add_argument("--force", action="store_true", help="accept a box of very many voxels")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    add_plugin_options(s)
    s.add_argument("--json", action="store_true", help="the summary as one JSON object")
    s.set_defaults(func=cmd_reach)

    s = sub.add_parser("reach-show", help="picture of a slice of a reachability map")
    s.add_argument("map", help="map file written by er-dvlp reach")
    s.add_argument("--slice", required=True, metavar="AXIS=MM",
                   help="the grid plane to draw, e.g. z=1200")
    s.add_argument("--config", type=int, help="colour by this configuration alone")
    s.add_argument("--layer", action="store_true",
                   help="colour by the map's second layer (manipulability or limits)")
    s.add_argument("-o", required=True, metavar="FILE.png", help="picture to write")
    s.add_argument("--overwrite", action="store_true", help="replace an existing picture")
    s.add_argument("--json", action="store_true", help="the summary as one JSON object")
    s.set_defaults(func=cmd_reach_show)


def _check_out(path: str, suffixes: tuple[str, ...], what: str, overwrite: bool,
               inputs: tuple[str, ...] = ()) -> Path:
    """The output checked before any work (see :func:`er_dvlp._output.check_output`);
    a ``.zarr`` map also needs zarr installed."""
    try:
        out = check_output(path, suffixes=suffixes, what=what, overwrite=overwrite,
                           inputs=inputs)
    except ErDvlpError as exc:
        raise ReachError(str(exc)) from None
    if out.suffix.lower() == ".zarr":
        from ._zarr import _zarr

        _zarr()
    return out


class _Bar:
    """Progress on standard error: a redrawn bar on a terminal, a line per 10 % else."""

    def __init__(self, quiet: bool) -> None:
        self.quiet, self.tty = quiet, sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.logged = -1

    def __call__(self, done: int, total: int) -> None:
        if self.quiet:
            return
        dt = time.perf_counter() - self.t0
        frac = done / total if total else 1.0
        rate = done / dt if dt > 0 else 0.0
        left = (total - done) / rate if rate > 0 else 0.0
        text = (f"{100 * frac:5.1f} % {done}/{total} pairs, {rate:,.0f} pairs/s, "
                f"{_hms(left)} left")
        if self.tty:
            sys.stderr.write(f"\r[{'#' * int(30 * frac):<30}] {text}  ")
            if done >= total:
                sys.stderr.write("\n")
        elif int(10 * frac) > self.logged:
            self.logged = int(10 * frac)
            sys.stderr.write(f"reach: {text}\n")
        sys.stderr.flush()


def _hms(seconds: float) -> str:
    s = round(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def _client(address: str) -> tuple[Any, Any]:
    """A dask client for ``address`` (and the LocalCluster it started, or None)."""
    try:
        from distributed import Client
    except ImportError:
        raise ReachError("--scheduler needs dask.distributed: pip install 'er-dvlp[dask]'"
                         ) from None
    if address == "local" or address.startswith("local:"):
        n = address.partition(":")[2] or "2"
        if not n.isdigit() or int(n) < 1:
            raise ReachError(f"--scheduler {address}: give local or local:N with N >= 1")
        from ._dask import local_cluster

        cluster = local_cluster(int(n))
        return Client(cluster), cluster
    try:
        return Client(address, timeout="10s"), None
    except (OSError, TimeoutError, ValueError) as exc:
        raise ReachError(f"--scheduler {address}: cannot reach a dask scheduler there "
                         f"({exc}); start one with `dask scheduler` and workers with "
                         "`dask worker ADDRESS`") from None


def _json(m: ReachMap, path: Path) -> dict[str, Any]:
    return {"robot": m.robot, "number": m.number, "sub_id": m.sub_id, "solver": m.solver,
            "shape": list(m.shape), "step_mm": m.step, "orientations": m.orientations.spec,
            "count": len(m.orientations), "config_labels": list(m.config_labels),
            "map": str(path), "summary": dataclasses.asdict(summary(m))}


def cmd_reach(args: argparse.Namespace) -> int:
    grid = Grid.box(args.box, args.step, force=args.force)
    orientations = parse_orientations(args.orientations)
    out = _check_out(args.o, (".npz", ".zarr"), "a map", args.overwrite)
    robot = numerical_options(open_robot(
        args.file, allow_outside_plugins=getattr(args, "trust_robot_plugins", False),
        **link_options(args)), args)
    client = cluster = None
    if args.scheduler:
        client, cluster = _client(args.scheduler)
    t0 = time.perf_counter()
    try:
        m = compute_map(robot, grid, orientations, number=args.kin, sub_id=args.sub_id,
                        plugins=args.plugins or (),
                        entry_points=False if args.no_entry_points else None,
                        count_singular=args.count_singular, layer=args.layer,
                        client=client, progress=_Bar(args.quiet))
        dt = time.perf_counter() - t0
    except KeyboardInterrupt:  # the cluster is closed below: no warnings about that
        if cluster is not None:
            logging.getLogger("distributed").setLevel(logging.ERROR)
        raise
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    m.save(out)
    pairs = grid.size * len(orientations)
    nx, ny, nz = grid.shape
    if args.json:
        emit_json({**_json(m, out), "pairs": pairs, "seconds": dt})
        return 0
    print(f"{m.robot}: slot {m.number} ({m.solver}), {nx} x {ny} x {nz} voxels at "
          f"{grid.step:g} mm x {len(orientations)} orientations ({orientations.spec})")
    print(f"{pairs} target-orientation pairs in {dt:.1f} s ({pairs / dt:,.0f} per second)")
    for line in summary(m).lines():
        print(line)
    print(f"wrote {out}")
    return 0


def cmd_reach_show(args: argparse.Namespace) -> int:
    axis, sep, value = args.slice.partition("=")
    axis = axis.strip().lower()
    try:
        v = float(value)
    except ValueError:
        v = float("nan")
    if not sep or axis not in ("x", "y", "z") or v != v:
        raise ReachError(f"--slice {args.slice}: give AXIS=MM, e.g. z=1200")
    out = _check_out(args.o, (".png",), "a picture (PNG)", args.overwrite, (args.map,))
    m = load_map(args.map)
    if args.config is not None and not 0 <= args.config < len(m.config_labels):
        raise ReachError(f"--config {args.config}: the map has configurations "
                         f"0..{len(m.config_labels) - 1}")
    save_slice(m, axis, v, out, config=args.config, layer=args.layer)
    if args.json:
        emit_json({**_json(m, Path(args.map)), "picture": str(out), "slice": {axis: v}})
        return 0
    print(f"{m!r}")
    for line in summary(m).lines():
        print(line)
    print(f"wrote {out}")
    return 0
