"""The seed's orthogonal design as a :class:`~kinematics.manipulator.protocol.Manipulator` (its closed forms)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .._arrays import as_triples
from ..arrangement import count_aspects as design_aspects
from ..chains.conversions import chain_from_design
from ..chains.description import MDHChain, _base
from ..chains.polynomials import DET_ORDER_Q2, DET_ORDER_Q3, DetPolynomial
from ..cusps import find_cusps
from ..design import Design
from ..det_form import fourier_coefficients
from ..errors import InvalidInputError
from ..forward import forward_kinematics, half_section
from ..ik_roots import IKSolutions
from ..inverse import inverse_kinematics
from ..jacobian import det_jacobian, jacobian
from ..nodes import find_nodes as design_nodes
from ..singularities import singular_curves, singular_line_angles
from .chain import ChainManipulator
from .protocol import DEFAULT_SINGULAR_SAMPLES, CuspPoint, Labels, NodePoint, SingularBranch, scaled_base

__all__ = ["OrthogonalManipulator"]


@dataclass(frozen=True, kw_only=True)
class OrthogonalManipulator(Labels):
    """The seed's orthogonal design (its closed forms), optionally placed by ``base`` (module docstring)."""

    design: Design
    placement: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.design, Design):
            raise InvalidInputError(f"design must be a kinematics.Design, got {type(self.design).__name__}")
        super().__post_init__()
        if self.placement is not None:
            object.__setattr__(self, "placement", _base(self.placement))

    @property
    def base(self) -> np.ndarray:
        return np.eye(4) if self.placement is None else self.placement

    @property
    def tool_point(self) -> np.ndarray:
        return np.array([self.design.d4, 0.0, 0.0])

    @property
    def length_scale(self) -> float:
        return self.design.reach

    def forward(self, q: object) -> np.ndarray:
        p = forward_kinematics(self.design, q)
        return p if self.placement is None else p @ self.placement[:3, :3].T + self.placement[:3, 3]

    def jacobian(self, q: object) -> np.ndarray:
        J = jacobian(self.design, q)
        return J if self.placement is None else self.placement[:3, :3] @ J

    def det(self, q: object) -> np.ndarray:
        return det_jacobian(self.design, q)

    def det_polynomial(self) -> DetPolynomial:
        """From the closed form det = d4 sum (a cos m q3 + b sin m q3) cos(q2)^e (kinematics.det_form), exactly."""
        d4 = self.design.d4
        C = np.zeros((2 * DET_ORDER_Q2 + 1, 2 * DET_ORDER_Q3 + 1), dtype=complex)
        for a, b, m, e in fourier_coefficients(*self.design.lengths):
            w = d4 * (0.5 if e else 1.0)  # cos q2 = (exp(i q2) + exp(-i q2)) / 2
            for k2 in ((-1, 1) if e else (0,)):
                if m == 0:
                    C[k2 + 1, 3] += w * a
                else:  # a cos + b sin = ((a - i b) exp(i m q3) + (a + i b) exp(-i m q3)) / 2
                    C[k2 + 1, 3 + m] += w * (a - 1j * b) / 2
                    C[k2 + 1, 3 - m] += w * (a + 1j * b) / 2
        return DetPolynomial(C=C)

    def inverse(self, points: object) -> IKSolutions:
        p = as_triples("point", points)
        if self.placement is not None:
            p = (p - self.placement[:3, 3]) @ self.placement[:3, :3]
        return inverse_kinematics(self.design, p)

    def singular_set(self, samples: int = DEFAULT_SINGULAR_SAMPLES) -> list[SingularBranch]:
        if self.design.r2 == 0.0:
            return self._chain.singular_set(samples)
        curves = singular_curves(self.design, samples)
        out = [SingularBranch("loop", curves.joint[s], curves.section["W" + s], s) for s in ("S1", "S2")]
        q2 = np.linspace(-np.pi, np.pi, samples)
        for t3 in singular_line_angles(self.design):
            q = np.stack([q2, np.full_like(q2, t3)], axis=-1)
            section = half_section(self.design, np.stack([np.zeros_like(q2), q2, q[:, 1]], axis=-1))
            out.append(SingularBranch("line", q, section, "line"))
        return out

    def cusps(self) -> list[CuspPoint]:
        if self.design.r2 == 0.0:
            return []  # no cusp by a theorem (kinematics.chains.structure)
        return [CuspPoint(q=c.q, rho=c.rho, z=c.z, boundary=c.boundary) for c in find_cusps(self.design)]

    def nodes(self) -> list[NodePoint] | None:
        if self.design.r2 == 0.0:
            return self._chain.nodes()
        return [NodePoint(q_a=n.q_a, q_b=n.q_b, rho=n.rho, z=n.z) for n in design_nodes(self.design)]

    def aspects(self) -> int | None:
        if self.design.r2 == 0.0:
            return self._chain.aspects()
        nd = self.design.normalized()
        return int(design_aspects(np.array([nd.d3]), np.array([nd.d4]), np.array([nd.r2]))[0])

    def normalized(self) -> tuple["OrthogonalManipulator", float]:
        d2 = self.design.d2
        base = None if self.placement is None else scaled_base(self.placement, d2)
        return OrthogonalManipulator(design=self.design.normalized(), name=self.name, source=self.source,
                                     limits=self.limits, placement=base), d2

    def as_chain(self) -> MDHChain:
        c = chain_from_design(self.design)
        if self.placement is None:
            return c
        return MDHChain(alpha=c.alpha, d=c.d, r=c.r, theta_offset=c.theta_offset, point=c.point, base=self.placement)

    @cached_property
    def _chain(self) -> "ChainManipulator":
        return ChainManipulator(chain=self.as_chain(), name=self.name, source=self.source, limits=self.limits)

    def as_dict(self) -> dict:
        out = self.described(self.design.as_dict())
        if self.placement is not None:
            out["base"] = self.placement.tolist()
        return out
