"""Forward kinematics of the operation point P (paper, Sec. II, Fig. 1).

With the modified DH parameters of :mod:`kinematics.design`, writing
``c_i = cos(theta_i)``, ``s_i = sin(theta_i)`` and

    A = d3 + c3 d4                (distance of P to the axis of joint 2, signed)
    u = d2 + c2 A,   v = r2 + s3 d4

the position of P in the base frame is

    x = c1 u - s1 v,   y = s1 u + c1 v,   z = -s2 A.

The half cross-section coordinates are ``rho = sqrt(x^2 + y^2) = sqrt(u^2 + v^2)``
and ``z``; both are independent of theta1. This closed form is checked against
the product of the modified DH matrices in the tests.
"""

from __future__ import annotations

import numpy as np

from ._arrays import as_triples
from .design import Design, require_design
from .transforms import mdh_transform

__all__ = ["forward_kinematics", "half_section", "rho_z", "dh_transforms", "joint_positions"]


def _uvz(design: Design, theta2: np.ndarray, theta3: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d2, d3, d4, r2 = design.lengths
    A = d3 + np.cos(theta3) * d4
    u = d2 + np.cos(theta2) * A
    v = r2 + np.sin(theta3) * d4
    return u, v, -np.sin(theta2) * A


def forward_kinematics(design: Design, q: object) -> np.ndarray:
    """Position of the operation point P.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 3), rad
        Joint angles (theta1, theta2, theta3).

    Returns
    -------
    ndarray, shape (..., 3)
        (x, y, z) of P in the base frame, in the design's unit.
    """
    require_design(design)
    q = as_triples("q", q)
    u, v, z = _uvz(design, q[..., 1], q[..., 2])
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    return np.stack([c1 * u - s1 * v, s1 * u + c1 * v, z], axis=-1)


def half_section(design: Design, q: object) -> np.ndarray:
    """Coordinates (rho, z) of P in the half cross-section (paper, Sec. II).

    Parameters
    ----------
    q : array_like, shape (..., 3) rad; theta1 is ignored.

    Returns
    -------
    ndarray, shape (..., 2): rho = sqrt(x^2 + y^2) >= 0 and z.
    """
    require_design(design)
    q = as_triples("q", q)
    u, v, z = _uvz(design, q[..., 1], q[..., 2])
    return np.stack([np.hypot(u, v), z], axis=-1)


def rho_z(points: object) -> np.ndarray:
    """Operation points (x, y, z) -> half cross-section coordinates (rho, z), rho = sqrt(x^2 + y^2).

    Parameters
    ----------
    points : array_like, shape (..., 3), any length unit.

    Returns
    -------
    ndarray, shape (..., 2), same unit.
    """
    p = as_triples("points", points)
    return np.stack([np.hypot(p[..., 0], p[..., 1]), p[..., 2]], axis=-1)


def dh_transforms(design: Design, q: object) -> np.ndarray:
    """Frames 1, 2, 3 and the operation-point frame in the base frame.

    Returns
    -------
    ndarray, shape (..., 4, 4, 4)
        ``T[..., k, :, :]`` is the pose of frame k+1 (k = 0, 1, 2) and of the
        frame at P (k = 3), from the product of modified DH matrices.
    """
    require_design(design)
    q = as_triples("q", q)
    d2, d3, d4, r2 = design.lengths
    T1 = mdh_transform(0.0, 0.0, q[..., 0], 0.0)
    T2 = T1 @ mdh_transform(-np.pi / 2, d2, q[..., 1], r2)
    T3 = T2 @ mdh_transform(np.pi / 2, d3, q[..., 2], 0.0)
    TP = T3 @ mdh_transform(0.0, d4, np.zeros_like(q[..., 0]), 0.0)
    return np.stack([T1, T2, T3, TP], axis=-3)


def joint_positions(design: Design, q: object) -> np.ndarray:
    """Points of the kinematic chain for drawing the robot.

    Returns
    -------
    ndarray, shape (..., 5, 3)
        Base origin O, the foot of the common normal on axis 2 (origin of
        frame 2 shifted back by r2), origin of frame 2, origin of frame 3, P.
    """
    T = dh_transforms(design, q)
    o2 = T[..., 1, :3, 3]
    foot = o2 - design.r2 * T[..., 1, :3, 2]
    origin = np.zeros_like(o2)
    return np.stack([origin, foot, o2, T[..., 2, :3, 3], T[..., 3, :3, 3]], axis=-2)
