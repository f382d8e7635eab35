"""``cuspidal oracle --chain FILE``: any 3R chain, with the JSON, text and error rules of the design form.

Witnesses are checked with kinematics.chains (FK of the two ends, det(J) along the path from the
chain's Jacobian), independently of the planning code that found and certified them.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics.chains import MDHChain, chain_forward, chain_jacobian, to_poe

#: |FK(start) - point| and |FK(goal) - point|, relative to the chain's length scale.
TOL_FK = 1e-9
SKEW = {"convention": "mdh", "point": [1.5, 0.0, 0.3], "joints": [
    {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
    {"alpha": math.radians(-80.0), "d": 1.0, "r": 1.0, "theta_offset": 0.0},
    {"alpha": math.radians(65.0), "d": 2.0, "r": 0.4, "theta_offset": 0.0}]}
PUMA = {"convention": "mdh", "point": [0.8, 0.0, 0.1], "joints": [
    {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
    {"alpha": -math.pi / 2, "d": 0.2, "r": 0.15, "theta_offset": 0.0},
    {"alpha": 0.0, "d": 1.0, "r": 0.0, "theta_offset": 0.0}]}
FIG2A = {"convention": "mdh", "point": [1.5, 0.0, 0.0], "joints": [
    {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
    {"alpha": -math.pi / 2, "d": 1.0, "r": 1.0, "theta_offset": 0.0},
    {"alpha": math.pi / 2, "d": 2.0, "r": 0.0, "theta_offset": 0.0}]}


def chain_of(doc: dict, scale: float = 1.0) -> MDHChain:
    """The MDH chain of a document (built here, not by the command's parser), lengths times ``scale``."""
    j = doc["joints"]
    return MDHChain(alpha=[x["alpha"] for x in j], d=[scale * x["d"] for x in j], r=[scale * x["r"] for x in j],
                    theta_offset=[x["theta_offset"] for x in j], point=[scale * v for v in doc["point"]])


def scaled(doc: dict, scale: float) -> dict:
    return {"convention": "mdh", "point": [scale * v for v in doc["point"]],
            "joints": [{**x, "d": scale * x["d"], "r": scale * x["r"]} for x in doc["joints"]]}


def run(capsys, tmp_path, doc, *extra):
    path = tmp_path / "chain.json"
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    code = main(["oracle", "--chain", str(path), *extra])
    out, err = capsys.readouterr()
    return code, out, err


def check_witness(w: dict, chain: MDHChain) -> None:
    L = chain.length_scale
    assert w["certified"] is True
    path = np.array(w["path"])
    for end, q in ((path[0], w["start"]), (path[-1], w["goal"])):  # the path is in continuous angles
        assert np.allclose(np.angle(np.exp(1j * (end - np.array(q)))), 0.0, atol=1e-12)
    for q in (w["start"], w["goal"]):
        assert np.linalg.norm(chain_forward(chain, np.array(q)) - w["point"]) <= TOL_FK * L
    det = np.linalg.det(chain_jacobian(chain, path))
    assert np.all(np.sign(det) == w["det_sign"])
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).max() <= 0.1
    assert np.max(np.abs(np.angle(np.exp(1j * (np.array(w["goal"]) - w["start"]))))) > 1e-3


def test_cuspidal_chain_json_has_the_document_and_a_certified_witness(capsys, tmp_path):
    code, out, err = run(capsys, tmp_path, SKEW, "--json")
    assert code == 0 and err == ""
    obj = json.loads(out)
    assert set(obj) == {"chain", "verdict", "witness", "evidence", "limits"} and obj["limits"] is None
    assert obj["chain"] == SKEW
    assert obj["verdict"] == "cuspidal" and obj["evidence"]["cusps"] == 4 and obj["evidence"]["generic"] is True
    check_witness(obj["witness"], chain_of(SKEW))


def test_puma_like_chain_is_noncuspidal_with_evidence(capsys, tmp_path):
    code, out, _ = run(capsys, tmp_path, PUMA, "--json")
    assert code == 0
    obj = json.loads(out)
    assert obj["verdict"] == "noncuspidal" and obj["witness"] is None
    ev = obj["evidence"]
    assert ev["cusps"] == 0 and ev["generic"] is False and ev["aspects_exact"] == 4
    s = ev["sample"]
    assert s["points_with_two_solutions_in_one_aspect"] == 0 and s["planner_successes"] == 0
    assert s["planner_attempts"] >= 1 and s["points_examined"] >= 1


def test_text_form(capsys, tmp_path):
    code, out, _ = run(capsys, tmp_path, SKEW)
    assert code == 0
    assert out.splitlines()[0].startswith("chain    mdh") and "verdict  cuspidal" in out and "certified True" in out
    code, out, _ = run(capsys, tmp_path, PUMA)
    assert code == 0 and "verdict  noncuspidal" in out and "planner attempts" in out


def test_orthogonal_family_through_chain_gives_the_design_verdict(capsys, tmp_path):
    code, out, _ = run(capsys, tmp_path, FIG2A, "--json")
    assert code == 0
    chain = json.loads(out)
    assert main(["oracle", "--d3", "2", "--d4", "1.5", "--r2", "1", "--json"]) == 0
    design = json.loads(capsys.readouterr()[0])
    assert (chain["verdict"], chain["evidence"]["cusps"]) == (design["verdict"], design["evidence"]["cusps"]) \
        == ("cuspidal", 4)
    check_witness(chain["witness"], chain_of(FIG2A))


def test_poe_document_of_the_same_chain(capsys, tmp_path):
    poe = to_poe(chain_of(SKEW))
    doc = {"convention": "poe", "H": poe.H.tolist(), "P": poe.P.tolist()}
    code, out, _ = run(capsys, tmp_path, doc, "--json")
    assert code == 0
    obj = json.loads(out)
    assert obj["chain"] == doc and obj["verdict"] == "cuspidal"
    check_witness(obj["witness"], chain_of(SKEW))  # FK of the POE chain is that of the MDH chain


@pytest.mark.parametrize("scale", [1e-3, 1e6])
def test_the_verdict_and_witness_do_not_depend_on_the_length_unit(capsys, tmp_path, scale):
    code, out, _ = run(capsys, tmp_path, scaled(SKEW, scale), "--json")
    assert code == 0
    obj = json.loads(out)
    assert obj["verdict"] == "cuspidal"
    check_witness(obj["witness"], chain_of(SKEW, scale))


BAD = {
    "not JSON": "{\"convention\": \"mdh\",",
    "unknown convention": {**SKEW, "convention": "urdf"},
    "missing point": {k: v for k, v in SKEW.items() if k != "point"},
    "unknown key": {**SKEW, "tool": [0, 0, 0]},
    "two joints": {**SKEW, "joints": SKEW["joints"][:2]},
    "boolean length": {**SKEW, "point": [True, 0.0, 0.3]},
    "NaN": json.dumps(SKEW).replace("1.5", "NaN"),
    "non-unit axis": {"convention": "poe", "H": [[0, 0, 2], [1, 0, 0], [0, 1, 0]], "P": [[0, 0, 0]] * 4},
    "axes 1 and 2 parallel": {**SKEW, "joints": [SKEW["joints"][0], {**SKEW["joints"][1], "alpha": 0.0},
                                                 SKEW["joints"][2]]},
}


@pytest.mark.parametrize("what", BAD)
def test_bad_documents_are_one_line_and_exit_2(capsys, tmp_path, what):
    code, out, err = run(capsys, tmp_path, BAD[what], "--json")
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and err.startswith("cuspidal: error: ")


def test_chain_does_not_go_with_design_flags_or_csv(capsys, tmp_path):
    for extra in (["--d3", "2"], ["--csv", "x.csv"]):
        code, out, err = run(capsys, tmp_path, SKEW, *extra)
        assert code == 2 and out == "" and len(err.splitlines()) == 1
    code = main(["oracle", "--chain", str(tmp_path / "missing.json")])
    assert code == 2 and len(capsys.readouterr()[1].splitlines()) == 1


# ---- oracle --chains-csv: the batch form, one JSON line per modified-DH row ----

CHAINS_HEADER = "alpha2,d2,r2,alpha3,d3,r3,d4,r4"


def csv_line(doc: dict) -> str:
    """The --chains-csv row of an MDH document with joint 1 on the base axis and the point (d4, 0, r4)."""
    j, p = doc["joints"], doc["point"]
    assert p[1] == 0.0 and all(x == 0.0 for x in (j[0]["alpha"], j[0]["d"], j[0]["r"]))
    return ",".join(repr(float(v)) for v in (j[1]["alpha"], j[1]["d"], j[1]["r"], j[2]["alpha"], j[2]["d"],
                                             j[2]["r"], p[0], p[2]))


def run_csv(capsys, tmp_path, lines, *extra):
    path = tmp_path / "chains.csv"
    path.write_text("\n".join([CHAINS_HEADER, *lines]) + "\n")
    code = main(["oracle", "--chains-csv", str(path), "--json", *extra])
    out, err = capsys.readouterr()
    return code, [json.loads(line) for line in out.splitlines()], err


def test_chains_csv_keeps_the_good_rows_in_order_around_bad_ones(capsys, tmp_path):
    lines = [csv_line(SKEW), "0,1,1,1,1,1,1,1", "x,1,1,1,1,1,1,1", csv_line(PUMA)]
    code, records, _ = run_csv(capsys, tmp_path, lines)
    assert code == 1  # some row failed
    assert len(records) == 4
    skew, parallel, unreadable, puma = records
    assert skew["verdict"] == "cuspidal"
    check_witness(skew["witness"], chain_of(SKEW))
    assert skew["chain"]["alpha3"] == SKEW["joints"][2]["alpha"]
    assert parallel["row"] == 2 and "error" in parallel  # axes 1 and 2 parallel: non-generic
    assert unreadable["row"] == 3 and "error" in unreadable
    assert puma["verdict"] == "noncuspidal" and puma["witness"] is None


def test_chains_csv_row_gives_the_verdict_of_the_chain_document(capsys, tmp_path):
    code, records, _ = run_csv(capsys, tmp_path, [csv_line(FIG2A)], "--seed", "3")
    assert code == 0
    code_doc, out, _ = run(capsys, tmp_path, FIG2A, "--json", "--seed", "3")
    single = json.loads(out)
    assert code_doc == 0
    assert records[0]["verdict"] == single["verdict"] == "cuspidal"
    assert records[0]["evidence"]["cusps"] == single["evidence"]["cusps"] == 4


def test_chains_csv_does_not_go_with_a_chain_or_design_flags(capsys, tmp_path):
    path = tmp_path / "chains.csv"
    path.write_text(CHAINS_HEADER + "\n" + csv_line(SKEW) + "\n")
    doc = tmp_path / "chain.json"
    doc.write_text(json.dumps(SKEW))
    for extra in (["--chain", str(doc)], ["--d3", "2"]):
        assert main(["oracle", "--chains-csv", str(path), "--json", *extra]) == 2
        out, err = capsys.readouterr()
        assert out == "" and len(err.strip().splitlines()) == 1


#: The degree-1 chain of catalogue["accuracy-maker-noncuspidal-3r"] as its source gives it (standard DH, m, rad).
ACCURACY_MAKER = {"convention": "dh", "point": [0.0, 0.0, 0.0], "joints": [
    {"a": 1.0, "alpha": math.pi / 2, "d": 0.0, "theta_offset": 0.0},
    {"a": 1.0, "alpha": math.pi / 2, "d": 0.0, "theta_offset": 0.0},
    {"a": 1.0, "alpha": 0.0, "d": 0.0, "theta_offset": 0.0}]}
#: ABB IRB 140 positioning chain (standard DH, the wrist centre 0.38 m along axis 4): axes 2 and 3 parallel.
IRB140 = {"convention": "dh", "point": [0.0, 0.0, 0.38], "joints": [
    {"a": 0.07, "alpha": -math.pi / 2, "d": 0.352, "theta_offset": 0.0},
    {"a": 0.36, "alpha": 0.0, "d": 0.0, "theta_offset": -math.pi / 2},
    {"a": 0.0, "alpha": -math.pi / 2, "d": 0.0, "theta_offset": 0.0}]}
#: KUKA KR6 R700 positioning chain from its OPW parameters (a1 = 0.025, a2 = -0.035, c1 = 0.4, c2 = 0.315,
#: c3 = 0.365 m) as a POE document: axes 2 and 3 parallel.
KR6 = {"convention": "poe", "H": [[0, 0, 1], [0, 1, 0], [0, 1, 0]],
       "P": [[0, 0, 0], [0.025, 0, 0.4], [0, 0, 0.315], [-0.035, 0, 0.365]]}
#: Axes 2 and 3 one line (alpha3 = 0, d3 = 0): det(J) = 0 at every configuration.
COINCIDENT = {"convention": "mdh", "point": [1.0, 0.0, 0.2], "joints": [
    {"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
    {"alpha": -math.pi / 2, "d": 1.0, "r": 0.5, "theta_offset": 0.0},
    {"alpha": 0.0, "d": 0.0, "r": 0.3, "theta_offset": 0.0}]}


# every one is in a special position of kinematics.chains.structure: axes 2 and 3 parallel, or (ACCURACY_MAKER) the
# orthogonal family with r2 = 0
@pytest.mark.parametrize("doc, degree, special", [(ACCURACY_MAKER, 1, True), (IRB140, 2, True), (KR6, 2, True),
                                                  (PUMA, 2, True)])
def test_non_generic_chains_get_a_noncuspidal_verdict_with_evidence(capsys, tmp_path, doc, degree, special):
    for seed in ("0", "4"):
        code, out, err = run(capsys, tmp_path, doc, "--json", "--seed", seed)
        assert code == 0 and err == ""
        obj = json.loads(out)
        ev = obj["evidence"]
        assert obj["verdict"] == "noncuspidal" and obj["witness"] is None and obj["chain"] == doc
        assert ev["ik_degree"] == degree and (ev["structure"] != []) == special and ev["cusps"] == 0
        s = ev["sample"]
        assert s["points_examined"] >= 1 and s["points_with_two_solutions_in_one_aspect"] == 0
        assert s["planner_successes"] == 0


def test_a_degenerate_chain_is_one_line_and_exit_2(capsys, tmp_path):
    code, out, err = run(capsys, tmp_path, COINCIDENT, "--json")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_chains_csv_degenerate_and_parallel_rows(capsys, tmp_path):
    point_on_axis_3 = "-1.5707963267948966,1.0,0.5,1.5707963267948966,1.0,0.3,0.0,0.7"  # d4 = 0: on axis 3
    lines = [csv_line(PUMA), csv_line(COINCIDENT), point_on_axis_3, csv_line(SKEW)]
    code, records, _ = run_csv(capsys, tmp_path, lines)
    assert code == 1 and len(records) == 4
    puma, coincident, on_axis, skew = records
    assert puma["verdict"] == "noncuspidal" and puma["evidence"]["structure"] != []
    assert coincident["row"] == 2 and "error" in coincident and on_axis["row"] == 3 and "error" in on_axis
    assert skew["verdict"] == "cuspidal"
    check_witness(skew["witness"], chain_of(SKEW))
