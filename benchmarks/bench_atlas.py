"""Benchmark of ``cuspidal atlas``: wall time and designs/s of the Figure 7 reproduction (and the volume).

Each run is the real command in a fresh output directory (cold chunk cache),
timed from the outside (interpreter start, imports, the local dask cluster, the
sweep, the figure, the rerun recording); the sweep's own time and designs/s
come from the ``summary.json`` it writes.

    python benchmarks/bench_atlas.py                 # 400 x 400 section at r2 = 1 (acceptance: < 60 s)
    python benchmarks/bench_atlas.py --volume        # also the 64^3 volume (acceptance: < 5 min)
    python benchmarks/bench_atlas.py --repeat 3 --extra=--threads

The 1-minute load average is printed before each run: this machine may be
shared, and other processes' load slows the sweep.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FIGURE7 = ["--r2", "1", "--d3", "0.05:4:{n}", "--d4", "0.05:5:{n}"]
VOLUME = ["--d3", "0.05:4:{m}", "--d4", "0.05:5:{m}", "--r2", "0.1:3:{m}"]


def run(name: str, args: list[str], extra: list[str]) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-atlas-") as tmp:
        cmd = [sys.executable, "-m", "cuspidal.cli", "atlas", *args, "--out", tmp, "--no-progress", *extra]
        load = os.getloadavg()[0]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            sys.stderr.write(proc.stderr)
            raise SystemExit(f"{name}: command failed with status {proc.returncode}: {shlex.join(cmd)}")
        s = json.loads((Path(tmp) / "summary.json").read_text())
    sw = s["sweep"]
    a = s["agreement"]
    row = {"name": name, "designs": s["designs"], "wall_s": round(wall, 2), "sweep_s": sw["seconds"],
           "designs_per_s_wall": round(s["designs"] / wall), "designs_per_s_sweep": sw["designs_per_second"],
           "backend": sw["backend"], "agree": a["agree"], "far_agree": a["far_agree"], "far": a["far_from_surfaces"],
           "load_before": round(load, 2)}
    print(f"{name}: {row['designs']} designs in {row['wall_s']:.2f} s wall ({row['designs_per_s_wall']} designs/s), "
          f"sweep {row['sweep_s']:.2f} s ({row['designs_per_s_sweep']:.0f} designs/s) on {row['backend']}; "
          f"agree {row['agree']}/{row['designs']}, far from surfaces {row['far_agree']}/{row['far']}; "
          f"load before {row['load_before']}", flush=True)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=400, help="grid points per axis of the section (default 400)")
    ap.add_argument("--m", type=int, default=64, help="grid points per axis of the volume (default 64)")
    ap.add_argument("--volume", action="store_true", help="also time the m^3 volume")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each (default 1)")
    ap.add_argument("--extra", default="", help="extra arguments of cuspidal atlas, e.g. '--threads'")
    ap.add_argument("--json", action="store_true", help="print all rows as one JSON list at the end")
    a = ap.parse_args()
    extra = shlex.split(a.extra)
    rows = []
    for _ in range(a.repeat):
        rows.append(run(f"figure7 {a.n}x{a.n}", [x.format(n=a.n) for x in FIGURE7], extra))
    if a.volume:
        for _ in range(a.repeat):
            rows.append(run(f"volume {a.m}^3", [x.format(m=a.m) for x in VOLUME], extra))
    if a.json:
        print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
