"""Faces of the half cross-section of any 3R chain: holes, 2-IKS and 4-IKS regions (the tree code).

The same definition as the seed family's :mod:`kinematics.regions` (docs/validation.md, "Workspace
topologies" and "The axis rho = 0"): the faces of the arrangement of the boundary images in the half-plane
rho >= 0 (rho the distance to axis 1, z the height along it, kinematics.chains.polynomials.joint1_coordinates);
a face touching the axis is one region, a *hole* is a face with 0 IK solutions other than the unbounded
outer face that does not touch the axis (one that does is an *axis void*, counted apart); the isolated image
points of singular lines are not faces and split none.

The sweep, on the image polylines of the sampled singular loops (kinematics.chains.singular):

1. Each loop's polyline gets the exact configurations of its nodes and cusps inserted (``breaks``; each must lie
   on a loop, within TOL_BREAK sample steps), and those of its passes through axis 1 (P on axis 1 is singular, so
   the boundary meets the axis at isolated points, where rho has a V-shaped minimum 0 between samples: refined on
   det(J) = 0, on the axis within TOL_AXIS), and is cut there and at every local extremum of rho along it: each
   *piece* is monotonic in rho, so z is a function of rho on it (linear interpolation along the polyline).
2. The piece ends' rho (and 0, the axis), merged within TOL_EVENT times the reach, cut the half-plane into
   *slabs*; the pieces spanning a slab are ordered by z. Their order must be the same at five points across
   the slab (else two pieces cross inside it: a node the node finder missed, and the sweep says so). Consecutive
   pieces bound a *gap*; the gaps below the lowest and above the highest piece are the outer face. Gaps of
   neighbouring slabs are one face where their z-intervals on the common boundary overlap by more than
   TOL_EVENT times the reach outside every *wall* (a piece shorter in rho than the tolerance, which spans no slab).
3. The faces are the connected components of the gaps. The IK count of a face is the number of real roots of
   the IK polynomial (eq. (IK)) at one point of its widest gap (no fold-side rule is assumed); the counts must
   be 0, 2 or 4 and differ by exactly 2 across every piece of every slab. A failed check is reported
   (``reason``), never a count from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..angles import wrap_angle
from .forward import chain_forward
from .polynomials import det_polynomial, ik_coefficients, ik_polynomial_map, joint1_coordinates

__all__ = ["SectionFaces", "section_faces", "ik_counts", "TOL_EVENT", "TOL_IK_CIRCLE", "TOL_IK_DEGENERATE",
           "TOL_BREAK", "TOL_AXIS"]

#: Piece ends closer in rho than this times the reach are one slab boundary, and gap intervals on a boundary
#: overlap when they share more than this times the reach (also the z tolerance of the order check).
TOL_EVENT = 1e-8
#: An eigenvalue w of the IK companion matrix with ||w| - 1| below this is a real root theta3.
TOL_IK_CIRCLE = 1e-6
#: The IK count is undetermined (-1) where the leading coefficient of w^2 f is below this (relative).
TOL_IK_DEGENERATE = 1e-9
#: A break configuration lies on a loop when it is within this many local sample steps of its polyline (the chord
#: error is far below a step; two loops nearly touching in joint space are farther apart than this).
TOL_BREAK = 0.5
#: A refined minimum of rho along a loop below this times the reach is on the axis (the curve passes through it).
TOL_AXIS = 1e-9
_GOLDEN_STEPS = 40
_PROJECTION_STEPS = 4
#: The point of a face where its IK count is read: this far up its widest gap (off the middle, where a mirror
#: symmetric chain has the image point of a singular line).
_IK_AT = 0.382
#: Fractions of a slab's width where the order of its pieces is checked.
_CHECKS = (0.0, 0.25, 0.5, 0.75, 1.0)


@dataclass(frozen=True)
class SectionFaces:
    """Faces of the half cross-section (module docstring): holes, regions2, regions4, axis_voids, faces (all)."""

    holes: int
    regions2: int
    regions4: int
    axis_voids: int
    faces: int

    @property
    def code(self) -> tuple[int, int, int]:
        """The tree code (holes, 2-IKS regions, 4-IKS regions)."""
        return self.holes, self.regions2, self.regions4


def ik_counts(c, rho: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Number of IK solutions at the points (rho, z) (k,) of the half cross-section of the MDH chain ``c``.

    f(theta3) = a0 + a1 c3 + b1 s3 + a2 cos 2 theta3 + b2 sin 2 theta3 (eq. (IK), R = rho^2 + z^2, Z = z);
    w^2 f in w = exp(i theta3) has the coefficients ((a2 - i b2) / 2, (a1 - i b1) / 2, a0, (a1 + i b1) / 2,
    (a2 + i b2) / 2); its roots on the unit circle (to TOL_IK_CIRCLE) are the solutions. Returns (k,) int,
    -1 where the leading coefficient is below TOL_IK_DEGENERATE of the largest (a root at infinity).
    Meant for points away from the boundary images (simple roots).
    """
    rho, z = np.asarray(rho, dtype=float), np.asarray(z, dtype=float)
    coef = ik_coefficients(ik_polynomial_map(c), rho * rho + z * z, z)
    a0, a1, b1, a2, b2 = np.moveaxis(coef, -1, 0)
    P = np.stack([(a2 - 1j * b2) / 2, (a1 - 1j * b1) / 2, a0 + 0j, (a1 + 1j * b1) / 2, (a2 + 1j * b2) / 2], axis=-1)
    scale = np.abs(P).max(axis=-1)
    ok = np.abs(P[:, 0]) > TOL_IK_DEGENERATE * scale
    comp = np.zeros((len(rho), 4, 4), dtype=complex)
    comp[:, 1:, :-1] = np.eye(3)
    comp[:, :, -1] = -(P[:, :0:-1] / np.where(ok, P[:, 0], 1.0)[:, None])
    w = np.linalg.eigvals(comp) if len(rho) else np.zeros((0, 4))
    real = np.abs(np.abs(w) - 1.0) <= TOL_IK_CIRCLE
    return np.where(ok, np.count_nonzero(real, axis=1), -1)


def _insert(q: np.ndarray, breaks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The closed polyline q (m, 2) with the break configurations (k, 2) lying on it inserted in place, (m',) bool
    marking them, and (k,) bool: the break lies on q (within TOL_BREAK local steps of a segment)."""
    nxt = wrap_angle(np.roll(q, -1, axis=0) - q)
    step = np.abs(nxt).max(axis=-1)
    at: list[tuple[float, np.ndarray]] = []
    found = np.zeros(len(breaks), dtype=bool)
    for k, x in enumerate(breaks):
        rel = wrap_angle(x - q)  # (m, 2)
        s = np.clip(np.sum(rel * nxt, axis=-1) / np.maximum(np.sum(nxt * nxt, axis=-1), 1e-300), 0.0, 1.0)
        d = np.abs(rel - s[:, None] * nxt).max(axis=-1)
        i = int(np.argmin(d))
        if d[i] <= TOL_BREAK * step[i] + 1e-9:
            found[k] = True
            at.append((i + min(max(float(s[i]), 1e-6), 1 - 1e-6), q[i] + wrap_angle(x - q[i])))
    if not at:
        return q, np.zeros(len(q), dtype=bool), found
    pos = np.concatenate([np.arange(len(q), dtype=float), [p for p, _ in at]])
    pts = np.concatenate([q, np.array([x for _, x in at])])
    o = np.argsort(pos, kind="stable")
    return pts[o], (o >= len(q)), found


def _image(c, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rho, z) of the configurations q (..., 2) (q2, q3), q1 = 0, in the frame of joint 1."""
    g = joint1_coordinates(c, chain_forward(c, np.stack([np.zeros(q.shape[:-1]), q[..., 0], q[..., 1]], axis=-1)))
    return np.hypot(g[..., 0], g[..., 1]), g[..., 2]


def _on_singular_set(P, q: np.ndarray) -> np.ndarray:
    """q (k, 2) moved onto det(J) = 0 by Newton steps along grad det(J) (det = a cos q2 + b sin q2 + c, (a, b, c)
    and their q3 derivatives from DetPolynomial.theta2_form)."""
    for _ in range(_PROJECTION_STEPS):
        c2, s2 = np.cos(q[:, 0]), np.sin(q[:, 0])
        a, b, c = P.theta2_form(q[:, 1])
        a3, b3, c3 = P.theta2_form(q[:, 1], order=1)
        g = np.stack([b * c2 - a * s2, a3 * c2 + b3 * s2 + c3], axis=-1)
        q = q - ((a * c2 + b * s2 + c) / np.maximum(np.sum(g * g, axis=-1), 1e-300))[:, None] * g
    return q


def _axis_passes(c, q: np.ndarray) -> np.ndarray:
    """(k, 2) configurations where the loop polyline q (m, 2) comes closest to axis 1, at each local minimum of rho
    that is within two sample steps of the axis (a curve through the axis has a V-shaped minimum rho = 0 between
    samples), refined on the exact singular set: golden sections on rho^2 (smooth there) over the two segments next
    to the sampled minimum, each point projected onto det(J) = 0."""
    g = joint1_coordinates(c, chain_forward(c, np.stack([np.zeros(len(q)), q[:, 0], q[:, 1]], axis=-1)))[:, :2]
    rho = np.hypot(g[:, 0], g[:, 1])
    seg = np.linalg.norm(np.roll(g, -1, axis=0) - g, axis=-1)  # image segment lengths (sample i to i + 1)
    step = np.maximum(seg, np.roll(seg, 1))
    i = np.flatnonzero((rho <= np.roll(rho, 1)) & (rho <= np.roll(rho, -1)) & (rho <= 2.0 * step))
    if i.size == 0:
        return np.zeros((0, 2))
    prev = wrap_angle(np.roll(q, 1, axis=0)[i] - q[i])
    nxt = wrap_angle(np.roll(q, -1, axis=0)[i] - q[i])
    P = det_polynomial(c)

    def at(s):  # s in [-1, 1]: along the previous segment (s < 0) or the next one
        return _on_singular_set(P, q[i] + np.where(s[:, None] < 0, -s[:, None] * prev, s[:, None] * nxt))

    def rho2(s):
        r, _ = _image(c, at(s))
        return r * r

    lo, hi = -np.ones(i.size), np.ones(i.size)
    gold = (np.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = hi - gold * (hi - lo), lo + gold * (hi - lo)
    f1, f2 = rho2(x1), rho2(x2)
    for _ in range(_GOLDEN_STEPS):  # one new evaluation per step: the kept inner point is reused
        left = f1 < f2
        hi, lo = np.where(left, x2, hi), np.where(left, lo, x1)
        x_new = np.where(left, hi - gold * (hi - lo), lo + gold * (hi - lo))
        f_new = rho2(x_new)
        x1, x2, f1, f2 = (np.where(left, x_new, x2), np.where(left, x1, x_new),
                          np.where(left, f_new, f2), np.where(left, f1, f_new))
    return at(0.5 * (lo + hi))


def _loop_pieces(c, q: np.ndarray, brk: np.ndarray, reach: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """The pieces (rho increasing (p,), z (p,)) of one loop polyline q (m, 2) cut at brk and at rho extrema."""
    rho, z = _image(c, q)
    rho = np.where(rho <= TOL_AXIS * reach, 0.0, rho)  # a curve through the axis reaches 0 only to rounding
    up, down = rho - np.roll(rho, 1), np.roll(rho, -1) - rho
    cuts = np.flatnonzero(brk | (up * down <= 0))
    if cuts.size == 0:
        cuts = np.array([0])
    m, out = len(q), []
    for k, a in enumerate(cuts):
        b = cuts[(k + 1) % cuts.size] + (m if k + 1 == cuts.size else 0)
        idx = np.arange(a, b + 1) % m
        r, zz = rho[idx], z[idx]
        if r[-1] < r[0]:
            r, zz = r[::-1], zz[::-1]
        out.append((np.maximum.accumulate(r), zz))  # monotonic by construction; the accumulate only fixes ties
    return out


def _events(pieces, tol: float) -> np.ndarray:
    """Sorted slab boundaries: 0 and the piece ends' rho, values within tol of the previous kept one merged."""
    v = np.sort(np.concatenate([[0.0], [p[0][0] for p in pieces], [p[0][-1] for p in pieces]]))
    kept = [v[0]]
    for x in v[1:]:
        if x - kept[-1] > tol:
            kept.append(x)
    return np.array(kept)


def _slab_orders(pieces, E: np.ndarray, tol: float):
    """Per slab s, (piece indices sorted by z at the slab's middle, z (K, 5) at _CHECKS of its width), the piece
    end events (lo_ev, hi_ev) and whether every slab keeps one order of its pieces (module docstring, step 2)."""
    lo_ev = np.searchsorted(E, [p[0][0] for p in pieces], side="right") - 1
    hi_ev = np.searchsorted(E, [p[0][-1] for p in pieces], side="right") - 1
    n_slabs = max(len(E) - 1, 0)
    a, w = E[:-1], np.diff(E)
    xs = a[:, None] + w[:, None] * np.array(_CHECKS)[None, :]  # (n_slabs, 5)
    members: list[list[tuple[int, np.ndarray]]] = [[] for _ in range(n_slabs)]
    for k, (r, z) in enumerate(pieces):
        for s in range(lo_ev[k], hi_ev[k]):
            members[s].append((k, np.interp(xs[s], r, z)))
    orders, ordered = [], True
    for s in range(n_slabs):
        if not members[s]:
            orders.append((np.zeros(0, dtype=int), np.zeros((0, len(_CHECKS)))))
            continue
        idx = np.array([k for k, _ in members[s]])
        Z = np.array([v for _, v in members[s]])
        o = np.argsort(Z[:, 2], kind="stable")
        idx, Z = idx[o], Z[o]
        ordered &= bool(np.all(np.diff(Z, axis=0) >= -tol))
        orders.append((idx, Z))
    return orders, lo_ev, hi_ev, ordered


def _open_length(lo: float, hi: float, walls: list[tuple[float, float]], tol: float) -> bool:
    """Whether (lo, hi) keeps an interval longer than tol outside every wall interval."""
    if hi - lo <= tol:
        return False
    x = lo
    for a, b in sorted(walls):
        if b <= x:
            continue
        if min(a, hi) - x > tol:
            return True
        x = max(x, b)
        if x >= hi:
            return False
    return hi - x > tol


def _links(orders, walls_at: dict, tol: float) -> tuple[list[int], list[int], np.ndarray, int]:
    """(rows, cols) of the gap graph, the first gap id of each slab and the outer node id (module docstring)."""
    base = np.concatenate([[0], np.cumsum([len(idx) + 1 for idx, _ in orders])]).astype(int)
    outer = int(base[-1])
    rows, cols = [], []
    for s, (idx, _) in enumerate(orders):
        rows += [base[s], base[s] + len(idx)]
        cols += [outer, outer]
    inf = np.array([np.inf])
    for s in range(len(orders) - 1):
        left = np.concatenate([-inf, orders[s][1][:, -1], inf])
        right = np.concatenate([-inf, orders[s + 1][1][:, 0], inf])
        walls = walls_at.get(s + 1, [])
        for j in range(len(left) - 1):
            for i in range(len(right) - 1):
                lo, hi = max(left[j], right[i]), min(left[j + 1], right[i + 1])
                if _open_length(lo, hi, walls, tol):
                    rows.append(base[s] + j)
                    cols.append(base[s + 1] + i)
    return rows, cols, base, outer


def _face_ik(c, orders, E, lab, base) -> tuple[np.ndarray, np.ndarray]:
    """(IK count per face (-1 unknown), score of the point it was read at): the widest inner gap of each face."""
    n_faces = int(lab.max()) + 1
    best = np.full(n_faces, -np.inf)
    point = np.zeros((n_faces, 2))
    mid = 0.5 * (E[:-1] + E[1:])
    width = np.diff(E)
    for s, (idx, Z) in enumerate(orders):
        for j in range(1, len(idx)):
            f = lab[base[s] + j]
            h = Z[j, 2] - Z[j - 1, 2]
            score = min(h, width[s])
            if score > best[f]:
                best[f], point[f] = score, (mid[s], Z[j - 1, 2] + _IK_AT * h)
    inner = np.isfinite(best)
    count = np.full(n_faces, -1)
    count[inner] = ik_counts(c, point[inner, 0], point[inner, 1])
    return count, best


def section_faces(c, loops: list[np.ndarray], breaks: np.ndarray) -> tuple[SectionFaces | None, str | None]:
    """(faces of the half cross-section, None) of the MDH chain ``c``, or (None, why they are not resolved).

    loops : the sampled singular loops (m, 2) (q2, q3) rad whose images are curves (not the singular lines,
    whose images are points); breaks : (k, 2) configurations (q2, q3) of the nodes and cusps (module docstring).
    """
    reach = c.length_scale
    tol = TOL_EVENT * reach
    pieces = []
    breaks = breaks.reshape(-1, 2)
    placed = np.zeros(len(breaks), dtype=bool)
    for q in loops:
        qq, brk, found = _insert(q, np.concatenate([breaks, _axis_passes(c, q)]))
        placed |= found[:len(breaks)]
        pieces += _loop_pieces(c, qq, brk, reach)
    if not np.all(placed):
        return None, "a node or cusp configuration lies on no sampled loop (the loops not resolved by the sampling)"
    E = _events(pieces, tol)
    orders, lo_ev, hi_ev, ordered = _slab_orders(pieces, E, tol)
    if not ordered:
        return None, "two boundary pieces cross between the nodes found (a node not resolved by the sampling)"
    walls_at: dict[int, list[tuple[float, float]]] = {}
    for k in np.flatnonzero(lo_ev == hi_ev):
        walls_at.setdefault(int(lo_ev[k]), []).append((float(pieces[k][1].min()), float(pieces[k][1].max())))
    rows, cols, base, outer = _links(orders, walls_at, tol)
    N = outer + 1
    _, lab = connected_components(coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(N, N)), directed=False)
    count, _ = _face_ik(c, orders, E, lab, base)
    count[lab[outer]] = 0
    if np.any(~np.isin(count, (0, 2, 4))):
        return None, "the IK count of a face is not 0, 2 or 4 (or not determined there)"
    for s, (idx, _) in enumerate(orders):
        g = lab[base[s] + np.arange(len(idx) + 1)]
        if np.any(np.abs(np.diff(count[g])) != 2):
            return None, "the IK counts of two faces on either side of a boundary piece do not differ by 2"
    at_axis = np.zeros(len(count), dtype=bool)
    if orders:
        at_axis[lab[base[0] + np.arange(len(orders[0][0]) + 1)]] = True
    inner = np.ones(len(count), dtype=bool)
    inner[lab[outer]] = False
    tally = lambda m: int(np.count_nonzero(inner & m))  # noqa: E731
    return SectionFaces(holes=tally((count == 0) & ~at_axis), regions2=tally(count == 2),
                        regions4=tally(count == 4), axis_voids=tally((count == 0) & at_axis),
                        faces=len(count)), None
