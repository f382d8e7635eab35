"""The workspace topologies WT1..WT9 in an atlas sweep: per-chunk fields and their summary.

A sweep with ``SweepSpec.topology`` also gives every design

* ``numeric_topology``: from its cusps, nodes and singular lines alone
  (:func:`kinematics.topology.topology_batch`, numeric side; no surface is
  evaluated), 1..9, 0 where the counts match no row of the WT table;
* ``analytic_topology``: from the five-domain surfaces C1..C4 and the node
  transition surfaces WT2|WT3, WT3|WT4, WT5|WT6, WT8|WT9
  (:func:`kinematics.topology.analytic_topology`), 1..9, 0 on a surface
  (within ``kinematics.surfaces.TOL_ON_SURFACE``) and its name in
  ``topology_on_surface``;
* the relative distance along d4 to the nearest of the eight surfaces
  (:data:`TOPOLOGY_SURFACES`), ``|d4 - S| / S``, and which one;
* the number of nodes and of aspects (exact, :func:`kinematics.arrangement.count_aspects`).

The summary (:func:`summarize_topology`) compares the two labels on the designs
that are not on a surface: the agreement counts, and every disagreement located
(design, both labels, nearest surface and distance to it).
"""

from __future__ import annotations

import numpy as np

from kinematics.surfaces import surfaces
from kinematics.topology import NODE_SURFACES, TOPOLOGY_NAMES, topology_batch, topology_surfaces

from .surfaces import DOMAIN_SURFACES, FAR_FROM_SURFACE, nearest_relative_distance

__all__ = ["TOPOLOGY_SURFACES", "topology_chunk", "topology_surface_distance", "summarize_topology",
           "format_topology_summary", "MAX_LISTED"]

#: Disagreements listed one by one in the summary (all are counted).
MAX_LISTED = 200

#: The surfaces that separate topologies: C1..C4 and the node transitions (``nearest_topology_surface`` - 1).
TOPOLOGY_SURFACES = DOMAIN_SURFACES + NODE_SURFACES


def topology_surface_distance(d2, d3, d4, r2) -> tuple[np.ndarray, np.ndarray]:
    """Smallest |d4 - S| / S over the surfaces of :data:`TOPOLOGY_SURFACES` that exist at (d3, r2).

    d3, d4, r2: arrays of one shape (k,); returns (distance (k,) float, inf if none exists;
    nearest (k,) int, 1 + index into TOPOLOGY_SURFACES, 0 if none).
    """
    d3, d4, r2 = (np.asarray(a, dtype=float) for a in (d3, d4, r2))
    S = surfaces(d2, d3, r2)
    S.update(topology_surfaces(np.full(d3.shape, d2), d3, r2))
    return nearest_relative_distance(d4, [np.asarray(S[name], dtype=float).reshape(d4.shape)
                                          for name in TOPOLOGY_SURFACES])


def topology_chunk(d2: float, d3: np.ndarray, d4: np.ndarray, r2: np.ndarray, samples: int) -> dict:
    """The topology fields (``atlas.orthogonal.TOPOLOGY_FIELDS``) of the designs (d3, d4, r2), each (k,).

    ``samples``: theta2 samples of the cusp count (the sweep's); the node count uses its default.
    Runs in the calling thread (the sweep parallelises over chunks).
    """
    b = topology_batch(d2, d3, d4, r2, cusp_samples=samples, workers=1, chunk=max(1, d3.size))
    dist, nearest = topology_surface_distance(d2, d3, d4, r2)
    return {"numeric_topology": b.numeric, "analytic_topology": b.analytic, "topology_on_surface": b.on_surface,
            "topology_surface_distance": dist, "nearest_topology_surface": nearest, "nodes": b.nodes,
            "aspects": b.aspects}


def _counts(a: np.ndarray) -> dict[str, int]:
    vals, n = np.unique(a, return_counts=True)
    return {TOPOLOGY_NAMES.get(int(v), "unknown"): int(c) for v, c in zip(vals, n)}


def _surface_name(k: int) -> str:
    return TOPOLOGY_SURFACES[k - 1] if k > 0 else "none"


def summarize_topology(result) -> dict:
    """Numeric vs analytic topology over the grid of an :class:`atlas.result.AtlasResult` of the seed's designs
    (JSON-ready).

    ``compared``: designs not on a surface (analytic topology > 0); ``agree`` /
    ``disagree`` among them (a numeric 0 there is a disagreement); ``on_surface``:
    the others, by surface. ``disagreements`` lists up to :data:`MAX_LISTED` of
    them (nearest to a surface last), each [d3, d4, r2, numeric, analytic,
    nearest surface, relative distance to it].
    """
    f = result.fields
    spec = result.spec
    num, ana = f["numeric_topology"].astype(int), f["analytic_topology"].astype(int)
    dist = f["topology_surface_distance"]
    compared = ana > 0
    agree = compared & (num == ana)
    dis = compared & (num != ana)
    far = dist > FAR_FROM_SURFACE
    D3, D4, R2 = spec.grid()
    order = np.argsort(-dist[dis], kind="stable")[:MAX_LISTED]
    near = f["nearest_topology_surface"][dis][order]
    listed = [[float(a), float(b), float(c), TOPOLOGY_NAMES.get(int(n), "unknown"), TOPOLOGY_NAMES[int(m)],
               _surface_name(int(k)), float(d)]
              for a, b, c, n, m, k, d in zip(D3[dis][order], D4[dis][order], R2[dis][order], num[dis][order],
                                             ana[dis][order], near, dist[dis][order])]
    on = f["topology_on_surface"][~compared].astype(str)
    vals, cnt = np.unique(on, return_counts=True)
    by_near = np.bincount(f["nearest_topology_surface"][dis].astype(int), minlength=len(TOPOLOGY_SURFACES) + 1)
    dd = dist[dis]
    return {
        "numeric_topologies": _counts(num),
        "analytic_topologies": _counts(ana),
        "compared": int(compared.sum()),
        "agree": int(agree.sum()),
        "disagree": int(dis.sum()),
        "on_surface": {str(v): int(c) for v, c in zip(vals, cnt)},
        "far_threshold": FAR_FROM_SURFACE,
        "far_compared": int((compared & far).sum()),
        "far_disagree": int((dis & far).sum()),
        "max_distance_of_a_disagreement": float(dd.max()) if dd.size else None,
        "disagreements_by_nearest_surface": {_surface_name(k): int(c) for k, c in enumerate(by_near) if c},
        "disagreements": listed,
        "aspects": {str(int(v)): int(c) for v, c in zip(*np.unique(f["aspects"], return_counts=True))},
    }


def format_topology_summary(t: dict) -> str:
    """Human-readable lines of :func:`summarize_topology`."""
    lines = ["topology  numeric   " + "  ".join(f"{k}={v}" for k, v in t["numeric_topologies"].items()),
             "          analytic  " + "  ".join(f"{k}={v}" for k, v in t["analytic_topologies"].items())]
    md = t["max_distance_of_a_disagreement"]
    lines.append(f"          numeric vs analytic: {t['agree']}/{t['compared']} agree, {t['disagree']} disagree "
                 f"(designs on a surface left out: {sum(t['on_surface'].values())}); farther than "
                 f"{t['far_threshold']:.0%} from every separating surface: {t['far_disagree']} of "
                 f"{t['far_compared']} disagree (max distance of a disagreement: "
                 f"{'-' if md is None else format(md, '.3g')})")
    for d3, d4, r2, n, a, s, d in t["disagreements"][:10]:
        lines.append(f"          disagreement d3={d3:.6g} d4={d4:.6g} r2={r2:.6g}: numeric {n}, analytic {a} "
                     f"(nearest surface {s}, {d:.2g} away)")
    if t["disagree"] > 10:
        lines.append(f"          ... {t['disagree'] - 10} more in summary.json")
    return "\n".join(lines)
