"""One wording for each error, shared by all commands.

The same bad CSV row, chain document or design flags are given to ``classify``, ``oracle`` and (where it
takes that input) ``posture-change``; each error text must be the same from every command. The commands
are compared with each other, never with a literal message. (Where the commands' supported ranges differ,
planning's being narrower than the classification's, a row is refused for a different reason: such rows
are not here.)
"""

from __future__ import annotations

import json
import math

import pytest

from tests.cli._in_process import run_cli

DESIGN_HEADER = "d2,d3,d4,r2"
CHAIN_HEADER = "alpha2,d2,r2,alpha3,d3,r3,d4,r4"
HALF_PI = repr(math.pi / 2)

#: Bad rows of a design CSV, each refused by classify and oracle alike (one good row keeps them company).
BAD_DESIGN_ROWS = ["1,-1,1.5,1", "1,2,0,1", "1,x,1.5,1", "1,2,1.5", "1,2,1.5,1,7", '1,"2,1.5,1', "1,nan,1.5,1",
                   "1,2,1e999,1", "0,2,1.5,1", "1," + "9" * 2000 + ",1.5,1"]
#: Bad rows of a chains CSV: axes 1 and 2 parallel, the point on axis 3 (axes 1 and 2 meeting are answered now,
#: kinematics.chains.meeting), an angle in degrees, not a number, a length beyond the float range, too few fields.
BAD_CHAIN_ROWS = [f"0,1,1,{HALF_PI},2,0,1.5,0", f"-{HALF_PI},1,1,{HALF_PI},2,0,0,1", f"-90,1,1,{HALF_PI},2,0,1.5,0",
                  f"-{HALF_PI},1,x,{HALF_PI},2,0,1.5,0", f"-{HALF_PI},1,1,{HALF_PI},2,0,1e308,1e308",
                  f"-{HALF_PI},1,1"]
GOOD_CHAIN_ROW = f"-{HALF_PI},1,1,{HALF_PI},2,0,1.5,0"

_MDH = {"convention": "mdh", "point": [1.5, 0, 0.3],
        "joints": [{"alpha": 0, "d": 0, "r": 0, "theta_offset": 0},
                   {"alpha": -1.3962634015954636, "d": 1, "r": 1, "theta_offset": 0},
                   {"alpha": 1.1344640137963142, "d": 2, "r": 0.4, "theta_offset": 0}]}


def _document(**change) -> str:
    doc = json.loads(json.dumps(_MDH))
    for key, value in change.items():
        if key == "joint1":
            doc["joints"][1].update(value)
        elif key == "drop":
            del doc["joints"][2][value]
        else:
            doc[key] = value
    return json.dumps(doc)


#: Bad chain documents: not JSON, a key twice, a missing key, an unknown convention, axes 1 and 2 parallel,
#: an angle in degrees, a length beyond the float range, a POE axis that is not a unit vector.
BAD_DOCUMENTS = ["{not json", '{"convention": "mdh", "convention": "dh"}', _document(drop="theta_offset"),
                 _document(convention="xyz"), _document(joint1={"alpha": 0}), _document(joint1={"alpha": -80}),
                 _document(point=[1e308, 1e308, 0]),
                 json.dumps({"convention": "poe", "H": [[0, 0, 1], [0, 2, 0], [0, 0, 1]],
                             "P": [[0, 0, 0], [1, 0, 0], [2, 1, 0], [1.5, 0, 0]]})]


def run(argv: list[str]) -> tuple[int, list[str], list[str]]:
    status, out, err = run_cli(argv)
    return status, out.splitlines(), err.splitlines()


def _row_errors(command: list[str], option: str, path) -> list[tuple[int, str]]:
    status, out, err = run([*command, option, str(path), "--json"])
    assert status == 1 and not err
    return [(r["row"], r["error"]) for r in map(json.loads, out) if "error" in r]


@pytest.mark.parametrize("option, header, bad, good", [
    ("--csv", DESIGN_HEADER, BAD_DESIGN_ROWS, "1,2,1.5,1"),
    ("--chains-csv", CHAIN_HEADER, BAD_CHAIN_ROWS, GOOD_CHAIN_ROW)])
def test_a_bad_row_gets_the_same_words_from_classify_and_oracle(tmp_path, option, header, bad, good):
    path = tmp_path / "rows.csv"
    path.write_text("\n".join([header, good, *bad]) + "\n")
    classify = _row_errors(["classify"], option, path)
    oracle = _row_errors(["oracle", "--time-limit", "2"], option, path)
    assert [n for n, _ in classify] == list(range(2, len(bad) + 2))  # every bad row answered, the good one kept
    assert classify == oracle


@pytest.mark.parametrize("text", BAD_DOCUMENTS)
def test_a_bad_document_gets_the_same_words_from_every_command(tmp_path, text):
    path = tmp_path / "chain.json"
    path.write_text(text)
    answers = {}
    for command in (["classify"], ["oracle", "--time-limit", "2"], ["posture-change", "--time-limit", "2"]):
        status, out, err = run([*command, "--chain", str(path)])
        assert status == 2 and not out and len(err) == 1
        answers[command[0]] = err[0]
    assert answers["classify"] == answers["oracle"] == answers["posture-change"]


@pytest.mark.parametrize("flags", [["--d3", "-1", "--d4", "1.5", "--r2", "1"], ["--d3", "2", "--d4", "1.5"],
                                   ["--d3", "2", "--d4", "0", "--r2", "1"], ["--d2", "0", "--d3", "2", "--d4", "1.5",
                                                                             "--r2", "1"]])
def test_a_bad_design_gets_the_same_words_from_every_command(flags):
    answers = {}
    for command in ("classify", "oracle", "posture-change"):
        status, out, err = run([command, *flags])
        assert status == 2 and not out and len(err) == 1
        answers[command] = err[0]
    assert answers["classify"] == answers["oracle"] == answers["posture-change"]


def test_a_batch_without_json_gets_the_same_words_from_classify_and_oracle(tmp_path):
    path = tmp_path / "rows.csv"
    path.write_text(DESIGN_HEADER + "\n1,2,1.5,1\n")
    answers = [run([command, "--csv", str(path)]) for command in ("classify", "oracle")]
    assert all(status == 2 and not out and len(err) == 1 for status, out, err in answers)
    assert answers[0][2] == answers[1][2]
