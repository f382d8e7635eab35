"""Cusps, nodes and max IKS of many chains at once, vectorised across chains.

The singular set of each chain is sampled on a uniform grid of ``samples`` values of
theta3 (kinematics.chains.boundary): det(J) = a cos theta2 + b sin theta2 + c gives,
where N^2 = a^2 + b^2 > c^2, the two branches theta2 = phi +- arccos(-c / N) (phi =
atan2(b, a)), with (a, b, c) kept sign-continuous from sample to sample as in
kinematics.chains.singular. Each closed loop of the singular set is the cyclic sequence
branch + forward, turning point, branch - backward, turning point. Along it:

* a **cusp** is a sign change of kappa = f'' (a triple IK root);
* a **node** is a transversal crossing of the boundary image with another (or the same)
  piece of the image: there the margin beta^2 + gamma^2 - alpha^2 of the two other IK
  roots changes sign (they become a second double root). Each node is met twice (once
  from each of its two singular configurations), so nodes = sign changes / 2; a tangency
  (a zero without sign change) and a cusp (the margin stays positive) are not nodes;
  a singular line crossed by the two branches adds one line node (kinematics.chains.nodes);
* four IK solutions exist iff there is a cusp or the margin is positive somewhere.

The sign changes are counted between consecutive samples of each branch, and across each
turning point (located by bisection on N^2 - c^2) through the value at the turning point
itself, so a pair of zeros on the two sides of a turning point is not lost. What the grid
can miss is a pair of zeros closer together than one sample step on one branch (just
beyond a transition surface); the benchmark (benchmarks/bench_chains.py) and the tests
compare the counts with :func:`kinematics.chains.analysis.analyse_chain` (2048 samples,
Newton-refined) on seeded random chains.

Singular lines (q3 = const, a = b = c = 0: the image is one point) and crossings of
singular components (grad det(J) = 0) are non-generic: such chains are flagged
``generic = False``; a sign change of kappa next to a line is a crossing, not a cusp.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DegenerateDesignError, InvalidDesignError
from ..validation import as_integer
from .analysis import TOL_POINT_IMAGE
from .aspects import count_aspects
from .boundary import (ShoulderParameters, det_coefficients, det_terms, det_value, ik_coefficients_of, ik_maps,
                       margin_numerator, rz, shoulder_parameters, trig_series)
from .description import MDHChain
from .forward import as_mdh
from .inverse import require_generic_shoulder
from .nodes import nodes_form_a_continuum

__all__ = ["ChainCounts", "analyse_chains", "analyse_mdh_columns", "DEFAULT_BATCH_SAMPLES"]

DEFAULT_BATCH_SAMPLES = 192
#: Four IK solutions where the margin exceeds this fraction of beta^2 + gamma^2 (as kinematics.chains.analysis).
TOL_MARGIN = 1e-9
#: A singular line may pass between two samples where (a, b, c) flips and |(a, b, c)| is below this times its max;
TOL_LINE = 0.2
#: |sin alpha2| and |d2| / length scale below which the elimination of theta2 fails (as chain_inverse).
TOL_SHOULDER = 1e-9
_BISECTION_STEPS = 40
#: Extra samples on each branch between a turning point and its neighbouring sample.
TURN_SAMPLES = 6
#: Chains where a thin loop may hide between samples are counted again with this many samples.
FINE_SAMPLES = 2048
#: A local extremum of N^2 - c^2 whose parabola crosses zero or comes within this fraction of the sample
#: may hide a thin loop or a pinch between samples.
TOL_HIDDEN = 0.5
_GOLDEN_STEPS = 50
#: Distance (rad) from a line at which the sign of N^2 - c^2 tells whether the branches cross the line.
_LINE_OFFSET = 1e-5
#: ... and |(a, b, c)| drops below this times its max between them (a zero, up to rounding).
TOL_LINE_ZERO = 1e-7
#: A crossing of singular components where |grad det(J)| < this times length scale^3 (as analyse_chain).
TOL_GRADIENT = 1e-6


@dataclass(frozen=True)
class ChainCounts:
    """Counts of n chains, arrays (n,); rows with ``error`` set have zero counts.

    cusps : cusp points (triple IK roots); nodes : crossings of the boundary images, -1 where two pieces of
    the image coincide (a continuum of nodes, kinematics.chains.nodes.nodes_form_a_continuum);
    max_iks : 2 or 4; aspects : exact aspect count (kinematics.chains.aspects), 0 where the singular set
    could not be resolved (a loop thinner than 16 x 2048 samples next to a near-singular line); cuspidal : cusps > 0 (numeric verdict); generic : no singular line
    and no crossing of singular components was seen; error : per row None or a one-line reason
    """

    cusps: np.ndarray
    nodes: np.ndarray
    max_iks: np.ndarray
    aspects: np.ndarray
    cuspidal: np.ndarray
    generic: np.ndarray
    error: tuple


def analyse_chains(chains, samples: int = DEFAULT_BATCH_SAMPLES) -> ChainCounts:
    """:func:`analyse_mdh_columns` for a sequence of chains (any convention); a bad chain is an error row."""
    fields, errors = [], []
    for chain in chains:
        try:
            c = as_mdh(chain)
            require_generic_shoulder(c)
            fields.append(shoulder_parameters(c)[0])
            errors.append(None)
        except (DegenerateDesignError, InvalidDesignError) as exc:
            fields.append(None)
            errors.append(str(exc).splitlines()[0])
    ok = [f for f in fields if f is not None]
    idx = np.array([i for i, f in enumerate(fields) if f is not None], dtype=int)
    out = _empty(len(fields), errors)
    if ok:
        p = ShoulderParameters(*(np.concatenate([getattr(f, n) for f in ok]) for n in
                                 ("alpha2", "d2", "r2", "alpha3", "d3", "px", "py", "pz")))
        _fill(out, idx, _counts(p, as_integer("samples", samples, minimum=32)))
    return out


def analyse_mdh_columns(alpha2, d2, r2, alpha3, d3, r3, d4, r4, samples: int = DEFAULT_BATCH_SAMPLES) -> ChainCounts:
    """Counts of the chains of the issue's ``--chains-csv`` columns (1-D arrays, radians, one length unit).

    Modified DH, joint 1 on the base z axis (alpha1 = d1 = r1 = 0), the operation point (d4, 0, r4)
    in frame 3. A row with a non-finite value, or with axes 1 and 2 parallel (sin alpha2 = 0) or
    meeting (d2 = 0), gets an ``error`` and zero counts; the other rows are unaffected.
    """
    cols = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (alpha2, d2, r2, alpha3, d3, r3, d4, r4)]
    cols = np.broadcast_arrays(*cols)
    if cols[0].ndim != 1:
        raise InvalidDesignError(f"the chain columns must be 1-D arrays, got shape {cols[0].shape}")
    a2, dd2, rr2, a3, dd3, rr3, dd4, rr4 = cols
    n = a2.shape[0]
    finite = np.all(np.isfinite(np.stack(cols)), axis=0)
    L = np.where(finite, np.abs(dd2) + np.abs(rr2) + np.abs(dd3) + np.abs(rr3) + np.hypot(dd4, rr4), 0.0)
    errors: list = [None] * n
    for i in np.flatnonzero(~finite):
        errors[i] = "chain parameters must be finite"
    for i in np.flatnonzero(finite & (np.abs(np.sin(a2)) <= TOL_SHOULDER)):
        errors[i] = "axes 1 and 2 are parallel (sin alpha2 = 0): non-generic chain"
    for i in np.flatnonzero(finite & (np.abs(np.sin(a2)) > TOL_SHOULDER) & (np.abs(dd2) <= TOL_SHOULDER * L)):
        errors[i] = "axes 1 and 2 meet (d2 = 0): non-generic chain"
    good = np.array([e is None for e in errors], dtype=bool)
    idx = np.flatnonzero(good)
    out = _empty(n, errors)
    if idx.size:
        p = ShoulderParameters(a2[idx], dd2[idx], rr2[idx], a3[idx], dd3[idx], dd4[idx], np.zeros(idx.size),
                               rr3[idx] + rr4[idx])
        _fill(out, idx, _counts(p, as_integer("samples", samples, minimum=32)))
    return out


def _empty(n: int, errors: list) -> ChainCounts:
    z = np.zeros(n, dtype=int)
    return ChainCounts(cusps=z.copy(), nodes=z.copy(), max_iks=z.copy(), aspects=z.copy(), cuspidal=np.zeros(n, dtype=bool),
                       generic=np.zeros(n, dtype=bool), error=tuple(errors))


def _fill(out: ChainCounts, idx: np.ndarray, counts: dict) -> None:
    for name in ("cusps", "nodes", "max_iks", "aspects", "generic"):
        getattr(out, name)[idx] = counts[name]
    out.cuspidal[idx] = counts["cusps"] > 0


def _branch_angles(nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """theta2 on branches + and - of unit vectors (a, b, c) (..., 3)."""
    phi = np.arctan2(nu[..., 1], nu[..., 0])
    N = np.hypot(nu[..., 0], nu[..., 1])
    beta = np.arccos(np.clip(-nu[..., 2] / np.where(N == 0, 1.0, N), -1.0, 1.0))
    return phi + beta, phi - beta


def _kappa_margin(p, M, theta2, theta3):
    """(kappa, margin numerator, margin ratio) at (theta2, theta3), each (n, ...)."""
    R, Z = rz(p, theta2, theta3)
    coef = ik_coefficients_of(M, R, Z)
    k = trig_series(coef, theta3, 2)
    m = margin_numerator(coef, theta3)
    a2, b2 = coef[..., 3], coef[..., 4]
    scale = 4 * (a2 * a2 + b2 * b2)  # beta^2 + gamma^2
    return k, m, m / np.where(scale == 0, 1.0, scale)


def _turning_points(D: np.ndarray, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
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


def _confirmed_lines(D: np.ndarray, cand: tuple, t3: np.ndarray,
                     vmax: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which candidate segments (rows, cols) hold a zero of |(a, b, c)| (golden sections on |(a, b, c)|^2),
    whether the other singular branches cross that line (N^2 > c^2 next to it: a line node), and its theta3."""
    rows, cols = cand
    if rows.size == 0:
        return np.zeros(0, dtype=bool), np.zeros(0, dtype=bool), np.zeros(0)
    h = t3[0, 1] - t3[0, 0]
    lo, hi = t3[rows, cols] - h, t3[rows, cols] + 2 * h

    def size(t):
        return sum(trig_series(D[rows, i], t) ** 2 for i in range(3))
    g = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(_GOLDEN_STEPS):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        left = size(x1) < size(x2)
        hi, lo = np.where(left, x2, hi), np.where(left, lo, x1)
    t = 0.5 * (lo + hi)

    def excess(t):
        a, b, c = (trig_series(D[rows, i], t) for i in range(3))
        return a * a + b * b - c * c
    # (a, b, c) = (t - t_line) (a', b', c'): the sign of the excess beside the line is that of (a', b', c')'s
    crossed = (excess(t + _LINE_OFFSET) > 0) | (excess(t - _LINE_OFFSET) > 0)
    return np.sqrt(size(t)) <= TOL_LINE_ZERO * vmax[rows], crossed, t


def _dips(values: np.ndarray, nxt: np.ndarray, inner: np.ndarray, parity: np.ndarray) -> np.ndarray:
    """Chains (n,) with a local minimum of |values| (n, S, 2) on a branch whose parabola through three
    samples (all inside a loop, ``inner`` (n, S)) reaches zero or comes within TOL_HIDDEN of the sample.
    ``nxt``: the next sample along each branch (the seam swaps the branches where ``parity`` is odd)."""
    prev = np.roll(values, 1, axis=1)
    prev[:, 0] = np.where(parity[:, None], prev[:, 0], prev[:, 0, ::-1])
    s = np.where(np.signbit(values), -1.0, 1.0)
    y0, y1, y2 = s * prev, s * values, s * nxt
    dip = inner[..., None] & (y1 <= y0) & (y1 <= y2) & (y0 > 0) & (y2 > 0)
    curv = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        pred = np.where(curv > 0, y1 - (y2 - y0) ** 2 / (8 * curv), -np.inf)
    return np.any(dip & (pred < TOL_HIDDEN * y1), axis=(1, 2))


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def _aspects_of_loops(pos, plus, minus, turning) -> np.ndarray:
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
        C = [np.concatenate([np.zeros((n, 1)), np.cumsum(_wrap(np.roll(b, -1, axis=1) - b) * (pos & nxt), axis=1)],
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


def _counts(p: ShoulderParameters, S: int) -> dict:
    """Counts of the chains ``p`` from S samples in theta3 (module docstring)."""
    n = p.n
    # half a step off -pi + 2 pi k / S: the lines theta3 = 0 and pi of chains with parallel axes 2 and 3 (point
    # (d4, 0, r4)) fall between samples, never on one (where (a, b, c) is rounding noise)
    t3 = np.broadcast_to(-np.pi + 2 * np.pi * (np.arange(S) + 0.5) / S, (n, S))
    D = det_coefficients(p)
    M = ik_maps(p)
    v = np.stack(det_terms(p, t3), axis=-1)
    norm = np.linalg.norm(v, axis=-1)
    nu = v / np.where(norm == 0, 1.0, norm)[..., None]
    # raw_flip[:, j]: (a, b, c) turns by more than 90 deg from sample j - 1 to j (j = 0: across the seam)
    raw_flip = np.sum(nu * np.roll(nu, 1, axis=1), axis=-1) < 0
    # a singular line between samples j and j + 1: (a, b, c) flips there and is small on one side
    small = norm <= TOL_LINE * norm.max(axis=1, keepdims=True)
    line_seg = np.roll(raw_flip, -1, axis=1) & (small | np.roll(small, -1, axis=1))
    line_rows = np.nonzero(line_seg)[0]
    is_line, crossed, line_t3 = _confirmed_lines(D, np.nonzero(line_seg), t3, norm.max(axis=1))
    line_crossed = np.zeros_like(line_seg)
    line_crossed[line_seg] = is_line & crossed
    line_seg[line_seg] = is_line
    # (a, b, c) changes sign only through a zero (a line); a fast turn elsewhere is followed, not flipped
    flip = np.roll(line_seg, 1, axis=1)
    flip[:, 0] = False
    nu = nu * np.cumprod(np.where(flip, -1.0, 1.0), axis=1)[..., None]
    parity = np.sum(line_seg, axis=1) % 2 == 0  # even: each branch closes on itself across the seam
    excess = v[..., 0] ** 2 + v[..., 1] ** 2 - v[..., 2] ** 2
    pos = excess > 0
    plus, minus = _branch_angles(nu)
    k = np.empty((n, S, 2))
    m, mr = np.empty_like(k), np.empty_like(k)
    for b, t2 in enumerate((plus, minus)):
        k[..., b], m[..., b], mr[..., b] = _kappa_margin(p, M, t2, t3)
    # next sample along each branch (the seam swaps the branches when the parity is odd)
    swap = ~parity[:, None] & (np.arange(S) == S - 1)[None, :]
    k_next, m_next = np.roll(k, -1, axis=1), np.roll(m, -1, axis=1)
    k_next = np.where(swap[..., None], k_next[..., ::-1], k_next)
    m_next = np.where(swap[..., None], m_next[..., ::-1], m_next)
    pos_next = np.roll(pos, -1, axis=1)
    both = pos & pos_next
    ck = np.sum(both[..., None] & (np.signbit(k) != np.signbit(k_next)) & ~line_seg[..., None], axis=(1, 2))
    cm = np.sum(both[..., None] & (np.signbit(m) != np.signbit(m_next)), axis=(1, 2))
    # across each turning point: from the side sample along both branches, through TURN_SAMPLES extra
    # samples uniform in sqrt(distance) (theta2 - phi ~ sqrt(theta3 - turning point)), to the turning point
    rows, cols = np.nonzero(pos != pos_next)
    if rows.size:
        step = 2 * np.pi / S
        t = _turning_points(D, rows, t3[rows, cols], t3[rows, cols] + step)
        side = np.where(pos[rows, cols], cols, (cols + 1) % S)
        u = (np.arange(TURN_SAMPLES, 0, -1) / (TURN_SAMPLES + 1)) ** 2  # from the side towards the turning point
        t_side = t3[rows, cols] + np.where(pos[rows, cols], 0.0, step)
        tt = np.concatenate([t[:, None] + (t_side - t)[:, None] * u, t[:, None]], axis=1)  # (r, TURN_SAMPLES + 1)
        at = np.stack([trig_series(D[rows, i][:, None, :], tt) for i in range(3)], axis=-1)
        at = at / np.linalg.norm(at, axis=-1, keepdims=True)
        at = at * np.where(np.sum(at * nu[rows, side][:, None, :], axis=-1) < 0, -1.0, 1.0)[..., None]
        pr = p.take(rows)
        seq_k, seq_m = [k[rows, side]], [m[rows, side]]
        turn_disp = []  # per branch: theta2 displacement from the side sample to the turning point
        for b, t2 in enumerate(_branch_angles(at)):
            path = np.concatenate([(plus, minus)[b][rows, side][:, None], t2], axis=1)
            turn_disp.append(np.sum(_wrap(np.diff(path, axis=1)), axis=1))
            kt, mt, _ = _kappa_margin(pr, M[rows], t2, tt)
            seq_k.append(kt)
            seq_m.append(mt)
        # per branch b: side value, the extra samples, the turning point (shared by both branches)
        for seq, acc in ((seq_k, ck), (seq_m, cm)):
            for b in range(2):
                path = np.concatenate([seq[0][:, b:b + 1], seq[1 + b]], axis=1)
                np.add.at(acc, rows, np.sum(np.signbit(path[:, 1:]) != np.signbit(path[:, :-1]), axis=1))
    valid = pos[..., None] & np.ones((1, 1, 2), dtype=bool)
    four = np.any(valid & (mr > TOL_MARGIN), axis=(1, 2)) | (ck > 0)
    L3 = (np.abs(p.d2) + np.abs(p.r2) + np.abs(p.d3) + np.sqrt(p.px**2 + p.py**2 + p.pz**2)) ** 3
    # a line is singular too: four IK solutions where its margin is positive (its image is a curve when axes 2
    # and 3 are parallel; a point, margin <= 0, for the orthogonal family)
    if np.any(is_line):
        lr, lt = line_rows[is_line], line_t3[is_line]
        q2 = np.broadcast_to(-np.pi + 2 * np.pi * np.arange(S) / S, (lr.size, S))
        pl, tl = p.take(lr), np.broadcast_to(lt[:, None], q2.shape)
        _, _, line_mr = _kappa_margin(pl, M[lr], q2, tl)
        R, Z = rz(pl, q2, tl)
        L = L3[lr] ** (1 / 3)
        curve = (np.ptp(Z, axis=1) > TOL_POINT_IMAGE * L) | (np.ptp(R, axis=1) > TOL_POINT_IMAGE * L**2)
        np.logical_or.at(four, lr, curve & np.any(line_mr > TOL_MARGIN, axis=1))
    grad = np.stack([np.hypot(det_value(D, t2, t3, d2=1), det_value(D, t2, t3, d3=1)) for t2 in (plus, minus)], -1)
    crossing = np.any(valid & (grad < TOL_GRADIENT * L3[:, None, None]), axis=(1, 2))
    generic = ~np.any(line_seg, axis=1) & ~crossing
    # near a line that is not one, (a, b, c) turns fast and a thin loop may hide between samples
    suspect = np.any(np.roll(raw_flip, -1, axis=1) & ~line_seg, axis=1)
    hidden = np.roll(excess, 1, axis=1), np.roll(excess, -1, axis=1)
    # ... and where the two branches nearly meet (a near-crossing) or a loop thinner than a step may hide
    peak = ((excess >= hidden[0]) & (excess >= hidden[1]) & ~pos) | ((excess <= hidden[0]) & (excess <= hidden[1]) & pos)
    curv = hidden[0] - 2 * excess + hidden[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        pred = excess - (hidden[1] - hidden[0]) ** 2 / (8 * curv)  # extremum of the parabola through 3 samples
    near_line = line_seg | np.roll(line_seg, 1, axis=1)  # a line squares a factor of N^2 - c^2: a zero extremum
    suspect |= np.any(peak & ~near_line & ((np.signbit(pred) != np.signbit(excess)) | (np.abs(pred) < TOL_HIDDEN * np.abs(excess))),
                      axis=1)
    # a line crossed by both branches: its image point is passed twice, one node (kinematics.chains.nodes)
    line_nodes = np.sum(line_crossed, axis=1)
    # two zeros of kappa or of the margin closer than a step: a dip of |value| towards zero on a branch
    inner = pos & pos_next & np.roll(pos, 1, axis=1)
    suspect |= _dips(k, k_next, inner, parity) | _dips(m, m_next, inner, parity)
    continuum = np.any(nodes_form_a_continuum(np.moveaxis(mr, 2, 1), np.moveaxis(valid, 2, 1)), axis=1)
    generic &= ~continuum
    out = {"cusps": ck, "nodes": np.where(continuum, -1, cm // 2 + line_nodes), "max_iks": np.where(four, 4, 2),
           "generic": generic,
           "aspects": np.zeros(n, dtype=int)}
    simple = generic & parity
    turning = (rows, cols, pos[rows, cols], turn_disp) if rows.size else None
    out["aspects"] = np.where(simple, _aspects_of_loops(pos, plus, minus, turning), -1)
    refine = suspect & (S < FINE_SAMPLES)  # counted again below with FINE_SAMPLES
    # singular lines or crossings (the arrangement with its vertices), or a loop hidden between samples
    for i in np.flatnonzero((out["aspects"] < 0) & ~refine):
        try:
            out["aspects"][i] = count_aspects(MDHChain(
                alpha=[0.0, p.alpha2[i], p.alpha3[i]], d=[0.0, p.d2[i], p.d3[i]], r=[0.0, p.r2[i], 0.0],
                point=[p.px[i], p.py[i], p.pz[i]]))
        except DegenerateDesignError:
            out["aspects"][i] = 0
    rows = np.flatnonzero(refine)
    if rows.size:
        fine = _counts(p.take(rows), FINE_SAMPLES)
        for name in out:
            out[name][rows] = fine[name]
    return out
