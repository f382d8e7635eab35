"""Forward kinematics in 60-digit decimal arithmetic, for the end-point proof of the certification.

:func:`planning.certify.certify_path` proves that the two ends of a path are
distinct *exact* IK solutions of one point with a Newton-Kantorovich argument
(:func:`planning.certify.end_radius`), which needs the residual
``FK(goal) - FK(start)`` of two float64 configurations far more accurately
than float64 (or ``np.longdouble``) can give it next to a singularity: there
``sigma_min(J)`` is ~1e-9, and the proof needs the residual's component along
the weak direction to ~1e-25. Here FK is evaluated with Python's
:mod:`decimal` at :data:`DIGITS` significant digits (sine and cosine by their
Taylor series after reduction modulo 2 pi), with an error below 1e-50 times
the lengths, exactly on the float64 inputs (``Decimal(float)`` is exact).

:func:`snap` moves a configuration onto the exact solution of FK = FK(reference)
next to it and rounds it to float64 one joint at a time (re-solving the others
after each rounding), so that the rounding error left in the weak direction
of J is as small as float64 allows. Scalar code: a handful of calls per
witness (about a millisecond each).
"""

from __future__ import annotations

from decimal import Decimal, localcontext

import numpy as np

from kinematics import Design, jacobian

__all__ = ["DIGITS", "fk_exact", "residual_exact", "snap"]

#: Significant digits of the decimal arithmetic.
DIGITS = 60
#: Relative error bound of :func:`fk_exact` (a generous margin over 10^-DIGITS times the terms).
REL_ERROR = 1e-50


def _pi() -> Decimal:
    """pi to DIGITS + 12 digits (the decimal module's recipe)."""
    with localcontext() as ctx:
        ctx.prec = DIGITS + 12
        three = Decimal(3)
        lasts, t, s, n, na, d, da = 0, three, 3, 1, 0, 0, 24
        while s != lasts:
            lasts = s
            n, na = n + na, na + 8
            d, da = d + da, da + 32
            t = (t * n) / d
            s += t
        return +s


_PI = _pi()
_TWO_PI = 2 * _PI
#: A Taylor term below this no longer changes a DIGITS-digit sine or cosine.
_NEGLIGIBLE = Decimal(10) ** -(DIGITS + 8)


def _sin_cos(x: Decimal) -> tuple[Decimal, Decimal]:
    """sin x, cos x by their Taylor series after reduction to [-pi, pi]."""
    with localcontext() as ctx:
        ctx.prec = DIGITS + 10
        k = (x / _TWO_PI).to_integral_value()
        y = x - k * _TWO_PI
        y2 = y * y
        s, c = y, Decimal(1)
        term_s, term_c = y, Decimal(1)
        i = 1
        while True:
            term_c = -term_c * y2 / ((2 * i - 1) * (2 * i))
            term_s = -term_s * y2 / ((2 * i) * (2 * i + 1))
            if max(abs(term_c), abs(term_s)) < _NEGLIGIBLE:
                break
            c += term_c
            s += term_s
            i += 1
        return +s, +c


def _fk(lengths: tuple[Decimal, ...], q: list[Decimal]) -> list[Decimal]:
    d2, d3, d4, r2 = lengths
    s1, c1 = _sin_cos(q[0])
    s2, c2 = _sin_cos(q[1])
    s3, c3 = _sin_cos(q[2])
    with localcontext() as ctx:
        ctx.prec = DIGITS + 10
        A = d3 + c3 * d4
        u = d2 + c2 * A
        v = r2 + s3 * d4
        return [c1 * u - s1 * v, s1 * u + c1 * v, -s2 * A]


def _decimals(values: object) -> list[Decimal]:
    """The float64 values (exactly) as Decimals."""
    return [Decimal(float(x)) for x in np.asarray(values, dtype=float).ravel()]


def fk_exact(design: Design, q: object) -> list[Decimal]:
    """FK of the float64 configuration q (rad), shape (3,), as three Decimals (design unit)."""
    return _fk(tuple(_decimals(design.lengths)), _decimals(np.reshape(q, 3)))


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

    Newton steps with the float64 Jacobian and the decimal residual (iterative refinement:
    each gains ~1/(kappa eps)) reach the exact solution next to q; theta3, theta2 and
    theta1 are then rounded to float64 in turn, the joints not yet rounded re-solved
    (least squares) after each. q must be close to a solution (e.g. an IK solution of the
    reference's point); a step that does not reduce the residual ends the refinement.
    """
    L = tuple(_decimals(design.lengths))
    target = fk_exact(design, reference)
    x = _decimals(np.reshape(q, 3))

    def norm(r: list[Decimal]) -> Decimal:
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
                trial[k] = trial[k] + Decimal(float(dq[j]))
            r_t = [t - p for t, p in zip(target, _fk(L, trial))]
            if not norm(r_t) < norm(r):
                return
            x, r = trial, r_t

    refine([0, 1, 2])
    for k, free in ((2, [0, 1]), (1, [0]), (0, [])):
        x[k] = Decimal(float(x[k]))
        if free:
            refine(free)
    return np.array([float(v) for v in x])
