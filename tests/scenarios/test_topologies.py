"""The workspace topology in the recordings: the nine-topology recording and gallery, the nodes and text panels.

The recording's numbers are checked against the library functions that measure
each quantity on its own (find_nodes, count_cusps via classify, count_aspects,
tree_code, analytic_topology), not against the one call that made the recording.
"""

from __future__ import annotations

import ast

import numpy as np
import pytest

from atlas.outputs import TEMPORARY_SUFFIX
from kinematics.arrangement import count_aspects
from kinematics.classification import classify
from kinematics.nodes import find_nodes
from kinematics.regions import tree_code
from kinematics.topology import analytic_topology, topology
from scenarios.core import Budget
from scenarios.readback import read_recording
from scenarios.report import TOPOLOGY_COLUMNS
from scenarios.runner import run_suite
from scenarios.topologies import GALLERY, RECORDING, TOPOLOGY_DESIGNS

from .conftest import DESIGN_ROWS, static_values

#: Logged positions are float32: agreement to this fraction of the reach.
POSITION_TOL = 1e-6


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The suite with no scenario and no paper figure: only the topology recording and gallery."""
    out = tmp_path_factory.mktemp("topologies")
    results, figs, files = run_suite([], out, 0, Budget(grid=48), jobs=1, paper_figures=False)
    assert results == [] and figs == []
    return out, files


def _table(markdown: str) -> list[dict[str, str]]:
    """The rows of the first markdown table whose header holds every column of TOPOLOGY_COLUMNS."""
    lines = markdown.splitlines()
    for i, line in enumerate(lines):
        head = [c.strip() for c in line.strip().strip("|").split("|")]
        if set(TOPOLOGY_COLUMNS) <= set(head):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append(dict(zip(head, (c.strip() for c in row.strip().strip("|").split("|")))))
            return rows
    raise AssertionError("no topology table in the text panel")


def _check_row(row: dict[str, str], design) -> None:
    """The table row's values against the library, quantity by quantity."""
    nd = design.normalized()
    assert ast.literal_eval(row["design"]) == pytest.approx(design.lengths)
    assert row["numeric"] == f"WT{topology(design).numeric}"
    assert row["analytic"] == f"WT{int(analytic_topology(*design.lengths)[0][0])}"
    assert int(row["cusps"]) == len(classify(design).cusps)
    assert int(row["nodes"]) == len(find_nodes(design))
    assert int(row["aspects"]) == int(count_aspects([nd.d3], [nd.d4], [nd.r2])[0])
    assert ast.literal_eval(row["tree code"]) == tree_code(design).code


def _check_nodes(path, entity: str, design) -> None:
    nodes = find_nodes(design)
    entities = read_recording(path).entities
    if not nodes:
        assert entity not in entities
        return
    logged = np.asarray(static_values(path, entity, "Points2D:positions"), dtype=float)
    expected = np.array([[n.rho, n.z] for n in nodes])
    np.testing.assert_allclose(logged, expected, atol=POSITION_TOL * design.reach)
    assert len(static_values(path, entity + "/label", "Points2D:labels")) == len(nodes)


def test_each_design_is_in_its_topology():
    for label, design in TOPOLOGY_DESIGNS.items():
        t = topology(design)
        assert (t.numeric, t.analytic) == (label, label)


def test_the_topology_recording_and_gallery_are_written_whole(written):
    out, files = written
    assert files == [out / RECORDING, out / "figures" / GALLERY]
    assert files[1].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in out.rglob("*") if p.name.endswith(TEMPORARY_SUFFIX)]
    rec = read_recording(files[0])  # refuses a file without its footer or its /complete entity
    assert rec.recordings == 1 and rec.blueprints == 1
    assert sorted(o for kind, o, _ in rec.views if kind == "2D") == sorted(f"/WT{k}" for k in range(1, 10))
    for k, design in TOPOLOGY_DESIGNS.items():
        assert {f"/WT{k}/plane/{e}" for e in ("regions", "WS1", "WS2")} <= rec.entities
        assert (f"/WT{k}/plane/cusps" in rec.entities) == bool(classify(design).cusps)


def test_logged_nodes_are_find_nodes(written):
    out, files = written
    for k, design in TOPOLOGY_DESIGNS.items():
        _check_nodes(files[0], f"/WT{k}/plane/nodes", design)


def test_topology_panel_counts_are_the_library_counts(written):
    out, files = written
    rows = _table(static_values(files[0], "/info", "TextDocument:text")[0])
    assert [r["topology"] for r in rows] == [f"WT{k}" for k in TOPOLOGY_DESIGNS]
    for row, design in zip(rows, TOPOLOGY_DESIGNS.values()):
        _check_row(row, design)


def test_scenario_recordings_give_the_topology_and_mark_the_nodes(runs):
    out, codes = runs
    for s in DESIGN_ROWS:
        path = out / f"{s.name}.rrd"
        _check_nodes(path, "/section/plane/nodes", s.manipulator)
        rows = _table(static_values(path, "/info", "TextDocument:text")[0])
        assert len(rows) == 1
        _check_row(rows[0], s.manipulator)


def test_every_topology_view_has_a_labelled_grid_and_visible_singular_line_points(written):
    """Each WT<k> view has grid lines and tick labels whose values are their coordinates; the images of the
    singular lines (WT8, WT9 among others) are drawn at least 1.6 % of the reach wide and darker than the
    lightest region colour by half the RGB range, so they show in a small view."""
    from scenarios.figures import REGION_COLORS

    _, files = written
    path = files[0]
    entities = read_recording(path).entities
    for k, design in TOPOLOGY_DESIGNS.items():
        labels = static_values(path, f"/WT{k}/plane/grid/labels", "Points2D:labels")
        pos = np.asarray(static_values(path, f"/WT{k}/plane/grid/labels", "Points2D:positions"))
        for (x, y), text in zip(pos, labels):
            name, value = text.split("=")
            assert abs((x if name == "rho" else y) - float(value)) < 1e-5 * max(1.0, abs(float(value))), text
        assert {t.split("=")[0] for t in labels} == {"rho", "z"}
        entity = f"/WT{k}/plane/singular_line_points"
        if entity in entities:
            radius = static_values(path, entity, "Points2D:radii")[0]
            assert radius >= 0.016 * design.reach, k
            rgb = np.array([(static_values(path, entity, "Points2D:colors")[0] >> s) & 255 for s in (24, 16, 8)])
            assert np.all(np.array(REGION_COLORS[2]) - rgb > 127), k
    assert {"/WT8/plane/singular_line_points", "/WT9/plane/singular_line_points"} <= entities
