"""The cusps the planner uses for a chain: analyse_chain's, and the ones it sets aside as crossings.

:func:`kinematics.chains.analyse_chain` finds a cusp where kappa (f'' of the IK polynomial at the
double root, :class:`kinematics.chains.analysis.ChainKappa`) changes sign along a singular component,
and counts a sign change as a *crossing* of two components (a quadruple root, not a cusp) where a
critical point of det(J) with value 0 lies within 0.02 rad and the IK root there is quadruple
(:func:`kinematics.chains.cusps.at_crossing`), reporting the chain non-generic. A cusp next to a
crossing is the hard case: e.g. the orthogonal design just below C4 (d4 = 0.999 C4), whose two cusps
sit in a thin lens between S1 and a singular line. An earlier crossing rule (|grad det(J)| below 1e-2
of its median along the component) dropped them, and an oracle trusting it would have answered
'noncuspidal' for a cuspidal chain; this module is the planner's second look, independent of that rule.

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

Limit: float64 cannot tell a cusp closer than TOL_CROSSING to a crossing from the crossing
itself, nor does a sign change between samples show a pair of cusps closer together than the
sampling of the curve. On the loops of a *generic* chain such a pair is looked for by
:mod:`planning.kappa_guard` (the sampled minima of |kappa| small against their neighbours' variation
are refined) before any 'noncuspidal'. It is not run on non-generic chains: next to the Puma-like
crossings kappa is rounding noise and its noise has sign changes anywhere; and the orthogonal
designs just below C4, whose lens cusps lie within 1e-8 of C4 between two samples near the turning
point, beside a line, are non-generic for the analysis. What is said there instead
(:func:`lens_sites`): where a singular line whose image is a single point (a lens, as the
orthogonal family's A = d3 + d4 c3 = 0) crosses a singular curve, cusps may hide next to the
crossing, and the oracle never answers
'noncuspidal' for such a chain ('inconclusive', with that reason). A Puma-like chain has
singular lines too, but their images are curves (the outer boundary), so its verdict rests on
the evidence sample, as the oracle's reason says for every non-generic chain.
"""

from __future__ import annotations

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.chains import singular_crossings
from kinematics.chains.analysis import ChainCusp

__all__ = ["bisect_kappa", "kappa_on", "lens_sites", "set_aside_cusps", "TOL_REPORTED", "TOL_CROSSING"]

#: A sign change of kappa (between two samples) this close (rad, on the torus) to a cusp of analyse_chain is it.
TOL_REPORTED = 0.02
#: A sign change of kappa this close (rad) to a crossing of singular components is that crossing.
TOL_CROSSING = 1e-6
_BISECTION_STEPS = 50


def kappa_on(model, q23: np.ndarray) -> np.ndarray:
    """kappa at P(0, q2, q3) for rows of q23 (m, 2), rad (:class:`kinematics.chains.analysis.ChainKappa`)."""
    return model.kappa(q23[:, 0], q23[:, 1])


def _near(x: np.ndarray, sites: np.ndarray, tol: float) -> bool:
    return bool(sites.size) and float(np.min(np.linalg.norm(wrap_angle(sites - x), axis=1))) <= tol


def bisect_kappa(model, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(q2, q3) of the sign change of kappa between the curve points a and b (projected onto det = 0)."""
    step = wrap_angle(b - a)
    lo, hi = 0.0, 1.0
    k_lo = kappa_on(model, a[None])[0]
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        k_mid = kappa_on(model, model.onto_singular((a + mid * step)[None]))[0]
        if np.signbit(k_mid) == np.signbit(k_lo):
            lo, k_lo = mid, k_mid
        else:
            hi = mid
    return wrap_angle(model.onto_singular((a + 0.5 * (lo + hi) * step)[None])[0])


def set_aside_cusps(model) -> list[ChainCusp]:
    """The sign changes of kappa that are neither analyse_chain's cusps nor true crossings (module docstring)."""
    a = model.analysis
    reported = np.array([c.q[1:] for c in a.cusps]).reshape(-1, 2)
    crossings = None
    out: list[ChainCusp] = []
    for comp, point in zip(a.components, a.point_image):
        if comp.kind == "line" or point:
            continue
        k = kappa_on(model, comp.q)
        neg = np.signbit(k)
        for i in np.flatnonzero(neg != np.roll(neg, -1)):
            j = (i + 1) % len(k)
            w = k[i] / (k[i] - k[j])
            guess = wrap_angle(comp.q[i] + w * wrap_angle(comp.q[j] - comp.q[i]))
            if _near(guess, reported, TOL_REPORTED):
                continue
            if crossings is None:
                crossings = singular_crossings(model.chain)
            if _near(guess, crossings, TOL_CROSSING):
                continue
            q23 = bisect_kappa(model, comp.q[i], comp.q[j])
            if _near(q23, crossings, TOL_CROSSING):
                continue
            q = np.array([0.0, *q23])
            rho, z = model.section(model.forward(q))
            out.append(ChainCusp(q=q, rho=float(rho), z=float(z)))
            reported = np.vstack([reported, q23])
    return out


def lens_sites(model) -> list[np.ndarray]:
    """Crossings (q2, q3) of a singular curve with a singular line whose image is one point (docstring)."""
    a = model.analysis
    lines = [float(comp.q[0, 1]) for comp, point in zip(a.components, a.point_image) if comp.kind == "line" and point]
    if not lines:
        return []
    return [x for x in singular_crossings(model.chain)
            if min(abs(float(wrap_angle(x[1] - t))) for t in lines) <= TOL_CROSSING]
