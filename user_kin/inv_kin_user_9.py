"""DLL #9 (slot 10): KUKA KR 125/2, universal parameters - tutorial stage 9_08, finished."""

from __future__ import annotations

import er_dvlp as er

from . import inv_user


def inverse(bTt, solve=inv_user.kuka):
    achs_length_z = er.inq_achs_length()
    achs_length_x = er.inq_achs_offsets1()
    inv_user.check_shape("DLL #9", 6, z=achs_length_z, x=achs_length_x,
                         y=er.inq_achs_offsets2(), zero_z=(3, 4), zero_x=(3, 4, 5))
    return solve(bTt, l1z=achs_length_z[0], l2z=achs_length_z[1], l3z=achs_length_z[2],
                 l6z=achs_length_z[5], l1x=achs_length_x[0], l2x=achs_length_x[1],
                 l3x=achs_length_x[2], to_model=inv_user.universal_kuka)


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` at once: :func:`inverse`'s solution in numpy over the
    batch (``inv_user.kuka_batch``), joints ``(N, configs, dofs)`` and warnings."""
    return inverse(T, solve=inv_user.kuka_batch)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=10, name="DLL #9 KUKA Universal 6 Achsen", inverse=inverse, configs=8,
             inverse_batch=inverse_batch)
