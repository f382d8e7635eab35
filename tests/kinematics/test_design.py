import math

import numpy as np
import pytest

from kinematics import (
    Design,
    InvalidDesignError,
    InvalidInputError,
    det_jacobian,
    forward_kinematics,
    inverse_kinematics,
    jacobian,
)
from kinematics.classification import classify, classify_batch, classify_records
from kinematics.cusps import find_cusps
from kinematics.design import SUPPORTED_RATIOS, unsupported_ratio
from kinematics.singularities import singular_curves
from kinematics.surfaces import surfaces


def test_valid_design_and_normalisation():
    d = Design(d3=4.0, d4=3.0, r2=-2.0, d2=2.0)
    assert d.lengths == (2.0, 4.0, 3.0, -2.0)
    n = d.normalized()
    assert n.lengths == (1.0, 2.0, 1.5, -1.0)
    assert d.scaled(0.5) == n
    assert math.isclose(d.reach, math.hypot(6.0, 2.0) + 3.0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"d3": 0.0, "d4": 1.0, "r2": 1.0}, "d3 must be > 0"),
        ({"d3": -1.0, "d4": 1.0, "r2": 1.0}, "d3 must be > 0"),
        ({"d3": 1.0, "d4": float("nan"), "r2": 1.0}, "d4 must be finite"),
        ({"d3": 1.0, "d4": 1.0, "r2": float("inf")}, "r2 must be finite"),
        ({"d3": 1.0, "d4": 1.0, "r2": 1.0, "d2": 0.0}, "d2 must be > 0"),
        ({"d3": "two", "d4": 1.0, "r2": 1.0}, "d3 must be a real number"),
        ({"d3": True, "d4": 1.0, "r2": 1.0}, "bool"),
        ({"d3": None, "d4": 1.0, "r2": 1.0}, "d3 must be a real number"),
    ],
)
def test_bad_designs_raise_clear_errors(kwargs, message):
    with pytest.raises(InvalidDesignError, match=message):
        Design(**kwargs)


def test_invalid_design_error_is_a_value_error():
    with pytest.raises(ValueError):
        Design(d3=-1, d4=1, r2=1)


@pytest.mark.parametrize("call", [
    lambda d: forward_kinematics(d, [0.0, 0.0, 0.0]),
    lambda d: jacobian(d, [0.0, 0.0, 0.0]),
    lambda d: det_jacobian(d, [0.0, 0.0, 0.0]),
    lambda d: inverse_kinematics(d, [1.0, 0.0, 0.0]),
    lambda d: singular_curves(d),
    lambda d: find_cusps(d),
    lambda d: classify(d),
])
@pytest.mark.parametrize("not_a_design", [(1.0, 2.0, 1.5, 1.0), None, "d3=2"])
def test_public_functions_reject_what_is_not_a_design(call, not_a_design):
    with pytest.raises(InvalidInputError, match="design must be a kinematics.Design"):
        call(not_a_design)


def test_design_refuses_positional_lengths():
    # Design(2, 1.5, 1) would read as d2 = 2 beside .lengths (d2 first); only keywords are accepted.
    with pytest.raises(TypeError):
        Design(2.0, 1.5, 1.0)  # type: ignore[misc]


# --- the supported ratio range (kinematics.design.SUPPORTED_RATIOS) --------------------------------


def test_supported_ratio_edges():
    for name, (lo, hi) in SUPPORTED_RATIOS.items():
        for inside, ratio in ((True, lo), (True, hi), (False, lo * (1 - 1e-12)), (False, hi * (1 + 1e-12))):
            lengths = {"d3": 2.0, "d4": 1.5, "|r2|": 1.0} | {name: ratio}
            for d2 in (1e-300, 1.0, 1e300):
                if not (1e-308 < ratio * d2 < 1e308):
                    continue
                reason = unsupported_ratio(d2, lengths["d3"] * d2, lengths["d4"] * d2, -lengths["|r2|"] * d2)
                assert (reason is None) == inside, (name, ratio, d2, reason)
    assert unsupported_ratio(1.0, 2.0, 1.5, 0.0) is None  # r2 = 0: the non-generic verdict, not a ratio
    assert unsupported_ratio(1e-308, 1.0, 1.0, 1.0) is not None  # d3 / d2 overflows to inf
    assert unsupported_ratio(1.0, 1e-320, 1.0, 1.0) is not None  # a subnormal ratio


def _numeric_vs_analytic(rng, n, d3, r2, band):
    """Designs band-relative on either side of a random surface; (disagreements, designs)."""
    S = np.stack(list(surfaces(1.0, d3, r2).values()))
    pick = S[rng.integers(0, 4, n), np.arange(n)]
    d4 = np.where(np.isfinite(pick), pick, S[1]) * (1 + band * rng.choice([-1.0, 1.0], n))
    b = classify_batch(1.0, d3, d4, r2)
    records = classify_records(np.ones(n), d3, d4, r2)
    poly = np.array([r["numeric"]["domain"] for r in records])
    return int(np.sum(~b.agree)) + int(np.sum(poly != b.analytic_domain)), n


def test_classification_is_trusted_at_the_edges_of_the_supported_range():
    """The evidence for SUPPORTED_RATIOS, kept: at the largest and smallest supported d3/d2 and |r2|/d2,
    both numeric classifiers equal the analytic one 1e-6 relative off the surfaces."""
    rng = np.random.default_rng(77)
    n = 600
    for name in ("d3", "|r2|"):
        for edge in SUPPORTED_RATIOS[name]:
            other = 10 ** rng.uniform(-1, 1, n)
            # within a factor 2 of the edge, inside the range
            at_edge = edge * (2.0 ** (rng.uniform(-1, 0, n) if edge > 1 else rng.uniform(0, 1, n)))
            d3, r2 = (at_edge, other) if name == "d3" else (other, at_edge * rng.choice([-1.0, 1.0], n))
            bad, total = _numeric_vs_analytic(rng, n, d3, r2, 1e-6)
            assert bad == 0, (name, edge, bad, total)
