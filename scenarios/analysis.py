"""Numeric helpers shared by the recordings and the figures (numpy only, no rerun, no matplotlib).

Everything here is a pure function of a manipulator (the seed's ``Design`` or
any 3R chain of :mod:`kinematics.chains`) and explicit arguments (no
randomness), so a recording or a figure is reproducible from its inputs.

The half cross-section is drawn in joint-1 coordinates (:mod:`scenarios.bodies`):
a point (rho, z) of it stands for the circle of world points at distance rho from
axis 1 and height z along it; :func:`section_to_world` gives the one at azimuth
phi. For a Design these are the world coordinates, and its closed forms are the
fast path (:func:`ik_count_grid`, :func:`ik_solutions`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics import Design, det_jacobian, inverse_kinematics
from kinematics.angles import wrap_angle
from kinematics.chains import ChainAnalysis, chain_forward, chain_inverse
from kinematics.chains.forward import as_mdh
from kinematics.chains.transforms import mdh_transform
from kinematics.errors import InvalidInputError

from .bodies import body_of, section_coordinates

__all__ = [
    "RegionGrid",
    "SingularComponent",
    "ik_count_grid",
    "ik_solutions",
    "section_to_world",
    "singular_components_drawn",
    "split_wrapped",
    "path_length",
    "straight_joint_path",
    "det_along",
    "sign_changes",
    "section_extent",
    "pick_section_point",
]

TWO_PI = 2.0 * np.pi


def section_extent(design: Design) -> tuple[float, float, float, float]:
    """(rho_min, rho_max, z_min, z_max) bounding the half cross-section of the workspace.

    rho <= |OP| <= reach and |z| = |s2 (d3 + c3 d4)| <= d3 + d4.
    """
    zmax = design.d3 + design.d4
    return 0.0, design.reach, -zmax, zmax


@dataclass(frozen=True)
class RegionGrid:
    """Number of IK solutions of the points (rho, 0, z) at the centres of a pixel grid.

    Attributes
    ----------
    counts : ndarray (n_z, n_rho) int
        Row 0 is the highest z (image convention), column 0 the smallest rho.
    extent : (rho_min, rho_max, z_min, z_max), the outer edges of the pixels.
    pixel : float, side of a (square) pixel in the design's unit.
    """

    counts: np.ndarray
    extent: tuple[float, float, float, float]
    pixel: float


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


def _ik_counts(manipulator: object, rho: np.ndarray, z: np.ndarray) -> np.ndarray:
    """IK solution counts (int) of the section points (rho, z) at azimuth 0; a point with a continuum of solutions
    (on axis 1 of a chain) counts 0. A Design: its closed-form IK at (rho, 0, z), the fast path."""
    if isinstance(manipulator, Design):
        return inverse_kinematics(manipulator, np.stack([rho, np.zeros_like(rho), z], axis=-1)).count.astype(int)
    ik = chain_inverse(manipulator, section_to_world(manipulator, rho, z))
    return np.where(ik.continuum, 0, ik.count).astype(int)


def _ik_count_grid(manipulator: object, n_rho: int) -> RegionGrid:
    body = body_of(manipulator)
    zmax = body.zmax
    pixel = body.reach / n_rho
    n_z = max(2, int(np.ceil(2 * zmax / pixel)))
    zc = zmax - pixel * (np.arange(n_z) + 0.5)  # row 0 = top
    rc = pixel * (np.arange(n_rho) + 0.5)
    R, Z = np.meshgrid(rc, zc)
    return RegionGrid(counts=_ik_counts(manipulator, R, Z), extent=(0.0, n_rho * pixel, zmax - n_z * pixel, zmax),
                      pixel=pixel)


_cached_grid = lru_cache(maxsize=32)(_ik_count_grid)


def ik_count_grid(manipulator: object, n_rho: int = 160) -> RegionGrid:
    """IK solution counts over the half cross-section, ``n_rho`` square pixels across (cached for a Design).

    The pixels cover [0, reach] x [-zmax, zmax] of :func:`scenarios.bodies.body_of` (row 0 the
    highest z). The counts are those of the manipulator's IK (:func:`kinematics.inverse_kinematics`,
    :func:`kinematics.chains.chain_inverse`) at the pixel centres: 0 (outside the workspace or in a
    hole), 2 or 4 (1 or 3 only on the singular set, which pixel centres essentially never hit).
    """
    if int(n_rho) < 8:
        raise InvalidInputError(f"n_rho must be >= 8, got {n_rho}")
    grid = _cached_grid if isinstance(manipulator, Design) else _ik_count_grid
    return grid(manipulator, int(n_rho))


def ik_solutions(manipulator: object, point: object) -> np.ndarray:
    """The distinct IK solutions (m, 3) rad of one point (3,), in the order of the manipulator's IK."""
    if isinstance(manipulator, Design):
        q = inverse_kinematics(manipulator, point).q
    else:
        q = chain_inverse(manipulator, np.asarray(point, dtype=float)).q
    return q[~np.isnan(q[:, 0])]


@dataclass(frozen=True)
class SingularComponent:
    """One singular component of a chain: ``torus`` the strips (pieces (k, 2) of (q2, q3) in [-pi, pi)^2, split
    at the seams), ``image`` (m, 2) its (rho, z) in the half-section, ``kind`` 'loop' or 'line', ``point_image``
    True if the image is a single point."""

    kind: str
    torus: list[np.ndarray]
    image: np.ndarray
    point_image: bool


def singular_components_drawn(chain: object, analysis: ChainAnalysis) -> list[SingularComponent]:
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
        out.append(SingularComponent(kind=comp.kind, torus=split_wrapped(wrap_angle(closed)), image=image,
                                     point_image=bool(point)))
    return out


def split_wrapped(points: object, jump: float = np.pi) -> list[np.ndarray]:
    """Split a polyline of angles (k, 2) wherever a coordinate jumps by more than ``jump``.

    Used to draw curves and paths on the square [-pi, pi)^2 of the torus
    without spurious lines across the square.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[0] == 0:
        return []
    cut = np.flatnonzero(np.any(np.abs(np.diff(p, axis=0)) > jump, axis=1)) + 1
    return [seg for seg in np.split(p, cut) if seg.shape[0] >= 2]


def path_length(path: object) -> float:
    """Euclidean length in joint space (rad) of a waypoint path (k, 3) in continuous angles."""
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[0] < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def straight_joint_path(q_start: object, q_goal: object, max_step: float = 0.05) -> np.ndarray:
    """The shortest straight segment on the torus from q_start to q_goal, sampled every <= max_step rad.

    Returns continuous (unwrapped) angles, shape (k, 3), starting at q_start.
    """
    a = np.asarray(q_start, dtype=float)
    b = a + wrap_angle(np.asarray(q_goal, dtype=float) - a)
    k = max(2, int(np.ceil(np.max(np.abs(b - a)) / max_step)) + 1)
    s = np.linspace(0.0, 1.0, k)[:, None]
    return a + s * (b - a)


def det_along(design: Design, path: object) -> np.ndarray:
    """det(J) at each waypoint of a path (k, 3)."""
    return np.asarray(det_jacobian(design, np.asarray(path, dtype=float)), dtype=float)


def sign_changes(values: object) -> int:
    """Number of strict sign changes in a sequence (zeros are skipped)."""
    v = np.asarray(values, dtype=float)
    s = np.sign(v[v != 0.0])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def pick_section_point(grid: RegionGrid, seed: int) -> tuple[float, float, float]:
    """(rho, z, phi): a seeded pixel centre of the largest IK count whose eight neighbours share it, and a
    seeded azimuth phi in [-pi, pi) (any pixel of that count if none is inner)."""
    c = grid.counts
    top = int(c.max())
    inner = np.zeros_like(c, dtype=bool)
    inner[1:-1, 1:-1] = True
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            inner &= np.roll(c, (di, dj), axis=(0, 1)) == top
    rows, cols = np.nonzero(inner)
    if rows.size == 0:
        rows, cols = np.nonzero(c == top)
    rng = np.random.default_rng(seed)
    k = int(rng.integers(rows.size))
    rho0, _, _, z1 = grid.extent
    return (rho0 + grid.pixel * (cols[k] + 0.5), z1 - grid.pixel * (rows[k] + 0.5),
            float(rng.uniform(-np.pi, np.pi)))
