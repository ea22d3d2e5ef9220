"""DLL #10 (slot 11): Univ-DH-KUKA 6 Achsen - Sub_ID 0 universal, 1 DH (report 2.3.4.1)."""

from __future__ import annotations

import er_dvlp as er

from . import inv_user


def inverse(bTt, solve=inv_user.kuka):
    sub_id = er.inq_invkin_sub()
    if sub_id == 0:  # parameters of the universal solution
        z, x = er.inq_achs_length(), er.inq_achs_offsets1()
        inv_user.check_shape("DLL #10 (Sub_ID 0)", 6, z=z, x=x, y=er.inq_achs_offsets2(),
                             zero_z=(3, 4), zero_x=(3, 4, 5))
        return solve(bTt, l1z=z[0], l2z=z[1], l3z=z[2], l6z=z[5], l1x=x[0], l2x=x[1],
                     l3x=x[2], to_model=inv_user.universal_kuka)
    elif sub_id == 1:  # parameters of the DH solution
        dh = er.inq_rob_dh_activ()
        inv_user.check_shape("DLL #10 (Sub_ID 1)", 6, dh=dh, shape=inv_user.KUKA_DH)
        return solve(bTt, l1z=dh[0].d, l2z=dh[1].a, l3z=dh[3].d, l6z=dh[5].d, l1x=dh[0].a,
                     l2x=dh[1].d, l3x=-dh[2].a, to_model=inv_user.dh_kuka)
    else:
        raise er.KinematicsError(f"DLL #10 knows Sub_ID 0 (universal) and 1 (DH), not {sub_id}")


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` at once: :func:`inverse`'s solution in numpy over the
    batch (``inv_user.kuka_batch``), joints ``(N, configs, dofs)`` and warnings."""
    return inverse(T, solve=inv_user.kuka_batch)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=11, name="DLL #10 Univ-DH-KUKA 6 Achsen", inverse=inverse, configs=8,
             inverse_batch=inverse_batch)
