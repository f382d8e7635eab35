"""The design of an orthogonal 3R manipulator (Baili, Wenger, Chablat 2004, Sec. II).

Modified Denavit-Hartenberg (Khalil-Kleinfinger) parameters:

=====  =======  ======  ======  ======
joint  alpha_j  d_j     theta_j r_j
=====  =======  ======  ======  ======
1      0        0       theta1  0
2      -90 deg  d2      theta2  r2
3      +90 deg  d3      theta3  0
P      0        d4      0       0
=====  =======  ======  ======  ======

Lengths are in any consistent unit. The paper normalises ``d2 = 1``; every
result of this toolkit is invariant under scaling all four lengths, and the
numerics work internally on the normalised design :meth:`Design.normalized`.

Any positive finite scale is accepted (d2 = 1e-300 or 1e300), but the
classification is trusted only for the ratios in :data:`SUPPORTED_RATIOS`:
d3/d2 and |r2|/d2 in [1e-9, 1e3] (r2 = 0 too: the non-generic verdict), d4/d2
in [1e-12, 1e12]; :func:`unsupported_ratio` says which ratio is outside.
Evidence (seeded sweeps, d4 at 1e-3 and 1e-6 relative on either side of a
surface; ``tests/kinematics/test_design.py`` keeps the edges): with d3/d2 or
|r2|/d2 at 10^k and the other in (0.1, 10), the surfaces match an 80-digit
mpmath reference to 1e-15 for k in -12..11, and both numeric classifications
(sampled, :mod:`kinematics.cusps`, and polynomial, :mod:`kinematics.cusp_polynomial`)
equal the analytic one for k in -12..3; at k = 4 the sampled one misses 1 in
6,000 designs at 1e-6 off a surface, at k = 5 about 1 in 40, and at k >= 6 one
in ten or more (the cusp function cancels in float64). Below, nothing failed
down to k = -12; the range stops at 1e-9, a margin of a thousand. d4/d2 alone at 10^k, k in
-12..12 (with d3 near d2, so that C3 or C4 is that large): no disagreement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InvalidDesignError, InvalidInputError

__all__ = ["Design", "PAPER_EXAMPLES", "SUPPORTED_RATIOS", "require_design", "supported_ratios", "unsupported_ratio"]

#: ratio -> (low, high): the classification is supported for d3/d2, d4/d2 and |r2|/d2 in these
#: closed ranges (r2 = 0 is allowed as well); see the module docstring for the evidence.
SUPPORTED_RATIOS = {"d3": (1e-9, 1e3), "d4": (1e-12, 1e12), "|r2|": (1e-9, 1e3)}


def _as_length(name: str, value: object, *, positive: bool) -> float:
    if isinstance(value, bool):
        raise InvalidDesignError(f"{name} must be a real number, got a bool ({value!r})")
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidDesignError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise InvalidDesignError(f"{name} must be finite, got {x!r}")
    if positive and x <= 0.0:
        raise InvalidDesignError(f"{name} must be > 0, got {x!r}")
    return x


@dataclass(frozen=True, kw_only=True)
class Design:
    """A validated orthogonal 3R design (d2, d3, d4 > 0; r2 any finite real).

    Keyword arguments only (``Design(d3=2, d4=1.5, r2=1)``): a positional
    order would read differently from :attr:`lengths` (d2 first).

    Parameters
    ----------
    d3, d4, r2 : float
        Link lengths d3, d4 and the offset r2 of joint 2 (paper, Fig. 1).
    d2 : float, default 1.0
        Link length d2 (the paper's unit of length).

    Raises
    ------
    InvalidDesignError
        If a value is not a finite real number, or d2, d3, d4 are not > 0.
    """

    d3: float
    d4: float
    r2: float
    d2: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "d2", _as_length("d2", self.d2, positive=True))
        object.__setattr__(self, "d3", _as_length("d3", self.d3, positive=True))
        object.__setattr__(self, "d4", _as_length("d4", self.d4, positive=True))
        object.__setattr__(self, "r2", _as_length("r2", self.r2, positive=False))

    @property
    def lengths(self) -> tuple[float, float, float, float]:
        """(d2, d3, d4, r2) in the design's unit."""
        return (self.d2, self.d3, self.d4, self.r2)

    def normalized(self) -> "Design":
        """The same design with every length divided by d2 (so d2 = 1)."""
        return Design(d3=self.d3 / self.d2, d4=self.d4 / self.d2, r2=self.r2 / self.d2, d2=1.0)

    def scaled(self, factor: float) -> "Design":
        """The same design with every length multiplied by ``factor`` (> 0)."""
        k = _as_length("factor", factor, positive=True)
        return Design(d3=self.d3 * k, d4=self.d4 * k, r2=self.r2 * k, d2=self.d2 * k)

    @property
    def reach(self) -> float:
        """Largest distance |OP| over joint space, sqrt((d2 + d3)^2 + r2^2) + d4."""
        return math.hypot(self.d2 + self.d3, self.r2) + self.d4

    def as_dict(self) -> dict[str, float]:
        return {"d2": self.d2, "d3": self.d3, "d4": self.d4, "r2": self.r2}


#: The two designs of the paper's Fig. 2 (d2 = 1).
PAPER_EXAMPLES: dict[str, Design] = {
    "fig2a": Design(d3=2.0, d4=1.5, r2=1.0),
    "fig2b": Design(d3=3.0, d4=4.0, r2=3.0),
}


def require_design(design: object) -> Design:
    """``design`` if it is a :class:`Design`, else InvalidInputError (what the public functions take)."""
    if not isinstance(design, Design):
        raise InvalidInputError(f"design must be a kinematics.Design, got {type(design).__name__}")
    return design


def unsupported_ratio(d2: float, d3: float, d4: float, r2: float) -> str | None:
    """None if the ratios d3/d2, d4/d2, |r2|/d2 (r2 != 0) lie in SUPPORTED_RATIOS, else one line saying which.

    The lengths must already be valid (finite, d2, d3, d4 > 0).
    """
    for name, value in (("d3", d3), ("d4", d4), ("|r2|", abs(r2))):
        if name == "|r2|" and value == 0.0:
            continue
        lo, hi = SUPPORTED_RATIOS[name]
        ratio = value / d2  # a quotient beyond the float range is inf or 0.0: out of range
        if not lo <= ratio <= hi:
            return (f"{name}/d2 = {ratio:.3g} is outside the supported range [{lo:g}, {hi:g}] "
                    f"of the classification (the lengths may have any common scale)")
    return None



def supported_ratios(d2, d3, d4, r2) -> np.ndarray:
    """Vectorised :func:`unsupported_ratio` is None: a bool array (broadcast), False also where a
    length is not finite or d2 <= 0. No floating-point warning is raised."""
    d2, d3, d4, r2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (d2, d3, d4, r2)))

    def within(name, v):
        lo, hi = SUPPORTED_RATIOS[name]
        q = v / d2
        return (q >= lo) & (q <= hi)

    with np.errstate(all="ignore"):
        return within("d3", d3) & within("d4", d4) & ((r2 == 0) | within("|r2|", np.abs(r2))) & (d2 > 0)
