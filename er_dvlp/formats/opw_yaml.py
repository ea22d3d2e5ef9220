"""ROS-Industrial OPW parameter files (``opw_parameters_*.yaml``) -> a robot for solver 17.

The file holds the seven parameters of Brandstötter, Angerer and Hofbaur's ortho-parallel
arm with a spherical wrist, in metres, and per joint an offset (rad, or ``deg(x)`` /
``rad(x)`` as rs-opw-kinematics writes them) and a sign correction (+-1)::

    opw_kinematics_geometric_parameters: {a1: 0.025, a2: -0.035, b: 0.0,
                                          c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080}
    opw_kinematics_joint_offsets: [0.0, deg(-90.0), 0.0, 0.0, 0.0, 0.0]
    opw_kinematics_joint_sign_corrections: [-1, 1, 1, -1, 1, -1]

(also nested one level under a robot's name). Keys are checked like a TOML robot file's:
an unknown or misspelt key is refused with the known ones listed (a misspelt sign
correction once became +1 silently: a mirrored robot); missing offsets or sign corrections
are a :class:`~er_dvlp.formats.RobotFileWarning` saying what was assumed. The OPW zero
(every model angle 0) is the arm pointing straight up; the model angle is
``theta_i = sign_i * q_i - offset_i``, which is EASY-ROB's
``theta = direction * q - offset``: so direction = sign correction and Robot Joint
Offset = the OPW offset. The robot is the universal chain Rz Ry Ry : Rz Ry Rz with
lengths (mm) ``(a1, b, c1)``, ``(0, 0, c2)``, ``(a2, 0, c3)``, and ``c4`` after axis 6.
"""

from __future__ import annotations

import difflib
import math
import re
import warnings
from pathlib import Path
from typing import Any

from ..errors import RobotFileError
from ..robot import InverseSelection, Joint, Robot
from .urdf import RobotFileWarning

__all__ = ["OPW_KEYS", "load_opw_yaml", "opw_parameters"]

OPW_KEYS = ("a1", "a2", "b", "c1", "c2", "c3", "c4")
_GEOM = "opw_kinematics_geometric_parameters"
_OFF = "opw_kinematics_joint_offsets"
_SIGN = "opw_kinematics_joint_sign_corrections"
#: Largest joint offset [rad] of an OPW file (a few turns; 1e3 rad is ~160 turns).
MAX_ANGLE = 1e3
_KEYS = (_GEOM, _OFF, _SIGN)
_EXPR = re.compile(r"^\s*(deg|rad)\s*\(\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*\)\s*$")


def _angle(p: Path, where: str, v: Any) -> float:
    try:
        a = _angle_value(p, where, v)
    except OverflowError:  # an integer too large for a float
        a = math.inf
    if not math.isfinite(a) or abs(a) > MAX_ANGLE:
        raise RobotFileError(p, where, f"must be a finite angle within +-{MAX_ANGLE:g} rad, "
                             f"got {v!r}"[:200])
    return a


def _angle_value(p: Path, where: str, v: Any) -> float:
    if isinstance(v, bool):
        raise RobotFileError(p, where, f"must be an angle, got {v!r}")
    if isinstance(v, int | float):
        return float(v)
    if isinstance(v, str):
        m = _EXPR.match(v)
        if m:
            x = float(m.group(2))
            return math.radians(x) if m.group(1) == "deg" else x
        try:  # YAML 1.1 reads 1e-1 as a string
            return float(v)
        except ValueError:
            pass
    raise RobotFileError(p, where, f"must be a number (rad), deg(x) or rad(x), got {v!r}")


def opw_parameters(path: str | Path) -> dict[str, Any]:
    """The file's parameters: ``a1 .. c4`` [m], ``offsets`` [rad] and ``sign_corrections``."""
    p = Path(path)
    try:
        import yaml
    except ImportError:  # pragma: no cover - a core dependency
        raise RobotFileError(p, None, "reading OPW yaml files needs PyYAML: "
                             "pip install pyyaml") from None
    from ._read import read_limited

    raw = read_limited(p)
    try:
        data = yaml.safe_load(raw.decode("utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:  # one line: where and what
        mark = getattr(exc, "problem_mark", None)
        what = getattr(exc, "problem", None) or " ".join(str(exc).split())
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise RobotFileError(p, None, f"not a readable YAML file{at}: {what}") from None
    except RecursionError:
        raise RobotFileError(p, None, "not a readable YAML file: nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise RobotFileError(p, None, f"not a readable YAML file: {exc}") from None
    if isinstance(data, dict) and _GEOM not in data and len(data) == 1:
        data = next(iter(data.values()))  # nested under the robot's name
    if not isinstance(data, dict) or _GEOM not in data:
        raise RobotFileError(p, _GEOM, "missing: an OPW parameter file has "
                             f"{_GEOM} (a1 a2 b c1 c2 c3 c4, m), {_OFF} and {_SIGN}")
    unknown = [k for k in data if k not in _KEYS]
    if unknown:
        k = unknown[0]
        near = difflib.get_close_matches(str(k), _KEYS, n=1, cutoff=0.6)
        raise RobotFileError(p, str(k), "unknown key" + (f" (did you mean {near[0]}?)"
                                                          if near else "")
                             + f"; an OPW parameter file has {', '.join(_KEYS)}")
    geom = data[_GEOM]
    if not isinstance(geom, dict):
        raise RobotFileError(p, _GEOM, "must be a mapping of a1 a2 b c1 c2 c3 c4")
    out: dict[str, Any] = {}
    for k in OPW_KEYS:
        v = geom.get(k)
        if isinstance(v, bool) or not isinstance(v, int | float) or \
                (isinstance(v, int) and abs(v) > 10**6) or not math.isfinite(v):
            raise RobotFileError(p, f"{_GEOM}.{k}", f"must be a finite number (m), got "
                                 f"{v!r}"[:200])
        out[k] = float(v)
    unknown = sorted(set(geom) - set(OPW_KEYS), key=str)
    if unknown:
        raise RobotFileError(p, f"{_GEOM}.{unknown[0]}", f"unknown key; allowed: "
                             f"{', '.join(OPW_KEYS)}")
    for key, default, what in (
            (_OFF, [0.0] * 6, "every joint offset 0 (add it if any joint has one)"),
            (_SIGN, [1] * 6, "every sign correction +1 (add it if any axis turns the "
                             "other way: a wrong sign mirrors that axis)")):
        if key not in data:
            warnings.warn(f"{p}: {key} missing: assumed {what}", RobotFileWarning,
                          stacklevel=3)
        v = data.get(key, default)
        if not isinstance(v, list) or len(v) != 6:
            raise RobotFileError(p, key, f"must be a list of 6 values, got {v!r}")
        if key == _OFF:
            out["offsets"] = [_angle(p, f"{key}[{i}]", x) for i, x in enumerate(v)]
        else:
            if any(x not in (1, -1) or isinstance(x, bool) for x in v):
                raise RobotFileError(p, key, f"each sign correction is 1 or -1, got {v}")
            out["sign_corrections"] = [int(x) for x in v]
    for k in OPW_KEYS:
        if abs(out[k]) > 20.0:
            raise RobotFileError(p, f"{_GEOM}.{k}", f"{out[k]:g} m: the lengths look like mm, "
                                 "OPW parameter files are in metres")
    return out


def load_opw_yaml(path: str | Path, name: str | None = None) -> Robot:
    """A universal robot [mm] for solver 17 (8 configurations) from an OPW parameter file."""
    p = Path(path)
    prm = opw_parameters(p)
    mm = {k: 1000.0 * prm[k] for k in OPW_KEYS}
    lengths = [(mm["a1"], mm["b"], mm["c1"]), (0.0, 0.0, mm["c2"]), (mm["a2"], 0.0, mm["c3"]),
               (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, mm["c4"])]
    joints = tuple(
        Joint(motion, x, y, z, offset=off, direction=sign)
        for motion, (x, y, z), off, sign in zip(
            ("Rz", "Ry", "Ry", "Rz", "Ry", "Rz"), lengths, prm["offsets"],
            prm["sign_corrections"], strict=True))
    stem = p.stem.removeprefix("opw_parameters_")
    return Robot(name=name or stem, kinematics="universal", joints=joints,
                 inverse=InverseSelection(17, 0, 8), path=p.resolve(),
                 description=f"from the OPW parameters {p.name}")
