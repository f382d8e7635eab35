"""The arrangement of the singular curves on the (theta2, theta3) torus, and the exact number of aspects.

The singular set of det(J) = d4 (d3 + c3 d4)(s3 d2 + c2 (s3 d3 - c3 r2))
(eq. (1) times d4, :mod:`kinematics.jacobian`) is, for r2 != 0, the union of
(:mod:`kinematics.singularities`)

* S2: theta3 = psi(theta2) = atan2(c2 r2, d2 + c2 d3) and S1 = S2 + pi, two
  disjoint closed curves (they differ by pi everywhere);
* when d3 < d4, the lines L-: theta3 = -a and L+: theta3 = +a,
  a = arccos(-d3/d4) (one line theta3 = pi when d3 = d4).

Every curve is a graph over the theta2 circle, so the arrangement is fixed
by the cyclic order of the curves on each vertical circle theta2 = const and
by the crossings, which are all line x S crossings (S1 and S2 never meet,
the lines never meet each other). They have a closed form: on L (c3, s3) is
fixed, and (c3, s3) = sigma (a, b) / |(a, b)| with a = d2 + c2 d3, b = c2 r2
(sigma = -1 on S1, +1 on S2) gives

    c2 = -d2 s3 / (d3 s3 - r2 c3),     sigma = sign(c3 (d2 + c2 d3) + s3 c2 r2),

a crossing at theta2 = +-arccos(c2) iff |c2| < 1 (|c2| = 1: the line is
tangent to the curve, the surfaces C2, C3, C4; ``docs/validation.md``).

Aspects (connected components of det(J) != 0, times the theta1 circle) are the
faces of this arrangement. They are counted by a sweep over theta2: between
two crossings the k curves cut each vertical circle into k gaps; at a crossing
of the adjacent curves P and Q the gap between them closes, a new one opens
and every other gap continues (the gap whose lower curve is not P or Q keeps
its lower curve, else it keeps its upper curve); the gaps are merged with a
union-find and the sweep closes around the circle. No grid is involved, so an
aspect of any size is counted (also on designs where a raster misses a thin one).
"""

from __future__ import annotations

import functools

import numpy as np

from ._arrays import design_columns
from .angles import wrap_angle
from .errors import DegenerateDesignError, InvalidInputError

__all__ = ["LINE_NAMES", "LineCrossings", "line_crossings", "count_aspects", "normalised_lengths"]

#: The singular lines, in the order of :func:`line_crossings`: theta3 = -a, +a.
LINE_NAMES = ("L-", "L+")


class LineCrossings:
    """Crossings of the singular lines with S1 / S2 for n normalised designs (d2 = 1).

    Attributes (ndarray, leading shape (n, 2), index 0 = L-, 1 = L+)
    ----------
    exists : bool, the line exists (d3 < d4; for d3 = d4 only L+ exists, at theta3 = pi)
    theta3 : float, the line's theta3 (NaN where it does not exist), rad
    crosses : bool, the line crosses a curve (at theta2 = +-theta2)
    theta2 : float in (0, pi), |theta2| of the crossing (NaN if none), rad
    sigma : int, -1 if it crosses S1, +1 if S2 (0 if none)
    """

    def __init__(self, d3: np.ndarray, d4: np.ndarray, r2: np.ndarray):
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = -d3 / d4
            a = np.arccos(np.clip(ratio, -1.0, 1.0))
            exists = np.stack([d3 < d4, d3 <= d4], axis=-1)
            self.exists = exists
            self.theta3 = np.where(exists, np.stack([-a, a], axis=-1), np.nan)
            c3 = ratio[:, None]
            s3 = np.sin(self.theta3)
            c2 = -s3 / (d3[:, None] * s3 - r2[:, None] * c3)
            dot = c3 * (1.0 + c2 * d3[:, None]) + s3 * c2 * r2[:, None]
            self.crosses = exists & (np.abs(c2) < 1.0)
            self.theta2 = np.where(self.crosses, np.arccos(np.clip(c2, -1.0, 1.0)), np.nan)
            self.sigma = np.where(self.crosses, np.where(dot < 0, -1, 1), 0)


def line_crossings(d3, d4, r2) -> LineCrossings:
    """:class:`LineCrossings` of normalised designs (1-D arrays, d2 = 1, r2 != 0)."""
    d3, d4, r2 = normalised_lengths(1.0, d3, d4, r2)
    return LineCrossings(d3, d4, r2)


def normalised_lengths(d2, d3, d4, r2):
    """(d3, d4, r2) / d2 as 1-D arrays; InvalidInputError for a non-finite or non-positive length,
    DegenerateDesignError for r2 = 0 (the public boundary of the batch functions)."""
    d2, d3, d4, r2, valid = design_columns(d2, d3, d4, r2)
    if not all(np.all(np.isfinite(a)) for a in (d2, d3, d4, r2)):
        raise InvalidInputError("d2, d3, d4, r2 must be finite")
    if not np.all(valid):
        raise InvalidInputError("d2, d3 and d4 must be > 0")
    if np.any(r2 == 0):
        raise DegenerateDesignError("r2 = 0 is a non-generic design (S1 and S2 meet)")
    return d3 / d2, d4 / d2, r2 / d2


def _curve_theta3(d3, d4, r2, lines: LineCrossings, theta2: np.ndarray) -> np.ndarray:
    """theta3 of S1, S2, L-, L+ at theta2 (n, m): shape (n, m, 4), NaN for a missing line."""
    c2 = np.cos(theta2)
    psi = np.arctan2(c2 * r2[:, None], 1.0 + c2 * d3[:, None])
    s1 = wrap_angle(psi + np.pi)
    lines_t3 = np.broadcast_to(lines.theta3[:, None, :], theta2.shape + (2,))
    return np.concatenate([s1[..., None], psi[..., None], lines_t3], axis=-1)


@functools.lru_cache(maxsize=4096)
def _faces(orders: tuple[tuple[int, ...], ...], events: tuple[tuple[int, int], ...]) -> int:
    """Faces of an arrangement of graphs over the circle.

    orders[j] : the curves in cyclic order of theta3 on interval j (between
        event j - 1 and event j); events[j] : the pair of curves crossing at
        event j, which leads from interval j to interval j + 1 (mod m).
    """
    m = len(orders)
    parent: dict[tuple[int, int, int], tuple[int, int, int]] = {}

    def find(x):
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    def gaps(j):  # (lower, upper) pairs of consecutive curves, cyclically
        o = orders[j]
        return [(o[i], o[(i + 1) % len(o)]) for i in range(len(o))]

    for j in range(m):
        for g in gaps(j):
            find((j,) + g)
    if m == 1 and not events:
        return len(orders[0])
    for j in range(m):
        nxt = (j + 1) % m
        pq = set(events[j])
        after = gaps(nxt)
        for lower, upper in gaps(j):
            if lower not in pq:
                target = next(g for g in after if g[0] == lower)
            elif upper not in pq:
                target = next(g for g in after if g[1] == upper)
            else:
                continue  # the gap between the crossing curves closes here
            parent[find((j, lower, upper))] = find((nxt,) + target)
    return len({find(x) for x in list(parent)})


def count_aspects(d3, d4, r2) -> np.ndarray:
    """Exact number of aspects of normalised designs (1-D arrays, d2 = 1, r2 != 0).

    Returns ndarray (n,) int: the faces of the arrangement of S1, S2 and the
    singular lines on the torus (module docstring). With no crossing the count
    is the number of curves (2, 3 or 4 annuli).
    """
    d3, d4, r2 = normalised_lengths(1.0, d3, d4, r2)
    n = d3.size
    lines = LineCrossings(d3, d4, r2)
    # events: +-theta2 of every crossing (at most 4), sorted over (-pi, pi)
    t = np.where(lines.crosses, lines.theta2, np.nan)
    ev_t = np.concatenate([-t, t], axis=1)  # (n, 4): L- at -t, L+ at -t, L- at +t, L+ at +t
    ev_line = np.array([2, 3, 2, 3])
    ev_curve = np.concatenate([lines.sigma, lines.sigma], axis=1)  # -1 -> S1 (0), +1 -> S2 (1)
    key_t = np.where(np.isnan(ev_t), np.inf, ev_t)
    order = np.argsort(key_t, axis=1, kind="stable")
    ev_sorted = np.take_along_axis(key_t, order, axis=1)
    m = np.count_nonzero(np.isfinite(ev_sorted), axis=1)
    # interval midpoints: between consecutive events, and the wrapped one first
    first = ev_sorted[:, :1]
    last = np.take_along_axis(ev_sorted, np.maximum(m - 1, 0)[:, None], axis=1)
    wrap_mid = np.where(m[:, None] > 0, 0.5 * (last + first + 2 * np.pi) - 2 * np.pi, np.pi / 2)
    mids = np.concatenate([wrap_mid, 0.5 * (ev_sorted[:, :-1] + ev_sorted[:, 1:])], axis=1)
    mids = np.where(np.isfinite(mids), mids, 0.0)
    t3 = _curve_theta3(d3, d4, r2, lines, mids)  # (n, 4, 4): interval, curve
    present = np.concatenate([np.ones((n, 2), bool), lines.exists], axis=1)
    key = np.where(present[:, None, :], (t3 - t3[..., :1]) % (2 * np.pi), np.inf)
    cyc = np.argsort(key, axis=-1, kind="stable")  # cyclic order starting at S1
    k = np.count_nonzero(present, axis=1)
    pair_a = np.take_along_axis(np.broadcast_to(ev_line, (n, 4)), order, axis=1)
    pair_b = np.take_along_axis(np.where(ev_curve < 0, 0, 1), order, axis=1)
    code = np.concatenate([k[:, None], m[:, None], cyc.reshape(n, -1), pair_a, pair_b], axis=1)
    uniq, inverse = np.unique(code, axis=0, return_inverse=True)
    counts = np.empty(uniq.shape[0], dtype=int)
    for u, row in enumerate(uniq):
        kk, mm = int(row[0]), int(row[1])
        cy = row[2:18].reshape(4, 4)
        orders = tuple(tuple(int(c) for c in cy[j, :kk]) for j in range(max(mm, 1)))
        events = tuple((int(row[18 + j]), int(row[22 + j])) for j in range(mm))
        counts[u] = _faces(orders, events)
    return counts[inverse.ravel()]
