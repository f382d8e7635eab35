"""The OMPL search inside a joint-limit box (:func:`planning.search.search_path` with ``limits``).

As :mod:`planning.search`, on (theta2, theta3), but a limited joint is an ``ob.RealVectorStateSpace(1)`` bounded
by its limits (no wrap across them) instead of an ``ob.SO2StateSpace``; a free joint stays SO2. The ends are first
mapped into the box (:func:`kinematics.manipulator.into_limits`: the same configurations). Motions are straight
in the bounded coordinates (OMPL's RealVector interpolation), so a motion between two states inside the box stays
inside it (the box is convex); the conservative motion check is the one of planning.search with the motion's
Delta taken straight on a limited joint and the short way round on a free one. theta1 is carried linearly from
the start to the goal's value inside its interval (inside it throughout, by convexity) or, free, to the
representative nearest the start. The path is certified independently (planning.certify with ``limits``).
"""

from __future__ import annotations

import math
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from kinematics.angles import wrap_angle
from kinematics.manipulator import JointLimits, into_limits

from .base import PlanningModel
from .paths import MAX_STEP, densify, theta1_along, unwrap_short
from .limits import path_outside_limits, shifted_into
from .search import ConservativeMotionValidator, SearchResult, _make_planner, _refusal, _seed_ompl, _solve, search_path

__all__ = ["search_in_box", "search_within"]


def _readers(wrap: tuple[bool, bool]):
    """(value of joint 2, value of joint 3) readers of a compound state (SO2 ``.value``, RealVector ``[0]``)."""
    return tuple((lambda s, i=i: s[i].value) if w else (lambda s, i=i: s[i][0]) for i, w in enumerate(wrap))


class BoxMotionValidator(ConservativeMotionValidator):
    """:class:`planning.search.ConservativeMotionValidator`, Delta straight on a limited joint (module docstring)."""

    def __init__(self, si, model: PlanningModel, sign: int, margin: float, wrap: tuple[bool, bool]):
        super().__init__(si, model, sign, margin)
        self._wrap, self._read = wrap, _readers(wrap)

    def checkMotion(self, s1, s2) -> bool:
        det, sign, (r2, r3) = self._det, self._sign, self._read
        pi, tau, sqrt = math.pi, 2 * math.pi, math.sqrt
        a2, a3 = r2(s1), r3(s1)
        D2, D3 = r2(s2) - a2, r3(s2) - a3
        D2 = (D2 + pi) % tau - pi if self._wrap[0] else D2
        D3 = (D3 + pi) % tau - pi if self._wrap[1] else D3
        M2 = self._m2(D2, D3)
        m, half = self._margin, 0.5 * self._margin
        t, n = 0.0, 0
        while True:
            value, g2, g3 = det(a2 + t * D2, a3 + t * D3)
            f = sign * value
            n += 1
            if f < m or n > self._max or t >= 1.0:
                self.evaluations += n
                return not (f < m or n > self._max)
            fp, slack = sign * (g2 * D2 + g3 * D3), f - half
            h = (fp + sqrt(fp * fp + 2.0 * M2 * slack)) / M2 if M2 > 0.0 else (1.0 if fp >= 0.0 else slack / -fp)
            t = min(1.0, t + h * (1 - 1e-9))


def _setup(model: PlanningModel, s: int, margin: float, w0: np.ndarray, w1: np.ndarray, limits: JointLimits,
           planner: str, range: float | None) -> tuple:
    """(SimpleSetup, SpaceInformation, motion validator, planner, ends, readers) on the bounded (theta2, theta3)."""
    space, wrap = ob.CompoundStateSpace(), tuple(bool(np.isinf(limits.lower[j])) for j in (1, 2))
    for j, w in zip((1, 2), wrap):
        if w:
            space.addSubspace(ob.SO2StateSpace(), 1.0)
            continue
        sub, bounds = ob.RealVectorStateSpace(1), ob.RealVectorBounds(1)
        bounds.setLow(float(limits.lower[j]))
        bounds.setHigh(float(limits.upper[j]))
        sub.setBounds(bounds)
        space.addSubspace(sub, 1.0)
    ss = og.SimpleSetup(space)
    read = _readers(wrap)
    det = model.scalar_det()
    ss.setStateValidityChecker(lambda st: s * det(read[0](st), read[1](st)) >= margin)
    si = ss.getSpaceInformation()
    mv = BoxMotionValidator(si, model, s, margin, wrap)
    si.setMotionValidator(mv)
    ends = si.allocState(), si.allocState()
    for state, w in zip(ends, (w0, w1)):
        for i, k in enumerate(wrap):
            if k:
                state[i].value = float(w[i])
            else:
                state[i][0] = float(w[i])
    ss.setStartAndGoalStates(*ends)
    pl = _make_planner(planner, si)
    if range is not None and hasattr(pl, "setRange"):
        pl.setRange(float(range))
    ss.setPlanner(pl)
    ss.setup()
    return ss, si, mv, pl, ends, read


def search_in_box(model: PlanningModel, q0: np.ndarray, q1: np.ndarray, limits: JointLimits, *, margin: float,
                  planner: str, time_limit: float, seed: int, max_iterations: int, range: float | None,
                  simplify_steps: int, max_step: float) -> SearchResult:
    """:func:`planning.search.search_path` inside the box (module docstring; arguments checked there). A start or
    goal without a representative in the box fails with status OUTSIDE_LIMITS."""
    (q0, q1), inside = into_limits(np.stack([q0, q1]), limits)
    dets = model.det(np.stack([q0, q1]))
    s = int(np.sign(dets[0]))
    common = dict(planning_time=0.0, sign=s, margin=margin, planner=planner, seed=int(seed), iterations=0,
                  range=float(range or 0.0))
    if not np.all(inside):
        return SearchResult(False, "OUTSIDE_LIMITS", "the start or the goal has no representative inside the joint "
                            "limits", None, **common)
    refused = _refusal(dets, s, margin, common)
    if refused is not None:
        return refused
    t_start = time.perf_counter()
    _seed_ompl(seed)
    wrap = np.isinf(limits.lower[1:])
    w0, w1 = np.where(wrap, wrap_angle(q0[1:]), q0[1:]), np.where(wrap, wrap_angle(q1[1:]), q1[1:])
    ss, si, mv, pl, ends, read = _setup(model, s, margin, w0, w1, limits, planner, range)
    exact, status, reason, states, iterations = _solve(ss, si, ends, w0, w1, planner, max_iterations,
                                                       t_start + float(time_limit), time_limit, simplify_steps,
                                                       read=lambda st: (read[0](st), read[1](st)))
    stats = {**common, "iterations": iterations, "motion_checks": mv.evaluations}
    if not exact:
        return SearchResult(False, status if status != "EXACT_SOLUTION" else "TIMEOUT", reason, None,
                            **{**stats, "planning_time": time.perf_counter() - t_start})
    p23 = np.where(wrap, unwrap_short(q0[1:], states), states)
    p23[0] = q0[1:]
    t1_end = q0[0] + float(wrap_angle(q1[0] - q0[0])) if np.isinf(limits.lower[0]) else q1[0]
    way = np.column_stack([theta1_along(p23, q0[0], t1_end), p23])
    return SearchResult(True, "EXACT_SOLUTION", reason, densify(way, max_step),
                        **{**stats, "planning_time": time.perf_counter() - t_start}, waypoints=way)


def search_within(model: PlanningModel, a: np.ndarray, b: np.ndarray, limits: JointLimits | None, *, margin: float,
                  planner: str, time_limit: float, seed: int, max_iterations: int, range: float | None,
                  explore: bool) -> SearchResult:
    """:func:`planning.search.search_path` from a to b, and with ``limits`` its path kept only where it stays inside
    the box (shifted there, :func:`planning.limits.shifted_into`: so limits it does not touch change nothing), else
    :func:`search_in_box` (the bounded space) within what is left of ``time_limit``."""
    t0 = time.perf_counter()
    r = search_path(model, a, b, margin=margin, planner=planner, seed=seed, time_limit=time_limit,
                    max_iterations=max_iterations, range=range, explore=explore)
    if limits is None or (r.success and path_outside_limits(shifted_into(r.path, limits), limits) is None):
        return r
    return search_in_box(model, a, b, limits, margin=margin, planner=planner, seed=seed,
                         time_limit=max(time_limit - (time.perf_counter() - t0), 1e-3), max_iterations=max_iterations,
                         range=range, simplify_steps=50, max_step=MAX_STEP)
