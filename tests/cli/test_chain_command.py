"""``cuspidal classify --chain FILE`` and ``--chains-csv FILE``: any 3R chain on the command line.

The orthogonal family goes through ``--chain`` in the three conventions (converted by
kinematics.chains.conversions) and is checked against ``classify --d3 .. --json`` (the
seed's own analysis, kinematics.cusps); the ``--chains-csv`` batch (the vectorised
counts) is checked against ``--chain`` (analyse_chain) for the same chains.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cuspidal.cli import main
from tests.cli._in_process import run_cli
from kinematics.chains.documents import parse_chain_document
from kinematics.chains import chain_from_design, chain_structure, to_dh, to_poe
from tests._designs import random_design

#: Cusp points of two independent computations agree to this (absolute, in units of d2 = 1).
TOL_POINT = 1e-6
#: Analytic surfaces of the batch (classify_records) and single (classify) paths agree to this.
TOL_SURFACE = 1e-9
HALF_PI = math.pi / 2


def _run(argv: list[str], stdin: bytes = b"") -> tuple[int, list[dict], str]:
    status, out, err = run_cli(argv, stdin)
    return status, [json.loads(line) for line in out.splitlines() if line.startswith("{")], err


def _write(tmp_path, name: str, doc: object) -> str:
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(path)


def _documents(design) -> dict[str, dict]:
    """The design's chain as the three JSON documents."""
    m = chain_from_design(design)
    dh, poe = to_dh(m), to_poe(m)
    assert np.array_equal(dh.base, np.eye(4))  # axis 1 is the base z axis: no base needed
    return {
        "mdh": {"convention": "mdh", "point": m.point.tolist(),
                "joints": [{"alpha": m.alpha[j], "d": m.d[j], "r": m.r[j], "theta_offset": m.theta_offset[j]}
                           for j in range(3)]},
        "dh": {"convention": "dh", "point": dh.point.tolist(),
               "joints": [{"a": dh.a[j], "alpha": dh.alpha[j], "d": dh.d[j], "theta_offset": dh.theta_offset[j]}
                          for j in range(3)]},
        "poe": {"convention": "poe", "H": poe.H.tolist(), "P": poe.P.tolist()},
    }


def _same_points(a: list, b: list) -> None:
    """The same cusp points as sets in the half cross-section: each point of ``a`` has one in ``b`` within TOL_POINT."""
    assert len(a) == len(b)
    left = [np.array(q) for q in b]
    for p in a:
        dist = [np.abs(np.array(p) - q).max() for q in left]
        assert min(dist) <= TOL_POINT, (p, b)
        left.pop(int(np.argmin(dist)))


def _same_analytic(a: dict, b: dict) -> None:
    assert {k: v for k, v in a.items() if k != "surfaces"} == {k: v for k, v in b.items() if k != "surfaces"}
    assert a["surfaces"].keys() == b["surfaces"].keys()
    for k, v in a["surfaces"].items():
        assert (v is None) == (b["surfaces"][k] is None)
        if v is not None:
            assert v == pytest.approx(b["surfaces"][k], rel=TOL_SURFACE)


@pytest.mark.parametrize("domain", [1, 2, 3, 4, 5])
def test_orthogonal_family_in_every_convention_matches_classify(tmp_path, domain):
    rng = np.random.default_rng(110 + domain)
    d = random_design(rng, domain)
    d = type(d)(d2=1.0, d3=d.d3, d4=d.d4, r2=d.r2 * (-1) ** domain)
    status, (seed,), _ = _run(["classify", "--d3", repr(d.d3), "--d4", repr(d.d4), "--r2", repr(d.r2), "--json"])
    assert status == 0
    for convention, doc in _documents(d).items():
        status, (record,), _ = _run(["classify", "--chain", _write(tmp_path, convention, doc), "--json"])
        assert status == 0, convention
        n = record["numeric"]
        assert n["cusps"] == seed["numeric"]["cusps"]["inner"] + seed["numeric"]["cusps"]["outer"], convention
        assert n["max_iks"] == seed["numeric"]["max_iks"], convention
        assert n["cuspidal"] == seed["numeric"]["cuspidal"], convention
        _same_points(n["cusp_points"], seed["numeric"]["cusp_points"])
        _same_analytic(record["orthogonal"], seed["analytic"])
        assert record["chain"]["convention"] == convention


def _random_columns(rng: np.random.Generator, count: int) -> list[list[float]]:
    rows = []
    for _ in range(count):
        a2, a3 = rng.uniform(0.3, 2.8, 2) * rng.choice([-1, 1], 2)
        d2, d3, d4 = rng.uniform(0.3, 2.5, 3)
        r2, r3, r4 = rng.uniform(-1.5, 1.5, 3)
        rows.append([float(x) for x in (a2, d2, r2, a3, d3, r3, d4, r4)])
    return rows


def _mdh_document(v: list[float]) -> dict:
    a2, d2, r2, a3, d3, r3, d4, r4 = v
    joints = [(0.0, 0.0, 0.0), (a2, d2, r2), (a3, d3, r3)]
    return {"convention": "mdh", "point": [d4, 0.0, r4],
            "joints": [{"alpha": a, "d": dd, "r": r, "theta_offset": 0.0} for a, dd, r in joints]}


def test_batch_rows_equal_the_single_chain_path(tmp_path):
    rng = np.random.default_rng(11)
    rows = _random_columns(rng, 6) + [[-HALF_PI, 1.0, 0.7, HALF_PI, 2.0, 0.0, 1.5, 0.0]]
    text = "alpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + "".join(",".join(repr(x) for x in v) + "\n" for v in rows)
    status, batch, _ = _run(["classify", "--chains-csv", _write(tmp_path, "c.csv", text), "--json"])
    assert status == 0 and len(batch) == len(rows)
    for i, (v, b) in enumerate(zip(rows, batch)):
        status, (single,), _ = _run(["classify", "--chain", _write(tmp_path, f"{i}.json", _mdh_document(v)), "--json"])
        assert status == 0
        assert b["chain"] == dict(zip(("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4"), v))
        bn, sn = b["numeric"], single["numeric"]
        assert {k: bn[k] for k in bn if k != "cusp_points"} == {k: sn[k] for k in sn if k != "cusp_points"}, i
        _same_points(bn["cusp_points"], sn["cusp_points"])
        assert (b["orthogonal"] is None) == (single["orthogonal"] is None), i
    assert batch[-1]["orthogonal"] is not None and batch[0]["orthogonal"] is None
    _same_analytic(batch[-1]["orthogonal"], single["orthogonal"])


def test_counts_do_not_depend_on_the_length_unit(tmp_path):
    v = [-1.2, 1.0, 1.0, 1.3, 1.0, 1.0, 1.0, 1.0]
    _, (ref,), _ = _run(["classify", "--chain", _write(tmp_path, "a.json", _mdh_document(v)), "--json"])
    assert ref["numeric"]["cusps"] > 0
    for scale in (1e-200, 1e150):
        w = [x * scale if i not in (0, 3) else x for i, x in enumerate(v)]
        status, (rec,), _ = _run(["classify", "--chain", _write(tmp_path, "b.json", _mdh_document(w)), "--json"])
        assert status == 0
        n = rec["numeric"]
        assert {k: n[k] for k in n if k != "cusp_points"} == {k: ref["numeric"][k] for k in n if k != "cusp_points"}
        _same_points([[p / scale for p in q] for q in n["cusp_points"]], ref["numeric"]["cusp_points"])


GOOD_POE = {"convention": "poe", "H": [[0, 0, 1], [1, 0, 0], [0, 1, 0]], "P": [[0, 0, 0], [0, 1, 0.5], [1, 0, 0], [1, 0.3, 0]]}
JOINT = {"a": 1, "alpha": 1, "d": 0, "theta_offset": 0}

MALFORMED = {
    "not JSON": "[1",
    "not UTF-8": "\udcff",
    "a list": "[]",
    "unknown convention": {"convention": "xyz"},
    "extra key": {**GOOD_POE, "base": 1},
    "missing key": {"convention": "poe", "H": GOOD_POE["H"]},
    "non-unit axis": {**GOOD_POE, "H": [[0, 0, 2], [1, 0, 0], [0, 1, 0]]},
    "short P": {**GOOD_POE, "P": GOOD_POE["P"][:3]},
    "short axis": {**GOOD_POE, "H": [[0, 1], [1, 0, 0], [0, 1, 0]]},
    "NaN": '{"convention": "dh", "joints": [{"a": NaN, "alpha": 1, "d": 0, "theta_offset": 0}, '
           '{"a": 1, "alpha": 1, "d": 0, "theta_offset": 0}, {"a": 1, "alpha": 1, "d": 0, "theta_offset": 0}], '
           '"point": [1, 0, 0]}',
    "Infinity": {**GOOD_POE, "P": [[0, 0, 0], [1, 0, 0], [1, 0, 0], [1e999, 0, 0]]},
    "two joints": {"convention": "dh", "joints": [JOINT, JOINT], "point": [1, 0, 0]},
    "joint key missing": {"convention": "dh", "joints": [JOINT, JOINT, {"a": 1, "alpha": 1, "d": 0}], "point": [1, 0, 0]},
    "mdh keys in dh": {"convention": "dh", "joints": [{"alpha": 1, "d": 0, "r": 0, "theta_offset": 0}] * 3,
                       "point": [1, 0, 0]},
    "boolean": {"convention": "dh", "joints": [JOINT] * 3, "point": [1, 0, True]},
    "string number": {"convention": "dh", "joints": [JOINT] * 3, "point": [1, 0, "0"]},
    "axes 1 and 2 parallel": {**GOOD_POE, "H": [[0, 0, 1], [0, 0, 1], [0, 1, 0]]},
    "point on axis 3": {**GOOD_POE, "P": [[0, 0, 0], [0, 1, 0.5], [1, 0, 0], [0, 0.3, 0]]},
}
#: Axes 1 and 2 meeting: answered by the theorem of kinematics.chains.meeting (it was refused before).
MEETING_POE = {**GOOD_POE, "P": [[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 0, 0]]}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_a_malformed_or_non_generic_document_is_one_line_and_exit_2(tmp_path, name):
    doc = MALFORMED[name]
    path = tmp_path / "bad.json"
    if doc == "\udcff":
        path.write_bytes(b"\xff\xfe{}")
    else:
        path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    status, out, err = _run(["classify", "--chain", str(path), "--json"])
    assert status == 2 and out == []
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "np." not in err  # numbers as plain numbers, not numpy reprs such as np.float64(0.0)


def test_the_good_poe_document_is_accepted(tmp_path):
    status, (record,), _ = _run(["classify", "--chain", _write(tmp_path, "p.json", GOOD_POE), "--json"])
    assert status == 0 and record["chain"]["H"] == GOOD_POE["H"]


def test_a_meeting_document_is_answered(tmp_path):
    status, (record,), _ = _run(["classify", "--chain", _write(tmp_path, "m.json", MEETING_POE), "--json"])
    assert status == 0 and record["numeric"]["cuspidal"] is False and record["numeric"]["cusps"] == 0
    assert not record["numeric"]["generic"] and record["numeric"]["non_generic"]


def test_text_output_of_a_chain(tmp_path, capsys):
    assert main(["classify", "--chain", _write(tmp_path, "p.json", GOOD_POE)]) == 0
    out = capsys.readouterr().out
    assert 3 <= len(out.splitlines()) <= 12 and not out.lstrip().startswith("{")


def test_bad_csv_rows_are_errors_in_place_and_exit_1(tmp_path):
    good = "-1.2,1,0.5,1.3,2,0.2,1.5,0.3"
    text = ("\ufeffalpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + good + "\n\n" + "0.5,1,x,1,1,1,1,1\n"
            + "0,1,1,1,1,1,1,1\n" + "1,2,3\n" + '"-1.2",1,0.5,1.3,2,0.2,1.5,0.3\n' + "nan,1,1,1,1,1,1,1\n")
    path = tmp_path / "rows.csv"
    path.write_bytes(text.encode() + b"\xff,1,1,1,1,1,1,1\n")
    status, out, err = _run(["classify", "--chains-csv", str(path), "--json"])
    assert status == 1 and err == ""
    assert [r.get("row") for r in out] == [None, 3, 4, 5, None, 7, 8]
    assert all("error" in r for r in out if "row" in r)
    assert out[0]["numeric"] == out[4]["numeric"]


@pytest.mark.parametrize("argv", [
    ["classify", "--chains-csv", "HEADER", "--json"],
    ["classify", "--chain", "GOOD", "--d3", "2"],
    ["classify", "--chain", "GOOD", "--chains-csv", "HEADER"],
    ["classify", "--chain", "/nonexistent/chain.json"],
])
def test_unusable_arguments_exit_2(tmp_path, argv):
    files = {"HEADER": _write(tmp_path, "h.csv", "alpha2,d2,r2,alpha3,d3,r3,d4\n1,1,1,1,1,1,1\n"),
             "GOOD": _write(tmp_path, "g.json", GOOD_POE)}
    status, out, err = _run([files.get(a, a) for a in argv])
    assert status == 2 and out == [] and len(err.strip().splitlines()) == 1


def test_the_non_generic_accuracy_maker_chain_has_no_cusp_on_both_paths(tmp_path):
    """Standard DH a = 1, 1, 1, alpha = 90, 90, 0 deg (kinematics.chains.CATALOGUE["accuracy-maker-noncuspidal-3r"]):
    the IK polynomial vanishes identically at (rho, z) = (1, 0); 844 "cusps" there before, an error row in the batch."""
    doc = {"convention": "dh", "point": [0.0, 0.0, 0.0],
           "joints": [{"a": 1.0, "alpha": al, "d": 0.0, "theta_offset": 0.0} for al in (HALF_PI, HALF_PI, 0.0)]}
    status, (single,), _ = _run(["classify", "--chain", _write(tmp_path, "am.json", doc), "--json"])
    assert status == 0
    row = [HALF_PI, 1.0, 0.0, HALF_PI, 1.0, 0.0, 1.0, 0.0]  # the same chain in modified DH (kinematics.chains.to_mdh)
    text = "alpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + ",".join(repr(x) for x in row) + "\n"
    status_b, (batch,), _ = _run(["classify", "--chains-csv", _write(tmp_path, "am.csv", text), "--json"])
    assert status_b == 0 and "error" not in batch
    # the chain is the orthogonal design with r2 = 0 and d3 = d2 (kinematics.chains.structure): no cusp by that
    # theorem, which is the reason given; at d3 = d2 the IK count changes (2 below, 4 above), so max IKS is the null of
    # a transition, and the aspects (lines q3 = pi and q2 = pi merging) are not defined
    reasons = list(chain_structure(parse_chain_document(doc)[1]).reasons)
    assert len(reasons) == 1 and chain_structure(parse_chain_document(doc)[1]).orthogonal_r2_zero
    expected = {"cuspidal": False, "cusps": 0, "cusp_points": [], "frame": "base", "nodes": None, "max_iks": None,
                "aspects": None, "generic": False, "non_generic": reasons}
    assert single["numeric"] == expected and batch["numeric"] == expected
