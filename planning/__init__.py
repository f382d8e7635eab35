"""Nonsingular posture changes: aspects, OMPL search, CasADi optimisation, certification, the oracle.

Everything works for the seed's orthogonal ``Design`` and for any generic 3R chain
(``kinematics.chains``: MDHChain, DHChain, POEChain) through one abstraction,
:mod:`planning.model` (:func:`planning.model.as_model`).

Modules (one concept each):

* :mod:`planning.base`     - PlanningModel (ABC): FK, Jacobian, IK, det(J) terms, cusps, what the oracle reads
* :mod:`planning.model`    - as_model: the model of a Design or a chain
* :mod:`planning.design_model` - DesignModel: the seed's design through its closed forms (the fast path)
* :mod:`planning.mdh_model` - ChainModel: any generic chain in MDH form (the general one); its cusps
  :mod:`planning.mdh_cusps`, those the sampled analysis can miss :mod:`planning.hidden_cusps`,
  :mod:`planning.kappa_guard`
* :mod:`planning.mp_kinematics` - 60-digit kernels (FK, a chain's Jacobian and exact det(J) terms)

* :mod:`planning.aspects`  - label_aspects: connected components of det(J) != 0 on the torus
* :mod:`planning.box_aspects` - box_aspects / box_lifts: the components inside a joint-limit box (no wrap across
  a limited joint); :mod:`planning.box_records` - classify's ``"within_limits"`` block
* :mod:`planning.search`   - search_path: OMPL search with s det(J) >= margin
* :mod:`planning.optimize` - optimize_path: CasADi/IPOPT optimisation with certifiable steps
* :mod:`planning.certify`  - certify_path: proof that a path is a nonsingular posture change
* :mod:`planning.limits`   - joint limits on a path: the certificate's box check (waypoints suffice: convex box)
* :mod:`planning.box_search` - search_in_box / search_within: OMPL bounded on the limited joints
* :mod:`planning.within_limits` - the oracle's question within joint limits: the box sample and the verdict
* :mod:`planning.endpoints` - the ends are two distinct exact IK solutions (Newton-Kantorovich)
* :mod:`planning.exact`    - 60-digit FK (mpmath) and snapping a configuration onto a point
* :mod:`planning.lens`     - the witness construction for cusps beside a singular line
* :mod:`planning.witness`  - find_witness: certified witness near the cusps
* :mod:`planning.evidence` - sample_evidence: seeded points and the aspects of their IK solutions
* :mod:`planning.budget`   - OracleBudget: the limits of one oracle run
* :mod:`planning.options`  - SearchOptions, OptimizationOptions: how posture changes are searched and optimised
* :mod:`planning.oracle`   - cuspidality_oracle (one oracle: a Design or any chain)
* :mod:`planning.verdict`  - OracleEvidence (typed) and the verdict rules that read it
* :mod:`planning.posture`  - posture_change (one posture change: a Design or any chain)
* :mod:`planning.paths`    - path conventions (continuous angles, steps <= 0.1 rad)
* :mod:`planning.scale`    - the normalised design and the supported range of length ratios
* :mod:`planning.parallel` - parallel_map: the one ordered process map

det(J) and its bounds are :mod:`kinematics.det_form`.
"""

from .aspects import AspectMap, label_aspects
from .certify import Certificate, certify_path
from .optimize import OptimizationResult, optimize_path
from .options import OptimizationOptions, SearchOptions
from .oracle import OracleBudget, OracleEvidence, OracleResult, Witness, cuspidality_oracle
from .posture import PostureChange, posture_change
from .search import SearchResult, search_path

__all__ = [
    "AspectMap",
    "Certificate",
    "OptimizationResult",
    "OptimizationOptions",
    "OracleBudget",
    "OracleEvidence",
    "OracleResult",
    "PostureChange",
    "SearchOptions",
    "SearchResult",
    "Witness",
    "certify_path",
    "cuspidality_oracle",
    "label_aspects",
    "optimize_path",
    "posture_change",
    "search_path",
]
