"""Built-in 17 - KUKA KR series: closed form for every ortho-parallel arm with a
spherical wrist (:mod:`er_dvlp.solvers.opw`), 8 configurations."""

from __future__ import annotations

from typing import Any

from ..hookspecs import hookimpl
from . import opw
from ._common import single_and_batch

NUMBER = 17
NAME = "KUKA KR series"
CONFIG_LABELS = opw.CONFIG_LABELS

inverse, inverse_batch = single_and_batch(opw.solve, opw.kernel_of)


@hookimpl
def er_register_kinematics(register: Any) -> None:
    register(slot=NUMBER, name=NAME, inverse=inverse, configs=8,
                     inverse_batch=inverse_batch, labels=CONFIG_LABELS)
