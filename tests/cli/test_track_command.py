"""``cuspidal track``: the issue's JSON, the anchor's feasibility counts, exit codes, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from kinematics import Design, forward_kinematics
from tests.cli._in_process import run_cli

ROOT = Path(__file__).resolve().parents[2]
SEED = ["--d3", "2", "--d4", "1.5", "--r2", "1"]
STARTS_KEYS = {"q", "feasible", "certified", "end_q", "end_index", "posture_changed", "s_fail", "min_det", "rms_speed",
               "stop", "p_fail", "q_fail", "limit"}
#: FK of a reported configuration against the path's point it belongs to (the tracker's tolerance is 1e-5 x reach).
TOL_POINT = 1e-4


def _json(argv):
    status, out, err = run_cli(["track", *argv, "--json"])
    assert not err
    return status, json.loads(out)


def test_the_anchors_line_has_two_starts_that_follow_it():
    """find_feasible_moveL_graph.m: (2,0,0) -> (1,0,0) '2 feasible' (of the four IK solutions at (2,0,0))."""
    status, d = _json([*SEED, "--line", "2", "0", "0", "1", "0", "0"])
    assert status == 0
    assert set(d) == {"design", "path", "starts", "ends", "best", "placement", "limits", "cut"}
    assert d["limits"] is None and d["cut"] is None
    assert all(set(s) == STARTS_KEYS for s in d["starts"])
    assert len(d["starts"]) == 4 and sum(s["feasible"] for s in d["starts"]) == 2
    design = Design(d3=2, d4=1.5, r2=1)
    for s in d["starts"]:
        assert np.linalg.norm(forward_kinematics(design, s["q"]) - [2, 0, 0]) < TOL_POINT * design.reach
        assert s["posture_changed"] is None  # an open path
        if s["feasible"]:
            assert s["s_fail"] is None and s["certified"]
            assert np.allclose(d["ends"][s["end_index"]], s["end_q"])
            assert np.linalg.norm(forward_kinematics(design, s["end_q"]) - [1, 0, 0]) < TOL_POINT * design.reach
        else:
            assert 0 < s["s_fail"] < 1 and s["end_q"] is None
    assert d["starts"][d["best"]]["feasible"]
    assert d["placement"] is None


def test_a_line_no_start_follows_is_a_verdict_with_status_1():
    """(1,0,0) -> (4,0,0): '0 feasible' in the anchor; every start stops at its s*."""
    status, d = _json([*SEED, "--line", "1", "0", "0", "4", "0", "0"])
    assert status == 1
    assert d["best"] is None and d["starts"]
    assert all(not s["feasible"] and 0 < s["s_fail"] < 1 for s in d["starts"])


def test_the_closed_example_path_changes_posture():
    status, d = _json([*SEED, "--path", "examples/track_circle.csv"]) if Path.cwd() == ROOT else \
        _json([*SEED, "--path", str(ROOT / "examples/track_circle.csv")])
    assert status == 0 and d["path"]["closed"]
    changed = [s for s in d["starts"] if s["feasible"] and s["posture_changed"]]
    assert changed
    for s in changed:  # a different IK solution of the same point: by angles, mod 2 pi
        assert np.linalg.norm(np.angle(np.exp(1j * (np.array(s["end_q"]) - s["q"])))) > 1e-3


def test_an_arc_is_centre_start_axis_angle():
    arc = ["--arc", "1.35549", "0", "0.50467", "1.65549", "0", "0.50467", "0", "1", "0", "1.0"]
    status, d = _json([*SEED, *arc, "--samples", "200"])
    assert status == 0 and d["path"]["kind"] == "arc" and not d["path"]["closed"]
    # the end point: the start turned by 1 rad about +y through the centre (right-hand rule)
    design = Design(d3=2, d4=1.5, r2=1)
    c, r = np.array([1.35549, 0, 0.50467]), 0.3
    end = c + r * np.array([np.cos(1.0), 0.0, -np.sin(1.0)])
    for e in d["ends"]:
        assert np.linalg.norm(forward_kinematics(design, e) - end) < TOL_POINT * design.reach


def test_the_graph_method_runs():
    status, g = _json([*SEED, "--line", "2", "0", "0", "1", "0", "0", "--method", "graph"])
    assert status in (0, 1) and len(g["starts"]) == 4


def test_optimize_placement_gives_the_placement_object():
    status, d = _json([*SEED, "--line", "1", "0", "0", "4", "0", "0", "--optimize-placement", "--starts", "4"])
    assert status == 0
    p = d["placement"]
    assert p["success"] and p["before"] is None and p["after"] > 0
    R, o = np.array(p["rotation"]), np.array(p["offset"])
    assert np.allclose(R, np.eye(3))
    assert np.allclose(d["path"]["start"], R @ [1, 0, 0] + o) and np.allclose(d["path"]["end"], R @ [4, 0, 0] + o)
    assert d["starts"][d["best"]]["feasible"]


def test_text_output_has_one_row_per_start():
    status, out, err = run_cli(["track", *SEED, "--line", "2", "0", "0", "1", "0", "0"])
    assert status == 0 and not err
    lines = out.splitlines()
    header = next(i for i, line in enumerate(lines) if line.lstrip().startswith("#"))
    rows = lines[header + 1: header + 5]
    assert [r.split()[0] for r in rows] == ["0", "1", "2", "3"]


def _bad(tmp_path, argv, content: bytes | None = None):
    if content is not None:
        f = tmp_path / "p.csv"
        f.write_bytes(content)
        argv = [a if a != "FILE" else str(f) for a in argv]
    status, out, err = run_cli(["track", *SEED, *argv])
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize("argv, content", [
    (["--line", "200", "0", "0", "100", "0", "0"], None),        # unreachable: the anchor's 'No solutions'
    (["--line", "1", "0", "0", "1", "0", "0"], None),            # zero length
    (["--line", "1", "0", "0", "nan", "0", "0"], None),
    (["--path", "/nonexistent/p.csv"], None),
    (["--path", "FILE"], b"x,y\n1,0\n2,0\n"),                    # no z column
    (["--path", "FILE"], b"x,y,z\n2,0,0\n1,zero,0\n"),           # a field that is not a number
    (["--path", "FILE"], b"x,y,z\n2,0,0\n"),                     # one point
    (["--path", "FILE"], b"x,y,z\n\xff\xfe,0,0\n1,0,0\n"),       # not UTF-8
    (["--path", "FILE"], b"x,y,z\n2,0,0,4\n1,0,0\n"),            # too many fields
    (["--line", "2", "0", "0", "1", "0", "0", "--method", "graph", "--optimize-placement"], None),
    (["--line", "2", "0", "0", "1", "0", "0", "--samples", "1"], None),
])
def test_bad_input_is_one_line_and_status_2(tmp_path, argv, content):
    _bad(tmp_path, argv, content)


def test_chain_documents_are_accepted():
    status, out, err = run_cli(["track", "--chain", str(ROOT / "examples/chain.json"), "--line", "2.6", "0", "-0.25",
                                "2.4", "0.3", "-0.2", "--json"])
    assert not err and status in (0, 1)
    d = json.loads(out)
    assert d["chain"]["convention"] == "mdh" and d["starts"]


def test_help_names_both_input_kinds_with_existing_example_files():
    status, out, err = run_cli(["track", "--help"])
    assert status == 0 and not err
    examples = [line.strip() for line in out.split("examples:", 1)[1].splitlines() if line.strip().startswith("cuspidal")]
    assert any("--d3" in line for line in examples) and any("--chain " in line for line in examples)
    for line in examples:  # every example file exists
        for word in line.split():
            if word.startswith("examples/"):
                assert (ROOT / word).is_file()


LIMITS = ["--limits", "none", "none", "none", "none", "-1.25", "3.2"]
#: The exit of a branch at a joint limit: |q*_j - bound| (rad) and |FK(q*) - p(s*)| relative to the reach.
TOL_EXIT = 1e-9


def test_limits_on_the_command_line_stop_branches_at_the_limit():
    status, d = _json([*SEED, "--line", "2", "0", "0", "1", "0", "0", *LIMITS])
    assert status == 1  # no start follows the line within the limits: the verdict
    assert d["limits"] == [None, None, [-1.25, 3.2]] and d["cut"]["starts"] + len(d["starts"]) == 4
    design = Design(d3=2, d4=1.5, r2=1)
    for s in d["starts"]:
        assert set(s) == STARTS_KEYS and -1.25 - 1e-9 <= s["q"][2] <= 3.2 + 1e-9
        assert s["stop"] == "joint_limit" and s["limit"]["joint"] == 3
        bound = -1.25 if s["limit"]["bound"] == "lower" else 3.2
        assert abs(s["q_fail"][2] - bound) <= TOL_EXIT
        assert np.allclose(s["p_fail"], [2 - s["s_fail"], 0, 0], atol=1e-12)
        assert np.linalg.norm(forward_kinematics(design, s["q_fail"]) - s["p_fail"]) <= TOL_EXIT * design.reach


def test_a_chain_documents_limits_equal_the_option(tmp_path):
    doc = json.loads((ROOT / "examples/chain.json").read_text())
    line = ["--line", "2.6", "0", "-0.25", "2.4", "0.3", "-0.2"]
    status_a, a = _json(["--chain", str(ROOT / "examples/chain.json"), *line, "--limits", "-0.5", "0.5", "none",
                         "none", "none", "none"])
    f = tmp_path / "limited.json"
    f.write_text(json.dumps({**doc, "limits": [[-0.5, 0.5], None, None]}))
    status_b, b = _json(["--chain", str(f), *line])
    assert status_a == status_b and a["limits"] == b["limits"] == [[-0.5, 0.5], None, None]
    assert a["starts"] == b["starts"] and a["cut"] == b["cut"]
    assert all(-0.5 - 1e-9 <= s["q"][0] <= 0.5 + 1e-9 for s in a["starts"])
    status, out, err = run_cli(["track", "--chain", str(f), *line, "--limits", "-1", "1", "none", "none", "none",
                                "none"])
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv", [
    ["--line", "2", "0", "0", "1", "0", "0", *LIMITS, "--method", "graph"],    # the graph takes no limits
    ["--line", "2", "0", "0", "1", "0", "0", "--limits", "1", "0", "none", "none", "none", "none"],  # lo > hi
    ["--line", "2", "0", "0", "1", "0", "0", "--limits", "1", "none", "none", "none", "none", "none"],  # one 'none'
    ["--line", "2", "0", "0", "1", "0", "0", *LIMITS, "--optimize-placement"],  # placement bounds every joint
])
def test_bad_limits_are_one_line_and_status_2(tmp_path, argv):
    _bad(tmp_path, argv)
