"""Aspects inside a joint-limit box: the connected components of the regular set det(J) != 0 inside the box.

The box is ``B = I1 x I2 x I3`` with ``I_j = [lo_j, hi_j]`` for a limited joint (a real interval: no wrap across
its ends; an interval wider than 2 pi holds several representatives q_j + 2 pi k of one configuration, and each is
its own point of B) and ``I_j`` the circle for a free joint (:class:`kinematics.manipulator.JointLimits`).

Joint 1 never splits an aspect. A rotation about axis 1 moves the whole arm rigidly, so det(J) does not depend on
q1 (the torus labelling of :mod:`planning.aspects` uses the same fact). The regular set inside B is therefore
``I1 x R``, with R the regular set of the (q2, q3) box ``I2 x I3``; I1 (an interval or the circle) is connected,
so the components of the regular set in B are exactly ``I1 x C`` for the components C of R. The box aspects are
labelled on a (q2, q3) grid only, and joint 1's limits change nothing but whether q1 is inside.

The grid labelling is that of :mod:`planning.aspects` (read its module docstring), on the box:

* axis of a free joint: ``n`` points ``-pi + i 2 pi / n`` (``n`` = ``resolution``), periodic (edges across the
  seam q = +-pi are tested); axis of a limited joint: ``m + 1`` points ``lo + i (hi - lo) / m`` with
  ``m = max(MIN_INTERVALS, ceil((hi - lo) / (2 pi / n)))`` (so the step is never coarser than the torus
  grid's, and both ends are grid points), not periodic (no edge from hi back to lo);
* a grid point is *safe* when ``s det > B``, ``B = max_axis M2(h_axis) / 8 + tol`` (M2: the second-derivative
  bound of :func:`kinematics.det_form.derivative_bound` over one step of that axis, tol:
  :func:`kinematics.det_form.rounding_allowance` at the largest |q| of the grid); the safe points of each sign are
  labelled 4-connected (their edges are certified by the interpolation bound); the edges touching a non-safe
  point, and the seam edges of a free axis, are added where the bound certifies them; neck merges (points a
  diagonal or two steps apart, never across a limited joint's ends) where :func:`planning.certify.certify_segments`
  certifies the straight segment. Every merge is certified, so a grid component is a subset of one box aspect:
  the labelling never joins two box aspects. Points no certified edge reaches are label 0 (unresolved).

:meth:`BoxAspects.aspect_of` labels configurations: the configuration is mapped into the box
(:func:`kinematics.manipulator.into_limits`; a value already inside is kept as it is, so each lift given is labelled
as itself), then given the label of a grid point of the same sign of det(J) joined to it by a certified segment
(inside the box, which is convex); -1 for a configuration outside the box or with NaN, 0 unresolved.
:func:`box_lifts` gives every representative of configurations inside the box.

Everything is decided from the model's det(J) terms and the limits (the bounds above); the grid resolution is
:data:`planning.aspects.DEFAULT_RESOLUTION` unless told otherwise.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from kinematics.angles import wrap_angle
from kinematics.det_form import derivative_bound, rounding_allowance
from kinematics.errors import InvalidInputError
from kinematics.manipulator import TOL_LIMITS, JointLimits, into_limits, limits_pairs
from kinematics.validation import as_integer

from .aspects import DEFAULT_RESOLUTION, _edges, _numbered
from .certify import certify_segments
from .model import PlanningModel, as_model

__all__ = ["BoxAspects", "box_aspects", "box_lifts", "MIN_INTERVALS", "MAX_TURNS"]

#: Fewest grid intervals along a limited joint's interval (a narrow interval still gets a fine grid).
MIN_INTERVALS = 16
#: Widest limited interval labelled, in turns (2 pi): a wider one is refused (the grid would grow without bound).
MAX_TURNS = 4
#: Search radius (grid steps) of :meth:`BoxAspects.aspect_of` for a certified neighbour (as the torus labeller).
_SEARCH_RADIUS = 4
#: Bisection depths: neck segments (as the torus labelling) and a configuration's segment to the grid.
_NECK_DEPTH, _POINT_DEPTH = 16, 24
_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class BoxAspects:
    """The aspects inside a joint-limit box on its (q2, q3) grid (module docstring).

    model : PlanningModel; limits : JointLimits or None (None: the torus, every joint free)
    axes : (q2 grid (m2,), q3 grid (m3,)) rad; periodic : (bool, bool), True for a free joint
    steps : (h2, h3) rad, grid steps
    labels : ndarray (m2, m3) int, 1..count, 0 unresolved; signs : ndarray (count + 1,) int, sign of det per label
    count : int, the number of box aspects; unresolved : int, grid points with label 0; neck_merges : int
    """

    model: PlanningModel
    limits: JointLimits | None
    axes: tuple
    periodic: tuple
    steps: tuple
    labels: np.ndarray
    signs: np.ndarray
    count: int
    unresolved: int
    neck_merges: int

    def aspect_of(self, q: object) -> np.ndarray:
        """Box-aspect label of configurations q (..., 3) rad (module docstring): 1..count, 0 unresolved, -1 outside
        the box or NaN. Shape (...)."""
        q = np.asarray(q, dtype=float)
        if q.ndim == 0 or q.shape[-1] != 3:
            raise InvalidInputError(f"q must have shape (..., 3), got shape {q.shape}")
        shape = q.shape[:-1]
        q, inside = into_limits(q.reshape(-1, 3), self.limits)
        out = np.where(inside, 0, -1)
        s = np.zeros(q.shape[0], dtype=int)
        s[inside] = np.sign(self.model.det(q[inside])).astype(int)
        t = np.stack([self._coordinate(np.where(inside, q[:, 1 + a], 0.0), a) for a in (0, 1)], axis=-1)
        base = np.floor(t).astype(int)  # the lower-left grid point of q's cell (rows outside: unused)
        base = np.stack([self._clip_base(base[:, a], a) for a in (0, 1)], axis=-1)
        todo = np.flatnonzero(inside & (s != 0))
        offsets = [(i, j) for i in range(-_SEARCH_RADIUS + 1, _SEARCH_RADIUS + 1)
                   for j in range(-_SEARCH_RADIUS + 1, _SEARCH_RADIUS + 1)]
        for oi, oj in sorted(offsets, key=lambda o: (o[0] - 0.5) ** 2 + (o[1] - 0.5) ** 2):
            if todo.size == 0:
                break
            gi, valid_i = self._grid_index(base[todo, 0] + oi, 0)
            gj, valid_j = self._grid_index(base[todo, 1] + oj, 1)
            lab = np.where(valid_i & valid_j, self.labels[gi, gj], 0)
            cand = (lab != 0) & (self.signs[lab] == s[todo])
            if not np.any(cand):
                continue
            sel = todo[cand]
            g = q[sel].copy()
            g[:, 1] = self._grid_point(q[sel, 1], t[sel, 0], base[sel, 0] + oi, 0)
            g[:, 2] = self._grid_point(q[sel, 2], t[sel, 1], base[sel, 1] + oj, 1)
            cert = certify_segments(self.model, q[sel], g, s[sel], max_depth=_POINT_DEPTH)
            ok = sel[cert.certified]
            out[ok] = lab[cand][cert.certified]
            todo = np.setdiff1d(todo, ok, assume_unique=True)
        return out.reshape(shape)

    def _coordinate(self, v: np.ndarray, a: int) -> np.ndarray:
        """Grid coordinate (in steps from the first grid point) of joint values v along axis a."""
        h = self.steps[a]
        if self.periodic[a]:
            return (wrap_angle(v) + np.pi) / h
        return (v - self.axes[a][0]) / h if h > 0 else np.zeros_like(v)

    def _clip_base(self, b: np.ndarray, a: int) -> np.ndarray:
        return b if self.periodic[a] else np.clip(b, 0, max(self.axes[a].size - 2, 0))

    def _grid_index(self, i: np.ndarray, a: int) -> tuple[np.ndarray, np.ndarray]:
        """(grid index, valid): periodic axes wrap, limited axes have no point beyond their ends."""
        m = self.axes[a].size
        if self.periodic[a]:
            return i % m, np.ones(i.shape, dtype=bool)
        valid = (i >= 0) & (i < m)
        return np.clip(i, 0, m - 1), valid

    def _grid_point(self, v: np.ndarray, t: np.ndarray, i: np.ndarray, a: int) -> np.ndarray:
        """The grid value of index i along axis a, as the copy nearest v on a periodic axis."""
        if self.periodic[a]:
            return v + (i - t) * self.steps[a]
        return self.axes[a][i]

    def as_dict(self) -> dict:
        """JSON summary: the box, the count, the signs and sizes of the box aspects, the grid."""
        sizes = np.bincount(self.labels.ravel(), minlength=self.count + 1) / max(self.labels.size, 1)
        return {"box": limits_pairs(self.limits), "aspects": int(self.count),
                "signs": [int(x) for x in self.signs[1:]], "sizes": [round(float(x), 6) for x in sizes[1:]],
                "grid": [int(self.axes[0].size), int(self.axes[1].size)], "unresolved_points": int(self.unresolved)}


def _axis(limits: JointLimits | None, j: int, n: int) -> tuple[np.ndarray, bool, float]:
    """(grid (m,), periodic, step) of joint j (module docstring)."""
    if limits is None or np.isinf(limits.lower[j]):
        h = _TWO_PI / n
        return -np.pi + h * np.arange(n), True, h
    lo, hi = float(limits.lower[j]), float(limits.upper[j])
    if hi - lo > MAX_TURNS * _TWO_PI + TOL_LIMITS:
        raise InvalidInputError(f"joint {j + 1}'s limits [{lo:g}, {hi:g}] span more than {MAX_TURNS} turns: the box "
                                "aspects are not labelled")
    m = max(MIN_INTERVALS, int(np.ceil((hi - lo) / (_TWO_PI / n))))
    return lo + (hi - lo) * np.arange(m + 1) / m, False, (hi - lo) / m


def _neck_candidates(S, group_grid, axes, periodic, steps):
    """Same-sign grid points a diagonal or two steps apart in different groups (never across a limited joint's
    ends): (a (k, 3), b (k, 3), sign (k,), flat index of a, flat index of b)."""
    m2, m3 = S.shape
    i_all, j_all = np.meshgrid(np.arange(m2), np.arange(m3), indexing="ij")
    out = [[], [], [], [], []]
    for di, dj in ((1, 1), (1, -1), (2, 0), (0, 2)):
        i2, j2 = i_all + di, j_all + dj
        inside = np.ones(S.shape, dtype=bool)
        if not periodic[0]:
            inside &= i2 < m2
        if not periodic[1]:
            inside &= (j2 >= 0) & (j2 < m3)
        i2, j2 = i2 % m2, j2 % m3
        m = inside & (S != 0) & (S == S[i2, j2]) & (group_grid != group_grid[i2, j2]) & (group_grid[i2, j2] >= 0)
        ii, jj = np.nonzero(m)
        a = np.stack([np.zeros(ii.size), axes[0][ii], axes[1][jj]], axis=-1)
        b = np.stack([np.zeros(ii.size),
                      axes[0][ii] + di * steps[0] if periodic[0] else axes[0][i2[ii, jj]],
                      axes[1][jj] + dj * steps[1] if periodic[1] else axes[1][j2[ii, jj]]], axis=-1)
        for lst, v in zip(out, (a, b, S[ii, jj], ii * m3 + jj, i2[ii, jj] * m3 + j2[ii, jj])):
            lst.append(v)
    return tuple(np.concatenate(v) for v in out)


def _graph_edges(S, SD, B, safe, node, periodic):
    """(rows, cols) of the certified 4-edges the safe components' labels do not hold (module docstring)."""
    unsafe = (~safe) & (S != 0)
    rows, cols = [], []
    for axis in (0, 1):
        ok = _edges(SD, S, B[axis], axis)
        last = [slice(None), slice(None)]
        last[axis] = -1
        seam = np.zeros(S.shape, dtype=bool)
        seam[tuple(last)] = True
        if not periodic[axis]:
            ok &= ~seam  # no edge from a limited joint's upper end back to its lower end
        keep = ok & ((seam & periodic[axis]) | unsafe | np.roll(unsafe, -1, axis=axis))
        rows.append(node[keep])
        cols.append(np.roll(node, -1, axis=axis)[keep])
    return np.concatenate(rows), np.concatenate(cols)


@functools.lru_cache(maxsize=32)
def _label(model: PlanningModel, limits: JointLimits | None, n: int) -> BoxAspects:
    (ax2, p2, h2), (ax3, p3, h3) = _axis(limits, 1, n), _axis(limits, 2, n)
    T2, T3 = np.meshgrid(ax2, ax3, indexing="ij")
    D = model.det(np.stack([np.zeros_like(T2), T2, T3], axis=-1))
    S = np.sign(D).astype(int)
    tol = rounding_allowance(model.terms, float(max(np.abs(ax2).max(), np.abs(ax3).max())))
    B = [float(derivative_bound(model.terms, [h2, 0.0])) / 8 + tol, float(derivative_bound(model.terms, [0.0, h3])) / 8 + tol]
    SD = S * D
    safe = (S != 0) & (SD > max(B))
    lab_pos, n_pos = ndimage.label(safe & (S > 0))
    lab_neg, n_neg = ndimage.label(safe & (S < 0))
    n_safe = n_pos + n_neg
    node = np.where(lab_pos > 0, lab_pos, np.where(lab_neg > 0, lab_neg + n_pos, 0))
    unsafe = (~safe) & (S != 0)
    node[unsafe] = n_safe + 1 + np.arange(np.count_nonzero(unsafe))
    n_nodes = n_safe + 1 + np.count_nonzero(unsafe)
    r, c = _graph_edges(S, SD, B, safe, node, (p2, p3))
    _, group = connected_components(coo_matrix((np.ones(r.size), (r, c)), shape=(n_nodes, n_nodes)), directed=False)
    a, b, sa, fa, fb = _neck_candidates(S, np.where(S != 0, group[node], -1), (ax2, ax3), (p2, p3), (h2, h3))
    merges = 0
    if sa.size:
        nr, nc = node.ravel()[fa], node.ravel()[fb]
        key = np.minimum(group[nr], group[nc]) * n_nodes + np.maximum(group[nr], group[nc])
        order = np.argsort(key, kind="stable")
        rank = np.arange(order.size) - np.searchsorted(key[order], key[order])
        pick = order[rank < 8]  # one certified segment per pair of groups merges them; test up to 8 per pair
        good = pick[certify_segments(model, a[pick], b[pick], sa[pick], max_depth=_NECK_DEPTH).certified]
        merges = int(np.unique(key[good]).size)
        r, c = np.concatenate([r, nr[good]]), np.concatenate([c, nc[good]])
        _, group = connected_components(coo_matrix((np.ones(r.size), (r, c)), shape=(n_nodes, n_nodes)),
                                        directed=False)
    labels, count, signs, _ = _numbered(group, node, S, n_safe)
    for arr in (ax2, ax3, labels, signs):
        arr.flags.writeable = False
    return BoxAspects(model=model, limits=limits, axes=(ax2, ax3), periodic=(p2, p3), steps=(h2, h3), labels=labels,
                      signs=signs, count=count, unresolved=int(np.count_nonzero(labels == 0)), neck_merges=merges)


def box_aspects(system: object, limits: JointLimits | None, resolution: int = DEFAULT_RESOLUTION) -> BoxAspects:
    """The aspects of ``system`` inside the box of ``limits`` (module docstring; cached per model, box, resolution).

    Parameters
    ----------
    system : Design (r2 != 0), chain, or its PlanningModel (:mod:`planning.model`)
    limits : JointLimits, or None for the torus (every joint free)
    resolution : int >= 16, grid points per free axis; the step bound of a limited axis (2 pi / resolution)

    Raises
    ------
    DegenerateDesignError where :func:`planning.aspects.label_aspects` does; InvalidInputError for a bad
    resolution, limits that are not a JointLimits, or a limited interval wider than :data:`MAX_TURNS` turns.
    """
    model = as_model(system)
    model.require_generic()
    if limits is not None and not isinstance(limits, JointLimits):
        raise InvalidInputError(f"limits must be a JointLimits or None, got {type(limits).__name__}")
    return _label(model, _LimitsKey.of(limits), as_integer("resolution", resolution, minimum=16))


def box_lifts(q: object, limits: JointLimits | None) -> np.ndarray:
    """Every representative inside the box of configurations q (..., 3) rad: (..., L, 3), NaN-padded at the end.

    A limited joint of width w has up to ``floor(w / 2 pi) + 1`` representatives ``q_j + 2 pi k`` within
    [lo - TOL_LIMITS, hi + TOL_LIMITS]; L is the product over the joints (1 for a free joint). The rows are in
    increasing k (joint 1 slowest); a value already inside is one of them as it is (k = 0); a configuration outside
    the box, or with NaN, gives only NaN rows.
    """
    q = np.asarray(q, dtype=float)
    mapped, inside = into_limits(q, limits)
    mapped = np.where(inside[..., None], mapped, np.nan)
    if limits is None:
        return mapped[..., None, :]
    width = np.where(np.isfinite(limits.lower), limits.upper - limits.lower, 0.0)
    most = [int(np.floor((w + 2 * TOL_LIMITS) / _TWO_PI)) + 1 for w in width]  # representatives per joint, at most
    turns = [np.arange(-k + 1, k) for k in most]
    K = np.stack(np.meshgrid(*turns, indexing="ij"), axis=-1).reshape(-1, 3) * _TWO_PI  # (L', 3)
    lifts = mapped[..., None, :] + K
    with np.errstate(invalid="ignore"):
        ok = np.all(~np.isfinite(limits.lower) | ((lifts >= limits.lower - TOL_LIMITS)
                                                    & (lifts <= limits.upper + TOL_LIMITS)), axis=-1)
    order = np.argsort(~ok, axis=-1, kind="stable")[..., :int(np.prod(most))]
    lifts = np.take_along_axis(np.where(ok[..., None], lifts, np.nan), order[..., None], axis=-2)
    return lifts


class _LimitsKey(JointLimits):
    """JointLimits hashable by value (the cache key of :func:`_label`)."""

    @classmethod
    def of(cls, limits: JointLimits | None):
        return None if limits is None else cls(lower=limits.lower, upper=limits.upper)

    def __hash__(self) -> int:
        return hash((tuple(self.lower.tolist()), tuple(self.upper.tolist())))

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, JointLimits) and np.array_equal(self.lower, other.lower)
                and np.array_equal(self.upper, other.upper))
