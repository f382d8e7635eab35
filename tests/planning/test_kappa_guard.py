"""planning.kappa_guard: no 'noncuspidal' verdict for a chain whose cusps hide between the samples of a loop.

Orthogonal designs given as chains just above C1 (kinematics.surfaces; domain 2, four cusps born in
two pairs at C1) and around C2 are cuspidal; below C1 they are not (condition (7)). The cusps the
guard finds are checked against analyse_chain at 32 times its default sampling and with
kinematics.chains.boundary's own kappa (an implementation independent of planning.hidden_cusps').
"""

import numpy as np
import pytest

from kinematics import Design
from kinematics.chains import CATALOGUE, analyse_chain, chain_from_design
from kinematics.chains.boundary import det_coefficients, det_value, ik_maps, kappa, shoulder_parameters
from kinematics.surfaces import c1, c2
from planning import cuspidality_oracle
from planning.model import as_model

#: Seeded (d3, r2) of orthogonal designs (d2 = 1) on both sides of C1 and C2.
DESIGNS = [(0.6884, 1.0)] + [tuple(v) for v in np.random.default_rng(11).uniform([0.3, 0.3], [2.5, 2.0], (2, 2))]
EPS = (1e-3, 1e-4, 1e-5, 1e-6)
#: A guard cusp and a cusp of the finely sampled analysis are the same when this close (rad).
TOL_SAME_CUSP = 1e-5
#: |det J| / L^3 and |kappa| / |f|_1 at a located cusp.
TOL_ON_CUSP = 1e-9


def _chain(d3, r2, surface, eps):
    d4 = float(surface(1.0, d3, r2)) * (1.0 + eps)
    return chain_from_design(Design(d2=1.0, d3=d3, d4=d4, r2=r2))


def _never_wrongly_noncuspidal(r):
    assert r.verdict in ("cuspidal", "inconclusive")
    if r.verdict == "cuspidal":
        assert r.witness is not None and r.witness.certified
    else:
        assert r.evidence["reason"]


@pytest.mark.parametrize("d3, r2", DESIGNS)
@pytest.mark.parametrize("surface", [c1, c2], ids=["C1", "C2"])
def test_just_above_c1_and_around_c2_is_never_noncuspidal(d3, r2, surface):
    for eps in EPS:
        _never_wrongly_noncuspidal(cuspidality_oracle(_chain(d3, r2, surface, eps)))
        if surface is c2:
            _never_wrongly_noncuspidal(cuspidality_oracle(_chain(d3, r2, surface, -eps)))


@pytest.mark.parametrize("d3, r2", DESIGNS)
def test_just_below_c1_stays_noncuspidal_with_the_guard_in_the_evidence(d3, r2):
    for eps in EPS:
        r = cuspidality_oracle(_chain(d3, r2, c1, -eps))
        assert r.verdict == "noncuspidal"
        guard = r.evidence["kappa_guard"]
        assert guard["cusps_found"] == 0 and guard["ambiguous_sites"] == []
        if guard["minima_refined"]:
            assert guard["smallest_margin"] > 0.0


def test_the_cusps_found_between_samples_are_the_finely_sampled_ones():
    d3, r2 = DESIGNS[0]
    chain = _chain(d3, r2, c1, 1e-7)
    model = as_model(chain)
    assert model.analysis.cusps == [] and model.analysis.generic
    found = model.kappa_guard.cusps
    fine = np.array([c.q[1:] for c in analyse_chain(chain, samples=65536).cusps])
    assert len(found) == len(fine) == 4
    for c in found:
        assert np.min(np.linalg.norm(fine - c.q[1:], axis=1)) <= TOL_SAME_CUSP
    # each is on det(J) = 0 and a zero of kappa, by kinematics.chains.boundary's closed forms
    p, offsets = shoulder_parameters(chain)
    q = np.array([c.q[1:] for c in found]) + offsets
    t2, t3 = q[None, :, 0], q[None, :, 1]
    L = chain.length_scale
    assert np.abs(det_value(det_coefficients(p), t2, t3)).max() <= TOL_ON_CUSP * L**3
    k_cusps = np.abs(kappa(p, ik_maps(p), t2, t3)).max()
    comp = max((c.q for c in model.analysis.components if c.kind == "loop"), key=len)
    k_scale = np.abs(kappa(p, ik_maps(p), comp[None, :, 0] + offsets[0], comp[None, :, 1] + offsets[1])).max()
    assert k_cusps <= TOL_ON_CUSP * k_scale


def test_on_c1_itself_the_guard_cannot_decide_and_says_so():
    d3, r2 = DESIGNS[0]
    r = cuspidality_oracle(_chain(d3, r2, c1, 0.0))
    assert r.verdict == "inconclusive" and r.witness is None
    assert len(r.evidence["kappa_guard"]["ambiguous_sites"]) >= 1


def test_non_generic_and_cuspidal_chains_are_not_guarded():
    puma = as_model(CATALOGUE["puma-like-offset"].chain)
    assert puma.analysis.generic is False and puma.kappa_guard is None
    assert "kappa_guard" not in cuspidality_oracle(CATALOGUE["puma-like-offset"].chain).evidence
    cuspidal = as_model(_chain(*DESIGNS[0], c1, 1e-3))
    assert cuspidal.analysis.cusps and cuspidal.kappa_guard is None
