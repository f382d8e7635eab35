"""The published baseline: the IK graph of Elias & Wen 2025 (rpiRobotics/cuspidal-path-planning).

Faithful to ``+graph_path_planning/generate_path_graph.m`` and ``+cuspidal_3R/path_norm.m``:

* every IK solution of every sample is a node (``generate_Q_path``);
* node (i, x) is joined to (j, y) for ``i < j <= i + reach`` when
  ``w = |wrapToPi(q_i,x - q_j,y)|^2 / (j - i) < thresh`` (``reach`` = 1 in the published code, whose
  comment says it was 5; ``thresh`` is compared with the *squared* joint distance, rad^2: the 3R example
  uses the default ``0.4 |ones(3)|`` = 0.69, the CRX example ``thresh = 1``), with weight w; optionally
  (``det_J_path``) not when det J has different signs at the two nodes;
* the answer is the shortest path (Dijkstra, MATLAB's ``shortestpath``) from the start nodes to the end
  nodes; here from each start node separately, so every start gets its own verdict.

Nothing proves that an edge lies on one continuous nonsingular branch: an edge may join two branches, or
cross det J = 0, when their solutions are closer than the threshold. :func:`graph_branches` returns the
same fields as the certified tracker (``certified`` always False).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from kinematics.angles import wrap_angle

__all__ = ["graph_branches", "graph_edges"]


def graph_edges(Q: np.ndarray, det: np.ndarray, threshold: float, reach: int,
                det_sign: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Edges (tail, head, weight) between node ids ``4 k + x`` of the IK solutions Q (N, 4, 3) (NaN: none)."""
    N = Q.shape[0]
    tails, heads, weights = [], [], []
    for r in range(1, reach + 1):
        if r >= N:
            break
        d = wrap_angle(Q[r:, None, :, :] - Q[:-r, :, None, :])  # (N - r, x, y, 3)
        w = np.sum(d * d, axis=-1) / r
        keep = np.isfinite(w) & (w < threshold)
        if det_sign:
            keep &= (det[:-r, :, None] * det[r:, None, :]) >= 0
        k, x, y = np.nonzero(keep)
        tails.append(4 * k + x)
        heads.append(4 * (k + r) + y)
        weights.append(w[k, x, y])
    if not tails:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    return np.concatenate(tails), np.concatenate(heads), np.concatenate(weights)


def _node_path(pred: np.ndarray, end: int) -> list[int]:
    out = [end]
    while pred[out[-1]] >= 0:
        out.append(int(pred[out[-1]]))
    return out[::-1]


def _one_start(model, path, s, Q, det, dist, pred, start_node, n_end, closed) -> dict:
    N = s.size
    end_nodes = 4 * (N - 1) + np.arange(n_end)
    costs = dist[end_nodes]
    q0 = Q[0, start_node]
    out = dict(q0=q0, certified=False, merges_with=None, min_det_bound=0.0, end_q=None, end_index=None,
               posture_changed=None, s_fail=None, p_fail=None, q_fail=None, joint_length=None, rms_speed=None)
    if np.any(np.isfinite(costs)):
        e = int(np.argmin(costs))
        nodes = _node_path(pred, int(end_nodes[e]))
        out.update(feasible=True, end_index=e, end_q=Q[-1, e], reason="graph: a shortest path reaches s = 1")
        if closed:
            starts = Q[0][np.all(np.isfinite(Q[0]), axis=-1)]
            j = int(np.argmin(np.linalg.norm(wrap_angle(starts - Q[-1, e]), axis=-1)))
            out["posture_changed"] = bool(j != start_node)
    else:
        reached = np.flatnonzero(np.isfinite(dist))
        far = int(reached.max())
        nodes = _node_path(pred, far)
        out.update(feasible=False, reason=f"graph: no path beyond sample {far // 4} of {N}")
    ks, xs = np.array(nodes) // 4, np.array(nodes) % 4
    q = np.unwrap(Q[ks, xs], axis=0)
    sk = s[ks]
    d = det[ks, xs]
    out.update(s=sk, q=q, det=d, min_det=float(np.min(np.abs(d))))
    if out["feasible"]:
        dq, ds = np.diff(q, axis=0), np.diff(sk)
        out["joint_length"] = float(np.sum(np.linalg.norm(dq, axis=1)))
        out["rms_speed"] = float(np.sqrt(np.sum(np.sum(dq * dq, axis=1) / ds))) / path.path.length
    else:
        out.update(s_fail=float(sk[-1]), q_fail=q[-1], p_fail=path.point(sk[-1:])[0])
    return out


def graph_branches(model, path, s: np.ndarray, options) -> tuple[list[dict], np.ndarray]:
    """The graph's verdict for every start (module docstring), in the tracker's fields; and the ends (k, 3)."""
    P = path.point(s)
    sol = model.inverse(P)
    Q = np.asarray(sol.q, dtype=float)
    det = np.where(np.all(np.isfinite(Q), axis=-1), model.det(np.nan_to_num(Q)), np.nan)
    tails, heads, weights = graph_edges(Q, det, float(options.graph_threshold), int(options.graph_reach),
                                        bool(options.graph_det_sign))
    n = 4 * s.size
    # a zero weight would vanish from the sparse matrix: the tiniest positive weight keeps the edge
    G = coo_matrix((np.maximum(weights, 1e-300), (tails, heads)), shape=(n, n)).tocsr()
    n0, n_end = int(sol.count[0]), int(sol.count[-1])
    dist, pred = dijkstra(G, directed=True, indices=np.arange(n0), return_predecessors=True)
    closed = path.path.closed
    starts = [_one_start(model, path, s, Q, det, dist[i], pred[i], i, n_end, closed) for i in range(n0)]
    return starts, Q[-1, :n_end]
