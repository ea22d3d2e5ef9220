from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import angle_vec3, frames, rotations

import er_dvlp as er
from er_dvlp.frames import travel_range_alternative

ORDERS = list(er.EulerOrder)


def test_rot_matches_textbook_matrices():
    a = 0.3
    c, s = np.cos(a), np.sin(a)
    np.testing.assert_allclose(er.rot(er.ROT_X, a), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_allclose(er.rot(er.ROT_Y, a), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    np.testing.assert_allclose(er.rot(er.ROT_Z, a), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    T = er.rob_kin_rot(er.ROT_Z, 180 * er.RAD)
    np.testing.assert_allclose(T, np.diag([-1.0, -1.0, 1.0, 1.0]), atol=1e-15)


def test_rot_rejects_unknown_axis():
    with pytest.raises(ValueError, match="ROT_X"):
        er.rot(3, 0.0)


@given(st.sampled_from(ORDERS), angle_vec3)
def test_vec_frame_vec_round_trip_all_orders(order, v):
    T = er.vec_idx_to_frame(v, order)
    back = er.frame_to_vec_idx(T, order)
    np.testing.assert_allclose(er.vec_idx_to_frame(back, order), T, atol=1e-9)
    a, b, c = back
    assert -np.pi <= a <= np.pi and -np.pi <= c <= np.pi
    if order.axes[0] == order.axes[2]:
        assert 0.0 <= b <= np.pi
    else:
        assert -np.pi / 2 <= b <= np.pi / 2


@given(st.sampled_from(ORDERS), rotations())
def test_frame_vec_frame_round_trip(order, R):
    v = er.frame_to_vec_idx(R, order)
    np.testing.assert_allclose(er.vec_idx_to_frame(v, order)[:3, :3], R, atol=1e-9)


@pytest.mark.parametrize("order", ORDERS)
def test_gimbal_lock_rule_puts_rotation_in_first_angle(order):
    i, _j, k = order.axes
    b = 0.0 if i == k else np.pi / 2
    T = er.vec_idx_to_frame([0.4, b, 0.3], order)
    v = er.frame_to_vec_idx(T, order)
    assert v[2] == 0.0
    np.testing.assert_allclose(er.vec_idx_to_frame(v, order), T, atol=1e-12)


def test_frame_to_vec_idx_is_batched():
    rng = np.random.default_rng(3)
    V = rng.uniform(-1, 1, (5, 7, 3))
    T = er.vec_idx_to_frame(V, er.ROT_ZYZ)
    assert T.shape == (5, 7, 4, 4)
    out = er.frame_to_vec_idx(T, er.ROT_ZYZ)
    one = np.array([[er.frame_to_vec_idx(T[i, j], er.ROT_ZYZ) for j in range(7)]
                    for i in range(5)])
    # one frame takes the compiled shortcut: the batch's values to rounding
    np.testing.assert_allclose(out, one, rtol=0, atol=1e-14)


def test_kuka_abc_is_zyx():
    T = er.xyzabc_to_frame([1, 2, 3, 0.1, 0.2, 0.3])
    R = er.rot(2, 0.1) @ er.rot(1, 0.2) @ er.rot(0, 0.3)
    np.testing.assert_allclose(T[:3, :3], R)
    np.testing.assert_allclose(er.frame_to_xyzabc(T), [1, 2, 3, 0.1, 0.2, 0.3])


@given(frames(), frames())
def test_mul_invT_T_and_inverse(A, B):
    np.testing.assert_allclose(er.mul_invT_T(A, B), np.linalg.inv(A) @ B, atol=1e-9)
    np.testing.assert_allclose(er.invT(A) @ A, np.eye(4), atol=1e-9)
    # to rounding: an entry that is 0 in exact arithmetic is ~1e-16, summed in another order
    np.testing.assert_allclose(er.T_mal_T(A, B), A @ B, atol=1e-9)
    R = er.R_mal_R(A, B)
    np.testing.assert_allclose(R[:3, :3], A[:3, :3] @ B[:3, :3], atol=1e-15)
    np.testing.assert_array_equal(R[:3, 3], 0.0)


@given(frames())
def test_products_stay_orthonormal(A):
    T = A
    for _ in range(50):
        T = er.T_mal_T(T, A)
    er.check_frame(T)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.eye(3), "shape"),
        (np.full((4, 4), np.nan), "NaN"),
        (np.diag([1.0, 1.0, 2.0, 1.0]), "orthonormal"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "det"),
        ("x", "numeric"),
    ],
)
def test_check_frame_refuses(bad, match):
    with pytest.raises(er.FrameError, match=match):
        er.check_frame(bad, "target")


def test_sssa_known_triangles():
    assert er.sssa(5.0, 3.0, 4.0) == pytest.approx(np.pi / 2)
    assert er.sssa(1.0, 1.0, 1.0) == pytest.approx(np.pi / 3)
    assert er.sssa(10.0, 1.0, 1.0) == pytest.approx(np.pi)  # clipped: no triangle
    assert er.ssa(1.0, 1.0, np.pi / 3) == pytest.approx(np.pi / 3)
    assert er.sas(3.0, 4.0, np.pi / 2) == pytest.approx(5.0)


@given(st.floats(1, 100), st.floats(1, 100), st.floats(0.01, 3.13))
def test_sssa_inverts_law_of_cosines(b, c, alpha):
    a = er.sas(b, c, alpha)
    assert er.sssa(a, b, c) == pytest.approx(alpha, abs=1e-6)


def test_travel_range_alternative_report_example():
    lo, hi = np.array([-225 * er.RAD]), np.array([45 * er.RAD])  # a 270 deg range
    q, ok = travel_range_alternative(np.array([135 * er.RAD]), lo, hi, [True])
    assert ok[0] and q[0] == pytest.approx(-225 * er.RAD)
    # a 0..180 range admits only +135
    q, ok = travel_range_alternative(np.array([-225 * er.RAD]), [0.0], [np.pi], [True])
    assert ok[0] and q[0] == pytest.approx(135 * er.RAD)
    # prismatic joints get no alternative
    q, ok = travel_range_alternative(np.array([400.0]), [0.0], [200.0], [False])
    assert not ok[0] and q[0] == 400.0


@given(st.floats(-20, 20), st.floats(-6, 0), st.floats(0, 6))
def test_travel_range_alternative_is_equivalent_and_inside(v, lo, hi):
    q, ok = travel_range_alternative(np.array([v]), [lo], [hi], [True])
    assert np.isclose(np.cos(q[0]), np.cos(v)) and np.isclose(np.sin(q[0]), np.sin(v))
    if ok[0]:
        assert lo - 1e-9 <= q[0] <= hi + 1e-9
    k = np.arange(-5, 6)
    eps = 1e-9  # the documented RANGE_EPS
    exists = np.any((v + 2 * np.pi * k >= lo - eps) & (v + 2 * np.pi * k <= hi + eps))
    assert bool(ok[0]) == bool(exists)


def test_parallel_trapezoid_of_known_shape():
    # base 10, top 4, both legs 5: an isosceles trapezoid of height 4 (3-4-5 triangles)
    alpha, delta, h = er.parallel_trapezoid(10.0, 5.0, 4.0, 5.0)
    assert alpha == pytest.approx(np.arctan2(4, 3)) and delta == pytest.approx(alpha)
    assert h == pytest.approx(4.0)
    # the top longer than the base: the legs lean outward
    alpha, _, h = er.parallel_trapezoid(4.0, 5.0, 10.0, 5.0)
    assert alpha == pytest.approx(np.pi - np.arctan2(4, 3)) and h == pytest.approx(4.0)
    assert np.isnan(er.parallel_trapezoid(5.0, 2.0, 5.0, 2.0)[0])  # a parallelogram


@given(rotations(), rotations())
def test_vec_angle_matches_rotation_angle(A, B):
    u, v = A[:, 0], B[:, 0]
    assert er.vec_angle(u, v) == pytest.approx(np.arccos(np.clip(u @ v, -1, 1)), abs=1e-7)
    assert er.vec_angle(u, u) == pytest.approx(0.0, abs=1e-15)
