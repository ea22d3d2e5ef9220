"""URDF import: a URDF file (m, rad) -> a ``chain`` :class:`~er_dvlp.robot.Robot` (mm, rad).

Parsing goes through yourdfpy (``pip install 'er-dvlp[urdf]'``); the checks and the
reduction to the chain form are ours. The chain runs from ``base_link`` (default: the
tree's root) to ``tip_link`` (default: the leaf with the most moving joints on its path),
the TIP is ``tip_link``'s frame, the tool is identity. Revolute and continuous joints are
R, prismatic joints T; fixed joints fold into their neighbours; limits become travel
ranges (continuous joints are unlimited). Refused with one :class:`RobotFileError` naming
the file and the element: a malformed file, a loop (a link with two parents, or no root),
a missing link, a mimic, floating or planar joint on the chain, a link offset above 20 m
(the lengths look like mm). A visual mesh that is no STL file, or whose file cannot be
found, is skipped with a :class:`RobotFileWarning` (ROS packages often ship .dae visuals);
STL visuals become bodies, scaled from m to mm.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import RobotFileError, RobotFileWarning
from ..robot import InverseSelection, Joint, Robot
from ._chain import with_posts

__all__ = ["MAX_OFFSET_M", "RobotFileWarning", "load_urdf", "resolve_mesh"]

Array = NDArray[np.float64]
#: A joint origin further than this [m] from its parent means the file is in mm.
MAX_OFFSET_M = 20.0
MOVING = {"revolute": "R", "continuous": "R", "prismatic": "T"}


@dataclass(frozen=True)
class _Step:
    joint: Any          # the yourdfpy joint
    origin: Array       # 4x4 [mm]


def _yourdfpy() -> Any:
    try:
        import yourdfpy
    except ImportError:  # pragma: no cover - the extra is part of the test install
        raise RobotFileError("URDF", None, "reading URDF needs yourdfpy: "
                             "pip install 'er-dvlp[urdf]'") from None
    return yourdfpy


def _parse(path: Path) -> Any:
    ydp = _yourdfpy()
    from lxml import etree

    from .._robot_file import read_limited

    raw = read_limited(path)  # no such file, no regular file, too large: refused here
    try:
        root = etree.fromstring(raw, etree.XMLParser(remove_blank_text=True),
                                base_url=str(path))
    except (etree.XMLSyntaxError, OSError, ValueError) as exc:
        raise RobotFileError(path, None, f"not a valid XML file: {' '.join(str(exc).split())}"
                             ) from None
    if root.tag != "robot":
        raise RobotFileError(path, f"<{root.tag}>", "a URDF file has a <robot> root element")
    etree.strip_tags(root, etree.Comment)
    _check_numbers(path, root)
    for i, el in enumerate(root.findall("joint")):
        name = el.get("name")
        what = f"joint {name!r}" if name else f"<joint> {i + 1}"
        if not name:
            raise RobotFileError(path, what, "has no name attribute")
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                raise RobotFileError(path, what, f'needs <{tag} link="..."/>')
    for i, el in enumerate(root.findall("link")):
        if not el.get("name"):
            raise RobotFileError(path, f"<link> {i + 1}", "has no name attribute")
    try:
        return ydp.URDF._parse_robot(xml_element=root)
    except Exception as exc:  # yourdfpy raises bare KeyError/AttributeError on bad XML
        raise RobotFileError(path, None, f"not a valid URDF: {type(exc).__name__} {exc}"
                             ) from None


#: The numeric attributes checked before parsing: tag -> {attribute: count}. Every value
#: must be that many finite numbers within +-MAX_ATTR (m, rad, a mesh scale > 0).
_NUMERIC = {"origin": {"xyz": 3, "rpy": 3}, "axis": {"xyz": 3}, "mesh": {"scale": 3},
            "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1}}
MAX_ATTR = 1e6


def _owner(el: Any) -> str:
    cur = el.getparent()
    while cur is not None and cur.tag not in ("joint", "link"):
        cur = cur.getparent()
    return f"{cur.tag} {cur.get('name')!r} " if cur is not None else ""


def _check_numbers(path: Path, root: Any) -> None:
    """Refuse a numeric attribute that is not exactly its count of finite numbers within
    range (``xyz="0 1"``, ``xyz="0 1 2 0.705"``, ``rpy="nan 0 0"``, ``scale="0 1 1"``)."""
    for tag, attrs in _NUMERIC.items():
        for el in root.iter(tag):
            for name, n in attrs.items():
                text = el.get(name)
                if text is None:
                    continue
                parts = text.split()
                try:
                    vals = [float(x) for x in parts]
                except ValueError:
                    vals = []
                ok = len(vals) == n and all(math.isfinite(v) and abs(v) <= MAX_ATTR
                                            for v in vals)
                if ok and tag == "mesh":
                    ok = all(v > 0 for v in vals)
                if not ok:
                    need = "one finite number" if n == 1 else f"{n} finite numbers"
                    extra = " > 0" if tag == "mesh" else ""
                    raise RobotFileError(path, f"{_owner(el)}<{tag} {name}>",
                                         f"must be {need}{extra} within +-{MAX_ATTR:g}, got "
                                         f"{text[:80]!r}")


def _tree(path: Path, model: Any) -> tuple[dict[str, Any], str]:
    """``parent joint per child link`` and the root link, after the tree checks."""
    links = {lk.name for lk in model.links}
    parent: dict[str, Any] = {}
    for j in model.joints:
        for role, name in (("parent", j.parent), ("child", j.child)):
            if name not in links:
                raise RobotFileError(path, f"joint {j.name!r}", f"its {role} link {name!r} "
                                     f"is not defined: add <link name=\"{name}\"/>")
        if j.child in parent:
            raise RobotFileError(path, f"link {j.child!r}", f"is the child of joints "
                                 f"{parent[j.child].name!r} and {j.name!r}: a URDF is a tree, "
                                 "closed loops cannot be described")
        parent[j.child] = j
    roots = [lk.name for lk in model.links if lk.name not in parent]
    if not roots:
        raise RobotFileError(path, "joints", "every link has a parent: the joints make a "
                             "loop, and a URDF is a tree")
    # a cycle that does not reach a root; each link is walked once (linear in the links)
    good: set[str] = set(roots)
    for lk in model.links:
        seen: list[str] = []
        on_path: set[str] = set()
        cur = lk.name
        while cur not in good:
            if cur in on_path:
                raise RobotFileError(path, f"link {cur!r}", "lies on a loop of joints: a "
                                     "URDF is a tree")
            on_path.add(cur)
            seen.append(cur)
            if cur not in parent:
                break
            cur = parent[cur].parent
        good.update(seen)
    return parent, roots[0] if len(roots) == 1 else ""


def _path_to(parent: dict[str, Any], base: str, tip: str) -> list[Any] | None:
    out = []
    cur = tip
    while cur != base:
        if cur not in parent:
            return None
        out.append(parent[cur])
        cur = parent[cur].parent
    return out[::-1]


def _default_tip(path: Path, model: Any, parent: dict[str, Any], base: str) -> str:
    children = {j.parent for j in model.joints}
    best: list[tuple[int, str]] = []
    for lk in model.links:
        if lk.name in children:
            continue
        chain = _path_to(parent, base, lk.name)
        if chain is not None:
            best.append((sum(j.type in MOVING for j in chain), lk.name))
    best.sort(reverse=True)
    if not best:
        raise RobotFileError(path, f"link {base!r}", "has no chain of joints below it")
    if len(best) > 1 and best[0][0] == best[1][0]:
        raise RobotFileError(path, None, f"the tip is ambiguous: {best[0][1]!r} and "
                             f"{best[1][1]!r} end chains of {best[0][0]} moving joints; "
                             "give tip_link=...")
    return best[0][1]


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


def load_urdf(path: str | Path, base_link: str | None = None, tip_link: str | None = None,
              name: str | None = None,
              package_dirs: Mapping[str, str | Path] | None = None) -> Robot:
    """A ``chain`` robot [mm] from the URDF ``path``, ``base_link`` -> ``tip_link``.

    Solver 17 is selected when the chain is an ortho-parallel arm with a spherical wrist
    (8 configurations), 18 when it is a 6R arm with axes 2, 3, 4 parallel and axes 5, 6
    meeting (the UR family, 8), 19 when it is an RRTR SCARA (2), else 14 (numerical).
    Mesh files (``package://PKG/...``, relative or ``file://``) are found from the URDF's
    own folder, or through ``package_dirs`` (``{"PKG": "/path/to/PKG"}``): see
    :func:`resolve_mesh`. A mesh that is not found leaves the body out with a
    :class:`RobotFileWarning`; the kinematics load all the same.
    """
    p = Path(path)
    model = _parse(p)
    link_names = {lk.name for lk in model.links}
    parent, root = _tree(p, model)
    for role, lk in (("base_link", base_link), ("tip_link", tip_link)):
        if lk is not None and lk not in link_names:
            raise RobotFileError(p, role, f"no link named {lk!r}; the links are "
                                 f"{', '.join(sorted(link_names))}")
    if base_link is None:
        if not root:
            roots = sorted(lk for lk in link_names if lk not in parent)
            raise RobotFileError(p, None, f"several root links ({', '.join(roots)}); "
                                 "give base_link=...")
        base_link = root
    tool = np.eye(4)
    if tip_link is None:
        tip_link = _default_tip(p, model, parent, base_link)
        tcp = parent.get(tip_link)
        if tip_link == "tcp" and tcp is not None and tcp.type == "fixed" and tcp.parent == "tip":
            # this SDK's own export: TIP "tip", tool tTw = the fixed joint to "tcp"
            tip_link = "tip"
            tool = np.eye(4) if tcp.origin is None else np.array(tcp.origin, dtype=np.float64)
            tool[:3, 3] *= 1000.0
    chain = _path_to(parent, base_link, tip_link)
    if chain is None:
        raise RobotFileError(p, "tip_link", f"link {tip_link!r} does not hang below "
                             f"{base_link!r}")
    joints, fixed, placed = _reduce(p, chain)
    if not joints:
        raise RobotFileError(p, None, f"no moving joint between {base_link!r} and "
                             f"{tip_link!r}")
    moved = [str(j.child) for j in chain if j.type != "fixed"]
    robot = Robot(name=name or model.name or p.stem, kinematics="chain",
                  joints=with_posts("chain", joints, fixed), tool=tool, path=p.resolve(),
                  description=f"from {p.name}: {base_link} -> {tip_link}",
                  links=(str(base_link), *moved, str(tip_link)))
    bodies = _bodies(p, model, robot, placed, base_link, package_dirs)
    return robot.replace(bodies=bodies, inverse=_detect(robot))


def _reduce(p: Path, chain: list[Any]) -> tuple[list[Joint], Array, list[tuple[str, int, Array]]]:
    """Moving joints of the chain (origins in mm, fixed joints folded), the fixed frame
    after the last one, and each link on the chain with its axis and its frame relative
    to that axis' link frame."""
    joints: list[Joint] = []
    fixed = np.eye(4)
    placed: list[tuple[str, int, Array]] = []
    for j in chain:
        T = np.eye(4) if j.origin is None else np.array(j.origin, dtype=np.float64)
        dist = float(np.linalg.norm(T[:3, 3]))
        if dist > MAX_OFFSET_M:
            raise RobotFileError(p, f"joint {j.name!r}", f"its origin lies {dist:g} m from "
                                 f"its parent (> {MAX_OFFSET_M:g} m): the lengths look like "
                                 "mm, URDF lengths are metres")
        T[:3, 3] *= 1000.0
        if j.mimic is not None:
            raise RobotFileError(p, f"joint {j.name!r}", f"is a mimic joint (of "
                                 f"{j.mimic.joint!r}): a coupled axis has no place in a "
                                 "serial chain; make it fixed or describe the robot as a "
                                 "plugin")
        if j.type == "fixed":
            fixed = fixed @ T
            placed.append((j.child, len(joints), fixed.copy()))
            continue
        if j.type not in MOVING:
            raise RobotFileError(p, f"joint {j.name!r}", f"type {j.type!r} is not supported "
                                 "on a serial chain; use revolute, continuous, prismatic or "
                                 "fixed")
        axis = np.array([1.0, 0.0, 0.0] if j.axis is None else j.axis, dtype=np.float64)
        if not np.linalg.norm(axis) > 1e-12:
            raise RobotFileError(p, f"joint {j.name!r}", "its <axis xyz> is the zero vector")
        unit = tuple((axis / np.linalg.norm(axis)).tolist())
        kind = MOVING[j.type]
        scale = 1.0 if kind == "R" else 1000.0
        lo, hi = -math.inf, math.inf
        lim = j.limit
        if j.type != "continuous" and (lim is None or (lim.lower is None
                                                       and lim.upper is None)):
            warnings.warn(f"{p}: joint {j.name!r} is {j.type} but has no <limit lower upper>: "
                          "taken as unlimited (give its limits, or make it continuous if it "
                          "turns without end)", RobotFileWarning, stacklevel=4)
        if j.type != "continuous" and lim is not None:
            if lim.lower is not None and lim.upper is not None and lim.lower > lim.upper:
                raise RobotFileError(p, f"joint {j.name!r}", f"<limit> lower {lim.lower} is "
                                     f"above upper {lim.upper}")
            lo = -math.inf if lim.lower is None else lim.lower * scale
            hi = math.inf if lim.upper is None else lim.upper * scale
        origin = fixed @ T
        origin.setflags(write=False)
        joints.append(Joint(f"{kind}z", range=(lo, hi), origin=origin, unit=unit,  # type: ignore[arg-type]
                            name=str(j.name)))
        fixed = np.eye(4)
        placed.append((j.child, len(joints), fixed.copy()))
    return joints, fixed, placed


def _bodies(p: Path, model: Any, robot: Robot, placed: list[tuple[str, int, Array]],
            base_link: str, package_dirs: Mapping[str, str | Path] | None
            ) -> tuple[Any, ...]:
    """STL visuals of the links on the chain as bodies (scaled to mm); a link whose
    visuals are no STL files shows its STL collision meshes instead."""
    from ._chain import align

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
    from ..bodies import Body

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


def _detect(robot: Robot) -> InverseSelection:
    from ..errors import KinematicsError
    from ..solvers import opw, scara, ur

    try:
        opw.geometry(robot)
        return InverseSelection(17, 0, 8)
    except KinematicsError as exc:
        if getattr(exc, "near", False):  # a hair outside the family: say why and how far
            warnings.warn(f"{robot.path}: solver 17 (OPW) does not apply: "
                          f"{getattr(exc, 'why', exc)}; solver 14 (numerical) is selected",
                          RobotFileWarning, stacklevel=4)
    try:
        ur.geometry(robot)
        return InverseSelection(ur.NUMBER, 0, 8)
    except KinematicsError:
        pass
    try:
        scara.geometry(robot)
        return InverseSelection(19, 0, 2)
    except KinematicsError:
        pass
    from ..solvers import general6r  # the lead moves this into the registry

    if general6r.applies(robot) is None:
        return InverseSelection(general6r.NUMBER, 0, general6r.CONFIGS)
    return InverseSelection(14, 0, 1)
