"""The tracker's grid from few IK solves: the closed-form IK at a coarse set of samples, the links between them
cut into proven pieces by Newton from the straight joint segment.

1. Every IK solution at the COARSE samples (and the path's breaks, s = 0 and s = 1), in one vectorised call
   (closed forms for a Design, the chain's IK for a chain): Q (M, 4, 3), count (M,).
2. Every solution slot x at coarse sample k is linked to the nearest slot (angles modulo 2 pi) at k + 1. The
   interval is cut into n_k pieces, the number the certificate's error bound asks for on the longest of its
   links (:mod:`planning.track_certify` (ii): ``L |dq|^2 / (8 PIECES^2) <= tol / 4`` per piece, at most
   FIRST_SPLIT), and at each new sample slot x holds the solution that Newton on FK(q) = p(s) reaches from
   the cubic Hermite predictor of its link (through its two ends with the branch's tangents J^-1 p' there),
   vectorised over every new point; where Newton does not converge, or converges to a solution whose det J
   has not the sign of the link's start (another branch), the slot takes the IK solution there nearest its
   predictor with that sign (one batched IK of those samples), else it is empty (NaN). At a new sample slot x
   continues slot x (``own``): a link into it stays in its slot.
3. Every link of the grid is certified in one call (:func:`planning.track_follow.links`); the intervals with a
   failed link are cut again, as the failed link's bounds ask (2 .. GRID_SPLIT pieces), with Newton from each
   slot's straight segment, up to GRID_LEVELS rounds while the grid stays below GRID_CAP samples; only the
   new pieces are certified in a round (the other links keep their certificates).

Only the coarse samples carry every IK solution; a new sample carries the solutions continued from the coarse
slots. Nothing the tracker proves depends on that: a link's certificate is a proof about its own two
configurations (:mod:`planning.track_certify`), the start solutions are those at s = 0 and the end
solutions those at s = 1, both coarse samples. The requested samples only set the output resolution
(:func:`planning.tracking.track_path` puts each of them on the certified segments).
"""

from __future__ import annotations

import numpy as np

from kinematics.angles import wrap_angle

from .track_certify import PIECES
from .track_fold import NEWTON_STEPS, NEWTON_TOL
from .track_follow import GRID_SPLIT, Grid, links

__all__ = ["build_grid", "coarse_samples", "COARSE", "FIRST_SPLIT", "GRID_LEVELS", "GRID_SPLIT", "GRID_CAP"]

#: Coarse samples with every IK solution (plus the path's breaks); fewer requested samples are all coarse.
COARSE = 33
#: A coarse interval is first cut into at most FIRST_SPLIT pieces ...
FIRST_SPLIT = 64
#: ... then, up to GRID_LEVELS rounds, an interval with a failed link into 2 .. GRID_SPLIT pieces
#: (planning.track_follow), while the grid stays below GRID_CAP samples.
GRID_LEVELS = 6
GRID_CAP = 16384
#: A coarse interval where a solution has no link ahead (none at k + 1: the path leaves the workspace, or a
#: fold, inside it) is cut into LOST_SPLIT pieces with every IK solution at each.
LOST_SPLIT = 32
#: Two slots within SAME rad (mod 2 pi) at one sample are one solution (planning.tracking.SAME_SOLUTION).
SAME = 1e-6


def coarse_samples(s: np.ndarray, breaks) -> np.ndarray:
    """The coarse samples of the requested ones ``s`` (sorted, from 0 to 1): all of them when there are at most
    COARSE, else COARSE equally spaced ones and every break of the path."""
    if s.size <= COARSE:
        return s
    c = np.union1d(np.linspace(0.0, 1.0, COARSE), np.asarray(breaks, dtype=float))
    return c[(c >= 0.0) & (c <= 1.0)]


def newton_rows(model, q: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Newton on FK(q) = p (rows (m, 3)), each row iterated only until it converges (|FK(q) - p| <= NEWTON_TOL *
    reach), at most NEWTON_STEPS steps of at most 0.5 rad; a row whose residual grows after its second step is
    given up. Returns (q, converged (m,))."""
    tol = NEWTON_TOL * model.reach
    q = np.array(q, dtype=float)
    rn_all = np.linalg.norm(p - model.forward(q), axis=1)
    conv = rn_all <= tol
    act = np.flatnonzero(~conv & np.isfinite(rn_all))
    rn = rn_all[act]
    for it in range(NEWTON_STEPS):
        if act.size == 0:
            break
        J = model.jacobian(q[act])
        r = p[act] - model.forward(q[act])
        with np.errstate(all="ignore"):
            good = np.abs(np.linalg.det(J)) > 0
            step = np.zeros((act.size, 3))
            if np.any(good):
                step[good] = np.linalg.solve(J[good], r[good][..., None])[..., 0]
        q[act] += np.clip(np.where(np.isfinite(step), step, 0.0), -0.5, 0.5)
        new = np.linalg.norm(p[act] - model.forward(q[act]), axis=1)
        done = new <= tol
        conv[act[done]] = True
        keep = ~done & good & np.isfinite(new) & ((it < 1) | (new < rn))
        act, rn = act[keep], new[keep]
    return q, conv


def _tangents(model, path, s: np.ndarray, q: np.ndarray) -> np.ndarray:
    """dq/ds = J(q)^-1 p'(s) of the branch through q (rows (..., 3) at s (...)); 0 where J is singular."""
    flat, sf = q.reshape(-1, 3), np.broadcast_to(s, q.shape[:-1]).ravel()
    out = np.zeros_like(flat)
    ok = np.all(np.isfinite(flat), axis=1)
    if np.any(ok):
        J, v = model.jacobian(flat[ok]), path.tangent(sf[ok])
        with np.errstate(all="ignore"):
            good = np.abs(np.linalg.det(J)) > 0
            t = np.zeros((int(ok.sum()), 3))
            t[good] = np.linalg.solve(J[good], v[good][..., None])[..., 0]
        out[ok] = np.where(np.isfinite(t), t, 0.0)
    return out.reshape(q.shape)


def _cut(model, path, s, P, Q, pieces: np.ndarray, A: np.ndarray, B: np.ndarray, ok_slot: np.ndarray,
         hermite: bool = False, by_ik: np.ndarray | None = None):
    """Cut interval k into pieces[k] (>= 1) equal pieces: the new samples, their points, and per slot the Newton
    solution from the straight segment A[k, x] -> B[k, x] (``hermite``: from the cubic through A and B with the
    branch's tangents there); NaN where ok_slot[k, x] is False, Newton fails or the solution's det J has not
    the sign of A's (it is on another branch: a branch keeps its sign). ``by_ik`` (N-1,): intervals whose new
    samples get every IK solution instead (no slot continues another there). Returns (s, P, Q, order, own)
    with own (new samples) True where slot x continues slot x."""
    bad = np.flatnonzero(pieces > 1)
    rep = np.repeat(bad, pieces[bad] - 1)
    frac = np.concatenate([np.arange(1, j) / j for j in pieces[bad]]) if bad.size else np.zeros(0)
    mid = s[rep] + frac * (s[rep + 1] - s[rep])
    Pm = path.point(mid)
    f = frac[:, None, None]
    guess = A[rep] + f * (B[rep] - A[rep])  # (n, 4, 3)
    if hermite and bad.size:
        ds = (s[bad + 1] - s[bad])[:, None, None]
        ta = _tangents(model, path, s[bad][:, None], A[bad]) * ds
        tb = _tangents(model, path, s[bad + 1][:, None], B[bad]) * ds
        k = np.searchsorted(bad, rep)
        # the cubic Hermite: A + (3 f^2 - 2 f^3) (B - A) + (f - 2 f^2 + f^3) ta + (f^3 - f^2) tb
        guess = guess + (3 * f**2 - 2 * f**3 - f) * (B[rep] - A[rep]) + (f - 2 * f**2 + f**3) * ta[k] \
            + (f**3 - f**2) * tb[k]
    use = ok_slot[rep]
    own = np.ones(mid.size, dtype=bool)
    if by_ik is not None:
        own = ~by_ik[rep]
        use = use & own[:, None]
    Qm = np.full(guess.shape, np.nan)
    if not np.all(own):
        Qm[~own] = np.asarray(model.inverse(Pm[~own]).q, dtype=float)
    if np.any(use):
        i, x = np.nonzero(use)
        q, conv = newton_rows(model, guess[i, x], Pm[i])
        sign = np.sign(model.det(A[rep[i], x]))
        conv &= np.sign(model.det(q)) == sign
        Qm[i[conv], x[conv]] = q[conv]
        if hermite and not np.all(conv):
            _from_ik(model, Pm, Qm, guess, i[~conv], x[~conv], sign[~conv])
    order = np.argsort(np.concatenate([s, mid]), kind="stable")
    return (np.concatenate([s, mid])[order], np.concatenate([P, Pm])[order], np.concatenate([Q, Qm])[order],
            order, own)


def _from_ik(model, Pm, Qm, guess, i: np.ndarray, x: np.ndarray, sign: np.ndarray) -> None:
    """Slots (i, x) Newton did not fill: the IK solution at sample i (one batched call) nearest its guess (mod
    2 pi, unwrapped near it), of its det sign and not already another slot there (within SAME rad); in place.
    Only a guess, as every slot: the certificate of its links decides."""
    samples, at = np.unique(i, return_inverse=True)
    sol = np.asarray(model.inverse(Pm[samples]).q, dtype=float)[at]  # (r, 4, 3)
    d = wrap_angle(sol - guess[i, x][:, None, :])
    dist = np.linalg.norm(d, axis=-1)
    with np.errstate(invalid="ignore"):
        det_ok = np.sign(model.det(np.nan_to_num(sol.reshape(-1, 3)))).reshape(dist.shape) == sign[:, None]
    taken = np.linalg.norm(wrap_angle(sol[:, :, None, :] - Qm[i][:, None, :, :]), axis=-1)  # (r, 4, 4)
    taken = np.any(np.where(np.isnan(taken), False, taken < SAME), axis=-1)
    dist = np.where(np.isnan(dist) | taken | ~det_ok, np.inf, dist)
    y = np.argmin(dist, axis=-1)
    for j in np.flatnonzero(np.isfinite(dist[np.arange(y.size), y])):  # in order: no solution taken twice
        if not np.any(np.linalg.norm(wrap_angle(Qm[i[j]] - sol[j, y[j]]), axis=-1) < SAME):
            Qm[i[j], x[j]] = guess[i[j], x[j]] + d[j, y[j]]


def _relinked(model, path, s, P, Q, tol, order, full: int, cut: np.ndarray, old: tuple, own: np.ndarray) -> tuple:
    """The links after a cut (``order`` from :func:`_cut`, ``full`` samples before it, ``cut`` the intervals
    that were cut): another interval keeps its links, the pieces of the cut ones are certified."""
    pos = np.empty(order.size, dtype=int)
    pos[order] = np.arange(order.size)
    pos = pos[:full]
    keep = np.ones(full - 1, dtype=bool)
    keep[cut] = False
    fresh = np.concatenate([np.arange(pos[k], pos[k + 1]) for k in cut]) if cut.size else np.zeros(0, dtype=int)
    new = links(model, path, s, P, Q, tol, ks=fresh, own=own)
    out = []
    for o, n in zip(old, new):
        a = np.empty((s.size - 1,) + o.shape[1:], dtype=o.dtype)
        a[pos[:-1][keep]] = o[keep]
        a[fresh] = n
        out.append(a)
    return tuple(out)


def _first_pieces(model, A, B, valid, tol: float) -> np.ndarray:
    """Pieces per coarse interval from the error bound on its longest link (module docstring, 2)."""
    dq = np.where(valid[..., None], B - A, 0.0)
    longest = np.max(np.linalg.norm(dq, axis=-1), axis=-1)
    need = np.ceil(longest * np.sqrt(model.jacobian_lipschitz() / (2.0 * tol)) / PIECES)
    return np.clip(np.where(np.isfinite(need), need, 1), 1, FIRST_SPLIT).astype(int)


def build_grid(model, path, s: np.ndarray, tol: float, *, ik=None) -> Grid:
    """The grid of the coarse samples of ``s`` (module docstring); ``ik``: their IK solutions when already
    solved (IKSolutions of path.point(coarse_samples(s, path.breaks))). What the rounds leave is for the
    walk's fold check and the continuation (planning.track_follow)."""
    s = coarse_samples(s, path.path.breaks)
    P = path.point(s)
    sol = model.inverse(P) if ik is None else ik
    Q, count = np.asarray(sol.q, dtype=float), np.asarray(sol.count)
    succ, B, ok, det_lower, split, valid = links(model, path, s, P, Q, tol, certify=False)
    pieces = _first_pieces(model, Q[:-1], B, valid, tol)
    lost = np.any(np.all(np.isfinite(Q[:-1]), axis=-1) & ~valid, axis=1)  # a solution with no link ahead
    pieces = np.where(lost, np.maximum(pieces, LOST_SPLIT), pieces)
    s, P, Q, order, own_new = _cut(model, path, s, P, Q, pieces, Q[:-1], B, valid, hermite=True, by_ik=lost)
    own = np.concatenate([np.zeros(count.size, dtype=bool), own_new])[order]
    count = np.concatenate([count, np.zeros(s.size - count.size, dtype=count.dtype)])[order]
    res = links(model, path, s, P, Q, tol, own=own)
    for _ in range(GRID_LEVELS):
        split, valid = res[4], res[5]
        cut = np.flatnonzero(split > 1)
        if cut.size == 0 or s.size + int(np.sum(split - 1)) > GRID_CAP:
            break
        full = s.size
        s, P, Q, order, own_new = _cut(model, path, s, P, Q, split, Q[:-1], res[1], valid)
        own = np.concatenate([own, own_new])[order]
        count = np.concatenate([count, np.zeros(s.size - full, dtype=count.dtype)])[order]
        res = _relinked(model, path, s, P, Q, tol, order, full, cut, res, own)
    succ, B, ok, det_lower = res[:4]
    return Grid(s=s, P=P, Q=Q, count=count, succ=succ, B=B, ok=ok, det_lower=det_lower)
