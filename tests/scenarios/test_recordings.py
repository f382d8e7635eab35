"""The recordings, read back with rerun's own reader: stores, views, entities, and their values.

Values are checked against independent computations: forward kinematics of
the logged joint angles, det(J) of the pixel centres of the logged rasters,
the cusps of :func:`kinematics.cusps.find_cusps`, so each test fails if a
2-D entity is not in data coordinates or the recording contradicts itself.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from kinematics import det_jacobian, forward_kinematics, inverse_kinematics
from kinematics.angles import wrap_angle
from kinematics.cusps import find_cusps
from kinematics.forward import rho_z
from scenarios import analysis
from scenarios.readback import read_recording, scalar_series
from scenarios.recording import APPLICATION_ID, COMMON_ENTITIES, COMPLETE

from .conftest import DESIGN_ROWS, image, static_values, temporal_values

CUSPIDAL = {r.name for r in DESIGN_ROWS if r.kind == "posture change"}
EXPECTED_VIEWS = {("3D", "/world"), ("2D", "/section"), ("2D", "/joint"), ("TimeSeries", "/series/det"),
                  ("TimeSeries", "/series/joints"), ("TextDocument", "/info")}
#: Tolerance of float32 storage, relative to the design's reach.
F32 = 1e-5
rows = pytest.mark.parametrize("row", DESIGN_ROWS, ids=lambda r: r.name)


def _rrd(runs, row):
    return runs[0] / f"{row.name}.rrd"


@rows
def test_scenario_agrees_with_the_classification(runs, row):
    assert runs[1][row.name] == 0, f"{row.name} contradicts the analytic classification"


@rows
def test_recording_has_blueprint_and_entities(runs, row):
    rec = read_recording(_rrd(runs, row))
    assert (rec.recordings, rec.blueprints) == (1, 1)
    assert (rec.application_id, rec.recording_id) == (APPLICATION_ID, f"{row.name}-seed0")
    assert {(kind, origin) for kind, origin, _ in rec.views} == EXPECTED_VIEWS
    assert set(COMMON_ENTITIES) <= rec.entities
    d = row.manipulator
    assert ("/joint/plane/singular_lines" in rec.entities) == (d.d3 <= d.d4)
    if row.name in CUSPIDAL:
        assert {"/joint/plane/ompl_path", "/joint/plane/optimised_path", "/joint/plane/oracle_witness_path",
                "/section/plane/cusps"} <= rec.entities
    else:
        assert {"/joint/plane/crossing_path", "/joint/plane/crossings", "/section/plane/aspect_evidence"} \
            <= rec.entities
        assert "/section/plane/cusps" not in rec.entities
    attempts = {e for e in rec.entities if e.startswith("/joint/plane/planner_attempts/")}
    assert len(attempts) == (2 if row.domain == 5 else 0)  # two same-sign pairs of four solutions; none of two


@rows
def test_what_you_see_lists_exactly_the_entities_of_the_file(runs, row):
    path = _rrd(runs, row)
    text = static_values(path, "/info", "TextDocument:text")[0]
    legend = text[text.index("## What you see"):]
    named = set(re.findall(r"`(/[^`]+)`", legend))
    listed = set(static_values(path, COMPLETE, "entities"))
    assert named == {e for e in listed if e != "/info" and not e.endswith("/label")}
    assert listed <= read_recording(path).entities


@rows
def test_logged_series_and_motion_are_consistent(runs, row):
    """det(J) of the logged angles; ends at the target; one sign along a posture change, a change otherwise."""
    path, d = _rrd(runs, row), row.manipulator
    steps, det = scalar_series(path, "/series/det")
    steps_q, q = scalar_series(path, "/series/joints")
    assert np.array_equal(steps, np.arange(len(steps))) and np.array_equal(steps_q, steps)
    det = det[:, 0]
    np.testing.assert_allclose(det, det_jacobian(d, q), rtol=F32, atol=F32 * np.max(np.abs(det)))
    target = np.asarray(static_values(path, "/world/target", "Points3D:positions")[0])
    np.testing.assert_allclose(forward_kinematics(d, q[[0, -1]]), [target, target], atol=F32 * d.reach)
    if row.name in CUSPIDAL:
        assert np.all(det > 0) or np.all(det < 0)
        assert np.max(np.abs(wrap_angle(q[-1] - q[0]))) > 1e-3  # two distinct configurations
    else:
        crossings = static_values(path, "/joint/plane/crossings", "Points2D:positions")
        assert len(crossings) == analysis.sign_changes(det) >= 1


@rows
def test_2d_geometry_is_in_data_coordinates(runs, row):
    """Trace, state, target, IK solutions and cusps are logged in (rho, z) and (theta2, theta3)."""
    path, d = _rrd(runs, row), row.manipulator
    _, q = scalar_series(path, "/series/joints")
    steps, trace = temporal_values(path, "/section/plane/trace", "LineStrips2D:strips")
    np.testing.assert_allclose(np.asarray(trace[-1][0]), rho_z(forward_kinematics(d, q)), atol=F32 * d.reach)
    _, state = temporal_values(path, "/joint/plane/state", "Points2D:positions")
    np.testing.assert_allclose(wrap_angle(np.asarray([s[0] for s in state]) - q[:, 1:3]), 0.0, atol=1e-5)
    target = np.asarray(static_values(path, "/world/target", "Points3D:positions")[0])
    target_2d = np.asarray(static_values(path, "/section/plane/target", "Points2D:positions")[0])
    np.testing.assert_allclose(target_2d, rho_z(target), atol=F32 * d.reach)
    ik = inverse_kinematics(d, target).q
    ik = ik[~np.isnan(ik[:, 0])]
    logged = np.asarray(static_values(path, "/joint/plane/ik_solutions", "Points2D:positions"))
    assert len(logged) == len(ik)
    for t in logged:  # each logged solution is one of the IK solutions of the logged target
        assert np.min(np.max(np.abs(wrap_angle(ik[:, 1:3] - t)), axis=1)) < 1e-4
    if row.name in CUSPIDAL:
        cusps = find_cusps(d)
        logged = np.asarray(static_values(path, "/section/plane/cusps", "Points2D:positions"))
        np.testing.assert_allclose(logged, [[c.rho, c.z] for c in cusps], atol=F32 * d.reach)
        np.testing.assert_allclose(logged, rho_z(forward_kinematics(d, np.array([c.q for c in cusps]))),
                                   atol=1e-4 * d.reach)


@rows
def test_rasters_are_placed_in_data_coordinates(runs, row):
    """The pixel centres of the rasters, mapped by their transforms, carry the right values there."""
    path, d = _rrd(runs, row), row.manipulator
    rng = np.random.default_rng(8)
    counts, t, s = image(path, "/section/plane/regions")
    r, c = rng.integers(counts.shape[0], size=300), rng.integers(counts.shape[1], size=300)
    rho, z = (t + s * np.stack([c + 0.5, r + 0.5], axis=-1)).T
    ik = inverse_kinematics(d, np.stack([rho, np.zeros_like(rho), z], axis=-1))
    np.testing.assert_array_equal(counts[r, c], ik.count)
    labels, t, s = image(path, "/joint/plane/aspects")
    r, c = rng.integers(labels.shape[0], size=2000), rng.integers(labels.shape[1], size=2000)
    theta = t + s * np.stack([c + 0.5, r + 0.5], axis=-1)
    det = det_jacobian(d, np.column_stack([np.zeros(len(theta)), theta]))
    for k in np.unique(labels[r, c]):
        if k:  # one sign of det(J) on each aspect (0: unresolved grid points at det(J) = 0)
            signs = np.sign(det[labels[r, c] == k])
            assert np.all(signs == signs[0]), f"aspect {k} holds both signs of det(J)"


@pytest.mark.parametrize("row", [r for r in DESIGN_ROWS if r.domain == 5], ids=lambda r: r.name)
def test_planner_attempts_stay_in_one_sign_of_det(runs, row):
    """The drawn trees of each failed attempt keep the sign of det(J) of its two IK solutions."""
    path, d = _rrd(runs, row), row.manipulator
    ik = np.asarray(static_values(path, "/joint/plane/ik_solutions", "Points2D:positions"))
    sign = np.sign(det_jacobian(d, np.column_stack([np.zeros(len(ik)), ik])))
    for entity in sorted(e for e in read_recording(path).entities if "/planner_attempts/" in e):
        i, j = (int(x) - 1 for x in re.findall(r"q(\d)", entity.rsplit("/", 1)[1]))
        assert sign[i] == sign[j]
        pts = np.concatenate([np.asarray(strip) for strip in static_values(path, entity, "LineStrips2D:strips")])
        inside = np.all(np.abs(pts) <= np.pi, axis=1)  # pieces drawn past the edge of the square wrap
        dets = det_jacobian(d, np.column_stack([np.zeros(inside.sum()), pts[inside]]))
        assert len(dets) > 10 and np.all(np.sign(dets) == sign[i])


def _rgb(value) -> np.ndarray:
    return np.array([(value >> 24) & 255, (value >> 16) & 255, (value >> 8) & 255], dtype=float)


@rows
def test_joint_paths_stand_out_from_every_aspect(runs, row):
    """Every path of the joint view differs in colour from every aspect (RGB distance > 100)."""
    path = _rrd(runs, row)
    context = static_values(path, "/joint/plane/aspects", "AnnotationContext:context")
    entries = context[0] if isinstance(context[0], list) else context
    aspects = [_rgb(c["class_description"]["info"]["color"]) for c in entries if c["class_id"]]
    assert len(aspects) >= 2
    names = [e for e in read_recording(path).entities if e.rsplit("/", 1)[-1] in (
        "ompl_path", "optimised_path", "oracle_witness_path", "crossing_path")]
    assert names
    for entity in names:
        color = _rgb(static_values(path, entity, "LineStrips2D:colors")[0])
        assert min(np.linalg.norm(color - a) for a in aspects) > 100, entity


def _tick_value(text: str) -> tuple[str, float]:
    """('rho', 2.0) from 'rho=2'; ('theta2', -pi/2) from 'theta2=-pi/2'."""
    name, value = text.split("=")
    if "pi" in value:
        num = value.replace("pi", "").replace("/2", "")
        k = {"": 1.0, "-": -1.0}.get(num, None)
        k = float(num) if k is None else k
        return name, k * np.pi * (0.5 if "/2" in value else 1.0)
    return name, float(value)


@rows
def test_2d_views_have_a_grid_labelled_in_data_units(runs, row):
    """Each 2-D view has grid lines and tick labels; a label's value is its position's coordinate (data units)."""
    path = _rrd(runs, row)
    for plane, names in (("/section/plane", ("rho", "z")), ("/joint/plane", ("theta2", "theta3"))):
        assert {f"{plane}/grid/lines", f"{plane}/grid/labels"} <= read_recording(path).entities
        pos = np.asarray(static_values(path, f"{plane}/grid/labels", "Points2D:positions"))
        labels = static_values(path, f"{plane}/grid/labels", "Points2D:labels")
        seen = set()
        for (x, y), text in zip(pos, labels):
            name, value = _tick_value(text)
            assert name in names
            seen.add(name)
            assert abs((x if name == names[0] else y) - value) < 1e-5 * max(1.0, abs(value)), text
        assert seen == set(names)
        lines = static_values(path, f"{plane}/grid/lines", "LineStrips2D:strips")
        assert len(lines) == len(labels)


@rows
def test_the_text_panel_opens_with_the_verdict(runs, row):
    """The first section after the title is the verdict: the oracle's verdict, then certificate or evidence."""
    from scenarios.report import VERDICT_HEADING

    text = static_values(_rrd(runs, row), "/info", "TextDocument:text")[0]
    lines = [ln for ln in text.splitlines() if ln.strip()]
    assert lines[0].startswith("# ") and lines[1] == VERDICT_HEADING
    assert re.search(r"oracle: \*\*(cuspidal|noncuspidal|inconclusive)\*\*", lines[2])
    assert ("certificate" in lines[3]) == (row.name in CUSPIDAL)


@rows
def test_the_target_label_hides_no_node(runs, row):
    """The target's label point keeps clear of every node and cusp (the offset of scenarios.view_geometry)."""
    path = _rrd(runs, row)
    entities = read_recording(path).entities
    label = np.asarray(static_values(path, "/section/plane/target/label", "Points2D:positions")[0])
    target = np.asarray(static_values(path, "/section/plane/target", "Points2D:positions")[0])
    reach = row.manipulator.reach
    assert np.linalg.norm(label - target) > 0.08 * reach
    for entity in ("/section/plane/nodes", "/section/plane/cusps"):
        if entity in entities:
            pts = np.asarray(static_values(path, entity, "Points2D:positions"))
            assert np.min(np.linalg.norm(pts - label, axis=1)) > 0.05 * reach, entity


@rows
def test_joint_view_geometry_stays_in_its_square_and_the_timeline_is_short(runs, row):
    """Every strip of the joint view lies in the square of side 2 pi about the view's centre (no planner edge
    sticks out past the raster); the raster covers that square; the timeline has at most MAX_STEPS + 1 steps."""
    from scenarios.view_geometry import MAX_STEPS

    path = _rrd(runs, row)
    labels, t, s = image(path, "/joint/plane/aspects")
    lo = t + 0.5 * s  # the first pixel centre
    hi = lo + s * (np.array(labels.shape[::-1]) - 1)
    for entity in sorted(e for e in read_recording(path).entities if e.startswith("/joint/plane/")):
        try:
            strips = static_values(path, entity, "LineStrips2D:strips")
        except (KeyError, IndexError, ValueError):
            continue
        pts = np.concatenate([np.asarray(p, dtype=float) for p in strips])
        assert np.all(pts >= lo - s - 1e-6) and np.all(pts <= hi + s + 1e-6), entity
    steps, _ = temporal_values(path, "/joint/plane/state", "Points2D:positions")
    assert len(steps) <= MAX_STEPS + 1


@pytest.mark.parametrize("row", [r for r in DESIGN_ROWS if r.kind != "posture change"], ids=lambda r: r.name)
def test_det_sign_changes_are_marked_in_the_det_plot(runs, row):
    """The det(J) plot marks each step where the logged det(J) changes sign, at det(J) = 0."""
    path = _rrd(runs, row)
    steps, det = scalar_series(path, "/series/det")
    det = np.asarray(det)[:, 0]
    marked, zeros = scalar_series(path, "/series/det/crossings")
    k = np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:]))
    assert len(marked) == len(k) >= 1 and np.all(np.asarray(zeros) == 0)
    for m, i in zip(sorted(marked), k):
        assert m in (steps[i], steps[i + 1])
