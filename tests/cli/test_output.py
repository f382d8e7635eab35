"""JSON Lines output: orjson's bytes, and a refusal (not a silent null) for NaN and infinity anywhere."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from cuspidal.cli.output import encode
from kinematics.errors import InvalidInputError

_JSON = st.recursive(
    st.none() | st.booleans() | st.integers(-2**63, 2**63 - 1) | st.floats() | st.text(),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4),
    max_leaves=20,
)


def _has_nonfinite(obj) -> bool:
    if isinstance(obj, float):
        return not math.isfinite(obj)
    if isinstance(obj, dict):
        return any(_has_nonfinite(v) for v in obj.values())
    if isinstance(obj, list):
        return any(_has_nonfinite(v) for v in obj)
    return False


@given(_JSON)
def test_encode_round_trips_or_refuses_nonfinite(obj):
    if _has_nonfinite(obj):
        with pytest.raises(InvalidInputError):
            encode(obj)
        return
    line = encode(obj)
    assert line.endswith(b"\n") and line.count(b"\n") == 1
    assert json.loads(line) == obj


@pytest.mark.parametrize("obj", [{"a": [1.0, {"b": np.float64("nan")}]}, (1.0, math.inf), np.array([1.0, -np.inf]),
                                 {"x": np.float32("inf")}])
def test_numpy_and_nested_nonfinite_values_are_refused(obj):
    with pytest.raises(InvalidInputError):
        encode(obj)


def test_numpy_values_and_int_keys_are_written_as_the_json_module_does():
    obj = {"i": np.int64(3), "x": np.float64(0.5), "a": np.array([1.0, 2.0]), "counts": {1: 2, 5: 0}}
    assert json.loads(encode(obj)) == {"i": 3, "x": 0.5, "a": [1.0, 2.0], "counts": {"1": 2, "5": 0}}
