"""``cuspidal classify --chain F --topology`` and ``--chains-csv F --topology``: the section topology of any chain.

* An orthogonal chain document (MDH, DH, POE) gives the design path's ``classify --d3 .. --topology --json`` nodes,
  aspects, tree code, WT label and analytic topology fields, plus the holes (the tree code's first entry).
* A generic chain gives numeric.{nodes, aspects, tree_code, holes}, the WT label null with a reason.
* The fields the command wrote before --topology existed for chains are unchanged by it.
* The batch gives, row by row, the single chain's topology fields, whatever the order of the rows (hypothesis),
  with bad rows and non-generic rows in place.
"""

from __future__ import annotations

import json

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from cuspidal.cli.topology_fields import CHAIN_FIELDS
from kinematics import Design
from tests.cli._in_process import run_cli
from tests.cli.test_chain_command import _documents

#: Node points of the design and chain paths agree to this (absolute, d2 = 1; both polished by Newton's method).
TOL_POINT = 1e-7
#: Analytic surfaces of the two paths agree to this (relative).
TOL_SURFACE = 1e-12
WT6 = Design(d2=1.0, d3=3.0, d4=4.0, r2=2.0)


def _run(argv: list[str]) -> tuple[int, list[dict]]:
    status, out, _ = run_cli(argv)
    return status, [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def _write(tmp_path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _same_points(a, b) -> bool:
    a, b = np.asarray(a, dtype=float).reshape(-1, 2), np.asarray(b, dtype=float).reshape(-1, 2)
    if a.shape != b.shape:
        return False
    d = np.abs(a[:, None, :] - b[None, :, :]).max(axis=-1)
    return not len(a) or bool(np.all(d.min(axis=1) <= TOL_POINT) and np.all(d.min(axis=0) <= TOL_POINT))


def test_orthogonal_chain_documents_give_the_design_paths_topology(tmp_path):
    d = WT6
    status, (design,) = _run(["classify", "--d2", "1", "--d3", "3", "--d4", "4", "--r2", "2", "--topology", "--json"])
    assert status == 0
    for convention, doc in _documents(d).items():
        f = _write(tmp_path, convention + ".json", json.dumps(doc))
        status, (rec,) = _run(["classify", "--chain", f, "--topology", "--json"])
        assert status == 0
        n, dn = rec["numeric"], design["numeric"]
        assert (n["nodes"], n["aspects"], n["tree_code"], n["topology"]) == (
            dn["nodes"], dn["aspects"], dn["tree_code"], dn["topology"]), convention
        assert n["holes"] == dn["tree_code"][0] and n["topology_reason"] is None and n["section_reason"] is None
        assert _same_points(n["node_points"], dn["node_points"]), convention
        o, a = rec["orthogonal"], design["analytic"]
        assert (o["topology"], o["topology_on_surface"]) == (a["topology"], a["topology_on_surface"])
        for k, v in a["topology_surfaces"].items():
            w = o["topology_surfaces"][k]
            assert (v is None and w is None) or abs(v - w) <= TOL_SURFACE * abs(v)


def test_a_generic_chain_gives_nodes_aspects_tree_code_and_holes(tmp_path):
    f = "examples/chain.json"
    status, (plain,) = _run(["classify", "--chain", f, "--json"])
    status_t, (rec,) = _run(["classify", "--chain", f, "--topology", "--json"])
    assert status == status_t == 0
    n = rec["numeric"]
    assert isinstance(n["nodes"], int) and isinstance(n["aspects"], int)
    assert len(n["tree_code"]) == 3 and n["holes"] == n["tree_code"][0]
    assert len(n["node_points"]) == n["nodes"]
    assert n["topology"] is None and n["topology_reason"] is not None
    # the fields of the record without --topology are unchanged by it, in order
    added = {k: v for k, v in n.items() if k not in CHAIN_FIELDS}
    assert json.dumps({**rec, "numeric": added}) == json.dumps(plain)
    assert list(n)[len(plain["numeric"]):] == list(CHAIN_FIELDS)


def test_the_text_output_has_the_topology(tmp_path):
    status, out, err = run_cli(["classify", "--chain", "examples/chain.json", "--topology"])
    status_plain, plain, _ = run_cli(["classify", "--chain", "examples/chain.json"])
    assert status == status_plain == 0 and err == ""
    assert out.startswith(plain.rstrip("\n")) and len(out.splitlines()) > len(plain.splitlines())


#: --chains-csv rows: generic, orthogonal (WT7 and WT2), axes 2 and 3 parallel, a bad row, axes 1 and 2 parallel.
ROWS = [
    "-1.3962634015954636,1,1,1.1344640137963142,2,0.4,1.5,0.3",
    "-1.5707963267948966,1,1,1.5707963267948966,2,0,6,0",
    "-1.5707963267948966,2,1,1.5707963267948966,3,0,1.4,0",
    "-1.5707963267948966,0.2,0.15,0,1,0,0.8,0.1",
    "-1.2,1,x,1.3,2,0.2,1.5,0.3",
    "0,1,0.5,1.3,2,0.2,1.5,0.3",
    "0.9,0.7,-0.4,-2.1,1.3,0.5,0.9,-0.6",
]
HEADER = "alpha2,d2,r2,alpha3,d3,r3,d4,r4\n"


def _single(tmp_path, row: str) -> dict | None:
    """The --chain --topology record of one row as an MDH document (None where the row is not a chain)."""
    try:
        a2, d2, r2, a3, d3, r3, d4, r4 = (float(x) for x in row.split(","))
    except ValueError:
        return None
    doc = {"convention": "mdh", "point": [d4, 0.0, r4],
           "joints": [{"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
                      {"alpha": a2, "d": d2, "r": r2, "theta_offset": 0.0},
                      {"alpha": a3, "d": d3, "r": r3, "theta_offset": 0.0}]}
    status, recs = _run(["classify", "--chain", _write(tmp_path, "row.json", json.dumps(doc)), "--topology", "--json"])
    return recs[0] if status == 0 else None


def _fields(rec: dict) -> dict:
    return {k: rec["numeric"][k] for k in CHAIN_FIELDS + ("nodes", "aspects")}


_SINGLE: dict[str, dict | None] = {}


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(order=st.permutations(range(len(ROWS))))
def test_batch_rows_are_the_single_chain_in_any_order(tmp_path, order):
    for row in ROWS:
        if row not in _SINGLE:
            _SINGLE[row] = _single(tmp_path, row)
    rows = [ROWS[i] for i in order]
    status, out = _run(["classify", "--chains-csv", _write(tmp_path, "rows.csv", HEADER + "\n".join(rows) + "\n"),
                        "--topology", "--json"])
    assert status == 1  # the bad rows
    assert len(out) == len(rows)
    for row, rec in zip(rows, out):
        want = _SINGLE[row]
        if "error" in rec:
            assert want is None
            continue
        got = _fields(rec)
        assert {k: v for k, v in got.items() if k != "node_points"} == {
            k: v for k, v in _fields(want).items() if k != "node_points"}
        assert (got["node_points"] is None) == (want["numeric"]["node_points"] is None)
        if got["node_points"] is not None:
            assert _same_points(got["node_points"], want["numeric"]["node_points"])


def test_batch_without_topology_is_unchanged_by_the_option(tmp_path):
    f = _write(tmp_path, "rows.csv", HEADER + "\n".join(ROWS) + "\n")
    _, plain = _run(["classify", "--chains-csv", f, "--json"])
    _, topo = _run(["classify", "--chains-csv", f, "--topology", "--json"])
    for p, t in zip(plain, topo):
        if "error" in p:
            assert t == p
            continue
        n = {k: v for k, v in t["numeric"].items() if k not in CHAIN_FIELDS}
        o = t["orthogonal"]
        if o is not None:
            o = {k: v for k, v in o.items() if k not in ("topology", "topology_surfaces", "topology_on_surface")}
        assert json.dumps({**t, "numeric": n, "orthogonal": o}) == json.dumps(p)
