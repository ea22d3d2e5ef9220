"""Reachability maps: where a robot reaches, in which orientations and configurations.

A map is computed over a box of TCP positions (a :class:`Grid`, step in mm) times a set
of orientations (:func:`cone`, :func:`uniform`, :func:`fixed`, :func:`parse_orientations`)
with one solver slot; :func:`compute_map` runs it locally or, given a
``dask.distributed.Client``, on a cluster (same result bit for bit). The
:class:`ReachMap` saves to ``.npz`` (``.zarr`` where zarr is installed) and
:func:`load_map` reads it back exactly; :func:`save_slice` draws a slice and
:func:`summary` says how much of the box is reached and where the best region lies.
Units: mm and radians in the API (degrees only in orientation specs and on the CLI).
"""

from __future__ import annotations

from ._compute import compute_map
from ._dask import local_cluster
from ._grid import MAX_VOXELS, Grid, ReachError
from ._orient import OrientationSet, cone, fixed, parse_orientations, uniform
from ._picture import save_slice
from ._result import CODE_LABELS, LAYERS, ReachMap, load_map
from ._summary import Summary, summary

__all__ = [
    "CODE_LABELS",
    "LAYERS",
    "MAX_VOXELS",
    "Grid",
    "OrientationSet",
    "ReachError",
    "ReachMap",
    "Summary",
    "compute_map",
    "cone",
    "fixed",
    "load_map",
    "local_cluster",
    "parse_orientations",
    "save_slice",
    "summary",
    "uniform",
]
