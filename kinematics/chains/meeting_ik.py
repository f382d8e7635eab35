"""Every IK solution of a 3R chain whose axes 1 and 2 meet (MDH d2 = 0 to TOL_STRUCTURE), in closed form.

With d2 = 0 the origin of the joint-1 coordinates g (kinematics.chains.polynomials) is the common point O of
axes 1 and 2, and g = Rot(x, alpha2) Rot(z, theta2) w(theta3). So (kinematics.chains.meeting)

    R = |g|^2 = |w(theta3)|^2 = k0 + k1 cos theta3 + k2 sin theta3                   (MEET-1)
    Z - cos(alpha2) w_z = sin(alpha2) n sin(theta2 + psi),  n = |(w_x, w_y)|, psi = atan2(w_y, w_x)

give at most two theta3, for each at most two theta2, and theta1 = atan2(g_y, g_x) - atan2(gy(theta2), gx(theta2)).
A root of either equation is double where its two roots meet to rounding (|f| <= TOL_F of its size: the point is on
the singular set, the solution has multiplicity 2, or 4 where both are double). The configurations are polished by
Gauss-Newton steps on the full FK (kinematics.ik_roots.gauss_newton; this also takes up an MDH d2 that is not exactly
0) and kept when |FK(q) - p| <= TOL_FK L. ``continuum``: a reached point on axis 1 (theta1 free), on axis 2 (n = 0,
theta2 free), or, where |w|^2 is constant (a degenerate chain), every point at that distance from O (no rows).
"""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from ..ik_roots import TOL_F, TOL_FK
from .description import MDHChain
from .polish import kept_solutions
from .polynomials import frame2_point, joint1_coordinates

__all__ = ["meeting_solve"]


def _pairs(level: np.ndarray, a: np.ndarray, b: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, ...]:
    """Roots x of a cos x + b sin x = level (arrays (n,)): (x1, x2, real, double) with x1 = x2 where double.

    Real where |level| - |(a, b)| <= TOL_F size, double where also |(a, b)| - |level| <= TOL_F size."""
    r = np.hypot(a, b)
    tol = TOL_F * size
    real = (r > tol) & (np.abs(level) - r <= tol)
    double = real & (r - np.abs(level) <= tol)
    phi = np.arctan2(b, a)
    delta = np.where(double, 0.0, np.arccos(np.clip(level / np.where(real, r, 1.0), -1.0, 1.0)))
    return phi - delta, phi + delta, real, double


def _joint_23(c: MDHChain, R: np.ndarray, Z: np.ndarray) -> tuple[np.ndarray, ...]:
    """theta (n, 4, 2) = (theta2, theta3) of the points (R, Z) (n,), multiplicities (n, 4), and where f vanishes."""
    t = 2 * np.pi * np.arange(8) / 8
    wx, wy, wz = frame2_point(c, t)
    F = np.fft.rfft(wx**2 + wy**2 + wz**2) / 8
    k0, k1, k2 = F[0].real, 2 * F[1].real, -2 * F[1].imag
    size = abs(k0) + abs(k1) + abs(k2) + np.abs(R)
    t3a, t3b, real3, double3 = _pairs(R - k0, np.full_like(R, k1), np.full_like(R, k2), size)
    vanishing = (np.hypot(k1, k2) <= TOL_F * size) & (np.abs(R - k0) <= TOL_F * size)
    ca2, sa2 = np.cos(c.alpha[1]), np.sin(c.alpha[1])
    theta = np.full(R.shape + (4, 2), np.nan)
    mult = np.zeros(R.shape + (4,), dtype=int)
    for i, (t3, use3) in enumerate(((t3a, real3), (t3b, real3 & ~double3))):
        ux, uy, uz = frame2_point(c, t3)
        # sin(alpha2) (s2 w_x + c2 w_y) = F with s2 w_x + c2 w_y = n cos(theta2 - atan2(w_x, w_y))
        s2 = abs(sa2) * (np.abs(Z) + np.abs(uz) + np.hypot(ux, uy))
        x1, x2, real2, double2 = _pairs((Z - ca2 * uz) * np.sign(sa2), abs(sa2) * uy, abs(sa2) * ux, s2)
        m = np.where(double3, 2, 1)
        for j, (t2, use2) in enumerate(((x1, real2), (x2, real2 & ~double2))):
            ok = use3 & use2 & ~vanishing
            theta[ok, 2 * i + j] = np.stack([t2, t3], axis=-1)[ok]
            mult[ok, 2 * i + j] = (m * np.where(double2, 2, 1))[ok]
    return theta, mult, vanishing


def meeting_solve(c: MDHChain, p: np.ndarray) -> tuple[np.ndarray, ...]:
    """q (n, 4, 3) rad sorted by q3 (NaN rows unused), multiplicities (n, 4), counts (n,), continuum (n,) of the
    points p (n, 3) of a chain whose axes 1 and 2 meet (module docstring)."""
    L = c.length_scale
    g1 = joint1_coordinates(c, p)
    R, Z = np.sum(g1**2, axis=-1), g1[:, 2]
    theta, mult, vanishing = _joint_23(c, R, Z)
    t2, t3 = theta[..., 0], theta[..., 1]
    wx, wy, wz = frame2_point(c, np.nan_to_num(t3))
    c2, s2 = np.cos(t2), np.sin(t2)
    ca2, sa2 = np.cos(c.alpha[1]), np.sin(c.alpha[1])
    gx = c.d[1] + c2 * wx - s2 * wy
    gy = ca2 * (s2 * wx + c2 * wy) - sa2 * wz
    t1 = np.arctan2(g1[:, 1:2], g1[:, 0:1]) - np.arctan2(gy, gx)
    q = wrap_angle(np.stack([t1, t2, t3], axis=-1) - c.theta_offset)
    q, mult, count, order = kept_solutions(c, q, p, mult)
    tiny = TOL_FK * L
    on_axis1 = np.hypot(g1[:, 0], g1[:, 1]) < tiny
    on_axis2 = np.any((np.take_along_axis(np.hypot(wx, wy), order, axis=-1) < tiny) & (mult > 0), axis=-1)
    continuum = ((on_axis1 | on_axis2) & (count > 0)) | vanishing
    return q, mult, count, continuum
