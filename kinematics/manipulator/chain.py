"""Any 3R chain as a :class:`~kinematics.manipulator.protocol.Manipulator` (its MDH form and numeric analysis)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..chains.analysis import ChainAnalysis, analyse_chain
from ..chains.conversions import to_poe
from ..chains.description import DHChain, MDHChain
from ..chains.documents import chain_document
from ..chains.forward import as_mdh, chain_forward, chain_jacobian
from ..chains.inverse import chain_inverse
from ..chains.polynomials import DetPolynomial, det_polynomial, joint1_coordinates
from ..chains.singular import singular_components
from ..ik_roots import IKSolutions
from .protocol import DEFAULT_SINGULAR_SAMPLES, CuspPoint, Labels, NodePoint, SingularBranch, scaled_base

__all__ = ["ChainManipulator"]


@dataclass(frozen=True, kw_only=True)
class ChainManipulator(Labels):
    """Any 3R chain (MDH / DH / POE; kept as given, analysed in its MDH form), module docstring."""

    chain: object

    def __post_init__(self) -> None:
        as_mdh(self.chain)  # InvalidInputError for anything but a chain
        super().__post_init__()

    @cached_property
    def mdh(self) -> MDHChain:
        """The chain's MDH form (the chain itself if MDH)."""
        return as_mdh(self.chain)

    @property
    def base(self) -> np.ndarray:
        return np.array(self.mdh.base)

    @property
    def tool_point(self) -> np.ndarray:
        return np.array(self.mdh.point)

    @property
    def length_scale(self) -> float:
        return self.mdh.length_scale

    def forward(self, q: object) -> np.ndarray:
        return chain_forward(self.mdh, q)

    def jacobian(self, q: object) -> np.ndarray:
        return chain_jacobian(self.mdh, q)

    def det(self, q: object) -> np.ndarray:
        return np.linalg.det(self.jacobian(q))

    def det_polynomial(self) -> DetPolynomial:
        return det_polynomial(self.mdh)

    def inverse(self, points: object) -> IKSolutions:
        return chain_inverse(self.mdh, points)

    def singular_set(self, samples: int = DEFAULT_SINGULAR_SAMPLES) -> list[SingularBranch]:
        c = self.mdh
        out = []
        for comp in singular_components(c, samples):
            q = np.stack([np.zeros_like(comp.q[:, 0]), comp.q[:, 0], comp.q[:, 1]], axis=-1)
            g1 = joint1_coordinates(c, chain_forward(c, q))
            out.append(SingularBranch(comp.kind, comp.q, np.stack([np.hypot(g1[:, 0], g1[:, 1]), g1[:, 2]], -1)))
        return out

    @cached_property
    def analysis(self) -> ChainAnalysis:
        """The chain's numeric analysis (kinematics.chains.analysis.analyse_chain), computed once."""
        return analyse_chain(self.mdh)

    def cusps(self) -> list[CuspPoint]:
        return [CuspPoint(q=c.q, rho=c.rho, z=c.z) for c in self.analysis.cusps]

    def nodes(self) -> list[NodePoint] | None:
        nodes = self.analysis.nodes
        return None if nodes is None else [NodePoint(q_a=n.qa, q_b=n.qb, rho=n.rho, z=n.z) for n in nodes]

    def aspects(self) -> int | None:
        return self.analysis.aspects

    def normalized(self) -> tuple["ChainManipulator", float]:
        """The chain in a power of two near its length scale (an exact scaling), and that unit."""
        c = self.mdh
        unit = math.ldexp(1.0, math.frexp(c.length_scale)[1])
        scaled = MDHChain(alpha=c.alpha, d=c.d / unit, r=c.r / unit, theta_offset=c.theta_offset,
                          point=c.point / unit, base=scaled_base(c.base, unit))
        return ChainManipulator(chain=scaled, name=self.name, source=self.source, limits=self.limits), unit

    def as_chain(self) -> MDHChain:
        return self.mdh

    def as_dict(self) -> dict:
        """The chain document of the chain as given (its POE form's where a DH form has a base: a document
        holds no base)."""
        c = self.chain
        placed = isinstance(c, (MDHChain, DHChain)) and not np.array_equal(c.base, np.eye(4))
        return self.described(chain_document(to_poe(c) if placed else c))
