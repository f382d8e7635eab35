"""Topology throughput (issue 10): nodes, exact aspects, both WT labels (and the tree code), designs per second.

    python benchmarks/bench_topology.py [--n 50000] [--repeat 3] [--seed 0] [--tree 300] [--atlas 400]

* batch: ``kinematics.topology.topology_batch`` on n random designs over the
  sweep ranges (d3 in (0.05, 5), d4 in (0.05, 6), r2 in (0.02, 3), random d2):
  cusps, nodes, exact aspects, numeric and analytic labels (median of the runs);
  the agreement numeric = analytic is reported with the timing.
* tree: the same with ``tree_codes=True`` on the first ``--tree`` designs.
* atlas: one ``--atlas`` x ``--atlas`` section at r2 = 1 (d3 in (0.05, 5),
  d4 in (0.05, 6)), the labels an atlas needs, timed once.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from kinematics.topology import topology_batch


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=50_000, help="designs per batch run")
    ap.add_argument("--repeat", type=int, default=3, help="timed batch runs (median reported)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--tree", type=int, default=300, help="designs for the run with tree codes (0: skip)")
    ap.add_argument("--atlas", type=int, default=400, help="points per axis of the r2 = 1 section (0: skip)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = args.n
    d2 = rng.uniform(0.2, 5.0, n)
    d3, d4, r2 = rng.uniform(0.05, 5, n) * d2, rng.uniform(0.05, 6, n) * d2, rng.uniform(0.02, 3, n) * d2
    topology_batch(d2[:1000], d3[:1000], d4[:1000], r2[:1000])  # warm-up
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        b = topology_batch(d2, d3, d4, r2)
        times.append(time.perf_counter() - t0)
    t = statistics.median(times)
    print(f"cpus: {os.cpu_count()}")
    print(f"batch (nodes, aspects, both labels): {n} designs, median {t:.2f} s -> {n / t:,.0f} designs/s; "
          f"numeric = analytic on {np.count_nonzero(b.agree)}/{n}")
    if args.tree:
        m = args.tree
        t0 = time.perf_counter()
        bt = topology_batch(d2[:m], d3[:m], d4[:m], r2[:m], tree_codes=True)
        tt = time.perf_counter() - t0
        print(f"with tree codes: {m} designs, {tt:.2f} s -> {m / tt:,.0f} designs/s; "
              f"tree code found on {np.count_nonzero(bt.holes >= 0)}/{m}")
    if args.atlas:
        k = args.atlas
        D3, D4 = np.meshgrid(np.linspace(0.05, 5, k), np.linspace(0.05, 6, k), indexing="ij")
        t0 = time.perf_counter()
        ba = topology_batch(1.0, D3.ravel(), D4.ravel(), 1.0)
        ta = time.perf_counter() - t0
        print(f"atlas section {k} x {k} at r2 = 1: {ta:.1f} s ({k * k / ta:,.0f} designs/s); "
              f"numeric = analytic on {np.count_nonzero(ba.agree)}/{k * k} (the rest on a surface: "
              f"{np.count_nonzero(ba.on_surface != '')})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
