"""Exact aspect counts of orthogonal chains (alpha2 = -pi/2, alpha3 = pi/2, r3 = r4 = 0) against the seed's arrangement.

kinematics.arrangement counts the faces of the singular set of the seed's family in closed form (its
crossings and lines are analytic; it agrees with the analytic workspace topologies on 262,080 designs).
The designs below are those where kinematics.chains.aspects.count_aspects once disagreed (grid
d3 = linspace(0.05, 4, 100) x d4 = linspace(0.05, 5, 100), d2 = r2 = 1): an extremum of det(J) inside the
thin lens between a singular line and a loop was taken for a crossing (7 for 6 aspects), and on the node
surface d3 = d4 (one double line) every point of the line was a critical point (67 for 4).
"""

import numpy as np
import pytest

from kinematics import arrangement
from kinematics.chains import MDHChain, analyse_chain, analyse_mdh_columns, det_polynomial
from kinematics.chains.aspects import count_aspects, singular_crossings
from kinematics.errors import DegenerateDesignError
from kinematics.topology import topology_batch

#: (d3, d4) with d2 = r2 = 1 where count_aspects disagreed with the arrangement (7 or 6 for 6 or 5).
ONCE_WRONG = [(0.6883838383838384, 0.8), (0.7681818181818182, 3.4), (1.4464646464646465, 3.55),
              (1.4863636363636363, 3.4), (1.6060606060606062, 3.1), (3.241919191919192, 3.55),
              (3.7606060606060603, 4.0), (3.9202020202020202, 4.0)]
#: Crossings are critical points of det(J) on the singular set: |det|, |grad det| below this times L^3.
TOL_CRITICAL = 1e-9


def _chain(d3, d4, r2=1.0) -> MDHChain:
    return MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, d3], r=[0.0, r2, 0.0], point=[d4, 0.0, 0.0])


def _columns(d3, d4, r2):
    d3, d4, r2 = (np.asarray(v, dtype=float) for v in (d3, d4, r2))
    one = np.ones(d3.size)
    return analyse_mdh_columns(-np.pi / 2 * one, one, r2, np.pi / 2 * one, d3, 0 * one, d4, 0 * one)


def _exact(d3, d4, r2):
    return arrangement.count_aspects(np.atleast_1d(d3), np.atleast_1d(d4), np.atleast_1d(r2))


def test_the_once_wrong_designs_match_the_arrangement_single_and_batch():
    d3, d4 = np.array(ONCE_WRONG).T
    exact = _exact(d3, d4, np.ones(d3.size))
    assert sorted(set(exact.tolist())) == [5, 6]
    assert [count_aspects(_chain(a, b)) for a, b in ONCE_WRONG] == exact.tolist()
    b = _columns(d3, d4, np.ones(d3.size))
    np.testing.assert_array_equal(b.aspects, exact)
    assert not np.any(b.generic)  # singular lines: non-generic


def test_crossings_of_lines_and_loops_are_the_analytic_ones_and_no_lens_extremum():
    # the first design: L- crosses S at theta2 = +-0.0328, a lens 7e-5 rad thin holding an extremum of det(J)
    d3, d4 = ONCE_WRONG[0]
    chain = _chain(d3, d4)
    X = singular_crossings(chain)
    lines = arrangement.line_crossings(np.array([d3]), np.array([d4]), np.array([1.0]))
    want = sorted((s * t2, t3) for t2, t3 in zip(lines.theta2[0], lines.theta3[0]) for s in (-1, 1))
    assert len(X) == len(want) == 4
    np.testing.assert_allclose(sorted(map(tuple, X)), want, atol=1e-9)
    P, L3 = det_polynomial(chain), chain.length_scale**3
    for order in ({}, {"d2": 1}, {"d3": 1}):
        assert np.abs(P(X[:, 0], X[:, 1], **order)).max() <= TOL_CRITICAL * L3


def test_seeded_orthogonal_designs_with_lines_match_the_arrangement():
    rng = np.random.default_rng(61)
    n = 24
    d3 = rng.uniform(0.05, 4.0, n)
    d4 = d3 + rng.uniform(0.02, 2.0, n)  # d4 > d3: the singular lines d3 + cos(theta3) d4 = 0 exist
    r2 = rng.uniform(0.1, 3.0, n)
    exact = _exact(d3, d4, r2)
    lines = arrangement.line_crossings(d3, d4, r2)
    assert np.count_nonzero(lines.crosses.any(axis=1)) >= n // 3  # many have lines crossed by the loops
    assert [count_aspects(_chain(a, b, c)) for a, b, c in zip(d3, d4, r2)] == exact.tolist()
    np.testing.assert_array_equal(_columns(d3, d4, r2).aspects, exact)


def test_two_turning_points_three_samples_apart_count_as_the_arrangement_at_2048_samples():
    # docs/validation.md: count_aspects said 7 at 2048 samples on these (6 at 8192); the batch said 6
    d3, d4, r2 = np.array([[2.8425121278397127, 4.186512667560371, 0.042050276076112],
                           [1.9447514978734861, 4.024320837501213, 0.05041630877288261]]).T
    assert [count_aspects(_chain(a, b, c), samples=2048) for a, b, c in zip(d3, d4, r2)] == _exact(d3, d4, r2).tolist()


def _tangent_d4(d3, sign):
    """d4 where a line of the family (d2 = r2 = 1) is tangent to S1 or S2 (|c2| = 1 in kinematics.arrangement)."""
    return d3 * np.sqrt(1.0 + 1.0 / (d3 + sign) ** 2)


@pytest.mark.parametrize("d3, d4", [(0.05, 0.05), (4.0, 4.0), (1.0, _tangent_d4(1.0, 1)), (2.0, _tangent_d4(2.0, -1))])
def test_designs_on_a_degenerate_surface_are_flagged_not_counted(d3, d4):
    # d3 = d4: the two lines merge (one double line); |c2| = 1: a loop touches a line; the count changes
    # across both surfaces (d4 -/+ 1e-12 already give different arrangements), so no count is defined to rounding
    with pytest.raises(DegenerateDesignError):
        count_aspects(_chain(d3, d4))
    a = analyse_chain(_chain(d3, d4))
    assert a.aspects is None and not a.generic
    b = _columns([d3], [d4], [1.0])
    assert int(b.aspects[0]) == 0 and not bool(b.generic[0])
    if d3 == d4:
        assert int(b.nodes[0]) == -1  # 0, 1 or 2 line nodes next to it: no finite count
        assert topology_batch(1.0, np.array([d3]), np.array([d4 + 1e-9]), 1.0).nodes[0] != topology_batch(
            1.0, np.array([d3]), np.array([d4 - 1e-9]), 1.0).nodes[0]


def test_next_to_a_degenerate_surface_the_count_is_right():
    # 1e-6 off the tangency and the node surfaces the counts are defined and equal the arrangement's
    d3 = np.array([1.0, 1.0, 2.0, 2.0, 1.0, 1.0, 2.5])
    d4 = np.array([_tangent_d4(1.0, 1) + 1e-6, _tangent_d4(1.0, 1) - 1e-6, _tangent_d4(2.0, -1) + 1e-6,
                   _tangent_d4(2.0, -1) - 1e-6, 1.0 - 1e-6, 1.0 + 1e-3, 2.5 - 1e-3])
    exact = _exact(d3, d4, np.ones(d3.size))
    assert len(set(exact.tolist())) >= 3
    assert [count_aspects(_chain(a, b)) for a, b in zip(d3, d4)] == exact.tolist()
    b = _columns(d3, d4, np.ones(d3.size))
    np.testing.assert_array_equal(b.aspects, exact)
