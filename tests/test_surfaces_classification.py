"""The analytic surfaces against the numeric classification (issue 2: the paper is checked)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinematics import Design, InvalidInputError
from kinematics.classification import classify, classify_batch, domain_from_counts, locate_transition
from kinematics.cusps import count_cusps
from kinematics.singularities import branch_theta3
from kinematics.surfaces import (
    analytic_domain,
    c1,
    c1_as_printed_in_eq2,
    c1_as_printed_in_eq7,
    c2,
    c3,
    c4,
    condition7,
    surfaces,
)

from .conftest import designs

#: Designs closer than this (relative) to a surface are left out of the sweep.
BAND = 1e-6
SWEEP = 20_000


def _sweep(rng, n, random_d2):
    d2 = rng.uniform(0.2, 5.0, n) if random_d2 else np.ones(n)
    d3 = rng.uniform(0.05, 5.0, n) * d2
    d4 = rng.uniform(0.05, 6.0, n) * d2
    r2 = rng.uniform(0.0, 3.0, n) * d2
    S = surfaces(d2, d3, r2)
    rel = np.nanmin(np.stack([np.abs(d4 - v) / v for v in S.values()]), axis=0)
    keep = rel > BAND
    return d2[keep], d3[keep], d4[keep], r2[keep]


@pytest.mark.parametrize("random_d2", [False, True])
def test_sweep_analytic_equals_numeric(rng, random_d2):
    d2, d3, d4, r2 = _sweep(rng, SWEEP, random_d2)
    assert d2.size > 0.99 * SWEEP  # only a thin band is excluded
    b = classify_batch(d2, d3, d4, r2)
    bad = np.flatnonzero(~b.agree)
    assert bad.size == 0, [(d3[i] / d2[i], d4[i] / d2[i], r2[i] / d2[i], b.analytic_domain[i], b.numeric_domain[i])
                           for i in bad[:5]]
    assert set(np.unique(b.numeric_domain)) == {1, 2, 3, 4, 5}
    assert np.array_equal(condition7(d2, d3, d4, r2), np.isin(b.numeric_domain, [2, 3, 4]))


def test_sweep_close_to_each_surface(rng):
    """Designs at 1e-4 relative on both sides of each surface, where the cusps are close."""
    n = 4000
    d3 = rng.uniform(0.05, 5.0, n)
    r2 = rng.uniform(0.01, 3.0, n)
    which = rng.integers(0, 4, n)
    S = np.stack(list(surfaces(1.0, d3, r2).values()))[which, np.arange(n)]
    S = np.where(np.isfinite(S), S, c2(1.0, d3, r2))
    side = rng.choice([-1.0, 1.0], n)
    b = classify_batch(1.0, d3, S * (1 + 1e-4 * side), r2)
    assert np.all(b.agree)


@given(designs(), st.floats(1e-3, 1e3))
def test_classification_is_scale_invariant(design, k):
    a = classify_batch(design.d2, design.d3, design.d4, design.r2)
    s = design.scaled(k)
    b = classify_batch(s.d2, s.d3, s.d4, s.r2)
    for field in ("analytic_domain", "numeric_domain", "inner", "outer", "max_iks"):
        assert getattr(a, field)[0] == getattr(b, field)[0]
    # C3 and C4 divide by d3 - d2: scaling rounds d2, d3, so allow for that conditioning
    rtol = 1e-12 * max(1.0, design.d2 / max(abs(design.d3 - design.d2), 1e-300))
    for name, v in surfaces(s.d2, s.d3, s.r2).items():
        assert np.allclose(v, k * surfaces(design.d2, design.d3, design.r2)[name], rtol=rtol, equal_nan=True)


@given(designs())
def test_mirror_r2_gives_the_same_classification(design):
    a = classify_batch(design.d2, design.d3, design.d4, design.r2)
    b = classify_batch(design.d2, design.d3, design.d4, -design.r2)
    assert (a.numeric_domain[0], a.inner[0], a.outer[0]) == (b.numeric_domain[0], b.inner[0], b.outer[0])


def _numeric_c1(d3, r2):
    """The d4 where cusps appear (bisection on the numeric domain alone; C2 only brackets it)."""
    return locate_transition(d3, r2, 1e-6, float(c2(1.0, d3, r2)) * (1 - 1e-3))


@pytest.mark.parametrize("d3, r2", [(0.3, 0.5), (1.5, 0.5), (0.6, 1.0), (2.5, 1.0), (1.5, 2.0), (3.5, 2.0)])
def test_c1_eq2_is_right_and_eq7_is_a_typo(d3, r2):
    numeric = _numeric_c1(d3, r2)
    assert np.isclose(c1(1.0, d3, r2), numeric, rtol=1e-9)
    assert np.isclose(c1_as_printed_in_eq2(1.0, d3, r2), numeric, rtol=1e-7)
    assert abs(c1_as_printed_in_eq7(1.0, d3, r2) - numeric) > 0.1  # eq. (7)'s C1 is far off


def _line_crossings(design, branch, sign):
    t2 = np.linspace(-np.pi, np.pi, 100001)
    g = (branch_theta3(design, t2, branch) - sign * np.arccos(-design.d3 / design.d4) + np.pi) % (2 * np.pi) - np.pi
    return int(np.count_nonzero((np.signbit(g[1:]) != np.signbit(g[:-1])) & (np.abs(g[1:]) < 1)))


@pytest.mark.parametrize("d3, r2", [(2.0, 1.0), (0.5, 1.0), (3.0, 2.0), (0.3, 0.5)])
def test_geometric_meaning_of_c2_c3_c4(d3, r2):
    """C2: line -arccos(-d3/d4) tangent to S1; C3: the same line tangent to S2; C4: +arccos tangent to S1."""
    C2 = float(c2(1.0, d3, r2))
    assert _line_crossings(Design(d3, C2 * 0.999, r2), "S1", -1) == 2
    assert _line_crossings(Design(d3, C2 * 1.001, r2), "S1", -1) == 0
    if d3 > 1:
        C3 = float(c3(1.0, d3, r2))
        assert _line_crossings(Design(d3, C3 * 0.999, r2), "S2", -1) == 0
        assert _line_crossings(Design(d3, C3 * 1.001, r2), "S2", -1) == 2
    else:
        C4 = float(c4(1.0, d3, r2))
        assert _line_crossings(Design(d3, C4 * 0.999, r2), "S1", 1) == 2
        assert _line_crossings(Design(d3, C4 * 1.001, r2), "S1", 1) == 0


@pytest.mark.parametrize("d3", [0.2, 0.5, 0.8, 0.95])
def test_c4_separates_domains_3_and_5_not_4_and_5(d3):
    """The paper says C4 separates cases 4 and 5; numerically it separates 3 and 5."""
    r2 = 1.0
    C4 = float(c4(1.0, d3, r2))
    below = classify(Design(d3, C4 * (1 - 1e-4), r2))
    above = classify(Design(d3, C4 * (1 + 1e-4), r2))
    assert (below.numeric_domain, below.inner, below.outer) == (3, 2, 0)
    assert (above.numeric_domain, above.inner, above.outer, above.max_iks) == (5, 0, 0, 4)


def test_domain_4_only_for_d3_above_d2_and_5_only_below(rng):
    n = 20000
    d3, d4, r2 = rng.uniform(0.05, 5, n), rng.uniform(0.05, 30, n), rng.uniform(0.01, 3, n)
    b = classify_batch(1.0, d3, d4, r2)
    assert np.all(d3[b.numeric_domain == 4] > 1)
    assert np.all(d3[b.numeric_domain == 5] < 1)


def test_surface_existence_and_order(rng):
    d3, r2 = rng.uniform(0.01, 10, 10000), rng.uniform(1e-3, 10, 10000)
    S = surfaces(1.0, d3, r2)
    assert np.all(np.isnan(S["C3"][d3 <= 1])) and np.all(np.isfinite(S["C3"][d3 > 1]))
    assert np.all(np.isnan(S["C4"][d3 >= 1])) and np.all(np.isfinite(S["C4"][d3 < 1]))
    assert np.all(S["C1"] < S["C2"])
    assert np.all(S["C2"][d3 > 1] < S["C3"][d3 > 1]) and np.all(S["C2"][d3 < 1] < S["C4"][d3 < 1])


def test_designs_on_a_surface_get_an_explicit_verdict():
    d3, r2 = 2.0, 1.0
    for name, fn in (("C1", c1), ("C2", c2), ("C3", c3)):
        dom, on = analytic_domain(1.0, d3, float(fn(1.0, d3, r2)), r2)
        assert int(dom) == 0 and str(on) == name
    c = classify(Design(d3, float(c2(1.0, d3, r2)), r2))
    assert c.analytic_domain == 0 and c.on_surface == "C2" and c.analytic_cuspidal is None
    assert not c.agree
    assert c.as_dict()["analytic"]["domain"] is None


def test_r2_zero_is_reported_non_generic():
    c = classify(Design(2.0, 1.0, 0.0))
    assert c.on_surface == "r2" and c.numeric_domain == 0 and c.analytic_domain == 0
    b = classify_batch([1, 1], [2, 2], [1, 1], [0.0, 1.0])
    assert b.on_surface.tolist() == ["r2", ""] and b.numeric_domain.tolist() == [0, 2]


def test_locate_transition_rejects_a_bracket_without_change():
    with pytest.raises(InvalidInputError, match="both"):
        locate_transition(2.0, 1.0, 0.5, 1.0)
    with pytest.raises(InvalidInputError):
        locate_transition(2.0, 1.0, 1.0, 0.5)


def test_domain_table():
    assert domain_from_counts([0, 4, 2, 2, 0, 4], [0, 0, 0, 2, 0, 4], [2, 4, 4, 4, 4, 4]).tolist() == [1, 2, 3, 4, 5, 0]


def test_batch_keeps_good_rows_around_bad_ones():
    b = classify_batch([1, 1, 0, 1, 1, 1], [2, 2, 2, np.nan, 2, 3], [1.5, -1, 1.5, 1.5, 1.5, 4], [1, 1, 1, 1, np.inf, 3])
    assert b.on_surface.tolist() == ["", "invalid", "invalid", "invalid", "invalid", ""]
    assert b.numeric_domain.tolist() == [2, 0, 0, 0, 0, 3]
    assert b.analytic_domain.tolist() == [2, 0, 0, 0, 0, 3]


def test_batch_rejects_non_numeric_input():
    with pytest.raises(InvalidInputError):
        classify_batch(["a"], [2.0], [1.5], [1.0])
