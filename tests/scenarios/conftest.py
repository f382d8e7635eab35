"""Shared fixtures of the scenario tests: one run of every scenario (small budgets) and readers."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios._cli import scenario_main
from scenarios.catalogue import SCENARIOS
from scenarios.readback import open_whole, static_component

#: The rows of the seed's designs and the rows of chains (one catalogue, one script main for both).
DESIGN_ROWS = tuple(r for r in SCENARIOS if r.is_design)
CHAIN_ROWS = tuple(r for r in SCENARIOS if not r.is_design)

#: Small budgets: the scenarios' logic is unchanged, only grids, samples and iteration caps shrink.
SMALL = ["--grid", "64", "--aspect-resolution", "128", "--points", "60", "--oracle-budget", "5",
         "--time-limit", "2", "--planner-iterations", "2000", "--no-figure"]


@pytest.fixture(scope="session")
def runs(tmp_path_factory):
    """Run every scenario script once (seed 0) into one temporary folder: (folder, exit codes)."""
    out = tmp_path_factory.mktemp("recordings")
    codes = {row.name: scenario_main(row.name, ["--out", str(out), "--seed", "0", *SMALL]) for row in DESIGN_ROWS}
    return out, codes


@pytest.fixture(scope="session")
def chain_runs(tmp_path_factory):
    """Run every chain scenario script once (seed 0, small budgets): (folder, exit codes)."""
    out = tmp_path_factory.mktemp("chain_recordings")
    codes = {row.name: scenario_main(row.name, ["--out", str(out), "--seed", "0", *SMALL])
             for row in CHAIN_ROWS}
    return out, codes


def static_values(path, entity: str, column: str) -> list:
    """The instances of one component of a static entity (its last row)."""
    return static_component(path, entity, column)[-1]


def temporal_values(path, entity: str, column: str) -> tuple[np.ndarray, list]:
    """(step values, one list of instances per step) of a temporal entity, sorted by step."""
    steps, values = [], []
    for chunk in open_whole(path).stream():
        if chunk.entity_path == entity and not chunk.is_static:
            batch = chunk.to_record_batch()
            steps += batch.column("step").to_pylist()
            values += batch.column(column).to_pylist()
    order = np.argsort(steps, kind="stable")
    return np.asarray(steps)[order], [values[i] for i in order]


def image(path, entity: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(pixels (h, w), translation (2,), scale (2,)) of a static segmentation image and its transform."""
    fmt = static_values(path, entity, "SegmentationImage:format")[0]
    buffer = np.asarray(static_values(path, entity, "SegmentationImage:buffer")[0], dtype=np.uint8)
    h, w = fmt["height"], fmt["width"]
    dtype = np.uint8 if buffer.size == h * w else np.uint16
    pixels = buffer.view(dtype).reshape(h, w)
    translation = np.asarray(static_values(path, entity, "Transform3D:translation")[0])[:2]
    scale = np.asarray(static_values(path, entity, "Transform3D:scale")[0])[:2]
    return pixels, translation, scale
