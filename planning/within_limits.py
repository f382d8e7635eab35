"""The oracle's question within joint limits: is there a nonsingular posture change inside the limit box?

A nonsingular posture change within limits ``lo_j <= q_j <= hi_j`` is a path inside the box along which det(J)
keeps one strict sign, joining two distinct IK solutions of one point. :func:`decide_within_limits` answers on the
normalised model (:mod:`planning.oracle`):

* a witness: the witness search near the cusps (:func:`planning.witness.find_witness`) and the sample's planner
  attempts, each path shifted by multiples of 2 pi into the box (:func:`planning.limits.shifted_into`) and
  certified inside it (:func:`planning.certify.certify_path` with ``limits``: every waypoint inside, so, segments
  straight and the box convex, the whole path) -- verdict 'cuspidal' (within the limits);
* else the evidence: configurations drawn uniformly in the box (a free joint on [-pi, pi)), their points, the IK
  solutions inside the box (:func:`kinematics.manipulator.ik_within_limits`, with the number cut). Two solutions
  can be joined within the limits only if they are distinct configurations inside the box, share the sign of
  det(J) and lie in one aspect OF THE BOX (:mod:`planning.box_aspects`: a connected component of the regular set
  inside the box, no wrap across a limited joint; joint 1's limits never split one). Where a limited interval is
  wider than 2 pi a solution has several representatives in the box (:func:`planning.box_aspects.box_lifts`), each
  its own point: two solutions share a box aspect when some lift of one and some lift of the other do (two lifts of
  one configuration are not a posture change); a lift whose box aspect is unresolved counts as shared.
  'noncuspidal' (within the limits) requires no cusp configuration inside the box, no sampled point with two such
  solutions, no successful attempt and no doubt about hidden cusps (planning.verdict); else 'inconclusive' with the
  reason (a cusp's (q2, q3) inside the box counts whatever joint 1's limits: the witness near it is searched at q1
  near the cusp's, and a limit on joint 1 that excludes those makes the verdict 'inconclusive', not
  'noncuspidal'). ``evidence.limits["aspects_in_box"]`` is the number of box aspects (None where a limited interval
  is wider than :data:`planning.box_aspects.MAX_TURNS` turns: then the torus aspects are used, which can only make
  the answer 'inconclusive', never wrongly 'noncuspidal').

A system without a cusp by a theorem is noncuspidal, hence noncuspidal within any limits: it is decided as without
limits (:func:`planning.oracle._decide`), with that said in ``evidence.limits``.
"""

from __future__ import annotations

import time

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.manipulator import JointLimits, ik_within_limits, into_limits, limits_pairs

from .aspects import AspectMap
from .box_aspects import box_aspects, box_lifts
from .base import PlanningModel
from .budget import OracleBudget
from .evidence import SampleSummary
from .verdict import _hidden_cusp_reason
from .witness import SearchStats, Witness, plan_pair

__all__ = ["box_sample", "cusps_inside", "limited_verdict"]


def cusps_inside(cusps: list, limits: JointLimits) -> int:
    """How many cusps have a configuration inside the box: (q2, q3) with a representative inside (det(J) does
    not depend on q1, so every q1 of the cusp's circle is a cusp too, and joint 1's interval holds one)."""
    if not cusps:
        return 0
    q = np.stack([c.q for c in cusps]).astype(float)
    q[:, 0] = np.where(np.isfinite(limits.lower[0]), limits.lower[0], 0.0)
    return int(np.count_nonzero(into_limits(q, limits)[1]))


def box_sample(model: PlanningModel, aspects: AspectMap, limits: JointLimits, *, seed: int, budget: OracleBudget,
               deadline: float, stats: SearchStats) -> tuple[SampleSummary, dict, Witness | None]:
    """(the sample summary, the box facts, a certified witness inside the box or None) (module docstring)."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(limits.lower), limits.lower, -np.pi)
    hi = np.where(np.isfinite(limits.upper), limits.upper, np.pi)
    n = budget.sample_points
    points = model.forward(rng.uniform(lo, hi, size=(n, 3)))
    ik = ik_within_limits(model, points, limits)
    Q, count = ik.solutions.q, ik.solutions.count
    labels, in_box = _box_labels(model, aspects, limits, Q)
    pairs, shared = [], 0
    for i in range(n):
        if ik.solutions.continuum[i] or count[i] < 2:
            continue
        q = Q[i, :count[i]]
        sg = np.sign(model.det(q)).astype(int)
        same = [(i, a, b) for a in range(count[i]) for b in range(a + 1, count[i]) if sg[a] == sg[b] != 0]
        pairs += same
        shared += any(_one_box_aspect(labels[i, a], labels[i, b]) for _, a, b in same)
    used = labels[np.arange(Q.shape[1])[None, :] < count[:, None]]
    out = SampleSummary(points_examined=n, solutions_examined=int(count.sum()),
                        unresolved_solutions=int(np.count_nonzero(np.any(used == 0, axis=-1))),
                        points_with_two_solutions_in_one_aspect=shared, same_sign_pairs=len(pairs))
    witness = None
    for j, (i, a, b) in enumerate(pairs[:budget.planner_attempts]):
        if time.perf_counter() > deadline:
            stats.time_limit_reached = True
            break
        out.planner_attempts += 1
        w = plan_pair(model, points[i], Q[i, a], Q[i, b], seed=seed + 1000 + j, budget=budget, deadline=deadline,
                      range_=None, source=f"sampled point {i} (within the limits)", stats=stats, limits=limits)
        if w is not None:
            out.planner_successes += 1
            witness = witness or w
    facts = {"box": limits_pairs(limits), "solutions_cut": int(ik.cut.sum()), "aspects_in_box": in_box,
             "points_with_two_same_sign_solutions": int(sum(1 for _ in {p[0] for p in pairs}))}
    return out, facts, witness


def _box_labels(model: PlanningModel, aspects: AspectMap, limits: JointLimits, Q: np.ndarray
                ) -> tuple[np.ndarray, int | None]:
    """(labels (n, rows, lifts) of every lift of the solutions Q (n, rows, 3): -1 unused or outside, 0 unresolved;
    the number of box aspects). A limited interval wider than :data:`planning.box_aspects.MAX_TURNS` turns is not
    labelled: then the torus aspects (n, rows, 1) and None (sound, weaker: a box aspect lies in one torus aspect)."""
    try:
        inbox = box_aspects(model, limits, aspects.resolution)  # the torus grid's resolution
    except InvalidInputError:
        used = ~np.isnan(Q[..., 0])
        labels = np.full(Q.shape[:-1], -1)
        labels[used] = aspects.aspect_of(Q[used])
        return labels[..., None], None
    return inbox.aspect_of(box_lifts(Q, limits)), inbox.count


def _one_box_aspect(lab_a: np.ndarray, lab_b: np.ndarray) -> bool:
    """Whether two solutions, given the box-aspect labels of their lifts (L,) each (-1: no such lift), may lie in one
    box aspect: a lift of each in one aspect, or an unresolved lift (counted as shared)."""
    a, b = lab_a[lab_a >= 0], lab_b[lab_b >= 0]
    return bool(np.any(a == 0) or np.any(b == 0) or np.intersect1d(a, b).size)


def limited_verdict(cusps_in_box: int, witness: Witness | None, sample: SampleSummary, box: dict, stats: SearchStats,
                    budget: OracleBudget, facts) -> tuple[str, str | None]:
    """(verdict, reason) within the limits (module docstring); reason None for 'cuspidal'. ``box``: the facts of
    :func:`box_sample`; ``facts``: the analysis facts (hidden cusps, planning.verdict)."""
    if witness is not None:
        return "cuspidal", None
    if stats.time_limit_reached:
        return "inconclusive", f"time limit of {budget.time_limit:g} s reached"
    if cusps_in_box:
        return "inconclusive", (f"within the joint limits: {cusps_in_box} cusps inside the limit box but no "
                                "certified witness inside it within the budget")
    if sample.points_with_two_solutions_in_one_aspect or sample.planner_successes:
        return "inconclusive", ("within the joint limits: sampled points have two IK solutions of one sign in one "
                                f"aspect ({_aspects_said(box.get('aspects_in_box'))}), but no witness was certified")
    hidden = _hidden_cusp_reason(facts)
    if hidden is not None:
        return "inconclusive", hidden
    return "noncuspidal", ("within the joint limits: no cusp inside the limit box; no sampled point has two IK "
                           "solutions inside the box with one sign of det(J) in one aspect of the box "
                           f"({_aspects_said(box['aspects_in_box'])}); "
                           f"{sample.points_examined} configurations drawn in the box, {sample.solutions_examined} "
                           f"IK solutions inside it, {box['solutions_cut']} cut by the limits; "
                           f"{sample.planner_attempts} planner attempts failed")


def _aspects_said(count: int | None) -> str:
    return f"{count} box aspects" if count is not None else "the torus aspects: an interval too wide to label the box"
