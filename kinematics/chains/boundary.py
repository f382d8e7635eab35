"""Closed forms along the singular set of many 3R chains at once: det(J), R, Z, kappa and the margin.

Every function takes :class:`ShoulderParameters` (arrays of shape (n,), one entry per
chain) and internal joint angles theta2, theta3 (rad) of shape (n, ...), and works in
the joint-1 coordinates of kinematics.chains.polynomials (the point relative to axis 1):

    u = Rot(z, theta3) (px, py, pz),  pz = point_z + r3
    w = (d3 + u_x, cos(alpha3) u_y - sin(alpha3) u_z, r2 + sin(alpha3) u_y + cos(alpha3) u_z)
    g = (d2, 0, 0) + Rot(x, alpha2) Rot(z, theta2) w

    R = |g|^2 = d2^2 + |w|^2 + 2 d2 (c2 w_x - s2 w_y),   Z = cos(alpha2) w_z + sin(alpha2) (s2 w_x + c2 w_y).

det(J) (with the columns of joints 2 and 3 written in frame 2, and R2 = Rot(x, alpha2) Rot(z, theta2))
is (R2^T (e_z x g)) . (v2 x v3), v2 = e_z x w, v3 = Rot(x, alpha3) (e_z x u):

    det(J) = a(theta3) cos theta2 + b(theta3) sin theta2 + c(theta3),

a, b, c trigonometric polynomials of degree 3 in theta3 whose coefficients are read off
8 samples by a DFT (exact to rounding). kappa = f''(theta3; R, Z), the second derivative
of the IK polynomial f (kinematics.chains.polynomials, eq. (IK)) at the double root theta3
of a singular configuration; it vanishes at a cusp. Its partial derivatives are exact
(chain rule through R and Z), for Newton's method on (det, kappa) = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..ik_roots import deflated
from .forward import as_mdh

__all__ = ["shoulder_parameters", "ShoulderParameters", "det_coefficients", "det_terms", "det_value", "rz", "ik_maps",
           "ik_coefficients_of", "kappa", "kappa_gradient", "margin_numerator", "trig_series"]

#: Orders of the trigonometric polynomials a, b, c in theta3.
DET_ORDER = 3
_DFT = 8


@dataclass(frozen=True)
class ShoulderParameters:
    """The parameters of n chains that fix the singular set and the IK polynomial, arrays (n,) (rad, length).

    alpha2, d2, r2, alpha3, d3: modified DH of joints 2 and 3; (px, py, pz): the operation point in
    frame 3 with r3 added to its z coordinate (only r3 + point_z enters the position).
    """

    alpha2: np.ndarray
    d2: np.ndarray
    r2: np.ndarray
    alpha3: np.ndarray
    d3: np.ndarray
    px: np.ndarray
    py: np.ndarray
    pz: np.ndarray

    @property
    def n(self) -> int:
        return int(self.d2.shape[0])

    def take(self, rows: np.ndarray) -> "ShoulderParameters":
        """The parameters of the chains ``rows`` (index array)."""
        return ShoulderParameters(*(getattr(self, f)[rows] for f in _FIELDS))

    def expand(self, ndim: int) -> "ShoulderParameters":
        """Fields reshaped to (n, 1, ..., 1) with ``ndim`` axes, to broadcast against angles of that rank."""
        shape = (self.n,) + (1,) * (ndim - 1)
        return ShoulderParameters(*(getattr(self, f).reshape(shape) for f in _FIELDS))


_FIELDS = ("alpha2", "d2", "r2", "alpha3", "d3", "px", "py", "pz")


def shoulder_parameters(chain: object) -> tuple[ShoulderParameters, np.ndarray]:
    """The :class:`ShoulderParameters` (n = 1) of one chain and its offsets (theta2 - q2, theta3 - q3)."""
    c = as_mdh(chain)
    p = ShoulderParameters(*(np.array([float(v)]) for v in (
        c.alpha[1], c.d[1], c.r[1], c.alpha[2], c.d[2], c.point[0], c.point[1], c.point[2] + c.r[2])))
    return p, np.array([c.theta_offset[1], c.theta_offset[2]])


def _cols(p: ShoulderParameters, ndim: int) -> ShoulderParameters:
    return p.expand(max(ndim, 1))


def frame2(p: ShoulderParameters, theta3: np.ndarray, order: int = 0) -> tuple[np.ndarray, ...]:
    """(u_x, u_y, w_x, w_y, w_z) or their order-th derivatives in theta3 (order 0..2); theta3 (n, ...)."""
    q = _cols(p, theta3.ndim)
    c3, s3 = np.cos(theta3), np.sin(theta3)
    ux, uy = c3 * q.px - s3 * q.py, s3 * q.px + c3 * q.py
    uz = q.pz * (order == 0)
    if order == 1:
        ux, uy = -uy, ux
    elif order == 2:
        ux, uy = -ux, -uy
    ca3, sa3 = np.cos(q.alpha3), np.sin(q.alpha3)
    wx = ux + (q.d3 if order == 0 else 0.0)
    wy = ca3 * uy - sa3 * uz
    wz = sa3 * uy + ca3 * uz + (q.r2 if order == 0 else 0.0)
    return ux, uy, wx, wy, wz


def det_terms(p: ShoulderParameters, theta3: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(a, b, c) of det(J) = a cos theta2 + b sin theta2 + c (module docstring), theta3 (n, ...), closed form."""
    q = _cols(p, theta3.ndim)
    ux, uy, wx, wy, wz = frame2(p, theta3)
    ca2, sa2, ca3, sa3 = np.cos(q.alpha2), np.sin(q.alpha2), np.cos(q.alpha3), np.sin(q.alpha3)
    # v2 = e_z x w, v3 = Rot(x, alpha3) (e_z x u), V = v2 x v3
    v2 = (-wy, wx, 0.0 * wx)
    v3 = (-uy, ca3 * ux, sa3 * ux)
    V = (v2[1] * v3[2] - v2[2] * v3[1], v2[2] * v3[0] - v2[0] * v3[2], v2[0] * v3[1] - v2[1] * v3[0])
    A_c = (sa2 * wz, q.d2 * ca2 + 0.0 * wz, -sa2 * wx)
    A_s = (q.d2 * ca2 + 0.0 * wz, -sa2 * wz, sa2 * wy)
    A_0 = (-ca2 * wy, ca2 * wx, -q.d2 * sa2 + 0.0 * wz)

    def dot(A):
        return A[0] * V[0] + A[1] * V[1] + A[2] * V[2]

    return dot(A_c), dot(A_s), dot(A_0)


def det_coefficients(p: ShoulderParameters) -> np.ndarray:
    """Real Fourier coefficients (n, 3, 7) of (a, b, c) in theta3: [a0, a1, b1, a2, b2, a3, b3] each (chain unit^3)."""
    t = np.broadcast_to(2 * np.pi * np.arange(_DFT) / _DFT, (p.n, _DFT))
    F = np.fft.rfft(np.stack(det_terms(p, t), axis=1), axis=-1) / _DFT
    cols = [F[..., 0].real]
    for k in range(1, DET_ORDER + 1):
        cols += [2 * F[..., k].real, -2 * F[..., k].imag]
    return np.stack(cols, axis=-1)


def trig_series(coef: np.ndarray, t: np.ndarray, order: int = 0) -> np.ndarray:
    """d^order/dt^order of coef[..., 0] + sum_k coef[..., 2k-1] cos kt + coef[..., 2k] sin kt; coef broadcast with t."""
    out = coef[..., 0] * (order == 0)
    c1, s1 = np.cos(t), np.sin(t)
    ck, sk = c1, s1
    # the order-th derivative of cos(kt) is k^order cos(kt + order pi / 2); cos(kt), sin(kt) by the angle sum
    co, so = ((1, 0), (0, 1), (-1, 0), (0, -1))[order % 4]
    for k in range(1, (coef.shape[-1] - 1) // 2 + 1):
        if k > 1:
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
        cos_phase, sin_phase = (ck * co - sk * so, sk * co + ck * so) if order else (ck, sk)
        out = out + k**order * (coef[..., 2 * k - 1] * cos_phase + coef[..., 2 * k] * sin_phase)
    return out


def det_value(D: np.ndarray, theta2: np.ndarray, theta3: np.ndarray, d2: int = 0, d3: int = 0) -> np.ndarray:
    """det(J) or a partial derivative (d2 times in theta2, d3 in theta3); D (n, 3, 7) from det_coefficients."""
    shape = (D.shape[0],) + (1,) * (theta3.ndim - 1)
    a, b, c = (trig_series(D[:, i].reshape(shape + (7,)), theta3, d3) for i in range(3))
    phase = theta2 + d2 * np.pi / 2
    return a * np.cos(phase) + b * np.sin(phase) + c * (d2 == 0)


def rz(p: ShoulderParameters, theta2: np.ndarray, theta3: np.ndarray, grad: bool = False):
    """R = rho^2 + Z^2 and Z at (theta2, theta3); with ``grad`` also (R_2, R_3, Z_2, Z_3), the partials."""
    q = _cols(p, theta3.ndim)
    ca2, sa2 = np.cos(q.alpha2), np.sin(q.alpha2)
    c2, s2 = np.cos(theta2), np.sin(theta2)
    _, _, wx, wy, wz = frame2(p, theta3)
    R = q.d2**2 + wx * wx + wy * wy + wz * wz + 2 * q.d2 * (c2 * wx - s2 * wy)
    Z = ca2 * wz + sa2 * (s2 * wx + c2 * wy)
    if not grad:
        return R, Z
    _, _, dx, dy, dz = frame2(p, theta3, 1)
    R2 = -2 * q.d2 * (s2 * wx + c2 * wy)
    Z2 = sa2 * (c2 * wx - s2 * wy)
    R3 = 2 * (wx * dx + wy * dy + wz * dz) + 2 * q.d2 * (c2 * dx - s2 * dy)
    Z3 = ca2 * dz + sa2 * (s2 * dx + c2 * dy)
    return R, Z, (R2, R3, Z2, Z3)


def ik_maps(p: ShoulderParameters) -> np.ndarray:
    """M (n, 5, 5): f(theta3) coefficients = [R^2, R, Z^2, Z, 1] @ M (kinematics.chains.polynomials, eq. (IK))."""
    t = np.broadcast_to(2 * np.pi * np.arange(_DFT) / _DFT, (p.n, _DFT))
    _, _, wx, wy, wz = frame2(p, t)
    q = _cols(p, 2)
    d2, ca2, sa2 = q.d2, np.cos(q.alpha2), np.sin(q.alpha2)
    K = d2**2 + wx**2 + wy**2 + wz**2
    one = np.ones_like(t)
    rows = np.stack([sa2**2 * one, -2 * sa2**2 * K, 4 * d2**2 * one, -8 * d2**2 * ca2 * wz,
                     sa2**2 * K**2 + 4 * d2**2 * ca2**2 * wz**2 - 4 * d2**2 * sa2**2 * (wx**2 + wy**2)], axis=1)
    F = np.fft.rfft(rows, axis=-1) / _DFT
    return np.stack([F[..., 0].real, 2 * F[..., 1].real, -2 * F[..., 1].imag,
                     2 * F[..., 2].real, -2 * F[..., 2].imag], axis=-1)


def ik_coefficients_of(M: np.ndarray, R: np.ndarray, Z: np.ndarray, dR: int = 0, dZ: int = 0) -> np.ndarray:
    """Coefficients (n, ..., 5) of f (or of its derivative once in R or in Z) at R, Z of shape (n, ...)."""
    one, zero = np.ones_like(R), np.zeros_like(R)
    if dR:
        mono = (2 * R, one, zero, zero, zero)
    elif dZ:
        mono = (zero, zero, 2 * Z, one, zero)
    else:
        mono = (R * R, R, Z * Z, Z, one)
    mono = np.stack(np.broadcast_arrays(*mono), axis=-1)
    inner = int(np.prod(mono.shape[1:-1], dtype=int))
    return np.matmul(mono.reshape(M.shape[0], inner, 5), M).reshape(mono.shape)


def kappa(p: ShoulderParameters, M: np.ndarray, theta2: np.ndarray, theta3: np.ndarray) -> np.ndarray:
    """f''(theta3; R(theta2, theta3), Z(theta2, theta3)) (chain unit^4 per rad^2): zero at a cusp."""
    R, Z = rz(p, theta2, theta3)
    return trig_series(ik_coefficients_of(M, R, Z), theta3, 2)


def kappa_gradient(p: ShoulderParameters, M: np.ndarray, theta2: np.ndarray, theta3: np.ndarray):
    """(kappa, d kappa / d theta2, d kappa / d theta3), exact (chain rule through R and Z)."""
    R, Z, (R2, R3, Z2, Z3) = rz(p, theta2, theta3, grad=True)
    coef = ik_coefficients_of(M, R, Z)
    fR = trig_series(ik_coefficients_of(M, R, Z, dR=1), theta3, 2)
    fZ = trig_series(ik_coefficients_of(M, R, Z, dZ=1), theta3, 2)
    k = trig_series(coef, theta3, 2)
    return k, fR * R2 + fZ * Z2, trig_series(coef, theta3, 3) + fR * R3 + fZ * Z3


def margin_numerator(coef: np.ndarray, theta0: np.ndarray) -> np.ndarray:
    """beta^2 + gamma^2 - alpha^2 of g = f / (1 - cos(theta - theta0)) (kinematics.chains.analysis).

    Positive where the two IK solutions other than the double root theta0 are real; zero where
    they coincide (the point lies on the image of a second singular configuration: a node or a
    tangency). coef (n, ..., 5) of f, theta0 (n, ...).
    """
    a1, b1, a2, b2 = coef[..., 1], coef[..., 2], coef[..., 3], coef[..., 4]
    alpha, beta, gamma = deflated(a1, b1, a2, b2, np.cos(theta0), np.sin(theta0))
    return beta * beta + gamma * gamma - alpha * alpha
