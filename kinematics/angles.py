"""Angle conventions shared by every module: joint angles in rad, wrapped to [-pi, pi)."""

from __future__ import annotations

import numpy as np

__all__ = ["TWO_PI", "wrap_angle", "circle_angle"]

TWO_PI = 2.0 * np.pi


def wrap_angle(a: object) -> np.ndarray:
    """Angles wrapped to [-pi, pi) (rad), elementwise; any shape, returns float ndarray."""
    return (np.asarray(a, dtype=float) + np.pi) % TWO_PI - np.pi


def circle_angle(a: object) -> np.ndarray:
    """Angles (rad) mapped to (-pi, pi] through the unit circle, ``angle(exp(i a))``, elementwise: the short signed
    difference of two angles, as the chains' sampled curves take it (it agrees with :func:`wrap_angle` to rounding,
    except that pi stays pi)."""
    return np.angle(np.exp(1j * np.asarray(a)))
