"""The singular set det(J) = 0 of a 3R chain on the (q2, q3) torus, sampled component by component.

det(J) = a(q3) cos q2 + b(q3) sin q2 + c(q3) (kinematics.chains.polynomials: degree 1 in
q2), so for each q3 the singular q2 are ``phi +- arccos(-c / N)``, phi = atan2(b, a),
N = sqrt(a^2 + b^2), real where D = (N^2 - c^2) / (N^2 + c^2) >= 0. On a grid of q3:

* the vector (a, b, c) is normalised and its sign flipped where it passes through
  zero between two samples (a line, below), so a common factor of a, b, c that
  changes sign (the seed's lines d3 + c3 d4 = 0) does not swap the two branches;
  a fast turn of the vector next to a near-line is followed, not flipped;
* q3 where a = b = c = 0 are *lines* q3 = const of the singular set (every q2);
* the roots of D (bisection between samples) are *turning points* where the two
  branches join: each interval of D > 0 between two of them is one closed loop
  (branch + forward, branch - back); without turning points the two branches are
  two loops over the whole circle (or one, twice around, if the sign of (a, b, c)
  is reversed after one turn).

Where |(a, b, c)| has a small minimum (a near-line: axes 2 and 3 nearly parallel) the vector turns
by almost pi within a width w that can be far below the q3 spacing; there the grid gets a cluster
of samples (kinematics.chains.sampled.near_line_grid, the batch's grid), so loops narrower than
the spacing next to a near-line are seen. Limitation: a loop narrower than the spacing elsewhere
is missed; kinematics.chains.aspects detects a missed one by a parity argument and resamples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..angles import circle_angle, wrap_angle
from ..validation import as_integer
from .forward import as_mdh
from .boundary import det_coefficients, shoulder_parameters
from .polynomials import DetPolynomial, det_polynomial
from .sampled import near_line_grid

__all__ = ["SingularComponent", "singular_components", "line_order", "merging_lines", "DEFAULT_SAMPLES"]

DEFAULT_SAMPLES = 2048
#: q3 is a line of the singular set where |(a, b, c)| <= this times its maximum over q3.
TOL_LINE = 1e-9
#: A derivative of (a, b, c) in q3 below this times det(J)'s largest Fourier coefficient vanishes on a line (its
#: order, line_order); a line located by golden sections to ~1e-8 rad is still recognised as double.
TOL_LINE_ORDER = 1e-6
#: Two lines merging (merging_lines): a minimum of |(a, b, c)| below TOL_NEAR_LINE times its max, where its
#: derivative is below TOL_MERGING times det(J)'s largest Fourier coefficient.
TOL_NEAR_LINE = 1e-7
TOL_MERGING = 1e-4
_BISECTION_STEPS = 60
_GOLDEN_STEPS = 60
#: A sample of q3 closer than this (rad) to a line is on it ((a, b, c) is rounding noise there).
TOL_ON_LINE = 1e-8
#: Extra samples next to each turning point of a loop.
_TURN_SAMPLES = 24


@dataclass(frozen=True)
class SingularComponent:
    """One component of det(J) = 0: ``q`` (m, 2) samples (q2, q3) in rad along it, closed (last joins first).

    kind : 'loop' (a closed curve traced through theta2 = phi +- beta) or 'line' (q3 = const, q2 over the circle)
    """

    kind: str
    q: np.ndarray


def _unit(P: DetPolynomial, q3: np.ndarray, lines: list[float] = (),
          after: list[int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (a, b, c) / |(a, b, c)| (..., 3) at q3 and the norms.

    On a sample within TOL_ON_LINE of a line t, (a, b, c) is rounding noise; there the
    vector is its limit (a, b, c) = (q3 - t)^m / m! d^m(a, b, c)/dq3^m (t), m the first order that
    does not vanish (m = 2 where two lines merge, the seed's d3 = d4): (-1)^m d^m/dq3^m (the side
    before the line), or +d^m/dq3^m where ``after`` (per line) names that sample as the first one after it.
    """
    a, b, c = P.theta2_form(q3)
    v = np.stack([a, b, c], axis=-1)
    n = np.linalg.norm(v, axis=-1)
    for k, t in enumerate(lines):
        on = np.flatnonzero(np.abs(circle_angle(q3 - t)) <= TOL_ON_LINE)
        if on.size:
            m, d = line_order(P, t)
            side = np.where(on == (after[k] if after is not None else -1), 1.0, -1.0) ** m
            v[on] = side[:, None] * d[None, :] / np.linalg.norm(d)
    u = np.linalg.norm(v, axis=-1)
    return v / np.where(u == 0, 1.0, u)[..., None], n


def line_order(P: DetPolynomial, t: float) -> tuple[int, np.ndarray]:
    """(m, (a, b, c) (3,) of d^m det(J) / dq3^m at q3 = t): the first order m >= 1 that does not vanish
    (above TOL_LINE_ORDER times the largest Fourier coefficient of det(J)) on the line q3 = t."""
    scale = np.abs(P.C).max()
    for m in range(1, 7):
        d = np.array([float(x) for x in P.theta2_form(t, order=m)])
        if np.abs(d).max() > TOL_LINE_ORDER * scale:
            break
    return m, d


def _D(P: DetPolynomial, q3: np.ndarray) -> np.ndarray:
    a, b, c = P.theta2_form(q3)
    N2, c2 = a * a + b * b, c * c
    return (N2 - c2) / np.where(N2 + c2 == 0, 1.0, N2 + c2)


def _branches(nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """q2 of branch + and - for sign-continuous unit vectors nu (..., 3)."""
    phi = np.arctan2(nu[..., 1], nu[..., 0])
    N = np.hypot(nu[..., 0], nu[..., 1])
    beta = np.arccos(np.clip(-nu[..., 2] / np.where(N == 0, 1.0, N), -1.0, 1.0))
    return phi + beta, phi - beta


def _norm_minima(P: DetPolynomial, q3: np.ndarray, norm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q3, |(a, b, c)|) at the local minima of |(a, b, c)| sampled at q3, refined by golden sections."""
    left, right = np.roll(norm, 1), np.roll(norm, -1)
    cols = np.flatnonzero((norm <= left) & (norm <= right))
    lo, hi = q3[cols] - _step(q3)[cols - 1], q3[cols] + _step(q3)[cols]
    g = (np.sqrt(5.0) - 1.0) / 2.0
    fun = lambda t: _unit(P, t)[1]  # noqa: E731
    for _ in range(_GOLDEN_STEPS):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        left_better = fun(x1) < fun(x2)
        hi, lo = np.where(left_better, x2, hi), np.where(left_better, lo, x1)
    t = 0.5 * (lo + hi)
    return t, fun(t)


def _lines(P: DetPolynomial, q3: np.ndarray, norm: np.ndarray) -> list[float]:
    """q3 of the lines: local minima of |(a, b, c)| (_norm_minima), kept if <= TOL_LINE * max."""
    t, value = _norm_minima(P, q3, norm)
    keep = value <= TOL_LINE * norm.max()
    return sorted({float(circle_angle(_polish_line(P, x))) for x in t[keep]})[: q3.size]


def merging_lines(chain: object, samples: int = DEFAULT_SAMPLES) -> bool:
    """Whether two singular lines of ``chain`` merge or nearly do (the seed's node surface d3 = d4).

    There (a, b, c) ~ ((q3 - t)^2 - e) v: a local minimum of |(a, b, c)| at most TOL_NEAR_LINE times its
    maximum where d(a, b, c)/dq3 is below TOL_MERGING times det(J)'s largest coefficient: two lines less
    than ~TOL_MERGING rad apart (e > 0), one double line (e = 0) or none (e < 0) cannot be told apart to
    rounding, and the aspect count differs between them.
    """
    P = det_polynomial(as_mdh(chain))
    q3 = -np.pi + 2 * np.pi * np.arange(samples) / samples
    _, norm = _unit(P, q3)
    t, value = _norm_minima(P, q3, norm)
    slope = np.linalg.norm(np.stack(P.theta2_form(t, order=1), axis=-1), axis=-1)
    return bool(np.any((value <= TOL_NEAR_LINE * norm.max()) & (slope <= TOL_MERGING * np.abs(P.C).max())))


def _polish_line(P: DetPolynomial, t: float) -> float:
    """The line q3 = t refined by Newton's method on d^(m-1)(a, b, c)/dq3^(m-1) = 0 (m: line_order), in least
    squares; golden sections on |(a, b, c)| ~ |q3 - t|^m only place an m-fold line to eps^(1/(2m))."""
    for _ in range(3):
        m, d = line_order(P, t)
        v = np.array([float(x) for x in P.theta2_form(t, order=m - 1)])
        t -= float(np.dot(v, d) / np.dot(d, d))
    return t


def singular_components(chain: object, samples: int = DEFAULT_SAMPLES) -> list[SingularComponent]:
    """Every component of the singular set on the (q2, q3) torus (module docstring), q2 wrapped to [-pi, pi).

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    samples : int >= 64, grid points over q3 (and samples of q2 along a line)
    """
    M = as_integer("samples", samples, minimum=64)
    c = as_mdh(chain)
    P = det_polynomial(c)
    q3 = _grid(c, M)
    M = q3.size
    nu, norm = _unit(P, q3)
    lines = _lines(P, q3, norm)
    # (a, b, c) changes sign only through a zero, a line between samples j - 1 and j; a fast turn of the
    # vector elsewhere (near a line that is not one) is followed, not flipped
    at_line = np.zeros(M, dtype=bool)
    after = [int(np.searchsorted(q3, circle_angle(t), side="right")) % M for t in lines]
    at_line[after] = True
    # a sample on a line (e.g. q3 = 0 or pi of a chain with parallel axes 2 and 3) takes the limit direction
    nu, _ = _unit(P, q3, lines, after)
    line_flip = (np.sum(nu * np.roll(nu, 1, axis=0), axis=-1) < 0) & at_line
    flips = np.where(line_flip, -1.0, 1.0)
    flips[0] = 1.0
    sign = np.cumprod(flips)
    nu = nu * sign[:, None]
    parity = -1.0 if np.count_nonzero(line_flip) % 2 else 1.0  # (a, b, c) after one turn: +-(a, b, c)
    N2, c2 = nu[:, 0] ** 2 + nu[:, 1] ** 2, nu[:, 2] ** 2
    D = (N2 - c2) / np.where(N2 + c2 == 0, 1.0, N2 + c2)  # as _D, with the limit direction on a line
    out: list[SingularComponent] = []
    for t in lines:
        q2 = -np.pi + 2 * np.pi * np.arange(M) / M
        out.append(SingularComponent("line", np.stack([q2, np.full(M, t)], axis=-1)))
    pos = D > 0
    if np.all(pos):
        plus, minus = _branches(nu)
        if parity > 0:
            for br in (plus, minus):
                out.append(SingularComponent("loop", wrap_angle(np.stack([br, q3], axis=-1))))
        else:
            qq = np.concatenate([np.stack([plus, q3], -1), np.stack([minus, q3], -1)])
            out.append(SingularComponent("loop", wrap_angle(qq)))
        return out
    if not np.any(pos):
        return out
    # turning points between samples j and j+1 (cyclic) where the sign of D changes
    j = np.flatnonzero(pos != np.roll(pos, -1))
    lo, hi = q3[j], q3[j] + _step(q3)[j]
    f_lo = D[j]
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        same = np.signbit(_D(P, mid)) == np.signbit(f_lo)
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    turning = dict(zip(j.tolist(), (0.5 * (lo + hi)).tolist()))
    starts = [k for k in j.tolist() if not pos[k]]  # D <= 0 at k, > 0 at k+1: an interval begins
    out += [_interval_loop(P, q3, nu, pos, parity, turning, k, lines) for k in starts]
    return out


def _interval_loop(P: DetPolynomial, q3: np.ndarray, nu: np.ndarray, pos: np.ndarray, parity: float,
                   turning: dict, k: int, lines: list[float]) -> SingularComponent:
    """The loop of singular_components through the interval of q3 where D > 0 that begins after sample k (its
    turning points ``turning``, sign-continuous unit vectors ``nu``, the parity of the lines' flips)."""
    idx, s = [], []
    M = q3.size
    m, factor = (k + 1) % M, 1.0
    while pos[m]:
        idx.append(m)
        s.append(factor)
        if m == M - 1:
            factor *= parity
        m = (m + 1) % M
        if len(idx) > M:
            break
    end = (m - 1) % M
    t_start, t_end = turning[k], turning[end]
    lift = np.unwrap(q3[idx])
    t_start = lift[0] - circle_angle(lift[0] - t_start)
    t_end = lift[-1] + circle_angle(t_end - lift[-1])
    # q2 - phi ~ sqrt(q3 - turning point): extra samples uniform in sqrt next to both turning points
    u = np.linspace(0.0, 1.0, _TURN_SAMPLES + 2)[1:-1] ** 2
    q3_all = np.concatenate([[t_start], t_start + (lift[0] - t_start) * u, lift,
                             t_end + (lift[-1] - t_end) * u[::-1], [t_end]])
    v, _ = _unit(P, q3_all, lines)
    ref = np.concatenate([np.repeat(nu[idx[0]][None] * s[0], _TURN_SAMPLES + 1, axis=0),
                          nu[idx] * np.array(s)[:, None],
                          np.repeat(nu[idx[-1]][None] * s[-1], _TURN_SAMPLES + 1, axis=0)])
    v = v * np.where(np.sum(v * ref, axis=-1) < 0, -1.0, 1.0)[:, None]
    plus, minus = _branches(v)
    plus[0], plus[-1] = _branches(v[[0, -1]])[0]
    q2_path = np.concatenate([plus, minus[-2:0:-1]])
    q3_path = np.concatenate([q3_all, q3_all[-2:0:-1]])
    return SingularComponent("loop", wrap_angle(np.stack([q2_path, q3_path], axis=-1)))


def _step(q3: np.ndarray) -> np.ndarray:
    """The step (rad) from each sample of the sorted cyclic grid q3 to the next."""
    return np.diff(q3, append=q3[0] + 2 * np.pi)


def _grid(c, M: int) -> np.ndarray:
    """q3 samples, sorted in [-pi, pi): M uniform ones, or, where the singular set turns faster than they
    can follow (a near-line), the batch grid with clusters of samples there (kinematics.chains.sampled)."""
    p, off = shoulder_parameters(c)
    grid, need, _ = near_line_grid(det_coefficients(p), M)
    if not need[0]:
        return -np.pi + 2 * np.pi * np.arange(M) / M
    return np.sort(wrap_angle(grid[0] - off[1]))


