"""The one kinematic abstraction the planning stack works on: a Design or any generic 3R chain.

Every planning module (search, optimize, certify, endpoints, exact, aspects, evidence,
witness, oracle, posture) takes a ``system`` -- a :class:`kinematics.Design` or an
``MDHChain | DHChain | POEChain`` -- and turns it into a :class:`PlanningModel` with
:func:`as_model`. The model gives, in one vocabulary:

* FK, the Jacobian (also to extended precision), every IK solution, the half section;
* det(J) (which never depends on q1) as terms ``A_j cos(k_j . (q2, q3) - phi_j)``
  (:class:`kinematics.det_form.DetTerms`; the bounds of :mod:`kinematics.det_form` apply to
  them), scalar callbacks for OMPL, and a CasADi expression with the coefficients as parameters;
* 60-digit FK for the end-point proof (:mod:`planning.mp_kinematics`) and a Lipschitz
  constant of J;
* the cusps, a point just inside one (:mod:`planning.witness`) and, for the seed's family
  only, the lens construction beside a singular line (:mod:`planning.lens`);
* the normalisation (lengths in a unit where they are O(1)).

:class:`DesignModel` delegates to the seed family's closed forms (:mod:`kinematics`), so every
result for a Design is the one computed before this abstraction existed;
:class:`planning.chain_model.ChainModel` is the generic chain. Models are frozen and hashable
(caches key on them) and :func:`as_model` caches one per system.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from kinematics import Design, det_jacobian, forward_kinematics, half_section, inverse_kinematics, jacobian
from kinematics._arrays import as_triples
from kinematics.angles import wrap_angle
from kinematics.cusps import Cusp, find_cusps
from kinematics.det_form import DetTerms, det_from_trig, det_terms, scalar_det, scalar_det_and_gradient
from kinematics.errors import DegenerateDesignError, InvalidInputError, UnreachablePointError
from kinematics.forward import rho_z
from kinematics.jacobian import det_eq1
from kinematics.singularities import branch_theta3

from .mp_kinematics import design_fk, exact
from .scale import normalize

__all__ = ["PlanningModel", "DesignModel", "as_model"]


class PlanningModel:
    """What the planning stack needs of a manipulator (module docstring); subclasses are frozen dataclasses.

    Attributes and methods (q: (..., 3) rad; points: (..., 3) length unit):
    kind : 'design' | 'chain'; system : the Design or chain (MDH form) it was built from
    reach : scale of the same-point tolerance (length unit); length_sum : bound of the FK terms' sizes
    det(q), forward(q), jacobian(q), proof_jacobians(q) (float64, longdouble), inverse(points)
    terms : DetTerms of det(J); det_parameters : floats for :meth:`casadi_det`
    fk_mp(x) : FK of an mpf configuration (list of 3 mpf); jacobian_lipschitz() : float
    section(points) : (..., 2) (rho, z); cusps() : list; cusp_gap, cusp_label, point_inside, lens_site
    normalized() : (model, unit); as_dict() : JSON-ready description
    """

    kind: str = ""

    def solve_point(self, point: object) -> np.ndarray:
        """Distinct IK solutions of one point, shape (n, 3) rad; UnreachablePointError if there is none."""
        p = as_triples("point", point)
        if p.shape != (3,):
            raise InvalidInputError(f"point must have shape (3,), got {p.shape}")
        sol = self.inverse(p)
        if sol.count == 0:
            raise UnreachablePointError(f"point {p.tolist()} is not reachable by {self}")
        return sol.q[: int(sol.count)]

    def require_generic(self) -> None:
        """DegenerateDesignError where the oracle and the aspects are not defined (default: never)."""

    def det_grid(self, theta: np.ndarray) -> np.ndarray:
        """det(J) on the grid (theta2_i, theta3_j) of the angles theta (n,) rad, shape (n, n): the value
        :meth:`det` gives at each point (q1 = 0), computed from the n cosines and sines of each axis."""
        T2, T3 = np.meshgrid(theta, theta, indexing="ij")
        return self.det(np.stack([np.zeros_like(T2), T2, T3], axis=-1))


@dataclass(frozen=True)
class DesignModel(PlanningModel):
    """The seed's orthogonal design, through the closed forms of :mod:`kinematics` (identical results)."""

    design: Design
    kind = "design"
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
        import casadi as ca

        return det_from_trig(prm[0], prm[1], prm[2], prm[3], ca.cos(X[:, 1]), ca.cos(X[:, 2]), ca.sin(X[:, 2]))

    @cached_property
    def _mp_lengths(self) -> tuple:
        return tuple(exact(self.design.lengths))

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

    def lens_site(self, cusp: Cusp):
        from .lens import lens_site

        return lens_site(self.design, cusp)

    def normalized(self) -> tuple["DesignModel", float]:
        norm, d2 = normalize(self.design)
        return as_model(norm), d2

    def as_dict(self) -> dict:
        return self.design.as_dict()

    def require_generic(self) -> None:
        if self.design.r2 == 0.0:
            raise DegenerateDesignError("r2 = 0 is a non-generic design: the oracle and the aspects need r2 != 0")


@functools.lru_cache(maxsize=256)
def _cached_model(system) -> PlanningModel:
    if isinstance(system, Design):
        return DesignModel(system)
    from .chain_model import ChainModel, chain_model_system

    return ChainModel(chain_model_system(system))


def as_model(system: object) -> PlanningModel:
    """The planning model of a Design or an MDHChain | DHChain | POEChain (cached), or the model itself.

    Raises InvalidInputError for anything else (the message names what is accepted).
    """
    if isinstance(system, PlanningModel):
        return system
    from kinematics.chains import DHChain, MDHChain, POEChain

    if not isinstance(system, (Design, MDHChain, DHChain, POEChain)):
        raise InvalidInputError(f"design must be a kinematics.Design or a chain (MDHChain, DHChain, POEChain), "
                                f"got {type(system).__name__}")
    return _cached_model(system)
