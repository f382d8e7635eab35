"""Task-path tracking: speed of the certified verdict, and how often the anchor's graph answers otherwise.

    python benchmarks/bench_tracking.py [--samples 1000] [--repeat 5]
    python benchmarks/bench_tracking.py --compare [--n 20] [--seed 0] [--samples 100 1000] [--json FILE]

Speed (default): the seed's Fig. 2a design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1) and the anchor's two lines
(2,0,0)->(1,0,0) and (1,0,0)->(4,0,0); the best of ``--repeat`` runs of

* ``track_path(method="certified")``: the whole verdict for every start (IK at the coarse samples, proof,
  refinement, folds; planning.track_grid);
* ``track_path(method="graph")``: the baseline with the batched IK of every sample (a strong baseline);
* the graph as published: the same graph with the IK solved sample by sample, as ``generate_Q_path.m``
  does (its time = the batched graph's time - the batched IK + the per-sample IK loop, both measured).

Each is reported as wall time and as process CPU time (``time.process_time``): on a loaded machine the
CPU time is the one that measures the code. Targets: certified <= 100 ms, >= 10x faster than the graph.
Also printed: the ratios graph / certified (CPU), the IK at the certified method's coarse samples (its
floor: planning.track_grid.COARSE of them), and a fold-free line (every start follows it) for comparison.

Compare (``--compare``): per start, the graph's verdict against the certified one on the anchor's
paths and on seeded random lines and arcs (ends = FK of uniform random joint angles, so reachable; an
arc: random centre near the start, random axis, angle in [pi/2, 2 pi]) for a cuspidal set (Fig. 2a,
random designs of domains 2, 3, 4), a noncuspidal set (domains 1 and 5) and the generic chain of the
anchor's own POE kinematics (catalogue 'elias-wen-cuspidal-3r') and seeded random generic chains. Classes:

* agree: both infeasible, or both feasible with the same end solution;
* false_feasible: the graph reaches s = 1 where the certified branch fails (an edge across det J = 0
  or a jump to another branch), split by whether the graph path changes the sign of det J;
* wrong_end: both feasible, different end solutions (a jump between branches);
* missed: the certified branch reaches s = 1, the graph does not (a missed feasible branch);
* sign_edges: graph paths (feasible or not) with an edge between solutions of opposite det J sign.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from kinematics import Design, forward_kinematics  # noqa: E402
from kinematics.angles import wrap_angle  # noqa: E402
from kinematics.chains import CATALOGUE, MDHChain  # noqa: E402
from planning.model import as_model  # noqa: E402
from planning.task_paths import UnreachablePathError, arc_path, line_path  # noqa: E402
from planning.tracking import TrackOptions, track_path  # noqa: E402

FIG2A = Design(d2=1, d3=2, d4=1.5, r2=1)
ANCHOR_LINES = [((2.0, 0.0, 0.0), (1.0, 0.0, 0.0)), ((1.0, 0.0, 0.0), (4.0, 0.0, 0.0))]
#: A line on which every start of Fig. 2a follows the path (no fold): the certified method's cost without folds.
FOLD_FREE_LINE = ((2.5, 0.5, 0.5), (2.0, 1.0, 0.8))


def _best(fn, repeat: int) -> tuple[float, float]:
    wall, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return min(wall), min(cpu)


def speed(samples: int, repeat: int) -> dict:
    from planning.track_grid import coarse_samples

    model = as_model(FIG2A)
    rows = []
    for a, b in ANCHOR_LINES + [FOLD_FREE_LINE]:
        path = line_path(a, b)
        s = np.linspace(0, 1, samples)
        P = path.point(s)
        cert = _best(lambda: track_path(FIG2A, path, TrackOptions(samples=samples)), repeat)
        graph = _best(lambda: track_path(FIG2A, path, TrackOptions(samples=samples, method="graph")), repeat)
        ik_batch = _best(lambda: model.inverse(P), repeat)
        ik_loop = _best(lambda: [model.inverse(P[i]) for i in range(samples)], max(1, repeat // 2))
        Pc = path.point(coarse_samples(s, path.breaks))
        ik_coarse = _best(lambda: model.inverse(Pc), repeat)
        published = tuple(g - ib + il for g, ib, il in zip(graph, ik_batch, ik_loop))
        r = track_path(FIG2A, path, TrackOptions(samples=samples))
        rows.append({"path": [list(a), list(b)], "samples": samples,
                     "feasible": [st.feasible for st in r.starts],
                     "certified_ms": [1e3 * x for x in cert], "graph_ms": [1e3 * x for x in graph],
                     "graph_published_ms": [1e3 * x for x in published],
                     "ik_batch_ms": [1e3 * x for x in ik_batch], "ik_loop_ms": [1e3 * x for x in ik_loop],
                     "ik_coarse_ms": [1e3 * x for x in ik_coarse], "coarse_samples": int(Pc.shape[0]),
                     "graph_over_certified_cpu": graph[1] / cert[1],
                     "published_over_certified_cpu": published[1] / cert[1]})
    return {"load_average": os.getloadavg(), "rows": rows}


def _random_lines_arcs(system, rng: np.random.Generator, n: int) -> list:
    model = as_model(system)
    out = []
    while len(out) < 2 * n:
        q = rng.uniform(-np.pi, np.pi, size=(2, 3))
        pa, pb = model.forward(q)
        if len(out) % 2 == 0:
            out.append(line_path(pa, pb))
        else:
            axis = rng.normal(size=3)
            centre = pa + rng.normal(size=3) * 0.3 * model.reach
            try:
                out.append(arc_path(centre, pa, axis, rng.uniform(np.pi / 2, 2 * np.pi)))
            except ValueError:
                continue
    return out


def _sign_change(b) -> bool:
    d = np.sign(b.det)
    return bool(np.any(d[1:] != d[:-1]))


def classify(cert, graph) -> list[str]:
    """One class per start (module docstring)."""
    out = []
    for c, g in zip(cert.starts, graph.starts):
        if c.feasible and g.feasible:
            same = np.linalg.norm(wrap_angle(c.end_q - g.end_q)) < 1e-6
            out.append("agree" if same else "wrong_end")
        elif g.feasible:
            out.append("false_feasible_sign" if _sign_change(g) else "false_feasible_jump")
        elif c.feasible:
            out.append("missed")
        else:
            out.append("agree")
    return out


def _systems(rng: np.random.Generator) -> dict:
    from tests._designs import random_design  # the tests' seeded designs per domain (hypothesis only there)

    chains = [CATALOGUE["elias-wen-cuspidal-3r"].chain]
    while len(chains) < 3:  # seeded random generic chains (the --chains benchmark's distribution)
        a2, a3 = rng.uniform(-np.pi, np.pi, 2)
        if abs(np.sin(a2)) < 0.05:
            continue
        d2, d3, d4 = rng.uniform(0.2, 2, 3)
        r2, r3, r4 = rng.uniform(-1, 1, 3)
        chains.append(MDHChain(alpha=[0.0, a2, a3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4]))
    return {"cuspidal": [FIG2A] + [random_design(rng, k) for k in (2, 3, 4)],
            "noncuspidal": [random_design(rng, k) for k in (1, 5)], "chain": chains}


def compare(n: int, seed: int, samples_list: list[int]) -> dict:
    rng = np.random.default_rng(seed)
    groups = {"anchor": [(FIG2A, line_path(a, b)) for a, b in ANCHOR_LINES]}
    for name, systems in _systems(rng).items():
        groups[name] = [(sy, p) for sy in systems for p in _random_lines_arcs(sy, rng, n)]
    report = {}
    for samples in samples_list:
        for gname, cases in groups.items():
            for thr, row in _compare_group(cases, samples, (1.0, 0.4 * np.sqrt(3))).items():
                report[f"{gname}/N={samples}/thr={thr:.2f}"] = row
    return report


def _compare_group(cases, samples: int, thresholds) -> dict:
    rows = {thr: {"paths": 0, "starts": 0, "counts": {}, "cpu_certified_s": 0.0, "cpu_graph_s": 0.0,
                  "examples": []} for thr in thresholds}
    for system, path in cases:
        try:
            t = time.process_time()
            c = track_path(system, path, TrackOptions(samples=samples))
            t_cert = time.process_time() - t
        except UnreachablePathError:
            continue
        for thr, row in rows.items():
            t = time.process_time()
            g = track_path(system, path, TrackOptions(samples=samples, method="graph", graph_threshold=thr))
            row["cpu_graph_s"] += time.process_time() - t
            row["cpu_certified_s"] += t_cert
            row["paths"] += 1
            row["starts"] += len(c.starts)
            counts = row["counts"]
            for i, k in enumerate(classify(c, g)):
                counts[k] = counts.get(k, 0) + 1
                if k != "agree" and len(row["examples"]) < 4:
                    row["examples"].append({"system": str(system)[:120], "path": path.describe() | {"points": None},
                                            "start": i, "class": k, "certified_s_fail": c.starts[i].s_fail,
                                            "certified_reason": c.starts[i].reason,
                                            "graph_s_fail": g.starts[i].s_fail})
            counts["sign_edges"] = counts.get("sign_edges", 0) + sum(_sign_change(b) for b in g.starts)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--compare", action="store_true")
    ap.add_argument("--samples", type=int, nargs="+", default=None)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    if args.compare:
        out = compare(args.n, args.seed, args.samples or [100, 1000])
        for k, v in out.items():
            print(f"{k:32s} paths {v['paths']:3d} starts {v['starts']:4d} {v['counts']} "
                  f"cpu certified {v['cpu_certified_s']:.2f} s graph {v['cpu_graph_s']:.2f} s")
    else:
        out = speed((args.samples or [1000])[0], args.repeat)
        for r in out["rows"]:
            print(f"{r['path']} N={r['samples']} feasible={r['feasible']}")
            for k in ("certified_ms", "graph_ms", "graph_published_ms", "ik_batch_ms", "ik_loop_ms", "ik_coarse_ms"):
                print(f"  {k:20s} wall {r[k][0]:8.1f} ms   cpu {r[k][1]:8.1f} ms")
            print(f"  graph / certified (cpu) {r['graph_over_certified_cpu']:.2f}x, published graph / certified "
                  f"{r['published_over_certified_cpu']:.1f}x (target 10x); IK at {r['coarse_samples']} coarse samples")
        print(f"load average {out['load_average']}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1, default=float)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
