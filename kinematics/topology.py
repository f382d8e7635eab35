"""The nine workspace topologies WT1..WT9 (Baili, Wenger, Chablat, ICRA 2004), numeric and analytic.

The topologies refine the five domains of the seed paper by the nodes of the
image curves (:mod:`kinematics.nodes`). What the code implements (checked
numerically, ``docs/validation.md``, section "Workspace topologies"):

===== ====== ============================================= ======= ==========
WT    domain nodes (WS1 self, WS2 self, WS1 x WS2, line)   aspects tree code
===== ====== ============================================= ======= ==========
WT1   1      0 0 0 0                                       2       (1, 1, 0)
WT2   2      2 0 0 0                                       2       (1, 1, 2)
WT3   2      0 0 0 0                                       2       (0, 1, 1)
WT4   2      0 0 0 2                                       6       (0, 1, 3)
WT5   3      0 0 0 1                                       5       (0, 1, 2)
WT6   3      0 0 2 1                                       5       (0, 2, 2)
WT7   4      0 0 2 2                                       6       (0, 2, 3)
WT8   5      0 0 0 0                                       4       (0, 1, 1)
WT9   5      0 0 2 0                                       4       (0, 2, 1)
===== ====== ============================================= ======= ==========

**Numeric label**: the numeric domain from the cusps alone
(:func:`kinematics.cusps.count_cusps`, :func:`kinematics.classification.domain_from_counts`)
and the node counts by kind; a combination outside the table gets 0 (unknown).
It never evaluates a surface.

**Analytic label**: the domain from C1..C4 (:func:`kinematics.surfaces.analytic_domain`)
and the node transition surfaces, derived here. A node is born or dies where
two pieces of the image curves become tangent. By the mirror symmetry
z -> -z, the image curves cross z = 0 perpendicularly at theta2 = 0 and pi,
at rho = |A - d4| (S1, theta2 = 0), A + d4 (S2, 0), B + d4 (S1, pi) and
|B - d4| (S2, pi), with A = sqrt((d3 + d2)^2 + r2^2), B = sqrt((d3 - d2)^2 + r2^2)
(eq. (3)). Two of these points coinciding makes two perpendicular crossings
tangent, and a mirror pair of nodes is born there:

* WT2|WT3: S1(0) meets S1(pi): A - d4 = B + d4, **d4 = (A - B) / 2** (inside domain 2);
* WT5|WT6 (domain 3) and WT8|WT9 (domain 5): S1(0) meets S2(pi):
  A - d4 = d4 - B, **d4 = (A + B) / 2**;
* WT3|WT4: the line nodes appear with the singular lines, **d4 = d3**
  (arccos(-d3/d4) is real; at d4 = d3 the line theta3 = pi crosses S1 at
  theta2 = +-pi/2, and for d4 slightly above d3 both lines cross S1).

The other coincidences (S1(pi) = S2(0), S2(0) = S2(pi), ...) have no
solution with d2, d3 > 0, and the line nodes otherwise change only where a
line is tangent to S1 or S2, i.e. on C2, C3, C4. The evidence script checks
every change of the numeric node count along lines of d4 against these
surfaces. Each surface is reported only where it separates topologies (inside
its domain). Within TOL_ON_SURFACE of one, of C1..C4, or for r2 = 0 (one decision
from the parameters, :func:`analytic_topology`) both labels, nodes, aspects and tree
code of a record are null; nodes also within TOL_NODES_NEAR_C1 of C1, the tree code
within TOL_TREE_NEAR_C1 (unresolved swallowtails). ``numeric_domain`` (the record's)
labels the numeric topology: none without a numeric domain.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._arrays import broadcast_floats, design_columns
from .arrangement import LineCrossings, count_aspects
from .domains import domain_from_counts
from .threads import run_chunks
from .cusps import DEFAULT_SAMPLES, count_cusps
from .curve_roots import theta2_grid
from .design import Design, require_design
from .errors import InvalidDesignError
from .nodes import DEFAULT_NODE_SAMPLES, Node, find_nodes, generic_node_roots, node_counts_from_roots, node_points
from .regions import TreeCode, tree_code, tree_codes_from_roots
from .surfaces import TOL_NODES_NEAR_C1, TOL_ON_SURFACE, TOL_TREE_NEAR_C1, analytic_domain, near_c1, surfaces
from .validation import as_integer

__all__ = ["TOPOLOGY_NAMES", "NODE_SURFACES", "SIGNATURES", "topology_surfaces", "analytic_topology",
           "numeric_topology_from_counts", "numeric_topology", "TopologyBatch", "topology_batch", "Topology",
           "topology", "topology_records"]

#: Label 1..9 -> name; 0 is "unknown / on a transition surface".
TOPOLOGY_NAMES = {k: f"WT{k}" for k in range(1, 10)}
#: The node transition surfaces, in the order of the CLI record.
NODE_SURFACES = ("WT2|WT3", "WT3|WT4", "WT5|WT6", "WT8|WT9")
#: (domain, WS1 self-nodes, WS2 self-nodes, WS1 x WS2 nodes, line nodes) -> topology.
SIGNATURES = {
    (1, 0, 0, 0, 0): 1, (2, 2, 0, 0, 0): 2, (2, 0, 0, 0, 0): 3, (2, 0, 0, 0, 2): 4,
    (3, 0, 0, 0, 1): 5, (3, 0, 0, 2, 1): 6, (4, 0, 0, 2, 2): 7, (5, 0, 0, 0, 0): 8, (5, 0, 0, 2, 0): 9,
}


def _raw_surfaces(d2, d3, r2):
    """(A - B) / 2, d3, (A + B) / 2 and C1..C4, in the design's unit (NaN where d2 <= 0)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        x, y = d3 / d2, r2 / d2
        A, B = np.hypot(1.0 + x, y), np.hypot(x - 1.0, y)
        ok = np.isfinite(d2) & (d2 > 0)
        half_diff = np.where(ok, d2 * 2.0 * x / (A + B), np.nan)  # (A - B)/2 = 2 d3 / (A + B), no cancellation
        half_sum = np.where(ok, d2 * 0.5 * (A + B), np.nan)
    return half_diff, np.where(ok, d3, np.nan), half_sum, surfaces(d2, d3, r2)


def topology_surfaces(d2, d3, r2) -> dict[str, np.ndarray]:
    """The node transition surfaces as d4 values: {'WT2|WT3', 'WT3|WT4', 'WT5|WT6', 'WT8|WT9'} -> ndarray.

    Parameters
    ----------
    d2, d3, r2 : array_like (broadcast), lengths in any unit

    Returns
    -------
    dict of ndarray (n,), d4 of each transition at (d2, d3, r2) in the same unit,
    NaN where the transition does not occur (the surface lies outside the domain
    it splits: WT2|WT3 and WT3|WT4 inside domain 2, C1 < d4 < C2; WT5|WT6 inside
    domain 3; WT8|WT9 inside domain 5).
    """
    d2, d3, r2 = broadcast_floats(d2, d3, r2)
    w23, w34, w_mid, C = _raw_surfaces(d2, d3, r2)
    with np.errstate(invalid="ignore"):
        in2 = lambda w: (w > C["C1"]) & (w < C["C2"])  # noqa: E731
        top3 = np.where(d3 > d2, C["C3"], np.where(d3 < d2, C["C4"], np.inf))
        in3 = (w_mid > C["C2"]) & (w_mid < top3)
        in5 = (d3 < d2) & (w_mid > C["C4"])
        return {"WT2|WT3": np.where(in2(w23), w23, np.nan), "WT3|WT4": np.where(in2(w34), w34, np.nan),
                "WT5|WT6": np.where(in3, w_mid, np.nan), "WT8|WT9": np.where(in5, w_mid, np.nan)}


def analytic_topology(d2, d3, d4, r2, tol: float = TOL_ON_SURFACE):
    """Topology 1..9 from the surfaces C1..C4 and the node transition surfaces.

    Returns
    -------
    topology : ndarray (n,) int, 1..9, 0 on a surface or for r2 = 0
    on_surface : ndarray (n,) str, 'C1'..'C4', 'WT2|WT3', ..., 'r2', or ''
    """
    d2, d3, d4, r2 = broadcast_floats(d2, d3, d4, r2)
    dom, on = analytic_domain(d2, d3, d4, r2, tol)
    on = on.astype("<U8")
    w23, _, w_mid, _ = _raw_surfaces(d2, d3, r2)
    with np.errstate(invalid="ignore"):
        t2 = np.where(d4 < w23, 2, np.where(d4 > d3, 4, 3))
        topo = np.select([dom == 1, dom == 2, dom == 3, dom == 4, dom == 5],
                         [1, t2, np.where(d4 < w_mid, 5, 6), 7, np.where(d4 < w_mid, 8, 9)], 0)
        for name, s in topology_surfaces(d2, d3, r2).items():
            hit = np.isfinite(s) & (np.abs(d4 - s) <= tol * s) & (on == "")
            on = np.where(hit, name, on)
    return np.where(on == "", topo, 0), on


def numeric_topology_from_counts(domain, ws1, ws2, ws1_ws2, line) -> np.ndarray:
    """Topology 1..9 (0: no row of the table) from the numeric domain and node counts by kind."""
    cols = np.broadcast_arrays(*(np.asarray(a, dtype=int) for a in (domain, ws1, ws2, ws1_ws2, line)))
    out = np.zeros(cols[0].shape, dtype=int)
    for sig, wt in SIGNATURES.items():
        hit = np.ones(cols[0].shape, dtype=bool)
        for c, v in zip(cols, sig):
            hit &= c == v
        out = np.where(hit, wt, out)
    return out


def numeric_topology(d3, d4, r2, nodes, samples: int = DEFAULT_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """(topology, numeric domain) of normalised designs (d2 = 1) from their cusps and node counts.

    nodes : :class:`kinematics.nodes.NodeCounts` of the same designs.
    """
    c = count_cusps(d3, d4, r2, samples=samples)
    dom = domain_from_counts(c.inner, c.outer, c.max_iks)
    topo = numeric_topology_from_counts(dom, nodes.ws1, nodes.ws2, nodes.ws1_ws2, nodes.line)
    return np.where(nodes.consistent, topo, 0), dom


@dataclass(frozen=True)
class TopologyBatch:
    """Topology of n designs; every field is an ndarray of shape (n,).

    numeric, analytic : int, 1..9 (0: unknown, on a transition surface, r2 = 0 or invalid row)
    on_surface : str, the surface a design lies on ('C1'..'C4', 'WT2|WT3', ...), 'r2'
        (non-generic), 'invalid' (a length not finite or d2, d3, d4 <= 0), or ''
    numeric_domain : int, 1..5 from the cusps (0 unknown)
    nodes : int, nodes in the half-plane (-1 for r2 = 0 / invalid rows)
    aspects : int, exact number of aspects (-1 for r2 = 0 / invalid rows)
    holes, regions2, regions4 : int, the tree code (-1 where not computed or inconsistent)
    """

    numeric: np.ndarray
    analytic: np.ndarray
    on_surface: np.ndarray
    numeric_domain: np.ndarray
    nodes: np.ndarray
    aspects: np.ndarray
    holes: np.ndarray
    regions2: np.ndarray
    regions4: np.ndarray

    @property
    def agree(self) -> np.ndarray:
        return (self.numeric == self.analytic) & (self.numeric > 0)


def topology_batch(d2, d3, d4, r2, *, tree_codes: bool = False, samples: int = DEFAULT_NODE_SAMPLES,
                   cusp_samples: int = DEFAULT_SAMPLES, workers: int | None = None,
                   chunk: int = 4096, numeric_domain=None) -> TopologyBatch:
    """Numeric and analytic topology of many designs (1-D arrays, broadcast; any consistent unit).

    Numeric: cusps (:func:`kinematics.cusps.count_cusps`), nodes
    (:func:`kinematics.nodes.generic_node_roots`, counted by kind) and exact aspects
    (:func:`kinematics.arrangement.count_aspects`), vectorised; with
    ``tree_codes`` also the tree code of each design (:func:`kinematics.regions.tree_codes`,
    vectorised too, on the same node roots). Analytic:
    :func:`analytic_topology`. A bad row (r2 = 0, non-finite or non-positive
    length) gets 0 / -1 and its verdict in ``on_surface``; the other rows are
    classified as usual. ``workers`` threads (default: CPUs) share chunks of
    ``chunk`` designs. ``numeric_domain`` (n,) int (0: null): each row's, from its classification
    (no cusps counted here). A row on a surface or transition has numeric topology 0.
    """
    return _batch(d2, d3, d4, r2, tree_codes, samples, cusp_samples, workers, chunk, False, numeric_domain)[0]


def _batch(d2, d3, d4, r2, tree_codes, samples, cusp_samples, workers, chunk, with_points, given=None):
    """:func:`topology_batch`, and with ``with_points`` the node points: (rows, rho, z) in the
    normalised unit, sorted by row (and within a row as :func:`kinematics.nodes.find_nodes`)."""
    samples = as_integer("samples", samples, minimum=16)
    cusp_samples = as_integer("cusp_samples", cusp_samples, minimum=16)
    chunk = as_integer("chunk", chunk, minimum=1)
    d2, d3, d4, r2, valid = design_columns(d2, d3, d4, r2)
    n, generic = d2.size, valid & (r2 != 0)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        analytic, on = analytic_topology(d2, d3, d4, r2)
    on = np.where(valid, on, "invalid").astype("<U8")
    analytic = np.where(valid, analytic, 0)
    numeric, dom = np.zeros(n, int), np.zeros(n, int)
    nodes, aspects = np.full(n, -1), np.full(n, -1)
    holes, reg2, reg4 = np.full(n, -1), np.full(n, -1), np.full(n, -1)
    rows = np.flatnonzero(generic)
    e3, e4, er2 = d3[rows] / d2[rows], d4[rows] / d2[rows], r2[rows] / d2[rows]

    def run(lo: int) -> None:
        sl = slice(lo, lo + chunk)
        grid = theta2_grid(e3[sl], er2[sl], samples)
        roots = generic_node_roots(e3[sl], e4[sl], er2[sl], grid=grid)
        lines = LineCrossings(e3[sl], e4[sl], er2[sl])
        nc = node_counts_from_roots(roots, lines, grid.shape[0])
        idx = rows[sl]
        if given is None:
            numeric[idx], dom[idx] = numeric_topology(e3[sl], e4[sl], er2[sl], nc, samples=cusp_samples)
        else:
            dom[idx] = given[idx]
            topo = numeric_topology_from_counts(dom[idx], nc.ws1, nc.ws2, nc.ws1_ws2, nc.line)
            numeric[idx] = np.where(nc.consistent, topo, 0)
        nodes[idx] = nc.total
        aspects[idx] = count_aspects(e3[sl], e4[sl], er2[sl])
        if with_points:
            pr, prho, pz, _ = node_points(e3[sl], e4[sl], er2[sl], roots, lines)
            points.append((idx[pr], prho, pz))
        if tree_codes:
            for i, tc in zip(idx, tree_codes_from_roots(e3[sl], e4[sl], er2[sl], grid, roots, lines)):
                if tc.consistent:
                    holes[i], reg2[i], reg4[i] = tc.holes, tc.regions2, tc.regions4

    points: list = []
    given = None if given is None else np.broadcast_to(np.asarray(given, dtype=int).ravel(), (n,))
    run_chunks(run, rows.size, chunk, workers)
    with np.errstate(all="ignore"):
        unresolved = near_c1(d2, d3, d4, r2, TOL_NODES_NEAR_C1) & generic
    numeric[(on != "") | (dom == 0) | unresolved] = 0  # on a surface / transition, no domain, or no nodes
    batch = TopologyBatch(numeric=numeric, analytic=analytic, on_surface=on, numeric_domain=dom, nodes=nodes,
                          aspects=aspects, holes=holes, regions2=reg2, regions4=reg4)
    if not with_points:
        return batch, None
    pts = [np.concatenate(x) for x in zip(*points)] if points else [np.zeros(0, int), np.zeros(0), np.zeros(0)]
    o = np.argsort(pts[0], kind="stable")
    return batch, tuple(x[o] for x in pts)


def _name(label: int) -> str | None:
    return TOPOLOGY_NAMES.get(int(label))


@dataclass(frozen=True)
class Topology:
    """Full topology of one design (the ``classify --topology`` fields)."""

    design: Design
    numeric: int
    analytic: int
    on_surface: str
    numeric_domain: int
    nodes: list[Node] = field(default_factory=list)
    aspects: int | None = None
    tree: TreeCode | None = None
    surfaces: dict[str, float | None] = field(default_factory=dict)
    nodes_counted: bool = True

    def as_dict(self) -> dict:
        """{'numeric': {...}, 'analytic': {...}}: the fields ``classify --topology`` adds to the classify record.

        'topology_on_surface' names the surface (C1..C4, a node transition, 'r2') a design
        without an analytic topology lies on; it is not called 'on_surface' so that merging
        into the classify record keeps that record's own field.
        """
        code = self.tree.code if self.tree is not None else None
        counted = self.nodes_counted and self.on_surface != "r2"  # r2 = 0 / near C1: nodes not counted
        return {
            "numeric": {
                "topology": _name(self.numeric),
                "nodes": len(self.nodes) if counted else None,
                "node_points": [[nd.rho, nd.z] for nd in self.nodes] if counted else None,
                "aspects": self.aspects,
                "tree_code": list(code) if code is not None else None,
            },
            "analytic": {
                "topology": _name(self.analytic),
                "topology_surfaces": dict(self.surfaces),
                "topology_on_surface": self.on_surface or None,
            },
        }


def topology(design: Design, samples: int = 1024, numeric_domain: int | None = None) -> Topology:
    """Numeric and analytic topology of one design, with the node points and the tree code.

    ``numeric_domain``: from the design's classification (0: null); by default counted here.
    """
    d2, d3, d4, r2 = require_design(design).lengths
    samples = as_integer("samples", samples, minimum=16)
    analytic, on = analytic_topology(d2, d3, d4, r2)
    S = {k: (float(v[0]) if np.isfinite(v[0]) else None) for k, v in topology_surfaces(d2, d3, r2).items()}
    if r2 == 0:
        return Topology(design, 0, 0, "r2", 0, surfaces=S)
    nodes = find_nodes(design, samples=samples)
    kinds = [sum(1 for x in nodes if x.kind == "generic" and x.curves == c)
             for c in (("WS1", "WS1"), ("WS2", "WS2"))]
    cross = sum(1 for x in nodes if x.kind == "generic" and x.curves[0] != x.curves[1])
    line = sum(1 for x in nodes if x.kind == "line")
    nd = design.normalized()
    if numeric_domain is None:
        c = count_cusps([nd.d3], [nd.d4], [nd.r2], samples=samples)
        dom = int(domain_from_counts(c.inner, c.outer, c.max_iks)[0])
    else:
        dom = int(numeric_domain)
    counted = not (on[0] or near_c1(d2, d3, d4, r2, TOL_NODES_NEAR_C1)[()])
    numeric = int(numeric_topology_from_counts(dom, kinds[0], kinds[1], cross, line)) if counted else 0
    aspects = int(count_aspects([nd.d3], [nd.d4], [nd.r2])[0]) if not on[0] else None
    tree = tree_code(design, samples=min(samples, 512)) if counted and not near_c1(
        d2, d3, d4, r2, TOL_TREE_NEAR_C1)[()] else None
    return Topology(design, numeric, int(analytic[0]), str(on[0]), dom, nodes * counted, aspects, tree, S, counted)


def topology_records(d2, d3, d4, r2, *, samples: int = DEFAULT_NODE_SAMPLES, cusp_samples: int = DEFAULT_SAMPLES,
                     workers: int | None = None, chunk: int = 4096, numeric_domain=None) -> list[dict]:
    """Per row, the record of :meth:`Topology.as_dict` for many designs at once (1-D arrays, broadcast).

    Element i equals ``topology(Design(d2=d2[i], ...)).as_dict()`` (node points to 1e-9;
    everything vectorised: :func:`topology_batch` with tree codes, plus
    :func:`kinematics.nodes.node_points`), or ``{"error": "<one line>"}`` for a row that is
    not a design (a length not finite, or d2, d3, d4 <= 0); the other rows are unaffected.
    ``numeric_domain``: as in :func:`topology_batch`.
    """
    b, (prow, prho, pz) = _batch(d2, d3, d4, r2, True, samples, cusp_samples, workers, chunk, True, numeric_domain)
    d2, d3, d4, r2, _ = design_columns(d2, d3, d4, r2)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        S = topology_surfaces(d2, d3, r2)
    surf = {k: [float(x) if np.isfinite(x) else None for x in v] for k, v in S.items()}
    cut = np.searchsorted(prow, np.arange(d2.size + 1))
    with np.errstate(all="ignore"):  # the record's nulls: on a surface (a tangency), near C1 (unresolved)
        tangency = b.on_surface != ""
        counted = ~(near_c1(d2, d3, d4, r2, TOL_NODES_NEAR_C1) | tangency) & (b.nodes >= 0)
        coded = counted & ~near_c1(d2, d3, d4, r2, TOL_TREE_NEAR_C1) & (b.holes >= 0)
    pts = np.stack([prho * d2[prow], pz * d2[prow]], axis=1).tolist()
    out = []
    for i in range(d2.size):
        if b.on_surface[i] == "invalid":
            out.append({"error": _design_error(d2[i], d3[i], d4[i], r2[i])})
            continue
        code = [int(b.holes[i]), int(b.regions2[i]), int(b.regions4[i])] if coded[i] else None
        out.append({
            "numeric": {"topology": _name(b.numeric[i]), "nodes": int(cut[i + 1] - cut[i]) if counted[i] else None,
                        "node_points": pts[cut[i]:cut[i + 1]] if counted[i] else None,
                        "aspects": int(b.aspects[i]) if b.aspects[i] >= 0 and not tangency[i] else None,
                        "tree_code": code},
            "analytic": {"topology": _name(b.analytic[i]), "topology_surfaces": {k: v[i] for k, v in surf.items()},
                         "topology_on_surface": str(b.on_surface[i]) or None},
        })
    return out


def _design_error(d2, d3, d4, r2) -> str:
    """The one-line reason why (d2, d3, d4, r2) is not a design."""
    try:
        Design(d2=float(d2), d3=float(d3), d4=float(d4), r2=float(r2))
    except InvalidDesignError as exc:
        return str(exc).splitlines()[0]
    return "d2, d3, d4 must be finite and > 0, r2 finite"
