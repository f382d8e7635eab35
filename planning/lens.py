"""Cusps beside a singular line: the lens between a singular curve and a line, and a witness in it.

Along S1 or S2, theta3 is monotonic in cos(theta2), so each curve meets
theta2 = theta0 in {0, pi} at an extreme t3s of its theta3. When a singular
line theta3 = t3s + delta (A = d3 + d4 c3 = 0, the first factor of det J)
passes that close on the side towards which S turns, S crosses the line twice
near theta0 and bounds with it a thin lens; two cusps can sit on S between
the crossings, about delta / 3 from t3s. This is the design just below C4
(d3 < d2, S1 at theta2 = pi:
delta ~ (1 - d4 / C4) (d2 - d3) / r2, and mu = A(t3s) = d3 (1 - d4 / C4)
exactly); C2 and C3 are the same tangencies of S1 at theta2 = 0 and of S2
at pi. With theta2 = theta0 + s, sigma0 = cos(theta0), exactly

    |OP|^2 = H(theta3) - 2 sigma0 d2 A (1 - cos s),   z = -sigma0 A sin s,
    H = (A + sigma0 d2)^2 + v^2 = B0^2 + d4^2 + 2 d4 B0 cos(theta3 - phi0),

(B0, phi0 the polar form of (d3 + sigma0 d2, r2); t3s = phi0 or phi0 + pi).
Near (theta0, t3s), with A as coordinate, the IK of a point reduces to a
cubic in A whose roots sum to 2 mu; the points with two solutions in one
aspect (the aspect beyond S and the line) are those with three roots of the
sign of mu, so *every* solution involved has |A| < 2 |mu|: the local scale is
mu, i.e. the distance to the line, not the gap between the cusps (~ sqrt of
it). This is why steps 1-3 fail there: at the first tau the chord midpoint is
outside that region; at the smaller ones it is inside, but its three nearby
solutions differ by ~delta in theta3 and the IK polynomial (f ~ delta^3 there)
cannot separate them in float64 (count 2). And since sigma_min(J) <= |J e2| = |A|,
any witness end has sigma_min(J) of order |mu|^(3/2) at most (times a
design constant, 5e-3 .. 6e-2 in the examples), |det J| of order mu^2: when
mu is small no float64 witness passes the Newton-Kantorovich check of the
ends (:mod:`planning.endpoints`), and the oracle answers 'inconclusive'.

The lens construction (:func:`planning.witness._lens_witness`) builds the best-conditioned
witness directly in joint space: the two ends at A = x mu for the scaled
positions of ``_LENS_ENDS`` (the maximiser, in the local model, of what the
end check needs), their s from the exact relations above (equal z and
|OP|^2), theta1 matching the azimuths. The start defines the point (its
60-digit FK); the goal is snapped onto it (:func:`planning.exact.snap`). Both must
have the sign of mu in A and the sign of det of the aspect beyond S and the
line; that region is {beyond S and beyond the line} near theta0, so the path
start -> (theta2 kept, theta3 moved away from the line to |delta| beyond the
farther end) -> (theta2 of the goal) -> goal stays in it. It is certified
and optimised as in step 3.

Used by :func:`planning.witness.find_witness` (step 0 there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinematics import Design, forward_kinematics
from kinematics.cusps import Cusp
from kinematics.singularities import branch_theta3, singular_line_angles
from kinematics.angles import wrap_angle


from .paths import MAX_STEP, densify, theta1_along

__all__ = ["LENS_ENDS", "LensSite", "lens_pair", "lens_path", "lens_site"]


#: A cusp is treated as beside a singular line when the line is within this distance (rad of
#: theta3) of its singular curve at theta2 = theta0 in {0, pi}, the cusp lying between the two.
_LENS_MAX_OFFSET = 0.3
#: Ends of a lens witness, as x = A / mu (A = d3 + d4 c3, mu its value on S at theta0): first the pair
#: (x near the line, x near S) maximising, in the local model, the smaller over the two ends of
#: min(sigma_min(J)^2, |det J| sigma_min(J)), the two quantities the Newton-Kantorovich check of the
#: ends compares with the rounding of FK (:mod:`planning.endpoints`; the optimum is the same for every
#: design: 0.0765, 1.067); then the pair maximising the smaller sigma_min(J) alone (0.1485, 0.981; both
#: ends then have the same sigma_min, of order |mu|^1.5), and one more.
LENS_ENDS = ((0.0765, 1.067), (0.1485, 0.981), (0.04, 1.15))
#: The detour of a lens path runs this many |delta| beyond the end that is farther from the line.
_LENS_DETOUR = 1.0


@dataclass(frozen=True)
class LensSite:
    """A singular curve S meeting theta2 = theta0 at theta3 = t3s, a singular line theta3 = t3s + delta nearby."""

    theta0: float  # 0 or pi
    sigma0: float  # cos(theta0) = +-1
    t3s: float  # theta3 of S at theta2 = theta0 (an extreme of theta3 along S)
    delta: float  # the line is theta3 = t3s + delta
    mu: float  # A = d3 + d4 cos(theta3) at t3s (A = 0 on the line)
    b0: float  # |(d3 + sigma0 d2, r2)|
    eps_h: float  # +1 if t3s is the maximum of H (module docstring), -1 if its minimum
    key: tuple


def lens_site(design: Design, cusp: Cusp) -> LensSite | None:
    """The site of ``cusp`` if it lies between its singular curve at theta2 in {0, pi} and a singular line."""
    lines = singular_line_angles(design)
    if lines.size == 0:
        return None
    d2, d3, d4, r2 = design.lengths
    near_pi = abs(float(wrap_angle(cusp.q[1] - math.pi))) < abs(float(wrap_angle(cusp.q[1])))
    theta0, sigma0 = (math.pi, -1.0) if near_pi else (0.0, 1.0)
    branch = "S1" if cusp.boundary == "WS1" else "S2"
    t3s = float(branch_theta3(design, theta0, branch))
    offsets = wrap_angle(lines - t3s)
    k = int(np.argmin(np.abs(offsets)))
    delta = float(offsets[k])
    e_cusp = float(wrap_angle(cusp.q[2] - t3s))
    mu = d3 + d4 * math.cos(t3s)
    if not (0.0 < abs(delta) <= _LENS_MAX_OFFSET and 0.0 < e_cusp / delta < 1.0) or mu == 0.0:
        return None
    phi0 = math.atan2(r2, d3 + sigma0 * d2)
    eps_h = 1.0 if abs(float(wrap_angle(t3s - phi0))) < math.pi / 2 else -1.0
    return LensSite(theta0=theta0, sigma0=sigma0, t3s=t3s, delta=delta, mu=mu, b0=math.hypot(d3 + sigma0 * d2, r2),
                     eps_h=eps_h, key=(theta0, branch, k))


def _lens_offset(design: Design, site: LensSite, x: float) -> float:
    """e with A(t3s + e) = x mu, between 0 and delta for 0 < x < 1 (Newton, cancellation-free form); NaN if
    Newton fails."""
    d4 = design.d4
    e = site.delta * (1.0 - x)
    for _ in range(60):
        g = -2.0 * d4 * math.sin(site.t3s + 0.5 * e) * math.sin(0.5 * e) - (x - 1.0) * site.mu
        gp = -d4 * math.sin(site.t3s + e)
        if gp == 0.0 or not math.isfinite(e):
            return math.nan
        step = g / gp
        e -= step
        if abs(step) <= 1e-15 * abs(e):
            return e if abs(e) <= 4.0 * abs(site.delta) else math.nan
    return math.nan


def lens_pair(design: Design, site: LensSite, xa: float, xb: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Two configurations with the same point, at A = xa mu and A = xb mu (module docstring), or None.

    With theta2 = theta0 + s, exactly ``|OP|^2 = H(theta3) - 2 sigma0 d2 A (1 - cos s)`` and
    ``z = -sigma0 A sin s``: the two ends share ``zeta = A sin s`` and
    ``H_a - H_b = 2 sigma0 d2 zeta^2 (1 / (A_a (1 + cos s_a)) - 1 / (A_b (1 + cos s_b)))``, solved for zeta^2
    by a fixed point from cos s = 1; theta1 of b makes the azimuths equal.
    """
    d2, d3, d4, r2 = design.lengths
    t3 = [site.t3s + _lens_offset(design, site, x) for x in (xa, xb)]
    if not all(math.isfinite(t) for t in t3):
        return None
    e = [t - site.t3s for t in t3]  # exact (Sterbenz) for the rounded theta3
    A = [site.mu - 2.0 * d4 * math.sin(site.t3s + 0.5 * ei) * math.sin(0.5 * ei) for ei in e]
    if not (A[0] * site.mu > 0 and A[1] * site.mu > 0):
        return None
    dH = -4.0 * d4 * site.b0 * site.eps_h * math.sin(0.5 * (e[0] + e[1])) * math.sin(0.5 * (e[0] - e[1]))
    ca = cb = 1.0
    z2 = 0.0
    for _ in range(60):
        den = 2.0 * site.sigma0 * d2 * (1.0 / (A[0] * (1.0 + ca)) - 1.0 / (A[1] * (1.0 + cb)))
        z2_new = dH / den if den != 0.0 else -1.0
        if not (0.0 < z2_new < min(A[0] ** 2, A[1] ** 2)):
            return None
        done = abs(z2_new - z2) <= 1e-15 * z2_new
        z2 = z2_new
        ca, cb = math.sqrt(1.0 - z2 / A[0] ** 2), math.sqrt(1.0 - z2 / A[1] ** 2)
        if done:
            break
    # the sign of zeta picks one of the two mirror images; at theta0 = pi take theta2 < pi (no seam)
    zeta = math.copysign(math.sqrt(z2), site.mu) * (-1.0 if site.theta0 else 1.0)
    q = []
    for t3_i, A_i in zip(t3, A):
        s_i = math.asin(zeta / A_i)
        q.append(np.array([0.0, site.theta0 + s_i, t3_i]))
    pa, pb = forward_kinematics(design, np.stack(q))
    q[1][0] = float(wrap_angle(math.atan2(pa[1], pa[0]) - math.atan2(pb[1], pb[0])))
    return q[0], q[1]


def lens_path(site: LensSite, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """start -> away from the line -> across in theta2 -> goal, straight segments (module docstring)."""
    away = -math.copysign(1.0, site.delta)  # direction of theta3 away from the line
    w = [away * (q[2] - site.t3s) for q in (start, goal)]
    t3_far = site.t3s + away * (max(w[0], w[1], 0.0) + _LENS_DETOUR * abs(site.delta))
    pts = np.array([[start[1], start[2]], [start[1], t3_far], [goal[1], t3_far], [goal[1], goal[2]]])
    t1 = theta1_along(pts, float(start[0]), float(goal[0]))
    path = densify(np.column_stack([t1, pts]), MAX_STEP)
    path[0], path[-1] = start, goal
    return path
