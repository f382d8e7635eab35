"""kinematics.validation, kinematics.angles and forward.rho_z: the shared small helpers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinematics.angles import wrap_angle
from kinematics.errors import InvalidInputError
from kinematics.forward import rho_z
from kinematics.validation import as_bool, as_choice, as_integer, as_optional_real, as_real, as_sign


@given(st.floats(-1e6, 1e6))
def test_wrap_angle_is_in_range_and_differs_by_whole_turns(a):
    w = float(wrap_angle(a))
    assert -math.pi <= w < math.pi
    turns = (a - w) / (2 * math.pi)
    assert abs(turns - round(turns)) < 1e-9 * max(1.0, abs(a))


def test_rho_z_of_points():
    p = np.array([[3.0, 4.0, -2.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    np.testing.assert_allclose(rho_z(p), [[5.0, -2.0], [0.0, 1.0], [1.0, 0.0]])
    assert rho_z(np.zeros((2, 5, 3))).shape == (2, 5, 2)
    with pytest.raises(InvalidInputError):
        rho_z([[1.0, 2.0]])
    with pytest.raises(InvalidInputError):
        rho_z([1.0, np.nan, 0.0])


def test_scalar_checks_accept_good_values():
    assert as_integer("n", np.int64(5), minimum=1) == 5
    assert as_real("x", 2) == 2.0 and as_real("x", 0.0, non_negative=True) == 0.0
    assert as_optional_real("t", None) is None and as_optional_real("t", 1.5, positive=True) == 1.5
    assert as_choice("p", "RRT", ("RRT", "RRTConnect")) == "RRT"
    assert as_sign("s", -1) == -1 and as_sign("s", None, allow_none=True) is None
    assert as_bool("b", np.bool_(True)) is True


@pytest.mark.parametrize("call", [
    lambda: as_integer("n", True),
    lambda: as_integer("n", 2.0),
    lambda: as_integer("n", 0, minimum=1),
    lambda: as_integer("n", 9, maximum=8),
    lambda: as_real("x", float("nan")),
    lambda: as_real("x", float("inf")),
    lambda: as_real("x", "1"),
    lambda: as_real("x", False),
    lambda: as_real("x", 0.0, positive=True),
    lambda: as_real("x", -1e-300, non_negative=True),
    lambda: as_optional_real("t", -1.0, positive=True),
    lambda: as_choice("p", "PRM", ("RRT",)),
    lambda: as_sign("s", 0),
    lambda: as_sign("s", True),
    lambda: as_bool("b", 1),
])
def test_scalar_checks_refuse_bad_values(call):
    with pytest.raises(InvalidInputError):
        call()


def test_shown_in_json_notation_for_document_values():
    from kinematics.validation import HugeInteger, shown

    assert shown({"a": [True, None, 1.5, "b"]}, notation="json") == '{"a": [true, null, 1.5, "b"]}'
    assert shown([HugeInteger(500)], notation="json") == "[<an integer of 500 digits>]"
    long = "x" * 100
    assert shown(long, 10, notation="json") == '"xxxxxxxxxx..." (100 characters)'[:10] + " ..."
    assert shown(list(range(1000)), 20, notation="json") == "[0, 1, 2, 3, 4, 5, 6 ..."
    # the Python notation of the same values
    assert shown((True, None), notation="python") == "(True, None)"
    assert shown(list(range(1000)), 20) == "[0, 1, 2, 3, 4, 5, 6 ... (1000 items)"
