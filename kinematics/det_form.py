"""det(J) as a trigonometric polynomial, and the bounds on it that the proofs use.

det(J) = d4 * eq. (1) of the paper (:mod:`kinematics.jacobian`). Expanding
eq. (1) with ``c3 s3 = sin(2 theta3) / 2`` and ``c3^2 = (1 + cos(2 theta3)) / 2``:

    det / d4 = d2 d3 s3 + (d2 d4 / 2) sin(2 theta3)
             + c2 [ -d4 r2 / 2 + d3^2 s3 - d3 r2 c3 + (d3 d4 / 2) sin(2 theta3) - (d4 r2 / 2) cos(2 theta3) ],

i.e. ``det / d4 = sum_rows (a cos(m theta3) + b sin(m theta3)) c2^e`` with the five rows
(a, b, m, e) of :func:`fourier_coefficients`, the one source of these coefficients:
:func:`det_from_trig` evaluates them for floats, numpy arrays or CasADi symbols, and
:func:`det_terms` writes them, with ``c2 R cos(m theta3 - phi) = R/2 [cos(theta2 + m theta3 - phi)
+ cos(-theta2 + m theta3 - phi)]``, as

    det(theta2, theta3) = sum_j A_j cos(k_j . (theta2, theta3) - phi_j),   A_j >= 0,

with the eight frequencies k_j in {(0, 1), (0, 2), (+-1, 0), (+-1, 1), (+-1, 2)} (no
constant term, no theta1). Along ``q(t) = a + t Delta`` the frequencies are
``w_j = k_j . Delta``, hence ``|d^n/dt^n det| <= sum_j A_j |w_j|^n`` (:func:`derivative_bound`);
for a unit step ``C2 = sum_j A_j |k_j|^2`` bounds the second derivative
(:func:`second_derivative_constant`) and ``M1 = sum_j A_j |k_j|`` the gradient
(:func:`gradient_constant`). The interpolation error of a C^2 function over an
interval of length tau is at most ``M2 tau^2 / 8``, so a segment whose ends have
``s det >= eps`` keeps the sign s when ``|Delta|^2 < 8 eps / C2`` (:func:`certified_step`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .design import Design
from .errors import InvalidDesignError, InvalidInputError

__all__ = ["DetTerms", "fourier_coefficients", "det_from_trig", "scalar_det", "scalar_det_and_gradient", "det_terms",
           "derivative_bound", "second_derivative_constant", "gradient_constant", "certified_step",
           "rounding_allowance"]

_UNIT_ROUNDOFF = np.finfo(float).eps / 2
#: Smallest sum of amplitudes for which the bounds keep their relative accuracy (far above underflow).
_SMALLEST_SCALE = 1e-200
#: Relative margin on the bounds (they are sums of a few positive float64 terms).
_BOUND_MARGIN = 1e-12


def fourier_coefficients(d2, d3, d4, r2) -> tuple:
    """The rows (a, b, m, e) of ``det / d4 = sum (a cos(m theta3) + b sin(m theta3)) c2^e`` (module docstring).

    The lengths may be floats, numpy arrays or symbols (CasADi): only + and * are used.
    """
    return (
        (0.0, d2 * d3, 1, 0),
        (0.0, d2 * d4 / 2, 2, 0),
        (-d4 * r2 / 2, 0.0, 0, 1),
        (-d3 * r2, d3 * d3, 1, 1),
        (-d4 * r2 / 2, d3 * d4 / 2, 2, 1),
    )


def det_from_trig(d2, d3, d4, r2, c2, c3, s3):
    """det(J) from cos(theta2), cos(theta3), sin(theta3) through :func:`fourier_coefficients`.

    Works for floats, broadcastable numpy arrays (design unit^3) and CasADi expressions alike.
    """
    harmonic = {0: (1.0, 0.0), 1: (c3, s3), 2: (c3 * c3 - s3 * s3, 2.0 * s3 * c3)}
    total = 0.0
    for a, b, m, e in fourier_coefficients(d2, d3, d4, r2):
        cm, sm = harmonic[m]
        term = a * cm + b * sm
        total = total + (c2 * term if e else term)
    return d4 * total


def _harmonics(design: Design) -> tuple[float, ...]:
    """(d4, P coefficients, Q coefficients) with det / d4 = P(theta3) + c2 Q(theta3), each
    ``x0 + x1c c3 + x1s s3 + x2c cos(2 theta3) + x2s sin(2 theta3)``, from :func:`fourier_coefficients`."""
    d2, d3, d4, r2 = design.lengths
    pq = [[0.0] * 5, [0.0] * 5]  # (x0, x1c, x1s, x2c, x2s) for P (e = 0) and Q (e = 1)
    for a, b, m, e in fourier_coefficients(d2, d3, d4, r2):
        row = pq[e]
        if m == 0:
            row[0] += a
        else:
            row[2 * m - 1] += a
            row[2 * m] += b
    return (d4, *pq[0], *pq[1])


def scalar_det(design: Design):
    """A function (theta2, theta3) -> det(J) on Python floats (rad -> design unit^3), for per-state
    callbacks (OMPL) where numpy's call overhead dominates; the same coefficients as :func:`det_from_trig`."""
    d4, p0, p1c, p1s, p2c, p2s, q0, q1c, q1s, q2c, q2s = _harmonics(design)
    cos, sin = math.cos, math.sin

    def det(theta2: float, theta3: float) -> float:
        c3, s3 = cos(theta3), sin(theta3)
        c6, s6 = c3 * c3 - s3 * s3, 2.0 * s3 * c3
        P = p0 + p1c * c3 + p1s * s3 + p2c * c6 + p2s * s6
        Q = q0 + q1c * c3 + q1s * s3 + q2c * c6 + q2s * s6
        return d4 * (P + cos(theta2) * Q)

    return det


def scalar_det_and_gradient(design: Design):
    """A function (theta2, theta3) -> (det, d det / d theta2, d det / d theta3) on Python floats
    (design unit^3, per rad), the scalar companion of :func:`scalar_det`."""
    d4, p0, p1c, p1s, p2c, p2s, q0, q1c, q1s, q2c, q2s = _harmonics(design)
    cos, sin = math.cos, math.sin

    def det_and_gradient(theta2: float, theta3: float) -> tuple[float, float, float]:
        c3, s3 = cos(theta3), sin(theta3)
        c6, s6 = c3 * c3 - s3 * s3, 2.0 * s3 * c3
        c2 = cos(theta2)
        P = p0 + p1c * c3 + p1s * s3 + p2c * c6 + p2s * s6
        Q = q0 + q1c * c3 + q1s * s3 + q2c * c6 + q2s * s6
        dP = -p1c * s3 + p1s * c3 + 2.0 * (p2s * c6 - p2c * s6)
        dQ = -q1c * s3 + q1s * c3 + 2.0 * (q2s * c6 - q2c * s6)
        return d4 * (P + c2 * Q), -d4 * sin(theta2) * Q, d4 * (dP + c2 * dQ)

    return det_and_gradient


class DetTerms(NamedTuple):
    """The polar form ``det = sum_j amplitude_j cos(frequency_j . (theta2, theta3) - phase_j)`` of any det(J).

    amplitude (m,) >= 0 (length unit^3), frequency (m, 2) integer-valued, phase (m,) rad. The bounds
    below take a Design (its :func:`det_terms`) or such terms (e.g. a generic chain's, built by
    :mod:`planning.mdh_model`): they hold for every finite trigonometric polynomial.
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray


def _terms(source: "Design | DetTerms") -> DetTerms:
    return source if isinstance(source, DetTerms) else det_terms(source)


def det_terms(design: Design) -> DetTerms:
    """The polar form of det(J): ``det = sum_j A_j cos(k_j . (theta2, theta3) - phase_j)``.

    Returns
    -------
    amplitude : ndarray (8,), A_j >= 0, design unit^3
    frequency : ndarray (8, 2), integer k_j = (k2, k3) (as floats)
    phase : ndarray (8,), rad

    Raises
    ------
    InvalidDesignError if the amplitudes (products of three lengths) leave float64's range: such a
    design must be normalised first (:meth:`kinematics.Design.normalized`; the planning entry
    points do it).
    """
    d2, d3, d4, r2 = design.lengths
    amp, freq, phase = [], [], []
    for a, b, m, e in fourier_coefficients(d2, d3, d4, r2):
        R, phi = math.hypot(a, b), math.atan2(b, a)
        if e:
            amp += [d4 * R / 2, d4 * R / 2]
            freq += [(1, m), (-1, m)]
            phase += [phi, phi]
        else:
            amp.append(d4 * R)
            freq.append((0, m))
            phase.append(phi)
    amplitude = np.array(amp)
    total = float(amplitude.sum())
    if not (np.isfinite(total) and total >= _SMALLEST_SCALE):
        raise InvalidDesignError(f"det(J) of {design} is out of float64's range (its coefficients sum to {total:.3g}); "
                                 "use the normalised design (d2 = 1)")
    return DetTerms(amplitude, np.array(freq, dtype=float), np.array(phase))


def derivative_bound(design: "Design | DetTerms", delta: object, order: int = 2) -> np.ndarray:
    """sup_t |d^n/dt^n det(a + t delta)| <= sum_j A_j |k_j . delta|^n (for any a).

    Parameters
    ----------
    delta : array_like (..., 2) (theta2, theta3) or (..., 3) (theta1 ignored), rad
    order : n >= 1

    Returns
    -------
    ndarray (...), design unit^3.
    """
    d = np.asarray(delta, dtype=float)
    if d.shape[-1] == 3:
        d = d[..., 1:]
    if d.shape[-1] != 2:
        raise InvalidInputError(f"delta must have shape (..., 2) or (..., 3), got {d.shape}")
    amp, freq, _ = _terms(design)
    w = np.abs(d @ freq.T)  # (..., 8)
    return (w**order) @ amp * (1.0 + _BOUND_MARGIN)


def second_derivative_constant(design: "Design | DetTerms") -> float:
    """C2 = sum_j A_j |k_j|^2: |d^2/dt^2 det(a + t h)| <= C2 |h|^2 (design unit^3 per rad^2)."""
    amp, freq, _ = _terms(design)
    return float(amp @ np.sum(freq**2, axis=1)) * (1.0 + _BOUND_MARGIN)


def gradient_constant(design: "Design | DetTerms") -> float:
    """M1 = sum_j A_j |k_j|: |grad det| <= M1 everywhere (design unit^3 per rad)."""
    amp, freq, _ = _terms(design)
    return float(amp @ np.linalg.norm(freq, axis=1)) * (1.0 + _BOUND_MARGIN)


def certified_step(design: "Design | DetTerms", eps: float) -> float:
    """Largest |Delta| (rad, (theta2, theta3) part) for which a segment whose ends
    have s det >= eps keeps the sign without bisection: sqrt(8 eps / C2)."""
    return float(np.sqrt(8.0 * eps / second_derivative_constant(design)))


def rounding_allowance(design: "Design | DetTerms", qmax: float) -> float:
    """Bound on the float64 error of det_jacobian at a rounded point with |q| <= qmax (design unit^3).

    ``64 u (1 + qmax) (sum_j A_j) (1 + sum_j |k_j|)``, u the unit roundoff: it dominates the
    rounding of the angles (|q| u each, amplified by the gradient) and of the evaluation.
    """
    amp, freq, _ = _terms(design)
    return 64 * _UNIT_ROUNDOFF * (1.0 + qmax) * float(amp.sum()) * (1.0 + float(np.abs(freq).sum()))
