"""Exact aspect counts from the arrangement of the singular curves on the torus."""

import numpy as np
import pytest

from kinematics import Design
from kinematics.arrangement import count_aspects, line_crossings
from planning.aspects import label_aspects
from tests._topology_designs import WT_EXAMPLES

#: The paper's aspect counts of WT1..WT9.
PAPER_ASPECTS = {1: 2, 2: 2, 3: 2, 4: 6, 5: 5, 6: 5, 7: 6, 8: 4, 9: 4}


@pytest.mark.parametrize("design,expected", [
    ((3.5735, 4.0683, 1.2937), 6), ((3.2364, 3.3614, 1.2984), 6), ((0.7083, 4.9268, 2.0657), 5)])
def test_issue_examples_with_a_tiny_aspect(design, expected):
    d3, d4, r2 = design
    assert count_aspects([d3], [d4], [r2])[0] == expected
    # the default raster misses the tiny aspect, the exact count does not
    assert label_aspects(Design(d3=d3, d4=d4, r2=r2)).count < expected


def test_paper_examples():
    d3, d4, r2 = map(np.array, zip(*WT_EXAMPLES.values()))
    assert list(count_aspects(d3, d4, r2)) == [PAPER_ASPECTS[k] for k in WT_EXAMPLES]


def test_exact_count_equals_the_grid_wherever_the_grid_is_stable():
    """Random designs: where label_aspects gives the same count at 256 and 512, it equals the exact count."""
    rng = np.random.default_rng(2024)
    compared = 0
    for _ in range(40):
        d3, d4, r2 = rng.uniform(0.1, 4.0), rng.uniform(0.1, 6.0), rng.uniform(0.1, 3.0)
        design = Design(d3=d3, d4=d4, r2=r2)
        coarse, fine = label_aspects(design, 256).count, label_aspects(design, 512).count
        if coarse == fine:
            compared += 1
            assert count_aspects([d3], [d4], [r2])[0] == fine, (d3, d4, r2)
    assert compared >= 30


def test_line_crossings_lie_on_both_curves():
    rng = np.random.default_rng(3)
    d3, d4, r2 = rng.uniform(0.1, 4, 2000), rng.uniform(0.1, 6, 2000), rng.uniform(-3, 3, 2000)
    lc = line_crossings(d3, d4, r2)
    rows, j = np.nonzero(lc.crosses)
    assert rows.size > 100
    t2, t3 = lc.theta2[rows, j], lc.theta3[rows, j]
    # on the line: the first factor of eq. (1) vanishes; on S1/S2: the second one does
    assert np.allclose(d3[rows] + np.cos(t3) * d4[rows], 0.0, atol=1e-12)
    second = np.sin(t3) + np.cos(t2) * (np.sin(t3) * d3[rows] - np.cos(t3) * r2[rows])
    assert np.max(np.abs(second)) < 1e-12 * (1 + d3.max() + np.abs(r2).max())
    # the crossing theta3 is on the branch sigma: (c3, s3) = sigma (a, b)/|(a, b)|
    c2 = np.cos(lc.theta2[rows, j])
    a, b = 1 + c2 * d3[rows], c2 * r2[rows]
    ang = np.arctan2(lc.sigma[rows, j] * b, lc.sigma[rows, j] * a)
    assert np.allclose(np.cos(ang - lc.theta3[rows, j]), 1.0, atol=1e-9)


def test_d3_above_d4_has_two_aspects():
    rng = np.random.default_rng(8)
    d3 = rng.uniform(0.1, 5, 5000)
    d4 = d3 * rng.uniform(0.05, 0.999, 5000)
    assert np.all(count_aspects(d3, d4, rng.uniform(0.02, 3, 5000)) == 2)


def test_bad_input():
    from kinematics.errors import DegenerateDesignError, InvalidInputError

    with pytest.raises(DegenerateDesignError):
        count_aspects([1.0], [2.0], [0.0])
    with pytest.raises(InvalidInputError):
        count_aspects([1.0], [np.inf], [1.0])
    with pytest.raises(InvalidInputError):
        line_crossings([-1.0], [2.0], [1.0])
