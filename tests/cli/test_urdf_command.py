"""``--urdf FILE`` on classify, oracle, posture-change and track: the same records as ``--chain`` of the POE
document the URDF gives with the URDF's joint limits as its ``"limits"`` (plus the ``"urdf"`` field); an explicit
``--limits`` replaces them, a continuous joint is free; the catalogue's counts for the shipped IRB 2400, and one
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


def _document(tmp_path, chain, name: str = "chain.json", limits=None) -> str:
    path = tmp_path / name
    path.write_text(json.dumps(chain_document(chain, limits=limits)))
    return str(path)


def _pairs(robot) -> list:
    """The URDF's limits as the records write them: [[lo, hi] or None] x 3 (rad)."""
    return [None if lim is None else [lim[0], lim[1]] for lim in robot.limits]


def _as_flags(pairs: list) -> list[str]:
    """``--limits`` of ``pairs`` (repr: the same floats)."""
    return ["--limits", *[v for p in pairs for v in (["none", "none"] if p is None else [repr(p[0]), repr(p[1])])]]


#: A --limits that replaces the URDF's, and one that frees every joint (no limits at all).
OVERRIDE = [[-1.0, 1.0], None, [-0.5, 0.75]]
FREE = ["--limits"] + ["none"] * 6


def _untimed(obj):
    """``obj`` without its wall-clock fields (``timings``, which differ between any two runs)."""
    if isinstance(obj, dict):
        return {k: _untimed(v) for k, v in obj.items() if k != "timings"}
    if isinstance(obj, list):
        return [_untimed(v) for v in obj]
    return obj


@pytest.mark.parametrize("path, extra", [(IRB2400, []), (UR5, ["--point-link", "wrist_1_link"]),
                                         (IRB2400, ["--joints", "joint_1", "joint_2", "joint_3"])])
def test_classify_urdf_equals_classify_chain_of_its_document_with_its_limits(tmp_path, path, extra):
    robot = load_urdf(path, point_link=extra[1] if extra[:1] == ["--point-link"] else None)
    pairs = _pairs(robot)
    status, by_urdf = _json(["classify", "--urdf", path, *extra, "--json"])
    if path == IRB2400:  # the limits in the chain document
        status_doc, by_doc = _json(["classify", "--chain", _document(tmp_path, robot.chain, limits=pairs), "--json"])
    else:  # the UR5's +-6.28318530718 exceed a document's |angle| <= 2 pi: the same limits on the command line
        status_doc, by_doc = _json(["classify", "--chain", _document(tmp_path, robot.chain), *_as_flags(pairs),
                                    "--json"])
    assert status == status_doc == 0
    assert by_urdf.pop("urdf") == {**robot.as_dict(), "source": path}
    assert by_urdf == by_doc and by_urdf["limits"] == pairs


@pytest.mark.parametrize("flags, want", [(_as_flags(OVERRIDE), OVERRIDE), (FREE, None)])
def test_an_explicit_limits_replaces_the_urdfs(tmp_path, flags, want):
    robot = load_urdf(IRB2400)
    _, by_urdf = _json(["classify", "--urdf", IRB2400, *flags, "--json"])
    _, by_doc = _json(["classify", "--chain", _document(tmp_path, robot.chain), *flags, "--json"])
    assert by_urdf.pop("urdf")["limits"] == _pairs(robot)  # what the file says, still reported
    assert by_urdf == by_doc and by_urdf["limits"] == want


def test_a_continuous_joint_is_free(tmp_path):
    text = Path(IRB2400).read_text()
    one = tmp_path / "one.urdf"
    one.write_text(text.replace('<joint name="joint_2" type="revolute">', '<joint name="joint_2" type="continuous">'))
    every = tmp_path / "every.urdf"
    every.write_text(text.replace('type="revolute"', 'type="continuous"'))
    robot = load_urdf(IRB2400)
    want = [_pairs(robot)[0], None, _pairs(robot)[2]]
    _, by_one = _json(["classify", "--urdf", str(one), "--json"])
    _, by_doc = _json(["classify", "--chain", _document(tmp_path, robot.chain, limits=want), "--json"])
    assert by_one.pop("urdf")["limits"] == want and by_one == by_doc
    _, by_every = _json(["classify", "--urdf", str(every), "--json"])
    _, by_plain = _json(["classify", "--chain", _document(tmp_path, robot.chain, "plain.json"), "--json"])
    assert by_every.pop("urdf")["limits"] == [None] * 3 and by_every == by_plain and by_every["limits"] is None


def test_limits_wider_than_two_pi_are_a_real_interval():
    # the UR5's joints 1, 2 turn +-6.28318530718 rad (two turns, the values beyond 2 pi by 4e-13): taken as
    # written (radians by the URDF specification), not wrapped and not free; every configuration of such a joint
    # is within it, so no IK solution is cut
    from kinematics.manipulator import ChainManipulator, ik_within_limits, limits_from_pairs

    robot = load_urdf(UR5, point_link="wrist_1_link")
    pairs = _pairs(robot)
    assert pairs[0] == [-6.28318530718, 6.28318530718] and pairs[0][1] > 2 * np.pi
    _, record = _json(["classify", "--urdf", UR5, "--point-link", "wrist_1_link", "--json"])
    assert record["limits"] == pairs
    q = np.random.default_rng(17).uniform(-np.pi, np.pi, (64, 3))
    points = chain_forward(robot.chain, q)
    manipulator = ChainManipulator(chain=robot.chain)
    ik = ik_within_limits(manipulator, points, limits_from_pairs(pairs))
    assert int(ik.cut.sum()) == 0 and np.all(ik.solutions.count >= 1)
    assert np.array_equal(ik.solutions.count, manipulator.inverse(points).count)


def test_classify_urdf_has_the_catalogue_counts(tmp_path):
    poe = PUBLISHED_FORMS["abb-irb2400"][1]["poe-urdf"][0]
    _, by_urdf = _json(["classify", "--urdf", IRB2400, "--json"])
    _, by_catalogue = _json(["classify", "--chain", _document(tmp_path, poe), "--json"])
    assert by_urdf["numeric"] == by_catalogue["numeric"]
    assert by_urdf["numeric"]["cuspidal"] is False


@pytest.mark.parametrize("flags", [[], FREE, _as_flags(OVERRIDE)])
def test_oracle_urdf_equals_oracle_chain_and_is_within_the_urdfs_limits(tmp_path, flags):
    robot = load_urdf(IRB2400)
    limits = _pairs(robot) if not flags else None
    doc = _document(tmp_path, robot.chain, limits=limits)
    status, by_urdf = _json(["oracle", "--urdf", IRB2400, *flags, "--json", "--time-limit", "5"])
    status_doc, by_doc = _json(["oracle", "--chain", doc, *flags, "--json", "--time-limit", "5"])
    assert status == status_doc == 0
    assert by_urdf.pop("urdf")["joints"] == ["joint_1", "joint_2", "joint_3"]
    assert _untimed(by_urdf) == _untimed(by_doc)
    # the IRB 2400 within its URDF's limits: noncuspidal (axes 2 and 3 parallel: no posture change within any box)
    assert by_urdf["verdict"] == "noncuspidal"
    want = _pairs(robot) if not flags else (None if flags == FREE else OVERRIDE)
    assert by_urdf["limits"] == want
    assert (by_urdf["evidence"].get("limits") or {}).get("box") == want


def test_posture_change_and_track_urdf_equal_their_chain_forms(tmp_path):
    robot = load_urdf(IRB2400)
    chain = robot.chain
    doc = _document(tmp_path, chain, limits=_pairs(robot))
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


#: The cuspidal 3R of catalogue entry elias-wen-cuspidal-3r (H = [ez, ey, ez], P = [0, ex, 2ex + ey, 1.5ex]) as a
#: URDF, every joint turning 7 rad either way (more than a full turn: a real interval, not free, not wrapped).
CUSPIDAL_URDF = """<robot name="elias_wen_cuspidal">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-7" upper="7" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-7" upper="7" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="2 1 0"/><axis xyz="0 0 1"/>
    <limit lower="-7" upper="7" effort="1" velocity="1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="1.5 0 0"/></joint>
</robot>"""


def test_a_cuspidal_urdf_with_limits_beyond_two_pi_has_its_witness_inside_them(tmp_path):
    from kinematics.manipulator import TOL_LIMITS

    path = tmp_path / "cuspidal.urdf"
    path.write_text(CUSPIDAL_URDF)
    box = [[-7.0, 7.0]] * 3
    argv = ["--json", "--time-limit", "10", "--seed", "0"]
    status, by_urdf = _json(["oracle", "--urdf", str(path), "--point-link", "tip", *argv])
    doc = _document(tmp_path, load_urdf(str(path), point_link="tip").chain)
    status_doc, by_doc = _json(["oracle", "--chain", doc, *_as_flags(box), *argv])
    assert status == status_doc == 0 and by_urdf.pop("urdf")["limits"] == box
    assert _untimed(by_urdf) == _untimed(by_doc)
    assert by_urdf["verdict"] == "cuspidal" and by_urdf["limits"] == box and by_urdf["witness"]["certified"]
    waypoints = np.array(by_urdf["witness"]["path"])
    assert np.all((waypoints >= -7.0 - TOL_LIMITS) & (waypoints <= 7.0 + TOL_LIMITS))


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
    stuck = tmp_path / "stuck.urdf"  # joint_2 with lower = upper: it cannot turn
    stuck.write_text(Path(IRB2400).read_text().replace('lower="-1.7453" upper="1.9199"', 'lower="1" upper="1"'))
    for command in ("classify", "oracle", "posture-change"):
        extra = ["--point", "1", "0", "0"] if command == "posture-change" else []
        _one_error([command, "--urdf", UR5, *extra])  # not wrist-partitioned
        _one_error([command, "--urdf", str(prismatic), *extra])
        _one_error([command, "--urdf", str(bad), *extra])
        _one_error([command, "--urdf", str(stuck), *extra])
    _one_error(["classify", "--point-link", "x", "--d3", "2", "--d4", "1", "--r2", "1"])  # without --urdf
    _one_error(["classify", "--urdf", IRB2400, "--chain", str(bad)])
