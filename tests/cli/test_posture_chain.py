"""``cuspidal posture-change --chain FILE [--point x y z]``: JSON, text, exit codes and bad input for any chain.

The path is checked with kinematics.chains (FK of its ends, det(J) from the chain's Jacobian at every
waypoint), independently of the planning code.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics.chains import chain_forward, chain_inverse, chain_jacobian
from kinematics.errors import UnreachablePointError
from planning import posture_change

from .test_oracle_chain import PUMA, SKEW, TOL_FK, chain_of, scaled

#: Points with four IK solutions (checked below): of the skew chain, and of the Puma-like chain.
SKEW_POINT, PUMA_POINT = [2.6, 0.0, -0.25], [0.65, 0.0, -0.96]


def run(capsys, tmp_path, doc, *extra):
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(doc))
    code = main(["posture-change", "--chain", str(path), *extra])
    out, err = capsys.readouterr()
    return code, out, err


def test_points_have_four_ik_solutions():
    assert chain_inverse(chain_of(SKEW), SKEW_POINT).count == 4
    assert chain_inverse(chain_of(PUMA), PUMA_POINT).count == 4


@pytest.mark.parametrize("scale", [1.0, 1e-4])
def test_certified_posture_change_at_a_given_point(capsys, tmp_path, scale):
    point = [scale * v for v in SKEW_POINT]
    # fixed-point text: argparse takes "-2.5e-05" for an option (its negative-number pattern has no exponent)
    code, out, err = run(capsys, tmp_path, scaled(SKEW, scale), "--point", *(f"{v:.12f}" for v in point), "--json")
    assert code == 0 and err == ""
    obj = json.loads(out)
    assert obj["chain"] == scaled(SKEW, scale)
    assert obj["success"] is True and obj["certified"] is True and obj["point"] == pytest.approx(point)
    chain = chain_of(SKEW, scale)
    path = np.array(obj["path"])
    for q in (path[0], path[-1]):
        assert np.linalg.norm(chain_forward(chain, q) - point) <= TOL_FK * chain.length_scale
    det = np.linalg.det(chain_jacobian(chain, path))
    assert np.all(np.sign(det) == obj["det_sign"])
    assert np.max(np.abs(np.angle(np.exp(1j * (path[-1] - path[0]))))) > 1e-3


def test_without_a_point_the_oracle_witness_is_used(capsys, tmp_path):
    code, out, _ = run(capsys, tmp_path, SKEW)
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("chain    mdh") and lines[1].startswith("posture change  found")


def test_no_posture_change_for_the_puma_like_chain_exits_1(capsys, tmp_path):
    code, out, err = run(capsys, tmp_path, PUMA, "--point", *map(str, PUMA_POINT), "--json")
    assert code == 1 and err == ""  # the reason is in the output, once
    obj = json.loads(out)
    assert obj["success"] is False and obj["path"] is None and obj["certified"] is False
    code, out, err = run(capsys, tmp_path, PUMA)
    assert code == 1 and "NOT found" in out


@pytest.mark.parametrize("extra", [["--point", "9", "0", "0"], ["--d4", "1"], ["--point", "1", "nan", "0"]])
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, extra):
    code, out, err = run(capsys, tmp_path, SKEW, *extra)
    assert code == 2 and out == "" and len(err.splitlines()) == 1


def test_malformed_document_exits_2(capsys, tmp_path):
    code, out, err = run(capsys, tmp_path, {**SKEW, "joints": "three"})
    assert code == 2 and out == "" and len(err.splitlines()) == 1


# a negative number in fixed-point text: argparse takes "-1e308" for an option (see above)
@pytest.mark.parametrize("point", [["1e200", "0", "0"], ["1e308", "-" + "9" * 308, "1e308"], ["0", "0", "-" + "9" * 300],
                                   ["40", "0", "0"]])
def test_a_point_beyond_the_reach_is_not_reachable_like_the_design_form(capsys, tmp_path, point):
    """The design form's answer (status and one line, and UnreachablePointError from the library), without any
    numpy warning (an overflow warning and 'Array must not contain infs or NaNs' before)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, out, err = run(capsys, tmp_path, SKEW, "--point", *point)
        design_code = main(["posture-change", "--d3", "2", "--d4", "1.5", "--r2", "1", "--point", *point])
        design_out, design_err = capsys.readouterr()
        with pytest.raises(UnreachablePointError):
            posture_change(chain_of(SKEW), [float(v) for v in point])
    assert code == design_code == 2 and out == design_out == ""
    assert len(err.splitlines()) == len(design_err.splitlines()) == 1
    assert "argument --point" not in err  # not an argument error: the point was read, and found beyond the reach


def test_a_degenerate_chain_is_refused_in_one_line(capsys, tmp_path):
    doc = {"convention": "mdh", "point": [1.0, 0.0, 0.2], "joints": [
        {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
        {"alpha": -1.5707963267948966, "d": 1.0, "r": 0.5, "theta_offset": 0.0},
        {"alpha": 0.0, "d": 0.0, "r": 0.3, "theta_offset": 0.0}]}  # axes 2 and 3 one line
    for extra in ([], ["--point", "1", "0.5", "0.2"]):
        code, out, err = run(capsys, tmp_path, doc, *extra)
        assert code == 2 and out == "" and len(err.splitlines()) == 1 and "Traceback" not in err
