"""Property-based conformance kit: find a kinematics plugin's bugs, each shrunk to one
joint vector and one configuration.

>>> from er_dvlp.testing import check_kinematics
>>> report = check_kinematics("tutorial/robots/kr125_dh.toml", 11, examples=20)
>>> report.passed
True

``check_kinematics`` runs every property of :data:`PROPERTIES` with Hypothesis (or the
ones named), ``er-dvlp check`` is its command line, and the pytest plugin
(``pytest --er-robot FILE --er-kin N``) turns them into parametrized tests. The
Hypothesis profiles ``quick`` (25 examples), ``ci`` (100) and ``thorough`` (1000) are
registered on import.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, Phase, given, seed, settings
from hypothesis.errors import FlakyFailure, Unsatisfiable

from ..host import Host
from ..robot import Robot
from . import strategies
from .properties import PROPERTIES, Counterexample, Property, PropertyFailed, Tolerance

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
    "register_profiles",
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


@dataclass
class PropertyResult:
    name: str
    description: str
    passed: bool
    examples: int = 0
    skipped: str = ""
    counterexample: Counterexample | None = None
    seconds: float = 0.0


@dataclass
class CheckReport:
    robot: Robot
    number: int
    seed: int
    examples: int
    plugins: tuple[str, ...]
    results: list[PropertyResult] = field(default_factory=list)
    robot_path: Path | None = None

    @property
    def passed(self) -> bool:
        return all(r.passed for r in self.results)

    @property
    def failures(self) -> list[PropertyResult]:
        return [r for r in self.results if not r.passed]


Progress = Callable[[str, int, int], None]


def run_property(host: Host, number: int, prop: Property, examples: int = 100,
                 seed_: int = 0, tol: Tolerance | None = None,
                 progress: Progress | None = None) -> PropertyResult:
    """Run one property with Hypothesis; the counterexample is the shrunk one."""
    tol = tol or Tolerance()
    holder: dict[str, Any] = {"n": 0}
    strategy = prop.strategy(host)

    @settings(max_examples=examples, database=None, deadline=None, derandomize=False,
              phases=[Phase.explicit, Phase.generate, Phase.shrink], print_blob=False,
              suppress_health_check=list(HealthCheck), report_multiple_bugs=False)
    @seed(seed_)
    @given(strategy)
    def run(example: Any) -> None:
        holder["n"] += 1
        if progress is not None:
            progress(prop.name, min(holder["n"], examples), examples)
        try:
            prop.check(host, number, example, tol)
        except PropertyFailed as exc:
            holder["cx"] = exc.cx
            raise

    t0 = time.perf_counter()
    result = PropertyResult(prop.name, prop.description, True)
    try:
        run()
    except PropertyFailed as exc:
        result.passed = False
        result.counterexample = holder.get("cx", exc.cx)
    except Unsatisfiable:
        result.skipped = "no example applies to this robot or solver"
    except FlakyFailure as exc:  # the same input gave different answers
        result.passed = False
        cx = holder.get("cx")
        result.counterexample = Counterexample(
            prop.name, cx.target if cx else np.eye(4), cx.q if cx else None,
            cx.config if cx else None, "the same answer when the example is replayed",
            "a different one", f"hidden state in the plugin or the host? ({exc})")
    result.examples = holder["n"]
    result.seconds = time.perf_counter() - t0
    return result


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
) -> CheckReport:
    """Check the inverse kinematics on slot ``kin`` (default: the robot file's) against
    every property. ``examples`` per property; ``seed`` makes the run repeatable."""
    host = Host(robot, plugins=plugins, entry_points=entry_points)
    number = host.entry(kin).slot
    names = list(properties) if properties else list(PROPERTIES)
    unknown = [n for n in names if n not in PROPERTIES]
    if unknown:
        from ..errors import ErDvlpError

        raise ErDvlpError(f"unknown properties {unknown}; known: {', '.join(PROPERTIES)}")
    report = CheckReport(host.robot, number, seed, examples,
                         tuple(str(p) for p in plugins), robot_path=host.robot.path)
    for name in names:
        result = run_property(host, number, PROPERTIES[name], examples, seed, tol, progress)
        report.results.append(result)
        if stop_on_failure and not result.passed:
            break
    return report




def format_report(report: CheckReport, command: str | None = None) -> str:
    """A table of the properties, then every counterexample in deg/mm with the commands
    that reproduce it."""
    from .._format import fmt_vec, joints_to_user, pose_to_user
    from ..warnings import Warn  # noqa: F401  (names in counterexamples)

    r = report.robot
    lines = [f"{r.name}: slot {report.number}, {report.examples} examples per property, "
             f"seed {report.seed}", ""]
    w = max(len(x.name) for x in report.results)
    for res in report.results:
        state = "skipped" if res.skipped else ("passed" if res.passed else "FAILED")
        note = f"  ({res.skipped})" if res.skipped else ""
        lines.append(f"  {res.name:<{w}}  {state:<7} {res.examples:>5} examples "
                     f"{res.seconds:6.2f} s{note}")
    passed = sum(1 for x in report.results if x.passed)
    lines.append("")
    lines.append(f"{passed} passed, {len(report.results) - passed} failed")
    for res in report.failures:
        cx = res.counterexample
        if cx is None:
            continue
        lines += ["", f"counterexample for {res.name}: {res.description}"]
        if cx.q is not None:
            lines.append(f"  joints (deg/mm):     {fmt_vec(joints_to_user(r, cx.q), 9, 4)}")
        pose = pose_to_user(cx.target)
        lines.append(f"  target X Y Z A B C:  {fmt_vec(pose, 9, 4)}")
        if cx.config is not None:
            lines.append(f"  configuration:       {cx.config}")
        if "q_config" in cx.extra:
            lines.append("  its joints (deg/mm): "
                         f"{fmt_vec(joints_to_user(r, cx.extra['q_config']), 9, 4)}")
        lines.append(f"  expected:            {cx.expected}")
        lines.append(f"  got:                 {cx.got}")
        if cx.error:
            lines.append(f"  error:               {cx.error}")
        plug = " ".join(f"--plugins {p}" for p in report.plugins)
        robot = str(report.robot_path) if report.robot_path else "ROBOT.toml"
        lines.append("  reproduce:           er-dvlp ik " + robot + " --pose " +
                     " ".join(f"{v:.6f}" for v in pose) + f" --kin {report.number}" +
                     (f" {plug}" if plug else ""))
        if command:
            lines.append(f"                       {command}")
    return "\n".join(lines)
