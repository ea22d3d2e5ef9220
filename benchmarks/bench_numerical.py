"""Benchmarks of the chain kernel (FK, Jacobian) and built-in 14 (not tests).

`python benchmarks/bench_numerical.py [fk] [numerical] [rtb]` (default: all). Prints
markdown tables with the machine's load (1-minute load average) beside each section.
Each figure is the median of several repeats. The peer, roboticstoolbox-python's
`ik_LM` (C++), is timed on the same targets and starts where it is installed.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bench import timed  # this folder is on sys.path when the script runs

import er_dvlp as er
from er_dvlp.solvers import numerical as nm

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "tutorial" / "robots"
KR = ROBOTS / "kr125_dh.toml"


def row(name: str, value: str, target: str = "", ok: bool | None = None) -> None:
    met = "" if ok is None else ("yes" if ok else "no")
    print(f"| {name} | {value} | {target} | {met} |")


def header(title: str) -> None:
    print(f"\n### {title} (load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)\n")
    print("| measure | value | target | met |\n|---|---|---|---|")


def cpu_rate(f: Callable[[], object], n: int, repeat: int = 3) -> float:
    """Items per CPU second of this process (median): less sensitive than wall time to
    other jobs on a shared machine."""
    f()
    out = []
    for _ in range(repeat):
        t = time.process_time()
        f()
        out.append(n / max(time.process_time() - t, 1e-9))
    return statistics.median(out)


def problem(robot: er.Robot, n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """n reachable targets (FK of random joints in the ranges) and n random starts."""
    rng = np.random.default_rng(seed)
    T = robot.forward(rng.uniform(robot.lower, robot.upper, (n, robot.dofs)))
    return T, rng.uniform(robot.lower, robot.upper, (n, robot.dofs))


def bench_fk() -> None:
    header("Chain kernel: FK and Jacobian, KR 125/2 (DH)")
    r = er.load_robot(KR)
    Q = np.random.default_rng(0).uniform(r.lower, r.upper, (100_000, 6))
    rate = 1e5 / timed(lambda: r.forward(Q))
    row("FK batch of 100k, poses/s", f"{rate / 1e6:.2f} M", ">= 3 M", rate >= 3e6)
    cpu = cpu_rate(lambda: r.forward(Q), 100_000)
    row("FK batch of 100k, poses per CPU second", f"{cpu / 1e6:.2f} M", ">= 3 M", cpu >= 3e6)
    q = Q[0]
    t1 = timed(lambda: r.forward(q), number=20_000)
    row("FK single `Robot.forward(q)`", f"{t1 * 1e6:.2f} us", "<= 3 us", t1 <= 3e-6)
    rate = 1e5 / timed(lambda: r.jacobian(Q))
    row("Jacobian batch of 100k, poses/s", f"{rate / 1e6:.2f} M")
    tj = timed(lambda: r.jacobian(q), number=20_000)
    row("Jacobian single", f"{tj * 1e6:.2f} us")
    tl = timed(lambda: r.link_frames(q), number=20_000)
    row("link frames single", f"{tl * 1e6:.2f} us")


def _solve_figures(title: str, opt: nm.NumericalOptions, n: int = 10_000) -> None:
    r = er.load_robot(KR)
    T, Q0 = problem(r, n)
    nm.solve(r, T[:2], Q0[:2], opt)  # load the kernel
    t0 = time.perf_counter()
    res = nm.solve(r, T, Q0, opt)
    dt = time.perf_counter() - t0
    frac = res.converged.mean()
    row(f"{title}: solved", f"{100 * frac:.2f} %", ">= 99.9 %", frac >= 0.999)
    row(f"{title}: batch of {n // 1000}k, targets/s", f"{n / dt / 1e3:.1f} k", ">= 50 k",
        n / dt >= 5e4)
    cpu = cpu_rate(lambda: nm.solve(r, T, Q0, opt), n, repeat=1)
    row(f"{title}: batch, targets per CPU second", f"{cpu / 1e3:.1f} k", ">= 50 k", cpu >= 5e4)
    ts = []
    for i in range(1000):
        t = time.perf_counter()
        nm.solve(r, T[i:i + 1], Q0[i], opt)
        ts.append(time.perf_counter() - t)
    med = statistics.median(ts)
    row(f"{title}: median single solve", f"{med * 1e6:.1f} us", "<= 30 us", med <= 30e-6)
    row(f"{title}: iterations median / mean / max",
        f"{np.median(res.iterations):.0f} / {res.iterations.mean():.1f} / "
        f"{res.iterations.max()}")


def bench_numerical() -> None:
    header("14 - numerical on random KR 125/2 targets from random starts")
    _solve_figures("defaults (0.1 mm / 0.1 deg, 30 restarts)", nm.NumericalOptions())
    _solve_figures("0.01 mm / 0.01 deg", nm.NumericalOptions(tol_trans=0.01,
                                                              tol_rot=0.01 * er.RAD))
    h = er.Host(KR, entry_points=False)
    T, Q0 = problem(h.robot, 200, seed=2)
    ts = []
    for i in range(200):
        h.move_to(Q0[i])
        t = time.perf_counter()
        h.inverse(T[i], number=14)
        ts.append(time.perf_counter() - t)
    row("single `host.inverse(T, number=14)`, median", f"{statistics.median(ts) * 1e6:.1f} us")


def bench_rtb() -> None:
    header("Peer: roboticstoolbox-python `ik_LM` (C++) on the same targets")
    try:
        import roboticstoolbox as rtb
        from spatialmath import SE3
    except ImportError:
        row("roboticstoolbox-python", "not installed")
        return
    r = er.load_robot(KR)
    # the same arm in rtb's DH: its joint = our model value theta = direction * q - offset
    links = []
    for j in r.joints:
        lo, hi = sorted((j.direction * j.range[0] - j.offset, j.direction * j.range[1]
                         - j.offset))
        links.append(rtb.RevoluteDH(d=j.dh.d, a=j.dh.a, alpha=j.dh.alfa, offset=j.dh.theta,
                                    qlim=[lo, hi]))
    arm = rtb.DHRobot(links, base=SE3(np.array(r.base)), name="KR 125/2")
    ets = arm.ets()
    n = 1000
    T, Q0 = problem(r, n)
    th0 = r.theta(Q0)
    tol_rot = 0.01 * er.RAD
    # rtb stops at E = 0.5 e^T e < tol (e: mm and rad): tol so that both misses are within
    # 0.01 mm / 0.01 deg (position then tighter than ours)
    tol = 0.5 * tol_rot**2
    ok = np.zeros(n, bool)
    ts = []
    for i in range(n):
        t = time.perf_counter()
        sol = ets.ik_LM(T[i], q0=th0[i], ilimit=50, slimit=31, tol=tol, joint_limits=True)
        ts.append(time.perf_counter() - t)
        if sol.success:
            Tq = ets.fkine(sol.q).A
            dp = np.linalg.norm(Tq[:3, 3] - T[i][:3, 3])
            c = (np.trace(Tq[:3, :3].T @ T[i][:3, :3]) - 1) / 2
            ok[i] = dp <= 0.01 and np.arccos(np.clip(c, -1, 1)) <= tol_rot
    med_rtb = statistics.median(ts)
    opt = nm.NumericalOptions(tol_trans=0.01, tol_rot=tol_rot)
    ours = []
    for i in range(n):
        t = time.perf_counter()
        nm.solve(r, T[i:i + 1], Q0[i], opt)
        ours.append(time.perf_counter() - t)
    med = statistics.median(ours)
    row("rtb ik_LM, 1000 targets: solved (checked by its fkine)", f"{100 * ok.mean():.1f} %")
    row("rtb ik_LM median per target", f"{med_rtb * 1e6:.1f} us")
    row("14 median per target, 0.01 mm / 0.01 deg", f"{med * 1e6:.1f} us",
        ">= 2x faster than rtb", med * 2 <= med_rtb)


SECTIONS = {"fk": bench_fk, "numerical": bench_numerical, "rtb": bench_rtb}

if __name__ == "__main__":
    for name in sys.argv[1:] or list(SECTIONS):
        SECTIONS[name]()
