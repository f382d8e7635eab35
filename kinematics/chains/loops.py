"""The counts of many chains from their sampled singular loops (the core of kinematics.chains.batch, module
docstring there): the stages of :func:`counts_on`, one function each, over a shared :class:`Loops` record.

1. :func:`_lines` -- the unit vectors nu = (a, b, c) / |(a, b, c)| of det(J) = a cos theta2 + b sin theta2 + c along
   theta3, the singular lines between samples (where nu flips), kept sign-continuous across them;
2. :func:`_branches` -- kappa and the four-solution margin along both branches theta2 = phi +- arccos(-c / N), and
   the next sample along each branch (the seam swaps the branches when the number of lines is odd);
3. :func:`_sign_changes` -- the sign changes of kappa (cusp seeds) and of the margin between samples, through
   sub-samples where a branch moves fast;
4. :func:`_turning_points` -- the same across each turning point of a loop, through extra samples;
5. :func:`_four_solutions` -- the cusps refined (kinematics.chains.cusps), max IKS (the margin, the lines' margin);
6. :func:`_suspects` -- crossings, thin loops hidden between samples, close zeros: the rows counted again;
7. :func:`_assemble` -- nodes, aspects, the reasons of non_generic.
"""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from ..errors import DegenerateDesignError
from ..ik_roots import TOL_MARGIN
from .analysis import NON_GENERIC, TOL_GRADIENT, TOL_POINT_IMAGE
from .aspects import count_aspects
from .boundary import ShoulderParameters, det_terms, ik_maps, rz, trig_series
from .cusps import at_continuum, cusps_of_seeds
from .description import MDHChain
from .nodes import nodes_form_a_continuum
from .sampled import (TOL_HIDDEN, aspects_of_loops, band_aspects, branch_angles, confirmed_lines, dips, even_lines,
                      fast_segments, kappa_margin, parabola_extremum, turning_points)

__all__ = ["counts_on", "FINE_SAMPLES", "TOL_LINE", "TURN_SAMPLES", "JUMP_MAX", "REASON_BITS"]

#: A singular line may pass between two samples where (a, b, c) flips and |(a, b, c)| is below this times its max;
TOL_LINE = 0.2
#: Extra samples on each branch between a turning point and its neighbouring sample.
TURN_SAMPLES = 6
#: Chains where a thin loop may hide between samples are counted again with this many samples.
FINE_SAMPLES = 2048
#: A segment where a branch moves by more than this (rad) in theta2 is sub-sampled (sampled.fast_segments).
JUMP_MAX = 0.1
#: Bits of the per-row reasons found by sampling, in the order of kinematics.chains.analysis.NON_GENERIC.
REASON_BITS = {key: 1 << i for i, key in enumerate(NON_GENERIC)}


class Loops:
    """What the stages of :func:`counts_on` share about the chains ``p`` sampled at ``t3`` (n, S): each stage sets
    the arrays it computes as attributes (names as in the stage's code), the next ones read them."""

    def __init__(self, p: ShoulderParameters, D: np.ndarray, t3: np.ndarray):
        self.p, self.D, self.t3 = p, D, t3
        self.n, self.S = t3.shape
        h = np.roll(t3, -1, axis=1) - t3  # the step from each sample to the next (cyclic)
        h[:, -1] += 2 * np.pi
        self.h = h
        self.M = ik_maps(p)


def _seeds_between(rows, t2a, t2b, t3a, t3b, ka, kb):
    """Seeds (rows, theta2, theta3) of cusps: kappa interpolated linearly between samples a and b."""
    w = ka / (ka - kb)
    return rows, t2a + w * wrap_angle(t2b - t2a), t3a + w * (t3b - t3a)


def _lines(g: Loops) -> None:
    """nu along theta3, the singular lines between samples (confirmed, crossed, merging), nu sign-continuous."""
    D, t3, h = g.D, g.t3, g.h
    v = np.stack(det_terms(g.p, t3), axis=-1)
    norm = np.linalg.norm(v, axis=-1)
    nu = v / np.where(norm == 0, 1.0, norm)[..., None]
    # raw_flip[:, j]: (a, b, c) turns by more than 90 deg from sample j - 1 to j (j = 0: across the seam)
    raw_flip = np.sum(nu * np.roll(nu, 1, axis=1), axis=-1) < 0
    # a singular line between samples j and j + 1: (a, b, c) flips there and is small on one side
    small = norm <= TOL_LINE * norm.max(axis=1, keepdims=True)
    line_seg = np.roll(raw_flip, -1, axis=1) & (small | np.roll(small, -1, axis=1))
    g.line_rows = np.nonzero(line_seg)[0]
    lr_, lc_ = np.nonzero(line_seg)
    is_line, crossed, g.line_t3 = confirmed_lines(D, lr_, t3[lr_, lc_] - np.roll(h, 1, axis=1)[lr_, lc_],
                                                  t3[lr_, lc_] + h[lr_, lc_] + np.roll(h, -1, axis=1)[lr_, lc_],
                                                  norm.max(axis=1))
    line_crossed = np.zeros_like(line_seg)
    line_crossed[line_seg] = is_line & crossed
    g.even_rows = even_lines(D, t3, h, norm, small, raw_flip)  # lines merging: non-generic, no node count
    line_seg[line_seg] = is_line
    # (a, b, c) changes sign only through a zero (a line); a fast turn elsewhere is followed, not flipped
    flip = np.roll(line_seg, 1, axis=1)
    flip[:, 0] = False
    g.nu = nu * np.cumprod(np.where(flip, -1.0, 1.0), axis=1)[..., None]
    g.parity = np.sum(line_seg, axis=1) % 2 == 0  # even: each branch closes on itself across the seam
    g.excess = v[..., 0] ** 2 + v[..., 1] ** 2 - v[..., 2] ** 2
    g.pos = g.excess > 0
    g.v, g.raw_flip, g.line_seg, g.line_crossed, g.is_line = v, raw_flip, line_seg, line_crossed, is_line


def _branches(g: Loops) -> None:
    """kappa, the margin (numerator, ratio) on both branches, and their next samples along each branch."""
    n, S = g.n, g.S
    plus, minus = branch_angles(g.nu)
    k = np.empty((n, S, 2))
    m, mr = np.empty_like(k), np.empty_like(k)
    for b, t2 in enumerate((plus, minus)):
        k[..., b], m[..., b], mr[..., b] = kappa_margin(g.p, g.M, t2, g.t3)
    # next sample along each branch (the seam swaps the branches when the parity is odd)
    swap = ~g.parity[:, None] & (np.arange(S) == S - 1)[None, :]
    k_next, m_next = np.roll(k, -1, axis=1), np.roll(m, -1, axis=1)
    g.k_next = np.where(swap[..., None], k_next[..., ::-1], k_next)
    g.m_next = np.where(swap[..., None], m_next[..., ::-1], m_next)
    g.pos_next = np.roll(g.pos, -1, axis=1)
    g.both = g.pos & g.pos_next
    g.br = np.stack([plus, minus], axis=-1)
    br_next = np.roll(g.br, -1, axis=1)
    g.br_next = np.where(swap[..., None], br_next[..., ::-1], br_next)
    g.plus, g.minus, g.k, g.m, g.mr = plus, minus, k, m, mr


def _sign_changes(g: Loops) -> None:
    """Cusp seeds and margin sign changes between samples; fast segments through sub-samples."""
    k, k_next, m, m_next, br, br_next, t3, h = g.k, g.k_next, g.m, g.m_next, g.br, g.br_next, g.t3, g.h
    # a segment where a branch moves by more than JUMP_MAX in theta2 is followed through sub-samples
    fast = g.both & ~g.line_seg & (np.abs(wrap_angle(br_next - br)).max(axis=-1) > JUMP_MAX)
    sub = fast_segments(g.p, g.D, g.M, np.nonzero(fast), t3, h, g.nu, br, br_next, k, k_next, m, m_next)
    sr, sj, sb = np.nonzero((g.both & ~fast)[..., None] & (np.signbit(k) != np.signbit(k_next)))
    g.seeds = [_seeds_between(sr, br[sr, sj, sb], br_next[sr, sj, sb], t3[sr, sj], t3[sr, sj] + h[sr, sj],
                              k[sr, sj, sb], k_next[sr, sj, sb]), sub[0]]
    g.cm = np.sum((g.both & ~fast)[..., None] & (np.signbit(m) != np.signbit(m_next)), axis=(1, 2))
    np.add.at(g.cm, sub[1], 1)


def _turning_points(g: Loops) -> None:
    """Across each turning point: from the side sample along both branches, through TURN_SAMPLES extra samples
    uniform in sqrt(distance) (theta2 - phi ~ sqrt(theta3 - turning point)), to the turning point."""
    pos, t3, S = g.pos, g.t3, g.S
    rows, cols = np.nonzero(pos != g.pos_next)
    g.turning = None
    if not rows.size:
        return
    step = g.h[rows, cols]
    t = turning_points(g.D, rows, t3[rows, cols], t3[rows, cols] + step)
    side = np.where(pos[rows, cols], cols, (cols + 1) % S)
    u = (np.arange(TURN_SAMPLES, 0, -1) / (TURN_SAMPLES + 1)) ** 2  # from the side towards the turning point
    t_side = t3[rows, cols] + np.where(pos[rows, cols], 0.0, step)
    tt = np.concatenate([t[:, None] + (t_side - t)[:, None] * u, t[:, None]], axis=1)  # (r, TURN_SAMPLES + 1)
    at = np.stack([trig_series(g.D[rows, i][:, None, :], tt) for i in range(3)], axis=-1)
    at = at / np.linalg.norm(at, axis=-1, keepdims=True)
    at = at * np.where(np.sum(at * g.nu[rows, side][:, None, :], axis=-1) < 0, -1.0, 1.0)[..., None]
    pr = g.p.take(rows)
    seq_k, seq_m = [g.k[rows, side]], [g.m[rows, side]]
    turn_disp = []  # per branch: theta2 displacement from the side sample to the turning point
    tp = np.concatenate([t_side[:, None], tt], axis=1)
    for b, t2 in enumerate(branch_angles(at)):
        path = np.concatenate([(g.plus, g.minus)[b][rows, side][:, None], t2], axis=1)
        turn_disp.append(np.sum(wrap_angle(np.diff(path, axis=1)), axis=1))
        kt, mt, _ = kappa_margin(pr, g.M[rows], t2, tt)
        seq_m.append(mt)
        # per branch b: side value, the extra samples, the turning point (shared by both branches)
        kp = np.concatenate([seq_k[0][:, b:b + 1], kt], axis=1)
        ri, ji = np.nonzero(np.signbit(kp[:, 1:]) != np.signbit(kp[:, :-1]))
        g.seeds.append(_seeds_between(rows[ri], path[ri, ji], path[ri, ji + 1], tp[ri, ji], tp[ri, ji + 1],
                                      kp[ri, ji], kp[ri, ji + 1]))
    for b in range(2):
        path = np.concatenate([seq_m[0][:, b:b + 1], seq_m[1 + b]], axis=1)
        np.add.at(g.cm, rows, np.sum(np.signbit(path[:, 1:]) != np.signbit(path[:, :-1]), axis=1))
    g.turning = (rows, cols, pos[rows, cols], turn_disp)


def _four_solutions(g: Loops) -> None:
    """The cusps from the seeds (kinematics.chains.cusps), points with infinitely many IK solutions, max IKS."""
    p, t3, S, line_seg = g.p, g.t3, g.S, g.line_seg
    g.ck, g.crossing, g.unresolved, g.points, ik_continuum, g.twice = cusps_of_seeds(p, g.seeds, g.n)
    g.valid = valid = g.pos[..., None] & np.ones((1, 1, 2), dtype=bool)
    # samples off the lines where f vanishes identically (a loop traced in a continuum point): no margin there
    in_continuum = np.stack([at_continuum(p, t2, t3) for t2 in (g.plus, g.minus)], -1) & valid & ~(
        line_seg | np.roll(line_seg, 1, axis=1))[..., None]
    g.ik_continuum = ik_continuum | np.any(in_continuum, axis=(1, 2))
    four = np.any(valid & ~in_continuum & (g.mr > TOL_MARGIN), axis=(1, 2)) | (g.ck > 0)
    g.L3 = (np.abs(p.d2) + np.abs(p.r2) + np.abs(p.d3) + np.sqrt(p.px**2 + p.py**2 + p.pz**2)) ** 3
    # a line is singular too: four IK solutions where its margin is positive (its image is a curve when axes 2
    # and 3 are parallel; a point, margin <= 0, for the orthogonal family)
    if np.any(g.is_line):
        lr, lt = g.line_rows[g.is_line], g.line_t3[g.is_line]
        q2 = np.broadcast_to(-np.pi + 2 * np.pi * np.arange(S) / S, (lr.size, S))
        pl, tl = p.take(lr), np.broadcast_to(lt[:, None], q2.shape)
        _, _, line_mr = kappa_margin(pl, g.M[lr], q2, tl)
        R, Z = rz(pl, q2, tl)
        L = g.L3[lr] ** (1 / 3)
        curve = (np.ptp(Z, axis=1) > TOL_POINT_IMAGE * L) | (np.ptp(R, axis=1) > TOL_POINT_IMAGE * L**2)
        np.logical_or.at(four, lr, curve & np.any(line_mr > TOL_MARGIN, axis=1))
    g.four = four


def _suspects(g: Loops, crowded: np.ndarray) -> None:
    """Crossings (grad det(J) small), and the rows where a zero may be missed or doubled between samples."""
    v, t3, h, excess, pos, line_seg = g.v, g.t3, g.h, g.excess, g.pos, g.line_seg
    dv = [trig_series(g.D[:, i][:, None, :], t3, 1) for i in range(3)]  # (a, b, c)' in theta3
    grad = np.stack([np.hypot(b * np.cos(t2) - a * np.sin(t2), dv[0] * np.cos(t2) + dv[1] * np.sin(t2) + dv[2])
                     for t2 in (g.plus, g.minus) for a, b in [(v[..., 0], v[..., 1])]], -1)
    g.crossing |= np.any(g.valid & (grad < TOL_GRADIENT * g.L3[:, None, None]), axis=(1, 2))
    generic = ~np.any(line_seg, axis=1) & ~g.crossing & ~g.even_rows
    # near a line that is not one, (a, b, c) turns fast and a thin loop may hide between samples
    suspect = np.any(np.roll(g.raw_flip, -1, axis=1) & ~line_seg, axis=1)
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
    # two zeros of kappa or of the margin closer than a step: a dip of |value| towards zero on a branch
    inner = pos & g.pos_next & np.roll(pos, 1, axis=1)
    suspect |= dips(g.k, g.k_next, inner, g.parity, h) | dips(g.m, g.m_next, inner, g.parity, h)
    g.continuum = np.any(nodes_form_a_continuum(np.moveaxis(g.mr, 2, 1), np.moveaxis(g.valid, 2, 1)), axis=1)
    generic &= ~g.continuum & ~g.ik_continuum
    # on smooth closed loops kappa and the margin change sign an even number of times: an odd count, a cusp seed
    # that did not converge, or two seeds on one cusp, is a zero missed or doubled between samples
    g.unresolved |= generic & ((g.ck % 2 == 1) | (g.cm % 2 == 1))
    g.suspect = suspect | g.unresolved | crowded | g.twice
    g.generic = generic


def _assemble(g: Loops, S0: int) -> tuple[dict, np.ndarray]:
    """The counts (nodes, max IKS, aspects, reasons) and the rows to count again with FINE_SAMPLES."""
    n, p, line_seg = g.n, g.p, g.line_seg
    # a line crossed by both branches: its image point is passed twice, one node (kinematics.chains.nodes)
    line_nodes = np.sum(g.line_crossed, axis=1)
    out = {"cusps": g.ck, "nodes": np.where(g.continuum | g.even_rows | g.ik_continuum, -1, g.cm // 2 + line_nodes),
           "max_iks": np.where(g.four, 4, 2), "generic": g.generic, "aspects": np.zeros(n, dtype=int),
           "unresolved": g.unresolved & (S0 >= FINE_SAMPLES), "points": g.points}
    simple = g.generic & g.parity
    # k >= 1 lines cut the torus into k bands, which the loops and arcs of the singular set cut further
    band_rows = np.flatnonzero(~simple & np.any(line_seg, axis=1) & ~g.crossing & ~g.continuum & ~g.even_rows)
    banded = np.full(n, -1)
    banded[band_rows] = band_aspects(g.pos, line_seg, band_rows)
    out["aspects"] = np.where(simple, aspects_of_loops(g.pos, g.plus, g.minus, g.turning), banded)
    refine = g.suspect & (S0 < FINE_SAMPLES)  # counted again with FINE_SAMPLES (kinematics.chains.batch)
    # singular lines or crossings (the arrangement with its vertices), or a loop hidden between samples
    for i in np.flatnonzero((out["aspects"] < 0) & ~refine):
        try:
            out["aspects"][i] = count_aspects(MDHChain(
                alpha=[0.0, p.alpha2[i], p.alpha3[i]], d=[0.0, p.d2[i], p.d3[i]], r=[0.0, p.r2[i], 0.0],
                point=[p.px[i], p.py[i], p.pz[i]]))
        except DegenerateDesignError:
            out["aspects"][i] = 0
    # the reasons of non_generic (kinematics.chains.analysis.NON_GENERIC; lines merging are singular lines)
    bit = REASON_BITS
    out["reasons"] = ((np.any(line_seg, axis=1) | g.even_rows) * bit["line"] | g.crossing * bit["crossing"]
                      | g.continuum * bit["continuum"] | g.ik_continuum * bit["ik_continuum"]
                      | (out["aspects"] <= 0) * bit["aspects"])
    out["generic"] = out["reasons"] == 0
    return out, refine


def counts_on(p: ShoulderParameters, D: np.ndarray, t3: np.ndarray, crowded: np.ndarray,
              S0: int) -> tuple[dict, np.ndarray]:
    """Counts of the chains ``p`` (det(J) coefficients D) sampled at t3 (n, S) sorted in [-pi, pi), a grid refined
    from S0 uniform samples, and the rows to count again with FINE_SAMPLES (``crowded`` rows among them)."""
    g = Loops(p, D, t3)
    _lines(g)
    _branches(g)
    _sign_changes(g)
    _turning_points(g)
    _four_solutions(g)
    _suspects(g, crowded)
    return _assemble(g, S0)
