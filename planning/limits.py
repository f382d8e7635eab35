"""Joint limits on a path: the check the certificate makes (:func:`planning.certify.certify_path`, ``limits=``).

A path's motion between two waypoints is the straight segment in joint space (:mod:`planning.certify`), and a
limit box ``lo_j <= q_j <= hi_j`` is convex: a segment whose two ends are inside the box is inside it at every
point. So the whole path stays inside the box iff every waypoint does -- the endpoint checks suffice, and this is a
proof about the exact straight segments, not a sample. The values checked are the path's own (continuous angles,
the joint values the robot would take), each limited joint within :data:`kinematics.manipulator.TOL_LIMITS` of its
interval; a free joint is not checked.
"""

from __future__ import annotations

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.manipulator import TOL_LIMITS, JointLimits, into_limits, limits_from_pairs

from .paths import as_path

__all__ = ["as_limits", "inside_box", "segment_crossings", "path_outside_limits", "limits_reason", "shifted_into"]


def as_limits(limits: object) -> JointLimits | None:
    """JointLimits of ``limits`` (a JointLimits, or ``[[lo, hi] or None] x 3`` rad), None where every joint is
    free; InvalidInputError for anything else (the one reader of the planning calls' ``limits=``)."""
    if limits is None or isinstance(limits, JointLimits):
        return None if limits is None or np.all(np.isinf(limits.lower) & np.isinf(limits.upper)) else limits
    return limits_from_pairs(limits)


def inside_box(q: np.ndarray, limits: JointLimits) -> np.ndarray:
    """(...) True where every joint of q (..., 3) rad, as it is (no 2 pi shift), is within its limits
    +- TOL_LIMITS."""
    return np.all((q >= limits.lower - TOL_LIMITS) & (q <= limits.upper + TOL_LIMITS), axis=-1)


def segment_crossings(a: np.ndarray, b: np.ndarray, limits: JointLimits) -> list[tuple[float, int, str, float]]:
    """(t in [0, 1], joint 0..2, 'lower' | 'upper', the bound's value) of every bound the straight segment
    a -> b (3,) rad crosses where b is beyond it (by more than TOL_LIMITS), in joint order, lower first."""
    out = []
    for j in range(3):
        for name, bound, outside in (("lower", limits.lower[j], b[j] < limits.lower[j] - TOL_LIMITS),
                                     ("upper", limits.upper[j], b[j] > limits.upper[j] + TOL_LIMITS)):
            if outside and np.isfinite(bound):
                t = (bound - a[j]) / (b[j] - a[j]) if b[j] != a[j] else 0.0
                out.append((float(min(max(t, 0.0), 1.0)), j, name, float(bound)))
    return out


def path_outside_limits(path: object, limits: JointLimits | None) -> tuple[int, int] | None:
    """(the first waypoint outside the box, its first joint outside) of ``path`` (k, 3) rad, or None where every
    waypoint -- hence every straight segment (module docstring) -- is inside ``limits`` (None: no limits)."""
    p = as_path(path)
    if limits is None:
        return None
    if not isinstance(limits, JointLimits):
        raise InvalidInputError(f"limits must be a JointLimits or None, got {type(limits).__name__}")
    outside = (p < limits.lower - TOL_LIMITS) | (p > limits.upper + TOL_LIMITS)
    rows = np.flatnonzero(outside.any(axis=1))
    if rows.size == 0:
        return None
    k = int(rows[0])
    return k, int(np.flatnonzero(outside[k])[0])


def limits_reason(path: object, limits: JointLimits | None) -> str | None:
    """The certificate's reason where ``path`` leaves the box (one line), None where it stays inside."""
    where = path_outside_limits(path, limits)
    if where is None:
        return None
    k, j = where
    q = float(as_path(path)[k, j])
    return (f"waypoint {k} leaves the joint limits: joint {j + 1} at {q:.6g} rad, outside "
            f"[{limits.lower[j]:.6g}, {limits.upper[j]:.6g}]")


def shifted_into(path: np.ndarray, limits: JointLimits | None) -> np.ndarray:
    """``path`` (k, 3) rad shifted, joint by joint, by the multiple of 2 pi that maps its start into the box
    (:func:`kinematics.manipulator.into_limits`; the same motion of the robot, det(J) and FK unchanged); the path
    itself where there are no limits or its start has no representative in the box (the check then refuses it)."""
    if limits is None:
        return path
    start, inside = into_limits(path[0], limits)
    return path + (start - path[0]) if inside else path
