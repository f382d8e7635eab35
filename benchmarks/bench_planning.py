"""Planning benchmarks: witness search + certification, CasADi optimisation, oracle throughput.

    python benchmarks/bench_planning.py [--n 40] [--seed 0]
    python benchmarks/bench_planning.py --chains [--n 100] [--seed 0]
    python benchmarks/bench_planning.py --chains --cli [--n 100]     # the command oracle --chains-csv, end to end
    python benchmarks/bench_planning.py [--chains] --profile F      # also a cProfile of the oracle loop in F
    python benchmarks/bench_planning.py [--chains] --dump F         # also the oracle's JSON objects, a line each

A fixed seeded set of designs: n per analytic domain 1..5 (d4 uniform inside
the domain for random d3, r2), plus the hard designs just above C1 and just
below C4 (relative offset 1e-3). Reported:

* witness: median wall time of ``find_witness`` (cusps and aspects given, no
  optimisation) + ``certify_path`` per cuspidal design; target < 50 ms;
* optimisation: median IPOPT solve time of ``optimize_path`` (length
  objective) on those witness paths, and the median including problem build
  and conversions; target < 200 ms;
* oracle: designs per second of ``cuspidality_oracle`` over the whole set
  (everything included: cusps, aspects, witness or evidence); target >= 5. Also from the CPU time of
  this process (user + sys, ``time.process_time``), which a shared machine disturbs less than the wall time;
  the oracle's witness is the certified planner path (``OracleBudget.optimize`` False, as by default).

Correctness is checked along the way (every verdict against condition (7),
every witness certified); a disagreement is reported and makes the exit status 1.

With ``--chains``: n seeded random generic chains in the issue's ``--chains-csv``
columns (modified DH, alpha2 and alpha3 uniform in (-pi, pi) with |sin alpha2| >= 0.05,
d2, d3, d4 uniform in [0.2, 2], r2, r3, r4 in [-1, 1]; point (d4, 0, r4) in frame 3).
Reported: chains per second of ``planning.cuspidality_oracle`` (everything included: the
chain analysis, exact det(J) terms, aspects, witness or evidence; target >= 2), the
median and largest time per chain, the verdicts, and the agreement with the numeric
verdict of ``kinematics.chains.analyse_chain`` (a cusp exists; not timed), and the chains per second of CPU. An opposite
verdict makes the exit status 1; an 'inconclusive' is counted and listed.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from kinematics import Design
from kinematics.chains import MDHChain, analyse_chain
from kinematics.cusps import find_cusps
from kinematics.surfaces import analytic_domain, c1, c2, c3, c4, condition7
from planning.aspects import label_aspects
from planning.certify import certify_path
from planning.optimize import optimize_path
from planning.budget import OracleBudget
from planning.oracle import cuspidality_oracle
from planning.witness import find_witness


def _designs(n: int, seed: int) -> list[Design]:
    rng = np.random.default_rng(seed)
    out: list[Design] = []
    for domain in (1, 2, 3, 4, 5):
        made = 0
        while made < n:
            d3 = rng.uniform(1.1, 4.0) if domain == 4 else rng.uniform(0.15, 0.9 if domain == 5 else 4.0)
            r2 = rng.uniform(0.1, 3.0) * rng.choice([-1.0, 1.0])
            C1, C2, C3, C4 = (float(f(1.0, d3, r2)) for f in (c1, c2, c3, c4))
            lo, hi = {1: (0.0, C1), 2: (C1, C2), 3: (C2, C3 if d3 > 1 else C4), 4: (C3, 3 * C3),
                      5: (C4, 3 * C4)}[domain]
            if not (np.isfinite(lo) and np.isfinite(hi) and hi > 1.02 * lo):
                continue
            out.append(Design(d3=d3, d4=lo + rng.uniform(0.05, 0.95) * (hi - lo), r2=r2))
            made += 1
    for d3, r2 in ((2.0, 1.0), (0.5, 0.4), (3.0, 0.3), (1.2, 2.0)):
        out.append(Design(d3=d3, d4=float(c1(1.0, d3, r2)) * 1.001, r2=r2))
    for d3, r2 in ((0.5, 0.4), (0.7, 0.5), (0.3, 1.5)):
        out.append(Design(d3=d3, d4=float(c4(1.0, d3, r2)) * 0.999, r2=r2))
    return out


def _chains(n: int, seed: int) -> list[MDHChain]:
    """n seeded random generic chains (module docstring)."""
    rng = np.random.default_rng(seed)
    out: list[MDHChain] = []
    while len(out) < n:
        alpha2, alpha3 = rng.uniform(-np.pi, np.pi, 2)
        d2, d3, d4 = rng.uniform(0.2, 2.0, 3)
        r2, r3, r4 = rng.uniform(-1.0, 1.0, 3)
        if abs(np.sin(alpha2)) >= 0.05:
            out.append(MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4]))
    return out


class _Profile:
    """cProfile of the timed oracle loop, written to ``path`` (None: no profile); read it with
    ``python -m pstats FILE`` (sort cumulative)."""

    def __init__(self, path: str | None):
        self.path = path
        self.profile = cProfile.Profile() if path else None

    def __enter__(self) -> "_Profile":
        if self.profile is not None:
            self.profile.enable()
        return self

    def __exit__(self, *exc) -> None:
        if self.profile is not None:
            self.profile.disable()
            self.profile.dump_stats(self.path)


def _dump(path: str | None, results: list) -> None:
    """The oracle results' JSON objects (``as_dict``), one line each, to ``path`` (None: nothing)."""
    if path:
        Path(path).write_text("".join(json.dumps(r.as_dict(), sort_keys=True) + "\n" for r in results))


def bench_chains(n: int, seed: int, profile: str | None = None, dump: str | None = None) -> int:
    """The --chains benchmark (module docstring); the exit status."""
    chains = _chains(n, seed)
    cuspidality_oracle(_chains(1, seed + 1)[0])  # warm-up: imports, cached IPOPT problems
    times, verdicts, wrong, open_ = [], {}, 0, []
    results = []
    t_all, cpu0 = time.perf_counter(), time.process_time()
    with _Profile(profile):
        for c in chains:
            t0 = time.perf_counter()
            results.append(cuspidality_oracle(c, seed=0))
            times.append(time.perf_counter() - t0)
    total, cpu = time.perf_counter() - t_all, time.process_time() - cpu0
    _dump(dump, results)
    for i, (c, r) in enumerate(zip(chains, results)):
        verdicts[r.verdict] = verdicts.get(r.verdict, 0) + 1
        expected = "cuspidal" if analyse_chain(c).cuspidal else "noncuspidal"
        if r.verdict == "inconclusive":
            open_.append(i)
            print(f"INCONCLUSIVE chain {i}: {r.evidence.get('reason')}")
        elif r.verdict != expected:
            wrong += 1
            print(f"DISAGREEMENT chain {i}: oracle {r.verdict}, numeric {expected}: {c}")
    print(f"chains: {n} (seed {seed}), verdicts: {verdicts}")
    print(f"chain oracle throughput: {n / total:.2f} chains/s ({total:.2f} s; per chain median "
          f"{1e3 * statistics.median(times):.0f} ms, max {1e3 * max(times):.0f} ms; target >= 2)")
    print(f"chain oracle CPU time (user+sys of this process): {cpu:.2f} s, {n / cpu:.2f} chains/s of CPU")
    print(f"numeric vs oracle: {n - wrong - len(open_)} agree, {len(open_)} inconclusive, {wrong} opposite")
    return 1 if wrong else 0


def bench_chains_cli(n: int, seed: int) -> int:
    """``cuspidal oracle --chains-csv F --json`` on the same n chains, end to end (start-up included)."""
    chains = _chains(n, seed)
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "chains.csv"
        rows = [(c.alpha[1], c.d[1], c.r[1], c.alpha[2], c.d[2], c.r[2], c.point[0], c.point[2]) for c in chains]
        csv.write_text("alpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + "".join(",".join(repr(float(v)) for v in r) + "\n"
                                                                       for r in rows))
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "cuspidal.cli", "oracle", "--chains-csv", str(csv), "--json"],
                              capture_output=True, check=False)
        wall = time.perf_counter() - t0
    records = [json.loads(line) for line in proc.stdout.splitlines()]
    if proc.returncode != 0 or len(records) != n:
        print(f"command failed (status {proc.returncode}, {len(records)} of {n} lines): "
              f"{proc.stderr.decode(errors='replace')[-500:]}")
        return 1
    wrong = sum(r["verdict"] != ("cuspidal" if analyse_chain(c).cuspidal else "noncuspidal")
                for c, r in zip(chains, records) if r["verdict"] != "inconclusive")
    open_ = sum(r["verdict"] == "inconclusive" for r in records)
    print(f"cuspidal oracle --chains-csv, {n} chains (seed {seed}), end to end: {n / wall:.2f} chains/s "
          f"({wall:.2f} s wall; target >= 2)")
    print(f"numeric vs oracle: {n - wrong - open_} agree, {open_} inconclusive, {wrong} opposite")
    return 1 if wrong else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=None, help="designs per domain (default 40), or chains (default 100)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--chains", action="store_true", help="the chain oracle on random generic chains")
    ap.add_argument("--cli", action="store_true", help="with --chains: time the command `cuspidal oracle --chains-csv`")
    ap.add_argument("--profile", metavar="FILE", help="write a cProfile of the oracle throughput loop to FILE")
    ap.add_argument("--dump", metavar="FILE", help="write the oracle's JSON objects to FILE, one line each")
    args = ap.parse_args(argv)
    if args.cli and not args.chains:
        ap.error("--cli goes with --chains")
    if args.chains and args.cli:
        return bench_chains_cli(100 if args.n is None else args.n, args.seed)
    if args.chains:
        return bench_chains(100 if args.n is None else args.n, args.seed, args.profile, args.dump)
    args.n = 40 if args.n is None else args.n
    designs = _designs(args.n, args.seed)
    cusp_designs = [d for d in designs if condition7(1.0, d.d3, d.d4, d.r2)]
    bad = 0

    # warm-up: import OMPL/CasADi, build the cached IPOPT problems of the common sizes
    warm = Design(d3=2.0, d4=1.5, r2=1.0)
    cuspidality_oracle(warm)

    # 1. witness search + certification (cusps and aspects precomputed: they belong to the design)
    witness_times, paths = [], []
    budget = OracleBudget(optimize=False)
    for d in cusp_designs:
        cusps, aspects = find_cusps(d, samples=512), label_aspects(d)
        t0 = time.perf_counter()
        w = find_witness(d, cusps, aspects, seed=0, budget=budget)
        cert = None if w is None else certify_path(d, w.path, point=w.point, max_step=0.1)
        witness_times.append(time.perf_counter() - t0)
        if cert is None or not cert.certified:
            bad += 1
            print(f"NO CERTIFIED WITNESS for {d}")
        else:
            paths.append((d, w.path))

    # 2. CasADi optimisation of the witness paths
    solve, wall, failed = [], [], 0
    for d, p in paths:
        t0 = time.perf_counter()
        o = optimize_path(d, p, objective="length")
        wall.append(time.perf_counter() - t0)
        solve.append(o.solve_time)
        failed += not o.success

    # 3. oracle throughput over the whole set
    verdicts, results = {}, []
    t0, cpu0 = time.perf_counter(), time.process_time()
    with _Profile(args.profile):
        for d in designs:
            results.append(cuspidality_oracle(d, seed=0))
            verdicts[d] = results[-1].verdict
    total, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    _dump(args.dump, results)
    for d, v in verdicts.items():
        expected = "cuspidal" if condition7(1.0, d.d3, d.d4, d.r2) else "noncuspidal"
        if v != expected:
            bad += 1
            dom = int(analytic_domain(1.0, d.d3, d.d4, d.r2)[0][()])
            print(f"DISAGREEMENT domain {dom}: {d} -> {v}, expected {expected}")

    ms = (lambda xs: 1e3 * statistics.median(xs))  # noqa: E731
    print(f"designs: {len(designs)} ({args.n} per domain + 7 hard), cuspidal: {len(cusp_designs)}")
    print(f"witness search + certification: median {ms(witness_times):.2f} ms, max "
          f"{1e3 * max(witness_times):.1f} ms (target < 50 ms)")
    print(f"CasADi optimisation: median IPOPT solve {ms(solve):.2f} ms, median with build/conversion "
          f"{ms(wall):.2f} ms, max {1e3 * max(wall):.1f} ms, {failed} failed (target < 200 ms)")
    print(f"oracle throughput: {len(designs) / total:.1f} designs/s ({total:.2f} s for {len(designs)}; "
          f"target >= 5)")
    print(f"oracle CPU time (user+sys of this process): {cpu:.2f} s, {len(designs) / cpu:.1f} designs/s of CPU")
    print(f"disagreements or missing witnesses: {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
