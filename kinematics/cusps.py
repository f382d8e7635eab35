"""Numeric detection of cusps and of the maximal number of IK solutions.

Method (independent of the separating surfaces C1..C4):

Along a singular curve theta3 = psi(theta2) + k pi (see
:mod:`kinematics.singularities`) the point P = f(theta2, theta3) is a double
root theta3 of the IK polynomial f of :mod:`kinematics.inverse`. It is a cusp
(three equal IK solutions) exactly where the root is triple, i.e. where

    kappa(theta2) = f''(theta3) / (4 d4)
                  = K (d3 c3 + r2 s3) + 2 d2^2 d3 c3
                    - 2 d4 ((d3^2 - r2^2 - d2^2) cos 2theta3 + 2 d3 r2 sin 2theta3)
    with K = |OP|^2 - d2^2 - d3^2 - d4^2 - r2^2

vanishes. kappa is a smooth function of c2 = cos(theta2) only, so cusps come in
mirror pairs (theta2, -theta2). The cusps of a curve are the sign changes of
kappa over the circle of theta2. A curve through the axis rho = 0 is not
special here (kappa depends on |OP|^2, smooth there), so the corner that the
half-section shows at rho = 0 is never mistaken for a cusp. Two cusps closer
than the sampling step (just beyond a transition) make kappa dip across zero
between two samples: every sampled local minimum of |kappa| that a parabola
through its neighbours does not clearly keep away from zero is refined by a
golden-section search, and a crossing found there adds its two cusps.

Dividing f by the double factor (1 - cos(theta3 - psi)) leaves
g = alpha + beta c3 + gamma s3; the other two IK solutions at that point of
the boundary are real iff beta^2 + gamma^2 > alpha^2, and then the points on
one side of the boundary have four solutions. The maximal number of IK
solutions is 4 iff this holds somewhere on a singular curve, or a cusp exists
(at a cusp, three of the four roots coincide, so the fourth is real too).

All numerics run on the normalised design (d2 = 1), so counts are exactly
scale invariant; locations are scaled back by d2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._arrays import broadcast_floats
from .curve_roots import golden_min, theta2_grid
from .design import Design, require_design
from .errors import DegenerateDesignError, InvalidDesignError, InvalidInputError
from .forward import half_section
from .ik_roots import TOL_MARGIN, deflated

__all__ = ["Cusp", "CuspCounts", "count_cusps", "find_cusps", "kappa", "four_solution_margin",
           "residual_coefficients", "four_solutions_somewhere", "DEFAULT_SAMPLES"]

#: Samples of theta2 over [0, pi] per singular curve in the batch counter.
DEFAULT_SAMPLES = 128
#: Why a design whose cusp locations overflow in its own unit is refused.
CUSP_OVERFLOW = "a cusp location is beyond the float range in the design's unit: express the lengths in a larger unit"


def _branch_trig(c2, d3, r2, sigma):
    """(c3, s3) on the branch sigma = +1 (S2) or -1 (S1) of the normalised design."""
    a = 1.0 + c2 * d3
    b = c2 * r2
    N = np.sqrt(a * a + b * b)
    return sigma * a / N, sigma * b / N


def kappa(c2, d3, d4, r2, sigma):
    """Cusp function of a normalised design (d2 = 1) along a singular curve.

    Parameters
    ----------
    c2 : array_like, cos(theta2)
    d3, d4, r2 : array_like, normalised lengths (broadcast with c2)
    sigma : +1 for S2, -1 for S1

    Returns
    -------
    ndarray: N^2 f''(theta3) / (8 d4) at the double root theta3 of the curve,
    with a = 1 + c2 d3, b = c2 r2, N = sqrt(a^2 + b^2) (so that
    (c3, s3) = sigma (a, b) / N). N^2 > 0, so its sign and zeros are those of
    f''; in this form it has one square root and no division:

        d4 (E^2 + c2 a E - p (a^2 - b^2) - 4 d3 r2 a b) + sigma d3 (c2 E + a) N,
        E = d3 a + r2 b,  p = d3^2 - r2^2 - 1.
    """
    a = 1.0 + c2 * d3
    b = c2 * r2
    E = d3 * a + r2 * b
    N = np.sqrt(a * a + b * b)
    p = d3 * d3 - r2 * r2 - 1.0
    even = d4 * (E * (E + c2 * a) - p * (a * a - b * b) - 4.0 * d3 * r2 * a * b)
    return even + sigma * d3 * (c2 * E + a) * N


def _kappa_f2(c2, d3, d4, r2, sigma):
    """f''(theta3) / (4 d4) computed directly from (c3, s3) (reference for kappa)."""
    c3, s3 = _branch_trig(c2, d3, r2, sigma)
    e = d3 * c3 + r2 * s3
    K = 2.0 * d4 * e + 2.0 * c2 * (d3 + d4 * c3)
    cos2 = c3 * c3 - s3 * s3
    sin2 = 2.0 * s3 * c3
    return K * e + 2.0 * d3 * c3 - 2.0 * d4 * ((d3 * d3 - r2 * r2 - 1.0) * cos2 + 2.0 * d3 * r2 * sin2)


def four_solution_margin(c2, d3, d4, r2, sigma):
    """1 - alpha^2 / (beta^2 + gamma^2) along a singular curve (normalised design).

    Positive where the two IK solutions other than the double one are real.
    """
    c3, s3 = _branch_trig(c2, d3, r2, sigma)
    alpha, beta, gamma = residual_coefficients(c2, c3, s3, d3, d4, r2)
    return 1.0 - alpha * alpha / (beta * beta + gamma * gamma)


def residual_coefficients(c2, c3, s3, d3, d4, r2):
    """(alpha, beta, gamma) of g(theta3') = alpha + beta cos theta3' + gamma sin theta3'.

    (c2, c3, s3) is a configuration on a singular curve of the normalised design;
    the zeros of g are the IK solutions of its point other than the double one, so
    they are real where alpha^2 < beta^2 + gamma^2 (:func:`four_solution_margin`) and
    g has a double root where alpha^2 = beta^2 + gamma^2 (a node, ``kinematics.nodes``).
    Arrays broadcast together.
    """
    e = d3 * c3 + r2 * s3
    K = 2.0 * d4 * e + 2.0 * c2 * (d3 + d4 * c3)
    a1 = -4.0 * d4 * d3 * (K + 2.0)
    b1 = -4.0 * K * d4 * r2
    a2 = 2.0 * d4 * d4 * (d3 * d3 - r2 * r2 - 1.0)
    b2 = 4.0 * d4 * d4 * d3 * r2
    return deflated(a1, b1, a2, b2, c3, s3)


@dataclass(frozen=True)
class CuspCounts:
    """Cusp counts of a batch of designs, each ndarray of shape (n,).

    inner, outer : cusps on WS1 = f(S1) and WS2 = f(S2)
    max_iks : 2 or 4, the largest number of IK solutions of a point
    """

    inner: np.ndarray
    outer: np.ndarray
    max_iks: np.ndarray


def _validate_normalised(d3, d4, r2):
    d3, d4, r2 = broadcast_floats(d3, d4, r2)
    if d3.ndim != 1:
        raise InvalidInputError(f"d3, d4, r2 must be 1-D arrays, got shape {d3.shape}")
    if not (np.all(np.isfinite(d3)) and np.all(np.isfinite(d4)) and np.all(np.isfinite(r2))):
        raise InvalidInputError("d3, d4, r2 must be finite")
    if np.any(d3 <= 0) or np.any(d4 <= 0):
        raise InvalidInputError("d3 and d4 must be > 0")
    if np.any(r2 == 0):
        raise DegenerateDesignError("r2 = 0 is a non-generic design (S1 and S2 meet)")
    return d3, d4, r2


def _require_samples(samples: int) -> None:
    if int(samples) < 16:
        raise InvalidInputError(f"samples must be >= 16, got {samples}")


def _circle(values: np.ndarray) -> np.ndarray:
    """Samples on [0, pi] (axis -1, both ends included) extended by symmetry to the circle."""
    return np.concatenate([values, values[..., -2:0:-1]], axis=-1)


def _dips(theta2, values, fun_for):
    """Extra zeros of kappa hidden between samples.

    Parameters
    ----------
    theta2 : ndarray (n, m), sorted samples over [0, pi], ends included
    values : ndarray (n, m), kappa at the samples
    fun_for : callable(row indices) -> callable(theta2 array) -> kappa

    Returns
    -------
    extra : ndarray (n,) int, zeros over the whole circle found by refining
        local minima of |kappa| that do not change sign on the grid
    (rows, theta2_min) of the dips that do cross zero
    """
    n, m = values.shape
    s = np.where(np.signbit(values), -1.0, 1.0)
    sv = s * values
    left = np.empty_like(sv)
    right = np.empty_like(sv)
    left[:, 1:], left[:, 0] = s[:, 1:] * values[:, :-1], s[:, 0] * values[:, 1]  # mirror at 0
    right[:, :-1], right[:, -1] = s[:, :-1] * values[:, 1:], s[:, -1] * values[:, -2]  # mirror at pi
    rows, cols = np.nonzero((sv <= left) & (sv <= right) & (left > 0) & (right > 0))
    extra = np.zeros(n, dtype=int)
    if rows.size == 0:
        return extra, (rows, np.zeros(0))
    # parabola through the three samples around each local minimum: its predicted minimum
    x1 = theta2[rows, cols]
    x0 = np.where(cols > 0, theta2[rows, np.maximum(cols - 1, 0)], -theta2[rows, 1])
    x2 = np.where(cols < m - 1, theta2[rows, np.minimum(cols + 1, m - 1)], 2 * np.pi - theta2[rows, m - 2])
    y0, y1, y2 = left[rows, cols], sv[rows, cols], right[rows, cols]
    h0, h1 = x1 - x0, x2 - x1
    slope0, slope1 = (y1 - y0) / h0, (y2 - y1) / h1
    a = (slope1 - slope0) / (h0 + h1)
    b = slope0 + a * h0  # derivative of the parabola at x1
    with np.errstate(divide="ignore", invalid="ignore"):
        pred = np.where(a > 0, y1 - b * b / (4 * a), -np.inf)
    keep = pred < 0.5 * y1
    rows, cols, x0, x2 = rows[keep], cols[keep], x0[keep], x2[keep]
    if rows.size == 0:
        return extra, (rows, np.zeros(0))
    fun = fun_for(rows)
    sign = s[rows, cols]
    xmin, fmin = golden_min(lambda t: sign * fun(t), x0, x2)
    crosses = fmin < 0
    endpoint = (cols == 0) | (cols == m - 1)
    np.add.at(extra, rows[crosses], np.where(endpoint[crosses], 2, 4))
    return extra, (rows[crosses], np.abs(xmin[crosses]))


def count_cusps(d3, d4, r2, samples: int = DEFAULT_SAMPLES) -> CuspCounts:
    """Cusps per boundary and maximal IK count for a batch of normalised designs (d2 = 1).

    Parameters
    ----------
    d3, d4, r2 : array_like, shape (n,), lengths divided by d2 (r2 != 0)
    samples : int, samples per curve over theta2 in [0, pi] (and as many over theta3)

    Returns
    -------
    CuspCounts
    """
    d3, d4, r2 = _validate_normalised(d3, d4, r2)
    _require_samples(samples)
    theta2 = theta2_grid(d3, r2, int(samples))
    c2 = np.cos(theta2)
    D3, D4, R2 = d3[:, None], d4[:, None], r2[:, None]
    counts = {}
    for name, sigma in (("S1", -1.0), ("S2", 1.0)):
        k = kappa(c2, D3, D4, R2, sigma)
        neg = np.signbit(_circle(k))
        zeros = np.count_nonzero(neg != np.roll(neg, -1, axis=-1), axis=-1)

        def fun_for(rows, sigma=sigma):
            return lambda t: kappa(np.cos(t), d3[rows], d4[rows], r2[rows], sigma)

        extra, _ = _dips(theta2, k, fun_for)
        counts[name] = zeros + extra
    # a cusp implies four solutions nearby; the others need the margin along the curves
    four = (counts["S1"] + counts["S2"]) > 0
    rest = np.flatnonzero(~four)
    if rest.size:
        four[rest] = _four_solutions_on_grid(c2[rest], D3[rest], D4[rest], R2[rest])
    return CuspCounts(inner=counts["S1"], outer=counts["S2"], max_iks=np.where(four, 4, 2))


def _four_solutions_on_grid(c2, d3, d4, r2):
    """True where the four-solution margin exceeds TOL_MARGIN at a sample of either curve.

    c2 : (n, m) cos(theta2) samples; d3, d4, r2 : (n, 1) normalised lengths. S2 is only
    evaluated for the designs that S1 does not settle.
    """
    four = np.any(four_solution_margin(c2, d3, d4, r2, -1.0) > TOL_MARGIN, axis=-1)
    rest = np.flatnonzero(~four)
    if rest.size:
        four[rest] = np.any(four_solution_margin(c2[rest], d3[rest], d4[rest], r2[rest], 1.0) > TOL_MARGIN, axis=-1)
    return four


def four_solutions_somewhere(d3, d4, r2, samples: int = DEFAULT_SAMPLES) -> np.ndarray:
    """Whether some point has four IK solutions, from the margin along the singular curves alone.

    Parameters
    ----------
    d3, d4, r2 : array_like, shape (n,), normalised lengths (d2 = 1, r2 != 0)
    samples : samples per curve, on the grid of :func:`count_cusps`

    Returns
    -------
    ndarray (n,) bool. :func:`count_cusps` uses it for the designs without cusps (a cusp
    implies four solutions nearby); so does the polynomial classifier.
    """
    d3, d4, r2 = _validate_normalised(d3, d4, r2)
    _require_samples(samples)
    c2 = np.cos(theta2_grid(d3, r2, int(samples)))
    return _four_solutions_on_grid(c2, d3[:, None], d4[:, None], r2[:, None])


@dataclass(frozen=True)
class Cusp:
    """One cusp point (three equal IK solutions).

    Attributes
    ----------
    boundary : 'WS1' (internal) or 'WS2' (external)
    q : ndarray (3,), rad, the triple IK solution (theta1 = 0)
    rho, z : float, location in the half cross-section (design unit)
    """

    boundary: str
    q: np.ndarray
    rho: float
    z: float


def find_cusps(design: Design, samples: int = 2048) -> list[Cusp]:
    """Every cusp of the design, located to ~1e-12 rad in theta2.

    Sorted by boundary, then by theta2 over [-pi, pi). (rho, z) are computed on the
    normalised design and multiplied by d2, so that no intermediate overflows.

    Raises
    ------
    DegenerateDesignError
        If r2 = 0.
    InvalidDesignError
        If a cusp's (rho, z) is beyond the float range in the design's unit (d2 near 1e308).
    """
    from scipy.optimize import brentq  # here, not at import: scipy.optimize takes ~0.3 s to import

    require_design(design)
    if design.r2 == 0.0:
        raise DegenerateDesignError("r2 = 0 is a non-generic design (S1 and S2 meet)")
    _require_samples(samples)
    nd = design.normalized()
    d2, d3, d4, r2 = design.d2, nd.d3, nd.d4, nd.r2
    theta2 = theta2_grid(np.array([d3]), np.array([r2]), int(samples))
    out: list[Cusp] = []
    for name, sigma in (("S1", -1.0), ("S2", 1.0)):
        def fun(t, sigma=sigma):
            return kappa(np.cos(t), d3, d4, r2, sigma)

        k = fun(theta2)
        # brackets on [0, pi]: sign changes between samples, plus both sides of every crossing dip
        _, (_, xmins) = _dips(theta2, k, lambda rows: fun)
        points = np.sort(np.concatenate([theta2[0], np.asarray(xmins)]))
        vals = fun(points)
        roots = []
        # only the intervals that hold a root are visited (a Python loop over all 512 costs ~3 ms)
        for k in np.flatnonzero((vals[:-1] == 0.0) | (np.signbit(vals[:-1]) != np.signbit(vals[1:]))):
            a, b, fa = points[k], points[k + 1], vals[k]
            if fa == 0.0:
                roots.append(a)
            else:
                roots.append(brentq(fun, a, b, xtol=1e-14, rtol=1e-14))
        if vals[-1] == 0.0:
            roots.append(points[-1])
        full = sorted({float(t) for t in roots} | {float(-t) for t in roots if 0.0 < t < np.pi})
        for t2 in full:
            c3, s3 = _branch_trig(np.cos(t2), d3, r2, sigma)
            q = np.array([0.0, t2, np.arctan2(s3, c3)])
            with np.errstate(over="ignore"):
                rho, z = d2 * half_section(nd, q)
            if not (np.isfinite(rho) and np.isfinite(z)):
                raise InvalidDesignError(CUSP_OVERFLOW)
            out.append(Cusp(boundary="W" + name, q=q, rho=float(rho), z=float(z)))
    return out
