"""Typed, checked access to the tables of a robot file (the model's reading vocabulary):
every value's type and magnitude checked, every message naming the file and the field.

Used by :mod:`er_dvlp._robot_dict` (the ``[[joints]]``, ``[[bodies]]`` ... tables) and by
``--numerical KEY=VALUE``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._parts import Array
from .errors import RobotFileError
from .frames import RAD, xyzabc_to_frame

__all__ = ["MAX_NUMBER", "Reader", "frame_table", "short"]

#: Largest magnitude of any number of a TOML robot file (mm, deg, ...) and of an integer.
MAX_NUMBER = 1e9


def short(v: Any) -> str:
    """``repr(v)``, cut to 80 characters (a message quotes a value, not a file)."""
    try:
        text = repr(v)
    except (ValueError, RecursionError):  # a huge integer, a deep nest
        return f"<{type(v).__name__}>"
    return text if len(text) <= 80 else text[:77] + "..."


class Reader:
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
            raise self.err(key, f"must be a number, got {type(v).__name__} {short(v)}")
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
            raise self.err(key, f"must be an integer, got {type(v).__name__} {short(v)}")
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
            raise self.err(key, f"must be a string, got {type(v).__name__} {short(v)}")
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
            raise self.err(key, f"must be a list of {n} numbers, got {short(v)}")
        return [self._num(f"{key}[{i}]", x) for i, x in enumerate(v)]

    def sub(self, key: str, required: bool = False) -> Reader | None:
        if key not in self.table:
            if required:
                raise self.err(key, "missing table")
            return None
        v = self.table[key]
        if not isinstance(v, Mapping):
            raise self.err(key, f"must be a table, got {type(v).__name__}")
        return Reader(self.path, f"{self.prefix}.{key}" if self.prefix else key, v)


def frame_table(r: Reader | None) -> Array:
    if r is None:
        return np.eye(4)
    r.only(("xyz", "abc"))
    xyz = r.vector("xyz", 3, (0.0, 0.0, 0.0))
    abc = r.vector("abc", 3, (0.0, 0.0, 0.0))
    return xyzabc_to_frame(np.array([*xyz, *(np.array(abc) * RAD)]))
