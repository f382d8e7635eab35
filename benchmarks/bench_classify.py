"""Classification throughput, designs per second: the library, and the command a user runs.

    python benchmarks/bench_classify.py [--n 200000] [--repeat 5] [--seed 0]   # classify_batch
    python benchmarks/bench_classify.py --cli [--n 20000] [--repeat 3]         # cuspidal classify --csv
    python benchmarks/bench_classify.py --cli --topology [--n 5000]            # ... --csv --json --topology

Designs are drawn over the sweep ranges (d3 in (0.05, 5), d4 in (0.05, 6),
r2 in [0, 3], random d2, all in units of d2).

Library mode times ``classify_batch`` (domains only) and checks the agreement
between the numeric and analytic domains on every design off a 1e-6 relative band
around the surfaces: speed may not cost agreement.

``--cli`` writes the designs to a CSV and times the command itself as a
subprocess, ``cuspidal classify --csv FILE --json > /dev/null`` (interpreter start,
imports, reading, classification, JSON), and reports it beside the library
function that the command calls for its records, ``classify_records`` (with cusp
points), and the command's fixed start-up cost (the same command on one design).
With ``--topology`` the command is ``cuspidal classify --csv FILE --json --topology``
(target: at least 500 designs/s) and the library line times
``classify_records`` plus ``topology_records``; the untimed check also requires a
numeric topology field in every record.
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

from kinematics.classification import classify_batch, classify_records
from kinematics.cusps import DEFAULT_SAMPLES
from kinematics.surfaces import surfaces
from kinematics.topology import topology_records


def random_designs(n: int, seed: int) -> tuple[np.ndarray, ...]:
    """(d2, d3, d4, r2), each shape (n,), seeded."""
    rng = np.random.default_rng(seed)
    d2 = rng.uniform(0.2, 5.0, n)
    return d2, rng.uniform(0.05, 5, n) * d2, rng.uniform(0.05, 6, n) * d2, rng.uniform(0, 3, n) * d2


def library(args: argparse.Namespace) -> int:
    n = args.n
    d2, d3, d4, r2 = random_designs(n, args.seed)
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


def _command(csv: Path, topology: bool) -> list[str]:
    return [sys.executable, "-m", "cuspidal.cli", "classify", "--csv", str(csv), "--json"] + (
        ["--topology"] if topology else [])


def _check_command(csv: Path, expected_lines: int, topology: bool) -> None:
    """One untimed run: status 0 and one JSON object with a numeric verdict (and topology) per design."""
    proc = subprocess.run(_command(csv, topology), capture_output=True, check=False)
    lines = proc.stdout.splitlines()
    if proc.returncode != 0 or len(lines) != expected_lines:
        sys.stderr.write(proc.stderr.decode(errors="replace"))
        raise SystemExit(f"command failed (status {proc.returncode}, {len(lines)} of {expected_lines} lines)")
    records = [json.loads(line) for line in lines]
    bad = [i for i, r in enumerate(records) if "numeric" not in r or (topology and "topology" not in r["numeric"])]
    if bad:
        raise SystemExit(f"{len(bad)} rows without a classification, the first: row {bad[0] + 1}")


def _time_command(csv: Path, topology: bool) -> tuple[float, float]:
    """(wall, CPU) seconds of ``cuspidal classify --csv csv --json [--topology] > /dev/null``.

    The CPU time (user + system, all threads) says less about other processes' load than the wall time.
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(_command(csv, topology), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"command failed (status {proc.returncode}): {proc.stderr.decode(errors='replace')}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def command(args: argparse.Namespace) -> int:
    def records(*lengths):
        out = classify_records(*lengths)
        return out + topology_records(*lengths) if args.topology else out

    n = args.n
    d2, d3, d4, r2 = random_designs(n, args.seed)
    with tempfile.TemporaryDirectory(prefix="bench-classify-") as tmp:
        csv = Path(tmp) / "designs.csv"
        one = Path(tmp) / "one.csv"
        with csv.open("w") as f:
            f.write("d2,d3,d4,r2\n")
            f.writelines(f"{a!r},{b!r},{c!r},{d!r}\n" for a, b, c, d in zip(*(x.tolist() for x in (d2, d3, d4, r2))))
        one.write_text("d2,d3,d4,r2\n1,2,1.5,1\n")
        print(f"cpus: {os.cpu_count()}  designs: {n}  load average before: {os.getloadavg()[0]:.2f}")
        _check_command(csv, n, args.topology)
        start = statistics.median(_time_command(one, args.topology)[0] for _ in range(args.repeat))
        runs = [_time_command(csv, args.topology) for _ in range(args.repeat)]
    wall = statistics.median(w for w, _ in runs)
    cpu = statistics.median(c for _, c in runs)
    flag = " --topology" if args.topology else ""
    print(f"command  cuspidal classify --csv FILE --json{flag} > /dev/null: median {wall:.3f} s  ->  "
          f"{n / wall:,.0f} designs/s end to end (runs: {', '.join(f'{w:.2f}' for w, _ in runs)} s; "
          f"{cpu:.2f} CPU-s; start-up, one design: {start:.2f} s)")
    records(d2[:100], d3[:100], d4[:100], r2[:100])  # warm-up
    times, cpus = [], []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = records(d2, d3, d4, r2)
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    t = statistics.median(times)
    bad = sum("error" in r for r in out)
    what = "classify_records + topology_records" if args.topology else "classify_records"
    print(f"library  {what} (records with cusp points, no JSON): median {t:.3f} s  ->  "
          f"{n / t:,.0f} designs/s  ({statistics.median(cpus):.2f} CPU-s; {bad} error records)")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", action="store_true", help="time the command `cuspidal classify --csv` (and the "
                                                       "library function it calls)")
    ap.add_argument("--topology", action="store_true", help="with --cli: the command with --topology")
    ap.add_argument("--n", type=int, default=None,
                    help="designs per run (default 200,000; 20,000 with --cli; 5,000 with --cli --topology)")
    ap.add_argument("--repeat", type=int, default=None, help="timed runs, median reported (default 5; 3 with --cli)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--samples", type=int, default=DEFAULT_SAMPLES, help="samples per curve (library mode)")
    args = ap.parse_args(argv)
    if args.topology and not args.cli:
        ap.error("--topology goes with --cli")
    args.n = args.n or ((5_000 if args.topology else 20_000) if args.cli else 200_000)
    args.repeat = args.repeat or (3 if args.cli else 5)
    return command(args) if args.cli else library(args)


if __name__ == "__main__":
    raise SystemExit(main())
