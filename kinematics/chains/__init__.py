"""Generic 3R positioning chains: descriptions (MDH, DH, POE), exact conversions, FK, Jacobian,
det(J) as a trigonometric polynomial, every IK solution, the singular set, cusps, nodes, aspects,
and batch counts over many chains.

The seed's orthogonal :class:`kinematics.Design` is the special case
:func:`chain_from_design`.
"""

from .analysis import ChainAnalysis, ChainCusp, analyse_chain
from .aspects import count_aspects, singular_crossings
from .batch import ChainCounts, analyse_chains, analyse_mdh_columns
from .catalogue import CATALOGUE, CatalogueEntry
from .conversions import chain_from_design, to_dh, to_mdh, to_poe
from .description import Chain, DHChain, MDHChain, POEChain
from .documents import CHAIN_COLUMNS, chain_document, column_chain, parse_chain_document, read_chain_document
from .family import TOL_FAMILY, family_lengths, in_seed_family
from .forward import base_cross_section, chain_forward, chain_frames, chain_jacobian
from .inverse import ChainIKSolutions, chain_inverse
from .nodes import ChainNode, find_nodes
from .polynomials import DetPolynomial, det_polynomial
from .singular import SingularComponent, singular_components
from .structure import ChainStructure, chain_structure

__all__ = [
    "CATALOGUE", "CatalogueEntry", "Chain", "ChainStructure", "chain_structure", "ChainAnalysis", "ChainCounts", "ChainCusp", "ChainIKSolutions", "ChainNode",
    "DHChain",
    "DetPolynomial", "MDHChain", "POEChain", "SingularComponent", "analyse_chain", "analyse_chains",
    "analyse_mdh_columns", "base_cross_section", "count_aspects", "find_nodes", "singular_crossings", "chain_forward",
    "chain_document", "chain_frames", "chain_from_design", "chain_inverse", "chain_jacobian", "det_polynomial",
    "singular_components", "to_dh", "to_mdh", "to_poe", "CHAIN_COLUMNS", "column_chain", "parse_chain_document",
    "read_chain_document", "TOL_FAMILY", "family_lengths", "in_seed_family",
]
