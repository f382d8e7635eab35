"""Scenarios (issue 4): every scenario runs with small budgets and its recording reads back right.

The recordings are read with rerun's own reader (:mod:`scenarios.readback`,
built on ``rerun.chunk.RrdReader``): the stores, the blueprint's views, the
entity paths, and the logged det(J) series, which must keep one sign along
the posture changes of domains 2-4 and change sign along the straight
motions of domains 1 and 5. The logged joint angles are checked against the
logged det(J) and the target point (the recording is self-consistent).
"""

from __future__ import annotations

import importlib

import numpy as np

from kinematics.angles import wrap_angle
import pytest

from kinematics import Design, det_jacobian, forward_kinematics
from kinematics.classification import classify
from scenarios import analysis, figures
from scenarios.suite import SCENARIOS
from scenarios.__main__ import main as main_all
from scenarios.readback import read_recording, scalar_series, static_component
from scenarios.recording import APPLICATION_ID, COMMON_ENTITIES

#: Small budgets: the scenarios' logic is unchanged, only grids, samples and iteration caps shrink.
SMALL = ["--grid", "64", "--aspect-resolution", "128", "--points", "60", "--oracle-budget", "5",
         "--time-limit", "2", "--planner-iterations", "2000", "--no-figure"]
CUSPIDAL = {m.NAME for m in SCENARIOS if m.DOMAIN in (2, 3, 4)}
EXPECTED_VIEWS = {("3D", "/world"), ("2D", "/section"), ("2D", "/joint"), ("TimeSeries", "/series/det"),
                  ("TimeSeries", "/series/joints"), ("TextDocument", "/info")}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run every scenario script once (seed 0) into one temporary folder."""
    out = tmp_path_factory.mktemp("recordings")
    codes = {}
    for module in SCENARIOS:
        codes[module.NAME] = module.main(["--out", str(out), "--seed", "0", *SMALL])
    return out, codes


@pytest.mark.parametrize("module", SCENARIOS, ids=lambda m: m.NAME)
def test_default_designs_are_in_their_domain(module):
    c = classify(module.DESIGN)
    assert c.analytic_domain == module.DOMAIN
    assert c.numeric_domain == module.DOMAIN


def test_domain4_design_has_cusps_on_both_boundaries():
    c = classify(importlib.import_module("scenarios.domain4_posture_change").DESIGN)
    assert (c.inner, c.outer) == (2, 2)


@pytest.mark.parametrize("module", SCENARIOS, ids=lambda m: m.NAME)
def test_scenario_agrees_with_the_classification(runs, module, capsys):
    out, codes = runs
    assert codes[module.NAME] == 0, f"{module.NAME} contradicts the analytic classification"
    assert (out / f"{module.NAME}.rrd").is_file()


@pytest.mark.parametrize("module", SCENARIOS, ids=lambda m: m.NAME)
def test_recording_has_blueprint_and_entities(runs, module):
    out, _ = runs
    rec = read_recording(out / f"{module.NAME}.rrd")
    assert (rec.recordings, rec.blueprints) == (1, 1)
    assert rec.application_id == APPLICATION_ID
    assert rec.recording_id == f"{module.NAME}-seed0"
    assert {(kind, origin) for kind, origin, _ in rec.views} == EXPECTED_VIEWS
    missing = set(COMMON_ENTITIES) - rec.entities
    assert not missing
    design = module.DESIGN
    if design.d3 <= design.d4:
        assert {"/joint/plane/singular_lines", "/section/plane/singular_line_points"} <= rec.entities
    else:
        assert "/joint/plane/singular_lines" not in rec.entities
    if module.NAME in CUSPIDAL:
        assert {"/joint/plane/ompl_path", "/joint/plane/optimised_path", "/joint/plane/oracle_witness_path",
                "/section/plane/cusps"} <= rec.entities
    else:
        assert {"/joint/plane/crossing_path", "/joint/plane/crossings", "/section/plane/aspect_evidence"} \
            <= rec.entities
        assert "/section/plane/cusps" not in rec.entities


@pytest.mark.parametrize("module", SCENARIOS, ids=lambda m: m.NAME)
def test_logged_det_series(runs, module):
    """det(J) keeps its sign along a posture change (domains 2-4), changes sign otherwise (1, 5)."""
    out, _ = runs
    path = out / f"{module.NAME}.rrd"
    steps, det = scalar_series(path, "/series/det")
    steps_q, q = scalar_series(path, "/series/joints")
    assert det.shape[1] == 1 and q.shape[1] == 3
    assert np.array_equal(steps, np.arange(len(steps))) and np.array_equal(steps_q, steps)
    det = det[:, 0]
    # the logged det(J) is that of the logged joint angles
    np.testing.assert_allclose(det, det_jacobian(module.DESIGN, q), rtol=1e-5, atol=1e-5 * np.max(np.abs(det)))
    # both ends of the motion reach the target point
    target = np.asarray(static_component(path, "/world/target", "Points3D:positions")[0][0])
    ends = forward_kinematics(module.DESIGN, q[[0, -1]])
    np.testing.assert_allclose(ends, np.stack([target, target]), atol=1e-5 * module.DESIGN.reach)
    if module.NAME in CUSPIDAL:
        assert np.all(det != 0) and (np.all(det > 0) or np.all(det < 0))
        assert analysis.sign_changes(det) == 0
        # a posture change: the two ends are distinct configurations
        assert np.max(np.abs(wrap_angle(q[-1] - q[0]))) > 1e-3
    else:
        assert analysis.sign_changes(det) >= 1


@pytest.mark.parametrize("module", SCENARIOS, ids=lambda m: m.NAME)
def test_text_panel(runs, module):
    out, _ = runs
    text = static_component(out / f"{module.NAME}.rrd", "/info", "TextDocument:text")[0][0]
    assert f"**domain {module.DOMAIN}**" in text
    assert "condition (7)" in text and "C1 = " in text
    assert "verdict: **" in text
    if module.NAME in CUSPIDAL:
        assert "verdict: **cuspidal**" in text and "independent certification** (planning.certify): **yes**" in text
    else:
        assert "verdict: **noncuspidal**" in text
        assert "in one aspect = **1**" in text


def test_bad_design_gives_one_error_line(tmp_path, capsys):
    module = SCENARIOS[0]
    code = module.main(["--out", str(tmp_path), "--d4", "-1.5"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "error: d4 must be > 0" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_design_on_a_surface_is_refused(tmp_path, capsys):
    module = SCENARIOS[0]
    c2 = 2 * np.sqrt(10.0) / 3  # C2 at d3 = 2, r2 = 1 (eq. (4))
    code = module.main(["--out", str(tmp_path), "--d3", "2", "--d4", repr(float(c2)), "--r2", "1"])
    err = capsys.readouterr().err
    assert code == 2 and "separating surface C2" in err
    code = module.main(["--out", str(tmp_path), "--r2", "0"])
    err = capsys.readouterr().err
    assert code == 2 and "r2 = 0" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_bad_budget_is_an_argparse_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        SCENARIOS[0].main(["--out", str(tmp_path), "--seed", "-3"])
    assert exc.value.code == 2
    assert "non-negative integer seed" in capsys.readouterr().err


def test_override_moves_the_scenario_to_the_design_domain(tmp_path, capsys):
    """A domain-2 script given a domain-5 design records the evidence of domain 5, and says so."""
    module = importlib.import_module("scenarios.domain2_posture_change")
    code = module.main(["--out", str(tmp_path), "--d3", "0.5", "--d4", "2", "--r2", "0.5", *SMALL])
    cap = capsys.readouterr()
    assert code == 0
    assert "domain 5, not the scenario's domain 2" in cap.err
    rec = read_recording(tmp_path / f"{module.NAME}.rrd")
    assert "/joint/plane/crossing_path" in rec.entities


def test_main_runs_selected_scenarios_and_prints_the_table(tmp_path, capsys):
    name = "domain1_no_posture_change"
    code = main_all(["--out", str(tmp_path), "--only", name, "--jobs", "1", *SMALL[:-1], "--no-paper-figures"])
    text = capsys.readouterr().out
    assert code == 0
    header = text.splitlines()[0].split()
    for col in ("scenario", "analytic", "oracle", "min|det", "recording"):
        assert any(h.startswith(col) for h in header)
    assert name in text and "noncuspidal" in text
    assert (tmp_path / f"{name}.rrd").is_file()
    png = tmp_path / "figures" / f"{name}.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seed_same_recording_content(tmp_path):
    """Seeded: two runs of a scenario log the same det(J) series and the same path."""
    module = importlib.import_module("scenarios.domain3_posture_change")
    series = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert module.main(["--out", str(out), "--seed", "7", *SMALL]) == 0
        series.append(scalar_series(out / f"{module.NAME}.rrd", "/series/joints")[1])
    np.testing.assert_array_equal(series[0], series[1])


@pytest.mark.parametrize("item", figures.PAPER_FIGURES, ids=lambda f: f.name)
def test_paper_figure_designs(item):
    c = classify(item.design)
    assert c.agree
    assert f"domain {c.analytic_domain}" in item.caption


def test_write_paper_figures(tmp_path):
    paths = figures.write_paper_figures(tmp_path, n_rho=48)
    assert [p.name for p in paths] == [f"{f.name}.png" for f in figures.PAPER_FIGURES] + ["fig7_parameter_section.png"]
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_ik_count_grid_matches_the_inverse_kinematics():
    d = Design(d3=2.0, d4=1.5, r2=1.0)
    g = analysis.ik_count_grid(d, 40)
    assert g.counts.shape[1] == 40 and set(np.unique(g.counts)) <= {0, 2, 4}
    assert 4 in g.fractions() and 2 in g.fractions()
    rho0, _, _, z1 = g.extent
    r, c = 7, 25
    from kinematics import inverse_kinematics

    p = [rho0 + g.pixel * (c + 0.5), 0.0, z1 - g.pixel * (r + 0.5)]
    assert inverse_kinematics(d, p).count == g.counts[r, c]


def test_split_wrapped_and_straight_path():
    pts = np.array([[0.0, 3.0], [0.1, 3.1], [0.2, -3.1], [0.3, -3.0]])
    parts = analysis.split_wrapped(pts)
    assert [len(p) for p in parts] == [2, 2]
    a, b = np.array([0.0, 3.0, -3.0]), np.array([0.5, -3.0, 3.0])
    path = analysis.straight_joint_path(a, b, max_step=0.05)
    np.testing.assert_allclose(path[0], a)
    np.testing.assert_allclose(wrap_angle(path[-1] - b), 0.0, atol=1e-12)
    assert np.max(np.linalg.norm(np.diff(path, axis=0), axis=1)) <= 0.05 * np.sqrt(3) + 1e-12
    assert np.max(np.abs(path[-1] - a)) < np.pi  # the short way round
    assert analysis.sign_changes([1.0, 0.0, 2.0, -1.0, -3.0, 4.0]) == 2
