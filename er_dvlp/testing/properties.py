"""The conformance properties of an inverse kinematics, each a named check.

A check takes the host, the slot, one generated example and the tolerances, and raises
:class:`PropertyFailed` with a :class:`Counterexample` when the property does not hold.
Examples a property does not apply to are rejected with ``hypothesis.assume``.
"""

import dataclasses
from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..frames import travel_range_alternative
from ..hookspecs import ALL_SOLUTIONS, CLOSED_FORM, NUMERICAL
from ..host import Host
from ..warnings import Warn
from . import _tolerance as tp
from . import strategies as ers
from ._base import (
    ANSWERS,
    FRAMES,
    FULL_CONFIGS,
    REACHED,
    SWEEPING,
    Array,
    Counterexample,
    NotApplicable,
    Property,
    PropertyFailed,
    _joint_diff,
    _pose_error,
    _position_only,
    _reachable,
    _singular,
    _solve,
    _warns,
    assume,
    brute_force,
    label,
    profile_of,
)
from ._near import near_path
from ._numeric import _nearby_strategy, _robust_strategy, converges_nearby, robust
from ._paths import (
    _stable_strategy,
    _trace_strategy,
    stable_labels,
    straight_trace,
    tracks_path,
)
from ._tolerance import Tolerance

__all__ = ["ANSWERS", "FRAMES", "PROPERTIES", "SWEEPING", "Counterexample", "NotApplicable",
           "Property", "PropertyFailed", "Tolerance", "assume", "label"]

# --- the checks --------------------------------------------------------------------


def _ok_means_reached(host: Host, number: int, T: Array, q: Array | None, name: str,
                      tol: Tolerance, why: str) -> None:
    """Every configuration marked OK reproduces T (positions only for 3-axis robots);
    so does every one marked SWE Exceed (its joints reach the target, only outside a
    range), and every one marked Singular (or SWE Exceed at a singular configuration)
    within ``_tolerance.singular_allowance`` (1e-5 x size mm, 1e-5 rad) wherever it lies:
    Singular is no free pass."""
    res = _solve(host, number, T, name, q)
    marked = (int(Warn.OK), int(Warn.SWE_EXCEED), int(Warn.SINGULAR))
    for k, w in enumerate(res.warnings.tolist()):
        if w not in marked or (w != int(Warn.OK) and not np.all(np.isfinite(res.q[k]))):
            continue  # (joints of a Singular or SWE Exceed left unset: robust's business)
        dp, da = _pose_error(host, res.q[k], T)
        if dp <= tol.mm and (_position_only(host) or da <= tol.rad):
            continue
        mm, rad, at = tp.ok_allowance(host, tol, res.q[k], q)
        measured = at is not None  # the configuration (or the target's joints) is singular
        # Singular, or SWE Exceed at a singular configuration (SWE Exceed outranks the
        # Singular flag it would carry inside the ranges): the flagged allowance
        if (w == int(Warn.SINGULAR) or (w == int(Warn.SWE_EXCEED) and measured)) \
                and not tol.strict:
            (mm, rad), at = tp.singular_allowance(host, tol), at if measured else res.q[k]
        band = at is not None
        flag = Warn(w).label
        if dp <= mm and (_position_only(host) or da <= rad):
            continue  # inside the singular band: a precision miss
        if band and (dp > 1e3 * mm or (not _position_only(host) and da > 1e3 * rad)):
            mm, rad, band = tol.mm, tol.rad, False  # no precision miss: a plain bug
        hint = tp.singular_hint(host, at, tol) if band and measured and w == int(Warn.OK) \
            else ""
        if tol.strict and not band:
            m2, r2, at2 = tp.ok_allowance(host, dataclasses.replace(tol, strict=False),
                                          res.q[k], q)
            if at2 is not None and dp <= m2 and (_position_only(host) or da <= r2):
                hint = "inside the singular band: it passes without --strict"
        raise PropertyFailed(Counterexample(
            name, T, q, k, f"FK(q_{k}) = target within {mm:g} mm / {rad:g} rad"
            + (" (the singular band's bound)" if band else ""),
            f"{flag}, {dp:.3g} mm / {da:.3g} rad off",
            f"{label(host, number, k)} is marked {flag} but misses {why}"
            + (f"; {hint}" if hint else ""), {"q_config": res.q[k], "miss": dp}))


def ok_reaches_target(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, T = ex
    _ok_means_reached(host, number, T, q, "ok-reaches-target", tol, "the target")


def ok_on_any_target(host: Host, number: int, T: Array, tol: Tolerance) -> None:
    """OK means reached, for any target: a frame at random in and around the workspace."""
    _ok_means_reached(host, number, T, None, "ok-on-any-target", tol,
                      "a target it does not reach (it needs a warning)")


def _any_target(host: Host) -> st.SearchStrategy[Any]:
    r = host.robot
    reach = ers._reach(r, host.forward)

    @st.composite
    def around(draw: st.DrawFn) -> Array:  # anywhere in and around the workspace
        T = draw(ers.random_frames(extent=1.0))
        d = draw(st.tuples(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(-1.2, 1.2)))
        T[:3, 3] = r.base[:3, 3] + reach * np.array(d)
        return T

    @st.composite
    def turned(draw: st.DrawFn) -> Array:  # a reachable point, any orientation
        q = draw(ers.joint_vectors(r))
        T = np.array(host.forward(q))
        T[:3, :3] = draw(ers.rotations())
        return T

    return st.one_of(turned(), around())


def original_among_ok(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, T = ex
    full = declared_configs(host)
    e = host.entry(number)
    assume(full is not None and e.configs >= full)
    assume(bool(host.robot.within_range(q)) and not _singular(host, q, tp.singular_below(tol)))
    res = _solve(host, number, T, "original-among-ok", q)
    d = _joint_diff(host, res.q, q)
    good = np.isin(res.warnings, [int(Warn.OK), int(Warn.SINGULAR)])
    if not tol.strict and tp.near_limit(host.robot, q, tol):  # limit band: SWE Exceed too
        good |= res.warnings == int(Warn.SWE_EXCEED)
    if not np.any((d < tp.joint_match(host, tol, q)) & good):
        finite = np.isfinite(d)
        if not finite.any():
            raise PropertyFailed(Counterexample(
                "original-among-ok", T, q, None, "the joints that made the target among "
                f"the OK configurations (the plugin claims {e.configs})", _warns(res),
                "a reachable target is called unreachable", {"miss": np.inf}))
        k = int(np.argmin(np.where(finite, d, np.inf)))
        why = "a configuration is missing or wrong"
        axes = tp.limit_axes(host.robot, q, tol)
        if axes and tol.strict:
            why += " (a joint lies in the limit band: it passes without --strict)"
        raise PropertyFailed(Counterexample(
            "original-among-ok", T, q, k, "the joints that made the target among the OK "
            f"configurations (the plugin claims {e.configs})",
            f"nearest is {label(host, number, k)}, {Warn(int(res.warnings[k])).label}, "
            f"{d[k]:.3g} away", why,
            {"q_config": res.q[k], "warnings": res.warnings.tolist(), "miss": float(d[k])}))


def declared_configs(host: Host) -> int | None:
    """The configuration count the robot has: its file's ``[inverse] configs`` when that
    declares more than one (any robot: a 5-axis arm with 4, a planar 2R arm with 2), else
    the full count of its kind (8 for 6 axes, 2 for 4, 4 for 3); None if unknown."""
    inv = host.robot.inverse
    if inv is not None and inv.configs > 1:
        return int(inv.configs)
    return FULL_CONFIGS.get(host.robot.dofs)


def distinct_configurations(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, T = ex
    assume(not _singular(host, q))
    res = _solve(host, number, T, "distinct-configurations", q)
    idx = [k for k, w in enumerate(res.warnings.tolist()) if w in REACHED]
    if len(idx) < 2:
        return
    Q = res.q[idx]
    same = _joint_diff(host, Q[:, None, :], Q[None, :, :]) < 1e-9  # every pair at once
    for i, a in enumerate(idx):
        for j in range(i + 1, len(idx)):
            b = idx[j]
            if same[i, j]:
                raise PropertyFailed(Counterexample(
                    "distinct-configurations", T, q, b, "every configuration different",
                    f"configurations {a} and {b} are the same joint vector",
                    "a sign (sign1, sign23, sign_ori) is not applied",
                    {"q_config": res.q[b]}))


def unreach_far(host: Host, number: int, T: Array, tol: Tolerance) -> None:
    res = _solve(host, number, T, "unreach-far")
    allowed = [int(Warn.UNREACH), int(Warn.CNFG), int(Warn.NO_INVKIN)]
    if not host.robot.rotary.all():
        allowed.append(int(Warn.SWE_EXCEED))  # a linear axis would reach it if longer
    bad = [k for k in range(res.configs) if res.warnings[k] not in allowed]
    if bad:
        k = bad[0]
        dp, _ = _pose_error(host, res.q[k], T)
        raise PropertyFailed(Counterexample(
            "unreach-far", T, None, k, "Unreach in every configuration",
            f"configuration {k} is {Warn(int(res.warnings[k])).label}",
            f"the target lies out of reach; the answer misses it by {dp:.3g} mm",
            {"q_config": res.q[k]}))


def never_unreach_reachable(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, T = ex
    assume(not _singular(host, q, tp.singular_below(tol)))
    _reached_somewhere(host, number, q, T, "never-unreach-reachable",
                       "a reachable target is called unreachable")


def _reached_somewhere(host: Host, number: int, q: Array, T: Array, name: str,
                       why: str) -> None:
    """Some configuration reaches T. A numerical solver may say Unreach where brute force
    (many starts) fails too: it promises one answer from where the robot stands."""
    res = _solve(host, number, T, name, q)
    if any(w in REACHED for w in res.warnings.tolist()):
        return
    if profile_of(host, number).numerical:
        s = brute_force(host, number, T, name)
        if s is None:
            return  # no start reaches it: nothing the solver could have found
        raise PropertyFailed(Counterexample(
            name, T, q, None, "Unreach only where brute force (many starts) also fails",
            _warns(res) + " from the current joints",
            "a reachable target is called unreachable, but a start at joints "
            f"{np.round(np.degrees(s), 4).tolist()} deg reaches it: the solver's own "
            "restarts miss it (more restarts or iterations?)", {"miss": 1.0, "start": s}))
    raise PropertyFailed(Counterexample(
        name, T, q, None, "at least one configuration reaching it", _warns(res), why,
        {"miss": 1.0}))


def never_unreach_singular(host: Host, number: int, q: Array, tol: Tolerance) -> None:
    """At a singular or special pose (stretched, folded, axes in line, multiples of
    90 deg, range ends) the joints' own target is reached in some configuration."""
    assume(bool(host.robot.within_range(q)))
    T = FRAMES.get(q.tobytes()) if FRAMES else None
    try:
        _reached_somewhere(host, number, q, host.forward(q) if T is None else T,
                           "never-unreach-singular",
                           "a reachable target at a singular or special pose is called "
                           "unreachable (a strict comparison on a quantity that is "
                           "exactly zero there? allow for rounding)")
    except PropertyFailed:
        if tol.strict or not _reach_band(host, number, q, tol):
            raise


def _reach_band(host: Host, number: int, q: Array, tol: Tolerance | None = None) -> bool:
    """The reach band: at a stretched or folded arm (an axis at an alignment angle) the
    target lies on the outer or inner reach, where a reach test may round either way.
    True when the arm bent by BEND rad at that axis is reached (no error but rounding).
    An axis counts as aligned within BEND / 10 (the alignment angles are found
    numerically, to about 1e-8 rad)."""
    from ._singular import alignments

    bend = tp.reach_bend(tol, BEND)
    for i, angles in enumerate(alignments(host)):
        if not any(abs(np.angle(np.exp(1j * (q[i] - a)))) < 0.1 * bend for a in angles):
            continue
        for sign in (1.0, -1.0):
            qb = q.copy()
            qb[i] += sign * bend
            if host.robot.within_range(qb) and np.isin(
                    _solve(host, number, host.forward(qb), "never-unreach-singular",
                           qb).warnings, REACHED).any():
                return True
    return False


#: the bend [rad] that moves a stretched or folded arm off its reach (reach band)
BEND = 1e-5


def swe_exactly(host: Host, number: int, ex: Any, tol: Tolerance) -> None:
    q, T = ex
    assume(not _singular(host, q))
    r = host.robot
    res = _solve(host, number, T, "swe-exactly", q)
    for k in range(res.configs):
        w = int(res.warnings[k])
        if w not in REACHED:
            continue
        dp, da = _pose_error(host, res.q[k], T)
        if dp > tol.mm or (not _position_only(host) and da > tol.rad):
            continue  # not a solution: ok-reaches-target judges it
        alt, inside = travel_range_alternative(res.q[k], r.lower, r.upper, r.rotary)
        outside = not bool(np.all(inside))
        if outside != (w == int(Warn.SWE_EXCEED)):
            if not tol.strict and (tp.near_limit(r, alt, tol) or tp.near_limit(r, res.q[k], tol)):
                continue  # the limit band: OK and SWE Exceed are both right
            i = int(np.flatnonzero(~np.asarray(inside))[0]) if outside else None
            why = "the joints lie inside the ranges"
            if i is not None:
                unit, f = ("deg", 180 / np.pi) if r.rotary[i] else ("mm", 1.0)
                why = (f"axis {i + 1} = {res.q[k][i] * f:.6g} {unit} lies outside its range "
                       f"[{r.lower[i] * f:.6g}, {r.upper[i] * f:.6g}] {unit}"
                       + (" with no +-360 alternative inside" if r.rotary[i] else ""))
            raise PropertyFailed(Counterexample(
                "swe-exactly", T, q, k,
                "SWE Exceed" if outside else "no SWE Exceed (inside the ranges)",
                f"{label(host, number, k)} {Warn(w).label}", why,
                {"q_config": res.q[k], "miss": 1.0}))


def _wide(host: Host) -> st.SearchStrategy[Any]:
    r = host.robot
    lo, hi = ers.sampling_box(r)
    span = hi - lo
    wider = r.replace(joints=tuple(
        dataclasses.replace(j, range=(float(a), float(b)))
        for j, a, b in zip(r.joints, lo - 0.3 * span, hi + 0.3 * span, strict=True)))
    return ers.joint_vectors(wider).map(lambda q: (q, host.forward(q)))


PROPERTIES: dict[str, Property] = {p.name: p for p in [
    Property("ok-reaches-target", "every configuration marked OK reproduces the target",
             _reachable, ok_reaches_target),
    Property("ok-on-any-target", "OK means reached for any target, in and around the "
             "workspace (an unreachable one must carry a warning)", _any_target,
             ok_on_any_target),
    Property("original-among-ok", "the joints that made a target are among the OK "
             "configurations (modulo 360 deg) when the plugin claims them all",
             _reachable, original_among_ok, (CLOSED_FORM, ALL_SOLUTIONS),
             "a numerical solver gives one answer, not every configuration"),
    Property("distinct-configurations", "the configurations are different joint vectors",
             _reachable, distinct_configurations, (CLOSED_FORM, ALL_SOLUTIONS),
             "a numerical solver gives one answer"),
    Property("stable-labels", "configuration k keeps its meaning along a continuous path",
             _stable_strategy, stable_labels, (CLOSED_FORM,),
             "a numerical solver has no configurations to label (tracks-path instead); "
             "an all-solutions solver's are its solutions in order, no labels"),
    Property("converges-nearby", "from start joints next to a solution, OK and near them",
             _nearby_strategy, converges_nearby, (NUMERICAL,),
             "a closed form does not start from the current joints"),
    Property("tracks-path", "from the current joints, OK and continuous along a path",
             _stable_strategy, tracks_path, (NUMERICAL,),
             "a closed form does not start from the current joints (stable-labels instead)"),
    Property("unreach-far", "Unreach for targets out of reach, nothing marked OK",
             lambda h: ers.unreachable_targets(h.robot, h.forward), unreach_far),
    Property("never-unreach-reachable", "a reachable target is never Unreach in every "
             "configuration", _reachable, never_unreach_reachable),
    Property("never-unreach-singular", "the target of joints at a singular or special "
             "pose is never Unreach in every configuration",
             lambda h: ers.singular_joint_vectors(h.robot, host=h), never_unreach_singular),
    Property("swe-exactly", "SWE Exceed exactly when a joint is outside its range and no "
             "+-360 alternative lies inside", _wide, swe_exactly),
    Property("robust", "no NaN or inf, no exception, the same answer twice, the target "
             "not mutated", _robust_strategy, robust),
    Property("straight-trace", "the TCP trace along world and tool x, y, z stays straight",
             _trace_strategy, straight_trace),
    Property("near-path", "along the same straight lines solved with near= the step before, "
             "the configuration stays the robot's own and the TCP follows the line",
             _trace_strategy, near_path, (CLOSED_FORM,),
             "a numerical solver has no configuration labels to keep (tracks-path instead); "
             "an all-solutions solver's configurations are no labels"),
]}
