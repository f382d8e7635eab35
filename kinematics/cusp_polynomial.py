"""Cusps of many designs at once, as the zeros of one trigonometric cubic per design (no sampling).

The cusp function of :mod:`kinematics.cusps` (normalised design, d2 = 1), with
x = cos(theta2), a = 1 + d3 x, b = r2 x, is

    kappa_sigma(x) = d4 P(x) + sigma d3 R(x)^(3/2),
    P(x) = a^3 + r2^2 (1 + d3 x^3),   R(x) = a^2 + b^2 > 0

(checked against :func:`kinematics.cusps.kappa` in the tests). Along a
singular curve theta3 = phi with (cos phi, sin phi) = sigma (a, b) / sqrt(R),
so x = sin(phi) / G(phi), G = r2 cos(phi) - d3 sin(phi), and sigma = sign(G / r2).
Substituting, r2 kappa_sigma D^3 with D = G / r2 is, for both curves at once,

    H(phi) = d4 (r2 cos^3 phi + d3 sin^3 phi + G(phi)^3) + d3 r2,

a trigonometric polynomial of degree 3 over the whole circle of theta3. The
cusps are its zeros phi with |sin phi| < |G(phi)| (|x| < 1); each gives the
mirror pair theta2 = +-arccos(x), on WS1 (sigma = -1) or WS2 (sigma = +1).
In phi the cusps stay apart where they crowd together in x (|r2| small: a
cluster of width ~|r2| in x is ~|r2|^(1/3) wide in phi).

Method, vectorised over designs: with phi = phi0 + 2 arctan(t) (phi0 + pi the
sample of H of largest magnitude, so that the leading coefficient is large),
(1 + t^2)^3 H is a real sextic in t; the eigenvalues of its companion matrix
are candidate zeros. The candidates with small imaginary part are sorted on
the circle, and H is evaluated at the midpoints between consecutive ones, so
that each arc holds one candidate: a sign change of H over an arc is a zero
(the count trusts the signs of H, not the eigenvalues). Each zero is refined by
safeguarded Newton in phi inside its arc, then theta2 is polished by Newton on
kappa_sigma(cos theta2) (well conditioned where theta2 is near 0 or pi).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CuspRoots", "cusp_roots", "kappa_polynomial", "cusp_trig_cubic"]

#: Eigenvalues t with |Im t| above this (relative to 1 + |t|) are not candidates.
_IMAG_TOL = 1e-6
#: Safeguarded Newton steps in phi (bisection where Newton leaves the bracket), then in theta2.
_NEWTON_STEPS = 12
_POLISH_STEPS = 2
#: Two candidates (complex ones too) this close in phi, or a zero this close (in x) to x = +-1,
#: mark a design whose cusps may change under a tiny relative change of d4 (``CuspRoots.near``).
_NEAR = 1e-3


def kappa_polynomial(x, d3, d4, r2, sigma):
    """kappa_sigma(x) = d4 P(x) + sigma d3 R(x)^(3/2) (module docstring), x = cos(theta2); broadcast."""
    return _kappa_and_slope(x, d3, d4, r2, sigma)[0]


def _kappa_and_slope(x, d3, d4, r2, sigma):
    """kappa_sigma(x) and its derivative in x (from a and b, so that R >= 0 where a ~ 0)."""
    a, b = 1.0 + d3 * x, r2 * x
    P = a * a * a + r2 * r2 * (1.0 + d3 * x * x * x)
    dP = 3.0 * d3 * (a * a + r2 * r2 * x * x)
    R = a * a + b * b
    sR = np.sqrt(R)
    return d4 * P + sigma * d3 * R * sR, d4 * dP + sigma * 3.0 * d3 * sR * (a * d3 + b * r2)


def cusp_trig_cubic(phi, d3, d4, r2):
    """H(phi) and dH/dphi (module docstring); arrays broadcast."""
    c, s = np.cos(phi), np.sin(phi)
    G = r2 * c - d3 * s
    H = d4 * (r2 * (c * c * c) + d3 * (s * s * s) + G * G * G) + d3 * r2
    dH = 3.0 * d4 * (c * s * (d3 * s - r2 * c) - G * G * (r2 * s + d3 * c))
    return H, dH


def _mul(p, q):
    """Product of polynomials with coefficient rows (n, i) and (n, j), lowest degree first."""
    out = np.zeros((p.shape[0], p.shape[1] + q.shape[1] - 1))
    for i in range(p.shape[1]):
        out[:, i:i + q.shape[1]] += p[:, i:i + 1] * q
    return out


def _sextic(phi0, d3, d4, r2):
    """Coefficients (n, 7), lowest first, of (1 + t^2)^3 H(phi0 + 2 arctan t)."""
    c0, s0 = np.cos(phi0), np.sin(phi0)
    Cn = np.stack([c0, -2.0 * s0, -c0], axis=1)  # (1 + t^2) cos(phi)
    Sn = np.stack([s0, 2.0 * c0, -s0], axis=1)   # (1 + t^2) sin(phi)
    Gn = r2[:, None] * Cn - d3[:, None] * Sn
    one = np.zeros((d3.shape[0], 3))
    one[:, 0], one[:, 2] = 1.0, 1.0
    cube = lambda p: _mul(_mul(p, p), p)  # noqa: E731
    return (d4[:, None] * (r2[:, None] * cube(Cn) + d3[:, None] * cube(Sn) + cube(Gn))
            + (d3 * r2)[:, None] * cube(one))


_GRID = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
_GC, _GS = np.cos(_GRID), np.sin(_GRID)


def _H_at_grid(d3, d4, r2):
    """H at the 8 angles of _GRID, shape (n, 8)."""
    D3, R2 = d3[:, None], r2[:, None]
    G = R2 * _GC - D3 * _GS
    return d4[:, None] * (R2 * _GC**3 + D3 * _GS**3 + G * G * G) + (d3 * r2)[:, None]


def _candidates(d3, d4, r2):
    """Candidate zeros of H: phi (n, 6) on [phi0, phi0 + 2 pi) (NaN: none), and the screen."""
    n = d3.shape[0]
    H8 = _H_at_grid(d3, d4, r2)
    phi0 = _GRID[np.argmax(np.abs(H8), axis=1)] - np.pi
    F = _sextic(phi0, d3, d4, r2)
    C = np.zeros((n, 6, 6))
    C[:, np.arange(1, 6), np.arange(5)] = 1.0
    C[:, :, 5] = -F[:, :6] / F[:, 6:7]
    t = np.linalg.eigvals(C)
    with np.errstate(divide="ignore", invalid="ignore"):
        wc = 2.0 * np.arctan(t)  # phi - phi0; complex for a complex t (inf at t = +-i)
    w = wc.real
    real = np.abs(t.imag) <= _IMAG_TOL * (1.0 + np.abs(t))
    # screen: two eigenvalues close together in phi (a complex pair: by its imaginary part) -> near
    with np.errstate(invalid="ignore"):
        gap = np.abs(wc[:, :, None] - wc[:, None, :])
    gap = np.where(np.eye(6, dtype=bool) | np.isnan(gap), np.inf, gap)
    near = gap.min(axis=(1, 2)) < _NEAR
    phi = np.sort(np.where(real, w, np.nan), axis=1) + phi0[:, None]
    return phi, near


@dataclass(frozen=True)
class CuspRoots:
    """Cusps of n designs (normalised, d2 = 1).

    theta2 : ndarray (n, 6), theta2 in [0, pi] of each cusp pair (the mirror cusp is at -theta2);
        NaN in unused slots
    sigma : ndarray (n, 6), -1 (S1, WS1) or +1 (S2, WS2) of each slot (NaN if unused)
    inner, outer : ndarray (n,) int, cusps on WS1 and WS2 (mirror pairs counted twice)
    near : ndarray (n,) bool, two zeros of H close together or a zero close to theta2 in {0, pi}:
        the counts may change within a small relative change of d4 (a screen, not a verdict)
    """

    theta2: np.ndarray
    sigma: np.ndarray
    inner: np.ndarray
    outer: np.ndarray
    near: np.ndarray


def cusp_roots(d3, d4, r2) -> CuspRoots:
    """Every cusp of each normalised design (d2 = 1); 1-D float arrays of one shape, d3, d4 > 0, r2 != 0.

    See the module docstring for the method. Returns :class:`CuspRoots`.
    """
    d3, d4, r2 = (np.asarray(v, dtype=float) for v in (d3, d4, r2))
    phi, near = _candidates(d3, d4, r2)
    k = np.count_nonzero(np.isfinite(phi), axis=1)[:, None]
    j = np.arange(6)[None, :]
    valid = j < k
    # arc j: (L_j, R_j) around candidate j, the ends midway to its neighbours on the circle
    following = np.where(j + 1 < k, np.roll(phi, -1, axis=1), phi[:, :1] + 2.0 * np.pi)
    R = np.where(valid, 0.5 * (phi + following), np.nan)
    prev = np.where(j == 0, np.maximum(k - 1, 0), j - 1)
    L = np.take_along_axis(R, prev, axis=1) - np.where(j == 0, 2.0 * np.pi, 0.0)
    D3, D4, R2 = d3[:, None], d4[:, None], r2[:, None]
    HR = cusp_trig_cubic(R, D3, D4, R2)[0]
    HL = np.take_along_axis(HR, prev, axis=1)  # H is 2 pi periodic
    rows, slots = np.nonzero(valid & (k > 1) & (np.signbit(HL) != np.signbit(HR)))
    zero = _refine_phi(phi[rows, slots], L[rows, slots], R[rows, slots], np.signbit(HL[rows, slots]),
                       d3[rows], d4[rows], r2[rows])
    c, s = np.cos(zero), np.sin(zero)
    G = r2[rows] * c - d3[rows] * s
    x = s / G
    cusp = np.abs(x) < 1.0
    near[rows[np.abs(1.0 - np.abs(x)) < _NEAR]] = True
    rows, slots, x, G = rows[cusp], slots[cusp], x[cusp], G[cusp]
    sigma = np.where(np.signbit(G) == np.signbit(r2[rows]), 1.0, -1.0)
    theta2 = np.full(phi.shape, np.nan)
    branch = np.full(phi.shape, np.nan)
    theta2[rows, slots] = _polish_theta2(np.arccos(x), d3[rows], d4[rows], r2[rows], sigma)
    branch[rows, slots] = sigma
    return CuspRoots(theta2=theta2, sigma=branch, inner=2 * np.count_nonzero(branch == -1.0, axis=1),
                     outer=2 * np.count_nonzero(branch == 1.0, axis=1), near=near)


def _refine_phi(phi, lo, hi, neg_lo, d3, d4, r2):
    """The zero of H in (lo, hi) (H(lo) < 0 iff neg_lo), by safeguarded Newton from phi."""
    phi = np.clip(phi, lo, hi)
    for _ in range(_NEWTON_STEPS):
        if phi.size == 0:
            break
        H, dH = cusp_trig_cubic(phi, d3, d4, r2)
        at_lo = np.signbit(H) == neg_lo  # the end with the sign of H(phi) moves to phi
        lo, hi = np.where(at_lo, phi, lo), np.where(at_lo, hi, phi)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = phi - H / dH
        inside = np.isfinite(step) & (step >= lo) & (step <= hi)
        new = np.where(H == 0.0, phi, np.where(inside, step, 0.5 * (lo + hi)))
        done = np.abs(new - phi) <= 4e-16 * (1.0 + np.abs(phi))
        phi = new
        if np.all(done):
            break
    return phi


def _polish_theta2(theta2, d3, d4, r2, sigma):
    """Newton steps on kappa_sigma(cos theta2) in theta2 that do not increase |kappa|."""
    k, dk = _kappa_and_slope(np.cos(theta2), d3, d4, r2, sigma)
    for _ in range(_POLISH_STEPS):
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.clip(theta2 + k / (np.sin(theta2) * dk), 0.0, np.pi)
        k_new, dk_new = _kappa_and_slope(np.cos(step), d3, d4, r2, sigma)
        better = np.isfinite(step) & (np.abs(k_new) < np.abs(k))
        theta2, k, dk = np.where(better, step, theta2), np.where(better, k_new, k), np.where(better, dk_new, dk)
    return theta2
