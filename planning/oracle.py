"""The empirical cuspidality oracle: a certified witness, or evidence that none exists.

The witness search near the cusps is :mod:`planning.witness`; the evidence
sample is :mod:`planning.evidence`. The oracle works on the normalised design
(:mod:`planning.scale`); points and det(J) values in the result are in the
design's unit (None where float64 cannot hold a det value).

The verdict is ``'cuspidal'`` only with a certified witness. Otherwise
evidence is gathered from ``budget.sample_points`` seeded random
configurations (their points are reachable): the aspects, whether any aspect
holds two IK solutions of one point, and planner attempts between same-sign
solutions in different aspects, which must fail (a pair proved to lie in two
aspects, :mod:`planning.separation`, is not attempted: ``sample.separated_pairs``).
The witness is the certified planner path; with ``budget.optimize`` it is
optimised with CasADi first (``evidence.witness_optimized``). ``'noncuspidal'`` requires no
cusp, no point with two solutions in one aspect and no successful attempt;
anything else is ``'inconclusive'`` (also when ``budget.time_limit`` runs out).
Everything is seeded: the same design, seed and budget give the same result
(unless a time limit is what stopped the search or the optimisation).

:func:`cuspidality_oracle` takes a Design or any 3R chain (MDHChain | DHChain | POEChain) and decides
on the model of :mod:`planning.model`; the evidence is an :class:`planning.verdict.OracleEvidence`
and the verdict rules (:mod:`planning.verdict`) read its fields. For a chain the cusps are those of
:func:`kinematics.chains.analyse_chain` plus those it sets aside as crossings
where no crossing is (:mod:`planning.hidden_cusps`), and the evidence also holds
``generic``, ``aspects_exact`` (:func:`kinematics.chains.count_aspects`) and
``cusps_set_aside_by_the_analysis``, ``lens_crossings`` and, for a generic chain without cusps,
``kappa_guard`` (:mod:`planning.kappa_guard`: ambiguous dips of kappa make the verdict
'inconclusive'); the result's ``as_dict`` has ``"chain"``
(the MDH form as the issue's JSON document) instead of ``"design"``.

A chain without a cusp by a theorem on its parameters
(:attr:`planning.mdh_cusps.ChainCusps.no_cusp_theorem`: axes 2 and 3 parallel, or an IK
polynomial of degree < 2 in theta3, or the orthogonal form with r2 = 0: ChainStructure.no_cusp_reason)
is 'noncuspidal' with that theorem as the head of its reason,
and the sample as corroboration; no cusp is searched, and 'inconclusive' only where the sample
contradicts the theorem (the chain is then within the tolerance of the special position, not on
it). Its evidence also holds ``structure`` (the special positions of the axes in words,
:func:`kinematics.chains.structure.chain_structure`, [] in general position) and ``ik_degree``
(2, or 1 or 0, :func:`kinematics.chains.inverse.ik_degree`) for every chain. A degenerate chain
(det(J) = 0 at every configuration) and one whose axes 1 and 2 are parallel or meet is refused
(DegenerateDesignError), as by ``classify``. A Design with r2 = 0 is decided as its chain
(:func:`kinematics.chains.chain_from_design`), with ``"design"`` in ``as_dict``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace

import numpy as np

from kinematics import Design
from kinematics.chains import DHChain, MDHChain, POEChain, chain_from_design
from kinematics.design import require_design
from kinematics.errors import InvalidDesignError, InvalidInputError
from kinematics.manipulator import JointLimits, limits_pairs
from kinematics.validation import as_integer

from .aspects import label_aspects
from .base import PlanningModel
from .budget import OracleBudget
from .evidence import gather_evidence
from .limits import as_limits
from .mdh_model import chain_document
from .model import as_model
from .scale import scale_det, scale_point
from .verdict import OracleEvidence, by_evidence, by_theorem
from .witness import SearchStats, Witness, find_witness
from .within_limits import box_sample, cusps_inside, limited_verdict

__all__ = ["OracleBudget", "OracleEvidence", "OracleResult", "Witness", "cuspidality_oracle",
           "find_witness", "VERDICTS", "require_chain", "system_model"]

log = logging.getLogger(__name__)

VERDICTS = ("cuspidal", "noncuspidal", "inconclusive")
#: A cusp of a chain lies beside a singular line when the line is within this distance (rad of q3).
LINE_NEIGHBOURHOOD = 0.3


@dataclass(frozen=True)
class OracleResult:
    """Verdict of :func:`cuspidality_oracle` with its witness or evidence.

    design : Design, or None for a chain; chain : the chain as given (None for a Design)
    verdict : 'cuspidal' | 'noncuspidal' | 'inconclusive'
    witness : Witness or None (not None iff verdict == 'cuspidal')
    evidence : OracleEvidence (reads like its JSON dict; no timings, so equal seeds give equal evidence)
    timings : dict of s (witness search, evidence, total); not part of as_dict
    """

    design: Design | None
    verdict: str
    witness: Witness | None
    evidence: OracleEvidence
    timings: dict = field(default_factory=dict)
    chain: object = None

    def as_dict(self) -> dict:
        """``{"design" or "chain", "verdict", "witness", "evidence"}``, the JSON object of ``cuspidal oracle --json``."""
        if self.chain is not None:
            head = {"chain": chain_document(as_model(self.chain).system)}
        else:
            head = {"design": self.design.as_dict()}
        return {
            **head,
            "verdict": self.verdict,
            "witness": None if self.witness is None else self.witness.as_dict(),
            "evidence": self.evidence.as_dict(),
        }


def _scaled_or_none(p: list[float], d2: float) -> list[float] | None:
    """A cusp point (rho, z) in the design's unit, or None where float64 cannot hold it (lengths near 1e308)."""
    try:
        return scale_point(np.array(p), d2, "cusp point").tolist()
    except InvalidDesignError:
        return None


def _check(seed: object, budget: object) -> tuple[int, OracleBudget]:
    seed = as_integer("seed", seed, minimum=0)
    budget = OracleBudget() if budget is None else budget
    if not isinstance(budget, OracleBudget):
        raise InvalidInputError(f"budget must be an OracleBudget, got {type(budget).__name__}")
    return seed, budget


def cuspidality_oracle(system: Design | MDHChain | DHChain | POEChain, *, seed: int = 0,
                       budget: OracleBudget | None = None, limits: object = None) -> OracleResult:
    """Decide empirically whether a Design or a 3R chain is cuspidal (module docstring).

    For a chain the cusps are :func:`kinematics.chains.analyse_chain`'s; a witness is searched just inside each
    (:mod:`planning.witness`, steps 1-3: the lens construction is the orthogonal family's only). The evidence adds
    ``generic`` and ``aspects_exact`` (:func:`kinematics.chains.count_aspects`). A cusp within
    :data:`LINE_NEIGHBOURHOOD` of a singular line that no witness certifies gives 'inconclusive' with that reason.
    A generic chain without cusps is guarded (:mod:`planning.kappa_guard`): where kappa cannot be told from zero
    the verdict is 'inconclusive'. A non-generic chain without cusps is judged on the evidence sample (the reason
    says so). A system without a cusp by a theorem on its parameters (axes 2 and 3 parallel; an IK polynomial of
    degree < 2; a Design with r2 = 0, decided as its chain :func:`kinematics.chains.chain_from_design`) is
    'noncuspidal' with that theorem, the same in every convention and for every seed.

    Parameters
    ----------
    system : Design, or MDHChain | DHChain | POEChain (certificates are about its MDH form)
    seed : int >= 0, seeds the planner and the evidence sample
    budget : OracleBudget (default OracleBudget())
    limits : JointLimits or ``[[lo, hi] or None] x 3`` (rad), optional: the question becomes "is there a
        nonsingular posture change within the limits?" (:mod:`planning.within_limits`); None: today's answer

    Returns
    -------
    OracleResult (``design`` or ``chain`` set as given); ``verdict == 'cuspidal'`` iff ``witness`` is a certified
    Witness; points and det(J) values in the system's unit.

    Raises
    ------
    InvalidDesignError for length ratios outside :data:`planning.scale.MAX_LENGTH_RATIO`; DegenerateDesignError for a
    chain whose axes 1 and 2 are parallel or meet, or with det(J) = 0 at every configuration; InvalidInputError for
    anything else than a Design or a chain, or a bad seed or budget.
    """
    limits = as_limits(limits)
    model = system_model(system)
    seed, budget = _check(seed, budget)
    if limits is None:
        verdict, witness, evidence, timings = _decide(model, seed, budget)
    else:
        verdict, witness, evidence, timings = _decide_within(model, seed, budget, limits)
    log.info("oracle %s: %s (%.1f ms)", model, verdict, 1e3 * timings["total"])
    is_design = isinstance(system, Design)
    return OracleResult(design=system if is_design else None, chain=None if is_design else system, verdict=verdict,
                        witness=witness, evidence=evidence, timings=timings)


def system_model(system: object) -> PlanningModel:
    """The model a Design or a chain is planned on: a Design's closed forms, or for r2 = 0 (where they do not
    apply) its chain (:func:`kinematics.chains.chain_from_design`, the same FK), decided by the r2 = 0 theorem;
    a chain's model (:func:`require_chain`)."""
    if isinstance(system, Design):
        require_design(system)
        return as_model(system) if system.r2 != 0.0 else require_chain(chain_from_design(system))
    return require_chain(system)


def require_chain(chain: object) -> PlanningModel:
    """The planning model of an MDHChain | DHChain | POEChain; InvalidInputError for anything else,
    DegenerateDesignError for a chain the oracle does not take (:meth:`ChainModel.require_generic`: axes 1 and 2
    parallel or meeting, det(J) = 0 at every configuration)."""
    if not isinstance(chain, (MDHChain, DHChain, POEChain)):
        raise InvalidInputError(f"chain must be an MDHChain, DHChain or POEChain, got {type(chain).__name__}")
    model = as_model(chain)
    model.require_generic()
    return model


def _witness_fields(evidence: OracleEvidence, witness: Witness, d2: float) -> Witness:
    """Record the witness in the evidence (certificate in the system's unit); the witness in that unit."""
    cert = witness.certificate
    evidence.witness_source, evidence.witness_optimized = witness.source, witness.optimized
    evidence.certificate = {"min_abs_det_lower_bound": scale_det(cert.min_abs_det_lower_bound, d2),
                            "segments": cert.segments, "intervals": cert.intervals,
                            "point_gap": cert.point_gap * d2, "reason": cert.reason_in_unit(d2)}
    return replace(witness, point=scale_point(witness.point, d2, "witness point"),
                   min_abs_det=scale_det(witness.min_abs_det, d2))


def _decide(given: PlanningModel, seed: int, budget: OracleBudget
            ) -> tuple[str, Witness | None, OracleEvidence, dict]:
    """(verdict, witness, evidence, timings) of the model (normalised first; results in its unit)."""
    model, d2 = given.normalized()
    t0 = time.perf_counter()
    deadline = t0 + budget.time_limit
    theorem = model.no_cusp_theorem
    cusps = model.cusps()  # none for a system without a cusp by a theorem
    aspects = label_aspects(model)
    stats = SearchStats()
    witness = find_witness(model, cusps, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats)
    t_witness = time.perf_counter() - t0
    facts = model.analysis_facts()
    evidence = OracleEvidence(seed=int(seed), cusps=len(cusps),
                              cusp_points=[_scaled_or_none(list(rz), d2) for rz in model.cusp_points(cusps)],
                              aspects=aspects.as_dict(), facts=facts)
    if witness is None:
        evidence.sample, witness = gather_evidence(model, aspects, seed=seed, budget=budget, deadline=deadline,
                                                   stats=stats)
    timings = {"witness_search": t_witness, "total": time.perf_counter() - t0}
    if stats.optimization_time is not None:
        timings["optimization"] = stats.optimization_time
    evidence.search = stats.as_dict()
    if theorem is not None:
        verdict, evidence.reason = by_theorem(theorem, witness, evidence.sample, stats, budget)
        witness = None
    else:
        verdict, evidence.reason = by_evidence(model, cusps, witness, evidence.sample, stats, budget, facts,
                                               LINE_NEIGHBOURHOOD)
    if witness is not None:
        witness = _witness_fields(evidence, witness, d2)
    return verdict, witness, evidence, timings


def _decide_within(given: PlanningModel, seed: int, budget: OracleBudget, limits: JointLimits
                   ) -> tuple[str, Witness | None, OracleEvidence, dict]:
    """:func:`_decide` within joint limits (:mod:`planning.within_limits`; angles are not scaled, so the limits
    hold on the normalised model as given)."""
    if given.no_cusp_theorem is not None:  # noncuspidal without limits by a theorem, so within any limits
        verdict, witness, evidence, timings = _decide(given, seed, budget)
        evidence.limits = {"box": limits_pairs(limits), "decided": "without the limits: no cusp by a theorem, so "
                           "no posture change within any limits"}
        return verdict, witness, evidence, timings
    model, d2 = given.normalized()
    t0 = time.perf_counter()
    deadline = t0 + budget.time_limit
    cusps = model.cusps()
    aspects = label_aspects(model)
    stats = SearchStats()
    witness = find_witness(model, cusps, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats,
                           limits=limits)
    t_witness = time.perf_counter() - t0
    facts = model.analysis_facts()
    evidence = OracleEvidence(seed=int(seed), cusps=len(cusps),
                              cusp_points=[_scaled_or_none(list(rz), d2) for rz in model.cusp_points(cusps)],
                              aspects=aspects.as_dict(), facts=facts)
    inside = cusps_inside(cusps, limits)
    box = {"box": limits_pairs(limits), "cusps_inside": inside}
    if witness is None:
        evidence.sample, found, witness = box_sample(model, aspects, limits, seed=seed, budget=budget,
                                                     deadline=deadline, stats=stats)
        box.update(found)
    evidence.limits = box
    evidence.search = stats.as_dict()
    verdict, evidence.reason = limited_verdict(inside, witness, evidence.sample, box, stats, budget, facts)
    timings = {"witness_search": t_witness, "total": time.perf_counter() - t0}
    if witness is not None:
        witness = _witness_fields(evidence, witness, d2)
    return verdict, witness, evidence, timings
