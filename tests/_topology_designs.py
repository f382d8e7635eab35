"""Shared test data of the topology tests: the WT table's example designs and designs next to each transition."""

from __future__ import annotations

import numpy as np

from kinematics.surfaces import surfaces
from kinematics.topology import topology_surfaces

#: The example of each topology stated by the paper, (d3, d4, r2) with d2 = 1.
WT_EXAMPLES = {
    1: (0.7, 0.3, 0.2), 2: (1.5, 0.7, 0.5), 3: (2.0, 1.5, 1.0), 4: (3.0, 4.0, 9.0), 5: (3.0, 4.0, 3.0),
    6: (3.0, 4.0, 2.0), 7: (2.0, 6.0, 1.0), 8: (0.5, 0.8, 0.2), 9: (0.5, 1.3, 0.2),
}
#: Relative distance of the "near a transition" designs (0.3 %).
NEAR = 3e-3


def surface_value(name: str, d3: float, r2: float) -> float:
    """d4 of a surface ('C1'..'C4' or a node transition 'WT2|WT3', ...) at (d3, r2), d2 = 1."""
    table = {**surfaces(1.0, d3, r2), **topology_surfaces(1.0, d3, r2)}
    return float(np.asarray(table[name]).ravel()[0])


#: (surface, d3, r2) triples where the surface exists and separates two topologies.
TRANSITIONS = [
    ("C1", 0.5, 0.4), ("C1", 2.0, 1.0), ("C2", 1.5, 0.5), ("C2", 0.6, 0.8), ("C3", 2.0, 0.5), ("C3", 3.0, 2.0),
    ("C4", 0.5, 0.4), ("C4", 0.7, 0.5), ("WT2|WT3", 1.5, 0.5), ("WT2|WT3", 0.4, 1.5), ("WT3|WT4", 3.0, 9.0),
    ("WT3|WT4", 2.0, 3.0), ("WT5|WT6", 3.0, 2.5), ("WT5|WT6", 0.9, 1.0), ("WT8|WT9", 0.5, 0.2),
    ("WT8|WT9", 0.3, 1.0),
]
