"""The path properties: labels that stay put along a continuous path, straight TCP
traces. Units: rad and mm."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..errors import ErDvlpError
from ..host import Host
from ..warnings import Warn
from . import _tolerance as tp
from . import strategies as ers
from ._base import (
    Array,
    Counterexample,
    PropertyFailed,
    _joint_diff,
    _singular,
    _singular_measure,
    _size,
    _solve,
    assume,
    profile_of,
)
from ._tolerance import Tolerance

__all__ = ["stable_labels", "straight_trace", "tracks_path"]


def stable_labels(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, dq = ex
    path = q + np.linspace(0.0, 1.0, 12)[:, None] * dq
    r = host.robot
    assume(bool(np.all(r.within_range(path))))
    # no singularity on the path, nor between its points (det J keeps its sign)
    dets = [_singular_measure(host, p) for p in path]
    assume(all(abs(x) > 1e-3 for x in dets) and len({np.sign(x) for x in dets}) == 1)
    res = [_solve(host, number, host.forward(p), "stable-labels", p) for p in path]
    size = _size(host)
    label_of = profile_of(host, number).label_of
    for k in range(res[0].configs):
        ws = [x.warnings[k] for x in res]
        if not all(w in (int(Warn.OK),) for w in ws):
            continue
        if label_of is not None:
            for i, x in enumerate(res):
                _label_means(host, number, label_of, k, x.q[k], path[i])
        for i in range(1, len(res)):
            step = _step(host, res[i].q[k], res[i - 1].q[k], size)
            if step > tol.step_rad and not _continuous(host, number, k, path[i - 1],
                                                        res[i - 1].q[k], path[i],
                                                        res[i].q[k], tol, size):
                raise PropertyFailed(Counterexample(
                    "stable-labels", host.forward(path[i]), path[i], k,
                    f"configuration {k} moves continuously between neighbouring targets",
                    f"it jumps by {step:.3g} rad, and halving the step {BISECTIONS} times "
                    "does not make the jump smaller",
                    "the configuration's label changes along a continuous path"
                    + ("" if label_of is not None else
                       " (a label that must flip at a regular pose, where its own "
                       "defining quantity vanishes, is declared with "
                       "SolverProfile(label_of=...): er-dvlp docs testing)"),
                    {"q_before": res[i - 1].q[k], "q_config": res[i].q[k],
                     "T_before": host.forward(path[i - 1])}))


BISECTIONS = 10


def _step(host: Host, a: Array, b: Array, size: float) -> float:
    r = host.robot
    d = np.where(r.rotary, np.abs(np.angle(np.exp(1j * (a - b)))), np.abs(a - b) / size)
    return float(d.max())  # a linear joint's step per unit of the robot's size


def _continuous(host: Host, number: int, k: int, pa: Array, qa: Array, pb: Array,
                qb: Array, tol: Tolerance, size: float, depth: int = BISECTIONS) -> bool:
    """Is configuration k continuous from a to b? Fast motion (next to a singularity)
    shrinks when the step is halved; a label swap stays a jump at any resolution. A jump
    that stays where the configuration is at a singularity of its own is no swap: labels
    such as 'no flip' (sin q5 >= 0) change there by definition."""
    if _step(host, qa, qb, size) <= tol.step_rad:
        return True
    if depth == 0:
        return _singular(host, qa, 1e-3) or _singular(host, qb, 1e-3) or \
            _declared_flip(host, number, k, qa, pb, qb, tol, size)
    pm = 0.5 * (pa + pb)
    res = _solve(host, number, host.forward(pm), "stable-labels", pm)
    if res.warnings[k] != Warn.OK:
        return True  # the configuration leaves its OK region in between: no verdict
    qm = res.q[k]
    return (_continuous(host, number, k, pa, qa, pm, qm, tol, size, depth - 1)
            and _continuous(host, number, k, pm, qm, pb, qb, tol, size, depth - 1))


def _label(label_of: Any, host: Host, q: Array) -> int | None:
    """``label_of(robot, q)``, None where it is undefined: on the boundary between two
    labels (a step of 1e-7 rad or mm on some axis changes it) or where it raises."""
    try:
        lab = int(label_of(host.robot, q))
        for i in range(len(q)):
            for h in (-1e-7, 1e-7):
                e = q.copy()
                e[i] += h
                if int(label_of(host.robot, e)) != lab:
                    return None
    except Exception:
        return None
    return lab


def _label_means(host: Host, number: int, label_of: Any, k: int, q: Array,
                 qt: Array) -> None:
    """A declared ``label_of`` means something: configuration k's joints carry label k,
    and turning axis 1 alone (the whole arm about it) changes no label: a label is a
    property of the arm's shape, not of where it points (a label taken from the sign of
    a base coordinate, which trades places on a regular plane, fails here)."""
    lab = _label(label_of, host, q)
    if lab is None:
        return
    T = host.forward(qt)
    if lab != k:
        raise PropertyFailed(Counterexample(
            "stable-labels", T, qt, k, f"configuration {k}'s joints carry label {k} by "
            "the plugin's own label_of", f"label_of says {lab}",
            "the configuration's joints do not carry its label (labels swapped?)",
            {"q_config": q, "miss": 1.0}))
    if not host.robot.rotary[0]:
        return
    for turn in (np.pi / 2, np.pi, -np.pi / 2):
        e = q.copy()
        e[0] += turn
        other = _label(label_of, host, e)
        if other is not None and other != lab:
            raise PropertyFailed(Counterexample(
                "stable-labels", T, qt, k, "the same label when only axis 1 turns "
                "(a label is a property of the arm's shape)",
                f"label_of says {other} with axis 1 turned by {np.degrees(turn):g} deg",
                "the plugin's label_of depends on where the arm points: its labels trade "
                "places on a regular plane through axis 1", {"q_config": q, "miss": 1.0}))


def _declared_flip(host: Host, number: int, k: int, qa: Array, pb: Array, qb: Array,
                   tol: Tolerance, size: float) -> bool:
    """A jump of configuration k from qa to qb (neighbouring targets, bisected to a
    step too small for a jump) that the plugin declares: the branch through qa goes on
    at pb as another configuration j whose label, by the plugin's ``label_of``, is j,
    while qa carried k: the label's own defining quantity changed sign there (a 5-axis
    arm's "front" where the wrist point crosses axis 1). False without label_of."""
    label_of = profile_of(host, number).label_of
    if label_of is None or _label(label_of, host, qa) not in (k, None):
        return False  # (None: qa lies on the boundary itself)
    res = _solve(host, number, host.forward(pb), "stable-labels", pb)
    for j in range(res.configs):
        if j == k or res.warnings[j] != Warn.OK:
            continue
        if _step(host, res.q[j], qa, size) <= tol.step_rad and \
                _label(label_of, host, res.q[j]) in (j, None):
            return _label(label_of, host, qb) in (k, None)
    return False


def tracks_path(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    """A solver that starts from the current joints follows a continuous path: standing
    at the path's first joints, each next target is OK and its answer a small step
    from the last (the robot moved to each answer in turn)."""
    q, dq = ex
    path = q + np.linspace(0.0, 1.0, 12)[:, None] * dq
    r = host.robot
    assume(bool(np.all(r.within_range(path))))
    assume(bool(np.all(tp.singularity(host, path) > 1e-3)))  # any Jacobian shape
    size = _size(host)
    host.move_to(path[0])
    prev = path[0]
    for i in range(1, len(path)):
        T = host.forward(path[i])
        res = _solve(host, number, T, "tracks-path", path[i], fresh=True)
        if res.warnings[0] != Warn.OK:
            raise PropertyFailed(Counterexample(
                "tracks-path", T, path[i], 0, "OK from the answer to the previous target",
                f"{Warn(int(res.warnings[0])).label}", "the solver loses a continuous path "
                "from where the robot stands", {"q_before": prev, "T_before":
                                                 host.forward(path[i - 1]), "miss": 1.0}))
        step = _step(host, res.q[0], prev, size)
        if step > tol.step_rad:
            raise PropertyFailed(Counterexample(
                "tracks-path", T, path[i], 0, "a small step from the answer to the previous "
                f"target (at most {tol.step_rad:g} rad)", f"it jumps by {step:.3g} rad",
                "the solver leaves the solution next to where the robot stands",
                {"q_before": prev, "q_config": res.q[0], "miss": step,
                 "T_before": host.forward(path[i - 1])}))
        prev = res.q[0]
        host.move_to(prev, allow_outside=True)


def _stable_strategy(host: Host) -> st.SearchStrategy[Any]:
    """Paths ``(q, dq)``: random short ones, biased toward zero and the range ends, and
    (one in three) sweeps of axis 1 across a plane x = 0 or y = 0 of the base, where the
    TIP (and a wrist point near it) crosses a coordinate plane: a label taken from the
    sign of a coordinate (no singularity there) trades places on such a path; and (one
    in six) paths that carry a wrist point or the TIP across axis 1 (straight above the
    base), where a label taken from the side of axis 1 flips."""
    r = host.robot
    span = np.where(r.rotary, 0.3, 30.0)
    step = st.tuples(*[st.floats(-float(s), float(s)) for s in span]).map(np.array)
    plain = st.tuples(ers.joint_vectors(r), step)
    if r.dofs < 2 or not r.rotary[0] or r.kinematics == "plugin":
        return plain

    @st.composite
    def across(draw: st.DrawFn) -> Any:
        q = draw(ers.joint_vectors(r, ends_bias=False))
        quarter = draw(st.integers(0, 3))
        half = draw(st.floats(0.05, 0.3))
        q0 = _azimuth_shift(host, q, quarter * np.pi / 2)
        assume(q0 is not None)
        dq = np.zeros(r.dofs)
        dq[0] = 2 * half
        q0 = q0.copy()
        q0[0] -= half
        return q0, dq

    # and one in six carries a wrist point or the TIP across axis 1 (straight above
    # the base): a label taken from the side of axis 1 flips there
    return st.one_of(plain, plain, across(), plain, across(), ers.axis_one_crossings(r, host))


def _azimuth_shift(host: Host, q: Array, azimuth: float) -> Array | None:
    """``q`` with axis 1 turned so that the TIP's azimuth about the base z axis is
    ``azimuth`` (0: on the x axis' plane y = 0, pi/2: on x = 0), or None when axis 1
    does not turn the TIP about base z (or the TIP lies on it)."""
    T0 = host.forward(q)
    qb = q.copy()
    qb[0] += 1e-3
    T1 = host.forward(qb)
    p0, p1 = T0[:3, 3] - host.robot.base[:3, 3], T1[:3, 3] - host.robot.base[:3, 3]
    if np.hypot(p0[0], p0[1]) < 1.0:
        return None
    d = float(np.angle(np.exp(1j * (np.arctan2(p1[1], p1[0]) - np.arctan2(p0[1], p0[0])))))
    if abs(abs(d) - 1e-3) > 1e-6 or abs(p1[2] - p0[2]) > 1e-6:
        return None  # axis 1 is not the base's z axis
    out = q.copy()
    out[0] += (azimuth - np.arctan2(p0[1], p0[0])) / (d / 1e-3)
    out[0] = float(np.angle(np.exp(1j * out[0])))
    return out


def straight_trace(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, axis, frame = ex
    r = host.robot
    assume(r.kinematics != "plugin" and not _singular(host, q, 1e-2))
    assume(bool(r.within_range(q)))
    if not profile_of(host, number).uses_current_joints:  # the jog starts at q anyway
        res = _solve(host, number, host.forward(q), "straight-trace", q)
        match = (_joint_diff(host, res.q, q) < tp.joint_match(host, tol, q)) & \
            (res.warnings == Warn.OK)
        assume(bool(match.any()))
    d = np.zeros(3)
    d[axis] = 20.0  # mm
    host.move_to(q)
    try:
        tr = host.jog_tcp(*d, frame=frame, steps=5, passes=2, number=number)
    except ErDvlpError as exc:
        raise PropertyFailed(Counterexample("straight-trace", host.forward(q), q, None,
                                            "a trace", "an error", str(exc))) from None
    assume(not tr.failed)
    if tr.straightness > tol.trace_mm or tr.drift > tol.trace_mm:
        raise PropertyFailed(Counterexample(
            "straight-trace", host.forward(q), q, tr.config,
            f"a straight TCP trace along {frame} {'xyz'[axis]} (within {tol.trace_mm:g} mm)",
            f"deviation {tr.straightness:.3g} mm, drift {tr.drift:.3g} mm",
            "the inverse does not follow the line", {"points": tr.points}))


def _trace_strategy(host: Host) -> st.SearchStrategy[Any]:
    return st.tuples(ers.joint_vectors(host.robot, ends_bias=False), st.integers(0, 2),
                     st.sampled_from(["world", "tool"]))

