"""Generic-chain classification throughput: cusps, nodes, max IKS, aspects in a batch.

    python benchmarks/bench_chains.py [--n 2000] [--seed 0] [--check 100]

Seeded random chains in the issue's ``--chains-csv`` columns (alpha2, alpha3 uniform in
(-pi, pi) with |sin alpha2| >= 0.05, d2, d3, d4 in [0.2, 2], r2, r3, r4 in [-1, 1]).
Reported: chains/s of :func:`kinematics.chains.batch.analyse_mdh_columns` over the whole
set (one process; target >= 500), and the single-chain :func:`analyse_chain` rate. The
first ``--check`` chains are compared with :func:`analyse_chain` (cusp count, max IKS,
node count, aspect count): a disagreement is printed and makes the exit status 1.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from kinematics.chains import MDHChain, analyse_chain
from kinematics.chains.batch import analyse_mdh_columns


def random_columns(n: int, seed: int) -> dict[str, np.ndarray]:
    """n seeded random chains as the eight --chains-csv columns (radians, one length unit)."""
    rng = np.random.default_rng(seed)
    alpha2 = rng.uniform(-np.pi, np.pi, 4 * n)
    alpha2 = alpha2[np.abs(np.sin(alpha2)) >= 0.05][:n]
    return {"alpha2": alpha2, "d2": rng.uniform(0.2, 2.0, n), "r2": rng.uniform(-1.0, 1.0, n),
            "alpha3": rng.uniform(-np.pi, np.pi, n), "d3": rng.uniform(0.2, 2.0, n), "r3": rng.uniform(-1.0, 1.0, n),
            "d4": rng.uniform(0.2, 2.0, n), "r4": rng.uniform(-1.0, 1.0, n)}


def chain_of(cols: dict[str, np.ndarray], i: int) -> MDHChain:
    return MDHChain(alpha=[0.0, cols["alpha2"][i], cols["alpha3"][i]], d=[0.0, cols["d2"][i], cols["d3"][i]],
                    r=[0.0, cols["r2"][i], cols["r3"][i]], point=[cols["d4"][i], 0.0, cols["r4"][i]])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check", type=int, default=100)
    args = ap.parse_args(argv)
    cols = random_columns(args.n, args.seed)
    t = time.perf_counter()
    counts = analyse_mdh_columns(**cols)
    batch_s = time.perf_counter() - t
    print(f"batch: {args.n} chains in {batch_s:.3f} s = {args.n / batch_s:.0f} chains/s (target >= 500)")
    known_nodes, known_aspects = counts.nodes[counts.nodes >= 0], counts.aspects[counts.aspects >= 0]
    print(f"  cuspidal {int(counts.cuspidal.sum())}, max IKS 4: {int((counts.max_iks == 4).sum())}, "
          f"non-generic {int((~counts.generic).sum())}, nodes histogram {np.bincount(known_nodes).tolist()} "
          f"(unknown {counts.nodes.size - known_nodes.size}), aspects histogram {np.bincount(known_aspects).tolist()} "
          f"(unknown {counts.aspects.size - known_aspects.size})")
    bad = 0
    m = min(args.check, args.n)
    t = time.perf_counter()
    for i in range(m):
        a = analyse_chain(chain_of(cols, i))
        ref = (len(a.cusps), a.max_iks, -1 if a.nodes is None else len(a.nodes), a.aspects)
        got = (int(counts.cusps[i]), int(counts.max_iks[i]), int(counts.nodes[i]), int(counts.aspects[i]))
        if ref != got:
            bad += 1
            print(f"  chain {i}: single-chain (cusps, max IKS, nodes, aspects) = {ref}, batch = {got}")
    single_s = time.perf_counter() - t
    if m:
        print(f"single-chain analyse_chain: {m / single_s:.1f} chains/s; disagreements {bad} of {m}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
