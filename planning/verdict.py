"""The oracle's evidence as a typed record (:class:`OracleEvidence`) and its verdict rules.

:func:`planning.oracle.cuspidality_oracle` fills an OracleEvidence from the model, the witness search
and the evidence sample; :func:`by_theorem` and :func:`by_evidence` read its fields (never a reason
string) and return the verdict with its reason. The JSON object of ``cuspidal oracle --json`` is
:meth:`OracleEvidence.as_dict`; the record also reads like that dict (``evidence["sample"]``, ``.get``),
so code written against the dict keeps working.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from .base import AnalysisFacts, PlanningModel
from .budget import OracleBudget
from .evidence import SampleSummary
from .witness import SearchStats, Witness

__all__ = ["OracleEvidence", "by_evidence", "by_theorem"]


@dataclass
class OracleEvidence(Mapping):
    """Evidence of one oracle run (no timings, so equal seeds give equal records).

    seed : int; cusps : number of cusps searched; cusp_points : their (rho, z) in the system's unit (None where
    float64 cannot hold one); aspects : :meth:`planning.aspects.AspectMap.as_dict`
    facts : the chain analysis' facts (:class:`planning.base.AnalysisFacts`), None for a Design
    sample : SampleSummary, or None when a witness was found near a cusp (no sample drawn)
    search : :meth:`planning.witness.SearchStats.as_dict`; reason : why the verdict is not 'cuspidal' (else None)
    witness_source, witness_optimized, certificate : of the witness (None without one); certificate in the
    system's unit; limits : with joint limits, the box and what the sample found inside it
    (:mod:`planning.within_limits`), else None (no key)
    """

    seed: int
    cusps: int
    cusp_points: list
    aspects: dict
    facts: AnalysisFacts | None = None
    sample: SampleSummary | None = None
    search: dict = field(default_factory=dict)
    reason: str | None = None
    witness_source: str | None = None
    witness_optimized: bool | None = None
    certificate: dict | None = None
    limits: dict | None = None

    def as_dict(self) -> dict:
        """The ``evidence`` object of the oracle's JSON (keys in the order they always had)."""
        out = {"seed": self.seed, "cusps": self.cusps, "cusp_points": self.cusp_points, "aspects": self.aspects}
        f = self.facts
        if f is not None:
            out.update({"structure": list(f.structure), "ik_degree": f.ik_degree, "aspects_exact": f.aspects_exact,
                        "generic": f.generic, "cusps_set_aside_by_the_analysis": f.set_aside_cusps,
                        "lens_crossings": f.lens_crossings})
            if f.kappa_guard is not None:
                out["kappa_guard"] = f.kappa_guard.as_dict()
        if self.sample is not None:
            out["sample"] = self.sample.as_dict()
        out["search"] = self.search
        if self.reason is not None:
            out["reason"] = self.reason
        if self.witness_source is not None:
            out.update({"witness_source": self.witness_source, "witness_optimized": self.witness_optimized,
                        "certificate": self.certificate})
        if self.limits is not None:
            out["limits"] = self.limits
        return out

    def __getitem__(self, key: str):
        return self.as_dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.as_dict())

    def __len__(self) -> int:
        return len(self.as_dict())


def _sample_tail(sample: SampleSummary) -> str:
    """What the sample's planner attempts say (the end of a 'noncuspidal' reason)."""
    if sample.same_sign_pairs == 0:
        return "no two IK solutions of a sampled point share the sign of det(J), so no nonsingular path can join them"
    if not sample.separated_pairs:
        return f"{sample.planner_attempts} planner attempts between same-sign solutions failed"
    which = ("all" if sample.separated_pairs == sample.same_sign_pairs else f"{sample.separated_pairs} of the")
    head = (f"{which} {sample.same_sign_pairs} pairs of same-sign solutions lie in aspects proved separated "
            "(no path of constant det sign joins them: planning.separation)")
    if sample.planner_attempts == 0:
        return head
    return head + f"; {sample.planner_attempts} planner attempts between other same-sign solutions failed"


def by_theorem(theorem: str, witness: Witness | None, sample: SampleSummary, stats: SearchStats,
               budget: OracleBudget) -> tuple[str, str]:
    """(verdict, reason) of a system without a cusp by a theorem on its parameters (``model.no_cusp_theorem``).

    'noncuspidal' with the theorem and the sample's agreement; 'inconclusive' only where the sample contradicts
    it (a certified path, or two solutions in one aspect: the chain is within the stated tolerance of that
    special position, not on it). No cusp is searched (there is none), so a witness can only come from the
    sample's planner attempts (``sample`` is always drawn); it is reported in the reason, not as a verdict.
    """
    if witness is not None:
        return "inconclusive", (f"{theorem}; but a certified posture change was found at {witness.source}: the chain "
                                "is within the tolerance of that special position, not on it")
    shared = sample.points_with_two_solutions_in_one_aspect
    if shared:
        return "inconclusive", (f"{theorem}; but an aspect holds two IK solutions of {shared} sampled points (no "
                                "witness certified): the chain is within the tolerance of that special position, "
                                "not on it")
    reason = (f"{theorem}; the sample agrees: no aspect holds two IK solutions of any sampled point; "
              f"{_sample_tail(sample)}")
    if stats.time_limit_reached:
        reason += f" (the sample was cut short by the time limit of {budget.time_limit:g} s)"
    return "noncuspidal", reason


def _hidden_cusp_reason(facts: AnalysisFacts | None) -> str | None:
    """Why 'noncuspidal' cannot be said of a system without cusps found: the kappa guard's ambiguous dips, or
    a lens crossing (:mod:`planning.hidden_cusps`); None if neither."""
    guard = None if facts is None else facts.kappa_guard
    if guard is not None and guard.ambiguous:
        sites = guard.ambiguous
        return (f"no cusp found, but kappa (the triple-root indicator) comes within rounding noise of "
                f"zero at {len(sites)} refined minima along a singular loop, first at (q2, q3)="
                f"({float(sites[0][0]):.6g}, {float(sites[0][1]):.6g}): a pair of cusps there cannot be excluded "
                "(planning.kappa_guard)")
    if facts is not None and facts.lens_crossings:
        # the module's old name stays in the words: the oracle's JSON is kept identical
        return (f"no cusp found, but a singular line whose image is one point crosses a singular curve "
                f"({facts.lens_crossings} crossings): cusps closer to such a crossing than float64 "
                "resolves cannot be excluded (planning.hidden_cusps)")
    return None


def by_evidence(model: PlanningModel, cusps: list, witness: Witness | None, sample: SampleSummary | None,
                stats: SearchStats, budget: OracleBudget, facts: AnalysisFacts | None,
                neighbourhood: float) -> tuple[str, str | None]:
    """(verdict, reason) from the witness search and the sample (:mod:`planning.oracle`); reason None for
    'cuspidal'. ``neighbourhood``: rad of q3 within which a cusp is beside a singular line."""
    if witness is not None:
        return "cuspidal", None
    if stats.time_limit_reached:
        return "inconclusive", f"time limit of {budget.time_limit:g} s reached"
    if cusps:
        beside = model.cusps_beside_a_line(cusps, neighbourhood)
        reason = f"{len(cusps)} cusps found but no certified witness within the budget"
        if beside:
            reason += "; " + "; ".join(beside) + " (the lens construction there is the orthogonal family's only)"
        return "inconclusive", reason
    if sample.points_with_two_solutions_in_one_aspect or sample.planner_successes:
        return "inconclusive", "an aspect holds two IK solutions of a sampled point, but no witness was certified"
    hidden = _hidden_cusp_reason(facts)
    if hidden is not None:
        return "inconclusive", hidden
    reason = f"no cusp; no aspect holds two IK solutions of any sampled point; {_sample_tail(sample)}"
    guard = None if facts is None else facts.kappa_guard
    if guard is not None and guard.refined:
        reason += (f"; kappa keeps its sign at the {guard.refined} refined minima along the "
                   f"singular loops (smallest |kappa| {guard.smallest_margin:.3g} of its maximum)")
    if facts is not None and facts.generic is False:
        reason += ("; the chain is non-generic (its singular set is not a smooth curve), so this "
                   "rests on the sample, not on the theorem 'cuspidal iff a cusp'")
    return "noncuspidal", reason
