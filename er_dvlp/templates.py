"""``er-dvlp new-plugin``: a plugin file in one of three styles.

``plain`` (the default): the skeleton of tutorial stage 00, one target per call.
``batch`` (``--batch``): a finished KUKA-shape solver whose ``inverse_batch`` solves
every target at once in numpy, beside the one-target ``inverse``. ``numba``
(``--numba``): the same solver with a per-target core compiled by
``numba.njit(cache=True)`` and called over the batch in compiled code. Both finished
styles pass ``er-dvlp check kr125_universal --kin N`` as written (docs/plugins.md,
"Making your plugin fast").
"""

from __future__ import annotations

import keyword
from pathlib import Path

from ._output import atomic_output
from .errors import PluginError

__all__ = ["STYLES", "plugin_source", "write_plugin"]

TEMPLATE = '''\
"""{name}: user kinematics on slot {slot} ("DLL #{dll}"), written by `er-dvlp new-plugin`.

This is stage 00 of the tutorial: it reads the target and the robot, prints them to the
message window and gives the current joints back, flagged WARN_NO_INVKIN, because it
solves nothing yet. Replace the marked part with your solution (`er-dvlp docs plugins`).
Units: mm and radians (RAD = pi/180).
"""

from __future__ import annotations

import er_dvlp as er
from er_dvlp import (
    WARN_NO_INVKIN,
    info_line_msg,
    inq_achs_length,
    inq_achs_offsets1,
    inq_invkin_sub,
    inq_num_configs,
    inq_num_dofs,
    inq_q,
    inq_q_solut,
    inq_rob_dh_activ,
    inq_warnings,
)


def inverse(bTt):
    """bTt: target frame, robot base -> TIP (4x4, read-only, mm)."""
    px, py, pz = bTt[0, 3], bTt[1, 3], bTt[2, 3]
    num_dofs = inq_num_dofs()
    num_configs = inq_num_configs()
    sub_id = inq_invkin_sub()
    info_line_msg(f"bTt p = ({{px:.3f}}, {{py:.3f}}, {{pz:.3f}}) mm")
    info_line_msg(f"dofs = {{num_dofs}}, configs = {{num_configs}}, Sub_ID = {{sub_id}}")
    if sub_id == 0:  # universal parameters
        l_z = inq_achs_length()
        l_x = inq_achs_offsets1()
        info_line_msg("z lengths: " + " ".join(f"{{v:g}}" for v in l_z))
        info_line_msg("x lengths: " + " ".join(f"{{v:g}}" for v in l_x))
    else:  # DH parameters
        dh = inq_rob_dh_activ()
        info_line_msg("DH d: " + " ".join(f"{{row.d:g}}" for row in dh))
        info_line_msg("DH a: " + " ".join(f"{{row.a:g}}" for row in dh))

    # --- your solution goes here: compute q for each configuration -------------------
    q_solut = inq_q_solut()
    for soln in range(num_configs):
        inq_q(soln)[:] = q_solut
        inq_warnings()[soln] = WARN_NO_INVKIN  # nothing solved yet, and we say so


@er.hookimpl
def er_register_kinematics(register):
    # configs: how many configurations inverse() computes (8 for a 6-axis arm, 2 for a
    # SCARA); the skeleton gives one.
    register(slot={slot}, name="DLL #{dll} {name}", inverse=inverse, configs=1)
'''


BATCH = r'''"""@@NAME@@: user kinematics on slot @@SLOT@@ ("DLL #@@DLL@@").

Written by `er-dvlp new-plugin --batch`.

A finished solution in the fast style: `inverse_batch` solves every target of a batch at
once in numpy (no Python loop, neither over the targets nor over the 8 configurations),
and `inverse` (one target, EASY-ROB style) is that batch of one. It solves 6-axis arms of
the KUKA KR shape (axes 2 and 3 parallel, a spherical wrist) from the robot file's
universal parameters: inq_achs_length() (z lengths) and inq_achs_offsets1() (x lengths),
e.g. the shipped kr125_universal. Units: mm and radians (RAD = pi/180).
"""

from __future__ import annotations

import math

import numpy as np

import er_dvlp as er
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
    inq_achs_length,
    inq_achs_offsets1,
    inq_achs_offsets2,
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

SINGULAR_TOL = 1e-6  # |sin q5|, and the wrist centre's distance from axis 1 / arm size
ELBOW_TOL = 1e-5  # |sin| of the elbow angle: stretched or folded


def _lengths():
    """The arm's lengths [mm] from the universal parameters; a robot of another shape is
    refused (naming the parameter), not solved wrongly."""
    z, x, y = inq_achs_length(), inq_achs_offsets1(), inq_achs_offsets2()
    bad = [f"inq_achs_length()[{k}] = {z[k]:g}" for k in (3, 4) if abs(z[k]) > 1e-9]
    bad += [f"inq_achs_offsets1()[{k}] = {x[k]:g}" for k in (3, 4, 5) if abs(x[k]) > 1e-9]
    bad += [f"inq_achs_offsets2()[{k}] = {v:g}" for k, v in enumerate(y) if abs(v) > 1e-9]
    if inq_num_dofs() != 6 or bad:
        raise er.KinematicsError("@@NAME@@ solves 6-axis arms of the KUKA KR shape; this "
                                 f"robot has {inq_num_dofs()} axes {'; '.join(bad)}")
    return z[0], z[1], z[2], z[5], x[0], x[1], x[2]


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` (base -> TIP, read-only, mm) at once: joints
    ``(N, configs, 6)`` [rad] and warnings ``(N, configs)``. Every array is (N, 8), one
    column per configuration: no Python loop at all, so one target costs one pass too."""
    l1z, l2z, l3z, l6z, l1x, l2x, l3x = _lengths()
    k = inq_num_configs()
    soln = np.arange(8)[:k]  # front/back, elbow up/down, wrist no flip/flip
    sign1 = np.where(soln < 4, 1.0, -1.0)
    sign123 = sign1 * np.where(soln % 4 < 2, 1.0, -1.0)
    flip = soln % 2 == 1
    px = (T[:, 0, 3] - T[:, 0, 2] * l6z)[:, None]  # wrist centres (N, 1)
    py = (T[:, 1, 3] - T[:, 1, 2] * l6z)[:, None]
    pz = (T[:, 2, 3] - T[:, 2, 2] * l6z)[:, None]
    dq2 = math.atan2(l2x, l2z)
    dq3 = math.atan2(l3x, l3z)
    l2 = math.hypot(l2x, l2z)
    l3 = math.hypot(l3x, l3z)
    on_axis1 = np.hypot(px, py) < SINGULAR_TOL * (abs(l1x) + abs(l1z) + l2 + l3)
    q1 = np.arctan2(sign1 * py, sign1 * px)  # (N, configs)
    c1, s1 = np.cos(q1), np.sin(q1)
    px_r, py_r, pz_r = px - l1x * c1, py - l1x * s1, pz - l1z
    rr = np.sqrt(px_r * px_r + py_r * py_r + pz_r * pz_r)
    unreach = (rr < abs(l3 - l2)) | (rr > l2 + l3)
    beta = sssa(rr, l2, l3)  # elbow angle
    gamma = sssa(l3, rr, l2)
    delta = np.arctan2(pz_r, px_r * c1 + py_r * s1)
    q2 = 90 * RAD - delta - sign123 * gamma - dq2
    q3 = sign123 * (180 * RAD - beta) + dq2 - dq3
    R123 = R_mal_R(R_mal_R(rob_kin_rot(ROT_Z, q1), rob_kin_rot(ROT_Y, q2)),
                   rob_kin_rot(ROT_Y, q3))
    wrist = frame_to_vec_idx(mul_invT_T(R123, T[:, None]), ROT_ZYZ)  # (N, configs, 3)
    # the other wrist (odd configurations): q4 + 180 deg, -q5, q6 + 180 deg
    q4 = wrist[..., 0] + np.where(flip, 180 * RAD, 0.0)
    q5 = np.where(flip, -wrist[..., 1], wrist[..., 1])
    q6 = wrist[..., 2] + np.where(flip, 180 * RAD, 0.0)
    singular = on_axis1 | (np.abs(np.sin(q5)) < SINGULAR_TOL) | \
        (np.abs(np.sin(beta)) < ELBOW_TOL)
    warning = np.where(unreach, WARN_UNREACH, np.where(singular, WARN_SINGULAR, WARN_OK))
    q = inq_verpolt() * (np.stack([q1, q2, q3, q4, q5, q6], axis=-1) + inq_joint_offset())
    q, inside = rob_kin_chk_travel_range(q)  # the +-360 deg alternative
    w = np.where((warning != WARN_UNREACH) & ~inside, WARN_SWE_EXCEED, warning)
    return q, w.astype(np.int64)


def inverse(bTt):
    """bTt: target frame, robot base -> TIP (4x4, read-only, mm): the batch of one."""
    q, w = inverse_batch(bTt[None])
    for soln in range(inq_num_configs()):
        inq_q(soln)[:] = q[0, soln]
        inq_warnings()[soln] = w[0, soln]


@er.hookimpl
def er_register_kinematics(register):
    register(slot=@@SLOT@@, name="DLL #@@DLL@@ @@NAME@@", inverse=inverse, configs=8,
             inverse_batch=inverse_batch)
'''

NUMBA = r'''"""@@NAME@@: user kinematics on slot @@SLOT@@ ("DLL #@@DLL@@").

Written by `er-dvlp new-plugin --numba`.

A finished solution in the compiled style: the per-target core `_solve_one` is a
`numba.njit(cache=True)` function (plain scalar math, compiled to machine code the first
time the plugin runs, then loaded from numba's cache beside this file), `_solve_all` calls
it over the batch in compiled code, `inverse_batch` hands it the robot's parameters and
applies the travel ranges, and `inverse` (one target, EASY-ROB style) is the batch of one.
It solves 6-axis arms of the KUKA KR shape (axes 2 and 3 parallel, a spherical wrist)
from the robot file's universal parameters: inq_achs_length() (z lengths) and
inq_achs_offsets1() (x lengths), e.g. the shipped kr125_universal. Units: mm and radians.
"""

from __future__ import annotations

import math

import numba
import numpy as np

import er_dvlp as er
from er_dvlp import (
    WARN_OK,
    WARN_SINGULAR,
    WARN_SWE_EXCEED,
    WARN_UNREACH,
    inq_achs_length,
    inq_achs_offsets1,
    inq_achs_offsets2,
    inq_joint_offset,
    inq_num_configs,
    inq_num_dofs,
    inq_q,
    inq_verpolt,
    inq_warnings,
    rob_kin_chk_travel_range,
)

SINGULAR_TOL = 1e-6  # |sin q5|, and the wrist centre's distance from axis 1 / arm size
ELBOW_TOL = 1e-5  # |sin| of the elbow angle: stretched or folded
GIMBAL_EPS = 1e-12  # |sin q5| below which q6 = 0 and q4 carries the wrist's turn
OK, SINGULAR, UNREACH = int(WARN_OK), int(WARN_SINGULAR), int(WARN_UNREACH)


@numba.njit(cache=True)
def _sssa(a, b, c):
    """Angle [rad] opposite side a of the triangle a, b, c (Kahan: exact also when flat);
    0 (folded) or pi (stretched) where the sides form none (er_dvlp.sssa)."""
    if a <= abs(b - c):
        return 0.0
    if a >= b + c:
        return math.pi
    big, small = (b, c) if b >= c else (c, b)
    mu = a - (big - small) if small >= a else small - (big - a)
    num = ((big - small) + a) * mu
    den = (big + (small + a)) * ((big - a) + small)
    return 2.0 * math.atan(math.sqrt(max(num, 0.0) / den))


@numba.njit(cache=True)
def _solve_one(T, P, q, w):
    """All 8 configurations of one target ``T (4, 4)`` into ``q (8, 6)`` [rad] and ``w (8,)``;
    ``P``: l1z l2z l3z l6z l1x l2x l3x [mm], then verpolt (6) and joint offsets (6)."""
    l1z, l2z, l3z, l6z, l1x, l2x, l3x = P[0], P[1], P[2], P[3], P[4], P[5], P[6]
    px = T[0, 3] - T[0, 2] * l6z  # wrist centre
    py = T[1, 3] - T[1, 2] * l6z
    pz = T[2, 3] - T[2, 2] * l6z
    dq2 = math.atan2(l2x, l2z)
    dq3 = math.atan2(l3x, l3z)
    l2 = math.hypot(l2x, l2z)
    l3 = math.hypot(l3x, l3z)
    on_axis1 = math.hypot(px, py) < SINGULAR_TOL * (abs(l1x) + abs(l1z) + l2 + l3)
    M = np.empty((3, 3))
    for soln in range(8):  # front/back, elbow up/down, wrist no flip/flip
        sign1 = 1.0 if soln < 4 else -1.0
        sign23 = 1.0 if soln % 4 < 2 else -1.0
        q1 = math.atan2(sign1 * py, sign1 * px)
        c1, s1 = math.cos(q1), math.sin(q1)
        px_r, py_r, pz_r = px - l1x * c1, py - l1x * s1, pz - l1z
        rr = math.sqrt(px_r * px_r + py_r * py_r + pz_r * pz_r)
        unreach = rr < abs(l3 - l2) or rr > l2 + l3
        beta = _sssa(rr, l2, l3)  # elbow angle
        gamma = _sssa(l3, rr, l2)
        delta = math.atan2(pz_r, px_r * c1 + py_r * s1)
        q2 = 0.5 * math.pi - delta - sign1 * sign23 * gamma - dq2
        q3 = sign1 * sign23 * (math.pi - beta) + dq2 - dq3
        # M = (Rz(q1) Ry(q2 + q3))^T R_target: the wrist's rotation, as ZYZ angles
        ct, st = math.cos(q2 + q3), math.sin(q2 + q3)
        for j in range(3):
            M[0, j] = c1 * ct * T[0, j] + s1 * ct * T[1, j] - st * T[2, j]
            M[1, j] = -s1 * T[0, j] + c1 * T[1, j]
            M[2, j] = c1 * st * T[0, j] + s1 * st * T[1, j] + ct * T[2, j]
        sin5 = math.hypot(M[2, 0], M[2, 1])
        q5 = math.atan2(sin5, M[2, 2])
        q6 = 0.0 if sin5 < GIMBAL_EPS else math.atan2(M[2, 1], -M[2, 0])
        # q4 from what is left once q5 and q6 are undone (exact next to gimbal lock)
        r0, r1, r2 = math.cos(q5) * math.cos(q6), -math.cos(q5) * math.sin(q6), math.sin(q5)
        q4 = math.atan2(M[1, 0] * r0 + M[1, 1] * r1 + M[1, 2] * r2,
                        M[0, 0] * r0 + M[0, 1] * r1 + M[0, 2] * r2)
        if soln % 2:  # the other wrist: q4 + 180 deg, -q5, q6 + 180 deg
            q4, q5, q6 = q4 + math.pi, -q5, q6 + math.pi
        if unreach:
            w[soln] = UNREACH
        elif on_axis1 or abs(math.sin(q5)) < SINGULAR_TOL or abs(math.sin(beta)) < ELBOW_TOL:
            w[soln] = SINGULAR
        else:
            w[soln] = OK
        for j, v in enumerate((q1, q2, q3, q4, q5, q6)):
            q[soln, j] = P[7 + j] * (v + P[13 + j])


@numba.njit(cache=True)
def _solve_all(T, P, q, w):
    """:func:`_solve_one` of every target of ``T (N, 4, 4)``, in compiled code."""
    for i in range(T.shape[0]):
        _solve_one(T[i], P, q[i], w[i])


def _params():
    """The parameter array of the core, from the robot file's universal parameters; a
    robot of another shape is refused (naming the parameter), not solved wrongly."""
    z, x, y = inq_achs_length(), inq_achs_offsets1(), inq_achs_offsets2()
    bad = [f"inq_achs_length()[{k}] = {z[k]:g}" for k in (3, 4) if abs(z[k]) > 1e-9]
    bad += [f"inq_achs_offsets1()[{k}] = {x[k]:g}" for k in (3, 4, 5) if abs(x[k]) > 1e-9]
    bad += [f"inq_achs_offsets2()[{k}] = {v:g}" for k, v in enumerate(y) if abs(v) > 1e-9]
    if inq_num_dofs() != 6 or inq_num_configs() > 8 or bad:
        raise er.KinematicsError("@@NAME@@ solves 6-axis arms of the KUKA KR shape; this "
                                 f"robot has {inq_num_dofs()} axes {'; '.join(bad)}")
    return np.concatenate([[z[0], z[1], z[2], z[5], x[0], x[1], x[2]],
                           inq_verpolt(), inq_joint_offset()]).astype(np.float64)


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` (base -> TIP, read-only, mm) at once: joints
    ``(N, configs, 6)`` [rad] and warnings ``(N, configs)``."""
    n = T.shape[0]
    q = np.empty((n, 8, 6))
    w = np.empty((n, 8), dtype=np.int64)
    _solve_all(np.ascontiguousarray(T), _params(), q, w)
    q, inside = rob_kin_chk_travel_range(q)  # the +-360 deg alternative, all at once
    w = np.where((w != UNREACH) & ~inside, int(WARN_SWE_EXCEED), w)
    k = inq_num_configs()
    return q[:, :k], w[:, :k]


def inverse(bTt):
    """bTt: target frame, robot base -> TIP (4x4, read-only, mm): the batch of one."""
    q, w = inverse_batch(bTt[None])
    for soln in range(inq_num_configs()):
        inq_q(soln)[:] = q[0, soln]
        inq_warnings()[soln] = w[0, soln]


@er.hookimpl
def er_register_kinematics(register):
    register(slot=@@SLOT@@, name="DLL #@@DLL@@ @@NAME@@", inverse=inverse, configs=8,
             inverse_batch=inverse_batch)
'''

#: The styles of :func:`plugin_source` and the robot file their ``check`` runs on.
STYLES = ("plain", "batch", "numba")


def plugin_source(name: str, slot: int, style: str = "plain") -> str:
    """The text of a new plugin file in ``style`` (:data:`STYLES`)."""
    if not name.isidentifier() or keyword.iskeyword(name):
        raise PluginError(f"plugin name {name!r} must be a Python identifier, e.g. my_kuka")
    if not 2 <= slot <= 13:
        raise PluginError(f"--slot {slot}: a new user kinematics takes a slot 2..13")
    if style == "plain":
        return TEMPLATE.format(name=name, slot=slot, dll=slot - 1)
    if style not in STYLES:
        raise PluginError(f"plugin style {style!r}: one of {', '.join(STYLES)}")
    text = BATCH if style == "batch" else NUMBA
    return (text.replace("@@NAME@@", name).replace("@@SLOT@@", str(slot))
            .replace("@@DLL@@", str(slot - 1)))


def write_plugin(name: str, slot: int, folder: Path, force: bool = False,
                 style: str = "plain") -> Path:
    """Write ``folder/name.py`` in ``style``; refuses to overwrite unless ``force``."""
    text = plugin_source(name, slot, style)
    path = folder / f"{name}.py"
    if path.exists() and not force:
        raise PluginError(f"{path} exists; pass --force to overwrite it")
    folder.mkdir(parents=True, exist_ok=True)
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
