"""The two polynomials of a 3R chain: det(J) in (q2, q3) and the IK polynomial in theta3.

Notation (modified DH, theta_j = q_j + theta_offset_j, c_j = cos theta_j, ...). In frame 2
(after Rot(z, theta2)) the operation point is ``w(theta3) = (0, 0, r2) + Rot(x, alpha3)
((d3, 0, 0) + Rot(z, theta3) (px, py, pz + r3))``, and relative to axis 1, in the frame
of joint 1 at theta1 = 0 shifted by r1 along axis 1,

    g = (d2, 0, 0) + Rot(x, alpha2) Rot(z, theta2) w.

With R = |g|^2 = rho^2 + Z^2 (rho the distance to axis 1, Z = g_z the height along it)

    E := R - d2^2 - |w|^2          = 2 d2 (c2 w_x - s2 w_y)
    F := Z - cos(alpha2) w_z        = sin(alpha2) (s2 w_x + c2 w_y)

are linear in (c2, s2) with coefficient vectors (w_x, -w_y), (w_y, w_x) that are
orthogonal and both of length n = sqrt(w_x^2 + w_y^2). Eliminating theta2:

    f(theta3) = sin(alpha2)^2 E^2 + 4 d2^2 F^2 - 4 d2^2 sin(alpha2)^2 n^2 = 0     (IK)

a trigonometric polynomial of degree 2 in theta3 (|w|^2 and w_z have degree 1, n^2
degree 2), whose coefficients are linear in (R^2, R, Z^2, Z, 1). For the seed's
family it is 4 sin(alpha2)^2 d2^2 = 4 d2^2 times kinematics.inverse's f.
theta2 = atan2(h w_x - e w_y, e w_x + h w_y) with e = E / (2 d2), h = F / sin(alpha2).
The elimination needs d2 != 0 and sin(alpha2) != 0 (axes 1 and 2 neither meeting
nor parallel).

det(J) does not depend on q1; in frame 2 the columns of joints 2 and 3 do not depend
on theta2 and the column of joint 1 has degree 1 in theta2, so det(J) is a
trigonometric polynomial of degree 1 in q2 and (at most) 3 in q3. Its Fourier
coefficients are obtained exactly (to rounding) from a 4 x 8 grid by a 2-D DFT.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .description import MDHChain
from .forward import as_mdh, chain_jacobian
from ..transforms import mdh_transform

__all__ = ["DetPolynomial", "det_polynomial", "ik_polynomial_map", "ik_coefficients",
           "frame2_point", "joint1_coordinates"]

#: Orders of det(J): |k2| <= 1 in q2, |k3| <= 3 in q3.
DET_ORDER_Q2, DET_ORDER_Q3 = 1, 3
_GRID_Q2, _GRID_Q3 = 4, 8


def frame2_point(c: MDHChain, theta3: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(w_x, w_y, w_z): the operation point in frame 2 before Trans(z, r2) is undone (see module docstring)."""
    px, py, pz = c.point
    c3, s3 = np.cos(theta3), np.sin(theta3)
    ux, uy, uz = c3 * px - s3 * py, s3 * px + c3 * py, pz + c.r[2]
    ca3, sa3 = np.cos(c.alpha[2]), np.sin(c.alpha[2])
    return c.d[2] + ux, ca3 * uy - sa3 * uz, c.r[1] + sa3 * uy + ca3 * uz


def joint1_coordinates(c: MDHChain, points: np.ndarray) -> np.ndarray:
    """World points (..., 3) in the frame of joint 1 at q1 = -theta_offset1, shifted down by r1 (g coordinates)."""
    B0 = c.base @ mdh_transform(c.alpha[0], c.d[0], 0.0, 0.0)
    p1 = (points - B0[:3, 3]) @ B0[:3, :3]
    return p1 - np.array([0.0, 0.0, c.r[0]])


def _trig2_fit(values: np.ndarray) -> np.ndarray:
    """Coefficients (a0, a1, b1, a2, b2) of a degree-<=2 trig polynomial from its values at 2 pi k / 8, k < 8."""
    F = np.fft.rfft(values, axis=-1) / values.shape[-1]
    return np.stack([F[..., 0].real, 2 * F[..., 1].real, -2 * F[..., 1].imag,
                     2 * F[..., 2].real, -2 * F[..., 2].imag], axis=-1)


def ik_polynomial_map(chain: object) -> np.ndarray:
    """M (5, 5) with coefficients of f(theta3) = [R^2, R, Z^2, Z, 1] @ M (eq. (IK) of the module docstring)."""
    c = as_mdh(chain)
    t = 2 * np.pi * np.arange(8) / 8
    wx, wy, wz = frame2_point(c, t)
    d2, ca2, sa2 = c.d[1], np.cos(c.alpha[1]), np.sin(c.alpha[1])
    K = d2**2 + wx**2 + wy**2 + wz**2
    one = np.ones_like(t)
    rows = [sa2**2 * one, -2 * sa2**2 * K, 4 * d2**2 * one, -8 * d2**2 * ca2 * wz,
            sa2**2 * K**2 + 4 * d2**2 * ca2**2 * wz**2 - 4 * d2**2 * sa2**2 * (wx**2 + wy**2)]
    return _trig2_fit(np.stack(rows))


def ik_coefficients(M: np.ndarray, R: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """Coefficients (..., 5) of f(theta3) for squared distances R and heights Z (shape (...)) to axis 1."""
    monomials = np.stack(np.broadcast_arrays(R * R, R, Z * Z, Z, np.ones_like(R)), axis=-1)
    return monomials @ M


@dataclass(frozen=True)
class DetPolynomial:
    """det(J)(q2, q3) = Re sum_{k2, k3} C[k2 + 1, k3 + 3] exp(i (k2 q2 + k3 q3)), C Hermitian.

    Attributes
    ----------
    C : ndarray complex, shape (3, 7); k2 in -1..1, k3 in -3..3 (chain unit^3).
    """

    C: np.ndarray

    def _in_q3(self, q3: np.ndarray, order: int) -> np.ndarray:
        k3 = np.arange(-DET_ORDER_Q3, DET_ORDER_Q3 + 1)
        e = (1j * k3) ** order * np.exp(1j * np.multiply.outer(np.asarray(q3, dtype=float), k3))
        return e @ self.C.T  # (..., 3): the coefficient of exp(i k2 q2), k2 = -1, 0, 1

    def theta2_form(self, q3: object, order: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a, b, c) with d^order/dq3^order det = a cos q2 + b sin q2 + c, each shape of q3."""
        E = self._in_q3(np.asarray(q3, dtype=float), order)
        return 2 * E[..., 2].real, -2 * E[..., 2].imag, E[..., 1].real

    def __call__(self, q2: object, q3: object, d2: int = 0, d3: int = 0) -> np.ndarray:
        """det(J) (or its partial derivative d2 times in q2, d3 times in q3), broadcast of q2 and q3."""
        q2 = np.asarray(q2, dtype=float)
        E = self._in_q3(np.asarray(q3, dtype=float), d3)
        k2 = np.arange(-DET_ORDER_Q2, DET_ORDER_Q2 + 1)
        e2 = (1j * k2) ** d2 * np.exp(1j * q2[..., None] * k2)
        return np.sum(E * e2, axis=-1).real


def det_polynomial(chain: object) -> DetPolynomial:
    """The Fourier coefficients of det(J) over (q2, q3), exact to rounding (from a 4 x 8 DFT grid)."""
    q2 = 2 * np.pi * np.arange(_GRID_Q2) / _GRID_Q2
    q3 = 2 * np.pi * np.arange(_GRID_Q3) / _GRID_Q3
    Q2, Q3 = np.meshgrid(q2, q3, indexing="ij")
    q = np.stack([np.zeros_like(Q2), Q2, Q3], axis=-1)
    D = np.linalg.det(chain_jacobian(chain, q))
    F = np.fft.fft2(D) / D.size
    k2 = np.arange(-DET_ORDER_Q2, DET_ORDER_Q2 + 1)
    k3 = np.arange(-DET_ORDER_Q3, DET_ORDER_Q3 + 1)
    return DetPolynomial(C=F[np.ix_(k2 % _GRID_Q2, k3 % _GRID_Q3)])
