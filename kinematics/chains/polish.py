"""The last step of every chain IK (:mod:`kinematics.chains.inverse`, :mod:`kinematics.chains.meeting_ik`):
Gauss-Newton on the full FK, the roots whose residual stays above TOL_FK times the length scale dropped, the
rest sorted by theta3."""

from __future__ import annotations

import numpy as np

from ..angles import wrap_angle
from ..ik_roots import TOL_FK, gauss_newton
from .description import MDHChain
from .forward import chain_forward, chain_jacobian

__all__ = ["kept_solutions"]


def _residual(c: MDHChain, q: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r = target - chain_forward(c, q)
    return r, np.linalg.norm(r, axis=-1)


def _polish(c: MDHChain, q: np.ndarray, p: np.ndarray, used: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Newton on the full FK (kinematics.ik_roots.gauss_newton): q (n, 4, 3) wrapped (NaN where not
    ``used``), residual norms (n, 4)."""
    qq = np.where(used[..., None], q, 0.0)
    target = np.broadcast_to(p[:, None, :], qq.shape)
    qq, res = gauss_newton(qq, target, used, lambda q, t: _residual(c, q, t), lambda q: chain_jacobian(c, q),
                           1e-15 * c.length_scale)
    return np.where(used[..., None], wrap_angle(qq), np.nan), res


def kept_solutions(c: MDHChain, q: np.ndarray, p: np.ndarray, mult: np.ndarray) -> tuple[np.ndarray, ...]:
    """The candidate solutions q (n, 4, 3) rad with multiplicities mult (n, 4) of the points p (n, 3), polished and
    kept where |FK(q) - p| <= TOL_FK * length scale: (q sorted by theta3, NaN rows unused; mult; count (n,);
    order (n, 4), the sorting permutation, for per-candidate arrays of the caller)."""
    q, res = _polish(c, q, p, mult > 0)
    spurious = (mult > 0) & ~(res <= TOL_FK * c.length_scale)
    mult = np.where(spurious, 0, mult)
    q = np.where(spurious[..., None], np.nan, q)
    order = np.argsort(np.where(mult > 0, np.nan_to_num(q[..., 2], nan=np.inf), np.inf), axis=-1, kind="stable")
    mult = np.take_along_axis(mult, order, axis=-1)
    q = np.take_along_axis(q, order[..., None], axis=-2)
    return q, mult, np.count_nonzero(mult, axis=-1), order
