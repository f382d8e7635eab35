"""Throughput of kinematics.classification.classify_records (the records of `cuspidal classify --json`).

    python benchmarks/bench_records.py [--n 40000] [--repeat 3] [--seed 0] [--workers N]

Designs are drawn as in bench_classify.py (d3 in (0.05, 5), d4 in (0.05, 6), r2 in
[-3, 3], times a random d2 in (0.2, 5)). Reports rows per second of the function
alone (dicts built, no JSON encoding), the median of --repeat runs, with the CPU
time (the speed on one free core, when other jobs share the machine), and checks
every record against the single-design path on --check rows (speed may not cost
correctness). Target: >= 40,000 rows/s on the 2-core machine.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np

from kinematics import Design
from kinematics.classification import classify, classify_records


def _close(a, b) -> bool:
    """Records equal: same keys and nesting, floats to 1e-9 relative (1e-12 absolute)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return isinstance(b, float) and math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return type(a) is type(b) and a == b


def main(argv: list[str] | None = None) -> int:
    # deliberately alike: this option list and the seeded design sample with bench_topology.main's
    # (the same benchmark conventions: --n, --repeat, --seed, --workers, d2-scaled lengths), but
    # other options, defaults and r2 range; a shared parser would hide what each benchmark measures.
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=40_000, help="designs per run")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs (median reported)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=None, help="threads (default: CPUs)")
    ap.add_argument("--check", type=int, default=500, help="rows compared with classify()")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = args.n
    d2 = rng.uniform(0.2, 5.0, n)
    d3, d4 = rng.uniform(0.05, 5, n) * d2, rng.uniform(0.05, 6, n) * d2
    r2 = rng.uniform(-3, 3, n) * d2
    classify_records(d2[:2000], d3[:2000], d4[:2000], r2[:2000], workers=args.workers)  # warm-up
    times, cpu = [], []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        records = classify_records(d2, d3, d4, r2, workers=args.workers)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    t, c = statistics.median(times), statistics.median(cpu)
    check = rng.choice(n, size=min(args.check, n), replace=False)
    same = sum(_close(classify(Design(d2=d2[i], d3=d3[i], d4=d4[i], r2=r2[i])).as_dict(), records[i])
               for i in check.tolist())
    print(f"cpus: {os.cpu_count()}  rows per run: {n}  load average: {os.getloadavg()[0]:.2f}")
    print(f"median time: {t:.3f} s  ->  {n / t:,.0f} rows/s (classify_records, dicts, no JSON)")
    # on a machine shared with other jobs the wall time says little; CPU time (all threads) is the
    # cost of the work itself: rows per CPU-second is the speed on one free core
    print(f"median CPU time: {c:.3f} s  ->  {n / c:,.0f} rows per CPU-second")
    print(f"equal to classify(): {same}/{check.size} checked rows")
    return 0 if same == check.size else 1


if __name__ == "__main__":
    raise SystemExit(main())
