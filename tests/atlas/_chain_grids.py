"""Shared small chain grids of the chain-atlas tests."""

from __future__ import annotations

from atlas.chain_spec import ChainSweepSpec, parse_chain_axis


def alpha3_d4_spec(**kw) -> ChainSweepSpec:
    """9 x 12 chains: alpha3 in 70..110 deg (90 deg on the grid) against d4, around the default base, 4 chunks."""
    base = dict(axes=(parse_chain_axis("alpha3", "70:110:9", degrees=True), parse_chain_axis("d4", "0.05:5:12")),
                chunk=30)
    base.update(kw)
    return ChainSweepSpec(**base)
