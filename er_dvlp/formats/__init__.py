"""Robots from other formats: URDF in and out, ROS-Industrial OPW parameters, conversion
between the descriptions (``er-dvlp convert``).

| function | reads / writes |
|---|---|
| :func:`load_urdf` | a URDF file (m, rad) -> a ``chain`` robot (mm, rad) |
| :func:`write_urdf` / :func:`to_urdf` | any robot -> a URDF file / text |
| :func:`load_opw_yaml` | ``opw_parameters_*.yaml`` -> a ``universal`` robot for solver 17 |
| :func:`convert_robot` | the robot in another description (FK-checked), or an error |
| :func:`to_toml` | a robot as robot-file text |

:func:`load_robot` (``er_dvlp.load_robot``) finds a robot file, shipped ones by stem too,
and reads it with :func:`load_file`, which picks the reader by the suffix: TOML robot files,
URDF, OPW yaml. The formats read what a file says; a URDF names no solver, so its robot
gets the built-in solver that :mod:`er_dvlp._auto` chooses (no format imports a solver).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._parts import with_posts
from .._shipped import find_robot
from ..errors import RobotFileError

if TYPE_CHECKING:
    from ..robot import Robot

__all__ = ["ConversionError", "RobotFileWarning", "convert_robot", "load_file", "load_opw_yaml",
           "load_robot", "load_urdf", "to_toml", "to_urdf", "with_posts", "write_urdf"]

_HOME = {"load_urdf": "urdf", "RobotFileWarning": "urdf", "load_opw_yaml": "opw_yaml",
         "write_urdf": "_urdf_write", "to_urdf": "_urdf_write",
         "ConversionError": "convert", "to_toml": "_toml_write"}


def __getattr__(name: str) -> Any:  # lazy: a TOML robot needs no URDF or yaml reader
    if name in _HOME:
        import importlib

        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def convert_robot(robot: Any, to: str) -> Any:
    """The robot in another description (:func:`er_dvlp.formats.convert.convert`)."""
    from .convert import convert as _convert

    return _convert(robot, to)


def load_file(path: str | Path, **options: Any) -> Any:
    """A robot from a TOML robot file (``.toml`` or no suffix; option
    ``allow_outside_plugins``), a ``.urdf`` (options ``base_link``, ``tip_link``, ``name``,
    ``package_dirs``) or an OPW ``.yaml``/``.yml`` file (option ``name``)."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".urdf":
        from .urdf import load_urdf

        allowed: tuple[str, ...] = ("base_link", "tip_link", "name", "package_dirs")
        reader: Any = load_urdf
    elif suffix in (".yaml", ".yml"):
        from .opw_yaml import load_opw_yaml

        allowed = ("name",)
        reader = load_opw_yaml
    elif suffix == ".xacro" or p.name.lower().endswith(".urdf.xacro"):
        raise RobotFileError(p, None, "a xacro file is a URDF macro, not a robot file: expand "
                             f"it first with `xacro {p.name} > {p.name.split('.')[0]}.urdf` "
                             "(ROS's xacro; `pip install xacro` outside ROS) and load the "
                             ".urdf")
    else:  # TOML, whatever the suffix (a robot file is TOML unless it says otherwise)
        from ._toml_read import load_toml

        if set(options) - {"allow_outside_plugins"}:
            raise RobotFileError(p, None, f"options {sorted(options)} apply only to URDF "
                                 "files")
        allowed = ("allow_outside_plugins",)
        reader = load_toml
    bad = sorted(set(options) - set(allowed))
    if bad:
        raise RobotFileError(p, None, f"unknown option(s) {', '.join(bad)} for a "
                             f"{suffix} file; allowed: {', '.join(allowed)}")
    return reader(p, **options)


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
        return load_file(p, **options)
    return load_file(p, allow_outside_plugins=allow_outside_plugins, **options)
