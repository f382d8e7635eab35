"""The length unit a chain is analysed in: a power of two near its largest length (one rule for every path).

The counts of a chain do not depend on its length unit and its cusp points scale with it, so a chain is analysed
with its lengths divided by ``2**e``, ``e = frexp(largest |length|)[1]`` (then every length is below 1 in magnitude
and the largest at least 1/2: float64 squares and cubes of lengths near 1e200 or 1e-200 would overflow or
underflow), and its cusp points are multiplied back. A division by a power of two is exact (away from subnormals),
so the answers are those of the chain as given. Lengths must be below :data:`MAX_CHAIN_LENGTH` in magnitude
(else the unit itself would not be a float).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError

__all__ = ["MAX_CHAIN_LENGTH", "length_out_of_range", "unit_scale", "power_of_two_units"]

#: |length| of a chain must be below this (2**1023, module docstring).
MAX_CHAIN_LENGTH = 2.0**1023


def length_out_of_range(where: str, value: float) -> str:
    """The one wording of a chain length at or beyond :data:`MAX_CHAIN_LENGTH` (CSV rows, documents, the batch)."""
    return (f"{where} = {value:g} is out of range: a chain length must be below 2**1023 ({MAX_CHAIN_LENGTH:.3g}) "
            "in magnitude")


def power_of_two_units(largest: object) -> np.ndarray:
    """The unit ``2**frexp(largest)[1]`` of each row's largest |length| (array, any shape), 1 where it is 0 or not
    finite, the exponent capped at 1023 (vectorised :func:`unit_scale`, without its range check)."""
    big = np.asarray(largest, dtype=float)
    with np.errstate(invalid="ignore"):
        e = np.frexp(np.where(np.isfinite(big) & (big > 0), big, 0.5))[1]
    return np.ldexp(1.0, np.minimum(e, 1023))


def unit_scale(lengths) -> float:
    """A power of two near the largest |length| (1 if all are 0): lengths divided by it are O(1), exactly.

    InvalidInputError if a length is not below 2**1023 in magnitude (the unit would not be a float).
    """
    largest = max((abs(v) for v in lengths), default=0.0)
    if not largest < MAX_CHAIN_LENGTH:
        raise InvalidInputError(length_out_of_range("the largest chain length", largest))
    return float(power_of_two_units(largest))
