"""The paper's five domains and what every classification path shares about them: the table from cusp counts and
max IKS to a domain (paper, Sec. III; kinematics.classification's docstring), the transitions named after the
surfaces they cross, max IKS on a surface and for r2 = 0, the agreement of two verdicts, and the supported lengths.

Used by the one-design path (kinematics.classification.classify) and the batch path
(kinematics.records.classify_records) alike, so that neither imports the other.
"""

from __future__ import annotations

import numpy as np

from .design import Design, require_design, unsupported_ratio
from .errors import InvalidDesignError
from .surfaces import TOL_ON_SURFACE, surfaces

__all__ = ["CUSPIDAL_DOMAINS", "TRANSITIONS", "domain_from_counts", "r2_zero_max_iks", "surface_max_iks",
           "transition_name", "agree", "supported_lengths", "scaled_surfaces"]

CUSPIDAL_DOMAINS = frozenset({2, 3, 4})
_TABLE = {(0, 0, 2): 1, (4, 0, 4): 2, (2, 0, 4): 3, (2, 2, 4): 4, (0, 0, 4): 5}


def domain_from_counts(inner, outer, max_iks) -> np.ndarray:
    """Numeric domain (1..5, or 0 if the counts match no case) from cusps and max IKS."""
    inner, outer, max_iks = np.broadcast_arrays(*(np.asarray(a, dtype=int) for a in (inner, outer, max_iks)))
    dom = np.zeros(inner.shape, dtype=int)
    for (i, o, m), d in _TABLE.items():
        dom = np.where((inner == i) & (outer == o) & (max_iks == m), d, dom)
    return dom


def r2_zero_max_iks(d2, d3, d4, tol: float = TOL_ON_SURFACE) -> np.ndarray:
    """Largest number of IK solutions of a design with r2 = 0 (points with finitely many solutions).

    Parameters
    ----------
    d2, d3, d4 : array_like (broadcast), lengths in any unit (> 0)

    Returns
    -------
    ndarray int: 4 where d4 > C1 (1 + tol), 2 where d4 < C1 (1 - tol), 0 (null) in between
    and where |d3 - d2| <= tol d2; C1 = d3 for d3 < d2, 0 for d3 > d2 (eq. (2) at r2 = 0).
    """
    d2, d3, d4 = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (d2, d3, d4)))
    with np.errstate(all="ignore"):
        x, x4 = d3 / d2, d4 / d2
        c1 = np.where(x < 1.0, x, 0.0)
        iks = np.where(x4 > c1 * (1.0 + tol), 4, np.where(x4 < c1 * (1.0 - tol), 2, 0))
        return np.where(np.abs(d3 - d2) <= tol * d2, 0, iks)


def surface_max_iks(name: str) -> int | None:
    """Max IKS of a design on surface C1..C4: that of the two domains it separates when they have the
    same (4 on C2, C3, C4), else None (C1: 2 below, 4 above; undecided within the tolerance)."""
    pair = next(p for p, s in TRANSITIONS.items() if s == name)
    below, above = (next(k[2] for k, d in _TABLE.items() if d == dom) for dom in pair)
    return below if below == above else None


#: Numeric transitions between adjacent domains, named after the analytic surface they cross.
TRANSITIONS = {(1, 2): "C1", (2, 3): "C2", (3, 4): "C3", (3, 5): "C4"}


def transition_name(below: int, above: int) -> str:
    """Name of the numeric transition between the domains at d4 (1 - tol) and d4 (1 + tol).

    'C1'..'C4' for the four transitions of the paper (named by the domains on either side
    only, not from the surfaces); 'i|j' for any other pair (never observed).
    """
    pair = (min(below, above), max(below, above))
    return TRANSITIONS.get(pair, f"{pair[0]}|{pair[1]}")


def agree(analytic: int, on_surface: str, numeric: int, numeric_on_surface: str) -> bool | None:
    """The verdicts agree: the same domain 1..5, or the same surface C1..C4 with no domain; None for
    r2 = 0 (non-generic: there is nothing to compare)."""
    if on_surface == "r2":
        return None
    if analytic != 0:
        return analytic == numeric
    return numeric == 0 and on_surface == numeric_on_surface and on_surface.startswith("C")


def supported_lengths(design: Design) -> tuple[float, float, float, float]:
    """(d2, d3, d4, r2) of a design the classification supports (ratios in SUPPORTED_RATIOS).

    Raises InvalidDesignError naming the ratio outside the supported range.
    """
    lengths = require_design(design).lengths
    reason = unsupported_ratio(*lengths)
    if reason is not None:
        raise InvalidDesignError(reason)
    return lengths


def scaled_surfaces(d2, d3, r2) -> dict[str, float | None]:
    """C1..C4 in the design's unit (None where a surface does not exist).

    Raises InvalidDesignError if one is beyond the float range (never inf in a record).
    """
    S = {k: float(v) for k, v in surfaces(d2, d3, r2).items()}
    if any(np.isinf(v) for v in S.values()):
        raise InvalidDesignError(_UNREPRESENTABLE)
    return {k: (None if np.isnan(v) else v) for k, v in S.items()}


_UNREPRESENTABLE = ("a separating surface is beyond the float range in the design's unit: "
                    "express the lengths in a larger unit")
