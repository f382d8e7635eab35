"""Elementary homogeneous transforms (modified DH, standard DH, a rotation about an axis), vectorised over a leading
batch axis: the one definition of the MDH matrix, used by the seed's closed forms (kinematics.forward) and by every
chain (kinematics.chains)."""

from __future__ import annotations

import numpy as np

__all__ = ["mdh_transform", "dh_transform", "axis_rotation"]


def mdh_transform(alpha: float, d: float, theta: object, r: float) -> np.ndarray:
    """Modified DH ``Rot(x, alpha) Trans(x, d) Rot(z, theta) Trans(z, r)``; theta shape (...) -> (..., 4, 4)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 3] = ct, -st, d
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = ca * st, ca * ct, -sa, -r * sa
    T[..., 2, 0], T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa * st, sa * ct, ca, r * ca
    T[..., 3, 3] = 1.0
    return T


def dh_transform(a: float, alpha: float, d: float, theta: object) -> np.ndarray:
    """Standard DH ``Rot(z, theta) Trans(z, d) Trans(x, a) Rot(x, alpha)``; theta shape (...) -> (..., 4, 4)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 2], T[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa, ca, d
    T[..., 3, 3] = 1.0
    return T


def axis_rotation(h: np.ndarray, q: object) -> np.ndarray:
    """Rotation by q about the unit axis h (Rodrigues, IK-Geo's ``rot``); q shape (...) -> (..., 3, 3)."""
    q = np.asarray(q, dtype=float)
    K = np.array([[0.0, -h[2], h[1]], [h[2], 0.0, -h[0]], [-h[1], h[0], 0.0]])
    return np.eye(3) + np.sin(q)[..., None, None] * K + (1.0 - np.cos(q))[..., None, None] * (K @ K)
