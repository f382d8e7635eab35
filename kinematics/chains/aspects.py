"""The exact number of aspects of any 3R chain: faces of the singular set's arrangement on the torus.

det(J) does not depend on q1, so the aspects (connected components of det(J) != 0 in
joint space) are the faces F of the singular set det(J) = 0 on the (q2, q3) torus T. The
set is a graph G embedded in T: its vertices are the crossings of singular components
(points with det(J) = 0 and grad det(J) = 0, found by Newton's method on grad det(J) = 0
from a grid of seeds), its edges the arcs of the sampled components
(kinematics.chains.singular) between crossings; a component without crossing is one
vertex and one loop edge. No grid of the torus is involved: an aspect of any size counts.

Counting faces. For a connected graph X in T let r be the rank of the image of its
cycles in H1(T) = Z^2 (each cycle's winding numbers in q2 and q3, read off the lifted
displacements of its edges along a spanning tree). Euler's relation V - E + sum chi(f) =
chi(T) = 0, with chi = 1 for a disc, 0 for an annulus and -1 for a torus minus a disc,
gives F_X = E - V + 2 (r = 0: X lies in a disc), E - V + 1 (r = 1: one annulus) and E - V
(r = 2: all faces discs). For disjoint clusters X_i: each cluster of rank 0 adds its
E - V + 1 inner discs to the face it lies in; the k >= 1 clusters of rank 1 are parallel
(all wind the same way) and cut T into k annular faces besides their E - V discs; a
cluster of rank 2 leaves only discs. Hence

    F = sum_i (E_i - V_i) + #{rank 0} + (k if k >= 1, else 0 if a cluster has rank 2, else 1).
"""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from ..errors import DegenerateDesignError
from .forward import as_mdh
from .polynomials import det_polynomial
from .singular import DEFAULT_SAMPLES, SingularComponent, singular_components

__all__ = ["count_aspects", "singular_crossings", "TOL_CROSSING"]

#: A critical point of det(J) is a crossing when |det(J)| <= this times length scale^3.
TOL_CROSSING = 1e-9
_SEEDS_Q2, _SEEDS_Q3 = 8, 24
_NEWTON_STEPS = 40
_TOL_SAME = 1e-6


def singular_crossings(chain: object) -> np.ndarray:
    """(k, 2) points (q2, q3) rad where det(J) = 0 and grad det(J) = 0 (crossings of singular components)."""
    c = as_mdh(chain)
    P = det_polynomial(c)
    L3 = c.length_scale**3
    g2, g3 = np.meshgrid(-np.pi + 2 * np.pi * np.arange(_SEEDS_Q2) / _SEEDS_Q2,
                         -np.pi + 2 * np.pi * (np.arange(_SEEDS_Q3) + 0.5) / _SEEDS_Q3, indexing="ij")
    q2, q3 = g2.ravel(), g3.ravel()
    for _ in range(_NEWTON_STEPS):
        g = np.stack([P(q2, q3, d2=1), P(q2, q3, d3=1)], axis=-1)
        H = np.empty(q2.shape + (2, 2))
        H[:, 0, 0], H[:, 1, 1] = P(q2, q3, d2=2), P(q2, q3, d3=2)
        H[:, 0, 1] = H[:, 1, 0] = P(q2, q3, d2=1, d3=1)
        singular = np.abs(np.linalg.det(H)) <= 1e-300
        H[singular] = np.eye(2)
        step = np.clip(np.linalg.solve(H, g[..., None])[..., 0], -0.2, 0.2)
        q2, q3 = q2 - step[:, 0], q3 - step[:, 1]
    q2, q3 = wrap_angle(q2), wrap_angle(q3)
    ok = (np.hypot(P(q2, q3, d2=1), P(q2, q3, d3=1)) <= TOL_CROSSING * L3) & (np.abs(P(q2, q3)) <= TOL_CROSSING * L3)
    out: list[np.ndarray] = []
    for x in np.stack([q2[ok], q3[ok]], axis=-1):
        if not any(np.abs(wrap_angle(x - y)).max() <= _TOL_SAME for y in out):
            out.append(x)
    return np.array(out).reshape(-1, 2)


def _incidences(q: np.ndarray, X: np.ndarray) -> list[tuple[int, int]]:
    """(sample index, crossing index) where the closed polyline q (m, 2) passes through a crossing."""
    steps = np.abs(wrap_angle(np.roll(q, -1, axis=0) - q)).max(axis=-1)
    reach = 3.0 * np.maximum(steps, np.roll(steps, 1)) + _TOL_SAME
    out = []
    for v, x in enumerate(X):
        d = np.abs(wrap_angle(q - x)).max(axis=-1)
        minima = (d <= np.roll(d, 1)) & (d < np.roll(d, -1)) & (d <= reach)
        out += [(int(i), v) for i in np.flatnonzero(minima)]
    return sorted(out)


def _arcs(comp: SingularComponent, X: np.ndarray, n_vertices: int) -> list[tuple[int, int, np.ndarray]]:
    """Edges (u, v, lifted displacement (2,)) of one component; a component without crossing gets its own vertex."""
    q = comp.q
    steps = wrap_angle(np.roll(q, -1, axis=0) - q)
    inc = _incidences(q, X)
    if not inc:
        return [(n_vertices, n_vertices, steps.sum(axis=0))]
    m = len(q)
    cum = np.concatenate([np.zeros((1, 2)), np.cumsum(steps, axis=0)])  # cum[i]: displacement from sample 0 to i
    total = cum[-1]
    edges = []
    for k, (i, u) in enumerate(inc):
        j, v = inc[(k + 1) % len(inc)]
        forward = k + 1 < len(inc)  # the next incidence comes later along the polyline, else after wrapping
        along = cum[j] - cum[i] if forward else total - (cum[i] - cum[j])
        disp = wrap_angle(q[i] - X[u]) + along + wrap_angle(X[v] - q[j % m])
        edges.append((u, v, disp))
    return edges


def count_aspects(chain: object, samples: int = DEFAULT_SAMPLES,
                  components: list[SingularComponent] | None = None) -> int:
    """The number of aspects of ``chain`` (module docstring), from its singular components and crossings.

    ``components``: the chain's singular components if already computed (else sampled with ``samples``).

    Check: det(J) changes sign across its simple zeros, so the singular set bounds {det(J) > 0} and
    its class in H1(T; Z/2) is zero; disjoint essential loops (all of one primitive class) are
    therefore even in number, and the set is never empty (the reach's maximum is singular). An odd
    count or an empty set means that a loop thinner than the sampling was missed
    (next to a near-singular line); the components are sampled again with 4 and 16 times the samples.

    Raises
    ------
    DegenerateDesignError
        The check still fails with 16 times the samples (say so rather than a wrong count).
    """
    c = as_mdh(chain)
    for factor in (1, 4, 16):
        count, resolved = _count(c, components if factor == 1 else None, samples * factor)
        if resolved:
            return count
    raise DegenerateDesignError("the singular set is not resolved (no loop, or an odd number of essential loops: "
                                "a loop thinner than the sampling next to a near-singular line)")


def _count(c, components, samples: int) -> tuple[int, bool]:
    """(faces, the parity check holds) from the components (sampled with ``samples`` if None)."""
    X = singular_crossings(c)
    edges: list[tuple[int, int, np.ndarray]] = []
    n_vertices = len(X)
    for comp in singular_components(c, samples) if components is None else components:
        arcs = _arcs(comp, X, n_vertices)
        if arcs[0][0] == n_vertices:
            n_vertices += 1
        edges += arcs
    if not edges:  # the point farthest from axis 1 is singular: an empty singular set was not resolved
        return 1, False
    parent = list(range(n_vertices))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for u, v, _ in edges:
        parent[find(u)] = find(v)
    used = sorted({find(u) for u, _, _ in edges} | {find(v) for _, v, _ in edges})
    faces, rank0, rank1, rank2 = 0, 0, 0, False
    for root in used:
        verts = [x for x in range(n_vertices) if find(x) == root]
        own = [e for e in edges if find(e[0]) == root]
        faces += len(own) - len(verts)
        # lifted positions along a spanning tree; every other edge closes a cycle with an integer class
        pos: dict[int, np.ndarray] = {verts[0]: np.zeros(2)}
        tree: set[int] = set()
        grown = True
        while grown:
            grown = False
            for k, (u, v, d) in enumerate(own):
                if k in tree:
                    continue
                if u in pos and v not in pos:
                    pos[v], grown = pos[u] + d, True
                elif v in pos and u not in pos:
                    pos[u], grown = pos[v] - d, True
                else:
                    continue
                tree.add(k)
        classes = [np.round((pos[u] + d - pos[v]) / (2 * np.pi)) for k, (u, v, d) in enumerate(own) if k not in tree]
        r = int(np.linalg.matrix_rank(np.array(classes))) if classes and np.any(classes) else 0
        rank0 += r == 0
        rank1 += r == 1
        rank2 |= r == 2
    resolved = len(X) > 0 or rank1 % 2 == 0  # the check (docstring) for disjoint smooth loops
    return faces + rank0 + (rank1 if rank1 else (0 if rank2 else 1)), resolved
