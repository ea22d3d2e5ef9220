"""The plugin styles side by side on the KR 125/2 (universal): `python benchmarks/bench_styles.py`.

Not a test. Five solvers of the same arm: the finished tutorial plugin DLL #9 (user_kin,
slot 10's code) registered with its one-target ``inverse`` only (the EASY-ROB style, what
it was before issue 26) and with its ``inverse_batch``; the ``new-plugin --batch`` and
``--numba`` templates; built-in 17. For each: ``host.inverse`` of a batch (poses/s), one
target (us a call), a local reachability map (pairs/s) and, with ``--check``, the kit's
default run (``check_kinematics``, seconds). Prints a markdown table and the load
average before and after (``os.getloadavg``); numba's threads as set (only 17 and the
host's own checks use them).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import er_dvlp as er
from er_dvlp import reach
from er_dvlp.templates import plugin_source

ROOT = Path(__file__).resolve().parents[1]
ROBOT = ROOT / "tutorial" / "robots" / "kr125_universal.toml"

#: A plugin file registering the tree's user_kin DLL #9 on a slot, with or without its
#: inverse_batch (user_kin is imported from this checkout, not an installed copy).
_USER_KIN = """
import sys
sys.path.insert(0, {root!r})
import er_dvlp as er
from user_kin import inv_kin_user_9 as dll9

@er.hookimpl
def er_register_kinematics(register):
    register(slot={slot}, name={name!r}, inverse=dll9.inverse, configs=8{batch})
"""


def timed(f: Callable[[], object], repeat: int = 3, number: int = 1) -> float:
    f()
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            f()
        out.append((time.perf_counter() - t) / number)
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="also time the kit's default run")
    ap.add_argument("-n", type=int, default=20_000, help="targets of the batch figure")
    args = ap.parse_args()
    print(f"load before: {', '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min) "
          f"on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        files = {}
        for slot, name, batch in ((6, "DLL #9, inverse only (one target a call)", ""),
                                  (7, "DLL #9 with inverse_batch",
                                   ", inverse_batch=dll9.inverse_batch")):
            p = folder / f"dll9_{slot}.py"
            p.write_text(_USER_KIN.format(root=str(ROOT), slot=slot, name=name, batch=batch),
                         encoding="utf-8")
            files[slot] = (name, p)
        for slot, style in ((8, "batch"), (9, "numba")):
            p = folder / f"tmpl_{style}.py"
            p.write_text(plugin_source(f"tmpl_{style}", slot, style), encoding="utf-8")
            files[slot] = (f"new-plugin --{style}", p)
        paths = [p for _, p in files.values()]
        h = er.Host(ROBOT, plugins=paths, entry_points=False)
        r = h.robot
        rng = np.random.default_rng(0)
        Q = rng.uniform(np.maximum(r.lower, -3.0), np.minimum(r.upper, 3.0), (args.n, 6))
        T = r.forward(Q)
        grid = reach.Grid.box([500.0, 2500.0, -1000.0, 1000.0, 0.0, 2000.0], 250.0)
        ori = reach.parse_orientations("uniform:8")
        pairs = grid.size * len(ori)
        print(f"\n| solver | batch of {args.n // 1000}k, poses/s | one target, us | reach "
              f"{grid.size} voxels x {len(ori)}, pairs/s | check, s |\n|---|---|---|---|---|")
        for slot in (6, 7, 8, 9, 17):
            name = files[slot][0] if slot in files else "built-in 17"
            n = args.n if slot != 6 else args.n // 10  # one target a call: fewer
            tb = timed(lambda slot=slot, n=n: h.inverse(T[:n], number=slot))
            t1 = timed(lambda slot=slot: h.inverse(T[0], number=slot), number=200)
            tr = timed(lambda slot=slot: reach.compute_map(
                r, grid, ori, number=slot, plugins=paths, entry_points=False), repeat=1)
            chk = ""
            if args.check:
                from er_dvlp.testing import check_kinematics

                t0 = time.perf_counter()
                rep = check_kinematics(ROBOT, slot, plugins=paths, entry_points=False)
                chk = f"{time.perf_counter() - t0:.1f} ({'passed' if rep.passed else 'FAILED'})"
            print(f"| {name} | {n / tb / 1e3:.1f} k | {t1 * 1e6:.0f} | "
                  f"{pairs / tr / 1e3:.1f} k | {chk} |")
            sys.stdout.flush()
    print(f"\nload after: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
