"""Joint limits on a tracked branch: the starts and ends inside the box, and s* where a branch leaves it.

A limit box ``lo_j <= q_j <= hi_j`` (rad, :class:`kinematics.manipulator.JointLimits`; a free joint has
+-inf) restricts the tracker (:func:`planning.tracking.track_path`, ``TrackOptions.limits``) to the joint
values the robot can take:

* the starts are the IK solutions at p(0) with a representative inside the box
  (:func:`kinematics.manipulator.into_limits`: the smallest one), the ends those at p(1); the others are cut
  and counted;
* a branch is followed from its start's representative in continuous angles (the values the joints take).
  Its certified joint path is the polyline of its nodes, and the box is convex, so the polyline is inside
  the box iff every node is (:mod:`planning.limits`: a proof about the straight segments, not a sample),
  each limited joint within :data:`kinematics.manipulator.TOL_LIMITS`. The exact branch lies within the
  Kantorovich radius ``2 beta eta`` of that polyline (:mod:`planning.track_certify`);
* the first node outside the box (or the fold point beyond the last node, :mod:`planning.track_fold`)
  brackets where the branch leaves it. The exit (q*, s*) -- the point of the exact branch where joint j
  reaches its bound b -- is the root of the four equations

      G(q, s) = (FK(q) - p(s), q_j - b) = 0,     DG = [[J(q), -p'(s)], [e_j^T, 0]],

  regular where the branch crosses the bound transversally (DG is invertible iff J is and
  (J^-1 p')_j = dq_j/ds != 0). Newton starts from the straight segment's crossing; the root is accepted
  when |FK(q*) - p(s*)| <= EXIT_TOL * reach, |q*_j - b| <= EXIT_TOL rad, s* within the bracket (widened by
  EXIT_WINDOW) and q* within EXIT_RADIUS rad of the straight segment at s*. So s* is exact to about
  EXIT_TOL / |dq_j/ds| in s. Where Newton does not converge, s* is the straight segment's own crossing
  (``exact = False``), within the segment's Kantorovich radius of the exact branch's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.manipulator import JointLimits, into_limits

from .limits import inside_box, segment_crossings

__all__ = ["LimitExit", "start_shift", "first_exit", "EXIT_TOL"]

#: The exit is accepted when |FK(q*) - p(s*)| <= EXIT_TOL * reach and |q*_j - bound| <= EXIT_TOL rad.
EXIT_TOL = 1e-11
#: ... s* within EXIT_WINDOW (in s) of the bracket of the two nodes that straddle the bound ...
EXIT_WINDOW = 1e-6
#: ... and q* within EXIT_RADIUS rad of the straight segment's point at s*.
EXIT_RADIUS = 1e-3
_STEPS = 20


@dataclass(frozen=True)
class LimitExit:
    """Where a branch leaves the box: s*, q* (rad, continuous), the joint (0-based) and its bound ('lower' or
    'upper', value rad), ``node``: the index of the last node inside the box, ``exact``: Newton's root
    (module docstring) or the straight segment's crossing."""

    s: float
    q: np.ndarray
    joint: int
    bound: str
    value: float
    node: int
    exact: bool


def start_shift(q: np.ndarray, limits: JointLimits) -> tuple[np.ndarray, np.ndarray]:
    """(the multiples of 2 pi (m, 3) that map q (m, 3) to its representative in the box, inside (m,))."""
    mapped, inside = into_limits(q, limits)
    return np.where(inside[:, None], mapped - q, 0.0), inside


def _newton_exit(model, path, s0: float, q0: np.ndarray, j: int, b: float) -> tuple[float, np.ndarray, bool]:
    """Newton on G(q, s) = (FK(q) - p(s), q_j - b) from (q0, s0) (module docstring); (s, q, converged)."""
    q, s = q0.astype(float).copy(), float(s0)
    tol_p = EXIT_TOL * model.reach
    for _ in range(_STEPS):
        sc = np.array([min(max(s, 0.0), 1.0)])
        r = model.forward(q[None])[0] - path.point(sc)[0]
        if np.linalg.norm(r) <= tol_p and abs(q[j] - b) <= EXIT_TOL:
            return s, q, True
        M = np.zeros((4, 4))
        M[:3, :3] = model.jacobian(q[None])[0]
        M[:3, 3] = -path.tangent(sc)[0]
        M[3, j] = 1.0
        with np.errstate(all="ignore"):
            try:
                step = np.linalg.solve(M, np.append(r, q[j] - b))
            except np.linalg.LinAlgError:
                return s, q, False
        if not np.all(np.isfinite(step)):
            return s, q, False
        step = np.clip(step, -0.2, 0.2)
        q, s = q - step[:3], s - step[3]
    return s, q, False


def first_exit(model, path, s: np.ndarray, q: np.ndarray, limits: JointLimits) -> LimitExit | None:
    """Where the branch with nodes s (m,), q (m, 3) (continuous angles, q[0] inside the box) leaves the box
    (module docstring), or None where every node is inside. path: the tracker's path (point, tangent)."""
    inside = inside_box(q, limits)
    if np.all(inside):
        return None
    k = int(np.argmin(inside))  # the first node outside; k >= 1
    a, b, sa, sb = q[k - 1], q[k], float(s[k - 1]), float(s[k])
    best = None
    for t, j, name, value in segment_crossings(a, b, limits):
        s0, q0 = sa + t * (sb - sa), a + t * (b - a)
        s1, q1, conv = _newton_exit(model, path, s0, q0, j, value)
        on_segment = np.linalg.norm(q1 - (a + (b - a) * (s1 - sa) / (sb - sa if sb > sa else 1.0)))
        exact = conv and sa - EXIT_WINDOW <= s1 <= sb + EXIT_WINDOW and on_segment <= EXIT_RADIUS
        s1, q1 = (s1, q1) if exact else (s0, q0)
        if best is None or s1 < best.s:
            best = LimitExit(s=float(min(max(s1, sa), sb)), q=q1, joint=j, bound=name, value=value, node=k - 1,
                             exact=bool(exact))
    return best


def _nearest_index(q: np.ndarray, sols: np.ndarray) -> int:
    d = np.linalg.norm(np.mod(sols - q + np.pi, 2 * np.pi) - np.pi, axis=-1)
    return int(np.argmin(d))


def limit_branch(model, path, b: dict, shift: np.ndarray, limits: JointLimits, ends: np.ndarray) -> dict:
    """One branch's fields (:func:`planning.tracking._branch`, normalised units) within the box: shifted by
    ``shift`` (multiples of 2 pi, its start's representative in the box), stopped at its exit (module
    docstring) when it leaves the box before it ends or folds; ``end_index`` into ``ends`` (the solutions
    at p(1) inside the box, mapped into it)."""
    b = dict(b, q0=b["q0"] + shift, q=b["q"] + shift)
    if b["q_fail"] is not None:
        b["q_fail"] = b["q_fail"] + shift
    s, q = b["s"], b["q"]
    if b["stop"] == "singular":  # the fold point is the branch's last point: the box is checked up to it
        s, q = np.append(s, b["s_fail"]), np.vstack([q, b["q_fail"]])
    ex = first_exit(model, path, s, q, limits)
    if ex is None:
        if b["feasible"]:
            idx = _nearest_index(b["q"][-1], ends)
            b.update(end_index=idx, end_q=ends[idx])
        return b
    keep = ex.node + 1
    det = b["det"][:keep]
    where = "located on the exact branch" if ex.exact else "on the certified segment (Newton did not converge)"
    b.update(s=b["s"][:keep], q=b["q"][:keep], det=det, min_det=float(np.min(np.abs(det))), feasible=False,
             certified=False, end_q=None, end_index=None, posture_changed=None, s_fail=ex.s,
             p_fail=path.point(np.array([ex.s]))[0], q_fail=ex.q, joint_length=None, rms_speed=None,
             stop="joint_limit", limit=(ex.joint, ex.bound, ex.value),
             reason=f"the branch reaches the {ex.bound} limit {ex.value:.6g} rad of joint {ex.joint + 1} at "
                    f"s = {ex.s:.9g} ({where}); certified inside the limits up to s = {float(s[ex.node]):.9g}")
    return b
