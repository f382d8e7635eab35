"""Shared small grids of the atlas tests (the seed's designs and chains) and the run options they use."""

from __future__ import annotations

import numpy as np

from atlas.mdh import CHAINS
from atlas.orthogonal import FIELDS
from atlas.result import AtlasResult
from atlas.run import AtlasOptions, BackendOptions, OracleOptions, run_atlas
from atlas.spec import SweepSpec, orthogonal_grid, parse_axis


def small_spec(**kw) -> SweepSpec:
    """720 designs across all five domains, r2 in {0.5, 1.25, 2}, 12 chunks of 60."""
    base = dict(d3=parse_axis("d3", "0.05:4:24"), d4=parse_axis("d4", "0.05:5:10"),
                r2=parse_axis("r2", "0.5:2:3"), chunk=60)
    base.update(kw)
    return orthogonal_grid(**base)


def chain_axis(name: str, text: str, *, degrees: bool = False):
    """The axis of a chain parameter as the command line writes it (``LO:HI:N``)."""
    return parse_axis(name, text, family=CHAINS, allow_single=False, degrees=degrees)


def chain_spec(**kw) -> SweepSpec:
    """A grid of chains (``axes``, ``base``, ``samples``, ``chunk``, ``topology``)."""
    return SweepSpec(family=CHAINS, **kw)


def alpha3_d4_spec(**kw) -> SweepSpec:
    """9 x 12 chains: alpha3 in 70..110 deg (90 deg on the grid) against d4, around the default base, 4 chunks."""
    base = dict(axes=(chain_axis("alpha3", "70:110:9", degrees=True), chain_axis("d4", "0.05:5:12")), chunk=30)
    base.update(kw)
    return chain_spec(**base)


_BACKEND = ("scheduler", "workers", "processes", "worker_timeout")


def run_with(spec: SweepSpec, out, *, progress=None, command=None, oracle=0, seed=0, oracle_time=None, **kw):
    """:func:`atlas.run_atlas` with the options written as keywords (backend ones, ``oracle``, ``seed``,
    ``oracle_time``, and the fields of :class:`atlas.run.AtlasOptions`)."""
    backend = BackendOptions(**{k: kw.pop(k) for k in _BACKEND if k in kw})
    options = AtlasOptions(backend=backend, oracle=OracleOptions(sample=oracle, seed=seed, time_limit=oracle_time),
                           **kw)
    return run_atlas(spec, out, options, progress=progress, command=command)


def assert_same_fields(a: AtlasResult, b: AtlasResult) -> None:
    for k in FIELDS:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
