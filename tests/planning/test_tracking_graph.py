"""The anchor's IK graph (method='graph'): its edges against a literal transcription of
generate_path_graph.m, its published verdicts, and a case where it answers otherwise than the proof."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Design
from kinematics.angles import wrap_angle
from planning.task_paths import line_path
from planning.track_graph import graph_edges
from planning.tracking import TrackOptions, track_path

from ._tracking_truth import true_branches

FIG2A = Design(d2=1, d3=2, d4=1.5, r2=1)


def _matlab_edges(Q, det, thresh, reach, det_sign):
    """generate_path_graph.m, loop for loop (node id 4 k + x here instead of its (k + 1) W + x)."""
    N = Q.shape[0]
    out = set()
    for i in range(N - 1):
        for j in range(i + 1, min(i + reach, N - 1) + 1):
            for x in range(4):
                for y in range(4):
                    if det_sign and det[i, x] * det[j, y] < 0:
                        continue
                    w = float(np.linalg.norm(wrap_angle(Q[i, x] - Q[j, y])) ** 2 / (j - i))
                    if w < thresh:  # NaN rows compare False, as in MATLAB
                        out.add((4 * i + x, 4 * j + y, round(w, 12)))
    return out


@pytest.mark.parametrize("reach, det_sign", [(1, False), (3, False), (2, True)])
def test_edges_are_the_published_loops(reach, det_sign):
    rng = np.random.default_rng(1)
    Q = rng.uniform(-np.pi, np.pi, size=(12, 4, 3)) * 0.3
    Q[rng.uniform(size=(12, 4)) < 0.2] = np.nan
    det = rng.normal(size=(12, 4))
    t, h, w = graph_edges(Q, det, 0.5, reach, det_sign)
    mine = {(int(a), int(b), round(float(c), 12)) for a, b, c in zip(t, h, w)}
    assert mine == _matlab_edges(Q, det, 0.5, reach, det_sign)


@pytest.mark.parametrize("thr", [1.0, 0.4 * np.sqrt(3)])
@pytest.mark.parametrize("ends, feasible", [(((2, 0, 0), (1, 0, 0)), 2), (((1, 0, 0), (4, 0, 0)), 0)])
def test_anchor_verdicts_at_its_samples(ends, feasible, thr):
    """find_feasible_moveL_graph.m (N = 100): '2 feasible', '0 feasible'."""
    r = track_path(FIG2A, line_path(*ends), TrackOptions(samples=100, method="graph", graph_threshold=thr))
    assert sum(b.feasible for b in r.starts) == feasible
    assert not any(b.certified for b in r.starts)


def test_graph_joins_across_the_singular_set():
    """A seeded random line of the comparison (benchmarks/bench_tracking.py --compare): the graph calls a
    branch feasible whose path changes the sign of det J; the dense closed-form IK and the certified
    tracker both stop that branch at s = 0.7044."""
    path = line_path((2.1246907408243088, 1.2191609789500495, 3.2467393631324812),
                     (1.4076699834965603, -0.9523802948411311, -1.1838227102926169))
    truth = true_branches(FIG2A, path)
    c = track_path(FIG2A, path, TrackOptions(samples=100))
    g = track_path(FIG2A, path, TrackOptions(samples=100, method="graph"))
    wrong = [i for i, (b, (dead, _)) in enumerate(zip(g.starts, truth)) if b.feasible and dead is not None]
    assert wrong
    for i in wrong:
        b = g.starts[i]
        assert np.any(np.sign(b.det[1:]) != np.sign(b.det[:-1]))
        assert not c.starts[i].feasible and abs(c.starts[i].s_fail - truth[i][0]) <= 1e-3
