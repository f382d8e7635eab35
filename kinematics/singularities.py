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

from .design import Design
from .errors import DegenerateDesignError, InvalidInputError
from .forward import half_section

__all__ = ["BRANCHES", "SingularCurves", "branch_theta3", "singular_curves", "singular_line_angles"]

#: The two branches of the second factor: name -> offset added to psi(theta2).
BRANCHES: dict[str, float] = {"S1": np.pi, "S2": 0.0}


def _require_generic(design: Design) -> None:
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
    return (psi + np.pi) % (2 * np.pi) - np.pi


def singular_line_angles(design: Design) -> np.ndarray:
    """theta3 of the singular lines +-arccos(-d3/d4), shape (2,), or shape (0,) if d3 > d4."""
    if design.d3 > design.d4:
        return np.zeros(0)
    a = float(np.arccos(-design.d3 / design.d4))
    return np.array([-a, a])


@dataclass(frozen=True)
class SingularCurves:
    """Sampled singular set of a design.

    Attributes
    ----------
    joint : dict[str, ndarray (n, 2)]
        (theta2, theta3) along S1 and S2, theta2 increasing over [-pi, pi], rad.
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
    """Polylines of S1, S2, WS1, WS2 and the singular lines, n samples per curve.

    The curves are closed: the first and last samples (theta2 = -pi and pi) coincide.
    """
    if int(n) < 16:
        raise InvalidInputError(f"n must be >= 16, got {n}")
    t2 = np.linspace(-np.pi, np.pi, int(n))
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
