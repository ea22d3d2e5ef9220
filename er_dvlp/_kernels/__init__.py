"""Compiled kernels (numba), one module per subject, imported lazily.

Every kernel module in this package compiles its functions with
``numba.njit(<explicit signature>, cache=True)`` at import time, so a fresh install
compiles each kernel once and later processes load machine code from the cache. Import a
kernel module only through :func:`load`, from inside the function that needs it: then
``import er_dvlp`` and the commands that solve nothing never import numba, and the first
process that compiles says so on standard error ("compiling kernels, once").

Threads follow numba's settings (``NUMBA_NUM_THREADS``); a kernel uses ``prange`` only
where that was measured to pay for its compile time.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path
from types import ModuleType

__all__ = ["load"]

_HERE = Path(__file__).resolve().parent
_loaded: dict[str, ModuleType] = {}


def _cached(name: str) -> bool:
    """True if numba's cache index of kernel module ``name`` is there (next to the
    source, as numba writes it when the package folder is writable)."""
    return any((_HERE / "__pycache__").glob(f"{name}.*.nbi"))


def load(name: str) -> ModuleType:
    """The kernel module ``er_dvlp._kernels.<name>``, compiled (or loaded from the
    cache) on first use in this process."""
    mod = _loaded.get(name)
    if mod is not None:
        return mod
    full = f"{__name__}.{name}"
    if full in sys.modules:
        mod = sys.modules[full]
    else:
        quiet = _cached(name)
        t0 = time.perf_counter()
        if not quiet:
            sys.stderr.write(f"er-dvlp: compiling kernels, once ({name}) ...\n")
            sys.stderr.flush()
        mod = importlib.import_module(full)
        if not quiet:
            sys.stderr.write(f"er-dvlp: kernels {name} compiled in "
                             f"{time.perf_counter() - t0:.1f} s (cached for next time)\n")
    _loaded[name] = mod
    return mod
