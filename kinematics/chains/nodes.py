"""Nodes of any 3R chain: crossings of the boundary images in the half cross-section (rho >= 0, z).

A node is a point (rho, z) that is the image of two distinct singular configurations
(q2a, q3a) and (q2b, q3b): the IK polynomial f has two distinct double roots there. Along
a singular component f = (1 - cos(theta3 - theta3a)) g, g = alpha + beta cos + gamma sin
(kinematics.chains.analysis); the margin beta^2 + gamma^2 - alpha^2 vanishes exactly where
g has a double root theta3b, i.e. where the point is also the image of a second singular
configuration. A transversal crossing makes the margin change sign; a tangency (a zero
without sign change) and a cusp (g(theta3a) = 0, the margin stays positive) are not nodes.

Each sign change of the margin on the sampled components is a seed: configuration a is
interpolated between the two samples, configuration b has theta3b = atan2(gamma, beta) (+ pi
when alpha > 0) and theta2b from the closed form of the IK (kinematics.chains.inverse).
The pair is polished by Newton's method on the 4 x 4 system

    det(J)(a) = 0, det(J)(b) = 0, R(a) = R(b), Z(a) = Z(b)

(R = rho^2 + Z^2; exact derivatives, kinematics.chains.boundary), which is the 2 x 2
system (rho, z)(a) = (rho, z)(b) with both configurations kept on the singular set. Each
node is seeded twice (once from each configuration): nodes are deduplicated by their
configuration pair, so a node on a symmetry axis z = 0 of a mirror-symmetric chain (its two
configurations mirror each other) is one node.

Line nodes: the image of a singular line (q3 = const, P on axis 2, a continuum of IK
solutions) is one point; every crossing of another component with the line is a
configuration of the boundary on that point, so k crossings make the image curves pass k
times through it: k (k - 1) / 2 nodes (the "line nodes" of the orthogonal family, on z = 0,
one per line crossing S1 or S2 at +-theta2). The crossings are in closed form
(kinematics.chains.aspects.line_crossings); a component touching the line adds none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..angles import wrap_angle
from .boundary import det_coefficients, det_value, margin_numerator, rz, shoulder_parameters
from .description import MDHChain
from .forward import chain_forward
from .inverse import _configurations
from .polynomials import det_polynomial, ik_coefficients, ik_polynomial_map, joint1_coordinates
from .aspects import line_crossings
from .singular import SingularComponent

__all__ = ["ChainNode", "find_nodes", "nodes_form_a_continuum", "TOL_NODE", "TOL_CONTINUUM", "CONTINUUM_RUN"]

#: A polished node pair is kept when |(R, Z)(a) - (R, Z)(b)| and |det(J)| are below this (relative).
TOL_NODE = 1e-9
#: Two node pairs are the same node when their configurations agree to this (rad).
TOL_SAME_NODE = 1e-6
_NEWTON_STEPS = 20
#: The margin ratio 1 - alpha^2 / (beta^2 + gamma^2) is zero (to rounding) below this ...
TOL_CONTINUUM = 1e-9
#: ... on this many consecutive samples of a component: its image is also the image of other
#: singular configurations all along an arc (two boundary images coincide), a continuum of nodes.
CONTINUUM_RUN = 3


@dataclass(frozen=True)
class ChainNode:
    """A node: singular configurations ``qa``, ``qb`` (3,) rad (q1 = 0) with one image (rho, z)."""

    qa: np.ndarray
    qb: np.ndarray
    rho: float
    z: float


def nodes_form_a_continuum(margin: np.ndarray, valid: np.ndarray | None = None) -> np.ndarray:
    """True where the margin ratio vanishes on CONTINUUM_RUN consecutive samples (a continuum of nodes).

    margin : (..., m) margin ratios along closed sampled curves (last axis cyclic);
    valid : the samples that are on the singular set (default all). Returns (...,) bool.

    At a node the margin changes sign transversally (module docstring), so it is this small
    at one sample at the most; a run of zeros means that two pieces of the boundary image
    coincide (e.g. the shoulder singularities of the two elbow branches of a chain with
    parallel axes 2 and 3 have one image), where nodes are not isolated points and no
    finite count is right.
    """
    small = np.abs(margin) <= TOL_CONTINUUM
    if valid is not None:
        small &= valid
    run = small.copy()
    for k in range(1, CONTINUUM_RUN):
        run &= np.roll(small, -k, axis=-1)
    return np.any(run, axis=-1)


def _seeds(c: MDHChain, components: list[SingularComponent], point_image: list[bool]) -> np.ndarray:
    """(k, 2) configurations (q2, q3) where the margin changes sign along a component (interpolated)."""
    M = ik_polynomial_map(c)
    out = []
    for comp, is_point in zip(components, point_image):
        if is_point:
            continue
        q2, q3 = comp.q[:, 0], comp.q[:, 1]
        g1 = joint1_coordinates(c, chain_forward(c, np.stack([np.zeros_like(q2), q2, q3], axis=-1)))
        coef = ik_coefficients(M, np.sum(g1**2, axis=-1), g1[:, 2])
        m = margin_numerator(coef, q3 + c.theta_offset[2])
        neg = np.signbit(m)
        idx = np.flatnonzero(neg != np.roll(neg, -1))
        nxt = (idx + 1) % len(q2)
        w = m[idx] / (m[idx] - m[nxt])
        out.append(np.stack([q2[idx] + w * wrap_angle(q2[nxt] - q2[idx]),
                             q3[idx] + w * wrap_angle(q3[nxt] - q3[idx])], axis=-1))
    return np.concatenate(out) if out else np.zeros((0, 2))


def _partners(c: MDHChain, qa: np.ndarray) -> np.ndarray:
    """(k, 2) configurations b: the double root of g at the image of each a, theta2b from the IK."""
    M = ik_polynomial_map(c)
    q = np.stack([np.zeros(len(qa)), qa[:, 0], qa[:, 1]], axis=-1)
    g1 = joint1_coordinates(c, chain_forward(c, q))
    coef = ik_coefficients(M, np.sum(g1**2, axis=-1), g1[:, 2])
    t0 = qa[:, 1] + c.theta_offset[2]
    a1, b1, a2, b2 = coef[:, 1], coef[:, 2], coef[:, 3], coef[:, 4]
    c0, s0 = np.cos(t0), np.sin(t0)
    beta, gamma = -2 * (c0 * a2 + s0 * b2), -2 * (c0 * b2 - s0 * a2)
    alpha = (beta - a1) * c0 + (gamma - b1) * s0
    t3b = np.arctan2(gamma, beta) + np.where(alpha > 0, np.pi, 0.0)
    qb = _configurations(c, g1, t3b[:, None])[:, 0, :]
    return qb[:, 1:]


def _polish(c: MDHChain, qa: np.ndarray, qb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on the 4 x 4 node system (module docstring); returns qa, qb, relative residual."""
    p, off = shoulder_parameters(c)
    p = p.take(np.zeros(len(qa), dtype=int))
    D = det_coefficients(p)
    L = c.length_scale
    x = np.concatenate([qa, qb], axis=1) + np.concatenate([off, off])

    def system(x):
        R_a, Z_a, (Ra2, Ra3, Za2, Za3) = rz(p, x[:, 0], x[:, 1], grad=True)
        R_b, Z_b, (Rb2, Rb3, Zb2, Zb3) = rz(p, x[:, 2], x[:, 3], grad=True)
        F = np.stack([det_value(D, x[:, 0], x[:, 1]) / L**3, det_value(D, x[:, 2], x[:, 3]) / L**3,
                      (R_a - R_b) / L**2, (Z_a - Z_b) / L], axis=-1)
        J = np.zeros((len(x), 4, 4))
        J[:, 0, 0], J[:, 0, 1] = det_value(D, x[:, 0], x[:, 1], d2=1) / L**3, det_value(D, x[:, 0], x[:, 1], d3=1) / L**3
        J[:, 1, 2], J[:, 1, 3] = det_value(D, x[:, 2], x[:, 3], d2=1) / L**3, det_value(D, x[:, 2], x[:, 3], d3=1) / L**3
        J[:, 2] = np.stack([Ra2, Ra3, -Rb2, -Rb3], axis=-1) / L**2
        J[:, 3] = np.stack([Za2, Za3, -Zb2, -Zb3], axis=-1) / L
        return F, J

    for _ in range(_NEWTON_STEPS):
        F, J = system(x)
        step = np.linalg.lstsq(J[0], F[0], rcond=None)[0][None] if len(x) == 1 else np.stack(
            [np.linalg.lstsq(j, f, rcond=None)[0] for j, f in zip(J, F)])
        x = x - np.clip(step, -0.1, 0.1)
    F, _ = system(x)
    x = x - np.concatenate([off, off])
    return wrap_angle(x[:, :2]), wrap_angle(x[:, 2:]), np.abs(F).max(axis=-1)


def _line_nodes(c: MDHChain, components: list[SingularComponent], point_image: list[bool]) -> list[ChainNode]:
    """The nodes at the image points of the singular lines (module docstring)."""
    P = None
    nodes: list[ChainNode] = []
    for line, is_point in zip(components, point_image):
        if not (is_point and line.kind == "line"):
            continue
        t = float(line.q[0, 1])
        if P is None:
            P = det_polynomial(c)
        q2, _ = line_crossings(P, t)  # closed form (det(J) vanishes identically on the line)
        if len(q2) < 2:
            continue
        q = [np.array([0.0, a, t]) for a in q2[:, 0]]
        g = joint1_coordinates(c, chain_forward(c, q[0]))
        for i in range(len(q)):
            for j in range(i + 1, len(q)):
                nodes.append(ChainNode(qa=q[i], qb=q[j], rho=float(np.hypot(g[0], g[1])), z=float(g[2])))
    return nodes


def find_nodes(c: MDHChain, components: list[SingularComponent], point_image: list[bool]) -> list[ChainNode]:
    """Every node of the chain ``c`` (MDH) from its sampled singular components (module docstring)."""
    line_nodes = _line_nodes(c, components, point_image)
    seeds = _seeds(c, components, point_image)
    if len(seeds) == 0:
        return line_nodes
    qa, qb, res = _polish(c, seeds, _partners(c, seeds))
    distinct = np.abs(wrap_angle(qa - qb)).max(axis=-1) > TOL_SAME_NODE
    keep = (res <= TOL_NODE) & distinct
    nodes: list[ChainNode] = []
    for a, b in zip(qa[keep], qb[keep]):
        if any(min(np.abs(wrap_angle(a - n.qa[1:])).max() + np.abs(wrap_angle(b - n.qb[1:])).max(),
                   np.abs(wrap_angle(a - n.qb[1:])).max() + np.abs(wrap_angle(b - n.qa[1:])).max())
               <= TOL_SAME_NODE for n in nodes):
            continue
        q_a, q_b = np.array([0.0, *a]), np.array([0.0, *b])
        g = joint1_coordinates(c, chain_forward(c, q_a))
        nodes.append(ChainNode(qa=q_a, qb=q_b, rho=float(np.hypot(g[0], g[1])), z=float(g[2])))
    return nodes + line_nodes
