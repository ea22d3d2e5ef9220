"""EAIK (PyPI ``EAIK``, a subproblem-decomposition IK of the IK-Geo school) as a reference
for built-in 16: which arms it solves, and whether its exact solutions are 16's.

    pip install EAIK        # in a venv of its own if you like: it brings scipy, trimesh
    python benchmarks/eaik_reference.py [N]

Each arm is given to EAIK as the H and P vectors of 16's own product of exponentials
(``solvers/_g6_plan.poe``, metres), the TIP rotation at q = 0 taken off the targets.
Prints, per arm, EAIK's kinematic class, then for N random targets (default 100) how many
exact solutions EAIK returned and whether each is among 16's answers (1e-6 rad), or the
message with which EAIK refuses the arm.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import er_dvlp as er
from er_dvlp.solvers import general6r as g6
from er_dvlp.solvers._g6_plan import poe

DATA = Path(__file__).resolve().parents[1] / "tests" / "data"
ARMS = ("ur5e.urdf", "fanuc_crx10ial.urdf", "abb_crb15000_5_95.urdf")


def main(n: int) -> None:
    try:
        from eaik.IK_HP import HPRobot
    except ImportError:
        print("EAIK is not installed: pip install EAIK")
        return
    for name in ARMS:
        robot = er.load_robot(DATA / name)
        w, p, M, _size = poe(robot)
        P = np.vstack([p[0], np.diff(p, axis=0), M[:3, 3] - p[5]]) / 1000.0
        bot = HPRobot(w, P)
        print(f"{name}: EAIK class {bot.getKinematicFamily()}")
        Q = np.random.default_rng(7).uniform(-np.pi, np.pi, (n, 6))
        T = robot.forward(Q)
        q16, w16 = g6.solve(robot, T)
        counts, agree = [], 0
        try:
            for i in range(n):
                pose = np.eye(4)
                pose[:3, :3] = T[i, :3, :3] @ M[:3, :3].T
                pose[:3, 3] = T[i, :3, 3] / 1000.0
                sol = bot.IK(pose)
                exact = np.array(sol.Q)[~np.array(sol.is_LS, dtype=bool)].reshape(-1, 6)
                counts.append(len(exact))
                ours = q16[i][w16[i] != er.WARN_UNREACH]
                d = np.abs(np.angle(np.exp(1j * (exact[:, None] - ours[None])))).max(axis=-1)
                agree += int(len(exact) == 0 or bool((d.min(axis=1) < 1e-6).all()))
        except RuntimeError as exc:
            print(f"  refused: {exc}")
            continue
        print(f"  exact solutions a target: {sorted(set(counts))}; every one among 16's "
              f"answers on {agree} of {n} targets")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100)
