"""The manipulator a scenario is about: the seed's ``Design`` or any 3R chain, behind one interface.

A :class:`Subject` is everything the runner (:func:`scenarios.runner.run_scenario`)
and the two kinds of scenario (:mod:`scenarios.core`) ask of a manipulator: the
``system`` the planning stack takes, its drawable :class:`scenarios.bodies.Body`,
the regions of its half cross-section by IK count, every IK solution of a point,
the oracle and the planner of a posture change, the verdict the scenario is
judged against, the markdown of its analysis, the static picture of its singular
set (:mod:`scenarios.drawing`), the checks of its result and its row of the
summary table. :func:`subject_of` makes the subject of any manipulator; a design
(exactly a chain, :func:`kinematics.chains.chain_from_design`) keeps its closed
forms as the fast path:

* a Design is judged by its **analytic** classification (condition (7) of the
  paper: domains 2-4 cuspidal), with its closed-form singular curves, cusps,
  nodes and workspace topology, :func:`planning.oracle.cuspidality_oracle` and
  :func:`planning.posture.posture_change`; it draws the PNG figure too;
* a chain is judged by its numeric analysis (:func:`kinematics.chains.analyse_chain`:
  a generic 3R chain is cuspidal iff it has a cusp), with its singular components,
  :func:`planning.oracle.cuspidality_oracle` and :func:`planning.posture.posture_change`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from kinematics import Design
from kinematics.chains import analyse_chain, chain_structure
from kinematics.classification import CUSPIDAL_DOMAINS, classify
from kinematics.errors import InvalidDesignError
from kinematics.singularities import singular_curves
from kinematics.topology import Topology, topology
from planning.aspects import AspectMap
from planning.oracle import OracleBudget, OracleResult, cuspidality_oracle
from planning.posture import posture_change

from .analysis import ik_count_grid, ik_solutions, singular_components_drawn
from .bodies import body_of
from .drawing import Picture, components_picture, curves_picture
from .report import chain_markdown, classification_markdown, fmt, wt

__all__ = ["Subject", "subject_of"]


class Subject(ABC):
    """A manipulator as the scenarios see it (module docstring).

    system : what planning takes (Design or chain); body : its drawable geometry; regions : IK counts over its
    half cross-section (the budget's grid); title : the scenario's title (a design moved to another domain says
    so); notes : what the run should say beside its verdict; label : how the text names it ('design', 'chain');
    expected_cuspidal : the verdict the scenario is judged against; context : how the problems name it
    ('design (domain 2)'); topology : the seed family's workspace topology (None for a chain); draws_figure :
    whether the scenario writes its PNG figure; columns : the heading of its summary table (:meth:`cells`).
    """

    label: str
    columns: tuple[str, ...]
    draws_figure: bool = False
    topology: Topology | None = None

    def __init__(self, system: object, grid: int, title: str) -> None:
        self.system, self.title = system, title
        self.body = body_of(system)
        self.regions = ik_count_grid(system, grid)
        self.notes: list[str] = []

    def solve(self, point: np.ndarray) -> np.ndarray:
        """The distinct IK solutions (m, 3) rad of ``point`` (3,)."""
        return ik_solutions(self.system, point)

    @property
    @abstractmethod
    def expected_cuspidal(self) -> bool: ...

    @property
    @abstractmethod
    def context(self) -> str: ...

    @property
    @abstractmethod
    def det_scale(self) -> float:
        """The size of det(J) (length^3): the planner's margin is 1e-6 of it."""

    @abstractmethod
    def oracle(self, seed: int, budget: OracleBudget) -> OracleResult: ...

    @abstractmethod
    def plan(self, point, objective: str, seed: int, time_limit: float, n_waypoints: int | None):
        """A planning.posture.PostureChange at ``point`` (the options of planning.posture.posture_change)."""

    @abstractmethod
    def header(self, amap: AspectMap) -> str:
        """The markdown of the manipulator and its analysis (the text panel's first sections)."""

    @abstractmethod
    def picture(self, target: np.ndarray, centre) -> Picture:
        """The static picture of the singular set, the target and axis 1 (joint square of centre ``centre``)."""

    @abstractmethod
    def assess(self, oracle: OracleResult, amap: AspectMap) -> tuple[list[str], list[str]]:
        """(problems, notes): what contradicts the analysis, and what the run should say beside it."""

    @abstractmethod
    def cells(self) -> tuple[str, ...]:
        """The subject's cells of its summary-table row (:attr:`columns` after the first)."""

    @abstractmethod
    def described(self) -> str:
        """How a script's result line names the analysis ('analytic domain 2', '4 cusps')."""


class _DesignSubject(Subject):
    """The seed's orthogonal design: closed forms throughout (module docstring)."""

    label, draws_figure = "design", True
    columns = ("scenario", "design (d2,d3,d4,r2)", "analytic", "numeric cusps", "topology")

    def __init__(self, design: Design, grid: int, title: str, domain: int | None) -> None:
        cls = classify(design)
        if cls.analytic_domain == 0:
            where = "r2 = 0 (non-generic)" if cls.on_surface == "r2" else f"the separating surface {cls.on_surface}"
            raise InvalidDesignError(f"the design lies on {where}: choose one inside a domain")
        super().__init__(design, grid, title)
        self.classification = cls
        if domain is not None and cls.analytic_domain != domain:
            self.notes.append(f"the design is in domain {cls.analytic_domain}, not the scenario's domain {domain}")
            # the title follows what is shown, not the scenario's name
            self.title = (f"domain {cls.analytic_domain}: {'a' if self.expected_cuspidal else 'no'} nonsingular "
                          f"posture change (design given to the domain-{domain} scenario)")
        self.curves = singular_curves(design, 1025)
        self.topology = topology(design)

    @property
    def expected_cuspidal(self) -> bool:
        return self.classification.analytic_domain in CUSPIDAL_DOMAINS

    @property
    def context(self) -> str:
        return f"design (domain {self.classification.analytic_domain})"

    @property
    def det_scale(self) -> float:
        return self.system.d4 * self.system.reach**2

    def oracle(self, seed: int, budget: OracleBudget) -> OracleResult:
        return cuspidality_oracle(self.system, seed=seed, budget=budget)

    def plan(self, point, objective, seed, time_limit, n_waypoints):
        return posture_change(self.system, point, objective=objective, seed=seed, time_limit=time_limit,
                              n_waypoints=n_waypoints)

    def header(self, amap: AspectMap) -> str:
        return classification_markdown(self.classification, self.topology)

    def picture(self, target: np.ndarray, centre) -> Picture:
        return curves_picture(self.body, self.curves, self.classification.cusps, self.topology.nodes, self.regions,
                              target, centre)

    def assess(self, oracle: OracleResult, amap: AspectMap) -> tuple[list[str], list[str]]:
        cls, topo, problems, notes = self.classification, self.topology, [], []
        if cls.numeric_domain != cls.analytic_domain:
            problems.append(f"numeric domain {cls.numeric_domain} != analytic domain {cls.analytic_domain}")
        if topo.on_surface:
            notes.append(f"the design lies on the topology transition surface {topo.on_surface}")
        elif topo.numeric != topo.analytic:
            problems.append(f"numeric topology WT{topo.numeric} != analytic topology WT{topo.analytic}")
        return problems, notes

    def cells(self) -> tuple[str, ...]:
        c, d = self.classification, self.system
        return (f"{d.d2:g},{d.d3:g},{d.d4:g},{d.r2:g}",
                f"{c.analytic_domain} ({'cusp.' if self.expected_cuspidal else 'non-cusp.'})",
                f"{c.inner}+{c.outer} (dom {c.numeric_domain})",
                f"{wt(self.topology.numeric)}, {len(self.topology.nodes)} nodes")

    def described(self) -> str:
        return f"analytic domain {self.classification.analytic_domain}"


class _ChainSubject(Subject):
    """Any 3R chain (MDH, DH or POE): its numeric analysis (module docstring)."""

    label = "chain"
    columns = ("chain scenario", "numeric cusps", "generic", "aspects")

    def __init__(self, chain: object, grid: int, title: str, source: str) -> None:
        self.analysis = analyse_chain(chain)
        self.source = source
        super().__init__(chain, grid, title)
        theorem = chain_structure(chain).no_cusp_reason
        if theorem is not None:
            self.notes.append(f"no cusp and no posture change by a theorem ({theorem}); the recording shows the "
                              "sampled evidence beside it")
        elif not self.analysis.generic:
            self.notes.append("the chain is non-generic (analyse_chain): 'cuspidal iff a cusp exists' is a theorem "
                              "for generic chains only, so the evidence of the recording is what shows the verdict")

    @property
    def expected_cuspidal(self) -> bool:
        return self.analysis.cuspidal

    @property
    def context(self) -> str:
        a = self.analysis
        return f"chain ({len(a.cusps)} cusps{'' if a.generic else ', non-generic'})"

    @property
    def det_scale(self) -> float:
        return self.body.reach**3

    def oracle(self, seed: int, budget: OracleBudget) -> OracleResult:
        return cuspidality_oracle(self.system, seed=seed, budget=budget)

    def plan(self, point, objective, seed, time_limit, n_waypoints):
        return posture_change(self.system, point, objective=objective, seed=seed, time_limit=time_limit,
                                    n_waypoints=n_waypoints)

    def header(self, amap: AspectMap) -> str:
        return chain_markdown(self.system, self.source, self.analysis, amap)

    def picture(self, target: np.ndarray, centre) -> Picture:
        a = self.analysis
        return components_picture(self.body, singular_components_drawn(self.system, a), a.cusps, a.nodes,
                                  self.regions, target, centre)

    def assess(self, oracle: OracleResult, amap: AspectMap) -> tuple[list[str], list[str]]:
        a, problems, notes = self.analysis, [], []
        if oracle.verdict != "inconclusive" and (oracle.verdict == "cuspidal") != a.cuspidal:
            problems.append(f"the oracle says {oracle.verdict} but the chain has {len(a.cusps)} cusps")
        if a.aspects is None:  # a degenerate arrangement (kinematics.chains.aspects): no exact count to compare
            notes.append(f"the exact aspect count is not defined for this chain; the grid labelling counts {amap.count}")
        elif amap.count < a.aspects:  # the certified labelling never merges two aspects
            problems.append(f"the grid labelling counts {amap.count} aspects, fewer than the exact {a.aspects}")
        elif amap.count > a.aspects:  # it may split one where a neck is narrower than it certifies
            notes.append(f"the grid labelling counts {amap.count} aspects, the exact count is {a.aspects}")
        return problems, notes

    def cells(self) -> tuple[str, ...]:
        a = self.analysis
        return (f"{len(a.cusps)} ({'cusp.' if a.cuspidal else 'non-cusp.'})", fmt(a.generic),
                "-" if a.aspects is None else str(a.aspects))

    def described(self) -> str:
        return f"{len(self.analysis.cusps)} cusps"


def subject_of(manipulator: object, grid: int, title: str, *, domain: int | None = None, source: str = "") -> Subject:
    """The subject of ``manipulator`` (a Design, or an MDHChain | DHChain | POEChain) at ``grid`` pixels across.

    ``domain``: a design scenario's nominal domain (a design elsewhere is noted and retitled); ``source``: where a
    chain comes from (its text panel). InvalidDesignError for a design on a separating surface; DegenerateDesignError
    for a chain whose axes 1 and 2 are parallel or meet (the analysis does not apply).
    """
    if isinstance(manipulator, Design):
        return _DesignSubject(manipulator, grid, title, domain)
    return _ChainSubject(manipulator, grid, title, source)
