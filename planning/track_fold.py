"""Where a branch meets the singular set: Newton on the augmented system (q, s).

A branch of FK(q) = p(s) that cannot be continued past s_a ends at a fold: a configuration q* with
det J(q*) = 0 and FK(q*) = p(s*), where it merges with another branch (or reaches the workspace
boundary). (q*, s*) is a regular root of the four equations

    F(q, s) = (FK(q) - p(s), det J(q)) = 0,    DF = [[J(q), -p'(s)], [grad det(q), 0]]

at a generic fold (J of rank 2 there with p'(s*) outside its range, and grad det not orthogonal to the
kernel), so Newton from the last certified configuration (q_a, s_a) converges quadratically.
:func:`locate_fold` accepts a root only when it lies ahead of s_a within FOLD_WINDOW in s and
FOLD_RADIUS rad of q_a; and when Newton from the mirror point 2 q* - q_a at s_a finds the fold's other branch (another IK solution,
det J of the opposite sign); otherwise the continuation goes on with smaller steps.
grad det comes from the model's det(J) terms ``sum_j A_j cos(k_j . (q2, q3) - phi_j)``.

:func:`approach_fold` carries the certified part of the branch up to near the fold in a few batches: near a
generic fold the branch is ``q(s) ~ q* + c sqrt(s* - s)``, so points uniform in ``u = sqrt(s* - s)`` are about
equally spaced in joint space; each batch solves (Newton) and certifies (:func:`planning.track_certify.certify_links`)
all of its segments at once and keeps the certified prefix, the next batch starting from its last node.
"""

from __future__ import annotations

import numpy as np

from .track_certify import certify_links

__all__ = ["locate_fold", "approach_fold", "newton", "det_gradient", "FOLD_WINDOW", "FOLD_RADIUS"]

#: A fold is accepted within FOLD_WINDOW (in s) ahead of the last certified point ...
FOLD_WINDOW = 5e-2
#: ... and within FOLD_RADIUS rad of its configuration.
FOLD_RADIUS = 1.0
#: Convergence: |FK(q) - p(s)| <= FOLD_TOL * reach and |det| <= FOLD_TOL * sum_j A_j.
FOLD_TOL = 1e-11
_STEPS = 30
#: Newton on FK(q) = p stops when |FK(q) - p| <= NEWTON_TOL * reach (or after NEWTON_STEPS steps).
NEWTON_TOL = 1e-13
NEWTON_STEPS = 8


def det_gradient(terms, q: np.ndarray) -> np.ndarray:
    """d det / dq (n, 3) of the det(J) terms at q (n, 3) (zero in q1)."""
    amp, freq, phase = terms
    arg = q[:, 1:] @ freq.T - phase  # (n, m)
    g = -(np.sin(arg) * amp) @ freq  # (n, 2)
    return np.concatenate([np.zeros((q.shape[0], 1)), g], axis=1)


def newton(model, q: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Newton steps q <- q + J^-1 (p - FK(q)) (clipped to 0.5 rad), vectorised over rows; (q, converged)
    with converged |FK(q) - p| <= NEWTON_TOL * reach."""
    tol = NEWTON_TOL * model.reach
    for _ in range(NEWTON_STEPS):
        r = p - model.forward(q)
        if np.all(np.linalg.norm(r, axis=1) <= tol):
            break
        J = model.jacobian(q)
        with np.errstate(all="ignore"):
            good = np.abs(np.linalg.det(J)) > 0
            step = np.zeros_like(q)
            if np.any(good):
                step[good] = np.linalg.solve(J[good], r[good][..., None])[..., 0]
        q = q + np.clip(np.where(np.isfinite(step), step, 0.0), -0.5, 0.5)
    return q, np.linalg.norm(p - model.forward(q), axis=1) <= tol


def _partner(model, path, s_a, q_a, q_star) -> np.ndarray:
    """The fold's other branch at s_a: Newton from the mirror 2 q* - q_a reaches a different solution
    with the opposite sign of det J (the local structure of a fold)."""
    q_p, conv = newton(model, 2 * q_star - q_a, path.point(s_a))
    apart = np.linalg.norm(q_p - q_a, axis=1) > 1e-6
    return conv & apart & (np.sign(model.det(q_p)) == -np.sign(model.det(q_a)))


def locate_fold(model, path, s_a: np.ndarray, q_a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Folds ahead of the last certified points (s_a (n,), q_a (n, 3)); returns (s*, q*, found (n,))."""
    s, q = s_a.astype(float).copy(), q_a.astype(float).copy()
    tol_p, tol_d = FOLD_TOL * model.reach, FOLD_TOL * float(np.sum(model.terms.amplitude))
    conv = np.zeros(s.size, dtype=bool)
    for _ in range(_STEPS):
        sc = np.clip(s, 0.0, 1.0)
        r = model.forward(q) - path.point(sc)
        d = model.det(q)
        conv = (np.linalg.norm(r, axis=1) <= tol_p) & (np.abs(d) <= tol_d)
        if np.all(conv):
            break
        M = np.zeros((s.size, 4, 4))
        M[:, :3, :3] = model.jacobian(q)
        M[:, :3, 3] = -path.tangent(sc)
        M[:, 3, :3] = det_gradient(model.terms, q)
        rhs = np.concatenate([r, d[:, None]], axis=1)
        with np.errstate(all="ignore"):
            ok = np.abs(np.linalg.det(M)) > 0
            step = np.zeros((s.size, 4))
            if np.any(ok):
                step[ok] = np.linalg.solve(M[ok], rhs[ok][..., None])[..., 0]
        step = np.where(np.isfinite(step), step, 0.0)
        step = np.clip(step, -0.2, 0.2)
        q, s = q - step[:, :3], s - step[:, 3]
    ahead = (s >= s_a - 1e-12) & (s <= s_a + FOLD_WINDOW) & (s <= 1.0)
    near = np.linalg.norm(q - q_a, axis=1) <= FOLD_RADIUS
    found = conv & ahead & near
    if np.any(found):
        f = np.flatnonzero(found)
        found[f] = _partner(model, path, s_a[f], q_a[f], q[f])
    return np.where(found, np.maximum(s, s_a), s_a), np.where(found[:, None], q, q_a), found


#: approach_fold: the joint step (rad) aimed at by the first segment of a batch, the segments per batch, the
#: batches, and how far (in u = sqrt(s* - s), relative) one batch goes.
APPROACH_DQ = 0.01
APPROACH_MAX = 48
APPROACH_BATCHES = 8
APPROACH_REACH = 1e-3


def approach_fold(model, path, s_a: float, q_a: np.ndarray, s_star: float, q_star: np.ndarray, sign: float,
                  tol: float, near: float = 0.0) -> tuple[np.ndarray, np.ndarray, float]:
    """Certified nodes (s (m,), q (m, 3), the smallest det lower bound) continuing the branch from its last
    certified node (s_a, q_a) toward its fold (s*, q*) (module docstring); each node an exact solution of the
    branch's det sign, each segment certified (tolerance tol, model unit). m may be 0. It stops once the last
    node is within ``near`` (in s) of s*.

    The points of a batch are geometric in u = sqrt(s* - s), u_j = u_a r^j: the joint step ~ c u_j (1 - r) and
    the Kantorovich number ~ (L c (1 - r))^2 / 128 are then the same on every segment; 1 - r is set by the
    first step (APPROACH_DQ) and halved after a batch whose first segment fails."""
    out_s, out_q, lower = [], [], np.inf
    shrink = 1.0
    for _ in range(APPROACH_BATCHES):
        d = s_star - s_a
        if not d > near:
            break
        one_minus_r = shrink * min(0.5, APPROACH_DQ / max(float(np.linalg.norm(q_a - q_star)), 1e-300))
        r = 1.0 - one_minus_r
        n = int(np.clip(np.ceil(np.log(APPROACH_REACH) / np.log(r)), 2, APPROACH_MAX))
        u = np.sqrt(d) * r ** np.arange(1, n + 1)
        s = s_star - u * u
        q, conv = newton(model, q_star + (q_a - q_star) * (u / np.sqrt(d))[:, None], path.point(s))
        conv &= np.sign(model.det(q)) == sign
        m = int(np.argmin(np.append(conv, False)))
        res = None
        if m:
            a = np.vstack([q_a[None], q[: m - 1]])
            sa = np.append(s_a, s[: m - 1])
            res = certify_links(model, path.point, path.accel_bound, a, q[:m], sa, s[:m], np.full(m, sign), tol)
            m = int(np.argmin(np.append(res.certified, False)))
        if m == 0:
            shrink /= 2
            continue
        out_s.append(s[:m])
        out_q.append(q[:m])
        lower = min(lower, float(np.min(res.det_lower[:m])))
        s_a, q_a = float(s[m - 1]), q[m - 1]
    if not out_s:
        return np.zeros(0), np.zeros((0, 3)), lower
    return np.concatenate(out_s), np.concatenate(out_q), lower
