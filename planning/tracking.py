"""Task-space path tracking: which IK solutions at p(0) can follow p(s), where the others fail, where each ends.

For a non-redundant arm the answer is exact: from a start solution q0 at p(0), a continuous joint path
q(s) with FK(q(s)) = p(s) and det J(q(s)) != 0 is unique while it exists (implicit function theorem).
:func:`track_path` computes it for every start and, with ``method="certified"`` (default), proves it:

* a branch that reaches s = 1 is returned as nodes (s_i, q_i) whose straight joint segments are each
  certified (:mod:`planning.track_certify`): |FK(q(s)) - p(s)| <= tol * reach on the whole segment, det J
  of one strict sign on it (the bound of :mod:`planning.certify`), and the Newton-Kantorovich condition
  that makes the exact branch unique and within ``2 beta eta`` of the segment; its end IK solution
  (``end_index`` into the solutions at p(1)) is therefore the exact branch's end, and on a closed path
  ``posture_changed`` says whether it differs from the start solution (a posture change along the path);
* a branch that cannot be continued stops at s* (``s_fail``, with ``p_fail`` and ``q_fail``) where it
  meets the singular set: the fold (det J = 0, FK(q*) = p(s*)) located by Newton on (q, s) from the last
  certified configuration (:mod:`planning.track_fold`), where it merges with another branch
  (``merges_with``: the start whose branch stops at the same place) or reaches the workspace boundary;
  where no fold is found the continuation goes on with smaller steps down to ``h_min`` (then s* is the
  last certified s: "the continuation stalls"). The part up to the last certified node is certified;
  that no continuation exists beyond is a numerical finding, not a proof, so such a branch has
  ``certified = False``.

With joint limits (``TrackOptions.limits``, else the manipulator's own ``limits`` where it is a
:class:`kinematics.manipulator.Manipulator`) the starts and ends are the IK solutions inside the box (the others
cut and counted: ``TrackResult.cut``), every branch is followed from its start's representative in the box, its
certified joint path is proven inside the box (every node inside; straight segments, convex box), and a branch
that leaves the box stops at its exit s* (``stop = "joint_limit"``, ``limit`` = (joint, bound, value)), located on
the exact branch (:mod:`planning.track_limits`). ``stop`` is ``"singular"`` (a fold), ``"stalled"`` or
``"joint_limit"``, None for a branch that follows the whole path. Without limits nothing changes.

``method="graph"`` is the published baseline (:mod:`planning.track_graph`). Metrics (``metric``):
``rms_speed`` (RMS joint speed, rad per length unit, traversing the path at unit task speed, as the
anchor's ``calculate_RMS``: sqrt(sum |dq|^2 / ds) / length), ``min_det`` (min |det J| at the nodes) and
``joint_travel`` (sum |dq|, rad); ``best`` is the feasible (certified) branch with the best metric.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.errors import InvalidInputError
from kinematics.manipulator import ChainManipulator, OrthogonalManipulator, limits_pairs
from kinematics.validation import as_bool, as_choice, as_integer, as_real

from .model import as_model
from .task_paths import PathError, TaskPath, UnreachablePathError
from .track_follow import follow_branches
from .track_grid import build_grid, coarse_samples
from .track_graph import graph_branches
from .limits import as_limits
from .track_limits import limit_branch, start_shift

__all__ = ["TrackOptions", "BranchTrack", "TrackResult", "track_path", "TOL_TRACK", "H_MIN"]

#: Default tracking tolerance, relative to the manipulator's reach: |FK(q(s)) - p(s)| <= TOL_TRACK * reach.
TOL_TRACK = 1e-5
#: The continuation gives up when its step in s falls below H_MIN (after fold checks at 1e-4, 1e-5, ...).
H_MIN = 1e-9
#: Two joint configurations are one IK solution when they differ by < SAME_SOLUTION rad (mod 2 pi).
SAME_SOLUTION = 1e-6
#: Two failing branches merge when they stop within MERGE_S in s and MERGE_Q rad of each other.
MERGE_S, MERGE_Q = 1e-5, 0.05
METRICS = ("rms_speed", "min_det", "joint_travel")


@dataclass(frozen=True)
class TrackOptions:
    """samples : output samples (>= 2; the path's breaks are added; the certified method solves the IK at
    planning.track_grid.COARSE of them and puts every one on its certified segments); method : 'certified' | 'graph';
    tol : tracking tolerance relative to the reach; graph_threshold : the anchor's edge threshold on the
    squared joint distance (rad^2; 1.0 as in its CRX example); graph_reach : how many samples ahead an
    edge may go (1, the anchor's default); graph_det_sign : the anchor's optional det(J)-sign filter;
    metric : 'rms_speed' | 'min_det' | 'joint_travel'; h_min : smallest continuation step in s;
    limits : joint limits (JointLimits or [[lo, hi] or None] x 3, rad), None: the manipulator's own (if any)."""

    samples: int = 1000
    method: str = "certified"
    tol: float = TOL_TRACK
    graph_threshold: float = 1.0
    graph_reach: int = 1
    graph_det_sign: bool = False
    metric: str = "rms_speed"
    h_min: float = H_MIN
    limits: object = None

    def validated(self) -> "TrackOptions":
        as_integer("samples", self.samples, minimum=2)
        as_choice("method", self.method, ("certified", "graph"))
        as_choice("metric", self.metric, METRICS)
        for name in ("tol", "graph_threshold", "h_min"):
            as_real(name, getattr(self, name), positive=True)
        as_integer("graph_reach", self.graph_reach, minimum=1)
        as_bool("graph_det_sign", self.graph_det_sign)
        if self.tol >= 1e-2:
            raise InvalidInputError(f"tol must be < 1e-2 (relative to the reach), got {self.tol}")
        as_limits(self.limits)
        return self


@dataclass(frozen=True)
class BranchTrack:
    """One start's branch (module docstring). Lengths in the manipulator's unit, det in unit^3, angles rad.

    s (m,), q (m, 3) continuous angles, det (m,): the nodes. min_det: min |det J| at the nodes;
    min_det_bound: the certified lower bound of |det J| along the certified part (0 if none).
    reason: one line. stop: None (follows the path), 'singular', 'stalled' or 'joint_limit'; limit: where it
    stops at a joint limit, (joint 0-based, 'lower' | 'upper', the bound in rad), else None."""

    q0: np.ndarray
    feasible: bool
    certified: bool
    end_q: np.ndarray | None
    end_index: int | None
    posture_changed: bool | None
    s_fail: float | None
    p_fail: np.ndarray | None
    q_fail: np.ndarray | None
    merges_with: int | None
    min_det: float
    min_det_bound: float
    joint_length: float | None
    rms_speed: float | None
    s: np.ndarray
    q: np.ndarray
    det: np.ndarray
    reason: str = ""
    stop: str | None = None
    limit: tuple | None = None

    def metric(self, name: str) -> float:
        """The value to minimise for ``name`` (min_det is maximised: its negative)."""
        if name == "min_det":
            return -self.min_det
        return self.rms_speed if name == "rms_speed" else self.joint_length

    def to_json(self) -> dict:
        f = (lambda a: None if a is None else [float(v) for v in a])
        return {"q": f(self.q0), "feasible": self.feasible, "certified": self.certified, "end_q": f(self.end_q),
                "end_index": self.end_index, "posture_changed": self.posture_changed, "s_fail": self.s_fail,
                "min_det": self.min_det, "rms_speed": self.rms_speed, "stop": self.stop,
                "p_fail": f(self.p_fail), "q_fail": f(self.q_fail),
                "limit": None if self.limit is None else {"joint": self.limit[0] + 1, "bound": self.limit[1],
                                                          "value": float(self.limit[2])}}


@dataclass(frozen=True)
class TrackResult:
    """path, method, starts (one BranchTrack per IK solution at p(0)), ends (k, 3): the IK solutions at
    p(1) (end_index indexes them), best: index of the best feasible start by options.metric, or None;
    limits: the JointLimits honoured (None: none), cut: (starts, ends) IK solutions outside them (None: none)."""

    path: TaskPath
    method: str
    starts: tuple
    ends: np.ndarray
    best: int | None
    options: TrackOptions
    limits: object = None
    cut: tuple | None = None

    def to_json(self) -> dict:
        return {"path": self.path.describe(), "starts": [b.to_json() for b in self.starts],
                "ends": [[float(v) for v in e] for e in self.ends], "best": self.best, "placement": None,
                "limits": limits_pairs(self.limits),
                "cut": None if self.cut is None else {"starts": self.cut[0], "ends": self.cut[1]}}


def _grid_s(path: TaskPath, samples: int) -> np.ndarray:
    s = np.union1d(np.linspace(0.0, 1.0, samples), np.asarray(path.breaks, dtype=float))
    return s[(s >= 0.0) & (s <= 1.0)]


class _Scaled:
    """The path in the normalised model's unit (points / unit)."""

    def __init__(self, path: TaskPath, unit: float):
        self.path, self.unit = path, unit

    def point(self, s):
        return self.path.point(s) / self.unit

    def tangent(self, s):
        return self.path.tangent(s) / self.unit

    def accel_bound(self, s0, s1):
        return self.path.accel_bound(s0, s1) / self.unit


def _end_points(model, path: _Scaled, grid_s: np.ndarray, sol=None):
    """UnreachablePathError / PathError for p(0), p(1); sol: the IK of path.point(grid_s) when solved."""
    sol = model.inverse(path.point(grid_s[[0, -1]])) if sol is None else sol
    sol = type("_Ends", (), {"count": np.asarray(sol.count)[[0, -1]], "continuum": np.asarray(sol.continuum)[[0, -1]]})
    for i, where in ((0, "start"), (1, "end")):
        if int(sol.count[i]) == 0:
            raise UnreachablePathError(f"the path's {where} point {(path.point(grid_s[[0, -1]][i:i + 1])[0] * path.unit).tolist()}"
                                       " is not reachable")
        if bool(sol.continuum[i]):
            raise PathError(f"the path's {where} point lies on a joint axis (a continuum of IK solutions)")


def track_path(manipulator: object, path: TaskPath, options: TrackOptions = TrackOptions()) -> TrackResult:
    """Follow ``path`` from every IK solution at p(0) (module docstring).

    Parameters
    ----------
    manipulator : kinematics.Design or a chain (anything :func:`planning.model.as_model` accepts)
    path : TaskPath (:mod:`planning.task_paths`), in the manipulator's length unit
    options : TrackOptions

    Returns
    -------
    TrackResult. Raises UnreachablePathError if p(0) or p(1) has no IK solution, PathError if either lies
    on a joint axis, InvalidInputError for bad options; a path that leaves the workspace mid-way gives
    every branch infeasible with its s_fail (an explicit verdict).
    """
    if not isinstance(path, TaskPath):
        raise PathError(f"path must be a TaskPath (planning.task_paths), got {type(path).__name__}")
    if not isinstance(options, TrackOptions):
        raise InvalidInputError(f"options must be TrackOptions, got {type(options).__name__}")
    options = options.validated()
    limits = as_limits(options.limits if options.limits is not None else getattr(manipulator, "limits", None))
    if isinstance(manipulator, OrthogonalManipulator):
        manipulator = manipulator.design
    elif isinstance(manipulator, ChainManipulator):
        manipulator = manipulator.chain
    model, unit = as_model(manipulator).normalized()
    scaled = _Scaled(path, unit)
    s = _grid_s(path, int(options.samples))
    if options.method == "graph":
        _end_points(model, scaled, s)
        if limits is not None:
            raise InvalidInputError("the graph baseline does not take joint limits: use method='certified'")
        starts, ends = graph_branches(model, scaled, s, options)
        return _result(path, "graph", starts, ends, unit, options)
    tol = options.tol * model.reach
    coarse = coarse_samples(s, path.breaks)
    ik = model.inverse(scaled.point(coarse))
    _end_points(model, scaled, coarse, ik)
    grid = build_grid(model, scaled, s, tol, ik=ik)
    Q0, ends = grid.Q[0, : int(grid.count[0])], grid.Q[-1, : int(grid.count[-1])]
    if limits is None:
        nodes = follow_branches(model, grid, scaled, tol, options.h_min)
        starts = [_branch(model, scaled, n, Q0[i], ends, path.closed, Q0, s) for i, n in enumerate(nodes)]
        return _result(path, "certified", _merges(starts), ends, unit, options)
    shift, inside = start_shift(Q0, limits)
    end_shift, end_inside = start_shift(ends, limits)
    kept = np.flatnonzero(inside)
    nodes = follow_branches(model, grid, scaled, tol, options.h_min, slots=kept)
    box_ends = (ends + end_shift)[end_inside]
    starts = [limit_branch(model, scaled, _branch(model, scaled, n, Q0[x], ends, path.closed, Q0, s), shift[x], limits,
                           box_ends) for x, n in zip(kept, nodes)]
    cut = (int(Q0.shape[0] - kept.size), int(ends.shape[0] - box_ends.shape[0]))
    return _result(path, "certified", _merges(starts), box_ends, unit, options, limits, cut)


def _nearest(q: np.ndarray, sols: np.ndarray) -> tuple[int, float]:
    d = np.linalg.norm(wrap_angle(sols - q), axis=-1)
    i = int(np.argmin(d))
    return i, float(d[i])


def _at_samples(s: np.ndarray, q: np.ndarray, samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nodes (s, q) with every requested sample strictly inside (s[0], s[-1]) that is not a node added, on
    the straight segment between its two nodes (the certified joint path is unchanged: the output resolution)."""
    x = samples[(samples > s[0]) & (samples < s[-1])]
    i = np.searchsorted(s, x)
    x, i = x[s[i] != x], i[s[i] != x]
    t = ((x - s[i - 1]) / (s[i] - s[i - 1]))[:, None]
    return np.insert(s, i, x), np.insert(q, i, q[i - 1] + t * (q[i] - q[i - 1]), axis=0)


def _branch(model, path: _Scaled, nodes, q0, ends, closed: bool, starts, samples) -> dict:
    """The fields of a BranchTrack (normalised units) from the followed nodes, at least at the samples."""
    s, q = _at_samples(np.concatenate(nodes.s), np.unwrap(np.concatenate(nodes.q), axis=0), samples)
    det = model.det(q)
    out = dict(q0=q0, s=s, q=q, det=det, min_det=float(np.min(np.abs(det))), merges_with=None, stop=None,
               min_det_bound=float(nodes.det_lower) if np.isfinite(nodes.det_lower) else 0.0,
               end_q=None, end_index=None, posture_changed=None, s_fail=None, p_fail=None, q_fail=None,
               joint_length=None, rms_speed=None)
    if nodes.done:
        idx, dist = _nearest(q[-1], ends) if nodes.end_slot is None else (nodes.end_slot, 0.0)
        dq, ds = np.diff(q, axis=0), np.diff(s)
        out.update(feasible=True, certified=dist < SAME_SOLUTION, end_q=ends[idx], end_index=idx,
                   joint_length=float(np.sum(np.linalg.norm(dq, axis=1))),
                   rms_speed=float(np.sqrt(np.sum(np.sum(dq * dq, axis=1) / ds))) / path.path.length,
                   reason="certified to s = 1" if dist < SAME_SOLUTION else "reached s = 1 off the listed IK solutions")
        if closed:
            j, _ = _nearest(ends[idx], starts)
            out["posture_changed"] = bool(j != _nearest(q0, starts)[0])
    elif nodes.fold is not None:
        s1, q1 = nodes.fold
        out.update(feasible=False, certified=False, s_fail=s1, q_fail=q[-1] + wrap_angle(q1 - q[-1]),
                   p_fail=path.point(np.array([s1]))[0], stop="singular",
                   reason=f"the branch meets the singular set (det J = 0) at s = {s1:.9g}; certified up to "
                          f"s = {s[-1]:.9g}")
    else:
        out.update(feasible=False, certified=False, s_fail=float(s[-1]), q_fail=q[-1],
                   p_fail=path.point(s[-1:])[0], stop="stalled",
                   reason=f"the continuation stalls at s = {s[-1]:.9g} (|det J| = {abs(det[-1]):.3g})")
    return out


def _merges(starts: list[dict]) -> list[dict]:
    """merges_with: another failing start stopping within MERGE_S in s and MERGE_Q rad (opposite det sign)."""
    for i, a in enumerate(starts):
        if a["feasible"] or a.get("stop") == "joint_limit":
            continue
        best, dist = None, MERGE_Q
        for j, b in enumerate(starts):
            if j == i or b["feasible"] or b.get("stop") == "joint_limit" or abs(a["s_fail"] - b["s_fail"]) > MERGE_S:
                continue
            if np.sign(a["det"][0]) == np.sign(b["det"][0]):
                continue
            d = float(np.linalg.norm(wrap_angle(a["q_fail"] - b["q_fail"])))
            if d < dist:
                best, dist = j, d
        a["merges_with"] = best
    return starts


def _result(path, method, starts, ends, unit, options, limits=None, cut=None) -> TrackResult:
    u3 = unit**3
    out = []
    for b in starts:
        b = dict(b)
        b["det"] = b["det"] * u3
        b["min_det"], b["min_det_bound"] = b["min_det"] * u3, b["min_det_bound"] * u3
        if b["p_fail"] is not None:
            b["p_fail"] = b["p_fail"] * unit
        out.append(BranchTrack(**b))
    ok = [i for i, b in enumerate(out) if b.feasible and (b.certified or method == "graph")]
    best = min(ok, key=lambda i: out[i].metric(options.metric)) if ok else None
    return TrackResult(path=path, method=method, starts=tuple(out), ends=np.array(ends, dtype=float).reshape(-1, 3),
                       best=best, options=options, limits=limits, cut=cut)
