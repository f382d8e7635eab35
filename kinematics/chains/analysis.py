"""Cusps, maximal IK count and the numeric cuspidality verdict of any 3R chain.

Along the singular set (kinematics.chains.singular) the point P(q2, q3) is a double
root theta3 of the IK polynomial f (kinematics.chains.polynomials, eq. (IK)). It is a
cusp (three equal IK solutions) where the root is triple, i.e. where

    kappa(q2, q3) = f''(theta3; R(q2, q3), Z(q2, q3)) / |f|_1

changes sign along a component (the same criterion as kinematics.cusps for the
orthogonal family). A zero of kappa where grad det(J) = 0 is a crossing of two
singular components (a quadruple root, e.g. elbow and shoulder singularities of a
chain with parallel axes 2 and 3), not a cusp: it is not counted and the chain is
reported non-generic. Nor is a zero of kappa where f vanishes identically (a point with
infinitely many IK solutions, kinematics.chains.cusps.at_continuum): ``ik_continuum``
is set, the chain is non-generic and its nodes are None. A generic 3R chain is cuspidal if and only if it has a cusp
(Salunkhe, Spartalis, Capco, Chablat, Wenger 2022), which is the numeric verdict.

Where the double root is theta0, f = (1 - cos(theta - theta0)) g with g = alpha +
beta cos + gamma sin; the two other IK solutions are real iff 1 - alpha^2 / (beta^2 +
gamma^2) > 0, so a point with four IK solutions exists iff this margin is positive
somewhere along the boundary (or there is a cusp).

Nodes (crossings of the boundary images) are the margin's sign changes polished by
Newton's method on the node system (kinematics.chains.nodes). Where the margin vanishes
along a whole arc, two pieces of the boundary image coincide (a chain with parallel axes
2 and 3: the shoulder singularities of both elbow branches have one image) and the nodes
are a continuum: ``nodes`` is None (unknown, no finite count is right) and the chain is
non-generic.

Special positions of the axes are decided first, from the parameters (kinematics.chains.structure,
TOL_STRUCTURE), the same in analyse_chain and the batch (kinematics.chains.batch):

* axes 1 and 2 parallel, axes 2 and 3 one line, the point on axis 3, axes 1 and 2 meeting on axis 3:
  DegenerateDesignError with the structure's reason (eq. (IK) does not apply, or det(J) vanishes identically);
* axes 1 and 2 meeting (kinematics.chains.meeting), axes 2 and 3 parallel, or the orthogonal family with r2 = 0:
  no cusp by a theorem (ChainStructure.no_cusp_reason),
  noncuspidal, non-generic, and the counts from :func:`theorem_counts` (exact, no sampling of kappa).

``generic`` (both paths): the singular set is a union of smooth closed curves without crossings, no singular
line (q3 = const: the point meets axis 2 there, theta2 free, its image is one point), no point with infinitely
many IK solutions on it and no continuum of nodes; ``non_generic`` says which of these failed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..angles import circle_angle, wrap_angle
from ..domains import r2_zero_max_iks
from ..errors import DegenerateDesignError
from .structure import TOL_STRUCTURE, ChainStructure, require_analysable
from ..ik_roots import TOL_MARGIN, deflated, trig2
from .forward import as_mdh, chain_forward
from .aspects import count_aspects
from .boundary import shoulder_parameters
from .cusps import TOL_CONTINUUM, distinct_cusps, refine_cusps, verified_cusps
from .meeting import meeting_counts

from .nodes import ChainNode, find_nodes, nodes_form_a_continuum
from .polynomials import det_polynomial, ik_coefficients, ik_polynomial_map, joint1_coordinates
from .singular import DEFAULT_SAMPLES, SingularComponent, singular_components

__all__ = ["ChainCusp", "ChainAnalysis", "ChainKappa", "analyse_chain", "parallel_axes_counts", "r2_zero_counts",
           "theorem_counts", "TOL_MARGIN", "TOL_GRADIENT",
           "NON_GENERIC"]

#: A component whose image spans less than this times the length scale is a point.
TOL_POINT_IMAGE = 1e-9
#: |grad det(J)| below this times length scale^3: a crossing of singular components (not a cusp).
TOL_GRADIENT = 1e-6
#: The reasons of ``non_generic`` found by sampling (the structure's reasons come from chain_structure).
NON_GENERIC = {
    "line": "a singular line q3 = const (the point meets axis 2 there, theta2 free)",
    "crossing": "two singular components cross (a quadruple IK root)",
    "continuum": "two pieces of the boundary image coincide (a continuum of nodes)",
    "ik_continuum": "a point with infinitely many IK solutions lies on the singular set",
    "aspects": "the aspects are not defined to rounding (a singular component touches a line)",
}
#: The error of a chain whose sampled singular set could not be resolved (as the batch's error rows).
UNRESOLVED = "the singular set of this chain could not be resolved by sampling (near-degenerate chain)"
#: analyse_chain samples again with this factor when a seed of a cusp is unexplained or found twice.
RESAMPLE = 4


@dataclass(frozen=True)
class ChainCusp:
    """A cusp: the triple IK solution ``q`` (3,) rad with q1 = 0, and its (rho, z) in the half cross-section."""

    q: np.ndarray
    rho: float
    z: float


@dataclass(frozen=True)
class ChainAnalysis:
    """Numeric analysis of one chain.

    components : the singular components (kinematics.chains.singular)
    boundary : (rho, z) images of the components, arrays (m, 2), same order
    point_image : per component, True if its image is a single point
    cusps : every cusp found; nodes : every node found (kinematics.chains.nodes), or None where two pieces
    of the boundary image coincide (a continuum of nodes: no finite count is right) or ``ik_continuum`` (the
    boundary image meets a point with infinitely many IK solutions); max_iks : 2 or 4
    aspects : the exact number of aspects (kinematics.chains.aspects), None where it is not defined to rounding
    (a component touching a singular line) or not resolved by sampling (then generic is False)
    cuspidal : a cusp exists (numeric verdict); generic : the singular set is a smooth curve and no sign change of
    kappa was met at a point with infinitely many IK solutions
    ik_continuum : a loop of the singular set maps into, or kappa changed sign at, a point where the IK polynomial
    vanishes identically (a continuum of IK solutions, kinematics.chains.cusps.at_continuum); no cusp, node or
    margin is counted there
    non_generic : why ``generic`` is False (sentences; the structure's reasons, then NON_GENERIC values), () if
    generic. max_iks and aspects are None where the chain sits on a tangency of the structure (parallel_axes_counts)
    """

    components: list[SingularComponent]
    boundary: list[np.ndarray]
    point_image: list[bool]
    cusps: list[ChainCusp]
    nodes: list[ChainNode] | None
    aspects: int | None
    max_iks: int | None
    cuspidal: bool
    generic: bool
    ik_continuum: bool = False
    non_generic: tuple[str, ...] = ()


class ChainKappa:
    """kappa(q2, q3) = f''(theta3) / |f|_1 and the IK polynomial coefficients at the points P(0, q2, q3) of one chain.

    Calls take q2, q3 of one shape (rad) and return that shape; the chain's planning (planning.hidden_cusps,
    planning.kappa_guard) evaluates the same kappa.
    """

    def __init__(self, c):
        self.c, self.M = c, ik_polynomial_map(c)

    def coefficients(self, q2, q3):
        q = np.stack([np.zeros_like(q2), q2, q3], axis=-1)
        g1 = joint1_coordinates(self.c, chain_forward(self.c, q))
        return ik_coefficients(self.M, np.sum(g1**2, axis=-1), g1[..., 2])

    def __call__(self, q2, q3):
        coef = self.coefficients(q2, q3)
        return trig2(coef, q3 + self.c.theta_offset[2], 2) / np.sum(np.abs(coef), axis=-1)


def _margin(coef: np.ndarray, theta0: np.ndarray) -> np.ndarray:
    a1, b1, a2, b2 = coef[..., 1], coef[..., 2], coef[..., 3], coef[..., 4]
    alpha, beta, gamma = deflated(a1, b1, a2, b2, np.cos(theta0), np.sin(theta0))
    return 1.0 - alpha**2 / (beta**2 + gamma**2)


def parallel_axes_counts(s: ChainStructure) -> tuple[int | None, int | None, int | None]:
    """(max_iks, aspects, nodes) of a chain with axes 2 and 3 parallel, exact from its structure ``s``.

    With d2, d3, d4 the distances axis 1 - axis 2, axis 2 - axis 3, point - axis 3 (s.gap_12, s.gap_23,
    s.point_gap_3 times L) and W = the squared distance of the point to axis 2 (in [(d3 - d4)^2, (d3 + d4)^2],
    W = d3^2 + d4^2 + 2 d3 d4 cos theta3), eliminating theta2 from R, Z (kinematics.chains.polynomials) gives
    W^2 - 2 (A + 2 d2^2) W + A^2 + 4 d2^2 v^2 = 0 (A = R - d2^2 - w_z^2, v = (Z - cos alpha2 w_z) / sin alpha2),
    each root W inside the interval giving two theta3 (elbow up / down). Its double roots W = v^2 + d2^2 are the
    shoulder singularities (c2 w_x - s2 w_y = -d2), which exist iff d3 + d4 > d2. So, with e = (d3 + d4 - d2) / L:

    * e > TOL_STRUCTURE: max IKS 4; aspects 4 (the elbow lines theta3 = 0, pi cut the torus into two bands, the
      shoulder curves each band into two); nodes None (the shoulder curves of the two elbow branches have one
      image: a continuum of nodes);
    * e < -TOL_STRUCTURE: max IKS 2, aspects 2 (the two bands), nodes 0 (the images of the two elbow lines, the
      curves W = (d3 +- d4)^2, do not meet);
    * otherwise (a tangency, to TOL_STRUCTURE): all three None.

    Where the point can meet axis 2 (d3 = d4 to TOL_STRUCTURE, theta2 free there) nodes is None.
    """
    e = s.gap_23 + s.point_gap_3 - s.gap_12
    meets_axis_2 = abs(s.gap_23 - s.point_gap_3) <= TOL_STRUCTURE
    if e > TOL_STRUCTURE:
        return 4, 4, None
    if e < -TOL_STRUCTURE:
        return 2, 2, None if meets_axis_2 else 0
    return None, None, None


def r2_zero_counts(s: ChainStructure) -> tuple[int | None, int | None, None]:
    """(max_iks, aspects, nodes) of a chain of the orthogonal family with r2 = 0 (s.orthogonal_r2_zero), exact.

    With d2, d3, d4 = s.gap_12, s.gap_23, s.point_gap_3 (times L): det(J) = d4 sin q3 (d3 + d4 cos q3)
    (d2 + d3 cos q2) vanishes on the lines q3 = 0, pi, on q3 = +-arccos(-d3 / d4) where d4 > d3, and on
    q2 = +-arccos(-d2 / d3) where d3 > d2, so the aspects are (2 + 2 [d4 > d3]) bands times (1 + [d3 > d2]) arcs
    (None within TOL_STRUCTURE of d4 = d3 or d3 = d2); max IKS 4 above the r2 -> 0 limit of C1 (d3 for d3 < d2,
    else 0), 2 below it (kinematics.classification.r2_zero_max_iks), None on it; nodes None (singular lines).
    """
    d2, d3, d4 = s.gap_12, s.gap_23, s.point_gap_3
    iks = int(r2_zero_max_iks(d2, d3, d4, TOL_STRUCTURE))
    if abs(d4 - d3) <= TOL_STRUCTURE or abs(d3 - d2) <= TOL_STRUCTURE:
        return iks or None, None, None
    return iks or None, (4 if d4 > d3 else 2) * (2 if d3 > d2 else 1), None


def theorem_counts(s: ChainStructure) -> tuple[int | None, int | None, int | None]:
    """(max_iks, aspects, nodes) of a chain without cusps by a theorem (s.no_cusp_reason): meeting_counts
    (kinematics.chains.meeting; axes 1 and 2 meeting, also with axes 2 and 3 parallel), parallel_axes_counts or
    r2_zero_counts."""
    if s.meeting is not None:
        return meeting_counts(s.meeting)
    return parallel_axes_counts(s) if s.axes_23_parallel else r2_zero_counts(s)


def _component_images(c, components) -> tuple[list, list, list]:
    """Per component its (rho, z) image (m, 2), whether the image is one point, and whether f vanishes identically
    along it (a loop in a point with infinitely many IK solutions: a rounding-noise trace, a point image)."""
    kappa, L = ChainKappa(c), c.length_scale
    boundary, point_image, in_continuum = [], [], []
    for comp in components:
        q2, q3 = comp.q[:, 0], comp.q[:, 1]
        g1 = joint1_coordinates(c, chain_forward(c, np.stack([np.zeros_like(q2), q2, q3], axis=-1)))
        image = np.stack([np.hypot(g1[:, 0], g1[:, 1]), g1[:, 2]], axis=-1)
        boundary.append(image)
        coef = kappa.coefficients(q2, q3)
        inside = comp.kind == "loop" and bool(np.all(np.sum(np.abs(coef), axis=-1) <= TOL_CONTINUUM * L**4))
        in_continuum.append(inside)
        point_image.append(bool(np.ptp(image, axis=0).max() <= TOL_POINT_IMAGE * L) or inside)
    return boundary, point_image, in_continuum


def _theorem_analysis(c, s: ChainStructure, samples: int) -> ChainAnalysis:
    """analyse_chain of a chain without cusps by a theorem (s.no_cusp_reason): the components for plotting, the
    counts exact (theorem_counts); ik_continuum where the point can meet axis 2 (its distance to axis 2 reaches 0:
    |d3 - d4| for parallel axes 2 and 3, d4 >= d3 for the orthogonal family), or, axes 1 and 2 meeting, where it can
    reach axis 1 or axis 2 (kinematics.chains.meeting)."""
    components = singular_components(c, samples)
    boundary, point_image, _ = _component_images(c, components)
    max_iks, aspects, nodes = theorem_counts(s)
    if s.meeting is not None:
        meets_axis_2 = s.meeting.reach_axis_1 or s.meeting.reach_axis_2
    else:
        meets_axis_2 = (abs(s.gap_23 - s.point_gap_3) <= TOL_STRUCTURE if s.axes_23_parallel
                        else s.point_gap_3 >= s.gap_23 - TOL_STRUCTURE)
    return ChainAnalysis(components=components, boundary=boundary, point_image=point_image, cusps=[],
                         nodes=None if nodes is None else [], aspects=aspects, max_iks=max_iks, cuspidal=False,
                         generic=False, ik_continuum=meets_axis_2, non_generic=s.reasons)


def _cusp_seeds(c, comp, coef) -> tuple[np.ndarray, np.ndarray]:
    """Seeds (q2, q3) of cusps on one sampled component: sign changes of kappa, interpolated linearly."""
    q2, q3 = comp.q[:, 0], comp.q[:, 1]
    k = trig2(coef, q3 + c.theta_offset[2], 2)
    neg = np.signbit(k)
    idx = np.flatnonzero(neg != np.roll(neg, -1))
    nxt = (idx + 1) % len(q2)
    w = k[idx] / (k[idx] - k[nxt])
    return q2[idx] + w * circle_angle(q2[nxt] - q2[idx]), q3[idx] + w * circle_angle(q3[nxt] - q3[idx])


def _cusps_of_seeds(c, q2: np.ndarray, q3: np.ndarray) -> tuple[np.ndarray, ...]:
    """Refined cusps (kinematics.chains.cusps) from seeds (q2, q3) (k,) of one chain: q2, q3, is_cusp (verified and
    distinct, cusps.verified_cusps / distinct_cusps), crossing, continuum, and unexplained (neither a verified cusp,
    nor a crossing, nor a continuum point)."""
    p, off = shoulder_parameters(c)
    p = p.take(np.zeros(q2.size, dtype=int))
    t2, t3, converged = refine_cusps(p, q2 + off[0], q3 + off[1])
    is_cusp, crossing, continuum = verified_cusps(p, t2, t3, converged)
    distinct = distinct_cusps(np.zeros(q2.size, dtype=int), t2, t3, is_cusp)
    unexplained = ~(is_cusp | crossing | continuum)
    return t2 - off[0], t3 - off[1], distinct, crossing, continuum, unexplained


def analyse_chain(chain: object, samples: int = DEFAULT_SAMPLES) -> ChainAnalysis:
    """Cusps, max IKS and the numeric cuspidality verdict of ``chain`` (module docstring).

    Seeds refined to one cusp count once (kinematics.chains.cusps.distinct_cusps, e.g. the two sign changes of
    kappa where a loop touches a line). A seed that is neither a verified cusp nor a crossing or continuum point
    (kinematics.chains.cusps.verified_cusps) makes the chain sampled again with RESAMPLE times the samples; if that does
    not resolve it, DegenerateDesignError (the batch's UNRESOLVED error row, kinematics.chains.batch).

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    samples : int, grid points over q3 for the singular set (kinematics.chains.singular)

    Raises
    ------
    DegenerateDesignError
        Axes 1 and 2 parallel (eq. (IK) does not apply), axes 2 and 3 one line, the point on axis 3 or axes 1 and 2
        meeting on axis 3 (det(J) = 0 identically), all with kinematics.chains.structure's reason; or the sampling
        unresolved.
    """
    c = as_mdh(chain)
    s = require_analysable(c)
    if s.no_cusp_reason is not None:
        return _theorem_analysis(c, s, samples)
    a, unexplained = _analysis(c, samples)
    if unexplained:
        a, unexplained = _analysis(c, RESAMPLE * samples)
    if unexplained:
        raise DegenerateDesignError(UNRESOLVED)
    return a


def _analysis(c, samples: int) -> tuple[ChainAnalysis, bool]:
    """analyse_chain of a chain in general position from ``samples``, and whether a cusp seed was unexplained."""
    components = singular_components(c, samples)
    boundary, point_image, in_continuum = _component_images(c, components)
    P, kappa, L = det_polynomial(c), ChainKappa(c), c.length_scale
    reasons = {"ik_continuum"} if any(in_continuum) else set()
    reasons |= {"line"} if any(comp.kind == "line" for comp in components) else set()
    cusps, four, seeds = [], False, [np.zeros((2, 0))]
    for comp, is_point in zip(components, point_image):
        q2, q3 = comp.q[:, 0], comp.q[:, 1]
        if bool(np.hypot(P(q2, q3, d2=1), P(q2, q3, d3=1)).min() <= TOL_GRADIENT * L**3):
            reasons.add("crossing")
        if is_point:
            continue
        coef = kappa.coefficients(q2, q3)
        margin = _margin(coef, q3 + c.theta_offset[2])
        four |= bool(np.any(margin > TOL_MARGIN))
        if nodes_form_a_continuum(margin):
            reasons.add("continuum")
        seeds.append(np.stack(_cusp_seeds(c, comp, coef)))
    seeds = np.concatenate(seeds, axis=1)
    c2, c3, keep, crossing, at_ik_continuum, unexplained = _cusps_of_seeds(c, seeds[0], seeds[1])
    reasons |= ({"crossing"} if np.any(crossing) else set()) | ({"ik_continuum"} if np.any(at_ik_continuum) else set())
    for a, b in zip(c2[keep], c3[keep]):
        qc = np.array([0.0, a, b])
        gc = joint1_coordinates(c, chain_forward(c, qc))
        cusps.append(ChainCusp(q=wrap_angle(qc), rho=float(np.hypot(gc[0], gc[1])), z=float(gc[2])))
    nodes = None if reasons & {"continuum", "ik_continuum"} else find_nodes(c, components, point_image)
    try:
        aspects: int | None = count_aspects(c, components=components)
    except DegenerateDesignError:  # on a tangency surface, or not resolved: no count rather than a wrong one
        aspects = None
        reasons.add("aspects")
    return ChainAnalysis(components=components, boundary=boundary, point_image=point_image, cusps=cusps,
                         nodes=nodes, aspects=aspects, max_iks=4 if (four or cusps) else 2, cuspidal=bool(cusps),
                         generic=not reasons, ik_continuum="ik_continuum" in reasons,
                         non_generic=tuple(NON_GENERIC[k] for k in NON_GENERIC if k in reasons)), bool(
        np.any(unexplained))
