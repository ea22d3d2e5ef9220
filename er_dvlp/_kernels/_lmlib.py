"""The numerical kernel's small tools (private to :mod:`.numerical`): the restart points'
random stream (splitmix64, the same for every target of one seed, so a batch gives the
answers of one target at a time) and a Cholesky solve of the Levenberg-Marquardt step."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["_cholesky_solve", "_seed_state", "_uniform"]

#: Called only from compiled code (as in :mod:`.numerical`): no Python wrapper compiled.
_inner = nb.njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)

_GOLD = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)


@_inner
def _mix(z):
    """splitmix64's finaliser (uint64 in, uint64 out)."""
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@_inner
def _seed_state(seed, st):
    """st[0] <- the start of the restart stream of ``seed`` (the same for every target)."""
    st[0] = _mix(np.uint64(seed) + _GOLD)


@_inner
def _uniform(st):
    """The next uniform double in [0, 1) of the stream st."""
    st[0] = st[0] + _GOLD
    return float(_mix(st[0]) >> _S11) * (1.0 / 9007199254740992.0)


@_inner
def _cholesky_solve(H, g, x):
    """x <- H^-1 g for symmetric positive definite H (overwritten by its factor).
    False if H is not positive definite (numerically)."""
    n = H.shape[0]
    for j in range(n):
        d = H[j, j]
        for k in range(j):
            d -= H[j, k] * H[j, k]
        if not d > 0.0:
            return False
        d = math.sqrt(d)
        H[j, j] = d
        for i in range(j + 1, n):
            s = H[i, j]
            for k in range(j):
                s -= H[i, k] * H[j, k]
            H[i, j] = s / d
    for i in range(n):
        s = g[i]
        for k in range(i):
            s -= H[i, k] * x[k]
        x[i] = s / H[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= H[k, i] * x[k]
        x[i] = s / H[i, i]
    return True
