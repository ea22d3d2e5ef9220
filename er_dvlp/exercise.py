"""The tutorial as exercises: a stage as a skeleton to fill in, and a learner's stage
checked against the reference stage with a hint that says what is wrong.

``er-dvlp tutorial exercise NAME STAGE [-o FILE]`` writes :func:`skeleton`: the stage
file with what it adds to the stage before replaced by ``TODO`` markers that carry the
stage's own comments as hints, the code of the stage before kept in their place (so the
file loads and runs), and an ``UNFINISHED = True`` switch under which every configuration
answers No InvKin: an unfinished exercise never calls a wrong answer OK.

``er-dvlp tutorial check NAME STAGE --plugins MINE.py`` runs :func:`check_stage`: the
learner's stage and the reference stage on the stage's robot, over the stage's sample
targets and a sweep of targets made from random joint vectors in the travel ranges: the
same warning for every configuration and, where the reference reaches, the same joints
(1e-6 rad / mm; rotary joints modulo 360 deg). The first difference is shown as a table
with a hint (:func:`hint`): a miss equal to one of the robot's lengths or offsets names
it and the stage that adds it; degrees for radians; the opposite sign of one axis; a
configuration that is missing. Then the conformance kit: every property the reference
stage passes must pass for the learner's stage too.

Units: mm and rad inside, mm and degrees on screen.
"""

from __future__ import annotations

import difflib
import re
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ._format import fmt_vec, joints_to_user, pose_to_user
from .errors import RangeWarning
from .formats import load_robot
from .frames import DEG
from .host import Host
from .robot import Robot
from .tutorial import REACHED, SLOTS, Stage, TutorialError, _samples, stage, stages
from .warnings import Warn

__all__ = ["Difference", "StageCheck", "check_stage", "format_check", "hint", "skeleton"]

Array = NDArray[np.float64]

#: Joints equal within this (rad for rotary, mm for linear axes).
TOL_JOINT = 1e-6

_GUARD = '''

# --- exercise --------------------------------------------------------------------------
#: Delete this line when every TODO above is done: until then every configuration answers
#: No InvKin, so that an unfinished stage never calls a wrong answer OK. Then check it:
#: er-dvlp tutorial check {series} {sid} --plugins THIS_FILE
UNFINISHED = True
_solve = inverse


def inverse(bTt):  # noqa: F811 - the stage's inverse, switched off while UNFINISHED
    out = _solve(bTt)
    if not globals().get("UNFINISHED"):
        return out
    er.info_line_msg("exercise: UNFINISHED = True: every configuration answers No InvKin "
                     "(delete the line when the TODOs are done)")
    if out is not None:
        return [(q, er.WARN_NO_INVKIN) for q, _ in out]
    for k in range(er.inq_num_configs()):
        er.inq_warnings()[k] = er.WARN_NO_INVKIN
    return None
'''


def _docstring_end(lines: Sequence[str]) -> int:
    """Index of the line after the module docstring (the stage's header)."""
    quotes = 0
    for i, line in enumerate(lines):
        quotes += line.count('"""')
        if quotes >= 2:
            return i + 1
    return 0


def skeleton(series: str, stage_id: str) -> str:
    """The stage as an exercise (see the module docstring). Stage 00, which solves
    nothing, comes as it is, with the guard."""
    st = stage(series, stage_id)
    cur = st.path.read_text(encoding="utf-8").splitlines(keepends=True)
    prev_path = st.previous
    prev = prev_path.read_text(encoding="utf-8").splitlines(keepends=True) if prev_path \
        else cur
    head = _docstring_end(cur)
    out: list[str] = []
    todo = 0
    hunks = [op for op in difflib.SequenceMatcher(a=prev, b=cur, autojunk=False).get_opcodes()
             if op[0] != "equal" and op[3] >= head and not _is_name(cur[op[3]:op[4]])]
    n = len(hunks)
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(a=prev, b=cur,
                                                        autojunk=False).get_opcodes():
        new, old = cur[j1:j2], prev[i1:i2]
        if tag == "equal" or j2 <= head or _is_name(new):
            out += new  # the header (stage number, Adds, robot file) and NAME are the stage's
            continue
        if j1 < head:  # a hunk across the end of the header: the header part is the stage's
            out += cur[j1:head]
            new = cur[head:j2]
        todo += 1
        ref = (new or old or ["\n"])[0]
        indent = ref[:len(ref) - len(ref.lstrip())]
        hints = [x.strip()[1:].strip() for x in new if x.strip().startswith("#")]
        hints += [m.group(1).strip() for x in new if (m := re.search(r"\s#\s*(.+)$", x))
                  and not x.strip().startswith("#")]
        out.append(f"{indent}# TODO {todo}/{n} (stage {st.id}: {st.adds})\n")
        for h in hints:
            out.append(f"{indent}#   hint: {h}\n")
        if old:
            out.append(f"{indent}#   the lines down to END TODO {todo} are stage "
                       f"{int(st.id) - 1:02d}'s: change them\n")
            out += old
        else:
            out.append(f"{indent}#   new lines go here\n")
        out.append(f"{indent}# END TODO {todo}\n")
    text = "".join(out).rstrip("\n") + "\n"
    return text + _GUARD.format(series=series, sid=st.id)


def _is_name(lines: Sequence[str]) -> bool:
    return bool(lines) and all(x.startswith("NAME = ") for x in lines)


# --- checking a learner's stage ------------------------------------------------------


@dataclass
class Difference:
    """The first place where the learner's stage and the reference differ."""

    target_label: str
    target: Array
    config: int
    reference_warning: Warn
    your_warning: Warn
    reference_q: Array
    your_q: Array
    miss_mm: float | None  # position miss of your joints' forward kinematics
    hint: str


@dataclass
class StageCheck:
    stage: Stage
    robot: Robot
    slot: int
    targets: int = 0
    difference: Difference | None = None
    kit_failures: list[str] = field(default_factory=list)  # failed here, passed by the reference
    kit_ran: bool = False

    @property
    def passed(self) -> bool:
        return self.difference is None and not self.kit_failures


def _named_lengths(robot: Robot, series: str) -> list[tuple[str, float]]:
    """The robot's lengths and offsets with the tutorial's names (``l1x``, ``d2`` ...)."""
    out: list[tuple[str, float]] = []
    if robot.kinematics in ("dh", "mdh"):
        names = _dh_names(series)
        for k, p in enumerate(robot.dh_table()):
            for fld in ("a", "d"):
                v = float(getattr(p, fld))
                if abs(v) > 1e-9:
                    var = names.get((k, fld))
                    label = f"{fld}{k + 1} = dh[{k}].{fld}" + (f", {var}" if var else "")
                    out.append((label, v))
    elif robot.kinematics in ("universal", "standard"):
        z, x, y = robot.achs_lengths()[2], robot.achs_lengths()[0], robot.achs_lengths()[1]
        for k in range(robot.dofs):
            for axis, arr in (("z", z), ("x", x), ("y", y)):
                if abs(float(arr[k])) > 1e-9:
                    out.append((f"l{k + 1}{axis}", float(arr[k])))
    base_z = float(robot.base[2, 3])
    if abs(base_z) > 1e-9:
        out.append(("base_z, the stand (inq_bT0() z)", base_z))
    tool = robot.tool[:3, 3]
    for axis, v in zip("xyz", tool, strict=True):
        if abs(float(v)) > 1e-9:
            out.append((f"the tool's {axis} (inq_tTw() {axis})", float(v)))
    return out


def _dh_names(series: str) -> dict[tuple[int, str], str]:
    """``(axis index, "a"|"d") -> the stage code's variable name`` (``l1x = dh[0].a``)."""
    names: dict[tuple[int, str], str] = {}
    for st in reversed(stages(series)):  # the names of the last stage win
        for m in re.finditer(r"(\w+)\s*=\s*-?dh\[(\d)\]\.([ad])\b", st.path.read_text()):
            names.setdefault((int(m.group(2)), m.group(3)), m.group(1))
    return names


def _stage_adding(series: str, name: str) -> str | None:
    """The stage whose ``Adds:`` line names ``name`` (``l1x``), else the first stage whose
    code uses it."""
    word = re.compile(rf"\b{re.escape(name)}\b")
    for st in stages(series):
        if word.search(st.adds):
            return st.id
    for st in stages(series):
        if word.search(st.path.read_text()):
            return st.id
    return None


def hint(robot: Robot, series: str, ref_q: Array, your_q: Array, ref_w: Warn, your_w: Warn,
         miss_mm: float | None) -> str:
    """What the difference most likely is, in words (see the module docstring)."""
    rot = robot.rotary
    if ref_w in REACHED and your_w not in REACHED:
        return (f"the reference reaches this target in this configuration, yours says "
                f"{your_w.label}: a configuration branch is missing (the sign1 / sign23 / "
                "wrist-flip loop) or the reach test is too strict")
    if ref_w not in REACHED and your_w in REACHED:
        return (f"yours says {your_w.label} where the reference says {ref_w.label}: a test "
                "is missing (the reach sphere or annulus, the travel range, a tilted target)")
    if ref_w != your_w:
        return (f"the warnings differ ({your_w.label} for {ref_w.label}): compare your "
                "travel-range test (rob_kin_chk_travel_range) and the Singular rule")
    axes_note = ""
    if np.all(np.isfinite(your_q)) and np.all(np.isfinite(ref_q)):
        d = _wrapped(your_q - ref_q, rot)
        big = [int(i) for i in np.nonzero(np.abs(d) > TOL_JOINT)[0]]
        rq = np.where(rot, ref_q, 0.0)
        if np.any(rot) and np.allclose(np.where(rot, your_q, 0.0), rq * DEG, atol=1e-6) and \
                np.any(np.abs(rq) > 1e-3):
            return "your joints are the reference's in degrees: the API takes radians (* RAD)"
        names = ", ".join(str(i + 1) for i in big)
        negated = [i for i in big if abs(your_q[i] + ref_q[i]) < 1e-6 * max(1.0, abs(ref_q[i]))]
        if big and negated == big:
            return (f"axis {names} ha{'s' if len(big) == 1 else 've'} the opposite sign: the "
                    "direction (inq_verpolt()) or the sign of the conversion (the DH frames "
                    "turn axes 2, 3 and 5 the other way)")
        if len(big) == 1 and rot[big[0]]:
            return (f"axis {names} is off by {float(d[big[0]]) * DEG:.3f} deg; the other axes "
                    "agree: an offset of that axis (inq_joint_offset(), a DH theta, the 90 "
                    "deg of the forearm)")
        if big:
            offs = ", ".join(f"{float(d[i]) * (DEG if rot[i] else 1.0):.3f}" for i in big)
            axes_note = f" (axes {names} differ by {offs} deg/mm)"
    if miss_mm is not None and miss_mm > 1e-3:
        for name, v in _named_lengths(robot, series):
            for mult in (1.0, 2.0):
                if abs(miss_mm - mult * abs(v)) <= max(0.5, 5e-3 * abs(v)):
                    var = name.split(", ")[-1].split(" ")[0]
                    where = _stage_adding(series, var)
                    times = "" if mult == 1.0 else "2 x "
                    see = f": see stage {where}" if where else ""
                    return (f"the miss is {miss_mm:.1f} mm = {times}{abs(v):g} mm = "
                            f"{times}{name}{see}")
        return (f"your joints miss the target by {miss_mm:.3f} mm{axes_note}: compare them "
                "axis by axis with the reference's")
    return f"your joints differ from the reference's{axes_note}: they reach the target, " \
        "but the configuration is another (compare the signs that pick it: sign1, sign23, " \
        "the wrist flip)"


def _wrapped(d: Array, rot: NDArray[np.bool_]) -> Array:
    return np.where(rot, np.remainder(d + np.pi, 2 * np.pi) - np.pi, d)


def _sweep_targets(host: Host, n: int, seed: int) -> list[tuple[str, Array]]:
    r = host.robot
    lo = np.where(np.isfinite(r.lower), r.lower, np.where(r.rotary, -np.pi, -100.0))
    hi = np.where(np.isfinite(r.upper), r.upper, np.where(r.rotary, np.pi, 100.0))
    rng = np.random.default_rng(seed)
    Q = lo + rng.uniform(0.0, 1.0, (n, r.dofs)) * (hi - lo)
    Ts = host.forward(Q)
    return [(f"sweep target {i} (FK of random joints in the ranges)", Ts[i]) for i in range(n)]


def _compare(st: Stage, rob: Robot, slot: int, plugins: Sequence[str | Path], sweep: int,
             seed: int, progress: Callable[[str, int, int], None] | None) -> StageCheck:
    """The learner's stage against the reference on one robot: the first difference."""
    ref = Host(rob, plugins=[st.path], entry_points=False, env=False)
    mine = Host(rob, plugins=list(plugins), entry_points=False, env=False)
    if slot not in {e.slot for e in mine.kinematics() if not e.builtin}:
        raise TutorialError(f"{', '.join(map(str, plugins))} does not register slot {slot}, "
                            f"the slot of {st.series}: register(slot={slot}, ...)")
    out = StageCheck(st, rob, slot)
    targets = _samples(ref, slot) + _sweep_targets(ref, sweep, seed)
    Ts = np.stack([T for _, T in targets])
    A = ref.inverse(Ts, number=slot)  # one batch each: a C plugin's worker call per batch
    B = mine.inverse(Ts, number=slot)
    for i, (label, T) in enumerate(targets):
        aq, aw, bq, bw = A.q[i], A.warnings[i], B.q[i], B.warnings[i]
        out.targets += 1
        for k in range(A.configs):
            rw, yw = Warn(int(aw[k])), Warn(int(bw[k])) if k < B.configs else Warn.CNFG
            yq = bq[k] if k < B.configs else np.full(rob.dofs, np.nan)
            same_q = True
            if rw in REACHED and yw == rw:
                same_q = bool(np.all(np.isfinite(yq))) and bool(np.all(
                    np.abs(_wrapped(yq - aq[k], rob.rotary)) <= TOL_JOINT))
            if rw == yw and same_q:
                continue
            if np.all(bw == Warn.NO_INVKIN) and np.any(np.isin(aw, REACHED)):
                out.difference = Difference(
                    label, T, k, rw, yw, aq[k], yq, None,
                    "your stage answers No InvKin for every configuration: an exercise "
                    "does so while its line UNFINISHED = True is in it (delete it when the "
                    "TODOs are done)")
                return out
            miss = None
            if np.all(np.isfinite(yq)):
                with warnings.catch_warnings():  # degrees for radians: the hint says so
                    warnings.simplefilter("ignore", RangeWarning)
                    miss = float(np.linalg.norm(mine.forward(yq)[:3, 3] - T[:3, 3]))
            out.difference = Difference(label, T, k, rw, yw, aq[k], yq, miss,
                                        hint(rob, st.series, aq[k], yq, rw, yw, miss))
            return out
        if progress is not None:
            progress("targets", i + 1, len(targets))
    return out


def check_stage(series: str, stage_id: str, plugins: Sequence[str | Path], *,
                robot: str | Path | None = None, sweep: int = 300, seed: int = 0,
                kit: bool = True, kit_examples: int = 20, kit_sweep: int = 2000,
                progress: Callable[[str, int, int], None] | None = None) -> StageCheck:
    """Check the learner's stage (``plugins``: files that register the stage's slot)
    against the reference stage; see the module docstring."""
    if not plugins:
        raise TutorialError("tutorial check needs your stage: --plugins MY_STAGE.py")
    st = stage(series, stage_id)
    if robot:  # a robot file of the stage's folder, a path, or a shipped robot's stem
        near = st.path.parent / Path(robot)
        robots = [near if not Path(robot).exists() and near.exists() else Path(robot)]
    else:  # the stage's robot, and its _TAG variant (a tool): stage 05 of the SCARA series
        tag = st.robot.with_name(f"{st.robot.stem}_TAG{st.robot.suffix}")
        robots = [st.robot, *([tag] if tag.exists() else [])]
    slot = SLOTS[series]
    out: StageCheck | None = None
    for path in robots:
        out = _compare(st, load_robot(path), slot, plugins, sweep, seed, progress)
        if out.difference is not None:
            return out
    assert out is not None
    rob = load_robot(robots[0])
    if kit:
        from .testing import check_kinematics

        out.kit_ran = True
        r_ref = check_kinematics(rob, slot, [st.path], examples=kit_examples, seed=seed,
                                 sweep=kit_sweep, entry_points=False)
        r_you = check_kinematics(rob, slot, list(plugins), examples=kit_examples, seed=seed,
                                 sweep=kit_sweep, entry_points=False)
        ok_ref = {r.name for r in r_ref.results if r.passed and not r.skipped}
        out.kit_failures = [r.name for r in r_you.results if not r.passed and r.name in ok_ref]
    return out


def format_check(res: StageCheck) -> str:
    """The verdict, the first difference as a table, the hint."""
    st = res.stage
    lines = [f"{st.series} stage {st.id}: {st.adds}",
             f"  your stage against the reference on {res.robot.name}, slot {res.slot}: "
             f"{res.targets} targets"]
    d = res.difference
    if d is not None:
        lines.append(f"DIFFERENT at {d.target_label}, configuration {d.config}:")
        lines.append(f"  target X Y Z A B C = {fmt_vec(pose_to_user(d.target), 9, 3)}")

        def row(who: str, w: Warn, q: Array) -> str:
            joints = fmt_vec(joints_to_user(res.robot, q), 9, 3) if np.all(np.isfinite(q)) \
                else f"{'(joints unset)':<{10 * len(q) - 1}}"
            return f"  {who:<10} {joints}  {w.label}"

        lines.append(row("reference", d.reference_warning, d.reference_q))
        lines.append(row("yours", d.your_warning, d.your_q))
        if d.miss_mm is not None:
            lines.append(f"  your joints' TIP lies {d.miss_mm:.3f} mm from the target")
        lines.append(f"hint: {d.hint}")
    elif res.kit_failures:
        lines.append("the answers agree with the reference, but the conformance kit finds "
                     f"what the reference passes failing here: {', '.join(res.kit_failures)}"
                     f" (er-dvlp check FILE --kin {res.slot} --plugins ... shows them)")
    else:
        kit = " and passes every property of the kit the reference passes" if res.kit_ran \
            else ""
        lines.append(f"passed: the same warnings and joints as the reference{kit}")
    return "\n".join(lines)



