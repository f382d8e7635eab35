"""planning.cuspidality_oracle and planning.posture_change on generic 3R chains.

Every witness is re-checked with kinematics.chains only (its FK, IK and Jacobian): the ends reach
the witness point, are two distinct entries of chain_inverse's solutions of that point, and
np.linalg.det(chain_jacobian) keeps one sign along the path resampled densely. The verdicts are
compared with the numeric verdict (a cusp exists, kinematics.chains.analyse_chain) and, for the
orthogonal family given as a chain, with the Design oracle.
"""

import json

import numpy as np
import pytest

from kinematics import DegenerateDesignError, Design, InvalidInputError, UnreachablePointError
from kinematics.chains import (CATALOGUE, MDHChain, analyse_chain, chain_forward, chain_from_design, chain_inverse,
                               chain_jacobian, to_dh, to_mdh, to_poe)
from kinematics.surfaces import c4
from planning import cuspidality_oracle, posture_change
from planning.paths import densify

from tests.kinematics.chains._chains import random_dh, random_mdh, random_poe, wrapped

#: |FK(end) - point| relative to the length scale.
TOL_POINT = 1e-9
#: Two IK solutions are the same row of chain_inverse when closer than this (rad).
TOL_SAME = 1e-7


def _seeded_chains():
    rng = np.random.default_rng(2022)
    return [gen(rng) for gen in (random_mdh, random_dh, random_poe) for _ in range(3)]


def _check_ends(chain, point, start, goal, path):
    """Independent re-check (kinematics.chains only) of a posture change between start and goal."""
    L = to_mdh_of(chain).length_scale
    fk = chain_forward(chain, np.array([start, goal]))
    assert np.linalg.norm(fk - point, axis=1).max() <= TOL_POINT * L
    ik = chain_inverse(chain, point)
    Q = ik.q[: int(ik.count)]
    rows = [int(np.argmin(np.linalg.norm(wrapped(Q - q), axis=1))) for q in (start, goal)]
    for q, k in zip((start, goal), rows):
        assert np.linalg.norm(wrapped(Q[k] - q)) <= TOL_SAME
    assert rows[0] != rows[1]
    assert np.allclose(wrapped(path[-1] - goal), 0.0, atol=1e-12) and np.array_equal(path[0], start)
    dense = densify(path, 2e-3)
    d = np.linalg.det(chain_jacobian(chain, dense))
    assert np.all(np.sign(d) == np.sign(d[0])) and d[0] != 0


def to_mdh_of(chain):
    return chain if isinstance(chain, MDHChain) else to_mdh(chain)


@pytest.mark.parametrize("k", range(9))
def test_random_chains_agree_with_the_numeric_verdict(k):
    chain = _seeded_chains()[k]
    numeric = analyse_chain(chain)
    r = cuspidality_oracle(chain, seed=0)
    assert r.verdict == ("cuspidal" if numeric.cuspidal else "noncuspidal")
    assert (r.witness is not None) == (r.verdict == "cuspidal")
    if r.witness is not None:
        w = r.witness
        assert w.certified
        _check_ends(chain, w.point, w.start, w.goal, w.path)
    d = json.loads(json.dumps(r.as_dict()))
    assert set(d) == {"chain", "verdict", "witness", "evidence"} and d["evidence"]["cusps"] == len(numeric.cusps)


def test_the_same_chain_in_three_conventions_gets_the_same_verdict():
    chain = CATALOGUE["orthogonal-twist-80"].chain
    verdicts = {cuspidality_oracle(c).verdict for c in (chain, to_dh(chain), to_poe(chain))}
    assert verdicts == {"cuspidal"}


@pytest.mark.parametrize("design", [Design(d3=2.0, d4=1.5, r2=1.0), Design(d3=3.0, d4=4.0, r2=3.0),
                                    Design(d3=0.5, d4=0.3, r2=0.4), Design(d3=1.2, d4=3.5, r2=0.6),
                                    Design(d3=0.7, d4=float(c4(1.0, 0.7, 0.5)) * 0.999, r2=0.5)])
def test_the_orthogonal_family_as_a_chain_agrees_with_the_design_oracle(design):
    r = cuspidality_oracle(chain_from_design(design))
    assert r.verdict == cuspidality_oracle(design).verdict
    if r.witness is not None:
        _check_ends(chain_from_design(design), r.witness.point, r.witness.start, r.witness.goal, r.witness.path)


def test_noncuspidal_chains_get_noncuspidal_with_evidence():
    puma = cuspidality_oracle(CATALOGUE["puma-like-offset"].chain)
    assert puma.verdict == "noncuspidal" and puma.evidence["generic"] is False
    assert puma.evidence["sample"]["points_with_two_solutions_in_one_aspect"] == 0
    domain1 = cuspidality_oracle(chain_from_design(Design(d3=0.5, d4=0.3, r2=0.4)))
    assert domain1.verdict == "noncuspidal" and domain1.evidence["cusps"] == 0 and domain1.witness is None


@pytest.mark.parametrize("d3, r2, eps", [(0.7, 0.5, 1e-5), (0.5, 0.4, 1e-8), (0.5, 0.4, 1e-10)])
def test_a_cusp_beside_a_singular_line_without_witness_is_inconclusive(d3, r2, eps):
    """Closer to C4 only the orthogonal family's lens construction certifies; as a chain: inconclusive.

    At 1e-8 and below the two cusps lie between two samples of the singular curve and no cusp is found;
    the crossing of S1 with the point-image line A = 0 still forbids 'noncuspidal' (planning.hidden_cusps).
    """
    design = Design(d3=d3, d4=float(c4(1.0, d3, r2)) * (1 - eps), r2=r2)
    r = cuspidality_oracle(chain_from_design(design))
    assert r.verdict == "inconclusive" and r.witness is None
    assert r.evidence["cusps"] + r.evidence["lens_crossings"] >= 1


def test_same_seed_same_result_and_exact_scaling():
    chain = _seeded_chains()[0]
    a, b = cuspidality_oracle(chain, seed=3), cuspidality_oracle(chain, seed=3)
    assert a.as_dict() == b.as_dict()
    m = to_mdh_of(chain)
    big = MDHChain(alpha=m.alpha, d=m.d * 4.0, r=m.r * 4.0, theta_offset=m.theta_offset, point=m.point * 4.0,
                   base=m.base)
    c = cuspidality_oracle(big, seed=3)
    assert c.verdict == a.verdict
    assert np.array_equal(np.array(c.evidence["cusp_points"]), 4.0 * np.array(a.evidence["cusp_points"]))
    if a.witness is not None:
        assert np.array_equal(c.witness.point, 4.0 * a.witness.point)
        assert np.array_equal(c.witness.path, a.witness.path)


def test_chain_posture_change_without_and_with_a_point():
    chain = CATALOGUE["orthogonal-twist-80"].chain
    res = posture_change(chain)
    assert res.success and res.certificate.certified and res.chain is chain and res.design is None
    _check_ends(chain, res.point, res.start, res.goal, res.path)
    d = json.loads(json.dumps(res.as_dict()))
    assert "chain" in d and d["certified"] is True
    again = posture_change(chain, res.point, objective="clearance")
    assert again.success
    _check_ends(chain, res.point, again.start, again.goal, again.path)
    with pytest.raises(UnreachablePointError):
        posture_change(chain, [100.0, 0.0, 0.0])


def test_bad_and_non_generic_chains_raise_clear_errors():
    with pytest.raises(InvalidInputError):  # the one oracle takes a Design or a chain, nothing else
        cuspidality_oracle("not a chain")
    with pytest.raises(InvalidInputError):
        posture_change("not a chain")
    parallel = MDHChain(alpha=[0.0, 0.0, 1.0], d=[0.0, 1.0, 1.0], r=[0.0, 0.0, 0.0], point=[1.0, 0.0, 0.0])
    with pytest.raises(DegenerateDesignError):
        cuspidality_oracle(parallel)
    with pytest.raises(DegenerateDesignError):
        posture_change(parallel, [1.0, 0.5, 0.5])
    # axes 1 and 2 meeting: answered (kinematics.chains.meeting: noncuspidal by a theorem), no posture change
    meeting = MDHChain(alpha=[0.0, 1.0, 0.5], d=[0.0, 0.0, 1.0], r=[0.0, 1.0, 0.0], point=[1.0, 0.0, 0.0])
    assert cuspidality_oracle(meeting, seed=1).verdict == "noncuspidal"
    assert not posture_change(meeting, [1.0, 0.5, 0.5]).success
    with pytest.raises(InvalidInputError):
        cuspidality_oracle(CATALOGUE["seed-fig2a"].chain, seed=-1)


def test_a_chain_with_det_at_rounding_level_on_grid_points():
    """Helper A's atlas chain (alpha3 = 83.4 deg, d4 = 0.198): det(J) ~ 1e-19 at grid points of the aspects'
    labelling; the neck merges take the grid's signs (a fresh evaluation gave 0 and an InvalidInputError)."""
    chain = MDHChain(alpha=[0, -np.pi / 2, 1.4556045961632706], d=[0, 1, 0.7], r=[0, 1, 0],
                     point=[0.19824120603015077, 0, 0])
    r = cuspidality_oracle(chain, seed=2416193258)
    assert r.verdict == ("cuspidal" if analyse_chain(chain).cuspidal else "noncuspidal")
