"""The seed's orthogonal design as a planning model (:class:`DesignModel`, the fast path of
:class:`planning.base.PlanningModel`): every member delegates to the closed forms of :mod:`kinematics`,
so every result for a Design is the one computed before the planning abstraction existed.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from kinematics import Design, det_jacobian, forward_kinematics, half_section, inverse_kinematics, jacobian
from kinematics.angles import wrap_angle
from kinematics.cusps import Cusp, find_cusps
from kinematics.det_form import DetTerms, det_from_trig, det_terms, scalar_det, scalar_det_and_gradient
from kinematics.errors import DegenerateDesignError
from kinematics.forward import rho_z
from kinematics.jacobian import det_eq1
from kinematics.singularities import branch_theta3

from .base import PlanningModel
from .lens import LensSite, lens_site
from .mp_kinematics import design_fk, exact
from .scale import normalize

__all__ = ["DesignModel", "design_model_of"]


@dataclass(frozen=True)
class DesignModel(PlanningModel):
    """The seed's orthogonal design, through the closed forms of :mod:`kinematics` (identical results)."""

    design: Design
    n_det_parameters = 4

    def __str__(self) -> str:
        return str(self.design)

    @property
    def system(self) -> Design:
        return self.design

    @property
    def reach(self) -> float:
        return self.design.reach

    @property
    def length_sum(self) -> float:
        d = self.design
        return d.d2 + d.d3 + d.d4 + abs(d.r2)

    def det(self, q: object) -> np.ndarray:
        return det_jacobian(self.design, q)

    def det_grid(self, theta: np.ndarray) -> np.ndarray:
        """det(J) on the grid theta x theta (:meth:`PlanningModel.det_grid`): eq. (1) broadcast over the axes,
        elementwise the same operations as :meth:`det`."""
        t = np.asarray(theta, dtype=float)
        return self.design.d4 * det_eq1(self.design, t[:, None], t[None, :])

    def forward(self, q: object) -> np.ndarray:
        return forward_kinematics(self.design, q)

    def jacobian(self, q: object) -> np.ndarray:
        return jacobian(self.design, q)

    def proof_jacobians(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(J in float64, J in np.longdouble) at q (..., 3) for the end-point proof: the second evaluated
        in longdouble arithmetic, the first within a few ulps of |J| of the true J."""
        return jacobian(self.design, q), jacobian(self.design, np.asarray(q).astype(np.longdouble))

    def inverse(self, points: object):
        return inverse_kinematics(self.design, points)

    @cached_property
    def terms(self) -> DetTerms:
        return det_terms(self.design)

    def scalar_det(self):
        return scalar_det(self.design)

    def scalar_det_and_gradient(self):
        return scalar_det_and_gradient(self.design)

    @property
    def det_parameters(self) -> tuple[float, ...]:
        return self.design.lengths

    @staticmethod
    def casadi_det(prm, X):
        """det(J) of the waypoints X (n, 3) (CasADi) with prm[0:4] = (d2, d3, d4, r2): eq. (1)."""
        import casadi as ca  # deferred: CasADi is loaded only when a path is optimised

        return det_from_trig(prm[0], prm[1], prm[2], prm[3], ca.cos(X[:, 1]), ca.cos(X[:, 2]), ca.sin(X[:, 2]))

    @cached_property
    def _mp_lengths(self) -> tuple:
        return tuple(exact(self.design.lengths))

    def casadi_forward(self, q):
        """FK (eq. of :func:`kinematics.forward_kinematics`) of the symbolic q (CasADi SX (3,))."""
        import casadi as ca  # deferred: CasADi is loaded only when a placement is optimised

        d2, d3, d4, r2 = self.design.lengths
        A = d3 + ca.cos(q[2]) * d4
        u, v, z = d2 + ca.cos(q[1]) * A, r2 + ca.sin(q[2]) * d4, -ca.sin(q[1]) * A
        return ca.vertcat(ca.cos(q[0]) * u - ca.sin(q[0]) * v, ca.sin(q[0]) * u + ca.cos(q[0]) * v, z)

    @property
    def axis_1(self) -> np.ndarray:
        return np.array([0.0, 0.0, 1.0])

    def fk_mp(self, x: list) -> list:
        return design_fk(self._mp_lengths, x)

    def jacobian_lipschitz(self) -> float:
        """L with ||J(x) - J(y)|| <= L |x - y| (2-norms, rad), everywhere.

        FK = Rz(theta1) g(theta2, theta3), g = (u, v, z) (:mod:`kinematics.forward`), so for a
        unit direction h = (h1, h') ``|D2 FK[h, h]| <= |D2 g[h', h']| + 2 |h1| |Dg h'| + h1^2 |(u, v)|``
        with ``|D2 g[h', h']| <= (d3 + 2 d4) |h'|^2``, ``|Dg h'| <= c |h'|``,
        ``c = sqrt((d3 + d4)^2 + d4^2)``, ``|(u, v)| <= R = sqrt((d2 + d3 + d4)^2 + (|r2| + d4)^2)``;
        hence ``|D2 FK[h, h]| <=`` the largest eigenvalue of ``[[R, c], [c, d3 + 2 d4]]``, which
        bounds ``|D2 FK[h, k]|`` too (polarisation) and so the Lipschitz constant of J.
        """
        d2, d3, d4, r2 = self.design.lengths
        R = float(np.hypot(d2 + d3 + d4, abs(r2) + d4))
        c = float(np.hypot(d3 + d4, d4))
        b = d3 + 2 * d4
        return float(0.5 * (R + b) + np.hypot(0.5 * (R - b), c)) * (1 + 1e-12)

    def section(self, points: object) -> np.ndarray:
        return rho_z(points)

    def cusps(self) -> list[Cusp]:
        return find_cusps(self.design, samples=512)

    @staticmethod
    def cusp_gap(cusp: Cusp, cusps: list[Cusp]) -> float:
        """Distance in theta2 (rad, on the circle) to the nearest other cusp on the same curve."""
        others = [c.q[1] for c in cusps if c.boundary == cusp.boundary and c is not cusp]
        if not others:
            return math.pi
        return float(np.min(np.abs(wrap_angle(np.array(others) - cusp.q[1]))))

    @staticmethod
    def cusp_label(cusp: Cusp) -> str:
        return f"cusp on {cusp.boundary} at theta2={cusp.q[1]:.6g}"

    def point_inside(self, cusp: Cusp, tau: float) -> np.ndarray:
        """P = (rho, 0, z): midpoint in the half-section of the images of S at theta2_c +- tau."""
        branch = "S1" if cusp.boundary == "WS1" else "S2"
        t2 = cusp.q[1] + np.array([-tau, tau])
        q = np.stack([np.zeros(2), t2, branch_theta3(self.design, t2, branch)], axis=-1)
        rho, z = half_section(self.design, q).mean(axis=0)
        return np.array([rho, 0.0, z])

    def lens_site(self, cusp: Cusp) -> LensSite | None:
        return lens_site(self.design, cusp)

    def normalized(self) -> tuple["DesignModel", float]:
        norm, d2 = normalize(self.design)
        return design_model_of(norm), d2

    def as_dict(self) -> dict:
        return self.design.as_dict()

    def require_generic(self) -> None:
        if self.design.r2 == 0.0:
            raise DegenerateDesignError("r2 = 0 is a non-generic design: the oracle and the aspects need r2 != 0")


@functools.lru_cache(maxsize=256)
def design_model_of(design: Design) -> DesignModel:
    """The (cached) DesignModel of a Design."""
    return DesignModel(design)
