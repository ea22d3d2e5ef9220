"""A URDF's meshes: where a mesh reference points (``package://``, ``file://``, relative
to the URDF's own folder, never the current one) and the STL visuals of the chain's links
as bodies (m scaled to mm). Private to :mod:`er_dvlp.formats.urdf`."""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._parts import Body, align
from ..errors import RobotFileWarning
from ..robot import Robot

__all__ = ["bodies_of", "resolve_mesh"]

Array = NDArray[np.float64]


def resolve_mesh(filename: str, urdf_dir: Path,
                 package_dirs: Mapping[str, str | Path] | None = None) -> Path | None:
    """The file a URDF mesh reference names, looked up from the URDF's own folder (never
    the current folder); None where no candidate exists.

    - ``package://PKG/rest``: ``package_dirs[PKG]/rest`` where given; else the nearest
      folder named PKG among the URDF's folder and its parents (the ROS layout
      ``PKG/urdf/robot.urdf`` with ``PKG/meshes/...``), or ``A/PKG/rest`` below one of
      them; else each entry of ``ROS_PACKAGE_PATH``; else ``rest`` beside the URDF.
    - ``file:///abs/path``: that path; a relative path: relative to the URDF's folder.
    """
    urdf_dir = urdf_dir.resolve()
    cands: list[Path] = []
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://"):].partition("/")
        if package_dirs and pkg in package_dirs:
            cands.append(Path(package_dirs[pkg]) / rest)
        else:
            for up in (urdf_dir, *urdf_dir.parents):
                if up.name == pkg:
                    cands.append(up / rest)
                cands.append(up / pkg / rest)
            for entry in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep):
                if entry:
                    cands.append(Path(entry) / pkg / rest)
            cands.append(urdf_dir / rest)
    elif filename.startswith("file://"):
        cands.append(Path(filename[len("file://"):]))
    else:
        cands.append(urdf_dir / filename)
    return next((c for c in cands if c.is_file()), None)


def bodies_of(p: Path, model: Any, robot: Robot, placed: list[tuple[str, int, Array]],
            base_link: str, package_dirs: Mapping[str, str | Path] | None
            ) -> tuple[Any, ...]:
    """STL visuals of the links on the chain as bodies (scaled to mm); a link whose
    visuals are no STL files shows its STL collision meshes instead."""

    links = {lk.name: lk for lk in model.links}
    # frame after joint k relative to link k's own frame: inv(origin_{k+1} @ A_{k+1}) or
    # inv(tip) for the last; the foot (k = 0) sits at the base frame (identity here)
    n = robot.dofs
    after = [np.eye(4)]
    for k in range(1, n + 1):
        j = robot.joints[k - 1]
        assert j.unit is not None and j.post is not None
        after.append(np.linalg.inv(align(j.unit) @ np.asarray(j.post)))
    out = []
    for link, k, F in [(base_link, 0, np.eye(4)), *placed]:
        lk = links[link]
        got, missed = _stl_bodies(p, package_dirs, link, "visual", lk.visuals, after[k] @ F, k)
        if missed and not got:  # no visual to show: the link's STL collision meshes
            got, _ = _stl_bodies(p, package_dirs, link, "collision", lk.collisions,
                                  after[k] @ F, k)
            if got:
                warnings.warn(f"{p}: link {link!r}: no STL visual ({'; '.join(missed)}): "
                              "its STL collision mesh is shown instead", RobotFileWarning,
                              stacklevel=3)
                missed = []
        for msg in missed:
            warnings.warn(f"{p}: {msg}, the visual is left out (convert it to STL to see "
                          "it)", RobotFileWarning, stacklevel=3)
        out += got
    return tuple(out)


def _stl_bodies(p: Path, package_dirs: Mapping[str, str | Path] | None, link: str, kind: str,
                items: Any, place: Array, k: int) -> tuple[list[Any], list[str]]:
    """Bodies of the STL meshes among a link's visuals (or collisions) and what was left
    out: ``(bodies, ["link 'l' visual 1: a.dae: not an STL file", ...])``."""

    got: list[Any] = []
    missed: list[str] = []
    for vi, item in enumerate(items):
        mesh = item.geometry.mesh if item.geometry is not None else None
        if mesh is None:
            continue
        where = f"link {link!r} {kind} {vi}: {mesh.filename}"
        if not mesh.filename.lower().endswith(".stl"):
            missed.append(f"{where}: not an STL file")
            continue
        found = resolve_mesh(mesh.filename, p.parent, package_dirs)
        if found is None:
            missed.append(f"{where}: file not found (looked up from {p.parent.resolve()}; "
                          "a ROS package elsewhere: --package-dir PKG=DIR)")
            continue
        V = np.eye(4) if item.origin is None else np.array(item.origin, dtype=np.float64)
        V[:3, 3] *= 1000.0
        s = np.ones(3) if mesh.scale is None else np.broadcast_to(
            np.asarray(mesh.scale, dtype=np.float64), (3,))
        S = np.diag([*(1000.0 * s), 1.0])  # STL in m -> mm
        name = link if len(items) == 1 else f"{link}_{vi}"
        if kind != "visual":
            name += f"_{kind}"
        got.append(Body(name, found.resolve(), k, place @ V @ S))
    return got, missed
