"""The properties of the starting point and of the call itself (private to
:mod:`.properties`): a numerical solver converges from start joints next to a solution
(``converges-nearby``), and every solver answers the same input the same way without
changing it (``robust``). Units: rad, mm."""

from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..errors import ErDvlpError, PluginCrashError
from ..host import Host
from ..warnings import Warn
from . import strategies as ers
from ._base import (
    Counterexample,
    PropertyFailed,
    _joint_diff,
    _reachable,
    _singular,
    _solve,
    _warns,
    assume,
)
from ._tolerance import Tolerance

__all__ = ["NEARBY", "NEARBY_FAR", "_nearby_strategy", "_robust_strategy", "converges_nearby",
           "robust"]


#: how far [rad; linear joints: mm / 100] converges-nearby starts from the target's joints
NEARBY = 0.05


def converges_nearby(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    """A numerical solver started a little away from the joints that made the target
    (at most :data:`NEARBY` per joint) reaches it OK, near those joints (tracking). A
    redundant arm (more axes than the 6 pose rows) has a manifold of solutions through
    the start's neighbourhood, along which an answer may travel far where two axes line
    up (the iiwa's axes 5 and 7 at q6 = 0): there only OK is required."""
    (q, T), u = ex
    r = host.robot
    assume(bool(r.within_range(q)) and not _singular(host, q, 1e-3))
    lo, hi = ers.sampling_box(r)
    start = np.clip(q + NEARBY * np.where(r.rotary, 1.0, 100.0) * u, lo, hi)
    host.move_to(start, allow_outside=True)
    res = _solve(host, number, T, "converges-nearby", q, fresh=True)
    ok = [k for k, w in enumerate(res.warnings.tolist()) if w == int(Warn.OK)]
    if not ok:
        raise PropertyFailed(Counterexample(
            "converges-nearby", T, q, None, "OK from start joints next to the solution",
            _warns(res), "the solver does not converge from a start "
            f"{NEARBY:g} rad from the joints that made the target (start joints "
            f"{np.round(np.degrees(start), 4).tolist()} deg)", {"miss": 1.0, "start": start}))
    d = _joint_diff(host, res.q[ok], start)
    k = ok[int(np.argmin(d))]
    far = float(d.min())
    if far > NEARBY_FAR and r.dofs <= 6:
        raise PropertyFailed(Counterexample(
            "converges-nearby", T, q, k, f"an answer within {NEARBY_FAR:g} rad of the start "
            "joints (the solution next to them)", f"OK, {far:.3g} rad away from the start",
            "the solver leaves the solution next to where the robot stands for another one "
            f"(start joints {np.round(np.degrees(start), 4).tolist()} deg)",
            {"q_config": res.q[k], "miss": far, "start": start}))


#: the largest joint distance [rad] from the start of converges-nearby's answer
NEARBY_FAR = 0.5


def _nearby_strategy(host: Host) -> st.SearchStrategy[Any]:
    n = host.robot.dofs
    u = st.tuples(*[st.floats(-1.0, 1.0) for _ in range(n)]).map(np.array)
    return st.tuples(_reachable(host), u)


def robust(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    T = ex
    copy = T.copy()
    try:  # two fresh calls (a batch answer may differ from a single one in the last bit)
        a = host.inverse(T, number=number)
    except ErDvlpError as exc:
        raise PropertyFailed(Counterexample("robust", T, None, None, "an answer", _got(exc),
                                            str(exc).splitlines()[0])) from None
    if not np.array_equal(T, copy):
        raise PropertyFailed(Counterexample("robust", copy, None, None, "the target unchanged",
                                            "it was changed", "the call mutated its input"))
    try:
        b = host.inverse(T, number=number)  # a second call, never the sweep's answer
    except ErDvlpError as exc:
        raise PropertyFailed(Counterexample("robust", T, None, None, "an answer", _got(exc),
                                            str(exc).splitlines()[0])) from None
    unset = (int(Warn.UNREACH), int(Warn.CNFG), int(Warn.NO_INVKIN))
    for k in range(a.configs):
        if a.warnings[k] in unset:  # their joints may be left unset (NaN)
            continue
        if not np.all(np.isfinite(a.q[k])):
            raise PropertyFailed(Counterexample("robust", T, None, k, "finite joints",
                                                "NaN or inf", "", {"q_config": a.q[k]}))
    if not (np.array_equal(a.q, b.q, equal_nan=True) and np.array_equal(a.warnings,
                                                                      b.warnings)):
        raise PropertyFailed(Counterexample("robust", T, None, None,
                                            "the same answer for the same input",
                                            "two different answers", "hidden state?"))


def _got(exc: ErDvlpError) -> str:
    """What a failed call gave: "an error", or a C plugin's "crashed: SIGSEGV" ..."""
    return exc.reason if isinstance(exc, PluginCrashError) else "an error"


def _robust_strategy(host: Host) -> st.SearchStrategy[Any]:
    reach = _reachable(host).map(lambda e: e[1])
    return st.one_of(reach, ers.random_frames(), ers.unreachable_targets(host.robot,
                                                                         host.forward))
