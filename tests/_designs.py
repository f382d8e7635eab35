"""Shared test data: seeded designs from the five domains, the hypothesis design strategy, tolerances (not a test module)."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from kinematics import Design
from kinematics.surfaces import analytic_domain, c1, c2, c3, c4


def interval(domain: int, d3: float, r2: float) -> tuple[float, float]:
    """(lo, hi) of d4 for the domain at (d3, r2) with d2 = 1 (hi is finite: 3 lo above the last surface)."""
    C1, C2, C3, C4 = (float(f(1.0, d3, r2)) for f in (c1, c2, c3, c4))
    if domain == 1:
        return 0.0, C1
    if domain == 2:
        return C1, C2
    if domain == 3:
        return C2, (C3 if d3 > 1 else C4)
    if domain == 4:
        return C3, 3 * C3
    if domain == 5:
        return C4, 3 * C4
    raise ValueError(domain)


def random_design(rng: np.random.Generator, domain: int) -> Design:
    """A design strictly inside ``domain`` (d3 > 1 for domain 4, d3 < 1 for domain 5)."""
    while True:
        if domain == 4:
            d3 = rng.uniform(1.1, 4.0)
        elif domain == 5:
            d3 = rng.uniform(0.15, 0.9)
        else:
            d3 = rng.uniform(0.15, 4.0)
        r2 = rng.uniform(0.1, 3.0) * rng.choice([-1.0, 1.0])
        lo, hi = interval(domain, d3, abs(r2))
        if hi > lo * 1.02:
            d4 = lo + rng.uniform(0.05, 0.95) * (hi - lo)
            design = Design(d3=d3, d4=d4, r2=r2)
            assert int(analytic_domain(1.0, d3, d4, r2)[0][()]) == domain
            return design


def near_surface(d3: float, r2: float, surface: str, rel: float) -> Design:
    """d4 = C * (1 + rel) for the surface C1..C4 at (d3, r2)."""
    f = {"C1": c1, "C2": c2, "C3": c3, "C4": c4}[surface]
    return Design(d3=d3, d4=float(f(1.0, d3, r2)) * (1.0 + rel), r2=r2)


#: Hard designs: the cusps a few thousandths apart (just above C1), or about to vanish (just below C4),
#: or next to the transitions C2 and C3 between cuspidal domains, and their noncuspidal neighbours.
HARD = [
    near_surface(2.0, 1.0, "C1", 1e-3),
    near_surface(0.5, 0.4, "C1", 1e-3),
    near_surface(3.0, 0.3, "C1", 1e-3),
    near_surface(1.2, 2.0, "C1", 1e-3),
    near_surface(2.0, 1.0, "C1", -1e-3),
    near_surface(0.5, 0.4, "C1", -1e-3),
    near_surface(0.5, 0.4, "C4", -1e-3),
    near_surface(0.7, 0.5, "C4", -1e-3),
    near_surface(0.3, 1.5, "C4", -1e-3),
    near_surface(0.5, 0.4, "C4", 1e-3),
    near_surface(0.7, 0.5, "C4", 1e-3),
    near_surface(1.5, 0.5, "C2", 1e-3),
    near_surface(1.5, 0.5, "C2", -1e-3),
    near_surface(0.6, 0.8, "C2", 1e-3),
    near_surface(0.6, 0.8, "C2", -1e-3),
    near_surface(2.0, 0.5, "C3", 1e-3),
    near_surface(2.0, 0.5, "C3", -1e-3),
    near_surface(1.05, 0.3, "C2", 5e-2),
    near_surface(0.95, 0.3, "C2", 5e-2),
]


#: Relative tolerance of FK(IK(p)) = p.
TOL_ROUND_TRIP = 1e-9


@st.composite
def designs(draw, min_r2: float = 0.02) -> Design:
    """Designs over the issue's sweep ranges, any d2, r2 of either sign away from 0."""
    d2 = draw(st.floats(0.2, 5.0))
    d3 = draw(st.floats(0.05, 5.0))
    d4 = draw(st.floats(0.05, 6.0))
    r2 = draw(st.floats(min_r2, 3.0)) * draw(st.sampled_from([-1.0, 1.0]))
    return Design(d3=d3 * d2, d4=d4 * d2, r2=r2 * d2, d2=d2)
