"""Independent certification of a nonsingular posture change.

A path is a list of waypoints ``q_0 .. q_{k-1}`` (continuous joint angles,
rad); the motion between consecutive waypoints is the straight segment in
those coordinates. :func:`certify_path` proves (not samples) that det(J)
keeps one strict sign on every segment, and checks that the two ends are two
distinct IK solutions of one point. It uses only :mod:`kinematics`
(``det_jacobian``, ``forward_kinematics``) and the bound below; it never calls
the planner's validity checker.

The bound
---------
Expanding eq. (1) (times d4, see :mod:`kinematics.jacobian`) with
``c3 s3 = sin(2 theta3) / 2`` and ``c3^2 = (1 + cos(2 theta3)) / 2`` gives

    det / d4 = d2 d3 s3 + (d2 d4 / 2) sin(2 theta3)
             + c2 [ -d4 r2 / 2 + d3^2 s3 - d3 r2 c3 + (d3 d4 / 2) sin(2 theta3) - (d4 r2 / 2) cos(2 theta3) ],

and writing ``c2 R cos(m theta3 - phi) = R/2 [cos(theta2 + m theta3 - phi) + cos(-theta2 + m theta3 - phi)]``,
det(J) is the finite trigonometric polynomial

    det(theta2, theta3) = sum_j A_j cos(k_j . (theta2, theta3) - phi_j),   A_j >= 0,

with the eight frequencies k_j in {(0, 1), (0, 2), (+-1, 0), (+-1, 1), (+-1, 2)}
(:func:`det_terms`; no constant term, no theta1). On a segment
``q(t) = a + t (b - a)``, ``f(t) = det(q(t))`` has the frequencies ``w_j = k_j . Delta``
(``Delta`` the (theta2, theta3) part of ``b - a``), hence for every t

    |f''(t)| <= M2 = sum_j A_j w_j^2                       (:func:`derivative_bound`).

The linear interpolation error of a C^2 function on an interval of length
tau is at most ``M2 tau^2 / 8``, so with ``s`` the sign to certify,

    s f(t) >= min(s f(t0), s f(t1)) - M2 (t1 - t0)^2 / 8   on [t0, t1].       (LB)

If the right-hand side is > 0 the interval is certified and LB is a rigorous
lower bound of ``s det`` there. Otherwise the interval is bisected (the
midpoint value is computed exactly; if ``s f(mid) <= 0`` the segment provably
meets or crosses det = 0 and is rejected). Bisection stops at
``max_depth`` levels ("inconclusive", not certified). The bound converges
quadratically, so a segment whose ends have ``s det >= eps`` needs no
bisection at all when ``|Delta|^2 < 8 eps / C2`` with ``C2 = sum_j A_j |k_j|^2``
(:func:`certified_step`): the step bound of :mod:`planning.optimize`.

The ends
--------
"Two distinct IK solutions of one point" is proven, not read off a
tolerance: near a singularity, a configuration moved by 1e-6 rad along the
null direction of J reaches the same point to 1e-11, so |FK(a) - FK(b)| small
and |a - b| > 1e-6 do not make a and b two solutions. With ``p`` the target
(the exact FK of the start), each end q gets a Newton-Kantorovich radius:
``beta = 1 / sigma_min(J(q))``, ``eta >= |J(q)^-1 (FK(q) - p)|`` (the Newton
step, with the residual in 60-digit arithmetic, :mod:`planning.exact`), ``L``
a Lipschitz constant of J (:func:`jacobian_lipschitz`); if
``h = beta L eta <= 1/2`` an exact solution of FK = p lies within
``r = 2 eta`` of q (:func:`end_radius`). For a goal snapped onto the start's
point (:func:`planning.exact.snap`), eta is about the float64 rounding of the
goal, ~1e-16 rad, so ends with sigma_min(J) down to ~1e-13 are proven; a goal
that is only an IK solution of the rounded point has eta ~ beta 1e-16 and
needs sigma_min(J) above ~1e-8. The ends are distinct solutions when
their distance modulo 2 pi exceeds ``r_start + r_goal`` (and ``TOL_DISTINCT``),
and the short segments from each exact solution to its end keep the sign of
det(J) when ``|det(q)| > M1 r`` (``M1 = sum_j A_j |k_j|`` bounds the gradient of
det): the path, extended by them, is then an exact nonsingular posture change.

Rounding: every computed value of ``s f`` is lowered by an allowance
``64 u (1 + max|q|) (sum_j A_j) (1 + sum_j |k_j|)`` (u the unit roundoff),
which dominates the floating-point error of evaluating det at a rounded point
of the segment; "certified" is therefore a proof about the exact straight
segments between the floating-point waypoints.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from kinematics import Design, det_jacobian, forward_kinematics, jacobian
from kinematics.angles import wrap_angle
from kinematics.design import require_design
from kinematics.errors import InvalidInputError

from .exact import REL_ERROR, residual_exact

__all__ = [
    "Certificate",
    "SegmentCertificate",
    "certified_step",
    "certify_path",
    "certify_segments",
    "det_terms",
    "derivative_bound",
    "end_radius",
    "jacobian_lipschitz",
]

log = logging.getLogger(__name__)

#: Tolerance (relative to the reach) for "the two ends are at the same point".
TOL_SAME_POINT = 1e-9
#: Two configurations closer than this (rad, max norm modulo 2 pi) are the same solution.
TOL_DISTINCT = 1e-6
_UNIT_ROUNDOFF = np.finfo(float).eps / 2


def det_terms(design: Design) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The trigonometric-polynomial form of det(J) (module docstring).

    Returns
    -------
    amplitude : ndarray (8,), A_j >= 0, design unit^3
    frequency : ndarray (8, 2), integer k_j = (k2, k3)
    phase : ndarray (8,), rad; det = sum_j A_j cos(k_j . (theta2, theta3) - phase_j)
    """
    d2, d3, d4, r2 = design.lengths
    amp, freq, phase = [], [], []

    def add(a: float, b: float, m: int, with_c2: bool) -> None:
        # a cos(m t3) + b sin(m t3), times c2 or not
        R, phi = float(np.hypot(a, b)), float(np.arctan2(b, a))
        if with_c2:
            amp.extend([d4 * R / 2, d4 * R / 2])
            freq.extend([(1, m), (-1, m)])
            phase.extend([phi, phi])
        else:
            amp.append(d4 * R)
            freq.append((0, m))
            phase.append(phi)

    add(0.0, d2 * d3, 1, False)
    add(0.0, d2 * d4 / 2, 2, False)
    add(-d4 * r2 / 2, 0.0, 0, True)
    add(-d3 * r2, d3 * d3, 1, True)
    add(-d4 * r2 / 2, d3 * d4 / 2, 2, True)
    return np.array(amp), np.array(freq, dtype=float), np.array(phase)


def derivative_bound(design: Design, delta: object, order: int = 2) -> np.ndarray:
    """sup_t |d^n/dt^n det(a + t delta)| <= sum_j A_j |k_j . delta|^n (for any a).

    Parameters
    ----------
    delta : array_like (..., 2) (theta2, theta3) or (..., 3) (theta1 ignored), rad
    order : n >= 1

    Returns
    -------
    ndarray (...), design unit^3.
    """
    d = np.asarray(delta, dtype=float)
    if d.shape[-1] == 3:
        d = d[..., 1:]
    if d.shape[-1] != 2:
        raise InvalidInputError(f"delta must have shape (..., 2) or (..., 3), got {d.shape}")
    amp, freq, _ = det_terms(design)
    w = np.abs(d @ freq.T)  # (..., 8)
    return (w**order) @ amp * (1.0 + 1e-12)


def certified_step(design: Design, eps: float) -> float:
    """Largest |Delta| (rad, (theta2, theta3) part) for which a segment whose ends
    have s det >= eps certifies without bisection: sqrt(8 eps / C2)."""
    amp, freq, _ = det_terms(design)
    C2 = float(amp @ np.sum(freq**2, axis=1))
    return float(np.sqrt(8.0 * eps / C2))


def _rounding_allowance(design: Design, qmax: float) -> float:
    amp, freq, _ = det_terms(design)
    return 64 * _UNIT_ROUNDOFF * (1.0 + qmax) * float(amp.sum()) * (1.0 + float(np.abs(freq).sum()))


def jacobian_lipschitz(design: Design) -> float:
    """L with ||J(x) - J(y)|| <= L |x - y| (2-norms, rad), everywhere.

    FK = Rz(theta1) g(theta2, theta3), g = (u, v, z) (:mod:`kinematics.forward`), so for a
    unit direction h = (h1, h') ``|D2 FK[h, h]| <= |D2 g[h', h']| + 2 |h1| |Dg h'| + h1^2 |(u, v)|``
    with ``|D2 g[h', h']| <= (d3 + 2 d4) |h'|^2``, ``|Dg h'| <= c |h'|``,
    ``c = sqrt((d3 + d4)^2 + d4^2)``, ``|(u, v)| <= R = sqrt((d2 + d3 + d4)^2 + (|r2| + d4)^2)``;
    hence ``|D2 FK[h, h]| <=`` the largest eigenvalue of ``[[R, c], [c, d3 + 2 d4]]``, which
    bounds ``|D2 FK[h, k]|`` too (polarisation) and so the Lipschitz constant of J.
    """
    d2, d3, d4, r2 = design.lengths
    R = float(np.hypot(d2 + d3 + d4, abs(r2) + d4))
    c = float(np.hypot(d3 + d4, d4))
    b = d3 + 2 * d4
    return float(0.5 * (R + b) + np.hypot(0.5 * (R - b), c)) * (1 + 1e-12)


def end_radius(design: Design, q: object, reference: object) -> np.ndarray:
    """Newton-Kantorovich radius (rad) of a ball around q holding an exact solution of FK = FK(reference).

    Parameters
    ----------
    q, reference : array_like (..., 3), float64 configurations, rad (broadcast)

    Returns
    -------
    ndarray (...): ``2 eta`` where ``h = beta L eta <= 1/2`` (module docstring, "The ends"),
    ``inf`` where the theorem does not apply (J too close to singular for the residual).

    ``F = FK(q) - FK(reference)`` is evaluated in 60-digit arithmetic (:mod:`planning.exact`).
    ``x ~ J^-1 F`` is solved in float64 and refined once with the residual ``F - J x`` in
    ``np.longdouble``; then ``|J^-1 F| <= |x| + beta |F - J x|``, the latter bounded by its
    computed value plus the rounding of the extended Jacobian and of F.
    """
    q = np.asarray(q, dtype=float)
    ref = np.broadcast_to(np.asarray(reference, dtype=float), q.shape)
    J = jacobian(design, q)
    J_ext = jacobian(design, q.astype(np.longdouble))
    sv = np.linalg.svd(J, compute_uv=False)  # (..., 3), descending
    J_norm = np.linalg.norm(J, axis=(-2, -1))
    # sigma_min of the true J: lowered by the SVD's rounding and by |J - J64| (a few ulps of J)
    smin = sv[..., -1] - 32 * _UNIT_ROUNDOFF * J_norm
    beta = np.where(smin > 0, 1.0 / np.where(smin > 0, smin, 1.0), np.inf)
    F = residual_exact(design, q, ref)
    u_ext = float(np.finfo(np.longdouble).eps) / 2
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        J_inv = np.linalg.pinv(J, rcond=0.0)  # finite even where J is singular (beta is inf there)
        x = np.einsum("...ij,...j->...i", J_inv, F)
        for _ in range(2):
            r = F.astype(np.longdouble) - np.einsum("...ij,...j->...i", J_ext, x.astype(np.longdouble))
            x = x + np.einsum("...ij,...j->...i", J_inv, r.astype(float))
        r = F.astype(np.longdouble) - np.einsum("...ij,...j->...i", J_ext, x.astype(np.longdouble))
        r_norm = np.sqrt(np.sum(r * r, axis=-1)).astype(float)
        x_norm = np.linalg.norm(x, axis=-1)
        lengths = design.d2 + design.d3 + design.d4 + abs(design.r2)
        bound_r = (r_norm * (1 + 1e-3) + 64 * u_ext * J_norm * x_norm
                   + 4 * _UNIT_ROUNDOFF * np.linalg.norm(F, axis=-1) + REL_ERROR * lengths)
        eta = x_norm + beta * bound_r
        ok = np.isfinite(eta) & (beta * jacobian_lipschitz(design) * eta <= 0.5)
    return np.where(ok, 2.0 * eta, np.inf)


@dataclass(frozen=True)
class SegmentCertificate:
    """Per-segment outcome of :func:`certify_segments`; every field has shape (m,).

    certified : the sign is proven constant (and strict) on the whole segment
    crossing : s det <= 0 was found at some point of the segment (proof of failure)
    lower_bound : rigorous lower bound of s det on the segment (-inf where not certified)
    min_sampled : smallest |det| at the points evaluated (ends and bisection points)
    intervals : number of certified sub-intervals used
    """

    certified: np.ndarray
    crossing: np.ndarray
    lower_bound: np.ndarray
    min_sampled: np.ndarray
    intervals: np.ndarray


def certify_segments(design: Design, a: object, b: object, sign: object, *, max_depth: int = 40,
                     max_work: int = 2_000_000) -> SegmentCertificate:
    """Prove that s det(J) > 0 on each straight segment [a_i, b_i] (module docstring, (LB)).

    Parameters
    ----------
    a, b : array_like (m, 3), rad, segment ends
    sign : +1 / -1, scalar or (m,)
    max_depth : bisection levels per segment before giving up (inconclusive)
    max_work : cap on the total number of sub-intervals examined

    Returns
    -------
    SegmentCertificate
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 3:
        raise InvalidInputError(f"a and b must both have shape (m, 3), got {a.shape} and {b.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InvalidInputError("segment ends must be finite")
    for name, v, low in (("max_depth", max_depth, 0), ("max_work", max_work, 1)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
            raise InvalidInputError(f"{name} must be an integer >= {low}, got {v!r}")
    m = a.shape[0]
    s = np.broadcast_to(np.asarray(sign, dtype=float), (m,)).copy()
    if not np.all(np.isin(s, (-1.0, 1.0))):
        raise InvalidInputError("sign must be +1 or -1")
    delta = b - a
    M2 = derivative_bound(design, delta, 2)
    tol = _rounding_allowance(design, float(max(np.abs(a).max(initial=0.0), np.abs(b).max(initial=0.0))))

    def sdet(idx: np.ndarray, t: np.ndarray) -> np.ndarray:
        q = a[idx] + t[:, None] * delta[idx]
        return s[idx] * det_jacobian(design, q) - tol

    certified = np.zeros(m, dtype=bool)
    crossing = np.zeros(m, dtype=bool)
    lower = np.full(m, np.inf)
    min_sampled = np.full(m, np.inf)
    intervals = np.zeros(m, dtype=int)
    inconclusive = np.zeros(m, dtype=bool)

    idx = np.arange(m)
    t0, t1 = np.zeros(m), np.ones(m)
    f0, f1 = sdet(idx, t0), sdet(idx, t1)
    np.minimum.at(min_sampled, idx, np.minimum(np.abs(f0 + tol), np.abs(f1 + tol)))
    work = m
    for depth in range(max_depth + 1):
        if idx.size == 0:
            break
        bad = (f0 <= 0) | (f1 <= 0)
        crossing[idx[bad]] = True
        tau = t1 - t0
        lb = np.minimum(f0, f1) - M2[idx] * tau * tau / 8.0
        ok = ~bad & (lb > 0)
        np.minimum.at(lower, idx[ok], lb[ok])
        np.add.at(intervals, idx[ok], 1)
        rest = ~bad & ~ok & ~crossing[idx]
        if depth == max_depth or work + 2 * np.count_nonzero(rest) > max_work:
            inconclusive[idx[rest]] = True
            break
        idx, t0, t1, f0, f1 = idx[rest], t0[rest], t1[rest], f0[rest], f1[rest]
        tm = 0.5 * (t0 + t1)
        fm = sdet(idx, tm)
        np.minimum.at(min_sampled, idx, np.abs(fm + tol))
        work += idx.size
        idx = np.concatenate([idx, idx])
        t0, t1 = np.concatenate([t0, tm]), np.concatenate([tm, t1])
        f0, f1 = np.concatenate([f0, fm]), np.concatenate([fm, f1])
    certified = ~crossing & ~inconclusive
    lower = np.where(certified, lower, -np.inf)
    return SegmentCertificate(certified=certified, crossing=crossing, lower_bound=lower,
                              min_sampled=min_sampled, intervals=intervals)


@dataclass(frozen=True)
class Certificate:
    """Outcome of :func:`certify_path`.

    Attributes
    ----------
    certified : bool
        True iff every check passed: a proof that the path is a nonsingular
        posture change (the ends are two distinct IK solutions of one point and
        sign(det J) is constant and nonzero on every segment).
    reason : str
        Why not (the first failed check), or a one-line summary.
    sign : int, the certified sign of det(J) (0 if none)
    min_abs_det_lower_bound : float
        Rigorous lower bound of |det J| over the whole path (0.0 if not certified).
    min_abs_det_sampled : float
        Smallest |det J| at the waypoints and at every bisection point examined.
    endpoints_ok : bool, the ends reach one point and are distinct solutions
    same_point : bool; point_gap : float, |FK(q_0) - FK(q_end)| (design unit)
    distinct : bool, q_0 and q_end are proven to be near two different exact solutions
        (module docstring, "The ends")
    end_radii : (float, float), Newton-Kantorovich radii of the two ends (rad; inf: not proven)
    point_ok : bool, FK(q_0) equals the given point (True when none is given)
    steps_ok : bool, every step <= max_step (True when max_step is None)
    max_step_taken : float, largest Euclidean step between waypoints (rad)
    segments : int; intervals : int, certified sub-intervals in all
    crossing_segments, uncertified_segments : indices of segments where det = 0
        was hit (proven failure) or where bisection was inconclusive
    """

    certified: bool
    reason: str
    sign: int
    min_abs_det_lower_bound: float
    min_abs_det_sampled: float
    endpoints_ok: bool
    same_point: bool
    point_gap: float
    distinct: bool
    point_ok: bool
    steps_ok: bool
    max_step_taken: float
    segments: int
    intervals: int
    crossing_segments: list[int] = field(default_factory=list)
    uncertified_segments: list[int] = field(default_factory=list)
    end_radii: tuple[float, float] = (float("inf"), float("inf"))

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def as_path(path: object, name: str = "path") -> np.ndarray:
    """Validate a path: finite float array of shape (k, 3), k >= 2."""
    try:
        p = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of numbers of shape (k, 3)") from None
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise InvalidInputError(f"{name} must have shape (k, 3) with k >= 2, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidInputError(f"{name} must hold finite values only")
    return p


def certify_path(design: Design, path: object, *, sign: int | None = None, point: object = None,
                 max_step: float | None = None, max_depth: int = 40) -> Certificate:
    """Certify that ``path`` is a nonsingular posture change (module docstring).

    Parameters
    ----------
    design : Design
    path : array_like (k, 3), continuous joint angles (rad); straight segments between waypoints
    sign : +1 or -1, the sign of det(J) to certify; default: the sign at path[0]
    point : array_like (3,), optional: the ends must also reach this point
    max_step : float, optional: also require every Euclidean step <= max_step (rad)
    max_depth : bisection levels per segment

    Returns
    -------
    Certificate (never raises for a path that merely fails; raises
    InvalidInputError for malformed arguments).
    """
    require_design(design)
    p = as_path(path)
    if sign is not None and sign not in (1, -1):
        raise InvalidInputError(f"sign must be +1, -1 or None, got {sign!r}")
    if max_step is not None and (isinstance(max_step, bool) or not isinstance(max_step, (int, float, np.floating))
                                 or not (np.isfinite(max_step) and max_step > 0)):
        raise InvalidInputError(f"max_step must be a finite number > 0 or None, got {max_step!r}")
    pt = None
    if point is not None:
        try:
            pt = np.asarray(point, dtype=float)
        except (TypeError, ValueError):
            pt = None
        if pt is None or pt.shape != (3,) or not np.all(np.isfinite(pt)):
            raise InvalidInputError(f"point must be 3 finite numbers, got {point!r}")
    ends = p[[0, -1]]
    d_end = det_jacobian(design, ends)
    s = int(sign) if sign is not None else int(np.sign(d_end[0]))
    fk = forward_kinematics(design, ends)
    gap = float(np.linalg.norm(fk[0] - fk[1]))
    tol_pt = TOL_SAME_POINT * design.reach
    same_point = gap <= tol_pt
    point_ok = pt is None or bool(np.linalg.norm(fk[0] - pt) <= tol_pt)
    # the exact point of the start: the start solves it, the goal nearly
    radii = end_radius(design, ends, ends[0])
    amp, freq, _ = det_terms(design)
    m1 = float(amp @ np.linalg.norm(freq, axis=1)) * (1 + 1e-12)
    separation = float(np.linalg.norm(wrap_angle(ends[1] - ends[0])))
    distinct = bool(np.all(np.isfinite(radii)) and separation > max(TOL_DISTINCT, float(radii.sum()))
                    and np.all(np.abs(d_end) > m1 * radii))
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    max_taken = float(steps.max())
    steps_ok = True if max_step is None else bool(max_taken <= max_step * (1 + 1e-12))
    endpoints_ok = same_point and distinct and point_ok
    if s == 0:
        seg = None
    else:
        seg = certify_segments(design, p[:-1], p[1:], s, max_depth=max_depth)
    segs_ok = seg is not None and bool(np.all(seg.certified))
    crossing = [] if seg is None else np.flatnonzero(seg.crossing).tolist()
    unc = [] if seg is None else np.flatnonzero(~seg.certified & ~seg.crossing).tolist()
    sampled = float(np.min(np.abs(det_jacobian(design, p))))
    if seg is not None:
        sampled = min(sampled, float(np.min(seg.min_sampled)))
    lower = float(np.min(seg.lower_bound)) if segs_ok else 0.0
    certified = bool(segs_ok and endpoints_ok and steps_ok)
    if s == 0:
        reason = "det(J) = 0 at the start: no sign to certify"
    elif crossing:
        reason = f"det(J) changes sign or vanishes on segment {crossing[0]} (of {len(steps)})"
    elif unc:
        reason = f"bound inconclusive on segment {unc[0]} after {max_depth} bisections"
    elif not same_point:
        reason = f"the ends reach different points (gap {gap:.3g} > {tol_pt:.3g})"
    elif not distinct:
        reason = (f"the ends are not proven to be two distinct IK solutions (distance {separation:.3g} rad "
                  f"modulo 2 pi; Newton-Kantorovich radii {radii[0]:.3g}, {radii[1]:.3g})")
    elif not point_ok:
        reason = "the ends do not reach the given point"
    elif not steps_ok:
        reason = f"a step of {max_taken:.4g} rad exceeds max_step {max_step:g}"
    else:
        reason = (f"certified: sign(det J) = {s:+d} on all {len(steps)} segments, "
                  f"|det J| >= {lower:.3g}")
    log.debug("certify_path: %s", reason)
    return Certificate(
        certified=certified, reason=reason, sign=s if segs_ok else (s if s else 0),
        min_abs_det_lower_bound=lower, min_abs_det_sampled=sampled, endpoints_ok=endpoints_ok,
        same_point=same_point, point_gap=gap, distinct=distinct, point_ok=point_ok, steps_ok=steps_ok,
        max_step_taken=max_taken, segments=len(steps),
        intervals=int(seg.intervals.sum()) if seg is not None else 0,
        crossing_segments=crossing, uncertified_segments=unc,
        end_radii=(float(radii[0]), float(radii[1])),
    )
