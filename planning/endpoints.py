"""The end-point proof of a posture change: two distinct exact IK solutions of one point.

"Two distinct IK solutions of one point" is proven, not read off a
tolerance: near a singularity, a configuration moved by 1e-6 rad along the
null direction of J reaches the same point to 1e-11, so |FK(a) - FK(b)| small
and |a - b| > 1e-6 do not make a and b two solutions. With ``p`` the target
(the exact FK of the start), each end q gets a Newton-Kantorovich radius:
``beta = 1 / sigma_min(J(q))``, ``eta >= |J(q)^-1 (FK(q) - p)|`` (the Newton
step, with the residual in 60-digit arithmetic, :mod:`planning.exact`), ``L``
a Lipschitz constant of J (:func:`jacobian_lipschitz`); if
``h = beta L eta <= 1/2`` an exact solution of FK = p lies within
``r = 2 eta`` of q (:func:`end_radius`). For a goal snapped onto the start's
point (:func:`planning.exact.snap`), eta is about the float64 rounding of the
goal, ~1e-16 rad, so ends with sigma_min(J) down to ~1e-13 are proven; a goal
that is only an IK solution of the rounded point has eta ~ beta 1e-16 and
needs sigma_min(J) above ~1e-8. The ends are distinct solutions when
their distance modulo 2 pi exceeds ``r_start + r_goal`` (and ``TOL_DISTINCT``),
and the short segments from each exact solution to its end keep the sign of
det(J) when ``|det(q)| > M1 r`` (``M1`` bounds the gradient of det,
:func:`kinematics.det_form.gradient_constant`): the path, extended by them, is
then an exact nonsingular posture change (:func:`distinct_solutions`).
"""

from __future__ import annotations

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.det_form import gradient_constant

from .exact import REL_ERROR, residual_exact
from .model import as_model

__all__ = ["TOL_DISTINCT", "distinct_solutions", "end_radius", "jacobian_lipschitz"]

#: Two configurations closer than this (rad, Euclidean modulo 2 pi) are the same solution.
TOL_DISTINCT = 1e-6
_UNIT_ROUNDOFF = np.finfo(float).eps / 2


def jacobian_lipschitz(design: object) -> float:
    """L with ||J(x) - J(y)|| <= L |x - y| (2-norms, rad), everywhere, for a Design or a chain
    (the model's bound: :meth:`planning.model.DesignModel.jacobian_lipschitz`,
    :meth:`planning.mdh_model.ChainModel.jacobian_lipschitz`)."""
    return as_model(design).jacobian_lipschitz()


def end_radius(design: object, q: object, reference: object) -> np.ndarray:
    """Newton-Kantorovich radius (rad) of a ball around q holding an exact solution of FK = FK(reference).

    Parameters
    ----------
    q, reference : array_like (..., 3), float64 configurations, rad (broadcast)

    Returns
    -------
    ndarray (...): ``2 eta`` where ``h = beta L eta <= 1/2`` (module docstring),
    ``inf`` where the theorem does not apply (J too close to singular for the residual).

    ``F = FK(q) - FK(reference)`` is evaluated in 60-digit arithmetic (:mod:`planning.exact`).
    ``x ~ J^-1 F`` is solved in float64 and refined with the residual ``F - J x`` in
    ``np.longdouble``; then ``|J^-1 F| <= |x| + beta |F - J x|``, the latter bounded by its
    computed value plus the rounding of the extended Jacobian and of F.
    """
    model = as_model(design)
    q = np.asarray(q, dtype=float)
    ref = np.broadcast_to(np.asarray(reference, dtype=float), q.shape)
    J, J_ext = model.proof_jacobians(q)
    sv = np.linalg.svd(J, compute_uv=False)  # (..., 3), descending
    J_norm = np.linalg.norm(J, axis=(-2, -1))
    # sigma_min of the true J: lowered by the SVD's rounding and by |J - J64| (a few ulps of J)
    smin = sv[..., -1] - 32 * _UNIT_ROUNDOFF * J_norm
    beta = np.where(smin > 0, 1.0 / np.where(smin > 0, smin, 1.0), np.inf)
    F = residual_exact(model, q, ref)
    u_ext = float(np.finfo(np.longdouble).eps) / 2
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        J_inv = np.linalg.pinv(J, rcond=0.0)  # finite even where J is singular (beta is inf there)
        x = np.einsum("...ij,...j->...i", J_inv, F)
        for _ in range(2):
            r = F.astype(np.longdouble) - np.einsum("...ij,...j->...i", J_ext, x.astype(np.longdouble))
            x = x + np.einsum("...ij,...j->...i", J_inv, r.astype(float))
        r = F.astype(np.longdouble) - np.einsum("...ij,...j->...i", J_ext, x.astype(np.longdouble))
        r_norm = np.sqrt(np.sum(r * r, axis=-1)).astype(float)
        x_norm = np.linalg.norm(x, axis=-1)
        lengths = model.length_sum
        bound_r = (r_norm * (1 + 1e-3) + 64 * u_ext * J_norm * x_norm
                   + 4 * _UNIT_ROUNDOFF * np.linalg.norm(F, axis=-1) + REL_ERROR * lengths)
        eta = x_norm + beta * bound_r
        ok = np.isfinite(eta) & (beta * model.jacobian_lipschitz() * eta <= 0.5)
    return np.where(ok, 2.0 * eta, np.inf)


def distinct_solutions(design: object, start: np.ndarray, goal: np.ndarray) -> tuple[bool, np.ndarray, float]:
    """Are start and goal (3,) proven to lie next to two different exact solutions of FK = FK(start)?

    Returns
    -------
    (distinct, radii (2,) rad, separation rad): ``distinct`` when both Newton-Kantorovich radii are
    finite, the distance modulo 2 pi exceeds ``max(TOL_DISTINCT, r_start + r_goal)`` and
    ``|det(q)| > M1 r`` at each end (module docstring).
    """
    model = as_model(design)
    ends = np.stack([start, goal])
    radii = end_radius(model, ends, ends[0])
    d_end = model.det(ends)
    separation = float(np.linalg.norm(wrap_angle(ends[1] - ends[0])))
    distinct = bool(np.all(np.isfinite(radii)) and separation > max(TOL_DISTINCT, float(radii.sum()))
                    and np.all(np.abs(d_end) > gradient_constant(model.terms) * radii))
    return distinct, radii, separation
