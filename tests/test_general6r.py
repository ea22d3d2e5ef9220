"""Built-in 16 (general 6R, all solutions: a 6R arm with two consecutive axes meeting):
round trips, every OK answer on target, completeness against independent solvers (18 on
the UR family, 17 on OPW arms, ik-geo's closed forms where installed, many-start Newton on
the CRX, the GoFa and random arms), refusals, selection, warnings, the kit, mutants.

``ER_DVLP_G6R_POSES=10000`` runs the issue's 10k poses per arm (default 300)."""

from __future__ import annotations

import importlib.util
import os
import sys

import numpy as np
import pytest
from conftest import ROBOTS, ROOT

import er_dvlp as er
from er_dvlp.errors import KinematicsError
from er_dvlp.solvers import general6r as g6

DATA = ROOT / "tests" / "data"
N_POSES = int(os.environ.get("ER_DVLP_G6R_POSES", "300"))


def _crx():
    return er.load_robot(DATA / "fanuc_crx10ial.urdf")


def _gofa():
    return er.load_robot(DATA / "abb_crb15000_5_95.urdf")


def _angle_diff(a, b):
    return np.abs(np.angle(np.exp(1j * (a - b))))


def _sample(robot, n, seed):
    lo = np.maximum(np.where(np.isfinite(robot.lower), robot.lower, -np.pi), -np.pi)
    hi = np.minimum(np.where(np.isfinite(robot.upper), robot.upper, np.pi), np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, (n, robot.dofs))


def random_structured(seed: int) -> er.Robot:
    """A random DH arm of 16's family: one pair of consecutive axes meeting (a_i = 0) and
    one more meeting or parallel pair (a_j = 0 or alpha_j = 0) where 16 takes it; every
    other length, twist, offset and direction random."""
    rng = np.random.default_rng(seed)
    for _ in range(100):
        rows = [[float(rng.uniform(-300, 300)), float(rng.uniform(50, 500)),
                 float(rng.choice([1, -1]) * rng.uniform(20, 160))] for _ in range(6)]
        i = int(rng.integers(0, 5))
        rows[i][1] = 0.0  # axes i+1, i+2 meet
        j = int(rng.choice([x for x in range(5) if x != i]))
        if rng.random() < 0.5:
            rows[j][1] = 0.0
        else:
            rows[j][2] = 0.0
        joints = [{"type": "R", "theta": float(rng.choice([0.0, 90.0, -30.0])), "d": d,
                   "a": a, "alpha": al, "direction": int(rng.choice([1, -1])),
                   "offset": float(rng.choice([0.0, 45.0]))} for d, a, al in rows]
        r = er.Robot.from_dict({"name": f"random 6R arm {seed}", "kinematics": "dh",
                                "joints": joints})
        try:
            g6.plan(r)  # the 1-D search's family (not the elimination's)
        except KinematicsError:
            continue
        return r
    raise AssertionError("no random arm of the family")


def random_general(seed: int) -> er.Robot:
    """A random DH arm with no two consecutive axes meeting or parallel."""
    rng = np.random.default_rng(seed)
    joints = [{"type": "R", "d": float(rng.uniform(-300, 300)),
               "a": float(rng.uniform(50, 500)),
               "alpha": float(rng.choice([1, -1]) * rng.uniform(20, 160))} for _ in range(6)]
    return er.Robot.from_dict({"name": f"random general arm {seed}", "kinematics": "dh",
                               "joints": joints})


def _regular(robot, Q, limit=1e-3):
    """Joint vectors away from singular poses: the scaled Jacobian's smallest singular
    value above ``limit``."""
    size = g6.plan(robot).size
    J = robot.jacobian(Q).copy()
    J[:, :3] /= size
    return np.linalg.svd(J, compute_uv=False)[:, -1] > limit


def _round_trip(robot, n, seed):
    Q = _sample(robot, n, seed)
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    assert q.shape == (n, 16, 6) and w.shape == (n, 16)
    F = robot.forward(q)
    pos = np.linalg.norm(F[..., :3, 3] - T[:, None, :3, 3], axis=-1)
    rot = np.abs(F[..., :3, :3] - T[:, None, :3, :3]).max(axis=(-1, -2))
    ok = w == er.WARN_OK
    assert pos[ok].max() <= 1e-9 and rot[ok].max() <= 1e-12  # every OK: on target
    reached = w != er.WARN_UNREACH
    assert pos[reached].max(initial=0) <= 1e-7
    found = ((_angle_diff(q, Q[:, None]).max(axis=-1) < 1e-6) & ok).any(axis=1)
    regular = _regular(robot, Q)
    assert regular.mean() > 0.9
    assert found[regular].mean() >= 0.999
    assert reached.any(axis=1).all()  # nothing reachable Unreach in all 16
    # distinct answers, and the unused slots after the used ones
    for i in range(n):
        used = np.nonzero(reached[i])[0]
        assert (used == np.arange(used.size)).all()
        d = _angle_diff(q[i, used][:, None], q[i, used][None]).max(axis=-1)
        assert (d[~np.eye(used.size, dtype=bool)] > 1e-6).all()
    # solutions of a regular target come in an even number (16 of a general 6R at most)
    assert ((reached.sum(axis=1) % 2 == 0) | ~regular).mean() > 0.99
    return Q, q, w


@pytest.mark.parametrize("make", [_crx, _gofa], ids=["crx10ial", "crb15000"])
def test_crx_and_gofa_urdfs_select_16_and_round_trip(make):
    robot = make()
    assert robot.inverse is not None and robot.inverse.number == g6.NUMBER
    assert robot.inverse.configs == 16
    _round_trip(robot, N_POSES, seed=5)


@pytest.mark.parametrize("seed", range(4))
def test_round_trip_random_structured_arms(seed):
    _round_trip(random_structured(seed), max(100, N_POSES // 3), seed)


def test_the_ur5_gets_the_same_8_as_18():
    """An independent closed form (18) on an arm of both families: the same sets."""
    from er_dvlp.solvers import ur

    robot = er.load_robot("ur5_dh")
    Q = _sample(robot, N_POSES, seed=3)
    T = robot.forward(Q)
    q16, w16 = g6.solve(robot, T)
    q18, w18 = ur.solve(robot, T)
    regular = _regular(robot, Q, 1e-2)
    for i in np.nonzero(regular)[0]:
        a = q16[i][w16[i] == er.WARN_OK]
        b = q18[i][w18[i] == er.WARN_OK]
        assert len(a) == len(b), i
        d = _angle_diff(a[:, None], b[None]).max(axis=-1)
        assert (d.min(axis=1) < 1e-6).all() and (d.min(axis=0) < 1e-6).all()


#: A UR5 pose (the 3214th of the 10,000-pose run of the test above) whose 1-D search
#: steps over two of its 8 solutions (6 found); the elimination, which 16 runs beside
#: the search, finds all 8.
UR5_CLOSE_ROOTS = [0.89225098162217, -0.17272043712429008, 3.0291559172997546,
                   2.564694954514308, -2.125766442205446, 2.477601046447006]


def test_what_the_search_misses_the_elimination_beside_it_finds():
    from er_dvlp.solvers import ur

    robot = er.load_robot("ur5_dh")
    T = robot.forward(np.array([UR5_CLOSE_ROOTS]))
    _, ws = g6.solve(robot, T, _only="search")
    assert (ws == er.WARN_OK).sum() == 6  # the search alone: two missed
    q16, w16 = g6.solve(robot, T)
    q18, w18 = ur.solve(robot, T)
    a, b = q16[0][w16[0] == er.WARN_OK], q18[0][w18[0] == er.WARN_OK]
    assert len(a) == len(b) == 8
    d = _angle_diff(a[:, None], b[None]).max(axis=-1)
    assert (d.min(axis=1) < 1e-9).all() and (d.min(axis=0) < 1e-9).all()


def test_an_opw_arm_gets_the_same_8_as_17():
    from er_dvlp.solvers import opw

    robot = er.load_robot("kr125_dh")
    assert g6.plan(robot).kind in ("meet", "parallel")
    Q = _sample(robot, N_POSES // 2, seed=4)
    T = robot.forward(Q)
    q16, w16 = g6.solve(robot, T)
    q17, w17 = opw.solve(robot, T)
    regular = _regular(robot, Q, 1e-2)
    for i in np.nonzero(regular)[0]:
        a = q16[i][w16[i] != er.WARN_UNREACH]
        b = q17[i][w17[i] != er.WARN_UNREACH]
        d = _angle_diff(a[:, None], b[None]).max(axis=-1)
        assert len(a) == len(b) and (d.min(axis=1) < 1e-6).all(), i


def _many_starts(robot, T, starts=300, seed=0):
    """Every distinct solution a damped Newton finds from ``starts`` random joint
    vectors (independent of both of 16's methods): (k, 6)."""
    q0 = np.random.default_rng(seed).uniform(-np.pi, np.pi, (starts, 6))
    q = g6._newton(robot, q0, np.repeat(T[None], starts, 0), g6.method(robot).size,
                   steps=60)
    F = robot.forward(q)
    on = (np.linalg.norm(F[:, :3, 3] - T[:3, 3], axis=1) < 1e-9) & \
        (np.abs(F[:, :3, :3] - T[:3, :3]).max(axis=(1, 2)) < 1e-12)
    out: list[np.ndarray] = []
    for x in q[on]:
        if all(_angle_diff(x, y).max() > 1e-6 for y in out):
            out.append(x)
    return np.array(out).reshape(-1, 6)


@pytest.mark.parametrize("make", [_crx, _gofa, lambda: random_structured(7)],
                         ids=["crx10ial", "crb15000", "random7"])
def test_many_start_newton_finds_no_solution_16_misses(make):
    robot = make()
    Q = _sample(robot, 12, seed=11)
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    regular = _regular(robot, Q, 1e-2)
    for i in np.nonzero(regular)[0]:
        theirs = _many_starts(robot, T[i], seed=i)
        ours = q[i][w[i] != er.WARN_UNREACH]  # OK, and SWE Exceed outside a range
        assert len(theirs) >= 1
        d = _angle_diff(theirs[:, None], ours[None]).max(axis=-1)
        assert (d.min(axis=1) < 1e-6).all(), (i, len(theirs), len(ours))


def _ik_geo_ur(robot):
    ik_geo = pytest.importorskip("ik_geo")
    from test_solver_ur import _ik_geo_robot

    return ik_geo, _ik_geo_robot(robot)


@pytest.mark.parametrize("make", [lambda: er.load_robot("ur5_dh"),
                                  lambda: er.load_robot(DATA / "ur5e.urdf")],
                         ids=["ur5_dh", "ur5e.urdf"])
def test_same_solution_sets_as_ik_geo_on_the_ur_family(make):
    """ik-geo's closed form three_parallel_two_intersecting: its exact solutions are
    16's OK ones (ik-geo 1.0.3's search solvers -- two_intersecting, two_parallel,
    gen_six_dof -- return no exact solution on these or on random arms of their own
    families, see docs/solvers.md, so the CRX and the GoFa are held against many-start
    Newton instead)."""
    robot = make()
    _, (bot, tip0) = _ik_geo_ur(robot)
    Q = _sample(robot, N_POSES, seed=21)
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    M = robot.theta(q) + robot._bias  # ik-geo's joint values are motions
    regular = _regular(robot, Q, 1e-2)
    same = []
    for i in np.nonzero(regular)[0]:
        R06 = T[i, :3, :3] @ tip0[:3, :3].T
        theirs = [np.array(s) for s, ls in bot.get_ik(R06.T, T[i, :3, 3] / 1000.0)
                  if not ls]
        ours = M[i][w[i] == er.WARN_OK]
        if len(theirs) != len(ours):
            same.append(False)
            continue
        d = _angle_diff(np.array(theirs)[:, None], ours[None]).max(axis=-1)
        same.append(bool((d.min(axis=1) < 1e-6).all() and (d.min(axis=0) < 1e-6).all()))
    assert np.mean(same) >= 0.999


def test_refusals_say_why():
    """The 1-D search's plan refuses a general arm (saying why); 16 takes it by
    elimination (tests/test_general6r_elim.py); 16 refuses what is not six rotary axes."""
    with pytest.raises(KinematicsError, match=r"no two consecutive axes meet.*mm"):
        g6.plan(random_general(1))
    assert g6.applies(random_general(1)) is None
    assert "7 axes" in g6.applies(er.load_robot(DATA / "panda.urdf"))
    with pytest.raises(KinematicsError, match="solver 16 does not apply"):
        g6.solve(er.load_robot(DATA / "panda.urdf"), np.eye(4)[None])
    assert g6.applies(_crx()) is None and g6.applies(_gofa()) is None


def test_selection_leaves_the_closed_forms_their_arms():
    assert er.load_robot(DATA / "ur5e.urdf").inverse.number == 18
    assert er.load_robot(DATA / "abb_irb2400.urdf").inverse.number == 17
    assert er.load_robot(DATA / "epson_ls6.urdf").inverse.number == 19
    assert er.load_robot(DATA / "panda.urdf").inverse.number == 14


def test_unreach_far_and_bad_targets():
    robot = _crx()
    T = np.eye(4)
    T[:3, 3] = [5000.0, 0.0, 0.0]
    q, w = g6.solve(robot, np.stack([T, np.full((4, 4), np.nan)]))
    assert (w == er.WARN_UNREACH).all() and np.isfinite(q).all()


def test_singular_where_solutions_merge_and_on_target():
    """The CRX at two singular poses (the Jacobian's rank drops: axes 4 and 6 in line),
    one of them the special pose the kit once found Unreach in all: the original joints
    among the answers, Singular, on target."""
    robot = _crx()
    for deg in ([0, 0, -270, 0, 0, -190], [0, 30, 0, 0, 0, 0]):
        Q = np.radians(np.array(deg, float))
        T = robot.forward(Q)
        q, w = g6.solve(robot, T[None])
        reached = w[0] != er.WARN_UNREACH
        assert reached.any()
        F = robot.forward(q[0][reached])
        assert np.abs(F[:, :3, 3] - T[:3, 3]).max() < 1e-7
        same = _angle_diff(q[0], Q).max(axis=-1) < 1e-5
        assert (same & reached).any()
        assert (w[0][same & reached] == er.WARN_SINGULAR).all()


def test_travel_ranges_and_swe_exceed():
    robot = _gofa()  # axis 3 travels -225 .. 85 deg
    Q = _sample(robot, 200, seed=9)
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    ok = w == er.WARN_OK
    assert robot.within_range(q[ok]).all()
    swe = w == er.WARN_SWE_EXCEED
    assert swe.any() and not robot.within_range(q[swe]).any()
    F = robot.forward(q[swe])
    assert np.abs(F[:, :3, 3] - T[np.nonzero(swe)[0], :3, 3]).max() < 1e-7


def test_through_the_host_as_one_target_and_a_batch():
    h = er.Host(DATA / "fanuc_crx10ial.urdf", entry_points=False)
    Q = _sample(h.robot, 20, seed=2)
    T = h.robot.forward(Q)
    batch = h.inverse(T)
    assert batch.number == 16 and tuple(batch.labels) == g6.CONFIG_LABELS
    for i in range(0, 20, 7):
        one = h.inverse(T[i])
        np.testing.assert_allclose(one.q, batch.q[i], atol=1e-12)
        np.testing.assert_array_equal(one.warnings, batch.warnings[i])


@pytest.mark.parametrize("make", [_crx, _gofa, lambda: random_structured(1)],
                         ids=["crx10ial", "crb15000", "random1"])
def test_the_kit_passes(make):
    from er_dvlp.testing import check_kinematics, format_report

    report = check_kinematics(make(), 16, entry_points=False, examples=10, sweep=300,
                              seed=2)
    assert report.passed, format_report(report)


def _mutant_module(src, monkeypatch):
    """The mutated source of solvers/general6r.py as a module of er_dvlp.solvers (its
    relative imports hold), put in place of the built-in one."""
    from er_dvlp import solvers

    name = "er_dvlp.solvers._general6r_mutant"
    spec = importlib.util.spec_from_loader(name, loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "er_dvlp.solvers"
    sys.modules[name] = mod
    exec(compile(src, name, "exec"), mod.__dict__)
    mods = [mod if m is g6 else m for m in solvers.BUILTIN_MODULES]
    monkeypatch.setattr(solvers, "BUILTIN_MODULES", mods)
    return mod


#: (function, site index of the harness's operators in it): mutants the brute-force oracle
#: proves wrong. Many others are not: Newton on the full error mends a candidate a bug
#: bent, so a bug must lose a solution (or raise) to count.
MUTANTS = [("_inner", 0), ("_inner", 15), ("_inner", 38), ("_inner", 50), ("_roots", 3),
           ("_roots", 6)]


@pytest.mark.parametrize("fn,index", MUTANTS, ids=[f"{m[0]}:{m[1]}" for m in MUTANTS])
def test_mutants_are_caught(fn, index, monkeypatch):
    """Planted bugs in 16's search (the harness's operators on its own source), with the
    search alone (the elimination 16 runs beside it finds what they lose): the
    brute-force oracle proves each wrong, and the kit fails it."""
    from er_dvlp.testing import check_kinematics
    from er_dvlp.testing._mutation import mutants, mutate, oracle

    src = open(g6.__file__, encoding="utf-8").read()
    site = next(s for s in mutants(src, [fn]) if s.index == index)
    mod = _mutant_module(mutate(src, [fn], site), monkeypatch)

    def no_elimination(robot):
        raise KinematicsError("the search alone")

    monkeypatch.setattr(mod, "arrangement", no_elimination)
    robot = DATA / "abb_crb15000_5_95.urdf"
    h = er.Host(robot, entry_points=False)
    wrong = oracle(h, 16, n=300)
    report = check_kinematics(robot, 16, entry_points=False, examples=10, sweep=300,
                              stop_on_failure=True)
    assert wrong, f"{site.name}: the oracle finds no defect"
    assert not report.passed, f"{site.name}: the kit misses it"


def test_robot_file_takes_16_configurations(tmp_path):
    p = tmp_path / "crx.toml"
    src = (ROBOTS / "ur5_dh.toml").read_text(encoding="utf-8")
    assert "[inverse]" in src
    lines = [ln for ln in src.splitlines() if not ln.startswith(("number", "configs"))]
    text = "\n".join(lines).replace("[inverse]", "[inverse]\nnumber = 16\nconfigs = 16")
    p.write_text(text, encoding="utf-8")
    r = er.load_robot(p)
    assert r.inverse.number == 16 and r.inverse.configs == 16
    bad = text.replace("number = 16", "number = 17")
    p.write_text(bad, encoding="utf-8")
    with pytest.raises(er.errors.ErDvlpError, match=r"0\.\.16 for solver 16"):
        er.load_robot(p)


def test_the_all_solutions_profile():
    """16 declares the kit profile 'all-solutions': the label properties do not apply to
    it, the others do (every configuration from the target alone)."""
    from er_dvlp.hookspecs import ALL_SOLUTIONS, SolverProfile
    from er_dvlp.testing.properties import PROPERTIES

    assert g6.PROFILE == SolverProfile(ALL_SOLUTIONS)
    with pytest.raises(ValueError, match="'all-solutions'"):
        SolverProfile("every")
    skipped = {n for n, p in PROPERTIES.items() if ALL_SOLUTIONS not in p.kinds}
    assert skipped == {"stable-labels", "near-path", "converges-nearby", "tracks-path"}
    h = er.Host(DATA / "fanuc_crx10ial.urdf", entry_points=False)
    assert h.entry(16).profile.kind == ALL_SOLUTIONS
