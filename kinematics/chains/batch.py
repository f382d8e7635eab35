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
(kinematics.chains.structure, TOL_STRUCTURE): axes 1 and 2 parallel, axes 2 and 3 one line, the
point on axis 3 make an error row with the structure's reason (``require_analysable``); axes 1 and 2 meeting
(kinematics.chains.meeting), axes 2 and 3 parallel and the orthogonal family with r2 = 0 give 0 cusps (a theorem, ChainStructure.no_cusp_reason), non-generic, and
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
from .analysis import NON_GENERIC, UNRESOLVED, theorem_counts
from .boundary import ShoulderParameters, det_coefficients, shoulder_parameters
from .description import MDHChain
from .forward import as_mdh
from .loops import FINE_SAMPLES, REASON_BITS, counts_on
from .sampled import merge_rows, near_line_grid
from .structure import ChainStructure, chain_structure, require_analysable
from .units import power_of_two_units

__all__ = ["ChainCounts", "RowError", "analyse_chains", "analyse_mdh_columns", "DEFAULT_BATCH_SAMPLES", "UNRESOLVED"]

DEFAULT_BATCH_SAMPLES = 192
#: A --chains-csv row is decided by chain_structure when |sin alpha2|, |sin alpha3|, |d2| / L1 or |d4| / L1 (L1 the
#: sum of |lengths|, at least chain_structure's length scale) is below this: 1000 x TOL_STRUCTURE, so every row
#: chain_structure would flag is asked; the others are in general position.
PREFILTER = 1e-6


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
    (axes 1 and 2 parallel, axes 2 and 3 one line, the point on axis 3), gets an ``error`` (the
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
    unit = power_of_two_units(np.max(np.abs(np.stack([dd2, rr2, dd3, rr3, dd4, rr4])), axis=0))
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
            reasons[i] = () if bad else tuple(NON_GENERIC[k] for k in NON_GENERIC if bits & REASON_BITS[k])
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
            merge_rows(out, rows, _refined(p.take(rows), D[rows], t3, crowded[rows], S), p.n)
    return out


def _refined(p: ShoulderParameters, D: np.ndarray, t3: np.ndarray, crowded: np.ndarray, S0: int) -> dict:
    """kinematics.chains.loops.counts_on, with the rows it does not trust counted again with FINE_SAMPLES."""
    out, refine = counts_on(p, D, t3, crowded, S0)
    rows = np.flatnonzero(refine)
    if rows.size:
        merge_rows(out, rows, _counts(p.take(rows), FINE_SAMPLES), p.n)
    return out
