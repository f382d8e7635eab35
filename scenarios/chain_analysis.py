"""Numeric helpers of the chain scenarios (numpy only, no rerun): the half cross-section of any 3R chain.

The half cross-section is drawn in joint-1 coordinates (:mod:`scenarios.bodies`):
a point (rho, z) of it stands for the circle of world points at distance rho from
axis 1 and height z along it; :func:`section_to_world` gives the one at azimuth
phi. Every function is a pure function of the chain and explicit arguments.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.chains import ChainAnalysis, chain_forward, chain_inverse
from kinematics.chains.forward import as_mdh
from kinematics.chains.transforms import mdh_transform
from kinematics.errors import InvalidInputError

from .analysis import RegionGrid, split_wrapped
from .bodies import Body, section_coordinates

__all__ = ["ChainCurve", "chain_curves", "chain_ik_count_grid", "chain_solutions", "section_to_world"]


def section_to_world(chain: object, rho: object, z: object, phi: object = 0.0) -> np.ndarray:
    """World points (..., 3) at distance ``rho`` from axis 1, height ``z`` along it, azimuth ``phi`` (rad).

    The inverse of :func:`scenarios.bodies.section_coordinates` for the point at azimuth phi
    (the joint-1 frame at q1 = -theta_offset1, shifted by r1 along axis 1).
    """
    c = as_mdh(chain)
    rho, z, phi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (rho, z, phi)))
    g = np.stack([rho * np.cos(phi), rho * np.sin(phi), z + c.r[0]], axis=-1)
    B0 = c.base @ mdh_transform(c.alpha[0], c.d[0], 0.0, 0.0)
    return g @ B0[:3, :3].T + B0[:3, 3]


def chain_ik_count_grid(chain: object, body: Body, n_rho: int = 160) -> RegionGrid:
    """IK solution counts (:func:`kinematics.chains.chain_inverse`) at the pixel centres of the half-section.

    ``n_rho`` square pixels across [0, body.reach]; rows cover [-body.zmax, body.zmax], row 0 the
    highest z (the layout of :class:`scenarios.analysis.RegionGrid`). Counts are 0 (outside the
    workspace or in a hole), 2 or 4 (1 or 3 only on the singular set, which pixel centres
    essentially never hit); a point with a continuum of solutions (on axis 1) counts 0.
    """
    if int(n_rho) < 8:
        raise InvalidInputError(f"n_rho must be >= 8, got {n_rho}")
    n_rho = int(n_rho)
    rho0, z1 = 0.0, body.zmax
    pixel = body.reach / n_rho
    n_z = max(2, int(np.ceil(2 * body.zmax / pixel)))
    zc = z1 - pixel * (np.arange(n_z) + 0.5)
    rc = rho0 + pixel * (np.arange(n_rho) + 0.5)
    R, Z = np.meshgrid(rc, zc)
    ik = chain_inverse(chain, section_to_world(chain, R, Z))
    counts = np.where(ik.continuum, 0, ik.count).astype(int)
    return RegionGrid(counts=counts, extent=(rho0, rho0 + n_rho * pixel, z1 - n_z * pixel, z1), pixel=pixel)


def chain_solutions(chain: object, point: object) -> np.ndarray:
    """The distinct IK solutions (m, 3) rad of one point, in the order of :func:`chain_inverse` (by q3)."""
    q = chain_inverse(chain, np.asarray(point, dtype=float)).q
    return q[~np.isnan(q[:, 0])]


@dataclass(frozen=True)
class ChainCurve:
    """One singular component: ``torus`` the strips (pieces (k, 2) of (q2, q3) in [-pi, pi)^2, split at the
    seams), ``image`` (m, 2) its (rho, z) in the half-section, ``kind`` 'loop' or 'line', ``point_image``
    True if the image is a single point."""

    kind: str
    torus: list[np.ndarray]
    image: np.ndarray
    point_image: bool


def chain_curves(chain: object, analysis: ChainAnalysis) -> list[ChainCurve]:
    """The singular components of ``analysis`` (:func:`kinematics.chains.analyse_chain`) ready to draw.

    The images are recomputed from the forward kinematics of the samples, q1 = 0, in the section
    coordinates of :mod:`scenarios.bodies` (for an MDH chain with the identity base they equal
    the analysis' ``boundary``).
    """
    out = []
    for comp, point in zip(analysis.components, analysis.point_image):
        q = np.asarray(comp.q, dtype=float)
        closed = np.concatenate([q, q[:1]])
        image = section_coordinates(chain, chain_forward(chain, np.stack(
            [np.zeros(len(closed)), closed[:, 0], closed[:, 1]], axis=-1)))
        out.append(ChainCurve(kind=comp.kind, torus=split_wrapped(wrap_angle(closed)), image=image,
                              point_image=bool(point)))
    return out
