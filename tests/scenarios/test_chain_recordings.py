"""The chain scenarios' recordings, read back with rerun's reader and checked against independent
computations: FK and det(J) of the logged joint angles (kinematics.chains), IK of the logged target,
triple IK solutions at the logged cusps, the IK counts and det(J) signs at the pixels of the rasters."""

from __future__ import annotations

import re

import numpy as np
import pytest

from kinematics.angles import wrap_angle
from kinematics.chains import analyse_chain, chain_forward, chain_inverse, chain_jacobian
from scenarios.analysis import section_to_world
from scenarios.bodies import body_of, section_coordinates
from scenarios.readback import read_recording, scalar_series
from scenarios.recording import APPLICATION_ID, COMMON_ENTITIES, COMPLETE

from .conftest import CHAIN_ROWS, SMALL, image, static_values, temporal_values

#: Tolerance of float32 storage, relative to the chain's length scale.
F32 = 1e-5
#: Entities of the seed family's recordings that a chain recording draws per component instead.
FAMILY_ONLY = {"/section/plane/WS1", "/section/plane/WS2", "/joint/plane/S1", "/joint/plane/S2"}
EXPECTED_VIEWS = {("3D", "/world"), ("2D", "/section"), ("2D", "/joint"), ("TimeSeries", "/series/det"),
                  ("TimeSeries", "/series/joints"), ("TextDocument", "/info")}
rows = pytest.mark.parametrize("row", CHAIN_ROWS, ids=lambda r: r.name)
SKEW, PUMA = CHAIN_ROWS


def _rrd(chain_runs, row):
    return chain_runs[0] / f"{row.name}.rrd"


def _det(chain, q23) -> np.ndarray:
    q = np.column_stack([np.zeros(len(q23)), q23])
    return np.linalg.det(chain_jacobian(chain, q))


@rows
def test_chain_scenario_agrees_with_its_numeric_verdict(chain_runs, row):
    assert chain_runs[1][row.name] == 0


@rows
def test_recording_has_blueprint_entities_and_a_legend_of_exactly_them(chain_runs, row):
    path = _rrd(chain_runs, row)
    rec = read_recording(path)
    assert (rec.recordings, rec.blueprints) == (1, 1)
    assert (rec.application_id, rec.recording_id) == (APPLICATION_ID, f"{row.name}-seed0")
    assert {(kind, origin) for kind, origin, _ in rec.views} == EXPECTED_VIEWS
    assert set(COMMON_ENTITIES) - FAMILY_ONLY <= rec.entities and not FAMILY_ONLY & rec.entities
    components = {e for e in rec.entities if e.startswith("/joint/plane/singular/component_")}
    images = {e for e in rec.entities if e.startswith("/section/plane/boundary/component_")}
    assert len(components) == len(images) == (2 if row is SKEW else 4)
    text = static_values(path, "/info", "TextDocument:text")[0]
    named = set(re.findall(r"`(/[^`]+)`", text[text.index("## What you see"):]))
    listed = set(static_values(path, COMPLETE, "entities"))
    assert named == {e for e in listed if e != "/info" and not e.endswith("/label")}
    if row is SKEW:
        assert {"/joint/plane/ompl_path", "/joint/plane/optimised_path", "/section/plane/cusps"} <= rec.entities
    else:
        assert {"/joint/plane/crossing_path", "/joint/plane/crossings", "/section/plane/aspect_evidence"} \
            <= rec.entities and "/section/plane/cusps" not in rec.entities


@rows
def test_motion_det_and_target_are_consistent(chain_runs, row):
    """det(J) of the logged angles; the motion ends at the target's IK solutions; strict sign or a change."""
    path, c = _rrd(chain_runs, row), row.manipulator
    L = c.length_scale
    _, det = scalar_series(path, "/series/det")
    _, q = scalar_series(path, "/series/joints")
    det = det[:, 0]
    np.testing.assert_allclose(det, np.linalg.det(chain_jacobian(c, q)), rtol=F32, atol=F32 * np.abs(det).max())
    target = np.asarray(static_values(path, "/world/target", "Points3D:positions")[0])
    np.testing.assert_allclose(chain_forward(c, q[[0, -1]]), [target, target], atol=F32 * L)
    if row is SKEW:  # a nonsingular posture change: one strict sign, two distinct IK solutions
        assert np.all(det > 0) or np.all(det < 0)
        assert np.max(np.abs(wrap_angle(q[-1] - q[0]))) > 1e-3
    else:
        signs = np.sign(det)
        assert np.count_nonzero(signs[1:] != signs[:-1]) == len(
            static_values(path, "/joint/plane/crossings", "Points2D:positions")) >= 1
    ik = chain_inverse(c, target.astype(float))
    logged = np.asarray(static_values(path, "/joint/plane/ik_solutions", "Points2D:positions"))
    assert len(logged) == ik.count == 4
    sol = ik.q[: ik.count, 1:3]
    for t in logged:
        assert np.min(np.max(np.abs(wrap_angle(sol - t)), axis=1)) < 1e-4
    target_2d = np.asarray(static_values(path, "/section/plane/target", "Points2D:positions")[0])
    np.testing.assert_allclose(target_2d, section_coordinates(c, target), atol=F32 * L)
    _, trace = temporal_values(path, "/section/plane/trace", "LineStrips2D:strips")
    np.testing.assert_allclose(np.asarray(trace[-1][0]), section_coordinates(c, chain_forward(c, q)), atol=F32 * L)


def test_logged_cusps_are_triple_ik_solutions(chain_runs):
    path, c = _rrd(chain_runs, SKEW), SKEW.manipulator
    cusps = np.asarray(static_values(path, "/section/plane/cusps", "Points2D:positions"), dtype=float)
    exact = np.array([[cp.rho, cp.z] for cp in analyse_chain(c).cusps])
    np.testing.assert_allclose(cusps, exact, atol=F32 * c.length_scale)  # the logged points (float32) are these
    ik = chain_inverse(c, section_to_world(c, exact[:, 0], exact[:, 1]))
    assert np.all(ik.multiplicity.max(axis=-1) == 3)


@rows
def test_rasters_are_placed_in_data_coordinates(chain_runs, row):
    path, c = _rrd(chain_runs, row), row.manipulator
    rng = np.random.default_rng(8)
    counts, t, s = image(path, "/section/plane/regions")
    r, k = rng.integers(counts.shape[0], size=300), rng.integers(counts.shape[1], size=300)
    rho, z = (t + s * np.stack([k + 0.5, r + 0.5], axis=-1)).T
    np.testing.assert_array_equal(counts[r, k], chain_inverse(c, section_to_world(c, rho, z)).count)
    labels, t, s = image(path, "/joint/plane/aspects")
    r, k = rng.integers(labels.shape[0], size=2000), rng.integers(labels.shape[1], size=2000)
    det = _det(c, t + s * np.stack([k + 0.5, r + 0.5], axis=-1))
    for a in np.unique(labels[r, k]):
        if a:
            signs = np.sign(det[labels[r, k] == a])
            assert np.all(signs == signs[0]), f"aspect {a} holds both signs of det(J)"


def test_puma_evidence_points_and_planner_attempts(chain_runs):
    """Every sampled point is drawn dark green (its IK solutions in distinct aspects); each failed attempt
    joins two same-sign solutions and its trees keep that sign of det(J)."""
    path, c = _rrd(chain_runs, PUMA), PUMA.manipulator
    colors = static_values(path, "/section/plane/aspect_evidence", "Points2D:colors")
    assert len(colors) >= 50 and set(colors) == {0x007800FF}
    ik = np.asarray(static_values(path, "/joint/plane/ik_solutions", "Points2D:positions"))
    sign = np.sign(_det(c, ik))
    attempts = sorted(e for e in read_recording(path).entities if "/planner_attempts/" in e)
    assert len(attempts) == 2  # two pairs of same-sign solutions among four
    for entity in attempts:
        i, j = (int(x) - 1 for x in re.findall(r"q(\d)", entity.rsplit("/", 1)[1]))
        assert sign[i] == sign[j]
        pts = np.concatenate([np.asarray(strip) for strip in static_values(path, entity, "LineStrips2D:strips")])
        inside = np.all(np.abs(pts) <= np.pi, axis=1)
        assert inside.sum() > 10 and np.all(np.sign(_det(c, pts[inside])) == sign[i])


def test_a_chain_without_an_exact_aspect_count_still_records(tmp_path):
    """d3 = d4 in the seed's family: two singular lines merge, the exact aspect count is not defined
    (kinematics.chains.aspects); the scenario says so instead of failing, and writes its recording."""
    import json
    import math

    from scenarios._cli import scenario_main
    from kinematics.chains import MDHChain

    doc = {"convention": "mdh", "point": [2.0, 0.0, 0.0], "joints": [
        {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
        {"alpha": -math.pi / 2, "d": 1.0, "r": 1.0, "theta_offset": 0.0},
        {"alpha": math.pi / 2, "d": 2.0, "r": 0.0, "theta_offset": 0.0}]}
    chain = MDHChain(alpha=[0.0, -math.pi / 2, math.pi / 2], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.0], point=[2.0, 0.0, 0.0])
    assert analyse_chain(chain).aspects is None  # the premise: a degenerate arrangement
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(doc))
    code = scenario_main("skew_chain_posture_change", ["--chain", str(path), "--out", str(tmp_path),
                                                             "--seed", "0", *SMALL])
    assert code == 0
    # a --chain run is an override: its recording is named after the document (scenarios._cli.run_name)
    assert read_recording(tmp_path / "skew_chain_posture_change-chain_chain.rrd") is not None


def test_skew_colours_its_boundaries_like_the_design_recordings(chain_runs, tmp_path):
    """The component whose image reaches farthest (the outer boundary) has the colour of the design recordings'
    WS2 (outer), the other one that of their WS1 (inner): read from a design recording, not from the palette."""
    from scenarios._cli import scenario_main

    assert scenario_main("domain2_posture_change", ["--out", str(tmp_path), "--seed", "0", *SMALL]) == 0
    design = tmp_path / "domain2_posture_change.rrd"
    ws1, ws2 = (static_values(design, f"/section/plane/{n}", "LineStrips2D:colors")[0] for n in ("WS1", "WS2"))
    path = _rrd(chain_runs, SKEW)
    comps = sorted(e for e in read_recording(path).entities if e.startswith("/section/plane/boundary/"))
    assert len(comps) == 2
    reach = [np.max(np.linalg.norm(np.concatenate([np.asarray(s) for s in static_values(
        path, e, "LineStrips2D:strips")]), axis=1)) for e in comps]
    outer, inner = (comps[int(np.argmax(reach))], comps[int(np.argmin(reach))])
    assert static_values(path, outer, "LineStrips2D:colors")[0] == ws2
    assert static_values(path, inner, "LineStrips2D:colors")[0] == ws1
    # the same colour for the component on the torus
    torus = outer.replace("/section/plane/boundary/", "/joint/plane/singular/")
    assert static_values(path, torus, "LineStrips2D:colors")[0] == ws2


def test_skew_joint_path_is_drawn_in_one_piece(chain_runs):
    """The joint view is centred so that the posture change crosses no edge of its square: one strip, and the
    logged state follows it continuously (no jump of about 2 pi between steps)."""
    path = _rrd(chain_runs, SKEW)
    assert len(static_values(path, "/joint/plane/optimised_path", "LineStrips2D:strips")) == 1
    _, state = temporal_values(path, "/joint/plane/state", "Points2D:positions")
    q = np.array([s[0] for s in state])
    assert np.max(np.abs(np.diff(q, axis=0))) < np.pi


def test_puma_det_plainly_changes_sign_along_the_timeline(chain_runs):
    """Along the straight motion of the timeline det(J) goes beyond +-SIGN_MARGIN * reach^3 on both sides (not a
    graze of zero), and every sign change is marked on det(J) = 0."""

    margin = 0.02 * body_of(PUMA.manipulator).reach ** 3
    path = _rrd(chain_runs, PUMA)
    steps, det = scalar_series(path, "/series/det")
    det = np.asarray(det)[:, 0]
    assert det.max() > margin and det.min() < -margin
    marked, _ = scalar_series(path, "/series/det/crossings")
    assert len(marked) == int(np.count_nonzero(np.sign(det[:-1]) != np.sign(det[1:])))
