"""Forward kinematics in 60-digit arithmetic (mpmath), for the end-point proof of the certification.

:func:`planning.certify.certify_path` proves that the two ends of a path are
distinct *exact* IK solutions of one point with a Newton-Kantorovich argument
(:func:`planning.endpoints.end_radius`), which needs the residual
``FK(goal) - FK(start)`` of two float64 configurations far more accurately
than float64 (or ``np.longdouble``) can give it next to a singularity: there
``sigma_min(J)`` is ~1e-9, and the proof needs the residual's component along
the weak direction to ~1e-25. Here FK (the closed form of
:mod:`kinematics.forward` for a Design, the MDH product for a chain: the kernels of
:mod:`planning.mp_kinematics`, through :mod:`planning.model`) is evaluated at :data:`DIGITS`
significant digits, exactly on the float64 inputs (``mpf(float)`` is exact),
with an error below 1e-50 times the lengths.

:func:`snap` moves a configuration onto the exact solution of FK = FK(reference)
next to it and rounds it to float64 one joint at a time (re-solving the others
after each rounding), so that the rounding error left in the weak direction
of J is as small as float64 allows. Scalar code: a handful of calls per
witness.
"""

from __future__ import annotations

import numpy as np

from .model import as_model
from .mp_kinematics import CTX as _CTX
from .mp_kinematics import DIGITS, REL_ERROR, exact as _exact

__all__ = ["DIGITS", "REL_ERROR", "fk_exact", "residual_exact", "snap"]


def fk_exact(design: object, q: object) -> list:
    """FK of the float64 configuration q (rad), shape (3,), as three mpmath numbers (length unit),
    accurate to :data:`REL_ERROR` times the lengths; ``design`` a Design or a chain (:mod:`planning.model`)."""
    return as_model(design).fk_mp(_exact(np.reshape(q, 3)))


def residual_exact(design: object, q: object, reference: object) -> np.ndarray:
    """FK(q) - FK(reference) for two float64 configurations, shape (..., 3), rounded to float64.

    The rounding to float64 is the only error that matters (relative 2^-53 of the result).
    """
    model = as_model(design)
    qs = np.asarray(q, dtype=float)
    refs = np.broadcast_to(np.asarray(reference, dtype=float), qs.shape)
    flat_q, flat_r = qs.reshape(-1, 3), refs.reshape(-1, 3)
    out = np.empty(flat_q.shape)
    fk: dict[bytes, list] = {}  # a configuration's 60-digit FK, once (a broadcast reference recurs)

    def fk_of(c: np.ndarray) -> list:
        key = c.tobytes()
        if key not in fk:
            fk[key] = model.fk_mp(_exact(c))
        return fk[key]

    for i, (a, b) in enumerate(zip(flat_q, flat_r)):
        out[i] = [float(x - y) for x, y in zip(fk_of(a), fk_of(b))]
    return out.reshape(qs.shape)


def snap(design: object, q: object, reference: object, steps: int = 4) -> np.ndarray:
    """The float64 configuration next to q that best solves FK = FK(reference) exactly, shape (3,), rad.

    Newton steps with the float64 Jacobian and the 60-digit residual (iterative refinement:
    each gains ~1/(kappa eps)) reach the exact solution next to q; theta3, theta2 and
    theta1 are then rounded to float64 in turn, the joints not yet rounded re-solved
    (least squares) after each. q must be close to a solution (e.g. an IK solution of the
    reference's point); a step that does not reduce the residual ends the refinement.
    """
    model = as_model(design)
    target = model.fk_mp(_exact(np.reshape(reference, 3)))
    x = _exact(np.reshape(q, 3))

    def norm(r: list):
        return max(abs(c) for c in r)

    def refine(free: list[int]) -> None:
        nonlocal x
        r = [t - p for t, p in zip(target, model.fk_mp(x))]
        for _ in range(steps):
            if norm(r) == 0:
                return
            J = model.jacobian(np.array([float(v) for v in x]))[:, free]
            dq = np.linalg.lstsq(J, np.array([float(c) for c in r]), rcond=None)[0]
            trial = list(x)
            for j, k in enumerate(free):
                trial[k] = trial[k] + _CTX.mpf(float(dq[j]))
            r_t = [t - p for t, p in zip(target, model.fk_mp(trial))]
            if not norm(r_t) < norm(r):
                return
            x, r = trial, r_t

    refine([0, 1, 2])
    for k, free in ((2, [0, 1]), (1, [0]), (0, [])):
        x[k] = _CTX.mpf(float(x[k]))
        if free:
            refine(free)
    return np.array([float(v) for v in x])
