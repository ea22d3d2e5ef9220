"""One parallel region per batch: the threads a batch kernel runs on, and how they share it.

A batch of ``n`` targets (or joint vectors) is cut into chunks of ``grain`` items; each
of :func:`workers` threads (the calling thread and ``workers() - 1`` helpers started for
this batch) takes the next chunk not yet taken until none is left, and runs a compiled,
GIL-free (``nogil``) kernel on it. That is a dynamic schedule: a thread that another
process keeps off its core takes fewer chunks and the others take more, so a loaded
machine costs no thread a wait for a descheduled one (numba's ``prange`` splits the
range statically, one part per thread, and every region waits for its slowest thread:
measured in issue 26, one region per 4096-target block made 2 threads slower than 1).
Each item's answer depends on that item alone, so the answers are bit for bit those of
one thread, whatever the schedule.

The thread count (:func:`workers`) is numba's setting for the calling thread
(``NUMBA_NUM_THREADS``, ``numba.set_num_threads``), at most the cores this process may
run on (``os.sched_getaffinity``), at most one per chunk: a batch of one chunk runs on
the calling thread alone (no thread to start). Progress callbacks run on the calling
thread.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable

__all__ = ["run", "workers"]

#: ``work(i0, i1)`` solves items i0..i1-1 (GIL released) and returns the index of the
#: first item it refused, or -1: the chunk's other items may then be left unsolved.
Work = Callable[[int, int], int]


def _cores() -> int:
    """Cores this process may run on (all of the machine's where the OS cannot say)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def workers() -> int:
    """Threads a batch runs on: numba's thread count for the calling thread
    (``numba.set_num_threads``, else ``NUMBA_NUM_THREADS``), at most :func:`_cores`.
    Reading it does not start numba's own thread pool."""
    import numba
    from numba.np.ufunc import parallel

    if getattr(parallel, "_is_initialized", True):
        n = numba.get_num_threads()  # set_num_threads started the pool: its setting
    else:
        n = numba.config.NUMBA_NUM_THREADS
    return max(1, min(int(n), _cores()))


def run(n: int, work: Work, grain: int,
        progress: Callable[[int, int], object] | None = None,
        threads: int | None = None) -> int:
    """``work`` over items 0..n-1 in chunks of ``grain`` on ``threads`` threads (default
    :func:`workers`); the first refused item's index (the lowest over all chunks), or -1.

    Chunks are taken in increasing order, so once a chunk refuses an item no later chunk
    is started and every earlier one runs to its end: the lowest index is the batch's
    first refused item. ``progress(done, n)`` is called on the calling thread once per
    chunk boundary, in order (``done`` = grain, 2 grain, ..., n: the items before it are
    all solved), whichever thread solved the chunk; none after a refused item.
    An exception in a helper thread is raised again here once all threads stopped."""
    if n <= 0:
        return -1
    chunks = (n + grain - 1) // grain
    k = min(workers() if threads is None else max(1, threads), chunks)
    if k <= 1:
        for c in range(chunks):
            i0, i1 = c * grain, min(n, (c + 1) * grain)
            bad = work(i0, i1)
            if bad >= 0:
                return bad
            if progress is not None:
                progress(i1, n)
        return -1
    lock = threading.Lock()
    state = {"next": 0, "bad": -1}
    finished = bytearray(chunks)  # 1 once chunk c is solved
    reported = 0  # chunks reported to progress (on the calling thread, in order)
    errors: list[BaseException] = []

    def take() -> tuple[int, int] | None:
        with lock:
            c = state["next"]
            if c >= chunks or state["bad"] >= 0 or errors:
                return None
            state["next"] = c + 1
        i0 = c * grain
        return i0, min(n, i0 + grain)

    def finish(i0: int, bad: int) -> None:
        with lock:
            finished[i0 // grain] = 1
            if bad >= 0 and (state["bad"] < 0 or bad < state["bad"]):
                state["bad"] = bad

    def report() -> None:  # every chunk boundary up to which all is solved, once, in order
        nonlocal reported
        while reported < chunks and finished[reported]:
            reported += 1
            progress(min(n, reported * grain), n)  # type: ignore[misc]

    def helper() -> None:
        try:
            while (r := take()) is not None:
                finish(r[0], work(r[0], r[1]))
        except BaseException as exc:
            with lock:
                errors.append(exc)

    pool = [threading.Thread(target=helper, name=f"er-dvlp-batch-{j}", daemon=True)
            for j in range(k - 1)]
    for t in pool:
        t.start()
    try:
        while (r := take()) is not None:
            finish(r[0], work(r[0], r[1]))
            if progress is not None and state["bad"] < 0:
                report()
    except BaseException:
        with lock:
            state["bad"] = n if state["bad"] < 0 else state["bad"]  # stop the helpers
        raise
    finally:
        for t in pool:
            t.join()
    if errors:
        raise errors[0]
    if state["bad"] >= 0:
        return int(state["bad"])
    if progress is not None:
        report()  # the chunks the helpers finished last
    return -1
