"""``cuspidal oracle`` and ``cuspidal posture-change``: JSON objects, batches, exit codes, bad input."""

import json

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics import Design
from planning.certify import certify_path

FIG2A = ["--d3", "2", "--d4", "1.5", "--r2", "1"]
DOMAIN5 = ["--d3", "0.5", "--d4", "2", "--r2", "0.5"]


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_oracle_json_cuspidal(capsys):
    code, out, err = _run(capsys, ["oracle", *FIG2A, "--seed", "2", "--json"])
    assert code == 0
    obj = json.loads(out)
    assert set(obj) == {"design", "verdict", "witness", "evidence", "limits"} and obj["limits"] is None
    assert obj["design"] == {"d2": 1.0, "d3": 2.0, "d4": 1.5, "r2": 1.0}
    assert obj["verdict"] == "cuspidal"
    w = obj["witness"]
    assert set(w) == {"point", "start", "goal", "path", "det_sign", "min_abs_det", "certified"}
    assert w["certified"] is True
    path = np.array(w["path"])
    assert path.shape[1] == 3 and np.linalg.norm(np.diff(path, axis=0), axis=1).max() <= 0.1
    assert certify_path(Design(d3=2.0, d4=1.5, r2=1.0), path, sign=w["det_sign"], point=w["point"]).certified


def test_oracle_optimize_flag(capsys):
    code, out, _ = _run(capsys, ["oracle", *FIG2A, "--json"])
    plain = json.loads(out)
    code2, out2, _ = _run(capsys, ["oracle", *FIG2A, "--json", "--optimize"])
    opt = json.loads(out2)
    assert code == code2 == 0 and plain["verdict"] == opt["verdict"] == "cuspidal"
    assert plain["evidence"]["witness_optimized"] is False and "optimization" not in plain["evidence"]["search"]
    assert opt["evidence"]["search"]["optimization"]["status"] == "Solve_Succeeded"
    assert opt["evidence"]["witness_optimized"] is True
    for obj in (plain, opt):
        w = obj["witness"]
        assert certify_path(Design(d3=2.0, d4=1.5, r2=1.0), w["path"], sign=w["det_sign"], point=w["point"]).certified


def test_oracle_text_and_noncuspidal(capsys):
    code, out, _ = _run(capsys, ["oracle", *DOMAIN5])
    assert code == 0 and "verdict  noncuspidal" in out and "no aspect holds two IK solutions" in out
    code, out, _ = _run(capsys, ["oracle", *FIG2A])
    assert code == 0 and "verdict  cuspidal" in out and "certified True" in out


def test_oracle_csv_batch_reports_bad_rows_and_goes_on(capsys, tmp_path):
    f = tmp_path / "designs.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n1,abc,1,1\n1,0.5,2,0.5\n1,2,1,0\n2,4,3,2\n")
    code, out, _ = _run(capsys, ["oracle", "--csv", str(f), "--json"])
    assert code == 1
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 5
    assert [r.get("verdict") for r in rows] == ["cuspidal", None, "noncuspidal", "noncuspidal", "cuspidal"]
    assert rows[1]["row"] == 2 and "d3" in rows[1]["error"]
    # r2 = 0: a verdict (tests/planning/test_r2_zero_oracle.py), the design's JSON shape
    assert rows[3]["design"] == {"d2": 1.0, "d3": 2.0, "d4": 1.0, "r2": 0.0}


def test_posture_change_with_a_point(capsys):
    code, out, _ = _run(capsys, ["posture-change", *FIG2A, "--point", "2.51853", "0", "1.70936",
                                 "--objective", "clearance", "--json"])
    assert code == 0
    obj = json.loads(out)
    assert obj["success"] and obj["certified"] and obj["objective"] == "clearance"
    assert obj["statistics"]["max_step"] <= 0.1
    assert obj["statistics"]["optimization"]["status"] == "Solve_Succeeded"
    assert certify_path(Design(d3=2.0, d4=1.5, r2=1.0), obj["path"], point=obj["point"]).certified


def test_posture_change_without_a_point_uses_the_oracle(capsys):
    code, out, _ = _run(capsys, ["posture-change", *FIG2A])
    assert code == 0 and "posture change  found" in out and "waypoints (theta1, theta2, theta3)" in out


def test_posture_change_impossible_is_exit_1(capsys):
    code, out, err = _run(capsys, ["posture-change", *DOMAIN5, "--point", "1", "0", "1"])
    assert code == 1 and "NOT found" in out
    assert err == ""  # the reason is said once, in the output


def test_posture_change_impossible_says_why_once_in_text_and_json(capsys):
    """A noncuspidal design: the reason is written once (the text's first line, or the JSON's "reason"), not
    again on stderr."""
    code, out, err = _run(capsys, ["posture-change", *DOMAIN5])
    reason = out.splitlines()[0].split(": ", 1)[1]
    assert code == 1 and err == "" and out.count(reason) == 1
    code, out, err = _run(capsys, ["posture-change", *DOMAIN5, "--json"])
    assert code == 1 and err == "" and out.count(json.loads(out)["reason"]) == 1


@pytest.mark.parametrize("argv", [
    ["oracle", "--d3", "2", "--d4", "1.5"],
    ["oracle", "--d3", "2", "--d4", "-1.5", "--r2", "1"],
    ["oracle", *FIG2A, "--seed", "-1"],
    ["oracle", *FIG2A, "--time-limit", "0"],
    ["oracle", "--d3", "2", "--d4", "nan", "--r2", "1"],
    ["posture-change", *FIG2A, "--point", "100", "0", "0"],
    ["posture-change", *FIG2A, "--time-limit", "-2"],
    ["posture-change", *FIG2A, "--seed", "-2"],
])
def test_bad_input_is_one_stderr_line_and_exit_2(capsys, argv):
    code, out, err = _run(capsys, argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("cuspidal") and ": error: " in err and "Traceback" not in err


def test_csv_missing_file_is_exit_2(capsys, tmp_path):
    code, _, err = _run(capsys, ["oracle", "--csv", str(tmp_path / "missing.csv"), "--json"])
    assert code == 2 and err.startswith("cuspidal: error: ")
