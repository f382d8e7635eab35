"""The real roots of an IK polynomial f(theta3) and the solutions they give (one implementation
for the seed's orthogonal family, :mod:`kinematics.inverse`, and for any 3R chain,
:mod:`kinematics.chains.inverse`).

Both eliminate theta1 and theta2 down to a trigonometric polynomial of degree 2 (eq. (IK)),

    f(theta3) = a0 + a1 cos(theta3) + b1 sin(theta3) + a2 cos(2 theta3) + b2 sin(2 theta3),

given by its coefficients ``coef`` (..., 5) = (a0, a1, b1, a2, b2). The real roots are the
unit-circle eigenvalues of the companion matrix of ``w^2 f`` in ``w = exp(i theta3)`` (no
tan(theta3 / 2) substitution, so theta3 = pi is not special), polished by Newton steps on f
(or on f' next to a double root, which splits numerically into a complex pair). Coinciding
roots are merged into one solution with its multiplicity (2 on a singular curve, 3 at a cusp,
4 at a point of four equal solutions). The configurations are refined by Gauss-Newton steps
on the full forward kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .angles import wrap_angle

__all__ = ["IKSolutions", "trig2", "newton", "unit_circle_roots", "merge_roots", "gauss_newton", "deflated",
           "TOL_FK", "TOL_MARGIN",
           "TOL_CIRCLE", "TOL_F", "TOL_ROOT_MERGE", "TOL_CLUSTER", "TOL_FLAT", "GN_STEPS"]

#: Eigenvalues with | |w| - 1 | below this are candidate real roots.
TOL_CIRCLE = 1e-4
#: A polished root is accepted when |f| <= this times the size of f's coefficients (sum of |coef|).
TOL_F = 1e-11
#: Roots of f closer than this (rad, in every joint) are one solution of higher multiplicity.
TOL_ROOT_MERGE = 1e-9
#: Two roots closer than this (in every joint) are also merged where f stays at
#: rounding level between them (|f| <= TOL_FLAT * size of f): a triple root
#: spreads to ~eps^(1/3) ~ 1e-5 rad numerically, two distinct simple roots
#: 1e-4 apart make |f| ~ 1e-9 of the size of f between them.
TOL_CLUSTER = 1e-4
TOL_FLAT = 1e-13
#: Gauss-Newton steps of :func:`gauss_newton` at the most.
GN_STEPS = 8
#: A solution is kept only if |FK(q) - p| <= TOL_FK times the manipulator's length (the design's reach, a chain's
#: length scale): 1e-9 relative.
TOL_FK = 1e-9
#: Four IK solutions exist where the four-solution margin 1 - alpha^2 / (beta^2 + gamma^2) of :func:`deflated`
#: exceeds this (the seed's family, kinematics.cusps, and every chain, kinematics.chains.analysis and .batch).
TOL_MARGIN = 1e-9

#: Newton steps: (coef (n, 1, 5), t (n, 4), order) -> t, on the order-th derivative of f.
Newton = Callable[[np.ndarray, np.ndarray, int], np.ndarray]


@dataclass(frozen=True)
class IKSolutions:
    """All inverse-kinematic solutions of a batch of points (the seed's design, kinematics.inverse, and any chain,
    kinematics.chains.inverse).

    Attributes
    ----------
    q : ndarray, shape (..., 4, 3), rad
        Distinct solutions in [-pi, pi), sorted by theta3; unused rows are NaN.
    multiplicity : ndarray, shape (..., 4), int
        Multiplicity of each solution as a root of f (0 for unused rows).
    count : ndarray, shape (...), int
        Number of distinct solutions (0, 2 or 4 for a generic point; 1 or 3
        on a singular curve).
    continuum : ndarray, shape (...), bool
        True where a reachable P lies on the axis of joint 1 or of joint 2 (a joint is free), or (a chain) where
        the IK polynomial vanishes identically (then with no rows).
    """

    q: np.ndarray
    multiplicity: np.ndarray
    count: np.ndarray
    continuum: np.ndarray


def trig2(coef: np.ndarray, t: np.ndarray, order: int = 0) -> np.ndarray:
    """The order-th derivative of a0 + a1 cos t + b1 sin t + a2 cos 2t + b2 sin 2t; coef (..., 5) broadcast with t."""
    a0, a1, b1, a2, b2 = (coef[..., k] for k in range(5))
    c1, s1, c2, s2 = np.cos(t), np.sin(t), np.cos(2 * t), np.sin(2 * t)
    if order == 0:
        return a0 + a1 * c1 + b1 * s1 + a2 * c2 + b2 * s2
    if order == 1:
        return -a1 * s1 + b1 * c1 - 2 * a2 * s2 + 2 * b2 * c2
    if order == 2:
        return -a1 * c1 - b1 * s1 - 4 * a2 * c2 - 4 * b2 * s2
    if order == 3:
        return a1 * s1 - b1 * c1 + 8 * a2 * s2 - 8 * b2 * c2
    raise ValueError(f"order must be 0..3, got {order}")


def newton(coef: np.ndarray, t: np.ndarray, order: int, *, steps: int, keep_best: bool = False,
           tiny: float = 0.0) -> np.ndarray:
    """``steps`` clipped Newton steps (|step| <= 0.1 rad) on the ``order``-th derivative of f (0: a root, 1: a
    stationary point), a step 0 where |f^(order+1)| <= ``tiny``. With ``keep_best`` each root keeps its iterate of
    smallest residual (near a triple root f' is tiny too and a step can jump 1e-4 rad along the flat polynomial
    while |f| stays at rounding level; keeping the best iterate keeps the eigenvalue estimate).

    The seed's family (kinematics.inverse) takes 6 steps with tiny = 1e-300, a chain (kinematics.chains.inverse)
    8 steps keeping the best iterate: ``functools.partial`` of this function is the :data:`Newton` each passes
    to :func:`unit_circle_roots`.
    """
    best, best_res = t, (np.abs(trig2(coef, t, order)) if keep_best else None)
    for _ in range(steps):
        num, den = trig2(coef, t, order), trig2(coef, t, order + 1)
        flat = ~(np.abs(den) > tiny)
        with np.errstate(over="ignore"):  # a huge step is clipped to 0.1 below
            step = np.where(flat, 0.0, num / np.where(flat, 1.0, den))
        t = t - np.clip(step, -0.1, 0.1)
        if keep_best:
            res = np.abs(trig2(coef, t, order))
            better = res < best_res
            best, best_res = np.where(better, t, best), np.where(better, res, best_res)
    return best if keep_best else t


def deflated(a1, b1, a2, b2, c0, s0):
    """(alpha, beta, gamma) of g = f / (1 - cos(theta - theta0)) = alpha + beta cos theta + gamma sin theta, where
    theta0 (c0 = cos theta0, s0 = sin theta0) is a double root of f with the coefficients a1, b1, a2, b2 (arrays,
    broadcast). The two roots of f other than theta0 are real where alpha^2 < beta^2 + gamma^2 (four IK solutions:
    the four-solution margin 1 - alpha^2 / (beta^2 + gamma^2) > 0) and coincide where they are equal (a node)."""
    beta = -2.0 * (c0 * a2 + s0 * b2)
    gamma = -2.0 * (c0 * b2 - s0 * a2)
    alpha = (beta - a1) * c0 + (gamma - b1) * s0
    return alpha, beta, gamma


def unit_circle_roots(coef: np.ndarray, scale: np.ndarray, newton: Newton) -> np.ndarray:
    """The real roots theta3 of f, shape (n, 4) rad: sorted, in [-pi, pi), +inf after the last root.

    Parameters
    ----------
    coef : ndarray (n, 5), coefficients of f with a2 - i b2 != 0 (degree 2; the caller checks)
    scale : ndarray (n,), size of f (sum of |coef|): a root is accepted where |f| <= TOL_F * scale
    newton : the caller's Newton steps (called with order 0: a root; order 1: a stationary point)
    """
    a0, a1, b1, a2, b2 = (coef[:, k] for k in range(5))
    # w^2 f(theta) = sum_k P_k w^k with w = exp(i theta)
    P = np.stack([(a2 + 1j * b2) / 2, (a1 + 1j * b1) / 2, a0 + 0j, (a1 - 1j * b1) / 2, (a2 - 1j * b2) / 2], axis=-1)
    n = coef.shape[0]
    comp = np.zeros((n, 4, 4), dtype=complex)
    comp[:, 0, :] = -P[:, 3::-1] / P[:, 4:5]
    comp[:, 1, 0] = comp[:, 2, 1] = comp[:, 3, 2] = 1.0
    w = np.linalg.eigvals(comp) if n else np.zeros((0, 4), dtype=complex)
    cand = np.abs(np.abs(w) - 1.0) < TOL_CIRCLE
    t0 = np.where(cand, np.angle(w), 0.0)
    t = newton(coef[:, None, :], t0, 0)
    ok = cand & (np.abs(trig2(coef[:, None, :], t)) <= TOL_F * scale[:, None])
    # a double root (a point on a singular curve) splits numerically into a complex pair (or two
    # close real roots) where f' ~ 0 and the Newton steps on f wander off: take the stationary
    # point of f next to the eigenvalue instead (Newton on f'), accepted on the same test
    retry = cand & ~ok
    if np.any(retry):
        ts = newton(coef[:, None, :], t0, 1)
        ok_s = retry & (np.abs(trig2(coef[:, None, :], ts)) <= TOL_F * scale[:, None])
        t, ok = np.where(ok_s, ts, t), ok | ok_s
    t = np.where(ok, wrap_angle(t), np.inf)
    t.sort(axis=-1)
    return t


def merge_roots(coef: np.ndarray, t: np.ndarray, q: np.ndarray, valid: np.ndarray,
                scale: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge coinciding solutions; returns q (n, 4, 3) (q is changed in place) and multiplicities (n, 4).

    Consecutive roots on the circle (the last one is followed by the first) whose whole
    configurations lie within TOL_ROOT_MERGE, or within TOL_CLUSTER with f at rounding level
    all the way between them, are one solution: the circular mean of the group, sorted by
    theta3, with the group's size as multiplicity.

    Parameters
    ----------
    coef : ndarray (n, 5); t : ndarray (n, 4), roots from :func:`unit_circle_roots`
    q : ndarray (n, 4, 3) rad, the configuration of each root (NaN where not ``valid``)
    valid : ndarray (n, 4) bool, the finite entries of t; scale : ndarray (n,), sum of |coef|
    """
    nroots = valid.sum(axis=-1)
    last = np.arange(4)[None, :] == (nroots[:, None] - 1)
    nxt = np.where(last[..., None], q[:, :1, :], np.roll(q, -1, axis=-2))
    gap = np.where(valid & (nroots[:, None] > 1), np.max(np.abs(wrap_angle(nxt - q)), axis=-1), np.inf)
    # f numerically zero all the way between two roots: they are not separable
    # (the spread of a multiple root), as opposed to two distinct nearby roots
    step = np.where(valid & np.isfinite(gap), wrap_angle(nxt[..., 2] - q[..., 2]), 0.0)
    base = np.where(valid, t, 0.0)
    between = np.stack([trig2(coef[:, None, :], base + frac * step) for frac in (0.25, 0.5, 0.75)])
    flat = np.max(np.abs(between), axis=0) <= TOL_FLAT * scale[:, None]
    merge = (gap < TOL_ROOT_MERGE) | ((gap < TOL_CLUSTER) & flat)
    mult = valid.astype(int)
    for i in np.flatnonzero(np.any(merge, axis=-1)):
        k = int(nroots[i])
        # start a group after a non-merging gap (if every gap merges, all roots form one group)
        breaks = [j for j in range(k) if not merge[i, j]]
        first = (breaks[0] + 1) % k if breaks else 0
        groups: list[list[int]] = [[]]
        for s in range(k):
            j = (first + s) % k
            groups[-1].append(j)
            if not merge[i, j] and s < k - 1:
                groups.append([])
        reps = [np.angle(np.mean(np.exp(1j * q[i, g, :]), axis=0)) for g in groups]
        order = np.argsort([rep[2] for rep in reps])
        q[i], mult[i] = np.nan, 0
        for g_idx, o in enumerate(order):
            q[i, g_idx], mult[i, g_idx] = reps[o], len(groups[o])
    return q, mult


def gauss_newton(q: np.ndarray, target: np.ndarray, used: np.ndarray,
                 residual: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
                 jacobian: Callable[[np.ndarray], np.ndarray], tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Newton steps q += pinv(J) (target - FK(q)) on the full FK, kept only where they help.

    Only the ``used`` solutions whose residual exceeds ``tol`` take steps (clipped to 1e-3 rad,
    pseudo-inverse with rcond 1e-12, so a singular J is fine), at most GN_STEPS of them; a step
    is kept where it lowers the residual.

    Parameters
    ----------
    q : ndarray (n, k, 3) rad, finite (changed in place); target : ndarray (n, k, 3)
    used : ndarray (n, k) bool
    residual : (q, target) -> (target - FK(q), its norm); jacobian : q (m, 3) -> J (m, 3, 3)
    tol : residual (length unit) below which a solution is left as it is

    Returns
    -------
    q, and the norm of its residual (n, k).
    """
    r, res = residual(q, target)
    for _ in range(GN_STEPS):
        active = used & (res > tol)
        if not np.any(active):
            break
        qa = q[active]
        dq = np.einsum("...ij,...j->...i", np.linalg.pinv(jacobian(qa), rcond=1e-12), r[active])
        trial = qa + np.clip(dq, -1e-3, 1e-3)
        r_t, res_t = residual(trial, target[active])
        better = res_t < res[active]
        if not np.any(better):
            break
        idx = tuple(ix[better] for ix in np.nonzero(active))
        q[idx], r[idx], res[idx] = trial[better], r_t[better], res_t[better]
    return q, res
