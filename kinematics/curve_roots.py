"""Zeros of smooth functions of theta2 along the singular curves S1 and S2, vectorised over designs.

Several features of the half cross-section are zeros of a smooth function
along a singular curve theta3 = psi(theta2) (+ pi), see
:mod:`kinematics.singularities`: the nodes (:mod:`kinematics.nodes`, a zero
of the four-solution margin) and the points where rho is extremal along a
curve (:mod:`kinematics.regions`). Every such function used here depends on
theta2 through cos(theta2) only (the curves and their images are symmetric
under theta2 -> -theta2), so it is enough to find its zeros on [0, pi].

Method (no polyline intersection): the function is sampled on a grid of
[0, pi] (half uniform in theta2, half uniform in theta3 along the curve, since
theta3 turns quickly where |r2| is small); every sign change between samples
is a bracket; every sampled local minimum of |f| whose neighbours have its
sign is refined by golden-section search, and if the minimum has the other
sign, the dip holds two zeros closer than the sampling step (a design just
beyond a transition) and gives two brackets. The grid is extended by mirror
symmetry at theta2 = 0 and pi, so a dip at an end of [0, pi] is refined too.
Each bracket is then shrunk by bisection to below 1e-15 rad.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .angles import wrap_angle
__all__ = ["theta2_grid", "half_circle_roots", "golden_min"]

_INVPHI = (np.sqrt(5.0) - 1.0) / 2.0
_GOLDEN_STEPS = 48
_BISECTION_STEPS = 56

#: fun(rows, theta2) -> values; rows (int) and theta2 broadcast together.
RowFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


def theta2_grid(d3: np.ndarray, r2: np.ndarray, m: int) -> np.ndarray:
    """Sorted samples of theta2 over [0, pi] per normalised design (d2 = 1), shape (n, 2 m + 1).

    m + 1 samples uniform in theta2 (both ends included) and m - 1 uniform in
    theta3 = psi(theta2) between psi(0) and psi(pi), since psi turns quickly where
    the curves S1 and S2 nearly meet (c2 close to -1/d3 with |r2| small); psi is
    monotonic in c2 (d psi / d c2 = r2 / N^2), so each maps back to one theta2.
    """
    n = d3.shape[0]
    u = np.linspace(0.0, 1.0, m + 1)
    uniform = np.broadcast_to(np.pi * u, (n, m + 1))
    psi0 = np.arctan2(r2, 1.0 + d3)
    dpsi = wrap_angle(np.arctan2(-r2, 1.0 - d3) - psi0)
    psi = psi0[:, None] + dpsi[:, None] * u[None, 1:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        c2 = np.sin(psi) / (r2[:, None] * np.cos(psi) - d3[:, None] * np.sin(psi))
    along = np.arccos(np.clip(np.nan_to_num(c2, nan=1.0), -1.0, 1.0))
    return np.sort(np.concatenate([uniform, along], axis=1), axis=1)


def golden_min(fun: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray):
    """Vectorised golden-section minimisation on [lo, hi]; returns (x, fun(x))."""
    a, b = lo.copy(), hi.copy()
    c = b - _INVPHI * (b - a)
    d = a + _INVPHI * (b - a)
    fc, fd = fun(c), fun(d)
    for _ in range(_GOLDEN_STEPS):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        new = np.where(left, b - _INVPHI * (b - a), a + _INVPHI * (b - a))
        fnew = fun(new)
        c, d = np.where(left, new, d), np.where(left, c, new)
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
    take_c = fc < fd
    return np.where(take_c, c, d), np.where(take_c, fc, fd)


def _bisect(fun: RowFunction, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Shrink brackets [lo, hi] (f changes sign) of rows to a zero, vectorised."""
    flo = np.signbit(fun(rows, lo))
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        same = np.signbit(fun(rows, mid)) == flo
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def half_circle_roots(fun: RowFunction, theta2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every zero in (0, pi) of fun(row, theta2) for each row of a sorted grid.

    Parameters
    ----------
    fun : callable(rows int ndarray, theta2 ndarray) -> ndarray of the same shape,
        an even, smooth function of theta2 for each design row
    theta2 : ndarray (n, M), sorted samples of [0, pi] per row, both ends included
        (:func:`theta2_grid`)

    Returns
    -------
    rows : ndarray (k,) int, the design row of each zero (sorted by row, then theta2)
    roots : ndarray (k,) float, theta2 of each zero in (0, pi), rad
    """
    n, M = theta2.shape
    rows = np.broadcast_to(np.arange(n)[:, None], theta2.shape)
    F = fun(rows, theta2)
    neg = np.signbit(F)
    br, bc = np.nonzero(neg[:, 1:] != neg[:, :-1])
    lo, hi, rb = [theta2[br, bc]], [theta2[br, bc + 1]], [br]
    # mirror-extended neighbours: theta2 -> -theta2 at 0 and 2 pi - theta2 at pi
    tl = np.concatenate([-theta2[:, 1:2], theta2[:, :-1]], axis=1)
    tr = np.concatenate([theta2[:, 1:], 2 * np.pi - theta2[:, -2:-1]], axis=1)
    fl = np.concatenate([F[:, 1:2], F[:, :-1]], axis=1)
    fr = np.concatenate([F[:, 1:], F[:, -2:-1]], axis=1)
    A = np.abs(F)
    dip = ((np.signbit(fl) == neg) & (np.signbit(fr) == neg) & (A <= np.abs(fl)) & (A <= np.abs(fr))
           & (A > 0))
    dr, dc = np.nonzero(dip)
    if dr.size:
        sign = np.where(neg[dr, dc], -1.0, 1.0)
        x, fx = golden_min(lambda t: sign * fun(dr, t), tl[dr, dc], tr[dr, dc])
        cross = fx < 0
        dr, dc, x = dr[cross], dc[cross], x[cross]
        # an even function: a dip at an end (|x| past the end) mirrors back into [0, pi]
        x = np.where(x < 0, -x, np.where(x > np.pi, 2 * np.pi - x, x))
        left = np.where(dc == 0, 0.0, tl[dr, dc])
        right = np.where(dc == M - 1, np.pi, tr[dr, dc])
        lo += [np.minimum(left, x), x]
        hi += [x, np.maximum(right, x)]
        rb += [dr, dr]
    lo, hi, rb = np.concatenate(lo), np.concatenate(hi), np.concatenate(rb)
    keep = hi > lo
    lo, hi, rb = lo[keep], hi[keep], rb[keep]
    roots = _bisect(fun, rb, lo, hi) if rb.size else np.zeros(0)
    inside = (roots > 0.0) & (roots < np.pi)
    rb, roots = rb[inside], roots[inside]
    order = np.lexsort((roots, rb))
    return rb[order], roots[order]
