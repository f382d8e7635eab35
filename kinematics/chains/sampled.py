"""Pieces of the batch analysis (kinematics.chains.batch) on the sampled singular set of many chains.

Arrays have a leading axis of n chains; theta3 is sampled on S values per chain, the branches
+ and - of det(J) = a cos theta2 + b sin theta2 + c are theta2 = phi +- arccos(-c / N)
(kinematics.chains.batch, module docstring): the branch angles, the turning points (roots of
N^2 - c^2), the check that a candidate singular line is one, the dip test for two zeros closer
than one sample, and the aspect count of disjoint smooth loops.
"""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from .boundary import ik_coefficients_of, margin_numerator, rz, trig_series

__all__ = ["branch_angles", "turning_points", "smallest_norm", "confirmed_lines", "parabola_extremum", "dips", "aspects_of_loops", "near_line_grid", "kappa_margin", "fast_segments", "band_aspects", "even_lines", "TOL_HIDDEN",
           "TOL_LINE_ZERO", "merge_rows"]

_BISECTION_STEPS = 40
#: A local extremum of N^2 - c^2 whose parabola crosses zero or comes within this fraction of the sample
#: may hide a thin loop or a pinch between samples.
TOL_HIDDEN = 0.5
_GOLDEN_STEPS = 32
#: Distance (rad) from a line at which the sign of N^2 - c^2 tells whether the branches cross the line.
_LINE_OFFSET = 1e-5
#: ... and |(a, b, c)| drops below this times its max between them (a zero, up to rounding).
TOL_LINE_ZERO = 1e-7
#: A near-line narrower than this many uniform steps gets a cluster of samples (:func:`near_line_grid`) ...
NEAR_LINE_STEPS = 3.0
#: ... of this many samples, at most at this many near-lines per chain.
NEAR_LINE_SAMPLES = 48
NEAR_LINE_CLUSTERS = 2
#: Sub-samples of a segment where a branch moves fast (:func:`fast_segments`).
SUB_SAMPLES = 12


def branch_angles(nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """theta2 on branches + and - of unit vectors (a, b, c) (..., 3)."""
    phi = np.arctan2(nu[..., 1], nu[..., 0])
    N = np.hypot(nu[..., 0], nu[..., 1])
    beta = np.arccos(np.clip(-nu[..., 2] / np.where(N == 0, 1.0, N), -1.0, 1.0))
    return phi + beta, phi - beta


def turning_points(D: np.ndarray, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """theta3 of the sign change of N^2 - c^2 in [lo, hi] for chains ``rows`` (bisection)."""
    def excess(t):
        a, b, c = (trig_series(D[rows, i], t) for i in range(3))
        return a * a + b * b - c * c
    neg_lo = np.signbit(excess(lo))
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        same = np.signbit(excess(mid)) == neg_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def smallest_norm(D: np.ndarray, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """theta3 in [lo, hi] where |(a, b, c)| of chains ``rows`` is smallest (golden sections on |(a, b, c)|^2)."""
    def size(t):
        return sum(trig_series(D[rows, i], t) ** 2 for i in range(3))
    g = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(_GOLDEN_STEPS):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        left = size(x1) < size(x2)
        hi, lo = np.where(left, x2, hi), np.where(left, lo, x1)
    return 0.5 * (lo + hi)


def confirmed_lines(D: np.ndarray, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                    vmax: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which candidate intervals [lo, hi] of chains ``rows`` hold a zero of |(a, b, c)|, whether the other
    singular branches cross that line (N^2 > c^2 next to it: a line node), and its theta3."""
    if rows.size == 0:
        return np.zeros(0, dtype=bool), np.zeros(0, dtype=bool), np.zeros(0)
    t = smallest_norm(D, rows, lo, hi)

    def size(t):
        return sum(trig_series(D[rows, i], t) ** 2 for i in range(3))

    def excess(t):
        a, b, c = (trig_series(D[rows, i], t) for i in range(3))
        return a * a + b * b - c * c
    # (a, b, c) = (t - t_line) (a', b', c'): the sign of the excess beside the line is that of (a', b', c')'s
    crossed = (excess(t + _LINE_OFFSET) > 0) | (excess(t - _LINE_OFFSET) > 0)
    return np.sqrt(size(t)) <= TOL_LINE_ZERO * vmax[rows], crossed, t


def even_lines(D: np.ndarray, t3: np.ndarray, h: np.ndarray, norm: np.ndarray, small: np.ndarray,
               raw_flip: np.ndarray) -> np.ndarray:
    """(n,) bool: two singular lines merge or nearly do in the chains sampled at t3 (n, S) with steps h (the
    seed's node surface d3 = d4, (a, b, c) ~ ((theta3 - t)^2 - e) v): (a, b, c) vanishes (sampled.TOL_LINE_ZERO)
    without a flip (two lines between the same samples, one double line, or a near-miss), at a minimum of its
    norm (n, S) that is ``small``; ``raw_flip`` (n, S): (a, b, c) turns by more than 90 deg from sample j - 1 to j.
    """
    n = t3.shape[0]
    cand = (norm <= np.roll(norm, 1, axis=1)) & (norm < np.roll(norm, -1, axis=1)) & small & ~raw_flip & ~np.roll(
        raw_flip, -1, axis=1)
    r, j = np.nonzero(cand)
    line, _, _ = confirmed_lines(D, r, t3[r, j] - np.roll(h, 1, axis=1)[r, j], t3[r, j] + h[r, j], norm.max(axis=1))
    return np.bincount(r[line], minlength=n) > 0


def parabola_extremum(y0: np.ndarray, y1: np.ndarray, y2: np.ndarray, h0: np.ndarray, h1: np.ndarray) -> np.ndarray:
    """The extreme value of the parabola through (-h0, y0), (0, y1), (h1, y2) (NaN where it is a line)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        s0, s1 = (y1 - y0) / h0, (y2 - y1) / h1
        c2 = (s1 - s0) / (h0 + h1)
        c1 = (s1 * h0 + s0 * h1) / (h0 + h1)
        return y1 - c1 * c1 / (4 * c2)


def dips(values: np.ndarray, nxt: np.ndarray, inner: np.ndarray, parity: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Chains (n,) with a local minimum of |values| (n, S, 2) on a branch whose parabola through three
    samples (all inside a loop, ``inner`` (n, S)) reaches zero or comes within TOL_HIDDEN of the sample.
    ``nxt``: the next sample along each branch (the seam swaps the branches where ``parity`` is odd);
    ``h`` (n, S): the theta3 step from each sample to the next."""
    prev = np.roll(values, 1, axis=1)
    prev[:, 0] = np.where(parity[:, None], prev[:, 0], prev[:, 0, ::-1])
    s = np.where(np.signbit(values), -1.0, 1.0)
    y0, y1, y2 = s * prev, s * values, s * nxt
    r, j, b = np.nonzero(inner[..., None] & (y1 <= y0) & (y1 <= y2) & (y0 > 0) & (y2 > 0))
    pred = parabola_extremum(y0[r, j, b], y1[r, j, b], y2[r, j, b], np.roll(h, 1, axis=1)[r, j], h[r, j])
    out = np.zeros(values.shape[0], dtype=bool)
    with np.errstate(invalid="ignore"):
        out[r[pred < TOL_HIDDEN * y1[r, j, b]]] = True
    return out




def aspects_of_loops(pos, plus, minus, turning) -> np.ndarray:
    """Aspects (n,) of chains whose singular set is disjoint smooth loops (kinematics.chains.aspects:
    F = 1 + #inessential + max(#essential - 1, 0)). A loop between two turning points has winding
    (Delta theta2 on branch + minus Delta theta2 on branch -) / 2 pi in theta2 and 0 in theta3; without
    turning points the two branches are two loops that wind once in theta3 (both essential)."""
    n, S = pos.shape
    essential = np.where(np.all(pos, axis=1), 2, 0)
    inessential = np.zeros(n, dtype=int)
    if turning is not None:
        rows, cols, at_end, disp = turning
        nxt = np.roll(pos, -1, axis=1)
        C = [np.concatenate([np.zeros((n, 1)), np.cumsum(wrap_angle(np.roll(b, -1, axis=1) - b) * (pos & nxt), axis=1)],
                            axis=1) for b in (plus, minus)]
        order = np.lexsort((cols, rows))
        rows, cols, at_end = rows[order], cols[order], at_end[order]
        disp = [d[order] for d in disp]
        first = np.searchsorted(rows, rows)  # the first turning segment of each row
        last = np.searchsorted(rows, rows, side="right") - 1
        partner = np.where(np.arange(rows.size) < last, np.arange(rows.size) + 1, first)
        starts = np.flatnonzero(~at_end)  # D <= 0 before, > 0 after: a loop begins; its end follows cyclically
        e = partner[starts]
        s1, ce = cols[starts] + 1, cols[e]
        winding = np.zeros(starts.size)
        for b in range(2):
            inside = np.where(s1 <= ce, C[b][rows[starts], ce] - C[b][rows[starts], s1],
                              C[b][rows[starts], S] - C[b][rows[starts], s1] + C[b][rows[starts], ce])
            delta = -disp[b][starts] + inside + disp[b][e]
            winding += delta if b == 0 else -delta
        ess = np.round(winding / (2 * np.pi)) != 0
        np.add.at(essential, rows[starts], ess.astype(int))
        np.add.at(inessential, rows[starts], (~ess).astype(int))
    # an odd number of essential loops means a loop hidden between samples (kinematics.chains.aspects): -1;
    # (the singular set is never empty: no loop at all is a loop hidden between samples too)
    resolved = (essential % 2 == 0) & (essential + inessential > 0)
    return np.where(resolved, 1 + inessential + np.maximum(essential - 1, 0), -1)


def near_line_grid(D: np.ndarray, S: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """theta3 samples (n, S + NEAR_LINE_CLUSTERS * NEAR_LINE_SAMPLES), sorted in [-pi, pi), for the chains whose
    singular set turns faster than the uniform grid of S samples can follow; which chains ``need`` (n,) them;
    and which are ``crowded`` (n,): more near-lines than clusters.

    Where |(a, b, c)| has a small minimum at t* (a near-line: a, b, c almost vanish together, e.g. axes 2 and
    3 almost parallel), (a, b, c)(t) ~ e + (t - t*) d turns by almost pi over a width w = |e| / |d| around t*,
    and the branches theta2 = phi +- arccos(-c / N) sweep with it. With w < NEAR_LINE_STEPS steps, a cluster
    of NEAR_LINE_SAMPLES samples t* + w tan(phi), phi uniform in (-atan(3 h / w), atan(3 h / w)), follows
    that turn in steps of a few degrees. An exact line (|e| <= TOL_LINE_ZERO max |(a, b, c)|) gets no cluster
    (kinematics.chains.batch treats it as a line). Rows that need no cluster are to be sampled on the
    uniform grid -pi + h (j + 1/2), h = 2 pi / S.
    """
    n = D.shape[0]
    h = 2 * np.pi / S
    t3 = np.broadcast_to(-np.pi + h * (np.arange(S) + 0.5), (n, S))
    v = np.stack([trig_series(D[:, i][:, None, :], t3) for i in range(3)], axis=-1)
    norm = np.linalg.norm(v, axis=-1)
    vmax = norm.max(axis=1)
    minima = (norm <= np.roll(norm, 1, axis=1)) & (norm <= np.roll(norm, -1, axis=1))
    key = np.where(minima, norm, np.inf)
    order = np.argsort(key, axis=1)
    C = NEAR_LINE_CLUSTERS
    cols = order[:, :C + 1]
    rows = np.repeat(np.arange(n), C + 1)
    t0 = t3[rows, cols.ravel()]
    ts = smallest_norm(D, rows, t0 - h, t0 + h)
    e = np.stack([trig_series(D[rows, i], ts) for i in range(3)], axis=-1)
    d = np.stack([trig_series(D[rows, i], ts, 1) for i in range(3)], axis=-1)
    en, dn = np.linalg.norm(e, axis=-1), np.linalg.norm(d, axis=-1)
    w = (en / np.where(dn == 0, 1.0, dn)).reshape(n, C + 1)
    ts = ts.reshape(n, C + 1)
    fast = (np.isfinite(np.take_along_axis(key, cols, axis=1)) & (en.reshape(n, C + 1) > TOL_LINE_ZERO * vmax[:, None])
            & (w < NEAR_LINE_STEPS * h))
    need = np.any(fast[:, :C], axis=1)
    crowded = np.all(fast, axis=1)
    # a slot without a near-line of its own doubles the samples of the row's first near-line (interleaved angles)
    first = np.argmax(fast[:, :C], axis=1)
    use = np.where(fast[:, :C], np.arange(C)[None, :], first[:, None])
    tc, wc = np.take_along_axis(ts, use, axis=1), np.take_along_axis(w, use, axis=1)
    wc = np.maximum(wc, 1e-12)
    E = NEAR_LINE_SAMPLES
    frac = (np.arange(E)[None, None, :] + (np.arange(C)[None, :, None] + 1) / (C + 1)) / E
    phi = np.arctan(3 * h / wc)[..., None] * (2 * frac - 1)
    extra = wrap_angle(tc[..., None] + wc[..., None] * np.tan(phi)).reshape(n, C * E)
    grid = np.sort(np.concatenate([t3, extra], axis=1), axis=1)
    return grid, need, crowded


def kappa_margin(p, M, theta2, theta3):
    """(kappa, margin numerator, margin ratio) at (theta2, theta3), each (n, ...)."""
    R, Z = rz(p, theta2, theta3)
    coef = ik_coefficients_of(M, R, Z)
    k = trig_series(coef, theta3, 2)
    m = margin_numerator(coef, theta3)
    a2, b2 = coef[..., 3], coef[..., 4]
    scale = 4 * (a2 * a2 + b2 * b2)  # beta^2 + gamma^2
    return k, m, m / np.where(scale == 0, 1.0, scale)


def fast_segments(p, D, M, segments, t3, h, nu, br, br_next, k, k_next, m, m_next) -> tuple[tuple, np.ndarray]:
    """Sign changes of kappa and of the margin along segments (rows, cols) where a branch moves fast.

    Between samples j and j + 1 of a segment, SUB_SAMPLES more theta3 values (uniform), the unit
    vectors (a, b, c) kept sign-continuous from sample j, both branches; ``br``, ``br_next`` (n, S, 2):
    the branch angles at each sample and at the next one along the branch; k, m and their ``_next``
    likewise. Returns the cusp seeds (rows, theta2, theta3), kappa interpolated linearly between
    sub-samples, and the row of each sign change of the margin.
    """
    rows, cols = segments
    if rows.size == 0:
        return (rows, np.zeros(0), np.zeros(0)), rows
    u = np.arange(1, SUB_SAMPLES + 1) / (SUB_SAMPLES + 1)
    ts = t3[rows, cols][:, None] + h[rows, cols][:, None] * u
    v = np.stack([trig_series(D[rows, i][:, None, :], ts) for i in range(3)], axis=-1)
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    prev = nu[rows, cols]
    for j in range(SUB_SAMPLES):
        v[:, j] *= np.where(np.sum(v[:, j] * prev, axis=-1) < 0, -1.0, 1.0)[:, None]
        prev = v[:, j]
    tp = np.concatenate([t3[rows, cols][:, None], ts, (t3[rows, cols] + h[rows, cols])[:, None]], axis=1)
    pr = p.take(rows)
    seeds, margin_rows = [], []
    for b, t2 in enumerate(branch_angles(v)):
        kb, mb, _ = kappa_margin(pr, M[rows], t2, ts)
        q2 = np.concatenate([br[rows, cols, b][:, None], t2, br_next[rows, cols, b][:, None]], axis=1)
        kp = np.concatenate([k[rows, cols, b][:, None], kb, k_next[rows, cols, b][:, None]], axis=1)
        mp = np.concatenate([m[rows, cols, b][:, None], mb, m_next[rows, cols, b][:, None]], axis=1)
        ri, ji = np.nonzero(np.signbit(kp[:, 1:]) != np.signbit(kp[:, :-1]))
        w = kp[ri, ji] / (kp[ri, ji] - kp[ri, ji + 1])
        seeds.append((rows[ri], q2[ri, ji] + w * wrap_angle(q2[ri, ji + 1] - q2[ri, ji]),
                      tp[ri, ji] + w * (tp[ri, ji + 1] - tp[ri, ji])))
        margin_rows.append(rows[np.nonzero(np.signbit(mp[:, 1:]) != np.signbit(mp[:, :-1]))[0]])
    return tuple(np.concatenate(x) for x in zip(*seeds)), np.concatenate(margin_rows)


def band_aspects(pos: np.ndarray, line_seg: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Aspects (len(rows),) of chains whose singular set is k >= 1 lines theta3 = const (line_seg (n, S): a line
    between samples j and j + 1) and smooth loops and arcs that meet the lines only at their ends; -1 where a
    line and a turning point share a segment.

    The lines cut the torus into k bands (annuli). Each interval of N^2 > c^2 (``pos``) between two events
    (turning points or lines) is, in its band, a closed loop (turning point to turning point), an arc with
    both ends on one line (a line to a turning point) or two arcs across the band (line to line). With
    ``a`` arcs across, ``b`` arcs back to one line and ``l`` loops a band has max(a, 1) + b + l aspects.
    """
    out = np.full(rows.size, -1)
    S = pos.shape[1]
    for i, r in enumerate(rows):
        p, lines = pos[r], line_seg[r]
        first = int(np.flatnonzero(lines)[0])
        if np.any(lines & (p != np.roll(p, -1))):
            continue
        band, opened = 0, "line" if p[(first + 1) % S] else None
        across, back, loops = [0], [0], [0]
        for c in (first + 1 + np.arange(S)) % S:
            nxt = (c + 1) % S
            if lines[c] or p[c] != p[nxt]:
                end = "line" if lines[c] else "turn"
                if p[c]:  # an interval of the singular set ends at this event
                    kind = (opened, end)
                    if kind == ("turn", "turn"):
                        loops[band] += 1
                    elif kind == ("line", "line"):
                        across[band] += 2
                    else:
                        back[band] += 1
                if lines[c]:
                    band += 1
                    for tally in (across, back, loops):
                        tally.append(0)
                opened = end if p[nxt] else None
        # the walk ends on the first line again, after the k bands
        out[i] = sum(max(across[b], 1) + back[b] + loops[b] for b in range(band))
    return out


def split_by(rows: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, list]:
    """(distinct rows, the blocks of ``values`` of each) for ``rows`` sorted."""
    if rows.size == 0:
        return rows, []
    starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
    return rows[starts], np.split(values, starts[1:])


def merge_rows(out: dict, rows: np.ndarray, part: dict, n: int) -> None:
    """Put the counts ``part`` of the chains ``rows`` into ``out`` (n chains; arrays, and lists of cusp points)."""
    for k, v in part.items():
        if k not in out:
            out[k] = np.zeros(n, dtype=v.dtype) if isinstance(v, np.ndarray) else [np.zeros((0, 2))] * n
        if isinstance(v, np.ndarray):
            out[k][rows] = v
        else:
            for i, x in zip(rows, v):
                out[k][i] = x
