"""Shared small grids of the atlas tests."""

from __future__ import annotations

import numpy as np

from atlas.result import FIELDS, AtlasResult
from atlas.spec import SweepSpec, parse_axis


def small_spec(**kw) -> SweepSpec:
    """720 designs across all five domains, r2 in {0.5, 1.25, 2}, 12 chunks of 60."""
    base = dict(d3=parse_axis("d3", "0.05:4:24"), d4=parse_axis("d4", "0.05:5:10"),
                r2=parse_axis("r2", "0.5:2:3"), chunk=60)
    base.update(kw)
    return SweepSpec(**base)


def assert_same_fields(a: AtlasResult, b: AtlasResult) -> None:
    for k in FIELDS:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
