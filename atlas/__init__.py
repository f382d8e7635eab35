"""The parameter-space atlas as a library: sweep a grid of designs, compare numeric and analytic domains.

One concept per module: :mod:`~atlas.spec` (the grid), :mod:`~atlas.sweep`
(classify it chunk by chunk), :mod:`~atlas.result` (the classified grid and
its npz), :mod:`~atlas.cache` (finished chunks on disk), :mod:`~atlas.backends`
(where the tasks run), :mod:`~atlas.oracle_sample` (the planning oracle on
sampled designs), :mod:`~atlas.verdicts`, :mod:`~atlas.analysis` (what the
atlas says about the paper's claims), :mod:`~atlas.figures` (Figure 7),
:mod:`~atlas.recording` (the rerun recording), :mod:`~atlas.outputs` (locked
output directory, atomic files) and :mod:`~atlas.run`: :func:`run_atlas`, the
whole pipeline in one call. The chain atlas (two or three modified-DH parameters of any 3R chain
around a base chain) reuses the same machinery: :mod:`~atlas.chain_spec`, :mod:`~atlas.chain_sweep`,
:mod:`~atlas.chain_orthogonal` (the seed's family checked against the seed's code),
:mod:`~atlas.chain_oracle`, :mod:`~atlas.chain_analysis`, :mod:`~atlas.chain_figures` and
:func:`run_chain_atlas` (:mod:`~atlas.chain_run`).

The names below are imported on first use, so ``import atlas.spec`` (what the
command line needs to parse its arguments) does not load the planning oracle.
"""

from __future__ import annotations

import importlib

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "SweepSpec", "Axis", "parse_axis", "run_chain_atlas",
           "ChainSweepSpec", "parse_chain_axis", "parse_base"]

_HOME = {"run_atlas": "run", "AtlasRun": "run", "AtlasInterrupted": "run", "SweepSpec": "spec", "Axis": "spec",
         "parse_axis": "spec", "run_chain_atlas": "chain_run", "ChainSweepSpec": "chain_spec",
         "parse_chain_axis": "chain_spec", "parse_base": "chain_spec"}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
