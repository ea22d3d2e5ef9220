"""The robot-file loader: TOML robot files (UTF-8; every key checked, errors naming the
file and the field), and by suffix URDF and ROS-Industrial OPW yaml files, into a
:class:`~er_dvlp.robot.Robot`. Units: the file is in mm and degrees, the Robot in mm and
radians. :func:`load_robot` is re-exported by :mod:`er_dvlp.robot` and :mod:`er_dvlp`.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._shipped import find_robot
from .errors import RobotFileError
from .frames import RAD, xyzabc_to_frame
from .robot import (
    MOTIONS,
    STANDARD_KEYS,
    STANDARD_MOTIONS,
    Array,
    DHParams,
    InverseSelection,
    Joint,
    Robot,
)

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_ITERATIONS",
    "MAX_NUMBER",
    "MAX_RESTARTS",
    "MAX_SEED",
    "load_robot",
    "read_limited",
]

#: Largest robot file read [bytes] (TOML, URDF, OPW yaml): a larger one, or one that is
#: no regular file (``/dev/zero``, a pipe), is refused before it is read.
MAX_FILE_BYTES = 16 * 2**20
#: Largest magnitude of any number of a TOML robot file (mm, deg, ...) and of an integer.
MAX_NUMBER = 1e9
#: ``[numerical]`` bounds: iterations per start and further starts (each start can cost
#: ``iterations`` steps per target: together they bound the time an unreachable target
#: takes), seed 0 .. 2**32 - 1.
MAX_ITERATIONS = 10_000
MAX_RESTARTS = 1_000
MAX_SEED = 2**32 - 1


def read_limited(p: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of robot file ``p``; :class:`RobotFileError` if it is missing, no regular
    file, or larger than ``limit`` bytes (checked before it is read, and while reading)."""
    try:
        st = p.stat()
    except FileNotFoundError:
        raise RobotFileError(p, None, "no such file") from None
    except (OSError, ValueError) as exc:
        raise RobotFileError(p, None, f"cannot read: {getattr(exc, 'strerror', None) or exc}"
                             ) from None
    import stat

    if stat.S_ISDIR(st.st_mode):
        raise RobotFileError(p, None, "cannot read: is a folder, not a robot file")
    if not stat.S_ISREG(st.st_mode):
        raise RobotFileError(p, None, "is not a regular file (a device or a pipe?); robot "
                             "files are text files")
    too_big = (f"is larger than {limit // 2**20} MiB, the limit of a robot file; is it one?")
    if st.st_size > limit:
        raise RobotFileError(p, None, too_big)
    try:
        with open(p, "rb") as f:
            raw = f.read(limit + 1)
    except OSError as exc:
        raise RobotFileError(p, None, f"cannot read: {exc.strerror or exc}") from None
    if len(raw) > limit:
        raise RobotFileError(p, None, too_big)
    return raw

# --- loader ---------------------------------------------------------------------------


def load_robot(path: str | Path, *, allow_outside_plugins: bool = False,
               **options: Any) -> Robot:
    """Read a robot file: TOML (UTF-8), or by its suffix a URDF (``.urdf``; options
    ``base_link``, ``tip_link``, see :func:`er_dvlp.formats.load_urdf`) or a ROS-Industrial
    OPW parameter file (``.yaml``/``.yml``). ``path`` may also be the stem of a shipped
    robot file (``"kr125_dh"``, see :func:`er_dvlp.shipped_robots`); a file of that name in
    the current folder wins. Raises :class:`RobotFileError` naming file and field.

    The file's ``plugins`` entries must lie inside the file's own folder (relative paths
    such as ``"my_kin.py"`` or ``"plugins/"``); an absolute path or one that leaves the
    folder (``"../x.py"``) is refused, since loading a robot file would run that code.
    ``allow_outside_plugins=True`` accepts them, for a robot file you trust (on the command
    line: ``--trust-robot-plugins``).
    """
    if not isinstance(path, str) and not hasattr(path, "__fspath__"):
        raise RobotFileError(repr(path), None, "a robot file is given by its path (a str or "
                             f"pathlib.Path), got {type(path).__name__}")
    p = find_robot(path)
    if p.suffix.lower() in (".urdf", ".yaml", ".yml"):
        from .formats import load_file

        return load_file(p, **options)
    if p.suffix.lower() == ".xacro" or p.name.lower().endswith(".urdf.xacro"):
        raise RobotFileError(p, None, "a xacro file is a URDF macro, not a robot file: expand "
                             f"it first with `xacro {p.name} > {p.name.split('.')[0]}.urdf` "
                             "(ROS's xacro; `pip install xacro` outside ROS) and load the "
                             ".urdf")
    if options:
        raise RobotFileError(p, None, f"options {sorted(options)} apply only to URDF files")
    raw = read_limited(p)
    text = _decode(p, raw)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    except RecursionError:
        raise RobotFileError(p, None, "not valid TOML: arrays or tables nested too deeply "
                             "(a robot file needs a few levels)") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise RobotFileError(p, None, f"not valid TOML: {exc}") from None
    return _parse(data, p, allow_outside_plugins=allow_outside_plugins)


def _decode(p: Path, raw: bytes) -> str:
    """The text of a robot file: UTF-8 (a leading UTF-8 byte-order mark is dropped)."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise RobotFileError(p, None, "is UTF-16 encoded; robot files are UTF-8 text "
                             "(save it again as UTF-8)")
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise RobotFileError(p, None, f"is not a text file (a NUL byte at line {line}, byte "
                             f"offset {nul}); robot files are UTF-8 TOML text")
    try:
        return raw.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise RobotFileError(p, None, f"is not UTF-8: byte 0x{raw[exc.start]:02X} at line "
                             f"{line}, column {col} (byte offset {exc.start}); save the "
                             "file as UTF-8 (a Latin-1 umlaut in a comment is enough)"
                             ) from None


def _short(v: Any) -> str:
    """``repr(v)``, cut to 80 characters (a message quotes a value, not a file)."""
    try:
        text = repr(v)
    except (ValueError, RecursionError):  # a huge integer, a deep nest
        return f"<{type(v).__name__}>"
    return text if len(text) <= 80 else text[:77] + "..."


class _Reader:
    """Typed access to one table of a robot file, with messages naming the field."""

    def __init__(self, path: Path | str, prefix: str, table: Mapping[str, Any]) -> None:
        self.path = path
        self.prefix = prefix
        self.table = table

    def err(self, key: str | None, problem: str) -> RobotFileError:
        name = self.prefix if key is None else (f"{self.prefix}.{key}" if self.prefix else key)
        return RobotFileError(self.path, name or None, problem)

    def only(self, allowed: Sequence[str]) -> None:
        for key in self.table:
            if key not in allowed:
                raise self.err(key, f"unknown key; allowed here: {', '.join(allowed)}")

    def number(self, key: str, default: float | None = None) -> float:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (a number is required)")
            return default
        return self._num(key, self.table[key])

    def _num(self, key: str, v: Any) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise self.err(key, f"must be a number, got {type(v).__name__} {_short(v)}")
        if isinstance(v, int) and abs(v) > MAX_NUMBER:
            raise self.err(key, f"must lie within +-{MAX_NUMBER:g}, got an integer of "
                           f"{len(str(abs(v)))} digits")
        if not math.isfinite(v):
            raise self.err(key, f"must be finite, got {v!r}")
        if abs(v) > MAX_NUMBER:
            raise self.err(key, f"must lie within +-{MAX_NUMBER:g}, got {v:g}")
        return float(v)

    def integer(self, key: str, default: int | None = None) -> int:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (an integer is required)")
            return default
        v = self.table[key]
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.err(key, f"must be an integer, got {type(v).__name__} {_short(v)}")
        if abs(v) > MAX_NUMBER:
            raise self.err(key, f"must lie within +-{MAX_NUMBER:g}, got "
                           + (f"{v}" if abs(v) < 10**30 else
                              f"an integer of {len(str(abs(v)))} digits"))
        return v

    def string(self, key: str, default: str | None = None) -> str:
        if key not in self.table:
            if default is None:
                raise self.err(key, "missing (a string is required)")
            return default
        v = self.table[key]
        if not isinstance(v, str):
            raise self.err(key, f"must be a string, got {type(v).__name__} {_short(v)}")
        if "\0" in v:
            raise self.err(key, f"contains a NUL character: {v!r}")
        return v

    def vector(self, key: str, n: int, default: Sequence[float] | None = None) -> list[float]:
        if key not in self.table:
            if default is None:
                raise self.err(key, f"missing (a list of {n} numbers is required)")
            return list(default)
        v = self.table[key]
        if not isinstance(v, list) or len(v) != n:
            raise self.err(key, f"must be a list of {n} numbers, got {_short(v)}")
        return [self._num(f"{key}[{i}]", x) for i, x in enumerate(v)]

    def sub(self, key: str, required: bool = False) -> _Reader | None:
        if key not in self.table:
            if required:
                raise self.err(key, "missing table")
            return None
        v = self.table[key]
        if not isinstance(v, Mapping):
            raise self.err(key, f"must be a table, got {type(v).__name__}")
        return _Reader(self.path, f"{self.prefix}.{key}" if self.prefix else key, v)


TOP_KEYS = ("name", "description", "kinematics", "inverse", "base", "tool", "joints",
            "standard", "plugins", "numerical", "bodies", "links")
NUMERICAL_KEYS = ("tol_rot", "tol_trans", "iterations", "weights", "mask", "restarts", "seed")


def _frame_table(r: _Reader | None) -> Array:
    if r is None:
        return np.eye(4)
    r.only(("xyz", "abc"))
    xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
    abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
    return xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))


def _plugins_inside(top: _Reader, root: Path, raw: Sequence[str], paths: Sequence[Path]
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


def _parse(data: Mapping[str, Any], path: Path | None, *,
           allow_outside_plugins: bool = False) -> Robot:
    where: Path | str = path if path is not None else "<robot>"
    top = _Reader(where, "", data)
    top.only(TOP_KEYS)
    name = top.string("name")
    if not name.strip() or any(ord(c) < 32 or c == "\x7f" for c in name):
        raise top.err("name", f"must be one line of text (no control characters), got "
                      f"{_short(name)}")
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

    base = _frame_table(top.sub("base"))
    tool = _frame_table(top.sub("tool"))

    plugins: list[Path] = []
    if "plugins" in data:
        raw = data["plugins"]
        if not isinstance(raw, list) or not all(isinstance(x, str) for x in raw):
            raise top.err("plugins", f"must be a list of file paths (strings), got "
                          f"{_short(raw)}")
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
        r = _Reader(where, f"joints[{i}]", table)
        axis_u = origin = None
        if kin == "chain":
            from .formats._chain import read_chain_joint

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
        from .formats._chain import with_posts

        joints = list(with_posts(kin, joints, fixed))

    num = top.sub("numerical")
    numerical = parse_numerical(num, len(joints)) if num is not None else {}

    bodies: tuple[Any, ...] = ()
    if "bodies" in data:
        from .bodies import parse_bodies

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
    return Robot(name=name, kinematics=kin, joints=tuple(joints), base=base, tool=tool,  # type: ignore[arg-type]
                 inverse=inverse, plugins=tuple(plugins), path=path, standard=standard,
                 description=description, numerical=numerical, bodies=bodies, links=links)


def parse_numerical(num: _Reader, dofs: int) -> dict[str, Any]:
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


def with_numerical(robot: Robot, pairs: Sequence[str]) -> Robot:
    """``robot`` with built-in 14's options of ``--numerical KEY=VALUE`` (TOML values, the
    keys and units of the ``[numerical]`` table: ``tol_trans=0.01``, ``tol_rot=0.01``
    (deg), ``restarts=50``, ``mask=[1,1,1,0,0,1]``) over the robot file's own."""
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
    got = parse_numerical(_Reader("--numerical", "", table), robot.dofs)
    return robot.replace(numerical={**robot.numerical, **got})
