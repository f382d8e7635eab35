"""Benchmark of the atlas pipeline: wall time and designs/s of the Figure 7 reproduction (and the volume).

Each run calls :func:`atlas.run_atlas` in this process (the same call as
``cuspidal atlas``) into a fresh output directory (cold chunk cache): the local
dask cluster, the sweep, the summary, the figure(s), the npz and the rerun
recording. The sweep's own time and designs/s come from its summary.

    python benchmarks/bench_atlas.py                 # 400 x 400 section at r2 = 1 (acceptance: < 60 s)
    python benchmarks/bench_atlas.py --volume        # also the 64^3 volume (acceptance: < 5 min)
    python benchmarks/bench_atlas.py --repeat 3 --threads
    python benchmarks/bench_atlas.py --topology      # with the topologies WT1..WT9 (acceptance: < 3 min)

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

from atlas import run_atlas
from atlas.spec import SweepSpec, parse_axis


def section(n: int, topology: bool = False) -> SweepSpec:
    return SweepSpec(d3=parse_axis("d3", f"0.05:4:{n}"), d4=parse_axis("d4", f"0.05:5:{n}"), r2=parse_axis("r2", "1"),
                     topology=topology)


def volume(m: int, topology: bool = False) -> SweepSpec:
    return SweepSpec(d3=parse_axis("d3", f"0.05:4:{m}"), d4=parse_axis("d4", f"0.05:5:{m}"),
                     r2=parse_axis("r2", f"0.1:3:{m}"), topology=topology)


def _cpu() -> float:
    """CPU seconds (user + system) of this process and of its finished children."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def run(name: str, spec: SweepSpec, threads: bool, scheduler: str | None) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-atlas-") as tmp:
        load = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), _cpu()
        s = run_atlas(spec, tmp, processes=not threads, scheduler=scheduler).summary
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
    ap.add_argument("--n", type=int, default=400, help="grid points per axis of the section (default 400)")
    ap.add_argument("--m", type=int, default=64, help="grid points per axis of the volume (default 64)")
    ap.add_argument("--volume", action="store_true", help="also time the m^3 volume")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each (default 1)")
    ap.add_argument("--threads", action="store_true", help="a local cluster of threads instead of processes")
    ap.add_argument("--scheduler", default=None, help="a dask scheduler address, or 'in-process'")
    ap.add_argument("--topology", action="store_true", help="sweep with the workspace topologies WT1..WT9")
    ap.add_argument("--json", action="store_true", help="print all rows as one JSON list at the end")
    a = ap.parse_args()
    rows = [run(f"figure7 {a.n}x{a.n}", section(a.n, a.topology), a.threads, a.scheduler) for _ in range(a.repeat)]
    if a.volume:
        rows += [run(f"volume {a.m}^3", volume(a.m, a.topology), a.threads, a.scheduler) for _ in range(a.repeat)]
    if a.json:
        print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
