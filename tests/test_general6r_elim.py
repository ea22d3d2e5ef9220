"""Built-in 16 on fully general 6R arms (no two consecutive axes meeting or parallel): the
Raghavan-Roth / Manocha-Canny elimination of solvers/_g6_elim.py. Its algebra (the
bilinear quantities, Sigma vanishing at the true joints), round trips on random DH and
MDH arms, completeness against many-start Newton, the same solution sets as the 1-D
search where both apply (two independent methods), an arm with 16 real solutions,
Unreach, selection from a URDF, the kit, planted bugs.

``ER_DVLP_G6R_POSES=10000`` runs the issue's 10k poses per arm (default 300)."""

from __future__ import annotations

import os

import numpy as np
import pytest
from conftest import ROOT
from test_general6r import (
    _angle_diff,
    _crx,
    _gofa,
    _many_starts,
    random_general,
    random_structured,
)

import er_dvlp as er
from er_dvlp.errors import KinematicsError
from er_dvlp.solvers import _g6_elim as el
from er_dvlp.solvers import general6r as g6

DATA = ROOT / "tests" / "data"
N_POSES = int(os.environ.get("ER_DVLP_G6R_POSES", "300"))


def random_general_mdh(seed: int) -> er.Robot:
    """A random modified-DH (Craig) arm, no two consecutive axes meeting or parallel."""
    rng = np.random.default_rng(1000 + seed)
    joints = [{"type": "R", "d": float(rng.uniform(-300, 300)),
               "a": float(rng.uniform(50, 500)) if i else 0.0,
               "alpha": float(rng.choice([1, -1]) * rng.uniform(20, 160)) if i else 0.0,
               "theta": float(rng.uniform(-90, 90))} for i in range(6)]
    return er.Robot.from_dict({"name": f"random general MDH arm {seed}",
                               "kinematics": "mdh", "joints": joints})


def _size(robot):
    return g6.method(robot).size


def _regular(robot, Q, limit=1e-3):
    """Joint vectors away from singular poses (scaled Jacobian's sigma_min > limit)."""
    J = robot.jacobian(Q).copy()
    J[:, :3] /= _size(robot)
    return np.linalg.svd(J, compute_uv=False)[:, -1] > limit


def _general(robot):
    with pytest.raises(KinematicsError, match="no two consecutive axes meet"):
        g6.plan(robot)  # outside the 1-D search: the elimination takes it
    assert g6.applies(robot) is None


def _check_round_trip(robot, n, seed):
    lo = np.maximum(np.where(np.isfinite(robot.lower), robot.lower, -np.pi), -np.pi)
    hi = np.minimum(np.where(np.isfinite(robot.upper), robot.upper, np.pi), np.pi)
    Q = np.random.default_rng(seed).uniform(lo, hi, (n, 6))  # inside the travel ranges
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    F = robot.forward(q)
    pos = np.linalg.norm(F[..., :3, 3] - T[:, None, :3, 3], axis=-1)
    rot = np.abs(F[..., :3, :3] - T[:, None, :3, :3]).max(axis=(-1, -2))
    ok = w == er.WARN_OK
    assert pos[ok].max() <= 1e-9 and rot[ok].max() <= 1e-12  # every OK: on target
    reached = w != er.WARN_UNREACH
    assert pos[reached].max() <= 1e-7
    found = ((_angle_diff(q, Q[:, None]).max(axis=-1) < 1e-6) & ok).any(axis=1)
    regular = _regular(robot, Q)
    assert regular.mean() > 0.9
    assert found[regular].mean() >= 0.999, found[regular].mean()
    count = reached.sum(axis=1)
    assert (count[regular] % 2 == 0).mean() >= 0.999  # real roots come in pairs
    for i in range(n):  # distinct answers in the first slots
        used = np.nonzero(reached[i])[0]
        assert (used == np.arange(used.size)).all()
        d = _angle_diff(q[i, used][:, None], q[i, used][None]).max(axis=-1)
        assert (d[~np.eye(used.size, dtype=bool)] > 1e-6).all()
    return count


def test_the_quantities_are_bilinear_and_the_loop_closes():
    """U and V, read on the 3 x 3 grid, give the 14 quantities at random angles (computed
    directly); at the true joints Rz(t2) U x34 = V x01 and Sigma(x2) m(x3, x4) = 0."""
    robot = random_general(11)
    e = el.arrangement(robot)
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, (20, 6))
    W, P, G, axis = el._loop(e, robot.forward(Q))
    U, V = el.bilinear(W, P, G)
    R, o = el._frame(W, P)
    Rt = np.swapaxes(R, 1, 2)
    a, b = rng.uniform(-np.pi, np.pi, (2, 20))
    xp = el._turn(W[:, 3], P[:, 3], a, el._turn(W[:, 4], P[:, 4], b, P[:, 5]))
    xl = el._rot(W[:, 3], a, el._rot(W[:, 4], b, W[:, 5]))
    left = el._rr(np.einsum("nij,nj->ni", Rt, xp - o), np.einsum("nij,nj->ni", Rt, xl))
    np.testing.assert_allclose(np.einsum("nqm,nm->nq", U, el._monomials(a, b)), left,
                               atol=1e-12)
    gp = np.einsum("nij,nj->ni", G[:, :3, :3], P[:, 5]) + G[:, :3, 3]
    gl = np.einsum("nij,nj->ni", G[:, :3, :3], W[:, 5])
    yp = el._turn(W[:, 1], P[:, 1], -b, el._turn(W[:, 0], P[:, 0], -a, gp))
    yl = el._rot(W[:, 1], -b, el._rot(W[:, 0], -a, gl))
    right = el._rr(np.einsum("nij,nj->ni", Rt, yp - o), np.einsum("nij,nj->ni", Rt, yl))
    np.testing.assert_allclose(np.einsum("nqm,nm->nq", V, el._monomials(a, b)), right,
                               atol=1e-12)
    th = e.sign * Q[:, axis]  # the loop's angles
    P0, Pc, Ps = el._spin(U, V)
    c, s = np.cos(th[:, 2]), np.sin(th[:, 2])
    Pm = P0 + c[:, None, None] * Pc + s[:, None, None] * Ps
    np.testing.assert_allclose(
        np.einsum("nqm,nm->nq", Pm, el._monomials(th[:, 3], th[:, 4])),
        np.einsum("nqm,nm->nq", V[:, :, :8], el._monomials(th[:, 0], th[:, 1])[:, :8]),
        atol=1e-10)
    S0, S1, S2, _, rank = el.sigma(U, V)
    assert (rank > 1e-3).all()  # V's first 8 columns have rank 8
    x2, x3, x4 = (np.tan((th[:, k] - el.OFFSETS[k - 2]) / 2) for k in (2, 3, 4))
    m = np.stack([x3 ** i * x4 ** j for i in range(4) for j in range(3)], axis=1)
    Sig = S0 + S1 * x2[:, None, None] + S2 * (x2 ** 2)[:, None, None]
    res = np.linalg.norm(np.einsum("nij,nj->ni", Sig, m), axis=1)
    scale = np.linalg.norm(Sig, axis=(1, 2)) * np.linalg.norm(m, axis=1)
    assert (res / scale).max() < 1e-12
    roots = el._roots(S0, S1, S2)  # the true x2 is among det Sigma's 24 roots
    gap = np.abs(roots - x2[:, None]).min(axis=1) / (1 + np.abs(x2))
    assert gap.max() < 1e-6


@pytest.mark.parametrize("seed", range(4))
def test_round_trip_random_general_dh_arms(seed):
    robot = random_general(seed)
    _general(robot)
    _check_round_trip(robot, N_POSES, seed)


@pytest.mark.parametrize("seed", range(2))
def test_round_trip_random_general_mdh_arms(seed):
    robot = random_general_mdh(seed)
    _general(robot)
    _check_round_trip(robot, N_POSES, 10 + seed)


@pytest.mark.parametrize("make", [lambda: random_general(5), lambda: random_general_mdh(3)],
                         ids=["dh5", "mdh3"])
def test_many_start_newton_finds_no_solution_the_elimination_misses(make):
    robot = make()
    Q = np.random.default_rng(7).uniform(-np.pi, np.pi, (6, 6))
    T = robot.forward(Q)
    q, w = g6.solve(robot, T)
    for i in np.nonzero(_regular(robot, Q, 1e-2))[0]:
        theirs = _many_starts(robot, T[i], seed=i)
        ours = q[i][w[i] != er.WARN_UNREACH]
        assert len(theirs) >= 1
        d = _angle_diff(theirs[:, None], ours[None]).max(axis=-1)
        assert (d.min(axis=1) < 1e-6).all(), (i, len(theirs), len(ours))


@pytest.mark.parametrize("make", [_crx, _gofa, lambda: random_structured(2),
                                  lambda: random_structured(3)],
                         ids=["crx10ial", "crb15000", "structured2", "structured3"])
def test_the_elimination_and_the_search_give_the_same_sets(make):
    """Two independent methods on arms both take: the same answers at regular poses (the
    CRX has pairs of solutions sharing a joint: Sigma's 2-D null space)."""
    robot = make()
    assert isinstance(g6.method(robot), g6.Plan)
    Q = np.random.default_rng(8).uniform(-np.pi, np.pi, (N_POSES // 2, 6))
    T = robot.forward(Q)
    qs, ws = g6.solve(robot, T, _only="search")
    qe, we = g6.solve(robot, T, _only="elim")
    same = []
    for i in np.nonzero(_regular(robot, Q, 1e-2))[0]:
        a = qs[i][ws[i] != er.WARN_UNREACH]  # OK, Singular, SWE Exceed (travel)
        b = qe[i][we[i] != er.WARN_UNREACH]
        d = _angle_diff(a[:, None], b[None]).max(axis=-1)
        same.append(len(a) == len(b) and bool((d.min(axis=0) < 1e-6).all()))
    assert np.mean(same) >= 0.99 and len(same) > 0.8 * len(Q)


#: A random arm and a pose with 16 real solutions (the most a 6R arm has), found by a
#: random walk over poses of random_general arms, keeping the poses with the most.
SIXTEEN = (119, [0.23926869386639768, -2.370392750976775, 1.1113345436388453,
                 -1.615596932689098, 1.1353197668698018, -1.2160566006765177])


def test_an_arm_and_a_pose_with_16_real_solutions():
    """All 16 on target, distinct, each at a regular pose (a simple root); many-start
    Newton finds none the elimination misses."""
    seed, q0 = SIXTEEN
    robot = random_general(seed)
    _general(robot)
    T = robot.forward(np.array(q0))
    q, w = g6.solve(robot, T[None])
    ok = w[0] == er.WARN_OK
    assert ok.sum() == 16
    assert _regular(robot, q[0][ok], 1e-4).all()
    theirs = _many_starts(robot, T, starts=600)
    d = _angle_diff(theirs[:, None], q[0][ok][None]).max(axis=-1)
    assert (d.min(axis=1) < 1e-6).all()


def test_unreach_far_away_and_bad_targets():
    robot = random_general(3)
    T = np.eye(4)
    T[:3, 3] = [20.0 * _size(robot), 0.0, 0.0]
    q, w = g6.solve(robot, np.stack([T, np.full((4, 4), np.nan)]))
    assert (w == er.WARN_UNREACH).all() and np.isfinite(q).all()


def test_refuses_what_is_not_six_rotary_axes():
    joints = [{"type": "T" if i == 2 else "R", "d": 100.0 * i, "a": 80.0, "alpha": 40.0}
              for i in range(6)]
    r = er.Robot.from_dict({"name": "prismatic 3", "kinematics": "dh", "joints": joints})
    assert "not every axis is rotary" in g6.applies(r)
    with pytest.raises(KinematicsError, match=r"solver 16 does not apply.*use 14"):
        g6.solve(r, np.eye(4)[None])


def _urdf(path, seed):
    """A 6R URDF with random joint origins (xyz, rpy): outside every closed form."""
    rng = np.random.default_rng(seed)
    links = "".join(f'<link name="l{i}"/>' for i in range(7))
    joints = ""
    for i in range(6):
        xyz = " ".join(f"{x:.4f}" for x in rng.uniform(-0.3, 0.3, 3))
        rpy = " ".join(f"{x:.4f}" for x in rng.uniform(-1.5, 1.5, 3))
        joints += (f'<joint name="j{i + 1}" type="revolute"><parent link="l{i}"/>'
                   f'<child link="l{i + 1}"/><origin xyz="{xyz}" rpy="{rpy}"/>'
                   '<axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="1" '
                   'velocity="1"/></joint>')
    path.write_text(f'<robot name="wild{seed}">{links}{joints}</robot>', encoding="utf-8")
    return path


def test_a_general_6r_urdf_selects_16(tmp_path):
    robot = er.load_robot(_urdf(tmp_path / "wild.urdf", 4))
    assert robot.inverse.number == 16 and robot.inverse.configs == 16
    _general(robot)
    count = _check_round_trip(robot, 100, 2)
    assert count.max() >= 4


@pytest.mark.parametrize("make", [lambda: random_general(2), lambda: random_general_mdh(1)],
                         ids=["dh2", "mdh1"])
def test_the_kit_passes(make):
    from er_dvlp.testing import check_kinematics, format_report

    report = check_kinematics(make(), 16, entry_points=False, examples=10, sweep=300,
                              seed=2)
    assert report.passed, format_report(report)


def test_singular_where_two_solutions_merge():
    """Poses on the singular set of a general arm (det J = 0, found by bisection along
    random lines in joint space): the original joints are among the answers, Singular,
    on target, and the count is odd there (two roots merged into one)."""
    robot = random_general(3)
    size = _size(robot)
    rng = np.random.default_rng(4)

    def det(q):
        J = robot.jacobian(q).copy()
        J[..., :3, :] /= size
        return np.linalg.det(J)

    done = 0
    for _ in range(24):
        q0, d = rng.uniform(-np.pi, np.pi, 6), rng.normal(size=6)
        s = np.linspace(0.0, 2.0, 201)
        f = det(q0 + s[:, None] * (d / np.linalg.norm(d)))
        ch = np.nonzero(np.sign(f[:-1]) != np.sign(f[1:]))[0]
        if not ch.size:
            continue
        a, b = s[ch[0]], s[ch[0] + 1]
        for _ in range(80):
            m = 0.5 * (a + b)
            same_side = np.sign(det(q0 + m * d / np.linalg.norm(d))) == np.sign(f[ch[0]])
            a, b = (m, b) if same_side else (a, m)
        qs = q0 + a * d / np.linalg.norm(d)
        T = robot.forward(qs)
        q, w = g6.solve(robot, T[None])
        reached = w[0] != er.WARN_UNREACH
        F = robot.forward(q[0][reached])
        assert np.abs(F[:, :3, 3] - T[:3, 3]).max() < 1e-7
        same = (_angle_diff(q[0], qs).max(axis=-1) < 1e-5) & reached
        assert same.any() and (w[0][same] == er.WARN_SINGULAR).all()
        assert reached.sum() % 2 == 1
        done += 1
    assert done >= 5


#: (function, site index of the harness's operators in it) in solvers/_g6_elim.py: planted
#: bugs the brute-force oracle proves wrong on a general arm, each losing solutions (the
#: 1 / x roots taken as x, or 1 % off; the nearly-real filter turned round). Of the other
#: mutants of the elimination's functions most are mended by Newton on the full error or
#: make the elimination refuse the arm (no arrangement meets its trial poses): a survey
#: of all 257 sites found 192 caught by the oracle, 189 of them by that refusal (slow in
#: the kit: every target raises), so those are left out here.
ELIM_MUTANTS = [("_roots", 7), ("_roots", 14), ("_solve", 45)]


@pytest.mark.parametrize("fn,index", ELIM_MUTANTS, ids=[f"{m[0]}:{m[1]}" for m in ELIM_MUTANTS])
def test_mutants_are_caught(fn, index, monkeypatch):
    import importlib.util
    import sys

    from er_dvlp.testing import check_kinematics
    from er_dvlp.testing._mutation import mutants, mutate, oracle

    src = open(el.__file__, encoding="utf-8").read()
    site = next(s for s in mutants(src, [fn]) if s.index == index)
    name = "er_dvlp.solvers._g6_elim_mutant"
    mod = importlib.util.module_from_spec(importlib.util.spec_from_loader(name, loader=None))
    mod.__package__ = "er_dvlp.solvers"
    monkeypatch.setitem(sys.modules, name, mod)
    exec(compile(mutate(src, [fn], site), name, "exec"), mod.__dict__)
    for attr in ("candidates", "method", "arrangement"):  # general6r's names of _g6_elim
        monkeypatch.setattr(g6, attr, getattr(mod, attr))
    wrong = oracle(er.Host(random_general(2), entry_points=False), 16, n=300)
    report = check_kinematics(random_general(2), 16, entry_points=False, examples=10,
                              sweep=300, stop_on_failure=True)
    assert wrong, f"{site.name}: the oracle finds no defect"
    assert not report.passed, f"{site.name}: the kit misses it"


def test_every_arrangement_of_the_loop_works_on_a_general_arm():
    """All twelve openings of the loop (six cuts, the chain either way) find the joints of
    every trial pose on a general arm; on the CRX (axes 1-2 meeting, 2 || 3, ...) only
    the cut before axis 6 does, and that is the one chosen."""
    for robot in (random_general(0), random_general_mdh(0)):
        w, p, M, size = el.poe(robot)
        for sign in (1.0, -1.0):
            for cut in range(6):
                assert el._trial(robot, el.Elim(w, p, M, size, sign, cut, 0.0)) == 1.0
    crx = _crx()
    w, p, M, size = el.poe(crx)
    works = [(sign, cut) for sign in (1.0, -1.0) for cut in range(6)
             if el._trial(crx, el.Elim(w, p, M, size, sign, cut, 0.0)) > 0.5]
    assert works == [(1.0, 5), (-1.0, 5)]
    chosen = el.arrangement(crx)
    assert (chosen.sign, chosen.cut, chosen.quality) == (1.0, 5, 1.0)
