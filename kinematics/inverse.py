"""Inverse kinematics: every solution for a point (x, y, z).

Eliminating theta1 and theta2 (``rho^2 + z^2 = R``, ``z = -s2 A``,
``c2 A = W``) gives one equation in theta3 alone,

    W(theta3)^2 + d2^2 z^2 - d2^2 A(theta3)^2 = 0,
    W = (R - d2^2 - d3^2 - d4^2 - r2^2 - 2 d4 (d3 c3 + r2 s3)) / 2,

a trigonometric polynomial of degree 2 (eq. (IK), used in ``docs/validation.md``):

    f(theta3) = a0 + a1 c3 + b1 s3 + a2 cos(2 theta3) + b2 sin(2 theta3).

Its real roots are the theta3 of the solutions; each gives one theta2 and one
theta1 in closed form. The roots are found as the unit-circle eigenvalues of
the companion matrix of ``w^2 f`` in ``w = exp(i theta3)``, which treats every
value of theta3 alike (no tan(theta3 / 2) substitution, so theta3 = pi is not
special), then polished by Newton steps on f (the root finding, merging and
Gauss-Newton polishing are :mod:`kinematics.ik_roots`, shared with the chains'
IK). A point with two, three or four coinciding roots lies on a singular curve (multiplicity 2), at a cusp (3) or
at a point of four equal solutions (4).

Points on the axis of joint 1 (rho = 0, theta1 free) or on the axis of joint 2
(A = 0, theta2 free) have a continuum of solutions; they are flagged
``continuum`` and one representative per theta3 root is returned.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from ._arrays import as_triples
from .design import Design, require_design
from .angles import wrap_angle
from .errors import DegenerateDesignError, InvalidDesignError, InvalidInputError, UnreachablePointError
from .forward import forward_kinematics
from .ik_roots import TOL_FK, TOL_ROOT_MERGE, IKSolutions, gauss_newton, merge_roots, newton, unit_circle_roots
from .jacobian import jacobian

__all__ = [
    "IKSolutions",
    "ik_coefficients",
    "inverse_kinematics",
    "solve_point",
    "TOL_FK",
    "MAX_IK_RATIO",
    "TOL_ROOT_MERGE",
]

#: Largest d3/d2, d4/d2, |r2|/d2 (and d2/d3, d2/d4) for which the IK polynomial's coefficients
#: (~ lengths^4) fit in float64.
MAX_IK_RATIO = 1e70
#: Newton steps on f of the seed's family (kinematics.ik_roots.newton).
_NEWTON_STEPS = 6
#: Solutions with |FK(q) - p| above this times the reach are polished (float64 rounding is ~1e-16).
_TOL_POLISH = 1e-15


def ik_coefficients(design: Design, R: object, z: object) -> np.ndarray:
    """Coefficients (a0, a1, b1, a2, b2) of the IK polynomial f(theta3).

    Parameters
    ----------
    R : array_like, squared distance |OP|^2 = rho^2 + z^2 (unit^2)
    z : array_like, height of P (unit); broadcast with R.

    Returns
    -------
    ndarray, shape (..., 5), unit^4.
    """
    d2, d3, d4, r2 = design.lengths
    R = np.asarray(R, dtype=float)
    z = np.asarray(z, dtype=float)
    K = R - d2**2 - d3**2 - d4**2 - r2**2
    a0 = K**2 + 2 * d4**2 * (d3**2 + r2**2) + 4 * d2**2 * z**2 - 4 * d2**2 * d3**2 - 2 * d2**2 * d4**2
    a1 = -4 * K * d4 * d3 - 8 * d2**2 * d3 * d4
    b1 = -4 * K * d4 * r2
    a2 = np.broadcast_to(2 * d4**2 * (d3**2 - r2**2 - d2**2), a0.shape)
    b2 = np.broadcast_to(4 * d4**2 * d3 * r2, a0.shape)
    return np.stack(np.broadcast_arrays(a0, a1, b1, a2, b2), axis=-1)


_newton = partial(newton, steps=_NEWTON_STEPS, tiny=1e-300)


def _configurations(design: Design, p: np.ndarray, t3: np.ndarray) -> np.ndarray:
    """theta1, theta2 in closed form for each root theta3; p (n, 3), t3 (n, k) -> q (n, k, 3).

    s2 A = -z and c2 A = W = (R - d2^2 - A^2 - v^2) / (2 d2), so theta2 =
    atan2(-z sgn(A), W sgn(A)) needs no division by A; then theta1 =
    atan2(y, x) - atan2(v, u) with u = d2 + c2 A, v = r2 + s3 d4.
    """
    d2, d3, d4, r2 = design.lengths
    x, y, z = p[:, :1], p[:, 1:2], p[:, 2:3]
    R = x**2 + y**2 + z**2
    A = d3 + np.cos(t3) * d4
    v = r2 + np.sin(t3) * d4
    W = (R - d2**2 - A**2 - v**2) / (2 * d2)
    sA = np.where(A < 0, -1.0, 1.0)
    t2 = np.arctan2(-z * sA, W * sA)
    u = d2 + np.cos(t2) * A
    t1 = wrap_angle(np.arctan2(y, x) - np.arctan2(v, u))
    return np.stack([t1, t2, t3], axis=-1)


def _residual(design: Design, q: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """target - FK(q) evaluated in extended precision (np.longdouble), and its norm (float64)."""
    r = target.astype(np.longdouble) - forward_kinematics(design, q.astype(np.longdouble))
    return r.astype(float), np.sqrt(np.sum(r * r, axis=-1)).astype(float)


def _polish(design: Design, q: np.ndarray, p: np.ndarray, used: np.ndarray) -> np.ndarray:
    """Gauss-Newton steps q += pinv(J) (p - FK(q)) on the full FK, kept only where they help.

    The closed form is exact up to the accuracy of theta3; near multiple roots
    (singular points, d3 = d4 with theta3 = pi) that accuracy is ~sqrt(eps),
    and these steps (pseudo-inverse, so singular J is fine) recover it. The
    residual is evaluated in extended precision (mixed-precision iterative
    refinement), and only solutions whose residual is above ``_TOL_POLISH`` times
    the reach take steps (most need none; the certification goes further for the
    few configurations it proves things about, :func:`planning.exact.snap`).
    """
    qq = wrap_angle(np.where(used[..., None], q, 0.0))  # wrapped first: wrapping rounds
    target = np.broadcast_to(p[:, None, :], qq.shape)
    qq, _ = gauss_newton(qq, target, used, lambda q, t: _residual(design, q, t), lambda q: jacobian(design, q),
                         _TOL_POLISH * design.reach)
    outside = (qq < -np.pi) | (qq >= np.pi)  # a step across +-pi (rare)
    qq = np.where(outside, wrap_angle(qq), qq)
    return np.where(used[..., None], qq, np.nan)


def inverse_kinematics(design: Design, point: object) -> IKSolutions:
    """Every IK solution of each point.

    The solutions are computed for the normalised design (d2 = 1) and the point divided by d2:
    the angles do not depend on the scale, and no square of a length overflows. A point farther
    from the origin than the reach (however far, even where its squared norm would overflow)
    has no solution.

    Parameters
    ----------
    design : Design
    point : array_like, shape (..., 3), design unit

    Returns
    -------
    IKSolutions

    Raises
    ------
    InvalidDesignError if d3/d2 or d4/d2 lies outside [1 / MAX_IK_RATIO, MAX_IK_RATIO] or |r2|/d2
    exceeds MAX_IK_RATIO (the polynomial's coefficients, of degree 4 in the lengths, would
    overflow or underflow float64).
    """
    require_design(design)
    p = as_triples("point", point)
    batch = p.shape[:-1]
    d2 = design.d2
    norm = design.normalized()
    if not (max(norm.d3, norm.d4, abs(norm.r2)) <= MAX_IK_RATIO and min(norm.d3, norm.d4) >= 1 / MAX_IK_RATIO):
        raise InvalidDesignError(f"inverse kinematics needs d3/d2 and d4/d2 in [{1 / MAX_IK_RATIO:g}, "
                                 f"{MAX_IK_RATIO:g}] and |r2|/d2 <= {MAX_IK_RATIO:g} (float64), got {design}")
    with np.errstate(over="ignore"):
        p = p.reshape(-1, 3) / d2
    # beyond the reach in one coordinate: unreachable, and kept out of the arithmetic (no overflow)
    near = np.max(np.abs(p), axis=-1, initial=0.0) <= norm.reach * (1 + 1e-9)
    q = np.full(p.shape[:1] + (4, 3), np.nan)
    mult = np.zeros(p.shape[:1] + (4,), dtype=int)
    continuum = np.zeros(p.shape[:1], dtype=bool)
    if np.any(near):
        sol = _solve(norm, p[near])
        q[near], mult[near], continuum[near] = sol.q, sol.multiplicity, sol.continuum
    count = np.count_nonzero(mult, axis=-1)
    return IKSolutions(q=q.reshape(batch + (4, 3)), multiplicity=mult.reshape(batch + (4,)),
                       count=count.reshape(batch), continuum=continuum.reshape(batch))


def _solve(design: Design, p: np.ndarray) -> IKSolutions:
    """IK of points p (n, 3) for the normalised design (:func:`inverse_kinematics`), flat arrays."""
    batch = p.shape[:-1]
    d2, d3, d4, r2 = design.lengths
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    R = np.sum(p**2, axis=-1)
    c = ik_coefficients(design, R, z)
    scale = np.sum(np.abs(c), axis=-1)
    # the leading coefficient (a2 - i b2) / 2 depends on the design only
    if abs(d3**2 - r2**2 - d2**2) + abs(2 * d3 * r2) <= 1e-14 * (d2**2 + d3**2 + r2**2):
        # r2 = 0 and d3 = d2: f has degree < 2 and the companion matrix is undefined.
        raise DegenerateDesignError(
            "inverse kinematics is undefined for r2 = 0 with d3 = d2 (non-generic design); got "
            f"d2={d2}, d3={d3}, r2={r2}"
        )
    t = unit_circle_roots(c, scale, _newton)
    valid = np.isfinite(t)
    q = _configurations(design, p, np.where(valid, t, np.nan))
    q, mult = merge_roots(c, t, q, valid, scale)
    count = np.count_nonzero(mult, axis=-1)
    q = _polish(design, q, p, mult > 0)
    # a root accepted from a flat cluster of f that does not map back to p is spurious
    res = np.linalg.norm(forward_kinematics(design, np.nan_to_num(q)) - p[:, None, :], axis=-1)
    spurious = (mult > 0) & ~(res <= TOL_FK * design.reach)
    if np.any(spurious):
        mult = np.where(spurious, 0, mult)
        q = np.where(spurious[..., None], np.nan, q)
        order = np.argsort(mult == 0, axis=-1, kind="stable")
        mult = np.take_along_axis(mult, order, axis=-1)
        q = np.take_along_axis(q, order[..., None], axis=-2)
        count = np.count_nonzero(mult, axis=-1)
    tiny = 1e-9 * design.reach
    on_axis1 = np.hypot(x, y) < tiny
    on_axis2 = np.any((np.abs(d3 + np.cos(q[..., 2]) * d4) < tiny) & (mult > 0), axis=-1)
    return IKSolutions(
        q=q.reshape(batch + (4, 3)),
        multiplicity=mult.reshape(batch + (4,)),
        count=count.reshape(batch),
        continuum=((on_axis1 | on_axis2) & (count > 0)).reshape(batch),
    )


def solve_point(design: Design, point: object) -> np.ndarray:
    """Distinct IK solutions of one point, shape (n, 3), rad.

    Raises
    ------
    UnreachablePointError
        If the point has no solution (outside the workspace or in a hole).
    """
    require_design(design)
    p = as_triples("point", point)
    if p.shape != (3,):
        raise InvalidInputError(f"point must have shape (3,), got {p.shape}")
    sol = inverse_kinematics(design, p)
    if sol.count == 0:
        raise UnreachablePointError(f"point {p.tolist()} is not reachable by {design}")
    return sol.q[: int(sol.count)]
