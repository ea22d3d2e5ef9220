"""The dask scale-out: one task per block on a ``dask.distributed`` cluster.

Each task carries its job (``_compute.Job``: robot, solver, orientations: a few kB), so
a block whose worker dies is simply run again on another worker; the scheduler does that
on its own (a task is given up only after ``distributed.scheduler.allowed-failures``
worker deaths, 3 by default). Results come back as they finish and are put in place.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ._grid import ReachError

__all__ = ["NO_TRIM", "local_cluster", "run_blocks"]


def run_blocks(client: Any, task: Callable[[Any, int, int], Any], job: Any,
               blocks: list[tuple[int, int]], store: Callable[[int, Any], None],
               orientations: int, progress: Callable[[int, int], None] | None) -> None:
    """Run ``task(job, start, stop)`` for every block on ``client``'s cluster (the map's
    ``solve_block``, handed in: this module imports nothing of ``_compute``, which
    imports it); ``store(i, result)`` as each arrives."""
    try:
        from distributed import as_completed
    except ImportError as exc:  # pragma: no cover - the extra is missing
        raise ReachError("a dask client was given but dask.distributed is not installed; "
                         "pip install 'er-dvlp[dask]'") from exc
    futures = []
    index: dict[str, tuple[int, int]] = {}
    for i, (s, e) in enumerate(blocks):
        f = client.submit(task, job, s, e, key=f"reach-{job.token}-{i}", pure=False)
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


#: dask's nanny starts workers with ``MALLOC_TRIM_THRESHOLD_=65536``: that turns glibc's
#: dynamic mmap threshold off, so every large numpy temporary is mapped and faulted in
#: anew, and a block takes 2-3 times the CPU it takes in a plain process. Unset here.
NO_TRIM = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}
#: A local cluster has one worker process per core, one thread each: numba's own threads
#: inside each worker would oversubscribe the cores (measured: twice the CPU per block).
ONE_THREAD = {"distributed.nanny.pre-spawn-environ.NUMBA_NUM_THREADS": "1"}
#: Ctrl-C cancels the running blocks: no warning per cancelled task from the workers.
QUIET_CANCEL = {"distributed.worker.preload": ["er_dvlp.reach._worker_setup"]}


def local_cluster(n_workers: int = 2) -> Any:
    """A ``distributed.LocalCluster`` of ``n_workers`` processes, 1 thread each, started
    without dask's malloc trimming (see :data:`NO_TRIM`); use it with
    ``distributed.Client(cluster)`` and close both when done."""
    try:
        import dask
        from distributed import LocalCluster
    except ImportError as exc:
        raise ReachError("a local dask cluster needs dask.distributed: pip install "
                         "'er-dvlp[dask]'") from exc
    if n_workers < 1:
        raise ReachError(f"a local cluster needs >= 1 worker, got {n_workers}")
    with dask.config.set({**NO_TRIM, **ONE_THREAD, **QUIET_CANCEL}), _workers_ignore_ctrl_c():
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                            dashboard_address=":0")  # any free port: no clash


@contextmanager
def _workers_ignore_ctrl_c() -> Iterator[None]:
    """SIGINT ignored while the worker processes are started: they inherit that, so
    Ctrl-C in a terminal (sent to the whole process group) reaches only this process,
    which closes the cluster; the workers print no tracebacks of their own."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
