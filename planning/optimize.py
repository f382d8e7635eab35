"""Path optimisation with CasADi Opti + IPOPT, warm-started from a planner path.

Problem (N waypoints ``q_0 .. q_{N-1}``, rad, the path convention of
:mod:`planning.paths`; ``f_k = s det(J(q_k))``, eq. (1), s the aspect's sign)::

    q_0 = start,  q_{N-1} = goal                                   (fixed ends)
    f_k >= eps                                   k = 1 .. N-2      (nonsingular waypoints)
    |q_{k+1} - q_k|^2 <= max_step^2              k = 0 .. N-2      (path convention, <= 0.1 rad)
    C2 |q_{k+1} - q_k|^2 / 8 <= rho min(f_k, f_{k+1})              (certifiable steps, rho = 0.81)

objective ``'length'``: minimise sum_k |q_{k+1} - q_k|^2 (the shortest smooth
path: the discrete energy, minimal for a straight, evenly spaced path);
objective ``'clearance'``: maximise t subject to ``f_k >= t eps`` on the
interior waypoints (the minimum of s det(J)), with a 1e-3 weight on the
energy to keep the waypoints evenly spaced.

The last constraint is the step bound that makes the result certifiable:
``C2 = sum_j A_j |k_j|^2`` bounds the second derivative of det along a unit
step (:mod:`kinematics.det_form`), so on the segment (q_k, q_{k+1}) the
interpolation bound (LB) gives ``s det >= min(f_k, f_{k+1}) - C2 |dq|^2 / 8 >=
(1 - rho) min(f_k, f_{k+1}) > 0``: every successful result passes
:func:`planning.certify.certify_path` without bisection. The bound is local,
so steps are short only where det is small (near the ends of a witness close
to a cusp) and up to ``max_step`` elsewhere. The automatic N and the warm
start follow the same metric: the initial path is resampled uniformly in
``u = integral ds / h(s)`` with ``h = min(max_step, sqrt(8 rho f / C2))``.

Constraints are scaled (``s det / eps`` and ``|dq|^2 / max_step^2``) so that
IPOPT's tolerances are relative even when eps is 1e-9 (near a cusp). The
problem is built once per (model class, N, objective, caps) with the det(J) coefficients, sign, eps and
bounds as CasADi parameters (``Opti.to_function``) and cached, so repeated
solves cost only IPOPT's iterations. IPOPT runs silently with an iteration
cap (deterministic) and a wall-clock cap, with the adaptive barrier update
and the Hessian regularisation capped at 1e8: on badly conditioned problems
(a thousand waypoints within a few milliradians of a cusp, ends with
|det| ~ 1e-11) the default monotone update drove the regularisation to 1e20,
each iteration then refactorising a nearly dense KKT matrix for seconds
(57 iterations in 57 s, stopped only by the wall-clock cap); with these two
options the same problems solve in 10 iterations, 0.1-0.2 s. A failed
solve returns ``success=False`` with the unoptimised path in ``path``.
"""

from __future__ import annotations

import functools
import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from kinematics.det_form import second_derivative_constant
from kinematics.validation import as_choice, as_integer, as_optional_real, as_real

from .model import PlanningModel, as_model
from .options import OBJECTIVES
from .paths import MAX_STEP, as_path, densify, path_length, resample

__all__ = ["OptimizationResult", "optimize_path", "OBJECTIVES"]

log = logging.getLogger(__name__)

#: Waypoint counts the cached problems are built for (an automatic N is rounded up to one of them).
_BUCKETS = (8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024)


@dataclass(frozen=True)
class OptimizationResult:
    """Outcome of :func:`optimize_path`.

    Attributes
    ----------
    success : bool, IPOPT converged and the result satisfies every constraint (checked in numpy)
    status : str, IPOPT's return status (or a pre-check failure: STEP_BOUND_INFEASIBLE, SIGN_MISMATCH)
    iterations : int, IPOPT iterations
    solve_time : float, s, wall clock of the solve
    path : ndarray (N, 3) rad, the optimised path, or the initial path when success is False
    initial_path : ndarray (N, 3), the warm start (initial path resampled to N waypoints)
    min_signed_det : float, min over the waypoints of s det(J) of ``path``
    sign : int; eps : float (design unit^3); max_step : float (rad); n_waypoints : int
    objective : str; objective_value : float (the scaled objective at the solution)
    length : float, rad, of ``path``; initial_length : float
    """

    success: bool
    status: str
    iterations: int
    solve_time: float
    path: np.ndarray
    initial_path: np.ndarray
    min_signed_det: float
    sign: int
    eps: float
    max_step: float
    n_waypoints: int
    objective: str
    objective_value: float
    length: float
    initial_length: float


#: Fraction of the interpolation bound used by the certifiable-step constraint.
RHO = 0.81


#: How far inside its limits (rad) the optimiser keeps a limited joint at the interior waypoints: above IPOPT's
#: constraint tolerance (1e-7), so that its solution is inside the box to kinematics.manipulator.TOL_LIMITS.
LIMIT_INSET = 1e-6


@functools.lru_cache(maxsize=64)
def _problem(family: type, n: int, objective: str, max_iter: int, time_limit: float, limited: tuple = ()):
    """CasADi function (Y0, t0, Xref, qa, qb, prm[, lo, hi]) -> (X, t) for N = n and a model class ``family``.

    ``limited``: the joints (0-2) with limits: then lo, hi (1, 3) are parameters and every interior waypoint keeps
    lo_j <= X_ij <= hi_j on those joints (the ends are fixed: they are inside the box already).

    prm = (det parameters of the model, s, eps, max_step, len_scale, t_ref, C2, x_scale); X = Xref + x_scale Y.
    For a Design the det parameters are (d2, d3, d4, r2) (:meth:`planning.model.DesignModel.casadi_det`),
    for a chain the amplitudes and phases of its terms (:meth:`planning.mdh_model.ChainModel.casadi_det`).
    """
    import casadi as ca  # deferred: CasADi is loaded only when a path is optimised

    opti = ca.Opti()
    Y = opti.variable(n, 3)  # X = Xref + x_scale * Y: O(1) variables whatever the scale of the path
    t = opti.variable()
    Xref = opti.parameter(n, 3)
    qa, qb = opti.parameter(1, 3), opti.parameter(1, 3)
    m = family.n_det_parameters
    prm = opti.parameter(m + 7)
    s, eps, dmax, lscale, tref, C2, xs = (prm[m + i] for i in range(7))
    X = Xref + xs * Y
    opti.subject_to((X[0, :] - qa) / xs == 0)
    opti.subject_to((X[n - 1, :] - qb) / xs == 0)
    f = s * family.casadi_det(prm, X) / eps  # (n, 1)
    dX = X[1:, :] - X[:-1, :]
    step2 = ca.sum2(dX**2)
    opti.subject_to(step2 / dmax**2 <= 1)
    cert = C2 * step2 / (8 * RHO * eps)
    opti.subject_to(cert <= f[:-1])
    opti.subject_to(cert <= f[1:])
    energy = ca.sumsqr(dX) / lscale**2
    if objective == "length":
        opti.subject_to(f[1:-1] >= 1)
        opti.subject_to(t == 0)
        opti.minimize(energy)
    else:
        opti.subject_to(f[1:-1] >= t * tref)
        opti.subject_to(t * tref >= 1)
        opti.minimize(-t + 1e-3 * energy)
    lo, hi = opti.parameter(1, 3), opti.parameter(1, 3)
    for j in limited:
        opti.subject_to((X[1:n - 1, j] - lo[0, j]) / xs >= 0)
        opti.subject_to((hi[0, j] - X[1:n - 1, j]) / xs >= 0)
    opti.solver("ipopt", {"print_time": False, "record_time": True, "expand": True},
                {"print_level": 0, "sb": "yes", "max_iter": max_iter, "tol": 1e-8, "acceptable_tol": 1e-6,
                 "constr_viol_tol": 1e-7, "max_wall_time": time_limit,
                 "mu_strategy": "adaptive", "max_hessian_perturbation": 1e8})
    if not limited:
        return opti.to_function("optimize_path", [Y, t, Xref, qa, qb, prm], [X, t],
                                ["Y0", "t0", "Xref", "qa", "qb", "prm"], ["X", "t"])
    return opti.to_function("optimize_path", [Y, t, Xref, qa, qb, prm, lo, hi], [X, t],
                            ["Y0", "t0", "Xref", "qa", "qb", "prm", "lo", "hi"], ["X", "t"])


def _box(limits: object) -> tuple[tuple, tuple]:
    """(the limited joints, the (lo, hi) parameters (1, 3) each, :data:`LIMIT_INSET` inside) of JointLimits or
    None (no joint, no parameter)."""
    if limits is None:
        return (), ()
    limited = tuple(int(j) for j in np.flatnonzero(np.isfinite(limits.lower)))
    inset = np.minimum(LIMIT_INSET, 0.25 * (limits.upper - limits.lower))
    lo = np.where(np.isfinite(limits.lower), limits.lower + inset, 0.0)
    hi = np.where(np.isfinite(limits.upper), limits.upper - inset, 0.0)
    return limited, (lo[None, :], hi[None, :]) if limited else ()


def _signed_det(model: PlanningModel, s: int, path: np.ndarray) -> np.ndarray:
    return s * model.det(path)


def _allowed_step(model: PlanningModel, s: int, path: np.ndarray, cap: float) -> np.ndarray:
    """h = min(cap, sqrt(8 rho f / C2)) at each point (0 where f <= 0)."""
    f = np.maximum(_signed_det(model, s, path), 0.0)
    return np.minimum(cap, np.sqrt(8 * RHO * f / second_derivative_constant(model.terms)))


def _metric_resample(model: PlanningModel, s: int, dense: np.ndarray, n: int, cap: float) -> np.ndarray:
    """n points of the polyline ``dense`` equally spaced in u = integral ds / h(s)."""
    h = np.maximum(_allowed_step(model, s, dense, cap), 1e-300)
    ds = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    du = ds / np.minimum(h[:-1], h[1:])
    u = np.concatenate([[0.0], np.cumsum(du)])
    if u[-1] == 0.0:
        return resample(dense, n)
    target = np.linspace(0.0, u[-1], n)
    out = np.stack([np.interp(target, u, dense[:, j]) for j in range(3)], axis=1)
    out[0], out[-1] = dense[0], dense[-1]
    return out


def _automatic_n(model: PlanningModel, s: int, dense: np.ndarray, step: float) -> int:
    """1.25 times the steps the certifiable-step metric needs along ``dense``, rounded up to a cached size."""
    h = np.maximum(_allowed_step(model, s, dense, step), 1e-300)
    ds = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    need = int(math.ceil(1.25 * float(np.sum(ds / np.minimum(h[:-1], h[1:]))))) + 1
    return next((b for b in _BUCKETS if b >= need), _BUCKETS[-1])


def _feasible(X: np.ndarray, sd: np.ndarray, steps2: np.ndarray, e: float, step: float, C2: float) -> bool:
    """Every constraint of the problem holds at X (checked in numpy: finite, s det >= eps inside, steps capped,
    certifiable steps)."""
    return bool(np.all(np.isfinite(X)) and float(np.min(sd[1:-1], initial=np.inf)) >= e * (1 - 1e-6)
                and float(np.max(steps2)) <= step**2
                and np.all(C2 * steps2 / 8 < np.minimum(sd[:-1], sd[1:])))


def optimize_path(design: object, path: object, *, n_waypoints: int | None = None, eps: float | None = None,
                  objective: str = "length", max_step: float | None = None, max_iter: int = 300,
                  time_limit: float = 10.0, limits: object = None) -> OptimizationResult:
    """Optimise a nonsingular path with fixed ends (module docstring).

    Parameters
    ----------
    design : Design or chain (MDHChain | DHChain | POEChain; :mod:`planning.model`)
    path : array_like (k, 3), rad, the warm start (e.g. ``SearchResult.path``); path[0], path[-1] are kept
    n_waypoints : N >= 3; default: 1.25 times the steps the certifiable-step metric needs along
        the warm start, rounded up to a cached size, at most the largest (1024: beyond it IPOPT's
        iterations grow costly; with fewer waypoints than the warm start needs, the solver must
        move the path away from det = 0, and the result is checked as always)
    eps : required s det(J) at the interior waypoints (design unit^3); default half the smallest
        s det(J) along the warm start, so the warm start is feasible for it
    objective : 'length' or 'clearance'
    max_step : cap on every step (rad), at most and by default 0.1 (the path convention)
    max_iter : IPOPT iteration cap
    time_limit : s, IPOPT's wall-clock cap (``max_wall_time``); reaching it is a failed solve
        (status ``Maximum_WallTime_Exceeded``)
    limits : JointLimits, optional: the interior waypoints kept inside the box (:data:`LIMIT_INSET` inside it)

    Returns
    -------
    OptimizationResult
    """
    model = as_model(design)
    p0 = as_path(path)
    objective = as_choice("objective", objective, OBJECTIVES)
    eps = as_optional_real("eps", eps, positive=True)
    max_step = as_optional_real("max_step", max_step, positive=True)
    time_limit = as_real("time_limit", time_limit, positive=True)
    if n_waypoints is not None:
        n_waypoints = as_integer("n_waypoints", n_waypoints, minimum=3)
    max_iter = as_integer("max_iter", max_iter, minimum=1)
    s = int(np.sign(model.det(p0[0])))
    start, goal = p0[0], p0[-1]
    step = min(float(max_step) if max_step is not None else MAX_STEP, MAX_STEP)
    dense = densify(p0, step / 8)
    sd_dense = _signed_det(model, s, dense) if s else np.array([-1.0])
    L0 = path_length(p0)

    def fail(status: str, init: np.ndarray, e: float, n: int) -> OptimizationResult:
        log.debug("optimize_path: %s", status)
        return OptimizationResult(False, status, 0, 0.0, init, init, float(np.min(_signed_det(model, s or 1, init))),
                                  s, e, step, n, objective, float("nan"), path_length(init), L0)

    if s == 0 or np.min(sd_dense) <= 0:
        return fail("SIGN_MISMATCH", p0, float(eps or 0.0), len(p0))
    e = float(eps) if eps is not None else 0.5 * float(np.min(sd_dense))
    n = int(n_waypoints) if n_waypoints is not None else _automatic_n(model, s, dense, step)
    init = _metric_resample(model, s, dense, n, step)
    if np.linalg.norm(goal - start) > (n - 1) * step:
        return fail("STEP_BOUND_INFEASIBLE", init, e, n)
    fn = _problem(type(model), n, objective, int(max_iter), float(time_limit), (box := _box(limits))[0])
    lscale = max(L0, 1e-12)
    tref = max(1.0, float(np.min(_signed_det(model, s, init[1:-1]))) / e)
    C2 = second_derivative_constant(model.terms)
    # the step cap is imposed 1e-5 below max_step so that IPOPT's constraint tolerance cannot exceed it
    prm = np.array([*model.det_parameters, s, e, step * (1 - 1e-5), lscale, tref, C2, max(L0 / (n - 1), 1e-12)])
    t_wall = time.perf_counter()
    X, t = fn(np.zeros_like(init), float(objective != "length"), init, start[None, :], goal[None, :], prm, *box[1])
    solve_time = time.perf_counter() - t_wall
    st = fn.stats()
    X = np.asarray(X, dtype=float)
    status = str(st.get("return_status", "unknown"))
    iters = int(st.get("iter_count", 0))
    X[0], X[-1] = start, goal
    sd = _signed_det(model, s, X)
    steps2 = np.sum(np.diff(X, axis=0) ** 2, axis=1)
    feasible = _feasible(X, sd, steps2, e, step, C2)
    success = bool(st.get("success", False)) and feasible
    if not success:
        log.debug("optimize_path: IPOPT %s, feasible=%s", status, feasible)
        return OptimizationResult(False, status if feasible else f"{status} (constraints violated)", iters,
                                  solve_time, init, init, float(np.min(_signed_det(model, s, init))), s, e, step, n,
                                  objective, float("nan"), path_length(init), L0)
    value = float(np.sum(steps2) / lscale**2) if objective == "length" else -float(t) * tref
    return OptimizationResult(True, status, iters, solve_time, X, init, float(np.min(sd)), s, e, step, n, objective,
                              value, path_length(X), L0)
