"""Distance of the seed's designs to its surfaces, along d4: the "farther than 1 %" of the acceptance.

For a design and every surface C that exists at its (d3, r2),

    rel_C = |d4 - C(d2, d3, r2)| / C(d2, d3, r2),

and the distance is the smallest rel_C (``inf`` if no surface exists there), with the index of the
nearest (1 + index into the list of surfaces; 0: none). A design is *far from every surface* when
its distance exceeds :data:`FAR_FROM_SURFACE` (= 0.01). The distance is measured along d4 (the
paper's sections are graphs d4 = C(d3)). The five-domain surfaces are C1..C4
(:func:`surface_distance`); the topology surfaces add the four node transitions
(:func:`atlas.topology.topology_surface_distance`).
"""

from __future__ import annotations

import numpy as np

from kinematics.surfaces import surfaces

__all__ = ["FAR_FROM_SURFACE", "DOMAIN_SURFACES", "nearest_relative_distance", "surface_distance"]

#: Relative distance beyond which a design counts as "farther than 1 % from every surface".
FAR_FROM_SURFACE = 0.01
#: The surfaces that separate the five domains (``nearest_surface`` - 1).
DOMAIN_SURFACES = ("C1", "C2", "C3", "C4")


def nearest_relative_distance(d4: np.ndarray, curves: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Smallest |d4 - C| / C over the surface values ``curves`` (each of d4's shape, NaN where C does not exist).

    Returns (distance, inf where no surface exists; nearest, 1 + index into ``curves``, 0 if none).
    """
    rel = []
    for C in curves:
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.abs(d4 - C) / C
        rel.append(np.where(np.isfinite(r), r, np.inf))
    rel = np.stack(rel)
    best = np.argmin(rel, axis=0)
    dist = np.take_along_axis(rel, best[None], axis=0)[0]
    return dist, np.where(np.isfinite(dist), best + 1, 0)


def surface_distance(d2, d3, d4, r2) -> tuple[np.ndarray, np.ndarray]:
    """Smallest relative distance |d4 - C| / C over the surfaces C1..C4 that exist, and which (1..4, 0 none).

    d3, d4, r2: arrays of one shape (k,); returns (distance (k,) float, nearest (k,) int).
    """
    S = surfaces(d2, d3, r2)
    return nearest_relative_distance(np.asarray(d4, dtype=float), [S[name] for name in DOMAIN_SURFACES])
