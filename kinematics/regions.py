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
   nothing). The faces are the connected components of this graph of gaps.
3. Crossing a piece changes the number of IK solutions by 2: the fold side
   (the side with two more solutions) is the side of D^2 F (w, w), w the null
   vector of the 2 x 2 Jacobian of (theta2, theta3) -> (rho, z) (second-order
   Taylor term at a fold). From the outer face (0 solutions) this fixes the
   count of every face; a contradiction is reported (``consistent`` False).

Counting convention (checked against the paper's tree codes in
``docs/validation.md``): the half cross-section is bounded by the axis rho = 0.
A face that touches the axis is one region (in 3-D it is a solid of
revolution around the axis, still one region), so the axis never splits or
merges faces. A hole is a face with 0 IK solutions other than the unbounded
outer face, whether it touches the axis or not (in 3-D it is a void enclosed
by the workspace). The isolated image points of the singular lines are not
faces and do not split them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .arrangement import LineCrossings, normalised_lengths
from .curve_roots import half_circle_roots, theta2_grid
from .design import Design, require_design
from .errors import DegenerateDesignError
from .nodes import generic_node_roots

__all__ = ["TreeCode", "tree_code", "tree_codes"]

_ILLINOIS_STEPS = 10
_BISECTION_STEPS = 14
_FD_STEP = 1e-4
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


def _map(t2, t3, d3, d4, r2):
    """(rho, z) of joint angles (theta2, theta3), normalised design."""
    A = d3 + np.cos(t3) * d4
    return np.hypot(1.0 + np.cos(t2) * A, r2 + np.sin(t3) * d4), -np.sin(t2) * A


def _fold_above(t, d3, d4, r2, sigma) -> np.ndarray:
    """True where the fold side of the curve at theta2 = t is +z (arrays broadcast; the piece is a graph z(rho))."""
    c2 = np.cos(t)
    t3 = np.arctan2(sigma * c2 * r2, sigma * (1.0 + c2 * d3))
    h = _FD_STEP
    # Jacobian of (theta2, theta3) -> (rho, z) by central differences, then its null vector w
    r_p2, z_p2 = _map(t + h, t3, d3, d4, r2)
    r_m2, z_m2 = _map(t - h, t3, d3, d4, r2)
    r_p3, z_p3 = _map(t, t3 + h, d3, d4, r2)
    r_m3, z_m3 = _map(t, t3 - h, d3, d4, r2)
    m00, m01, m10, m11 = r_p2 - r_m2, r_p3 - r_m3, z_p2 - z_m2, z_p3 - z_m3
    first = np.hypot(m00, m01) >= np.hypot(m10, m11)
    w2, w3 = np.where(first, -m01, -m11), np.where(first, m00, m10)
    norm = np.hypot(w2, w3)
    w2, w3 = w2 / norm, w3 / norm
    r0, z0 = _map(t, t3, d3, d4, r2)
    rp, zp = _map(t + h * w2, t3 + h * w3, d3, d4, r2)
    rm, zm = _map(t - h * w2, t3 - h * w3, d3, d4, r2)
    D2r, D2z = rp + rm - 2 * r0, zp + zm - 2 * z0
    # tangent of the image curve: d(rho, z)/d theta2 along the curve
    (ra, za), (rb, zb) = _rho_z(t + h, d3, d4, r2, sigma), _rho_z(t - h, d3, d4, r2, sigma)
    Tr, Tz = ra - rb, za - zb
    return (Tr * D2z - Tz * D2r > 0) == (Tr > 0)


@dataclass(frozen=True)
class TreeCode:
    """Faces of the half cross-section.

    holes : int, faces with 0 IK solutions that are bounded and do not touch the axis rho = 0
    regions2, regions4 : int, faces with 2 and 4 IK solutions
    axis_voids : int, faces with 0 IK solutions that touch the axis (not holes: module docstring)
    faces : int, all faces including the outer one
    consistent : bool, the IK counts of the faces are consistent (else the counts are unreliable)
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


def _breakpoint_lists(d3, d4, r2, samples):
    """Per design and branch, the sorted breakpoints over [-pi, pi]: {sigma: list of ndarrays}."""
    n = d3.size
    grid = theta2_grid(d3, r2, samples)
    nodes = generic_node_roots(d3, d4, r2, samples)  # both configurations of a node are zeros
    lines = LineCrossings(d3, d4, r2)
    out = {}
    for sigma in (-1, 1):
        def drho2(rows, t, sigma=float(sigma)):
            u, v, _, du, dv = _curve(t, d3[rows], d4[rows], r2[rows], sigma)
            return u * du + v * dv

        crit_rows, crit = half_circle_roots(drho2, grid)
        node_rows, node_t, _ = nodes[sigma]
        lr, lj = np.nonzero(lines.crosses & (lines.sigma == sigma))
        rows = np.concatenate([crit_rows, node_rows, lr])
        ts = np.concatenate([crit, node_t, lines.theta2[lr, lj]])
        order = np.argsort(rows, kind="stable")
        rows, ts = rows[order], ts[order]
        cuts = np.searchsorted(rows, np.arange(n + 1))
        out[sigma] = [np.unique(np.concatenate([[-np.pi, 0.0, np.pi], ts[a:b], -ts[a:b]]))
                      for a, b in zip(cuts[:-1], cuts[1:])]
    return out


def tree_codes(d3, d4, r2, samples: int = 128) -> list[TreeCode]:
    """Tree codes of normalised designs (1-D arrays, d2 = 1, r2 != 0), one :class:`TreeCode` each.

    The root finding (nodes, rho-extremal points), the evaluations of z and the face
    graph (connected components) run vectorised over the whole batch; only the
    planning of each design's slabs loops over designs.
    """
    d3, d4, r2 = normalised_lengths(1.0, d3, d4, r2)
    n = d3.size
    bps = _breakpoint_lists(d3, d4, r2, samples)
    # pieces of every design: [lo_t, hi_t] on branch sig
    lo_t, hi_t, sig, des = [], [], [], []
    for i in range(n):
        for sigma in (-1, 1):
            bp = bps[sigma][i]
            keep = np.diff(bp) > 1e-12
            lo_t.append(bp[:-1][keep])
            hi_t.append(bp[1:][keep])
            sig.append(np.full(int(keep.sum()), float(sigma)))
            des.append(np.full(int(keep.sum()), i))
    lo_t, hi_t, sig, des = (np.concatenate(x) for x in (lo_t, hi_t, sig, des))
    D3, D4, R2 = d3[des], d4[des], r2[des]
    r_lo, z_lo = _rho_z(lo_t, D3, D4, R2, sig)
    r_hi, z_hi = _rho_z(hi_t, D3, D4, R2, sig)
    # a curve through the axis reaches rho = 0 only to rounding: snap such ends to the axis
    reach = np.hypot(1.0 + D3, R2) + D4
    r_lo = np.where(r_lo <= _TOL_SLAB * reach, 0.0, r_lo)
    r_hi = np.where(r_hi <= _TOL_SLAB * reach, 0.0, r_hi)
    rmin, rmax = np.minimum(r_lo, r_hi), np.maximum(r_lo, r_hi)
    step = np.where(_fold_above(0.5 * (lo_t + hi_t), D3, D4, R2, sig), 2, -2)
    cuts = np.searchsorted(des, np.arange(n + 1))
    # slabs of every design and the (slab, piece) pairs
    plans, pair_piece, pair_mid, pair_a, pair_b = [], [], [], [], []
    for i in range(n):
        p0, p1 = cuts[i], cuts[i + 1]
        tol = _TOL_SLAB * float(max(rmax[p0:p1].max(), 1.0))
        events = np.unique(np.concatenate([[0.0], rmin[p0:p1], rmax[p0:p1]]))
        events = events[np.concatenate([[True], np.diff(events) > tol])]  # one event for values within tol
        a, b = events[:-1], events[1:]
        mids = 0.5 * (a + b)
        si, pj = np.nonzero((rmin[None, p0:p1] < mids[:, None]) & (rmax[None, p0:p1] > mids[:, None]))
        plans.append((si, pj + p0, a, b, tol, mids.size))
        pair_piece.append(pj + p0)
        pair_mid.append(mids[si])
        pair_a.append(a[si])
        pair_b.append(b[si])
    pp = np.concatenate(pair_piece)
    up = r_hi[pp] > r_lo[pp]
    args = (lo_t[pp], hi_t[pp], up, D3[pp], D4[pp], R2[pp], sig[pp])
    z_mid, z_a, z_b = (_z_at(np.concatenate(t), *args) for t in (pair_mid, pair_a, pair_b))
    ta, tb = np.concatenate(pair_a), np.concatenate(pair_b)
    # at a piece's own end use its exact end point (bisection is only sqrt(eps) accurate at a turn)
    tol_all = np.concatenate([np.full(len(x), plan[4]) for x, plan in zip(pair_piece, plans)])
    for zz, target in ((z_a, ta), (z_b, tb)):
        zz[:] = np.where(np.abs(r_lo[pp] - target) <= tol_all, z_lo[pp],
                         np.where(np.abs(r_hi[pp] - target) <= tol_all, z_hi[pp], zz))
    n_slabs = np.array([plan[5] for plan in plans])
    slab_first = np.concatenate([[0], np.cumsum(n_slabs)[:-1]])
    pair_design = np.repeat(np.arange(n), [len(x) for x in pair_piece])
    si_glob = slab_first[pair_design] + np.concatenate([plan[0] for plan in plans])
    tol_design = np.array([plan[4] for plan in plans])
    return _faces(n, n_slabs, si_glob, pp, z_mid, z_a, z_b, step, tol_design)


def _faces(n, n_slabs, si_glob, pp, z_mid, z_a, z_b, step, tol_design) -> list[TreeCode]:
    """Faces of every design from its slabs (module docstring, steps 2 and 3), vectorised.

    Graph nodes: the gaps of every slab (a slab with k pieces has k + 1 gaps, the
    first and last on the outer face) and one outer node per design; edges: outer
    gaps to the outer node, and gaps of consecutive slabs whose z-intervals on
    their common boundary overlap by more than tol. Faces are the connected
    components; the IK counts propagate from the outer face through the pieces.
    """
    G = int(n_slabs.sum())
    slab_design = np.repeat(np.arange(n), n_slabs)
    order = np.lexsort((z_mid, si_glob))
    sg, pc, za, zb = si_glob[order], pp[order], z_a[order], z_b[order]
    cnt = np.bincount(sg, minlength=G)
    gap_base = np.concatenate([[0], np.cumsum(cnt + 1)[:-1]])
    total = int((cnt + 1).sum())
    rank = np.arange(sg.size) - np.searchsorted(sg, sg)
    outer_node = total + slab_design
    rows = [gap_base, gap_base + cnt]
    cols = [outer_node, outer_node]
    # overlaps across the boundary between slab g and g + 1 of one design
    inner = np.zeros(G, dtype=bool)
    inner[:-1] = slab_design[:-1] == slab_design[1:]
    take_r, take_l = inner[sg], np.concatenate([[False], inner])[sg]
    B = np.concatenate([sg[take_r], sg[take_l] - 1])
    V = np.concatenate([zb[take_r], za[take_l]])
    is_r = np.concatenate([np.ones(np.count_nonzero(take_r), int), np.zeros(np.count_nonzero(take_l), int)])
    o = np.lexsort((V, B))
    B, V, is_r = B[o], V[o], is_r[o]
    if B.size:
        first = np.searchsorted(B, B)
        cum_r = np.cumsum(is_r)
        cum_l = np.cumsum(1 - is_r)
        cum_r = cum_r - (cum_r[first] - is_r[first])
        cum_l = cum_l - (cum_l[first] - (1 - is_r[first]))
        ok = (B[1:] == B[:-1]) & (V[1:] - V[:-1] > tol_design[slab_design[B[:-1]]])
        e = np.flatnonzero(ok)
        rows.append(gap_base[B[e]] + cum_r[e])
        cols.append(gap_base[B[e] + 1] + cum_l[e])
    r, c = np.concatenate(rows), np.concatenate(cols)
    N = total + n
    _, lab = connected_components(coo_matrix((np.ones(r.size), (r, c)), shape=(N, N)), directed=False)
    # IK counts: count(gap above piece) - count(gap below) = +-2 from the fold side
    A, Bc, delta = lab[gap_base[sg] + rank + 1], lab[gap_base[sg] + rank], step[pc].astype(float)
    count = np.full(lab.max() + 1, np.nan)
    count[lab[total:]] = 0.0
    for _ in range(4 * int(cnt.max(initial=0)) + 4):
        ka, kb = ~np.isnan(count[A]), ~np.isnan(count[Bc])
        set_a, set_b = kb & ~ka, ka & ~kb
        if not (set_a.any() or set_b.any()):
            break
        count[A[set_a]] = count[Bc[set_a]] + delta[set_a]
        count[Bc[set_b]] = count[A[set_b]] - delta[set_b]
    bad = np.zeros(n, dtype=bool)
    bad[slab_design[sg[~(count[A] - count[Bc] == delta)]]] = True
    node_design = np.concatenate([np.repeat(slab_design, cnt + 1), np.arange(n)])
    comp_design = np.zeros(count.size, dtype=int)
    comp_design[lab] = node_design
    is_outer = np.zeros(count.size, dtype=bool)
    is_outer[lab[total:]] = True
    at_axis = np.zeros(count.size, dtype=bool)
    first_slab = np.concatenate([[0], np.cumsum(n_slabs)[:-1]])
    axis_gaps = np.concatenate([gap_base[g] + np.arange(cnt[g] + 1) for g in first_slab[n_slabs > 0]] or [[0]])
    at_axis[lab[axis_gaps.astype(int)]] = n_slabs.sum() > 0
    bad[comp_design[np.isnan(count) | ~np.isin(count, (0.0, 2.0, 4.0))]] = True
    faces = np.bincount(comp_design, minlength=n)
    inner_face = ~is_outer

    def tally(mask):
        return np.bincount(comp_design[mask], minlength=n)

    holes = tally(inner_face & (count == 0) & ~at_axis)
    voids = tally(inner_face & (count == 0) & at_axis)
    reg2, reg4 = tally(inner_face & (count == 2)), tally(inner_face & (count == 4))
    return [TreeCode(holes=int(holes[i]), regions2=int(reg2[i]), regions4=int(reg4[i]), axis_voids=int(voids[i]),
                     faces=int(faces[i]), consistent=not bad[i]) for i in range(n)]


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
    fl = (_rho_z(tl, d3, d4, r2, sig)[0] - target) * np.where(up, 1.0, -1.0)  # <= 0
    fh = (_rho_z(th, d3, d4, r2, sig)[0] - target) * np.where(up, 1.0, -1.0)  # >= 0
    side = np.zeros(tl.shape, dtype=int)
    for _ in range(_ILLINOIS_STEPS):
        with np.errstate(invalid="ignore", divide="ignore"):
            tm = np.where(fh - fl > 0, th - fh * (th - tl) / (fh - fl), 0.5 * (tl + th))
        tm = np.clip(tm, np.minimum(tl, th), np.maximum(tl, th))
        fm = (_rho_z(tm, d3, d4, r2, sig)[0] - target) * np.where(up, 1.0, -1.0)
        low = fm <= 0
        fh = np.where(low & (side == -1), 0.5 * fh, fh)  # Illinois: halve the end kept twice
        fl = np.where(~low & (side == 1), 0.5 * fl, fl)
        tl, fl = np.where(low, tm, tl), np.where(low, fm, fl)
        th, fh = np.where(low, th, tm), np.where(low, fh, fm)
        side = np.where(low, -1, 1)
    for _ in range(_BISECTION_STEPS):
        tm = 0.5 * (tl + th)
        low = ((_rho_z(tm, d3, d4, r2, sig)[0] - target) * np.where(up, 1.0, -1.0)) <= 0
        tl, th = np.where(low, tm, tl), np.where(low, th, tm)
    return _rho_z(0.5 * (tl + th), d3, d4, r2, sig)[1]
