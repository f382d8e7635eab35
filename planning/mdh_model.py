"""The planning model of a generic 3R chain in modified-DH form (:class:`ChainModel`, the general
implementation of :class:`planning.base.PlanningModel`; :mod:`planning.model` picks it).

The chain is used in its modified-DH form (:func:`kinematics.chains.forward.as_mdh`; an MDH
chain as given, a DH or POE chain through its exact conversion), which *defines* the
manipulator every certificate is about. Its pieces:

* det(J)(q2, q3) as the eleven terms of :func:`planning.mp_kinematics.chain_det_terms`
  (exact Fourier coefficients from 60-digit determinants), evaluated in float64 as
  ``sum_j A_j cos(k_j . (q2, q3) - phi_j)``, whose rounding the allowance of
  :func:`kinematics.det_form.rounding_allowance` covers (it models exactly this evaluation);
* FK, Jacobian, IK from :mod:`kinematics.chains`; the extended-precision Jacobian and the
  60-digit FK from :mod:`planning.mp_kinematics`;
* a Lipschitz constant of J (:meth:`ChainModel.jacobian_lipschitz`);
* the cusps from :func:`kinematics.chains.analyse_chain` (and those it set aside as crossings
  where no crossing is, :mod:`planning.hidden_cusps`; for a generic chain without either, those
  hidden between the samples of a singular loop, :mod:`planning.kappa_guard`) and a point just inside one
  (:meth:`ChainModel.point_inside`): the two points of the singular curve at arc length
  +- tau from the cusp (tangent step, then Newton back onto det = 0), the midpoint of their
  images in the half section (joint-1 coordinates, as ``ChainCusp.rho, z``), mapped back to
  the world frame. The branches of a Whitney cusp's image are ``(a t^2, +-b t^3)`` to
  leading order, so for small tau that midpoint lies inside the cusp;
* no lens construction (:mod:`planning.lens` is the orthogonal family's): a cusp beside a
  singular line that no witness certifies leaves the oracle 'inconclusive', with the reason;
* the chains without a cusp by a theorem on their parameters (:attr:`ChainModel.no_cusp_theorem`):
  axes 2 and 3 parallel, or the orthogonal family with r2 = 0 (:func:`kinematics.chains.structure.chain_structure`,
  ``no_cusp_reason``), or an IK polynomial of degree < 2 in theta3 (:func:`kinematics.chains.inverse.ik_degree`:
  at most two IK solutions at a regular point, and the FK map T^3 -> R^3 has degree 0 (a point beyond
  the reach has none), so the signs of det(J) at the solutions of a regular point sum to 0: the two are
  of opposite signs and no nonsingular path joins them). Their cusps are none, whatever sampling finds
  within rounding of the continua of IK solutions such chains have;
* :meth:`ChainModel.require_generic` refuses the degenerate chains (det(J) = 0 identically: axes 2 and 3
  one line, or the point on axis 3) and those whose axes 1 and 2 are parallel or meet.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from kinematics._arrays import as_triples
from kinematics.chains import MDHChain, chain_forward, chain_inverse, chain_jacobian, to_poe
from kinematics.chains.documents import chain_document as write_chain_document
from kinematics.chains.analysis import ChainCusp
from kinematics.chains.forward import as_mdh, chain_frames as float_frames
from kinematics.chains.polynomials import joint1_coordinates
from kinematics.chains.transforms import mdh_transform
from kinematics.det_form import DetTerms
from kinematics.errors import InvalidDesignError

from .base import PlanningModel
from .mdh_cusps import ChainCusps
from .mp_kinematics import CHAIN_FREQUENCIES, chain_det_terms, chain_frames, chain_jacobian as mp_jacobian
from .mp_kinematics import chain_parameters, exact

__all__ = ["ChainModel", "chain_model_of", "chain_model_system", "chain_document"]

_NEWTON_STEPS = 30


def chain_model_system(chain: object) -> MDHChain:
    """The MDH form a ChainModel is built on; InvalidDesignError for a chain of zero size."""
    c = as_mdh(chain)
    if not c.length_scale > 0.0:
        raise InvalidDesignError("the chain has no length (every d, r and the point are 0)")
    return c


def chain_document(chain: MDHChain) -> dict:
    """The chain as a chain document (:func:`kinematics.chains.documents.chain_document`, which
    :func:`~kinematics.chains.documents.parse_chain_document` reads back): its MDH form, or its POE form
    (:func:`kinematics.chains.to_poe`) where it has a base transform, which a document cannot hold."""
    return write_chain_document(to_poe(chain) if not np.array_equal(chain.base, np.eye(4)) else chain)


def _scaled(c: MDHChain, unit: float) -> MDHChain:
    base = np.array(c.base)
    base[:3, 3] /= unit
    return MDHChain(alpha=c.alpha, d=c.d / unit, r=c.r / unit, theta_offset=c.theta_offset, point=c.point / unit,
                    base=base)


@dataclass(frozen=True)
class ChainModel(ChainCusps, PlanningModel):
    """A generic 3R chain (module docstring); ``chain`` is its MDH form."""

    chain: MDHChain
    n_det_parameters = 2 * len(CHAIN_FREQUENCIES)

    def __str__(self) -> str:
        c = self.chain
        return (f"MDHChain(alpha={c.alpha.tolist()}, d={c.d.tolist()}, r={c.r.tolist()}, "
                f"theta_offset={c.theta_offset.tolist()}, point={c.point.tolist()})")

    @property
    def system(self) -> MDHChain:
        return self.chain

    @property
    def reach(self) -> float:
        return self.chain.length_scale

    @property
    def length_sum(self) -> float:
        return self.chain.length_scale

    @cached_property
    def terms(self) -> DetTerms:
        return chain_det_terms(self.chain)

    def det(self, q: object) -> np.ndarray:
        """det(J) at q (..., 3) rad from the exact terms (module docstring), length unit^3.

        Evaluated as ``a(q3) cos q2 + b(q3) sin q2 + c(q3)`` over the harmonics of q3 (the rows of
        :meth:`_trig_rows`, built by the angle-addition formulas): four trigonometric calls per point
        instead of eleven; each term's rounding stays within a few ulps of its amplitude, far inside
        :func:`kinematics.det_form.rounding_allowance`.
        """
        q = np.asarray(q, dtype=float)
        return self._det_of(q[..., 1], q[..., 2])

    def det_grid(self, theta: np.ndarray) -> np.ndarray:
        """det(J) on the grid theta x theta (:meth:`PlanningModel.det_grid`): the series of :meth:`det` over
        the n values of each axis, broadcast (elementwise the same operations, so the same values)."""
        t = np.asarray(theta, dtype=float)
        return self._det_of(t[:, None], t[None, :])

    def _det_of(self, q2: np.ndarray, q3: np.ndarray) -> np.ndarray:
        """``a(q3) cos q2 + b(q3) sin q2 + c(q3)`` for broadcastable q2, q3 (rad), length unit^3."""
        x, y = np.cos(q3), np.sin(q3)
        x2, y2 = x * x - y * y, 2.0 * x * y
        H = (x, y, x2, y2, x2 * x - y2 * y, y2 * x + x2 * y)

        def series(row):  # elementwise, so a point's value never depends on the batch it is in
            total = row[0]
            for coefficient, h in zip(row[1:], H):
                total = total + coefficient * h
            return total

        a, b, c = self._trig_rows
        return series(a) * np.cos(q2) + series(b) * np.sin(q2) + series(c)

    def det_gradient(self, q23: np.ndarray) -> np.ndarray:
        """(d det / d q2, d det / d q3) at q23 (..., 2) rad, shape (..., 2)."""
        amp, freq, phase = self.terms
        return -(np.sin(q23 @ freq.T - phase) * amp) @ freq

    def forward(self, q: object) -> np.ndarray:
        return chain_forward(self.chain, q)

    def jacobian(self, q: object) -> np.ndarray:
        return chain_jacobian(self.chain, np.asarray(q, dtype=float))

    def proof_jacobians(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(J in float64, J in np.longdouble) at the float64 configurations q (..., 3): the 60-digit
        Jacobian rounded (float64 products of the chain's matrices may lose more than a few ulps of |J|)."""
        q = np.asarray(q, dtype=float)
        flat = q.reshape(-1, 3)
        out = np.empty((flat.shape[0], 3, 3), dtype=np.longdouble)
        for i, x in enumerate(flat):
            J = mp_jacobian(self._mp, exact(x))
            for r, row in enumerate(J):
                for k, v in enumerate(row):  # two float64 parts: exact in longdouble to ~2^-106
                    hi = float(v)
                    out[i, r, k] = np.longdouble(hi) + np.longdouble(float(v - hi))
        out = out.reshape(q.shape[:-1] + (3, 3))
        return out.astype(float), out

    def inverse(self, points: object):
        return chain_inverse(self.chain, points)

    def scalar_det(self):
        f = self.scalar_det_and_gradient()
        return lambda q2, q3: f(q2, q3)[0]

    @cached_property
    def _trig_rows(self) -> tuple:
        """Coefficients over (1, c3, s3, c6, s6, c9, s9) of a, b, c with det = a cos q2 + b sin q2 + c."""
        amp, freq, phase = self.terms
        a, b, c = np.zeros(7), np.zeros(7), np.zeros(7)
        for A, (k2, k3), phi in zip(amp, freq.astype(int), phase):
            m = abs(k3)
            sgn = 1.0 if k3 >= 0 else -1.0
            # cos(k3 q3 - phi) = cos(phi) C_m + sgn sin(phi) S_m; sin(k3 q3 - phi) = sgn cos(phi) S_m - sin(phi) C_m
            cos_row, sin_row = np.zeros(7), np.zeros(7)
            if m == 0:
                cos_row[0], sin_row[0] = math.cos(phi), -math.sin(phi)
            else:
                cos_row[2 * m - 1], cos_row[2 * m] = math.cos(phi), sgn * math.sin(phi)
                sin_row[2 * m - 1], sin_row[2 * m] = -math.sin(phi), sgn * math.cos(phi)
            if k2 == 0:
                c += A * cos_row
            else:
                a += A * cos_row
                b -= A * sin_row
        return tuple(a.tolist()), tuple(b.tolist()), tuple(c.tolist())

    def scalar_det_and_gradient(self):
        """(q2, q3) -> (det, d/dq2, d/dq3) on Python floats (for OMPL callbacks)."""
        (a0, a1, a2, a3, a4, a5, a6), (b0, b1, b2, b3, b4, b5, b6), (c0, c1, c2, c3, c4, c5, c6) = self._trig_rows
        cos, sin = math.cos, math.sin

        def det_and_gradient(q2: float, q3: float) -> tuple[float, float, float]:
            x, y = cos(q3), sin(q3)
            x2, y2 = x * x - y * y, 2.0 * x * y
            x3, y3 = x2 * x - y2 * y, y2 * x + x2 * y
            A = a0 + a1 * x + a2 * y + a3 * x2 + a4 * y2 + a5 * x3 + a6 * y3
            B = b0 + b1 * x + b2 * y + b3 * x2 + b4 * y2 + b5 * x3 + b6 * y3
            C = c0 + c1 * x + c2 * y + c3 * x2 + c4 * y2 + c5 * x3 + c6 * y3
            dA = -a1 * y + a2 * x + 2.0 * (a4 * x2 - a3 * y2) + 3.0 * (a6 * x3 - a5 * y3)
            dB = -b1 * y + b2 * x + 2.0 * (b4 * x2 - b3 * y2) + 3.0 * (b6 * x3 - b5 * y3)
            dC = -c1 * y + c2 * x + 2.0 * (c4 * x2 - c3 * y2) + 3.0 * (c6 * x3 - c5 * y3)
            c2_, s2_ = cos(q2), sin(q2)
            return A * c2_ + B * s2_ + C, -A * s2_ + B * c2_, dA * c2_ + dB * s2_ + dC

        return det_and_gradient

    @property
    def det_parameters(self) -> tuple[float, ...]:
        amp, _, phase = self.terms
        return (*amp.tolist(), *phase.tolist())

    def casadi_forward(self, q):
        """FK of the symbolic q (CasADi SX (3,)): base @ T1 T2 T3 applied to the point (MDH, eq. of mdh_transform)."""
        import casadi as ca  # deferred: CasADi is loaded only when a placement is optimised

        c = self.chain
        T = ca.DM(c.base)
        for j in range(3):
            theta = q[j] + c.theta_offset[j]
            ct, st, cal, sal = ca.cos(theta), ca.sin(theta), math.cos(c.alpha[j]), math.sin(c.alpha[j])
            rows = ((ct, -st, 0, c.d[j]), (cal * st, cal * ct, -sal, -c.r[j] * sal),
                    (sal * st, sal * ct, cal, c.r[j] * cal), (0, 0, 0, 1))
            T = T @ ca.vertcat(*[ca.horzcat(*row) for row in rows])
        return T[:3, :3] @ ca.DM(c.point) + T[:3, 3]

    @property
    def axis_1(self) -> np.ndarray:
        return float_frames(self.chain, np.zeros(3))[0][0, :3, 2]

    @staticmethod
    def casadi_det(prm, X):
        """det(J) of the waypoints X (n, 3) (CasADi) with prm = (A_j..., phi_j...) over CHAIN_FREQUENCIES."""
        import casadi as ca  # deferred: CasADi is loaded only when a path is optimised

        m = len(CHAIN_FREQUENCIES)
        total = 0.0
        for j, (k2, k3) in enumerate(CHAIN_FREQUENCIES):
            total = total + prm[j] * ca.cos(k2 * X[:, 1] + k3 * X[:, 2] - prm[m + j])
        return total

    @cached_property
    def _mp(self) -> tuple:
        return chain_parameters(self.chain)

    def fk_mp(self, x: list) -> list:
        return chain_frames(self._mp, x)[2]

    def jacobian_lipschitz(self) -> float:
        """L with ||J(x) - J(y)|| <= L |x - y| (2-norms, rad), everywhere.

        ``d_j P = z_j x (P - o_j)``; turning joint i <= j rotates z_j, P and o_j about axis i,
        so (Jacobi identity) ``d_i d_j P = z_i x (z_j x (P - o_j))``, of norm <= rho_j, the
        largest |P - o_j|: rho_3 = |point|, rho_2 = rho_3 + |(d3, r3)|, rho_1 = rho_2 + |(d2, r2)|.
        Hence ``|D2 P[h, k]| <= |h|^T M |k| <= lambda_max(M) |h| |k|`` with M_ij = rho_max(i, j).
        """
        c = self.chain
        rho3 = float(np.linalg.norm(c.point))
        rho2 = rho3 + math.hypot(c.d[2], c.r[2])
        rho1 = rho2 + math.hypot(c.d[1], c.r[1])
        rho = np.array([rho1, rho2, rho3])
        M = rho[np.maximum.outer(np.arange(3), np.arange(3))]
        return float(np.linalg.eigvalsh(M)[-1]) * (1 + 1e-9)

    def section(self, points: object) -> np.ndarray:
        """(rho, z) of points (..., 3) in the joint-1 coordinates (distance to axis 1, height along it)."""
        p = as_triples("points", points)
        g = joint1_coordinates(self.chain, p)
        return np.stack([np.hypot(g[..., 0], g[..., 1]), g[..., 2]], axis=-1)

    def point_of_section(self, rho: float, z: float) -> np.ndarray:
        """The world point at (rho, z) of the half section, azimuth 0 in the joint-1 coordinates."""
        c = self.chain
        B0 = c.base @ mdh_transform(c.alpha[0], c.d[0], 0.0, 0.0)
        return B0[:3, :3] @ np.array([rho, 0.0, z + c.r[0]]) + B0[:3, 3]

    def onto_singular(self, q23: np.ndarray) -> np.ndarray:
        """Newton steps along the gradient onto det = 0 (rows of q23 (m, 2))."""
        q = q23.copy()
        for _ in range(_NEWTON_STEPS):
            q0 = np.column_stack([np.zeros(len(q)), q])
            g = self.det_gradient(q)
            q = q - (self.det(q0) / np.maximum(np.sum(g * g, axis=1), 1e-300))[:, None] * g
        return q

    def point_inside(self, cusp: ChainCusp, tau: float) -> np.ndarray:
        """The midpoint of the images of the singular curve at arc length +- tau from the cusp (module docstring)."""
        g = self.det_gradient(cusp.q[1:])
        t = np.array([-g[1], g[0]]) / max(float(np.hypot(*g)), 1e-300)
        q23 = self.onto_singular(cusp.q[1:] + np.outer([-tau, tau], t))
        p = self.forward(np.column_stack([np.zeros(2), q23]))
        rho, z = self.section(p).mean(axis=0)
        return self.point_of_section(float(rho), float(z))

    @staticmethod
    def lens_site(cusp: ChainCusp) -> None:
        return None

    def normalized(self) -> tuple["ChainModel", float]:
        """The chain in a power of two near its length scale (exact scaling), and that unit."""
        unit = math.ldexp(1.0, math.frexp(self.chain.length_scale)[1])
        if unit == 1.0:
            return self, 1.0
        return chain_model_of(_scaled(self.chain, unit)), unit

    def as_dict(self) -> dict:
        return chain_document(self.chain)


@functools.lru_cache(maxsize=256)
def chain_model_of(chain: object) -> ChainModel:
    """The (cached) ChainModel of an MDHChain | DHChain | POEChain (its MDH form, :func:`chain_model_system`)."""
    return ChainModel(chain_model_system(chain))
