"""Holes and regions of the half cross-section: the tree code (holes, 2-IKS regions, 4-IKS regions).

The faces of the arrangement of WS1 and WS2 in the half-plane rho >= 0 are
found by a sweep in rho over the exact curves, not by rastering the IK:

1. Each image curve theta2 -> (rho, z)(theta2, psi(theta2) + k pi) is cut into
   *pieces* at its breakpoints: the parameters where rho is extremal along the
   curve (zeros of d(rho^2)/d c2 by :func:`kinematics.curve_roots.half_circle_roots`,
   and theta2 = 0, pi, always critical by symmetry; cusps are among them,
   since the image velocity vanishes there) and the configurations of every
   node (the zeros of the margin of :mod:`kinematics.nodes` and the line
   crossings). A piece is monotonic in rho and meets no other piece in its
   interior, so the face just above it (in z) and the face just below it are
   each one face all along it.
2. Between consecutive breakpoint values of rho (*slabs*, the first one from
   the axis rho = 0) the pieces spanning a slab are ordered by z at its middle
   (z by root finding on the monotonic piece); consecutive pieces bound a
   *gap*, and the gaps above the top piece and below the bottom piece are the
   unbounded outer face. Two gaps of neighbouring slabs are one face where
   their z-intervals on the common boundary rho = const overlap (a turning
   point or a node on the boundary closes an interval to a point, so it links
   nothing). A piece whose rho-extent is below the slab tolerance (a cusp next
   to a turning point, e.g. near d4 = r2 / (d3^2 - 1), where the cusp of S1
   meets the turning point c2 = -1/d3) spans no slab: it is a *wall* on its
   boundary, and no link passes through it. The faces are the connected
   components of this graph of gaps (:mod:`kinematics.face_graph`). The z of a
   piece is solved once per slab boundary, and only on theta2 in [0, pi]: the
   mirror piece has the same rho and the opposite z.
3. Crossing a piece changes the number of IK solutions by 2: the fold side
   (the side with two more solutions) is the side of D^2 F (w, w), w the null
   vector of the 2 x 2 Jacobian of (theta2, theta3) -> (rho, z) (second-order
   Taylor term at a fold, analytic derivatives). From the outer face (0
   solutions) this fixes the count of every face; a contradiction, or a face
   whose count differs from the number of IK solutions at a point inside it
   (real roots of the IK quartic), is reported (``consistent`` False), and so
   is a design outside :data:`TREE_CODE_RATIOS`.

Counting convention (checked against the paper's tree codes in
``docs/validation.md``): the half cross-section is bounded by the axis rho = 0.
A face that touches the axis is one region (in 3-D it is a solid of
revolution around the axis, still one region), so the axis never splits or
merges faces. A hole is a bounded face with 0 IK solutions (not the unbounded
outer face) that does not touch the axis (in 3-D a void enclosed by the
workspace); a 0-solution face that touches the axis is an axis void
(``TreeCode.axis_voids``), counted apart: in 3-D it is a spindle around the axis
that meets the outer void, not a hole (docs/validation.md). The isolated image points of the singular lines are not
faces and do not split them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .arrangement import LineCrossings, normalised_lengths
from .curve_roots import half_circle_roots, theta2_grid
from .design import Design, require_design
from .face_graph import face_counts, grouped_searchsorted, ranges
from .errors import DegenerateDesignError
from .nodes import generic_node_roots

__all__ = ["TREE_CODE_RATIOS", "TreeCode", "tree_code", "tree_codes"]

#: The tree code is reported only where d3/d2, d4/d2 and |r2|/d2 all lie in this range (else it is
#: unknown, ``consistent`` False): seeded samples log-uniform in [0.005, 20]^3 (10,000 designs) give
#: the WT table's code on every design, wider boxes do not (the float64 sweep merges features
#: below ~1e-10 of the reach); docs/validation.md, "Workspace topologies".
TREE_CODE_RATIOS = (5e-3, 20.0)
_ILLINOIS_STEPS = 10
_BISECTION_STEPS = 14
#: Piece ends with rho below this (relative to the reach) are on the axis, and gap intervals on
#: a slab boundary overlap when they share more than this length.
_TOL_SLAB = 1e-10


def _curve(t, d3, d4, r2, sigma):
    """u, v, z and their derivatives in c2 along branch sigma (normalised design), t = theta2."""
    c2, s2 = np.cos(t), np.sin(t)
    a, b = 1.0 + c2 * d3, c2 * r2
    N2 = a * a + b * b
    N = np.sqrt(N2)
    c3, s3 = sigma * a / N, sigma * b / N
    dpsi = r2 / N2  # d psi / d c2
    A = d3 + c3 * d4
    u, v, z = 1.0 + c2 * A, r2 + s3 * d4, -s2 * A
    du = A - c2 * s3 * d4 * dpsi
    dv = c3 * d4 * dpsi
    return u, v, z, du, dv


def _rho_z(t, d3, d4, r2, sigma):
    u, v, z, _, _ = _curve(t, d3, d4, r2, sigma)
    return np.hypot(u, v), z


def _rho(t, d3, d4, r2, sigma):
    """rho alone along branch sigma (the arithmetic of :func:`_curve`, without the derivatives)."""
    c2 = np.cos(t)
    a, b = 1.0 + c2 * d3, c2 * r2
    N = np.sqrt(a * a + b * b)
    A = d3 + sigma * a / N * d4
    return np.hypot(1.0 + c2 * A, r2 + sigma * b / N * d4)


def _fold_above(t, d3, d4, r2, sigma) -> np.ndarray:
    """True where the fold side of the curve at theta2 = t is +z (arrays broadcast; the piece is a graph z(rho)).

    Analytic derivatives of F(theta2, theta3) = (rho, z), rho = |(u, v)|,
    u = d2 + c2 A, v = r2 + s3 d4, z = -s2 A, A = d3 + c3 d4 (normalised, d2 = 1):
    w is the null vector of the 2 x 2 Jacobian, D2 = D^2 F (w, w) points to the side
    with two more solutions, T = dF/d theta2 along the curve (d theta3 / d theta2 =
    d psi / d theta2 = -s2 r2 / (a^2 + b^2)).
    """
    c2, s2 = np.cos(t), np.sin(t)
    a, b = 1.0 + c2 * d3, c2 * r2
    N2 = a * a + b * b
    N = np.sqrt(N2)
    c3, s3 = sigma * a / N, sigma * b / N
    A = d3 + c3 * d4
    u, v = 1.0 + c2 * A, r2 + s3 * d4
    rho = np.hypot(u, v)
    u2, u3, v3 = -s2 * A, -c2 * s3 * d4, c3 * d4  # first derivatives (v2 = 0)
    z2, z3 = -c2 * A, s2 * s3 * d4
    r2_, r3_ = u * u2 / rho, (u * u3 + v * v3) / rho
    first = np.hypot(r2_, r3_) >= np.hypot(z2, z3)
    w2, w3 = np.where(first, -r3_, -z3), np.where(first, r2_, z2)
    du, dv, dz = u2 * w2 + u3 * w3, v3 * w3, z2 * w2 + z3 * w3  # D F (w)
    ddu = -c2 * A * w2 * w2 + 2.0 * s2 * s3 * d4 * w2 * w3 - c2 * c3 * d4 * w3 * w3  # D^2 u (w, w)
    ddv = -s3 * d4 * w3 * w3
    D2z = s2 * A * w2 * w2 + 2.0 * c2 * s3 * d4 * w2 * w3 + s2 * c3 * d4 * w3 * w3
    D2r = (u * ddu + v * ddv + du * du + dv * dv) / rho - (u * du + v * dv) ** 2 / rho ** 3
    dpsi = -s2 * r2 / N2
    Tr, Tz = r2_ + r3_ * dpsi, z2 + z3 * dpsi
    return (Tr * D2z - Tz * D2r > 0) == (Tr > 0)


@dataclass(frozen=True)
class TreeCode:
    """Faces of the half cross-section.

    holes : int, faces with 0 IK solutions that are bounded and do not touch the axis rho = 0
    regions2, regions4 : int, faces with 2 and 4 IK solutions
    axis_voids : int, faces with 0 IK solutions that touch the axis (not holes: module docstring)
    faces : int, all faces including the outer one
    consistent : bool, the IK counts of the faces are consistent, agree with the inverse kinematics at a
        point of each face, and the design is inside TREE_CODE_RATIOS (else the counts are unreliable)
    """

    holes: int
    regions2: int
    regions4: int
    axis_voids: int
    faces: int
    consistent: bool

    @property
    def code(self) -> tuple[int, int, int] | None:
        return (self.holes, self.regions2, self.regions4) if self.consistent else None


def _pieces(d3, d4, r2, grid, node_roots, lines):
    """The pieces of every design: (design, sigma, lo_t, hi_t, canonical piece, z sign), each
    ndarray (p,), sorted by (design, sigma, lo_t); the canonical piece is an index into them.

    Breakpoints (module docstring, step 1) on theta2 in [0, pi]; the curves are even in theta2
    with z odd, so the piece [-hi, -lo] is the mirror of [lo, hi] (same rho, z negated): its
    canonical piece is [lo, hi] and its z sign -1.
    """
    n = d3.size
    rows, ts = [np.repeat(np.arange(2 * n), 2)], [np.tile([0.0, np.pi], 2 * n)]
    for k, sigma in enumerate((-1, 1)):
        def drho2(r, t, sigma=float(sigma)):
            u, v, _, du, dv = _curve(t, d3[r], d4[r], r2[r], sigma)
            return u * du + v * dv

        crit_rows, crit = half_circle_roots(drho2, grid)
        node_rows, node_t, _ = node_roots[sigma]
        lr, lj = np.nonzero(lines.crosses & (lines.sigma == sigma))
        rows += [2 * crit_rows + k, 2 * node_rows + k, 2 * lr + k]  # group: 2 design + branch
        ts += [crit, node_t, lines.theta2[lr, lj]]
    g, t = np.concatenate(rows), np.concatenate(ts)
    o = np.lexsort((t, g))
    g, t = g[o], t[o]
    new = np.concatenate([[True], (g[1:] != g[:-1]) | (t[1:] != t[:-1])])  # np.unique per group
    g, t = g[new], t[new]
    keep = (g[1:] == g[:-1]) & (t[1:] - t[:-1] > 1e-12)
    pg, lo, hi = g[:-1][keep], t[:-1][keep], t[1:][keep]
    k = pg.size
    des = np.concatenate([pg // 2, pg // 2])
    sig = np.concatenate([np.where(pg % 2 == 1, 1.0, -1.0)] * 2)
    lo_t, hi_t = np.concatenate([lo, -hi]), np.concatenate([hi, -lo])
    zsign = np.concatenate([np.ones(k), -np.ones(k)])
    o = np.lexsort((lo_t, sig, des))
    position = np.empty(2 * k, dtype=int)
    position[o] = np.arange(2 * k)
    canon = position[np.concatenate([np.arange(k), np.arange(k)])[o]]
    return des[o], sig[o], lo_t[o], hi_t[o], canon, zsign[o]


def tree_codes(d3, d4, r2, samples: int = 128) -> list[TreeCode]:
    """Tree codes of normalised designs (1-D arrays, d2 = 1, r2 != 0), one :class:`TreeCode` each.

    Everything (root finding of the nodes and of the rho-extremal points, the slabs,
    the evaluations of z, the face graph) runs vectorised over the whole batch.
    """
    d3, d4, r2 = normalised_lengths(1.0, d3, d4, r2)
    grid = theta2_grid(d3, r2, samples)
    return tree_codes_from_roots(d3, d4, r2, grid, generic_node_roots(d3, d4, r2, grid=grid),
                                 LineCrossings(d3, d4, r2))


def tree_codes_from_roots(d3, d4, r2, grid, node_roots, lines) -> list[TreeCode]:
    """:func:`tree_codes` of normalised, validated designs whose node roots
    (:func:`kinematics.nodes.generic_node_roots` on ``grid``) and line crossings are known."""
    n = d3.size
    des, sig, lo_t, hi_t, canon, zsign = _pieces(d3, d4, r2, grid, node_roots, lines)
    D3, D4, R2 = d3[des], d4[des], r2[des]
    r_lo, z_lo = _rho_z(lo_t, D3, D4, R2, sig)
    r_hi, z_hi = _rho_z(hi_t, D3, D4, R2, sig)
    # a curve through the axis reaches rho = 0 only to rounding: snap such ends to the axis
    reach = np.hypot(1.0 + D3, R2) + D4
    r_lo = np.where(r_lo <= _TOL_SLAB * reach, 0.0, r_lo)
    r_hi = np.where(r_hi <= _TOL_SLAB * reach, 0.0, r_hi)
    rmin, rmax = np.minimum(r_lo, r_hi), np.maximum(r_lo, r_hi)
    step = np.where(_fold_above(0.5 * (lo_t + hi_t), D3, D4, R2, sig), 2, -2)
    # slab boundaries of every design: 0 and the rho of every piece end, values within tol as one
    pmax = np.full(n, -np.inf)
    np.maximum.at(pmax, des, rmax)
    tol_design = _TOL_SLAB * np.maximum(pmax, 1.0)
    ev_d = np.concatenate([np.arange(n), des, des])
    ev_v = np.concatenate([np.zeros(n), rmin, rmax])
    o = np.lexsort((ev_v, ev_d))
    ev_d, ev_v = ev_d[o], ev_v[o]
    start = np.concatenate([[True], ev_d[1:] != ev_d[:-1]])
    uniq = start | np.concatenate([[False], ev_v[1:] != ev_v[:-1]])
    ev_d, ev_v, start = ev_d[uniq], ev_v[uniq], start[uniq]
    gap = np.concatenate([[np.inf], np.diff(ev_v)])
    kept = start | (gap > tol_design[ev_d])
    ev_d, ev_v = ev_d[kept], ev_v[kept]
    inner = ev_d[1:] == ev_d[:-1]
    slab_a, slab_b, slab_d = ev_v[:-1][inner], ev_v[1:][inner], ev_d[:-1][inner]
    slab_ev = np.flatnonzero(inner)  # event index of each slab's left boundary (right: + 1)
    mids = 0.5 * (slab_a + slab_b)
    n_slabs = np.bincount(slab_d, minlength=n)
    # (slab, piece) pairs: the pieces spanning each slab (rmin < mid < rmax)
    s0 = grouped_searchsorted(slab_d, mids, des, rmin, "right")
    s1 = grouped_searchsorted(slab_d, mids, des, rmax, "left")
    pp = np.repeat(np.arange(des.size), np.maximum(s1 - s0, 0))
    si = ranges(s0, s1 - s0)
    o = np.lexsort((pp, si))
    pp, si = pp[o], si[o]
    pieces = (lo_t, hi_t, r_hi > r_lo, D3, D4, R2, sig)
    z_mid = _z_values(canon[pp], si, mids[si], zsign[pp], pieces)
    # the boundary event of each piece end (the merged event at or below its rho)
    w_lo = grouped_searchsorted(ev_d, ev_v, des, r_lo, "right") - 1
    w_hi = grouped_searchsorted(ev_d, ev_v, des, r_hi, "right") - 1
    lo_ev, hi_ev = w_lo[pp], w_hi[pp]
    z_ab = []
    for e in (slab_ev[si], slab_ev[si] + 1):
        target = ev_v[e]
        # at a piece's own end use its exact end point (bisection is only sqrt(eps) accurate at a turn)
        at_lo, at_hi = e == lo_ev, e == hi_ev
        z = np.where(at_lo, z_lo[pp], z_hi[pp])
        need = ~(at_lo | at_hi)
        z[need] = _z_values(canon[pp][need], e[need], target[need], zsign[pp][need], pieces)
        z_ab.append(z)
    # walls: pieces whose two ends fall on one boundary event
    wall = np.flatnonzero(w_lo == w_hi)
    slab_of_left_event = np.full(ev_v.size + 1, -1)
    slab_of_left_event[slab_ev] = np.arange(slab_ev.size)
    wall_b = slab_of_left_event[w_lo[wall] - 1]  # the slab left of the event (-1: none)
    wall_b = np.where(w_lo[wall] > 0, wall_b, -1)
    wz = (np.minimum(z_lo[wall], z_hi[wall]), np.maximum(z_lo[wall], z_hi[wall]))
    slabs = (slab_a, slab_b, d3[slab_d], d4[slab_d], r2[slab_d])
    holes, reg2, reg4, voids, faces, bad = face_counts(n, n_slabs, si, pp, z_mid, z_ab[0], z_ab[1], step,
                                                       tol_design, wall_b, wz, slabs)
    lo, hi = TREE_CODE_RATIOS
    bad = bad | ~np.all([(x >= lo) & (x <= hi) for x in (d3, d4, np.abs(r2))], axis=0)
    return [TreeCode(holes=int(holes[i]), regions2=int(reg2[i]), regions4=int(reg4[i]), axis_voids=int(voids[i]),
                     faces=int(faces[i]), consistent=not bad[i]) for i in range(n)]


def _z_values(piece, where, target, zsign, pieces):
    """zsign * z of the canonical pieces ``piece`` at rho = target; ``where`` (int) names the
    target (a slab or a slab boundary), so each (piece, where) pair is solved once.

    pieces : (lo_t, hi_t, up, d3, d4, r2, sigma) of all pieces (arrays over pieces).
    """
    if piece.size == 0:
        return np.zeros(0)
    key = piece.astype(np.int64) * (int(where.max()) + 1) + where
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    p = piece[first]
    z = _z_at(target[first], *(x[p] for x in pieces))
    return zsign * z[inverse.ravel()]


def tree_code(design: Design, samples: int = 256) -> TreeCode:
    """The tree code (holes, 2-IKS regions, 4-IKS regions) of one design's half cross-section (module docstring)."""
    require_design(design)
    if design.r2 == 0.0:
        raise DegenerateDesignError("r2 = 0 is a non-generic design (S1 and S2 meet)")
    nd = design.normalized()
    return tree_codes([nd.d3], [nd.d4], [nd.r2], samples=samples)[0]


def _z_at(target, tl, th, up, d3, d4, r2, sig):
    """z where each monotonic piece [tl, th] (theta2) has rho = target.

    Illinois (modified regula falsi) steps, which keep the bracket, then bisection
    steps, which shrink it even where rho is nearly flat (next to a turning end).
    """
    tl, th = tl.copy(), th.copy()
    orient = np.where(up, 1.0, -1.0)
    fl = (_rho(tl, d3, d4, r2, sig) - target) * orient  # <= 0
    fh = (_rho(th, d3, d4, r2, sig) - target) * orient  # >= 0
    side = np.zeros(tl.shape, dtype=int)
    for _ in range(_ILLINOIS_STEPS):
        with np.errstate(invalid="ignore", divide="ignore"):
            tm = np.where(fh - fl > 0, th - fh * (th - tl) / (fh - fl), 0.5 * (tl + th))
        tm = np.clip(tm, np.minimum(tl, th), np.maximum(tl, th))
        fm = (_rho(tm, d3, d4, r2, sig) - target) * orient
        low = fm <= 0
        fh = np.where(low & (side == -1), 0.5 * fh, fh)  # Illinois: halve the end kept twice
        fl = np.where(~low & (side == 1), 0.5 * fl, fl)
        tl, fl = np.where(low, tm, tl), np.where(low, fm, fl)
        th, fh = np.where(low, th, tm), np.where(low, fh, fm)
        side = np.where(low, -1, 1)
    for _ in range(_BISECTION_STEPS):
        tm = 0.5 * (tl + th)
        low = ((_rho(tm, d3, d4, r2, sig) - target) * orient) <= 0
        tl, th = np.where(low, tm, tl), np.where(low, th, tm)
    return _rho_z(0.5 * (tl + th), d3, d4, r2, sig)[1]
