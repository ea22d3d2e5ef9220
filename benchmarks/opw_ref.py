"""The C reference of solver 17's kernel (benchmarks/opw_ref.c), built and loaded with
ctypes: used by ``bench.py simd`` and tests/test_opw_ref.py. Not part of the SDK."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).resolve().parent / "opw_ref.c"
#: gcc flags of the two builds: the plain loop, and the one written to vectorise
FLAGS = {"plain": ["-O3", "-march=native", "-DOPW_PLAIN"],
         "simd": ["-O3", "-march=native", "-ffast-math"],
         "libmvec": ["-O3", "-march=native", "-ffast-math", "-DOPW_LIBMVEC"]}


def gcc() -> str | None:
    """The gcc on PATH, or None."""
    return shutil.which("gcc")


def build(kind: str, folder: Path | None = None) -> ctypes.CDLL:
    """Compile opw_ref.c for ``kind`` ("plain", "simd": the kernels' atan2 polynomial in
    lanes, or "libmvec": glibc's vector atan2/atan/acos) into a shared library and load
    it (RuntimeError without gcc)."""
    cc = gcc()
    if cc is None:
        raise RuntimeError("no gcc on PATH: the C reference cannot be built")
    folder = Path(folder or tempfile.mkdtemp(prefix="opw_ref_"))
    out = folder / f"opw_{kind}.so"
    obj = folder / f"opw_{kind}.o"
    # compile and link apart: linked with -ffast-math, gcc adds crtfastmath.o, whose
    # constructor sets flush-to-zero and denormals-are-zero for the whole process on
    # loading (the tests after this one, and the kernel timed beside it, then saw FTZ)
    subprocess.run([cc, *FLAGS[kind], "-fPIC", "-c", "-o", str(obj), str(SOURCE)],
                   check=True)
    subprocess.run([cc, "-shared", "-o", str(out), str(obj), "-lm"], check=True)
    lib = ctypes.CDLL(str(out))
    fn = lib.opw_plain if kind == "plain" else lib.opw_simd
    fn.restype = None if kind == "plain" else ctypes.c_int
    fn.argtypes = [ctypes.c_int64] + [ctypes.c_void_p] * 4
    return lib


def solver(lib: ctypes.CDLL, kind: str):
    """A function ``(T, P, q, w) -> None`` of the library's entry point, numpy arrays in
    the kernel's layout (T (n, 4, 4), q (n, 8, 6) float64, w (n, 8) int64, C order)."""
    fn = lib.opw_plain if kind == "plain" else lib.opw_simd

    def call(T: np.ndarray, P: np.ndarray, q: np.ndarray, w: np.ndarray) -> None:
        T = np.ascontiguousarray(T, dtype=float)
        P = np.ascontiguousarray(P, dtype=float)
        r = fn(T.shape[0], T.ctypes.data, P.ctypes.data, q.ctypes.data, w.ctypes.data)
        if r not in (None, 0):
            raise ValueError("opw_simd: this geometry is not the KR 125/2 layout it is "
                             "written for")
    return call
