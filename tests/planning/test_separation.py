"""planning.separation: a proof that two same-sign configurations lie in different aspects, checked against
independent truths (det(J) evaluated by kinematics, the aspect labelling's certified joins, certified witnesses)."""

import numpy as np
import pytest

from kinematics import Design, det_jacobian
from kinematics.chains import MDHChain
from kinematics.surfaces import condition7
from planning.aspects import label_aspects
from planning.evidence import sample_evidence
from planning.oracle import cuspidality_oracle
from planning.separation import _components, separated

from tests._designs import HARD, random_design

#: Relative size of det(J) (to the cube of the summed lengths) that counts as 0 on the singular line.
FACTOR_TOL = 1e-12
#: Noncuspidal designs with four aspects (domain 5, d4 above C4) and two (domain 1).
RNG = np.random.default_rng(16)
FOUR = [random_design(RNG, 5) for _ in range(3)]
TWO = [random_design(RNG, 1) for _ in range(2)]
CHAIN = MDHChain(alpha=[0.0, 1.1, -0.7], d=[0.0, 1.3, 0.6], r=[0.0, 0.4, -0.3], point=[0.9, 0.0, 0.5])


@pytest.mark.parametrize("system", FOUR + TWO + [CHAIN], ids=lambda s: str(s)[:40])
def test_blocked_cells_hold_no_point_of_their_sign(system):
    """Every cell marked blocked for sign s has s det <= 0 at random points inside it (det by kinematics)."""
    aspects = label_aspects(system)
    rng = np.random.default_rng(3)
    n, h = aspects.resolution, aspects.step
    for s in (1, -1):
        ii, jj = np.nonzero(_components(aspects, s) < 0)
        assert ii.size > 0  # the other sign's interior is blocked
        pick = rng.choice(ii.size, size=min(4000, ii.size), replace=False)
        u = rng.uniform(0.0, 1.0, size=(pick.size, 2))
        q = np.stack([np.zeros(pick.size), aspects.theta[ii[pick]] + u[:, 0] * h,
                      aspects.theta[jj[pick]] + u[:, 1] * h], axis=-1)
        assert np.all(s * aspects.model.det(q) <= 0.0)


@pytest.mark.parametrize("design", FOUR + TWO + [Design(d3=0.5, d4=3.0, r2=-2.0, d2=2.5)], ids=str)
def test_the_singular_line_factor_vanishes_det(design):
    """eq. (1) is 0 wherever d3 + d4 cos(theta3) = 0, at every theta2 (the second argument of the module)."""
    if abs(design.d3) >= abs(design.d4):
        pytest.skip("no singular line")
    t3 = np.arccos(-design.d3 / design.d4)
    t2 = np.linspace(-np.pi, np.pi, 41)
    for sign in (1, -1):
        q = np.stack([np.zeros_like(t2), t2, np.full_like(t2, sign * t3)], axis=-1)
        scale = (design.d2 + design.d3 + design.d4 + abs(design.r2)) ** 3
        assert np.max(np.abs(det_jacobian(design, q))) <= FACTOR_TOL * scale


@pytest.mark.parametrize("design", FOUR, ids=str)
def test_a_pair_the_labelling_joins_is_never_called_separated(design):
    """Labels never merge two aspects (certified edges): same nonzero label = same aspect, so no separation;
    on these four-aspect designs every pair of solutions in two labels of one sign is proved separated."""
    aspects = label_aspects(design)
    ev = sample_evidence(design, aspects, 64, 5)
    idx = np.array(ev.same_sign_pairs)
    assert idx.size
    qa, qb = ev.q[idx[:, 0], idx[:, 1]], ev.q[idx[:, 0], idx[:, 2]]
    la, lb = ev.labels[idx[:, 0], idx[:, 1]], ev.labels[idx[:, 0], idx[:, 2]]
    sep = separated(aspects, qa, qb, np.sign(det_jacobian(design, qa)).astype(int))
    assert not np.any(sep & (la == lb) & (la > 0))
    assert np.all(sep[(la != lb) & (la > 0) & (lb > 0)])


CUSPIDAL = [d for d in [Design(d3=2.0, d4=1.5, r2=1.0)] + [random_design(RNG, dom) for dom in (2, 3, 4)] + HARD
            if condition7(1.0, d.d3, d.d4, d.r2)]


@pytest.mark.parametrize("design", [d for d in CUSPIDAL if d.d3 < d.d4], ids=str)
def test_the_singular_line_factor_vanishes_det_on_cuspidal_designs(design):
    test_the_singular_line_factor_vanishes_det(design)


@pytest.mark.parametrize("design", CUSPIDAL, ids=str)
def test_the_ends_of_a_certified_witness_are_never_separated(design):
    r = cuspidality_oracle(design)
    assert r.verdict == "cuspidal"
    w = r.witness
    assert not separated(label_aspects(design), w.start[None], w.goal[None], np.array([w.det_sign]))[0]


def test_noncuspidal_evidence_needs_no_planner_attempt_where_every_pair_is_proved_separated():
    r = cuspidality_oracle(FOUR[0])
    s = r.evidence["sample"]
    assert r.verdict == "noncuspidal" and s["same_sign_pairs"] > 0
    assert s["separated_pairs"] == s["same_sign_pairs"] and s["planner_attempts"] == 0
    assert r.evidence["search"]["searches"] == 0
