"""The chain document of a planning model (planning.mdh_model.chain_document) is the library's, read back by the
library's reader, also for a chain whose MDH form has a base transform (it used to write a "base" key the reader
refuses)."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics.chains import MDHChain, POEChain, chain_forward
from kinematics.chains.documents import in_unit, parse_chain_document
from kinematics.chains.forward import as_mdh
from planning.mdh_model import chain_document

#: FK of the document read back against the chain's (lengths of order 1; the POE form is a conversion).
TOL_FK = 1e-12


def test_an_mdh_chain_without_base_is_written_as_its_parameters():
    c = MDHChain(alpha=[0.0, -1.2, 0.9], d=[0.0, 1.0, 2.0], r=[0.0, 0.5, 0.25], theta_offset=[0.0, 0.1, -0.2],
                 point=[1.5, 0.0, 0.3])
    assert chain_document(c) == {
        "convention": "mdh", "point": [1.5, 0.0, 0.3],
        "joints": [{"alpha": a, "d": d, "r": r, "theta_offset": t}
                   for a, d, r, t in zip([0.0, -1.2, 0.9], [0.0, 1.0, 2.0], [0.0, 0.5, 0.25], [0.0, 0.1, -0.2])]}


@pytest.mark.parametrize("axis", [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
def test_a_chain_with_a_base_is_written_so_the_reader_reads_it_back(axis, rng):
    poe = POEChain(H=[axis, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                   P=[[0.3, -0.2, 0.5], [0.1, 0.0, 0.7], [0.0, 0.4, 0.9], [0.6, 0.1, 0.2]])
    mdh = as_mdh(poe)
    assert not np.array_equal(mdh.base, np.eye(4))  # the case: a base the MDH document cannot hold
    doc = chain_document(mdh)
    _, back, unit = parse_chain_document(doc)  # raised InvalidInputError on the "base" key before
    q = rng.uniform(-np.pi, np.pi, (64, 3))
    np.testing.assert_allclose(chain_forward(as_mdh(in_unit(back, unit)), q), chain_forward(mdh, q),
                               rtol=0, atol=TOL_FK)
