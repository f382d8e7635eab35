"""Every IK solution of a 3R chain from its univariate polynomial (eq. (IK) of kinematics.chains.polynomials).

For each point: move to the joint-1 coordinates (R = rho^2 + Z^2, Z); the real roots
theta3 of f are the unit-circle eigenvalues of the companion matrix of w^2 f(w),
w = exp(i theta3) (no tan-half-angle substitution, theta3 = pi is not special),
polished by Newton steps on f (or on f' near a double root); theta2 and theta1 follow
in closed form; the configurations are polished by Gauss-Newton steps on the full FK
and kept when |FK(q) - p| <= TOL_FK * length scale. Coinciding roots are merged into
one solution with its multiplicity (2 on a singular curve, 3 at a cusp). The root finding,
merging and Gauss-Newton polishing are :mod:`kinematics.ik_roots`, shared with the seed
family's IK (:mod:`kinematics.inverse`).

Non-generic cases are said explicitly: axes 1 and 2 parallel raise DegenerateDesignError; axes 1 and 2
meeting (MDH d2 = 0 to TOL_STRUCTURE, the Puma 560) are solved in closed form by
:func:`kinematics.chains.meeting_ik.meeting_solve` (at most 2 theta3, 2 theta2 each); a chain
whose f has degree < 2 in theta3 (:func:`ik_degree`, decided
from the coefficient map M with TOL_DEGREE; e.g. the orthogonal r2 = 0 chains) has its roots
in closed form (f = a0 + r cos(theta3 - phi): at most two, so at most two IK solutions per
point), the rest as above; a point on axis 1 (theta1 free) or on axis 2 (theta2 free) is
flagged ``continuum`` (the returned rows are valid representatives); a point where f vanishes
identically (infinitely many theta3) is flagged ``continuum`` with no rows. A point beyond the
reach (however far, also near the float range) has no solution, told before any square is
formed.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .._arrays import as_triples
from ..angles import wrap_angle
from ..errors import DegenerateDesignError
from ..ik_roots import TOL_F, TOL_FK, IKSolutions, merge_roots, newton, unit_circle_roots
from .description import MDHChain
from .forward import as_mdh
from .polynomials import frame2_point, ik_coefficients, ik_polynomial_map, joint1_coordinates
from .meeting_ik import meeting_solve
from .polish import kept_solutions
from .structure import chain_structure
from ..transforms import mdh_transform

__all__ = ["ChainIKSolutions", "chain_inverse", "ik_degree", "require_generic_shoulder", "TOL_FK", "TOL_DEGREE"]

#: The IK polynomial's harmonics of degree k (cos k theta3, sin k theta3) count where their coefficients exceed
#: TOL_DEGREE times the largest entry of its coefficient map M (:func:`ik_degree`).
TOL_DEGREE = 1e-12
#: Newton steps on f of a chain (kinematics.ik_roots.newton, keeping each root's best iterate).
_NEWTON_STEPS = 8
#: The IK result of a chain is the seed's (one type): kinematics.ik_roots.IKSolutions.
ChainIKSolutions = IKSolutions


def require_generic_shoulder(c: MDHChain) -> None:
    """DegenerateDesignError where axes 1 and 2 are parallel (meeting axes are solved by chain_inverse in closed form).

    Decided by kinematics.chains.structure.chain_structure (relative to the chain's length scale, TOL_STRUCTURE);
    the message states the unit-free measure and the tolerance.
    """
    reason = chain_structure(c).shoulder_reason
    if reason is not None:
        raise DegenerateDesignError(f"{reason}: non-generic chain")


_newton = partial(newton, steps=_NEWTON_STEPS, keep_best=True)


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


def _low_degree_roots(coef: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The real roots (n, 4) rad of f = a0 + a1 cos t + b1 sin t (a chain whose f has degree <= 1), sorted, +inf after
    the last: with f = a0 + r cos(t - phi), r = |(a1, b1)|, the roots phi +- arccos(-a0 / r), two where |a0| < r, one
    double root where |a0| - r is within rounding (TOL_F times the size of f), none where |a0| > r or r is within
    rounding (f constant in theta3: no root, or, where f vanishes identically, a continuum said by the caller)."""
    a0, a1, b1 = coef[:, 0], coef[:, 1], coef[:, 2]
    r = np.hypot(a1, b1)
    tol = TOL_F * scale
    real = (r > tol) & (np.abs(a0) - r <= tol)
    phi = np.arctan2(b1, a1)
    delta = np.arccos(np.clip(-a0 / np.where(real, r, 1.0), -1.0, 1.0))
    t = np.full((coef.shape[0], 4), np.inf)
    t[:, 0] = np.where(real, wrap_angle(phi - delta), np.inf)
    t[:, 1] = np.where(real, wrap_angle(phi + delta), np.inf)
    t.sort(axis=-1)
    return t


def ik_degree(chain: object) -> int:
    """The degree (2, 1 or 0) in theta3 of the chain's IK polynomial f (eq. (IK)), decided from its coefficient map M
    with the tolerance TOL_DEGREE: a harmonic of f counts where its coefficients exceed TOL_DEGREE * max |M|."""
    return _degree(ik_polynomial_map(as_mdh(chain)))


def _degree(M: np.ndarray) -> int:
    """:func:`ik_degree` from the coefficient map M (5, 5)."""
    big = TOL_DEGREE * np.abs(M).max()
    # only the constant row of M carries the cos 2 theta3, sin 2 theta3 terms (from K^2, w_z^2, n^2)
    if np.hypot(M[4, 3], M[4, 4]) > big:
        return 2
    return 1 if np.abs(M[:, 1:3]).max() > big else 0


def _solve(c: MDHChain, M: np.ndarray, p: np.ndarray, degree: int) -> tuple[np.ndarray, ...]:
    """q (n, 4, 3), multiplicities (n, 4), counts (n,), continuum (n,) of the points p (n, 3) within reach."""
    L = c.length_scale
    g1 = joint1_coordinates(c, p)
    R = np.sum(g1**2, axis=-1)
    coef = ik_coefficients(M, R, g1[:, 2])
    if degree < 2:  # drop the harmonics of degree 2 (below TOL_DEGREE of M: rounding)
        coef = np.concatenate([coef[:, :3], np.zeros_like(coef[:, 3:])], axis=-1)
    scale = np.sum(np.abs(coef), axis=-1)
    t = unit_circle_roots(coef, scale, _newton) if degree == 2 else _low_degree_roots(coef, scale)
    valid = np.isfinite(t)
    q = _configurations(c, g1, np.where(valid, t, 0.0))
    q = np.where(valid[..., None], q, np.nan)
    q, mult = merge_roots(coef, t, q, valid, scale)
    q, mult, count, _ = kept_solutions(c, q, p, mult)
    tiny = TOL_FK * L
    on_axis1 = np.hypot(g1[:, 0], g1[:, 1]) < tiny
    wx, wy, _ = frame2_point(c, np.nan_to_num(q[..., 2]) + c.theta_offset[2])
    on_axis2 = np.any((np.hypot(wx, wy) < tiny) & (mult > 0), axis=-1)
    vanishing = scale <= TOL_F * np.abs(M).sum() * (1.0 + R**2)
    continuum = ((on_axis1 | on_axis2) & (count > 0)) | vanishing
    mult = np.where(vanishing[:, None], 0, mult)
    q = np.where(vanishing[:, None, None], np.nan, q)
    count = np.where(vanishing, 0, count)
    return q, mult, count, continuum


def _beyond_reach(c: MDHChain, p: np.ndarray) -> np.ndarray:
    """Points (n, 3) that no configuration reaches, told without squaring their coordinates: farther than
    2 L (L the length scale) from the origin of joint 1 in some coordinate (a reachable point is within
    |r1| + |d2| + |r2| + |d3| + |r3| + |point| <= L of it)."""
    o1 = (c.base @ mdh_transform(c.alpha[0], c.d[0], 0.0, 0.0))[:3, 3]
    with np.errstate(over="ignore", invalid="ignore"):
        return ~(np.max(np.abs(p - o1), axis=-1) <= 2.0 * c.length_scale)


def chain_inverse(chain: object, point: object) -> IKSolutions:
    """Every IK solution of each point.

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    point : array_like, shape (..., 3), chain unit (points beyond the reach, however far, have no solution)

    Returns
    -------
    IKSolutions (kinematics.ik_roots)

    Raises
    ------
    DegenerateDesignError
        Axes 1 and 2 parallel.
    """
    c = as_mdh(chain)
    require_generic_shoulder(c)
    meet = chain_structure(c).axes_12_meet
    p = as_triples("point", point)
    batch = p.shape[:-1]
    p = p.reshape(-1, 3)
    n = p.shape[0]
    q, mult = np.full((n, 4, 3), np.nan), np.zeros((n, 4), dtype=int)
    count, continuum = np.zeros(n, dtype=int), np.zeros(n, dtype=bool)
    near = ~_beyond_reach(c, p)
    if np.any(near) and meet:
        q[near], mult[near], count[near], continuum[near] = meeting_solve(c, p[near])
    elif np.any(near):
        M = ik_polynomial_map(c)
        q[near], mult[near], count[near], continuum[near] = _solve(c, M, p[near], _degree(M))
    return IKSolutions(q=q.reshape(batch + (4, 3)), multiplicity=mult.reshape(batch + (4,)),
                            count=count.reshape(batch), continuum=continuum.reshape(batch))
