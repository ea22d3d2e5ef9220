"""What the host's helper modules (:mod:`._calls`, :mod:`._jog`, :mod:`.path`) need of a
:class:`~er_dvlp.host.Host`, as a typing protocol: they sit below the host and never
import it (the host passes itself in)."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from .robot import Robot

__all__ = ["HostLike"]


class HostLike(Protocol):
    """The parts of a Host its helpers use: the robot, the current joints [rad/mm] (``_q``
    writable, ``_qv`` the read-only view plugins see), the TCP trace, and the calls."""

    robot: Robot
    _dofs: int
    _q: NDArray[np.float64]
    _qv: NDArray[np.float64]
    _trace: list[Any]

    @property
    def q(self) -> NDArray[np.float64]: ...

    def _set_q(self, q: NDArray[np.float64]) -> None: ...

    def _config_of_current(self, number: int | None) -> int: ...

    def forward(self, q: Any = None) -> NDArray[np.float64]: ...

    def forward_tcp(self, q: Any = None) -> NDArray[np.float64]: ...

    def inverse(self, T: Any, *args: Any, **kwargs: Any) -> Any: ...
