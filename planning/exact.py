"""Forward kinematics in 60-digit arithmetic (mpmath), for the end-point proof of the certification.

:func:`planning.certify.certify_path` proves that the two ends of a path are
distinct *exact* IK solutions of one point with a Newton-Kantorovich argument
(:func:`planning.endpoints.end_radius`), which needs the residual
``FK(goal) - FK(start)`` of two float64 configurations far more accurately
than float64 (or ``np.longdouble``) can give it next to a singularity: there
``sigma_min(J)`` is ~1e-9, and the proof needs the residual's component along
the weak direction to ~1e-25. Here FK (the closed form of
:mod:`kinematics.forward`) is evaluated with :mod:`mpmath` at :data:`DIGITS`
significant digits, exactly on the float64 inputs (``mpf(float)`` is exact),
with an error below 1e-50 times the lengths.

:func:`snap` moves a configuration onto the exact solution of FK = FK(reference)
next to it and rounds it to float64 one joint at a time (re-solving the others
after each rounding), so that the rounding error left in the weak direction
of J is as small as float64 allows. Scalar code: a handful of calls per
witness.
"""

from __future__ import annotations

import mpmath
import numpy as np

from kinematics import Design, jacobian

__all__ = ["DIGITS", "REL_ERROR", "fk_exact", "residual_exact", "snap"]

#: Significant digits of the arithmetic.
DIGITS = 60
#: Relative error bound of :func:`fk_exact` (a generous margin over 10^-DIGITS times the terms).
REL_ERROR = 1e-50
_CTX = mpmath.MPContext()
_CTX.dps = DIGITS + 10


def _fk(lengths: tuple, q: list) -> list:
    """FK (kinematics.forward's closed form) in the context's precision; lengths and q are mpf."""
    d2, d3, d4, r2 = lengths
    (c1, s1), (c2, s2), (c3, s3) = (_CTX.cos_sin(x) for x in q)
    A = d3 + c3 * d4
    u = d2 + c2 * A
    v = r2 + s3 * d4
    return [c1 * u - s1 * v, s1 * u + c1 * v, -s2 * A]


def _exact(values: object) -> list:
    """The float64 values (exactly) as mpf numbers."""
    return [_CTX.mpf(float(x)) for x in np.asarray(values, dtype=float).ravel()]


def fk_exact(design: Design, q: object) -> list:
    """FK of the float64 configuration q (rad), shape (3,), as three mpmath numbers (design unit),
    accurate to :data:`REL_ERROR` times the lengths."""
    return _fk(tuple(_exact(design.lengths)), _exact(np.reshape(q, 3)))


def residual_exact(design: Design, q: object, reference: object) -> np.ndarray:
    """FK(q) - FK(reference) for two float64 configurations, shape (..., 3), rounded to float64.

    The rounding to float64 is the only error that matters (relative 2^-53 of the result).
    """
    qs = np.asarray(q, dtype=float)
    refs = np.broadcast_to(np.asarray(reference, dtype=float), qs.shape)
    flat_q, flat_r = qs.reshape(-1, 3), refs.reshape(-1, 3)
    out = np.empty(flat_q.shape)
    for i, (a, b) in enumerate(zip(flat_q, flat_r)):
        out[i] = [float(x - y) for x, y in zip(fk_exact(design, a), fk_exact(design, b))]
    return out.reshape(qs.shape)


def snap(design: Design, q: object, reference: object, steps: int = 4) -> np.ndarray:
    """The float64 configuration next to q that best solves FK = FK(reference) exactly, shape (3,), rad.

    Newton steps with the float64 Jacobian and the 60-digit residual (iterative refinement:
    each gains ~1/(kappa eps)) reach the exact solution next to q; theta3, theta2 and
    theta1 are then rounded to float64 in turn, the joints not yet rounded re-solved
    (least squares) after each. q must be close to a solution (e.g. an IK solution of the
    reference's point); a step that does not reduce the residual ends the refinement.
    """
    L = tuple(_exact(design.lengths))
    target = fk_exact(design, reference)
    x = _exact(np.reshape(q, 3))

    def norm(r: list):
        return max(abs(c) for c in r)

    def refine(free: list[int]) -> None:
        nonlocal x
        r = [t - p for t, p in zip(target, _fk(L, x))]
        for _ in range(steps):
            if norm(r) == 0:
                return
            J = jacobian(design, np.array([float(v) for v in x]))[:, free]
            dq = np.linalg.lstsq(J, np.array([float(c) for c in r]), rcond=None)[0]
            trial = list(x)
            for j, k in enumerate(free):
                trial[k] = trial[k] + _CTX.mpf(float(dq[j]))
            r_t = [t - p for t, p in zip(target, _fk(L, trial))]
            if not norm(r_t) < norm(r):
                return
            x, r = trial, r_t

    refine([0, 1, 2])
    for k, free in ((2, [0, 1]), (1, [0]), (0, [])):
        x[k] = _CTX.mpf(float(x[k]))
        if free:
            refine(free)
    return np.array([float(v) for v in x])
