"""DLL #12 (slot 13): Bosch turbo SCARA SR6, DH parameters - tutorial stage 12_06."""

from __future__ import annotations

import er_dvlp as er

from . import inv_user


def inverse(bTt, solve=inv_user.scara):
    dh = er.inq_rob_dh_activ()
    inv_user.check_shape("DLL #12", 4, dh=dh, shape=inv_user.SCARA_DH)
    return solve(bTt, l1x=dh[0].a, l2x=dh[1].a, l1z=dh[0].d, l4z=dh[3].d,
                 base_z=er.inq_bT0()[2, 3], to_model=inv_user.same)


def inverse_batch(T):
    """All targets ``T (N, 4, 4)`` at once: :func:`inverse`'s solution in numpy over the
    batch (``inv_user.scara_batch``), joints ``(N, configs, dofs)`` and warnings."""
    return inverse(T, solve=inv_user.scara_batch)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=13, name="DLL #12 SCARA DH", inverse=inverse, configs=2,
             inverse_batch=inverse_batch)
