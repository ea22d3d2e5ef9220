"""Property-based conformance kit: find a kinematics plugin's bugs, each shrunk to one
joint vector and one configuration.

>>> from er_dvlp.testing import check_kinematics
>>> report = check_kinematics("tutorial/robots/kr125_dh.toml", 11, examples=20, sweep=500)
>>> report.passed
True

``check_kinematics`` runs every property of :data:`PROPERTIES` with Hypothesis (or the
ones named), ``er-dvlp check`` is its command line, and the pytest plugin
(``pytest --er-robot FILE --er-kin N``) turns them into parametrized tests. The
Hypothesis profiles ``quick`` (25 examples), ``ci`` (100) and ``thorough`` (1000) are
registered on import.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, Phase, given, seed, settings
from hypothesis.errors import FlakyFailure, Unsatisfiable, UnsatisfiedAssumption

from ..errors import ErDvlpError
from ..host import Host
from ..robot import Robot
from . import _sweep, strategies
from ._base import profile_of, restore_home, set_home
from ._draws import STAGE, BudgetSpent, process_independent_draws, stage_seed
from ._report import CheckReport, PropertyResult, format_report, report_json
from ._sweep import SweepResult, shrink
from ._tolerance import Tolerance, for_plugin
from .properties import PROPERTIES, Counterexample, Property, PropertyFailed

__all__ = [
    "PROPERTIES",
    "CheckReport",
    "Counterexample",
    "Property",
    "PropertyFailed",
    "PropertyResult",
    "Tolerance",
    "check_kinematics",
    "format_report",
    "kit_tolerance",
    "register_profiles",
    "report_json",
    "strategies",
]


def register_profiles() -> None:
    """Hypothesis profiles ``quick``, ``ci`` and ``thorough`` (no deadline). ``ci`` is
    derandomised: the same examples on every run, so a red build is a real finding that
    reproduces; ``quick`` and ``thorough`` draw new examples each time."""
    quiet = [HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large]
    settings.register_profile("quick", max_examples=25, deadline=None,
                              suppress_health_check=quiet)
    settings.register_profile("ci", max_examples=100, deadline=None, derandomize=True,
                              suppress_health_check=quiet)
    settings.register_profile("thorough", max_examples=1000, deadline=None,
                              suppress_health_check=quiet)


register_profiles()


Progress = Callable[[str, int, int], None]


#: why a property may find no example it applies to (the "skipped" reason)
APPLIES = {
    "original-among-ok": "it needs a slot that claims every configuration (the robot "
                         "file's [inverse] configs, else 8 for 6 axes, 2 for 4, 4 for 3) "
                         "and joints away from singularities",
    "distinct-configurations": "it needs joints away from singularities",
    "stable-labels": "it needs paths inside the ranges that cross no singularity",
    "never-unreach-reachable": "it needs joints away from singularities",
    "never-unreach-singular": "it needs singular or special joints inside the ranges",
    "swe-exactly": "it needs joints away from singularities",
    "converges-nearby": "it needs joints inside the ranges away from singularities",
    "tracks-path": "it needs paths inside the ranges that cross no singularity",
    "straight-trace": "it needs a robot with a description (not a plugin robot), joints "
                      "inside the ranges away from singularities, and an OK answer that "
                      "matches them",
    "near-path": "it needs a robot with a description (not a plugin robot), joints inside "
                 "the ranges and a line that stays away from singularities, and an OK answer "
                 "that matches the joints",
}


def run_property(host: Host, number: int, prop: Property, examples: int = 100,
                 seed_: int = 0, tol: Tolerance | None = None,
                 progress: Progress | None = None,
                 swept: SweepResult | None = None) -> PropertyResult:
    """Run one property: its sweep verdict when ``swept`` has one (a sweep failure is
    already shrunk), else the Hypothesis search, whose failure is then shrunk further
    toward round joint values. Counts what was covered."""
    tol = tol or Tolerance()
    result = PropertyResult(prop.name, prop.description, True)
    kind = profile_of(host, number).kind
    if kind not in prop.kinds:
        article = "an" if kind[0] in "aeiou" else "a"
        result.skipped = f"not for {article} {kind} solver: {prop.why_not}"
        return result
    if swept is not None:
        result.sweep = swept.applied.get(prop.name, 0)
        result.worst = swept.worst.get(prop.name)
        if prop.name in swept.failure:
            result.passed, result.found_in = False, "sweep"
            result.counterexample = swept.failure[prop.name]
            return result
    holder: dict[str, Any] = {"n": 0, "applied": 0}
    strategy = prop.strategy(host)

    def stage(seed_s: int) -> Callable[[], None]:
        """One Hypothesis run of :data:`STAGE` examples (the same schedule in every
        stage, whatever the budget) that the budget may end early."""

        @settings(max_examples=STAGE, database=None, deadline=None,
                  derandomize=False, phases=[Phase.explicit, Phase.generate, Phase.shrink],
                  print_blob=False, suppress_health_check=list(HealthCheck),
                  report_multiple_bugs=False, backend="hypothesis")
        @seed(seed_s)
        @given(strategy)
        def run(example: Any) -> None:
            restore_home(host)  # the same start joints on every example and every replay
            holder["n"] += 1
            if progress is not None:
                progress(prop.name, min(holder["n"], examples), examples)
            try:
                prop.check(host, number, example, tol)
            except PropertyFailed as exc:
                holder["applied"] += 1
                holder["cx"] = exc.cx
                miss = float(exc.cx.extra.get("miss", 0.0))
                worst = result.worst
                if worst is None or miss > float(worst.extra.get("miss", 0.0)):
                    result.worst = exc.cx
                raise
            except UnsatisfiedAssumption:
                raise
            holder["applied"] += 1
            if holder["applied"] >= examples and "cx" not in holder:
                raise BudgetSpent  # (never while a failure shrinks)

        return run  # type: ignore[no-any-return]

    t0 = time.perf_counter()
    try:
        with process_independent_draws():  # the same examples in any process
            for s in range(-(-examples // STAGE)):  # a larger budget: further stages
                before = holder["applied"]
                try:
                    stage(stage_seed(seed_, s))()
                except BudgetSpent:
                    break  # every example of the budget applied and passed
                except Unsatisfiable:
                    if holder["applied"]:
                        break  # a later stage found nothing more
                    raise
                if holder["applied"] - before < STAGE:
                    break  # Hypothesis found no more examples that apply
    except PropertyFailed as exc:
        result.passed, result.found_in = False, "search"
        cx = holder.get("cx", exc.cx)
        result.counterexample = shrink(host, number, prop.name, cx, tol)
    except Unsatisfiable:
        if not result.sweep:
            result.skipped = ("no example applies: " + APPLIES[prop.name]
                              if prop.name in APPLIES else "no example applies")
    except FlakyFailure as exc:  # the same input gave different answers
        result.passed, result.found_in = False, "search"
        cx = holder.get("cx")
        result.counterexample = Counterexample(
            prop.name, cx.target if cx else np.eye(4), cx.q if cx else None,
            cx.config if cx else None, "the same answer when the example is replayed",
            "a different one", f"hidden state in the plugin or the host? ({exc})")
    result.examples = holder["applied"]
    result.tried = holder["n"]
    result.seconds = time.perf_counter() - t0
    return result


def kit_tolerance(host: Host, number: int, tol: Tolerance | None = None,
                  strict: bool = False) -> Tolerance:
    """The tolerances of a check of slot ``number``: ``tol`` when given, else the
    solver's own declared tolerance (its :class:`~er_dvlp.SolverProfile`; a hair more,
    1e-9 of it, so that a miss the solver judged inside its bound by its own forward
    kinematics is not refused for the last bit), else the kit's 1e-6 mm / 1e-6 rad. A
    numerical solver's TCP trace may deviate by twice its tolerance (each point lies
    anywhere within it). ``strict``: no bands (with the declared tolerance)."""
    profile = profile_of(host, number)
    if tol is None:
        declared = profile.tolerance_for(host.robot)
        tol = Tolerance(strict=strict) if declared is None else Tolerance(
            mm=declared[0] * (1 + 1e-9), rad=declared[1] * (1 + 1e-9), strict=strict)
    if profile.numerical and tol.trace_mm < 2 * tol.mm:
        tol = dataclasses.replace(tol, trace_mm=2 * tol.mm)
    return tol


def check_kinematics(
    robot: Robot | str | Path,
    kin: int | None = None,
    plugins: Sequence[str | Path] = (),
    *,
    examples: int = 100,
    seed: int = 0,
    tol: Tolerance | None = None,
    properties: Sequence[str] | None = None,
    entry_points: bool | None = None,
    progress: Progress | None = None,
    stop_on_failure: bool = False,
    sweep: int = 10000,
    sweep_special: int | None = None,
    flags: Sequence[str] = (),
    strict: bool = False,
) -> CheckReport:
    """Check the inverse kinematics on slot ``kin`` (default: the robot file's) against
    every property: first the sweep (``sweep`` random joint vectors in the ranges and
    ``sweep_special`` at singular and special poses, default a tenth of ``sweep``), then
    ``examples`` Hypothesis examples per property not failed by it; ``seed`` makes the
    run repeatable. ``tol``: default the solver's declared tolerance (its
    :class:`~er_dvlp.SolverProfile`), else 1e-6 mm / 1e-6 rad; ``strict`` turns the bands
    off when ``tol`` is not given. ``flags``: the command-line flags of the run
    (reproduce lines).
    Ctrl-C ends the run with ``report.interrupted`` and the partial results."""
    if isinstance(examples, bool) or not isinstance(examples, int) or examples < 0:
        raise ErDvlpError(f"examples must be a whole number >= 0, got {examples!r}")
    host = Host(robot, plugins=plugins, entry_points=entry_points)
    number = host.entry(kin).slot
    tol = for_plugin(host, number, kit_tolerance(host, number, tol, strict))  # C: float
    set_home(host)
    names = list(properties) if properties else list(PROPERTIES)
    unknown = [n for n in names if n not in PROPERTIES]
    if unknown:
        raise ErDvlpError(f"unknown properties {unknown}; known: {', '.join(PROPERTIES)}")
    if not flags:  # the Python API: the reproduce lines still name the plugins
        flags = [f"--plugins {p}" for p in plugins]
        if entry_points is False:
            flags.append("--no-entry-points")
    report = CheckReport(host.robot, number, seed, examples,
                         tuple(str(p) for p in plugins), robot_path=host.robot.path,
                         flags=tuple(flags), tolerance=tol)
    try:
        special = sweep // 10 if sweep_special is None else sweep_special
        swept = _sweep.sweep(host, number, names, tol, random=sweep, special=special,
                             seed=seed, progress=progress)
        report.sweep_targets, report.sweep_seconds = swept.targets, swept.seconds
        for name in names:
            result = run_property(host, number, PROPERTIES[name], examples, seed, tol,
                                  progress, swept)
            report.results.append(result)
            if stop_on_failure and not result.passed:
                break
    except KeyboardInterrupt:
        report.interrupted = True
    return report
