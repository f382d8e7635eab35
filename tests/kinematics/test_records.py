"""classify_records (cusps as zeros of a trigonometric cubic, vectorised) against classify (sampled
brackets and Brent's method per design): two code paths that must give the same records."""

import json
import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinematics import Design, InvalidDesignError, InvalidInputError, forward_kinematics
from kinematics.classification import classify, classify_records
from kinematics.cusp_polynomial import cusp_roots, cusp_trig_cubic, kappa_polynomial
from kinematics.curve_roots import theta2_grid as _grid
from kinematics.cusps import kappa
from kinematics.ik_roots import trig2 as _f
from kinematics.inverse import ik_coefficients
from kinematics.surfaces import TOL_ON_SURFACE, surfaces

from tests._designs import designs, random_design

#: Records are equal when their floats agree to REL_TOL (relative) or ABS_TOL x reach (absolute: a
#: cusp's z near 0, where theta2 is near 0 or pi, has the relative error of sin(theta2); the root
#: theta2 itself is only defined to ~1e-13 rad where the curves S1, S2 nearly meet, d3 ~ d2, r2 ~ 0).
REL_TOL = 1e-9
ABS_TOL = 1e-12


def assert_same_record(single, batch, reach, path="record"):
    """Same keys, nesting and types; floats to REL_TOL; bools, ints, strings and None equal."""
    if isinstance(single, dict):
        assert isinstance(batch, dict) and single.keys() == batch.keys(), (path, single, batch)
        for k in single:
            assert_same_record(single[k], batch[k], reach, f"{path}/{k}")
    elif isinstance(single, list):
        assert isinstance(batch, list) and len(single) == len(batch), (path, single, batch)
        for i, (a, b) in enumerate(zip(single, batch)):
            assert_same_record(a, b, reach, f"{path}[{i}]")
    elif isinstance(single, float):
        assert isinstance(batch, float) and math.isclose(single, batch, rel_tol=REL_TOL, abs_tol=ABS_TOL * reach), (
            path, single, batch)
    else:
        assert type(single) is type(batch) and single == batch, (path, single, batch)


def _on(surface, d3, r2, rel=0.0, d2=1.0):
    S = float(surfaces(1.0, d3, r2)[surface])
    return (d2, d3 * d2, S * (1.0 + rel) * d2, r2 * d2)


def _sample():
    """>= 2,000 seeded designs: the five domains, uniform, near and on every surface, tiny and large r2,
    d3 near d2, extreme scales."""
    rng = np.random.default_rng(20240909)
    rows = []
    for domain in (1, 2, 3, 4, 5):
        rows += [random_design(rng, domain).lengths for _ in range(200)]
    for _ in range(500):
        d2 = 10 ** rng.uniform(-2, 2)
        rows.append((d2, rng.uniform(0.05, 5) * d2, rng.uniform(0.05, 6) * d2, rng.uniform(-3, 3) * d2))
    for _ in range(400):  # near a surface: outside, at and inside the on-surface tolerance, and exactly on it
        d3 = rng.choice([rng.uniform(0.1, 0.95), rng.uniform(1.05, 4)])
        r2 = rng.uniform(0.05, 3) * rng.choice([-1, 1])
        surface = rng.choice(["C1", "C2", "C3" if d3 > 1 else "C4"])
        rel = rng.choice([-1, 1]) * rng.choice([1e-3, 1e-6, 1e-8, 3e-9, 0.5e-9, 0.0])
        rows.append(_on(surface, d3, abs(r2), rel) if r2 > 0 else _on(surface, d3, -r2, rel)[:3] + (r2,))
    for _ in range(200):  # tiny and large |r2|, d3 near d2, small and large d3
        kind = rng.integers(4)
        d3 = [rng.uniform(0.1, 5), 1 + rng.choice([-1, 1]) * 10 ** rng.uniform(-9, -2),
              10 ** rng.uniform(-9, -2), 10 ** rng.uniform(2, 3)][kind]
        r2 = rng.choice([-1, 1]) * (10 ** rng.uniform(-9, -2) if rng.random() < 0.5 else 10 ** rng.uniform(1, 3))
        rows.append((1.0, d3, 10 ** rng.uniform(-2, 2) * max(d3, abs(r2), 1.0) ** rng.uniform(0, 1), r2))
    for _ in range(100):  # any common scale
        d = random_design(rng, int(rng.integers(1, 6)))
        rows.append(d.scaled(10.0 ** rng.uniform(-300, 300)).lengths)
    return np.array(rows, dtype=float).T


SAMPLE = _sample()


def test_records_equal_the_single_design_path():
    d2, d3, d4, r2 = SAMPLE
    assert d2.size >= 2000
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        records = classify_records(d2, d3, d4, r2)
        designs_ = [Design(d2=a, d3=b, d4=c, r2=e) for a, b, c, e in zip(*SAMPLE)]
        singles = [classify(d).as_dict() for d in designs_]
    for i, (single, batch) in enumerate(zip(singles, records)):
        assert_same_record(single, batch, designs_[i].reach, f"row {i}")
    domains = {r["numeric"]["domain"] for r in records}
    assert domains == {None, 1, 2, 3, 4, 5}
    assert {r["numeric"]["on_surface"] for r in records} >= {"C1", "C2", "C3", "C4"}
    json.dumps(records, allow_nan=False)


def test_one_worker_and_many_give_the_same_records():
    d2, d3, d4, r2 = (a[:1500] for a in SAMPLE)
    assert classify_records(d2, d3, d4, r2, workers=1) == classify_records(d2, d3, d4, r2, workers=2)


def test_polynomial_cusps_are_triple_ik_roots():
    """Independent of both classifiers: at every cusp found, f, f', f'' of the IK polynomial vanish."""
    rng = np.random.default_rng(5)
    for _ in range(60):
        design = random_design(rng, int(rng.integers(2, 5)))
        nd = design.normalized()
        roots = cusp_roots(np.array([nd.d3]), np.array([nd.d4]), np.array([nd.r2]))
        found = np.flatnonzero(np.isfinite(roots.theta2[0]))
        assert 2 * found.size == roots.inner[0] + roots.outer[0] > 0
        for slot in found:
            t2, sigma = roots.theta2[0, slot], roots.sigma[0, slot]
            a, b = 1 + np.cos(t2) * nd.d3, np.cos(t2) * nd.r2
            q = np.array([0.0, t2, np.arctan2(sigma * b, sigma * a)])
            p = forward_kinematics(nd, q)
            c = ik_coefficients(nd, p @ p, p[2])
            for order in (0, 1, 2):
                assert abs(_f(c, q[2], order)) <= 1e-8 * np.abs(c).sum()


@given(designs())
def test_kappa_polynomial_is_the_cusp_function(design):
    nd = design.normalized()
    d3, d4, r2 = np.array([nd.d3]), np.array([nd.d4]), np.array([nd.r2])
    c2 = np.cos(_grid(d3, r2, 64))
    # the size of the two terms d4 P and d3 R^(3/2), which cancel where kappa is small
    scale = sum(np.abs(kappa_polynomial(c2, d3, d4, r2, sigma)).max() for sigma in (-1.0, 1.0))
    for sigma in (-1.0, 1.0):
        k = kappa(c2, d3, d4, r2, sigma)
        assert np.allclose(kappa_polynomial(c2, d3, d4, r2, sigma), k, rtol=0, atol=1e-13 * scale)


@given(designs())
def test_trig_cubic_vanishes_exactly_at_the_cusps(design):
    """H(theta3) = r2 kappa D^3: zero at each cusp's theta3, and its derivative matches finite differences."""
    nd = design.normalized()
    for c in classify(design).cusps:
        H, dH = cusp_trig_cubic(c.q[2], nd.d3, nd.d4, nd.r2)
        scale = nd.d4 * (abs(nd.r2) + nd.d3) ** 3 + nd.d3 * abs(nd.r2)
        assert abs(H) <= 1e-10 * scale
    phi, h = np.linspace(-3, 3, 13), 1e-6
    _, dH = cusp_trig_cubic(phi, nd.d3, nd.d4, nd.r2)
    fd = (cusp_trig_cubic(phi + h, nd.d3, nd.d4, nd.r2)[0] - cusp_trig_cubic(phi - h, nd.d3, nd.d4, nd.r2)[0]) / (2 * h)
    assert np.allclose(dH, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())


def test_bad_rows_get_one_line_errors_and_the_others_are_kept():
    d2 = [1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1e308, 1.0, 1.0]
    d3 = [2.0, 2.0, 2.0, np.nan, 2.0, 1e308, 1e-308, 1e308, 3.0, 2.0]
    d4 = [1.5, -1.0, 1.5, 1.5, 1.5, 1.5, 1.5, 1e308, 4.0, 1.5]
    r2 = [1.0, 1.0, 1.0, 1.0, np.inf, 1.0, 1.0, 1e308, 3.0, 0.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        records = classify_records(d2, d3, d4, r2)
    errors = [i for i, r in enumerate(records) if set(r) == {"error"}]
    assert errors == [1, 2, 3, 4, 5, 6, 7]
    assert all(isinstance(records[i]["error"], str) and "\n" not in records[i]["error"] for i in errors)
    for i in (0, 8, 9):
        design = Design(d2=d2[i], d3=d3[i], d4=d4[i], r2=r2[i])
        assert_same_record(classify(design).as_dict(), records[i], design.reach)
    assert records[0]["numeric"]["domain"] == 2 and records[8]["numeric"]["domain"] == 3
    assert records[9]["numeric"]["on_surface"] == "r2" and records[9]["agree"] is None  # r2 = 0: nothing to compare
    json.dumps(records, allow_nan=False)


def test_empty_input_and_bad_arguments():
    assert classify_records([], [], [], []) == []
    with pytest.raises(InvalidInputError):
        classify_records([1.0], [2.0, 3.0], [1.5], [1.0])
    with pytest.raises(InvalidInputError):
        classify_records([[1.0]], [[2.0]], [[1.5]], [[1.0]])
    with pytest.raises(InvalidInputError):
        classify_records(["a"], [2.0], [1.5], [1.0])
    with pytest.raises(InvalidInputError):
        classify_records([1.0], [2.0], [1.5], [1.0], samples=8)
    with pytest.raises(InvalidInputError):
        classify_records([1.0], [2.0], [1.5], [1.0], workers=0)


# --- on a surface: both classifications null, and they agree --------------------------------------

@pytest.mark.parametrize("surface, d3, r2", [("C1", 2.0, 1.0), ("C1", 0.5, 0.4), ("C2", 2.0, 1.0), ("C2", 0.6, 0.8),
                                             ("C3", 2.0, 0.5), ("C3", 3.0, 2.0), ("C4", 0.5, 0.4), ("C4", 0.8, 1.0)])
@pytest.mark.parametrize("rel", [0.0, 0.5 * TOL_ON_SURFACE, -0.5 * TOL_ON_SURFACE])
def test_on_every_surface_the_numeric_domain_is_null_too(surface, d3, r2, rel):
    row = _on(surface, d3, r2, rel)
    single = classify(Design(d2=row[0], d3=row[1], d4=row[2], r2=row[3]))
    assert single.on_surface == surface and single.numeric_on_surface == surface
    assert single.numeric_domain == 0 and single.numeric_cuspidal is None and single.agree
    record = classify_records(*([v] for v in row))[0]
    assert_same_record(single.as_dict(), record, single.design.reach)


@pytest.mark.parametrize("surface, d3, r2", [("C1", 2.0, 1.0), ("C2", 0.6, 0.8), ("C3", 2.0, 0.5), ("C4", 0.5, 0.4)])
@pytest.mark.parametrize("side", [-1.0, 1.0])
def test_just_off_a_surface_both_give_the_neighbouring_domain(surface, d3, r2, side):
    row = _on(surface, d3, r2, side * 3 * TOL_ON_SURFACE)
    c = classify(Design(d2=row[0], d3=row[1], d4=row[2], r2=row[3]))
    assert c.numeric_on_surface == "" and c.on_surface == "" and c.agree and c.numeric_domain != 0
    assert classify_records(*([v] for v in row))[0]["numeric"]["domain"] == c.numeric_domain


def test_the_paper_c1_example_of_issue_9():
    c = classify(Design(d3=2, d4=0.2008114158862273, r2=1)).as_dict()
    assert c["analytic"]["on_surface"] == c["numeric"]["on_surface"] == "C1"
    assert c["numeric"]["domain"] is None and c["agree"] is True


# --- scale: any common factor, refused where the ratios or the results leave float64 --------------

@given(designs(), st.floats(-300.0, 300.0))
def test_records_and_classify_are_scale_invariant(design, exponent):
    k = 10.0 ** exponent
    base = classify(design).as_dict()
    scaled = design.scaled(k)
    for rec in (classify(scaled).as_dict(), classify_records(*([v] for v in scaled.lengths))[0]):
        for side in ("analytic", "numeric"):
            for key in ("domain", "cuspidal", "on_surface"):
                assert rec[side][key] == base[side][key]
        assert rec["numeric"]["cusps"] == base["numeric"]["cusps"] and rec["agree"] == base["agree"]
        for name, v in base["analytic"]["surfaces"].items():
            w = rec["analytic"]["surfaces"][name]
            # C3, C4 divide by d3 - d2, which the scaling rounds: allow for that conditioning
            cond = max(1.0, design.d2 / max(abs(design.d3 - design.d2), 1e-300))
            assert (v is None and w is None) or math.isclose(w / k, v, rel_tol=1e-12 * cond)
        for p, q in zip(base["numeric"]["cusp_points"], rec["numeric"]["cusp_points"]):
            assert np.allclose(np.array(q) / k, p, rtol=1e-9, atol=1e-9 * design.reach)


@pytest.mark.parametrize("lengths", [
    dict(d3=1e308, d4=1.5, r2=1.0), dict(d3=1e-308, d4=1.5, r2=1.0), dict(d3=1e20, d4=1.5, r2=1.0),
    dict(d3=2.0, d4=1.5, r2=1e-10), dict(d3=2.0, d4=1.5, r2=-1e4), dict(d3=2.0, d4=1e13, r2=1.0),
    dict(d2=1e308, d3=1e308, d4=1e308, r2=1e308),  # ratios fine, but the cusps lie beyond 1.8e308
])
def test_extremes_are_refused_with_invalid_design_error(lengths):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidDesignError):
            classify(Design(**lengths))
        record = classify_records(*([lengths.get(k, 1.0)] for k in ("d2", "d3", "d4", "r2")))[0]
    assert set(record) == {"error"}


def test_huge_and_tiny_common_scales_are_classified_without_inf():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for k in (1e-308, 1e-200, 1e200, 1e307):
            rec = classify(Design(d3=2, d4=1.5, r2=1).scaled(k)).as_dict()
            assert rec["numeric"]["domain"] == rec["analytic"]["domain"] == 2 and rec["agree"]
            json.dumps(rec, allow_nan=False)
