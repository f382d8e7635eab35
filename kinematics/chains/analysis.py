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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DegenerateDesignError
from ..ik_roots import trig2
from .forward import as_mdh, chain_forward
from .aspects import count_aspects
from .boundary import shoulder_parameters
from .cusps import TOL_CONTINUUM, at_continuum, at_crossing, refine_cusps
from .inverse import require_generic_shoulder
from .nodes import ChainNode, find_nodes, nodes_form_a_continuum
from .polynomials import det_polynomial, ik_coefficients, ik_polynomial_map, joint1_coordinates
from .singular import DEFAULT_SAMPLES, SingularComponent, singular_components

__all__ = ["ChainCusp", "ChainAnalysis", "ChainKappa", "analyse_chain", "TOL_MARGIN"]

#: Four IK solutions exist where the margin exceeds this.
TOL_MARGIN = 1e-9
#: A component whose image spans less than this times the length scale is a point.
TOL_POINT_IMAGE = 1e-9
#: |grad det(J)| below this times length scale^3: a crossing of singular components (not a cusp).
_TOL_GRADIENT = 1e-6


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
    """

    components: list[SingularComponent]
    boundary: list[np.ndarray]
    point_image: list[bool]
    cusps: list[ChainCusp]
    nodes: list[ChainNode] | None
    aspects: int | None
    max_iks: int
    cuspidal: bool
    generic: bool
    ik_continuum: bool = False


class ChainKappa:
    """kappa(q2, q3) = f''(theta3) / |f|_1 and the IK polynomial coefficients at the points P(0, q2, q3) of one chain.

    Calls take q2, q3 of one shape (rad) and return that shape; the chain's planning (planning.chain_cusps,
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
    c0, s0 = np.cos(theta0), np.sin(theta0)
    beta, gamma = -2 * (c0 * a2 + s0 * b2), -2 * (c0 * b2 - s0 * a2)
    alpha = (beta - a1) * c0 + (gamma - b1) * s0
    return 1.0 - alpha**2 / (beta**2 + gamma**2)


def _cusps_of_seeds(c, q2: np.ndarray, q3: np.ndarray) -> tuple[np.ndarray, ...]:
    """Refined cusps (kinematics.chains.cusps) from seeds (q2, q3) (k,) of one chain: q2, q3, converged, crossing,
    continuum (f vanishes identically there)."""
    p, off = shoulder_parameters(c)
    p = p.take(np.zeros(q2.size, dtype=int))
    t2, t3, converged = refine_cusps(p, q2 + off[0], q3 + off[1])
    return t2 - off[0], t3 - off[1], converged, at_crossing(p, t2, t3), at_continuum(p, t2, t3)


def analyse_chain(chain: object, samples: int = DEFAULT_SAMPLES) -> ChainAnalysis:
    """Cusps, max IKS and the numeric cuspidality verdict of ``chain`` (module docstring).

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    samples : int, grid points over q3 for the singular set (kinematics.chains.singular)

    Raises
    ------
    DegenerateDesignError
        Axes 1 and 2 parallel or meeting (eq. (IK) does not apply).
    """
    c = as_mdh(chain)
    require_generic_shoulder(c)
    components = singular_components(c, samples)
    P = det_polynomial(c)
    kappa = ChainKappa(c)
    L = c.length_scale
    boundary, point_image, cusps = [], [], []
    four, smooth, continuum, ik_continuum = False, True, False, False
    for comp in components:
        q2, q3 = comp.q[:, 0], comp.q[:, 1]
        q = np.stack([np.zeros_like(q2), q2, q3], axis=-1)
        g1 = joint1_coordinates(c, chain_forward(c, q))
        image = np.stack([np.hypot(g1[:, 0], g1[:, 1]), g1[:, 2]], axis=-1)
        boundary.append(image)
        coef = kappa.coefficients(q2, q3)
        # a loop in a point where f vanishes identically (its samples a rounding-noise trace of a singular curve
        # with a one-point image, e.g. a double factor of det(J)): a point image, no cusp, node or margin on it
        in_continuum = comp.kind == "loop" and bool(np.all(np.sum(np.abs(coef), axis=-1) <= TOL_CONTINUUM * L**4))
        ik_continuum |= in_continuum
        is_point = bool(np.ptp(image, axis=0).max() <= TOL_POINT_IMAGE * L) or in_continuum
        point_image.append(is_point)
        grad = np.hypot(P(q2, q3, d2=1), P(q2, q3, d3=1))
        smooth &= bool(grad.min() > _TOL_GRADIENT * L**3)
        if is_point:
            continue
        margin = _margin(coef, q3 + c.theta_offset[2])
        four |= bool(np.any(margin > TOL_MARGIN))
        continuum |= bool(nodes_form_a_continuum(margin))
        k = trig2(coef, q3 + c.theta_offset[2], 2)
        neg = np.signbit(k)
        idx = np.flatnonzero(neg != np.roll(neg, -1))
        if idx.size:
            nxt = (idx + 1) % len(q2)
            w = k[idx] / (k[idx] - k[nxt])
            d2 = np.angle(np.exp(1j * (q2[nxt] - q2[idx])))
            d3 = np.angle(np.exp(1j * (q3[nxt] - q3[idx])))
            c2, c3, _, crossing, at_ik_continuum = _cusps_of_seeds(c, q2[idx] + w * d2, q3[idx] + w * d3)
            smooth &= not bool(np.any(crossing))
            ik_continuum |= bool(np.any(at_ik_continuum))
            keep = ~crossing & ~at_ik_continuum
            for a, b in zip(c2[keep], c3[keep]):
                qc = np.array([0.0, a, b])
                gc = joint1_coordinates(c, chain_forward(c, qc))
                cusps.append(ChainCusp(q=(qc + np.pi) % (2 * np.pi) - np.pi, rho=float(np.hypot(gc[0], gc[1])),
                                       z=float(gc[2])))
    nodes = None if continuum or ik_continuum else find_nodes(c, components, point_image)
    try:
        aspects: int | None = count_aspects(c, components=components)
    except DegenerateDesignError:  # on a tangency surface, or not resolved: no count rather than a wrong one
        aspects, smooth = None, False
    return ChainAnalysis(components=components, boundary=boundary, point_image=point_image, cusps=cusps,
                         nodes=nodes, aspects=aspects, max_iks=4 if (four or cusps) else 2, cuspidal=bool(cusps),
                         generic=smooth and not continuum and not ik_continuum, ik_continuum=ik_continuum)
