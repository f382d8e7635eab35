import math

import pytest

from kinematics import Design, InvalidDesignError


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
