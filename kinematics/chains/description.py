"""Descriptions of a 3R positioning chain in three conventions (frozen dataclasses).

* :class:`MDHChain` -- modified Denavit-Hartenberg (Khalil-Kleinfinger, the seed's
  convention): frame j is reached from frame j-1 by
  ``Rot(x, alpha_j) Trans(x, d_j) Rot(z, theta_j) Trans(z, r_j)`` with
  ``theta_j = q_j + theta_offset_j``; the operation point has coordinates
  ``point`` in frame 3.
* :class:`DHChain` -- standard (distal) Denavit-Hartenberg: frame j is reached from
  frame j-1 by ``Rot(z, theta_j) Trans(z, d_j) Trans(x, a_j) Rot(x, alpha_j)``, joint j
  turns about z_{j-1}; ``point`` is given in frame 3.
* :class:`POEChain` -- product of exponentials, the convention of IK-Geo
  (rpiRobotics/ik-geo, ``fwdkin``): ``p = p01 + R1 (p12 + R2 (p23 + R3 p3T))`` with
  ``R_j = rot(h_j, q_j)``. ``H[j]`` is the unit axis h_{j+1} and ``P[k]`` the offset
  p_{k,k+1} at the zero configuration, both in the base frame. IK-Geo stores the
  same vectors as the COLUMNS of a 3x3 H and a 3x4 P; here they are rows
  (``H`` shape (3, 3), ``P`` shape (4, 3)), as in the JSON chain files.

The DH forms take an optional ``base``: the pose (4x4 rigid transform) of frame 0 in
the world frame (identity when omitted). A DH form with the identity base can only
place axis 1 in a restricted way (MDH: perpendicular to and meeting the base x
axis; DH: the base z axis), so a general POE chain converts to a DH form with a
base. Angles in rad, lengths in any one unit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidDesignError
from ..validation import shown

__all__ = ["MDHChain", "DHChain", "POEChain", "Chain", "TOL_RIGID"]

#: A base transform is rigid when |R^T R - I| and the last row deviate by at most this.
TOL_RIGID = 1e-12


def _vector(name: str, value: object, shape: tuple[int, ...]) -> np.ndarray:
    """``value`` as a read-only finite float array of ``shape`` (InvalidDesignError otherwise)."""
    if isinstance(value, (bool, np.bool_)) or (isinstance(value, (list, tuple)) and any(
            isinstance(v, (bool, np.bool_)) for v in np.ravel(np.asarray(value, dtype=object)))):
        raise InvalidDesignError(f"{name} must hold real numbers, not booleans")
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidDesignError(f"{name} must be an array of numbers of shape {shape}, got {shown(value)}") from None
    if a.shape != shape:
        raise InvalidDesignError(f"{name} must have shape {shape}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidDesignError(f"{name} must hold finite numbers only, got {a.tolist()}")
    a.setflags(write=False)
    return a


def _base(value: object) -> np.ndarray:
    if value is None:
        value = np.eye(4)
    T = _vector("base", value, (4, 4))
    R = T[:3, :3]
    if (np.abs(R.T @ R - np.eye(3)).max() > TOL_RIGID or abs(np.linalg.det(R) - 1.0) > TOL_RIGID
            or np.abs(T[3] - [0, 0, 0, 1]).max() > 0):
        raise InvalidDesignError("base must be a rigid transform (rotation with det +1, last row 0 0 0 1)")
    return T


class _Frozen:
    """Equality and hashing by the parameter arrays (numpy arrays do not compare as a bool)."""

    _fields: tuple[str, ...] = ()

    def _key(self) -> tuple:
        return tuple(tuple(np.ravel(getattr(self, f)).tolist()) for f in self._fields)

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self._key() == other._key()  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash((type(self).__name__, self._key()))


class _DHForm(_Frozen):
    """The checks of a DH form (MDH or DH): every field but ``base`` a (3,) vector, ``base`` rigid."""

    def __post_init__(self) -> None:
        for name in (f for f in self._fields if f != "base"):
            object.__setattr__(self, name, _vector(name, getattr(self, name), (3,)))
        object.__setattr__(self, "base", _base(self.base))


# deliberately alike: MDHChain and DHChain (the two DH conventions, with different parameters;
# their checks are _DHForm's)
@dataclass(frozen=True, kw_only=True, eq=False)
class MDHChain(_DHForm):
    """Modified DH chain: per joint (alpha, d, r, theta_offset), shape (3,) each, and ``point`` (3,) in frame 3."""

    alpha: np.ndarray
    d: np.ndarray
    r: np.ndarray
    theta_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    point: np.ndarray
    base: np.ndarray | None = None
    _fields = ("alpha", "d", "r", "theta_offset", "point", "base")

    @property
    def length_scale(self) -> float:
        """Sum of |d_j|, |r_j| and |point|: an upper bound of the distance of P to the origin of frame 0."""
        return float(np.abs(self.d).sum() + np.abs(self.r).sum() + np.linalg.norm(self.point))


# deliberately alike: DHChain and MDHChain (the two DH conventions, with different parameters;
# their checks are _DHForm's)
@dataclass(frozen=True, kw_only=True, eq=False)
class DHChain(_DHForm):
    """Standard DH chain: per joint (a, alpha, d, theta_offset), shape (3,) each, and ``point`` (3,) in frame 3."""

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    theta_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    point: np.ndarray
    base: np.ndarray | None = None
    _fields = ("a", "alpha", "d", "theta_offset", "point", "base")


@dataclass(frozen=True, kw_only=True, eq=False)
class POEChain(_Frozen):
    """Product-of-exponentials chain: ``H`` (3, 3) unit joint axes (rows), ``P`` (4, 3) offsets (rows)."""

    H: np.ndarray
    P: np.ndarray
    _fields = ("H", "P")

    def __post_init__(self) -> None:
        H = _vector("H", self.H, (3, 3))
        norms = np.linalg.norm(H, axis=1)
        if np.any(np.abs(norms - 1.0) > 1e-9):
            raise InvalidDesignError(f"the joint axes H must be unit vectors, got norms {norms.tolist()}")
        H = np.array(H / norms[:, None])
        H.setflags(write=False)
        object.__setattr__(self, "H", H)
        object.__setattr__(self, "P", _vector("P", self.P, (4, 3)))


Chain = MDHChain | DHChain | POEChain
