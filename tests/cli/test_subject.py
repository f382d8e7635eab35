"""The one "read the manipulator" step of every command (cuspidal.cli.subject): what it reads, what it refuses."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np
import pytest

from cuspidal.cli import build_parser
from cuspidal.cli.subject import CHAIN_ROWS, DESIGN_ROWS, Batch, Subject, read_manipulator
from kinematics import Design
from kinematics.chains import MDHChain, chain_forward
from kinematics.errors import InvalidInputError
from kinematics.manipulator import ChainManipulator, Manipulator, OrthogonalManipulator

from ._in_process import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CHAIN = EXAMPLES / "chain.json"
#: FK of the chain read from a document against the FK of the document's numbers (lengths of order 1; the unit
#: round trip is a power of two, exact, so any difference is a wrong unit or a wrong parameter).
TOL_FK = 1e-12
#: The commands that read one manipulator (posture-change and track need more options to run).
COMMANDS = ("classify", "oracle", "posture-change", "track")
#: What each command needs besides the manipulator to parse.
EXTRA = {"classify": [], "oracle": [], "posture-change": [], "track": ["--line", "2", "0", "0", "1", "0", "0"]}


def _read(argv: list[str]):
    return read_manipulator(build_parser().parse_args(argv))


def test_a_design_with_limits_is_an_orthogonal_manipulator_with_those_limits():
    s = _read(["oracle", "--d3", "2", "--d4", "1.5", "--r2", "1", "--limits", "-1", "1", "none", "none", "-2", "0.5"])
    assert isinstance(s, Subject) and isinstance(s.manipulator, OrthogonalManipulator)
    assert isinstance(s.manipulator, Manipulator) and s.system == Design(d3=2.0, d4=1.5, r2=1.0)
    assert s.limits == [[-1.0, 1.0], None, [-2.0, 0.5]]
    np.testing.assert_array_equal(s.manipulator.limits.lower, [-1.0, -np.inf, -2.0])
    np.testing.assert_array_equal(s.manipulator.limits.upper, [1.0, np.inf, 0.5])


def test_a_chain_document_is_read_in_its_own_unit(rng):
    s = _read(["posture-change", "--chain", str(CHAIN)])
    doc = json.loads(CHAIN.read_text())
    given = MDHChain(**{k: [float(j[k]) for j in doc["joints"]] for k in ("alpha", "d", "r", "theta_offset")},
                     point=[float(v) for v in doc["point"]])
    assert isinstance(s.manipulator, ChainManipulator) and s.limits is None and s.manipulator.limits is None
    assert s.document == doc and s.echo == {"chain": s.document}
    q = rng.uniform(-np.pi, np.pi, (50, 3))
    np.testing.assert_allclose(s.manipulator.forward(q), chain_forward(given, q), rtol=0, atol=TOL_FK)
    np.testing.assert_allclose(chain_forward(s.chain, q) * s.unit, chain_forward(given, q), rtol=0, atol=TOL_FK)


def test_a_documents_limits_are_the_subjects_and_not_given_twice(tmp_path):
    doc = {**json.loads(CHAIN.read_text()), "limits": [[-1.0, 1.0], None, [-2.0, 2.0]]}
    path = tmp_path / "limited.json"
    path.write_text(json.dumps(doc))
    s = _read(["classify", "--chain", str(path)])
    assert s.limits == doc["limits"] and "limits" not in s.document and "limits" not in s.echo["chain"]
    with pytest.raises(InvalidInputError):
        _read(["classify", "--chain", str(path), "--limits", "-1", "1", "none", "none", "-2", "2"])
    # track honours them too (issue 17): its manipulator carries the document's box
    t = _read(["track", "--chain", str(path), *EXTRA["track"]])
    assert t.limits == doc["limits"] and "limits" not in t.echo["chain"]
    np.testing.assert_array_equal(t.manipulator.limits.lower, [-1.0, -np.inf, -2.0])
    np.testing.assert_array_equal(t.manipulator.limits.upper, [1.0, np.inf, 2.0])


def test_the_csv_batches_are_row_kinds_that_go_to_worker_processes():
    d = _read(["oracle", "--csv", str(EXAMPLES / "designs.csv"), "--json"])
    c = _read(["classify", "--chains-csv", str(EXAMPLES / "chains.csv"), "--json"])
    assert isinstance(d, Batch) and d.kind is DESIGN_ROWS and isinstance(c, Batch) and c.kind is CHAIN_ROWS
    for kind in (DESIGN_ROWS, CHAIN_ROWS):
        back = pickle.loads(pickle.dumps(kind))  # oracle --workers N sends the kind with every row
        assert back == kind


@pytest.mark.parametrize("command", COMMANDS)
def test_urdf_options_without_urdf_are_refused_with_any_input(command):
    """--point-link / --joints go with --urdf only: refused beside a design (as before) and beside --chain (was
    silently ignored)."""
    for given in (["--d3", "2", "--d4", "1.5", "--r2", "1"], ["--chain", str(CHAIN)]):
        status, out, err = run_cli([command, *given, "--point-link", "tool0", *EXTRA[command]])
        assert status == 2 and not out and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", COMMANDS)
def test_two_manipulators_are_refused_on_every_command(command):
    status, out, err = run_cli([command, "--chain", str(CHAIN), "--d3", "2", *EXTRA[command]])
    assert status == 2 and not out and len(err.strip().splitlines()) == 1


def test_an_opw_document_has_a_text_summary(tmp_path):
    """The text head of an OPW document (no joints): was an internal error (KeyError) on oracle, posture-change and
    track."""
    doc = {"convention": "opw", "a1": 0.1, "a2": -0.135, "b": 0.0, "c1": 0.615, "c2": 0.705, "c3": 0.755,
           "c4": 0.085, "offsets": [0.0] * 6, "sign_corrections": [1] * 6}
    path = tmp_path / "opw.json"
    path.write_text(json.dumps(doc))
    status, out, err = run_cli(["oracle", "--chain", str(path), "--time-limit", "2"])
    assert status == 0 and not err and out.splitlines()[0].split()[1] == "opw"
    status, out, err = run_cli(["oracle", "--chain", str(path), "--time-limit", "2", "--json"])
    assert status == 0 and json.loads(out)["chain"] == doc
