"""The face graph of the half cross-section's sweep (:mod:`kinematics.regions`, steps 2 and 3), vectorised
over designs: gaps of the slabs, their links across slab boundaries, connected components, the IK
count of every face (propagated through the pieces' fold sides and checked against the inverse
kinematics at one point of each face), and the tally into holes and regions.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["face_counts", "grouped_searchsorted", "ik_root_count", "ranges"]

#: The IK check of each face: its point is in the face's widest gap, at _IK_AT of its height; an
#: eigenvalue with |imag| below _IK_REAL (relative) is a real root; a leading coefficient below
#: _IK_DEGENERATE (relative) skips the check.
_IK_AT = 0.382
_IK_REAL = 1e-7
_IK_DEGENERATE = 1e-9


def ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Concatenated ranges starts[k] + arange(lengths[k])."""
    lengths = np.maximum(lengths, 0)
    offset = np.repeat(np.cumsum(lengths) - lengths, lengths)
    return np.repeat(starts, lengths) + np.arange(offset.size) - offset


def grouped_searchsorted(g, v, qg, qv, side: str) -> np.ndarray:
    """np.searchsorted of each query qv in the values v of its group qg; v sorted by (g, v).

    Returns the global index into v (as if each group were searched on its own, then offset).
    """
    first = 1 if side == "left" else 0  # 'left': a query goes before equal values
    typ = np.concatenate([np.full(v.size, first), np.full(qv.size, 1 - first)])
    order = np.lexsort((typ, np.concatenate([v, qv]), np.concatenate([g, qg])))
    is_data = order < v.size
    before = np.cumsum(is_data) - is_data
    out = np.empty(qv.size, dtype=int)
    out[order[~is_data] - v.size] = before[~is_data]
    return out


def face_counts(n, n_slabs, si_glob, pp, z_mid, z_a, z_b, step, tol_design, wall_b, wall_z, slabs):
    """Faces of every design from its slabs (module docstring, steps 2 and 3), vectorised.

    Graph nodes: the gaps of every slab (a slab with k pieces has k + 1 gaps, the
    first and last on the outer face) and one outer node per design; edges: outer
    gaps to the outer node, and gaps of consecutive slabs whose z-intervals on
    their common boundary overlap by more than tol outside every wall (a piece whose
    rho-extent is below the event tolerance spans no slab: it lies on the boundary
    ``wall_b`` (slab index of the left slab, -1 none) from z = wall_z[0] to wall_z[1]).
    Faces are the connected components; the IK counts propagate from the outer face
    through the pieces, and are checked against the inverse kinematics at one point
    of each bounded face (:func:`_ik_root_count`); a disagreement makes the design's
    code unreliable. slabs : (rho_a, rho_b, d3, d4, r2) of every slab.

    Returns (holes, regions2, regions4, axis_voids, faces, unreliable), each ndarray (n,).
    """
    G = int(n_slabs.sum())
    slab_design = np.repeat(np.arange(n), n_slabs)
    order = np.lexsort((z_mid, si_glob))
    sg, pc, za, zb = si_glob[order], pp[order], z_a[order], z_b[order]
    cnt = np.bincount(sg, minlength=G)
    gap_base = np.concatenate([[0], np.cumsum(cnt + 1)[:-1]])
    total = int((cnt + 1).sum())
    rank = np.arange(sg.size) - np.searchsorted(sg, sg)
    r, c = _edges(sg, za, zb, cnt, gap_base, total, slab_design, tol_design, wall_b, wall_z)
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
    g = first_slab[n_slabs > 0]
    at_axis[lab[ranges(gap_base[g], cnt[g] + 1)]] = True
    bad[comp_design[np.isnan(count) | ~np.isin(count, (0.0, 2.0, 4.0))]] = True
    bad |= _ik_disagrees(n, sg, rank, gap_base, lab, z_mid[order], slabs, count, comp_design)
    faces = np.bincount(comp_design, minlength=n)
    inner_face = ~is_outer

    def tally(mask):
        return np.bincount(comp_design[mask], minlength=n)

    holes = tally(inner_face & (count == 0) & ~at_axis)
    voids = tally(inner_face & (count == 0) & at_axis)
    reg2, reg4 = tally(inner_face & (count == 2)), tally(inner_face & (count == 4))
    return holes, reg2, reg4, voids, faces, bad


def _edges(sg, za, zb, cnt, gap_base, total, slab_design, tol_design, wall_b, wall_z):
    """The edges (rows, cols) of the face graph of :func:`face_counts`: outer gaps to the outer node of their design,
    and gaps of consecutive slabs whose z-intervals overlap by more than the tolerance outside every wall."""
    G = slab_design.size
    outer_node = total + slab_design
    rows = [gap_base, gap_base + cnt]
    cols = [outer_node, outer_node]
    # overlaps across the boundary between slab g and g + 1 of one design
    inner = np.zeros(G, dtype=bool)
    inner[:-1] = slab_design[:-1] == slab_design[1:]
    take_r, take_l = inner[sg], np.concatenate([[False], inner])[sg]
    # entries on each boundary: z of the left slab's pieces (kind 0), of the right slab's (kind 1),
    # and the ends of the walls (pieces too short in rho to span a slab: kinds 2 and 3)
    wall_ok = inner[np.clip(wall_b, 0, max(G - 1, 0))] & (wall_b >= 0) if G else np.zeros(0, bool)
    wb, wlo, whi = wall_b[wall_ok], wall_z[0][wall_ok], wall_z[1][wall_ok]
    B = np.concatenate([sg[take_r], sg[take_l] - 1, wb, wb])
    V = np.concatenate([zb[take_r], za[take_l], wlo, whi])
    kind = np.repeat([0, 1, 2, 3], [np.count_nonzero(take_r), np.count_nonzero(take_l), wb.size, wb.size])
    o = np.lexsort((kind, V, B))
    B, V, kind = B[o], V[o], kind[o]
    if B.size:
        first = np.searchsorted(B, B)

        def running(x):  # cumulative sum within each boundary
            c = np.cumsum(x)
            return c - (c[first] - x[first])

        cum_r, cum_l = running((kind == 0).astype(int)), running((kind == 1).astype(int))
        depth = running(np.where(kind == 2, 1, np.where(kind == 3, -1, 0)))
        ok = (B[1:] == B[:-1]) & (V[1:] - V[:-1] > tol_design[slab_design[B[:-1]]]) & (depth[:-1] == 0)
        e = np.flatnonzero(ok)
        rows.append(gap_base[B[e]] + cum_r[e])
        cols.append(gap_base[B[e] + 1] + cum_l[e])
    return np.concatenate(rows), np.concatenate(cols)


def _ik_disagrees(n, sg, rank, gap_base, lab, zm, slabs, count, comp_design) -> np.ndarray:
    """Designs (n,) bool where the inverse kinematics at one point of a bounded face (:func:`ik_root_count`)
    disagrees with the face's propagated IK count."""
    bad = np.zeros(n, dtype=bool)
    # independent check: the IK solutions at the middle of the widest inner gap of each face
    same = sg[1:] == sg[:-1]
    k = np.flatnonzero(same)
    rho_a, rho_b, S3, S4, SR = slabs
    score = np.minimum(zm[k + 1] - zm[k], (rho_b - rho_a)[sg[k]])
    comp = lab[gap_base[sg[k]] + rank[k] + 1]
    o = np.lexsort((score, comp))
    last = o[np.concatenate([comp[o][1:] != comp[o][:-1], [True]])] if o.size else o
    g = sg[k[last]]
    # off the middle: a gap symmetric about z = 0 may hold the isolated image point of a line there
    z_in = zm[k[last]] + _IK_AT * (zm[k[last] + 1] - zm[k[last]])
    ik = ik_root_count(0.5 * (rho_a + rho_b)[g], z_in, S3[g], S4[g], SR[g])
    bad[comp_design[comp[last][(ik >= 0) & (ik != count[comp[last]])]]] = True
    return bad


def ik_root_count(rho, z, d3, d4, r2) -> np.ndarray:
    """Number of IK solutions at (rho, z) away from the singular curves (normalised designs, arrays (k,)).

    f(theta3) = a0 + a1 c3 + b1 s3 + a2 cos 2 theta3 + b2 sin 2 theta3
    (:func:`kinematics.inverse.ik_coefficients`) times (1 + t^2)^2, t = tan(theta3 / 2), is the
    quartic (a0 - a1 + a2) t^4 + (2 b1 - 4 b2) t^3 + (2 a0 - 6 a2) t^2 + (2 b1 + 4 b2) t
    + (a0 + a1 + a2); its real roots (eigenvalues of the companion matrices, vectorised) are
    the solutions. -1 where the quartic degenerates (a solution at theta3 = pi): not checked.
    """
    K = rho * rho + z * z - 1.0 - d3 * d3 - d4 * d4 - r2 * r2
    a0 = K * K + 2 * d4 * d4 * (d3 * d3 + r2 * r2) + 4 * z * z - 4 * d3 * d3 - 2 * d4 * d4
    a1, b1 = -4 * K * d4 * d3 - 8 * d3 * d4, -4 * K * d4 * r2
    a2, b2 = 2 * d4 * d4 * (d3 * d3 - r2 * r2 - 1.0), 4 * d4 * d4 * d3 * r2
    coef = np.stack([a0 - a1 + a2, 2 * b1 - 4 * b2, 2 * a0 - 6 * a2, 2 * b1 + 4 * b2, a0 + a1 + a2], axis=1)
    scale = np.max(np.abs(coef), axis=1)
    lead = coef[:, 0]
    ok = np.abs(lead) > _IK_DEGENERATE * scale
    comp = np.zeros((rho.size, 4, 4))
    comp[:, 1:, :-1] = np.eye(3)
    comp[:, :, -1] = -(coef[:, :0:-1] / np.where(ok, lead, 1.0)[:, None])
    lam = np.linalg.eigvals(comp) if rho.size else np.zeros((0, 4))
    real = np.abs(lam.imag) <= _IK_REAL * (1.0 + np.abs(lam.real))
    return np.where(ok, np.count_nonzero(real, axis=1), -1).astype(float)
