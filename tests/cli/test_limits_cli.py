"""``--limits`` and a chain document's ``"limits"`` on classify / oracle / posture-change (issue 17): the JSON's
``"limits"`` key, one line for bad limits, and the oracle refusing limits it does not apply yet."""

from __future__ import annotations

import json

import pytest

from tests.cli._in_process import run_cli

DESIGN = ["--d3", "2", "--d4", "1.5", "--r2", "1"]
LIMITS = ["--limits", "-1", "1", "none", "none", "0", "2"]
PAIRS = [[-1.0, 1.0], None, [0.0, 2.0]]


@pytest.fixture
def chain_file(tmp_path):
    status, out, _ = run_cli(["catalogue", "seed-fig2a"])
    assert status == 0
    path = tmp_path / "chain.json"
    path.write_text(out)
    return path, json.loads(out)


def test_classify_json_limits():
    s0, plain, _ = run_cli(["classify", *DESIGN, "--json"])
    s1, limited, _ = run_cli(["classify", *DESIGN, "--json", *LIMITS])
    assert (s0, s1) == (0, 0)
    a, b = json.loads(plain), json.loads(limited)
    assert a["limits"] is None and b["limits"] == PAIRS
    own = ("limits", "within_limits")  # the unlimited counts unchanged; the box aspects beside them
    assert {k: v for k, v in a.items() if k not in own} == {k: v for k, v in b.items() if k not in own}
    assert a["within_limits"] is None and b["within_limits"]["box"] == PAIRS and b["within_limits"]["aspects"] >= 1


def test_classify_chain_document_limits(chain_file, tmp_path):
    path, doc = chain_file
    with_limits = tmp_path / "limited.json"
    with_limits.write_text(json.dumps({**doc, "limits": PAIRS}))
    _, a, _ = run_cli(["classify", "--chain", str(with_limits), "--json"])
    _, b, _ = run_cli(["classify", "--chain", str(path), "--json", *LIMITS])
    assert json.loads(a) == json.loads(b)
    assert json.loads(a)["limits"] == PAIRS and "limits" not in json.loads(a)["chain"]
    status, out, err = run_cli(["classify", "--chain", str(with_limits), "--json", *LIMITS])  # given twice
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("bad", [["1", "1", "none", "none", "0", "2"], ["0", "1", "none", "3", "0", "2"],
                                 ["0", "1", "0", "1", "0", "nan"]])
def test_bad_limits_one_line(bad):
    status, out, err = run_cli(["classify", *DESIGN, "--limits", *bad])
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_posture_change_within_limits():
    """posture-change --limits: narrow limits leave one IK solution inside (not found, exit 1); wide limits give a
    certified path whose every waypoint is inside the box (straight segments: the whole path, planning.limits)."""
    point = ["--point", "2.51853", "0", "1.70936"]
    s1, narrow, _ = run_cli(["posture-change", *DESIGN, *point, "--json", "--limits", *["-0.3", "0.3"] * 3])
    s2, wide, _ = run_cli(["posture-change", *DESIGN, *point, "--json", *LIMITS[:1], "-3.2", "3.2", "none", "none",
                           "-3", "3"])
    rn, rw = json.loads(narrow), json.loads(wide)
    assert s1 == 1 and rn["path"] is None and rn["limits"] == [[-0.3, 0.3]] * 3
    assert s2 == 0 and rw["certified"] and rw["limits"] == [[-3.2, 3.2], None, [-3.0, 3.0]]
    for q in rw["path"]:
        assert -3.2 - 1e-9 <= q[0] <= 3.2 + 1e-9 and -3.0 - 1e-9 <= q[2] <= 3.0 + 1e-9  # TOL_LIMITS


def test_oracle_within_limits(chain_file, tmp_path):
    """The oracle with --limits and with the same limits in the document: one answer, within the limits."""
    path, doc = chain_file
    narrow = [[-0.3, 0.3]] * 3
    with_limits = tmp_path / "limited.json"
    with_limits.write_text(json.dumps({**doc, "limits": narrow}))
    s1, a, _ = run_cli(["oracle", "--chain", str(with_limits), "--json"])
    s2, b, _ = run_cli(["oracle", "--chain", str(path), "--json", "--limits", *["-0.3", "0.3"] * 3])
    s3, c, _ = run_cli(["oracle", *DESIGN, "--json", "--limits", *["-0.3", "0.3"] * 3])
    assert s1 == s2 == s3 == 0
    ra, rb, rc = json.loads(a), json.loads(b), json.loads(c)
    assert ra == rb and ra["limits"] == narrow and "limits" not in ra["chain"]
    assert ra["verdict"] == rc["verdict"] == "noncuspidal" and rc["limits"] == narrow


def test_free_joints_are_no_limits(chain_file, tmp_path):
    """A document whose every joint is null is the robot without limits: today's answer, "limits": null."""
    path, doc = chain_file
    free = tmp_path / "free.json"
    free.write_text(json.dumps({**doc, "limits": [None, None, None]}))
    _, a, _ = run_cli(["oracle", "--chain", str(free), "--json", "--time-limit", "5"])
    _, b, _ = run_cli(["oracle", "--chain", str(path), "--json", "--time-limit", "5"])
    ra, rb = json.loads(a), json.loads(b)
    assert ra["limits"] is None and ra["verdict"] == rb["verdict"]
    assert ra["witness"] == rb["witness"]
