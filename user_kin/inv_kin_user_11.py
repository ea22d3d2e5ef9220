"""DLL #11 (slot 12): Univ-DH SCARA 4 Achsen - Sub_ID 0 universal, 1 DH (report 2.3.5)."""

from __future__ import annotations

import er_dvlp as er

from . import inv_user


def inverse(bTt, solve=inv_user.scara):
    sub_id = er.inq_invkin_sub()
    base_z = er.inq_bT0()[2, 3]
    if sub_id == 0:
        z, x = er.inq_achs_length(), er.inq_achs_offsets1()
        inv_user.check_shape("DLL #11 (Sub_ID 0)", 4, z=z, x=x, y=er.inq_achs_offsets2(),
                             zero_z=(1, 2), zero_x=(2, 3))
        return solve(bTt, l1x=x[0], l2x=x[1], l1z=z[0], l4z=z[3], base_z=base_z,
                     to_model=inv_user.same)
    elif sub_id == 1:
        dh = er.inq_rob_dh_activ()
        inv_user.check_shape("DLL #11 (Sub_ID 1)", 4, dh=dh, shape=inv_user.SCARA_DH)
        return solve(bTt, l1x=dh[0].a, l2x=dh[1].a, l1z=dh[0].d, l4z=dh[3].d,
                     base_z=base_z, to_model=inv_user.same)
    else:
        raise er.KinematicsError(f"DLL #11 knows Sub_ID 0 (universal) and 1 (DH), not {sub_id}")


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` at once: :func:`inverse`'s solution in numpy over the
    batch (``inv_user.scara_batch``), joints ``(N, configs, dofs)`` and warnings."""
    return inverse(T, solve=inv_user.scara_batch)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=12, name="DLL #11 Univ-DH SCARA 4 Achsen", inverse=inverse, configs=2,
             inverse_batch=inverse_batch)
