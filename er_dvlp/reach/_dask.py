"""The dask scale-out: one task per block on a ``dask.distributed`` cluster.

Each task carries its :class:`~._compute.Job` (robot, solver, orientations: a few kB), so
a block whose worker dies is simply run again on another worker; the scheduler does that
on its own (a task is given up only after ``distributed.scheduler.allowed-failures``
worker deaths, 3 by default). Results come back as they finish and are put in place.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ._compute import Job, Progress, solve_block
from ._grid import ReachError

__all__ = ["run_blocks"]


def run_blocks(client: Any, job: Job, blocks: list[tuple[int, int]],
               store: Callable[[int, Any], None], orientations: int,
               progress: Progress | None) -> None:
    """Run every block on ``client``'s cluster; ``store(i, result)`` as each arrives."""
    try:
        from distributed import as_completed
    except ImportError as exc:  # pragma: no cover - the extra is missing
        raise ReachError("a dask client was given but dask.distributed is not installed; "
                         "pip install 'er-dvlp[dask]'") from exc
    futures = []
    index: dict[str, tuple[int, int]] = {}
    for i, (s, e) in enumerate(blocks):
        f = client.submit(solve_block, job, s, e, key=f"reach-{job.token}-{i}", pure=False)
        futures.append(f)
        index[f.key] = (i, e - s)
    total = sum(n for _, n in index.values()) * orientations
    done = 0
    try:
        for fut, out in as_completed(futures, with_results=True):
            i, n = index[fut.key]
            store(i, out)
            fut.release()
            done += n * orientations
            if progress is not None:
                progress(done, total)
    finally:
        client.cancel([f for f in futures if not f.done()])
