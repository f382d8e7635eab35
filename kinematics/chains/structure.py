"""The non-generic geometry of a 3R chain, decided from its parameters (never from sampled values).

A chain's joint axes are lines in the base frame at the zero configuration (the POE form,
kinematics.chains.description: axis j through the point p_j = P[0] + ... + P[j-1], direction h_j).
Their special positions are invariant under every change of convention, so they are read from
those lines with stated, relative tolerances (a distance below ``TOL_STRUCTURE * L``, L the chain's
length scale |P[0]| + ... + |P[3]|; an angle below ``TOL_STRUCTURE`` rad, as |h_i x h_j|):

* ``axes_12_parallel``, ``axes_12_meet``: axes 1 and 2 parallel, or meeting (their common normal has
  length 0, MDH d2 = 0). The elimination of theta1, theta2 (eq. (IK), kinematics.chains.polynomials)
  needs neither. Meeting axes (the Puma 560, the Staubli TX40) have **no cusp** by the theorem of
  kinematics.chains.meeting (|P - O|^2 depends on q3 alone, det(J) = (d|P - O|^2/dq3 / 2) dZ/dq2, two IK
  solutions of a point lie in different aspects): noncuspidal; ``meeting`` holds its measured geometry
  (the loci with a continuum of IK solutions); axis 3 through their common point O is degenerate.
* ``axes_23_parallel``: axes 2 and 3 parallel (MDH alpha3 = 0 or pi, most industrial arms). The point
  then moves in a plane normal to axis 2 as a planar 2R arm, at a fixed height along axis 2; its IK is
  a quadratic in theta1 (the height condition a cos theta1 + b sin theta1 = c) times a quadratic in
  the elbow angle: no root is triple, **no cusp** and the chain is noncuspidal (Baili, Wenger, Chablat
  2004, Sec. I; Burdick 1991). Where both quadratics have a double root at once, four IK solutions
  merge (a crossing of the shoulder and elbow singularities), not three.
* ``axes_23_coincide``: axes 2 and 3 are one line: joints 2 and 3 turn about one axis, det(J) = 0
  everywhere (a 2-DOF positioning chain).
* ``point_on_axis_3``: the operation point lies on axis 3: joint 3 does not move it, det(J) = 0
  everywhere.
* ``orthogonal_r2_zero``: the seed's orthogonal family with r2 = 0 (axes 1, 2 and 2, 3 perpendicular, the
  common normals of axes 1-2 and 2-3 meeting axis 2 at one point, the point at the foot of the common normal
  2-3 along axis 3; the seed's designs with r2 = 0 up to a mirror). Then det(J) = d4 sin q3 (d3 + d4 cos q3)
  (d2 + d3 cos q2), a product of factors that vanish on lines of the torus, and the IK is a quadratic Q in
  cos q3 with dQ/dcos q3 proportional to (d2 + d3 cos q2)(d3 + d4 cos q3): two IK solutions of a point differ
  in the sign of a factor of det(J), every aspect holds at most one, and no IK root is triple: **no cusp**,
  noncuspidal (derived and checked numerically in tests/planning/test_r2_zero_oracle.py).

``degenerate`` (det(J) vanishes identically) and ``shoulder_reason`` (axes 1 and 2) are chains the
3R analysis cannot take; ``reasons`` lists every special position in words.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DegenerateDesignError
from .conversions import to_poe
from .meeting import MeetingGeometry, meeting_geometry

__all__ = ["ChainStructure", "chain_structure", "require_analysable", "TOL_STRUCTURE"]

#: Relative tolerance of the special positions: distances below TOL_STRUCTURE * L, angles below TOL_STRUCTURE rad.
TOL_STRUCTURE = 1e-9


@dataclass(frozen=True)
class ChainStructure:
    """Special positions of a chain's axes (module docstring), each decided to TOL_STRUCTURE.

    Also the measured quantities they were decided from (unit-free): ``sin_12``, ``sin_23`` (|h1 x h2|,
    |h2 x h3|), ``gap_12`` (distance of axes 1 and 2 over L), ``gap_23`` (distance of axes 2 and 3 over L,
    for parallel axes), ``point_gap_3`` (distance of the point to axis 3 over L).
    """

    axes_12_parallel: bool
    axes_12_meet: bool
    axes_23_parallel: bool
    axes_23_coincide: bool
    point_on_axis_3: bool
    sin_12: float
    sin_23: float
    gap_12: float
    gap_23: float
    point_gap_3: float
    orthogonal_r2_zero: bool = False
    meeting: MeetingGeometry | None = None

    @property
    def degenerate(self) -> bool:
        """det(J) vanishes at every configuration (axes 2 and 3 one line, the point on axis 3, or axes 1 and 2 meeting
        at a point of axis 3)."""
        return self.axes_23_coincide or self.point_on_axis_3 or self._axis_3_through_o

    @property
    def shoulder_reason(self) -> str | None:
        """Why the 3R analysis does not apply (axes 1 and 2 parallel), or None (meeting axes: ``no_cusp_reason``)."""
        if self.axes_12_parallel:
            return f"axes 1 and 2 are parallel (|sin alpha2| = {self.sin_12:.3g} <= {TOL_STRUCTURE:g})"
        return None

    @property
    def _axis_3_through_o(self) -> bool:
        return self.meeting is not None and self.meeting.o_gap_3 <= TOL_STRUCTURE

    @property
    def degenerate_reason(self) -> str | None:
        """Why det(J) vanishes identically, or None."""
        if self.axes_23_coincide:
            return "axes 2 and 3 coincide: joints 2 and 3 turn about one line, det(J) = 0 at every configuration"
        if self.point_on_axis_3:
            return (f"the operation point lies on axis 3 (its distance is {_relative(self.point_gap_3)} of the chain's "
                    f"length scale, <= {TOL_STRUCTURE:g}): joint 3 does not move it, det(J) = 0 at every configuration")
        if self._axis_3_through_o:
            return (f"axes 1 and 2 meet at a point of axis 3 (its distance is {_relative(self.meeting.o_gap_3)} of "
                    f"the chain's length scale, <= {TOL_STRUCTURE:g}): |P - O| is constant, det(J) = 0 at every "
                    "configuration")
        return None

    @property
    def no_cusp_reason(self) -> str | None:
        """The theorem by which an analysable chain has no cusp (axes 2 and 3 parallel, or the orthogonal family
        with r2 = 0, or axes 1 and 2 meeting; module docstring), or None."""
        if self.meeting is not None:
            return (f"axes 1 and 2 meet (their distance d2 is {_relative(self.gap_12)} of the chain's length scale, "
                    f"<= {TOL_STRUCTURE:g}): |P - O|^2 depends on q3 alone and det(J) = (d|P - O|^2/dq3 / 2) dZ/dq2, "
                    "so two IK solutions of a point differ in the sign of a factor of det(J): no posture change, no cusp")
        if self.axes_23_parallel and not self.axes_23_coincide:
            return "axes 2 and 3 parallel: the IK is a quadratic in each branch, no cusp"
        if self.orthogonal_r2_zero:
            return ("orthogonal with r2 = 0: det(J) = d4 sin q3 (d3 + d4 cos q3)(d2 + d3 cos q2) and the IK is a "
                    "quadratic in cos q3, so two IK solutions of a point differ in the sign of a factor of det(J): "
                    "no posture change, no cusp")
        return None

    @property
    def reasons(self) -> tuple[str, ...]:
        """Every special position in words (empty for a chain in general position)."""
        out = [r for r in (self.shoulder_reason, self.degenerate_reason, self.no_cusp_reason) if r is not None]
        if self.meeting is not None and not self.degenerate:
            if self.axes_23_parallel:
                out.append("axes 2 and 3 parallel as well")
            if self.meeting.reach_axis_1:
                out.append("the point can reach axis 1: the points of axis 1 it reaches have a circle of IK solutions "
                           "(theta1 free)")
            if self.meeting.reach_axis_2:
                out.append("the point can reach axis 2: a singular line q3 = const (theta2 free there); aspects not "
                           "counted")
        return tuple(out)


def _relative(x: float) -> str:
    """A unit-free measure for a message: 3 digits, or "< 1e-15" where it is zero to rounding."""
    return f"{x:.3g}" if x >= 1e-15 else "< 1e-15"


def _line_gap(h0: np.ndarray, h1: np.ndarray, w: np.ndarray) -> float:
    """Distance between the lines p0 + s h0 and p0 + w + t h1 (unit h; w = p1 - p0, given as the POE offset so that
    a short offset next to long ones is not lost to rounding)."""
    n = np.cross(h0, h1)
    s = np.linalg.norm(n)
    if s <= TOL_STRUCTURE:  # parallel: distance of p1 to line 0
        return float(np.linalg.norm(w - np.dot(w, h0) * h0))
    return float(abs(np.dot(w, n)) / s)


def _feet(ha: np.ndarray, hb: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """Parameters (s, t) of the feet of the common normal of the non-parallel lines s ha and w + t hb (unit h)."""
    b = float(np.dot(ha, hb))
    den = 1.0 - b * b
    return (float(np.dot(ha, w)) - b * float(np.dot(hb, w))) / den, (b * float(np.dot(ha, w)) - float(np.dot(hb, w))) / den


def _orthogonal_r2_zero(H: np.ndarray, P: np.ndarray, L: float) -> bool:
    """The orthogonal family with r2 = 0 (module docstring), to TOL_STRUCTURE, from the lines (axes not parallel)."""
    if abs(np.dot(H[0], H[1])) > TOL_STRUCTURE or abs(np.dot(H[1], H[2])) > TOL_STRUCTURE:
        return False
    _, t12 = _feet(H[0], H[1], P[1])  # the foot on axis 2 of the normal 1-2, from axis 2's point
    s23, t23 = _feet(H[1], H[2], P[2])  # the feet of the normal 2-3, from axis 2's and axis 3's points
    return abs(t12 - s23) <= TOL_STRUCTURE * L and abs(float(np.dot(P[3], H[2])) - t23) <= TOL_STRUCTURE * L


def _meeting_point(H: np.ndarray, P: np.ndarray) -> np.ndarray:
    """O: the midpoint of the feet of the common normal of axes 1 and 2 (not parallel), base frame."""
    s, t = _feet(H[0], H[1], P[1])
    return P[0] + (s * H[0] + P[1] + t * H[1]) / 2


def chain_structure(chain: object) -> ChainStructure:
    """The special positions of ``chain`` (MDHChain | DHChain | POEChain), module docstring."""
    poe = to_poe(chain)
    H = np.asarray(poe.H, dtype=float)
    P = np.asarray(poe.P, dtype=float)
    L = float(np.linalg.norm(P, axis=1).sum())
    L = L if L > 0 else 1.0
    sin_12 = float(np.linalg.norm(np.cross(H[0], H[1])))
    sin_23 = float(np.linalg.norm(np.cross(H[1], H[2])))
    gap_12 = _line_gap(H[0], H[1], P[1]) / L
    gap_23 = _line_gap(H[1], H[2], P[2]) / L
    w = P[3]  # from axis 3's point to the operation point
    point_gap_3 = float(np.linalg.norm(w - np.dot(w, H[2]) * H[2])) / L
    par_12, par_23 = sin_12 <= TOL_STRUCTURE, sin_23 <= TOL_STRUCTURE
    r2_zero = not (par_12 or par_23) and _orthogonal_r2_zero(H, P, L)
    meet = not par_12 and gap_12 <= TOL_STRUCTURE
    meeting = meeting_geometry(H, P, _meeting_point(H, P), L, TOL_STRUCTURE) if meet else None
    return ChainStructure(
        axes_12_parallel=par_12, axes_12_meet=meet, meeting=meeting,
        axes_23_parallel=par_23, axes_23_coincide=par_23 and gap_23 <= TOL_STRUCTURE,
        point_on_axis_3=point_gap_3 <= TOL_STRUCTURE, sin_12=sin_12, sin_23=sin_23, gap_12=gap_12,
        gap_23=gap_23, point_gap_3=point_gap_3, orthogonal_r2_zero=r2_zero)


def require_analysable(chain: object) -> ChainStructure:
    """chain_structure(chain), or DegenerateDesignError with its first reason when the 3R analysis cannot take it.

    Refused: axes 1 and 2 parallel (``shoulder_reason``), det(J) identically 0 (``degenerate_reason``).
    The one decision of analyse_chain and of the batch (kinematics.chains.batch), so both give the same message.
    """
    s = chain_structure(chain)
    reason = s.shoulder_reason or s.degenerate_reason
    if reason is not None:
        raise DegenerateDesignError(f"{reason}: non-generic chain")
    return s
