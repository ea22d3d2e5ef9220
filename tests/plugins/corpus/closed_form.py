"""Corpus of correct plugins: closed-form inverses of two arms, each written 7 ways.

- a UR-type arm (non-spherical wrist), ``tutorial/robots/ur5_dh.toml``: DH alpha = 90,
  0, 0, 90, -90, 0 deg with a1 = a4 = a5 = a6 = 0;
- an OPW arm (spherical wrist), ``tutorial/robots/kr125_dh.toml``: DH alpha = 90, 0, 90,
  -90, 90, 0 deg with d2 = d3 = a4 = a5 = a6 = d5 = 0.

The robot's DH table picks the arm. One slot per way of writing it; the conformance
kit must pass every one of them (tests/test_conformance_corpus.py):

- slot 2 (a): returned pairs, wrist angle q5 = atan2(|s5|, c5) from the orientation
- slot 3 (b): the textbook wrist q5 = acos((p16z - d4) / d6), from the position
- slot 4 (c): EASY-ROB buffers (inq_q / inq_warnings), Unreach joints left unset
- slot 5 (d): NaN joints for Unreach configurations
- slot 6 (e): another fixed configuration order
- slot 7 (f): a wider Singular band (1e-6)
- slot 8 (g): joints wrapped to the other +-360 representative inside the range

Units: mm and rad. Configuration k: bit 2 the shoulder (q1 and q1 + 180 deg for the OPW
arm), bit 1 the sign of q5, bit 0 the elbow.
"""

import math

import numpy as np

import er_dvlp as er

#: |sin| of an angle below which the solution is one of infinitely many (Singular):
#: above sqrt(eps), so that an acos near 0 (error sqrt(eps)) is caught by it
SINGULAR_TOL = 1e-7
#: slack of the reach checks (cos of an angle beyond +-1 by rounding only)
REACH_SLACK = 1e-7
LABELS = [f"{sh}, q5 {wr}, elbow {el}" for sh in ("front", "back") for wr in "+-"
          for el in ("up", "down")]


def _dh(theta, d, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])


def _clip(c):
    """cos/sin of an angle: None beyond the reach slack, else clipped to [-1, 1]."""
    if not abs(c) <= 1.0 + REACH_SLACK:
        return None
    return max(-1.0, min(1.0, c))


def solve(bTt, wrist="atan2", singular_tol=SINGULAR_TOL):
    """The 8 DH angle vectors (or None) and warnings, in configuration order."""
    dh = er.inq_rob_dh_activ()
    if dh[3].alfa < 0:
        return solve_opw(bTt, dh, wrist, singular_tol)
    return solve_ur(bTt, dh, wrist, singular_tol)


def solve_opw(bTt, dh, wrist, singular_tol):
    """OPW arm: wrist centre -> q1 (front/back), q3 (elbow), q2; then the wrist R36."""
    d1, a1, a2, a3, d4, d6 = dh[0].d, dh[0].a, dh[1].a, dh[2].a, dh[3].d, dh[5].d
    T = np.linalg.solve(er.inq_bT0(), bTt)
    wc = T[:3, 3] - d6 * T[:3, 2]
    L, phi = math.hypot(a3, d4), math.atan2(d4, a3)
    size = abs(a1) + abs(d1) + abs(a2) + L
    cur = er.inq_q_solut()
    out = []
    for k in range(8):
        back, s_wr, s_el = k >= 4, (1 if k % 4 < 2 else -1), (1 if k % 2 == 0 else -1)
        warning = er.WARN_OK
        if math.hypot(wc[0], wc[1]) < singular_tol * size:
            th1 = float(er.inq_verpolt()[0] * cur[0])  # on axis 1: keep the current q1
            warning = er.WARN_SINGULAR
        else:
            th1 = math.atan2(wc[1], wc[0])
        th1 += math.pi if back else 0.0
        p1 = np.linalg.solve(_dh(th1, d1, a1, dh[0].alfa), np.append(wc, 1.0))[:3]
        c = _clip((p1 @ p1 - a2 * a2 - L * L) / (2 * a2 * L))
        if c is None:
            out.append((None, er.WARN_UNREACH))
            continue
        th3 = phi + s_el * math.acos(c)
        if abs(math.sin(th3 - phi)) < singular_tol:
            warning = er.WARN_SINGULAR  # stretched or folded
        s3, c3 = math.sin(th3), math.cos(th3)
        th2 = math.atan2(p1[1], p1[0]) - math.atan2(a3 * s3 - d4 * c3, a2 + a3 * c3 + d4 * s3)
        T03 = _dh(th1, d1, a1, dh[0].alfa) @ _dh(th2, 0.0, a2, dh[1].alfa) \
            @ _dh(th3, 0.0, a3, dh[2].alfa)
        R = T03[:3, :3].T @ T[:3, :3]  # R36 = Rz(q4) Rx(-90) Rz(q5) Rx(90) Rz(q6)
        if wrist == "acos":
            th5 = s_wr * math.acos(max(-1.0, min(1.0, R[2, 2])))
        else:
            th5 = s_wr * math.atan2(math.hypot(R[0, 2], R[1, 2]), R[2, 2])
        s5 = math.sin(th5)
        if abs(s5) < singular_tol:  # axes 4 and 6 in line: keep the current q4
            th4 = float(er.inq_verpolt()[3] * cur[3] - er.inq_joint_offset()[3])
            warning = er.WARN_SINGULAR
        else:
            th4 = math.atan2(R[1, 2] / s5, R[0, 2] / s5)
        M = (_dh(th4, d4, 0.0, dh[3].alfa) @ _dh(th5, 0.0, 0.0, dh[4].alfa))[:3, :3].T \
            @ R  # = Rz(q6)
        th6 = math.atan2(M[1, 0], M[0, 0])
        out.append((np.array([th1, th2, th3, th4, th5, th6]), warning))
    return out


def solve_ur(bTt, dh, wrist, singular_tol):
    """UR-type arm: wrist point p05 -> q1 (shoulder), q5 (wrist), q6, then q3, q2, q4."""
    d1, a2, a3, d4, d5, d6 = dh[0].d, dh[1].a, dh[2].a, dh[3].d, dh[4].d, dh[5].d
    T = np.linalg.solve(er.inq_bT0(), bTt)
    p05 = T[:3, 3] - d6 * T[:3, 2]
    r = math.hypot(p05[0], p05[1])
    out = []
    for k in range(8):
        s_sh, s_wr, s_el = (1 if k < 4 else -1), (1 if k % 4 < 2 else -1), \
            (1 if k % 2 == 0 else -1)
        c = _clip(d4 / r) if r > 0 else None
        if c is None:
            out.append((None, er.WARN_UNREACH))
            continue
        warning = er.WARN_OK
        th1 = math.atan2(p05[1], p05[0]) + math.pi / 2 + s_sh * math.acos(c)
        if r * math.sqrt(max(0.0, 1 - c * c)) < singular_tol * (abs(a2) + abs(a3)):
            warning = er.WARN_SINGULAR  # the wrist point on the shoulder's cylinder
        T16 = np.linalg.solve(_dh(th1, d1, 0.0, dh[0].alfa), T)
        c5 = _clip((T16[2, 3] - d4) / d6)
        if c5 is None:
            out.append((None, er.WARN_UNREACH))
            continue
        if wrist == "acos":
            th5 = s_wr * math.acos(c5)
        else:  # sin and cos from the orientation: accurate at q5 = 0 too
            th5 = s_wr * math.atan2(math.hypot(T16[2, 0], T16[2, 1]), T16[2, 2])
        s5 = math.sin(th5)
        if abs(s5) < singular_tol:
            # one of infinitely many: only q6 + q234 is fixed, and q6 places the elbow;
            # the current q6 if the elbow reaches from there, else one that reaches
            th6 = _free_q6(T16, dh)
            warning = er.WARN_SINGULAR
        else:
            th6 = math.atan2(-T16[2, 1] / s5, T16[2, 0] / s5)
        T14 = T16 @ np.linalg.inv(_dh(th6, d6, 0.0, dh[5].alfa)) \
            @ np.linalg.inv(_dh(th5, d5, 0.0, dh[4].alfa))
        th234 = math.atan2(T14[1, 0], T14[0, 0])
        x, y = T14[0, 3], T14[1, 3]  # origin 4 in frame 1: a2, a3 in the plane
        c3 = _clip((x * x + y * y - a2 * a2 - a3 * a3) / (2 * a2 * a3))
        if c3 is None:
            out.append((None, er.WARN_UNREACH))
            continue
        th3 = s_el * math.acos(c3)
        if abs(math.sin(th3)) < singular_tol:
            warning = er.WARN_SINGULAR  # stretched or folded elbow
        th2 = math.atan2(y, x) - math.atan2(a3 * math.sin(th3), a2 + a3 * math.cos(th3))
        th4 = th234 - th2 - th3
        out.append((np.array([th1, th2, th3, th4, th5, th6]), warning))
    return out


def _free_q6(T16, dh):
    """q6 (DH angle) at a wrist singularity, where only q6 + q234 is fixed and q6 places
    the elbow: the planar distance |p14|^2 = K - 2 d5 sin(alpha5) R cos(t - t0). The
    current q6 when the elbow reaches from there, else the one that puts the elbow
    nearest a right angle (or exactly stretched / folded when that is all it reaches)."""
    a2, a3, d5, d6 = dh[1].a, dh[2].a, dh[4].d, dh[5].d
    sa, ca = math.sin(dh[4].alfa), math.cos(dh[4].alfa)
    z5, x6, y6 = T16[:3, 2], T16[:3, 0], T16[:3, 1]
    P = (T16[:3, 3] - d6 * z5 - d5 * ca * z5)[:2]
    A, B = np.cross(z5, x6)[:2], np.cross(z5, y6)[:2]
    u, v = float(P @ A), float(-(P @ B))
    R, t0 = math.hypot(u, v), math.atan2(v, u)
    K = float(P @ P) + (d5 * sa) ** 2
    m = 2 * d5 * sa * R

    def c3(t):
        return (K - m * math.cos(t - t0) - a2 * a2 - a3 * a3) / (2 * a2 * a3)

    cur = (er.inq_verpolt()[5] * er.inq_q_solut()[5] - er.inq_joint_offset()[5]
           + dh[5].theta)
    if abs(c3(cur)) <= 1.0 or abs(m) < 1e-12:
        return cur
    f = min(max(a2 * a2 + a3 * a3, K - abs(m)), K + abs(m))
    return t0 + math.acos(max(-1.0, min(1.0, (K - f) / m)))


def to_joints(theta):
    """DH angles -> joint values q = verpolt * (theta - theta_dh + offset), wrapped to
    (-pi, pi] and then to the travel range."""
    dh = er.inq_rob_dh_activ()
    q = er.inq_verpolt() * (theta - np.array([j.theta for j in dh]) + er.inq_joint_offset())
    q = np.angle(np.exp(1j * q))
    return er.rob_kin_chk_travel_range(q)


def _pairs(bTt, wrist="atan2", singular_tol=SINGULAR_TOL, order=range(8), nan=False,
           wrap=False):
    pairs = []
    for theta, w in (solve(bTt, wrist, singular_tol)[k] for k in order):
        if theta is None:
            # the current joints for an Unreach configuration (or NaN: variant d)
            pairs.append((np.full(6, np.nan) if nan else er.inq_q_solut().copy(), w))
            continue
        q, inside = to_joints(theta)
        if wrap:  # the other representative, still inside +-360
            q = np.where(q < 0, q + 2 * math.pi, q - 2 * math.pi)
            q, inside = er.rob_kin_chk_travel_range(q)
        pairs.append((q, w if inside else er.WARN_SWE_EXCEED))
    return pairs


def inverse_a(bTt):
    return _pairs(bTt)


def inverse_b(bTt):
    return _pairs(bTt, wrist="acos")


def inverse_c(bTt):
    for k, (theta, w) in enumerate(solve(bTt)):
        er.inq_warnings()[k] = w
        if theta is not None:
            q, inside = to_joints(theta)
            er.inq_q(k)[:] = q
            if not inside:
                er.inq_warnings()[k] = er.WARN_SWE_EXCEED


def inverse_d(bTt):
    return _pairs(bTt, nan=True)


ORDER_E = [7, 6, 5, 4, 3, 2, 1, 0]


def inverse_e(bTt):
    return _pairs(bTt, order=ORDER_E)


def inverse_f(bTt):
    return _pairs(bTt, singular_tol=1e-6)


def inverse_g(bTt):
    return _pairs(bTt, wrap=True)


VARIANTS = {"a": (2, inverse_a), "b": (3, inverse_b), "c": (4, inverse_c),
            "d": (5, inverse_d), "e": (6, inverse_e), "f": (7, inverse_f),
            "g": (8, inverse_g)}


@er.hookimpl
def er_register_kinematics(register):
    for name, (slot, inverse) in VARIANTS.items():
        try:  # labels: a host that knows them (issue 11, item 7)
            register(slot=slot, name=f"corpus ({name})", inverse=inverse, configs=8,
                     labels=LABELS)
        except TypeError:
            register(slot=slot, name=f"corpus ({name})", inverse=inverse, configs=8)
