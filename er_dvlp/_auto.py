"""The automatic choice of a built-in solver, for a robot whose file names none (a URDF).

The formats consult it (:func:`choose`) and never import a solver: the solvers register
themselves here when :mod:`er_dvlp.solvers` is imported (which ``import er_dvlp`` does),
each with a check that raises :class:`~er_dvlp.errors.KinematicsError` for a robot outside
its family. The first registered solver whose check passes is chosen, in the order of
registration (the closed forms first: 17, 18, 19, ...), else the fallback (14, numerical).
A check's error with ``near=True`` (a robot a hair outside the family, e.g. axis 6 1e-05 mm
off 17's wrist centre) is told in one :class:`~er_dvlp.errors.RobotFileWarning` that names
the solver chosen instead.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ._parts import InverseSelection
from .errors import ErDvlpError, KinematicsError, RobotFileWarning

if TYPE_CHECKING:
    from .robot import Robot

__all__ = ["Candidate", "candidates", "choose", "register_default"]


@dataclass(frozen=True)
class Candidate:
    """A built-in solver that may be chosen: its number, short name (for messages), the
    configurations it returns, and ``check(robot)``, raising KinematicsError if it does
    not apply (``fallback``: it applies to any robot, chosen when no other does)."""

    number: int
    name: str
    configs: int
    check: Callable[[Any], object]
    fallback: bool = False


_CANDIDATES: list[Candidate] = []


def register_default(candidate: Candidate) -> None:
    """Add a solver to the automatic choice (:mod:`er_dvlp.solvers` does, once)."""
    if any(c.number == candidate.number for c in _CANDIDATES):
        raise ErDvlpError(f"solver {candidate.number} is registered for the automatic choice "
                          "twice")
    _CANDIDATES.append(candidate)


def candidates() -> tuple[Candidate, ...]:
    """The registered solvers, in the order :func:`choose` tries them."""
    return tuple(_CANDIDATES)


def choose(robot: Robot) -> InverseSelection:
    """The built-in solver for ``robot``: the first registered closed form that applies,
    else the fallback (a warning names each near miss and the solver chosen instead)."""
    if not _CANDIDATES:
        raise ErDvlpError("no built-in solvers are registered for the automatic choice; "
                          "import er_dvlp (which imports er_dvlp.solvers) before loading a "
                          "robot")
    near: list[str] = []
    chosen = None
    for c in _CANDIDATES:
        if c.fallback:
            continue
        try:
            c.check(robot)
        except KinematicsError as exc:
            if getattr(exc, "near", False):
                near.append(f"solver {c.number} ({c.name}) does not apply: "
                            f"{getattr(exc, 'why', exc)}")
            continue
        chosen = c
        break
    if chosen is None:
        chosen = next(c for c in _CANDIDATES if c.fallback)
    if near:
        warnings.warn(f"{robot.path}: {'; '.join(near)}; solver {chosen.number} "
                      f"({chosen.name}) is selected", RobotFileWarning, stacklevel=5)
    return InverseSelection(chosen.number, 0, chosen.configs)
