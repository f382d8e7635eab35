"""A proof that two configurations of one sign of det(J) lie in different aspects.

The aspect labelling (:mod:`planning.aspects`) never merges two aspects, but it cannot prove a separation: an
aspect whose only connection is narrower than its certified edges would be split in two. This module proves
separations instead, from the same grid and the same bound on det(J):

* the cell ``[theta_i, theta_i+1] x [theta_j, theta_j+1]`` of the ``n x n`` torus grid (step ``h = 2 pi / n``)
  can hold a point with ``s det > 0`` only if ``min over its 4 corners of s det(corner) + M + tol > 0``, where
  ``M = sum_j A_j (|k_j2| + |k_j3|) h'`` bounds the change of det from a corner to any point of the cell
  (:func:`kinematics.det_form.derivative_bound`, order 1, ``h' = h (1 + 1e-6)`` so that a point rounded into
  the neighbouring cell is still covered) and ``tol`` is the float64 allowance of the grid values
  (:func:`kinematics.det_form.rounding_allowance`); the other cells are *blocked*: ``s det <= 0`` on all of them;
* a continuous path along which ``s det > 0`` (theta1 plays no part: det does not depend on it) runs through
  unblocked cells only, each next to the last by a side or a corner, across the seams of the torus too;
* so two configurations whose cells lie in different 8-connected components of the unblocked cells (with the
  wrap-around) are in different aspects: no nonsingular path joins them, which is what a planner attempt between
  them could only fail to disprove.

Where the bound is too coarse (thin bands of the other sign, tangencies) the cells stay connected and nothing is
claimed; so do two aspects of one sign that touch at a crossing of two singular curves. For the orthogonal design
(a :class:`kinematics.Design`) a second argument covers the crossings with its singular lines: eq. (1) vanishes
wherever ``d3 + d4 cos(theta3) = 0`` (at ``c3 = -d3/d4`` the bracket of eq. (1) is
``-d4 r2/2 + d3^2 r2/d4 - d4 r2 (2 d3^2/d4^2 - 1)/2 = 0``), so a path from ``d3 + d4 c3 > 0`` to
``d3 + d4 c3 < 0`` meets det = 0 (intermediate values): two configurations where that factor has opposite
signs, each beyond :data:`LINE_TOLERANCE` relative, lie in different aspects. The oracle's evidence (:func:`planning.evidence.gather_evidence`) uses it to skip planner attempts
between pairs proved separated.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from kinematics import Design
from kinematics.det_form import derivative_bound, rounding_allowance

from .aspects import AspectMap

__all__ = ["separated"]

#: Relative size below which the sign of d3 + d4 cos(theta3) is not used (its float64 rounding is a few ulp).
LINE_TOLERANCE = 1e-12
#: Relative widening of the cell in the bound M (a point rounded just outside its cell stays covered).
CELL_SLACK = 1e-6


@functools.lru_cache(maxsize=128)
def _components(aspects: AspectMap, s: int) -> np.ndarray:
    """The (n, n) int array of the 8-connected component (on the torus) of each cell of sign s's unblocked set,
    -1 for a blocked cell (module docstring); cached per AspectMap (itself cached per model) and sign."""
    model, n = aspects.model, aspects.resolution
    h = aspects.step * (1.0 + CELL_SLACK)
    SD = s * model.det_grid(aspects.theta)
    M = float(derivative_bound(model.terms, [h, 0.0], order=1) + derivative_bound(model.terms, [0.0, h], order=1))
    tol = rounding_allowance(model.terms, np.pi)
    corner_min = np.minimum(np.minimum(SD, np.roll(SD, -1, axis=0)),
                            np.minimum(np.roll(SD, -1, axis=1), np.roll(SD, (-1, -1), axis=(0, 1))))
    free = corner_min + M + tol > 0
    lab, count = ndimage.label(free, structure=np.ones((3, 3), dtype=int))  # the side and corner neighbours
    # the neighbours across the seams of the torus: the last row against the first, the last column against
    # the first, each cell with the three facing cells
    i, j = np.arange(n), np.arange(n)
    rows, cols = [], []
    for dj in (-1, 0, 1):
        rows += [lab[n - 1, j], lab[i, n - 1]]
        cols += [lab[0, (j + dj) % n], lab[(i + dj) % n, 0]]
    r, c = np.concatenate(rows), np.concatenate(cols)
    keep = (r > 0) & (c > 0)
    graph = coo_matrix((np.ones(int(keep.sum())), (r[keep], c[keep])), shape=(count + 1, count + 1))
    _, group = connected_components(graph, directed=False)
    return np.where(free, group[lab], -1)


def separated(aspects: AspectMap, a: np.ndarray, b: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """Whether configurations a and b (m, 3) rad, both with det(J) of ``sign`` (m,) in {+1, -1}, are proved to
    lie in different aspects (module docstring); (m,) bool, False where nothing is proved. The grid cells are
    built only where the singular lines do not already decide (a Design's second argument)."""
    n, h = aspects.resolution, aspects.step

    def cell(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = np.floor((np.mod(q[:, 1:] + np.pi, 2 * np.pi)) / h).astype(int) % n
        return k[:, 0], k[:, 1]

    a, b, sign = np.asarray(a, float).reshape(-1, 3), np.asarray(b, float).reshape(-1, 3), np.asarray(sign)
    out = _across_a_line(aspects.model.system, a, b)
    for s in (1, -1):
        m = (sign == s) & ~out
        if np.any(m):
            comp = _components(aspects, s)
            ia, ib = cell(a[m]), cell(b[m])
            ca, cb = comp[ia], comp[ib]
            # a blocked cell (-1) holds no point with s det > 0: the configuration's sign is not s there
            out[m] = (ca >= 0) & (cb >= 0) & (ca != cb)
    return out


def _across_a_line(system: object, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(m,) bool: a Design's d3 + d4 cos(theta3) has opposite signs at a and b, each beyond LINE_TOLERANCE
    (d3 + d4) in size (module docstring); all False for a chain."""
    if not isinstance(system, Design):
        return np.zeros(a.shape[0], dtype=bool)
    d3, d4 = system.d3, system.d4
    fa, fb = d3 + d4 * np.cos(a[:, 2]), d3 + d4 * np.cos(b[:, 2])
    tol = LINE_TOLERANCE * (abs(d3) + abs(d4))
    return (np.abs(fa) > tol) & (np.abs(fb) > tol) & (np.sign(fa) != np.sign(fb))
