"""Generic-chain classification throughput: cusps, nodes, max IKS, aspects in a batch.

    python benchmarks/bench_chains.py [--n 2000] [--seed 0] [--check 100]
    python benchmarks/bench_chains.py --cli [--n 5000] [--repeat 3] [--check 100]   # the command a user runs

Seeded random chains in the issue's ``--chains-csv`` columns (alpha2, alpha3 uniform in
(-pi, pi) with |sin alpha2| >= 0.05, d2, d3, d4 in [0.2, 2], r2, r3, r4 in [-1, 1]).
Reported: chains/s of :func:`kinematics.chains.batch.analyse_mdh_columns` over the whole
set (one process; target >= 500), and the single-chain :func:`analyse_chain` rate. The
first ``--check`` chains are compared with :func:`analyse_chain` (cusp count, max IKS,
node count, aspect count): a disagreement is printed and makes the exit status 1.

``--cli`` writes the chains to a CSV and times the command itself as a subprocess,
``cuspidal classify --chains-csv FILE --json > /dev/null`` (interpreter start, imports,
reading, the batch counts with the cusp points, JSON; target >= 500 chains/s), beside its
start-up cost (the same command on one chain). One untimed run checks the output: status 0,
one record per row, and for the first ``--check`` rows the numeric block equal to the
single-chain record (``cuspidal classify --chain``'s :func:`kinematics.chains.records.chain_record`:
counts equal, cusp points within 1e-9 of the length scale); a disagreement is printed and makes
the exit status 1.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from kinematics.chains import MDHChain, analyse_chain
from kinematics.chains.batch import analyse_mdh_columns
from kinematics.chains.records import chain_record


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


#: Cusp points of the command and of the single-chain record agree to this times the length scale.
TOL_POINT = 1e-9
COLUMNS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")


def _command(csv: Path) -> list[str]:
    return [sys.executable, "-m", "cuspidal.cli", "classify", "--chains-csv", str(csv), "--json"]


def _time_command(csv: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of ``cuspidal classify --chains-csv csv --json > /dev/null``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(_command(csv), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"command failed (status {proc.returncode}): {proc.stderr.decode(errors='replace')}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _disagreement(record: dict, cols: dict[str, np.ndarray], i: int) -> str | None:
    """Why the command's record of row i differs from the single-chain record, or None."""
    chain = chain_of(cols, i)
    if "error" in record:
        return f"error row: {record['error']}"
    ref = chain_record({}, chain)["numeric"]
    got = record["numeric"]
    keys = [k for k in ref if k != "cusp_points"]
    if {k: got[k] for k in keys} != {k: ref[k] for k in keys}:
        return f"command {[got[k] for k in keys]} vs single {[ref[k] for k in keys]} ({', '.join(keys)})"
    a, b = np.array(got["cusp_points"]).reshape(-1, 2), np.array(ref["cusp_points"]).reshape(-1, 2)
    gap = np.abs(a[:, None] - b[None]).max(axis=-1).min(axis=1).max() if len(a) else 0.0
    if gap > TOL_POINT * chain.length_scale:
        return f"cusp points differ by {gap:.3g}"
    return None


def command(args: argparse.Namespace) -> int:
    n = args.n
    cols = random_columns(n, args.seed)
    with tempfile.TemporaryDirectory(prefix="bench-chains-") as tmp:
        csv, one = Path(tmp) / "chains.csv", Path(tmp) / "one.csv"
        with csv.open("w") as f:
            f.write(",".join(COLUMNS) + "\n")
            f.writelines(",".join(repr(float(cols[k][i])) for k in COLUMNS) + "\n" for i in range(n))
        one.write_text(",".join(COLUMNS) + "\n" + ",".join(repr(float(cols[k][0])) for k in COLUMNS) + "\n")
        print(f"cpus: {os.cpu_count()}  chains: {n}  load average before: {os.getloadavg()[0]:.2f}")
        proc = subprocess.run(_command(csv), capture_output=True, check=False)
        records = [json.loads(line) for line in proc.stdout.splitlines()]
        if proc.returncode != 0 or len(records) != n:
            sys.stderr.write(proc.stderr.decode(errors="replace"))
            raise SystemExit(f"command failed (status {proc.returncode}, {len(records)} of {n} lines)")
        start = statistics.median(_time_command(one)[0] for _ in range(args.repeat))
        runs = [_time_command(csv) for _ in range(args.repeat)]
    wall, cpu = statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs)
    errors = sum("error" in r for r in records)
    print(f"command  cuspidal classify --chains-csv FILE --json > /dev/null: median {wall:.3f} s  ->  "
          f"{n / wall:,.0f} chains/s end to end, target >= 500 (runs: {', '.join(f'{w:.2f}' for w, _ in runs)} s; "
          f"{cpu:.2f} CPU-s; start-up, one chain: {start:.2f} s); error rows {errors}")
    bad = 0
    for i in range(min(args.check, n)):
        why = _disagreement(records[i], cols, i)
        if why is not None:
            bad += 1
            print(f"  row {i}: {why}")
    print(f"rows checked against the single-chain record: {min(args.check, n)}, disagreements {bad}")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", action="store_true", help="time the command `cuspidal classify --chains-csv`")
    ap.add_argument("--n", type=int, default=None, help="chains (default 2,000; 5,000 with --cli)")
    ap.add_argument("--repeat", type=int, default=3, help="with --cli: timed runs, median reported")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check", type=int, default=100)
    args = ap.parse_args(argv)
    args.n = args.n or (5000 if args.cli else 2000)
    if args.cli:
        return command(args)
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
