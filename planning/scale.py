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
supported range (:data:`RATIO_RANGES`, :data:`MAX_LENGTH_RATIO`): d3/d2 and
|r2|/d2 in [1e-6, 1e3], d4/d2 in [1e-6, 1e6], and the largest of d2, d3, d4, |r2|
at most 1e6 times the smallest. The bounds on d3/d2 and |r2|/d2 are those of the
classification (``kinematics.design.SUPPORTED_RATIOS``, helper E's evidence):
beyond 1e3 the sampled cusp search (:func:`kinematics.cusps.find_cusps`, which
the oracle's 'no cusp' relies on) starts to miss cusps near the separating
surfaces. The rest is planning's own evidence (``tests/planning/test_scale.py``
keeps the ends of the range): with d2 = 1, the oracle and posture_change answer
without any floating-point warning for seeded designs spread over the range (a
clear verdict, or an explicit 'inconclusive' where the cusps become too thin to
certify, e.g. d3 = 1e6); at d3 = 1e8 the IK polynomial's coefficients (~ d3^4)
lose every digit of the point, and at r2 = 1e-300 or d3/d4 = 1e-12 the cusp
search divides 0 by 0 (numpy warns of invalid values); beyond ~1e77 the
coefficients overflow.
"""

from __future__ import annotations

import numpy as np

from kinematics import Design
from kinematics.design import SUPPORTED_RATIOS, require_design
from kinematics.errors import InvalidDesignError

__all__ = ["MAX_LENGTH_RATIO", "RATIO_RANGES", "normalize", "scale_det", "scale_point"]

#: Largest supported ratio of two of the lengths d2, d3, d4, |r2| (module docstring).
MAX_LENGTH_RATIO = 1e6
#: Supported (low, high) of each ratio to d2 (module docstring): the one table of supported ratios
#: (kinematics.design.SUPPORTED_RATIOS, which the oracle's "no cusp" relies on) within planning's own float64 range
#: [1 / MAX_LENGTH_RATIO, MAX_LENGTH_RATIO]: d3/d2 and |r2|/d2 in [1e-6, 1e3], d4/d2 in [1e-6, 1e6].
RATIO_RANGES = {f"{name}/d2": (max(low, 1.0 / MAX_LENGTH_RATIO), min(high, MAX_LENGTH_RATIO))
                for name, (low, high) in SUPPORTED_RATIOS.items()}


def normalize(design: Design) -> tuple[Design, float]:
    """(the design with d2 = 1, d2): the planning entry points' first step.

    Raises
    ------
    InvalidDesignError if the lengths' ratio lies outside the supported range (module docstring);
    r2 = 0 is left to the callers (a non-generic design, DegenerateDesignError).
    """
    require_design(design)
    d2, d3, d4, r2 = design.lengths
    slack = 1 + 1e-9  # 1e3 / 1e-3 rounds above 1e6
    for (name, (low, high)), x in zip(RATIO_RANGES.items(), (d3, d4, abs(r2))):
        ratio = x / d2  # beyond float64: inf or 0.0, out of range
        if x != 0.0 and not low / slack <= ratio <= high * slack:
            raise InvalidDesignError(f"{name} = {ratio:.3g} is outside the range [{low:g}, {high:g}] that planning "
                                     "supports in float64 (the lengths may have any common scale)")
    lengths = [x for x in (d2, d3, d4, abs(r2)) if x != 0.0]
    with np.errstate(over="ignore"):
        ratio = max(lengths) / min(lengths)
    if not ratio <= MAX_LENGTH_RATIO * slack:
        raise InvalidDesignError(
            f"the lengths d2, d3, d4, |r2| span a ratio of {ratio:.3g}: planning in float64 supports designs whose "
            f"largest length is at most {MAX_LENGTH_RATIO:g} times the smallest")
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
