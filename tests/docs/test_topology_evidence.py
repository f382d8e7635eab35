"""The topology tables of docs/validation.md are reproduced from the code (golden data next to the script)."""

import json

from ._scripts import DOCS, load_docs_script


def _load():
    return load_docs_script("topology_evidence")


def test_topology_evidence_matches_golden_data(capsys):
    assert _load().main(["--check"]) == 0
    assert "matches golden data" in capsys.readouterr().out


def test_golden_data_confirms_every_row_of_the_wt_table():
    data = json.loads((DOCS / "topology_evidence.json").read_text())
    assert [r["measured"] for r in data["examples"]] == [r["claimed"] for r in data["examples"]]
    gaps = [t["rel_gap"] for row in data["transitions"] for t in row["numeric"]]
    assert gaps and max(gaps) < 1e-9
