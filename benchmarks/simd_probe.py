"""Why 17's kernel is not in SIMD lanes (not a test): ``NUMBA_CACHE_DIR=$(mktemp -d)
python benchmarks/simd_probe.py`` (a fresh cache: numba does not disassemble cached code;
compiles the kernels, ~1 min).

Prints the packed-double (ymm/zmm) and scalar-double instructions in the OPW kernel's
``solve``, and, over 2M random (y, x) pairs in one compiled loop each, the ns a call and
the packed instructions of the kernels' own atan2 (``_kernels/_scalar.atan2``: octant
branches, a ``math.atan2`` fallback) and of the same polynomial written branch-free
(selects only, ``fastmath``), which LLVM does put in lanes. docs/performance.md, "17
against the SIMD limit", records the figures.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import numba
import numpy as np
from opw_lanes import _atan2 as lane_atan2  # this folder is on sys.path

import er_dvlp as er
from er_dvlp._kernels import _scalar
from er_dvlp.solvers import opw

PACKED = re.compile(r"\s(v\w+pd)\s.*%[yz]mm")
SCALAR = re.compile(r"\sv\w+sd\s")


def counts(asm: str) -> tuple[int, int]:
    """(packed-double ymm/zmm, scalar-double) instructions in an assembly listing."""
    lines = asm.splitlines()
    return sum(1 for x in lines if PACKED.search(x)), sum(1 for x in lines if SCALAR.search(x))


@numba.njit(error_model="numpy")
def loop_kernel_atan2(y, x, out):
    for i in range(y.shape[0]):
        out[i] = _scalar.atan2(y[i], x[i])


@numba.njit(fastmath=True, error_model="numpy")
def loop_lanes_atan2(y, x, out):
    for i in range(y.shape[0]):
        out[i] = lane_atan2(y[i], x[i])  # opw_lanes' branch-free atan2, inlined


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    h = er.Host(root / "tutorial" / "robots" / "kr125_universal.toml", entry_points=False)
    K, _ = opw.kernel_of(h.robot)
    asm = K.solve.inspect_asm(K.solve.signatures[0])
    if len(asm.splitlines()) < 10:
        raise SystemExit("the kernel came from the cache: run with NUMBA_CACHE_DIR=$(mktemp -d)")
    p, s = counts(asm)
    print(f"OPW kernel solve: {p} packed-double ymm/zmm, {s} scalar-double instructions")
    n = 2_000_000
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=n), rng.normal(size=n)
    out = np.empty(n)
    for f in (loop_kernel_atan2, loop_lanes_atan2):
        f(y, x, out)
        ts = []
        for _ in range(5):
            t = time.perf_counter()
            f(y, x, out)
            ts.append(time.perf_counter() - t)
        p, s = counts(f.inspect_asm(f.signatures[0]))
        load = os.getloadavg()[0]
        print(f"{f.__name__}: {sorted(ts)[2] / n * 1e9:.2f} ns a call, {p} packed / {s} "
              f"scalar-double instructions (load {load:.2f})")
    loop_lanes_atan2(y, x, out)
    print(f"branch-free atan2 against numpy: {np.abs(out - np.arctan2(y, x)).max():.1e} rad")


if __name__ == "__main__":
    main()
