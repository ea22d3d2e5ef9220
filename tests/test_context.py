from __future__ import annotations

import threading

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er

KR_U = er.load_robot(ROBOTS / "kr125_universal.toml")
KR_DH = er.load_robot(ROBOTS / "kr125_dh.toml")


def test_inq_outside_a_context_is_a_clear_error():
    for f in (er.inq_num_dofs, er.inq_q_solut, er.inq_warnings, er.inq_achs_length):
        with pytest.raises(er.NoActiveRobotError, match="no active robot"):
            f()
    with pytest.raises(er.NoActiveRobotError):
        er.info_line_msg("x")


def test_universal_robot_data():
    with er.activate(KR_U, q_solut=np.full(6, 0.1)) as ctx:
        assert er.inq_num_dofs() == 6
        assert er.inq_num_configs() == 8
        assert er.inq_invkin_sub() == 0 and er.inq_invkin_no() == 11
        np.testing.assert_array_equal(er.inq_achs_length(), [865, 1000, 1000, 0, 0, 210])
        np.testing.assert_array_equal(er.inq_achs_offsets1(), [410, 0, -45, 0, 0, 0])
        np.testing.assert_array_equal(er.inq_achs_offsets2(), np.zeros(6))
        np.testing.assert_allclose(er.inq_joint_offset(), [0, 0, -np.pi / 2, 0, 0, 0])
        np.testing.assert_array_equal(er.inq_verpolt(), np.ones(6))
        np.testing.assert_array_equal(er.inq_q_solut(), np.full(6, 0.1))
        with pytest.raises(ValueError):
            er.inq_q_solut()[0] = 1.0  # current joints are host state, read-only
        with pytest.raises(er.RobotFileError, match="inq_achs_length"):
            er.inq_rob_dh_activ()
        er.inq_q(3)[:] = 1.5
        er.inq_warnings()[3] = er.WARN_OK
        with pytest.raises(IndexError, match=r"0\.\.7"):
            er.inq_q(8)
        er.info_line_msg("hello")
    np.testing.assert_array_equal(ctx.q[3], np.full(6, 1.5))
    assert ctx.warnings[3] == er.WARN_OK and ctx.warnings[0] == er.WARN_CNFG
    assert ctx.messages == ["hello"]


def test_dh_robot_data():
    with er.activate(KR_DH):
        dh = er.inq_rob_dh_activ()
        assert [row.d for row in dh] == [865, 0, 0, 1000, 0, 210]
        assert dh[0].a == 410 and dh[0].alfa == pytest.approx(np.pi / 2)
        assert dh[1].theta == pytest.approx(np.pi / 2)
        np.testing.assert_array_equal(er.inq_verpolt(), [1, -1, -1, 1, -1, 1])
        with pytest.raises(er.RobotFileError, match="inq_rob_dh_activ"):
            er.inq_achs_length()


def test_contexts_nest_and_are_per_thread():
    seen = {}

    def other():
        try:
            er.inq_num_dofs()
        except er.NoActiveRobotError:
            seen["thread"] = "none"

    sr = er.load_robot(ROBOTS / "sr6_dh.toml")
    with er.activate(KR_U):
        with er.activate(sr):
            assert er.inq_num_dofs() == 4
            t = threading.Thread(target=other)
            t.start()
            t.join()
        assert er.inq_num_dofs() == 6
    assert seen == {"thread": "none"}


def test_messages_go_to_the_logger(caplog):
    caplog.set_level("INFO", logger="er_dvlp.messages")
    with er.activate(KR_U):
        er.info_line_msg("q1 = 0.5")
    assert [r.getMessage() for r in caplog.records] == ["q1 = 0.5"]


def test_rob_kin_chk_travel_range_uses_the_active_robot():
    with er.activate(KR_U):
        q = np.array([190, 0, 0, 0, 0, 0]) * er.RAD  # A1 +-185: -170 is the alternative
        q_in, ok = er.rob_kin_chk_travel_range(q)
        assert ok and q_in[0] == pytest.approx(-170 * er.RAD)
        _, ok = er.rob_kin_chk_travel_range(np.array([0, 0, 0, 0, 130 * er.RAD, 0]))
        assert not ok
        _, ok = er.rob_kin_chk_travel_range(np.zeros((3, 6)))
        assert ok.shape == (3,) and ok.all()


def test_read_only_arrays_cannot_be_made_writable_nor_change_their_source():
    mine = np.full(6, 0.1)
    with er.activate(KR_U, q_solut=mine):
        for a in (er.inq_q_solut(), er.inq_tTw(), er.inq_bT0()):
            with pytest.raises(ValueError):
                a.setflags(write=True)
        assert er.inq_q(0).flags.writeable and np.isnan(er.inq_q(0)).all()
    mine[0] = 5.0  # the caller's array is the caller's: the context holds a copy
    with er.activate(KR_U, q_solut=mine) as ctx:
        mine[1] = 7.0
        assert ctx.q_solut[1] == 0.1 and ctx.q_solut[0] == 5.0
    np.testing.assert_array_equal(KR_U.tool, er.load_robot(ROBOTS / "kr125_universal.toml").tool)
