"""Closed form of the 5-axis arm five_axis.toml (4 configurations), correct and buggy.

The arm: axis 1 vertical (d1, a1), axes 2, 3 and 4 parallel (a2, a3; axis 4 the wrist
pitch), axis 5 the flange's roll (d5). It reaches a target when the tool axis (its z)
lies in the vertical plane through axis 1 and the wrist point (TIP - d5 z). Configuration
k: bit 1 the shoulder (q1 toward the wrist point: front; q1 + 180 deg: back), bit 0 the
elbow (q3 >= 0: up, else down).

"front" means the wrist point lies ahead of axis 1 along the arm's direction. Where the
wrist point crosses axis 1 (a regular pose: q1 follows the tool axis there) the branch
that was front goes on as back: no labelling of this arm is continuous everywhere. The
slots declare that with :func:`label_of` in their profile.

- slot 2: correct, with label_of;
- slot 3: correct, without label_of (the kit's stable-labels cannot tell the flip from a
  swap: it fails);
- slot 4: a bug: the back configurations' elbow labels swapped (label_of declared);
- slot 5: a bug: front / back taken from the side of the plane x = 0 the arm points to
  (a label swap on a regular plane), with a label_of that says so;
- slot 6: the same bug without label_of;
- slot 7: a bug: Unreach whenever the wrist point lies on axis 1 (a 6-axis arm's
  shoulder singularity, which this arm does not have there).

Units: mm and rad.
"""

import math

import numpy as np

import er_dvlp as er

SINGULAR_TOL = 1e-7
REACH_SLACK = 1e-7
#: the tool axis off the arm's plane [rad] (and the wrist point off it, per mm of the
#: arm's size) beyond which the target is not reachable
PLANE_TOL = 1e-10
LABELS = ["front, elbow up", "front, elbow down", "back, elbow up", "back, elbow down"]


def _dh(theta, d, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])


def _geometry():
    dh = er.inq_rob_dh_activ()
    return dh[0].d, dh[0].a, dh[1].a, dh[2].a, dh[4].d


def solve(bTt, x_sign=False, axis_unreach=False):
    """The 4 joint vectors (or None) and warnings, in configuration order."""
    d1, a1, a2, a3, d5 = _geometry()
    T = np.linalg.solve(er.inq_bT0(), bTt)
    z = T[:3, 2]
    w = T[:3, 3] - d5 * z  # the wrist point (axes 3 and 4 meet there)
    size = abs(a1) + abs(d1) + abs(a2) + abs(a3) + abs(d5)
    rw, rz = math.hypot(w[0], w[1]), math.hypot(z[0], z[1])
    warning0 = er.WARN_OK
    if axis_unreach and rw / size < 1e-9:  # the bug of slot 7 (a 6-axis arm's habit)
        return [(None, er.WARN_UNREACH)] * 4
    if rw / size < SINGULAR_TOL and rz < SINGULAR_TOL:  # axes 1 and 5 in line
        phi = float(er.inq_q_solut()[0])  # one of infinitely many: keep the current q1
        warning0 = er.WARN_SINGULAR
    elif rw / size >= rz:
        phi = math.atan2(w[1], w[0])
    else:  # the wrist point on (or next to) axis 1: the tool axis gives the plane
        phi = math.atan2(z[1], z[0])
        if w[0] * math.cos(phi) + w[1] * math.sin(phi) < 0:
            phi += math.pi  # front: the wrist point ahead (or on axis 1)
    if x_sign:  # the bug of slot 5: "front" is the side of the plane x = 0
        if math.cos(phi) < 0 or (math.cos(phi) == 0 and math.sin(phi) < 0):
            phi += math.pi
    n = np.array([-math.sin(phi), math.cos(phi), 0.0])
    if abs(n @ z) > PLANE_TOL or abs(n @ w) > PLANE_TOL * size:
        return [(None, er.WARN_UNREACH)] * 4  # the tool axis is off the arm's plane
    out = []
    for k in range(4):
        back, s_el = k >= 2, (1 if k % 2 == 0 else -1)
        warning = warning0
        th1 = phi + (math.pi if back else 0.0)
        u = np.array([math.cos(th1), math.sin(th1), 0.0])
        r, h = float(u @ w) - a1, float(w[2]) - d1
        c = (r * r + h * h - a2 * a2 - a3 * a3) / (2 * a2 * a3)
        if not abs(c) <= 1.0 + REACH_SLACK:
            out.append((None, er.WARN_UNREACH))
            continue
        c = max(-1.0, min(1.0, c))
        th3 = s_el * math.acos(c)
        if abs(math.sin(th3)) < SINGULAR_TOL:
            warning = er.WARN_SINGULAR  # stretched or folded
        th2 = math.atan2(h, r) - math.atan2(a3 * math.sin(th3), a2 + a3 * math.cos(th3))
        T03 = _dh(th1, d1, a1, math.pi / 2) @ _dh(th2, 0.0, a2, 0.0) @ _dh(th3, 0.0, a3, 0.0)
        z3 = T03[:3, :3].T @ z  # the tool axis in frame 3: (sin q4, -cos q4, 0)
        th4 = math.atan2(z3[0], -z3[1])
        R04 = T03[:3, :3] @ _dh(th4, 0.0, 0.0, math.pi / 2)[:3, :3]
        M = R04.T @ T[:3, :3]  # = Rz(q5)
        th5 = math.atan2(M[1, 0], M[0, 0])
        out.append((np.array([th1, th2, th3, th4, th5]), warning))
    return out


def _pairs(bTt, x_sign=False, swap_back=False, axis_unreach=False):
    pairs = []
    order = [0, 1, 3, 2] if swap_back else [0, 1, 2, 3]
    solved = solve(bTt, x_sign, axis_unreach)
    for k in order:
        theta, w = solved[k]
        if theta is None:
            pairs.append((er.inq_q_solut().copy(), w))
            continue
        q, inside = er.rob_kin_chk_travel_range(np.angle(np.exp(1j * theta)))
        pairs.append((q, w if inside else er.WARN_SWE_EXCEED))
    return pairs


def wrist_point(robot, q):
    """The wrist point [mm] of joints ``q`` (the origin of frame 4)."""
    return robot.link_frames(np.asarray(q, dtype=np.float64))[4, :3, 3]


def label_of(robot, q):
    """The configuration whose label joints ``q`` carry: front when the wrist point
    lies ahead of axis 1 along the arm's direction (the side flips where it crosses
    axis 1), elbow up when q3 >= 0."""
    w = wrist_point(robot, q) - robot.base[:3, 3]
    ahead = w[0] * math.cos(q[0]) + w[1] * math.sin(q[0])
    return (0 if ahead >= 0 else 2) + (0 if q[2] >= 0 else 1)


def label_of_x(robot, q):
    """Slot 5's labels, as it assigns them: front when the arm points toward x >= 0
    (the plane x = 0 is a regular pose)."""
    c, s = math.cos(q[0]), math.sin(q[0])
    return (0 if c > 0 or (c == 0 and s >= 0) else 2) + (0 if q[2] >= 0 else 1)


PROFILE = er.SolverProfile(label_of=label_of)
PROFILE_X = er.SolverProfile(label_of=label_of_x)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=2, name="5-axis closed form", inverse=_pairs, configs=4, labels=LABELS,
             profile=PROFILE)
    register(slot=3, name="5-axis closed form, no label_of", inverse=_pairs, configs=4,
             labels=LABELS)
    register(slot=4, name="5-axis: back labels swapped",
             inverse=lambda t: _pairs(t, swap_back=True), configs=4, labels=LABELS,
             profile=PROFILE)
    register(slot=5, name="5-axis: front from the sign of x",
             inverse=lambda t: _pairs(t, x_sign=True), configs=4, labels=LABELS,
             profile=PROFILE_X)
    register(slot=6, name="5-axis: front from the sign of x, no label_of",
             inverse=lambda t: _pairs(t, x_sign=True), configs=4, labels=LABELS)
    register(slot=7, name="5-axis: the wrist point on axis 1 called unreachable",
             inverse=lambda t: _pairs(t, axis_unreach=True), configs=4, labels=LABELS,
             profile=PROFILE)
