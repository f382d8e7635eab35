"""Placement of a task path in the base frame, optimised with CasADi/IPOPT and re-certified by the tracker.

A task path p(s), s in [0, 1] (:mod:`planning.task_paths`, in its own frame), is placed in the base
frame as ``R p(s) + o``. For N samples ``p_k = p(s_k)``, ``s_k = k / (N - 1)``, the problem in the
joint samples ``q_k`` (rad), the offset ``o`` (length unit) and, with ``rotation=True``, the rotation
``R(g)`` is::

    FK(q_k) = R(g) p_k + o                          k = 0 .. N-1   (on the placed path)
    s det J(q_k) >= margin D                         k = 0 .. N-1   (one strict sign s, with a margin)
    |q_{k+1} - q_k|^2 <= h^2                         k = 0 .. N-2   (one branch between samples)
    lo <= q_k <= hi                                  (joint limits, when given)

objective ``'det'``: maximise ``t`` with ``s det J(q_k) >= t D`` at every sample (the smallest |det J|
along the branch), plus 1e-3 times the scaled energy below to keep the problem regular;
objective ``'speed'``: minimise the energy ``sum_k |q_{k+1} - q_k|^2``, which is ``(N - 1)`` times the
discrete integral of ``|dq/ds|^2`` over s in [0, 1], so its minimiser is that of the tracker's RMS joint
speed ``sqrt(integral |dq/ds|^2 ds) / length`` (rad per length unit, the anchor's calculate_RMS).

``D = sum_j A_j`` is the bound of |det J| from its polar form (:class:`kinematics.det_form.DetTerms`,
length unit^3), so ``margin`` is relative. ``h`` is the larger of ``max_step`` and twice the largest
step of the warm start. ``R(g)`` is the rotation of the unit quaternion ``(g0, g1 e1 + g2 e2)``
(``|g| = 1`` a constraint), with ``e1, e2`` orthonormal and perpendicular to joint axis 1 (a swing:
about an axis in their plane, by any angle up to pi):
a rotation about axis 1 itself changes nothing, as ``FK(q1 + a, q2, q3)`` is ``FK(q)`` turned by ``a``
about axis 1, so every placement is a swing, an offset and a shift of q1.

The warm starts are seeded: placement 0 is the path as given (R = I, o = 0), the others put the
path's centroid at ``FK(q)`` for q uniform on the torus (and, with ``rotation``, a random swing of
angle below 0.9 pi). On each placement, every IK solution at p_0 followed through the IK solutions of
the next samples (the nearest one, steps below WARM_STEP rad, one det sign: a heuristic seed) is a
warm start of IPOPT. The solutions are then re-certified best first by the NLP's objective: placed
and tracked again (:func:`planning.tracking.track_path`, certified method), a solution counts only
with a certified branch from the IK solution at p(0) nearest to ``q_0`` and of the same det sign (and
within the limits); the first that does is the result. The reported values (``before``, ``after``:
``min_det`` or ``rms_speed``) are the tracker's, never the NLP's.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_bool, as_choice, as_integer, as_real

from .model import PlanningModel, as_model
from .task_paths import PathError, TaskPath, UnreachablePathError
from .tracking import BranchTrack, TrackOptions, TrackResult, track_path

__all__ = ["PlacementOptions", "PlacementResult", "optimize_placement", "PLACEMENT_OBJECTIVES"]

PLACEMENT_OBJECTIVES = ("det", "speed")  # judged by the tracker's metric (and whether larger is better):
_METRIC = {"det": ("min_det", True), "speed": ("rms_speed", False)}
_ENERGY_WEIGHT = 1e-3  # weight of the scaled energy in the 'det' objective
#: Slack (rad) of the joint-limit check of a re-certified branch (IPOPT's constraint tolerance is 1e-9).
TOL_LIMITS = 1e-9
#: Largest joint step (rad) between consecutive samples of a warm start (a seed of the NLP only).
WARM_STEP = 0.5


@dataclass(frozen=True)
class PlacementOptions:
    """Options of :func:`optimize_placement`.

    objective : 'det' (maximise min |det J|) or 'speed' (minimise the RMS joint speed)
    rotation : also optimise a swing of the path (module docstring); else the offset only
    starts : number of seeded placements tried (>= 1; placement 0 is the path as given)
    seed : seed of the random placements
    margin : required s det J / D at every sample (D = sum of the det terms' amplitudes), in (0, 1)
    samples : N, samples of the NLP (>= 3)
    track_samples : samples of every tracking run (warm starts and re-certification)
    max_step : rad, the least bound h on a joint step between samples (module docstring)
    limits : None, or ((lo1, hi1), (lo2, hi2), (lo3, hi3)) rad, box limits on the joints
    max_iter : IPOPT iteration cap per solve; time_limit : s, IPOPT's wall-clock cap per solve
    """

    objective: str = "det"
    rotation: bool = False
    starts: int = 8
    seed: int = 0
    margin: float = 1e-3
    samples: int = 100
    track_samples: int = 1000
    max_step: float = 0.1
    limits: tuple | None = None
    max_iter: int = 150
    time_limit: float = 5.0

    def __post_init__(self):
        as_choice("objective", self.objective, PLACEMENT_OBJECTIVES), as_bool("rotation", self.rotation)
        as_integer("starts", self.starts, minimum=1, maximum=10_000)
        as_integer("seed", self.seed, minimum=0, maximum=2**32 - 1)
        as_integer("samples", self.samples, minimum=3, maximum=100_000)
        as_integer("track_samples", self.track_samples, minimum=2), as_integer("max_iter", self.max_iter, minimum=1)
        if not 0.0 < as_real("margin", self.margin, positive=True) < 1.0:
            raise InvalidInputError(f"margin must be in (0, 1), got {self.margin}")
        as_real("max_step", self.max_step, positive=True), as_real("time_limit", self.time_limit, positive=True)
        if self.limits is not None:
            lim = np.asarray(self.limits, dtype=float)
            if lim.shape != (3, 2) or not np.all(np.isfinite(lim)) or np.any(lim[:, 0] >= lim[:, 1]):
                raise InvalidInputError(f"limits must be three finite (lo, hi) pairs with lo < hi, got {self.limits}")


@dataclass(frozen=True)
class PlacementResult:
    """Outcome of :func:`optimize_placement`.

    offset : ndarray (3,), o (length unit); rotation : ndarray (3, 3), R; the placed path is R p(s) + o
    before : the objective's metric (tracker's min_det or rms_speed) of the best feasible branch of the
        path as given, or None (no feasible branch, or a point out of reach)
    after : the same metric of the optimised, re-certified branch, or None when ``success`` is False
    track : TrackResult of the placed path (certified tracker); ``branch`` indexes its ``starts``
        (the optimised branch), None when no solve was certified
    success : a certified branch came out of IPOPT; solve_time : s, wall clock of the whole call
    objective : str; solves : IPOPT runs; ipopt_time : s, their total; status : IPOPT status of the result
    start : index of the seeded placement the result came from (None without success)
    """

    offset: np.ndarray
    rotation: np.ndarray
    before: float | None
    after: float | None
    track: TrackResult
    success: bool
    solve_time: float
    objective: str
    branch: int | None = None
    start: int | None = None
    solves: int = 0
    ipopt_time: float = 0.0
    status: str = ""
    history: tuple = field(default=(), repr=False)

    def to_json(self) -> dict:
        """The CLI's "placement" object: every field but ``track`` and ``history``."""
        return {"objective": self.objective, "offset": [float(x) for x in self.offset],
                "rotation": [[float(x) for x in row] for row in self.rotation], "before": self.before,
                "after": self.after, "success": self.success, "branch": self.branch, "start": self.start,
                "solves": self.solves, "solve_time": self.solve_time, "ipopt_time": self.ipopt_time,
                "status": self.status}


def swing_rotation(g: object, e1: object, e2: object, lib=np) -> object:
    """R of the quaternion (g0, g1 e1 + g2 e2) / |g| (numpy, or casadi with lib=casadi): a swing about an
    axis in the plane of e1, e2 by the angle 2 atan2(|(g1, g2)|, g0); g (3,) nonzero."""
    w = g[0]
    v = [g[1] * e1[i] + g[2] * e2[i] for i in range(3)]
    n2 = w**2 + v[0] ** 2 + v[1] ** 2 + v[2] ** 2
    vv = v[0] ** 2 + v[1] ** 2 + v[2] ** 2
    K = [[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]]
    rows = [[((w**2 - vv) * (1.0 if i == j else 0.0) + 2 * v[i] * v[j] + 2 * w * K[i][j]) / n2 for j in range(3)]
            for i in range(3)]
    if lib is np:
        return np.array(rows, dtype=float)
    return lib.vertcat(*[lib.horzcat(*r) for r in rows])


def swing_axes(model: PlanningModel) -> tuple[np.ndarray, np.ndarray]:
    """Two orthonormal vectors perpendicular to joint axis 1 (its direction in the base frame)."""
    a = model.axis_1
    e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(a, e1)


def _casadi_fk_det(model: PlanningModel):
    """casadi Function q (3,) -> [FK(q) (3); det J(q)], the model's numbers built in."""
    import casadi as ca  # deferred: casadi is imported only when a placement is optimised

    q = ca.SX.sym("q", 3)
    det = model.casadi_det(ca.DM(model.det_parameters), q.T)
    return ca.Function("fk_det", [q], [ca.vertcat(model.casadi_forward(q), det)])


@functools.lru_cache(maxsize=32)
def _problem(model: PlanningModel, n: int, objective: str, rotation: bool, limited: bool, max_iter: int,
             time_limit: float):
    """casadi Function (Y0, o0, g0, Qref, P, prm, lim) -> (Q, o, g, t) of the module's NLP.

    prm = (s, margin, D, h, length scale, E0, e1 (3), e2 (3)); lim = (lo (3), hi (3)); Q = Qref + Y.
    """
    import casadi as ca  # deferred: casadi is imported only when a placement is optimised

    opti = ca.Opti()
    Y, o, t = opti.variable(n, 3), opti.variable(3), opti.variable()
    g = opti.variable(3) if rotation else opti.parameter(3)  # the swing's quaternion (module docstring)
    Qref, P, prm, lim = opti.parameter(n, 3), opti.parameter(n, 3), opti.parameter(12), opti.parameter(6)
    s, margin, D, h, lscale, E0 = (prm[i] for i in range(6))
    Q = Qref + Y
    F = _casadi_fk_det(model).map(n)(Q.T)  # 4 x n
    R = swing_rotation(g, prm[6:9], prm[9:12], lib=ca)
    if rotation:
        opti.subject_to(ca.sumsqr(g) == 1)
    target = R @ P.T + ca.repmat(o, 1, n)
    opti.subject_to(ca.vec(F[0:3, :] - target) / lscale == 0)
    f = s * F[3, :].T / D
    dQ = Q[1:, :] - Q[:-1, :]
    opti.subject_to(ca.sum2(dQ**2) / h**2 <= 1)
    energy = ca.sumsqr(dQ) / E0
    if objective == "speed":
        opti.subject_to(f >= margin)
        opti.subject_to(t == 0)
        opti.minimize(energy)
    else:
        opti.subject_to(f >= t)
        opti.subject_to(t >= margin)
        opti.minimize(-t / margin + _ENERGY_WEIGHT * energy)
    if limited:
        opti.subject_to(opti.bounded(ca.repmat(lim[0:3].T, n, 1), Q, ca.repmat(lim[3:6].T, n, 1)))
    opti.solver("ipopt", {"print_time": False, "record_time": True, "expand": True},
                {"print_level": 0, "sb": "yes", "max_iter": max_iter, "tol": 1e-8, "acceptable_tol": 1e-6,
                 "constr_viol_tol": 1e-9, "max_wall_time": time_limit, "mu_strategy": "adaptive",
                 "max_hessian_perturbation": 1e8})
    return opti.to_function("place", [Y, o, g, t, Qref, P, prm, lim], [Q, o, g, t],
                            ["Y0", "o0", "g0", "t0", "Qref", "P", "prm", "lim"], ["Q", "o", "g", "t"])


def _value(branch: BranchTrack, objective: str) -> float | None:
    """The tracker's metric of a feasible, certified branch (None otherwise)."""
    v = getattr(branch, _METRIC[objective][0]) if branch.feasible and branch.certified else None
    return None if v is None else float(v)


def _best_value(track: TrackResult, objective: str) -> float | None:
    """The best metric over the certified branches of ``track`` (None if there is none)."""
    values = [v for v in (_value(b, objective) for b in track.starts) if v is not None]
    return None if not values else (max(values) if _METRIC[objective][1] else min(values))


def _track(model: PlanningModel, path: TaskPath, R: np.ndarray, o: np.ndarray, options: PlacementOptions):
    """TrackResult of R p + o (certified tracker), or None when a point of it is out of reach."""
    placed = path.transformed(R, o)
    metric = _METRIC[options.objective][0]
    try:
        return track_path(model, placed, TrackOptions(samples=options.track_samples, method="certified",
                                                      metric=metric))
    except UnreachablePathError:
        return None


def _placements(model: PlanningModel, centroid: np.ndarray, options: PlacementOptions, e1, e2):
    """The seeded placements (g (3,), R, o): the path as given, then random ones (module docstring)."""
    rng = np.random.default_rng(options.seed)
    yield np.array([1.0, 0.0, 0.0]), np.eye(3), np.zeros(3)
    for _ in range(options.starts - 1):
        q = rng.uniform(-np.pi, np.pi, 3)
        g = np.array([1.0, 0.0, 0.0])
        if options.rotation:
            angle, phi = rng.uniform(0.0, 0.9 * np.pi), rng.uniform(0.0, 2 * np.pi)
            g = np.array([math.cos(angle / 2), math.sin(angle / 2) * math.cos(phi), math.sin(angle / 2) * math.sin(phi)])
        R = swing_rotation(g, e1, e2)
        yield g, R, model.forward(q) - R @ centroid


def _warm_starts(model: PlanningModel, targets: np.ndarray) -> list[tuple[np.ndarray, int]]:
    """Joint samples (n, 3) through the IK solutions of ``targets`` (n, 3), one per solution at the first:
    each step to the nearest solution of the next sample (angles on the circle), kept only when every
    step is below WARM_STEP rad and det J keeps one sign. A heuristic seed of the NLP, never an answer."""
    sol = model.inverse(targets)
    count = np.asarray(sol.count, dtype=int)
    if np.any(count == 0):
        return []
    out = []
    for i in range(count[0]):
        q = [sol.q[0, i]]
        for k in range(1, len(targets)):
            step = np.angle(np.exp(1j * (sol.q[k, :count[k]] - q[-1])))
            best = int(np.argmin(np.linalg.norm(step, axis=1)))
            if np.linalg.norm(step[best]) > WARM_STEP:
                break
            q.append(q[-1] + step[best])
        if len(q) == len(targets):
            Q = np.array(q)
            det = model.det(Q)
            if np.all(det > 0) or np.all(det < 0):
                out.append((Q, int(np.sign(det[0]))))
    return out


def _matching_branch(track: TrackResult, q0: np.ndarray, sign: int) -> int | None:
    """Index of the start solution nearest to q0 (angles on the circle) with det sign ``sign``."""
    best, dist = None, math.inf
    for i, b in enumerate(track.starts):
        if b.det.size and int(np.sign(b.det[0])) != sign:
            continue
        d = float(np.linalg.norm(np.angle(np.exp(1j * (np.asarray(b.q0) - q0)))))
        if d < dist:
            best, dist = i, d
    return best


def _within_limits(branch: BranchTrack, q0: np.ndarray, limits: np.ndarray | None) -> bool:
    """The branch (shifted by the multiples of 2 pi that bring its start to q0) stays within the limits."""
    if limits is None:
        return True
    q = branch.q + 2 * np.pi * np.round((q0 - branch.q[0]) / (2 * np.pi))
    return bool(np.all(q >= limits[:, 0] - TOL_LIMITS) and np.all(q <= limits[:, 1] + TOL_LIMITS))


def _solve(fn, model: PlanningModel, Q0: np.ndarray, P: np.ndarray, g0, o0, sign: int, options: PlacementOptions,
           axes: tuple, limits: np.ndarray | None):
    """One IPOPT run from the warm start Q0: (success, Q, o, g, status, seconds)."""
    D = float(np.sum(model.terms.amplitude))
    steps2 = np.sum(np.diff(Q0, axis=0) ** 2, axis=1)
    h = max(options.max_step, 2.0 * math.sqrt(float(np.max(steps2))))
    E0 = max(float(np.sum(steps2)), 1e-12)
    t0 = max(float(np.min(sign * model.det(Q0))) / D, options.margin)
    prm = np.array([sign, options.margin, D, h, model.length_sum, E0, *axes[0], *axes[1]], dtype=float)
    lim = np.zeros(6) if limits is None else np.concatenate([limits[:, 0], limits[:, 1]])
    t_wall = time.perf_counter()
    Q, o, g, _t = fn(np.zeros_like(Q0), o0, g0, t0, Q0, P, prm, lim)
    seconds = time.perf_counter() - t_wall
    st = fn.stats()
    Q, o, g = np.asarray(Q, dtype=float), np.asarray(o, dtype=float).ravel(), np.asarray(g, dtype=float).ravel()
    ok = bool(st.get("success", False)) and bool(np.all(np.isfinite(Q)) and np.all(np.isfinite(o)))
    return ok, Q, o, g, str(st.get("return_status", "unknown")), seconds


def optimize_placement(manipulator: object, path: TaskPath,
                       options: PlacementOptions = PlacementOptions()) -> PlacementResult:
    """Optimise the placement R p(s) + o of a task path (module docstring) and re-certify it.

    Parameters
    ----------
    manipulator : Design or chain (whatever :func:`planning.model.as_model` accepts)
    path : TaskPath, in its own frame (length unit of the manipulator)
    options : PlacementOptions

    Returns
    -------
    PlacementResult; ``success`` False (offset 0, R = I, ``after`` None, ``track`` that of the path as
    given, or None when a point of it is out of reach) when no seeded start gave a certified branch.
    """
    t_start = time.perf_counter()
    model = as_model(manipulator)
    if not isinstance(path, TaskPath):
        raise PathError(f"path must be a planning.task_paths.TaskPath, got {type(path).__name__}")
    if not isinstance(options, PlacementOptions):
        raise InvalidInputError(f"options must be a PlacementOptions, got {type(options).__name__}")
    limits = None if options.limits is None else np.asarray(options.limits, dtype=float)
    axes = swing_axes(model)
    n, objective = options.samples, options.objective
    s_grid = np.linspace(0.0, 1.0, n)
    P = path.point(s_grid)
    fn = _problem(model, n, objective, bool(options.rotation), limits is not None, options.max_iter,
                  float(options.time_limit))
    before, given, history, ipopt_time, solved = None, None, [], 0.0, []
    for j, (g0, R0, o0) in enumerate(_placements(model, P.mean(axis=0), options, *axes)):
        if j == 0:
            given = _track(model, path, R0, o0, options)
            before = None if given is None else _best_value(given, objective)
        for Q0, sign in _warm_starts(model, P @ R0.T + o0):
            ok, Q, o, g, status, seconds = _solve(fn, model, Q0, P, g0, o0, sign, options, axes, limits)
            ipopt_time += seconds
            score = None
            if ok:  # the NLP's own objective, larger is better: min s det J, or minus the energy
                score = float(np.min(sign * model.det(Q)) if objective == "det" else -np.sum(np.diff(Q, axis=0) ** 2))
                solved.append((-score, len(history), Q, o, g, sign, status, j))
            history.append({"start": j, "status": status, "score": score, "seconds": seconds, "certified": None})
    for _, h, Q, o, g, sign, status, j in sorted(solved, key=lambda c: c[:2]):  # best first, then in order
        R = swing_rotation(g, *axes)
        placed = _track(model, path, R, o, options)
        i = None if placed is None else _matching_branch(placed, Q[0], sign)
        value = None
        if i is not None and _within_limits(placed.starts[i], Q[0], limits):
            value = _value(placed.starts[i], objective)
        history[h]["certified"] = value is not None
        if value is not None:
            return PlacementResult(o, R, before, value, placed, True, time.perf_counter() - t_start, objective,
                                   branch=i, start=j, solves=len(history), ipopt_time=ipopt_time, status=status,
                                   history=tuple(history))
    return PlacementResult(np.zeros(3), np.eye(3), before, None, given, False, time.perf_counter() - t_start,
                           objective, solves=len(history), ipopt_time=ipopt_time, history=tuple(history))
