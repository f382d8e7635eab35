"""Independent certification of a nonsingular posture change.

A path is a list of waypoints ``q_0 .. q_{k-1}`` (continuous joint angles,
rad); the motion between consecutive waypoints is the straight segment in
those coordinates. :func:`certify_path` proves (not samples) that det(J)
keeps one strict sign on every segment, and checks that the two ends are two
distinct IK solutions of one point. It uses only the model's det(J) and FK
(:mod:`planning.model`: a Design's closed forms, or a chain's exact det(J) terms and
its FK) and the bound below; it never calls the planner's validity checker.

The bound
---------
det(J) is the finite trigonometric polynomial of :mod:`kinematics.det_form`,
``det = sum_j A_j cos(k_j . (theta2, theta3) - phi_j)``. On a segment
``q(t) = a + t (b - a)``, ``f(t) = det(q(t))`` has the frequencies ``w_j = k_j . Delta``
(``Delta`` the (theta2, theta3) part of ``b - a``), hence for every t

    |f''(t)| <= M2 = sum_j A_j w_j^2       (:func:`kinematics.det_form.derivative_bound`).

The linear interpolation error of a C^2 function on an interval of length
tau is at most ``M2 tau^2 / 8``, so with ``s`` the sign to certify,

    s f(t) >= min(s f(t0), s f(t1)) - M2 (t1 - t0)^2 / 8   on [t0, t1].       (LB)

If the right-hand side is > 0 the interval is certified and LB is a rigorous
lower bound of ``s det`` there. Otherwise the interval is bisected (the
midpoint value is computed exactly; if ``s f(mid) <= 0`` the segment provably
meets or crosses det = 0 and is rejected). Bisection stops at
``max_depth`` levels ("inconclusive", not certified). The bound converges
quadratically, so a segment whose ends have ``s det >= eps`` needs no
bisection at all when ``|Delta|^2 < 8 eps / C2``
(:func:`kinematics.det_form.certified_step`): the step bound of :mod:`planning.optimize`.

The ends
--------
The two ends must be two distinct exact IK solutions of one point; the proof
(Newton-Kantorovich radii in 60-digit arithmetic) is in :mod:`planning.endpoints`.

Rounding: every computed value of ``s f`` is lowered by the allowance of
:func:`kinematics.det_form.rounding_allowance`, which dominates the
floating-point error of evaluating det at a rounded point
of the segment; "certified" is therefore a proof about the exact straight
segments between the floating-point waypoints.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from kinematics.det_form import derivative_bound, rounding_allowance
from kinematics.errors import InvalidInputError
from kinematics.validation import as_integer, as_optional_real, as_sign

from .endpoints import distinct_solutions
from .limits import limits_reason
from .model import as_model
from .paths import as_path

__all__ = ["Certificate", "SegmentCertificate", "certify_path", "certify_segments"]

log = logging.getLogger(__name__)

#: Tolerance (relative to the reach) for "the two ends are at the same point".
TOL_SAME_POINT = 1e-9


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


def certify_segments(design: object, a: object, b: object, sign: object, *, max_depth: int = 40,
                     max_work: int = 2_000_000) -> SegmentCertificate:
    """Prove that s det(J) > 0 on each straight segment [a_i, b_i] (module docstring, (LB)).

    Parameters
    ----------
    design : Design or chain (or its planning model, :mod:`planning.model`)
    a, b : array_like (m, 3), rad, segment ends
    sign : +1 / -1, scalar or (m,)
    max_depth : bisection levels per segment before giving up (inconclusive)
    max_work : cap on the total number of sub-intervals examined

    Returns
    -------
    SegmentCertificate
    """
    model = as_model(design)
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 3:
        raise InvalidInputError(f"a and b must both have shape (m, 3), got {a.shape} and {b.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InvalidInputError("segment ends must be finite")
    max_depth = as_integer("max_depth", max_depth, minimum=0)
    max_work = as_integer("max_work", max_work, minimum=1)
    m = a.shape[0]
    s = np.broadcast_to(np.asarray(sign, dtype=float), (m,)).copy()
    if not np.all(np.isin(s, (-1.0, 1.0))):
        raise InvalidInputError("sign must be +1 or -1")
    delta = b - a
    M2 = derivative_bound(model.terms, delta, 2)
    tol = rounding_allowance(model.terms, float(max(np.abs(a).max(initial=0.0), np.abs(b).max(initial=0.0))))

    def sdet(idx: np.ndarray, t: np.ndarray) -> np.ndarray:
        q = a[idx] + t[:, None] * delta[idx]
        return s[idx] * model.det(q) - tol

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
        (:mod:`planning.endpoints`)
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

    def reason_in_unit(self, unit: float) -> str:
        """:attr:`reason` with the certified bound on |det J| in a unit ``unit`` times the one certified
        (det scales with its cube: the planning entry points certify the normalised model,
        :mod:`planning.scale`); other reasons unchanged."""
        if not self.certified:
            return self.reason
        with np.errstate(over="ignore", under="ignore"):
            u = np.float64(unit)
            lower = float(np.float64(self.min_abs_det_lower_bound) * u * u * u)
        if not (np.isfinite(lower) and lower > 0):
            return self.reason + f" (in the unit {unit:g} times smaller)"
        return _certified_reason(self.sign, self.segments, lower)


def _certified_reason(sign: int, segments: int, lower: float) -> str:
    return f"certified: sign(det J) = {sign:+d} on all {segments} segments, |det J| >= {lower:.3g}"


def _point_arg(point: object) -> np.ndarray | None:
    """The optional point argument of :func:`certify_path` as (3,) floats; InvalidInputError if malformed."""
    if point is None:
        return None
    try:
        pt = np.asarray(point, dtype=float)
    except (TypeError, ValueError):
        pt = None
    if pt is None or pt.shape != (3,) or not np.all(np.isfinite(pt)):
        raise InvalidInputError(f"point must be 3 finite numbers, got {point!r}")
    return pt


def certify_path(design: object, path: object, *, sign: int | None = None, point: object = None,
                 max_step: float | None = None, max_depth: int = 40, limits: object = None) -> Certificate:
    """Certify that ``path`` is a nonsingular posture change (module docstring).

    Parameters
    ----------
    design : Design or chain (MDHChain | DHChain | POEChain; :mod:`planning.model`)
    path : array_like (k, 3), continuous joint angles (rad); straight segments between waypoints
    sign : +1 or -1, the sign of det(J) to certify; default: the sign at path[0]
    point : array_like (3,), optional: the ends must also reach this point
    max_step : float, optional: also require every Euclidean step <= max_step (rad)
    max_depth : bisection levels per segment
    limits : JointLimits, optional: also require every waypoint, hence the whole path, inside (:mod:`planning.limits`)

    Returns
    -------
    Certificate (never raises for a path that merely fails; raises InvalidInputError for malformed arguments).
    """
    model = as_model(design)
    p = as_path(path)
    sign = as_sign("sign", sign, allow_none=True)
    max_step = as_optional_real("max_step", max_step, positive=True)
    max_depth = as_integer("max_depth", max_depth, minimum=0)
    pt = _point_arg(point)
    ends = p[[0, -1]]
    d_end = model.det(ends)
    s = int(sign) if sign is not None else int(np.sign(d_end[0]))
    fk = model.forward(ends)
    gap = float(np.linalg.norm(fk[0] - fk[1]))
    tol_pt = TOL_SAME_POINT * model.reach
    same_point = gap <= tol_pt
    point_ok = pt is None or bool(np.linalg.norm(fk[0] - pt) <= tol_pt)
    # the exact point of the start: the start solves it, the goal nearly
    distinct, radii, separation = distinct_solutions(model, ends[0], ends[1])
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    max_taken = float(steps.max())
    steps_ok = True if max_step is None else bool(max_taken <= max_step * (1 + 1e-12))
    endpoints_ok = same_point and distinct and point_ok
    if s == 0:
        seg = None
    else:
        seg = certify_segments(model, p[:-1], p[1:], s, max_depth=max_depth)
    segs_ok = seg is not None and bool(np.all(seg.certified))
    crossing = [] if seg is None else np.flatnonzero(seg.crossing).tolist()
    unc = [] if seg is None else np.flatnonzero(~seg.certified & ~seg.crossing).tolist()
    sampled = float(np.min(np.abs(model.det(p))))
    if seg is not None:
        sampled = min(sampled, float(np.min(seg.min_sampled)))
    lower = float(np.min(seg.lower_bound)) if segs_ok else 0.0
    outside = limits_reason(p, limits)
    certified = bool(segs_ok and endpoints_ok and steps_ok and outside is None)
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
    elif outside is not None:
        reason = outside
    else:
        reason = _certified_reason(s, len(steps), lower)
    log.debug("certify_path: %s", reason)
    return Certificate(
        certified=certified, reason=reason, sign=s,
        min_abs_det_lower_bound=lower, min_abs_det_sampled=sampled, endpoints_ok=endpoints_ok,
        same_point=same_point, point_gap=gap, distinct=distinct, point_ok=point_ok, steps_ok=steps_ok,
        max_step_taken=max_taken, segments=len(steps),
        intervals=int(seg.intervals.sum()) if seg is not None else 0,
        crossing_segments=crossing, uncertified_segments=unc,
        end_radii=(float(radii[0]), float(radii[1])),
    )
