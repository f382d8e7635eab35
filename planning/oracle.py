"""The empirical cuspidality oracle: a certified witness, or evidence that none exists.

The witness search near the cusps is :mod:`planning.witness`; the evidence
sample is :mod:`planning.evidence`. The oracle works on the normalised design
(:mod:`planning.scale`); points and det(J) values in the result are in the
design's unit (None where float64 cannot hold a det value).

The verdict is ``'cuspidal'`` only with a certified witness. Otherwise
evidence is gathered from ``budget.sample_points`` seeded random
configurations (their points are reachable): the aspects, whether any aspect
holds two IK solutions of one point, and planner attempts between same-sign
solutions in different aspects, which must fail. ``'noncuspidal'`` requires no
cusp, no point with two solutions in one aspect and no successful attempt;
anything else is ``'inconclusive'`` (also when ``budget.time_limit`` runs out).
Everything is seeded: the same design, seed and budget give the same result
(unless a time limit is what stopped the search or the optimisation).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace

import numpy as np

from kinematics import Design
from kinematics.cusps import find_cusps
from kinematics.design import require_design
from kinematics.errors import DegenerateDesignError, InvalidDesignError, InvalidInputError
from kinematics.validation import as_integer

from .aspects import label_aspects
from .budget import OracleBudget
from .evidence import gather_evidence
from .scale import normalize, scale_det, scale_point
from .witness import SearchStats, Witness, find_witness

__all__ = ["OracleBudget", "OracleResult", "Witness", "cuspidality_oracle", "find_witness", "VERDICTS"]

log = logging.getLogger(__name__)

VERDICTS = ("cuspidal", "noncuspidal", "inconclusive")


@dataclass(frozen=True)
class OracleResult:
    """Verdict of :func:`cuspidality_oracle` with its witness or evidence.

    design : Design; verdict : 'cuspidal' | 'noncuspidal' | 'inconclusive'
    witness : Witness or None (not None iff verdict == 'cuspidal')
    evidence : dict (JSON-ready; no timings, so equal seeds give equal dicts)
    timings : dict of s (witness search, evidence, total); not part of as_dict
    """

    design: Design
    verdict: str
    witness: Witness | None
    evidence: dict
    timings: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """``{"design", "verdict", "witness", "evidence"}``, the JSON object of ``cuspidal oracle --json``."""
        return {
            "design": self.design.as_dict(),
            "verdict": self.verdict,
            "witness": None if self.witness is None else self.witness.as_dict(),
            "evidence": self.evidence,
        }


def _scaled_or_none(p: list[float], d2: float) -> list[float] | None:
    """A cusp point (rho, z) in the design's unit, or None where float64 cannot hold it (lengths near 1e308)."""
    try:
        return scale_point(np.array(p), d2, "cusp point").tolist()
    except InvalidDesignError:
        return None


def cuspidality_oracle(design: Design, *, seed: int = 0, budget: OracleBudget | None = None) -> OracleResult:
    """Decide empirically whether ``design`` is cuspidal (module docstring).

    Parameters
    ----------
    design : Design (r2 != 0)
    seed : int >= 0, seeds the planner and the evidence sample
    budget : OracleBudget (default OracleBudget())

    Returns
    -------
    OracleResult; ``verdict == 'cuspidal'`` iff ``witness`` is a certified Witness.

    Raises
    ------
    DegenerateDesignError for r2 = 0; InvalidDesignError for length ratios outside
    :data:`planning.scale.MAX_LENGTH_RATIO`; InvalidInputError for a bad seed or budget.
    """
    require_design(design)
    seed = as_integer("seed", seed, minimum=0)
    budget = OracleBudget() if budget is None else budget
    if not isinstance(budget, OracleBudget):
        raise InvalidInputError(f"budget must be an OracleBudget, got {type(budget).__name__}")
    if design.r2 == 0.0:
        raise DegenerateDesignError("r2 = 0 is a non-generic design: the oracle needs r2 != 0")
    given, (design, d2) = design, normalize(design)
    t0 = time.perf_counter()
    deadline = t0 + budget.time_limit
    cusps = find_cusps(design, samples=512)
    aspects = label_aspects(design)
    stats = SearchStats()
    witness = find_witness(design, cusps, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats)
    t_witness = time.perf_counter() - t0
    evidence: dict = {
        "seed": int(seed),
        "cusps": len(cusps),
        "cusp_points": [_scaled_or_none([c.rho, c.z], d2) for c in cusps],
        "aspects": aspects.as_dict(),
    }
    sample = None
    if witness is None:
        sample, witness = gather_evidence(design, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats)
        evidence["sample"] = sample
    timings = {"witness_search": t_witness, "total": time.perf_counter() - t0}
    if stats.optimization_time is not None:
        timings["optimization"] = stats.optimization_time
    evidence["search"] = stats.as_dict()
    if witness is not None:
        verdict = "cuspidal"
        evidence["witness_source"] = witness.source
        evidence["witness_optimized"] = witness.optimized
        evidence["certificate"] = {
            "min_abs_det_lower_bound": scale_det(witness.certificate.min_abs_det_lower_bound, d2),
            "segments": witness.certificate.segments,
            "intervals": witness.certificate.intervals,
            "point_gap": witness.certificate.point_gap * d2,
            "reason": witness.certificate.reason,
        }
    elif stats.time_limit_reached:
        verdict = "inconclusive"
        evidence["reason"] = f"time limit of {budget.time_limit:g} s reached"
    elif cusps:
        verdict = "inconclusive"
        evidence["reason"] = f"{len(cusps)} cusps found but no certified witness within the budget"
    elif sample["points_with_two_solutions_in_one_aspect"] or sample["planner_successes"]:
        verdict = "inconclusive"
        evidence["reason"] = "an aspect holds two IK solutions of a sampled point, but no witness was certified"
    else:
        verdict = "noncuspidal"
        if sample["same_sign_pairs"] == 0:
            tail = ("no two IK solutions of a sampled point share the sign of det(J), so no nonsingular path "
                    "can join them")
        else:
            tail = f"{sample['planner_attempts']} planner attempts between same-sign solutions failed"
        evidence["reason"] = f"no cusp; no aspect holds two IK solutions of any sampled point; {tail}"
    if witness is not None:
        witness = replace(witness, point=scale_point(witness.point, d2, "witness point"),
                          min_abs_det=scale_det(witness.min_abs_det, d2))
    log.info("oracle %s: %s (%.1f ms)", given, verdict, 1e3 * timings["total"])
    return OracleResult(design=given, verdict=verdict, witness=witness, evidence=evidence, timings=timings)
