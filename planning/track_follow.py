"""Following every branch of a task path: IK on a grid, links, one vectorised proof, adaptive refinement.

1. The grid (:mod:`planning.track_grid`): every IK solution at coarse samples, the solutions continued from
   them by Newton at the samples in between: Q (N, 4, 3).
2. Every solution slot x at sample k is linked to the nearest slot (angles modulo 2 pi) at k + 1, and
   every one of these <= 4 (N - 1) straight joint segments is certified in one call (:func:`links`,
   :func:`planning.track_certify.certify_links`). A link is only a guess; the certificate is the proof.
   Intervals with a failed link are split as their error bound asks (:mod:`planning.track_grid`).
3. A branch walks its certified links. Where its walk stops, the fold ahead is looked for at once
   (:func:`planning.track_fold.locate_fold`); a fold found ends the branch when the branch is certified up
   to within FOLD_REACHED of it (:func:`planning.track_fold.approach_fold`, a few batches). Otherwise,
   and where a link is still not certified, the branch is continued
   by predictor-corrector steps (Newton on FK(q) = p(s) from the last certified configuration,
   vectorised over the branches being refined): a step is kept when its segment is certified, the next
   step is sized by the error and Kantorovich bounds. Arriving at a grid point, the branch snaps to the
   IK slot there (within SNAP rad; the certificate is computed for the snapped configuration) and walks
   on once the grid's link from that slot is certified. When the step falls below H_FOLD the fold ahead
   is looked for again: found, the branch is certified toward it (approach_fold) and ends there; not found, the
   floor drops tenfold, down to ``h_min``, below which the branch stops (the continuation stalls).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.angles import wrap_angle

from .track_certify import H_MAX, certify_links
from .track_fold import approach_fold, locate_fold, newton

__all__ = ["Grid", "BranchNodes", "links", "follow_branches", "SNAP", "GRID_SPLIT"]

#: A Newton-continued configuration is snapped to the grid's IK slot within SNAP rad (mod 2 pi); the
#: certificate is then computed for the snapped configuration, so a wrong snap only fails it.
SNAP = 1e-4
#: A failed link asks for its interval to be split into at most GRID_SPLIT pieces (links, planning.track_grid).
GRID_SPLIT = 16
#: Below this step in s a refined branch looks for the fold ahead (planning.track_fold) before going on.
H_FOLD = 1e-4
#: A fold found where a walk stops ends the branch when the branch is certified up to FOLD_REACHED (in s) of it.
FOLD_REACHED = 1e-6


@dataclass(frozen=True)
class Grid:
    """Samples and their solutions (normalised model; planning.track_grid): s (N,), P (N, 3), Q (N, 4, 3) (NaN:
    an empty slot), count (N,) (the number of IK solutions at a coarse sample, 0 elsewhere), and per link
    (k, x) -> (k + 1, succ[k, x]): the unwrapped end B (N-1, 4, 3), certified ok (N-1, 4), det lower bound."""

    s: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    count: np.ndarray
    succ: np.ndarray
    B: np.ndarray
    ok: np.ndarray
    det_lower: np.ndarray


@dataclass
class BranchNodes:
    """The nodes of one branch: s, q (continuous angles), the smallest certified det lower bound; the end."""

    sign: float
    s: list = field(default_factory=list)
    q: list = field(default_factory=list)
    det_lower: float = np.inf
    done: bool = False
    failed: bool = False
    end_slot: int | None = None
    fold: tuple | None = None  # (s*, q*) where it meets the singular set


def links(model, path, s: np.ndarray, P: np.ndarray, Q: np.ndarray, tol: float, certify: bool = True,
          ks: np.ndarray | None = None, own: np.ndarray | None = None):
    """Nearest-slot successors and the certificate of every link (module docstring, 2) of the intervals ks
    (k -> k + 1; default all): (succ, B, ok, det_lower, split, valid), one row per interval, with split the
    pieces each interval asks for, valid the links with both ends; certify=False: the links only (ok all
    False, split all 1). own (N,) bool: at a sample where it is True every slot x continues slot x of the
    sample before (planning.track_grid), so a link there goes from slot x to slot x (or is not valid)."""
    ks = np.arange(s.size - 1) if ks is None else np.asarray(ks, dtype=int)
    n = ks.size
    A = Q[ks]
    diff = wrap_angle(Q[ks + 1][:, None, :, :] - A[:, :, None, :])  # (n, x, y, 3)
    dist = np.linalg.norm(diff, axis=-1)
    dist = np.where(np.isnan(dist), np.inf, dist)
    if own is not None:
        eye = np.eye(dist.shape[-1], dtype=bool)
        dist = np.where(own[ks + 1][:, None, None] & ~eye, np.inf, dist)
    succ = np.argmin(dist, axis=-1)  # (n, 4)
    best = np.take_along_axis(dist, succ[..., None], axis=-1)[..., 0]
    step = np.take_along_axis(diff, succ[..., None, None], axis=2)[:, :, 0, :]
    B = A + step
    valid = np.isfinite(best) & np.all(np.isfinite(A), axis=-1)
    i, x = np.nonzero(valid)
    ok = np.zeros((n, 4), dtype=bool)
    det_lower = np.full((n, 4), -np.inf)
    split = np.ones(n, dtype=int)
    if i.size and certify:
        k = ks[i]
        a, b = A[i, x], B[i, x]
        sign = np.sign(model.det(a))
        res = certify_links(model, path.point, path.accel_bound, a, b, s[k], s[k + 1], sign, tol,
                            pa=P[k], pb=P[k + 1])
        ok[i, x] = res.certified
        det_lower[i, x] = res.det_lower
        # pieces a failed link needs: the error and the Kantorovich number shrink like the step squared
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            need = np.sqrt(np.maximum(res.kantorovich / (0.5 * H_MAX), res.error / (0.5 * tol)))
        need = np.where(np.isfinite(need), np.ceil(need), 4.0)
        need = np.where(res.certified, 1, np.clip(need, 2, GRID_SPLIT)).astype(int)
        np.maximum.at(split, i, need)
    return succ, B, ok, det_lower, split, valid


def _walk(grid: Grid, br: BranchNodes, k: int, x: int, ok: list, succ: list) -> tuple[int, int]:
    """Follow certified links from slot x at sample k; return where the walk stops."""
    last = len(ok)
    ks, xs = [], []
    while k < last and ok[k][x]:
        ks.append(k)
        xs.append(x)
        x = succ[k][x]
        k += 1
    if ks:
        kk, xx = np.array(ks), np.array(xs)
        br.s.append(grid.s[kk + 1])
        br.q.append(grid.B[kk, xx])
        br.det_lower = min(br.det_lower, float(np.min(grid.det_lower[kk, xx])))
    return k, x


def _snap(grid: Grid, k: np.ndarray, qb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """At grid sample k (arrays), the IK slot within SNAP of qb (unwrapped near qb), or -1."""
    d = wrap_angle(grid.Q[k] - qb[:, None, :])  # (m, 4, 3)
    dist = np.linalg.norm(d, axis=-1)
    dist = np.where(np.isnan(dist), np.inf, dist)
    slot = np.argmin(dist, axis=-1)
    near = dist[np.arange(k.size), slot] < SNAP
    q = qb + d[np.arange(k.size), slot]
    return np.where(near, slot, -1), np.where(near[:, None], q, qb)


def _next_step(taken: np.ndarray, res, good: np.ndarray, tol: float) -> np.ndarray:
    """The next step in s from the bounds of the last one: the error and the Kantorovich number grow like
    the step squared, so aim at half their limits (at most doubling, at least a tenth); halve after a
    failure the bounds cannot size (det(J) not proven, Newton not converged)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        by_kant = np.sqrt(0.5 * H_MAX / res.kantorovich)
        by_err = np.sqrt(0.5 * tol / res.error)
    ratio = np.where(np.isfinite(by_kant), np.minimum(by_kant, by_err), np.where(res.error > tol, by_err, 0.5))
    ratio = np.where(np.isfinite(ratio), ratio, 0.5)
    ratio = np.where(good, np.clip(ratio, 0.5, 2.0), np.clip(ratio, 0.1, 0.5))
    return taken * ratio


class _Active:
    """The branches being refined, as arrays over them: ids, grid interval kk, last certified (sa, qa), the
    next step h, the sign, and the step floor (H_FOLD, a tenth of it after each fold check that found none
    ahead, ..., h_min)."""

    def __init__(self, grid: Grid, branches: list, jobs: list):
        self.ids = np.array([j[0] for j in jobs])
        self.kk = np.array([j[1] for j in jobs])
        self.qa = np.array([j[2] for j in jobs], dtype=float)
        self.sa = grid.s[self.kk].astype(float)
        self.h = (grid.s[self.kk + 1] - self.sa) / 2
        self.sign = np.array([branches[i].sign for i in self.ids])
        self.floor = np.full(self.ids.size, H_FOLD)

    def keep(self, mask: np.ndarray) -> None:
        for name in ("ids", "kk", "qa", "sa", "h", "sign", "floor"):
            setattr(self, name, getattr(self, name)[mask])


def _step(model, grid: Grid, path, branches: list, act: _Active, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """One predictor-corrector step of every active branch; records the certified ones; (arrived, slot)."""
    send = grid.s[act.kk + 1]
    sb = np.minimum(act.sa + act.h, send)
    at_end = sb >= send
    pb = path.point(sb)
    qb, conv = newton(model, act.qa, pb)
    slot = np.full(act.ids.size, -1)
    if np.any(at_end):
        e = np.flatnonzero(at_end)
        slot[e], qb[e] = _snap(grid, act.kk[e] + 1, qb[e])
    res = certify_links(model, path.point, path.accel_bound, act.qa, qb, act.sa, sb, act.sign, tol, pb=pb)
    good = conv & res.certified
    for j in np.flatnonzero(good):
        br = branches[act.ids[j]]
        br.s.append(sb[j:j + 1])
        br.q.append(qb[j:j + 1])
        br.det_lower = min(br.det_lower, float(res.det_lower[j]))
    # a step cut short by the grid sample says nothing about a longer one: it keeps the step it was given
    act.h = np.where(good & at_end, np.maximum(act.h, _next_step(sb - act.sa, res, good, tol)),
                     _next_step(sb - act.sa, res, good, tol))
    act.sa = np.where(good, sb, act.sa)
    act.qa = np.where(good[:, None], qb, act.qa)
    return good & at_end, slot


def _stalled(model, path, branches: list, act: _Active, h_min: float, tol: float) -> np.ndarray:
    """Branches whose step fell below their floor look for the fold ahead (found: the branch ends there;
    not found: the floor drops tenfold, from H_FOLD down to h_min); below h_min the branch stops (the
    continuation stalls); a branch that stops at its fold is first certified up to near it
    (:func:`planning.track_fold.approach_fold`). Returns the stopped mask."""
    low = act.h < act.floor
    stop = np.zeros(act.ids.size, dtype=bool)
    check = np.flatnonzero(low & (act.floor > h_min))
    if check.size:
        s_star, q_star, found = locate_fold(model, path, act.sa[check], act.qa[check])
        for j, s1, q1, f in zip(check, s_star, q_star, found):
            if f:
                br = branches[act.ids[j]]
                s_add, q_add, lower = approach_fold(model, path, float(act.sa[j]), act.qa[j], float(s1), q1,
                                                    float(act.sign[j]), tol)
                if s_add.size:
                    br.s.append(s_add)
                    br.q.append(q_add)
                    br.det_lower = min(br.det_lower, lower)
                br.fold = (float(s1), q1)
        stop[check[found]] = True
        act.floor[check[~found]] = np.maximum(act.floor[check[~found]] / 10, h_min)
        act.h[check[~found]] = np.maximum(act.h[check[~found]], 4 * act.floor[check[~found]])
    stop |= (act.h < act.floor) & (act.floor <= h_min)
    for j in np.flatnonzero(stop):
        branches[act.ids[j]].failed = True
    return stop


def _refine(model, grid: Grid, path, branches: list, jobs: list, tol: float, h_min: float) -> list:
    """Continue the branches of ``jobs`` [(branch, k, q)] from grid sample k (module docstring, 3) until the
    grid's own link from their IK slot is certified again, they reach s = 1, or they stop.

    Returns [(branch, k, slot)]: where to walk on."""
    out = []
    act = _Active(grid, branches, jobs)
    last = grid.s.size - 1
    while act.ids.size:
        arrived, slot = _step(model, grid, path, branches, act, tol)
        stop = _stalled(model, path, branches, act, h_min, tol) & ~arrived
        k1 = act.kk + 1
        walk_on = arrived & (slot >= 0) & ((k1 == last) | grid.ok[np.minimum(k1, last - 1), np.maximum(slot, 0)])
        for j in np.flatnonzero(walk_on):
            out.append((int(act.ids[j]), int(k1[j]), int(slot[j])))
        finished = arrived & (slot < 0) & (k1 == last)
        for j in np.flatnonzero(finished):
            branches[act.ids[j]].done = True
        onward = arrived & ~walk_on & ~finished  # the next grid link is not certified: refine it too
        act.kk = np.where(onward, k1, act.kk)
        act.h = np.where(onward, np.maximum(act.h, (grid.s[np.minimum(act.kk + 1, last)] - act.sa) / 2), act.h)
        act.keep(~(stop | walk_on | finished))
    return out


def follow_branches(model, grid: Grid, path, tol: float, h_min: float, slots=None) -> list[BranchNodes]:
    """Follow the start slots ``slots`` (default: every slot) of grid sample 0 (module docstring); BranchNodes
    per start, in the order of ``slots``."""
    n0 = int(grid.count[0])
    slots = list(range(n0)) if slots is None else [int(x) for x in slots]
    q0 = grid.Q[0, :n0]
    signs = np.sign(model.det(q0))
    branches = [BranchNodes(sign=float(signs[x]), s=[grid.s[:1]], q=[q0[x:x + 1]]) for x in slots]
    ok, succ = grid.ok.tolist(), grid.succ.tolist()
    todo = [(i, 0, x) for i, x in enumerate(slots)]
    last = grid.s.size - 1
    while todo:
        jobs = []
        for i, k, x in todo:
            br = branches[i]
            k, x = _walk(grid, br, k, x, ok, succ)
            if k == last:
                br.done, br.end_slot = True, x
            elif br.sign == 0:
                br.failed = True
            else:
                qa = br.q[-1][-1]
                jobs.append((i, k, qa))
        jobs = _fold_first(model, grid, path, branches, jobs, tol)
        todo = _refine(model, grid, path, branches, jobs, tol, h_min) if jobs else []
    return branches


def _fold_first(model, grid: Grid, path, branches: list, jobs: list, tol: float) -> list:
    """Where a walk stops, the fold ahead is looked for at once (:func:`planning.track_fold.locate_fold`); it
    ends the branch only when :func:`planning.track_fold.approach_fold` certifies the branch up to within
    FOLD_REACHED (in s) of it; the other jobs are returned for the continuation."""
    if not jobs:
        return jobs
    sa = np.array([grid.s[k] for _, k, _ in jobs], dtype=float)
    qa = np.array([q for _, _, q in jobs], dtype=float)
    s_star, q_star, found = locate_fold(model, path, sa, qa)
    rest = []
    for j, (i, k, q) in enumerate(jobs):
        br = branches[i]
        if found[j]:
            s_add, q_add, lower = approach_fold(model, path, sa[j], qa[j], float(s_star[j]), q_star[j], br.sign, tol,
                                                FOLD_REACHED / 10)
            if s_add.size and s_star[j] - s_add[-1] <= FOLD_REACHED:
                br.s.append(s_add)
                br.q.append(q_add)
                br.det_lower = min(br.det_lower, lower)
                br.fold, br.failed = (float(s_star[j]), q_star[j]), True
                continue
        rest.append((i, k, q))
    return rest
