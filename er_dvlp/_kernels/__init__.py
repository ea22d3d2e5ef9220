"""Compiled kernels (numba), one module per subject, imported lazily.

Every kernel module in this package compiles its functions with
``numba.njit(<explicit signature>, cache=True)`` at import time, so a fresh install
compiles each kernel once and later processes load machine code from the cache. Import a
kernel module only through :func:`load`, from inside the function that needs it: then
``import er_dvlp`` and the commands that solve nothing never import numba, and the first
process that compiles says so on standard error ("compiling kernels, once").

Batches run on threads through :mod:`._parallel`: one parallel region per batch, the
kernels' GIL-free range functions on chunks taken dynamically by each thread; the count
follows numba's settings (``NUMBA_NUM_THREADS``, ``numba.set_num_threads``) and the
cores the process may use (``os.sched_getaffinity``). No kernel uses ``prange``.
"""

from __future__ import annotations

import importlib
import os
import sys
import threading
import time
from pathlib import Path
from types import ModuleType

__all__ = ["DEPENDS", "load", "names", "warm"]

_HERE = Path(__file__).resolve().parent
_loaded: dict[str, ModuleType] = {}  # modules whose import ran to its end
_LOCK = threading.RLock()  # re-entrant: a kernel module may load another at import

#: Kernel modules compiled together with functions of other modules of this package.
#: numba checks a cached function only against its own source file, so :func:`load`
#: drops a module's cache when one of these files is newer than it.
DEPENDS: dict[str, tuple[str, ...]] = {"opw": ("_scalar", "host"), "scara": ("_scalar", "host"),
                                       "numerical": ("chain", "_lmlib"), "jacobian": ("chain",),
                                       "helpers": ("host",), "ur": ("_scalar", "host")}


def _cache_roots() -> list[Path]:
    """Where numba may keep this package's cache besides next to the source:
    ``NUMBA_CACHE_DIR``, or its per-user cache folder (when the package folder is not
    writable, e.g. a system-wide install)."""
    roots = []
    extra = os.environ.get("NUMBA_CACHE_DIR")
    if extra:
        roots.append(Path(extra))
    xdg = os.environ.get("XDG_CACHE_HOME")
    roots.append(Path(xdg) / "numba" if xdg else Path.home() / ".cache" / "numba")
    roots.append(Path.home() / "Library" / "Caches" / "numba")  # macOS
    if os.environ.get("LOCALAPPDATA"):
        roots.append(Path(os.environ["LOCALAPPDATA"]) / "numba" / "numba" / "Cache")
    return [r for r in roots if r.is_dir()]


def _cache_files(name: str) -> list[Path]:
    """numba's cache files of kernel module ``name``: next to the source (where numba
    writes them when the package folder is writable), else under a cache root in a
    folder named after this package's folder."""
    files = list((_HERE / "__pycache__").glob(f"{name}.*.nb[ic]"))
    for root in _cache_roots():
        files += root.glob(f"{_HERE.name}*/{name}.*.nb[ic]")
    return files


def _cached(name: str) -> bool:
    """True if numba's cache index of kernel module ``name`` is there and not older than
    the files it depends on (a stale one is removed)."""
    files = _cache_files(name)
    index = [p for p in files if p.suffix == ".nbi"]
    if not index:
        return False
    deps = DEPENDS.get(name, ())
    if deps:
        newest = max((_HERE / f"{d}.py").stat().st_mtime for d in deps)
        if min(p.stat().st_mtime for p in index) < newest:
            for p in files:
                p.unlink(missing_ok=True)
            return False
    return True


def load(name: str) -> ModuleType:
    """The kernel module ``er_dvlp._kernels.<name>``, compiled (or loaded from the
    cache) on first use in this process.

    Thread-safe: the first loads are serialised by one lock, and a module is handed out
    only after its import ran to its end (a module another thread is still importing
    sits in ``sys.modules`` half-initialised; it is never taken from there)."""
    mod = _loaded.get(name)
    if mod is not None:
        return mod
    with _LOCK:
        mod = _loaded.get(name)
        if mod is not None:
            return mod
        full = f"{__name__}.{name}"
        quiet = full in sys.modules or _cached(name)
        t0 = time.perf_counter()
        if not quiet:
            sys.stderr.write(f"er-dvlp: compiling kernels, once ({name}) ...\n")
            sys.stderr.flush()
        mod = importlib.import_module(full)  # waits for an import under way elsewhere
        if not quiet:
            sys.stderr.write(f"er-dvlp: kernels {name} compiled in "
                             f"{time.perf_counter() - t0:.1f} s (cached for next time)\n")
        _loaded[name] = mod
    return mod


def names() -> list[str]:
    """The kernel modules of this package (every ``*.py`` not starting with ``_``)."""
    return sorted(p.stem for p in _HERE.glob("*.py") if not p.stem.startswith("_"))


def warm() -> list[str]:
    """Compile (or load from the cache) every kernel module: what ``python -m
    er_dvlp._kernels`` does after an install, so that no later command waits for it."""
    for name in names():
        load(name)
    return names()
