"""``--urdf FILE`` on classify, oracle, posture-change and track: the same records as ``--chain`` of the POE
document the URDF gives (plus the ``"urdf"`` field), the catalogue's counts for the shipped IRB 2400, and one
error line (exit status 2) for a URDF without a wrist-partitioned arm or with a prismatic joint."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from kinematics.chains.documents import chain_document
from kinematics.chains.forward import chain_forward
from kinematics.chains.published import PUBLISHED_FORMS
from kinematics.chains.urdf import load_urdf
from tests.cli._in_process import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "urdf"
IRB2400, UR5 = str(EXAMPLES / "abb_irb2400.urdf"), str(EXAMPLES / "ur5_robot.urdf")


def _json(argv: list[str]) -> tuple[int, dict]:
    status, out, err = run_cli(argv)
    assert err == ""
    return status, json.loads(out)


def _document(tmp_path, chain, name: str = "chain.json") -> str:
    path = tmp_path / name
    path.write_text(json.dumps(chain_document(chain)))
    return str(path)


def _untimed(obj):
    """``obj`` without its wall-clock fields (``timings``, which differ between any two runs)."""
    if isinstance(obj, dict):
        return {k: _untimed(v) for k, v in obj.items() if k != "timings"}
    if isinstance(obj, list):
        return [_untimed(v) for v in obj]
    return obj


@pytest.mark.parametrize("path, extra", [(IRB2400, []), (UR5, ["--point-link", "wrist_1_link"]),
                                         (IRB2400, ["--joints", "joint_1", "joint_2", "joint_3"])])
def test_classify_urdf_equals_classify_chain_of_its_document(tmp_path, path, extra):
    robot = load_urdf(path, point_link=extra[1] if extra[:1] == ["--point-link"] else None)
    status, by_urdf = _json(["classify", "--urdf", path, *extra, "--json"])
    status_doc, by_doc = _json(["classify", "--chain", _document(tmp_path, robot.chain), "--json"])
    assert status == status_doc == 0
    assert by_urdf.pop("urdf") == {**robot.as_dict(), "source": path}
    assert by_urdf == by_doc


def test_classify_urdf_has_the_catalogue_counts(tmp_path):
    poe = PUBLISHED_FORMS["abb-irb2400"][1]["poe-urdf"][0]
    _, by_urdf = _json(["classify", "--urdf", IRB2400, "--json"])
    _, by_catalogue = _json(["classify", "--chain", _document(tmp_path, poe), "--json"])
    assert by_urdf["numeric"] == by_catalogue["numeric"]
    assert by_urdf["numeric"]["cuspidal"] is False


def test_oracle_urdf_equals_oracle_chain(tmp_path):
    doc = _document(tmp_path, load_urdf(IRB2400).chain)
    status, by_urdf = _json(["oracle", "--urdf", IRB2400, "--json", "--time-limit", "5"])
    status_doc, by_doc = _json(["oracle", "--chain", doc, "--json", "--time-limit", "5"])
    assert status == status_doc == 0
    assert by_urdf.pop("urdf")["joints"] == ["joint_1", "joint_2", "joint_3"]
    assert _untimed(by_urdf) == _untimed(by_doc)
    assert by_urdf["verdict"] == "noncuspidal"


def test_posture_change_and_track_urdf_equal_their_chain_forms(tmp_path):
    chain = load_urdf(IRB2400).chain
    doc = _document(tmp_path, chain)
    p0, p1 = chain_forward(chain, np.array([[0.3, 0.5, -0.4], [0.5, 0.3, -0.2]]))
    point = [repr(float(v)) for v in p0]
    runs = [["posture-change", *src, "--point", *point, "--json", "--time-limit", "2"] for src in
            (["--urdf", IRB2400], ["--chain", doc])]
    line = [repr(float(v)) for v in (*p0, *p1)]
    runs += [["track", *src, "--line", *line, "--json"] for src in (["--urdf", IRB2400], ["--chain", doc])]
    for by_urdf_argv, by_doc_argv in (runs[:2], runs[2:]):
        status, by_urdf = _json(by_urdf_argv)
        status_doc, by_doc = _json(by_doc_argv)
        assert status == status_doc
        assert by_urdf.pop("urdf")["source"] == IRB2400
        assert _untimed(by_urdf) == _untimed(by_doc)


def _one_error(argv: list[str]) -> None:
    status, out, err = run_cli(argv)
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_errors_are_one_line(tmp_path):
    prismatic = tmp_path / "p.urdf"
    prismatic.write_text('<robot name="p"><link name="a"/><link name="b"/><joint name="j" type="prismatic">'
                         '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
                         '<limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>')
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot")
    for command in ("classify", "oracle", "posture-change"):
        extra = ["--point", "1", "0", "0"] if command == "posture-change" else []
        _one_error([command, "--urdf", UR5, *extra])  # not wrist-partitioned
        _one_error([command, "--urdf", str(prismatic), *extra])
        _one_error([command, "--urdf", str(bad), *extra])
    _one_error(["classify", "--point-link", "x", "--d3", "2", "--d4", "1", "--r2", "1"])  # without --urdf
    _one_error(["classify", "--urdf", IRB2400, "--chain", str(bad)])
