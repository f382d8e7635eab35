"""Joint limits applied: a joint value mapped into its limit interval, and the IK solutions within a limit box.

A joint value q_j is an angle: q_j and q_j + 2 pi k are one configuration of the robot, but a limited joint
(lo_j <= q_j <= hi_j, rad) reaches it only at a representative inside [lo_j, hi_j]. :func:`into_limits` maps
every limited joint of q to its smallest representative,

    q_j' = lo_j + ((q_j - lo_j) mod 2 pi)          (in [lo_j, lo_j + 2 pi)),

and q is within the limits where q_j' <= hi_j + :data:`TOL_LIMITS` for every limited joint (a value within
TOL_LIMITS below lo_j is taken as lo_j's representative, unchanged). A joint whose interval is 2 pi wide or
more reaches the configuration at several representatives; the smallest is returned. A free joint
(lo = -inf, hi = +inf) is left unchanged.

:func:`ik_within_limits` is a manipulator's :meth:`inverse` restricted to the box: the solutions outside it are cut
(and counted), the others mapped into it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..ik_roots import IKSolutions
from .protocol import JointLimits

__all__ = ["TOL_LIMITS", "LimitedIK", "limits_from_pairs", "limits_pairs", "into_limits", "ik_within_limits"]

#: A joint value within this (rad) outside its interval is inside (an IK solution is accurate to ~1e-12 rad;
#: a limit is a data-sheet number): the same tolerance for IK and for every check of a path inside the box.
TOL_LIMITS = 1e-9
_TWO_PI = 2.0 * np.pi


def limits_from_pairs(pairs: object) -> JointLimits | None:
    """The JointLimits of ``[[lo, hi] or None] x 3`` (rad, lo < hi, finite), or None where every joint is free.

    InvalidInputError (one line) for anything else.
    """
    if not isinstance(pairs, (list, tuple)) or len(pairs) != 3:
        raise InvalidInputError(f"limits must be 3 items, one per joint: [lo, hi] (rad) or null, got {pairs!r:.60}")
    lower, upper = np.full(3, -np.inf), np.full(3, np.inf)
    for j, pair in enumerate(pairs):
        if pair is None:
            continue
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise InvalidInputError(f"limits[{j}] must be [lo, hi] (rad) or null, got {pair!r:.60}")
        lo, hi = (float(v) for v in pair)
        if not (np.isfinite(lo) and np.isfinite(hi)) or not lo < hi:
            raise InvalidInputError(f"limits[{j}] must be two finite numbers lo < hi (rad), got [{lo:g}, {hi:g}]")
        lower[j], upper[j] = lo, hi
    if np.all(np.isinf(lower)):
        return None
    return JointLimits(lower=lower, upper=upper)


def limits_pairs(limits: JointLimits | None) -> list | None:
    """The JSON form of ``limits``: None (no limits), else ``[[lo, hi] or None] x 3`` (None: a free joint)."""
    if limits is None:
        return None
    return [None if np.isinf(lo) else [float(lo), float(hi)] for lo, hi in zip(limits.lower, limits.upper)]


def into_limits(q: object, limits: JointLimits | None) -> tuple[np.ndarray, np.ndarray]:
    """(q mapped into the limits (..., 3) rad, inside (...) bool) of configurations q (..., 3) (module docstring).

    NaN rows stay NaN and are not inside. Without limits: (q, True where q is finite).
    """
    q = np.asarray(q, dtype=float)  # NaN rows allowed (unused IK rows)
    if q.ndim == 0 or q.shape[-1] != 3:
        raise InvalidInputError(f"q must have shape (..., 3), got shape {q.shape}")
    if limits is None:
        return q, np.all(np.isfinite(q), axis=-1)
    lo, hi = limits.lower, limits.upper
    limited = np.isfinite(lo)
    base = np.where(limited, lo - TOL_LIMITS, 0.0)
    with np.errstate(invalid="ignore"):
        already = (q >= base) & (q <= hi + TOL_LIMITS)  # kept bit for bit
        mapped = np.where(limited & ~already, base + np.mod(q - base, _TWO_PI), q)
    # a value within TOL_LIMITS below lo keeps its own value (mod puts it there, up to rounding)
    with np.errstate(invalid="ignore"):
        inside = np.all(np.isfinite(mapped) & (~limited | (mapped <= hi + TOL_LIMITS)), axis=-1)
    return mapped, inside


@dataclass(frozen=True)
class LimitedIK:
    """The IK solutions within a limit box: ``solutions`` (IKSolutions; rows kept in their order, mapped into the
    box, the cut rows NaN at the end) and ``cut`` (...) int, how many distinct solutions of each point were outside."""

    solutions: IKSolutions
    cut: np.ndarray


def ik_within_limits(manipulator, points: object, limits: JointLimits | None = None) -> LimitedIK:
    """Every IK solution of ``points`` (..., 3) (world frame) within the limits (``limits`` or, when None, the
    manipulator's own), with the number cut per point (module docstring)."""
    limits = manipulator.limits if limits is None else limits
    if limits is not None and not isinstance(limits, JointLimits):
        raise InvalidInputError(f"limits must be a JointLimits or None, got {type(limits).__name__}")
    ik = manipulator.inverse(points)
    used = ik.multiplicity > 0
    mapped, inside = into_limits(ik.q, limits)
    keep = used & inside
    order = np.argsort(~keep, axis=-1, kind="stable")  # kept rows first, in their order
    q = np.take_along_axis(np.where(keep[..., None], mapped, np.nan), order[..., None], axis=-2)
    mult = np.take_along_axis(np.where(keep, ik.multiplicity, 0), order, axis=-1)
    count = np.sum(keep, axis=-1)
    return LimitedIK(solutions=IKSolutions(q=q, multiplicity=mult, count=count, continuum=ik.continuum),
                     cut=np.sum(used & ~inside, axis=-1))
