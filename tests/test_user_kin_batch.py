"""The finished tutorial plugins' inverse_batch (user_kin/): the answers of their
one-target inverse, for every target of a batch (joints to 1e-9 rad/mm, warnings equal)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import er_dvlp as er
from er_dvlp._shipped import shipped
from er_dvlp.testing.strategies import sampling_box

ROBOTS = shipped("tutorial", "robots")
USER_KIN = Path(__file__).resolve().parents[1] / "user_kin"
CASES = [("kr125_universal", 10, 0), ("kr125_universal", 11, 0), ("kr125_dh", 11, 1),
         ("sr6_universal", 12, 0), ("sr6_dh", 12, 1), ("sr6_dh", 13, 0)]


@pytest.fixture(autouse=True)
def this_trees_user_kin(monkeypatch):
    """The entry points load ``er_dvlp_user_kin``: this tree's user_kin/ (an editable
    install of another checkout would map that name to its own folder)."""
    for name in [m for m in sys.modules if m.split(".")[0] == "er_dvlp_user_kin"]:
        monkeypatch.delitem(sys.modules, name)
    spec = importlib.util.spec_from_file_location(
        "er_dvlp_user_kin", USER_KIN / "__init__.py",
        submodule_search_locations=[str(USER_KIN)])
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, "er_dvlp_user_kin", mod)
    spec.loader.exec_module(mod)


@pytest.mark.parametrize(("stem", "slot", "sub"), CASES)
def test_inverse_batch_gives_what_inverse_gives(stem, slot, sub):
    h = er.Host(ROBOTS / f"{stem}.toml")
    e = h.entry(slot)
    assert e.inverse_batch is not None
    r = h.robot
    lo, hi = sampling_box(r)
    rng = np.random.default_rng(slot * 10 + sub)
    Q = rng.uniform(lo, hi, (300, r.dofs))
    T = h.forward(Q)
    T[:20, :3, 3] *= 3.0  # out of reach
    if r.dofs == 4:
        T[20:30, :3, :3] = er.rob_kin_rot(er.ROT_X, np.full(10, 0.3))[:, :3, :3]  # tilted
    batch = h.inverse(T, number=slot, sub_id=sub)
    for i in range(len(T)):
        one = h.inverse(T[i], number=slot, sub_id=sub)
        np.testing.assert_array_equal(batch.warnings[i], one.warnings, err_msg=f"target {i}")
        ok = one.warnings != er.WARN_UNREACH
        np.testing.assert_allclose(batch.q[i][ok], one.q[ok], rtol=0, atol=1e-9,
                                   err_msg=f"target {i}")
    assert set(np.unique(batch.warnings)) >= {int(er.WARN_OK), int(er.WARN_UNREACH)}
