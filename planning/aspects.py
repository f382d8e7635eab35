"""Aspects: the connected components of {det J > 0} and {det J < 0} in joint space.

det(J) does not depend on theta1 (eq. (1)), so the aspects are products of
the theta1 circle with the components of the nonsingular set on the torus
(theta2, theta3) in [-pi, pi)^2. This module labels them on an n x n grid.

Why the grid labelling is right
-------------------------------
The singular set is exactly the zero set of det; two points lie in the same
aspect iff a path joins them along which det keeps its (strict) sign. The
grid labelling only ever joins two grid points by a *certified* straight
edge, so it never merges two aspects:

1. Every grid point gets the sign of det there (computed exactly, not
   interpolated). A point is *safe* when ``s det > B + tol`` with
   ``B = max(M2(h e2), M2(h e3)) / 8`` the interpolation bound of
   :mod:`kinematics.det_form` for one grid step ``h = 2 pi / n`` (``M2`` bounds the
   second derivative of det along a step, from its trigonometric
   coefficients). Between two 4-adjacent safe points of one sign the bound
   (LB) of :mod:`planning.certify` proves det keeps its sign on the edge.
2. ``scipy.ndimage.label`` (4-connectivity) labels the safe points of each
   sign; components are therefore subsets of aspects.
3. The periodic wrap-around: edges across the seams theta2 = +-pi and
   theta3 = +-pi, and every edge touching a non-safe point, are added as
   graph edges when the same bound certifies them edge by edge (a point next
   to the zero set certifies as soon as its distance to it exceeds a small
   fraction of h, because the bound is quadratic in h). The components of
   that graph (``scipy.sparse.csgraph.connected_components``) are merged.
4. Necks: where two zero curves cross or come close, det has a saddle and a
   one-pixel neck of an aspect may have no certified 4-edge. Components of one
   sign that face each other across such a spot (grid points one diagonal or
   two steps apart) are merged when the straight segment between them is
   certified by adaptive bisection (:func:`planning.certify.certify_segments`).

Points that no certified edge reaches (a fraction of a pixel around a
crossing point of two singular curves, or exactly on det = 0) get label 0,
"unresolved"; ``AspectMap.unresolved`` counts them. What the grid cannot
prove is a *separation*: an aspect whose only connection is narrower than the
bisection can certify would be split in two. The singular set of these
manipulators is a union of at most four smooth closed curves (S1, S2 and the
lines theta3 = +-arccos(-d3/d4)), so such necks exist only within a pixel of
a tangency (a design on a separating surface C2, C3 or C4); the tests compare
the counts at several resolutions. For a generic chain (:mod:`planning.mdh_model`)
the same labelling runs on its exact det(J) terms; the exact count of
:func:`kinematics.chains.count_aspects` is reported beside it by the oracle.

:meth:`AspectMap.aspect_of` classifies arbitrary configurations the same way:
exact sign of det at q, then the label of a nearby labelled grid point of the
same sign joined to q by a certified segment (so points arbitrarily close to
the singular set, e.g. near a cusp, are classified correctly).
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from kinematics._arrays import as_triples
from kinematics.angles import wrap_angle
from kinematics.det_form import derivative_bound, rounding_allowance
from kinematics.validation import as_integer

from .certify import certify_segments
from .model import PlanningModel, as_model

__all__ = ["AspectMap", "label_aspects", "DEFAULT_RESOLUTION"]

log = logging.getLogger(__name__)

#: Grid points per axis of the (theta2, theta3) torus.
DEFAULT_RESOLUTION = 256
#: Search radius (grid steps) of :meth:`AspectMap.aspect_of` for a certified neighbour.
_SEARCH_RADIUS = 4


@dataclass(frozen=True, eq=False)
class AspectMap:
    """Aspects of a design on the (theta2, theta3) torus grid.

    Attributes
    ----------
    model : PlanningModel (:mod:`planning.model`); ``design`` is its system (the Design or chain)
    resolution : int, n grid points per axis
    theta : ndarray (n,), grid angles -pi + i 2 pi / n (rad), for theta2 (axis 0) and theta3 (axis 1)
    labels : ndarray (n, n) int, aspect label of grid point (theta2_i, theta3_j);
        1..count, 0 = unresolved (on or within a fraction of a pixel of det = 0)
    signs : ndarray (count + 1,) int, sign of det on each label (signs[0] = 0), so
        ``signs[labels]`` is the sign grid
    count : int, number of aspects
    sizes : ndarray (count + 1,) float, fraction of the torus covered by each label
    unresolved : int, grid points with label 0
    neck_merges : int, merges made by certified segments across necks (step 4)
    """

    model: PlanningModel
    resolution: int
    theta: np.ndarray
    labels: np.ndarray
    signs: np.ndarray
    count: int
    sizes: np.ndarray
    unresolved: int
    neck_merges: int

    @property
    def design(self):
        """The Design or chain (MDH form) labelled."""
        return self.model.system

    @property
    def step(self) -> float:
        return 2 * np.pi / self.resolution

    def aspect_of(self, q: object) -> np.ndarray:
        """Aspect label of configurations q (..., 3) rad (theta1 ignored); 0 if unresolved.

        The label is that of a labelled grid point of the same sign joined to q
        by a certified straight segment (module docstring).
        """
        q = as_triples("q", q)
        shape = q.shape[:-1]
        q = q.reshape(-1, 3)
        n, h = self.resolution, self.step
        s = np.sign(self.model.det(q)).astype(int)
        out = np.zeros(q.shape[0], dtype=int)
        t = wrap_angle(q[:, 1:])
        base = np.floor((t + np.pi) / h).astype(int)  # lower-left grid point of q's cell
        frac = (t + np.pi) / h - base
        todo = np.flatnonzero(s != 0)
        offsets = [(i, j) for i in range(-_SEARCH_RADIUS + 1, _SEARCH_RADIUS + 1)
                   for j in range(-_SEARCH_RADIUS + 1, _SEARCH_RADIUS + 1)]
        for oi, oj in sorted(offsets, key=lambda o: (o[0] - 0.5) ** 2 + (o[1] - 0.5) ** 2):
            if todo.size == 0:
                break
            gi, gj = (base[todo, 0] + oi) % n, (base[todo, 1] + oj) % n
            lab = self.labels[gi, gj]
            cand = (lab != 0) & (self.signs[lab] == s[todo])
            if not np.any(cand):
                continue
            sel = todo[cand]
            # grid point as the nearest copy to q (unwrapped): q + (offset - frac) h
            g = q[sel].copy()
            g[:, 1] = q[sel, 1] + (oi - frac[sel, 0]) * h
            g[:, 2] = q[sel, 2] + (oj - frac[sel, 1]) * h
            cert = certify_segments(self.model, q[sel], g, s[sel], max_depth=24)
            ok = sel[cert.certified]
            out[ok] = lab[cand][cert.certified]
            todo = np.setdiff1d(todo, ok, assume_unique=True)
        return out.reshape(shape)

    def as_dict(self) -> dict:
        """Summary for JSON output."""
        return {
            "count": int(self.count),
            "signs": [int(x) for x in self.signs[1:]],
            "sizes": [round(float(x), 6) for x in self.sizes[1:]],
            "resolution": int(self.resolution),
            "unresolved_points": int(self.unresolved),
        }


def _edges(SD: np.ndarray, S: np.ndarray, bound: float, axis: int) -> np.ndarray:
    """Certified 4-edges along ``axis`` (with wrap-around): boolean mask on the first end. ``SD`` is S * D (the
    rolled product is the product of the rolled factors, element for element)."""
    return (S != 0) & (S == np.roll(S, -1, axis=axis)) & (np.minimum(SD, np.roll(SD, -1, axis=axis)) > bound)


def _seam_and_unsafe_edges(S, SD, B, unsafe_ij, node, n):
    """(rows, cols): the certified 4-edges (with wrap-around) that leave a safe component: those across
    the seams and those touching a non-safe point (module docstring, step 3). An edge between two safe
    points of one sign inside the grid needs no test: ``ndimage.label`` joined them already."""
    ui, uj = unsafe_ij
    seam = np.arange(n)
    rows, cols = [], []
    for axis in (0, 1):
        last = np.full(n, n - 1)
        if axis == 0:
            i = np.concatenate([ui, (ui - 1) % n, last])
            j = np.concatenate([uj, uj, seam])
            i2, j2 = (i + 1) % n, j
        else:
            i = np.concatenate([ui, ui, seam])
            j = np.concatenate([uj, (uj - 1) % n, last])
            i2, j2 = i, (j + 1) % n
        s1 = S[i, j]
        ok = (s1 != 0) & (s1 == S[i2, j2]) & (np.minimum(SD[i, j], SD[i2, j2]) > B[axis])
        rows.append(node[i[ok], j[ok]])
        cols.append(node[i2[ok], j2[ok]])
    return np.concatenate(rows), np.concatenate(cols)


def _wrapped(X: np.ndarray) -> np.ndarray:
    """X (n, n) extended periodically to rows 0..n+1 and columns -1..n+1, shape (n + 2, n + 3): the neighbour
    at offset (di, dj) of every grid point is the view ``X[di : di + n, 1 + dj : 1 + dj + n]`` (no copy)."""
    return np.pad(X, ((0, 2), (1, 2)), mode="wrap")


def _numbered(group: np.ndarray, node: np.ndarray, S: np.ndarray, n_safe: int) -> tuple:
    """(labels (n, n), count, signs (count + 1,), sizes (count + 1,)): the graph's groups that contain a safe
    component are the aspects, numbered in order of their first grid point (row-major, for stable labels); the
    rest is unresolved (label 0). (The few aspect groups are found one by one: no sort of the whole grid.)"""
    aspect_groups = np.unique(group[1 : n_safe + 1])
    gg = np.take(group, node).ravel()  # a copy: the group of every grid point, -1 where det = 0
    gg[S.ravel() == 0] = -1
    # every grid point of an aspect group is resolved: its first one is the first index where gg equals it
    first = np.array([int(np.argmax(gg == g)) for g in aspect_groups], dtype=np.intp)
    order = np.argsort(first)
    mapping = np.zeros(group.max() + 2, dtype=int)  # the last entry (gg = -1) and groups without a safe part: 0
    mapping[aspect_groups[order]] = np.arange(1, aspect_groups.size + 1)
    labels = np.take(mapping, gg).reshape(S.shape)
    count = int(aspect_groups.size)
    signs = np.zeros(count + 1, dtype=int)
    signs[1:] = S.ravel()[first[order]]  # one sign per group: its edges join points of one sign only
    sizes = np.bincount(labels.ravel(), minlength=count + 1) / labels.size
    return labels, count, signs, sizes


@functools.lru_cache(maxsize=64)
def _label(model: PlanningModel, n: int) -> AspectMap:
    h = 2 * np.pi / n
    theta = -np.pi + h * np.arange(n)
    D = model.det_grid(theta)
    S = np.sign(D).astype(np.int8)  # int8: the grid's rolls and comparisons move 8 times fewer bytes
    tol = rounding_allowance(model.terms, np.pi)
    B = [float(derivative_bound(model.terms, [h, 0.0])) / 8 + tol,
         float(derivative_bound(model.terms, [0.0, h])) / 8 + tol]
    SD = np.abs(D)  # s det: S * D (for D = 0 both are zero)
    safe = (S != 0) & (SD > max(B))
    lab_pos, n_pos = ndimage.label(safe & (S > 0))
    lab_neg, n_neg = ndimage.label(safe & (S < 0))
    lab_neg[lab_neg > 0] += n_pos
    node = lab_pos + lab_neg  # the safe components 1..n_safe (disjoint supports)
    n_safe = n_pos + n_neg
    # graph nodes: safe components 1..n_safe, then one node per non-safe nonzero grid point (row-major)
    unsafe_ij = np.divmod(np.flatnonzero((~safe) & (S != 0)), n)  # row-major, as np.nonzero
    n_unsafe = unsafe_ij[0].size
    node[unsafe_ij] = n_safe + 1 + np.arange(n_unsafe)
    n_nodes = n_safe + 1 + n_unsafe
    r, c = _seam_and_unsafe_edges(S, SD, B, unsafe_ij, node, n)
    # neck merges: same-sign points a diagonal or two steps apart in different groups
    g = coo_matrix((np.ones(r.size), (r, c)), shape=(n_nodes, n_nodes))
    _, group = connected_components(g, directed=False)
    group_grid = np.take(group, node)
    group_grid[S == 0] = -1
    neck_r, neck_c, merges = [], [], 0
    cand_a, cand_b, cand_s = [], [], []
    Gw, Sw, nonzero = _wrapped(group_grid), _wrapped(S), S != 0
    for di, dj in ((1, 1), (1, -1), (2, 0), (0, 2)):
        view = (slice(di, di + n), slice(1 + dj, 1 + dj + n))  # the point (i + di, j + dj) of every (i, j)
        m = nonzero & (S == Sw[view]) & (group_grid != Gw[view])  # same nonzero sign: the other is >= 0 too
        ii, jj = np.divmod(np.flatnonzero(m), n)  # row-major, as np.nonzero (a few times faster)
        if ii.size:
            a = np.stack([np.zeros(ii.size), theta[ii], theta[jj]], axis=-1)
            b = a + np.array([0.0, di * h, dj * h])
            cand_a.append(a)
            cand_b.append(b)
            cand_s.append(S[ii, jj].astype(int))  # the grid's sign (a fresh evaluation could round 0 differently)
            neck_r.append(node[ii, jj])
            neck_c.append(node[(ii + di) % n, (jj + dj) % n])
    if cand_a:
        a, b, sa = np.concatenate(cand_a), np.concatenate(cand_b), np.concatenate(cand_s)
        nr, nc = np.concatenate(neck_r), np.concatenate(neck_c)
        # one test per pair of groups is enough to merge; test up to 8 per pair
        key = np.minimum(group[nr], group[nc]) * n_nodes + np.maximum(group[nr], group[nc])
        order = np.argsort(key, kind="stable")
        rank = np.arange(order.size) - np.searchsorted(key[order], key[order])
        pick = order[rank < 8]
        cert = certify_segments(model, a[pick], b[pick], sa[pick], max_depth=16)
        good = pick[cert.certified]
        merges = int(np.unique(key[good]).size)
        # the groups the certified necks join: the components of the graph of groups (the same partition
        # of the nodes as the whole graph with the neck edges added, on far fewer nodes)
        n_groups = int(group.max()) + 1
        g = coo_matrix((np.ones(good.size), (group[nr[good]], group[nc[good]])), shape=(n_groups, n_groups))
        group = connected_components(g, directed=False)[1][group]
    labels, count, signs, sizes = _numbered(group, node, S, n_safe)
    unresolved = int(np.count_nonzero(labels == 0))
    if unresolved:
        log.debug("label_aspects(%s, %d): %d unresolved grid points", model, n, unresolved)
    for arr in (theta, labels, signs, sizes):
        arr.flags.writeable = False
    return AspectMap(model=model, resolution=n, theta=theta, labels=labels, signs=signs, count=count,
                     sizes=sizes, unresolved=unresolved, neck_merges=merges)


def label_aspects(design: object, resolution: int = DEFAULT_RESOLUTION) -> AspectMap:
    """Label the aspects of ``design`` on a ``resolution`` x ``resolution`` torus grid.

    Parameters
    ----------
    design : Design (r2 != 0) or chain (MDHChain | DHChain | POEChain; :mod:`planning.model`)
    resolution : int >= 16, grid points per axis (step 2 pi / resolution rad)

    Returns
    -------
    AspectMap (cached per design and resolution; its arrays are read-only)

    Raises
    ------
    DegenerateDesignError for r2 = 0; InvalidInputError for a bad resolution.
    """
    model = as_model(design)
    model.require_generic()
    return _label(model, as_integer("resolution", resolution, minimum=16))
