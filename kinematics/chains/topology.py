"""The workspace-section topology of any 3R chain: nodes, exact aspects, holes, tree code, and the WT label.

For a chain (MDH, DH or POE) the record holds

* the nodes (kinematics.chains.nodes) and their points (rho, z) in the chain's base frame
  (kinematics.chains.base_cross_section), the exact number of aspects (kinematics.chains.aspects), both from
  :func:`kinematics.chains.analyse_chain`;
* the faces of the half cross-section (kinematics.chains.faces, the definition of the seed family's
  kinematics.regions): holes, axis voids and the tree code (holes, 2-IKS regions, 4-IKS regions);
* the WT1..WT9 label (Baili, Wenger, Chablat 2004) where the chain is the seed's orthogonal design ``design``
  (the caller decides membership of the family; the label is :func:`kinematics.topology.topology` of that design
  with the numeric domain of :func:`kinematics.classification.classify`, exactly as ``classify --topology`` of
  the design), else None with the reason.

A chain that is not generic for the section gets None for the node points, the tree code, the holes and the
axis voids, with the reason (``section_reason``): a special position of its axes (kinematics.chains.structure:
axes 2 and 3 parallel, the orthogonal family with r2 = 0; the structures the analysis refuses raise
DegenerateDesignError as in analyse_chain), or a sampled degeneracy of analyse_chain (two singular components
cross, a continuum of nodes, a point with infinitely many IK solutions on the boundary, aspects not defined to
rounding). Singular lines are allowed: their images are isolated points, which split no face (the seed's WT4,
WT5, WT7). Where the sweep's checks fail (kinematics.chains.faces) the chain is sampled again with RESAMPLE times
the samples, then None with the reason.

The batch (:func:`chain_topologies`) is the single chain's function on every row: a row's record never depends on
the other rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..angles import wrap_angle
from ..classification import classify
from ..design import Design
from ..errors import InvalidDesignError
from ..topology import topology
from .analysis import NON_GENERIC, ChainAnalysis, analyse_chain
from .aspects import TOL_ON_LINE, singular_crossings
from .faces import SectionFaces, section_faces
from .forward import as_mdh, base_cross_section
from .singular import DEFAULT_SAMPLES
from .structure import chain_structure

__all__ = ["ChainTopology", "chain_topology", "chain_topologies", "RESAMPLE", "NOT_IN_FAMILY"]

#: The sweep is run again on the singular set sampled with this factor when its checks fail.
RESAMPLE = 4
#: The reason of a null WT label for a chain outside the seed's family.
NOT_IN_FAMILY = "not in the seed's orthogonal family (the WT1..WT9 classification is defined there only)"
#: The sampled degeneracies of analyse_chain that leave the section's faces well defined: singular lines, and
#: crossings of the singular set where every one of them lies on a line (a loop through a line: its image passes
#: through the line's image point, a line node).
_LINE, _CROSSING = NON_GENERIC["line"], NON_GENERIC["crossing"]


@dataclass(frozen=True)
class ChainTopology:
    """The section topology of one chain (module docstring).

    nodes : int | None, the number of nodes; node_points : (k, 2) (rho, z) in the chain's base frame, chain unit,
    sorted by z then rho, or None (a chain not generic for the section); aspects : int | None;
    faces : SectionFaces | None (holes, regions2, regions4, axis_voids); section_reason : why node_points / faces
    are None, else None; wt : 1..9 or None; wt_reason : why wt is None, else None; analytic : the analytic topology fields of the seed's design
    ({'topology', 'topology_surfaces', 'topology_on_surface'}) for a chain in the family, else None.
    """

    nodes: int | None
    node_points: np.ndarray | None
    aspects: int | None
    faces: SectionFaces | None
    section_reason: str | None
    wt: int | None
    wt_reason: str | None
    analytic: dict | None = None

    def numeric_fields(self, unit: float = 1.0) -> dict:
        """The fields ``classify --chain F --topology`` adds to the record's ``numeric`` object (lengths times
        ``unit``): topology, topology_reason, node_points, tree_code, holes, axis_voids, section_reason."""
        f = self.faces
        return {"topology": None if self.wt is None else f"WT{self.wt}", "topology_reason": self.wt_reason,
                "node_points": None if self.node_points is None else (self.node_points * unit).tolist(),
                "tree_code": None if f is None else list(f.code), "holes": None if f is None else f.holes,
                "axis_voids": None if f is None else f.axis_voids, "section_reason": self.section_reason}


def _faces(chain, a: ChainAnalysis, samples: int) -> tuple[ChainAnalysis, SectionFaces | None, str | None]:
    """(the analysis used, the faces or None, the reason) of a chain whose analysis ``a`` is generic for the section;
    sampled again with RESAMPLE times the samples where the sweep's checks fail."""
    c = as_mdh(chain)
    reason = None
    for attempt in (0, 1):
        if attempt:
            a = analyse_chain(chain, RESAMPLE * samples)
            if a.nodes is None:
                return a, None, reason
        loops = [comp.q for comp, point in zip(a.components, a.point_image) if not point]
        breaks = np.array([n.qa[1:] for n in a.nodes] + [n.qb[1:] for n in a.nodes]
                          + [cu.q[1:] for cu in a.cusps]).reshape(-1, 2)
        faces, reason = section_faces(c, loops, breaks)
        if faces is not None:
            return a, faces, None
    return a, None, reason


def _crossings_on_lines(c, a: ChainAnalysis) -> bool:
    """There is a singular line and every crossing of the singular set (kinematics.chains.singular_crossings) lies
    on one, to the line tolerance of kinematics.chains.aspects (TOL_ON_LINE, rad in q3)."""
    lines = np.array([float(comp.q[0, 1]) for comp in a.components if comp.kind == "line"])
    if not lines.size:
        return False
    X = singular_crossings(c, lines.tolist())
    return bool(np.all(np.abs(wrap_angle(X[:, 1:2] - lines[None, :])).min(axis=1) <= TOL_ON_LINE))


def _section(chain, samples: int) -> tuple[ChainAnalysis, SectionFaces | None, str | None, bool]:
    """(analysis, faces, reason, generic): the faces of a chain, None with the reason where it is not generic for
    them (generic False) or the sweep's checks fail."""
    a = analyse_chain(chain, samples)  # raises DegenerateDesignError for the structures it refuses
    s = chain_structure(chain)
    if s.reasons:
        return a, None, "non-generic chain: " + "; ".join(s.reasons), False
    bad = [r for r in a.non_generic if r != _LINE and not (r == _CROSSING and _crossings_on_lines(as_mdh(chain), a))]
    if bad or a.nodes is None:
        return a, None, "non-generic chain: " + "; ".join(bad or ["the nodes are not isolated points"]), False
    return (*_faces(chain, a, samples), True)


def _wt_label(design: Design | None) -> tuple[int | None, str | None, dict | None]:
    """(WT label, reason it is None, analytic topology fields) of the seed's design of a chain in the family."""
    if design is None:
        return None, NOT_IN_FAMILY, None
    try:
        t = topology(design, numeric_domain=classify(design).numeric_domain)
    except InvalidDesignError as exc:  # e.g. ratios outside the supported range: the classification's own line
        return None, str(exc).splitlines()[0], None
    record = t.as_dict()
    if t.numeric:
        return int(t.numeric), None, record["analytic"]
    on = record["analytic"]["topology_on_surface"]
    if on == "r2":
        why = "the seed's design has r2 = 0 (non-generic)"
    elif on:
        why = f"the seed's design lies on the surface {on} (a transition: the topology is not defined there)"
    else:
        why = ("the seed's design has no numeric WT label (no numeric domain, nodes not counted next to C1, or a "
               "domain and node counts that match no row of the WT table)")
    return None, why, record["analytic"]


def chain_topology(chain: object, design: Design | None = None, samples: int = DEFAULT_SAMPLES) -> ChainTopology:
    """The section topology of ``chain`` (MDHChain | DHChain | POEChain, module docstring).

    Parameters
    ----------
    chain : the chain, lengths in any one unit (node points in that unit)
    design : the seed's orthogonal design the chain is (the caller's decision of the family), or None
    samples : grid points over q3 of the singular set (kinematics.chains.singular)

    Raises
    ------
    DegenerateDesignError
        where :func:`kinematics.chains.analyse_chain` does (axes 1 and 2 parallel or meeting, det(J) = 0
        identically, the singular set not resolved by sampling).
    """
    a, faces, reason, generic = _section(chain, samples)
    wt, wt_reason, analytic = _wt_label(design)
    points = None
    if generic:
        pts = base_cross_section(chain, np.array([n.qa for n in a.nodes]).reshape(-1, 3))
        points = pts[np.lexsort((pts[:, 0], pts[:, 1]))]
    return ChainTopology(nodes=None if a.nodes is None else len(a.nodes), node_points=points, aspects=a.aspects,
                         faces=faces, section_reason=reason, wt=wt, wt_reason=wt_reason, analytic=analytic)


def chain_topologies(chains: list, designs: list[Design | None] | None = None,
                     samples: int = DEFAULT_SAMPLES) -> list[ChainTopology]:
    """:func:`chain_topology` of every chain (``designs`` per chain, default None), in order; row-independent."""
    designs = [None] * len(chains) if designs is None else list(designs)
    return [chain_topology(c, d, samples) for c, d in zip(chains, designs)]
