"""What a recording draws of a manipulator, for the seed's ``Design`` and for any 3R chain.

A :class:`Body` is the geometry the recorder needs, independent of how the
manipulator is described: its size (``reach``, ``zmax``, for the views and the
radii), det(J), the operation point, the polyline of its links and its three
joint axes along a joint path. :func:`body_of` builds it for any manipulator:
from :mod:`kinematics.chains` for an MDH, DH or POE chain; for the seed's
``Design`` (exactly a chain, :func:`kinematics.chains.chain_from_design`) from
its closed forms, the fast path (exactly what the design scenarios always drew).

The half cross-section of a chain is drawn in its joint-1 coordinates
(:func:`kinematics.chains.polynomials.joint1_coordinates`: rho the distance
to axis 1, z the height along it), which are the world coordinates for the
seed's family and for an MDH chain with joint 1 on the base z axis.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinematics import Design, det_jacobian, dh_transforms, forward_kinematics, joint_positions
from kinematics.chains import chain_frames, chain_jacobian
from kinematics.chains.forward import as_mdh
from kinematics.chains.polynomials import joint1_coordinates

__all__ = ["Body", "EXTENT_GRID", "EXTENT_MARGIN", "body_of", "section_coordinates"]

#: Grid per angle of the (q2, q3) sample that bounds a chain's half cross-section.
EXTENT_GRID = 128
#: Added to the sampled extent of a chain's half cross-section, times its length scale.
EXTENT_MARGIN = 0.01


@dataclass(frozen=True)
class Body:
    """The drawable geometry of a manipulator (all arrays over a leading batch of configurations).

    reach : bound of the distance of P to axis 1 (length unit); zmax : bound of |z| of P in the half-section
    det : q (k, 3) rad -> det(J) (k,)
    forward : q (k, 3) -> P (k, 3), world frame
    links : q (k, 3) -> (k, n, 3), the polyline base -> ... -> P of the links
    axes : q (k, 3) -> (origins (k, 3, 3), unit directions (k, 3, 3)) of joint axes 1, 2, 3
    section : points (..., 3) world -> (..., 2) (rho, z) of the half cross-section
    """

    reach: float
    zmax: float
    det: Callable[[np.ndarray], np.ndarray]
    forward: Callable[[np.ndarray], np.ndarray]
    links: Callable[[np.ndarray], np.ndarray]
    axes: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    section: Callable[[np.ndarray], np.ndarray]


def _rho_z(g: np.ndarray) -> np.ndarray:
    return np.stack([np.hypot(g[..., 0], g[..., 1]), g[..., 2]], axis=-1)


def _design_body(design: Design) -> Body:
    """The body of the seed's orthogonal manipulator (closed forms of :mod:`kinematics`: the fast path)."""

    def axes(q):
        T = dh_transforms(design, q)
        chain = joint_positions(design, q)
        origins = np.stack([chain[..., 0, :], chain[..., 2, :], chain[..., 3, :]], axis=-2)
        return origins, T[..., :3, :3, 2]

    return Body(reach=design.reach, zmax=design.d3 + design.d4,
                det=lambda q: np.asarray(det_jacobian(design, q), dtype=float),
                forward=lambda q: forward_kinematics(design, q), links=lambda q: joint_positions(design, q),
                axes=axes, section=_rho_z)


def section_coordinates(chain: object, points: object) -> np.ndarray:
    """(rho, z) (..., 2) of world points (..., 3) in the half cross-section of ``chain`` (module docstring)."""
    return _rho_z(joint1_coordinates(as_mdh(chain), np.asarray(points, dtype=float)))


def _chain_body(chain: object) -> Body:
    """The body of any 3R chain (MDH, DH or POE), from :func:`kinematics.chains.chain_frames`.

    The links are base origin -> o1 -> foot of the common normal on axis 2 (o2 - r2 z2) -> o2 ->
    foot on axis 3 -> o3 -> P, o_j the origin of frame j (modified DH). ``reach`` and ``zmax`` are
    the largest rho and |z| of P over a :data:`EXTENT_GRID` x :data:`EXTENT_GRID` grid of (q2, q3)
    (P does not depend on q1 in the half-section) plus :data:`EXTENT_MARGIN` of the length scale L:
    the grid misses the true maxima by at most L h^2 / 4 (h the grid step, second derivatives of P
    are bounded by L), 0.06 % of L.
    """
    c = as_mdh(chain)
    L = c.length_scale
    t = -np.pi + 2 * np.pi * np.arange(EXTENT_GRID) / EXTENT_GRID
    q2, q3 = np.meshgrid(t, t, indexing="ij")
    sample = section_coordinates(c, chain_frames(c, np.stack([np.zeros_like(q2), q2, q3], axis=-1))[1])
    reach = float(sample[..., 0].max()) + EXTENT_MARGIN * L
    zmax = float(np.abs(sample[..., 1]).max()) + EXTENT_MARGIN * L

    def links(q):
        frames, p = chain_frames(c, q)
        o, z = frames[..., :3, 3], frames[..., :3, 2]
        base = np.broadcast_to(c.base[:3, 3], p.shape)
        feet = [o[..., j, :] - c.r[j] * z[..., j, :] for j in (1, 2)]
        return np.stack([base, o[..., 0, :], feet[0], o[..., 1, :], feet[1], o[..., 2, :], p], axis=-2)

    def axes(q):
        frames, _ = chain_frames(c, q)
        return frames[..., :3, 3], frames[..., :3, 2]

    return Body(reach=reach, zmax=zmax, det=lambda q: np.linalg.det(chain_jacobian(c, q)),
                forward=lambda q: chain_frames(c, q)[1], links=links, axes=axes,
                section=lambda p: section_coordinates(c, p))


def body_of(manipulator: object) -> Body:
    """The drawable geometry of ``manipulator``: a Design (its closed forms) or an MDHChain | DHChain | POEChain."""
    return _design_body(manipulator) if isinstance(manipulator, Design) else _chain_body(manipulator)
