"""Axes 1 and 2 meeting (MDH d2 = 0: the Puma 560, the Staubli TX40): the theorem, and the chain's measured geometry.

Let O be the common point of axes 1 and 2 and v = P - O. Joints 1 and 2 turn v about lines through O, so

    rho(q3) := |P - O|^2 = |v(q3)|^2 = a0 + a1 cos q3 + b1 sin q3          (MEET-1)

depends on q3 alone and is a trigonometric polynomial of degree 1 (the point turns on a circle about axis 3:
v = m + b cos q3 + c sin q3, |b| = |c|, b . c = 0, so a0 = |m|^2 + |b|^2, (a1, b1) = 2 (m . b, m . c), of amplitude
2 |b| |m_perp| = 2 dist(P, axis 3) dist(O, axis 3)). A point with rho(q3) = R has at most 2 values of q3, one on
each side of the two extrema of rho (q3 = atan2(b1, a1) and that + pi). For each q3, the height Z = h1 . v
of P along axis 1 (from O) is Z = cos(alpha2) w_z + sin(alpha2) n sin(theta2 + psi) (n the distance of P
to axis 2, w_z its height along axis 2): at most 2 theta2, then theta1 in closed form. So **max IKS <= 4**.

The Jacobian's columns are j1 = h1 x v, j2 = h2 x v, j3 = dP/dq3 with j1 . v = j2 . v = 0 and
j3 . v = rho'(q3) / 2; j1 x j2 = (v . (h1 x h2)) v, hence

    det(J) = (rho'(q3) / 2) det[h1, h2, v] = (rho'(q3) / 2) dZ/dq2                          (MEET-2)

(checked against a finite-difference Jacobian in tests/kinematics/chains/test_meeting.py). Both factors keep
their sign on an aspect. Two IK solutions of one point either have different q3 (then rho' has opposite signs:
the two roots of (MEET-1) lie on either side of its extrema) or one q3 and two theta2 (then dZ/dq2 has opposite
signs: the two roots of a sinusoid at one level), so they lie in different aspects: **no posture change, the
chain is noncuspidal** (and no IK root is triple: no cusp).

Counts (exact, from the parameters with TOL_STRUCTURE): rho' = 0 on the two lines q3 = const (the extrema)
cut the torus into two bands; where the point never meets axis 2 (n > 0 for every q3) dZ/dq2 = 0 on two
disjoint curves theta2 = -psi(q3) +- pi/2 in each band, so **4 aspects**. Next to an extremum of rho where
n > 0 the two q3 of one R have overlapping Z ranges: **max IKS 4**. Non-generic loci:

* P can reach axis 1 (cos^2 beta(q3) = cos^2 alpha2 for some q3, beta the angle of v to h2): the points of
  axis 1 so reached (finitely many) have a circle of IK solutions (theta1 free); max IKS and aspects stay;
* P can reach axis 2 (n(q3) = 0 for some q3): a singular line q3 = const (theta2 free there); the aspects are
  then not counted (None), nor is max IKS where n = 0 at both extrema of rho;
* axis 3 passes through O: rho is constant, det(J) = 0 everywhere (a degenerate chain, refused).

Nodes (crossings of the boundary images) are not counted by the theorem: None.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["MeetingGeometry", "meeting_geometry", "meeting_counts", "trig2_range"]


@dataclass(frozen=True)
class MeetingGeometry:
    """What the theorem (module docstring) needs of a chain whose axes 1 and 2 meet, decided to a tolerance.

    o_gap_3 : distance of O to axis 3 over L; reach_axis_1, reach_axis_2 : P can reach axis 1 / axis 2;
    four : n^2 > tol L^2 at an extremum of rho (a point with 4 IK solutions exists); rho_range : (min, max) of
    |P - O| over L.
    """

    o_gap_3: float
    reach_axis_1: bool
    reach_axis_2: bool
    four: bool
    rho_range: tuple[float, float]


def trig2_range(coef: np.ndarray) -> tuple[float, float]:
    """(min, max) over t of f = a0 + a1 cos t + b1 sin t + a2 cos 2t + b2 sin 2t, coef (5,).

    f is evaluated at the angles of every root of z^2 f'(z) (z = exp(i t), numpy.roots: the critical points)
    and at 8 equally spaced angles; the critical values are among them, so the range is exact to rounding.
    """
    a0, a1, b1, a2, b2 = (float(x) for x in coef)
    # f'(t) = b1 cos t - a1 sin t + 2 b2 cos 2t - 2 a2 sin 2t; as sum_k D_k z^k, D_k = (A_k - i B_k) / 2
    d1, d2 = complex(b1, a1) / 2, complex(2 * b2, 2 * a2) / 2
    poly = np.array([d2, d1, 0.0, np.conj(d1), np.conj(d2)])
    t = np.angle(np.roots(poly)) if np.any(np.abs(poly) > 0) else np.zeros(0)
    t = np.concatenate([t, 2 * np.pi * np.arange(8) / 8])
    f = a0 + a1 * np.cos(t) + b1 * np.sin(t) + a2 * np.cos(2 * t) + b2 * np.sin(2 * t)
    return float(f.min()), float(f.max())


def _square(e0: float, e1: float, e2: float) -> np.ndarray:
    """Coefficients (5,) of (e0 + e1 cos t + e2 sin t)^2."""
    return np.array([e0 * e0 + (e1 * e1 + e2 * e2) / 2, 2 * e0 * e1, 2 * e0 * e2, (e1 * e1 - e2 * e2) / 2, e1 * e2])


def meeting_geometry(H: np.ndarray, P: np.ndarray, origin: np.ndarray, L: float, tol: float) -> MeetingGeometry:
    """The geometry of a chain with axes 1 and 2 meeting at ``origin`` (O), from its POE lines H (3, 3), P (4, 3).

    At q1 = q2 = 0 (neither joint changes rho, n or beta), v(q3) = m + b cos q3 + c sin q3 with m = p3 - O + a,
    a = (h3 . P3) h3, b = P3 - a, c = h3 x P3 (p3 = P0 + P1 + P2 on axis 3). Decisions: O on axis 3 where its
    distance is <= tol L; P reaches axis 1 where g = (v . h2)^2 - (h1 . h2)^2 |v|^2 takes both signs to tol L^2;
    P reaches axis 2 where min n^2 = min (|v|^2 - (v . h2)^2) <= tol L^2; four where n^2 > tol L^2 at an
    extremum of rho.
    """
    h1, h2, h3 = H
    m0 = P[0] + P[1] + P[2] - origin
    a = float(np.dot(h3, P[3])) * h3
    b, c, m = P[3] - a, np.cross(h3, P[3]), m0 + a
    o_gap_3 = float(np.linalg.norm(m0 - np.dot(m0, h3) * h3)) / L
    rho = np.array([np.dot(m, m) + np.dot(b, b), 2 * np.dot(m, b), 2 * np.dot(m, c), 0.0, 0.0])
    along_2 = _square(float(np.dot(m, h2)), float(np.dot(b, h2)), float(np.dot(c, h2)))
    n2 = rho - along_2
    g_min, g_max = trig2_range(along_2 - float(np.dot(h1, h2)) ** 2 * rho)
    t_max = np.arctan2(rho[2], rho[1])
    n2_at = [n2[0] + n2[1] * np.cos(t) + n2[2] * np.sin(t) + n2[3] * np.cos(2 * t) + n2[4] * np.sin(2 * t)
             for t in (t_max, t_max + np.pi)]
    amp = float(np.hypot(rho[1], rho[2]))
    span = (float(np.sqrt(max(rho[0] - amp, 0.0))) / L, float(np.sqrt(rho[0] + amp)) / L)
    return MeetingGeometry(o_gap_3=o_gap_3, reach_axis_1=g_min <= tol * L**2 and g_max >= -tol * L**2,
                           reach_axis_2=trig2_range(n2)[0] <= tol * L**2, four=bool(max(n2_at) > tol * L**2),
                           rho_range=span)


def meeting_counts(g: MeetingGeometry) -> tuple[int | None, int | None, None]:
    """(max_iks, aspects, nodes) of a chain whose axes 1 and 2 meet (module docstring): max IKS 4 where ``g.four``
    (else None), aspects 4 unless P can reach axis 2 (then None), nodes None (not counted by the theorem)."""
    return (4 if g.four else None), (None if g.reach_axis_2 else 4), None
