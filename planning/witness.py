"""Witness search near the cusps: a certified nonsingular posture change, or None.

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
   the point): the certified planner path is the witness. Only with
   ``budget.optimize`` it is optimised (:func:`planning.optimize.optimize_path`,
   length) and the optimised path kept if it certifies too.

Generic chains
--------------
The same steps run on any chain's model (:mod:`planning.model`): the cusps come
from :func:`kinematics.chains.analyse_chain` (:mod:`planning.hidden_cusps`),
their gap is the distance on the (q2, q3) torus to the nearest other cusp, and
the point inside a cusp is the chord midpoint of the singular curve's images at
arc length +- tau (:meth:`planning.mdh_model.ChainModel.point_inside`). Step 0
(the lens) exists only for the orthogonal family.

Cusps beside a singular line
----------------------------
Just below C4 (and at C2, C3) a cusp sits in a thin lens between its
singular curve and a singular line, where the local scale is the distance to
the line, not the gap between the cusps; the geometry and the construction
of the two ends and the path are in :mod:`planning.lens`. Its witness
(:func:`_lens_witness`) is certified and optimised as in step 3; the start
defines the point and the goal is snapped onto it (:func:`planning.exact.snap`).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.manipulator import into_limits

from .aspects import AspectMap
from .budget import OracleBudget
from .certify import Certificate, certify_path
from .exact import snap
from .lens import LENS_ENDS, LensSite, lens_pair, lens_path
from .limits import shifted_into
from .model import PlanningModel, as_model
from .optimize import optimize_path
from .paths import MAX_STEP
from .box_search import search_within

__all__ = ["SearchStats", "Witness", "find_witness", "plan_pair"]

log = logging.getLogger(__name__)


@dataclass
class SearchStats:
    """What the witness search (and the evidence's planner attempts) did; mutable, filled as it runs.

    points_tried : points inside a cusp examined; different_aspects : candidate pairs in two aspects
    searches, search_successes : OMPL searches run and succeeded
    certification_failures : planner paths that did not certify
    lens_sites, lens_pairs : cusps beside a singular line tried, and their end pairs
    time_limit_reached : the budget's time limit stopped the search
    optimization : {status, success, iterations, n_waypoints} of the last optimisation, or None
    optimization_time : s, of the last optimisation (a timing: not in :meth:`as_dict`)
    witness_tau : the scale tau of the witness found inside a cusp, or None
    """

    # deliberately alike: this field list and planning.budget.OracleBudget's (counters here, limits
    # there: two dataclasses of plain defaults, nothing to share)
    points_tried: int = 0
    different_aspects: int = 0
    searches: int = 0
    search_successes: int = 0
    certification_failures: int = 0
    lens_sites: int = 0
    lens_pairs: int = 0
    time_limit_reached: bool = False
    optimization: dict | None = None
    optimization_time: float | None = None
    witness_tau: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready (no timings); ``optimization`` and ``witness_tau`` only when set."""
        out = asdict(self)
        del out["optimization_time"]
        for key in ("optimization", "witness_tau"):
            if out[key] is None:
                del out[key]
        return out


@dataclass(frozen=True)
class Witness:
    """A certified nonsingular posture change.

    point : ndarray (3,), the common point of start and goal (design unit)
    start, goal : ndarray (3,), two distinct IK solutions of point (rad); path[0] = start,
        path[-1] = goal modulo 2 pi
    path : ndarray (k, 3), continuous joint angles (rad), steps <= 0.1
    det_sign : +1 or -1; min_abs_det : float, smallest |det J| over the waypoints (design unit^3;
        None where float64 cannot hold it, :func:`planning.scale.scale_det`)
    certified : bool (always True for a witness returned by the oracle)
    certificate : Certificate (of the normalised design in an oracle result, :mod:`planning.scale`);
    source : str, how it was found; optimized : bool
    """

    point: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    path: np.ndarray
    det_sign: int
    min_abs_det: float | None
    certified: bool
    certificate: Certificate
    source: str
    optimized: bool

    def as_dict(self) -> dict:
        """The witness object of the JSON output."""
        return {
            "point": [float(x) for x in self.point],
            "start": [float(x) for x in self.start],
            "goal": [float(x) for x in self.goal],
            "path": [[float(x) for x in row] for row in self.path],
            "det_sign": int(self.det_sign),
            "min_abs_det": None if self.min_abs_det is None else float(self.min_abs_det),
            "certified": bool(self.certified),
        }


def _lens_witness(design: object, cusp, site: LensSite, *, budget: OracleBudget, deadline: float,
                  stats: SearchStats, limits: object = None) -> Witness | None:
    """Certified witness for a cusp beside a singular line (module docstring; a Design), or None."""
    model = as_model(design)
    design = model.system
    d3, d4 = design.d3, design.d4
    away = -math.copysign(1.0, site.delta)
    # a configuration of the aspect that holds both ends: beyond S and the line at theta2 = theta0
    ref = float(np.sign(model.det(np.array([0.0, site.theta0, site.t3s + away * abs(site.delta)]))))
    for xa, xb in LENS_ENDS:
        if time.perf_counter() > deadline:
            stats.time_limit_reached = True
            return None
        pair = lens_pair(design, site, xa, xb)
        stats.lens_pairs += 1
        if pair is None:
            continue
        ends = np.stack(pair)
        A = d3 + d4 * np.cos(ends[:, 2])
        if not (np.all(A * site.mu > 0) and np.all(np.sign(model.det(ends)) == ref)):
            continue
        # the start defines the point exactly; the goal (refined onto it) is the better conditioned end
        smin = np.linalg.svd(model.jacobian(ends), compute_uv=False)[:, -1]
        start, goal = (ends[0], ends[1]) if smin[0] <= smin[1] else (ends[1], ends[0])
        goal = snap(model, goal, start)
        point = model.forward(start)
        path = lens_path(site, start, goal)
        source = (f"cusp on {cusp.boundary} at theta2={cusp.q[1]:.6g}, beside the singular line "
                  f"theta3={site.t3s + site.delta:.6g} (lens, ends at A/mu={xa:g}, {xb:g})")
        w = _certify_and_optimize(model, point, start, goal, path, budget=budget, deadline=deadline,
                                  source=source, stats=stats, limits=limits)
        if w is not None:
            return w
    return None


def _make_witness(model: PlanningModel, point: np.ndarray, start: np.ndarray, goal: np.ndarray, path: np.ndarray,
                  cert: Certificate, source: str, optimized: bool) -> Witness:
    dets = model.det(path)
    return Witness(point=point, start=start, goal=goal, path=path, det_sign=cert.sign,
                   min_abs_det=float(np.min(np.abs(dets))), certified=cert.certified, certificate=cert,
                   source=source, optimized=optimized)


def plan_pair(design: object, point: np.ndarray, a: np.ndarray, b: np.ndarray, *, seed: int, budget: OracleBudget,
               deadline: float, range_: float | None, source: str, stats: SearchStats,
               limits: object = None) -> Witness | None:
    """Search, certify and optimise one candidate pair; a certified Witness or None. With ``limits`` (JointLimits)
    the torus search's path is kept where it stays inside the box (so limits it does not touch change nothing),
    else the search runs in the bounded space (:func:`planning.box_search.search_in_box`); the witness is
    certified inside the box (:func:`_certify_and_optimize`)."""
    model = as_model(design)
    b = snap(model, b, a)  # onto the exact point of a: what the certification's end proof needs
    dets = model.det(np.stack([a, b]))
    margin = 0.3 * float(np.min(np.abs(dets)))
    remaining = deadline - time.perf_counter()
    if remaining <= 0 or margin <= 0:
        return None
    stats.searches += 1
    r = search_within(model, a, b, limits, margin=margin, planner="RRTConnect", seed=seed, time_limit=remaining,
                      max_iterations=budget.planner_iterations, range=range_, explore=False)
    if not r.success:
        return None
    stats.search_successes += 1
    return _certify_and_optimize(model, point, a, b, r.path, budget=budget, deadline=deadline, source=source,
                                 stats=stats, limits=limits)


def _certify_and_optimize(model: PlanningModel, point: np.ndarray, a: np.ndarray, b: np.ndarray, path: np.ndarray, *,
                          budget: OracleBudget, deadline: float, source: str, stats: SearchStats,
                          limits: object = None) -> Witness | None:
    """Certify ``path`` (from a to b, through the point) and optimise it; a certified Witness or None. With
    ``limits`` (JointLimits) each path is first shifted by the multiples of 2 pi that bring its start into the box
    (:func:`planning.limits.shifted_into`: the same motion of the robot) and must be certified inside the box."""
    path = shifted_into(path, limits)
    cert = certify_path(model, path, point=point, max_step=MAX_STEP, limits=limits)
    if not cert.certified:
        stats.certification_failures += 1
        log.info("path not certified (%s): %s", source, cert.reason)
        return None
    if limits is not None:  # the ends as the robot reaches them: inside the box
        a, b = path[0], path[-1]
    witness = _make_witness(model, point, a, b, path, cert, source, False)
    if budget.optimize and deadline - time.perf_counter() < budget.optimize_time_limit:
        stats.optimization = {"status": "skipped: less than optimize_time_limit left", "success": False}
    elif budget.optimize:
        o = optimize_path(model, path, objective="length", time_limit=budget.optimize_time_limit, limits=limits)
        stats.optimization = {"status": o.status, "success": o.success, "iterations": o.iterations,
                                 "n_waypoints": o.n_waypoints}
        stats.optimization_time = o.solve_time
        if o.success:
            opath = shifted_into(o.path, limits)
            c2 = certify_path(model, opath, point=point, max_step=MAX_STEP, limits=limits)
            if c2.certified:
                witness = _make_witness(model, point, a, b, opath, c2, source, True)
            else:
                log.info("optimised path not certified: %s", c2.reason)
    return witness


def find_witness(design: object, cusps: list, aspects: AspectMap, *, seed: int = 0,
                 budget: OracleBudget | None = None, deadline: float | None = None,
                 stats: SearchStats | None = None, limits: object = None) -> Witness | None:
    """Certified witness near one of ``cusps`` (module docstring, steps 1-3), or None.

    ``design`` is a Design or a chain (its model's cusps: :meth:`planning.model.PlanningModel.cusps`). With
    ``limits`` (JointLimits) the witness is certified inside the box (:func:`_certify_and_optimize`) and a pair of
    ends without representatives in the box is not tried.
    """
    model = as_model(design)
    budget = budget or OracleBudget()
    deadline = deadline if deadline is not None else time.perf_counter() + budget.time_limit
    stats = stats if stats is not None else SearchStats()
    order = sorted(range(len(cusps)), key=lambda i: (-model.cusp_gap(cusps[i], cusps), i))
    attempt = 0
    lens_tried: set[tuple] = set()
    for i in order:
        cusp = cusps[i]
        site = model.lens_site(cusp)
        if site is not None and site.key not in lens_tried:
            # its mirror image (theta2 -> -theta2) has the same site and the mirrored witness
            lens_tried.add(site.key)
            stats.lens_sites += 1
            w = _lens_witness(model, cusp, site, budget=budget, deadline=deadline, stats=stats, limits=limits)
            if w is not None:
                return w
        tau = min(0.2, 0.45 * model.cusp_gap(cusp, cusps))
        for _ in range(budget.tau_levels):
            if time.perf_counter() > deadline:
                stats.time_limit_reached = True
                return None
            stats.points_tried += 1
            point = model.point_inside(cusp, tau)
            ik = model.inverse(point)
            n = int(ik.count)
            tau_here, tau = tau, tau / 3
            if n < 3 or bool(ik.continuum):
                continue
            Q = ik.q[:n]
            dist = np.linalg.norm(wrap_angle(Q[:, 1:] - cusp.q[1:]), axis=1)
            near = np.argsort(dist)[:3]
            sg = np.sign(model.det(Q[near])).astype(int)
            major = 1 if np.count_nonzero(sg > 0) >= 2 else -1
            pair = [int(k) for k in near if np.sign(model.det(Q[k])) == major][:2]
            if len(pair) < 2:
                continue
            a, b = Q[pair[0]], Q[pair[1]]
            la, lb = aspects.aspect_of(np.stack([a, b]))
            if la and lb and la != lb:
                stats.different_aspects += 1
                continue
            if limits is not None and not np.all(into_limits(np.stack([a, b]), limits)[1]):
                attempt += 1  # the seeds of the later attempts as without limits
                continue
            sep = float(np.linalg.norm(wrap_angle(b - a)[1:]))
            source = f"{model.cusp_label(cusp)}, tau={tau_here:.3g}"
            w = plan_pair(model, point, a, b, seed=seed + attempt, budget=budget, deadline=deadline,
                           range_=min(1.25, max(3 * sep, 1e-6)), source=source, stats=stats, limits=limits)
            attempt += 1
            if w is not None:
                stats.witness_tau = tau_here
                return w
    return None
