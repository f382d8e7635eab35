"""Benchmark of the atlas pipeline: wall time and designs/s of the Figure 7 reproduction (and the volume).

Each run calls :func:`atlas.run_atlas` in this process (the same call as
``cuspidal atlas``) into a fresh output directory (cold chunk cache): the local
dask cluster, the sweep, the summary, the figure(s), the npz and the rerun
recording. The sweep's own time and designs/s come from its summary.

    python benchmarks/bench_atlas.py                 # 400 x 400 section at r2 = 1 (acceptance: < 60 s)
    python benchmarks/bench_atlas.py --volume        # also the 64^3 volume (acceptance: < 5 min)
    python benchmarks/bench_atlas.py --repeat 3 --threads
    python benchmarks/bench_atlas.py --topology      # with the topologies WT1..WT9 (acceptance: < 3 min)
    python benchmarks/bench_atlas.py --chains        # the chain atlas, alpha3 60..120 deg x d4, 200 x 200
    python benchmarks/bench_atlas.py --chains --n 201 --oracle 40   # with the alpha3 = 90 deg line and the oracle

The 1-minute load average is printed before each run, and the CPU time of this
process and its children (the local cluster's workers) with it: this machine
may be shared, and other processes' load slows the sweep.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

from atlas.mdh import CHAINS
from atlas.run import AtlasOptions, BackendOptions, OracleOptions, run_atlas
from atlas.spec import SweepSpec, orthogonal_grid, parse_axis


def section(n: int, topology: bool = False) -> SweepSpec:
    return orthogonal_grid(parse_axis("d3", f"0.05:4:{n}"), parse_axis("d4", f"0.05:5:{n}"), parse_axis("r2", "1"),
                           topology=topology)


def volume(m: int, topology: bool = False) -> SweepSpec:
    return orthogonal_grid(parse_axis("d3", f"0.05:4:{m}"), parse_axis("d4", f"0.05:5:{m}"),
                           parse_axis("r2", f"0.1:3:{m}"), topology=topology)


def chain_section(n: int) -> SweepSpec:
    """alpha3 from 60 to 120 deg (n values) against d4 in [0.05, 5] (n values), around the default base chain."""
    return SweepSpec(family=CHAINS, axes=(parse_axis("alpha3", f"60:120:{n}", family=CHAINS, degrees=True),
                                          parse_axis("d4", f"0.05:5:{n}", family=CHAINS)))


def options(threads: bool, scheduler: str | None, oracle: int = 0) -> AtlasOptions:
    """The run options of a benchmark run (a local cluster of processes unless ``threads``; no recording is
    timed apart: the run writes every output, as the command does)."""
    return AtlasOptions(backend=BackendOptions(scheduler=scheduler, processes=not threads),
                        oracle=OracleOptions(sample=oracle))


def run_chains(name: str, spec: SweepSpec, threads: bool, scheduler: str | None, oracle: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-atlas-chains-") as tmp:
        load = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), _cpu()
        s = run_atlas(spec, tmp, options(threads, scheduler, oracle)).summary
        wall, cpu = time.perf_counter() - t0, _cpu() - c0
    sw, c, o = s["sweep"], s["counts"], s["orthogonal"]
    row = {"name": name, "chains": c["chains"], "wall_s": round(wall, 2), "sweep_s": sw["seconds"],
           "chains_per_s_wall": round(c["chains"] / wall), "chains_per_s_sweep": sw["chains_per_second"],
           "backend": sw["backend"], "cuspidal": c["cuspidal"], "generic": c["generic"],
           "seed_family": o["designs"], "seed_family_all_agree": o["all_agree"], "load_before": round(load, 2),
           "cpu_s": round(cpu, 2)}
    if "oracle" in s:
        row.update(oracle_chains=s["oracle"]["chains"], oracle_agree=s["oracle"]["agree"],
                   oracle_disagree=s["oracle"]["disagree"], oracle_inconclusive=s["oracle"]["inconclusive"])
    print(f"{name}: {row['chains']} chains in {row['wall_s']:.2f} s wall ({row['chains_per_s_wall']} chains/s), "
          f"sweep {row['sweep_s']:.2f} s ({row['chains_per_s_sweep']:.0f} chains/s) on {row['backend']}; "
          f"{row['cuspidal']} cuspidal, {row['generic']} generic; seed family {row['seed_family']} chains"
          + (f" (all counts agree: {row['seed_family_all_agree']})" if row["seed_family"] else "")
          + (f"; oracle {row['oracle_agree']}/{row['oracle_chains']} agree" if "oracle" in s else "")
          + f"; CPU {row['cpu_s']:.2f} s; load before {row['load_before']}", flush=True)
    return row


def _cpu() -> float:
    """CPU seconds (user + system) of this process and of its finished children."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def run(name: str, spec: SweepSpec, threads: bool, scheduler: str | None) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-atlas-") as tmp:
        load = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), _cpu()
        s = run_atlas(spec, tmp, options(threads, scheduler)).summary
        wall, cpu = time.perf_counter() - t0, _cpu() - c0
    sw = s["sweep"]
    a = s["agreement"]
    row = {"name": name, "designs": s["designs"], "wall_s": round(wall, 2), "sweep_s": sw["seconds"],
           "designs_per_s_wall": round(s["designs"] / wall), "designs_per_s_sweep": sw["designs_per_second"],
           "backend": sw["backend"], "agree": a["agree"], "far_agree": a["far_agree"], "far": a["far_from_surfaces"],
           "load_before": round(load, 2), "cpu_s": round(cpu, 2)}
    if "topology" in s:
        t = s["topology"]
        row.update(topology_agree=t["agree"], topology_compared=t["compared"], topology_disagree=t["disagree"])
    print(f"{name}: {row['designs']} designs in {row['wall_s']:.2f} s wall ({row['designs_per_s_wall']} designs/s), "
          f"sweep {row['sweep_s']:.2f} s ({row['designs_per_s_sweep']:.0f} designs/s) on {row['backend']}; "
          f"agree {row['agree']}/{row['designs']}, far from surfaces {row['far_agree']}/{row['far']}; "
          f"CPU {row['cpu_s']:.2f} s (this process and its workers); load before {row['load_before']}"
          + (f"; topology agree {row['topology_agree']}/{row['topology_compared']}" if "topology" in s else ""),
          flush=True)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=None,
                    help="grid points per axis of the section (default 400; with --chains 200)")
    ap.add_argument("--m", type=int, default=64, help="grid points per axis of the volume (default 64)")
    ap.add_argument("--volume", action="store_true", help="also time the m^3 volume")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each (default 1)")
    ap.add_argument("--threads", action="store_true", help="a local cluster of threads instead of processes")
    ap.add_argument("--scheduler", default=None, help="a dask scheduler address, or 'in-process'")
    ap.add_argument("--topology", action="store_true", help="sweep with the workspace topologies WT1..WT9")
    ap.add_argument("--chains", action="store_true",
                    help="time the chain atlas instead (alpha3 60..120 deg x d4, n x n; default n 200)")
    ap.add_argument("--oracle", type=int, default=0, help="with --chains: chains sampled for the oracle")
    ap.add_argument("--json", action="store_true", help="print all rows as one JSON list at the end")
    a = ap.parse_args()
    if a.chains:
        n = a.n or 200
        rows = [run_chains(f"chains {n}x{n}", chain_section(n), a.threads, a.scheduler, a.oracle)
                for _ in range(a.repeat)]
        if a.json:
            print(json.dumps(rows))
        return 0
    n = a.n or 400
    rows = [run(f"figure7 {n}x{n}", section(n, a.topology), a.threads, a.scheduler) for _ in range(a.repeat)]
    if a.volume:
        rows += [run(f"volume {a.m}^3", volume(a.m, a.topology), a.threads, a.scheduler) for _ in range(a.repeat)]
    if a.json:
        print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
