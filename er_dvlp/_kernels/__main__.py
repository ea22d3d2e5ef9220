"""``python -m er_dvlp._kernels``: compile every kernel once (or load it from numba's
cache), e.g. right after an install and before the tests."""

from __future__ import annotations

import time

from . import warm

t0 = time.perf_counter()
done = warm()
print(f"er-dvlp: kernels ready ({', '.join(done)}) in {time.perf_counter() - t0:.1f} s")
