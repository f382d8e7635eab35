"""The chain sweep spec: axes in degrees or radians, the base chain, the grid's columns, the cache key."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from atlas.mdh import CHAIN_PARAMETERS, DEFAULT_BASE, chain_code_fingerprint
from atlas.spec import parse_base
from atlas.spec import Axis, SweepSpec
from kinematics import CuspidalError

from ._grids import alpha3_d4_spec, chain_axis, chain_spec


def test_angles_are_degrees_on_request_and_radians_in_the_library():
    a = chain_axis("alpha3", "60:120:201", degrees=True)
    assert (a.lo, a.hi, a.n) == (math.radians(60), math.radians(120), 201)
    assert a.values[100] == math.pi / 2  # the orthogonal value lies exactly on the grid
    assert chain_axis("alpha3", "1:2:3").lo == 1.0
    assert chain_axis("d4", "0.05:5:3", degrees=True).hi == 5.0  # lengths are never converted
    assert chain_axis("r3", "-1:1:3").lo == -1.0  # offsets may be negative
    assert parse_base("alpha2=90, d3=0.5", degrees=True) == {"alpha2": math.pi / 2, "d3": 0.5}


@pytest.mark.parametrize("name, text", [("foo", "1:2:3"), ("d4", "2:1:3"), ("d4", "1:2:1"), ("d4", "1:2"),
                                        ("d4", "a:2:3"), ("d4", "1:2:x"), ("d4", "1:inf:3"), ("d4", 3)])
def test_bad_axes_are_refused(name, text):
    with pytest.raises(CuspidalError):
        chain_axis(name, text)


@pytest.mark.parametrize("text", ["d3", "d3=x", "d3=1,d3=2", "q=1", "d3=nan"])
def test_bad_base_values_are_refused(text):
    with pytest.raises(CuspidalError):
        parse_base(text)


def test_spec_checks_its_axes_and_base():
    d4 = chain_axis("d4", "1:2:3")
    for axes in [(d4,), (d4, d4), (d4, chain_axis("d3", "1:2:3"), chain_axis("r2", "1:2:3"),
                                    chain_axis("r3", "1:2:3")), (d4, Axis("zz", 1, 2, 3))]:
        with pytest.raises(CuspidalError):
            chain_spec(axes=axes)
    with pytest.raises(CuspidalError):
        chain_spec(axes=(d4, chain_axis("d3", "1:2:3")), base={"q": 1.0})
    with pytest.raises(CuspidalError):
        chain_spec(axes=(d4, chain_axis("d3", "1:2:3")), samples=8)


def test_columns_put_each_axis_value_on_the_base_chain():
    spec = alpha3_d4_spec(base={"d3": 0.7})
    cols = spec.columns(np.arange(spec.size))
    assert spec.shape == (9, 12) and spec.n_chunks == 4
    flat = 5 * 12 + 7  # alpha3 index 5, d4 index 7
    assert cols["alpha3"][flat] == spec.axes[0].values[5] and cols["d4"][flat] == spec.axes[1].values[7]
    assert cols["d3"][flat] == 0.7
    for k in set(CHAIN_PARAMETERS) - {"alpha3", "d4", "d3"}:
        assert np.all(cols[k] == DEFAULT_BASE[k])


def test_round_trip_and_cache_key():
    spec = alpha3_d4_spec()
    assert SweepSpec.from_dict(spec.as_dict()) == spec
    assert spec.key() == alpha3_d4_spec().key()
    assert spec.key() != replace(spec, samples=256).key()
    assert spec.key() != alpha3_d4_spec(base={"r3": 0.1}).key()
    assert spec.key() != spec.key(fingerprint="0" * 16)
    assert len(chain_code_fingerprint()) == 16
