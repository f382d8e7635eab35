"""The seed's orthogonal family among the chains of an atlas, its counts checked against the seed's own code.

A chain of the ``--chains-csv`` columns is the seed's design (d2, d3, d4, r2)
(:func:`kinematics.chains.chain_from_design`) when alpha2 = -90 deg, alpha3 = 90 deg, r3 = r4 = 0
(angles within :data:`TOL_ANGLE` rad, offsets within :data:`TOL_OFFSET` of the chain's length scale)
and d2, d3, d4 > 0, r2 != 0 (r2 = 0 is the seed's non-generic case): :func:`seed_family_mask`, the one
test the atlas uses. For those chains the atlas recomputes the counts with the orthogonal family's code,
which the five-domain atlas uses and which the paper's surfaces confirm (``docs/atlas.md``): cusps =
inner + outer and max IKS from :func:`kinematics.classification.classify_batch`, nodes and exact aspects
from :func:`kinematics.topology.topology_batch`, and compares them count by count
(:func:`compare_with_seed`).

Topology of a chain (a chain sweep with ``topology``): nodes and exact aspects are counted for every
chain (``atlas.mdh.CHAIN_FIELDS``); the WT1..WT9 label is defined for the seed's family only
(:func:`chain_topology_fields`: the seed's numeric label there, :data:`NOT_IN_SEED_FAMILY` elsewhere).
Holes and tree codes of a generic chain are not computed: the library has no per-chain tree code yet
(:data:`TREE_CODE_REASON`; the seam is :func:`chain_topology_fields`).
"""

from __future__ import annotations

import math

import numpy as np

from kinematics.classification import classify_batch

__all__ = ["CHAIN_PARAMETERS", "TOL_ANGLE", "TOL_OFFSET", "seed_family_mask", "seed_counts", "compare_with_seed",
           "MAX_LISTED", "CHAIN_TOPOLOGY_FIELDS", "NOT_IN_SEED_FAMILY", "chain_topology_fields", "TREE_CODE_REASON",
           "WT_REASON"]

#: The ``--chains-csv`` columns, in their order (the parameters of :data:`atlas.mdh.CHAINS`).
CHAIN_PARAMETERS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")
#: |alpha2 + pi/2| and |alpha3 - pi/2| (rad) within which a chain is in the seed's family.
TOL_ANGLE = 1e-12
#: |r3| and |r4| relative to the length scale within which a chain is in the seed's family.
TOL_OFFSET = 1e-12
#: Mismatches listed one by one in the comparison (all are counted).
MAX_LISTED = 50
_COUNTS = ("cusps", "max_iks", "cuspidal", "nodes", "aspects")

#: Per-chain fields of a chain sweep with topology: ``seed_topology``, the WT label 1..9 of a chain of the
#: seed's family (0: its counts match no row of the WT table), :data:`NOT_IN_SEED_FAMILY` for any other chain.
CHAIN_TOPOLOGY_FIELDS: dict[str, str] = {"seed_topology": "i1"}
#: ``seed_topology`` of a chain outside the seed's family: no WT label is defined there.
NOT_IN_SEED_FAMILY = -1
#: Why a chain outside the seed's family has no WT label.
WT_REASON = "the WT1..WT9 labels are defined for the seed's orthogonal family only"
#: Why no chain gets holes or a tree code in the atlas (yet).
TREE_CODE_REASON = ("holes and tree codes of a chain are not computed by the library yet "
                    "(the atlas seam: atlas.seed_family.chain_topology_fields)")


def seed_family_mask(cols: dict[str, np.ndarray]) -> np.ndarray:
    """Which chains (the eight column arrays, one shape) are designs of the seed's orthogonal family."""
    a2, d2, r2, a3, d3, r3, d4, r4 = (np.asarray(cols[k], dtype=float) for k in CHAIN_PARAMETERS)
    L = np.abs(d2) + np.abs(r2) + np.abs(d3) + np.abs(r3) + np.hypot(d4, r4)
    return ((np.abs(a2 + math.pi / 2) <= TOL_ANGLE) & (np.abs(a3 - math.pi / 2) <= TOL_ANGLE)
            & (np.abs(r3) <= TOL_OFFSET * L) & (np.abs(r4) <= TOL_OFFSET * L)
            & (d2 > 0) & (d3 > 0) & (d4 > 0) & (r2 != 0))


def chain_topology_fields(cols: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """:data:`CHAIN_TOPOLOGY_FIELDS` of the chains ``cols`` (the eight column arrays, each (k,)): the seed's
    numeric WT label (:func:`kinematics.topology.topology_batch`, its default samples) where
    :func:`seed_family_mask`, else :data:`NOT_IN_SEED_FAMILY`. Runs in the calling thread."""
    # kinematics.topology loads scipy.sparse; the command line imports this module (via atlas.spec) for its parser
    from kinematics.topology import topology_batch

    mask = seed_family_mask(cols)
    label = np.full(mask.shape, NOT_IN_SEED_FAMILY, dtype=np.int8)
    if mask.any():
        t = topology_batch(*(np.asarray(cols[k], dtype=float)[mask] for k in ("d2", "d3", "d4", "r2")), workers=1)
        label[mask] = np.asarray(t.numeric)
    return {"seed_topology": label}


def seed_counts(d2, d3, d4, r2) -> dict[str, np.ndarray]:
    """Counts of the seed's designs (1-D arrays) from the orthogonal family's code (module docstring), at
    its default samples; ``classified``: the rows that code classifies (a numeric domain 1..5)."""
    from kinematics.topology import topology_batch  # scipy.sparse: see chain_topology_fields

    b = classify_batch(d2, d3, d4, r2, workers=1)
    t = topology_batch(d2, d3, d4, r2, workers=1)
    cusps = np.asarray(b.inner, dtype=int) + np.asarray(b.outer, dtype=int)
    # on a surface or a node transition (a tangency) nodes and aspects are not defined, as in the seed's records
    # (kinematics.topology.topology_records: null) and the chain batch (-1 and 0): not counts to compare
    tangency = np.asarray(t.on_surface) != ""
    return {"cusps": cusps, "max_iks": np.asarray(b.max_iks, dtype=int), "cuspidal": cusps > 0,
            "nodes": np.where(tangency, -1, np.asarray(t.nodes, dtype=int)),
            "aspects": np.where(tangency, 0, np.asarray(t.aspects, dtype=int)),
            "numeric_domain": np.asarray(b.numeric_domain, dtype=int),
            "classified": np.asarray(b.numeric_domain) > 0}


def compare_with_seed(cols: dict[str, np.ndarray], counts: dict[str, np.ndarray]) -> dict:
    """The chain counts ``counts`` (arrays like ``cols``) against :func:`seed_counts` on the orthogonal chains.

    Returns (JSON-ready) ``designs`` (orthogonal chains classified by the seed's code), per count
    ``{"agree": k, "disagree": m}``, ``all_agree`` (every count of every design), the seed's numeric
    domains met, and up to :data:`MAX_LISTED` mismatching designs (d2, d3, d4, r2 and both counts).
    """
    mask = seed_family_mask(cols).ravel()
    flat = {k: np.asarray(v).ravel()[mask] for k, v in cols.items()}
    out = {"designs": 0, "not_classified_by_seed": 0, "counts": {}, "all_agree": None, "domains": {},
           "mismatches": [], "mismatches_listed": 0}
    if not mask.any():
        return out
    seed = seed_counts(flat["d2"], flat["d3"], flat["d4"], flat["r2"])
    ok = seed["classified"]
    out["designs"] = int(ok.sum())
    out["not_classified_by_seed"] = int((~ok).sum())
    chain = {k: np.asarray(counts[k]).ravel()[mask][ok] for k in _COUNTS}
    bad = np.zeros(int(ok.sum()), dtype=bool)
    for k in _COUNTS:
        diff = chain[k] != seed[k][ok]
        out["counts"][k] = {"agree": int((~diff).sum()), "disagree": int(diff.sum())}
        bad |= diff
    out["all_agree"] = not bad.any()
    vals, n = np.unique(seed["numeric_domain"][ok], return_counts=True)
    out["domains"] = {str(int(v)): int(c) for v, c in zip(vals, n)}
    for i in np.flatnonzero(bad)[:MAX_LISTED]:
        out["mismatches"].append({
            "design": {k: float(flat[k][ok][i]) for k in ("d2", "d3", "d4", "r2")},
            "chain": {k: _plain(chain[k][i]) for k in _COUNTS},
            "seed": {k: _plain(seed[k][ok][i]) for k in _COUNTS}})
    out["mismatches_listed"] = len(out["mismatches"])
    return out


def _plain(v):
    return bool(v) if isinstance(v, (bool, np.bool_)) else int(v)
