"""Validation of array arguments at the public boundary."""

from __future__ import annotations

import numpy as np

from .errors import InvalidInputError
from .validation import shown


def as_triples(name: str, value: object) -> np.ndarray:
    """Convert ``value`` to a float array of shape (..., 3) with finite entries.

    float64, except that a ``np.longdouble`` array stays extended precision (the inverse
    kinematics' polishing and the certification's end-point proof evaluate residuals in it).
    """
    dtype = np.longdouble if getattr(value, "dtype", None) == np.longdouble else float
    try:
        a = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of numbers with shape (..., 3), got {shown(value)}") from None
    if a.ndim == 0 or a.shape[-1] != 3:
        raise InvalidInputError(f"{name} must have shape (..., 3), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} must hold finite values only (no NaN or inf)")
    return a


def broadcast_floats(*xs: object) -> list[np.ndarray]:
    """The arguments as float arrays of at least one dimension, broadcast to one shape (read-only views)."""
    return np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float)) for x in xs))


def design_columns(d2: object, d3: object, d4: object, r2: object) -> tuple[np.ndarray, ...]:
    """The preamble of every batch over designs: (d2, d3, d4, r2) as contiguous 1-D float arrays of one length
    (broadcast; a scalar is one row), and ``valid`` (n,) bool, the rows that are designs (every length finite,
    d2, d3, d4 > 0). InvalidInputError if the lengths are not numeric or do not broadcast."""
    try:
        arrs = broadcast_floats(d2, d3, d4, r2)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"d2, d3, d4, r2 must be numeric arrays of one shape: {exc}") from None
    d2, d3, d4, r2 = (np.ascontiguousarray(a).ravel() for a in arrs)
    with np.errstate(invalid="ignore"):
        valid = (np.isfinite(d2) & np.isfinite(d3) & np.isfinite(d4) & np.isfinite(r2)
                 & (d2 > 0) & (d3 > 0) & (d4 > 0))
    return d2, d3, d4, r2, valid
