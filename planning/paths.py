"""Joint-space path conventions and helpers.

A path is an ndarray (k, 3) of continuous (unwrapped) joint angles in rad,
(theta1, theta2, theta3) per row; the motion between consecutive waypoints is
the straight segment in these coordinates. "Step" is the Euclidean norm of
the difference of consecutive waypoints (all three joints).
"""

from __future__ import annotations

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.angles import wrap_angle
from kinematics.validation import as_integer, as_real


__all__ = ["MAX_STEP", "as_path", "densify", "resample", "unwrap_short", "path_length", "theta1_along",
           "as_configuration"]

#: Largest step between consecutive waypoints of every path this package returns (rad).
MAX_STEP = 0.1


def as_path(path: object, name: str = "path") -> np.ndarray:
    """Validate a path: finite float array of shape (k, 3), k >= 2 (rad)."""
    try:
        p = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of numbers of shape (k, 3)") from None
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise InvalidInputError(f"{name} must have shape (k, 3) with k >= 2, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidInputError(f"{name} must hold finite values only")
    return p


def as_configuration(name: str, value: object) -> np.ndarray:
    """Validate one configuration: 3 finite numbers (rad)."""
    try:
        q = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be 3 numbers (theta1, theta2, theta3) in rad, got {value!r}") from None
    if q.shape != (3,):
        raise InvalidInputError(f"{name} must have shape (3,), got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise InvalidInputError(f"{name} must be finite, got {q.tolist()}")
    return q


def path_length(path: np.ndarray) -> float:
    """Sum of the Euclidean steps (rad)."""
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def unwrap_short(start: np.ndarray, states: np.ndarray) -> np.ndarray:
    """Continuous angles from wrapped states, each motion taken the short way round.

    Parameters
    ----------
    start : ndarray (d,), the unwrapped value of states[0] (mod 2 pi)
    states : ndarray (m, d), angles in any range

    Returns
    -------
    ndarray (m, d): out[0] = start, out[i+1] - out[i] = wrap(states[i+1] - states[i]) in [-pi, pi).
    """
    steps = wrap_angle(np.diff(states, axis=0))
    return np.vstack([start[None, :], start[None, :] + np.cumsum(steps, axis=0)])


def densify(path: np.ndarray, max_step: float = MAX_STEP) -> np.ndarray:
    """Insert points on the straight segments so that every step is <= max_step.

    The polyline (and so the motion) is unchanged; existing waypoints are kept.
    """
    max_step = as_real("max_step", max_step, positive=True)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    pieces = np.maximum(1, np.ceil(steps / max_step * (1 + 1e-12)).astype(int))
    out = [path[:1]]
    for i, m in enumerate(pieces):
        t = np.arange(1, m + 1)[:, None] / m
        out.append(path[i] + t * (path[i + 1] - path[i]))
    res = np.vstack(out)
    res[-1] = path[-1]
    return res


def resample(path: np.ndarray, n: int) -> np.ndarray:
    """n points equally spaced in arc length along the polyline (ends kept exactly)."""
    n = as_integer("n", n, minimum=2)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    if s[-1] == 0.0:
        return np.repeat(path[:1], n, axis=0)
    target = np.linspace(0.0, s[-1], n)
    out = np.stack([np.interp(target, s, path[:, j]) for j in range(path.shape[1])], axis=1)
    out[0], out[-1] = path[0], path[-1]
    return out


def theta1_along(path23: np.ndarray, theta1_start: float, theta1_end: float) -> np.ndarray:
    """theta1 interpolated linearly in the (theta2, theta3) arc length of path23 (m, 2)."""
    steps = np.linalg.norm(np.diff(path23, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    u = s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(s))
    return theta1_start + u * (theta1_end - theta1_start)
