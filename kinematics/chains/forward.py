"""Forward kinematics and the Jacobian of any 3R chain, vectorised over configurations.

Both come from the product of the chain's modified-DH matrices (any convention is
first brought to :func:`~kinematics.chains.conversions.to_mdh`; an MDH chain is
used as given): ``T_j = base Prod_{i<=j} Rot(x, alpha_i) Trans(x, d_i) Rot(z, q_i +
theta_offset_i) Trans(z, r_i)``, P = T_3 (point, 1). The Jacobian column j is
``z_j x (P - o_j)`` (joint j turns about the z axis z_j of frame j, through its
origin o_j).
"""

from __future__ import annotations

import numpy as np

from .._arrays import as_triples
from ..errors import InvalidInputError
from .conversions import to_mdh
from .description import DHChain, MDHChain, POEChain
from .transforms import mdh_transform

__all__ = ["as_mdh", "chain_frames", "chain_forward", "chain_jacobian"]


def as_mdh(chain: object) -> MDHChain:
    """An MDH chain for the kinematics: ``chain`` itself if MDH, else its canonical MDH form."""
    if isinstance(chain, MDHChain):
        return chain
    if isinstance(chain, (DHChain, POEChain)):
        return to_mdh(chain)
    raise InvalidInputError(f"chain must be an MDHChain, DHChain or POEChain, got {type(chain).__name__}")


def chain_frames(chain: object, q: object) -> tuple[np.ndarray, np.ndarray]:
    """Frames 1, 2, 3 and P.

    Parameters
    ----------
    chain : MDHChain | DHChain | POEChain
    q : array_like, shape (..., 3), rad

    Returns
    -------
    frames : ndarray, shape (..., 3, 4, 4), the poses of frames 1, 2, 3 in the world frame
    p : ndarray, shape (..., 3), the operation point (chain unit)
    """
    c = as_mdh(chain)
    q = as_triples("q", q)
    T = np.broadcast_to(c.base, q.shape[:-1] + (4, 4))
    frames = []
    for j in range(3):
        T = T @ mdh_transform(c.alpha[j], c.d[j], q[..., j] + c.theta_offset[j], c.r[j])
        frames.append(T)
    p = T[..., :3, :3] @ c.point + T[..., :3, 3]
    return np.stack(frames, axis=-3), p


def chain_forward(chain: object, q: object) -> np.ndarray:
    """Operation point P(q), shape (..., 3), for q of shape (..., 3) rad."""
    return chain_frames(chain, q)[1]


def chain_jacobian(chain: object, q: object) -> np.ndarray:
    """Jacobian dP/dq, shape (..., 3, 3): ``J[..., i, j] = d P_i / d q_j`` (chain unit per rad)."""
    frames, p = chain_frames(chain, q)
    z = frames[..., :3, 2]
    o = frames[..., :3, 3]
    cols = np.cross(z, p[..., None, :] - o)  # (..., 3 joints, 3 coordinates)
    return np.swapaxes(cols, -1, -2)
