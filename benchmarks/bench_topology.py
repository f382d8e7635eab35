"""Topology throughput: nodes, exact aspects, both WT labels (and the tree code), designs per second.

    python benchmarks/bench_topology.py [--n 50000] [--repeat 3] [--seed 0] [--tree 20000] [--atlas 400] [--workers N]

* batch: ``kinematics.topology.topology_batch`` on n random designs over the
  sweep ranges (d3 in (0.05, 5), d4 in (0.05, 6), r2 in (0.02, 3), random d2):
  cusps, nodes, exact aspects, numeric and analytic labels (median of the runs);
  the agreement numeric = analytic is reported with the timing.
* tree: the same with ``tree_codes=True`` on the first ``--tree`` designs (the full topology).
* records: ``kinematics.topology.topology_records`` (the full per-row record with the node
  points, what ``classify --topology`` streams) on the same designs.

Every timing gives wall time and CPU time (process time of all threads): the machine is shared,
so wall time depends on the load, CPU time much less.
* atlas: one ``--atlas`` x ``--atlas`` section at r2 = 1 (d3 in (0.05, 5),
  d4 in (0.05, 6)), the labels an atlas needs, timed once.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from kinematics.topology import topology_batch, topology_records


def _timed(fn):
    """(result, wall seconds, CPU seconds) of fn()."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def main(argv: list[str] | None = None) -> int:
    # deliberately alike: this option list and the seeded design sample with bench_records.main's
    # (the same benchmark conventions: --n, --repeat, --seed, --workers, d2-scaled lengths), but
    # other options, defaults and r2 range; a shared parser would hide what each benchmark measures.
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=50_000, help="designs per batch run")
    ap.add_argument("--repeat", type=int, default=3, help="timed batch runs (median reported)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--tree", type=int, default=20_000, help="designs for the runs with tree codes and records (0: skip)")
    ap.add_argument("--workers", type=int, default=None, help="threads of topology_batch (default: CPUs)")
    ap.add_argument("--atlas", type=int, default=400, help="points per axis of the r2 = 1 section (0: skip)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = args.n
    d2 = rng.uniform(0.2, 5.0, n)
    d3, d4, r2 = rng.uniform(0.05, 5, n) * d2, rng.uniform(0.05, 6, n) * d2, rng.uniform(0.02, 3, n) * d2
    topology_batch(d2[:1000], d3[:1000], d4[:1000], r2[:1000])  # warm-up
    w = args.workers
    runs = [_timed(lambda: topology_batch(d2, d3, d4, r2, workers=w)) for _ in range(args.repeat)]
    b = runs[-1][0]
    t, c = statistics.median(r[1] for r in runs), statistics.median(r[2] for r in runs)
    print(f"cpus: {os.cpu_count()}, load average {os.getloadavg()[0]:.1f}")
    print(f"batch (nodes, aspects, both labels): {n} designs, median wall {t:.2f} s -> {n / t:,.0f} designs/s, "
          f"CPU {c:.2f} s -> {n / c:,.0f} designs/CPU-s; numeric = analytic on {np.count_nonzero(b.agree)}/{n}")
    if args.tree:
        m = min(args.tree, n)
        bt, tt, ct = _timed(lambda: topology_batch(d2[:m], d3[:m], d4[:m], r2[:m], tree_codes=True, workers=w))
        print(f"full topology (with tree codes): {m} designs, wall {tt:.2f} s -> {m / tt:,.0f} designs/s, "
              f"CPU {ct:.2f} s -> {m / ct:,.0f} designs/CPU-s; tree code found on {np.count_nonzero(bt.holes >= 0)}/{m}")
        recs, tr, cr = _timed(lambda: topology_records(d2[:m], d3[:m], d4[:m], r2[:m], workers=w))
        print(f"records (full topology + node points, dicts): {m} rows, wall {tr:.2f} s -> {m / tr:,.0f} rows/s, "
              f"CPU {cr:.2f} s -> {m / cr:,.0f} rows/CPU-s; errors {sum('error' in x for x in recs)}")
    if args.atlas:
        k = args.atlas
        D3, D4 = np.meshgrid(np.linspace(0.05, 5, k), np.linspace(0.05, 6, k), indexing="ij")
        ba, ta, ca = _timed(lambda: topology_batch(1.0, D3.ravel(), D4.ravel(), 1.0, workers=w))
        print(f"atlas section {k} x {k} at r2 = 1: wall {ta:.1f} s ({k * k / ta:,.0f} designs/s), CPU {ca:.1f} s; "
              f"numeric = analytic on {np.count_nonzero(ba.agree)}/{k * k} (the rest on a surface: "
              f"{np.count_nonzero(ba.on_surface != '')})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
