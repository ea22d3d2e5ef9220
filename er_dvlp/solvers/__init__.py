"""The built-in solvers; each module is a plugin that the host registers itself.

| No. | module | solver |
|---|---|---|
| 14 | :mod:`.numerical` | Numerical Inv.Kin + Data |
| 15 | :mod:`.standard` | Standard RRR:RRR |
| 16 | :mod:`.general6r` | General 6R, all solutions (two consecutive axes meet; up to 16) |
| 17 | :mod:`.kuka_kr` | KUKA KR series (any ortho-parallel arm, spherical wrist) |
| 18 | :mod:`.ur` | Universal Robots UR series (6R, axes 2-4 parallel, 5 and 6 meeting) |
| 19 | :mod:`.scara` | Bosch TurboSCARA SR series (any RRTR SCARA) |
"""

from __future__ import annotations

from types import ModuleType

from . import general6r, kuka_kr, numerical, scara, standard, ur

__all__ = ["BUILTIN_MODULES", "BUILTIN_SLOTS"]

BUILTIN_MODULES: list[ModuleType] = [numerical, standard, general6r, kuka_kr, ur, scara]
#: Numbers the host's own solvers hold, and their names.
BUILTIN_SLOTS: dict[int, str] = {m.NUMBER: m.NAME for m in BUILTIN_MODULES}
