"""The built-in solvers; each module is a plugin that the host registers itself.

| No. | module | solver |
|---|---|---|
| 14 | :mod:`.numerical` | Numerical Inv.Kin + Data |
| 15 | :mod:`.standard` | Standard RRR:RRR |
| 16 | :mod:`.general6r` | General 6R, all solutions (any six rotary axes; up to 16) |
| 17 | :mod:`.kuka_kr` | KUKA KR series (any ortho-parallel arm, spherical wrist) |
| 18 | :mod:`.ur` | Universal Robots UR series (6R, axes 2-4 parallel, 5 and 6 meeting) |
| 19 | :mod:`.scara` | Bosch TurboSCARA SR series (any RRTR SCARA) |
"""

from __future__ import annotations

from types import ModuleType

from .._auto import Candidate, register_default
from ..errors import KinematicsError
from . import general6r, kuka_kr, numerical, opw, scara, standard, ur

__all__ = ["BUILTIN_MODULES", "BUILTIN_SLOTS"]

BUILTIN_MODULES: list[ModuleType] = [numerical, standard, general6r, kuka_kr, ur, scara]
#: Numbers the host's own solvers hold, and their names.
BUILTIN_SLOTS: dict[int, str] = {m.NUMBER: m.NAME for m in BUILTIN_MODULES}



def _general6r(robot: object) -> None:
    why = general6r.applies(robot)  # type: ignore[arg-type]
    if why is not None:
        raise KinematicsError(why)


# The automatic choice for a robot whose file names no solver (a URDF): the closed forms
# in this order, then 16 (every solution of any arm of six rotary axes),
# else 14 (er_dvlp._auto; the formats consult it, never this package).
for _c in (Candidate(kuka_kr.NUMBER, "OPW", 8, opw.geometry),
           Candidate(ur.NUMBER, "UR", 8, ur.geometry),
           Candidate(scara.NUMBER, "SCARA", 2, scara.geometry),
           Candidate(general6r.NUMBER, "general 6R", general6r.CONFIGS, _general6r),
           Candidate(numerical.NUMBER, "numerical", 1, lambda robot: None, fallback=True)):
    register_default(_c)
