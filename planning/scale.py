"""Planning on the normalised design: every length divided by d2, results scaled back.

Every result of the toolkit is invariant under scaling the four lengths
(angles unchanged, points scale with the lengths, det(J) with their cube). The
planning entry points (:func:`planning.oracle.cuspidality_oracle`,
:func:`planning.posture.posture_change`) therefore work on
:meth:`kinematics.Design.normalized` (d2 = 1), so that a design given in
metres, in nanometres or with lengths near 1e308 computes the same numbers as
the paper's normalisation; points are scaled back by d2 and det(J) values by
d2^3 (:func:`scale_det`), in the design's unit. Where d2^3 times a det(J)
value leaves float64's range (d2 beyond ~1e100 or below ~1e-100) the value is
reported as None: it exists, but float64 cannot hold it.

What normalisation cannot fix is a design whose *ratios* are extreme. The
supported range, :data:`MAX_LENGTH_RATIO`: d3/d2 and d4/d2 in [1e-6, 1e6],
|r2|/d2 <= 1e6 (r2 != 0, any smaller ratio). Evidence (``docs/validation.md``
is the place for the table; ``tests/planning/test_scale.py`` keeps its ends):
with d2 = 1 the oracle gives a clear verdict for d3, d4 or r2 = 1e4 and an
explicit 'inconclusive' at 1e6 (d3) without any floating-point warning; at
d3 = 1e8 the IK polynomial's coefficients (~ d3^4) lose every digit of the
point and numpy warns of invalid values; at ratios beyond ~1e77 they overflow.
"""

from __future__ import annotations

import numpy as np

from kinematics import Design
from kinematics.design import require_design
from kinematics.errors import InvalidDesignError

__all__ = ["MAX_LENGTH_RATIO", "normalize", "scale_det", "scale_point"]

#: Largest supported d3/d2, d4/d2, |r2|/d2 and d2/d3, d2/d4 (module docstring).
MAX_LENGTH_RATIO = 1e6


def normalize(design: Design) -> tuple[Design, float]:
    """(the design with d2 = 1, d2): the planning entry points' first step.

    Raises
    ------
    InvalidDesignError if a ratio lies outside the supported range (module docstring).
    """
    require_design(design)
    d2, d3, d4, r2 = design.lengths
    ratios = {"d3/d2": d3 / d2, "d4/d2": d4 / d2, "|r2|/d2": abs(r2) / d2}
    for name, x in ratios.items():
        low = 0.0 if name == "|r2|/d2" else 1.0 / MAX_LENGTH_RATIO
        if not (low <= x <= MAX_LENGTH_RATIO) or (name != "|r2|/d2" and x == 0.0):
            raise InvalidDesignError(
                f"{name} = {x:.3g} is outside the range that planning supports in float64: d3/d2 and d4/d2 "
                f"in [{1 / MAX_LENGTH_RATIO:g}, {MAX_LENGTH_RATIO:g}], |r2|/d2 <= {MAX_LENGTH_RATIO:g}")
    return design.normalized(), d2


def scale_point(p: np.ndarray, d2: float, what: str) -> np.ndarray:
    """p (normalised design) times d2, in the design's unit; InvalidDesignError if it leaves float64's range."""
    with np.errstate(over="ignore"):
        out = np.asarray(p, dtype=float) * d2
    if not np.all(np.isfinite(out)):
        raise InvalidDesignError(f"the {what} of this design ({np.asarray(p).tolist()} times d2 = {d2:.3g}) "
                                 "exceeds the range of float64")
    return out


def scale_det(value: float, d2: float) -> float | None:
    """A det(J) value of the normalised design in the design's unit^3 (value d2^3), or None where
    float64 cannot hold it (overflow, or underflow of a nonzero value)."""
    with np.errstate(over="ignore", under="ignore"):
        out = float(value) * d2 * d2 * d2
    if not np.isfinite(out) or (out == 0.0) != (value == 0.0) or (out != 0.0 and abs(out) < np.finfo(float).tiny):
        return None
    return out
