"""Cusps, cusp points, nodes, max IKS and aspects of many chains at once, vectorised across chains.

The singular set of each chain is sampled over theta3 (kinematics.chains.boundary): det(J) =
a cos theta2 + b sin theta2 + c gives, where N^2 = a^2 + b^2 > c^2, the branches theta2 = phi +-
arccos(-c / N) (phi = atan2(b, a)), (a, b, c) kept sign-continuous as in kinematics.chains.singular.
Each closed loop is branch + forward, turning point, branch - backward, turning point. Along it:

* a **cusp** is a sign change of kappa = f'' (a triple IK root), refined with every other cusp of
  every chain by Newton's method on (det(J), kappa) (kinematics.chains.cusps), which gives the cusp
  points (rho, z); a zero of kappa at a crossing of singular components is not a cusp;
* a **node** is a transversal crossing of the boundary image with another piece of it: the margin
  beta^2 + gamma^2 - alpha^2 of the two other IK roots changes sign. Each node is met twice, so
  nodes = sign changes / 2; a singular line crossed by both branches adds one line node;
* four IK solutions exist iff there is a cusp or the margin is positive somewhere.

The grid (kinematics.chains.sampled) is ``samples`` uniform values of theta3, plus clusters of
samples at near-lines (a, b, c almost vanishing together, where the branches sweep fast), plus
sub-samples of every segment where a branch moves by more than JUMP_MAX, plus samples uniform in
sqrt(distance) next to each turning point. On the smooth closed loops of a generic chain kappa and
the margin change sign an even number of times: an odd count, a cusp seed that does not converge,
two seeds on one cusp, or signs of a loop hidden between samples, make the chain counted again with
FINE_SAMPLES, and if that does not resolve it the row is an error row (never a silent number).

Special positions of the axes are decided per row from the parameters, as in analyse_chain
(kinematics.chains.structure, TOL_STRUCTURE): axes 1 and 2 parallel or meeting, axes 2 and 3 one line, the
point on axis 3 make an error row with the structure's reason (``require_analysable``); axes 2 and 3 parallel
and the orthogonal family with r2 = 0 give 0 cusps (a theorem, ChainStructure.no_cusp_reason), non-generic, and
the exact counts of kinematics.chains.analysis.theorem_counts (-1 / 0
where undefined), never sampled. Each refined seed is tested by kinematics.chains.cusps.verified_cusps and
seeds on one cusp counted once (distinct_cusps), the functions analyse_chain uses.

Singular lines (q3 = const, a = b = c = 0) and crossings of singular components (grad det(J) = 0) are
non-generic (``generic = False``), as is a point of f = 0 identically on the singular set (cusps.at_continuum: no
cusp, ``nodes`` -1). Where (a, b, c) vanishes without a flip two lines merge or nearly do (the seed's d3 = d4):
the counts change there (0, 1, 2 line nodes), so ``nodes`` is -1 and ``aspects`` 0.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, replace

import numpy as np

from ..errors import DegenerateDesignError, InvalidDesignError
from ..validation import as_integer
from .analysis import NON_GENERIC, TOL_POINT_IMAGE, UNRESOLVED, theorem_counts
from .cusps import at_continuum, cusps_of_seeds
from .aspects import count_aspects
from .boundary import ShoulderParameters, det_coefficients, det_terms, ik_maps, rz, shoulder_parameters, trig_series
from .description import MDHChain
from .forward import as_mdh
from .nodes import nodes_form_a_continuum
from .structure import ChainStructure, chain_structure, require_analysable
from .sampled import (TOL_HIDDEN, aspects_of_loops, band_aspects, branch_angles, confirmed_lines, dips, even_lines,
                      fast_segments, kappa_margin, merge_rows, near_line_grid, parabola_extremum, turning_points, wrap)

__all__ = ["ChainCounts", "RowError", "analyse_chains", "analyse_mdh_columns", "DEFAULT_BATCH_SAMPLES", "UNRESOLVED"]

DEFAULT_BATCH_SAMPLES = 192
#: Four IK solutions where the margin exceeds this fraction of beta^2 + gamma^2 (as kinematics.chains.analysis).
TOL_MARGIN = 1e-9
#: A singular line may pass between two samples where (a, b, c) flips and |(a, b, c)| is below this times its max;
TOL_LINE = 0.2
#: A --chains-csv row is decided by chain_structure when |sin alpha2|, |sin alpha3|, |d2| / L1 or |d4| / L1 (L1 the
#: sum of |lengths|, at least chain_structure's length scale) is below this: 1000 x TOL_STRUCTURE, so every row
#: chain_structure would flag is asked; the others are in general position.
PREFILTER = 1e-6
#: Extra samples on each branch between a turning point and its neighbouring sample.
TURN_SAMPLES = 6
#: Chains where a thin loop may hide between samples are counted again with this many samples.
FINE_SAMPLES = 2048
#: A crossing of singular components where |grad det(J)| < this times length scale^3 (as analyse_chain).
TOL_GRADIENT = 1e-6
#: A segment where a branch moves by more than this (rad) in theta2 is sub-sampled (sampled.fast_segments).
JUMP_MAX = 0.1
#: Bits of the per-row reasons found by sampling, in the order of kinematics.chains.analysis.NON_GENERIC.
_BIT = {key: 1 << i for i, key in enumerate(NON_GENERIC)}


class RowError(enum.Enum):
    """Why a row has no counts (``ChainCounts.error_code``; its ``error`` says it in words, with the measured value)."""

    NON_FINITE = "chain parameters must be finite"
    AXES_12_PARALLEL = "axes 1 and 2 are parallel"
    AXES_12_MEET = "axes 1 and 2 meet"
    AXES_23_COINCIDE = "axes 2 and 3 coincide"
    POINT_ON_AXIS_3 = "the operation point lies on axis 3"
    UNRESOLVED = "the singular set could not be resolved by sampling"
    INVALID = "not a valid chain"

    @classmethod
    def of_refusal(cls, exc: Exception, chain: object) -> "RowError":
        """The code of require_analysable's refusal ``exc`` of ``chain`` (its first reason, in the same order)."""
        if not isinstance(exc, DegenerateDesignError):
            return cls.INVALID
        s = chain_structure(chain)
        flags = ((s.axes_12_parallel, cls.AXES_12_PARALLEL), (s.axes_12_meet, cls.AXES_12_MEET),
                 (s.axes_23_coincide, cls.AXES_23_COINCIDE), (s.point_on_axis_3, cls.POINT_ON_AXIS_3))
        return next((code for flag, code in flags if flag), cls.INVALID)


@dataclass(frozen=True)
class ChainCounts:
    """Counts of n chains, arrays (n,); rows with ``error`` set have zero counts.

    cusps : cusp points (triple IK roots); nodes : crossings of the boundary images, -1 where two pieces of
    the image coincide (a continuum of nodes, kinematics.chains.nodes.nodes_form_a_continuum) or two singular
    lines merge (module docstring); max_iks : 2 or 4; aspects : exact aspect count (kinematics.chains.aspects),
    0 where it is not defined to rounding (lines merging, a loop touching a line) or the singular set could not
    be resolved (a loop thinner than 16 x 2048 samples next to a near-singular line); cuspidal : cusps > 0
    (numeric verdict); generic : no singular line, crossing of singular components or point with infinitely many IK
    solutions on the singular set (kinematics.chains.cusps.at_continuum; then nodes is -1) was seen; error : per
    row None or a one-line reason (also when the sampled singular set could not be resolved: a cusp seed that
    did not converge, two seeds on one cusp, or an odd number of sign changes of kappa or of the margin on the
    closed loops of a generic chain, with FINE_SAMPLES); cusp_points : per row an array (cusps, 2) of the cusps'
    (rho, z) in the chain unit, by increasing z (Newton-refined, kinematics.chains.cusps); non_generic : per row
    the reasons generic is False, as ChainAnalysis.non_generic (the structure's reasons for parallel axes 2 and 3,
    else kinematics.chains.analysis.NON_GENERIC values), () for generic and error rows. Rows with axes 2 and 3
    parallel, or in the orthogonal family with r2 = 0: cusps 0, generic False, max_iks and aspects exact
    (analysis.theorem_counts; -1 and 0 where undefined),
    nodes 0 or -1. error_code : per row None or the :class:`RowError` of ``error`` (what callers test, not the words).
    """

    cusps: np.ndarray
    nodes: np.ndarray
    max_iks: np.ndarray
    aspects: np.ndarray
    cuspidal: np.ndarray
    generic: np.ndarray
    error: tuple
    cusp_points: tuple = ()
    non_generic: tuple = ()
    error_code: tuple = ()





def analyse_chains(chains, samples: int = DEFAULT_BATCH_SAMPLES) -> ChainCounts:
    """:func:`analyse_mdh_columns` for a sequence of chains (any convention); a bad chain is an error row."""
    fields, errors, codes, by_theorem = [], [], [], {}
    for i, chain in enumerate(chains):
        c = None
        try:
            c = as_mdh(chain)
            s = require_analysable(c)
            errors.append(None)
            codes.append(None)
            if s.no_cusp_reason is not None:
                by_theorem[i] = s
                fields.append(None)
            else:
                fields.append(shoulder_parameters(c)[0])
        except (DegenerateDesignError, InvalidDesignError) as exc:
            fields.append(None)
            errors.append(str(exc).splitlines()[0])
            codes.append(RowError.INVALID if c is None else RowError.of_refusal(exc, c))
    ok = [f for f in fields if f is not None]
    idx = np.array([i for i, f in enumerate(fields) if f is not None], dtype=int)
    S = as_integer("samples", samples, minimum=32)
    if not ok:
        return _counts_of(len(fields), errors, idx, None, by_theorem, codes)
    p = ShoulderParameters(*(np.concatenate([getattr(f, n) for f in ok]) for n in
                             ("alpha2", "d2", "r2", "alpha3", "d3", "px", "py", "pz")))
    return _counts_of(len(fields), errors, idx, _counts(p, S), by_theorem, codes)


def analyse_mdh_columns(alpha2, d2, r2, alpha3, d3, r3, d4, r4, samples: int = DEFAULT_BATCH_SAMPLES) -> ChainCounts:
    """Counts of the chains of the issue's ``--chains-csv`` columns (1-D arrays, radians, one length unit).

    Modified DH, joint 1 on the base z axis (alpha1 = d1 = r1 = 0), the operation point (d4, 0, r4)
    in frame 3. A row with a non-finite value, or one that kinematics.chains.structure.require_analysable refuses
    (axes 1 and 2 parallel or meeting, axes 2 and 3 one line, the point on axis 3), gets an ``error`` (the
    structure's reason) and zero counts; a row without cusps by a theorem its exact counts (ChainCounts); the
    other rows are unaffected.
    """
    cols = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (alpha2, d2, r2, alpha3, d3, r3, d4, r4)]
    cols = np.broadcast_arrays(*cols)
    if cols[0].ndim != 1:
        raise InvalidDesignError(f"the chain columns must be 1-D arrays, got shape {cols[0].shape}")
    a2, dd2, rr2, a3, dd3, rr3, dd4, rr4 = cols
    n = a2.shape[0]
    finite = np.all(np.isfinite(np.stack(cols)), axis=0)
    # each row in a power-of-two unit near its largest length (exact; counts do not depend on the unit, cusp points
    # are scaled back): lengths near 1e300 or 1e-300 would overflow or underflow in det(J) ~ L^3, f ~ L^4
    big = np.max(np.abs(np.stack([dd2, rr2, dd3, rr3, dd4, rr4])), axis=0)
    # (cuspidal.cli.chains.unit_scale's unit, so rows the command has scaled already keep unit 1)
    e = np.frexp(np.where(finite & (big > 0), big, 0.5))[1]
    unit = np.ldexp(1.0, np.minimum(e, 1023))
    dd2, rr2, dd3, rr3, dd4, rr4 = (v / unit for v in (dd2, rr2, dd3, rr3, dd4, rr4))
    with np.errstate(over="ignore", invalid="ignore"):
        L1 = np.abs(dd2) + np.abs(rr2) + np.abs(dd3) + np.abs(rr3) + np.abs(dd4) + np.abs(rr4)
        ask = ~finite | ~np.isfinite(L1) | (np.min(np.abs(np.stack([np.sin(a2), np.sin(a3)])), axis=0) <= PREFILTER) | (
            np.minimum(np.abs(dd2), np.abs(dd4)) <= PREFILTER * L1) | (  # ... or the orthogonal family with r2 = 0
            (np.maximum(np.abs(np.cos(a2)), np.abs(np.cos(a3))) <= PREFILTER)
            & (np.maximum(np.abs(rr2), np.abs(rr3 + rr4)) <= PREFILTER * L1))
    errors: list = [None] * n
    codes: list = [None] * n
    by_theorem: dict = {}
    for i in np.flatnonzero(ask):
        if not finite[i]:
            errors[i], codes[i] = RowError.NON_FINITE.value, RowError.NON_FINITE
            continue
        chain = None
        try:
            chain = MDHChain(alpha=[0.0, a2[i], a3[i]], d=[0.0, dd2[i], dd3[i]], r=[0.0, rr2[i], rr3[i]],
                             point=[dd4[i], 0.0, rr4[i]])
            s = require_analysable(chain)
        except (DegenerateDesignError, InvalidDesignError) as exc:
            errors[i] = str(exc).splitlines()[0]
            codes[i] = RowError.INVALID if chain is None else RowError.of_refusal(exc, chain)
            continue
        if s.no_cusp_reason is not None:
            by_theorem[i] = s
    good = np.array([e is None and i not in by_theorem for i, e in enumerate(errors)], dtype=bool)
    idx = np.flatnonzero(good)
    S = as_integer("samples", samples, minimum=32)
    if not idx.size:
        return _counts_of(n, errors, idx, None, by_theorem, codes)
    p = ShoulderParameters(a2[idx], dd2[idx], rr2[idx], a3[idx], dd3[idx], dd4[idx], np.zeros(idx.size),
                           rr3[idx] + rr4[idx])
    counts = _counts_of(n, errors, idx, _counts(p, S), by_theorem, codes)
    return replace(counts, cusp_points=tuple(pts * u for pts, u in zip(counts.cusp_points, unit)))


def _counts_of(n: int, errors: list, idx: np.ndarray, counts: dict | None,
               by_theorem: dict[int, ChainStructure] | None = None, codes: list | None = None) -> ChainCounts:
    """ChainCounts of n rows: ``counts`` (_counts) of the rows ``idx``, the exact counts of the rows ``by_theorem``
    (row -> its structure, without cusps by a theorem: analysis.theorem_counts), zeros and ``errors`` elsewhere."""
    z = np.zeros(n, dtype=int)
    out = {name: z.copy() for name in ("cusps", "nodes", "max_iks", "aspects")}
    out["generic"] = np.zeros(n, dtype=bool)
    points = [np.zeros((0, 2)) for _ in range(n)]
    reasons: list = [() for _ in range(n)]
    errors = list(errors)
    codes = list(codes) if codes is not None else [None] * n
    if counts is not None:
        for i, bad in zip(idx, counts["unresolved"]):
            errors[i] = UNRESOLVED if bad else errors[i]
            codes[i] = RowError.UNRESOLVED if bad else codes[i]
        good = ~counts["unresolved"]
        for name in out:
            out[name][idx[good]] = counts[name][good]
        for i, pts, bits, bad in zip(idx, counts["points"], counts["reasons"], counts["unresolved"]):
            points[i] = points[i] if bad else pts
            reasons[i] = () if bad else tuple(NON_GENERIC[k] for k in NON_GENERIC if bits & _BIT[k])
    for i, s in (by_theorem or {}).items():
        max_iks, aspects, nodes = theorem_counts(s)
        out["max_iks"][i] = -1 if max_iks is None else max_iks
        out["aspects"][i] = 0 if aspects is None else aspects
        out["nodes"][i] = -1 if nodes is None else nodes
        reasons[i] = s.reasons
    return ChainCounts(**out, cuspidal=out["cusps"] > 0, error=tuple(errors), cusp_points=tuple(points),
                       non_generic=tuple(reasons), error_code=tuple(codes))


def _counts(p: ShoulderParameters, S: int) -> dict:
    """Counts of the chains ``p`` from S uniform samples in theta3, with clusters of samples at near-lines
    (kinematics.chains.sampled.near_line_grid) for the chains that need them (module docstring)."""
    D = det_coefficients(p)
    grid, need, crowded = near_line_grid(D, S)
    # half a step off -pi + 2 pi k / S: the lines theta3 = 0 and pi of chains with parallel axes 2 and 3 (point
    # (d4, 0, r4)) fall between samples, never on one (where (a, b, c) is rounding noise)
    uniform = -np.pi + 2 * np.pi * (np.arange(S) + 0.5) / S
    out: dict = {}
    for rows in (np.flatnonzero(~need), np.flatnonzero(need)):
        if rows.size:
            t3 = grid[rows] if need[rows[0]] else np.broadcast_to(uniform, (rows.size, S))
            merge_rows(out, rows, _counts_on(p.take(rows), D[rows], t3, crowded[rows], S), p.n)
    return out


def _seeds_between(rows, t2a, t2b, t3a, t3b, ka, kb):
    """Seeds (rows, theta2, theta3) of cusps: kappa interpolated linearly between samples a and b."""
    w = ka / (ka - kb)
    return rows, t2a + w * wrap(t2b - t2a), t3a + w * (t3b - t3a)


def _counts_on(p: ShoulderParameters, D: np.ndarray, t3: np.ndarray, crowded: np.ndarray, S0: int) -> dict:
    """Counts of the chains ``p`` (det(J) coefficients D) sampled at t3 (n, S) sorted in [-pi, pi), a grid
    refined from S0 uniform samples; ``crowded`` rows are counted again with FINE_SAMPLES."""
    n, S = t3.shape
    h = np.roll(t3, -1, axis=1) - t3  # the step from each sample to the next (cyclic)
    h[:, -1] += 2 * np.pi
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
    lr_, lc_ = np.nonzero(line_seg)
    is_line, crossed, line_t3 = confirmed_lines(D, lr_, t3[lr_, lc_] - np.roll(h, 1, axis=1)[lr_, lc_],
                                                t3[lr_, lc_] + h[lr_, lc_] + np.roll(h, -1, axis=1)[lr_, lc_],
                                                norm.max(axis=1))
    line_crossed = np.zeros_like(line_seg)
    line_crossed[line_seg] = is_line & crossed
    even_rows = even_lines(D, t3, h, norm, small, raw_flip)  # lines merging: non-generic, no node count
    line_seg[line_seg] = is_line
    # (a, b, c) changes sign only through a zero (a line); a fast turn elsewhere is followed, not flipped
    flip = np.roll(line_seg, 1, axis=1)
    flip[:, 0] = False
    nu = nu * np.cumprod(np.where(flip, -1.0, 1.0), axis=1)[..., None]
    parity = np.sum(line_seg, axis=1) % 2 == 0  # even: each branch closes on itself across the seam
    excess = v[..., 0] ** 2 + v[..., 1] ** 2 - v[..., 2] ** 2
    pos = excess > 0
    plus, minus = branch_angles(nu)
    k = np.empty((n, S, 2))
    m, mr = np.empty_like(k), np.empty_like(k)
    for b, t2 in enumerate((plus, minus)):
        k[..., b], m[..., b], mr[..., b] = kappa_margin(p, M, t2, t3)
    # next sample along each branch (the seam swaps the branches when the parity is odd)
    swap = ~parity[:, None] & (np.arange(S) == S - 1)[None, :]
    k_next, m_next = np.roll(k, -1, axis=1), np.roll(m, -1, axis=1)
    k_next = np.where(swap[..., None], k_next[..., ::-1], k_next)
    m_next = np.where(swap[..., None], m_next[..., ::-1], m_next)
    pos_next = np.roll(pos, -1, axis=1)
    both = pos & pos_next
    br = np.stack([plus, minus], axis=-1)
    br_next = np.roll(br, -1, axis=1)
    br_next = np.where(swap[..., None], br_next[..., ::-1], br_next)
    # a segment where a branch moves by more than JUMP_MAX in theta2 is followed through sub-samples
    fast = both & ~line_seg & (np.abs(wrap(br_next - br)).max(axis=-1) > JUMP_MAX)
    sub = fast_segments(p, D, M, np.nonzero(fast), t3, h, nu, br, br_next, k, k_next, m, m_next)
    sr, sj, sb = np.nonzero((both & ~fast)[..., None] & (np.signbit(k) != np.signbit(k_next)))
    seeds = [_seeds_between(sr, br[sr, sj, sb], br_next[sr, sj, sb], t3[sr, sj], t3[sr, sj] + h[sr, sj],
                            k[sr, sj, sb], k_next[sr, sj, sb]), sub[0]]
    cm = np.sum((both & ~fast)[..., None] & (np.signbit(m) != np.signbit(m_next)), axis=(1, 2))
    np.add.at(cm, sub[1], 1)
    # across each turning point: from the side sample along both branches, through TURN_SAMPLES extra
    # samples uniform in sqrt(distance) (theta2 - phi ~ sqrt(theta3 - turning point)), to the turning point
    rows, cols = np.nonzero(pos != pos_next)
    if rows.size:
        step = h[rows, cols]
        t = turning_points(D, rows, t3[rows, cols], t3[rows, cols] + step)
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
        tp = np.concatenate([t_side[:, None], tt], axis=1)
        for b, t2 in enumerate(branch_angles(at)):
            path = np.concatenate([(plus, minus)[b][rows, side][:, None], t2], axis=1)
            turn_disp.append(np.sum(wrap(np.diff(path, axis=1)), axis=1))
            kt, mt, _ = kappa_margin(pr, M[rows], t2, tt)
            seq_m.append(mt)
            # per branch b: side value, the extra samples, the turning point (shared by both branches)
            kp = np.concatenate([seq_k[0][:, b:b + 1], kt], axis=1)
            ri, ji = np.nonzero(np.signbit(kp[:, 1:]) != np.signbit(kp[:, :-1]))
            seeds.append(_seeds_between(rows[ri], path[ri, ji], path[ri, ji + 1], tp[ri, ji], tp[ri, ji + 1], kp[ri, ji],
                                        kp[ri, ji + 1]))
        for b in range(2):
            path = np.concatenate([seq_m[0][:, b:b + 1], seq_m[1 + b]], axis=1)
            np.add.at(cm, rows, np.sum(np.signbit(path[:, 1:]) != np.signbit(path[:, :-1]), axis=1))
    ck, crossing, unresolved, points, ik_continuum, twice = cusps_of_seeds(p, seeds, n)
    valid = pos[..., None] & np.ones((1, 1, 2), dtype=bool)
    # samples off the lines where f vanishes identically (a loop traced in a continuum point): no margin there
    in_continuum = np.stack([at_continuum(p, t2, t3) for t2 in (plus, minus)], -1) & valid & ~(
        line_seg | np.roll(line_seg, 1, axis=1))[..., None]
    ik_continuum |= np.any(in_continuum, axis=(1, 2))
    four = np.any(valid & ~in_continuum & (mr > TOL_MARGIN), axis=(1, 2)) | (ck > 0)
    L3 = (np.abs(p.d2) + np.abs(p.r2) + np.abs(p.d3) + np.sqrt(p.px**2 + p.py**2 + p.pz**2)) ** 3
    # a line is singular too: four IK solutions where its margin is positive (its image is a curve when axes 2
    # and 3 are parallel; a point, margin <= 0, for the orthogonal family)
    if np.any(is_line):
        lr, lt = line_rows[is_line], line_t3[is_line]
        q2 = np.broadcast_to(-np.pi + 2 * np.pi * np.arange(S) / S, (lr.size, S))
        pl, tl = p.take(lr), np.broadcast_to(lt[:, None], q2.shape)
        _, _, line_mr = kappa_margin(pl, M[lr], q2, tl)
        R, Z = rz(pl, q2, tl)
        L = L3[lr] ** (1 / 3)
        curve = (np.ptp(Z, axis=1) > TOL_POINT_IMAGE * L) | (np.ptp(R, axis=1) > TOL_POINT_IMAGE * L**2)
        np.logical_or.at(four, lr, curve & np.any(line_mr > TOL_MARGIN, axis=1))
    dv = [trig_series(D[:, i][:, None, :], t3, 1) for i in range(3)]  # (a, b, c)' in theta3
    grad = np.stack([np.hypot(b * np.cos(t2) - a * np.sin(t2), dv[0] * np.cos(t2) + dv[1] * np.sin(t2) + dv[2])
                     for t2 in (plus, minus) for a, b in [(v[..., 0], v[..., 1])]], -1)
    crossing |= np.any(valid & (grad < TOL_GRADIENT * L3[:, None, None]), axis=(1, 2))
    generic = ~np.any(line_seg, axis=1) & ~crossing & ~even_rows
    # near a line that is not one, (a, b, c) turns fast and a thin loop may hide between samples
    suspect = np.any(np.roll(raw_flip, -1, axis=1) & ~line_seg, axis=1)
    hidden = np.roll(excess, 1, axis=1), np.roll(excess, -1, axis=1)
    # ... and where the two branches nearly meet (a near-crossing) or a loop thinner than a step may hide
    peak = ((excess >= hidden[0]) & (excess >= hidden[1]) & ~pos) | ((excess <= hidden[0]) & (excess <= hidden[1]) & pos)
    near_line = line_seg | np.roll(line_seg, 1, axis=1)  # a line squares a factor of N^2 - c^2: a zero extremum
    pr_, pc_ = np.nonzero(peak & ~near_line)
    y = excess[pr_, pc_]
    pred = parabola_extremum(hidden[0][pr_, pc_], y, hidden[1][pr_, pc_], np.roll(h, 1, axis=1)[pr_, pc_],
                             h[pr_, pc_])  # the extremum of the parabola through 3 samples
    with np.errstate(invalid="ignore"):
        hides = (np.signbit(pred) != np.signbit(y)) | (np.abs(pred) < TOL_HIDDEN * np.abs(y))
    suspect[pr_[hides]] = True
    # a line crossed by both branches: its image point is passed twice, one node (kinematics.chains.nodes)
    line_nodes = np.sum(line_crossed, axis=1)
    # two zeros of kappa or of the margin closer than a step: a dip of |value| towards zero on a branch
    inner = pos & pos_next & np.roll(pos, 1, axis=1)
    suspect |= dips(k, k_next, inner, parity, h) | dips(m, m_next, inner, parity, h)
    continuum = np.any(nodes_form_a_continuum(np.moveaxis(mr, 2, 1), np.moveaxis(valid, 2, 1)), axis=1)
    generic &= ~continuum & ~ik_continuum
    # on smooth closed loops kappa and the margin change sign an even number of times: an odd count, a cusp seed
    # that did not converge, or two seeds on one cusp, is a zero missed or doubled between samples
    unresolved |= generic & ((ck % 2 == 1) | (cm % 2 == 1))
    suspect |= unresolved | crowded | twice
    out = {"cusps": ck, "nodes": np.where(continuum | even_rows | ik_continuum, -1, cm // 2 + line_nodes),
           "max_iks": np.where(four, 4, 2), "generic": generic, "aspects": np.zeros(n, dtype=int),
           "unresolved": unresolved & (S0 >= FINE_SAMPLES), "points": points}
    simple = generic & parity
    turning = (rows, cols, pos[rows, cols], turn_disp) if rows.size else None
    # k >= 1 lines cut the torus into k bands, which the loops and arcs of the singular set cut further
    band_rows = np.flatnonzero(~simple & np.any(line_seg, axis=1) & ~crossing & ~continuum & ~even_rows)
    banded = np.full(n, -1)
    banded[band_rows] = band_aspects(pos, line_seg, band_rows)
    out["aspects"] = np.where(simple, aspects_of_loops(pos, plus, minus, turning), banded)
    refine = suspect & (S0 < FINE_SAMPLES)  # counted again below with FINE_SAMPLES
    # singular lines or crossings (the arrangement with its vertices), or a loop hidden between samples
    for i in np.flatnonzero((out["aspects"] < 0) & ~refine):
        try:
            out["aspects"][i] = count_aspects(MDHChain(
                alpha=[0.0, p.alpha2[i], p.alpha3[i]], d=[0.0, p.d2[i], p.d3[i]], r=[0.0, p.r2[i], 0.0],
                point=[p.px[i], p.py[i], p.pz[i]]))
        except DegenerateDesignError:
            out["aspects"][i] = 0
    # the reasons of non_generic (kinematics.chains.analysis.NON_GENERIC; lines merging are singular lines)
    out["reasons"] = ((np.any(line_seg, axis=1) | even_rows) * _BIT["line"] | crossing * _BIT["crossing"]
                      | continuum * _BIT["continuum"] | ik_continuum * _BIT["ik_continuum"]
                      | (out["aspects"] <= 0) * _BIT["aspects"])
    out["generic"] = out["reasons"] == 0
    rows = np.flatnonzero(refine)
    if rows.size:
        merge_rows(out, rows, _counts(p.take(rows), FINE_SAMPLES), n)
    return out
