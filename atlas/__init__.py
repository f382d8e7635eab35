"""The parameter-space atlas as a library: sweep a grid of designs, compare numeric and analytic domains.

One concept per module: :mod:`~atlas.spec` (the grid), :mod:`~atlas.sweep`
(classify it chunk by chunk), :mod:`~atlas.result` (the classified grid and
its npz), :mod:`~atlas.cache` (finished chunks on disk), :mod:`~atlas.backends`
(where the tasks run), :mod:`~atlas.oracle_sample` (the planning oracle on
sampled designs), :mod:`~atlas.verdicts`, :mod:`~atlas.analysis` (what the
atlas says about the paper's claims), :mod:`~atlas.figures` (Figure 7),
:mod:`~atlas.recording` (the rerun recording), :mod:`~atlas.outputs` (locked
output directory, atomic files) and :mod:`~atlas.run`: :func:`run_atlas`, the
whole pipeline in one call.

The names below are imported on first use, so ``import atlas.spec`` (what the
command line needs to parse its arguments) does not load the planning oracle.
"""

from __future__ import annotations

import importlib

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "SweepSpec", "Axis", "parse_axis"]

_HOME = {"run_atlas": "run", "AtlasRun": "run", "AtlasInterrupted": "run", "SweepSpec": "spec", "Axis": "spec",
         "parse_axis": "spec"}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
