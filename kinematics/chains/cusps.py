"""Cusp points of many chains at once: Newton's method on (det(J), kappa) = 0, and the crossing test.

A cusp is a point of the singular set det(J)(theta2, theta3) = 0 where kappa = f''(theta3; R, Z)
(kinematics.chains.boundary) vanishes: a triple root of the IK polynomial. Seeds (interpolated
sign changes of kappa along the sampled singular set, one per cusp) are refined together,
whatever chain each belongs to, by Newton's method on the 2 x 2 system

    det(J)(theta2, theta3) = 0,   kappa(theta2, theta3) = 0

with the exact Jacobian (kinematics.chains.boundary). Shapes: every function takes
:class:`ShoulderParameters` with one row per seed (``p.take(rows)``) and angles (k,).

A zero of kappa where the singular set is not a smooth curve is not a cusp: at a crossing of
two singular components (grad det(J) = 0 on det(J) = 0, e.g. a shoulder curve crossing an
elbow line of a chain with parallel axes 2 and 3) the IK root is quadruple. A crossing is a
critical point of det(J) with the value 0, so :func:`at_crossing` runs Newton's method on
grad det(J) = 0 from the refined point and asks whether it reaches, nearby, a critical point
where |det(J)| <= TOL_CROSSING_DET * L^3, and whether the IK root at the refined point is quadruple
(f''' = 0 as well: a cusp right beside a crossing, e.g. next to a singular line of the orthogonal
family, keeps f''' != 0 and stays a cusp). A near-crossing of a generic chain (the singular
set pinched but smooth, |grad det(J)| small and nonzero) keeps its cusps: they are sign
changes of kappa on a smooth closed curve, which come in even numbers per loop.

Nor is a zero of kappa at a point where the IK polynomial vanishes identically (:func:`at_continuum`:
its coefficients are ~0 relative to L^4, a point with infinitely many IK solutions, e.g. the one-point
image of a singular line of the non-generic chain catalogue["accuracy-maker-noncuspidal-3r"]): there f
has no triple root, and kappa = f'' / |f|_1 is rounding noise, whose sign changes accumulate next to the
point (Newton stops within sqrt(TOL_CUSP) of it, where det(J) is below TOL_CUSP L^3 only because f is
near zero: f' / |f|_1 is 1e-4 to 1, not a double root). Such a point is not counted and the chain is
non-generic. A cusp is not near one: at the cusps of the catalogue |f|_1 >= 0.1 L^4.

Every refined seed goes through one test, :func:`verified_cusps`, in analyse_chain and in the batch alike:
a point is a cusp iff Newton converged (|det(J)| <= TOL_CUSP L^3, |kappa| <= TOL_CUSP), theta3 is a triple
root of f there (|f|, |f'|, |f''| <= TOL_TRIPLE |f|_1), the point is not a crossing of singular components
(at_crossing: a quadruple root at a critical point of det(J); a cusp next to a birth of cusps keeps f''' small
but nonzero, 3e-4 |f|_1 at 1e-7 from C1, and stays a cusp), f does not vanish identically (|f|_1 > TOL_CONTINUUM L^4) and the image is not on axis 1 (rho > TOL_AXIS_1 L:
theta1 is free there, a continuum of IK solutions). Seeds of one chain refined to the same point (each angle
within TOL_SAME_CUSP rad) are one cusp (:func:`distinct_cusps`).
"""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from .sampled import split_by
from .boundary import (ShoulderParameters, det_coefficients, det_value, frame2, ik_coefficients_of, ik_maps,
                       kappa_gradient, rz, trig_series)

__all__ = ["refine_cusps", "at_crossing", "at_continuum", "cusp_images", "verified_cusps", "distinct_cusps",
           "cusps_of_seeds", "TOL_CUSP", "TOL_CROSSING_DET", "CROSSING_RADIUS", "TOL_CONTINUUM", "TOL_TRIPLE",
           "TOL_AXIS_1", "TOL_SAME_CUSP"]

_NEWTON_STEPS = 12
#: A refined cusp is kept when |det(J)| / L^3 and |kappa| / |f|_1 are below this.
TOL_CUSP = 1e-9
#: A critical point of det(J) with |det(J)| <= this times L^3 is a crossing of singular components.
TOL_CROSSING_DET = 1e-10
#: ... when it lies within this distance (rad, each angle) of the refined cusp.
CROSSING_RADIUS = 0.02
_CRITICAL_STEPS = 20
#: |f'''| / |f|_1 at most this: the IK root is quadruple (a crossing); a cusp's triple root has f''' != 0.
TOL_QUADRUPLE = 1e-3
#: |f|_1 at most this times L^4: the IK polynomial vanishes identically (a continuum of IK solutions, no cusp).
TOL_CONTINUUM = 1e-6
#: A cusp is a triple root: |f|, |f'|, |f''| at most this times |f|_1 at the refined point.
TOL_TRIPLE = 1e-6
#: A cusp image closer than this times L to axis 1 (theta1 free: a continuum of IK solutions) is not a cusp.
TOL_AXIS_1 = 1e-7
#: Two refined cusps of one chain closer than this (rad, each angle) are one cusp found twice.
TOL_SAME_CUSP = 1e-7


def _length_cubed(p: ShoulderParameters) -> np.ndarray:
    return (np.abs(p.d2) + np.abs(p.r2) + np.abs(p.d3) + np.sqrt(p.px**2 + p.py**2 + p.pz**2)) ** 3


def refine_cusps(p: ShoulderParameters, t2: np.ndarray, t3: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on (det(J), kappa) = 0 from seeds (t2, t3) (k,) internal angles (rad), seed i of chain p[i].

    Returns the refined (t2, t3) wrapped to [-pi, pi) and ``converged`` (k,) bool (both residuals at most
    TOL_CUSP, relative to L^3 and to the 1-norm of f's coefficients).
    """
    D, M = det_coefficients(p), ik_maps(p)
    for _ in range(_NEWTON_STEPS):
        k, k2, k3 = kappa_gradient(p, M, t2, t3)
        a, b = det_value(D, t2, t3, d2=1), det_value(D, t2, t3, d3=1)
        f = det_value(D, t2, t3)
        jac = a * k3 - b * k2
        ok = jac != 0
        jac = np.where(ok, jac, 1.0)
        s2, s3 = (k3 * f - b * k) / jac, (a * k - k2 * f) / jac  # J^-1 (f, k), J = [[a, b], [k2, k3]]
        t2 = t2 - np.where(ok, np.clip(s2, -0.05, 0.05), 0.0)
        t3 = t3 - np.where(ok, np.clip(s3, -0.05, 0.05), 0.0)
    R, Z = rz(p, t2, t3)
    coef = ik_coefficients_of(M, R, Z)
    k = kappa_gradient(p, M, t2, t3)[0]
    scale = np.sum(np.abs(coef), axis=-1)
    converged = (np.abs(det_value(D, t2, t3)) <= TOL_CUSP * _length_cubed(p)) & (
        np.abs(k) <= TOL_CUSP * np.where(scale == 0, 1.0, scale))
    return wrap_angle(t2), wrap_angle(t3), converged


def at_crossing(p: ShoulderParameters, t2: np.ndarray, t3: np.ndarray) -> np.ndarray:
    """(k,) bool: a crossing of singular components (module docstring) within CROSSING_RADIUS of (t2, t3)."""
    D = det_coefficients(p)
    L3 = _length_cubed(p)
    # the refined point itself may already be critical with det(J) = 0 (a whole line of critical points, e.g. the
    # triple zero of det(J) on q3 = pi of the orthogonal r2 = 0, d3 = d4 design): Newton's steps on grad det(J) are
    # then driven by rounding noise and may leave CROSSING_RADIUS, so it is tested before any step
    critical = (np.hypot(det_value(D, t2, t3, d2=1), det_value(D, t2, t3, d3=1)) <= TOL_CROSSING_DET * L3) & (
        np.abs(det_value(D, t2, t3)) <= TOL_CROSSING_DET * L3)
    x2, x3 = t2.copy(), t3.copy()
    for _ in range(_CRITICAL_STEPS):
        g2, g3 = det_value(D, x2, x3, d2=1), det_value(D, x2, x3, d3=1)
        h22, h23, h33 = det_value(D, x2, x3, d2=2), det_value(D, x2, x3, d2=1, d3=1), det_value(D, x2, x3, d3=2)
        det_h = h22 * h33 - h23 * h23
        ok = det_h != 0
        det_h = np.where(ok, det_h, 1.0)
        x2 = x2 - np.where(ok, np.clip((h33 * g2 - h23 * g3) / det_h, -0.01, 0.01), 0.0)
        x3 = x3 - np.where(ok, np.clip((h22 * g3 - h23 * g2) / det_h, -0.01, 0.01), 0.0)
    grad = np.hypot(det_value(D, x2, x3, d2=1), det_value(D, x2, x3, d3=1))
    near = (np.abs(wrap_angle(x2 - t2)) <= CROSSING_RADIUS) & (np.abs(wrap_angle(x3 - t3)) <= CROSSING_RADIUS)
    # ... and the IK root there is quadruple (f''' = 0 too), not the triple root of a cusp beside the crossing
    R, Z = rz(p, t2, t3)
    coef = ik_coefficients_of(ik_maps(p), R, Z)
    quadruple = np.abs(trig_series(coef, t3, 3)) <= TOL_QUADRUPLE * np.sum(np.abs(coef), axis=-1)
    found = near & (grad <= TOL_CROSSING_DET * L3) & (np.abs(det_value(D, x2, x3)) <= TOL_CROSSING_DET * L3)
    return quadruple & (critical | found)


def at_continuum(p: ShoulderParameters, t2: np.ndarray, t3: np.ndarray) -> np.ndarray:
    """(n, ...) bool: at (t2, t3) (n, ...) the IK polynomial vanishes identically, |f|_1 <= TOL_CONTINUUM L^4
    (module docstring); row i of the angles belongs to chain p[i]."""
    R, Z = rz(p, t2, t3)
    coef = ik_coefficients_of(ik_maps(p), R, Z)
    L4 = _length_cubed(p) ** (4 / 3)
    return np.sum(np.abs(coef), axis=-1) <= TOL_CONTINUUM * L4.reshape(L4.shape + (1,) * (np.ndim(t3) - 1))


def verified_cusps(p: ShoulderParameters, t2: np.ndarray, t3: np.ndarray,
                   converged: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(is_cusp, crossing, continuum) (k,) bool of refined seeds (t2, t3) (k,) (refine_cusps), seed i of chain p[i].

    is_cusp : the module docstring's test (converged, triple root, not at a crossing, f not identically 0, not
    on axis 1); crossing : at_crossing (a quadruple root at a crossing of singular components); continuum :
    at_continuum (f vanishes identically). A seed with none of them set is neither a cusp nor explained (the
    caller's sampling did not resolve it).
    """
    R, Z = rz(p, t2, t3)
    coef = ik_coefficients_of(ik_maps(p), R, Z)
    scale = np.sum(np.abs(coef), axis=-1)
    L = _length_cubed(p) ** (1 / 3)
    continuum = scale <= TOL_CONTINUUM * L**4
    f = [np.abs(trig_series(coef, t3, k)) for k in range(4)]
    triple = (f[0] <= TOL_TRIPLE * scale) & (f[1] <= TOL_TRIPLE * scale) & (f[2] <= TOL_TRIPLE * scale)
    quadruple = f[3] <= TOL_QUADRUPLE * scale
    crossing = np.zeros(t2.shape, dtype=bool)
    test = np.flatnonzero(quadruple & ~continuum)
    crossing[test] = at_crossing(p.take(test), t2[test], t3[test])
    rho = cusp_images(p, t2, t3)[0]
    is_cusp = converged & triple & ~crossing & ~continuum & (rho > TOL_AXIS_1 * L)
    return is_cusp, crossing, continuum


def distinct_cusps(rows: np.ndarray, t2: np.ndarray, t3: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """(k,) bool: ``keep`` less every seed that repeats (to TOL_SAME_CUSP rad in t2 and in t3) an earlier seed in
    ``keep`` of the same chain (``rows`` (k,) int): one per cluster stays, the first in input order. A row's answer
    depends only on its own seeds and their order."""
    idx = np.flatnonzero(keep)
    idx = idx[np.lexsort((idx, rows[idx]))]  # by chain, then input order
    r, drop = rows[idx], np.zeros(idx.size, dtype=bool)
    longest = int(np.bincount(r).max()) if r.size else 0
    for d in range(1, longest):  # each pair of seeds of one chain, the earlier at a
        a, b = np.arange(idx.size - d), np.arange(d, idx.size)
        same = (r[a] == r[b]) & (np.abs(wrap_angle(t2[idx[a]] - t2[idx[b]])) < TOL_SAME_CUSP) & (
            np.abs(wrap_angle(t3[idx[a]] - t3[idx[b]])) < TOL_SAME_CUSP)
        drop[b[same]] = True
    out = keep.copy()
    out[idx[drop]] = False
    return out


def cusp_images(p: ShoulderParameters, t2: np.ndarray, t3: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rho, z) (k,) of the singular configurations (t2, t3) in the half cross-section (chain unit)."""
    q = p.expand(t3.ndim)
    _, _, wx, wy, wz = frame2(p, t3)
    c2, s2 = np.cos(t2), np.sin(t2)
    ca2, sa2 = np.cos(q.alpha2), np.sin(q.alpha2)
    gx = q.d2 + c2 * wx - s2 * wy
    gy = ca2 * (s2 * wx + c2 * wy) - sa2 * wz
    return np.hypot(gx, gy), ca2 * wz + sa2 * (s2 * wx + c2 * wy)




def cusps_of_seeds(p: ShoulderParameters, seeds: list, n: int) -> tuple[np.ndarray, ...]:
    """Refined cusps of seeds of many chains (the batch, kinematics.chains.batch), ``seeds`` a list of (rows, t2, t3)
    arrays (internal angles), ``p`` the n chains: per chain the count of distinct verified cusps
    (verified_cusps, distinct_cusps), a crossing seen, unresolved (a seed neither a cusp nor a crossing nor a
    continuum point), the cusp points (k, 2) (rho, z) by z, a seed refined to a point where f vanishes
    identically (not a cusp), and two seeds on one cusp (the row is sampled again). Every per-seed array is
    reordered together, so each chain keeps what was computed for its own seeds."""
    rows = np.concatenate([s[0] for s in seeds]).astype(int)
    points: list = [np.zeros((0, 2)) for _ in range(n)]
    if rows.size == 0:
        z = np.zeros(n, dtype=bool)
        return z.astype(int), z, z, points, z, z
    pr = p.take(rows)
    t2, t3, converged = refine_cusps(pr, np.concatenate([s[1] for s in seeds]), np.concatenate([s[2] for s in seeds]))
    is_cusp, cross, cont = verified_cusps(pr, t2, t3, converged)
    keep = distinct_cusps(rows, t2, t3, is_cusp)
    count = np.bincount(rows[keep], minlength=n)
    unresolved = np.bincount(rows[~(is_cusp | cross | cont)], minlength=n) > 0
    twice = np.bincount(rows[is_cusp & ~keep], minlength=n) > 0
    rho, z = cusp_images(pr, t2, t3)
    order = np.flatnonzero(keep)
    order = order[np.lexsort((z[order], rows[order]))]
    for r, block in zip(*split_by(rows[order], np.stack([rho, z], axis=-1)[order])):
        points[r] = block
    return (count, np.bincount(rows[cross], minlength=n) > 0, unresolved, points,
            np.bincount(rows[cont], minlength=n) > 0, twice)
