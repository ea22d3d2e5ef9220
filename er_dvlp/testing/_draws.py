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
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["process_independent_draws"]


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
