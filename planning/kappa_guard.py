"""Cusps hidden between the samples of a singular loop: the guard before a 'noncuspidal' verdict.

The cusps of a generic chain are the sign changes of kappa (f'' of the IK polynomial at the
double root, normalised by |f|_1, :mod:`kinematics.chains.analysis`) along the sampled singular
loops. Where a pair of cusps has just been born (a chain near a transition surface, e.g. an
orthogonal design just above C1: 1e-6 above it the two cusps of each pair are ~1e-3 rad apart,
below the loop's sampling), kappa dips below zero between two samples that are both positive,
and the analysis sees no cusp at all. Near such a birth kappa is, along the arc length t,
kappa(t) ~ a (t - t0)^2 + m with m small: the samples show a local minimum of |kappa| whose
value is small against the variation to its neighbours.

:func:`kappa_guard` checks, on each loop of a generic chain (lines and point images are left to
:mod:`planning.hidden_cusps`), every sampled local minimum s_i = |kappa_i| with
``s_i <= REFINE_FACTOR * max(s_{i-1} - s_i, s_{i+1} - s_i)``: for a parabola sampled at spacing h,
the true minimum lies within max-neighbour-variation / 4 below s_i, so with REFINE_FACTOR = 4 any
parabola-shaped dip that could cross zero is refined (16 times more than needed). Refinement: on
the chord between the two neighbours, projected onto det(J) = 0
(:meth:`planning.mdh_model.ChainModel.onto_singular`), the minimum of s is zoomed in on by
:data:`_ZOOM_ROUNDS` rounds of :data:`_ZOOM_POINTS` points (the bracket shrinks by a factor of
(_ZOOM_POINTS - 1) / 2 per round: to ~1e-10 of the sample spacing). Then, with ``noise`` =
:data:`TOL_NOISE` times the largest |kappa| on the loop:

* the refined kappa has the other sign, beyond noise: two cusps, located by bisection on each
  side (:func:`planning.hidden_cusps.bisect_kappa`) and returned; the oracle searches a witness
  near them like near any cusp;
* |refined kappa| <= noise: float64 cannot tell whether a pair of cusps is there: the site is
  *ambiguous* and the oracle's verdict is 'inconclusive' (never 'noncuspidal');
* otherwise the dip keeps its sign with margin: no cusp hides there.

Limit: a dip narrower than the sampling that does not show as a sampled local minimum (kappa
varying on a scale below the sample spacing) is not seen; the chains of the transition surfaces
have quadratic dips, which are. Non-generic chains (analysis.generic False, e.g. the Puma-like
chain, where kappa is rounding noise next to the crossings) are not guarded: their verdict rests
on the evidence sample, as the oracle's reason says.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.chains.analysis import ChainCusp

from .hidden_cusps import bisect_kappa, kappa_on

#: A cusp found within this distance (rad) of one already found (a tied minimum refined twice) is that one.
TOL_SAME = 1e-9

__all__ = ["KappaGuard", "kappa_guard", "REFINE_FACTOR", "TOL_NOISE"]

#: A sampled local minimum of |kappa| at most this times the variation to its neighbours is refined.
REFINE_FACTOR = 4.0
#: |kappa| at or below this times its largest value on the loop cannot be told from zero.
TOL_NOISE = 1e-11
_ZOOM_POINTS = 33
_ZOOM_ROUNDS = 8


@dataclass(frozen=True)
class KappaGuard:
    """Result of :func:`kappa_guard`.

    refined : number of sampled minima of |kappa| refined
    cusps : the cusps found in refined dips (ChainCusp, q1 = 0), two per dip that crossed zero
    ambiguous : (q2, q3) rad of the refined dips whose kappa is within noise of zero
    smallest_margin : the smallest refined |kappa| / max |kappa| of a dip that kept its sign (None if none)
    """

    refined: int = 0
    cusps: list[ChainCusp] = field(default_factory=list)
    ambiguous: list[np.ndarray] = field(default_factory=list)
    smallest_margin: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready summary (counts, the ambiguous sites and the smallest margin)."""
        return {"minima_refined": self.refined, "cusps_found": len(self.cusps),
                "ambiguous_sites": [[float(x) for x in q] for q in self.ambiguous],
                "smallest_margin": self.smallest_margin}


def _suspect_minima(s: np.ndarray) -> np.ndarray:
    """Indices i of the closed sequence s >= 0 with a local minimum small against its neighbours' variation."""
    prev, nxt = np.roll(s, 1), np.roll(s, -1)
    is_min = (s <= prev) & (s <= nxt)
    variation = np.maximum(prev - s, nxt - s)
    return np.flatnonzero(is_min & (s <= REFINE_FACTOR * variation))


def _zoom(model, a: np.ndarray, b: np.ndarray, sign: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum of sign * kappa on the chords a -> b (rows (m, 2)) projected onto det = 0: (points (m, 2), values (m,))."""
    m = len(a)
    step = wrap_angle(b - a)
    lo, hi = np.zeros(m), np.ones(m)
    grid = np.linspace(0.0, 1.0, _ZOOM_POINTS)
    for _ in range(_ZOOM_ROUNDS):
        w = lo[:, None] + (hi - lo)[:, None] * grid  # (m, P)
        q = model.onto_singular((a[:, None, :] + w[..., None] * step[:, None, :]).reshape(-1, 2))
        s = sign[:, None] * kappa_on(model, q).reshape(m, _ZOOM_POINTS)
        j = np.argmin(s, axis=1)
        rows = np.arange(m)
        lo, hi = w[rows, np.maximum(j - 1, 0)], w[rows, np.minimum(j + 1, _ZOOM_POINTS - 1)]
        best_q, best_s = q.reshape(m, _ZOOM_POINTS, 2)[rows, j], s[rows, j]
    return wrap_angle(best_q), best_s


def kappa_guard(model) -> KappaGuard:
    """Refine the suspect minima of |kappa| on the loops of a generic chain's model (module docstring)."""
    a = model.analysis
    refined, cusps, ambiguous, margins = 0, [], [], []
    for comp, point in zip(a.components, a.point_image):
        if comp.kind == "line" or point:
            continue
        k = kappa_on(model, comp.q)
        scale = float(np.max(np.abs(k)))
        if not scale > 0.0:
            continue
        idx = _suspect_minima(np.abs(k))
        if not idx.size:
            continue
        refined += idx.size
        n = len(k)
        sign = np.where(np.signbit(k[idx]), -1.0, 1.0)
        left, right = comp.q[(idx - 1) % n], comp.q[(idx + 1) % n]
        q_min, s_min = _zoom(model, left, right, sign)
        noise = TOL_NOISE * scale
        for lq, rq, qm, sm in zip(left, right, q_min, s_min):
            if abs(sm) <= noise:
                ambiguous.append(qm)
            elif sm < 0.0:
                for q23 in (bisect_kappa(model, lq, qm), bisect_kappa(model, qm, rq)):
                    if any(float(np.linalg.norm(wrap_angle(c.q[1:] - q23))) <= TOL_SAME for c in cusps):
                        continue
                    q = np.array([0.0, *q23])
                    rho, z = model.section(model.forward(q))
                    cusps.append(ChainCusp(q=q, rho=float(rho), z=float(z)))
            else:
                margins.append(float(sm) / scale)
    return KappaGuard(refined=refined, cusps=cusps, ambiguous=ambiguous,
                      smallest_margin=min(margins) if margins else None)
