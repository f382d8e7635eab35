"""Numeric helpers shared by the recordings and the figures (numpy only, no rerun, no matplotlib).

Everything here is a pure function of a design and explicit arguments (no
randomness), so a recording or a figure is reproducible from its inputs.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics import Design, det_jacobian, inverse_kinematics
from kinematics.angles import wrap_angle
from kinematics.errors import InvalidInputError

__all__ = [
    "RegionGrid",
    "ik_count_grid",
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


def _ik_count_grid(design: Design, n_rho: int) -> RegionGrid:
    rho0, rho1, z0, z1 = section_extent(design)
    pixel = (rho1 - rho0) / n_rho
    n_z = max(2, int(np.ceil((z1 - z0) / pixel)))
    zc = z1 - pixel * (np.arange(n_z) + 0.5)  # row 0 = top
    rc = rho0 + pixel * (np.arange(n_rho) + 0.5)
    R, Z = np.meshgrid(rc, zc)
    pts = np.stack([R, np.zeros_like(R), Z], axis=-1)
    counts = inverse_kinematics(design, pts).count.astype(int)
    return RegionGrid(counts=counts, extent=(rho0, rho0 + n_rho * pixel, z1 - n_z * pixel, z1), pixel=pixel)


_cached_grid = lru_cache(maxsize=32)(_ik_count_grid)


def ik_count_grid(design: Design, n_rho: int = 160) -> RegionGrid:
    """IK solution counts over the half cross-section, ``n_rho`` square pixels across (cached).

    The counts are those of :func:`kinematics.inverse_kinematics` at the pixel
    centres: 0 (outside the workspace or in a hole), 2 or 4 (1 or 3 only on
    the singular curves, which pixel centres essentially never hit).
    """
    if int(n_rho) < 8:
        raise InvalidInputError(f"n_rho must be >= 8, got {n_rho}")
    return _cached_grid(design, int(n_rho))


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
