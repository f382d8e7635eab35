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
from .singular import (DEFAULT_SAMPLES, TOL_LINE_ORDER, SingularComponent, line_order, merging_lines,
                       singular_components)

__all__ = ["count_aspects", "singular_crossings", "line_crossings", "TOL_CROSSING", "TOL_TANGENT"]

#: A critical point of det(J) is a crossing when |det(J)| <= this times length scale^3.
TOL_CROSSING = 1e-9
#: A component touches a line where the double root of its cofactor has ||c| - N| <= this times N (then
#: the two crossings would be closer than ~2e-4 rad: no count is trusted so close to a tangency surface).
TOL_TANGENT = 1e-8
#: A crossing's Hessian has det H < -this times length scale^6 (transversal); |det H| below it: degenerate
#: (a tangency, a triple point); det H above it: an extremum of det(J), not a crossing.
TOL_TRANSVERSAL = 1e-12
#: A critical point of det(J) within this (rad) of a line in q3 is on it (line_crossings treats it).
TOL_ON_LINE = 1e-6
#: A component passes through a crossing within this times its local sample step (_incidences).
TOL_PASS = 0.25
_SEEDS_Q2, _SEEDS_Q3 = 8, 24
_NEWTON_STEPS = 40
_TOL_SAME = 1e-6


def singular_crossings(chain: object, lines: list[float] | None = None) -> np.ndarray:
    """(k, 2) points (q2, q3) rad where singular components cross (det(J) = 0, grad det(J) = 0).

    ``lines``: q3 (rad) of the chain's singular lines if known (else from kinematics.chains.singular).
    Crossings on a line are in closed form (:func:`line_crossings`), the others are transversal
    crossings of loops (:func:`_loop_crossings`); a point where a loop touches a line is included once.
    """
    c = as_mdh(chain)
    if lines is None:
        lines = [float(comp.q[0, 1]) for comp in singular_components(c) if comp.kind == "line"]
    return _crossings(c, lines, include_tangent=True)[0]


def _crossings(c, lines: list[float], include_tangent: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(crossings (k, 2) as singular_crossings, (k,) bool: a transversal crossing of two branches, else a
    degenerate point (a triple point, a tangency), which the components may pass more than twice).

    Raises DegenerateDesignError where a component touches a line, unless ``include_tangent``."""
    P = det_polynomial(c)
    points, simple = [], []
    for t in lines:
        x, kind = line_crossings(P, t)
        if kind == "tangent" and not include_tangent:
            raise DegenerateDesignError("a singular component touches a singular line (a tangency surface, where the "
                                        "aspect count changes): the count is not defined to rounding")
        points.append(x)
        simple.append(np.full(len(x), kind == "transversal"))
    X, transversal = _loop_crossings(P, c.length_scale, lines)
    return np.concatenate(points + [X]).reshape(-1, 2), np.concatenate(simple + [transversal]).astype(bool)


def line_crossings(P, t: float) -> tuple[np.ndarray, str]:
    """(points (k, 2) where other components meet the line q3 = t, kind of the meeting).

    Near the line det(J) = (q3 - t)^m h(q2, q3), h(q2, t) = g(q2) / m!, m the first order whose
    derivative g = d^m det / dq3^m (t) = a cos q2 + b sin q2 + c (kinematics.chains.singular.line_order)
    does not vanish (m = 2 on the seed's node surface d3 = d4, where the two lines merge); the other
    components meet the line where g = 0: q2 = phi +- arccos(-c / N), N = hypot(a, b), phi = atan2(b, a).
    kind: 'transversal' (two simple roots, or none); where ||c| - N| <= TOL_TANGENT N the root is double
    (one point): 'triple' if dh/dq3 vanishes there too (two branches of h = 0 cross on the line, e.g. the
    Puma-like chain), else 'tangent' (a component touches the line: the tangency surfaces of
    docs/validation.md, across which the aspect count changes by one).
    """
    m, (a, b, cc) = line_order(P, t)
    N = np.hypot(a, b)
    if N - abs(cc) < -TOL_TANGENT * N:
        return np.zeros((0, 2)), "transversal"
    phi = np.arctan2(b, a)
    if abs(N - abs(cc)) <= TOL_TANGENT * N:
        q2 = float(wrap_angle(phi + (np.pi if cc > 0 else 0.0)))
        # d^(m+1) det / dq3^(m+1) = (m + 1)! dh/dq3 on the line
        e = np.dot([float(x) for x in P.theta2_form(t, order=m + 1)], [np.cos(q2), np.sin(q2), 1.0])
        return np.array([[q2, t]]), "tangent" if abs(e) > TOL_LINE_ORDER * np.abs(P.C).max() else "triple"
    beta = np.arccos(-cc / N)
    return np.array([[float(wrap_angle(phi + beta)), t], [float(wrap_angle(phi - beta)), t]]), "transversal"


def _loop_crossings(P, L: float, lines: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """(crossings (k, 2) of loops off the lines, (k,) bool: transversal, else degenerate).

    Newton's method on grad det(J) = 0 from a grid of seeds; a critical point with det(J) = 0 is a
    crossing of two branches f g = 0 where the Hessian is indefinite (det H = -(grad f x grad g)^2 < 0);
    a definite one is an extremum of det(J) inside a thin face (e.g. the lens between a line and a loop
    that nearly touches it), not a crossing; det H = 0 is a tangency or a triple point (degenerate), kept.
    Points on a line are left to line_crossings.
    """
    L3 = L**3
    g2, g3 = np.meshgrid(-np.pi + 2 * np.pi * np.arange(_SEEDS_Q2) / _SEEDS_Q2,
                         -np.pi + 2 * np.pi * (np.arange(_SEEDS_Q3) + 0.5) / _SEEDS_Q3, indexing="ij")
    q2, q3 = g2.ravel(), g3.ravel()
    for _ in range(_NEWTON_STEPS):
        g = np.stack([P(q2, q3, d2=1), P(q2, q3, d3=1)], axis=-1)
        H = _hessian(P, q2, q3)
        singular = np.abs(np.linalg.det(H)) <= 1e-300
        H[singular] = np.eye(2)
        step = np.clip(np.linalg.solve(H, g[..., None])[..., 0], -0.2, 0.2)
        q2, q3 = q2 - step[:, 0], q3 - step[:, 1]
    q2, q3 = wrap_angle(q2), wrap_angle(q3)
    ok = (np.hypot(P(q2, q3, d2=1), P(q2, q3, d3=1)) <= TOL_CROSSING * L3) & (np.abs(P(q2, q3)) <= TOL_CROSSING * L3)
    for t in lines:
        ok &= np.abs(wrap_angle(q3 - t)) > TOL_ON_LINE
    detH = np.linalg.det(_hessian(P, q2, q3))
    ok &= detH <= TOL_TRANSVERSAL * L3**2
    out: list[np.ndarray] = []
    transversal: list[bool] = []
    for x, h in zip(np.stack([q2[ok], q3[ok]], axis=-1), detH[ok]):
        if not any(np.abs(wrap_angle(x - y)).max() <= _TOL_SAME for y in out):
            out.append(x)
            transversal.append(bool(h < -TOL_TRANSVERSAL * L3**2))
    return np.array(out).reshape(-1, 2), np.array(transversal, dtype=bool)


def _hessian(P, q2: np.ndarray, q3: np.ndarray) -> np.ndarray:
    """(k, 2, 2) Hessian of det(J) in (q2, q3)."""
    H = np.empty(q2.shape + (2, 2))
    H[:, 0, 0], H[:, 1, 1] = P(q2, q3, d2=2), P(q2, q3, d3=2)
    H[:, 0, 1] = H[:, 1, 0] = P(q2, q3, d2=1, d3=1)
    return H


def _incidences(q: np.ndarray, X: np.ndarray) -> list[tuple[float, int]]:
    """(position along the closed polyline q (m, 2), crossing index) where q passes through a crossing.

    q passes through x at a local minimum of the distance from x to its samples (index i) where x is within
    TOL_PASS times the local step of the segments (i - 1, i) or (i, i + 1) (a component passing near a
    crossing, not through it, is farther). The position is i plus the crossing's projection on the
    neighbouring segments (in (-1/2, 1/2)), so two crossings closer than a sample step keep their order along q.
    """
    nxt = wrap_angle(np.roll(q, -1, axis=0) - q)
    prev = np.roll(nxt, 1, axis=0)
    steps = np.abs(nxt).max(axis=-1)
    local = np.maximum(steps, np.roll(steps, 1))
    tangent = nxt + prev
    out = []
    for v, x in enumerate(X):
        rel = wrap_angle(x - q)
        d = np.abs(rel).max(axis=-1)
        minima = (d <= np.roll(d, 1)) & (d < np.roll(d, -1)) & (d <= 3.0 * local + _TOL_SAME)
        for i in np.flatnonzero(minima):
            gap = min(_segment_distance(rel[i], nxt[i]), _segment_distance(rel[i], -prev[i]))
            if gap > TOL_PASS * local[i] + _TOL_SAME:
                continue
            s = np.dot(rel[i], tangent[i]) / max(np.dot(tangent[i], tangent[i]), 1e-300)
            out.append((float(i + np.clip(s, -0.49, 0.49)), v))
    return sorted(out)


def _segment_distance(rel: np.ndarray, seg: np.ndarray) -> float:
    """Max-norm distance (rad) from the point ``rel`` (2,) to the segment from 0 to ``seg`` (2,)."""
    s = np.clip(np.dot(rel, seg) / max(np.dot(seg, seg), 1e-300), 0.0, 1.0)
    return float(np.abs(rel - s * seg).max())


def _arcs(comp: SingularComponent, X: np.ndarray, n_vertices: int) -> tuple[list[tuple[int, int, np.ndarray]], list]:
    """(edges (u, v, lifted displacement (2,)) of one component, its incidences with the crossings).

    A component without crossing gets its own vertex (index n_vertices) and one loop edge.
    """
    q = comp.q
    steps = wrap_angle(np.roll(q, -1, axis=0) - q)
    inc = _incidences(q, X)
    if not inc:
        return [(n_vertices, n_vertices, steps.sum(axis=0))], inc
    m = len(q)
    cum = np.concatenate([np.zeros((1, 2)), np.cumsum(steps, axis=0)])  # cum[i]: displacement from sample 0 to i
    total = cum[-1]
    edges = []
    for k, (s, u) in enumerate(inc):
        t, v = inc[(k + 1) % len(inc)]
        i, j = int(round(s)), int(round(t))
        forward = k + 1 < len(inc)  # the next incidence comes later along the polyline, else after wrapping
        along = cum[j] - cum[i] if forward else total - (cum[i] - cum[j])
        disp = wrap_angle(q[i % m] - X[u]) + along + wrap_angle(X[v] - q[j % m])
        edges.append((u, v, disp))
    return edges, inc


def count_aspects(chain: object, samples: int = DEFAULT_SAMPLES,
                  components: list[SingularComponent] | None = None) -> int:
    """The number of aspects of ``chain`` (module docstring), from its singular components and crossings.

    ``components``: the chain's singular components if already computed (else sampled with ``samples``).

    Checks. (1) A transversal crossing joins two branches, so the components pass through it exactly twice
    in all (a degenerate one, a tangency or a triple point, at least twice); otherwise a sample step
    too coarse next to it left it unresolved.
    (2) det(J) changes sign across its simple zeros, so the singular set bounds {det(J) > 0} and
    its class in H1(T; Z/2) is zero; disjoint essential loops (all of one primitive class) are
    therefore even in number, and the set is never empty (the reach's maximum is singular). An odd
    count or an empty set means that a loop thinner than the sampling was missed
    (next to a near-singular line). Where a check fails the components are sampled again with 4 and
    16 times the samples.

    Raises
    ------
    DegenerateDesignError
        Two singular lines merge or nearly do (kinematics.chains.singular.merging_lines: the node surface
        d3 = d4 of the seed's family), a component touches a singular line (within TOL_TANGENT: a tangency
        surface), where the count changes, or the checks still fail with 16 times the samples (say so rather than a wrong count).
    """
    c = as_mdh(chain)
    if merging_lines(c):
        raise DegenerateDesignError("two singular lines merge or nearly do (within ~1e-4 rad, e.g. d3 = d4 for the "
                                    "seed's family): the aspect count changes there and is not defined to rounding")
    for factor in (1, 4, 16):
        count, resolved = _count(c, components if factor == 1 else None, samples * factor)
        if resolved:
            return count
    raise DegenerateDesignError("the singular set is not resolved (a crossing not passed twice, no loop, or an odd "
                                "number of essential loops: a loop thinner than the sampling next to a near-line)")


def _count(c, components, samples: int) -> tuple[int, bool]:
    """(faces, the checks hold) from the components (sampled with ``samples`` if None)."""
    components = singular_components(c, samples) if components is None else components
    X, simple = _crossings(c, [float(comp.q[0, 1]) for comp in components if comp.kind == "line"])
    edges: list[tuple[int, int, np.ndarray]] = []
    n_vertices = len(X)
    passes = np.zeros(len(X), dtype=int)
    for comp in components:
        arcs, inc = _arcs(comp, X, n_vertices)
        if arcs[0][0] == n_vertices:
            n_vertices += 1
        edges += arcs
        np.add.at(passes, [v for _, v in inc], 1)
    if not edges:  # the point farthest from axis 1 is singular: an empty singular set was not resolved
        return 1, False
    if np.any(passes < 2) or np.any(simple & (passes != 2)):
        return 0, False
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
