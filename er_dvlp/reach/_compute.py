"""The map computation: blocks of voxels, each solved in one batch of targets.

A block is a flat voxel range (see :meth:`Grid.blocks`). :func:`solve_block` turns it
into targets (every voxel x every orientation), calls ``host.inverse`` once and reduces
the warnings to the block's share of the map. The local path and the dask path run the
same function on the same blocks, so their maps are equal bit for bit.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..formats import load_robot
from ..frames import invT
from ..host import Host
from ..plot import config_labels
from ..robot import Robot
from ..warnings import Warn
from ._grid import Grid, ReachError
from ._orient import OrientationSet
from ._result import LAYERS, ReachMap

__all__ = ["Job", "Progress", "compute_map", "solve_block"]

Array = NDArray[np.float64]
#: ``progress(done, total)``: target-orientation pairs solved so far and in all.
Progress = Callable[[int, int], None]
#: Targets per block for a solver with a batch path, and for one solved target by target.
BATCH_PAIRS = 32768
SINGLE_PAIRS = 256
_CODES = tuple(int(w) for w in Warn)


@dataclass(frozen=True)
class Job:
    """Everything a block needs, picklable (a dask worker gets one with each block).

    ``robot`` is the :class:`Robot` itself (it pickles; its bodies are dropped), so a
    worker needs no robot file; plugins are loaded again on the worker from
    ``plugins`` (paths) and the robot's own ``plugins`` paths, and from installed entry
    points unless ``entry_points`` is False: they must exist there too.
    """

    token: str
    robot: Robot
    plugins: tuple[str, ...]
    entry_points: bool | None
    number: int
    sub_id: int | None
    q_start: Array
    grid: Grid
    rotations: Array
    count_singular: bool
    layer: str | None
    configs: int


_HOSTS: dict[str, Host] = {}


def _host_for(job: Job) -> Host:
    """The job's host, built once per process (a worker keeps the last few)."""
    h = _HOSTS.get(job.token)
    if h is None:
        h = Host(job.robot, plugins=job.plugins, entry_points=job.entry_points)
        h.move_to(job.q_start)
        while len(_HOSTS) >= 4:
            _HOSTS.pop(next(iter(_HOSTS)))
        _HOSTS[job.token] = h
    return h


def solve_block(job: Job, start: int, stop: int
                ) -> tuple[Array, NDArray[np.uint16], Array | None]:
    """Voxels ``start .. stop - 1``: ``fraction (v,)``, ``counts (v, configs, codes)``
    and the layer ``(v,)`` (or None)."""
    host = _host_for(job)
    robot = host.robot
    P = job.grid.points(start, stop)
    v, m = len(P), len(job.rotations)
    # TCP targets (R_o, p_v) -> TIP targets (R_o, p_v) tTw^-1: the rotation and the
    # offset depend on the orientation alone, so no product per target
    iT = invT(robot.tool)
    bTt = np.zeros((v, m, 4, 4))
    bTt[:, :, :3, :3] = job.rotations @ iT[:3, :3]
    bTt[:, :, :3, 3] = job.rotations @ iT[:3, 3] + P[:, None, :]
    bTt[:, :, 3, 3] = 1.0
    bTt = bTt.reshape(v * m, 4, 4)
    res = host.inverse(bTt, number=job.number, sub_id=job.sub_id)
    w = res.warnings.reshape(v, m, -1)
    if w.shape[2] != job.configs:
        raise ReachError(f"slot {job.number} gave {w.shape[2]} configurations for block "
                         f"{start}..{stop}, {job.configs} for the first target")
    good = w == int(Warn.OK)
    if job.count_singular:
        good |= w == int(Warn.SINGULAR)
    fraction = np.count_nonzero(good.any(axis=2), axis=1) / m
    k, cfg = len(_CODES), job.configs  # one bincount of (voxel, config, code) for all codes
    cell = (np.arange(v)[:, None, None] * cfg + np.arange(cfg)) * k + w
    counts = np.bincount(cell.ravel(), minlength=v * cfg * k).reshape(v, cfg, k)
    counts = counts.astype(np.uint16)
    layer = None
    if job.layer is not None:
        q = res.q.reshape(v, m, job.configs, -1)
        vals = np.full(good.shape, -np.inf)
        vals[good] = _layer_values(robot, job.layer, q[good])
        best = vals.reshape(v, -1).max(axis=1)
        layer = np.where(np.isfinite(best), best, np.nan)
    return fraction, counts, layer


def _layer_values(robot: Robot, layer: str, q: Array) -> Array:
    if layer == "manipulability":
        from ..jacobian import manipulability

        return manipulability(robot.jacobian(q)) if len(q) else np.empty(0)
    lo, hi = robot.lower, robot.upper
    width = hi - lo
    limited = np.isfinite(width) & (width > 0)
    if not limited.any():
        return np.full(len(q), 0.5)
    margin = np.minimum(q - lo, hi - q)[:, limited] / width[limited]
    return margin.min(axis=1)


def _check_memory(nbytes: int) -> None:
    """Refuse a map whose arrays would take more than half the machine's memory."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return
    if nbytes > total // 2:
        raise ReachError(f"the map needs {nbytes / 2**30:.3g} GiB of memory, more than half "
                         f"of this machine's {total / 2**30:.3g} GiB; take a larger step, a "
                         "smaller box or fewer configurations")


def compute_map(
    robot: Robot | str | Path,
    grid: Grid,
    orientations: OrientationSet,
    *,
    number: int | None = None,
    sub_id: int | None = None,
    plugins: Sequence[str | Path] = (),
    entry_points: bool | None = None,
    count_singular: bool = False,
    layer: str | None = None,
    client: Any = None,
    block_pairs: int | None = None,
    progress: Progress | None = None,
) -> ReachMap:
    """The reachability map of ``robot`` over ``grid`` x ``orientations``.

    Each voxel centre p [mm] and rotation R give the TCP target ``(R, p)`` in base
    coordinates (the robot's tool tTw is taken off: the solver gets bTt = TCP tTw^-1).
    ``number``/``sub_id``: the solver (default: the robot file's ``[inverse]``); built-ins
    run through their batch path, plugins one target at a time. An orientation is
    reached when some configuration is OK; Singular counts only with
    ``count_singular=True`` (its joints are one of infinitely many, at a singularity).
    ``layer``: None, ``"manipulability"`` (Yoshikawa's measure, the best over the reached
    pairs) or ``"limits"`` (distance to the nearest travel limit as a fraction of that
    joint's range, the best over the reached pairs). ``client``: a
    ``dask.distributed.Client``; the blocks then run on its cluster (same result).
    ``block_pairs``: targets per block (default 32768 for a batch solver, 256 for a
    plugin). ``progress(done, total)`` is called after each block.
    """
    if layer is not None and layer not in LAYERS:
        raise ReachError(f"layer {layer!r}: give one of {', '.join(LAYERS)} (or none)")
    r = robot if isinstance(robot, Robot) else load_robot(robot)
    if layer == "manipulability" and r.kinematics == "plugin":
        raise ReachError(f"{r.name}: the manipulability layer needs the robot's own "
                         "description (a 'plugin' robot has none); use --layer limits")
    plugin_paths = tuple(str(Path(p).resolve()) for p in plugins)
    host = Host(r, plugins=plugin_paths, entry_points=entry_points)
    first = np.eye(4)
    first[:3, :3] = orientations.rotations[0]
    first[:3, 3] = grid.points(0, 1)[0]
    probe = host.inverse(first @ invT(r.tool), number=number, sub_id=sub_id)
    _check_memory(grid.size * (8 + probe.configs * len(_CODES) * 2 + (8 if layer else 0)))
    entry = host.entry(probe.number)
    job = Job(token=uuid.uuid4().hex, robot=r.replace(bodies=()), plugins=plugin_paths,
              entry_points=entry_points, number=probe.number, sub_id=probe.sub_id,
              q_start=host.q, grid=grid, rotations=orientations.rotations,
              count_singular=count_singular, layer=layer, configs=probe.configs)
    m = len(orientations)
    if block_pairs is None:
        block_pairs = BATCH_PAIRS if entry.inverse_batch is not None else SINGLE_PAIRS
    blocks = grid.blocks(max(1, block_pairs // m))
    n = grid.size
    fraction = np.empty(n)
    counts = np.empty((n, probe.configs, len(_CODES)), dtype=np.uint16)
    layer_arr = np.empty(n) if layer is not None else None

    def store(i: int, out: tuple[Array, NDArray[np.uint16], Array | None]) -> None:
        s, e = blocks[i]
        fraction[s:e], counts[s:e] = out[0], out[1]
        if layer_arr is not None and out[2] is not None:
            layer_arr[s:e] = out[2]

    if client is None:
        _HOSTS[job.token] = host
        try:
            done = 0
            for i, (s, e) in enumerate(blocks):
                store(i, solve_block(job, s, e))
                done += (e - s) * m
                if progress is not None:
                    progress(done, n * m)
        finally:
            _HOSTS.pop(job.token, None)
    else:
        from ._dask import run_blocks

        run_blocks(client, solve_block, job, blocks, store, m, progress)
    shape = grid.shape
    return ReachMap(
        x=grid.x, y=grid.y, z=grid.z, fraction=fraction.reshape(shape),
        counts=counts.reshape(*shape, probe.configs, len(_CODES)), step=grid.step,
        orientations=orientations, robot=r.name, number=probe.number, sub_id=probe.sub_id,
        solver=probe.name, config_labels=tuple(config_labels(probe.number, probe.configs)),
        count_singular=count_singular, layer_name=layer,
        layer=None if layer_arr is None else layer_arr.reshape(shape),
        base=np.array(r.base), robot_file=str(r.path) if r.path else "")
