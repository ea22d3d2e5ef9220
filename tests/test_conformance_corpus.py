"""The corpus of correct plugins must pass, and the mutation harness works on a sample.

Corpus (tests/plugins/corpus/closed_form.py): an OPW arm (kr125_dh) and a UR-type arm
(ur5_dh), each written 7 ways (slots 2..8 = variants a..g). Here at a reduced CI budget
(10 search examples, a sweep of 300);
``python benchmarks/mutation.py --corpus`` runs them at the thorough profile.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS, ROOT

import er_dvlp as er
from er_dvlp.testing import PROPERTIES, check_kinematics, format_report
from er_dvlp.testing import _mutation as mut

CORPUS = ROOT / "tests" / "plugins" / "corpus" / "closed_form.py"
VARIANTS = dict(zip("abcdefg", range(2, 9), strict=True))


@pytest.mark.parametrize("robot", ["kr125_dh", "ur5_dh"])
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_every_correct_plugin_of_the_corpus_passes(robot, variant):
    # (a) and (b) are the two cores; c..g change only how the answer is written, so the
    # TCP trace (the host jogging with the same core) runs for (a) and (b)
    names = [p for p in PROPERTIES if variant in "ab" or p != "straight-trace"]
    report = check_kinematics(ROBOTS / f"{robot}.toml", VARIANTS[variant], plugins=[CORPUS],
                              entry_points=False, examples=10, sweep=300, seed=2,
                              properties=names)
    assert report.passed, format_report(report)


def test_the_corpus_variants_agree_with_each_other():
    # one solution written 7 ways: the same set of reached joint vectors (mod 360 deg)
    for robot in ("kr125_dh", "ur5_dh"):
        h = er.Host(ROBOTS / f"{robot}.toml", plugins=[CORPUS], entry_points=False)
        q = np.radians([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
        sets = []
        for slot in VARIANTS.values():
            res = h.inverse(h.forward(q), number=slot)
            reached = res.q[res.warnings != er.WARN_UNREACH]
            sets.append(sorted(tuple(np.round(np.angle(np.exp(1j * v)), 9)) for v in reached))
        assert all(s == sets[0] for s in sets), robot
        nan = h.inverse(h.forward(np.radians([0, 0, 0, 0, 90, 0.0])) @ er.trans(5e3), number=5)
        assert np.isnan(nan.q).all() and (nan.warnings == er.WARN_UNREACH).all()


SOURCE = '''
import math


def f(x, y):
    if x < y:
        return math.atan2(y, x) + 2.0 * -x
    return x / 2
'''


def test_mutation_operators_on_a_small_source():
    sites = mut.mutants(SOURCE, ["f"])
    assert {s.operator for s in sites} == set(mut.OPERATORS)
    text = {s.operator: mut.mutate(SOURCE, ["f"], s) for s in sites}
    assert "math.atan2(x, y)" in text["swap atan2 args"]
    assert "x <= y" in text["swap < / <="]
    assert "2.0 * x" in text["drop unary minus"]
    assert "- 2.0" in text["swap +/-"]


def test_the_harness_on_a_tiny_sample_of_the_ur_plugin(tmp_path):
    src = CORPUS.read_text()
    functions = ["solve", "solve_ur", "_clip", "to_joints", "_pairs", "inverse_a"]
    robot = ROBOTS / "ur5_dh.toml"

    def kit(path):
        return check_kinematics(robot, 2, plugins=[path], entry_points=False, examples=5,
                                sweep=100, stop_on_failure=True)

    rows = mut.run_mutants(src, functions, robot, 2, sample=2, seed=1, oracle_n=200,
                           check=kit)
    assert len(rows) == 2 and all(set(r) == {"site", "operator", "oracle", "kit"}
                                  for r in rows)
    # a mutant the oracle proves wrong (atan2 arguments swapped) is killed by the kit
    site = next(s for s in mut.mutants(src, functions)
                if s.operator == "swap atan2 args" and s.function == "solve_ur")
    path = tmp_path / "mutant.py"
    path.write_text(mut.mutate(src, functions, site))
    assert mut.oracle(er.Host(robot, plugins=[path], entry_points=False), 2, n=200)
    assert not kit(path).passed
