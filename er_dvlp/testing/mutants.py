"""The bug catalogue that measures the checker's kill rate (docs/testing.md).

Each mutant is the finished tutorial solver (``user_kin/inv_user.py`` with the entry of
DLL #10 or DLL #11) with one typical bug put in by a text replacement, written as a
single plugin file. The family ``"numerical"`` plants typical bugs of a numerical solver
in a plugin that wraps built-in 14 (:data:`NUMERICAL_PLUGIN`, slot 2, 14's own profile):
OK off target, a looser tolerance than declared, no restarts, starts that ignore the
current joints, travel ranges not enforced, the orientation left out, a batch whose
answers are shifted by one target. :func:`kill_rate` checks every mutant with the
default example budget and says which property caught it.
"""

from __future__ import annotations

import importlib.util
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .._shipped import shipped
from . import check_kinematics

__all__ = ["FAMILIES", "MUTANTS", "NUMERICAL_PLUGIN", "Mutant", "kill_rate", "mutant_source",
           "plugin_source"]

ROOT = shipped("tutorial").parent  # robot paths below are relative to it
#: The finished tutorial plugins' sources (``user_kin/`` of the checkout, installed as
#: the package ``er_dvlp_user_kin``).
_SPEC = importlib.util.find_spec("er_dvlp_user_kin")
USER_KIN = Path(_SPEC.origin).parent if _SPEC is not None and _SPEC.origin else \
    ROOT / "user_kin"  # a checkout on sys.path without an install


@dataclass(frozen=True)
class Mutant:
    name: str
    family: str  # "kuka", "scara" or "numerical"
    old: str
    new: str


MUTANTS = [
    Mutant("sign flip in atan2 (axis 1)", "kuka",
           "q1 = math.atan2(sign1 * py, sign1 * px)",
           "q1 = math.atan2(-sign1 * py, sign1 * px)"),
    Mutant("swapped sssa sides (gamma)", "kuka",
           "gamma = sssa(l3, rr, l2)", "gamma = sssa(l2, rr, l3)"),
    Mutant("missing l1x (shoulder offset)", "kuka",
           "px_r = px - l1x * c1", "px_r = px"),
    Mutant("missing l6z (TIP beyond the wrist)", "kuka",
           "px = t[0][3] - t[0][2] * l6z", "px = t[0][3]"),
    Mutant("missing l3x offset dq3", "kuka",
           "dq3 = math.atan2(l3x, l3z)", "dq3 = 0.0"),
    Mutant("wrong wrist flip (q5 not negated)", "kuka",
           "q5 = -q5", "q5 = q5"),
    Mutant("wrong wrist flip (q6 not turned)", "kuka",
           "q6 += 180 * RAD", "q6 += 0.0"),
    Mutant("missing joint offset", "kuka",
           "q = verpolt * (to_model(np.array([q1, q2, q3, q4, q5, q6])) + joint_offset)",
           "q = verpolt * to_model(np.array([q1, q2, q3, q4, q5, q6]))"),
    Mutant("missing joint direction", "kuka",
           "q = verpolt * (to_model(np.array([q1, q2, q3, q4, q5, q6])) + joint_offset)",
           "q = to_model(np.array([q1, q2, q3, q4, q5, q6])) + joint_offset"),
    Mutant("configuration count that lies (no back configurations)", "kuka",
           "sign1 = 1 if soln < 4 else -1", "sign1 = 1"),
    Mutant("travel range not checked", "kuka",
           "    q, inside = rob_kin_chk_travel_range(q)\n",
           "    inside = True\n"),
    Mutant("reach check missing", "kuka",
           "        if rr < abs(l3 - l2) or rr > abs(l2) + abs(l3):\n"
           "            warning = WARN_UNREACH\n", ""),
    Mutant("SCARA: sign flip in atan2", "scara",
           "delta = np.arctan2(py, px)", "delta = np.arctan2(-py, px)"),
    Mutant("SCARA: swapped sssa sides", "scara",
           "gamma = sssa(l2x, rr, l1x)", "gamma = sssa(l1x, rr, l2x)"),
    Mutant("SCARA: missing l4z", "scara",
           "qq[2] = pz - l1z - base_z - l4z", "qq[2] = pz - l1z - base_z"),
    Mutant("SCARA: configuration count that lies (one arm twice)", "scara",
           "sign1 = 1 if soln == 0 else -1", "sign1 = 1"),
    Mutant("SCARA: q4 without q1 + q2", "scara",
           "np.arctan2(bTt[1, 0], bTt[0, 0]) - qq[0] - qq[1]",
           "np.arctan2(bTt[1, 0], bTt[0, 0]) - qq[0]"),
    Mutant("SCARA: missing joint offset and direction", "scara",
           "_set(soln, verpolt * (to_model(qq) + joint_offset), warning)",
           "_set(soln, to_model(qq), warning)"),
    Mutant("14: OK off target (convergence not tested)", "numerical",
           "ok = res.converged", "ok = np.isfinite(res.residual_trans)"),
    Mutant("14: tolerance 100x looser than declared", "numerical",
           "opt = options(robot)",
           "opt = replace(options(robot), tol_trans=10.0, tol_rot=10.0 * er.RAD)"),
    Mutant("14: no restarts", "numerical",
           "opt = options(robot)", "opt = replace(options(robot), restarts=0)"),
    Mutant("14: starts from zero, not the current joints", "numerical",
           "start = er.inq_q_solut()", "start = np.zeros(robot.dofs)"),
    Mutant("14: travel ranges not enforced", "numerical",
           "res = nm.solve(robot, T, start, opt)",
           "res = nm.solve(unlimited(robot), T, start, opt)"),
    Mutant("14: orientation left out", "numerical",
           "opt = options(robot)", "opt = replace(options(robot), mask=(1, 1, 1, 0, 0, 0))"),
    Mutant("14: batch answers shifted by one target", "numerical",
           "q = res.q", "q = np.roll(res.q, 1, axis=0) if len(T) > 1 else res.q"),
]

#: A plugin on slot 2 around built-in 14, with 14's profile: the unmutated one is 14.
NUMERICAL_PLUGIN = '''"""Built-in 14 as a plugin on slot 2 (the bug list's numerical family)."""
import dataclasses
from dataclasses import replace

import numpy as np

import er_dvlp as er
from er_dvlp.context import current
from er_dvlp.solvers import numerical as nm


def options(robot):
    return nm.NumericalOptions.from_robot(robot)


def unlimited(robot):
    return robot.replace(joints=tuple(dataclasses.replace(j, range=(-1e9, 1e9))
                                      for j in robot.joints))


def inverse_batch(T):
    robot = current().robot
    opt = options(robot)
    start = er.inq_q_solut()
    res = nm.solve(robot, T, start, opt)
    ok = res.converged
    q = res.q
    w = np.where(ok, er.WARN_OK, er.WARN_UNREACH).astype(np.int64)
    return q[:, None, :], w[:, None]


def inverse(bTt):
    q, w = inverse_batch(np.asarray(bTt)[None])
    return [(q[0, 0], int(w[0, 0]))]


@er.hookimpl
def er_register_kinematics(register):
    register(slot=2, name="14 as a plugin", inverse=inverse, configs=1,
             inverse_batch=inverse_batch, profile=nm.PROFILE)
'''

#: Robots each family's mutants are checked on (the universal file has the axis-3
#: offset, the DH file the -1 directions; the SCARA stage-06 file both).
ROBOTS = {
    "kuka": [("tutorial/robots/kr125_universal.toml", 11),
             ("tutorial/robots/kr125_dh.toml", 11)],
    "scara": [("tutorial/scara-universal/Universal_4_Ax_lz_besonderheit_offset.toml", 12),
              ("tutorial/robots/sr6_dh.toml", 12)],
    "numerical": [("tutorial/robots/kr125_dh.toml", 2), ("tutorial/robots/ur5_dh.toml", 2)],
}
ENTRY = {"kuka": "inv_kin_user_10.py", "scara": "inv_kin_user_11.py"}
FAMILIES = ("kuka", "scara", "numerical")


def plugin_source(entry_file: str) -> str:
    """One self-contained plugin file: the cores (user_kin/inv_user.py) plus the entry
    ``entry_file`` (``inv_kin_user_10.py`` ...), the relative import dissolved."""
    core = (USER_KIN / "inv_user.py").read_text(encoding="utf-8")
    entry = (USER_KIN / entry_file).read_text(encoding="utf-8")
    entry = entry.replace("from . import inv_user\n", "").replace("inv_user.", "")
    entry = entry.replace("from __future__ import annotations\n", "")
    # the mutants are bugs in the EASY-ROB style cores (kuka, scara): the file registers
    # no inverse_batch, so the sweep's batches run that core too (the numpy batch cores
    # of user_kin, held equal to it by tests/test_user_kin_batch.py, carry no mutant)
    entry = entry.replace(",\n             inverse_batch=inverse_batch)", ")")
    if "inverse_batch=" in entry:
        raise ValueError(f"{entry_file}: its registration changed; plugin_source could "
                         "not take out inverse_batch")
    return core + "\n\n" + entry


def mutant_source(m: Mutant | None, family: str = "kuka") -> str:
    """One plugin file: the cores plus the family's entry, with the mutant's bug (the
    numerical family: :data:`NUMERICAL_PLUGIN` with it)."""
    if family == "numerical":
        if m is None:
            return NUMERICAL_PLUGIN
        if m.old not in NUMERICAL_PLUGIN:
            raise ValueError(f"mutant {m.name!r}: text not found in NUMERICAL_PLUGIN")
        return NUMERICAL_PLUGIN.replace(m.old, m.new)
    src = plugin_source(ENTRY[family])
    if m is not None:
        if m.old not in src:
            raise ValueError(f"mutant {m.name!r}: text not found in inv_user.py")
        src = src.replace(m.old, m.new)
    return src


def kill_rate(examples: int = 100, seed: int = 0, sweep: int = 10000,
              families: tuple[str, ...] = FAMILIES) -> list[dict[str, object]]:
    """Check every mutant of ``families``; a row per mutant with the property that
    caught it."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, m in enumerate(MUTANTS):
            if m.family not in families:
                continue
            path = Path(tmp) / f"mutant_{i}.py"
            path.write_text(mutant_source(m, m.family), encoding="utf-8")
            caught_by, robot_used = None, None
            for robot, kin in ROBOTS[m.family]:
                report = check_kinematics(ROOT / robot, kin, plugins=[path],
                                          examples=examples, seed=seed, sweep=sweep,
                                          entry_points=False, stop_on_failure=True)
                if not report.passed:
                    caught_by = report.failures[0]
                    robot_used = robot
                    break
            rows.append({"mutant": m.name, "killed": caught_by is not None,
                         "property": caught_by.name if caught_by else None,
                         "robot": robot_used,
                         "counterexample": caught_by.counterexample if caught_by else None})
    return rows
