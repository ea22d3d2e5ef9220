"""Reachability maps: agreement with brute-force inverses, orientation sets, files."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er
from er_dvlp import reach
from er_dvlp.jacobian import manipulability
from er_dvlp.reach import Grid, ReachError, ReachMap, compute_map, load_map

KR125 = ROBOTS / "kr125_dh.toml"
SR6 = ROBOTS / "sr6_dh.toml"
CODES = [int(w) for w in er.Warn]


def brute_force(path, grid, orientations, number, count_singular=False, layer=None):
    """The map, one target at a time with host.inverse, in plain loops."""
    host = er.Host(path)
    robot = host.robot
    nx, ny, nz = grid.shape
    m = len(orientations)
    fraction = np.zeros((nx, ny, nz))
    counts = None
    best = np.full((nx, ny, nz), np.nan)
    for i, x in enumerate(grid.x):
        for j, y in enumerate(grid.y):
            for k, z in enumerate(grid.z):
                reached = 0
                for R in orientations.rotations:
                    T = np.eye(4)
                    T[:3, :3], T[:3, 3] = R, (x, y, z)
                    res = host.inverse(T @ er.invT(robot.tool), number=number)
                    if counts is None:
                        counts = np.zeros((nx, ny, nz, res.configs, len(CODES)), int)
                    good = [w == er.WARN_OK or (count_singular and w == er.WARN_SINGULAR)
                            for w in res.warnings]
                    reached += any(good)
                    for c, w in enumerate(res.warnings):
                        counts[i, j, k, c, int(w)] += 1
                        if good[c] and layer == "manipulability":
                            v = float(manipulability(robot.jacobian(res.q[c])))
                            best[i, j, k] = np.fmax(best[i, j, k], v)
                        elif good[c] and layer == "limits":
                            lo, hi = robot.lower, robot.upper
                            v = float(np.min(np.minimum(res.q[c] - lo, hi - res.q[c])
                                             / (hi - lo)))
                            best[i, j, k] = np.fmax(best[i, j, k], v)
                fraction[i, j, k] = reached / m
    return fraction, counts, best


def test_kr125_map_equals_brute_force_inverses():
    grid = Grid.box([600, 2100, -500, 500, 0, 2000], 500)  # 4 x 3 x 5, inside and out
    ori = reach.cone("-z", 40 * er.RAD, 6)
    m = compute_map(KR125, grid, ori, number=17, layer="manipulability", block_pairs=50)
    f, c, best = brute_force(KR125, grid, ori, 17, layer="manipulability")
    assert m.fraction.shape == (4, 3, 5) and m.counts.shape == (4, 3, 5, 8, 6)
    np.testing.assert_array_equal(m.fraction, f)
    np.testing.assert_array_equal(m.counts, c)
    np.testing.assert_allclose(m.layer, best, rtol=1e-9, equal_nan=True)
    assert 0 < m.fraction.mean() < 1  # the grid holds reached and unreached voxels
    assert m.config_labels[0] == "front, elbow up, no flip" and m.number == 17


def test_sr6_map_equals_brute_force_and_sees_only_vertical_tools():
    grid = Grid.box([-600, 600, -300, 300, 300, 600], 150)  # 9 x 5 x 3 (TIP z 430..630)
    ori = reach.OrientationSet.custom(np.concatenate([
        reach.fixed(0, 0, 0).rotations, reach.fixed(0.7, 0, 0).rotations,
        reach.fixed(0, 0.5 * np.pi, 0).rotations]))
    m = compute_map(SR6, grid, ori, number=19, layer="limits")
    f, c, best = brute_force(SR6, grid, ori, 19, layer="limits")
    np.testing.assert_array_equal(m.fraction, f)
    np.testing.assert_array_equal(m.counts, c)
    np.testing.assert_allclose(m.layer, best, rtol=1e-12, equal_nan=True)
    # a SCARA turns its tool only about the vertical: the horizontal tool is never reached
    assert m.fraction.max() == pytest.approx(2 / 3)
    assert m.fraction[:, :, 0].max() == 0.0  # z 300 lies below the quill's stroke
    ok = m.counts[..., int(er.WARN_OK)]
    assert ok.max() == 2 and (m.counts[..., int(er.WARN_UNREACH)] >= 1).all()


def test_sr6_tool_turned_upside_down_is_unreach():
    grid = Grid.box([300, 300, 0, 0, 600, 600], 100)
    down = reach.fixed(0, np.pi, 0)  # the SR6's TIP points up (a = +z) in every pose
    m = compute_map(SR6, grid, down, number=19)
    assert m.fraction.max() == 0.0


def test_plugin_slot_runs_one_target_at_a_time_and_agrees():
    grid = Grid.box([1000, 1600, 0, 0, 800, 1400], 600)
    ori = reach.uniform(3)
    m = compute_map(KR125, grid, ori)  # the robot file's slot 11: a user plugin
    f, c, _ = brute_force(KR125, grid, ori, 11)
    assert m.number == 11
    np.testing.assert_array_equal(m.fraction, f)
    np.testing.assert_array_equal(m.counts, c)


def test_counts_add_up_and_singular_only_adds():
    grid = Grid.box([0, 2000, 0, 0, 0, 2400], 400)
    ori = reach.cone("z", 90 * er.RAD, 5)
    a = compute_map(KR125, grid, ori, number=17)
    b = compute_map(KR125, grid, ori, number=17, count_singular=True)
    assert (a.counts.sum(axis=-1) == len(ori)).all()  # every orientation gets one code
    np.testing.assert_array_equal(a.counts, b.counts)
    assert (b.fraction >= a.fraction).all()
    for k in range(8):  # any configuration reaches at least what one configuration does
        assert (a.fraction >= a.reached(k) - 1e-15).all()


def test_tool_frame_is_taken_off_the_targets():
    robot = er.load_robot(KR125)
    tool = er.xyzabc_to_frame([0, 0, 200, 0, 0, 0])
    with_tool = robot.replace(tool=tool)
    ori = reach.fixed(0, np.pi, 0)  # tool pointing down
    grid = Grid.box([1400, 1400, 0, 0, 1000, 1000], 100)
    m = compute_map(with_tool, grid, ori, number=17)
    shifted = Grid.box([1400, 1400, 0, 0, 1200, 1200], 100)  # the TIP lies 200 mm above
    n = compute_map(robot, shifted, ori, number=17)
    np.testing.assert_array_equal(m.counts, n.counts)


def test_a_pickled_robot_gives_the_same_map():
    # what a dask worker gets: the Robot object itself, no robot file
    import pickle

    robot = er.load_robot(KR125)
    back = pickle.loads(pickle.dumps(robot.replace(bodies=())))
    grid = Grid.box([0, 2000, -1000, 1000, 0, 2000], 500)
    a = compute_map(robot, grid, reach.uniform(6), number=17, layer="manipulability")
    b = compute_map(back, grid, reach.uniform(6), number=17, layer="manipulability")
    assert a.equal(b)


# --- orientation sets --------------------------------------------------------------


def _rotations_ok(R):
    np.testing.assert_allclose(np.swapaxes(R, 1, 2) @ R, np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)


def _angles(A, B):
    tr = np.einsum("aij,bij->ab", A, B)
    return np.arccos(np.clip((tr - 1) / 2, -1, 1))


def test_uniform_set_covers_so3_evenly():
    s = reach.uniform(300)
    _rotations_ok(s.rotations)
    d = _angles(s.rotations, s.rotations) + 10 * np.eye(300)
    assert d.min() > 0.35  # no two alike (300 random rotations come within ~0.08 rad)
    rng = np.random.default_rng(1)
    q = rng.normal(size=(2000, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    w, x, y, z = q.T
    Rr = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                   2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                   2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                  axis=1).reshape(-1, 3, 3)
    nearest = _angles(Rr, s.rotations).min(axis=1)
    # every rotation lies near a member: a ball of 0.4 rad holds 1/300 of SO(3), so
    # 0.6 rad is a tight covering (300 random rotations leave holes of ~0.85 rad)
    assert nearest.max() < 0.6
    # as many members in each half of the rotation angles as uniform measure says
    ang = np.arccos(np.clip((np.trace(s.rotations, axis1=1, axis2=2) - 1) / 2, -1, 1))
    share = np.mean(ang < np.pi / 2)  # uniform SO(3): (pi/2 - 1)/pi of the mass
    assert abs(share - (np.pi / 2 - 1) / np.pi) < 0.03


def test_cone_axes_lie_in_the_cone_and_spread():
    s = reach.cone("-z", 30 * er.RAD, 50)
    _rotations_ok(s.rotations)
    a = s.tool_axes
    tilt = np.arccos(np.clip(-a[:, 2], -1, 1))
    assert tilt.max() <= 30 * er.RAD + 1e-12 and tilt.max() > 28 * er.RAD
    # equal area: the share within the half-area cap is a half
    half_cap = np.arccos(1 - (1 - np.cos(30 * er.RAD)) / 2)
    assert np.mean(tilt < half_cap) == 0.5
    np.testing.assert_allclose(reach.cone("x", 0.3, 1).tool_axes, [[1, 0, 0]], atol=1e-15)
    down = reach.cone("-z", 0.3, 1).rotations[0]
    np.testing.assert_allclose(down, np.diag([-1.0, 1.0, -1.0]), atol=1e-15)
    vec = reach.cone("1/1/0", 0.0, 1).tool_axes[0]
    np.testing.assert_allclose(vec, [2**-0.5, 2**-0.5, 0], atol=1e-15)


def test_orientation_specs_parse_and_refuse():
    assert len(reach.parse_orientations("uniform:64")) == 64
    np.testing.assert_allclose(reach.parse_orientations("fixed:10,20,30").rotations[0],
                               er.abc_to_frame(np.array([10, 20, 30]) * er.RAD)[:3, :3])
    assert reach.parse_orientations("cone:-z,30,16").spec == "cone:-z,30,16"
    for bad in ("sphere:3", "uniform:0", "uniform:x", "cone:q,30,4", "cone:z,0,4",
                "cone:z,200,4", "fixed:1,2", "fixed:1,nan,2", "", "uniform:70000"):
        with pytest.raises(ReachError):
            reach.parse_orientations(bad)


# --- grid ----------------------------------------------------------------------------


def test_grid_axes_and_refusals():
    g = Grid.box([0, 100, -50, 50, 7, 7], 25)
    assert g.shape == (5, 5, 1) and g.size == 25
    np.testing.assert_array_equal(g.x, [0, 25, 50, 75, 100])
    np.testing.assert_array_equal(g.points(6, 7), [[25, -25, 7]])  # z fastest, then y
    assert [b for b in g.blocks(10)] == [(0, 10), (10, 20), (20, 25)]
    for bounds, step in (([0, -1, 0, 1, 0, 1], 1), ([0, 1, 0, 1, 0, 1], 0),
                         ([0, 1, 0, 1, 0, 1], -5), ([0, np.nan, 0, 1, 0, 1], 1),
                         ([0, 1, 0, 1, 0, 1], np.inf), ([0, 1e6, 0, 1e6, 0, 1e6], 0.1),
                         ([0, 1, 0, 1], 1)):
        with pytest.raises(ReachError):
            Grid.box(bounds, step)
    assert Grid.box([0, 1e4, 0, 1e4, 0, 1e4], 10, force=True).size == 1001 ** 3


# --- files, summary, picture -----------------------------------------------------------


def test_save_and_load_are_exact(tmp_path):
    grid = Grid.box([500, 2500, -1000, 1000, 0, 1500], 500)
    m = compute_map(KR125, grid, reach.uniform(7), number=17, layer="limits")
    assert np.isnan(m.layer).any() and np.isfinite(m.layer).any()
    back = load_map(m.save(tmp_path / "map.npz"))
    assert back.equal(m) and m.equal(back)
    for name in ("x", "y", "z", "fraction", "counts", "layer", "base"):
        a, b = getattr(m, name), getattr(back, name)
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(back.orientations.rotations, m.orientations.rotations)
    assert (back.robot, back.number, back.solver, back.config_labels, back.step) == (
        m.robot, m.number, m.solver, m.config_labels, 500.0)
    other = compute_map(KR125, grid, reach.uniform(7), number=17, layer="limits",
                        count_singular=True)
    assert not other.equal(m)
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ReachError, match="not a reachability map"):
        load_map(tmp_path / "other.npz")
    with pytest.raises(ReachError, match="no such"):
        load_map(tmp_path / "missing.npz")
    with pytest.raises(ReachError, match=r"\.npz"):
        m.save(tmp_path / "map.txt")


def test_zarr_round_trip(tmp_path):
    pytest.importorskip("zarr")
    grid = Grid.box([500, 2500, 0, 0, 0, 1500], 500)
    m = compute_map(KR125, grid, reach.uniform(5), number=17, layer="manipulability")
    assert load_map(m.save(tmp_path / "map.zarr")).equal(m)


def _synthetic(fraction, step=100.0):
    nx, ny, nz = fraction.shape
    ori = reach.uniform(4)
    return ReachMap(x=np.arange(nx) * step, y=np.arange(ny) * step, z=np.arange(nz) * step,
                    fraction=fraction, counts=np.zeros((nx, ny, nz, 1, 6), np.uint16),
                    step=step, orientations=ori, robot="test", number=17, sub_id=0,
                    solver="test", config_labels=("cfg 0",))


def test_summary_finds_the_largest_fully_reached_cube():
    f = np.full((10, 8, 6), 0.5)
    f[0] = 0.0
    f[2:6, 3:7, 1:5] = 1.0  # a 4-voxel cube
    f[8, 0, 0] = 1.0  # a lone voxel
    s = reach.summary(_synthetic(f))
    assert (s.voxels, s.reached, s.full) == (480, 432, 65)
    assert s.reached_volume_mm3 == 432 * 1e6 and s.full_volume_mm3 == 65e6
    assert s.cube_side_mm == 400.0 and s.cube_centre_mm == (350.0, 450.0, 250.0)
    assert s.cube_min_fraction == 1.0 and s.cube_mean_fraction == 1.0
    assert "0.432 m^3" in s.lines()[0]
    s = reach.summary(_synthetic(np.zeros((3, 3, 3))))
    assert s.cube_centre_mm is None and "none" in s.lines()[-1]


def test_slice_picture(tmp_path):
    plt = pytest.importorskip("matplotlib.pyplot")
    grid = Grid.box([-2000, 2000, -2000, 2000, 1200, 1200], 200)
    m = compute_map(KR125, grid, reach.cone("-z", 30 * er.RAD, 4), number=17)
    out = reach.save_slice(m, "z", 1200, tmp_path / "s.png")
    img = plt.imread(out)[..., :3]
    assert img.shape == (600, 720, 3)
    assert img.std() > 0.05
    yellow = (img[..., 0] > 0.8) & (img[..., 1] > 0.8) & (img[..., 2] < 0.3)
    assert yellow.mean() > 0.05  # fully reached voxels (viridis 1.0) fill much of the slice
    with pytest.raises(ReachError, match="outside"):
        reach.save_slice(m, "z", 2000, tmp_path / "t.png")
