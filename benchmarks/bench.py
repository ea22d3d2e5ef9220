"""Benchmarks of er_dvlp (not tests): `python benchmarks/bench.py [section ...]`.

Sections: fk, host, opw, ur, general6r, scara, helpers, plugins, start, numerical, check,
peers, threads, simd (default: all). ``threads [--busy N]`` times every threaded batch path (17, 18,
19, 15, FK, 14, a local reach map) with 1 thread and with all, on the machine as it is
and again with N competing busy processes the benchmark starts (default 1). Prints one
markdown table per section, with the figures that docs/performance.md records, and the
machine's load (``uptime``) under each title: time on a quiet machine. Each figure is
the median of several repeats. ``--cpu`` times with the calling thread's CPU clock
instead of the wall clock: on a busy machine that keeps the single-thread figures near
what a quiet one gives (not for the threaded batches).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import er_dvlp as er
from er_dvlp.solvers import opw, scara, ur

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "tutorial" / "robots"


CLOCK = time.perf_counter


def timed(f: Callable[[], object], repeat: int = 5, number: int = 1) -> float:
    """Median seconds of one call of f (wall clock, or CPU with --cpu)."""
    f()
    out = []
    for _ in range(repeat):
        t = CLOCK()
        for _ in range(number):
            f()
        out.append((CLOCK() - t) / number)
    return statistics.median(out)


def row(name: str, value: str, target: str = "", ok: str = "") -> None:
    print(f"| {name} | {value} | {target} | {ok} |")


def header(title: str) -> None:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\n### {title}\n\nload average {load} (1, 5, 15 min) on {os.cpu_count()} cores\n"
          "\n| measure | value | target | met |\n|---|---|---|---|")


def _threads(n: int | None) -> int:
    """Set numba's thread count (None: all); the previous count."""
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(n or numba.config.NUMBA_NUM_THREADS)
    return before


def samples(robot: er.Robot, n: int, seed: int = 0) -> np.ndarray:
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, (n, robot.dofs))


def _atan2_costs(n: int = 2_000_000) -> tuple[float, float]:
    """ns a call of the solver kernels' atan2 and of math.atan2, in one compiled loop
    over normal (y, x) pairs (the median of 5)."""
    import math

    import numba

    from er_dvlp._kernels._scalar import atan2

    @numba.njit
    def ours(y: np.ndarray, x: np.ndarray) -> float:
        s = 0.0
        for i in range(y.size):
            s += atan2(y[i], x[i])
        return s

    @numba.njit
    def lib(y: np.ndarray, x: np.ndarray) -> float:
        s = 0.0
        for i in range(y.size):
            s += math.atan2(y[i], x[i])
        return s

    rng = np.random.default_rng(0)
    y, x = rng.normal(size=n), rng.normal(size=n)
    out = []
    for f in (ours, lib):
        f(y[:10], x[:10])
        out.append(timed(lambda f=f: f(y, x), repeat=5) / n * 1e9)
    return out[0], out[1]


def _floor_call(robot: er.Robot) -> Callable[[np.ndarray], object]:
    """What every host call of a plugin must do and nothing else, without function
    layers: check and copy the target, make it read-only, set the context, call, check
    the answer, return a read-only result. The host's overhead cannot go below this."""
    from er_dvlp._kernels import load
    from er_dvlp._results import InverseResult
    from er_dvlp.context import _ACTIVE, KinContext

    kernels = load("host")
    check, bad_one = kernels.check_target, kernels.bad_one
    ctx = KinContext(robot, np.zeros(robot.dofs), 1)
    dofs = robot.dofs

    def call(bTt: np.ndarray) -> object:
        T = np.empty((1, 4, 4))
        if check(bTt, 1e-6, T):
            raise ValueError("not a frame")
        T.setflags(write=False)
        token = _ACTIVE.set(ctx)
        try:
            ans = [(er.inq_q_solut(), er.WARN_OK)]  # the trivial plugin, inline
        finally:
            _ACTIVE.reset(token)
        q = np.empty((1, dofs))
        w = np.empty(1, np.int64)
        qk, wk = ans[0]
        w[0] = wk
        q[0] = qk
        if bad_one(q, w, 0, 6) >= 0:
            raise ValueError("bad answer")
        return InverseResult(q, w, (), 5, 0, "trivial", ("cfg 0",))

    return call


def bench_host() -> None:
    header("Host overhead, trivial plugin (returns the current joints)")
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "trivial.py"
        p.write_text(textwrap.dedent("""
            import er_dvlp as er
            def inverse(bTt):
                return [(er.inq_q_solut(), er.WARN_OK)]
            @er.hookimpl
            def er_register_kinematics(register):
                register(slot=5, name="DLL #4 trivial", inverse=inverse, configs=1)
        """))
        h = er.Host(ROBOTS / "kr125_dh.toml", plugins=[p], entry_points=False)
        T = h.forward(np.zeros(6))
        e = h.entry(5)
        with er.activate(h.robot):
            t_plugin = timed(lambda: e.inverse(T), number=5000)
        t_call = timed(lambda: h.inverse(T, number=5), number=5000)
        floor = _floor_call(h.robot)
        t_floor = timed(lambda: floor(T), number=5000)
    over = t_call - t_plugin
    row("host.inverse, one target", f"{t_call * 1e6:.1f} us")
    row("overhead beyond the plugin", f"{over * 1e6:.1f} us", "<= 2 us",
        "yes" if over <= 2e-6 else "no")
    row("floor: the same guarantees, nothing else (benchmarks/bench.py _floor_call)",
        f"{(t_floor - t_plugin) * 1e6:.1f} us")


def bench_opw() -> None:
    header("17 - KUKA KR series on the KR 125/2: 8 configurations, warnings, ranges")
    h = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    r = h.robot
    n = 200_000
    T = r.forward(samples(r, n))
    opw.solve(r, T[:1000])
    for threads, target in ((None, 2.5e6), (1, 1.5e6)):
        before = _threads(threads)
        t = timed(lambda: opw.solve(r, T), repeat=5)
        _threads(before)
        rate = n / t
        label = "all threads" if threads is None else "1 thread"
        row(f"batch of 200k, {label}, poses/s", f"{rate / 1e6:.2f} M",
            f">= {target / 1e6:.1f} M", "yes" if rate >= target else "no")
    K, P = opw.kernel_of(r)
    q, w = np.empty((n, 8, 6)), np.empty((n, 8), dtype=np.int64)
    before = _threads(1)
    t = timed(lambda: K.solve(T, P, q, w), repeat=5)
    _threads(before)
    row("the kernel alone, 1 thread, into arrays given (no 90 MB result to allocate), "
        "poses/s", f"{n / t / 1e6:.2f} M")
    from er_dvlp._kernels import load

    out = np.empty_like(T)
    tc = timed(lambda: K.check_solve(T, 1e-6, P, q, w, 0, n), repeat=5)
    tt = timed(lambda: load("host").check_targets(T, 1e-6, out), repeat=5)
    row("the host's check in the kernel (check_solve - solve) / the check alone with its "
        "copy (check_targets), ns a target, 1 thread",
        f"{(tc - t) / n * 1e9:.0f} / {tt / n * 1e9:.0f} ns", "", f"solve {t / n * 1e9:.0f} ns")
    t_host = timed(lambda: h.inverse(T, number=17), repeat=3)
    row("host.inverse batch of 200k, poses/s", f"{n / t_host / 1e6:.2f} M")
    t1 = timed(lambda: h.inverse(T[0], number=17), number=2000)
    row("single host.inverse", f"{t1 * 1e6:.1f} us", "<= 5 us", "yes" if t1 <= 5e-6 else "no")
    ours, lib = _atan2_costs()
    row("atan2 in a compiled loop: the kernels' own / math.atan2, ns a call",
        f"{ours:.1f} / {lib:.1f} ns")
    T1, q1, w1 = T[:1].copy(), np.empty((1, 8, 6)), np.empty((1, 8), dtype=np.int64)
    tk = timed(lambda: K.solve(T1, P, q1, w1), number=5000)
    row("the kernel on one target (what the host calls)", f"{tk * 1e6:.2f} us")
    tv = timed(lambda: opw.solve(r, T[:1]), number=5000)
    row("opw.solve with N = 1", f"{tv * 1e6:.2f} us")
    for number in (None, 17):
        ratio = _peak_ratio("opw", "kr125_universal.toml", 500_000, number)
        what = "opw.solve" if number is None else "host.inverse"
        row(f"memory of a batch of 500k, {what}, times its result size", f"{ratio:.2f}x",
            "<= 2x", "yes" if ratio <= 2 else "no")


def bench_ur() -> None:
    header("18 - Universal Robots UR series on the UR5: 8 configurations, warnings, ranges")
    h = er.Host(ROBOTS / "ur5_dh.toml", entry_points=False)
    r = h.robot
    n = 200_000
    T = r.forward(samples(r, n))
    ur.solve(r, T[:1000])
    for threads, target in ((2, 1e6), (1, None)):
        before = _threads(threads)
        t = timed(lambda: ur.solve(r, T), repeat=5)
        _threads(before)
        rate = n / t
        row(f"batch of 200k, {threads} thread{'s' if threads > 1 else ''}, poses/s",
            f"{rate / 1e6:.2f} M", f">= {target / 1e6:.1f} M" if target else "",
            ("yes" if rate >= target else "no") if target else "")
    K, P = ur.kernel_of(r)
    q, w = np.empty((n, 8, 6)), np.empty((n, 8), dtype=np.int64)
    before = _threads(1)
    t = timed(lambda: K.solve(T, P, q, w), repeat=5)
    _threads(before)
    row("the kernel alone, 1 thread, into arrays given, poses/s", f"{n / t / 1e6:.2f} M")
    t_host = timed(lambda: h.inverse(T, number=18), repeat=3)
    row("host.inverse batch of 200k, poses/s", f"{n / t_host / 1e6:.2f} M")
    t1 = timed(lambda: h.inverse(T[0], number=18), number=2000)
    row("single host.inverse", f"{t1 * 1e6:.1f} us", "<= 5 us", "yes" if t1 <= 5e-6 else "no")
    T1, q1, w1 = T[:1].copy(), np.empty((1, 8, 6)), np.empty((1, 8), dtype=np.int64)
    tk = timed(lambda: K.solve(T1, P, q1, w1), number=5000)
    row("the kernel on one target (what the host calls)", f"{tk * 1e6:.2f} us")
    try:
        import ik_geo
    except ImportError:
        row("ik-geo", "not installed")
        return
    g = ur.geometry(r)
    tip0 = r.forward(r.q_from_theta(-r._bias))  # type: ignore[attr-defined]
    O = g.o
    Pk = np.stack([O[0], O[1] - O[0], O[2] - O[1], O[3] - O[2], O[4] - O[3], np.zeros(3),
                   tip0[:3, 3] - O[4]]) / 1000.0
    bot = ik_geo.Robot.three_parallel_two_intersecting(g.h.tolist(), Pk.tolist())
    m = 10_000
    Rs = [(T[i, :3, :3] @ tip0[:3, :3].T).T for i in range(m)]  # its binding: transposed
    ps = [T[i, :3, 3] / 1000.0 for i in range(m)]

    def peer() -> None:
        for R, p in zip(Rs, ps, strict=True):
            bot.get_ik(R, p)

    t_peer = timed(peer, repeat=3)
    t_ours = timed(lambda: ur.solve(r, T[:m]), repeat=3)
    row("ik-geo three_parallel_two_intersecting, 10k poses one by one, poses/s",
        f"{m / t_peer / 1e6:.3f} M", "", f"er_dvlp 18 {t_peer / t_ours:.0f}x its speed")


def bench_general6r() -> None:
    """Solver 16 (numpy, not a kernel): per-target time on the CRX and the GoFa, how it
    grows with the number of solutions, beside 14 and, on the UR5, beside 18 and ik-geo's
    closed form (ik-geo's search solvers find no exact solution on these arms)."""
    from er_dvlp.solvers import general6r as g6

    header("16 - General 6R, all solutions (numpy batch; a 1-D search per target)")
    data = ROOT / "tests" / "data"
    for name in ("fanuc_crx10ial.urdf", "abb_crb15000_5_95.urdf"):
        h = er.Host(data / name, entry_points=False)
        r = h.robot
        n = 1000
        T = r.forward(samples(r, n, seed=1))
        t = timed(lambda r=r, T=T: g6.solve(r, T), repeat=3)
        _q, w = g6.solve(r, T)
        count = (w != er.WARN_UNREACH).sum(axis=1)
        row(f"{r.name}: batch of 1000, ms a target", f"{t / n * 1e3:.2f}",
            "", f"{count.mean():.1f} solutions a target on average")
        for k in sorted(set(count.tolist())):
            sel = T[count == k]
            if len(sel) < 20:
                continue
            tk = timed(lambda r=r, sel=sel: g6.solve(r, sel), repeat=3)
            row(f"{r.name}: targets with {k} solutions ({len(sel)}), ms a target",
                f"{tk / len(sel) * 1e3:.2f}")
        t1 = timed(lambda h=h, T=T: h.inverse(T[0], number=16), repeat=5, number=5)
        row(f"{r.name}: single host.inverse (all solutions)", f"{t1 * 1e3:.1f} ms")
        t14 = timed(lambda h=h, T=T: h.inverse(T[0], number=14), repeat=5, number=5)
        row(f"{r.name}: single host.inverse, 14 (one solution)", f"{t14 * 1e3:.2f} ms")
    _general6r_elim()
    r = er.load_robot("ur5_dh")
    T = r.forward(samples(r, 1000, seed=2))
    t16 = timed(lambda: g6.solve(r, T), repeat=3)
    t18 = timed(lambda: ur.solve(r, T), repeat=5)
    row("UR5: 16, batch of 1000, ms a target", f"{t16 / 1000 * 1e3:.2f}", "",
        f"18's closed form {t16 / t18:.0f}x faster")
    try:
        import ik_geo
    except ImportError:
        row("ik-geo", "not installed")
        return
    g = ur.geometry(r)
    tip0 = r.forward(r.q_from_theta(-r._bias))  # type: ignore[attr-defined]
    O = g.o
    Pk = np.stack([O[0], O[1] - O[0], O[2] - O[1], O[3] - O[2], O[4] - O[3], np.zeros(3),
                   tip0[:3, 3] - O[4]]) / 1000.0
    bot = ik_geo.Robot.three_parallel_two_intersecting(g.h.tolist(), Pk.tolist())
    Rs = [(T[i, :3, :3] @ tip0[:3, :3].T).T for i in range(1000)]
    ps = [T[i, :3, 3] / 1000.0 for i in range(1000)]
    tp = timed(lambda: [bot.get_ik(R, p) for R, p in zip(Rs, ps, strict=True)], repeat=3)
    row("UR5: ik-geo three_parallel_two_intersecting, ms a target", f"{tp:.4f}", "",
        f"16 {t16 / tp:.0f}x slower")
    crx = er.load_robot(data / "fanuc_crx10ial.urdf")
    pl = g6.plan(crx)
    P = np.vstack([pl.p[0], np.diff(pl.p, axis=0), pl.M[:3, 3] - pl.p[5]]) / 1000.0
    T = crx.forward(samples(crx, 100, seed=3))
    for kind in ("gen_six_dof", "two_intersecting"):
        bot = getattr(ik_geo.Robot, kind)(pl.w.tolist(), P.tolist())
        exact = 0

        def run(bot=bot) -> None:
            nonlocal exact
            exact = 0
            for i in range(100):
                R = (T[i, :3, :3] @ pl.M[:3, :3].T).T
                exact += sum(not ls for _, ls in bot.get_ik(R, T[i, :3, 3] / 1000.0))

        tk = timed(run, repeat=1)
        row(f"CRX: ik-geo {kind}, ms a target", f"{tk / 100 * 1e3:.2f}", "",
            f"{exact} exact solutions in 100 targets")


#: A fully general 6R arm (d, a, alpha) [mm, mm, deg]: docs/make_pictures.GENERAL_ARM.
GENERAL_ARM = ((273.744, 379.450, -40.098), (153.982, 60.744, -98.875),
               (-289.993, 301.962, -38.927), (228.567, 138.994, -113.960),
               (66.894, 212.624, 45.167), (-157.020, 482.588, 94.234))


def _general6r_elim() -> None:
    """16's elimination: a fully general arm (per target, by the number of solutions,
    single call), and the elimination forced on the CRX beside its 1-D search."""
    from er_dvlp.solvers import general6r as g6

    joints = [{"type": "R", "d": d, "a": a, "alpha": al} for d, a, al in GENERAL_ARM]
    r = er.Robot.from_dict({"name": "general 6R", "kinematics": "dh", "joints": joints})
    h = er.Host(r, entry_points=False)
    n = 1000
    T = r.forward(samples(r, n, seed=4))
    t = timed(lambda: g6.solve(r, T), repeat=3)
    _q, w = g6.solve(r, T)
    count = (w != er.WARN_UNREACH).sum(axis=1)
    row("general 6R (elimination): batch of 1000, ms a target", f"{t / n * 1e3:.3f}", "",
        f"{count.mean():.1f} solutions a target on average")
    big = r.forward(samples(r, 20 * n, seed=5))
    _q, wb = g6.solve(r, big)
    cb = (wb != er.WARN_UNREACH).sum(axis=1)
    for k in sorted(set(cb.tolist())):
        sel = big[cb == k][:1000]
        if len(sel) < 20:
            continue
        tk = timed(lambda sel=sel: g6.solve(r, sel), repeat=3)
        row(f"general 6R: targets with {k} solutions ({len(sel)}), ms a target",
            f"{tk / len(sel) * 1e3:.3f}")
    t1 = timed(lambda: h.inverse(T[0], number=16), repeat=5, number=5)
    row("general 6R: single host.inverse (all solutions)", f"{t1 * 1e3:.2f} ms")
    crx = er.load_robot(ROOT / "tests" / "data" / "fanuc_crx10ial.urdf")
    T = crx.forward(samples(crx, n, seed=1))
    te = timed(lambda: g6.solve(crx, T, _only="elim"), repeat=3)
    ts = timed(lambda: g6.solve(crx, T, _only="search"), repeat=3)
    tb = timed(lambda: g6.solve(crx, T), repeat=3)
    row("CRX: the elimination alone, batch of 1000, ms a target", f"{te / n * 1e3:.3f}",
        "", f"the 1-D search alone {ts / n * 1e3:.2f}, both (16's default) "
        f"{tb / n * 1e3:.2f}")


_PEAK = """
import resource, sys, numpy as np, er_dvlp as er
from er_dvlp.solvers import {mod} as m
r = er.load_robot({robot!r})
few = r.forward(np.random.default_rng(0).uniform(-1.0, 1.0, (1000, r.dofs)))
T = np.tile(few, ({n} // 1000, 1, 1))  # the input, without the temporaries of FK
m.solve(r, T[:10])
page = resource.getpagesize()
with open("/proc/self/statm") as f:
    now = int(f.read().split()[1]) * page  # resident now [bytes]
if {host}:  # the whole host.inverse call: check and copy in blocks, then the kernel
    h = er.Host(r, entry_points=False)
    res = h.inverse(T, number={number})
    q, w = res.q, res.warnings
else:
    q, w = m.solve(r, T)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # peak so far [bytes]
print((peak - now) / (q.nbytes + w.nbytes))
"""


def _peak_ratio(mod: str, robot: str, n: int, number: int | None = None) -> float:
    """Peak resident memory of a fresh process while it solves n targets, above what it
    held before, over the result's size (Linux: /proc/self/statm, ru_maxrss in KiB);
    through ``host.inverse(T, number=number)`` where a number is given, else the solver
    module's ``solve``."""
    code = _PEAK.format(mod=mod, robot=str(ROBOTS / robot), n=n, host=number is not None,
                        number=number)
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True)
    return float(out.stdout.split()[-1])


def bench_scara() -> None:
    header("19 - Bosch TurboSCARA on the SR6: 2 configurations")
    r = er.load_robot(ROBOTS / "sr6_dh.toml")
    n = 1_000_000
    T = r.forward(samples(r, n))
    scara.solve(r, T[:10])
    t = timed(lambda: scara.solve(r, T), repeat=3)
    row("batch of 1 M, poses/s", f"{n / t / 1e6:.2f} M")
    for number in (None, 19):
        ratio = _peak_ratio("scara", "sr6_dh.toml", n, number)
        what = "scara.solve" if number is None else "host.inverse"
        row(f"memory of a batch of 1 M, {what}, times its result size", f"{ratio:.2f}x",
            "<= 2x", "yes" if ratio <= 2 else "no")
    t1 = timed(lambda: scara.solve(r, T[:1]), number=5000)
    row("scara.solve with N = 1", f"{t1 * 1e6:.2f} us")


def bench_helpers() -> None:
    header("Helpers on one input (what a C-style plugin calls per configuration)")
    A = er.xyzabc_to_frame([1500.0, 300.0, 1600.0, 0.3, 1.0, 0.2])
    B = er.xyzabc_to_frame([100.0, -20.0, 50.0, -0.4, 0.5, 0.9])
    rr = np.sqrt(np.float64(2.0e6))
    q = np.array([0.1, -0.2, 0.3, 4.0, 0.5, -0.6])
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    calls = [("sssa", lambda: er.sssa(rr, 1000.0, 1100.0)),
             ("ssa", lambda: er.ssa(3.0, 2.0, 0.4)), ("sas", lambda: er.sas(3.0, 2.0, 0.4)),
             ("rob_kin_rot", lambda: er.rob_kin_rot(2, 0.3)),
             ("R_mal_R", lambda: er.R_mal_R(A, B)), ("T_mal_T", lambda: er.T_mal_T(A, B)),
             ("mul_invT_T", lambda: er.mul_invT_T(A, B)), ("invT", lambda: er.invT(A)),
             ("frame_to_vec_idx", lambda: er.frame_to_vec_idx(A, er.ROT_ZYZ)),
             ("vec_idx_to_frame", lambda: er.vec_idx_to_frame(q[:3], er.ROT_ZYZ)),
             ("check_frame", lambda: er.check_frame(A)),
             ("orthonormalize", lambda: er.frames.orthonormalize(A))]
    with er.activate(r):
        calls.append(("rob_kin_chk_travel_range", lambda: er.rob_kin_chk_travel_range(q)))
        for name, f in calls:
            t = timed(f, number=20000)
            row(name, f"{t * 1e6:.2f} us", "<= 1.5 us", "yes" if t <= 1.5e-6 else "no")


def bench_plugins() -> None:
    header("The finished tutorial plugins (user_kin/), one target, all configurations")
    q = np.array([0.3, -0.4, 0.2, 0.5, 0.6, -0.7])
    for stem, slot, sub in (("kr125_universal", 10, 0), ("kr125_universal", 11, 0),
                            ("kr125_dh", 11, 1), ("sr6_universal", 12, 0), ("sr6_dh", 13, 0)):
        h = er.Host(ROBOTS / f"{stem}.toml")
        T = h.forward(q[:h.robot.dofs] * np.array([1, 1, 100, 1, 1, 1])[:h.robot.dofs]
                      if h.robot.dofs == 4 else q)
        t = timed(lambda h=h, T=T, slot=slot, sub=sub: h.inverse(T, number=slot, sub_id=sub),
                  number=300)
        row(f"slot {slot} on {stem} (Sub_ID {sub})", f"{t * 1e6:.0f} us", "<= 150 us",
            "yes" if t <= 150e-6 else "no")


def _run(args: list[str], env: dict[str, str] | None = None) -> float:
    t = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True, env=env)
    return time.perf_counter() - t


def bench_start() -> None:
    header("Start-up: process start to first answer (subprocesses)")
    exe = str(Path(sys.executable).with_name("er-dvlp"))
    ik = [exe, "ik", "kr125_dh", "--pose", "1500", "300", "1600", "20", "60", "10",
          "--kin", "17"]
    sc = [exe, "ik", "sr6_dh", "--pose", "400", "200", "500", "0", "0", "30", "--kin", "19"]
    plug = [exe, "ik", "kr125_dh", "--pose", "1500", "300", "1600", "20", "60", "10"]
    num = [*plug, "--kin", "14"]
    t = _run([sys.executable, "-c", "import er_dvlp"])
    row("python -c 'import er_dvlp' (no numba)", f"{t:.2f} s")
    t = _run([exe, "robots"])
    row("er-dvlp robots (solves nothing: no numba)", f"{t:.2f} s")
    with tempfile.TemporaryDirectory() as tmp:  # an empty numba cache: a fresh install
        env = {**os.environ, "NUMBA_CACHE_DIR": tmp}
        for what, args in (("ik --kin 17 on the KR 125/2 (kernels chain, host, jacobian, opw)", ik),
                           ("ik --kin 19 on the SR6 (scara; the others cached)", sc),
                           ("ik on the KR 125/2, its plugin (chain, host, helpers)", plug),
                           ("ik --kin 14 on the KR 125/2 (chain, host, numerical)", num)):
            cold = _run(args, env)
            row(f"first call after install: {what}", f"{cold:.1f} s", "<= 15 s",
                "yes" if cold <= 15 else "no")
            if args is sc or args is plug:  # the next one compiles its own kernels anew
                for f in Path(tmp).rglob("*.nb[ic]"):
                    f.unlink()
        for what, args in (("ik --kin 17", ik), ("ik with the plugin", plug)):
            warm = min(_run(args, env) for _ in range(3))
            row(f"later: er-dvlp {what} on the KR 125/2 (cached)", f"{warm:.2f} s", "<= 1 s",
                "yes" if warm <= 1 else "no")


_COMPILE = """
import importlib, time
t = time.process_time()
import numba
print("numba import", round(time.process_time() - t, 1))
for m in ("host", "chain", "jacobian", "opw"):
    t = time.process_time()
    importlib.import_module("er_dvlp._kernels." + m)
    print(m, round(time.process_time() - t, 1))
"""


def bench_compile() -> None:
    """What the first ``ik --kin 17`` after install compiles: each kernel module imported
    in turn into an empty numba cache, CPU seconds each (a subprocess)."""
    header("First compile: the kernels of ik --kin 17, CPU s a module (empty cache)")
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([sys.executable, "-c", _COMPILE], check=True, text=True,
                             capture_output=True, env={**os.environ, "NUMBA_CACHE_DIR": tmp})
    for line in out.stdout.splitlines():
        name, value = line.rsplit(" ", 1)
        row(f"compile {name}", f"{value} s")


def bench_fk() -> None:
    """The chain kernel's figures (FK, Jacobian): benchmarks/bench_numerical.py."""
    import bench_numerical  # this folder is on sys.path when the script runs

    bench_numerical.bench_fk()


def bench_numerical() -> None:
    """Solver 14's figures (kernel loaded before timing): benchmarks/bench_numerical.py."""
    import bench_numerical

    bench_numerical.bench_numerical()


def bench_check() -> None:
    header("er-dvlp check on the final KUKA plugin (DLL #10, slot 11)")
    from er_dvlp.testing import check_kinematics

    t = time.perf_counter()
    check_kinematics(ROBOTS / "kr125_dh.toml", 11)
    dflt = time.perf_counter() - t
    row("the default run (sweep of 11k targets + 100 examples per property)", f"{dflt:.1f} s",
        "<= 10 s", "yes" if dflt <= 10 else "no")

    t = time.perf_counter()
    check_kinematics(ROBOTS / "kr125_dh.toml", 11, examples=1000,
                     properties=["ok-reaches-target"])
    one = time.perf_counter() - t
    row("1000 examples, ok-reaches-target", f"{one:.1f} s", "<= 10 s", "yes" if one <= 10 else "no")
    t = time.perf_counter()
    check_kinematics(ROBOTS / "kr125_dh.toml", 11, examples=1000)
    row("1000 examples per property, all properties", f"{time.perf_counter() - t:.0f} s")


def bench_peers() -> None:
    header("Peers on the same poses (where installed; pip install '.[bench]')")
    h = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    r = h.robot
    T = r.forward(samples(r, 10_000))
    t_ours = timed(lambda: opw.solve(r, T), repeat=3)
    row("er_dvlp 17, 10k poses", f"{t_ours * 1e3:.1f} ms")
    try:
        import py_opw_kinematics as popw
        from scipy.spatial.transform import RigidTransform
    except ImportError:
        row("py-opw-kinematics", "not installed")
    else:
        model = popw.KinematicModel(a1=410, a2=-45, b=0, c1=865, c2=1000, c3=1000, c4=210,
                                    offsets=(0, 0, -np.pi / 2, 0, 0, 0),
                                    flip_axes=(False,) * 6)
        peer = popw.Robot(model, degrees=False)
        poses = RigidTransform.from_matrix(T)
        t = timed(lambda: peer.reach(poses), repeat=3)
        met = "yes" if t >= 25 * t_ours else "no"
        row("py-opw-kinematics Robot.reach, 10k poses (8 branches)", f"{t * 1e3:.1f} ms",
            ">= 25x", f"er_dvlp {t / t_ours:.1f}x its speed ({met})")
    for name in ("ik_geo", "roboticstoolbox"):
        try:
            __import__(name)
        except ImportError:
            row(name, "not installed")


# --- threaded batches, quiet and under load (issue 26) --------------------------------

_SPIN = "while True:\n    pass\n"


class Busy:
    """``count`` competing busy processes (each a Python loop spinning on one core), started
    by the benchmark for the ``with`` block and killed after it: a loaded machine."""

    def __init__(self, count: int) -> None:
        self.count = count
        self.procs: list[subprocess.Popen[bytes]] = []

    def __enter__(self) -> Busy:
        self.procs = [subprocess.Popen([sys.executable, "-c", _SPIN]) for _ in range(self.count)]
        time.sleep(0.3)  # let them start spinning
        return self

    def __exit__(self, *exc: object) -> None:
        for p in self.procs:
            p.kill()
        for p in self.procs:
            p.wait()


def _pair(one: Callable[[], object], many: Callable[[], object], repeat: int
          ) -> tuple[float, float, float, float]:
    """Median seconds of ``one`` (1 thread) and ``many`` (all threads), timed in turns
    (one, many, one, many, ...) so that both see the same load as it drifts, and the
    median CPU seconds of the process (all its threads) of each."""
    a: list[float] = []
    b: list[float] = []
    ca: list[float] = []
    cb: list[float] = []
    one()
    many()
    for _ in range(repeat):
        for f, out, cpu in ((one, a, ca), (many, b, cb)):
            c = time.process_time()
            t = time.perf_counter()
            f()
            out.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
    return (statistics.median(a), statistics.median(b), statistics.median(ca),
            statistics.median(cb))


def _on_threads(n: int | None, f: Callable[[], object]) -> Callable[[], object]:
    def call() -> object:
        before = _threads(n)
        try:
            return f()
        finally:
            _threads(before)
    return call


def _thread_workloads() -> list[tuple[str, int, str, Callable[[], object]]]:
    """(name, items, unit, call) of every threaded batch path."""
    from er_dvlp import reach
    from er_dvlp.solvers import numerical as nm
    from er_dvlp.solvers._common import run_kernel

    h17 = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    h18 = er.Host(ROBOTS / "ur5_dh.toml", entry_points=False)
    h19 = er.Host(ROBOTS / "sr6_dh.toml", entry_points=False)
    h15 = er.Host(ROBOTS / "kr125_standard.toml", entry_points=False)
    hdh = er.Host(ROBOTS / "kr125_dh.toml", entry_points=False)
    n = 200_000
    T17 = h17.robot.forward(samples(h17.robot, n))
    T18 = h18.robot.forward(samples(h18.robot, n))
    T19 = h19.robot.forward(samples(h19.robot, 4 * n))
    T15 = h15.robot.forward(samples(h15.robot, n))
    Q = samples(hdh.robot, 1_000_000)
    m = 2000
    T14 = hdh.robot.forward(samples(hdh.robot, m, seed=1))
    T14k = hdh.robot.forward(samples(hdh.robot, 10 * m, seed=1))  # a long batch
    opt = nm.NumericalOptions.from_robot(hdh.robot)
    K, P = opw.kernel_of(h17.robot)
    qk, wk = np.empty((n, 8, 6)), np.empty((n, 8), dtype=np.int64)
    grid = reach.Grid.box([500.0, 2500.0, -1000.0, 1000.0, 0.0, 2000.0], 100.0)  # 9,261 voxels x 16
    ori = reach.parse_orientations("uniform:16")
    pairs = grid.size * len(ori)
    return [
        ("17 host.inverse, KR 125/2", n, "poses", lambda: h17.inverse(T17, number=17)),
        ("17 kernel alone, into arrays given", n, "poses",
         lambda: run_kernel(K, T17, P, qk, wk)),
        ("18 host.inverse, UR5", n, "poses", lambda: h18.inverse(T18, number=18)),
        ("19 host.inverse, SR6", 4 * n, "poses", lambda: h19.inverse(T19, number=19)),
        ("15 host.inverse, KR 125/2 standard", n, "poses",
         lambda: h15.inverse(T15, number=15)),
        ("FK Robot.forward, KR 125/2", len(Q), "poses", lambda: hdh.robot.forward(Q)),
        ("14 numerical.solve, KR 125/2", m, "targets",
         lambda: nm.solve(hdh.robot, T14, np.zeros(6), opt)),
        ("14 numerical.solve, KR 125/2, 20,000 targets", 10 * m, "targets",
         lambda: nm.solve(hdh.robot, T14k, np.zeros(6), opt)),
        (f"reach compute_map local, 17, {grid.size} voxels x {len(ori)}", pairs, "pairs",
         lambda: reach.compute_map(h17.robot, grid, ori, number=17)),
    ]


def _packed(lib_path: str) -> str:
    """Packed-double instructions on 256/512-bit registers in the compiled library
    (``objdump -d``; "?" without objdump): how far gcc vectorised it."""
    import re

    try:
        out = subprocess.run(["objdump", "-d", lib_path], capture_output=True, text=True)
    except OSError:
        return "?"
    pat = re.compile(r"\s(v\w+pd)\s.*%[yz]mm")
    return str(sum(1 for line in out.stdout.splitlines() if pat.search(line)))


def bench_simd(n: int = 1_000_000, repeats: int = 3) -> None:
    """17 against the SIMD limit: plain C, C written to vectorise (benchmarks/opw_ref.c,
    with the kernels' atan2 polynomial and with libmvec's),
    the bare kernel and host.inverse, one thread each, n KR 125/2 poses, ns a pose, in one
    run; the load before each figure. Skipped (with a note) without gcc."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import opw_ref

    header(f"17 against the SIMD limit: {n // 1000}k KR 125/2 poses, 8 configurations, "
           "1 thread, ns a pose")
    if opw_ref.gcc() is None:
        print("\nskipped: no gcc on PATH (the C reference cannot be built)")
        return
    h = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    r = h.robot
    T = r.forward(samples(r, n))
    K, P = opw.kernel_of(r)
    q, w = np.empty((n, 8, 6)), np.empty((n, 8), dtype=np.int64)
    K.solve(T, P, q, w)
    folder = Path(tempfile.mkdtemp(prefix="opw_ref_"))
    runs: list[tuple[str, Callable[[], object]]] = []
    for kind in ("plain", "simd", "libmvec"):
        f = opw_ref.solver(opw_ref.build(kind, folder), kind)
        qc, wc = np.empty_like(q), np.empty_like(w)
        f(T, P, qc, wc)
        ok = w != 1
        d = np.abs(np.angle(np.exp(1j * (qc - q))))[ok]
        print(f"\n{kind} C ({' '.join(opw_ref.FLAGS[kind])}): warnings equal on "
              f"{(wc == w).mean() * 100:.3f} % of configurations, largest difference on "
              f"reached ones {d.max():.1e} rad, packed-double ymm/zmm instructions in the library: "
              f"{_packed(str(folder / f'opw_{kind}.so'))}")
        runs.append((f"C, {kind}", lambda f=f, qc=qc, wc=wc: f(T, P, qc, wc)))
    import re

    import opw_lanes

    ql, wl = np.empty_like(q), np.empty_like(w)
    opw_lanes.solve(T, P, ql, wl)
    d = np.abs(np.angle(np.exp(1j * (ql - q))))[w != 1]
    asm = opw_lanes._lanes.inspect_asm(opw_lanes._lanes.signatures[0])
    packed = len(re.findall(r"\sv\w+pd\s.*%[yz]mm", asm)) if len(asm) > 100 else "? (cached)"
    ir = opw_lanes._lanes.inspect_llvm(opw_lanes._lanes.signatures[0])
    print(f"\nnumba block (benchmarks/opw_lanes.py, an experiment): warnings equal on "
          f"{(wl == w).mean() * 100:.3f} %, largest difference {d.max():.1e} rad, "
          f"packed-double ymm/zmm instructions in its block: {packed}, vector loops in "
          f"its LLVM IR: {ir.count('vector.body:')}")
    runs.append(("numba block of the vectorised C (experiment)",
                 lambda: opw_lanes.solve(T, P, ql, wl)))
    runs.append(("OPW kernel, bare K.solve", lambda: K.solve(T, P, q, w)))
    runs.append(("host.inverse through 17", lambda: h.inverse(T, number=17)))
    print()
    before = _threads(1)
    try:
        for rep in range(repeats):
            for name, f in runs:
                load = os.getloadavg()[0]
                t = timed(f, repeat=3)
                row(f"{name} (run {rep + 1})", f"{t / n * 1e9:.0f} ns", "",
                    f"load {load:.2f}")
    finally:
        _threads(before)


def bench_threads(busy: int = 1) -> None:
    """Each threaded batch with 1 thread and with all threads (numba's count, capped by
    the affinity), on the machine as it is and with ``busy`` competing spinning
    processes; ``ratio`` = all threads / 1 thread (>= 1: threads never slower)."""
    from er_dvlp._kernels import _parallel

    work = _thread_workloads()
    k = _parallel.workers()
    print(f"\n### Threaded batches: 1 thread against {k} (quiet, then {busy} busy "
          "process(es))\n")
    print("| batch | load | 1 thread | all threads | ratio | CPU all / CPU 1 |\n"
          "|---|---|---|---|---|---|")
    ratios = []
    for label, count in (("as it is", 0), (f"+{busy} busy", busy)):
        rates: dict[str, tuple[float, float]] = {}
        with Busy(count):
            for name, items, unit, f in work:
                load = f"{os.getloadavg()[0]:.2f} ({label})"
                t1, tk, c1, ck = _pair(_on_threads(1, f), _on_threads(None, f), repeat=7)
                rate1, ratek = items / t1, items / tk
                rates[name] = (rate1, ratek)
                print(f"| {name} | {load} | {rate1 / 1e6:.3f} M {unit}/s | "
                      f"{ratek / 1e6:.3f} M {unit}/s | {ratek / rate1:.2f} | "
                      f"{ck / c1:.2f} |")
                sys.stdout.flush()
        h, b = rates[work[0][0]], rates[work[1][0]]
        ratios.append(f"{label}: {h[0] / b[0]:.2f} on 1 thread, {h[1] / b[1]:.2f} on {k}")
    print("\nhost.inverse / bare kernel (17, the first two rows): " + "; ".join(ratios))


SECTIONS = {"fk": bench_fk, "host": bench_host, "opw": bench_opw, "ur": bench_ur,
            "general6r": bench_general6r,
            "scara": bench_scara,
            "helpers": bench_helpers, "plugins": bench_plugins, "start": bench_start,
            "numerical": bench_numerical, "check": bench_check, "peers": bench_peers,
            "threads": bench_threads, "simd": bench_simd, "compile": bench_compile}

if __name__ == "__main__":
    args = sys.argv[1:]
    if "--cpu" in args:
        args.remove("--cpu")
        CLOCK = time.thread_time
        print("times: CPU of the calling thread (--cpu)")
    busy = 1
    if "--busy" in args:
        i = args.index("--busy")
        busy = int(args[i + 1])
        del args[i:i + 2]
    names = args or list(SECTIONS)
    for n in names:
        SECTIONS[n](busy) if n == "threads" else SECTIONS[n]()
