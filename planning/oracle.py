"""The empirical cuspidality oracle: a certified witness, or evidence that none exists.

Where must a nonsingular posture change exist? Near a cusp. At a cusp three
IK solutions coincide in a configuration ``q_c`` on a singular curve S (S1 or
S2, :mod:`kinematics.singularities`). Locally the map (theta2, theta3) ->
(rho, z) is a Whitney cusp: for a point just inside the cusp (between the two
branches of its image), three IK solutions lie close to ``q_c``; the middle one
is on one side of S, the two outer ones on the other side, in the same aspect,
and they are joined by a short path around ``q_c`` that never meets det = 0.
This holds at every scale below the distance to the next cusp and to the
other singular curves, so it works for the hard designs too (d4 just above C1,
where the cusps are a few thousandths apart and the four-solution region is
tiny), except where a singular line runs beside the cusp (below).

Witness search (:func:`find_witness`), for each cusp of
:func:`kinematics.cusps.find_cusps` (numeric; the analytic surfaces are not
used), easiest first (largest gap to the next cusp on its curve):

0. If the cusp lies beside a singular line (next section), the lens
   construction there; then, or otherwise:
1. For tau = tau0, tau0 / 3, ... (tau0 = min(0.2, 0.45 gap), rad of theta2),
   take the two points of S at theta2 = theta2_c +- tau, and the midpoint of
   their images *in the half cross-section* (rho, z); this chord midpoint lies
   inside the cusp for small tau (the branches are a t^2 +- b t^3). The
   point is P = (rho, 0, z).
2. Compute every IK solution of P; keep the three nearest q_c; the two with the
   same sign of det(J) are start and goal if :meth:`AspectMap.aspect_of` does
   not put them in different aspects.
3. Plan with OMPL (:func:`planning.search.search_path`) with a margin of 0.3
   times the smaller |det| of the two (the local scale) and a range of three
   times their distance; certify (:func:`planning.certify.certify_path`, with
   the point); optimise (:func:`planning.optimize.optimize_path`, length) and
   keep the optimised path if it certifies too.

Cusps beside a singular line
----------------------------
Just below C4 (and at C2, C3) a cusp sits in a thin lens between its
singular curve and a singular line, where the local scale is the distance to
the line, not the gap between the cusps; the geometry and the construction
of the two ends and the path are in :mod:`planning.lens`. Its witness
(:func:`_lens_witness`) is certified and optimised as in step 3; the start
defines the point and the goal is snapped onto it (:func:`planning.exact.snap`).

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
import math
import time
from dataclasses import dataclass, field

import numpy as np

from kinematics import Design, det_jacobian, forward_kinematics, half_section, inverse_kinematics, jacobian
from kinematics.cusps import Cusp, find_cusps
from kinematics.design import require_design
from kinematics.errors import DegenerateDesignError, InvalidInputError
from kinematics.singularities import branch_theta3
from kinematics.angles import wrap_angle

from .aspects import AspectMap, label_aspects
from .certify import Certificate, certify_path
from .exact import snap
from .lens import LENS_ENDS, LensSite, lens_pair, lens_path, lens_site
from .optimize import optimize_path
from .paths import MAX_STEP
from .search import search_path

__all__ = ["OracleBudget", "OracleResult", "Witness", "cuspidality_oracle", "find_witness", "VERDICTS"]

log = logging.getLogger(__name__)

VERDICTS = ("cuspidal", "noncuspidal", "inconclusive")


@dataclass(frozen=True)
class OracleBudget:
    """Limits of one oracle run.

    time_limit : s, wall-clock safety net over the whole run
    tau_levels : scales tried per cusp (tau0 / 3^k, k < tau_levels)
    planner_iterations : OMPL iterations per search (deterministic termination)
    sample_points : seeded random configurations examined for the evidence
    planner_attempts : planner attempts between same-sign solutions in different aspects (evidence)
    optimize : optimise the witness path with CasADi
    optimize_time_limit : s, IPOPT's wall-clock cap per optimisation; the optimisation is skipped
        (the certified planner path is the witness) when less than this remains of time_limit
    """

    time_limit: float = 10.0
    tau_levels: int = 10
    planner_iterations: int = 2000
    sample_points: int = 64
    planner_attempts: int = 3
    optimize: bool = True
    optimize_time_limit: float = 2.0

    def __post_init__(self) -> None:
        for name in ("time_limit", "optimize_time_limit"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidInputError(f"{name} must be a finite number > 0, got {v!r}")
        for name in ("tau_levels", "planner_iterations", "sample_points", "planner_attempts"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (1 if name != "planner_attempts"
                                                                                       else 0):
                raise InvalidInputError(f"{name} must be a positive integer, got {v!r}")


@dataclass(frozen=True)
class Witness:
    """A certified nonsingular posture change.

    point : ndarray (3,), the common point of start and goal (design unit)
    start, goal : ndarray (3,), two distinct IK solutions of point (rad); path[0] = start,
        path[-1] = goal modulo 2 pi
    path : ndarray (k, 3), continuous joint angles (rad), steps <= 0.1
    det_sign : +1 or -1; min_abs_det : float, smallest |det J| over the waypoints
    certified : bool (always True for a witness returned by the oracle)
    certificate : Certificate; source : str, how it was found; optimized : bool
    """

    point: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    path: np.ndarray
    det_sign: int
    min_abs_det: float
    certified: bool
    certificate: Certificate
    source: str
    optimized: bool

    def as_dict(self) -> dict:
        """The witness object of the JSON output (issue 3)."""
        return {
            "point": [float(x) for x in self.point],
            "start": [float(x) for x in self.start],
            "goal": [float(x) for x in self.goal],
            "path": [[float(x) for x in row] for row in self.path],
            "det_sign": int(self.det_sign),
            "min_abs_det": float(self.min_abs_det),
            "certified": bool(self.certified),
        }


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


def _cusp_gap(cusp: Cusp, cusps: list[Cusp]) -> float:
    """Distance in theta2 (rad, on the circle) to the nearest other cusp on the same curve."""
    others = [c.q[1] for c in cusps if c.boundary == cusp.boundary and c is not cusp]
    if not others:
        return math.pi
    return float(np.min(np.abs(wrap_angle(np.array(others) - cusp.q[1]))))


def _point_inside(design: Design, cusp: Cusp, tau: float) -> np.ndarray:
    """P = (rho, 0, z): midpoint in the half-section of the images of S at theta2_c +- tau."""
    branch = "S1" if cusp.boundary == "WS1" else "S2"
    t2 = cusp.q[1] + np.array([-tau, tau])
    q = np.stack([np.zeros(2), t2, branch_theta3(design, t2, branch)], axis=-1)
    rho, z = half_section(design, q).mean(axis=0)
    return np.array([rho, 0.0, z])


def _lens_witness(design: Design, cusp: Cusp, site: LensSite, *, budget: OracleBudget, deadline: float,
                  stats: dict) -> Witness | None:
    """Certified witness for a cusp beside a singular line (module docstring), or None."""
    d3, d4 = design.d3, design.d4
    away = -math.copysign(1.0, site.delta)
    # a configuration of the aspect that holds both ends: beyond S and the line at theta2 = theta0
    ref = float(np.sign(det_jacobian(design, np.array([0.0, site.theta0, site.t3s + away * abs(site.delta)]))))
    for xa, xb in LENS_ENDS:
        if time.perf_counter() > deadline:
            stats["time_limit_reached"] = True
            return None
        pair = lens_pair(design, site, xa, xb)
        stats["lens_pairs"] += 1
        if pair is None:
            continue
        ends = np.stack(pair)
        A = d3 + d4 * np.cos(ends[:, 2])
        if not (np.all(A * site.mu > 0) and np.all(np.sign(det_jacobian(design, ends)) == ref)):
            continue
        # the start defines the point exactly; the goal (refined onto it) is the better conditioned end
        smin = np.linalg.svd(jacobian(design, ends), compute_uv=False)[:, -1]
        start, goal = (ends[0], ends[1]) if smin[0] <= smin[1] else (ends[1], ends[0])
        goal = snap(design, goal, start)
        point = forward_kinematics(design, start)
        path = lens_path(site, start, goal)
        source = (f"cusp on {cusp.boundary} at theta2={cusp.q[1]:.6g}, beside the singular line "
                  f"theta3={site.t3s + site.delta:.6g} (lens, ends at A/mu={xa:g}, {xb:g})")
        w = _certify_and_optimize(design, point, start, goal, path, budget=budget, deadline=deadline,
                                  source=source, stats=stats)
        if w is not None:
            return w
    return None


def _make_witness(design: Design, point: np.ndarray, start: np.ndarray, goal: np.ndarray, path: np.ndarray,
                  cert: Certificate, source: str, optimized: bool) -> Witness:
    dets = det_jacobian(design, path)
    return Witness(point=point, start=start, goal=goal, path=path, det_sign=cert.sign,
                   min_abs_det=float(np.min(np.abs(dets))), certified=cert.certified, certificate=cert,
                   source=source, optimized=optimized)


def _plan_pair(design: Design, point: np.ndarray, a: np.ndarray, b: np.ndarray, *, seed: int, budget: OracleBudget,
               deadline: float, range_: float | None, source: str, stats: dict) -> Witness | None:
    """Search, certify and optimise one candidate pair; a certified Witness or None."""
    b = snap(design, b, a)  # onto the exact point of a: what the certification's end proof needs
    dets = det_jacobian(design, np.stack([a, b]))
    margin = 0.3 * float(np.min(np.abs(dets)))
    remaining = deadline - time.perf_counter()
    if remaining <= 0 or margin <= 0:
        return None
    stats["searches"] += 1
    r = search_path(design, a, b, margin=margin, seed=seed, time_limit=remaining,
                    max_iterations=budget.planner_iterations, range=range_)
    if not r.success:
        return None
    stats["search_successes"] += 1
    return _certify_and_optimize(design, point, a, b, r.path, budget=budget, deadline=deadline, source=source,
                                 stats=stats)


def _certify_and_optimize(design: Design, point: np.ndarray, a: np.ndarray, b: np.ndarray, path: np.ndarray, *,
                          budget: OracleBudget, deadline: float, source: str, stats: dict) -> Witness | None:
    """Certify ``path`` (from a to b, through the point) and optimise it; a certified Witness or None."""
    cert = certify_path(design, path, point=point, max_step=MAX_STEP)
    if not cert.certified:
        stats["certification_failures"] += 1
        log.info("path not certified (%s): %s", source, cert.reason)
        return None
    witness = _make_witness(design, point, a, b, path, cert, source, False)
    if budget.optimize and deadline - time.perf_counter() < budget.optimize_time_limit:
        stats["optimization"] = {"status": "skipped: less than optimize_time_limit left", "success": False}
    elif budget.optimize:
        o = optimize_path(design, path, objective="length", time_limit=budget.optimize_time_limit)
        stats["optimization"] = {"status": o.status, "success": o.success, "iterations": o.iterations,
                                 "n_waypoints": o.n_waypoints}
        stats["optimization_time"] = o.solve_time
        if o.success:
            c2 = certify_path(design, o.path, point=point, max_step=MAX_STEP)
            if c2.certified:
                witness = _make_witness(design, point, a, b, o.path, c2, source, True)
            else:
                log.info("optimised path not certified: %s", c2.reason)
    return witness


def find_witness(design: Design, cusps: list[Cusp], aspects: AspectMap, *, seed: int = 0,
                 budget: OracleBudget | None = None, deadline: float | None = None,
                 stats: dict | None = None) -> Witness | None:
    """Certified witness near one of ``cusps`` (module docstring, steps 1-3), or None."""
    budget = budget or OracleBudget()
    deadline = deadline if deadline is not None else time.perf_counter() + budget.time_limit
    stats = stats if stats is not None else _new_stats()
    order = sorted(range(len(cusps)), key=lambda i: (-_cusp_gap(cusps[i], cusps), i))
    attempt = 0
    lens_tried: set[tuple] = set()
    for i in order:
        cusp = cusps[i]
        site = lens_site(design, cusp)
        if site is not None and site.key not in lens_tried:
            # its mirror image (theta2 -> -theta2) has the same site and the mirrored witness
            lens_tried.add(site.key)
            stats["lens_sites"] += 1
            w = _lens_witness(design, cusp, site, budget=budget, deadline=deadline, stats=stats)
            if w is not None:
                return w
        tau = min(0.2, 0.45 * _cusp_gap(cusp, cusps))
        for _ in range(budget.tau_levels):
            if time.perf_counter() > deadline:
                stats["time_limit_reached"] = True
                return None
            stats["points_tried"] += 1
            point = _point_inside(design, cusp, tau)
            ik = inverse_kinematics(design, point)
            n = int(ik.count)
            tau_here, tau = tau, tau / 3
            if n < 3 or bool(ik.continuum):
                continue
            Q = ik.q[:n]
            dist = np.linalg.norm(wrap_angle(Q[:, 1:] - cusp.q[1:]), axis=1)
            near = np.argsort(dist)[:3]
            sg = np.sign(det_jacobian(design, Q[near])).astype(int)
            major = 1 if np.count_nonzero(sg > 0) >= 2 else -1
            pair = [int(k) for k in near if np.sign(det_jacobian(design, Q[k])) == major][:2]
            if len(pair) < 2:
                continue
            a, b = Q[pair[0]], Q[pair[1]]
            la, lb = aspects.aspect_of(np.stack([a, b]))
            if la and lb and la != lb:
                stats["different_aspects"] += 1
                continue
            sep = float(np.linalg.norm(wrap_angle(b - a)[1:]))
            source = f"cusp on {cusp.boundary} at theta2={cusp.q[1]:.6g}, tau={tau_here:.3g}"
            w = _plan_pair(design, point, a, b, seed=seed + attempt, budget=budget, deadline=deadline,
                           range_=min(1.25, max(3 * sep, 1e-6)), source=source, stats=stats)
            attempt += 1
            if w is not None:
                stats["witness_tau"] = tau_here
                return w
    return None


def _new_stats() -> dict:
    return {"points_tried": 0, "different_aspects": 0, "searches": 0, "search_successes": 0,
            "certification_failures": 0, "lens_sites": 0, "lens_pairs": 0, "time_limit_reached": False}


def _evidence_sample(design: Design, aspects: AspectMap, *, seed: int, budget: OracleBudget, deadline: float,
                     stats: dict) -> tuple[dict, Witness | None]:
    """Seeded sample of points: aspects of their IK solutions and planner attempts (module docstring)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, size=(budget.sample_points, 3))
    points = forward_kinematics(design, q)
    ik = inverse_kinematics(design, points)
    counts = ik.count
    valid = ~np.isnan(ik.q[..., 0])
    labels = np.zeros(valid.shape, dtype=int)
    labels[valid] = aspects.aspect_of(ik.q[valid])
    unresolved = int(np.count_nonzero(valid & (labels == 0)))
    shared = 0
    same_sign_pairs: list[tuple[int, int, int]] = []
    for i in range(points.shape[0]):
        lab = labels[i, : counts[i]]
        lab = lab[lab > 0]
        if lab.size != np.unique(lab).size:
            shared += 1
        if ik.continuum[i]:
            continue
        sg = np.sign(det_jacobian(design, ik.q[i, : counts[i]]))
        for a in range(counts[i]):
            for b in range(a + 1, counts[i]):
                if sg[a] == sg[b] != 0:
                    same_sign_pairs.append((i, a, b))
    ev = {
        "points_examined": int(points.shape[0]),
        "solutions_examined": int(np.count_nonzero(valid)),
        "unresolved_solutions": unresolved,
        "points_with_two_solutions_in_one_aspect": shared,
        "same_sign_pairs": len(same_sign_pairs),
        "planner_attempts": 0,
        "planner_successes": 0,
    }
    witness = None
    # prefer pairs that share an aspect (a posture change should exist), then the others
    same = [p for p in same_sign_pairs if labels[p[0], p[1]] and labels[p[0], p[1]] == labels[p[0], p[2]]]
    same_set = set(same)
    other = [p for p in same_sign_pairs if p not in same_set]
    k = budget.planner_attempts
    order = same[:k] + [other[m] for m in rng.permutation(len(other))[:k]]
    for j, (i, a, b) in enumerate(order):
        if time.perf_counter() > deadline:
            stats["time_limit_reached"] = True
            break
        ev["planner_attempts"] += 1
        w = _plan_pair(design, points[i], ik.q[i, a], ik.q[i, b], seed=seed + 1000 + j, budget=budget,
                       deadline=deadline, range_=None, source=f"sampled point {i}", stats=stats)
        if w is not None:
            ev["planner_successes"] += 1
            witness = witness or w
    return ev, witness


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
    DegenerateDesignError for r2 = 0; InvalidInputError for a bad seed or budget.
    """
    require_design(design)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}")
    budget = budget or OracleBudget()
    if not isinstance(budget, OracleBudget):
        raise InvalidInputError(f"budget must be an OracleBudget, got {type(budget).__name__}")
    if design.r2 == 0.0:
        raise DegenerateDesignError("r2 = 0 is a non-generic design: the oracle needs r2 != 0")
    t0 = time.perf_counter()
    deadline = t0 + budget.time_limit
    cusps = find_cusps(design, samples=512)
    aspects = label_aspects(design)
    stats = _new_stats()
    witness = find_witness(design, cusps, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats)
    t_witness = time.perf_counter() - t0
    evidence: dict = {
        "seed": int(seed),
        "cusps": len(cusps),
        "cusp_points": [[c.rho, c.z] for c in cusps],
        "aspects": aspects.as_dict(),
    }
    sample = None
    if witness is None:
        sample, witness = _evidence_sample(design, aspects, seed=seed, budget=budget, deadline=deadline, stats=stats)
        evidence["sample"] = sample
    timings = {"witness_search": t_witness, "total": time.perf_counter() - t0}
    if "optimization_time" in stats:
        timings["optimization"] = stats.pop("optimization_time")
    evidence["search"] = stats
    if witness is not None:
        verdict = "cuspidal"
        evidence["witness_source"] = witness.source
        evidence["witness_optimized"] = witness.optimized
        evidence["certificate"] = {
            "min_abs_det_lower_bound": witness.certificate.min_abs_det_lower_bound,
            "segments": witness.certificate.segments,
            "intervals": witness.certificate.intervals,
            "point_gap": witness.certificate.point_gap,
            "reason": witness.certificate.reason,
        }
    elif stats["time_limit_reached"]:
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
    log.info("oracle %s: %s (%.1f ms)", design, verdict, 1e3 * timings["total"])
    return OracleResult(design=design, verdict=verdict, witness=witness, evidence=evidence, timings=timings)
