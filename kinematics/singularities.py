"""Singular curves in joint space and their images in the half cross-section.

det(J) = d4 (d3 + c3 d4)(s3 d2 + c2 (s3 d3 - c3 r2)) (eq. (1), times d4).

* Second factor. ``s3 (d2 + c2 d3) = c2 r2 c3`` gives, for every theta2,
  exactly two values of theta3 that differ by pi (when r2 != 0):

      theta3 = psi(theta2) = atan2(c2 r2, d2 + c2 d3)          (S2)
      theta3 = psi(theta2) + pi                                (S1)

  Each is a smooth closed curve on the torus, a graph over theta2. On S2 at
  theta2 = 0, |OP| reaches its maximum sqrt((d2 + d3)^2 + r2^2) + d4, so the
  image of S2 is the external boundary WS2 and the image of S1 the internal
  boundary WS1 (paper, Sec. II). Both curves are symmetric under
  theta2 -> -theta2 (the mirror z -> -z).
* First factor. When d3 <= d4, the lines theta3 = +-arccos(-d3/d4) (the
  operation point on the axis of joint 2); each maps to a single point
  (rho, 0) of the half-section.

With r2 = 0 the two curves degenerate (they meet) and the design is not
generic; the functions here raise :class:`DegenerateDesignError` for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .design import Design, require_design
from .angles import wrap_angle
from .errors import DegenerateDesignError, InvalidInputError
from .forward import half_section

__all__ = ["BRANCHES", "SingularCurves", "branch_theta3", "singular_curves", "singular_line_angles"]

#: The two branches of the second factor: name -> offset added to psi(theta2).
BRANCHES: dict[str, float] = {"S1": np.pi, "S2": 0.0}


def _require_generic(design: Design) -> None:
    require_design(design)
    if design.r2 == 0.0:
        raise DegenerateDesignError(
            "r2 = 0 is a non-generic design: the singular curves S1 and S2 meet and "
            "the classification of the paper does not apply"
        )


def branch_theta3(design: Design, theta2: object, branch: str) -> np.ndarray:
    """theta3 on the singular curve ``branch`` ('S1' or 'S2') over theta2 (rad), wrapped to [-pi, pi)."""
    _require_generic(design)
    if branch not in BRANCHES:
        raise InvalidInputError(f"branch must be 'S1' or 'S2', got {branch!r}")
    t2 = np.asarray(theta2, dtype=float)
    c2 = np.cos(t2)
    psi = np.arctan2(c2 * design.r2, design.d2 + c2 * design.d3) + BRANCHES[branch]
    return wrap_angle(psi)


def singular_line_angles(design: Design) -> np.ndarray:
    """theta3 of the singular lines +-arccos(-d3/d4), shape (2,), or shape (0,) if d3 > d4."""
    if design.d3 > design.d4:
        return np.zeros(0)
    a = float(np.arccos(-design.d3 / design.d4))
    return np.array([-a, a])


#: Bisection steps of :func:`_arc_theta2` (the bracket [0, pi] shrinks below 1 ulp of pi).
_BISECTION_STEPS = 64


def _turn(design: Design, theta2: np.ndarray) -> np.ndarray:
    """|psi(theta2) - psi(0)| in [0, pi), the angle theta3 has turned on a singular curve since theta2 = 0.

    psi is the angle of v(c2) = (d2 + c2 d3, c2 r2) = (d2, 0) + c2 (d3, r2), a point
    moving monotonically along a straight line that misses the origin (r2 != 0),
    so the turn is monotonic in c2 (in |theta2|) and below pi. It is computed as
    the angle between v(c2) and v(1) (no wrapping), with 1 - c2 = 2 sin^2(theta2 / 2).
    """
    d2, d3, r2 = design.d2, design.d3, design.r2
    c2 = np.cos(theta2)
    one_minus_c2 = 2.0 * np.sin(0.5 * theta2) ** 2
    cross = abs(r2) * d2 * one_minus_c2
    dot = (d2 + c2 * d3) * (d2 + d3) + c2 * r2 * r2
    return np.arctan2(cross, dot)


def _arc_theta2(design: Design, n: int) -> np.ndarray:
    """theta2 of n samples over [-pi, pi], equally spaced in the joint-space L1 arc length of S1 (and S2).

    On [0, pi] the L1 arc length from theta2 = 0 is u(theta2) = theta2 + _turn(theta2)
    (theta2 and psi are both monotonic there), odd-extended to [-pi, 0]; it is the
    same for both branches (they differ by the constant pi). The samples are
    u_k = U (2 k - (n - 1)) / (n - 1), U = pi + _turn(pi) < 2 pi, inverted by bisection.
    The grid is exactly symmetric (theta2 = 0 is a sample when n is odd), strictly
    increasing, and runs from -pi to pi exactly.
    """
    total = np.pi + float(_turn(design, np.array(np.pi)))
    k = np.arange(n, dtype=float)
    s = (2.0 * k - (n - 1)) / (n - 1)  # exactly antisymmetric in k -> n - 1 - k
    target = total * np.abs(s)
    lo, hi = np.zeros(n), np.full(n, np.pi)
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        below = mid + _turn(design, mid) < target
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    t = 0.5 * (lo + hi)
    t[np.abs(s) == 1.0] = np.pi
    t[s == 0.0] = 0.0
    return np.copysign(t, s)


@dataclass(frozen=True)
class SingularCurves:
    """Sampled singular set of a design.

    Attributes
    ----------
    joint : dict[str, ndarray (n, 2)]
        (theta2, theta3) along S1 and S2, theta2 strictly increasing from -pi to pi, rad
        (theta3 wrapped to [-pi, pi)). Both curves share the same theta2 samples.
    section : dict[str, ndarray (n, 2)]
        Their images (rho, z): 'WS1' = f(S1) (internal), 'WS2' = f(S2) (external).
    line_theta3 : ndarray (k,)
        theta3 of the singular lines (k = 0 or 2).
    line_points : ndarray (k, 2)
        Their images (rho, z = 0) in the half-section.
    """

    joint: dict[str, np.ndarray]
    section: dict[str, np.ndarray]
    line_theta3: np.ndarray
    line_points: np.ndarray


def singular_curves(design: Design, n: int = 2049) -> SingularCurves:
    """Polylines of S1, S2, WS1, WS2 and the singular lines, exactly n samples per curve.

    The samples are not uniform in theta2: they are equally spaced in the L1 arc
    length |d theta2| + |d theta3| of the curve on the torus (see
    :func:`_arc_theta2`), so the polylines stay dense where theta3 turns quickly
    (|r2| small and d3 > d2: theta3 turns by almost pi over a tiny theta2
    interval around cos(theta2) = -d2/d3). For every generic design (r2 != 0),
    between two consecutive samples

    * |d theta2| + |d theta3| = 2 U / (n - 1) <= 4 pi / (n - 1), theta3 taken mod 2 pi,
      with U = pi + |psi(pi) - psi(0)| (U = pi when theta3 barely moves, < 2 pi);
    * the image in the half-section moves by at most reach * 2 U / (n - 1) <= reach * 4 pi / (n - 1)
      (P turns about axis 2 at a distance <= d3 + d4 and about axis 3 at a distance d4).

    Both hold up to the resolution of theta2 in floating point: one ulp of theta2
    moves theta3 by up to ~1e-16 d3^2 / (|r2| d2) rad (~1e-9 rad at |r2| = 1e-6 d2), so
    for |r2| below ~1e-8 d2 with a large n the bounds hold only to within about that
    much, and for |r2| ~ 1e-12 d2 consecutive theta2 may coincide.

    The curves are closed: the first and last samples (theta2 = -pi and pi) coincide;
    theta2 = 0 (where WS2 reaches |OP| = reach) is a sample when n is odd.

    Parameters
    ----------
    n : int >= 16, samples per curve.
    """
    _require_generic(design)
    if int(n) < 16:
        raise InvalidInputError(f"n must be >= 16, got {n}")
    t2 = _arc_theta2(design, int(n))
    joint, section = {}, {}
    for name in BRANCHES:
        t3 = branch_theta3(design, t2, name)
        joint[name] = np.stack([t2, t3], axis=-1)
        q = np.stack([np.zeros_like(t2), t2, t3], axis=-1)
        section["W" + name] = half_section(design, q)
    lines = singular_line_angles(design)
    qs = np.stack([np.zeros_like(lines), np.zeros_like(lines), lines], axis=-1)
    points = half_section(design, qs) if lines.size else np.zeros((0, 2))
    return SingularCurves(joint=joint, section=section, line_theta3=lines, line_points=points)
