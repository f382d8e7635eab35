"""The proof that one straight joint segment follows a task path on one nonsingular branch.

A segment is ``q(t) = a + t (b - a)`` tracking ``p(s_a + t (s_b - s_a))``, t in [0, 1]. It is *certified*
when, for every t, (i) ``s det J(q(t)) > 0`` (``s`` the branch's sign), (ii) the tracking error
``e(t) = FK(q(t)) - p(s(t))`` satisfies ``|e(t)| <= eta`` with ``eta <= tol``, and (iii) the
Newton-Kantorovich condition ``h = beta^2 L eta <= H_MAX`` holds, ``beta >= ||J(q(t))^-1||`` and ``L``
the Lipschitz constant of J (:meth:`planning.model.PlanningModel.jacobian_lipschitz`). The bounds:

(i)  :func:`planning.certify.certify_segments`: det(J) is a trigonometric polynomial with
     ``|f''| <= M2`` along the segment (:func:`kinematics.det_form.derivative_bound`), so
     ``s det >= min(s f(0), s f(1)) - M2 tau^2 / 8`` on a sub-interval of length tau (bisected until
     positive); it also gives the rigorous lower bound ``D`` of ``|det|`` on the segment.
(ii) ``e'' = D^2 FK[dq, dq] - p'' ds^2`` with ``|D^2 FK[h, h]| <= L |h|^2`` (J is L-Lipschitz) and
     ``|p''| <= P2`` (:meth:`planning.task_paths.TaskPath.accel_bound`), and the linear interpolation
     error of a C^2 vector function over an interval of length tau is at most ``tau^2 sup |e''| / 8``;
     with e evaluated at the n + 1 points t = i / n (n = PIECES),
     ``|e(t)| <= max_i |e(i / n)| + (L |dq|^2 + P2 ds^2) / (8 n^2)`` (+ a rounding allowance).
(iii) ``sigma_min(J) = |det J| / (sigma_1 sigma_2) >= 2 |det J| / |J|_F^2`` (sigma_1 sigma_2 <=
     (sigma_1^2 + sigma_2^2) / 2 <= |J|_F^2 / 2) and, the difference of two 3x3 matrices having
     ``|.|_F <= sqrt(3) |.|_2``, ``|J(q(t))|_F <= S = max(|J(a)|_F, |J(b)|_F) + sqrt(3) L |dq| / 2``, hence
     ``beta = S^2 / (2 D)``.

What (iii) proves: for each t there is exactly one exact solution x(t) of FK(x) = p(s(t)) within
``r(t) = (1 - sqrt(1 - 2h)) / (beta L) <= 2 beta eta`` of q(t), and no other within
``(1 + sqrt(1 - 2h)) / (beta L)``; x(t) is continuous (implicit function theorem: J is invertible on
the small ball) and so, starting from the exact IK solution near a, it is *the* continuous branch
(unique: the branch of a non-redundant arm through a regular point is unique); it ends at the exact
solution near b. Chained over all segments this certifies the branch from the start to the end IK
solution, nonsingular all along (|det J| >= D at q(t), and x(t) is within r(t) of q(t)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .certify import certify_segments

__all__ = ["LinkBounds", "certify_links", "H_MAX"]

#: Largest Kantorovich number h = beta^2 L eta accepted (h < 1/2 is the theorem's condition).
H_MAX = 0.25
#: Relative rounding allowance of a float64 FK residual (times (1 + max |q|) times the sum of the lengths).
FK_ROUNDING = 1e-13
#: The error bound samples each segment at PIECES + 1 equally spaced points (module docstring, (ii)).
PIECES = 4
#: Bisection levels of the det(J) bound per segment before the segment is refined instead.
DET_DEPTH = 6


@dataclass(frozen=True)
class LinkBounds:
    """Per-segment outcome of :func:`certify_links`; every field has shape (m,).

    certified : (i), (ii), (iii) all hold
    det_lower : rigorous lower bound of s det J on the segment (-inf if (i) failed)
    error : rigorous upper bound of |FK(q(t)) - p(s(t))| on the segment (length unit)
    kantorovich : h = beta^2 L error (inf if (i) failed)
    crossing : s det <= 0 at a point of the straight segment (not of the exact branch)
    """

    certified: np.ndarray
    det_lower: np.ndarray
    error: np.ndarray
    kantorovich: np.ndarray
    crossing: np.ndarray


def certify_links(model, path_point, path_accel, a: np.ndarray, b: np.ndarray, sa: np.ndarray, sb: np.ndarray,
                  sign: np.ndarray, tol: float, *, pa: np.ndarray | None = None,
                  pb: np.ndarray | None = None) -> LinkBounds:
    """Certify the segments a_i -> b_i (rad, (m, 3)) tracking p on [sa_i, sb_i] with sign_i (module docstring).

    model : planning model (normalised); path_point(s) -> (n, 3) and path_accel(s0, s1) -> (n,) in the
    model's unit; tol : the largest tracking error accepted (model unit); pa, pb : p(sa), p(sb) if known.
    """
    m = a.shape[0]
    if m == 0:
        empty = np.zeros(0)
        return LinkBounds(np.zeros(0, dtype=bool), empty, empty, empty, np.zeros(0, dtype=bool))
    L = model.jacobian_lipschitz()
    pa = path_point(sa) if pa is None else pa
    pb = path_point(sb) if pb is None else pb
    dq = b - a
    ds = sb - sa
    qmax = np.maximum(np.abs(a).max(axis=1), np.abs(b).max(axis=1))
    t = np.arange(PIECES + 1) / PIECES
    pts = np.concatenate([pa, path_point(np.outer(t[1:-1], ds).ravel() + np.tile(sa, PIECES - 1)), pb])
    fk = model.forward(np.concatenate([a, (a + t[1:-1, None, None] * dq).reshape(-1, 3), b]))
    e_nodes = np.linalg.norm(fk - pts, axis=1).reshape(PIECES + 1, m).max(axis=0)
    step2 = np.einsum("ij,ij->i", dq, dq)
    with np.errstate(invalid="ignore", over="ignore"):
        error = (e_nodes + (L * step2 + path_accel(sa, sb) * ds * ds) / (8.0 * PIECES * PIECES)
                 + FK_ROUNDING * (1.0 + qmax) * model.length_sum) * (1 + 1e-12)
    cert = np.zeros(m, dtype=bool)
    det_lower = np.full(m, -np.inf)
    crossing = np.zeros(m, dtype=bool)
    kant = np.full(m, np.inf)
    try_det = (error <= tol) & np.isin(sign, (-1.0, 1.0))
    if np.any(try_det):
        i = np.flatnonzero(try_det)
        seg = certify_segments(model, a[i], b[i], sign[i], max_depth=DET_DEPTH, max_work=64 * i.size + 64)
        det_lower[i] = seg.lower_bound
        crossing[i] = seg.crossing
        J = model.jacobian(np.concatenate([a[i], b[i]]))
        fro = np.sqrt(np.einsum("nij,nij->n", J, J))
        S = np.maximum(fro[: i.size], fro[i.size:]) * (1 + 1e-12) + 0.5 * np.sqrt(3.0) * L * np.sqrt(step2[i])
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            beta = np.where(seg.certified, 0.5 * S * S / seg.lower_bound, np.inf)
            kant[i] = beta * beta * L * error[i]
        cert[i] = seg.certified & (kant[i] <= H_MAX)
    return LinkBounds(certified=cert, det_lower=det_lower, error=error, kantorovich=kant, crossing=crossing)
