"""What a map says in a few lines: reachable volume and the best region of the box.

The best region is the largest cube of voxels that all reach at least ``min_fraction`` of
the orientations (default: every orientation if some voxel does, else the best fraction
any voxel reaches); among cubes of that size, the one whose voxels reach most on average,
and of those the one nearest the middle of the region that reaches ``min_fraction``.
Found with a summed-volume table and a binary search over the cube side: numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._result import ReachMap

__all__ = ["Summary", "summary"]


@dataclass(frozen=True)
class Summary:
    """``voxels``/``reached``/``full``: voxel counts (all, some orientation reached, all
    reached); volumes in mm^3; ``best_fraction``: the highest fraction of any voxel;
    ``cube_side_mm``/``cube_centre_mm``: the best region (side 0 and centre None if no
    voxel reaches anything), ``cube_min_fraction``: what every voxel in it reaches at
    least, ``cube_mean_fraction``: their mean."""

    voxels: int
    reached: int
    full: int
    reached_volume_mm3: float
    full_volume_mm3: float
    best_fraction: float
    cube_side_mm: float
    cube_centre_mm: tuple[float, float, float] | None
    cube_min_fraction: float
    cube_mean_fraction: float

    def lines(self) -> list[str]:
        """The summary as text lines (volumes in m^3, or mm^3 when below a litre)."""
        out = [f"voxels: {self.voxels}, reached in some orientation: {self.reached} "
               f"({_vol(self.reached_volume_mm3)}), in every orientation: {self.full} "
               f"({_vol(self.full_volume_mm3)})",
               f"best fraction of orientations reached: {self.best_fraction:.3f}"]
        if self.cube_centre_mm is None:
            out.append("best cell region: none (no voxel reaches any orientation)")
        else:
            c = self.cube_centre_mm
            out.append(f"best cell region: cube of {self.cube_side_mm:g} mm centred at "
                       f"({c[0]:g}, {c[1]:g}, {c[2]:g}) mm, every voxel >= "
                       f"{self.cube_min_fraction:.3f} of the orientations (mean "
                       f"{self.cube_mean_fraction:.3f})")
        return out


def _vol(mm3: float) -> str:
    return f"{mm3 / 1e9:.4g} m^3" if mm3 >= 1e6 else f"{mm3:.4g} mm^3"


def _box_sums(S: NDArray[np.float64], s: int) -> NDArray[np.float64]:
    """Sums over every s x s x s window from the zero-padded summed-volume table ``S``."""
    a, b = slice(s, None), slice(None, -s)
    return (S[a, a, a] - S[b, a, a] - S[a, b, a] - S[a, a, b]
            + S[b, b, a] + S[b, a, b] + S[a, b, b] - S[b, b, b])


def _table(v: NDArray[np.float64]) -> NDArray[np.float64]:
    S = np.zeros(tuple(n + 1 for n in v.shape))
    S[1:, 1:, 1:] = v.cumsum(0).cumsum(1).cumsum(2)
    return S


def summary(m: ReachMap, min_fraction: float | None = None) -> Summary:
    """Volumes and the best region of ``m`` (see the module doc)."""
    f = m.fraction
    best = float(f.max()) if f.size else 0.0
    reached, full = int(np.count_nonzero(f > 0)), int(np.count_nonzero(f >= 1.0))
    vox = m.step ** 3
    thr = (1.0 if best >= 1.0 else best) if min_fraction is None else float(min_fraction)
    inside = (f >= thr) & (f > 0)
    side, centre, mean = 0, None, 0.0
    if inside.any():
        B = _table(inside.astype(np.float64))
        F = _table(f)
        lo, hi = 1, min(f.shape)  # a cube of side lo exists; find the largest
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if (_box_sums(B, mid) >= mid ** 3 - 0.5).any():
                lo = mid
            else:
                hi = mid - 1
        side = lo
        full_win = _box_sums(B, side) >= side ** 3 - 0.5
        score = np.where(full_win, _box_sums(F, side), -1.0)
        top = np.argwhere(score >= score.max() - 1e-9 * side ** 3)  # corners of the best
        centres = np.stack([a[top[:, n]] for n, a in enumerate((m.x, m.y, m.z))], axis=1)
        centres += 0.5 * (side - 1) * m.step
        mid = np.stack([a[ix] for a, ix in zip((m.x, m.y, m.z), np.nonzero(inside),
                                              strict=True)], axis=1).mean(axis=0)
        pick = int(np.argmin(np.linalg.norm(centres - mid, axis=1)))  # nearest the middle
        mean = float(score[tuple(top[pick])]) / side ** 3
        centre = tuple(float(c) for c in centres[pick])
    return Summary(voxels=int(f.size), reached=reached, full=full,
                   reached_volume_mm3=reached * vox, full_volume_mm3=full * vox,
                   best_fraction=best, cube_side_mm=side * m.step,
                   cube_centre_mm=centre,  # type: ignore[arg-type]
                   cube_min_fraction=thr if centre is not None else 0.0,
                   cube_mean_fraction=mean)
