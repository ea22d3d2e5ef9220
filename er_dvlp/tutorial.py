"""The report's tutorial as runnable stages: ``er-dvlp tutorial list | run | diff``.

Each series is a folder ``tutorial/<name>/`` of stage files ``stage_NN.py`` (plugins,
EASY-ROB style) and the robot files they name in their docstring (``Robot file: X.toml``);
the docstring's ``Adds:`` line says what the stage adds. Nothing here knows the math:
the runner loads a stage into its slot with its robot, solves sample targets and checks
every configuration marked OK against the forward kinematics.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ._shipped import shipped
from .errors import ErDvlpError
from .formats import load_robot
from .frames import invT, rotation_angle
from .host import Host
from .warnings import WARN_CNFG, WARN_NO_INVKIN, WARN_OK, WARN_SINGULAR, WARN_SWE_EXCEED, Warn

__all__ = ["SERIES", "SLOTS", "TUTORIAL", "Stage", "StageRun", "TargetRun", "diff_stage",
           "format_run", "run_stage", "stages"]

TUTORIAL = shipped("tutorial")
SERIES = {
    "kuka-universal": "KUKA KR 125/2, universal parameters (inv_kin_user_9, slot 10)",
    "kuka-dh": "KUKA KR 125/2, DH parameters (inv_kin_user_10, slot 11)",
    "scara-universal": "Bosch turbo SCARA SR6, universal parameters (inv_kin_user_11, slot 12)",
    "scara-dh": "Bosch turbo SCARA SR6, DH parameters (inv_kin_user_12, slot 13)",
}
#: The slot every stage of a series registers (its ``SLOT``).
SLOTS = {"kuka-universal": 10, "kuka-dh": 11, "scara-universal": 12, "scara-dh": 13}
#: Tolerances of the round-trip check of every configuration flagged reached.
TOL_MM = 1e-6
TOL_RAD = 1e-6
#: The warnings that say "reached": each such configuration must reproduce its target.
REACHED = (WARN_OK, WARN_SINGULAR, WARN_SWE_EXCEED)


class TutorialError(ErDvlpError):
    """Unknown series or stage, or a stage file without its header lines."""


@dataclass(frozen=True)
class Stage:
    series: str
    id: str
    path: Path
    robot: Path
    adds: str

    @property
    def previous(self) -> Path | None:
        p = self.path.with_name(f"stage_{int(self.id) - 1:02d}.py")
        return p if int(self.id) > 0 and p.exists() else None


def _folder(series: str) -> Path:
    if series not in SERIES:
        raise TutorialError(f"unknown series {series!r}; choose one of {', '.join(SERIES)}")
    return TUTORIAL / series


def stages(series: str) -> list[Stage]:
    """The stages of a series, in order."""
    folder = _folder(series)
    out = []
    for path in sorted(folder.glob("stage_*.py")):
        text = path.read_text(encoding="utf-8")
        adds = re.search(r"^Adds: (.*?)\.?$", text, re.M)
        robot = re.search(r"^Robot file: (\S+\.toml)", text, re.M)
        if not adds or not robot:
            raise TutorialError(f"{path}: the docstring needs 'Adds:' and 'Robot file:' lines")
        out.append(Stage(series, path.stem[6:], path, folder / robot.group(1), adds.group(1)))
    return out


def stage(series: str, stage_id: str) -> Stage:
    sid = f"{int(stage_id):02d}" if stage_id.isdigit() else stage_id
    for s in stages(series):
        if s.id == sid:
            return s
    have = ", ".join(s.id for s in stages(series))
    raise TutorialError(f"series {series!r} has no stage {stage_id!r}; stages: {have}")


@dataclass
class TargetRun:
    label: str
    target: NDArray[np.float64]
    q: NDArray[np.float64]
    warnings: NDArray[np.int64]
    errors_mm: list[float | None]
    errors_rad: list[float | None]
    misses: list[int]
    messages: list[str] = field(default_factory=list)  # the message window of this target


@dataclass
class StageRun:
    stage: Stage
    robot_path: Path
    robot_name: str
    slot: int
    position_only: bool
    solved_nothing: bool
    targets: list[TargetRun] = field(default_factory=list)
    plugins: tuple[Path, ...] = ()  # the user's own version of the stage, if given

    @property
    def messages(self) -> list[str]:
        """Every target's message window, each line prefixed with ``[target label]``."""
        return [f"[{t.label}] {m}" for t in self.targets for m in t.messages]

    @property
    def ok(self) -> bool:
        """False when a configuration flagged reached (OK, Singular, SWE Exceed) misses
        its target."""
        return not any(t.misses for t in self.targets)


def _samples(host: Host, slot: int) -> list[tuple[str, NDArray[np.float64]]]:
    """A regular target, one beyond a travel range, one out of reach, then further
    targets until every configuration has reached one (and for a robot with a tool, the
    regular target once more as a TCP tag). ``host`` holds the shipped (reference) stage:
    the samples of a stage are the same whatever version of it is being run."""
    r = host.robot
    lo = np.where(np.isfinite(r.lower), r.lower, np.where(r.rotary, -np.pi, -100.0))
    hi = np.where(np.isfinite(r.upper), r.upper, np.where(r.rotary, np.pi, 100.0))
    q = lo + 0.6 * (hi - lo)
    regular = host.forward(q)
    beyond = q.copy()
    beyond[1] = hi[1] + 0.05 * (hi[1] - lo[1])  # axis 2 past its limit, no +-360 alternative
    far = regular.copy()
    reach = float(np.linalg.norm(regular[:3, 3] - r.base[:3, 3])) + 1.0
    far[:3, 3] = r.base[:3, 3] + 3.0 * reach * np.array([1.0, 0.0, 0.0])
    far[2, 3] = regular[2, 3]
    out = [("regular target (FK of q in the ranges)", regular),
           ("beyond a travel range (axis 2 past its limit)", host.forward(beyond)),
           ("out of reach", far)]
    # one target reached from each configuration: a few seeded joint vectors, each kept
    # if a configuration reaches it that none of the targets before did
    res = host.inverse(regular, number=slot)
    covered = set(np.nonzero(res.warnings == WARN_OK)[0].tolist())
    rng = np.random.default_rng(0)
    for _ in range(40):
        if len(covered) == res.configs or bool(np.all(res.warnings == WARN_NO_INVKIN)):
            break
        T = host.forward(lo + rng.uniform(0.1, 0.9, r.dofs) * (hi - lo))
        ok = set(np.nonzero(host.inverse(T, number=slot).warnings == WARN_OK)[0].tolist())
        new = ok - covered
        if new:
            covered |= ok
            out.append((f"reached from configuration {', '.join(map(str, sorted(new)))}", T))
    if not np.allclose(r.tool, np.eye(4)):
        out.append(("TCP tag: the regular target, reached with the TCP", regular @ invT(r.tool)))
    return out


def run_stage(series: str, stage_id: str, robot: str | Path | None = None, *,
              plugins: Sequence[str | Path] = (),
              progress: Callable[[str, int, int], None] | None = None) -> StageRun:
    """Load the stage into its slot with its robot and solve the sample targets.

    ``plugins``: the user's own version of the stage (files or folders that register the
    stage's slot, :data:`SLOTS`), run instead of the shipped stage file with the same
    robot and samples. ``progress(phase, done, total)`` is called after each target.
    """
    st = stage(series, stage_id)
    rpath = Path(robot) if robot else st.robot
    if robot and not rpath.exists():  # a file of the stage's folder, or a shipped robot
        from ._format import resolve_robot

        near = st.path.parent / rpath
        rpath = near if near.exists() else resolve_robot(str(robot))
    rob = load_robot(rpath)
    own = tuple(Path(p) for p in plugins)
    host = Host(rob, plugins=list(own or [st.path]), entry_points=False, env=False)
    slot = SLOTS[series]
    user = sorted(e.slot for e in host.kinematics() if not e.builtin)
    if slot not in user:
        what = ", ".join(map(str, own)) if own else str(st.path)
        raise TutorialError(f"{what} registers slot(s) {user or 'none'}, but {series} stage "
                            f"{st.id} runs on slot {slot}: register(slot={slot}, ...)")
    position_only = rob.dofs < 4
    run = StageRun(st, rpath, rob.name, slot, position_only, False, plugins=own)
    reference = Host(rob, plugins=[st.path], entry_points=False, env=False) if own else host
    samples = _samples(reference, slot)
    from .cplugin import precision_bounds  # a C stage: at float precision

    tol_mm, tol_rad = precision_bounds(host.entry(slot), host, TOL_MM, TOL_RAD)
    for i, (label, T) in enumerate(samples):
        res = host.inverse(T, number=slot)
        errs_mm: list[float | None] = []
        errs_rad: list[float | None] = []
        misses = []
        for k in range(res.configs):
            w = int(res.warnings[k])
            if w in (WARN_CNFG, WARN_NO_INVKIN) or not np.all(np.isfinite(res.q[k])):
                errs_mm.append(None)  # not provided, or joints left unset (Unreach)
                errs_rad.append(None)
                continue
            Tq = host.forward(res.q[k])
            dp = float(np.linalg.norm(Tq[:3, 3] - T[:3, 3]))
            da = float(rotation_angle(Tq, T))
            errs_mm.append(dp)
            errs_rad.append(None if position_only else da)
            if w in REACHED and (dp > tol_mm or (not position_only and da > tol_rad)):
                misses.append(k)
        run.solved_nothing = bool(np.all(res.warnings == WARN_NO_INVKIN))
        run.targets.append(TargetRun(label, T, res.q, res.warnings, errs_mm, errs_rad, misses,
                                     list(res.messages)))
        if progress is not None:
            progress("sample targets", i + 1, len(samples))
    return run


def format_run(run: StageRun, messages: bool = True) -> str:
    """A table per target, joints in deg (mm for linear axes), each with the message
    window of its call under it (``messages=False`` leaves the windows out)."""
    from ._format import fmt_vec, joints_to_user, pose_to_user

    st = run.stage
    plugin = ", ".join(p.name for p in run.plugins) + " (your version)" if run.plugins \
        else st.path.name
    lines = [f"{st.series} stage {st.id}: {st.adds}",
             f"  plugin {plugin} on slot {run.slot}, robot {run.robot_path.name} "
             f"({run.robot_name})"]
    if run.position_only:
        lines.append("  3 axes: the check compares positions only")
    rob = load_robot(run.robot_path)
    for t in run.targets:
        pose = pose_to_user(t.target)
        lines.append(f"target: {t.label}")
        lines.append(f"  X Y Z A B C = {fmt_vec(pose, 9, 2)}")
        if messages:
            lines.append("  message window:")
            lines += [f"    | {m}" for m in t.messages] or ["    | (empty)"]
        for k in range(len(t.warnings)):
            w = Warn(int(t.warnings[k]))
            e_mm, e_rad = t.errors_mm[k], t.errors_rad[k]
            err = "" if e_mm is None else f"  err {e_mm:.1e} mm" + (
                "" if e_rad is None else f" {e_rad:.1e} rad")
            mark = f"  <-- {w.label} but misses the target" if k in t.misses else ""
            q = t.q[k]
            joints = fmt_vec(joints_to_user(rob, q), 9, 3) if np.all(np.isfinite(q)) else \
                f"{'(joints unset)':<{10 * len(q) - 1}}"
            lines.append(f"  cfg {k}: {joints}  {w.label:<11}{err}{mark}")
    if run.solved_nothing:
        lines.append("stage 00 solves nothing and says so: every configuration is No InvKin")
    lines.append("result: " + ("every configuration flagged reached (OK, Singular, SWE Exceed) "
                               "reaches its target" if run.ok else
                               "a configuration flagged reached misses its target"))
    return "\n".join(lines)


def diff_stage(series: str, stage_id: str) -> str:
    """Unified diff of the stage file against the stage before it."""
    st = stage(series, stage_id)
    prev = st.previous
    if prev is None:
        return f"stage {st.id} is the first of {series}: nothing to compare with\n"
    a = prev.read_text(encoding="utf-8").splitlines(keepends=True)
    b = st.path.read_text(encoding="utf-8").splitlines(keepends=True)
    return "".join(difflib.unified_diff(a, b, f"{series}/{prev.name}", f"{series}/{st.path.name}"))
