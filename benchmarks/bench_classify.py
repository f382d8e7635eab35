"""Batch classification throughput (issue 2): numeric + analytic, designs per second.

    python benchmarks/bench_classify.py [--n 200000] [--repeat 5] [--seed 0]

Designs are drawn over the issue's sweep ranges (d3 in (0.05, 5), d4 in
(0.05, 6), r2 in [0, 3], random d2). The agreement between the numeric and
analytic domains is checked on every design off a 1e-6 relative band around
the surfaces, and reported with the timing: speed may not cost agreement.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from kinematics.classification import classify_batch
from kinematics.cusps import DEFAULT_SAMPLES
from kinematics.surfaces import surfaces


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=200_000, help="designs per run")
    ap.add_argument("--repeat", type=int, default=5, help="timed runs (median reported)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--samples", type=int, default=DEFAULT_SAMPLES, help="samples per curve")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = args.n
    d2 = rng.uniform(0.2, 5.0, n)
    d3, d4, r2 = rng.uniform(0.05, 5, n) * d2, rng.uniform(0.05, 6, n) * d2, rng.uniform(0, 3, n) * d2
    classify_batch(d2[:1000], d3[:1000], d4[:1000], r2[:1000], samples=args.samples)  # warm-up
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        b = classify_batch(d2, d3, d4, r2, samples=args.samples)
        times.append(time.perf_counter() - t0)
    S = surfaces(d2, d3, r2)
    rel = np.nanmin(np.stack([np.abs(d4 - v) / v for v in S.values()]), axis=0)
    off = rel > 1e-6
    t = statistics.median(times)
    print(f"cpus: {os.cpu_count()}  designs per run: {n}  samples per curve: {args.samples}")
    print(f"median time: {t:.3f} s  ->  {n / t:,.0f} designs/s (numeric + analytic)")
    print(f"agreement off a 1e-6 band: {int(np.sum(b.agree & off))}/{int(off.sum())}  "
          f"(in the band: {int((~off).sum())} designs)")
    print("domains:", {int(k): int(v) for k, v in zip(*np.unique(b.numeric_domain, return_counts=True))})
    return 0 if np.all(b.agree[off]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
