"""Benchmark of reachability maps (not a test): ``python benchmarks/bench_reach.py``.

The KUKA KR 125/2 (DH) with built-in 17 at 50 mm over the bounding box of its work
envelope (from the forward kinematics of 200k joint vectors in the travel ranges) with 64
orientations (``uniform:64``), computed locally and on a dask ``LocalCluster`` of 2
worker processes, 1 thread each (:func:`er_dvlp.reach.local_cluster`). ``--z-layers N``
(default: all) computes only the N middle z layers of the box, for a shared or slow
machine; the rate in target-orientation
pairs per second is what compares, the full map's time is extrapolated from it.
Prints a markdown table and the load (``os.getloadavg``) before and after.
"""

from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path

import numpy as np

import er_dvlp as er
from er_dvlp import reach

ROOT = Path(__file__).resolve().parents[1]
KR125 = ROOT / "tutorial" / "robots" / "kr125_dh.toml"


def envelope(robot: er.Robot, step: float) -> list[float]:
    """Bounding box [mm] of TIP positions over the travel ranges, out to whole steps."""
    q = np.random.default_rng(0).uniform(robot.lower, robot.upper, (200_000, robot.dofs))
    p = robot.forward(q)[:, :3, 3]
    lo = np.floor(p.min(axis=0) / step) * step
    hi = np.ceil(p.max(axis=0) / step) * step
    return [float(v) for pair in zip(lo, hi, strict=True) for v in pair]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=float, default=50.0)
    ap.add_argument("--orientations", default="uniform:64")
    ap.add_argument("--z-layers", type=int, help="only the N middle z layers")
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    robot = er.load_robot(KR125)
    box = envelope(robot, args.step)
    full = reach.Grid.box(box, args.step)
    if args.z_layers:
        mid = full.z[len(full.z) // 2]
        h = (args.z_layers - 1) / 2 * args.step
        box = [*box[:4], mid - math.floor(h / args.step) * args.step,
               mid + math.ceil(h / args.step) * args.step]
    grid = reach.Grid.box(box, args.step)
    ori = reach.parse_orientations(args.orientations)
    pairs, full_pairs = grid.size * len(ori), full.size * len(ori)
    print(f"load before: {os.getloadavg()}")
    print(f"envelope box {full.bounds} mm, {full.shape} voxels at {args.step:g} mm, "
          f"{len(ori)} orientations: {full_pairs:,} pairs")
    print(f"measured: {grid.shape} voxels (z {grid.z[0]:g} .. {grid.z[-1]:g} mm): "
          f"{pairs:,} pairs\n")
    print("| path | time, s | pairs/s | full envelope, s (extrapolated) | CPU, s |\n"
          "|---|---|---|---|---|")
    t, c = time.perf_counter(), time.process_time()
    local = reach.compute_map(robot, grid, ori, number=17)
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    print(f"| local, one process | {dt:.1f} | {pairs / dt:,.0f} | "
          f"{full_pairs / pairs * dt:.0f} | {cpu:.1f} |")
    if not args.no_dask:
        from distributed import Client

        with reach.local_cluster(2) as cluster, Client(cluster) as client:
            reach.compute_map(robot, reach.Grid.box(box[:4] + box[4:5] * 2, args.step), ori,
                              number=17, client=client)  # warm the workers
            w0 = sum(client.run(time.process_time).values())
            t, c = time.perf_counter(), time.process_time()
            m = reach.compute_map(robot, grid, ori, number=17, client=client)
            dd, dcpu = time.perf_counter() - t, time.process_time() - c
            dcpu += sum(client.run(time.process_time).values()) - w0
        print(f"| dask, LocalCluster 2 x 1 | {dd:.1f} | {pairs / dd:,.0f} | "
              f"{full_pairs / pairs * dd:.0f} | {dcpu:.1f} (workers + client/scheduler) |")
        print(f"\ndask / local: time {dd / dt:.2f} (target <= 1.5), CPU {dcpu / cpu:.2f}; "
              f"maps equal: {m.equal(local)}")
    print(f"reached in some orientation: {reach.summary(local).lines()[0]}")
    print(f"load after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
