"""60-digit kinematics kernels (mpmath) of the two planning models (:mod:`planning.model`).

The end-point proof of the certification (:mod:`planning.endpoints`) needs FK residuals far
more accurate than float64, and the certification of a generic chain needs the Fourier
coefficients of its det(J) exactly (to their final rounding). Both are evaluated here, at
:data:`DIGITS` significant digits, exactly on float64 inputs (``mpf(float)`` is exact):

* the seed's design: the closed-form FK of :mod:`kinematics.forward` (:func:`design_fk`);
* a chain in modified DH form (:class:`kinematics.chains.MDHChain`): the product
  ``base Prod_j Rot(x, alpha_j) Trans(x, d_j) Rot(z, q_j + theta_offset_j) Trans(z, r_j)`` of
  :mod:`kinematics.chains.forward`, the point ``T_3 (point, 1)`` and the Jacobian columns
  ``z_j x (P - o_j)`` (:func:`chain_frames`). The chain is *defined* by its float64 parameters:
  ``cos(alpha_j)`` etc. are computed in 60 digits from the float64 alpha_j.

:func:`chain_det_terms` gives det(J) of a chain as the terms ``A_j cos(k_j . (q2, q3) - phi_j)``
of :class:`kinematics.det_form.DetTerms`: det(J) is a trigonometric polynomial of degree 1 in
q2 and 3 in q3 (:mod:`kinematics.chains.polynomials`), so its 2-D DFT on a 4 x 8 grid is exact
(no aliasing); with 60-digit determinants the coefficients are exact to 1e-50 before their
final rounding to float64. Scalar code: a handful of calls per chain or witness.
"""

from __future__ import annotations

import functools

import mpmath
import mpmath.libmp as _libmp
import numpy as np

from kinematics.det_form import DetTerms

__all__ = ["CTX", "DIGITS", "REL_ERROR", "CHAIN_FREQUENCIES", "exact", "design_fk", "chain_parameters",
           "chain_frames", "chain_det_terms"]

#: Significant digits of the arithmetic.
DIGITS = 60
#: Relative error bound of the FK kernels (a generous margin over 10^-DIGITS times the terms).
REL_ERROR = 1e-50
CTX = mpmath.MPContext()
CTX.dps = DIGITS + 10
#: The frequencies (k2, k3) of a chain's det(J) terms: k2 = 0 with k3 = 0..3, k2 = 1 with k3 = -3..3
#: (the conjugate frequencies are folded in: det is real).
CHAIN_FREQUENCIES = tuple([(0, k) for k in range(4)] + [(1, k) for k in range(-3, 4)])
_GRID_Q2, _GRID_Q3 = 4, 8


def exact(values: object) -> list:
    """The float64 values (exactly) as mpf numbers, flattened."""
    return [CTX.mpf(float(x)) for x in np.asarray(values, dtype=float).ravel()]


@functools.lru_cache(maxsize=4096)
def _cos_sin(x: tuple) -> tuple:
    """(cos x, sin x) of the raw mpf value x (a libmp tuple), rounded as ``CTX.cos_sin`` rounds them: the
    joints a snap has rounded already recur in every later FK, and a cached pair is the same pair."""
    return _libmp.mpf_cos_sin(x, *CTX._prec_rounding)


def _raw(x) -> tuple:
    return x._mpf_ if hasattr(x, "_mpf_") else CTX.convert(x)._mpf_


def design_fk(lengths: tuple, q: list) -> list:
    """FK (kinematics.forward's closed form) of the seed's design; lengths (d2, d3, d4, r2) and q are mpf.

    The libmp operations the mpf operators call, with the context's precision and rounding, in the same
    order: ``A = d3 + c3 d4``, ``u = d2 + c2 A``, ``v = r2 + s3 d4``, ``(c1 u - s1 v, s1 u + c1 v, -s2 A)``
    (the same numbers, without an mpf object per operation)."""
    prec, rnd = CTX._prec_rounding
    add, sub, mul = _libmp.mpf_add, _libmp.mpf_sub, _libmp.mpf_mul
    d2, d3, d4, r2 = (_raw(x) for x in lengths)
    (c1, s1), (c2, s2), (c3, s3) = (_cos_sin(_raw(x)) for x in q)
    A = add(d3, mul(c3, d4, prec, rnd), prec, rnd)
    u = add(d2, mul(c2, A, prec, rnd), prec, rnd)
    v = add(r2, mul(s3, d4, prec, rnd), prec, rnd)
    out = (sub(mul(c1, u, prec, rnd), mul(s1, v, prec, rnd), prec, rnd),
           add(mul(s1, u, prec, rnd), mul(c1, v, prec, rnd), prec, rnd),
           mul(_libmp.mpf_neg(s2, prec, rnd), A, prec, rnd))
    return [CTX.make_mpf(x) for x in out]


def chain_parameters(chain) -> tuple:
    """The 60-digit parameters of an MDHChain: (base R rows, base t, joints (ca, sa, d, r, offset) x 3, point)."""
    base = exact(chain.base)
    R = [base[0:3], base[4:7], base[8:11]]
    t = [base[3], base[7], base[11]]
    joints = []
    for a, d, r, off in zip(exact(chain.alpha), exact(chain.d), exact(chain.r), exact(chain.theta_offset)):
        ca, sa = CTX.cos_sin(a)
        joints.append((ca, sa, d, r, off))
    return R, t, joints, exact(chain.point)


def _matmul(A: list, B: list) -> list:
    return [[A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)] for i in range(3)]


def _apply(A: list, v: list) -> list:
    return [A[i][0] * v[0] + A[i][1] * v[1] + A[i][2] * v[2] for i in range(3)]


def chain_frames(params: tuple, q: list) -> tuple[list, list, list]:
    """(axes z_j, origins o_j of frames 1..3, point P), each a list of mpf triples, at the mpf configuration q."""
    R, t, joints, point = params
    axes, origins = [], []
    for (ca, sa, d, r, off), qj in zip(joints, q):
        ct, st = CTX.cos_sin(qj + off)
        Rj = [[ct, -st, 0], [ca * st, ca * ct, -sa], [sa * st, sa * ct, ca]]
        tj = [d, -sa * r, ca * r]
        t = [a + b for a, b in zip(t, _apply(R, tj))]
        R = _matmul(R, Rj)
        axes.append([R[0][2], R[1][2], R[2][2]])
        origins.append(t)
    p = [a + b for a, b in zip(_apply(R, point), t)]
    return axes, origins, p


def chain_jacobian(params: tuple, q: list) -> list:
    """J (3 x 3 nested list of mpf), column j = z_j x (P - o_j)."""
    axes, origins, p = chain_frames(params, q)
    cols = []
    for z, o in zip(axes, origins):
        w = [a - b for a, b in zip(p, o)]
        cols.append([z[1] * w[2] - z[2] * w[1], z[2] * w[0] - z[0] * w[2], z[0] * w[1] - z[1] * w[0]])
    return [[cols[j][i] for j in range(3)] for i in range(3)]


def _det3(J: list):
    return (J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0])
            + J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]))


def _joint(joint: tuple, qj) -> tuple[list, list]:
    """(R_j, t_j) of Rot(x, alpha) Trans(x, d) Rot(z, qj + offset) Trans(z, r)."""
    ca, sa, d, r, off = joint
    ct, st = CTX.cos_sin(qj + off)
    return [[ct, -st, 0], [ca * st, ca * ct, -sa], [sa * st, sa * ct, ca]], [d, -sa * r, ca * r]


def _then(pose: tuple, joint: tuple, qj) -> tuple[list, list]:
    R, t = pose
    Rj, tj = _joint(joint, qj)
    return _matmul(R, Rj), [a + b for a, b in zip(t, _apply(R, tj))]


@functools.lru_cache(maxsize=1)
def _dft_grid() -> tuple[list, list, dict, dict]:
    """The grid angles q2s, q3s of :func:`chain_det_terms` and the factors e^(-i k q) of its DFT (60 digits; the
    same for every chain, so computed once)."""
    q2s = [2 * CTX.pi * a / _GRID_Q2 for a in range(_GRID_Q2)]
    q3s = [2 * CTX.pi * b / _GRID_Q3 for b in range(_GRID_Q3)]
    e2 = {(k, a): CTX.expj(-k * q2) for k in (0, 1) for a, q2 in enumerate(q2s)}
    e3 = {(k, b): CTX.expj(-k * q3) for k in range(-3, 4) for b, q3 in enumerate(q3s)}
    return q2s, q3s, e2, e3


def chain_det_terms(chain) -> DetTerms:
    """det(J)(q2, q3) of an MDHChain as DetTerms over :data:`CHAIN_FREQUENCIES` (module docstring).

    C_k = mean over the grid of det e^(-i k . q); det = sum over k in CHAIN_FREQUENCIES of
    w_k |C_k| cos(k . q + arg C_k), w = 1 for k = (0, 0) and 2 otherwise (Hermitian pairs).
    det(J) does not depend on q1 nor on the base pose (a rigid motion of the whole chain), so the
    grid has q1 = 0 and the identity base; frames 1 and 2 are shared along the grid's rows.
    """
    R, t, joints, point = chain_parameters(chain)
    zero, one = CTX.mpf(0), CTX.mpf(1)
    identity = ([[one, zero, zero], [zero, one, zero], [zero, zero, one]], [zero, zero, zero])
    frame1 = _then(identity, joints[0], zero)
    q2s, q3s, e2, e3 = _dft_grid()
    grid = []
    for q2 in q2s:
        frame2 = _then(frame1, joints[1], q2)
        for q3 in q3s:
            frame3 = _then(frame2, joints[2], q3)
            p = [a + b for a, b in zip(_apply(frame3[0], point), frame3[1])]
            cols = []
            for Rf, o in (frame1, frame2, frame3):
                z, w = [Rf[0][2], Rf[1][2], Rf[2][2]], [a - b for a, b in zip(p, o)]
                cols.append([z[1] * w[2] - z[2] * w[1], z[2] * w[0] - z[0] * w[2], z[0] * w[1] - z[1] * w[0]])
            grid.append((q2, q3, _det3([[cols[j][i] for j in range(3)] for i in range(3)])))
    amp, phase = [], []
    n = _GRID_Q2 * _GRID_Q3
    # D e^(-i k2 q2) once per grid point and k2 (the product (D e2) e3 of every frequency, in that order)
    de2 = {k2: [D * e2[k2, i // _GRID_Q3] for i, (_, _, D) in enumerate(grid)] for k2 in (0, 1)}
    for k2, k3 in CHAIN_FREQUENCIES:
        C = sum(x * e3[k3, i % _GRID_Q3] for i, x in enumerate(de2[k2])) / n
        w = 1 if (k2, k3) == (0, 0) else 2
        amp.append(float(w * abs(C)))
        phase.append(float(-CTX.arg(C)) if C != 0 else 0.0)
    return DetTerms(np.array(amp), np.array(CHAIN_FREQUENCIES, dtype=float), np.array(phase))
