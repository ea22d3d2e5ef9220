"""The frame before each motion and the geometric Jacobian of the chain form (numba).

:func:`frames_jacobian` runs the chain of ``_kernels/chain.py`` (same packed robot
array, same helpers, see there) and keeps, on request, the frame before each motion and
the geometric Jacobian of the TIP. Its own module so that the commands that only need
TIP frames (``ik``: chain.forward) do not compile it. numba's cache does not see edits of
chain.py; the loader (``er_dvlp._kernels.DEPENDS``) drops this module's cache when
chain.py is newer.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import types

from .chain import _motion, _put, _start, _step, _to_jacobian

__all__ = ["frames_jacobian"]

_RO2 = types.Array(types.float64, 2, "C", readonly=True)
_F3 = types.Array(types.float64, 3, "C")
_F4 = types.Array(types.float64, 4, "C")


@nb.njit(types.Tuple((_F3, _F4, _F3))(_RO2, _RO2, types.boolean, types.boolean), cache=True)
def frames_jacobian(chain, q, frames, jacobian):
    """TIP frames ``(N, 4, 4)``; if ``frames``, the frame before each motion ``(N, dofs,
    4, 4)`` (else ``(0, dofs, 4, 4)``); if ``jacobian``, the geometric Jacobian ``(N, 6,
    dofs)`` (else ``(0, 6, dofs)``). All-NaN for a vector that is not finite."""
    N = q.shape[0]
    n = chain.shape[0] - 1
    tip = np.empty((N, 4, 4))
    before = np.empty((N if frames else 0, n, 4, 4))
    J = np.empty((N if jacobian else 0, 6, n))
    F = np.empty((3, 4))
    Jk = np.empty((6, n))
    for k in range(N):
        qk = q[k]
        _start(chain, F)
        ok = True
        for i in range(n):
            qi = qk[i]
            if not math.isfinite(qi):
                ok = False
                break
            if frames:
                _put(F, before[k, i])
            ax = int(chain[1 + i, 12])
            for r in range(3):
                Jk[r, i] = F[r, ax]
                Jk[3 + r, i] = F[r, 3]
            _step(chain, i, _motion(chain, i, qi), F)
        if not ok:
            tip[k, :, :] = np.nan
            if frames:
                before[k, :, :, :] = np.nan
            if jacobian:
                J[k, :, :] = np.nan
            continue
        _put(F, tip[k])
        if jacobian:
            _to_jacobian(chain, F, Jk)
            for r in range(6):  # element by element: a slice copy compiles a shape check
                for i in range(n):
                    J[k, r, i] = Jk[r, i]
    return tip, before, J
