"""The grid of an atlas: axis text, the spec's checks, the grid order, the chunks and the cache key."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from atlas.orthogonal import MAX_DESIGNS
from atlas.spec import Axis, SweepSpec, orthogonal_grid, parse_axis
from kinematics import CuspidalError

from ._grids import small_spec


def test_parse_axis_ranges_and_single_values():
    ax = parse_axis("d3", "0.05:4:400")
    assert (ax.lo, ax.hi, ax.n) == (0.05, 4.0, 400)
    assert ax.values[0] == 0.05 and ax.values[-1] == 4.0 and ax.values.size == 400
    np.testing.assert_allclose(np.diff(ax.values), ax.step, rtol=1e-12)
    one = parse_axis("r2", " 1e0 ")
    assert one.n == 1 and one.values.tolist() == [1.0] and one.step == 0.0
    assert parse_axis("d4", ax.text()) == Axis("d4", 0.05, 4.0, 400)


@pytest.mark.parametrize("text", ["4:0.05:400", "1:2:0", "1:2:1", "1:2:2.5", "a:2:3", "1:2", "nan:2:3", "1:inf:3",
                                  "-1:2:10", "0:1:5", "1:2:3:4", "", "1e999:2e999:3", "0x10:20:3", "1_0:20:3"])
def test_parse_axis_refuses_malformed_ranges_naming_the_axis_not_a_flag(text):
    with pytest.raises(CuspidalError) as info:
        parse_axis("d3", text)
    assert "d3" in str(info.value) and "--" not in str(info.value) and "\n" not in str(info.value)


def test_parse_axis_refuses_a_single_value_where_a_range_is_needed_and_non_text():
    with pytest.raises(CuspidalError):
        parse_axis("d3", "1", allow_single=False)
    with pytest.raises(CuspidalError):
        parse_axis("d3", 1.0)
    with pytest.raises(CuspidalError):
        parse_axis("r2", "-1")


@pytest.mark.parametrize("change", [dict(d2=0.0), dict(d2=float("nan")), dict(samples=8), dict(samples=64.0),
                                    dict(chunk=0), dict(chunk=True), dict(r2=Axis("r2", -1.0, -1.0, 1))])
def test_spec_refuses_bad_parameters(change):
    with pytest.raises(CuspidalError):
        small_spec(**change)


def test_spec_refuses_a_grid_too_large_for_memory():
    n = int(MAX_DESIGNS ** 0.5) + 1
    with pytest.raises(CuspidalError):
        orthogonal_grid(d3=Axis("d3", 0.1, 1, n), d4=Axis("d4", 0.1, 1, n), r2=Axis("r2", 1, 1, 1))


def test_grid_order_and_chunks_cover_every_design_once():
    spec = small_spec(chunk=7)
    seen = np.concatenate([np.arange(spec.size)[spec.chunk_slice(i)] for i in range(spec.n_chunks)])
    assert seen.tolist() == list(range(spec.size))
    assert sum(spec.chunk_rows(i) for i in range(spec.n_chunks)) == spec.size
    d3, d4, r2 = spec.designs(np.array([0, 1, spec.r2.n, spec.size - 1]))
    assert r2[1] == spec.r2.values[1] and d4[2] == spec.d4.values[1] and d3[3] == spec.d3.values[-1]
    D3, D4, R2 = spec.grid()
    assert D3.shape == spec.shape
    flat = np.arange(spec.size)
    np.testing.assert_array_equal(np.stack(spec.designs(flat)), np.stack([D3.ravel(), D4.ravel(), R2.ravel()]))
    with pytest.raises(IndexError):
        spec.chunk_slice(spec.n_chunks)


def test_spec_round_trips_through_its_dict():
    spec = small_spec(d2=2.0, samples=64)
    assert SweepSpec.from_dict(spec.as_dict()) == spec


def test_cache_key_depends_on_every_sweep_parameter():
    spec = small_spec()
    keys = {spec.key(), replace(spec, samples=64).key(), replace(spec, chunk=61).key(), small_spec(d2=2.0).key(),
            small_spec(d4=parse_axis("d4", "0.05:5:11")).key(), small_spec(r2=parse_axis("r2", "0.5")).key()}
    assert len(keys) == 6
    assert spec.key() == small_spec().key()
    assert spec.key("other-code") != spec.key()
