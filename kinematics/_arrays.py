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
