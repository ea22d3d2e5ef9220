"""Maps as zarr folders (``map.zarr``), only where zarr is installed: the same arrays as
the ``.npz`` and the same JSON ``meta`` (as the group attribute ``meta``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._grid import ReachError

__all__ = ["load_zarr", "save_zarr"]


def _zarr() -> Any:
    try:
        import zarr
    except ImportError as exc:
        raise ReachError("a .zarr map needs zarr (pip install zarr); or save to .npz") from exc
    return zarr


def save_zarr(path: Path, arrays: dict[str, NDArray[Any]], meta: str) -> None:
    g = _zarr().open_group(str(path), mode="w")
    for k, v in arrays.items():
        if hasattr(g, "create_array"):  # zarr 3
            g.create_array(k, data=v)
        else:  # zarr 2
            g.array(k, v)
    g.attrs["meta"] = meta


def load_zarr(path: Path) -> tuple[dict[str, NDArray[Any]], str]:
    g = _zarr().open_group(str(path), mode="r")
    arrays = {k: np.asarray(g[k][...]) for k in g.array_keys()}
    return arrays, str(g.attrs["meta"])
