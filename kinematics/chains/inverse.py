"""Every IK solution of a 3R chain from its univariate polynomial (eq. (IK) of kinematics.chains.polynomials).

For each point: move to the joint-1 coordinates (R = rho^2 + Z^2, Z); the real roots
theta3 of f are the unit-circle eigenvalues of the companion matrix of w^2 f(w),
w = exp(i theta3) (no tan-half-angle substitution, theta3 = pi is not special),
polished by Newton steps on f (or on f' near a double root); theta2 and theta1 follow
in closed form; the configurations are polished by Gauss-Newton steps on the full FK
and kept when |FK(q) - p| <= TOL_FK * length scale. Coinciding roots are merged into
one solution with its multiplicity (2 on a singular curve, 3 at a cusp).

Non-generic cases are said explicitly: axes 1 and 2 parallel or meeting, or an IK
polynomial of degree < 2, raise DegenerateDesignError; a point on axis 1 (theta1 free)
or on axis 2 (theta2 free) is flagged ``continuum`` (the returned rows are valid
representatives); a point where f vanishes identically (infinitely many theta3) is
flagged ``continuum`` with no rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._arrays import as_triples
from ..angles import wrap_angle
from ..errors import DegenerateDesignError
from .description import MDHChain
from .forward import as_mdh, chain_forward, chain_jacobian
from .polynomials import frame2_point, ik_coefficients, ik_polynomial_map, joint1_coordinates, trig2

__all__ = ["ChainIKSolutions", "chain_inverse", "require_generic_shoulder", "TOL_FK"]

#: A solution is kept only if |FK(q) - p| <= TOL_FK * length scale.
TOL_FK = 1e-9
#: Axes 1 and 2 count as parallel below this |sin(alpha2)|, as meeting below this |d2| / length scale.
TOL_SHOULDER = 1e-9
_TOL_CIRCLE = 1e-4
_TOL_F = 1e-11
_TOL_MERGE = 1e-9
_TOL_CLUSTER = 1e-4
_TOL_FLAT = 1e-13
_TOL_LEAD = 1e-12
_NEWTON_STEPS = 8
_GN_STEPS = 8


@dataclass(frozen=True)
class ChainIKSolutions:
    """All IK solutions of a batch of points.

    q : ndarray (..., 4, 3) rad, distinct solutions in [-pi, pi) sorted by q3, unused rows NaN
    multiplicity : ndarray (..., 4) int, as roots of f (0 for unused rows)
    count : ndarray (...) int, number of distinct solutions
    continuum : ndarray (...) bool, a joint is free (point on axis 1 or 2) or f vanishes identically
    """

    q: np.ndarray
    multiplicity: np.ndarray
    count: np.ndarray
    continuum: np.ndarray


def require_generic_shoulder(c: MDHChain) -> None:
    """DegenerateDesignError unless axes 1 and 2 are neither parallel nor meeting (the elimination's condition)."""
    if abs(np.sin(c.alpha[1])) <= TOL_SHOULDER:
        raise DegenerateDesignError(f"axes 1 and 2 are parallel (alpha2 = {c.alpha[1]!r}): non-generic chain")
    if abs(c.d[1]) <= TOL_SHOULDER * c.length_scale:
        raise DegenerateDesignError(f"axes 1 and 2 meet (d2 = {c.d[1]!r}): non-generic chain")


def _newton(coef, t, order):
    """Newton steps on the order-th derivative of f; each root keeps its iterate of smallest residual.

    (Near a triple root f' is tiny too and a step can jump 1e-4 rad along the flat polynomial
    while |f| stays at rounding level; keeping the best iterate keeps the eigenvalue estimate.)
    """
    best, best_res = t, np.abs(trig2(coef, t, order))
    for _ in range(_NEWTON_STEPS):
        num, den = trig2(coef, t, order), trig2(coef, t, order + 1)
        step = np.where(den != 0, num / np.where(den == 0, 1.0, den), 0.0)
        t = t - np.clip(step, -0.1, 0.1)
        res = np.abs(trig2(coef, t, order))
        better = res < best_res
        best, best_res = np.where(better, t, best), np.where(better, res, best_res)
    return best


def _configurations(c: MDHChain, g1: np.ndarray, theta3: np.ndarray) -> np.ndarray:
    """q (n, k, 3) from the joint-1 coordinates g1 (n, 3) and the roots theta3 (n, k) (internal angles)."""
    wx, wy, wz = frame2_point(c, theta3)
    d2, ca2, sa2 = c.d[1], np.cos(c.alpha[1]), np.sin(c.alpha[1])
    R = np.sum(g1**2, axis=-1)[:, None]
    Z = g1[:, 2:3]
    e = (R - d2**2 - wx**2 - wy**2 - wz**2) / (2 * d2)
    h = (Z - ca2 * wz) / sa2
    theta2 = np.arctan2(h * wx - e * wy, e * wx + h * wy)
    c2, s2 = np.cos(theta2), np.sin(theta2)
    gx = d2 + c2 * wx - s2 * wy
    gy = ca2 * (s2 * wx + c2 * wy) - sa2 * wz
    theta1 = np.arctan2(g1[:, 1:2], g1[:, 0:1]) - np.arctan2(gy, gx)
    return wrap_angle(np.stack([theta1, theta2, theta3], axis=-1) - c.theta_offset)


def _polish(c, q, p, used):
    qq = np.where(used[..., None], q, 0.0)
    target = np.broadcast_to(p[:, None, :], qq.shape)
    r = target - chain_forward(c, qq)
    res = np.linalg.norm(r, axis=-1)
    for _ in range(_GN_STEPS):
        active = used & (res > 1e-15 * c.length_scale)
        if not np.any(active):
            break
        qa = qq[active]
        dq = np.einsum("...ij,...j->...i", np.linalg.pinv(chain_jacobian(c, qa), rcond=1e-12), r[active])
        trial = qa + np.clip(dq, -1e-3, 1e-3)
        r_t = target[active] - chain_forward(c, trial)
        res_t = np.linalg.norm(r_t, axis=-1)
        better = res_t < res[active]
        if not np.any(better):
            break
        idx = tuple(ix[better] for ix in np.nonzero(active))
        qq[idx], r[idx], res[idx] = trial[better], r_t[better], res_t[better]
    return np.where(used[..., None], wrap_angle(qq), np.nan), res


def _merge(coef, t, q, valid, scale):
    """Group consecutive roots (on the circle) that coincide; returns q (n, 4, 3) and multiplicities (n, 4)."""
    nroots = valid.sum(axis=-1)
    last = np.arange(4)[None, :] == (nroots[:, None] - 1)
    nxt = np.where(last[..., None], q[:, :1, :], np.roll(q, -1, axis=-2))
    gap = np.where(valid & (nroots[:, None] > 1), np.max(np.abs(wrap_angle(nxt - q)), axis=-1), np.inf)
    step = np.where(valid & np.isfinite(gap), wrap_angle(nxt[..., 2] - q[..., 2]), 0.0)
    base = np.where(valid, t, 0.0)
    between = np.stack([trig2(coef[:, None, :], base + frac * step) for frac in (0.25, 0.5, 0.75)])
    flat = np.max(np.abs(between), axis=0) <= _TOL_FLAT * scale[:, None]
    merge = (gap < _TOL_MERGE) | ((gap < _TOL_CLUSTER) & flat)
    mult = valid.astype(int)
    for i in np.flatnonzero(np.any(merge, axis=-1)):
        k = int(nroots[i])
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


def chain_inverse(chain: object, point: object) -> ChainIKSolutions:
    """Every IK solution of each point.

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    point : array_like, shape (..., 3), chain unit

    Returns
    -------
    ChainIKSolutions

    Raises
    ------
    DegenerateDesignError
        Axes 1 and 2 parallel or meeting, or an IK polynomial of degree < 2.
    """
    c = as_mdh(chain)
    require_generic_shoulder(c)
    p = as_triples("point", point)
    batch = p.shape[:-1]
    p = p.reshape(-1, 3)
    L = c.length_scale
    M = ik_polynomial_map(c)
    # only the constant row of M carries the w^4 coefficient (the degree-2 terms come from K^2, w_z^2, n^2)
    if np.hypot(M[4, 3], M[4, 4]) <= _TOL_LEAD * np.abs(M).max():
        raise DegenerateDesignError("the IK polynomial of this chain has degree < 2 in theta3: non-generic chain")
    g1 = joint1_coordinates(c, p)
    R = np.sum(g1**2, axis=-1)
    coef = ik_coefficients(M, R, g1[:, 2])
    a0, a1, b1, a2, b2 = (coef[:, k] for k in range(5))
    scale = np.sum(np.abs(coef), axis=-1)
    P = np.stack([(a2 + 1j * b2) / 2, (a1 + 1j * b1) / 2, a0 + 0j, (a1 - 1j * b1) / 2, (a2 - 1j * b2) / 2], axis=-1)
    n = p.shape[0]
    comp = np.zeros((n, 4, 4), dtype=complex)
    comp[:, 0, :] = -P[:, 3::-1] / P[:, 4:5]
    comp[:, 1, 0] = comp[:, 2, 1] = comp[:, 3, 2] = 1.0
    w = np.linalg.eigvals(comp) if n else np.zeros((0, 4), dtype=complex)
    cand = np.abs(np.abs(w) - 1.0) < _TOL_CIRCLE
    t0 = np.where(cand, np.angle(w), 0.0)
    t = _newton(coef[:, None, :], t0, 0)
    ok = cand & (np.abs(trig2(coef[:, None, :], t)) <= _TOL_F * scale[:, None])
    retry = cand & ~ok
    if np.any(retry):
        ts = _newton(coef[:, None, :], t0, 1)
        ok_s = retry & (np.abs(trig2(coef[:, None, :], ts)) <= _TOL_F * scale[:, None])
        t, ok = np.where(ok_s, ts, t), ok | ok_s
    t = np.where(ok, wrap_angle(t), np.inf)
    t.sort(axis=-1)
    valid = np.isfinite(t)
    q = _configurations(c, g1, np.where(valid, t, 0.0))
    q = np.where(valid[..., None], q, np.nan)
    q, mult = _merge(coef, t, q, valid, scale)
    q, res = _polish(c, q, p, mult > 0)
    spurious = (mult > 0) & ~(res <= TOL_FK * L)
    mult = np.where(spurious, 0, mult)
    q = np.where(spurious[..., None], np.nan, q)
    order = np.argsort(np.where(mult > 0, np.nan_to_num(q[..., 2], nan=np.inf), np.inf), axis=-1, kind="stable")
    mult = np.take_along_axis(mult, order, axis=-1)
    q = np.take_along_axis(q, order[..., None], axis=-2)
    count = np.count_nonzero(mult, axis=-1)
    tiny = TOL_FK * L
    on_axis1 = np.hypot(g1[:, 0], g1[:, 1]) < tiny
    wx, wy, _ = frame2_point(c, np.nan_to_num(q[..., 2]) + c.theta_offset[2])
    on_axis2 = np.any((np.hypot(wx, wy) < tiny) & (mult > 0), axis=-1)
    vanishing = scale <= _TOL_F * np.abs(M).sum() * (1.0 + R**2)
    continuum = ((on_axis1 | on_axis2) & (count > 0)) | vanishing
    mult = np.where(vanishing[:, None], 0, mult)
    q = np.where(vanishing[:, None, None], np.nan, q)
    count = np.where(vanishing, 0, count)
    return ChainIKSolutions(q=q.reshape(batch + (4, 3)), multiplicity=mult.reshape(batch + (4,)),
                            count=count.reshape(batch), continuum=continuum.reshape(batch))
