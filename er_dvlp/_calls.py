"""How the host calls a solver: one target or a batch in blocks, the answers checked
(private to :mod:`er_dvlp.host`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ._answers import (
    CODE_MAX,
    CODE_MIN,
    buffer_codes,
    check_arrays,
    check_batch,
    from_pairs,
    plugin_failed,
)
from ._kernels import _parallel as parallel
from ._kernels import load
from ._results import InverseResult
from ._targets import BLOCK, TARGET_TOL, check_block
from .context import _ACTIVE, KinContext
from .errors import FrameError
from .plugins import KinematicsEntry
from .warnings import WARN_CNFG

if TYPE_CHECKING:
    from ._hostlike import HostLike

__all__ = ["Selection", "call_batch", "call_one"]

Array = NDArray[np.float64]
Progress = Callable[[int, int], object]
_CNFG = int(WARN_CNFG)
_BAD_ONE = None


def _bad_one() -> Any:
    global _BAD_ONE
    _BAD_ONE = load("host").bad_one
    return _BAD_ONE


class Selection:
    """One (number, sub_id) of a host, resolved once: the entry, what the call asks for,
    and the reusable KinContexts (a pool: a host used from two threads, or re-entered
    from a plugin, takes a second one)."""

    __slots__ = ("configs", "direct", "e", "labels", "note", "pool", "q0", "sub_id",
                 "via_batch", "w0", "whole")

    def __init__(self, e: KinematicsEntry, configs: int, sub_id: int, note: str | None,
                 dofs: int) -> None:
        self.e, self.configs, self.sub_id, self.note = e, configs, sub_id, note
        self.labels = e.labels[:configs]
        self.via_batch = e.builtin and e.inverse_batch is not None
        self.whole = configs == e.configs  # the call takes every configuration
        self.pool: list[KinContext] = []
        self.q0 = np.full((configs, dofs), np.nan)  # what inq_q(k) holds before the call
        self.w0 = np.full(configs, float(_CNFG))  # float64: see KinContext
        #: ``(K, P)`` of a built-in with a kernel (``inverse_batch.kernel_of``), resolved
        #: by the host for its robot: then the host calls the kernel itself.
        self.direct: tuple[Any, Array] | None = None


def context(host: HostLike, sel: Selection) -> KinContext:
    """A KinContext for one call (or one block), its buffers as before a call."""
    ctx = sel.pool.pop() if sel.pool else KinContext(
        host.robot, host._q, sel.configs, sel.sub_id, sel.e.slot)
    ctx.q = sel.q0.copy()
    ctx.warnings = sel.w0.copy()
    ctx.messages = []
    ctx.q_solut = host._qv
    return ctx


def call_one(host: HostLike, sel: Selection, T: Array) -> InverseResult:
    """One checked target ``T (1, 4, 4)`` through the selection's solver."""
    if sel.direct is not None:  # a built-in kernel: no context, no plugin to guard
        K, P = sel.direct
        q3 = np.empty((1, K.CONFIGS, K.DOFS))
        w2 = np.empty((1, K.CONFIGS), dtype=np.int64)
        K.solve(T, P, q3, w2)
        if sel.whole:
            q, w = q3[0], w2[0]
        else:
            q, w = q3[0, :sel.configs], w2[0, :sel.configs]
        return InverseResult(q, w, (sel.note,) if sel.note else (), sel.e.slot, sel.sub_id,
                             sel.e.name, sel.labels)
    e, configs = sel.e, sel.configs
    ctx = sel.pool.pop() if sel.pool else KinContext(
        host.robot, host._q, configs, sel.sub_id, e.slot)
    ctx.q_solut = host._qv
    token = _ACTIVE.set(ctx)
    try:
        if sel.via_batch:
            ans = e.inverse_batch(T)
        else:
            ctx.q = sel.q0.copy()
            ctx.warnings = sel.w0.copy()
            T.setflags(write=False)  # the plugin's own copy, read-only
            ans = e.inverse(T[0])
    except (Exception, KeyboardInterrupt, SystemExit) as exc:
        plugin_failed(e, "inverse", exc)
    finally:
        _ACTIVE.reset(token)
    if sel.via_batch:
        q3, w2 = ans  # the host's own solvers answer in shape
        q, w = (q3[0], w2[0]) if sel.whole else (q3[0, :configs], w2[0, :configs])
    else:
        if ans is None:
            q, w = ctx.q, buffer_codes(e, ctx.warnings)
        else:
            q, w = from_pairs(e, ans, configs, host._dofs, ctx.q)
        if (_BAD_ONE or _bad_one())(q, w, CODE_MIN, CODE_MAX) >= 0:
            check_arrays(e, q[None], w[None], "inverse")
    if ctx.messages:
        msgs = tuple(ctx.messages)
        ctx.messages = []
    else:
        msgs = ()
    sel.pool.append(ctx)
    if sel.note:
        msgs = (sel.note, *msgs)
    return InverseResult(q, w, msgs, e.slot, sel.sub_id, e.name, sel.labels)


def call_batch(host: HostLike, sel: Selection, A: Array, progress: Progress | None
               ) -> InverseResult:
    """A batch ``A (N, 4, 4)``: through a built-in kernel checked and solved in one pass
    on the batch threads (:func:`_direct_batch`); through a plugin checked whole first,
    then solved in blocks."""
    e, configs, sid, note, labels = sel.e, sel.configs, sel.sub_id, sel.note, sel.labels
    n, dofs = A.shape[0], host._dofs
    if sel.direct is not None:  # a built-in kernel: checked and solved in one pass
        q, w = _direct_batch(sel, A, progress)
        return InverseResult(q, w, (note,) if note else (), e.slot, sid, e.name, labels)
    for s in range(0, n, BLOCK):  # every target is checked before any plugin runs
        check_block(A[s:s + BLOCK], start=s)
    q = np.empty((n, configs, dofs))
    w = np.empty((n, configs), dtype=np.int64)
    msgs: list[str] = [note] if note else []
    for s in range(0, n, BLOCK):
        blk = check_block(A[s:s + BLOCK], start=s)
        m = blk.shape[0]
        ctx = context(host, sel)
        token = _ACTIVE.set(ctx)
        try:
            if e.inverse_batch is not None:
                if not e.builtin:
                    blk.flags.writeable = False  # a read-only copy of the caller's
                try:
                    ans = e.inverse_batch(blk)
                except (Exception, KeyboardInterrupt, SystemExit) as exc:
                    plugin_failed(e, "inverse_batch", exc)
                q[s:s + m], w[s:s + m] = check_batch(e, ans, m, configs, dofs, s)
            else:
                _per_target(host, e, ctx, blk, q[s:s + m], w[s:s + m])
                check_arrays(e, q[s:s + m], w[s:s + m], "inverse", s)
        finally:
            _ACTIVE.reset(token)
        msgs += ctx.messages
        ctx.messages = []  # a context goes back to the pool empty
        sel.pool.append(ctx)
        if progress is not None:
            progress(s + m, n)
    return InverseResult(q, w, tuple(msgs), e.slot, sid, e.name, labels)


def _direct_batch(sel: Selection, A: Array, progress: Progress | None
                  ) -> tuple[Array, NDArray[np.int64]]:
    """A built-in kernel's batch: each batch thread checks and solves its own chunks of
    ``A`` (``K.check_solve``, one parallel region for the batch: ``_kernels._parallel``).
    A refused target raises FrameError naming the batch's first one, as the check of
    :func:`call_batch` does; the answers are bit for bit those of one thread."""
    K, P = sel.direct  # type: ignore[misc]
    n = A.shape[0]
    q = np.empty((n, K.CONFIGS, K.DOFS))
    w = np.empty((n, K.CONFIGS), dtype=np.int64)
    check_solve = K.check_solve
    bad = parallel.run(n, lambda i0, i1: check_solve(A, TARGET_TOL, P, q, w, i0, i1),
                       BLOCK, progress)
    if bad >= 0:
        check_block(A[bad:bad + 1], start=bad)  # raises, saying what is wrong
        raise FrameError(f"target bTt: not a proper frame (target {bad} of the batch)"
                         )  # pragma: no cover - the same checks
    if sel.whole:
        return q, w
    return np.ascontiguousarray(q[:, :sel.configs]), np.ascontiguousarray(w[:, :sel.configs])


def _per_target(host: HostLike, e: KinematicsEntry, ctx: KinContext, blk: Array, q: Array,
                w: NDArray[np.int64]) -> None:
    """A user plugin solves one target per call: call it for each row of ``blk``."""
    blk.flags.writeable = False
    configs, dofs, nan = ctx.configs, host._dofs, np.nan
    cq, cw, inverse = ctx.q, ctx.warnings, e.inverse
    for i in range(blk.shape[0]):
        if i:
            cq.fill(nan)
            cw.fill(_CNFG)
        try:
            ans = inverse(blk[i])
        except (Exception, KeyboardInterrupt, SystemExit) as exc:
            plugin_failed(e, "inverse", exc)
        if ans is None:
            q[i] = cq
            w[i] = buffer_codes(e, cw, i)
        else:
            from_pairs(e, ans, configs, dofs, q[i], w[i])

