import math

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
from kinematics.classification import classify
from kinematics.cusps import find_cusps
from kinematics.singularities import singular_curves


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
