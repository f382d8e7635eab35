"""Holes and regions of the half cross-section: the tree code (holes, 2-IKS regions, 4-IKS regions).

The faces of the arrangement of WS1 and WS2 in the half-plane rho >= 0 are
found by a sweep in rho over the exact curves, not by rastering the IK:

1. Each image curve theta2 -> (rho, z)(theta2, psi(theta2) + k pi) is cut into
   *pieces* at its breakpoints: the parameters where rho is extremal along the
   curve (zeros of d(rho^2)/d c2 by :func:`kinematics.curve_roots.half_circle_roots`,
   and theta2 = 0, pi, always critical by symmetry; cusps are among them,
   since the image velocity vanishes there) and the configurations of every
   node (:func:`kinematics.nodes.find_nodes`). A piece is monotonic in rho and
   meets no other piece in its interior, so the face just above it (in z) and
   the face just below it are each one face all along it.
2. Between consecutive breakpoint values of rho (*slabs*, the first one from
   the axis rho = 0) the pieces spanning the slab are ordered by z at its
   middle (z from bisection on the monotonic piece); the face above one
   piece is the face below the next one, and the faces above the top piece and
   below the bottom piece are the unbounded outer face. A union-find gives the
   faces.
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

from .curve_roots import half_circle_roots, theta2_grid
from .design import Design, require_design
from .nodes import Node, find_nodes

__all__ = ["TreeCode", "tree_code"]

_BISECTION_STEPS = 60
_FD_STEP = 1e-4
#: Breakpoint values of rho closer than this (relative to the reach) are one event, and gap
#: intervals on a slab boundary overlap when they share more than this length.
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
    """True where the fold side of the curve at theta2 = t is +z (the piece is a graph z(rho))."""
    c2 = np.cos(t)
    a, b = 1.0 + c2 * d3, c2 * r2
    t3 = np.arctan2(sigma * b, sigma * a)
    h = _FD_STEP
    # Jacobian of (theta2, theta3) -> (rho, z) by central differences, then its null vector
    r_p2, z_p2 = _map(t + h, t3, d3, d4, r2)
    r_m2, z_m2 = _map(t - h, t3, d3, d4, r2)
    r_p3, z_p3 = _map(t, t3 + h, d3, d4, r2)
    r_m3, z_m3 = _map(t, t3 - h, d3, d4, r2)
    M = np.array([[r_p2 - r_m2, r_p3 - r_m3], [z_p2 - z_m2, z_p3 - z_m3]]) / (2 * h)
    row = M[0] if np.hypot(*M[0]) >= np.hypot(*M[1]) else M[1]
    w = np.array([-row[1], row[0]]) / np.hypot(*row)
    r0, z0 = _map(t, t3, d3, d4, r2)
    rp, zp = _map(t + h * w[0], t3 + h * w[1], d3, d4, r2)
    rm, zm = _map(t - h * w[0], t3 - h * w[1], d3, d4, r2)
    D2 = np.array([rp + rm - 2 * r0, zp + zm - 2 * z0])
    # tangent of the image curve: d(rho, z)/d theta2 along the curve
    (ra, za), (rb, zb) = _rho_z(t + h, d3, d4, r2, sigma), _rho_z(t - h, d3, d4, r2, sigma)
    T = np.array([ra - rb, za - zb])
    cross = T[0] * D2[1] - T[1] * D2[0]
    return bool((cross > 0) == (T[0] > 0))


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


def _breakpoints(d3, d4, r2, sigma, nodes: list[Node], samples: int) -> np.ndarray:
    """Sorted breakpoints of branch sigma over [-pi, pi] (both ends)."""
    d3a, d4a, r2a = np.array([d3]), np.array([d4]), np.array([r2])

    def drho2(rows, t):
        u, v, _, du, dv = _curve(t, d3a[rows], d4a[rows], r2a[rows], sigma)
        return u * du + v * dv

    _, crit = half_circle_roots(drho2, theta2_grid(d3a, r2a, samples))
    name = "WS1" if sigma < 0 else "WS2"
    at_nodes = [float(nd.q_a[1]) for nd in nodes if nd.curves[0] == name]
    at_nodes += [float(nd.q_b[1]) for nd in nodes if nd.curves[1] == name]
    pts = np.concatenate([[-np.pi, 0.0, np.pi], crit, -crit, at_nodes])
    pts = np.unique(pts)
    return pts


def tree_code(design: Design, samples: int = 256) -> TreeCode:
    """The tree code (holes, 2-IKS regions, 4-IKS regions) of the half cross-section (module docstring)."""
    require_design(design)
    nodes = find_nodes(design, samples=max(samples, 64))
    nd = design.normalized()
    d3, d4, r2 = nd.d3, nd.d4, nd.r2
    lo_t, hi_t, sig = [], [], []
    for sigma in (-1.0, 1.0):
        bp = _breakpoints(d3, d4, r2, sigma, nodes, samples)
        keep = np.diff(bp) > 1e-12
        lo_t.append(bp[:-1][keep])
        hi_t.append(bp[1:][keep])
        sig.append(np.full(int(keep.sum()), sigma))
    lo_t, hi_t, sig = np.concatenate(lo_t), np.concatenate(hi_t), np.concatenate(sig)
    r_lo, _ = _rho_z(lo_t, d3, d4, r2, sig)
    r_hi, _ = _rho_z(hi_t, d3, d4, r2, sig)
    rmin, rmax = np.minimum(r_lo, r_hi), np.maximum(r_lo, r_hi)
    reach = float(max(rmax.max(), 1.0))
    tol = _TOL_SLAB * reach
    events = np.unique(np.concatenate([[0.0], rmin, rmax]))
    events = events[np.concatenate([[True], np.diff(events) > tol])]  # merge coincident values
    a, b = events[:-1], events[1:]
    mids = 0.5 * (a + b)
    # (slab, piece) pairs where the piece spans the slab; z at the slab's middle and ends
    si, pi = np.nonzero((rmin[None, :] < mids[:, None]) & (rmax[None, :] > mids[:, None]))
    up = r_hi[pi] > r_lo[pi]  # rho increases with theta2 on the piece
    z_mid, z_a, z_b = (_z_at(target, lo_t[pi], hi_t[pi], up, d3, d4, r2, sig[pi])
                       for target in (mids[si], a[si], b[si]))
    # at a piece's own end use its exact end point (bisection is only sqrt(eps) accurate at a turn)
    z_lo, z_hi = _rho_z(lo_t[pi], d3, d4, r2, sig[pi])[1], _rho_z(hi_t[pi], d3, d4, r2, sig[pi])[1]
    for zz, target in ((z_a, a[si]), (z_b, b[si])):
        zz[:] = np.where(np.abs(r_lo[pi] - target) <= tol, z_lo, np.where(np.abs(r_hi[pi] - target) <= tol, z_hi, zz))
    order = np.lexsort((z_mid, si))
    si, pi, z_a, z_b = si[order], pi[order], z_a[order], z_b[order]
    # gap nodes: slab s has k_s pieces and k_s + 1 gaps (the first and last are the outer face)
    slabs = [np.flatnonzero(si == s) for s in range(mids.size)]
    base = np.cumsum([0] + [len(ix) + 1 for ix in slabs])
    parent = list(range(int(base[-1])))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    outer = 0
    for s, ix in enumerate(slabs):
        parent[find(int(base[s]))] = find(outer)
        parent[find(int(base[s] + len(ix)))] = find(outer)
    # faces continue across a slab boundary where the gap intervals on the line rho = b[s] overlap
    for s in range(mids.size - 1):
        right = np.concatenate([[-np.inf], z_b[slabs[s]], [np.inf]])
        left = np.concatenate([[-np.inf], z_a[slabs[s + 1]], [np.inf]])
        lo = np.maximum(right[:-1, None], left[None, :-1])
        hi = np.minimum(right[1:, None], left[None, 1:])
        for i, j in zip(*np.nonzero(hi - lo > tol)):
            parent[find(int(base[s] + i))] = find(int(base[s + 1] + j))
    # IK counts: count(gap above piece) - count(gap below) = +-2 from the fold side
    step = {p: (2 if _fold_above(0.5 * (lo_t[p] + hi_t[p]), d3, d4, r2, sig[p]) else -2) for p in np.unique(pi)}
    pairs = [(find(int(base[s] + i + 1)), find(int(base[s] + i)), step[int(p)])
             for s, ix in enumerate(slabs) for i, p in enumerate(pi[ix])]
    count = {find(outer): 0}
    consistent, changed = True, True
    while changed:
        changed = False
        for above, below, dlt in pairs:
            if above in count and below not in count:
                count[below] = count[above] - dlt
                changed = True
            elif below in count and above not in count:
                count[above] = count[below] + dlt
                changed = True
            elif above in count and below in count and count[above] - count[below] != dlt:
                consistent = False
    faces = {find(x) for x in range(int(base[-1]))}
    if any(f not in count for f in faces) or any(c not in (0, 2, 4) for c in count.values()):
        consistent = False
    at_axis = {find(int(base[0] + i)) for i in range(len(slabs[0]) + 1)} if slabs else set()
    inner = [f for f in faces if f != find(outer)]
    holes = sum(1 for f in inner if count.get(f) == 0 and f not in at_axis)
    voids = sum(1 for f in inner if count.get(f) == 0 and f in at_axis)
    return TreeCode(holes=holes, regions2=sum(1 for f in inner if count.get(f) == 2),
                    regions4=sum(1 for f in inner if count.get(f) == 4), axis_voids=voids,
                    faces=len(faces), consistent=consistent)


def _z_at(target, tl, th, up, d3, d4, r2, sig):
    """z where each monotonic piece [tl, th] (theta2) has rho = target, by bisection."""
    tl, th = tl.copy(), th.copy()
    for _ in range(_BISECTION_STEPS):
        tm = 0.5 * (tl + th)
        rm, _ = _rho_z(tm, d3, d4, r2, sig)
        below = (rm < target) == up
        tl = np.where(below, tm, tl)
        th = np.where(below, th, tm)
    return _rho_z(0.5 * (tl + th), d3, d4, r2, sig)[1]
