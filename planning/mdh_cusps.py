"""What a chain's analysis says about its cusps: the :class:`ChainCusps` part of
:class:`planning.mdh_model.ChainModel` (the kinematics are there; see its module docstring).

The cusps are :func:`kinematics.chains.analyse_chain`'s, then those it set aside as crossings where no
crossing is (:mod:`planning.hidden_cusps`), then, for a generic chain without either, those hidden between
the samples of a singular loop (:mod:`planning.kappa_guard`); none for a chain without a cusp by a theorem
on its parameters (:attr:`ChainCusps.no_cusp_theorem`).
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.chains import analyse_chain, base_cross_section
from kinematics.chains.analysis import ChainAnalysis, ChainCusp, ChainKappa
from kinematics.chains.inverse import ik_degree
from kinematics.chains.structure import ChainStructure, chain_structure, require_analysable

from .base import AnalysisFacts
from .hidden_cusps import lens_sites, set_aside_cusps
from .kappa_guard import KappaGuard, kappa_guard

__all__ = ["ChainCusps"]


class ChainCusps:
    """The cusp members of a chain's planning model (a mixin of ChainModel: ``self.chain`` is its MDH form)."""

    @cached_property
    def structure(self) -> ChainStructure:
        """The special positions of the axes (:func:`kinematics.chains.structure.chain_structure`)."""
        return chain_structure(self.chain)

    @cached_property
    def ik_degree(self) -> int:
        """The degree in theta3 of the IK polynomial (:func:`kinematics.chains.inverse.ik_degree`)."""
        return ik_degree(self.chain)

    @cached_property
    def no_cusp_theorem(self) -> str | None:
        """Why the chain has no cusp and no posture change, from its parameters (module docstring), or None."""
        s = self.structure
        if s.no_cusp_reason is not None:  # axes 2 and 3 parallel, or the orthogonal family with r2 = 0
            return s.no_cusp_reason
        if self.ik_degree < 2:
            return (f"the IK polynomial has degree {self.ik_degree} in theta3: at most two IK solutions at a regular "
                    "point, of opposite signs of det(J) (the FK map has degree 0), so no nonsingular path joins "
                    "two of them, no cusp")
        return None

    def require_generic(self) -> None:
        """DegenerateDesignError for axes 1 and 2 parallel or meeting, or det(J) = 0 at every configuration."""
        require_analysable(self.chain)  # the refusal of classify, in its words

    @cached_property
    def analysis(self) -> ChainAnalysis:
        return analyse_chain(self.chain)

    @cached_property
    def kappa(self) -> ChainKappa:
        """kappa(q2, q3) of the chain, the one of :func:`kinematics.chains.analyse_chain`."""
        return ChainKappa(self.chain)

    @cached_property
    def set_aside_cusps(self) -> list[ChainCusp]:
        """Cusps analyse_chain counted as crossings where no crossing is (:mod:`planning.hidden_cusps`)."""
        if self.no_cusp_theorem is not None:
            return []
        return set_aside_cusps(self)

    @cached_property
    def lens_sites(self) -> list[np.ndarray]:
        """Crossings of a singular curve with a singular line of point image: cusps may hide there
        (:func:`planning.hidden_cusps.lens_sites`)."""
        if self.no_cusp_theorem is not None:
            return []
        return lens_sites(self)

    @cached_property
    def kappa_guard(self) -> KappaGuard | None:
        """Cusps hidden between the samples of the singular loops (:func:`planning.kappa_guard.kappa_guard`);
        None where it is not run: a non-generic chain, one without a cusp by a theorem, or one with cusps found
        without it."""
        if self.no_cusp_theorem is not None:
            return None
        if self.analysis.cusps or self.set_aside_cusps or not self.analysis.generic:
            return None
        return kappa_guard(self)

    def cusps(self) -> list[ChainCusp]:
        """analyse_chain's cusps, then :attr:`set_aside_cusps`; without any, for a generic chain, the
        cusps :attr:`kappa_guard` finds in the dips of kappa between samples; none for a chain without a
        cusp by a theorem (:attr:`no_cusp_theorem`)."""
        if self.no_cusp_theorem is not None:
            return []
        found = [*self.analysis.cusps, *self.set_aside_cusps]
        if found or self.kappa_guard is None:
            return found
        return list(self.kappa_guard.cusps)

    def cusp_points(self, cusps: list) -> list:
        """(rho, z) of each cusp in the chain's base frame (:func:`kinematics.chains.base_cross_section`, as
        classify --chain reports them)."""
        if not cusps:
            return []
        return base_cross_section(self.chain, np.array([c.q for c in cusps])).tolist()

    def cusps_beside_a_line(self, cusps: list, neighbourhood: float) -> list[str]:
        """The cusps within ``neighbourhood`` (rad of q3) of a singular line, in words (no lens construction
        exists for a chain: :mod:`planning.lens` is the orthogonal family's)."""
        lines = self.singular_lines()
        out = []
        for c in cusps:
            near = [t for t in lines if abs(float(wrap_angle(t - c.q[2]))) <= neighbourhood]
            if near:
                out.append(f"{self.cusp_label(c)} beside the singular line q3={near[0]:.6g}")
        return out

    def analysis_facts(self) -> AnalysisFacts:
        """The chain analysis' facts for the oracle's evidence (by a theorem: none set aside, no lens crossing,
        no guard: the model's own properties say so)."""
        a = self.analysis
        return AnalysisFacts(structure=tuple(self.structure.reasons), ik_degree=int(self.ik_degree),
                             aspects_exact=None if a.aspects is None else int(a.aspects), generic=bool(a.generic),
                             set_aside_cusps=len(self.set_aside_cusps), lens_crossings=len(self.lens_sites),
                             kappa_guard=self.kappa_guard)

    def singular_lines(self) -> list[float]:
        """q3 of the singular lines (q3 = const for every q2)."""
        return [float(comp.q[0, 1]) for comp in self.analysis.components if comp.kind == "line"]

    @staticmethod
    def cusp_gap(cusp: ChainCusp, cusps: list[ChainCusp]) -> float:
        """Distance in (q2, q3) (rad, on the torus) to the nearest other cusp."""
        others = [c.q[1:] for c in cusps if c is not cusp]
        if not others:
            return math.pi
        return float(np.min(np.linalg.norm(wrap_angle(np.array(others) - cusp.q[1:]), axis=1)))

    @staticmethod
    def cusp_label(cusp: ChainCusp) -> str:
        return f"cusp at (q2, q3)=({cusp.q[1]:.6g}, {cusp.q[2]:.6g})"

