"""Hypothesis strategies for kinematics: joint vectors, targets, singular poses, robots.

Units as in the Python API: rad for rotary joints, mm for linear ones and for lengths.
Every strategy shrinks toward simple values (zero joints, range ends), so a failing
property reports a joint vector a person can read.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.typing import NDArray

from ..robot import Robot
from ._box import sampling_box

__all__ = [
    "axis_one_crossings",
    "axis_one_joint_vectors",
    "joint_vectors",
    "opw_robots",
    "random_frames",
    "reachable_targets",
    "rotations",
    "rotations_batch",
    "sampling_box",
    "scaras",
    "shoulder_singular_targets",
    "singular_joint_vectors",
    "unreachable_targets",
]

Array = NDArray[np.float64]


def joint_vectors(robot: Robot, ends_bias: bool = True) -> st.SearchStrategy[Array]:
    """Joint vectors ``(dofs,)`` inside the travel ranges, biased toward the range ends
    and zero (where plugins break: +-360 alternatives, sign changes, stretched arms)."""
    lo, hi = sampling_box(robot)
    elems = []
    for a, b, rot in zip(lo, hi, robot.rotary, strict=True):
        # rotary joints are drawn in degrees: they shrink toward round degree values
        f = 180.0 / np.pi if rot else 1.0
        s: st.SearchStrategy[float] = st.floats(float(a) * f, float(b) * f,
                                                allow_nan=False).map(
            lambda x, f=f, a=a, b=b: float(min(max(x / f, a), b)))
        if ends_bias:
            special = [float(a), float(b)] + ([0.0] if a <= 0.0 <= b else [])
            s = st.one_of(s, st.sampled_from(special))
        elems.append(s)
    return st.tuples(*elems).map(lambda t: np.array(t, dtype=np.float64))


def reachable_targets(robot: Robot, forward: Any = None) -> st.SearchStrategy[
        tuple[Array, Array]]:
    """``(q, bTt)`` pairs: a joint vector in the ranges and its TIP frame (base -> TIP).
    ``forward`` defaults to ``robot.forward`` (pass ``host.forward`` for plugin robots)."""
    fk = forward or robot.forward
    return joint_vectors(robot).map(lambda q: (q, fk(q)))


def axis_one_joint_vectors(robot: Robot, host: Any = None) -> st.SearchStrategy[Array]:
    """Joint vectors ``(dofs,)`` in the ranges whose target is special by where it lies:
    a wrist point or the TIP on axis 1 (straight above or below the base of an arm with
    a vertical axis 1), found numerically for any arm. Nothing (an empty strategy) for
    a linear axis 1, a plugin robot or an arm whose points never reach axis 1."""
    from ._singular import on_axis_one

    if host is None:
        from ..host import Host

        host = Host(robot, entry_points=False)
    A, _ = on_axis_one(host)
    if not len(A):
        return st.nothing()
    return st.integers(0, len(A) - 1).map(lambda i: A[i].copy())


def axis_one_crossings(robot: Robot, host: Any = None) -> st.SearchStrategy[
        tuple[Array, Array]]:
    """Short joint paths ``(q, dq)`` (``q + t dq``, t in 0..1) along which a wrist point
    or the TIP crosses axis 1 (axis 1 itself still), the crossing inside the path:
    where a label taken from the side of axis 1 flips. Nothing where no point reaches
    axis 1 (see :func:`axis_one_joint_vectors`)."""
    from ._singular import on_axis_one

    if host is None:
        from ..host import Host

        host = Host(robot, entry_points=False)
    A, D = on_axis_one(host)
    if not len(A):
        return st.nothing()

    def path(ex: tuple[int, float, float]) -> tuple[Array, Array]:
        i, span, at = ex
        return A[i] - at * span * D[i], span * D[i]

    return st.tuples(st.integers(0, len(A) - 1), st.floats(0.04, 0.4),
                     st.floats(0.2, 0.8)).map(path)


def unreachable_targets(robot: Robot, forward: Any = None) -> st.SearchStrategy[Array]:
    """Frames beyond the robot's reach: a reachable frame pushed 2 to 10 times its
    reach away from the base, along a direction drawn at random."""
    fk = forward or robot.forward
    reach = _reach(robot, fk)

    @st.composite
    def build(draw: st.DrawFn) -> Array:
        q = draw(joint_vectors(robot, ends_bias=False))
        T = np.array(fk(q), dtype=np.float64)
        d = draw(arrays(np.float64, 3, elements=st.floats(-1.0, 1.0)))
        n = np.linalg.norm(d)
        d = np.array([1.0, 0.0, 0.0]) if n < 1e-3 else d / n
        k = draw(st.floats(2.0, 10.0))
        T[:3, 3] = robot.base[:3, 3] + k * reach * d
        return T

    return build()


def _reach(robot: Robot, fk: Any) -> float:
    lo, hi = sampling_box(robot)
    rng = np.random.default_rng(0)
    Q = rng.uniform(lo, hi, (256, robot.dofs))
    P = np.array([np.asarray(fk(q))[:3, 3] for q in Q])
    return float(np.linalg.norm(P - robot.base[:3, 3], axis=1).max()) * 1.05 + 1.0


def singular_joint_vectors(robot: Robot, eps: float = 1e-9,
                           host: Any = None) -> st.SearchStrategy[Array]:
    """Joint vectors at (or within ``eps`` of) a singular or special pose of any robot:
    numerically found singular poses (the Jacobian loses rank) with some axes moved to
    special values (multiples of 90 deg, stretched or folded links, range ends), and
    special values alone; for an OPW arm or a SCARA also its closed-form singular sets
    (the wrist, the stretched or folded elbow). ``host`` gives the forward kinematics of
    a plugin robot (default: a host of ``robot``)."""
    from ..solvers import opw, scara
    from ._singular import numeric_singular, special_values

    if host is None:
        from ..host import Host

        host = Host(robot, entry_points=False)
    found = numeric_singular(host)
    specials = special_values(host)
    lo, hi = sampling_box(robot)
    axes = [st.one_of(st.sampled_from(v), st.floats(float(a), float(b)))
            for v, a, b in zip(specials, lo, hi, strict=True)]
    special_q = st.tuples(*axes).map(lambda t: np.array(t, dtype=np.float64))

    kinds: list[st.SearchStrategy[Array]] = []
    bias = robot._bias  # type: ignore[attr-defined]
    tiny = st.floats(-eps, eps)

    def with_motion(i: int, value: float) -> st.SearchStrategy[Array]:
        def put(pair: tuple[Array, float]) -> Array:
            q, e = pair
            m = robot.theta(q) + bias
            m[i] = value + e
            return robot.q_from_theta(m - bias)
        return st.tuples(joint_vectors(robot, ends_bias=False), tiny).map(put)

    try:
        g = opw.geometry(robot)
    except Exception:
        g = None
    if g is not None:
        delta = float(np.arctan2(g.L3v[1], g.L3v[0]) - np.arctan2(g.L2v[1], g.L2v[0]))
        kinds.append(with_motion(4, 0.0) if g.order.name == "ZYZ"
                     else with_motion(4, np.pi / 2))
        kinds.append(with_motion(2, g.s3 * (-delta)))  # stretched: phi' = 0
        kinds.append(with_motion(2, g.s3 * (np.pi - delta)))  # folded
    else:
        try:
            sg = scara.geometry(robot)
        except Exception:
            sg = None
        if sg is not None:
            d = float(np.arctan2(sg.L2v[1], sg.L2v[0]) - np.arctan2(sg.L1v[1], sg.L1v[0]))
            kinds.append(with_motion(1, sg.signs[1] * (-d)))  # stretched arm
    if len(found):
        def keep_some(pair: tuple[int, Array, list[bool]]) -> Array:
            i, q, mask = pair
            out = found[i].copy()
            m = np.array(mask)
            out[m] = q[m]  # a special value on these axes, the singular pose elsewhere
            return out

        n = robot.dofs
        kinds.append(st.integers(0, len(found) - 1).map(lambda i: found[i].copy()))
        kinds.append(st.tuples(st.integers(0, len(found) - 1), special_q,
                               st.lists(st.booleans(), min_size=n, max_size=n))
                     .map(keep_some))
    kinds.append(special_q)
    kinds.append(axis_one_joint_vectors(robot, host))  # a point on axis 1 (if any)
    return st.one_of(kinds)


def shoulder_singular_targets(robot: Robot) -> st.SearchStrategy[Array]:
    """TIP frames whose wrist centre lies on axis 1 (OPW arms with b = 0)."""
    from ..solvers import opw

    g = opw.geometry(robot)

    @st.composite
    def build(draw: st.DrawFn) -> Array:
        R = draw(rotations())
        z = draw(st.floats(0.2, 1.0)) * (g.l2 + g.l3)
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = np.array([0.0, 0.0, z]) - R @ g.c_tip
        return g.A @ T

    return build()


@st.composite
def rotations(draw: st.DrawFn) -> Array:
    """Rotations ``(3, 3)`` from unit quaternions (shrinking toward the identity)."""
    q = draw(arrays(np.float64, 4, elements=st.floats(-1.0, 1.0, allow_nan=False)))
    q[0] += 1.0  # the identity is the simplest rotation
    n = np.linalg.norm(q)
    w, x, y, z = q / n if n > 1e-6 else (1.0, 0.0, 0.0, 0.0)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def rotations_batch(rng: np.random.Generator, n: int) -> Array:
    """``n`` rotations ``(n, 3, 3)`` uniform on SO(3) (normalised Gaussian quaternions)."""
    qv = rng.normal(size=(n, 4))
    w, x, y, z = (qv / np.linalg.norm(qv, axis=1, keepdims=True)).T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


@st.composite
def random_frames(draw: st.DrawFn, extent: float = 3000.0) -> Array:
    """Frames ``(4, 4)`` with a random rotation and a position within +-extent mm."""
    T = np.eye(4)
    T[:3, :3] = draw(rotations())
    T[:3, 3] = draw(arrays(np.float64, 3, elements=st.floats(-extent, extent,
                                                              allow_nan=False)))
    return T


@st.composite
def opw_robots(draw: st.DrawFn) -> Robot:
    """Random 6R ortho-parallel arms with a spherical wrist (lengths a1 a2 b c1..c4 in
    mm, joint offsets and directions), as universal robots without travel ranges."""
    mm = st.floats(-800, 800, allow_nan=False).map(lambda x: round(x, 1))
    pos = st.floats(50, 1500, allow_nan=False).map(lambda x: round(x, 1))
    a1, a2, b = draw(mm), draw(mm), draw(st.sampled_from([0.0, 0.0, 35.0, -120.0]))
    c1, c2, c3, c4 = draw(mm), draw(pos), draw(pos), draw(st.floats(0, 300))
    offs = draw(st.lists(st.sampled_from([0.0, 90.0, -90.0, 30.0, 180.0]), min_size=6,
                         max_size=6))
    dirs = draw(st.lists(st.sampled_from([1, -1]), min_size=6, max_size=6))
    motions = [("Rz", a1, 0, c1), ("Ry", 0, 0, c2), ("Ry", a2, b, c3), ("Rz", 0, 0, 0),
               ("Ry", 0, 0, 0), ("Rz", 0, 0, c4)]
    joints = [{"motion": m, "x": x, "y": y, "z": z, "offset": o, "direction": d}
              for (m, x, y, z), o, d in zip(motions, offs, dirs, strict=True)]
    return Robot.from_dict({"name": f"random OPW a1={a1} a2={a2} b={b} c={c1},{c2},{c3},{c4}",
                            "kinematics": "universal", "joints": joints})


@st.composite
def scaras(draw: st.DrawFn) -> Robot:
    """Random RRTR SCARAs: arm lengths, stand, axis-4 length, directions and offsets."""
    l1, l2 = draw(st.floats(100, 600)), draw(st.floats(100, 600))
    l4z, base_z = draw(st.floats(-300, 300)), draw(st.floats(-300, 800))
    d = draw(st.lists(st.sampled_from([1, -1]), min_size=4, max_size=4))
    off = draw(st.lists(st.sampled_from([0.0, 90.0, -30.0]), min_size=4, max_size=4))
    return Robot.from_dict({
        "name": f"random SCARA {l1:.0f}/{l2:.0f}", "kinematics": "universal",
        "base": {"xyz": [0.0, 0.0, base_z]},
        "joints": [{"motion": "Rz", "x": l1, "direction": d[0], "offset": off[0]},
                   {"motion": "Rz", "x": l2, "direction": d[1], "offset": off[1]},
                   {"motion": "Tz", "direction": d[2], "range": [-200.0, 200.0]},
                   {"motion": "Rz", "z": l4z, "direction": d[3], "offset": off[3]}]})

