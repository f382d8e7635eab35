"""Jacobian of the operation point and its determinant (paper, eq. (1)).

The analytic Jacobian ``J = dP/dq`` of :func:`kinematics.forward.forward_kinematics`
has the determinant

    det(J) = d4 * (d3 + c3 d4) * (s3 d2 + c2 (s3 d3 - c3 r2))

i.e. **d4 times** the right-hand side of the paper's eq. (1): eq. (1) omits the
constant factor d4 > 0, which changes neither the singular set nor the sign
of det(J). This is checked against a central finite-difference Jacobian in
the tests (``tests/kinematics/test_forward_jacobian.py``). Its expanded
trigonometric-polynomial form and the bounds on it are :mod:`kinematics.det_form`.
"""

from __future__ import annotations

import numpy as np

from ._arrays import as_triples
from .design import Design, require_design

__all__ = ["jacobian", "det_jacobian", "det_eq1", "det_gradient"]


# deliberately alike: this docstring and det_jacobian's (the numpydoc layout of one argument q)
def jacobian(design: Design, q: object) -> np.ndarray:
    """Jacobian dP/dq.

    Parameters
    ----------
    q : array_like, shape (..., 3), rad

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``J[..., i, j] = d x_i / d theta_j`` in design units per rad.
    """
    require_design(design)
    q = as_triples("q", q)
    d2, d3, d4, r2 = design.lengths
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    c2, s2 = np.cos(q[..., 1]), np.sin(q[..., 1])
    c3, s3 = np.cos(q[..., 2]), np.sin(q[..., 2])
    A = d3 + c3 * d4
    u = d2 + c2 * A
    v = r2 + s3 * d4
    du2, dz2 = -s2 * A, -c2 * A  # d/dtheta2 of u and z (v does not depend on theta2)
    du3, dv3, dz3 = -c2 * s3 * d4, c3 * d4, s2 * s3 * d4
    J = np.empty(q.shape[:-1] + (3, 3), dtype=q.dtype)  # float64, or np.longdouble for a longdouble q
    J[..., 0, 0], J[..., 1, 0], J[..., 2, 0] = -s1 * u - c1 * v, c1 * u - s1 * v, 0.0
    J[..., 0, 1], J[..., 1, 1], J[..., 2, 1] = c1 * du2, s1 * du2, dz2
    J[..., 0, 2], J[..., 1, 2], J[..., 2, 2] = c1 * du3 - s1 * dv3, s1 * du3 + c1 * dv3, dz3
    return J


def det_eq1(design: Design, theta2: object, theta3: object) -> np.ndarray:
    """Right-hand side of the paper's eq. (1): (d3 + c3 d4)(s3 d2 + c2 (s3 d3 - c3 r2)).

    Parameters
    ----------
    theta2, theta3 : array_like (broadcastable), rad
    """
    d2, d3, d4, r2 = design.lengths
    t2 = np.asarray(theta2, dtype=float)
    t3 = np.asarray(theta3, dtype=float)
    c2, c3, s3 = np.cos(t2), np.cos(t3), np.sin(t3)
    return (d3 + c3 * d4) * (s3 * d2 + c2 * (s3 * d3 - c3 * r2))


# deliberately alike: this docstring and jacobian's (the numpydoc layout of one argument q)
def det_jacobian(design: Design, q: object) -> np.ndarray:
    """det(J) = d4 * eq. (1), independent of theta1.

    Parameters
    ----------
    q : array_like, shape (..., 3), rad

    Returns
    -------
    ndarray, shape (...), in (design unit)^3.
    """
    require_design(design)
    q = as_triples("q", q)
    return design.d4 * det_eq1(design, q[..., 1], q[..., 2])


def det_gradient(design: Design, theta2: object, theta3: object) -> np.ndarray:
    """Gradient of det(J) with respect to (theta2, theta3).

    Returns
    -------
    ndarray, shape (..., 2), (design unit)^3 per rad.
    """
    d2, d3, d4, r2 = design.lengths
    t2 = np.asarray(theta2, dtype=float)
    t3 = np.asarray(theta3, dtype=float)
    c2, s2, c3, s3 = np.cos(t2), np.sin(t2), np.cos(t3), np.sin(t3)
    first = d3 + c3 * d4
    second = s3 * d2 + c2 * (s3 * d3 - c3 * r2)
    d_second_2 = -s2 * (s3 * d3 - c3 * r2)
    d_second_3 = c3 * d2 + c2 * (c3 * d3 + s3 * r2)
    g2 = d4 * first * d_second_2
    g3 = d4 * (-s3 * d4 * second + first * d_second_3)
    return np.stack([g2, g3], axis=-1)
