"""The cores of the finished tutorial solvers (report 2.3.2 to 2.3.5), EASY-ROB style.

Corrections against the report (docs/tutorial/): the outer reach check from the first
stage on; the elevation delta measured against the arm's own forward direction (with
l1x the wrist centre can lie between axis 1 and the shoulder); the SCARA works on bTt
itself (the report's TCP detour of stage 05 is right only for a straight tool) and calls
a tilted target Unreach instead of turning it upright; Singular where the solution is
one of infinitely many.
"""

from __future__ import annotations

import math

import numpy as np

from er_dvlp import (
    RAD,
    ROT_Y,
    ROT_Z,
    ROT_ZYZ,
    WARN_OK,
    WARN_SINGULAR,
    WARN_SWE_EXCEED,
    WARN_UNREACH,
    R_mal_R,
    frame_to_vec_idx,
    inq_joint_offset,
    inq_num_configs,
    inq_num_dofs,
    inq_q,
    inq_verpolt,
    inq_warnings,
    mul_invT_T,
    rob_kin_chk_travel_range,
    rob_kin_rot,
    sssa,
)

#: |sin| of the wrist angle, the elbow angle, and the distance of the wrist centre from
#: axis 1 relative to the arm's size, below which a solution is Singular.
SINGULAR_TOL = 1e-6
#: |sin| of the elbow angle below which the arm is stretched or folded (Singular): there
#: the distance rr resolves the bend only to second order.
ELBOW_TOL = 1e-5
#: Tilt [rad] of a SCARA target's approach against the vertical that is still reachable.
TILT_TOL = 1e-6
#: How far [mm, rad] a parameter the solver assumes (zero, or the KR 125/2's angle) may
#: lie from it: robot files hold exact decimals, so anything beyond is another robot.
SHAPE_TOL = 1e-9

#: The DH table of the report's KUKA frames (2.3.2.3), axes 1..6: alpha and theta [deg]
#: fixed, and the entries that must be 0 [mm]; a, d read as lengths are not listed.
KUKA_DH = {"alpha": (90, 0, 90, -90, 90, 0), "theta": (0, 90, 0, 0, 0, 180),
           "zero_d": (1, 2, 4), "zero_a": (3, 4, 5)}
#: The DH table of the Bosch SCARA (2.3.5): every alpha and theta 0, and the zero entries.
SCARA_DH = {"alpha": (0, 0, 0, 0), "theta": (0, 0, 0, 0), "zero_d": (1, 2), "zero_a": (2, 3)}


def _angle_off(value, expected_deg):
    return abs(math.remainder(float(value) - expected_deg * RAD, 2 * math.pi))


def check_shape(who, dofs, *, dh=None, shape=None, z=None, x=None, y=None, zero_z=(),
                zero_x=()):
    """Refuse a robot outside the shape a finished solver solves, naming the parameter
    (the report's plugins read only some entries and assume the others): a
    :class:`~er_dvlp.KinematicsError` "DLL #10 (Sub_ID 1) solves ...: dh[1].d (d2) is
    50 mm, it must be 0"; the host shows it, the kit reports the robot as refused.

    ``dh`` with ``shape`` (:data:`KUKA_DH`, :data:`SCARA_DH`) for DH robots, or the
    universal lengths ``z``/``x``/``y`` with the indices that must be zero.
    """
    from er_dvlp import KinematicsError, inq_num_dofs

    bad = []
    if inq_num_dofs() != dofs:
        bad.append(f"the robot has {inq_num_dofs()} axes, not {dofs}")
    elif dh is not None:
        for k, want in enumerate(shape["alpha"]):
            if _angle_off(dh[k].alpha, want) > SHAPE_TOL:
                bad.append(f"dh[{k}].alpha (alpha{k + 1}) is {dh[k].alpha / RAD:g} deg, "
                           f"it must be {want}")
        for k, want in enumerate(shape["theta"]):
            if _angle_off(dh[k].theta, want) > SHAPE_TOL:
                bad.append(f"dh[{k}].theta (theta{k + 1}) is {dh[k].theta / RAD:g} deg, "
                           f"it must be {want} (a joint offset goes in the robot file's "
                           "offset field)")
        for field, idx in (("d", shape["zero_d"]), ("a", shape["zero_a"])):
            for k in idx:
                v = float(getattr(dh[k], field))
                if abs(v) > SHAPE_TOL:
                    bad.append(f"dh[{k}].{field} ({field}{k + 1}) is {v:g} mm, it must be 0")
    else:
        for name, arr, idx in (("inq_achs_length", z, zero_z),
                               ("inq_achs_offsets1", x, zero_x),
                               ("inq_achs_offsets2", y, range(len(y)))):
            for k in idx:
                if abs(float(arr[k])) > SHAPE_TOL:
                    bad.append(f"{name}()[{k}] is {float(arr[k]):g} mm, it must be 0")
    if bad:
        raise KinematicsError(
            f"{who} solves only robots of the tutorial's shape: {'; '.join(bad)}. Solve "
            "this robot with a built-in (er-dvlp kinematics --robot FILE lists them; 14 "
            "is numerical) or a plugin of your own")


def _set(soln, q, warning):
    """Travel range (with the +-360 alternative), then write configuration soln."""
    q, inside = rob_kin_chk_travel_range(q)
    if warning == WARN_OK and not inside:
        warning = WARN_SWE_EXCEED
    elif warning == WARN_SINGULAR and not inside:
        warning = WARN_SWE_EXCEED
    inq_q(soln)[:] = q
    inq_warnings()[soln] = warning


def kuka(bTt, l1z, l2z, l3z, l6z, l1x, l2x, l3x, to_model):
    """All configurations of a 6-axis KUKA-type arm (tutorial stages 01..08).

    ``to_model(qq)`` turns the solver's angles (universal convention) into the robot
    description's model values; then ``q = verpolt * (theta + joint_offset)``.
    """
    num_configs = inq_num_configs()
    verpolt = inq_verpolt()
    joint_offset = inq_joint_offset()
    # one target, Python floats: numpy's fixed cost per call would dominate the arithmetic
    l1z, l2z, l3z, l6z, l1x, l2x, l3x = (float(x) for x in (l1z, l2z, l3z, l6z, l1x, l2x, l3x))
    t = bTt.tolist()
    px = t[0][3] - t[0][2] * l6z  # wrist centre
    py = t[1][3] - t[1][2] * l6z
    pz = t[2][3] - t[2][2] * l6z
    dq2 = math.atan2(l2x, l2z)
    dq3 = math.atan2(l3x, l3z)
    l2 = math.hypot(l2x, l2z)
    l3 = math.hypot(l3x, l3z)
    size = abs(l1x) + abs(l1z) + l2 + l3
    on_axis1 = math.hypot(px, py) < SINGULAR_TOL * size

    for soln in range(num_configs):
        sign1 = 1 if soln < 4 else -1
        sign23 = 1 if soln % 4 < 2 else -1
        sign_ori = 1 if soln % 2 == 0 else -1
        warning = WARN_OK
        q1 = math.atan2(sign1 * py, sign1 * px)
        c1, s1 = math.cos(q1), math.sin(q1)
        px_r = px - l1x * c1
        py_r = py - l1x * s1
        pz_r = pz - l1z
        rr = math.sqrt(px_r * px_r + py_r * py_r + pz_r * pz_r)
        if rr < abs(l3 - l2) or rr > abs(l2) + abs(l3):
            warning = WARN_UNREACH
        beta = sssa(rr, l2, l3)
        gamma = sssa(l3, rr, l2)
        delta = math.atan2(pz_r, px_r * c1 + py_r * s1)
        q2 = 90 * RAD - delta - sign1 * sign23 * gamma - dq2
        q3 = sign1 * sign23 * (180 * RAD - beta) + dq2 - dq3

        R123 = R_mal_R(R_mal_R(rob_kin_rot(ROT_Z, q1), rob_kin_rot(ROT_Y, q2)),
                       rob_kin_rot(ROT_Y, q3))
        q4, q5, q6 = frame_to_vec_idx(mul_invT_T(R123, bTt), ROT_ZYZ).tolist()
        if sign_ori == -1:
            q4 += 180 * RAD
            q5 = -q5
            q6 += 180 * RAD
        if warning == WARN_OK and (on_axis1 or abs(math.sin(q5)) < SINGULAR_TOL
                                   or abs(math.sin(beta)) < ELBOW_TOL):
            warning = WARN_SINGULAR
        q = verpolt * (to_model(np.array([q1, q2, q3, q4, q5, q6])) + joint_offset)
        _set(soln, q, warning)


def _set_batch(q, warning):
    """:func:`_set` of a whole batch: joints ``(N, dofs)`` and warnings ``(N,)`` in, the
    travel-range alternatives and SWE_EXCEED applied, ``(q, warnings)`` out."""
    q, inside = rob_kin_chk_travel_range(q)
    solved = (warning == WARN_OK) | (warning == WARN_SINGULAR)
    return q, np.where(solved & ~inside, WARN_SWE_EXCEED, warning)


def kuka_batch(T, l1z, l2z, l3z, l6z, l1x, l2x, l3x, to_model):
    """:func:`kuka` of targets ``T (N, 4, 4)`` at once, numpy over the batch (one loop
    over the configurations, none over the targets): returns joints ``(N, configs,
    dofs)`` and warnings ``(N, configs)``, what ``inverse_batch`` gives the host."""
    num_configs = inq_num_configs()
    verpolt = inq_verpolt()
    joint_offset = inq_joint_offset()
    px = T[:, 0, 3] - T[:, 0, 2] * l6z  # wrist centres (N,)
    py = T[:, 1, 3] - T[:, 1, 2] * l6z
    pz = T[:, 2, 3] - T[:, 2, 2] * l6z
    dq2 = math.atan2(l2x, l2z)
    dq3 = math.atan2(l3x, l3z)
    l2 = math.hypot(l2x, l2z)
    l3 = math.hypot(l3x, l3z)
    size = abs(l1x) + abs(l1z) + l2 + l3
    on_axis1 = np.hypot(px, py) < SINGULAR_TOL * size
    n = T.shape[0]
    q = np.empty((n, num_configs, inq_num_dofs()))
    w = np.empty((n, num_configs), dtype=np.int64)
    for soln in range(num_configs):
        sign1 = 1 if soln < 4 else -1
        sign23 = 1 if soln % 4 < 2 else -1
        sign_ori = 1 if soln % 2 == 0 else -1
        q1 = np.arctan2(sign1 * py, sign1 * px)
        c1, s1 = np.cos(q1), np.sin(q1)
        px_r = px - l1x * c1
        py_r = py - l1x * s1
        pz_r = pz - l1z
        rr = np.sqrt(px_r * px_r + py_r * py_r + pz_r * pz_r)
        unreach = (rr < abs(l3 - l2)) | (rr > abs(l2) + abs(l3))
        beta = sssa(rr, l2, l3)
        gamma = sssa(l3, rr, l2)
        delta = np.arctan2(pz_r, px_r * c1 + py_r * s1)
        q2 = 90 * RAD - delta - sign1 * sign23 * gamma - dq2
        q3 = sign1 * sign23 * (180 * RAD - beta) + dq2 - dq3
        R123 = R_mal_R(R_mal_R(rob_kin_rot(ROT_Z, q1), rob_kin_rot(ROT_Y, q2)),
                       rob_kin_rot(ROT_Y, q3))
        wrist = frame_to_vec_idx(mul_invT_T(R123, T), ROT_ZYZ)  # (N, 3)
        q4, q5, q6 = wrist[:, 0], wrist[:, 1], wrist[:, 2]
        if sign_ori == -1:
            q4, q5, q6 = q4 + 180 * RAD, -q5, q6 + 180 * RAD
        singular = on_axis1 | (np.abs(np.sin(q5)) < SINGULAR_TOL) | \
            (np.abs(np.sin(beta)) < ELBOW_TOL)
        warning = np.where(unreach, WARN_UNREACH, np.where(singular, WARN_SINGULAR, WARN_OK))
        qq = np.stack([q1, q2, q3, q4, q5, q6])  # (6, N): to_model reads rows qq[k]
        q[:, soln], w[:, soln] = _set_batch(verpolt * (to_model(qq).T + joint_offset),
                                            warning)
    return q, w


def scara(bTt, l1x, l2x, l1z, l4z, base_z, to_model):
    """Both configurations of a Bosch-type SCARA (tutorial stages 01..06)."""
    num_configs = inq_num_configs()
    verpolt = inq_verpolt()
    joint_offset = inq_joint_offset()
    px, py, pz = bTt[0, 3], bTt[1, 3], bTt[2, 3]
    tilted = np.hypot(bTt[0, 2], bTt[1, 2]) > TILT_TOL or bTt[2, 2] < 0
    rr = np.sqrt(px * px + py * py)
    beta = sssa(rr, l1x, l2x)
    gamma = sssa(l2x, rr, l1x)
    delta = np.arctan2(py, px)
    for soln in range(num_configs):
        sign1 = 1 if soln == 0 else -1
        qq = np.zeros(inq_num_dofs())
        warning = WARN_OK
        if rr < abs(l2x - l1x) or rr > abs(l1x) + abs(l2x) or tilted:
            warning = WARN_UNREACH
        elif abs(np.sin(beta)) < ELBOW_TOL:
            warning = WARN_SINGULAR
        qq[0] = delta - sign1 * gamma
        qq[1] = sign1 * (180 * RAD - beta)
        qq[2] = pz - l1z - base_z - l4z
        qq[3] = np.angle(np.exp(1j * (np.arctan2(bTt[1, 0], bTt[0, 0]) - qq[0] - qq[1])))
        _set(soln, verpolt * (to_model(qq) + joint_offset), warning)


def scara_batch(T, l1x, l2x, l1z, l4z, base_z, to_model):
    """:func:`scara` of targets ``T (N, 4, 4)`` at once (numpy over the batch): joints
    ``(N, configs, dofs)`` and warnings ``(N, configs)``."""
    num_configs = inq_num_configs()
    verpolt = inq_verpolt()
    joint_offset = inq_joint_offset()
    px, py, pz = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
    tilted = (np.hypot(T[:, 0, 2], T[:, 1, 2]) > TILT_TOL) | (T[:, 2, 2] < 0)
    rr = np.sqrt(px * px + py * py)
    beta = sssa(rr, l1x, l2x)
    gamma = sssa(l2x, rr, l1x)
    delta = np.arctan2(py, px)
    unreach = (rr < abs(l2x - l1x)) | (rr > abs(l1x) + abs(l2x)) | tilted
    warning = np.where(unreach, WARN_UNREACH,
                       np.where(np.abs(np.sin(beta)) < ELBOW_TOL, WARN_SINGULAR, WARN_OK))
    n = T.shape[0]
    q = np.empty((n, num_configs, inq_num_dofs()))
    w = np.empty((n, num_configs), dtype=np.int64)
    for soln in range(num_configs):
        sign1 = 1 if soln == 0 else -1
        qq = np.zeros((inq_num_dofs(), n))  # rows: to_model reads qq[k]
        qq[0] = delta - sign1 * gamma
        qq[1] = sign1 * (180 * RAD - beta)
        qq[2] = pz - l1z - base_z - l4z
        qq[3] = np.angle(np.exp(1j * (np.arctan2(T[:, 1, 0], T[:, 0, 0]) - qq[0] - qq[1])))
        q[:, soln], w[:, soln] = _set_batch(verpolt * (to_model(qq).T + joint_offset),
                                            warning)
    return q, w


def universal_kuka(qq):
    return qq


def dh_kuka(qq):
    """The report's DH conversion (2.3.2.3): its frames turn axes 2, 3 and 5 the other
    way, and its forearm stands at 90 deg to the upper arm at theta3 = 0."""
    return np.array([qq[0], -qq[1], -qq[2] + 90 * RAD, qq[3], -qq[4], qq[5]])


def same(qq):
    """The SCARA's DH and universal model values agree."""
    return qq
