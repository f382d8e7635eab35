"""Singularity-free joint-space path search with OMPL (2.x nanobind bindings).

Problem: given two configurations ``start`` and ``goal`` (typically two IK
solutions of one point) with the same sign s of det(J), find a path along which
``s det(J) >= margin``.

Planning space. det(J) does not depend on theta1 (eq. (1)), so the validity
of a configuration is a property of (theta2, theta3) alone. The search runs
on the torus SO(2) x SO(2) of (theta2, theta3) (two ``ob.SO2StateSpace``
subspaces: unbounded revolute joints, motions and interpolation go the short
way across +-pi). theta1 is then carried along: it is interpolated linearly
in the (theta2, theta3) arc length from start[0] to the representative of
goal[0] nearest to it (goal[0] + 2 pi k). Any continuous theta1 is as good as
another, since it changes neither det(J) nor its sign; two IK solutions of
one point generally have different theta1, and this makes the path end at
the goal modulo 2 pi.

Motion checking. OMPL's default motion validator checks states at a fixed
resolution, which cannot follow the tiny margins needed near a cusp without
millions of checks. The search installs its own ``ob.MotionValidator``
(conservative advancement): on a motion ``q(t) = a + t Delta`` (Delta taken the
short way round on each SO2 joint), ``|d^2 det/dt^2| <= M2(Delta) = sum_j A_j (k_j . Delta)^2``
(the trigonometric coefficients of :mod:`kinematics.det_form`). From a state with
``s det = f >= margin`` and exact derivative ``f'`` along the motion, Taylor's
bound ``s det(t + h) >= f + f' h - M2 h^2 / 2`` gives the largest jump h that
keeps every skipped state at ``s det >= margin / 2``. Steps grow with the
clearance and with the slope, so a motion costs a handful of evaluations
even when the margin is 1e-9. The result is
nevertheless certified independently by :func:`planning.certify.certify_path`,
which uses a different (second-order, bisection) argument on the returned
waypoints.

Reproducibility. ``ompl.util.RNG.setSeed(seed)`` is called before any OMPL
object of the search is created, so that the planner's and sampler's RNGs
are seeded from it (re-seeding inside one process resets the seed generator,
OMPL's documented behaviour of ``RNG::setSeed``). The planner stops at
``max_iterations`` planner iterations (or at the first exact solution, for RRTConnect and RRT), with
``time_limit`` only as a safety net: the same seed gives the same path as
long as the time limit is not what stopped the search. The OMPL path is
shortened by a fixed number of ``reduceVertices`` steps (deterministic too).

Returned path: continuous (unwrapped) angles, shape (k, 3), path[0] = start,
path[-1] = goal modulo 2 pi, steps <= ``max_step`` (rad, Euclidean).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from kinematics.angles import wrap_angle
from kinematics.validation import as_bool, as_choice, as_integer, as_optional_real, as_real

from .model import PlanningModel, as_model
from .options import PLANNERS
from .paths import MAX_STEP, as_configuration, densify, theta1_along, unwrap_short

__all__ = ["SearchResult", "search_path", "PLANNERS"]

log = logging.getLogger(__name__)


# the wheel's default level LOG_DEBUG writes Info lines to stdout on every solve; warnings go to stderr
ou.setLogLevel(ou.LOG_WARN)


@dataclass(frozen=True)
class SearchResult:
    """Outcome of :func:`search_path` (never None, never an exception for a failed search).

    Attributes
    ----------
    success : bool, an exact solution was found
    status : str, OMPL's PlannerStatusType name (EXACT_SOLUTION, TIMEOUT, APPROXIMATE_SOLUTION, ...)
        or INVALID_START / INVALID_GOAL (s det < margin there) / SIGN_MISMATCH (det has different signs)
    reason : str, one line for humans
    path : ndarray (k, 3) rad or None, continuous angles, steps <= max_step
    planning_time : float, s (wall clock of the OMPL solve, simplification and conversion)
    sign : int, the sign s of det(J) the search keeps
    margin : float, the bound s det >= margin of the validity checker (design unit^3)
    planner : str; seed : int; iterations : int, planner iterations used
    range : float, planner range (rad) or 0 (OMPL's default)
    motion_checks : int, det evaluations made by the motion validator
    waypoints : ndarray (m, 3) or None, the (simplified) OMPL states, unwrapped, before densifying
    explored : ndarray (e, 2, 2) or None, rad: on a failed OMPL solve, the edges of the planner's
        graph (trees) as segments ((theta2, theta3), (theta2, theta3)) in [-pi, pi), to show what it tried
    """

    success: bool
    status: str
    reason: str
    path: np.ndarray | None
    planning_time: float
    sign: int
    margin: float
    planner: str
    seed: int
    iterations: int
    range: float
    motion_checks: int = 0
    waypoints: np.ndarray | None = None
    explored: np.ndarray | None = None


def _explored_edges(planner, si) -> np.ndarray:
    """The edges of the planner's graph, (e, 2, 2) segments of (theta2, theta3) in [-pi, pi)."""
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    states = [data.getVertex(i).getState() for i in range(data.numVertices())]
    xy = np.array([[st[0].value, st[1].value] for st in states]).reshape(-1, 2)
    edges = [(i, j) for i in range(len(states)) for j in data.getEdges(i)]
    return xy[np.array(edges, dtype=int).reshape(-1, 2)]


def _validity_checker(model: PlanningModel, sign: int, margin: float):
    det = model.scalar_det()

    def valid(state) -> bool:  # s det(J) >= margin; returns a Python bool
        return sign * det(state[0].value, state[1].value) >= margin

    return valid


def _second_derivative_bound(model: PlanningModel):
    """(D2, D3) -> M2 = (1 + 1e-12) sum_j A_j (k_j . D)^2 on Python floats, the bound of ``|d^2 det / dt^2|``
    along the motion ``t D`` (module docstring).

    The sum is written out as one expression over the model's terms (``((0 + t_0) + t_1) + ...``, left to
    right as ``sum`` adds them, so every value is the one of the generator it replaces): the motion check
    calls it once per motion, hundreds of thousands of times per oracle run.
    """
    amp, freq, _ = model.terms
    names: dict[str, float] = {}
    terms = []
    for j, (A, k) in enumerate(zip(amp, freq, strict=True)):
        names.update({f"a{j}": float(A), f"u{j}": float(k[0]), f"v{j}": float(k[1])})
        terms.append(f"a{j} * (u{j} * D2 + v{j} * D3) ** 2")
    body = " + ".join(["0", *terms])
    return eval(f"lambda D2, D3: ({body}) * (1 + 1e-12)", names)  # noqa: S307 -- names and operators only


class ConservativeMotionValidator(ob.MotionValidator):
    """s det >= margin at every visited state and >= margin / 2 in between (module docstring)."""

    def __init__(self, si, model: PlanningModel, sign: int, margin: float, max_evaluations: int = 200_000):
        super().__init__(si)
        self._m2 = _second_derivative_bound(model)
        self._det = model.scalar_det_and_gradient()
        self._sign = sign
        self._margin = margin
        self._max = max_evaluations
        self.evaluations = 0

    def checkMotion(self, s1, s2) -> bool:
        det, sign = self._det, self._sign
        pi, tau, sqrt = math.pi, 2 * math.pi, math.sqrt
        a2, a3 = s1[0].value, s1[1].value
        D2 = (s2[0].value - a2 + pi) % tau - pi
        D3 = (s2[1].value - a3 + pi) % tau - pi
        M2 = self._m2(D2, D3)
        m, half = self._margin, 0.5 * self._margin
        t, n = 0.0, 0
        while True:
            value, g2, g3 = det(a2 + t * D2, a3 + t * D3)
            f = sign * value
            n += 1
            if f < m or n > self._max:
                self.evaluations += n
                return False
            if t >= 1.0:
                self.evaluations += n
                return True
            # exact derivative along the motion, then the largest step with
            # f + f' h - M2 h^2 / 2 >= margin / 2 (Taylor bound, |f''| <= M2)
            fp = sign * (g2 * D2 + g3 * D3)
            slack = f - half
            if M2 > 0.0:
                h = (fp + sqrt(fp * fp + 2.0 * M2 * slack)) / M2
            else:
                h = 1.0 if fp >= 0.0 else slack / -fp
            t = min(1.0, t + h * (1 - 1e-9))


def _make_planner(name: str, si):
    cls = getattr(og, name)
    return cls(si)


def _seed_ompl(seed: int) -> None:
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)  # re-seeding after RNGs exist logs an error, but does reset the generator
    try:
        ou.RNG.setSeed(int(seed) % 2_147_483_646 + 1)  # OMPL rejects seed 0
    finally:
        ou.setLogLevel(level)


def _refusal(dets: np.ndarray, s: int, margin: float, common: dict) -> SearchResult | None:
    """The failed SearchResult of ends that no search can join (signs differ, or an end below the margin)."""
    if s == 0 or np.sign(dets[1]) != s:
        return SearchResult(False, "SIGN_MISMATCH", f"det(J) is {dets[0]:.3g} at start and {dets[1]:.3g} at goal: "
                            "no nonsingular path can join them", None, **common)
    if s * dets[0] < margin:
        return SearchResult(False, "INVALID_START", f"s det(J) = {s * dets[0]:.3g} < margin {margin:.3g} at start",
                            None, **common)
    if s * dets[1] < margin:
        return SearchResult(False, "INVALID_GOAL", f"s det(J) = {s * dets[1]:.3g} < margin {margin:.3g} at goal",
                            None, **common)
    return None


def _setup(model: PlanningModel, s: int, margin: float, w0: np.ndarray, w1: np.ndarray, planner: str,
           range: float | None) -> tuple:
    """(SimpleSetup, SpaceInformation, motion validator, planner, (start, goal) states) on the (theta2, theta3)
    torus, with the wrapped ends w0, w1 as start and goal (module docstring)."""
    space = ob.CompoundStateSpace()
    for _ in (0, 1):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(_validity_checker(model, s, margin))
    si = ss.getSpaceInformation()
    mv = ConservativeMotionValidator(si, model, s, margin)
    si.setMotionValidator(mv)
    a, b = si.allocState(), si.allocState()
    a[0].value, a[1].value = float(w0[0]), float(w0[1])
    b[0].value, b[1].value = float(w1[0]), float(w1[1])
    ss.setStartAndGoalStates(a, b)
    pl = _make_planner(planner, si)
    if range is not None and hasattr(pl, "setRange"):
        pl.setRange(float(range))
    ss.setPlanner(pl)
    ss.setup()
    return ss, si, mv, pl, (a, b)


def _solve(ss, si, ends: tuple, w0: np.ndarray, w1: np.ndarray, planner: str, max_iterations: int, deadline: float,
           time_limit: float, simplify_steps: int, read=None) -> tuple[bool, str, str, np.ndarray | None, int]:
    """(exact, status, reason, states (m, 2) or None, iterations): the direct motion, else the planner up to
    ``max_iterations`` iterations (``deadline`` a safety net) and ``simplify_steps`` reduceVertices steps.
    ``read``: state -> (theta2, theta3) (default the two SO2 values; planning.box_search's bounded joints)."""
    counter = [0]

    def stop() -> bool:
        counter[0] += 1
        return counter[0] > max_iterations or time.perf_counter() > deadline

    if si.checkMotion(*ends):
        return True, "EXACT_SOLUTION", "the direct motion is valid", np.array([w0, w1]), 0
    st = ss.solve(ob.PlannerTerminationCondition(stop))
    status_name = st.getStatus().name
    if ss.haveExactSolutionPath():
        path = ss.getSolutionPath()
        if simplify_steps > 0:
            ss.getPathSimplifier().reduceVertices(path, int(simplify_steps))
        states = np.array([[st_[0].value, st_[1].value] if read is None else read(st_) for st_ in path.getStates()])
        return True, status_name, f"{planner} found a path with {len(states)} states in {counter[0]} iterations", \
            states, counter[0]
    if time.perf_counter() > deadline:
        return False, "TIMEOUT", f"no exact solution within the time limit of {time_limit:g} s", None, counter[0]
    return False, status_name, f"no exact solution within {max_iterations} iterations ({status_name})", None, \
        counter[0]


def search_path(design: object, start: object, goal: object, *, margin: float, planner: str = "RRTConnect",
                time_limit: float = 1.0, seed: int = 0, max_iterations: int = 20_000,
                range: float | None = None,
                simplify_steps: int = 50, max_step: float = MAX_STEP, explore: bool = True) -> SearchResult:
    """Search a path from start to goal with s det(J) >= margin (module docstring).

    Parameters
    ----------
    design : Design or chain (MDHChain | DHChain | POEChain; :mod:`planning.model`)
    start, goal : array_like (3,), rad, any real angles (continuous values are kept for start)
    margin : float > 0, design unit^3, required s det(J) along the path
    planner : one of PLANNERS
    time_limit : float > 0, s, safety net on the solve
    seed : int >= 0
    max_iterations : planner iterations before giving up (deterministic termination)
    range : planner's extension range (rad) for RRT-type planners; default OMPL's
    simplify_steps : reduceVertices steps on the solution (0: none)
    max_step : largest step of the returned path (rad)
    explore : on a failed solve, return the planner's graph as ``explored`` (False: None, and the
        graph is not copied out of OMPL: the oracle's attempts never show it)

    Returns
    -------
    SearchResult
    """
    model = as_model(design)
    q0 = as_configuration("start", start)
    q1 = as_configuration("goal", goal)
    margin = as_real("margin", margin, positive=True)
    time_limit = as_real("time_limit", time_limit, positive=True)
    max_step = as_real("max_step", max_step, positive=True)
    planner = as_choice("planner", planner, PLANNERS)
    seed = as_integer("seed", seed, minimum=0)
    max_iterations = as_integer("max_iterations", max_iterations, minimum=1)
    range = as_optional_real("range", range, positive=True)
    simplify_steps = as_integer("simplify_steps", simplify_steps, minimum=0)
    explore = as_bool("explore", explore)
    dets = model.det(np.stack([q0, q1]))
    s = int(np.sign(dets[0]))
    common = dict(planning_time=0.0, sign=s, margin=margin, planner=planner, seed=int(seed), iterations=0,
                  range=float(range or 0.0))
    refused = _refusal(dets, s, margin, common)
    if refused is not None:
        return refused
    t_start = time.perf_counter()
    _seed_ompl(seed)
    w0, w1 = wrap_angle(q0[1:]), wrap_angle(q1[1:])
    ss, si, mv, pl, ends = _setup(model, s, margin, w0, w1, planner, range)
    exact, status_name, reason, states, iterations = _solve(
        ss, si, ends, w0, w1, planner, max_iterations, t_start + float(time_limit), time_limit, simplify_steps)
    if not exact:
        elapsed = time.perf_counter() - t_start
        log.debug("search_path failed: %s", reason)
        return SearchResult(False, status_name if status_name != "EXACT_SOLUTION" else "TIMEOUT", reason, None,
                            **{**common, "planning_time": elapsed, "iterations": iterations,
                               "motion_checks": mv.evaluations},
                            explored=_explored_edges(pl, si) if explore else None)
    p23 = unwrap_short(q0[1:], states)
    t1_end = q0[0] + float(wrap_angle(q1[0] - q0[0]))
    way = np.column_stack([theta1_along(p23, q0[0], t1_end), p23])
    out = densify(way, max_step)
    elapsed = time.perf_counter() - t_start
    return SearchResult(True, "EXACT_SOLUTION", reason, out,
                        **{**common, "planning_time": elapsed, "iterations": iterations,
                               "motion_checks": mv.evaluations}, waypoints=way)
