"""One nonsingular posture change: plan (OMPL), optimise (CasADi), certify, for a point.

Used by ``cuspidal posture-change``. For a given point, every pair of IK
solutions with the same sign of det(J) is a candidate (pairs that
:meth:`planning.aspects.AspectMap.aspect_of` puts in one aspect first, in
order of increasing joint distance; pairs in different aspects are skipped,
no nonsingular path joins them). Each candidate is searched with a margin
of 0.3 times the smaller |det| of its two ends, the path optimised with the
chosen objective and certified; the first certified one is returned. Without
a point, the oracle's witness (found near a cusp) supplies the point and the
two solutions, and its planner path is re-optimised with the objective.

The computation runs on the normalised design (:mod:`planning.scale`): the
point and det(J) values are in the design's unit (None where float64 cannot
hold a det value).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np

from kinematics import Design
from kinematics._arrays import as_triples
from kinematics.angles import wrap_angle
from kinematics.errors import InvalidInputError, UnreachablePointError
from kinematics.manipulator import JointLimits, into_limits

from .aspects import label_aspects
from .base import PlanningModel
from .certify import Certificate, certify_path
from .exact import snap
from .optimize import OptimizationResult, optimize_path
from .options import OptimizationOptions, SearchOptions
from .oracle import OracleBudget, cuspidality_oracle, system_model
from .paths import MAX_STEP
from .scale import scale_det
from .box_search import search_within
from .limits import as_limits, shifted_into
from .search import SearchResult
from .witness import Witness

__all__ = ["PostureChange", "posture_change"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PostureChange:
    """Outcome of :func:`posture_change`.

    success : bool, a certified nonsingular posture change was found
    reason : str
    design : Design (as given), or None for a chain; chain : the chain as given (None for a Design)
    point : ndarray (3,) or None, design unit; objective : str
    start, goal : ndarray (3,) or None, the two IK solutions joined
    path : ndarray (k, 3) or None, the final (optimised if that succeeded) path, rad
    search, optimization and certificate are those of the normalised design (:mod:`planning.scale`;
    ``as_dict`` gives their det(J) values in the design's unit)
    search : SearchResult or None, the OMPL search that found the path (None when the oracle's
        witness supplied it); optimization : OptimizationResult or None
    certificate : Certificate or None, of ``path`` (for the normalised design)
    candidates : int, same-sign pairs considered
    witness : Witness or None, the oracle's witness when no point was given
    """

    success: bool
    reason: str
    design: Design
    point: np.ndarray | None
    objective: str
    start: np.ndarray | None = None
    goal: np.ndarray | None = None
    path: np.ndarray | None = None
    search: SearchResult | None = None
    optimization: OptimizationResult | None = None
    certificate: Certificate | None = None
    candidates: int = 0
    witness: Witness | None = None
    chain: object = None

    def as_dict(self) -> dict:
        """JSON object of ``cuspidal posture-change --json`` (``"chain"`` instead of ``"design"`` for a chain)."""
        def vec(a):
            return None if a is None else [float(x) for x in a]

        given = system_model(self.chain if self.chain is not None else self.design)
        # search, optimisation and certificate are of the normalised model (unit k)
        norm, k = given.normalized()
        head = {"design": self.design.as_dict()} if self.chain is None else {"chain": given.as_dict()}
        out = {
            **head,
            "success": self.success,
            "reason": self.reason,
            "point": vec(self.point),
            "start": vec(self.start),
            "goal": vec(self.goal),
            "objective": self.objective,
            "path": None if self.path is None else [[float(x) for x in row] for row in self.path],
            "det_sign": None,
            "min_abs_det": None,
            "certified": bool(self.certificate is not None and self.certificate.certified),
            "statistics": {"candidates": self.candidates},
        }
        if self.path is not None:
            d = norm.det(self.path)  # scaled back by k^3 (planning.scale)
            out["det_sign"] = int(np.sign(d[0]))
            out["min_abs_det"] = scale_det(float(np.min(np.abs(d))), k)
            steps = np.linalg.norm(np.diff(self.path, axis=0), axis=1)
            out["statistics"].update({"waypoints": int(len(self.path)), "length": float(steps.sum()),
                                      "max_step": float(steps.max())})
        if self.search is not None:
            out["statistics"]["search"] = {"status": self.search.status, "planner": self.search.planner,
                                           "planning_time": self.search.planning_time,
                                           "iterations": self.search.iterations,
                                           "margin": scale_det(self.search.margin, k)}
        if self.witness is not None:
            out["statistics"]["witness"] = {"source": self.witness.source, "optimized": self.witness.optimized}
        if self.optimization is not None:
            o = self.optimization
            out["statistics"]["optimization"] = {
                "success": o.success, "status": o.status, "iterations": o.iterations, "solve_time": o.solve_time,
                "n_waypoints": o.n_waypoints, "eps": scale_det(o.eps, k), "initial_length": o.initial_length,
                "length": o.length, "min_signed_det": scale_det(o.min_signed_det, k)}
        if self.certificate is not None:
            out["statistics"]["certificate"] = {
                "reason": self.certificate.reason_in_unit(k),
                "min_abs_det_lower_bound": scale_det(self.certificate.min_abs_det_lower_bound, k),
                "segments": self.certificate.segments}
        return out


def _finish(design: PlanningModel, point: np.ndarray, a: np.ndarray, b: np.ndarray, path: np.ndarray,
            opt: OptimizationOptions, candidates: int, unit: float, search: SearchResult | None = None,
            witness: Witness | None = None, limits: JointLimits | None = None) -> PostureChange | None:
    """Optimise ``path`` (from a to b) and certify it (else the path itself); a PostureChange or None.

    ``design`` is the normalised model (``unit`` its length unit, in which the reason is written); the
    PostureChange reports the design or chain as given. With ``limits`` the paths are shifted into the box and
    optimised and certified inside it.
    """
    given = dict(search=search, witness=witness, candidates=candidates)
    objective = opt.objective
    path = shifted_into(path, limits)
    o = optimize_path(design, path, objective=objective, n_waypoints=opt.n_waypoints, limits=limits)
    if o.success:
        c = certify_path(design, o.path, point=point, max_step=MAX_STEP, limits=limits)
        if c.certified:
            return PostureChange(True, f"certified ({objective}-optimised): {c.reason_in_unit(unit)}", design, point, objective,
                                 a, b, o.path, optimization=o, certificate=c, **given)
        log.info("optimised path not certified: %s", c.reason)
    c = certify_path(design, path, point=point, max_step=MAX_STEP, limits=limits)
    if c.certified:
        return PostureChange(True, f"certified (planner path; optimisation: {o.status}): {c.reason_in_unit(unit)}", design, point,
                             objective, a, b, path, optimization=o, certificate=c, **given)
    return None


def posture_change(system: object, point: object = None, *, objective: str = "length", seed: int = 0,
                   planner: str = "RRTConnect", time_limit: float = 5.0, n_waypoints: int | None = None,
                   limits: object = None) -> PostureChange:
    """Plan, optimise and certify a nonsingular posture change of a Design or a 3R chain (module docstring).

    Parameters
    ----------
    system : Design (r2 = 0: planned on :func:`kinematics.chains.chain_from_design`, whose FK is the design's),
        or MDHChain | DHChain | POEChain (certificates about its MDH form)
    point : array_like (3,) or None (the system's unit); None: the oracle's witness (just inside a cusp: the
        two outer IK solutions of the three near it) supplies the point and the two solutions
    objective : 'length' or 'clearance'; n_waypoints : N for the optimiser (default automatic)
        (:class:`planning.options.OptimizationOptions`)
    seed : int >= 0; planner : name of an OMPL planner (see planning.search.PLANNERS); time_limit : s, per
        search (:class:`planning.options.SearchOptions`)
    limits : JointLimits or ``[[lo, hi] or None] x 3`` (rad), optional: a posture change within them (the IK
        solutions inside the box, the search, optimisation and certificate inside it: planning.within_limits)

    Returns
    -------
    PostureChange with ``design`` or ``chain`` set as given (success False, with the reason, when no certified
    posture change is found)

    Raises
    ------
    UnreachablePointError if the point is outside the workspace (however far); InvalidInputError for
    bad arguments; InvalidDesignError for length ratios outside :data:`planning.scale.MAX_LENGTH_RATIO`;
    DegenerateDesignError for a chain whose axes 1 and 2 are parallel or meet.
    """
    limits = as_limits(limits)
    model = system_model(system)
    opt = OptimizationOptions(objective=objective, n_waypoints=n_waypoints)
    search = SearchOptions(planner=planner, time_limit=time_limit, seed=seed)
    is_design = isinstance(system, Design)
    try:
        res = _posture(model, point, search, opt, limits)
    except UnreachablePointError as exc:  # named as the design, also where it is planned as its chain (r2 = 0)
        if not is_design or system.r2 != 0.0:
            raise
        raise UnreachablePointError(f"point {np.asarray(point, dtype=float).tolist()} is not reachable by {system}"
                                    ) from exc
    return replace(res, design=system if is_design else None, chain=None if is_design else system)



def _posture(given: PlanningModel, point: object, search: SearchOptions, opt: OptimizationOptions,
             limits: JointLimits | None = None) -> PostureChange:
    """The body of posture_change (on the normalised model)."""
    p = None if point is None else as_triples("point", point)
    if p is not None and p.shape != (3,):
        raise InvalidInputError(f"point must be 3 numbers (x, y, z), got shape {p.shape}")
    norm, d2 = given.normalized()
    if p is None:
        res = _from_witness(norm, d2, search, opt, limits)
    else:
        with np.errstate(over="ignore"):
            p_norm = p / d2
        if not np.all(np.isfinite(p_norm)):
            raise UnreachablePointError(f"point {p.tolist()} is not reachable by {given}")
        try:
            res = _at_point(norm, p_norm, d2, search, opt, limits)
        except UnreachablePointError:  # named as given, not in the normalised unit
            raise UnreachablePointError(f"point {p.tolist()} is not reachable by {given}") from None
    return replace(res, point=None if res.point is None else (p if p is not None else res.point * d2))


def _from_witness(design: PlanningModel, unit: float, search: SearchOptions, opt: OptimizationOptions,
                  limits: JointLimits | None = None) -> PostureChange:
    """The oracle's witness (normalised model ``design``), re-optimised with the objective."""
    budget = OracleBudget(time_limit=search.time_limit, optimize=False)
    res = cuspidality_oracle(design.system, seed=search.seed, budget=budget, limits=limits)
    w = res.witness
    objective = opt.objective
    if w is None:
        return PostureChange(False, f"the oracle found no witness ({res.verdict}): "
                             f"{res.evidence.get('reason', '')}", design, None, objective)
    done = _finish(design, w.point, w.start, w.goal, w.path, opt, 1, unit, witness=w, limits=limits)
    if done is None:  # the witness itself is certified: keep it
        return PostureChange(True, f"certified witness: {w.certificate.reason_in_unit(unit)}", design, w.point, objective,
                             w.start, w.goal, w.path, certificate=w.certificate, candidates=1, witness=w)
    return done


def _at_point(design: PlanningModel, p: np.ndarray, unit: float, search: SearchOptions, opt: OptimizationOptions,
              limits: JointLimits | None = None) -> PostureChange:
    """Every same-sign pair of IK solutions of p (normalised model), nearest first (module docstring); with
    ``limits`` the solutions inside the box only, mapped into it."""
    Q = design.solve_point(p)
    if limits is not None:
        Q, inside = into_limits(Q, limits)
        Q = Q[inside]
    dets = design.det(Q)
    labels = label_aspects(design).aspect_of(Q)
    pairs = []
    for i in range(len(Q)):
        for j in range(i + 1, len(Q)):
            if np.sign(dets[i]) == np.sign(dets[j]) != 0 and not (labels[i] and labels[j] and labels[i] != labels[j]):
                dist = float(np.linalg.norm(wrap_angle(Q[j] - Q[i])[1:]))
                pairs.append((0 if labels[i] and labels[i] == labels[j] else 1, dist, i, j))
    if not pairs:
        why = ("the IK solutions of this point all lie in different aspects or have opposite signs of det(J)"
               if len(Q) > 1 else "the point has a single IK solution")
        if limits is not None:
            why = (why + " (those inside the joint limits)" if len(Q) > 1
                   else f"the point has {len(Q)} IK solution(s) inside the joint limits")
        return PostureChange(False, f"no nonsingular posture change at this point: {why}", design, p, opt.objective,
                             candidates=0)
    last = None
    for k, (_, _, i, j) in enumerate(sorted(pairs)):
        margin = 0.3 * float(min(abs(dets[i]), abs(dets[j])))
        goal = snap(design, Q[j], Q[i])  # onto the exact point of the start (the certification's end proof)
        r = search_within(design, Q[i], goal, limits, margin=margin, planner=search.planner,
                          time_limit=search.time_limit, seed=search.seed + k, max_iterations=20_000, range=None,
                          explore=True)
        last = r
        if r.success:
            done = _finish(design, p, Q[i], goal, r.path, opt, len(pairs), unit, search=r, limits=limits)
            if done is not None:
                return done
    return PostureChange(False, f"no certified path for the {len(pairs)} same-sign pair(s): {last.reason}", design, p,
                         opt.objective, search=last, candidates=len(pairs))
