"""The cusps the planner uses for a chain: analyse_chain's, and the ones it sets aside as crossings.

:func:`kinematics.chains.analyse_chain` finds a cusp where kappa (f'' of the IK polynomial at the
double root, :mod:`kinematics.chains.analysis`) changes sign along a singular component, and
counts a sign change as a *crossing* of two components (a quadruple root, not a cusp) where
|grad det(J)| is small there (below 1e-2 of its median along the component), reporting the
chain non-generic. That test also catches real cusps next to a singular line, where det(J)
= A (...) with A small makes the gradient small: e.g. the orthogonal design just below C4
(d4 = 0.999 C4), whose two cusps sit in a thin lens between S1 and a line. Were they dropped,
the oracle would see no cusp and could answer 'noncuspidal' for a cuspidal chain.

There the line is a factor of det(J) and crosses S1 twice, at true crossings (det(J) and its
gradient vanish, :func:`kinematics.chains.singular_crossings`), 0.012 rad from the cusps in that
example. So here every sign change of kappa along the sampled components is kept unless it is
one of analyse_chain's cusps (within :data:`TOL_REPORTED` of one: then the chain has a cusp
anyway) or lies at a true crossing: within :data:`TOL_CROSSING` of one, either where the
samples put it (linear interpolation of kappa) or once located by bisection along the curve
(points projected onto det = 0). At a crossing of a chain with parallel axes 2 and 3 (the
Puma-like catalogue entry) kappa is rounding noise on a whole neighbourhood, and the bisection
stops 1e-5 away: the interpolated position, at the crossing, is what identifies it. Each one
kept is returned as a ``ChainCusp`` (:func:`set_aside_cusps`). The oracle searches a witness
near them like near any cusp, and without one its verdict is 'inconclusive', never
'noncuspidal'.

A pair of cusps closer together than the sampling (the lens cusps within 1e-8 of C4, where the
curve turns fast in q2 between two samples) gives no sign change between samples; such a pair
leaves a sample where |kappa| is tiny, so around every local minimum of |kappa| below
:data:`TOL_FLAT` the curve is resampled (:data:`_FINE` points, projected onto det = 0) and its
sign changes are examined too.

Limit: float64 cannot tell a cusp closer than TOL_CROSSING to a crossing from the crossing
itself. Such a chain is non-generic to that resolution (e.g. an orthogonal design within about
1e-7 of C4, relatively), and the oracle's 'noncuspidal' for a non-generic chain says that it
rests on the evidence sample only.
"""

from __future__ import annotations

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.chains import singular_crossings
from kinematics.chains.analysis import ChainCusp
from kinematics.chains.polynomials import ik_coefficients, ik_polynomial_map, joint1_coordinates
from kinematics.ik_roots import trig2

__all__ = ["set_aside_cusps", "TOL_REPORTED", "TOL_CROSSING"]

#: A sign change of kappa (between two samples) this close (rad, on the torus) to a cusp of analyse_chain is it.
TOL_REPORTED = 0.02
#: A sign change of kappa this close (rad) to a crossing of singular components is that crossing.
TOL_CROSSING = 1e-6
#: Local minima of |kappa| below this are resampled (module docstring).
TOL_FLAT = 1e-4
_FINE = 64
_BISECTION_STEPS = 50


def _kappa(model, q23: np.ndarray) -> np.ndarray:
    """f''(theta3) / |f|_1 at P(0, q2, q3) for rows of q23 (m, 2) (kinematics.chains.analysis' kappa)."""
    c = model.chain
    q = np.column_stack([np.zeros(len(q23)), q23])
    g1 = joint1_coordinates(c, model.forward(q))
    coef = ik_coefficients(ik_polynomial_map(c), np.sum(g1**2, axis=-1), g1[..., 2])
    return trig2(coef, q23[:, 1] + c.theta_offset[2], 2) / np.sum(np.abs(coef), axis=-1)


def _near(x: np.ndarray, sites: np.ndarray, tol: float) -> bool:
    return bool(sites.size) and float(np.min(np.linalg.norm(wrap_angle(sites - x), axis=1))) <= tol


def _bisect(model, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(q2, q3) of the sign change of kappa between the curve points a and b (projected onto det = 0)."""
    step = wrap_angle(b - a)
    lo, hi = 0.0, 1.0
    k_lo = _kappa(model, a[None])[0]
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        k_mid = _kappa(model, model.onto_singular((a + mid * step)[None]))[0]
        if np.signbit(k_mid) == np.signbit(k_lo):
            lo, k_lo = mid, k_mid
        else:
            hi = mid
    return wrap_angle(model.onto_singular((a + 0.5 * (lo + hi) * step)[None])[0])


def _changes(q: np.ndarray, k: np.ndarray, closed: bool):
    """(a, b, guess) for each sign change of kappa between consecutive points of the polyline q (m, 2)."""
    neg = np.signbit(k)
    idx = np.flatnonzero(neg != np.roll(neg, -1)) if closed else np.flatnonzero(neg[:-1] != neg[1:])
    for i in idx:
        j = (i + 1) % len(k)
        w = k[i] / (k[i] - k[j])
        yield q[i], q[j], wrap_angle(q[i] + w * wrap_angle(q[j] - q[i]))


def _candidates(model, q: np.ndarray):
    """Sign changes of kappa along a sampled component, and inside the resampled flat spots (docstring)."""
    k = _kappa(model, q)
    yield from _changes(q, k, closed=True)
    ak = np.abs(k)
    for i in np.flatnonzero((ak <= np.roll(ak, 1)) & (ak <= np.roll(ak, -1)) & (ak < TOL_FLAT)):
        before, here, after = q[i - 1], q[i], q[(i + 1) % len(q)]
        t = np.linspace(0.0, 1.0, _FINE // 2 + 1)[:, None]
        line = np.vstack([before + t * wrap_angle(here - before), here + t[1:] * wrap_angle(after - here)])
        fine = model.onto_singular(line)
        yield from _changes(fine, _kappa(model, fine), closed=False)


def set_aside_cusps(model) -> list[ChainCusp]:
    """The sign changes of kappa that are neither analyse_chain's cusps nor true crossings (module docstring)."""
    a = model.analysis
    reported = np.array([c.q[1:] for c in a.cusps]).reshape(-1, 2)
    crossings = None
    out: list[ChainCusp] = []
    for comp, point in zip(a.components, a.point_image):
        if comp.kind == "line" or point:
            continue
        for qa, qb, guess in _candidates(model, comp.q):
            if _near(guess, reported, TOL_REPORTED):
                continue
            if crossings is None:
                crossings = singular_crossings(model.chain)
            if _near(guess, crossings, TOL_CROSSING):
                continue
            q23 = _bisect(model, qa, qb)
            if _near(q23, crossings, TOL_CROSSING):
                continue
            q = np.array([0.0, *q23])
            rho, z = model.section(model.forward(q))
            out.append(ChainCusp(q=q, rho=float(rho), z=float(z)))
            reported = np.vstack([reported, q23])
    return out
