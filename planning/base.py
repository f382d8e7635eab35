"""The interface the planning stack needs of a manipulator: :class:`PlanningModel` (an ABC).

Two implementations: :class:`planning.design_model.DesignModel` (the seed's orthogonal design through
its closed forms, the fast path) and :class:`planning.mdh_model.ChainModel` (any generic 3R chain in
modified-DH form, the general one); :func:`planning.model.as_model` picks one. Everything the oracle
reads of a model is a typed member declared here, with a default where one implementation has nothing
to say (no cusp theorem, no singular lines, no chain analysis), so no caller asks which kind it has.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from kinematics._arrays import as_triples
from kinematics.det_form import DetTerms
from kinematics.errors import InvalidInputError, UnreachablePointError

__all__ = ["AnalysisFacts", "PlanningModel"]


@dataclass(frozen=True)
class AnalysisFacts:
    """What a chain's own analysis says beside the cusps (evidence of :func:`planning.oracle.cuspidality_oracle`).

    structure : special positions of the axes in words ([] in general position); ik_degree : 2, 1 or 0
    aspects_exact : int or None, :func:`kinematics.chains.count_aspects`; generic : the singular set is smooth
    set_aside_cusps, lens_crossings : counts (:mod:`planning.hidden_cusps`)
    kappa_guard : :class:`planning.kappa_guard.KappaGuard` or None (not run)
    """

    structure: tuple[str, ...]
    ik_degree: int
    aspects_exact: int | None
    generic: bool
    set_aside_cusps: int
    lens_crossings: int
    kappa_guard: object | None


class PlanningModel(ABC):
    """What the planning stack needs of a manipulator (module docstring); subclasses are frozen dataclasses.

    q: (..., 3) rad; points: (..., 3) length unit. ``system`` is the Design or chain (MDH form) it was
    built from; ``reach`` the scale of the same-point tolerance; ``length_sum`` a bound of the FK terms'
    sizes; ``terms`` the DetTerms of det(J) and ``det_parameters`` their floats for :meth:`casadi_det`
    (``n_det_parameters`` of them).
    """

    n_det_parameters: int = 0

    @property
    @abstractmethod
    def system(self) -> object: ...

    @property
    @abstractmethod
    def reach(self) -> float: ...

    @property
    @abstractmethod
    def length_sum(self) -> float: ...

    @property
    @abstractmethod
    def terms(self) -> DetTerms: ...

    @property
    @abstractmethod
    def det_parameters(self) -> tuple[float, ...]: ...

    @abstractmethod
    def det(self, q: object) -> np.ndarray:
        """det(J) at q (..., 3), shape (...), length unit^3."""

    @abstractmethod
    def forward(self, q: object) -> np.ndarray:
        """FK, shape (..., 3)."""

    @abstractmethod
    def jacobian(self, q: object) -> np.ndarray:
        """J, shape (..., 3, 3)."""

    @abstractmethod
    def proof_jacobians(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(J in float64, J in np.longdouble) at q for the end-point proof."""

    @abstractmethod
    def inverse(self, points: object):
        """Every IK solution of points (..., 3): a result with ``q``, ``count``, ``continuum``."""

    @abstractmethod
    def scalar_det_and_gradient(self):
        """(q2, q3) -> (det, d/dq2, d/dq3) on Python floats (OMPL callbacks)."""

    @abstractmethod
    def scalar_det(self):
        """(q2, q3) -> det on Python floats (OMPL callbacks)."""

    @staticmethod
    @abstractmethod
    def casadi_det(prm, X):
        """det(J) of the CasADi waypoints X (n, 3) with the det parameters prm."""

    @abstractmethod
    def casadi_forward(self, q):
        """FK of the symbolic configuration q (CasADi SX, shape (3,)): the point in the base frame, (3,)."""

    @property
    @abstractmethod
    def axis_1(self) -> np.ndarray:
        """Direction of joint axis 1 in the base frame, a unit vector of shape (3,)."""

    @abstractmethod
    def fk_mp(self, x: list) -> list:
        """FK of an mpf configuration (list of 3 mpf), 60 digits."""

    @abstractmethod
    def jacobian_lipschitz(self) -> float:
        """L with ||J(x) - J(y)|| <= L |x - y| (2-norms, rad), everywhere."""

    @abstractmethod
    def section(self, points: object) -> np.ndarray:
        """(rho, z) of points (..., 3), shape (..., 2)."""

    @abstractmethod
    def cusps(self) -> list:
        """The cusps the witness search starts from."""

    @staticmethod
    @abstractmethod
    def cusp_gap(cusp, cusps: list) -> float:
        """Distance (rad) to the nearest other cusp."""

    @staticmethod
    @abstractmethod
    def cusp_label(cusp) -> str:
        """The cusp in words (a witness' source)."""

    @abstractmethod
    def point_inside(self, cusp, tau: float) -> np.ndarray:
        """A point just inside the cusp at scale tau (rad), shape (3,)."""

    @abstractmethod
    def lens_site(self, cusp):
        """The lens construction beside a singular line (:mod:`planning.lens`), or None."""

    @abstractmethod
    def normalized(self) -> tuple["PlanningModel", float]:
        """(the model in a unit where its lengths are O(1), that unit)."""

    @abstractmethod
    def as_dict(self) -> dict:
        """JSON-ready description (``"design"`` or ``"chain"`` of the oracle's JSON)."""

    def det_grid(self, theta: np.ndarray) -> np.ndarray:
        """det(J) on the grid (theta2_i, theta3_j) of the angles theta (n,) rad, shape (n, n): the value
        :meth:`det` gives at each point (q1 = 0)."""
        T2, T3 = np.meshgrid(theta, theta, indexing="ij")
        return self.det(np.stack([np.zeros_like(T2), T2, T3], axis=-1))

    def cusp_points(self, cusps: list) -> list:
        """(rho, z) of each cusp, as :func:`kinematics.cusps.find_cusps` or classify reports it."""
        return [(c.rho, c.z) for c in cusps]

    def cusps_beside_a_line(self, cusps: list, neighbourhood: float) -> list[str]:
        """The cusps within ``neighbourhood`` (rad of q3) of a singular line, in words, where no lens
        construction is available (default: none)."""
        return []

    @property
    def no_cusp_theorem(self) -> str | None:
        """Why the manipulator has no cusp, from its parameters alone, or None (default)."""
        return None

    def analysis_facts(self) -> AnalysisFacts | None:
        """The chain analysis' own facts for the evidence, or None (a model without one)."""
        return None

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
