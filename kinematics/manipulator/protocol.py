"""The types of the manipulator abstraction (kinematics.manipulator): the :class:`Manipulator` protocol, its result
types, and the joint limits."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from .._arrays import as_triples
from ..chains.polynomials import DetPolynomial
from ..errors import InvalidDesignError
from ..ik_roots import IKSolutions

if TYPE_CHECKING:  # typing only: the MDH chain of as_chain
    from ..chains.description import MDHChain

__all__ = ["Manipulator", "Labels", "JointLimits", "SingularBranch", "CuspPoint", "NodePoint", "DEFAULT_SINGULAR_SAMPLES"]

#: Samples per singular branch of :meth:`Manipulator.singular_set` unless told otherwise.
DEFAULT_SINGULAR_SAMPLES = 2049


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits ``lower[j] <= q_j <= upper[j]`` (rad), shape (3,) each; +-inf for a free joint."""

    lower: np.ndarray
    upper: np.ndarray

    def __post_init__(self) -> None:
        lo, hi = (np.array(v, dtype=float) for v in (self.lower, self.upper))
        if lo.shape != (3,) or hi.shape != (3,) or np.any(np.isnan(lo)) or np.any(np.isnan(hi)):
            raise InvalidDesignError("joint limits must be two vectors of 3 numbers (rad), lower and upper")
        if np.any(lo > hi):
            raise InvalidDesignError(f"joint limits need lower <= upper, got {lo.tolist()} and {hi.tolist()}")
        for a in (lo, hi):
            a.setflags(write=False)
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    def contains(self, q: object) -> np.ndarray:
        """True where every joint of q (..., 3) rad lies within its limits (closed intervals), shape (...)."""
        q = as_triples("q", q)
        return np.all((q >= self.lower) & (q <= self.upper), axis=-1)

    def as_dict(self) -> list:
        """The records' form ``[[lo, hi] or None] x 3`` (rad; None: a free joint, lo = -inf and hi = +inf), as
        :func:`kinematics.manipulator.limits_pairs` and the chain documents' ``"limits"`` write it."""
        return [None if np.isinf(lo) and np.isinf(hi) else [float(lo), float(hi)]
                for lo, hi in zip(self.lower, self.upper)]


@dataclass(frozen=True)
class SingularBranch:
    """One branch of det(J) = 0: ``q`` (m, 2) samples (q2, q3) rad, ``section`` (m, 2) their (rho, z), closed.

    kind : 'loop' (a closed curve; the design's S1 and S2 are loops around the torus) or 'line' (q3 = const)
    label : 'S1' / 'S2' / 'line' for the orthogonal design, '' for a chain
    """

    kind: str
    q: np.ndarray
    section: np.ndarray
    label: str = ""


@dataclass(frozen=True)
class CuspPoint:
    """A cusp: the triple IK solution ``q`` (3,) rad with q1 = 0, its (rho, z) in the half cross-section (length
    unit), and ``boundary`` 'WS1' / 'WS2' for the orthogonal design ('' for a chain)."""

    q: np.ndarray
    rho: float
    z: float
    boundary: str = ""


@dataclass(frozen=True)
class NodePoint:
    """A node: two singular configurations ``q_a``, ``q_b`` (3,) rad with one image (rho, z) (length unit)."""

    q_a: np.ndarray
    q_b: np.ndarray
    rho: float
    z: float


@runtime_checkable
class Manipulator(Protocol):
    """What every layer asks of a 3R positioning manipulator (module docstring). Lengths in the manipulator's unit,
    angles in rad, batch axes leading."""

    name: str
    source: str
    limits: JointLimits | None

    @property
    def base(self) -> np.ndarray:
        """(4, 4) pose of the base frame in the world frame."""
        ...

    @property
    def tool_point(self) -> np.ndarray:
        """(3,) the operation point in frame 3."""
        ...

    @property
    def length_scale(self) -> float:
        """A length of the manipulator's size (the design's reach, a chain's sum of |d|, |r|, |point|)."""
        ...

    def forward(self, q: object) -> np.ndarray:
        """P(q), (..., 3) -> (..., 3), world frame."""
        ...

    def jacobian(self, q: object) -> np.ndarray:
        """dP/dq, (..., 3) -> (..., 3, 3), world frame."""
        ...

    def det(self, q: object) -> np.ndarray:
        """det(J), (..., 3) -> (...), length unit^3."""
        ...

    def det_polynomial(self) -> DetPolynomial:
        """det(J) as a trigonometric polynomial in (q2, q3) (degree 1 in q2, <= 3 in q3)."""
        ...

    def inverse(self, points: object) -> IKSolutions:
        """Every IK solution of each point (..., 3), world frame."""
        ...

    def singular_set(self, samples: int = DEFAULT_SINGULAR_SAMPLES) -> list[SingularBranch]:
        """The sampled singular set in (q2, q3) and its image in the half cross-section."""
        ...

    def cusps(self) -> list[CuspPoint]:
        """Every cusp."""
        ...

    def nodes(self) -> list[NodePoint] | None:
        """Every node (z of both signs), or None where they form a continuum (no finite count is right)."""
        ...

    def aspects(self) -> int | None:
        """The number of aspects, or None where it is not defined to rounding."""
        ...

    def normalized(self) -> tuple["Manipulator", float]:
        """(the manipulator with its lengths divided by ``unit``, unit): the numerics' first step."""
        ...

    def as_chain(self) -> MDHChain:
        """The manipulator as an MDH chain (with its base)."""
        ...

    def as_dict(self) -> dict:
        """The JSON description (plus ``name``, ``source``, ``limits`` where set)."""
        ...


@dataclass(frozen=True, kw_only=True)
class Labels:
    """The labels every manipulator carries (module docstring of kinematics.manipulator): ``name`` and ``source``
    (strings, empty when not given) and ``limits`` (:class:`JointLimits` or None)."""

    name: str = ""
    source: str = ""
    limits: JointLimits | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not isinstance(self.source, str):
            raise InvalidDesignError("a manipulator's name and source must be strings")
        if self.limits is not None and not isinstance(self.limits, JointLimits):
            raise InvalidDesignError(f"limits must be a JointLimits or None, got {type(self.limits).__name__}")

    def described(self, body: dict) -> dict:
        """``body`` with the ``name``, ``source`` and ``limits`` added where they are set."""
        out = dict(body)
        if self.name:
            out["name"] = self.name
        if self.source:
            out["source"] = self.source
        if self.limits is not None:
            out["limits"] = self.limits.as_dict()
        return out


def scaled_base(base: np.ndarray, unit: float) -> np.ndarray:
    """The rigid transform ``base`` (4, 4) with its translation divided by ``unit`` (a change of length unit)."""
    T = np.array(base)
    T[:3, 3] /= unit
    return T
