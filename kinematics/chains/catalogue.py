"""Example chains from the literature, each with what its authors state (data only).

``statement`` quotes or paraphrases the cited source; ``None`` where the project only
measures (docs/validation.md sets the statements beside the measurements).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..design import PAPER_EXAMPLES
from .conversions import chain_from_design
from .description import MDHChain

__all__ = ["CatalogueEntry", "CATALOGUE"]

_SEED = "Baili, Wenger, Chablat 2004, Sec. II and Fig. 2"


@dataclass(frozen=True)
class CatalogueEntry:
    """name, chain, source (citation), statement (the source's claim, or None), cuspidal (the claim as a bool or None)."""

    name: str
    chain: MDHChain
    source: str
    statement: str | None
    cuspidal: bool | None


CATALOGUE: dict[str, CatalogueEntry] = {
    "seed-fig2a": CatalogueEntry(
        "seed-fig2a", chain_from_design(PAPER_EXAMPLES["fig2a"]), _SEED,
        "d3 = 2, d4 = 1.5, r2 = 1 (d2 = 1): the internal boundary WS1 has four cusp points; one region with "
        "two IKS and one with four", True),
    "seed-fig2b": CatalogueEntry(
        "seed-fig2b", chain_from_design(PAPER_EXAMPLES["fig2b"]), "Baili, Wenger, Chablat 2004, Sec. III and Fig. 2b",
        "d3 = 3, d4 = 4, r2 = 3: case 3, two cusps on the internal boundary ('a fish with one tail')", True),
    "puma-like-offset": CatalogueEntry(
        "puma-like-offset",
        # a vertical joint followed by two parallel joints (alpha3 = 0), with a shoulder offset d2 so that
        # axes 1 and 2 neither meet nor are parallel; the point on the forearm, off axis 3
        MDHChain(alpha=[0.0, -np.pi / 2, 0.0], d=[0.0, 0.2, 1.0], r=[0.0, 0.15, 0.0], point=[0.8, 0.0, 0.1]),
        "Baili, Wenger, Chablat 2004, Sec. I",
        "a vertical revolute joint followed by two parallel joints, like the Puma: always noncuspidal, "
        "four IKS for all points of the workspace", False),
    "orthogonal-twist-80": CatalogueEntry(
        "orthogonal-twist-80",
        MDHChain(alpha=[0.0, -np.pi / 2, np.deg2rad(80.0)], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.0], point=[1.5, 0.0, 0.0]),
        "this project (seed-fig2a with alpha3 = 80 deg)", None, None),
}
