"""The parameter-space atlas as a library: sweep a grid of designs, compare numeric and analytic domains.

One concept per module: :mod:`~atlas.spec` (the grid), :mod:`~atlas.sweep`
(classify it chunk by chunk), :mod:`~atlas.cache` (finished chunks on disk),
:mod:`~atlas.backends` (where the tasks run), :mod:`~atlas.oracle_sample`
(the planning oracle on sampled designs), :mod:`~atlas.analysis` (what the
atlas says about the paper's claims), :mod:`~atlas.figures` (Figure 7),
:mod:`~atlas.recording` (the rerun recording), :mod:`~atlas.outputs` (locked
output directory, atomic files) and :mod:`~atlas.run`: :func:`run_atlas`, the
whole pipeline in one call.
"""

from .run import AtlasInterrupted, AtlasRun, run_atlas
from .spec import Axis, SweepSpec, parse_axis

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "SweepSpec", "Axis", "parse_axis"]
