"""Exact conversions between the chain conventions, and the seed's orthogonal Design as a chain.

Every DH form converts to POE by reading the joint axes (z axes of the frames at the
zero configuration) and the offsets between consecutive axis points. POE converts
to a DH form by building the frames from the common normals of consecutive axes.
The DH forms of one chain are not unique; the conversion from POE returns the
*canonical* form:

* the common normal x_j points from axis j to axis j+1, so d_{j+1} >= 0 (MDH) or
  a_j >= 0 (DH); for intersecting axes x_j = z_j x z_{j+1} / |z_j x z_{j+1}|
  (so the twist lies in (0, pi));
* for parallel axes the common normal passes through the previous frame's
  origin on axis j (MDH: r_j = 0, DH: d_j = 0);
* MDH: r3 = 0 and theta_offset3 = 0 (the last frame is fixed by axis 3 and x2);
  DH: a3 = alpha3 = d3 = 0 and theta_offset3 = 0 (frame 3 turns with joint 3 about z2);
  the point's coordinates absorb the difference;
* the base is the identity when axis 1 can be placed by the DH form (MDH: axis 1
  perpendicular to the base x axis and meeting it; DH: axis 1 is the base z axis),
  otherwise the frame with z = axis 1, origin the foot of the perpendicular from
  the world origin, and x the world x (or y) made orthogonal to z.

The joint angles q are the same in every form: q = 0 is the same configuration.
"""

from __future__ import annotations

import math

import numpy as np

from ..design import Design, require_design
from ..errors import DegenerateDesignError, InvalidInputError
from .description import DHChain, MDHChain, POEChain
from ..transforms import dh_transform, mdh_transform

__all__ = ["to_poe", "to_mdh", "to_dh", "chain_from_design", "TOL_GEOMETRY"]

#: Relative tolerance (of the chain's length scale, or absolute for unit vectors) below
#: which two axes are parallel or meet, or a point lies on an axis.
TOL_GEOMETRY = 1e-12


def _mdh_frames(chain: MDHChain) -> np.ndarray:
    """Frames 1, 2, 3 at the zero configuration, shape (3, 4, 4)."""
    T = chain.base
    frames = []
    for j in range(3):
        T = T @ mdh_transform(chain.alpha[j], chain.d[j], chain.theta_offset[j], chain.r[j])
        frames.append(T)
    return np.stack(frames)


def _poe_from_frames(axis_frames: np.ndarray, tool: np.ndarray) -> POEChain:
    """POE from the frames whose z axes are the joint axes (origins on the axes) and the tool point."""
    origins = axis_frames[:, :3, 3]
    P = np.stack([origins[0], origins[1] - origins[0], origins[2] - origins[1], tool - origins[2]])
    return POEChain(H=axis_frames[:, :3, 2], P=P)


def to_poe(chain: MDHChain | DHChain | POEChain) -> POEChain:
    """The chain in product-of-exponentials form (exact: the same FK at every q)."""
    if isinstance(chain, POEChain):
        return chain
    if isinstance(chain, MDHChain):
        F = _mdh_frames(chain)
        return _poe_from_frames(F, (F[2] @ np.append(chain.point, 1.0))[:3])
    if isinstance(chain, DHChain):
        T = chain.base
        axis_frames = []
        for j in range(3):
            axis_frames.append(T)  # joint j+1 turns about z_j of frame j
            T = T @ dh_transform(chain.a[j], chain.alpha[j], chain.d[j], chain.theta_offset[j])
        return _poe_from_frames(np.stack(axis_frames), (T @ np.append(chain.point, 1.0))[:3])
    raise InvalidInputError(f"chain must be an MDHChain, DHChain or POEChain, got {type(chain).__name__}")


def _lines(poe: POEChain) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Axis directions (3, 3), points on the axes (3, 3), the tool point (3,) and the length scale."""
    points = np.cumsum(poe.P[:3], axis=0)
    tool = poe.P.sum(axis=0)
    scale = float(np.linalg.norm(poe.P, axis=1).sum()) or 1.0
    return poe.H, points, tool, scale


def _common_normal(h0, p0, h1, p1, previous, scale):
    """Feet on both lines and the unit direction x of the common normal from line 0 to line 1.

    Parallel lines: the normal through ``previous`` (a point on line 0). Meeting lines:
    x = h0 x h1 normalised. Coincident lines: x any unit vector normal to h0.
    """
    cross = np.cross(h0, h1)
    sin = np.linalg.norm(cross)
    if sin <= TOL_GEOMETRY:
        foot0 = previous
        foot1 = p1 + np.dot(foot0 - p1, h1) * h1
    else:
        # closest points of p0 + s h0 and p1 + t h1
        w = p0 - p1
        b = np.dot(h0, h1)
        s = (b * np.dot(h1, w) - np.dot(h0, w)) / (1.0 - b * b)
        t = (np.dot(h1, w) - b * np.dot(h0, w)) / (1.0 - b * b)
        foot0, foot1 = p0 + s * h0, p1 + t * h1
    gap = foot1 - foot0
    dist = np.linalg.norm(gap)
    if dist > TOL_GEOMETRY * scale:
        x = gap / dist
    elif sin > TOL_GEOMETRY:
        x = cross / sin
    else:
        x = _orthogonal_unit(h0)
    return foot0, foot1, x


def _orthogonal_unit(z: np.ndarray) -> np.ndarray:
    """World x (or y if x is nearly along z) made orthogonal to z, normalised."""
    for e in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        v = e - np.dot(e, z) * z
        n = np.linalg.norm(v)
        if n > 0.5:
            return v / n
    raise DegenerateDesignError("no unit vector orthogonal to the axis")  # unreachable for a unit z


def _frame(x: np.ndarray, z: np.ndarray, origin: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def _angle(u: np.ndarray, v: np.ndarray, about: np.ndarray) -> float:
    """Angle from u to v about the unit vector ``about`` (u, v orthogonal to it), in (-pi, pi]."""
    a = math.atan2(float(np.dot(np.cross(u, v), about)), float(np.dot(u, v)))
    return math.pi if a == -math.pi else a


def _in_frame(F: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The world point x (3,) in the coordinates of the rigid frame F (4, 4)."""
    return F[:3, :3].T @ (x - F[:3, 3])


def _base_frame(h1: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """Frame with z = axis 1 and origin its foot of the perpendicular from the world origin."""
    return _frame(_orthogonal_unit(h1), h1, p1 - np.dot(p1, h1) * h1)


def to_mdh(chain: MDHChain | DHChain | POEChain) -> MDHChain:
    """The canonical modified-DH form of the chain (module docstring); exact FK at every q."""
    H, pts, tool, scale = _lines(to_poe(chain))
    h1, p1 = H[0], pts[0]
    # identity base if axis 1 is perpendicular to the world x axis and meets it
    t_candidates = [-p1[k] / h1[k] for k in (1, 2) if abs(h1[k]) > 0.5]
    meets = abs(h1[0]) <= TOL_GEOMETRY and abs(p1[1] * h1[2] - p1[2] * h1[1]) <= TOL_GEOMETRY * scale
    if meets:
        base = np.eye(4)
        previous = p1 + t_candidates[0] * h1  # where the world x axis meets axis 1
    else:
        base = _base_frame(h1, p1)
        previous = base[:3, 3]
    frames = [base]
    for j in range(2):
        foot0, foot1, x = _common_normal(H[j], pts[j], H[j + 1], pts[j + 1], previous, scale)
        frames.append(_frame(x, H[j], foot0))
        previous = foot1
    frames.append(_frame(frames[-1][:3, 0], H[2], previous))
    # deliberately alike: this loop and to_dh's read the parameters of two conventions (MDH here,
    # standard DH there) from the frames with different formulas
    alpha, d, r, off = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    for j in range(3):
        A, B = frames[j], frames[j + 1]
        xa, za, oa, xb, zb, ob = A[:3, 0], A[:3, 2], A[:3, 3], B[:3, 0], B[:3, 2], B[:3, 3]
        alpha[j] = _angle(za, zb, xa)
        d[j] = np.dot(ob - oa, xa)
        r[j] = np.dot(ob - oa - d[j] * xa, zb)
        off[j] = _angle(xa, xb, zb)
    return MDHChain(alpha=alpha, d=d, r=r, theta_offset=off, point=_in_frame(frames[3], tool), base=base)


def to_dh(chain: MDHChain | DHChain | POEChain) -> DHChain:
    """The canonical standard-DH form of the chain (module docstring); exact FK at every q."""
    H, pts, tool, scale = _lines(to_poe(chain))
    h1, p1 = H[0], pts[0]
    on_z = np.abs(h1 - [0.0, 0.0, 1.0]).max() <= TOL_GEOMETRY and np.hypot(p1[0], p1[1]) <= TOL_GEOMETRY * scale
    base = np.eye(4) if on_z else _base_frame(h1, p1)
    frames = [base]
    previous = base[:3, 3]
    for j in range(2):
        _, foot1, x = _common_normal(H[j], pts[j], H[j + 1], pts[j + 1], previous, scale)
        frames.append(_frame(x, H[j + 1], foot1))
        previous = foot1
    # deliberately alike: this loop and to_mdh's read the parameters of two conventions (standard
    # DH here, MDH there) from the frames with different formulas
    a, alpha, d, off = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    for j in range(2):
        A, B = frames[j], frames[j + 1]
        xa, za, oa, xb, zb, ob = A[:3, 0], A[:3, 2], A[:3, 3], B[:3, 0], B[:3, 2], B[:3, 3]
        off[j] = _angle(xa, xb, za)
        d[j] = np.dot(ob - oa, za)
        a[j] = np.dot(ob - oa, xb)
        alpha[j] = _angle(za, zb, xb)
    return DHChain(a=a, alpha=alpha, d=d, theta_offset=off, point=_in_frame(frames[2], tool), base=base)


def chain_from_design(design: Design) -> MDHChain:
    """The seed's orthogonal design as a modified-DH chain (alpha2 = -90 deg, alpha3 = 90 deg, r3 = 0, P = (d4, 0, 0)).

    Its FK equals :func:`kinematics.forward_kinematics` (same matrices, same rounding).
    """
    require_design(design)
    return MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, design.d2, design.d3], r=[0.0, design.r2, 0.0],
                    point=[design.d4, 0.0, 0.0])
