"""Print the coefficients of the solver kernels' atan (er_dvlp/_kernels/_scalar.py).

atan(u) = u + u s g(s) with s = u^2 on |u| <= tan(pi/8), g fitted on s in [0, 0.175]
(a margin over tan(pi/8)^2 = 0.1716) by Chebyshev interpolation in numpy's long double
(64-bit mantissa on x86), converted to powers of s there, rounded to double once. Prints
the coefficients, lowest power first, and the largest relative error of the polynomial
on a fine grid. Run: ``python scripts/atan_coefficients.py [degree]`` (default 10).
"""

from __future__ import annotations

import sys
from math import comb

import numpy as np

L = np.longdouble
S = L("0.175")
PI = L("3.14159265358979323846264338327950288")


def g(s: np.ndarray) -> np.ndarray:
    """(atan(sqrt s) / sqrt s - 1) / s, its series near 0 (extended precision)."""
    u = np.sqrt(s)
    with np.errstate(all="ignore"):
        direct = (np.arctan(u) / u - L(1)) / s
    series = sum(L((-1) ** (k + 1)) / L(2 * k + 3) * s**k for k in range(8))
    return np.where(s < L("1e-4"), series, direct)


def coefficients(degree: int) -> np.ndarray:
    n = degree + 1
    k = np.arange(n, dtype=L)
    x = np.cos(PI * (k + L(0.5)) / n)  # Chebyshev points of the first kind
    f = g(S * (x + 1) / 2)
    c = np.array([(L(2) / n) * np.sum(f * np.cos(PI * j * (k + L(0.5)) / n))
                  for j in range(n)], dtype=L)
    c[0] /= 2
    # sum c_j T_j(x) as powers of x, then of s (x = 2 s / S - 1)
    t_prev, t_cur = np.zeros(n, dtype=L), np.zeros(n, dtype=L)
    t_prev[0] = 1
    if n > 1:
        t_cur[1] = 1
    px = c[0] * t_prev + (c[1] * t_cur if n > 1 else 0)
    for j in range(2, n):
        t_next = np.zeros(n, dtype=L)
        t_next[1:] += 2 * t_cur[:-1]
        t_next -= t_prev
        px = px + c[j] * t_next
        t_prev, t_cur = t_cur, t_next
    a = L(2) / S
    ps = np.zeros(n, dtype=L)
    for m in range(n):
        for i in range(m + 1):
            ps[i] += px[m] * L(comb(m, i)) * a**i * L(-1) ** (m - i)
    return ps.astype(np.float64)


def main() -> None:
    degree = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    coef = coefficients(degree)
    u = np.linspace(0.0, float(np.sqrt(S)), 200_001)
    s = u * u
    poly = np.zeros_like(s)
    for c in coef[::-1]:
        poly = poly * s + c
    approx = u + u * (s * poly)
    ref = np.arctan(u.astype(L))
    err = np.abs((approx.astype(L) - ref) / np.where(ref == 0, 1, ref))
    print(", ".join(repr(float(c)) for c in coef))
    print(f"largest relative error {float(err.max()):.3g}")


if __name__ == "__main__":
    main()
