"""The parameter-space atlas as a library: sweep a grid of any family, summarise it, draw it.

One concept per module, the same for every family: :mod:`~atlas.family` (what a family gives: its
parameters, fields and per-chunk computation), :mod:`~atlas.orthogonal` (the seed's designs d2, d3, d4,
r2) and :mod:`~atlas.mdh` (any 3R chain, the ``--chains-csv`` columns), :mod:`~atlas.axes` and
:mod:`~atlas.spec` (the grid: :class:`SweepSpec`), :mod:`~atlas.sweep` (compute it chunk by chunk),
:mod:`~atlas.result` (the swept grid and its npz), :mod:`~atlas.cache` (finished chunks on disk),
:mod:`~atlas.backends` (where the tasks run), :mod:`~atlas.oracle_sample` (the planning oracle on a
sample), :mod:`~atlas.analysis` (the summary; :mod:`~atlas.domains` for the seed's five domains,
:mod:`~atlas.topology` for its topologies, :mod:`~atlas.seed_family` for the seed's designs among the
chains), :mod:`~atlas.figures` (Figure 7; :mod:`~atlas.topology_figures`, :mod:`~atlas.cusp_figures`),
:mod:`~atlas.recording` (the rerun recording), :mod:`~atlas.outputs` (locked output directory, atomic
files) and :mod:`~atlas.run`: :func:`run_atlas`, the whole pipeline in one call.

The names below are imported on first use, so ``import atlas.spec`` (what the
command line needs to parse its arguments) does not load the planning oracle.
"""

from __future__ import annotations

import importlib

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "AtlasOptions", "BackendOptions", "OracleOptions", "SweepSpec",
           "Axis", "parse_axis", "parse_base", "orthogonal_grid"]

_HOME = {"run_atlas": "run", "AtlasRun": "run", "AtlasInterrupted": "run", "AtlasOptions": "run",
         "BackendOptions": "run", "OracleOptions": "run", "SweepSpec": "spec", "Axis": "spec", "parse_axis": "spec",
         "parse_base": "spec", "orthogonal_grid": "spec"}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
