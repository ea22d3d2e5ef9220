"""The kit's Hypothesis search, made independent of the process it runs in.

Hypothesis now and then draws a constant it found in the source of the "local" modules
imported so far (every module outside site-packages and the standard library: an
editable install of er_dvlp, the user's script, a plugin file, a test suite's helpers).
Which modules are imported differs between ``er-dvlp check``, a script calling
``check_kinematics`` and a test suite, and grows as a process runs, so the same seed drew
other examples, and a verdict depended on what ran before it in the process. While the
kit searches, that pool is empty: the examples of a seed are a function of the seed, the
robot, the slot and the budget alone. Hypothesis' own fixed constants (0, 1, inf, ...)
are still drawn.

A larger budget runs the smaller one's examples first. Hypothesis shapes its first
examples by ``max_examples`` (a tenth of it, at most 50, are kept small), so a run of
1000 examples drew other ones than a run of 100 and could miss what the smaller run
found. The kit's search therefore runs in stages of :data:`STAGE` examples, each a
Hypothesis run with ``max_examples=STAGE`` and a seed of its own (:func:`stage_seed`;
stage 0 the run's seed), and ends the last one itself, with :class:`BudgetSpent`, once
the budget's examples have applied and none failed: the first N examples of a run of
M > N are the run of N, so a larger budget finds every failure a smaller one finds (at
the same example, the same counterexample), and the default budget is one stage.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["STAGE", "BudgetSpent", "process_independent_draws", "stage_seed"]

#: examples per stage of a search (the default budget: one stage)
STAGE = 100


def stage_seed(seed: int, stage: int) -> int:
    """The Hypothesis seed of stage ``stage`` of a search with seed ``seed``: the seed
    itself for stage 0, then seeds no run's stage 0 has (above 2**32)."""
    return seed if stage == 0 else seed + stage * 2**32


class BudgetSpent(BaseException):
    """Raised from inside a search's test function once its budget of examples applied
    without a failure: it ends the Hypothesis run there. A BaseException, so that
    Hypothesis does not take it for a failure of the example."""


@contextlib.contextmanager
def process_independent_draws() -> Iterator[None]:
    """While inside, Hypothesis draws no constants from the modules imported so far (its
    "local constants"); its cache of the constants each draw may use is cleared on entry
    and on exit, so that neither side sees the other's. A no-op where Hypothesis has no
    such pool (versions before 6.131)."""
    try:
        from hypothesis.internal.conjecture import providers
        from hypothesis.internal.constants_ast import Constants
    except ImportError:  # pragma: no cover  (a Hypothesis without local constants)
        yield
        return
    get = getattr(providers, "_get_local_constants", None)
    cache = getattr(providers, "CONSTANTS_CACHE", None)
    if get is None or cache is None:  # pragma: no cover
        yield
        return
    empty = Constants()
    providers._get_local_constants = lambda: empty
    cache.cache.clear()
    try:
        yield
    finally:
        providers._get_local_constants = get
        cache.cache.clear()
