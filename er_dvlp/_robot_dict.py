"""A robot from the content of a robot file (a parsed TOML document, or any mapping of
the same shape): :func:`robot_fields` checks every key and returns the fields of a
:class:`~er_dvlp.robot.Robot` (``Robot.from_dict`` builds it). Units: the file is in mm
and degrees, the fields in mm and radians. Reading the file itself (bytes, UTF-8, TOML)
is :mod:`er_dvlp.formats`' job.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._parts import (
    MOTIONS,
    STANDARD_KEYS,
    STANDARD_MOTIONS,
    Array,
    Body,
    DHParams,
    InverseSelection,
    Joint,
    with_posts,
)
from ._reader import Reader, frame_table, short
from .errors import RobotFileError, RobotFileWarning
from .frames import RAD, xyzabc_to_frame

__all__ = ["MAX_ITERATIONS", "MAX_RESTARTS", "MAX_SEED", "NUMERICAL_KEYS", "TOP_KEYS",
           "numerical_from_pairs", "parse_numerical", "robot_fields"]

#: ``[numerical]`` bounds: iterations per start and further starts (each start can cost
#: ``iterations`` steps per target: together they bound the time an unreachable target
#: takes), seed 0 .. 2**32 - 1.
MAX_ITERATIONS = 10_000
MAX_RESTARTS = 1_000
MAX_SEED = 2**32 - 1

TOP_KEYS = ("name", "description", "kinematics", "inverse", "base", "tool", "joints",
            "standard", "plugins", "numerical", "bodies", "links")
NUMERICAL_KEYS = ("tol_rot", "tol_trans", "iterations", "weights", "mask", "restarts", "seed")

def _plugins_inside(top: Reader, root: Path, raw: Sequence[str], paths: Sequence[Path]
                    ) -> None:
    """Refuse a robot file's plugin entry that is absolute or leaves the file's folder."""
    inside = root.resolve()
    for i, (x, full) in enumerate(zip(raw, paths, strict=True)):
        absolute = Path(x).is_absolute()
        if absolute or not full.is_relative_to(inside):
            why = "is an absolute path" if absolute else f"leaves the robot file's folder {inside}"
            raise top.err(f"plugins[{i}]", f"{x!r} {why}: a robot file names its plugins by "
                          "paths inside its own folder, since loading it runs their code. If "
                          "you trust this file, pass allow_outside_plugins=True to load_robot "
                          "(command line: --trust-robot-plugins)")


def robot_fields(data: Mapping[str, Any], path: Path | None, *,
           allow_outside_plugins: bool = False) -> dict[str, Any]:
    where: Path | str = path if path is not None else "<robot>"
    top = Reader(where, "", data)
    top.only(TOP_KEYS)
    name = top.string("name")
    if not name.strip() or any(ord(c) < 32 or c == "\x7f" for c in name):
        raise top.err("name", f"must be one line of text (no control characters), got "
                      f"{short(name)}")
    kin = top.string("kinematics")
    if kin not in ("standard", "dh", "mdh", "universal", "chain", "plugin"):
        raise top.err("kinematics", f"unknown description {kin!r}; use 'standard', 'dh', "
                      "'mdh', 'universal', 'chain' (or 'plugin' for a forward kinematics "
                      "from a plugin)")
    description = top.string("description", "")

    inverse = None
    inv = top.sub("inverse")
    if inv is not None:
        inv.only(("number", "sub_id", "configs"))
        number = inv.integer("number")
        if not 2 <= number <= 99:
            raise inv.err("number", f"must be 2..99 (Inverse Kinematic No.), got {number}")
        sub_id = inv.integer("sub_id", 0)
        if not 0 <= sub_id <= 99:
            raise inv.err("sub_id", f"must be 0..99, got {sub_id}")
        configs = inv.integer("configs", 1)
        if not 0 <= configs <= (16 if number == 16 else 8):  # 16: every solution of a 6R arm
            raise inv.err("configs", f"must be 0..8 (0..16 for solver 16), got {configs}")
        inverse = InverseSelection(number, sub_id, configs)

    base = frame_table(top.sub("base"))
    tool = frame_table(top.sub("tool"))

    plugins: list[Path] = []
    if "plugins" in data:
        raw = data["plugins"]
        if not isinstance(raw, list) or not all(isinstance(x, str) for x in raw):
            raise top.err("plugins", f"must be a list of file paths (strings), got "
                          f"{short(raw)}")
        for i, x in enumerate(raw):
            if "\0" in x:
                raise top.err(f"plugins[{i}]", f"contains a NUL character: {x!r}")
        root = path.parent if path is not None else Path.cwd()
        plugins = [(root / x).resolve() for x in raw]
        if path is not None and not allow_outside_plugins:
            _plugins_inside(top, root, raw, plugins)

    raw_joints = data.get("joints")
    if raw_joints is None:
        raise top.err("joints", "missing: one [[joints]] table per axis is required")
    if not isinstance(raw_joints, list) or not raw_joints or not all(
        isinstance(t, Mapping) for t in raw_joints
    ):
        raise top.err("joints", "must be one or more [[joints]] tables")

    common = ("offset", "direction", "range", "name")
    standard = None
    if kin == "standard":
        if len(raw_joints) != 6:
            raise top.err("joints", f"a 'standard' (RRR:RRR) robot has exactly 6 axes, got "
                          f"{len(raw_joints)}; describe it as 'dh' or 'universal'")
        st = top.sub("standard", required=True)
        assert st is not None
        st.only((*STANDARD_KEYS, "l6z"))
        if "l5z" in st.table and "l6z" in st.table:
            raise st.err("l6z", "give l5z or its old name l6z, not both")
        standard = {k: st.number(k, 0.0) for k in STANDARD_KEYS}
        if "l6z" in st.table:
            standard["l5z"] = st.number("l6z")
        lens = [(standard["l1x"], standard["l1y"], standard["l1z"]),
                (standard["l2x"], standard["l2y"], standard["l2z"]),
                (standard["l3x"], standard["l3y"], standard["l3z"]),
                (0.0, 0.0, 0.0), (0.0, 0.0, standard["l5z"]), (0.0, 0.0, 0.0)]
    elif "standard" in data:
        raise top.err("standard", f"only a 'standard' robot has a [standard] table, "
                      f"this one is {kin!r}")

    joints = []
    fixed = np.eye(4)  # chain: fixed joints since the last moving one
    for i, table in enumerate(raw_joints):
        r = Reader(where, f"joints[{i}]", table)
        axis_u = origin = None
        if kin == "chain":
            fixed, origin, axis_u = read_chain_joint(r, fixed, common)
            if origin is None:  # a fixed joint
                continue
            motion = "Rz" if r.table.get("type", "R") == "R" else "Tz"
            x = y = z = 0.0
            dh = None
        elif kin == "standard":
            r.only(common)
            motion = STANDARD_MOTIONS[i]
            x, y, z = lens[i]
            dh = None
        elif kin == "universal":
            r.only(("motion", "x", "y", "z", *common))
            motion = r.string("motion")
            if motion not in MOTIONS:
                raise r.err("motion", f"unknown motion {motion!r}; use one of "
                            f"{', '.join(MOTIONS)}")
            x, y, z = r.number("x", 0.0), r.number("y", 0.0), r.number("z", 0.0)
            dh = None
        elif kin in ("dh", "mdh"):
            r.only(("type", "theta", "d", "a", "alpha", *common))
            jt = r.string("type", "R")
            if jt not in ("R", "T"):
                raise r.err("type", f"must be 'R' (rotation) or 'T' (translation), got {jt!r}")
            motion = "Rz" if jt == "R" else "Tz"
            dh = DHParams(jt, r.number("theta", 0.0) * RAD, r.number("d", 0.0),  # type: ignore[arg-type]
                          r.number("a", 0.0), r.number("alpha", 0.0) * RAD)
            x = y = z = 0.0
        else:  # plugin: the forward kinematics comes from the plugin on [inverse].number
            r.only(("type", *common))
            jt = r.string("type", "R")
            if jt not in ("R", "T"):
                raise r.err("type", f"must be 'R' (rotation) or 'T' (translation), got {jt!r}")
            motion = "Rz" if jt == "R" else "Tz"
            x = y = z = 0.0
            dh = None
        unit = RAD if motion[0] == "R" else 1.0
        offset = r.number("offset", 0.0) * unit
        direction = r.integer("direction", 1)
        if direction not in (1, -1):
            raise r.err("direction", f"must be 1 or -1, got {direction}")
        lo, hi = -math.inf, math.inf
        if "range" in table:
            lo_d, hi_d = r.vector("range", 2)
            if lo_d > hi_d:
                raise r.err("range", f"min {lo_d:g} is greater than max {hi_d:g}")
            lo, hi = lo_d * unit, hi_d * unit
        jname = r.string("name", "")
        joints.append(Joint(motion, x, y, z, dh, offset, direction, (lo, hi), origin,
                            axis_u, name=jname))  # type: ignore[arg-type]
    if kin == "chain" and not joints:
        raise top.err("joints", "a chain needs at least one 'R' or 'T' joint")
    if kin in ("mdh", "chain"):
        joints = list(with_posts(kin, joints, fixed))

    num = top.sub("numerical")
    numerical = parse_numerical(num, len(joints)) if num is not None else {}

    bodies: tuple[Any, ...] = ()
    if "bodies" in data:
        bodies = parse_bodies(where, data["bodies"], len(joints))

    if kin == "plugin" and inverse is None:
        raise top.err("inverse", "a 'plugin' robot needs [inverse] number = the slot whose "
                      "plugin brings the forward kinematics")

    links: tuple[str, ...] = ()
    if "links" in data:
        raw_links = data["links"]
        if not (isinstance(raw_links, list) and len(raw_links) == len(joints) + 2
                and all(isinstance(x, str) and x for x in raw_links)):
            raise top.err("links", f"must be {len(joints) + 2} link names (the base, the "
                          "link each joint moves, the TIP's), as a URDF names them")
        links = tuple(raw_links)
    return dict(name=name, kinematics=kin, joints=tuple(joints), base=base, tool=tool,
                inverse=inverse, plugins=tuple(plugins), path=path, standard=standard,
                description=description, numerical=numerical, bodies=bodies, links=links)


def parse_numerical(num: Reader, dofs: int) -> dict[str, Any]:
    """Built-in 14's options of a ``[numerical]`` table (or of ``--numerical KEY=VALUE``),
    checked: tolerances in mm and deg (stored in rad), counts, weights 0..1, a 0/1 mask."""
    numerical: dict[str, Any] = {}
    num.only(NUMERICAL_KEYS)
    if "tol_rot" in num.table:
        numerical["tol_rot"] = num.number("tol_rot") * RAD
    if "tol_trans" in num.table:
        numerical["tol_trans"] = num.number("tol_trans")
    for key, lo, hi in (("iterations", 1, MAX_ITERATIONS), ("restarts", 0, MAX_RESTARTS),
                        ("seed", 0, MAX_SEED)):
        if key in num.table:
            v = num.table[key]
            if isinstance(v, int) and not isinstance(v, bool) and not lo <= v <= hi:
                raise num.err(key, f"must be {lo} .. {hi}, got "
                              + (str(v) if abs(v) < 10**30 else "a huge integer"))
            numerical[key] = num.integer(key)
    for key in ("tol_rot", "tol_trans"):
        if key in numerical and numerical[key] <= 0:
            raise num.err(key, "must be > 0")
    if "weights" in num.table:
        wts = num.vector("weights", dofs)
        if any(not 0.0 <= x <= 1.0 for x in wts):
            raise num.err("weights", f"each joint weight must be 0..1, got {wts}")
        if not any(wts):
            raise num.err("weights", "every joint weight is 0: no joint could move; give "
                          "at least one joint a weight > 0")
        numerical["weights"] = tuple(wts)
    if "mask" in num.table:
        mask = num.vector("mask", 6)
        if any(x not in (0.0, 1.0) for x in mask):
            raise num.err("mask", f"each entry is 1 (used) or 0 (masked out), got {mask}")
        if not any(mask):
            raise num.err("mask", "every Cartesian direction is masked out (all 0): then "
                          "any joints would 'reach' any target; give at least one 1")
        numerical["mask"] = tuple(mask)
    return numerical


def numerical_from_pairs(pairs: Sequence[str], dofs: int) -> dict[str, Any]:
    """Built-in 14's options of ``--numerical KEY=VALUE`` (TOML values, the keys and units
    of the ``[numerical]`` table: ``tol_trans=0.01``, ``tol_rot=0.01`` (deg),
    ``restarts=50``, ``mask=[1,1,1,0,0,1]``), checked as the table of a ``dofs``-axis
    robot."""
    table: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise RobotFileError("--numerical", None, f"{pair!r}: give KEY=VALUE, e.g. "
                                 "tol_trans=0.01; keys: " + ", ".join(NUMERICAL_KEYS))
        try:
            table[key.strip()] = tomllib.loads(f"v = {value.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            raise RobotFileError("--numerical", key.strip(), f"{value!r} is not a number or "
                                 "a [list] of numbers") from None
    return parse_numerical(Reader("--numerical", "", table), dofs)


def read_chain_joint(r: Reader, fixed: Array, common: Sequence[str]
                     ) -> tuple[Array, Array | None, tuple[float, float, float] | None]:
    """One ``[[joints]]`` table of a ``chain`` file, after the fixed frame ``fixed`` [mm]
    gathered since the last moving joint. Returns the new fixed frame and, for a moving
    joint, its origin (read-only 4x4) and unit axis; ``(fixed, None, None)`` for a fixed
    joint."""
    table = r.table
    jt = r.string("type", "R")
    if jt not in ("R", "T", "fixed"):
        raise r.err("type", f"must be 'R' (rotation), 'T' (translation) or 'fixed', got {jt!r}")
    r.only(("type", "xyz", "rpy", "abc") if jt == "fixed"
           else ("type", "xyz", "rpy", "abc", "axis", *common))
    if "rpy" in table and "abc" in table:
        raise r.err("abc", "give rpy (URDF: R = Rz(y) Ry(p) Rx(r)) or abc "
                    "(R = Rz(A) Ry(B) Rx(C)), not both")
    xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
    abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
    if "rpy" in table:
        abc = r.vector("rpy", 3)[::-1]
    fixed = fixed @ xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))
    if jt == "fixed":
        return fixed, None, None
    u = np.array(r.vector("axis", 3, (0.0, 0.0, 1.0)))
    if np.linalg.norm(u) < 1e-9:
        raise r.err("axis", f"must be a non-zero vector, got {u.tolist()}")
    unit = tuple((u / np.linalg.norm(u)).tolist())
    fixed.setflags(write=False)
    return np.eye(4), fixed, unit  # type: ignore[return-value]


def parse_bodies(path: Path | str, raw: object, dofs: int) -> tuple[Body, ...]:
    """The ``[[bodies]]`` tables of a robot file (used by the loader)."""
    if not isinstance(raw, list) or not all(isinstance(t, dict) for t in raw):
        raise RobotFileError(path, "bodies", "must be [[bodies]] tables")
    root = Path(path).parent if isinstance(path, Path) else Path.cwd()
    out = []
    for i, table in enumerate(raw):
        r = Reader(path, f"bodies[{i}]", table)
        r.only(("name", "mesh", "axis", "xyz", "abc", "scale", "color"))
        mesh = (root / r.string("mesh")).resolve()
        if not mesh.is_file():  # bodies are for pictures and distances: kinematics load
            warnings.warn(f"{path}: bodies[{i}].mesh: mesh file {mesh} does not exist; the "
                          "kinematics load all the same, pictures leave the body out",
                          RobotFileWarning, stacklevel=4)
        axis = r.integer("axis", 0)
        if not 0 <= axis <= dofs:
            raise r.err("axis", f"must be 0 (the foot) .. {dofs}, got {axis}")
        xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
        abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
        offset = xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))
        offset[:3, :3] *= _scale(r, table.get("scale"))
        color = _color(r, table.get("color"))
        out.append(Body(r.string("name", mesh.stem), mesh, axis, offset, color))
    return tuple(out)


#: Largest body scale factor (a mesh in m is 1000; 1e308 overflows the pictures).
MAX_SCALE = 1e6


def _scale(r: object, value: object) -> NDArray[np.float64]:
    """``scale`` of a body: one positive number or three (x, y, z of the mesh), 1 if
    absent."""
    if value is None:
        return np.ones(3)
    vals = [value] * 3 if isinstance(value, int | float) and not isinstance(value, bool) \
        else value
    if isinstance(vals, list) and len(vals) == 3 and all(
            isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
            and 0 < x <= MAX_SCALE for x in vals):
        return np.array(vals, dtype=np.float64)
    raise r.err("scale", "must be a positive number or three (x, y, z of the mesh; 1000 "  # type: ignore[attr-defined]
                f"for a mesh in m), each at most {MAX_SCALE:g}, got {value!r}"[:300])


def _color(r: object, value: object) -> tuple[float, float, float]:
    if value is None:
        return (0.7, 0.7, 0.7)
    if isinstance(value, str) and value.startswith("#") and len(value) == 7:
        try:
            return tuple(int(value[k:k + 2], 16) / 255.0 for k in (1, 3, 5))  # type: ignore[return-value]
        except ValueError:
            pass
    if isinstance(value, list) and len(value) == 3 and all(
            isinstance(x, int | float) and 0 <= x <= 1 for x in value):
        return (float(value[0]), float(value[1]), float(value[2]))
    raise r.err("color", f"must be '#rrggbb' or [r, g, b] with 0..1 each, got {value!r}")  # type: ignore[attr-defined]
